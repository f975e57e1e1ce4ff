//! `xwind bench` (SPEC §9): real-time factor of the default 300 km/h, 90°, 20 m/s run on one thread,
//! on the ballasted and the rigid track, printed as one JSON object.

use serde_json::json;
use xwind_solver::{simulate, Model, Options, Scenario, TrackKind};

use crate::args::BenchArgs;
use crate::BadInput;

fn one(kind: TrackKind, duration: f64) -> anyhow::Result<serde_json::Value> {
    let model = Model::default_model().with_track(kind);
    let scenario = Scenario {
        duration_s: duration,
        ..Scenario::default()
    };
    let out =
        simulate(&model, &scenario, &Options::default()).map_err(|e| BadInput(e.to_string()))?;
    let r = &out.summary.run;
    Ok(
        json!({ "real_time_factor": r.real_time_factor, "wall_s": r.wall_s, "steps": r.steps, "simulated_s": r.simulated_s }),
    )
}

/// Run the benchmark.
pub fn run(a: BenchArgs) -> anyhow::Result<()> {
    let ballasted = one(TrackKind::Ballasted, a.duration_s)?;
    let rigid = one(TrackKind::Rigid, a.duration_s)?;
    let v = json!({
        "scenario": { "vehicle_speed_kmh": 300.0, "wind_speed_ms": 20.0, "attack_angle_deg": 90.0, "duration_s": a.duration_s, "dt_s": 1e-4 },
        "ballasted": ballasted,
        "rigid": rigid,
    });
    println!("{}", serde_json::to_string(&v)?);
    Ok(())
}

//! `xwind bench` (SPEC §9): real-time factor of the default 300 km/h, 90°, 20 m/s run on one thread,
//! on the ballasted and the rigid track (fastest and median of `--repeat` runs), and the wall time
//! and simulations per grid point of `sweeps/quick.json`, printed as one JSON object.
//!
//! Beside SPEC §9's keys, `ballasted_near_b_d` times the same run at 35 m/s, just below the
//! derailment boundary (36.0 m/s there): windward wheels lift and land again, the contact is
//! rescanned at most steps, and such runs are what a sweep spends much of its time on.
//!
//! Wall times depend on the load of the machine; beside them each case reports the work of one
//! run in counts that do not (`work`: time steps, wheel contact evaluations, full contact scans),
//! and the instructions the run executes where the machine can count them (`instructions`: one
//! extra run of the same case under `perf stat -e instructions:u`; `null` with the reason in
//! `instructions_note` where `perf` is missing or the machine has no such counter, as in many
//! virtual machines).

use serde_json::json;
use xwind_solver::{simulate, Model, Options, Scenario, TrackKind};

use crate::args::BenchArgs;
use crate::error::BadInput;

/// Wind of the near-boundary case, m/s (B_D = 36.0 m/s at 300 km/h, 90°: `results/paper/fig12a`).
const NEAR_B_D_WIND_MS: f64 = 35.0;

/// `repeat` runs on one track at wind `wind_ms`: the fastest run's real-time factor, the median,
/// every wall time.
fn one(
    kind: TrackKind,
    wind_ms: f64,
    duration: f64,
    repeat: u32,
    run: &Options,
) -> anyhow::Result<serde_json::Value> {
    let model = Model::default_model().with_track(kind);
    let scenario = Scenario {
        duration_s: duration,
        wind_speed_ms: wind_ms,
        ..Scenario::default()
    };
    let mut walls = Vec::new();
    let (mut steps, mut simulated) = (0, 0.0);
    let mut work = xwind_solver::outcome::Work::default();
    for _ in 0..repeat {
        let out = simulate(&model, &scenario, run).map_err(|e| BadInput(e.to_string()))?;
        let r = &out.summary.run;
        walls.push(r.wall_s);
        (steps, simulated) = (r.steps, r.simulated_s);
        work = out.work;
    }
    let (instructions, note) = match count_instructions(kind, wind_ms, duration, run) {
        Ok(n) => (Some(n), None),
        Err(why) => (None, Some(why)),
    };
    let mut sorted = walls.clone();
    sorted.sort_by(f64::total_cmp);
    let rtf = |wall: f64| if wall > 0.0 { simulated / wall } else { 0.0 };
    Ok(json!({
        "wind_speed_ms": wind_ms,
        "real_time_factor": rtf(sorted[0]),
        "real_time_factor_median": rtf(sorted[sorted.len() / 2]),
        "wall_s": sorted[0],
        "wall_s_runs": walls,
        "steps": steps,
        "simulated_s": simulated,
        "work": {
            "steps": work.steps,
            "contact_evaluations": work.contact_evaluations,
            "contact_scans": work.contact_scans,
            "contact_iterations": work.contact_solve.iterations,
            "contact_jacobians": work.contact_solve.jacobians,
            "contact_unconverged": work.contact_solve.unconverged,
        },
        "instructions": instructions,
        "instructions_note": note,
    }))
}

/// Instructions (user space) of one run of the case, counted by `perf stat` on this program's
/// `simulate`; Err: why they could not be counted.
fn count_instructions(
    kind: TrackKind,
    wind_ms: f64,
    duration: f64,
    run: &Options,
) -> Result<u64, String> {
    let exe = std::env::current_exe().map_err(|e| format!("own executable: {e}"))?;
    let track = kind.to_string();
    let out = std::process::Command::new("perf")
        .args(["stat", "-x", ",", "-e", "instructions:u", "--"])
        .arg(&exe)
        .args(["simulate", "--json", "--track", &track])
        .args(["--wind-ms", &wind_ms.to_string()])
        .args(["--duration-s", &duration.to_string()])
        .args(["--dt-s", &run.dt_s.to_string()])
        .args(["--integrator", run.integrator.name()])
        .stdout(std::process::Stdio::null())
        .output()
        .map_err(|e| format!("perf not available ({e})"))?;
    let text = String::from_utf8_lossy(&out.stderr);
    // CSV lines: value,unit,event,…; "<not supported>" where the counter is missing.
    let line = text
        .lines()
        .find(|l| l.contains("instructions"))
        .ok_or_else(|| format!("perf stat printed no instruction count: {}", text.trim()))?;
    let value = line.split(',').next().unwrap_or("").trim();
    value
        .parse::<u64>()
        .map_err(|_| format!("perf stat: instructions {value} on this machine"))
}

/// The sweep part: `sweeps/quick.json` (embedded), from scratch in a temporary directory, on all
/// cores.
fn sweep() -> anyhow::Result<serde_json::Value> {
    let file = xwind_sweep::SweepFile::from_json(include_str!("../../../sweeps/quick.json"))
        .map_err(|e| anyhow::anyhow!("built-in quick.json: {e}"))?;
    let spec = xwind_sweep::SweepSpec::from_file(file, None)
        .map_err(|e| anyhow::anyhow!("built-in quick.json: {e}"))?;
    let dir = std::env::temp_dir().join(format!("xwind-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let sim = xwind_sweep::SolverSimulator::solver(spec.model.clone(), spec.simulation.clone());
    let options = xwind_sweep::RunOptions {
        out_dir: dir.clone(),
        jobs: 0,
        fresh: true,
        cancel: None,
        shard: None,
        revision: Some(crate::REVISION.to_string()),
    };
    let clock = std::time::Instant::now();
    let report = xwind_sweep::run_sweep(&spec, &sim, &options, &xwind_sweep::NoObserver)?;
    let wall = clock.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    let b = report
        .boundaries()
        .ok_or_else(|| anyhow::anyhow!("quick.json is a search"))?;
    Ok(json!({
        "file": "sweeps/quick.json",
        "wall_s": wall,
        "threads": report.manifest.run.threads,
        "simulations": b.totals.simulations,
        "simulations_per_point_mean": b.totals.simulations_per_point_mean,
        "simulations_per_point_max": b.totals.simulations_per_point_max,
        "simulated": report.manifest.run.simulated,
    }))
}

/// Run the benchmark.
pub fn run(a: BenchArgs) -> anyhow::Result<()> {
    if !(1..=50).contains(&a.repeat) {
        return Err(BadInput(format!("--repeat: must be in 1 … 50, got {}", a.repeat)).into());
    }
    let wind = Scenario::default().wind_speed_ms;
    let run = Options {
        dt_s: a.dt_s,
        integrator: a.integrator.into(),
        ..Options::default()
    };
    let ballasted = one(TrackKind::Ballasted, wind, a.duration_s, a.repeat, &run)?;
    let rigid = one(TrackKind::Rigid, wind, a.duration_s, a.repeat, &run)?;
    let near = one(
        TrackKind::Ballasted,
        NEAR_B_D_WIND_MS,
        a.duration_s,
        a.repeat,
        &run,
    )?;
    let sweep = if a.no_sweep {
        serde_json::Value::Null
    } else {
        sweep()?
    };
    let v = json!({
        "scenario": { "vehicle_speed_kmh": Scenario::DEFAULT_VEHICLE_SPEED_KMH, "wind_speed_ms": wind, "attack_angle_deg": Scenario::DEFAULT_ATTACK_ANGLE_DEG, "duration_s": a.duration_s, "dt_s": a.dt_s, "integrator": run.integrator.name() },
        "ballasted": ballasted,
        "rigid": rigid,
        "ballasted_near_b_d": near,
        "sweep": sweep,
    });
    outln!("{}", serde_json::to_string(&v)?);
    Ok(())
}

//! Draw every figure kind from synthetic inputs (no vehicle dynamics), to look at the layout:
//! `cargo run -p xwind-plot --example gallery -- OUT_DIR`.
//!
//! Writes `OUT_DIR/runs/` (four overlaid runs, U = 12 … 24 m/s, the last one overturning),
//! `OUT_DIR/run/` (one run), `OUT_DIR/fig12a`, `fig12b`, `fig13` (synthetic sweeps),
//! `OUT_DIR/fig10`, `fig11` (synthetic studies), each with its figures.

use std::path::PathBuf;

use xwind_sweep::synthetic::SyntheticSimulator;
use xwind_sweep::{run_sweep, NoObserver, RunOptions, SweepSpec};

const SWEEPS: [(&str, &str); 5] = [
    (
        "fig12a",
        r#"{"name":"fig12a","grid":{"vehicle_speed_kmh":[200,225,250,275,300,325,350,375,400],"attack_angle_deg":[90]},"wind_speed_ms":{"min":0,"max":60,"tolerance":0.1}}"#,
    ),
    (
        "fig12b",
        r#"{"name":"fig12b","grid":{"vehicle_speed_kmh":[300],"attack_angle_deg":[45,60,75,90,105,120,135]},"wind_speed_ms":{"min":0,"max":60,"tolerance":0.1}}"#,
    ),
    (
        "fig13",
        r#"{"name":"fig13","grid":{"vehicle_speed_kmh":[200,225,250,275,300,325,350,375,400],"attack_angle_deg":[45,60,75,90,105,120,135]},"wind_speed_ms":{"min":0,"max":60,"tolerance":0.1}}"#,
    ),
    (
        "fig10",
        r#"{"name":"fig10","grid":{"vehicle_speed_kmh":[300],"attack_angle_deg":[45,60,75,90,105,120,135]},"study":{"wind_speed_ms":[12,16,20,24]}}"#,
    ),
    (
        "fig11",
        r#"{"name":"fig11","grid":{"vehicle_speed_kmh":[200,220,240,260,280,300,320,340,360],"attack_angle_deg":[90]},"study":{"wind_speed_ms":[10,12.5,15,17.5,20,22.5,25,27.5,30,32.5,35,37.5,40]}}"#,
    ),
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out: PathBuf = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "gallery".into())
        .into();
    for (i, u) in [12.0, 16.0, 20.0, 24.0].iter().enumerate() {
        let run = xwind_plot::synthetic::run(300.0, *u, 90.0);
        xwind_plot::synthetic::write_run_dir(&out.join(format!("runs/u{i}")), &run)?;
    }
    xwind_plot::synthetic::write_run_dir(
        &out.join("run"),
        &xwind_plot::synthetic::run(300.0, 20.0, 90.0),
    )?;
    for dir in ["runs", "run"] {
        for p in xwind_plot::plot_dir(&out.join(dir))? {
            println!("{}", p.display());
        }
    }
    for (name, text) in SWEEPS {
        let spec = SweepSpec::from_json(text)?;
        let dir = out.join(name);
        let opts = RunOptions {
            out_dir: dir.clone(),
            jobs: 2,
            fresh: true,
            ..Default::default()
        };
        run_sweep(&spec, &SyntheticSimulator::default(), &opts, &NoObserver)?;
        for p in xwind_plot::plot_dir(&dir)? {
            println!("{}", p.display());
        }
    }
    Ok(())
}

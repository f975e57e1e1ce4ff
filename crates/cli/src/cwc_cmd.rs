//! `xwind cwc`: characteristic wind curves of EN 14067-6. `--method quasi-static`: the critical
//! wind of the quasi-static running-gear balance ([`xwind_solver::quasi_static_critical_wind`]) at
//! every (V_T, α_w), printed as a table and, with `--out`, written as `cwc_quasi_static.csv` and
//! `manifest.json`.

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use xwind_solver::{quasi_static, quasi_static_critical_wind, InputError, Model};

use crate::args::{CwcArgs, CwcMethod};
use crate::error::BadInput;
use crate::model_io::{check_model, load_model};
use crate::output::write_json;

/// The CSV file written with `--out`.
pub const CSV_NAME: &str = "cwc_quasi_static.csv";

/// One point of the curve.
struct Point {
    speed_kmh: f64,
    angle_deg: f64,
    /// `None`: not reached at or below U_max.
    critical_ms: Option<f64>,
    /// Running gear with the larger unloading (1 leading, 2) at the critical wind (or at U_max).
    gear: usize,
    carbody_roll_deg: f64,
    carbody_lateral_mm: f64,
    bump_stops_engaged: usize,
    time_ms: f64,
}

/// The solver's key as the command-line flag (or sweep-file key) that set it.
fn flag_error(e: InputError, a: &Request) -> BadInput {
    let model = a.model_file;
    if let Some(file) = a.command.strip_prefix("sweep ") {
        let key = match e.key.as_str() {
            "vehicle_speed_kmh" => "grid.vehicle_speed_kmh",
            "attack_angle_deg" => "grid.attack_angle_deg",
            "u_max_ms" => "wind_speed_ms.max",
            "limit" => "model criteria.running_gear_unloading",
            _ => return BadInput(crate::simulate_cmd::in_model_file(&e, model)),
        };
        return BadInput(format!("{file}: {key}: {}", e.message));
    }
    let flag = match e.key.as_str() {
        "vehicle_speed_kmh" => "--speeds-kmh",
        "attack_angle_deg" => "--angles-deg",
        "a_q_ms2" => "--aq-ms2",
        "limit" => "--limit",
        "u_max_ms" => "--u-max-ms",
        _ => return BadInput(crate::simulate_cmd::in_model_file(&e, model)),
    };
    BadInput(format!("{flag}: {}", e.message))
}

/// One quasi-static curve to compute: from `xwind cwc` or from a sweep file with
/// `"method": "quasi_static"`.
pub struct Request<'a> {
    /// The model.
    pub model: &'a Model,
    /// Where it came from (`None`: built in).
    pub model_file: Option<&'a Path>,
    /// Vehicle speeds, km/h.
    pub speeds_kmh: &'a [f64],
    /// Attack angles, degrees.
    pub angles_deg: &'a [f64],
    /// Uncompensated lateral acceleration toward leeward, m/s².
    pub aq_ms2: f64,
    /// Limit of ΔQ/Q0.
    pub limit: f64,
    /// Largest wind searched, m/s.
    pub u_max_ms: f64,
    /// Output folder (`None`: print only).
    pub out: Option<&'a Path>,
    /// The command that asked (`cwc`, or `sweep FILE`), for the manifest.
    pub command: String,
}

fn point(model: &Model, a: &Request, v: f64, alpha: f64) -> Result<Point, InputError> {
    let clock = Instant::now();
    let critical = quasi_static_critical_wind(model, v, alpha, a.aq_ms2, a.limit, a.u_max_ms)?;
    let time_ms = clock.elapsed().as_secs_f64() * 1e3;
    let state = quasi_static(model, v, critical.unwrap_or(a.u_max_ms), alpha, a.aq_ms2)?;
    Ok(Point {
        speed_kmh: v,
        angle_deg: alpha,
        critical_ms: critical,
        gear: state.max_unloading().1,
        carbody_roll_deg: state.carbody_roll_rad.to_degrees(),
        carbody_lateral_mm: state.carbody_lateral_m * 1e3,
        bump_stops_engaged: state.bump_stop_engaged.iter().filter(|e| **e).count(),
        time_ms,
    })
}

/// Run `xwind cwc`.
pub fn run(a: CwcArgs) -> anyhow::Result<()> {
    let CwcMethod::QuasiStatic = a.method;
    let model = load_model(a.model.as_deref())?;
    check_model(&model, a.model.as_deref())?;
    run_request(&Request {
        model: &model,
        model_file: a.model.as_deref(),
        speeds_kmh: &a.speeds_kmh,
        angles_deg: &a.angles_deg,
        aq_ms2: a.aq_ms2,
        limit: a.limit,
        u_max_ms: a.u_max_ms,
        out: a.out.as_deref(),
        command: "cwc".into(),
    })
}

/// Compute, print and (with an output folder) write one quasi-static curve.
pub fn run_request(a: &Request) -> anyhow::Result<()> {
    if let Some(dir) = a.out {
        crate::results_dir::check_out_dir(dir)?;
    }
    if !a.model.track.alignment.is_tangent() && a.aq_ms2 != 0.0 {
        // The curve gives its own a_q at every speed; a second one would count twice.
        return Err(BadInput(format!(
            "--aq-ms2: {} m/s² given, but the model's track.alignment is a curve, which gives a_q \
             at every speed: give one of the two (--aq-ms2 0 with the curve, or a tangent model)",
            a.aq_ms2
        ))
        .into());
    }
    let clock = Instant::now();
    let mut points = Vec::new();
    for &v in a.speeds_kmh {
        for &alpha in a.angles_deg {
            points.push(point(a.model, a, v, alpha).map_err(|e| flag_error(e, a))?);
        }
    }
    let wall_s = clock.elapsed().as_secs_f64();
    print_table(a.model, a, &points, wall_s);
    if let Some(dir) = a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let path = dir.join(CSV_NAME);
        std::fs::write(&path, csv(a, &points))
            .with_context(|| format!("writing {}", path.display()))?;
        write_json(
            &dir.join("manifest.json"),
            &manifest(a.model, a, &points, wall_s),
        )?;
        outln!("  wrote {}/{CSV_NAME} and manifest.json", dir.display());
    }
    Ok(())
}

fn status(p: &Point) -> &'static str {
    if p.critical_ms.is_some() {
        "reached"
    } else {
        "not_reached_below_u_max"
    }
}

fn print_table(model: &Model, a: &Request, points: &[Point], wall_s: f64) {
    outln!(
        "xwind cwc --method quasi-static: wind at which the running-gear unloading ΔQ/Q0 reaches \
         {}, a_q = {} m/s², searched 0 … {} m/s, model '{}'",
        a.limit,
        a.aq_ms2,
        a.u_max_ms,
        model.name
    );
    if let xwind_solver::model::Alignment::Curve(c) = &model.track.alignment {
        outln!(
            "  on a {:?} curve (track.alignment): its a_q = V²/R − g·h/1.5 m at each speed acts \
             toward the outer rail ({})",
            c.direction,
            serde_json::to_string(c).unwrap_or_default()
        );
    }
    if model.aero.estimate {
        outln!(
            "  NOTE: aerodynamic coefficients '{}' are an ESTIMATE, not measured data.",
            model.aero.name
        );
    }
    outln!("  NOTE: {}", method_note());
    outln!(
        "  {:>8} {:>6} {:>26} {:>5} {:>9} {:>8}",
        "V_T km/h",
        "α_w °",
        "critical wind m/s",
        "bogie",
        "roll °",
        "time ms"
    );
    for p in points {
        let critical = match p.critical_ms {
            Some(u) => format!("{u:.2}"),
            None => format!("not reached below {}", a.u_max_ms),
        };
        outln!(
            "  {:>8} {:>6} {:>26} {:>5} {:>9.3} {:>8.2}",
            p.speed_kmh,
            p.angle_deg,
            critical,
            p.gear,
            p.carbody_roll_deg,
            p.time_ms
        );
    }
    outln!(
        "  {} points in {:.1} ms ({:.2} ms per point)",
        points.len(),
        wall_s * 1e3,
        wall_s * 1e3 / points.len().max(1) as f64
    );
}

fn method_note() -> &'static str {
    "quasi-static balance of car body and bogies on the model's suspension (bump stops, CoG \
     shift), as built for xwind from a generic description: EN 14067-6's own equations were not \
     available; no dynamics, wheelsets centred on rigid rails"
}

/// The CSV text: a header whose names carry their units, one row per point; when a point's status
/// is `not_reached_below_u_max` its `critical_wind_ms` is U_max, a lower bound.
fn csv(a: &Request, points: &[Point]) -> String {
    let mut s = String::from(
        "vehicle_speed_kmh,attack_angle_deg,a_q_ms2,unloading_limit,critical_wind_ms,status,\
         critical_running_gear,carbody_roll_deg,carbody_lateral_mm,bump_stops_engaged\n",
    );
    for p in points {
        s.push_str(&format!(
            "{},{},{},{},{:.4},{},{},{:.4},{:.3},{}\n",
            p.speed_kmh,
            p.angle_deg,
            a.aq_ms2,
            a.limit,
            p.critical_ms.unwrap_or(a.u_max_ms),
            status(p),
            p.gear,
            p.carbody_roll_deg,
            p.carbody_lateral_mm,
            p.bump_stops_engaged
        ));
    }
    s
}

fn manifest(model: &Model, a: &Request, points: &[Point], wall_s: f64) -> serde_json::Value {
    let mut m = serde_json::json!({
        "command": a.command,
        "method": "quasi_static",
        "method_note": method_note(),
        "program": { "name": "xwind", "version": env!("CARGO_PKG_VERSION") },
        "model": {
            "name": model.name,
            "file": a.model_file.map(|p| p.display().to_string()),
            "vehicle": model.vehicle.name,
        },
        "aero": model.aero.name,
        "aero_estimate": model.aero.estimate,
        "aero_note": if model.aero.estimate {
            "aerodynamic coefficients are an ESTIMATE, not measured data"
        } else {
            "aerodynamic coefficients as supplied"
        },
        "inputs": {
            "vehicle_speed_kmh": a.speeds_kmh,
            "attack_angle_deg": a.angles_deg,
            "a_q_ms2": a.aq_ms2,
            "a_q_direction": "toward leeward (wind from the inside of the curve)",
            "unloading_limit": a.limit,
            "u_max_ms": a.u_max_ms,
        },
        "criterion": "running-gear unloading ΔQ/Q0 = 1 − (Q_w1 + Q_w2)/(2·Q0) of the windward wheels, max over the two bogies",
        "csv": CSV_NAME,
        "csv_note": "critical_wind_ms is U_max (a lower bound) where status is not_reached_below_u_max",
        "points": points.len(),
        "wall_s": wall_s,
        "time_per_point_ms": points.iter().map(|p| p.time_ms).collect::<Vec<_>>(),
    });
    // A curve's a_q acts at every speed beside `a_q_ms2` (written only on a curve, so that the
    // manifests of tangent models are as before).
    if !model.track.alignment.is_tangent() {
        m["inputs"]["alignment"] = serde_json::json!(model.track.alignment);
    }
    m
}

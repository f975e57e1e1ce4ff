//! `xwind reproduce [--quick]`: the paper's studies into `results/paper/` (or
//! `results/paper-quick/`): §4.1 time histories (Figs. 6–9), §4.2 attack-angle study (Fig. 10),
//! §4.3 speed × wind study (Fig. 11), §5 boundaries (Figs. 12a, 12b, 13), the criteria comparison,
//! and `FINDINGS.md` / `findings.json`: each finding of the paper beside what xwind finds
//! (judged by [`xwind_sweep::findings`]).

use std::path::{Path, PathBuf};

use anyhow::Context;
use xwind_solver::{simulate, Criterion, Model, Options, Scenario};
use xwind_sweep::findings::{
    self, load, report, SECTION_41_ANGLE_DEG, SECTION_41_SPEED_KMH, SECTION_41_WINDS_MS,
};
use xwind_sweep::{
    Boundaries, Comparison, RestrictOptions, Restriction, SweepFile, SweepOutput, SweepSpec,
};

use crate::args::ReproduceArgs;
use crate::error::BadInput;
use crate::output::{write_history_csv, write_json};

/// The paper's sweep files, embedded (the same as `sweeps/*.json`).
const SWEEPS: [(&str, &str); 5] = [
    ("fig10", include_str!("../../../sweeps/fig10.json")),
    ("fig11", include_str!("../../../sweeps/fig11.json")),
    ("fig12a", include_str!("../../../sweeps/fig12a.json")),
    ("fig12b", include_str!("../../../sweeps/fig12b.json")),
    ("fig13", include_str!("../../../sweeps/fig13.json")),
];

/// The coarse version of a sweep for `--quick`: fewer grid values, 1 m/s tolerance.
fn quicken(f: &mut SweepFile) {
    let keep = |v: &[f64], want: &[f64]| -> Vec<f64> {
        let k: Vec<f64> = v.iter().copied().filter(|x| want.contains(x)).collect();
        if k.is_empty() {
            v.to_vec()
        } else {
            k
        }
    };
    f.grid.vehicle_speed_kmh = keep(
        &f.grid.vehicle_speed_kmh,
        &[200.0, 280.0, 300.0, 360.0, 400.0],
    );
    if f.grid.vehicle_speed_kmh.len() > 3 {
        let v = &f.grid.vehicle_speed_kmh;
        f.grid.vehicle_speed_kmh = vec![v[0], v[v.len() / 2], v[v.len() - 1]];
    }
    f.grid.attack_angle_deg = keep(&f.grid.attack_angle_deg, &[45.0, 90.0, 135.0]);
    if let Some(w) = f.wind_speed_ms.as_mut() {
        w.tolerance = w.tolerance.max(1.0);
    }
    if let Some(s) = f.study.as_mut() {
        let w = &s.wind_speed_ms;
        s.wind_speed_ms = vec![w[0], w[w.len() / 2], w[w.len() - 1]];
        if s.wind_speed_ms.windows(2).any(|p| p[1] <= p[0]) {
            s.wind_speed_ms.dedup();
        }
    }
    f.name = format!("{}-quick", f.name);
}

/// Run `xwind reproduce`.
pub fn run(a: ReproduceArgs) -> anyhow::Result<()> {
    let out: PathBuf = a.out.clone().unwrap_or_else(|| {
        PathBuf::from(if a.quick {
            "results/paper-quick"
        } else {
            "results/paper"
        })
    });
    crate::results_dir::check_jobs(a.jobs)?;
    crate::results_dir::check_out_dir(&out)?;
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    if a.report_only {
        return write_reports(&out, a.quick);
    }
    let model = Model::default_model();
    outln!("§4.1 time histories (Figs. 6–9): 300 km/h, α_w = 90°, U = 12, 16, 20, 24 m/s");
    let hist_dir = out.join(load::SECTION_41_DIR);
    section_41_runs(&model, &hist_dir, true)?;
    crate::plot_cmd::draw(&hist_dir)?;
    let mut doubled = model.clone();
    doubled.aero.reference_area_m2 *= report::SENSITIVITY_FACTOR;
    outln!(
        "\nsensitivity: the same runs with every aerodynamic load × {}",
        report::SENSITIVITY_FACTOR
    );
    section_41_runs(&doubled, &out.join(load::SENSITIVITY_DIR), false)?;
    for (name, text) in SWEEPS {
        let mut file =
            SweepFile::from_json(text).map_err(|e| anyhow::anyhow!("built-in {name}.json: {e}"))?;
        if a.quick {
            quicken(&mut file);
        }
        let spec = SweepSpec::from_file(file, None)
            .map_err(|e| anyhow::anyhow!("built-in {name}.json: {e}"))?;
        outln!("\n{}: {}", name, spec.description);
        let dir = out.join(name);
        let src = PathBuf::from(format!("sweeps/{name}.json (built in)"));
        // Fig. 12 is drawn below in both layouts (the paper one draws the screen figures too).
        let paper_layout = matches!(name, "fig12a" | "fig12b");
        let report = crate::sweep_cmd::run_spec(
            &spec,
            &src,
            &dir,
            a.jobs,
            a.fresh,
            false,
            a.quiet,
            !paper_layout,
            None,
        )?;
        if let SweepOutput::Boundaries(b) = &report.output {
            let csv = dir.join(xwind_sweep::export::BOUNDARIES_CSV_FILE);
            xwind_sweep::layout::write_atomic(&csv, &b.to_tidy_csv())?;
        }
        if paper_layout {
            // The journal layout of Fig. 12 (85 mm, 7–9 pt) beside the screen figures.
            let paper = xwind_plot::PlotOptions {
                style: xwind_plot::FigureStyle::Paper,
                ..Default::default()
            };
            crate::plot_cmd::draw_with(&dir, &paper)?;
        }
        match (name, report.output) {
            ("fig12a", SweepOutput::Boundaries(b)) => restrict(&b, &dir)?,
            ("fig13", SweepOutput::Boundaries(b)) => {
                let c = Comparison::from_boundaries(&b);
                std::fs::write(dir.join("compare.md"), c.to_markdown())?;
                std::fs::write(dir.join("compare.json"), c.to_json() + "\n")?;
                // compare.svg is already drawn with the sweep's figures.
                restrict(&b, &dir)?;
            }
            _ => {}
        }
    }
    write_reports(&out, a.quick)
}

/// The §4.1 runs (300 km/h, 90°, U = 12 … 24 m/s) of `model` into `dir/u{U}/` (summary, and the
/// history when `history`), one line each on the terminal.
fn section_41_runs(model: &Model, dir: &Path, history: bool) -> anyhow::Result<()> {
    for u in SECTION_41_WINDS_MS {
        let sc = Scenario {
            vehicle_speed_kmh: SECTION_41_SPEED_KMH,
            wind_speed_ms: u,
            attack_angle_deg: SECTION_41_ANGLE_DEG,
            ..Scenario::default()
        };
        let opt = Options {
            history_interval_s: history.then_some(Options::DEFAULT_HISTORY_INTERVAL_S),
            ..Options::default()
        };
        let o = simulate(model, &sc, &opt).map_err(|e| BadInput(e.to_string()))?;
        let d = dir.join(load::run_dir(u));
        std::fs::create_dir_all(&d)?;
        if let Some(h) = &o.history {
            write_history_csv(&d.join("history.csv"), h)?;
        }
        write_json(&d.join("summary.json"), &o.summary)?;
        outln!(
            "  U = {u} m/s: max ΔV/V {:.3}, Z_up {:.2} mm, roll {:.2}°, lateral {:.1} mm, {}",
            o.summary.criteria[Criterion::Unloading.key()]
                .value
                .unwrap_or(f64::NAN),
            o.summary.criteria[Criterion::WheelRise.key()]
                .value
                .unwrap_or(f64::NAN),
            o.summary.peaks.carbody_roll_deg,
            o.summary.peaks.carbody_lateral_mm,
            if o.summary.derailment.derailed {
                "DERAILED"
            } else {
                "no derailment"
            }
        );
    }
    Ok(())
}

/// `FINDINGS.md`, `findings.json` and `REPORT.md` of a reproduce directory, from its files.
fn write_reports(out: &Path, quick: bool) -> anyhow::Result<()> {
    let inp = load::read_report_inputs(out)?;
    let estimate = Model::default_model().aero.estimate;
    let f = findings::findings(&inp.results);
    let md = findings::markdown(&f, quick, estimate);
    std::fs::write(out.join("FINDINGS.md"), &md)?;
    write_json(&out.join("findings.json"), &f)?;
    let rep = report::report_markdown(&inp, &f).map_err(anyhow::Error::msg)?;
    std::fs::write(out.join("REPORT.md"), rep)?;
    outln!("\n{md}");
    outln!("wrote {}", out.display());
    Ok(())
}

/// The default speed-restriction table (B_W, no margin, the default steps and bands) beside a
/// map (`xwind restrict DIR`).
fn restrict(b: &Boundaries, dir: &Path) -> anyhow::Result<()> {
    let maps = std::slice::from_ref(b);
    let r =
        Restriction::from_boundaries(maps, &RestrictOptions::new()).map_err(anyhow::Error::msg)?;
    crate::restrict_cmd::write(&r, maps, dir)
}

//! `xwind reproduce [--quick]`: the paper's studies into `results/paper/` (or
//! `results/paper-quick/`): §4.1 time histories (Figs. 6–9), §4.2 attack-angle study (Fig. 10),
//! §4.3 speed × wind study (Fig. 11), §5 boundaries (Figs. 12a, 12b, 13), the criteria comparison,
//! and `FINDINGS.md` / `findings.json`: each finding of the paper beside what xwind finds.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use serde::Serialize;
use xwind_solver::outcome::Summary;
use xwind_solver::{simulate, Model, Options, RunStatus, Scenario};
use xwind_sweep::{Boundaries, Comparison, Study, SweepFile, SweepOutput, SweepSpec};

use crate::args::ReproduceArgs;
use crate::output::{write_history_csv, write_json};

/// The paper's sweep files, embedded (the same as `sweeps/*.json`).
const SWEEPS: [(&str, &str); 5] = [
    ("fig10", include_str!("../../../sweeps/fig10.json")),
    ("fig11", include_str!("../../../sweeps/fig11.json")),
    ("fig12a", include_str!("../../../sweeps/fig12a.json")),
    ("fig12b", include_str!("../../../sweeps/fig12b.json")),
    ("fig13", include_str!("../../../sweeps/fig13.json")),
];

/// Wind speeds of the paper's §4.1 (Figs. 6–9), m/s.
const SECTION_41_WINDS: [f64; 4] = [12.0, 16.0, 20.0, 24.0];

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

/// Verdict on one finding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
enum Verdict {
    Reproduced,
    Partly,
    NotReproduced,
}

impl Verdict {
    fn label(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly",
            Verdict::NotReproduced => "not reproduced",
        }
    }
}

/// One finding of the paper beside xwind's result.
#[derive(Debug, Clone, Serialize)]
struct Finding {
    id: &'static str,
    paper: &'static str,
    xwind: String,
    verdict: Verdict,
    figure: String,
}

fn fmt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |x| format!("{x:.1}"))
}

/// Index of the grid value nearest `x`.
fn nearest(v: &[f64], x: f64) -> usize {
    (0..v.len())
        .min_by(|&a, &b| (v[a] - x).abs().total_cmp(&(v[b] - x).abs()))
        .unwrap_or(0)
}

struct Results {
    runs: Vec<(f64, Summary)>,
    fig10: Option<Study>,
    fig11: Option<Study>,
    fig12a: Option<Boundaries>,
    fig12b: Option<Boundaries>,
    fig13: Option<Boundaries>,
}

/// F7: at every vehicle speed, the first study wind with Z_up above its limit (`None`: not
/// reached). Reproduced when every speed exceeds it at the first study wind above 25 m/s or below;
/// partly when every speed reaches it but only at higher winds, or when the grid's next wind after
/// 25 m/s is so far above it (> 27.5 m/s) that "beyond 25" cannot be told from "beyond that wind".
fn wheel_rise_verdict(firsts: &[(f64, Option<f64>)], winds: &[f64]) -> (Verdict, String) {
    let first_above_25 = winds
        .iter()
        .copied()
        .find(|&u| u > 25.0)
        .unwrap_or(f64::INFINITY);
    let all_by_25 = firsts
        .iter()
        .all(|(_, u)| u.is_some_and(|u| u <= first_above_25));
    let all_reached = firsts.iter().all(|(_, u)| u.is_some());
    let resolvable = first_above_25 <= 27.5;
    let list = firsts
        .iter()
        .map(|(v, u)| {
            format!(
                "{v} km/h: {}",
                u.map_or("not reached".into(), |u| format!("{u} m/s"))
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let coarse = if resolvable {
        String::new()
    } else {
        format!(" (the study grid cannot separate 25 m/s from {first_above_25} m/s)")
    };
    let verdict = if all_by_25 && resolvable {
        Verdict::Reproduced
    } else if all_reached {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    (
        verdict,
        format!("first wind with Z_up above the limit: {list}{coarse}"),
    )
}

fn findings(r: &Results) -> Vec<Finding> {
    let mut f = Vec::new();
    let run = |u: f64| r.runs.iter().find(|(w, _)| *w == u).map(|(_, s)| s);
    let crit = |s: &Summary, k: &str| s.criteria.get(k).and_then(|c| c.value);

    // §4.1 — time histories at 300 km/h, 90°.
    let b_d_300 = r.fig12a.as_ref().and_then(|b| {
        let i = nearest(&b.grid.vehicle_speed_kmh, 300.0);
        b.points
            .iter()
            .find(|p| p.speed_index == i)
            .and_then(|p| p.b_d_ms)
    });
    if let Some(s) = run(24.0) {
        let (txt, ok) = match &s.outcome {
            RunStatus::Derailed { mode, at_s, wheel } => (
                format!("derails at 24 m/s ({mode:?}, {at_s:.2} s, {wheel}); B_D(300 km/h, 90°) = {} m/s", fmt(b_d_300)),
                *mode == xwind_solver::outcome::DerailmentMode::Overturning,
            ),
            _ => (
                format!("no derailment at 24 m/s; the vehicle derails first at B_D(300 km/h, 90°) = {} m/s", fmt(b_d_300)),
                false,
            ),
        };
        f.push(Finding {
            id: "F1",
            paper: "the vehicle overturns at U = 24 m/s (300 km/h, 90°), not below",
            xwind: txt,
            verdict: if ok {
                Verdict::Reproduced
            } else {
                Verdict::NotReproduced
            },
            figure: "fig6-9/, fig12a/".into(),
        });
    }
    let unl: Vec<(f64, Option<f64>)> = SECTION_41_WINDS
        .iter()
        .filter_map(|&u| run(u).map(|s| (u, crit(s, "unloading"))))
        .collect();
    if !unl.is_empty() {
        let all = unl.iter().all(|(_, v)| v.is_some_and(|x| x > 0.8));
        let some = unl.iter().any(|(_, v)| v.is_some_and(|x| x > 0.8));
        let list = unl
            .iter()
            .map(|(u, v)| format!("{u} m/s: {}", v.map_or("—".into(), |x| format!("{x:.2}"))))
            .collect::<Vec<_>>()
            .join(", ");
        f.push(Finding {
            id: "F2",
            paper: "max ΔV/V > 0.8 for every U from 12 to 24 m/s",
            xwind: format!("max ΔV/V {list}"),
            verdict: if all {
                Verdict::Reproduced
            } else if some {
                Verdict::Partly
            } else {
                Verdict::NotReproduced
            },
            figure: "fig6-9/fig8_unloading.svg".into(),
        });
        let above16: Vec<&(f64, Option<f64>)> = unl.iter().filter(|(u, _)| *u > 16.0).collect();
        let lifted = above16
            .iter()
            .filter(|(_, v)| v.is_some_and(|x| x >= 0.999))
            .count();
        f.push(Finding {
            id: "F3",
            paper: "peak ΔV/V = 1.0 (windward wheels lift) for U > 16 m/s",
            xwind: format!(
                "{lifted} of {} runs above 16 m/s reach ΔV/V = 1.0",
                above16.len()
            ),
            verdict: if lifted == above16.len() && lifted > 0 {
                Verdict::Reproduced
            } else if lifted > 0 {
                Verdict::Partly
            } else {
                Verdict::NotReproduced
            },
            figure: "fig6-9/fig8_unloading.svg".into(),
        });
    }
    if let Some(s) = run(24.0) {
        let (roll, lat) = (
            s.peaks.carbody_roll_deg.abs(),
            s.peaks.carbody_lateral_mm.abs(),
        );
        let ok = (roll > 3.0) as u8 + (lat > 50.0) as u8;
        f.push(Finding {
            id: "F4",
            paper: "car-body roll > 3° and lateral displacement > 50 mm at 24 m/s",
            xwind: format!("roll {roll:.2}°, lateral {lat:.1} mm"),
            verdict: match ok {
                2 => Verdict::Reproduced,
                1 => Verdict::Partly,
                _ => Verdict::NotReproduced,
            },
            figure: "fig6-9/fig6_carbody.svg".into(),
        });
    }
    // §4.2 / §5 — attack angle.
    if let Some(b) = &r.fig12b {
        let angles = &b.grid.attack_angle_deg;
        let at = |ai: usize| b.points.iter().find(|p| p.angle_index == ai);
        let argmin = |g: &dyn Fn(usize) -> Option<f64>| {
            (0..angles.len())
                .filter_map(|ai| g(ai).map(|v| (ai, v)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(ai, _)| angles[ai])
        };
        let worst_w = argmin(&|ai| at(ai).and_then(|p| p.b_w_ms));
        let worst_d = argmin(&|ai| at(ai).and_then(|p| p.b_d_ms));
        let in_band = |a: Option<f64>| a.is_some_and(|a| (75.0..=90.0).contains(&a));
        f.push(Finding {
            id: "F5",
            paper: "attack angles 75–90° are the worst case (lowest boundaries)",
            xwind: format!(
                "lowest B_W at α_w = {}°, lowest B_D at α_w = {}°",
                fmt(worst_w),
                fmt(worst_d)
            ),
            verdict: match (in_band(worst_w), in_band(worst_d)) {
                (true, true) => Verdict::Reproduced,
                (false, false) => Verdict::NotReproduced,
                _ => Verdict::Partly,
            },
            figure: "fig12b/".into(),
        });
        let (a45, a135) = (nearest(angles, 45.0), nearest(angles, 135.0));
        if angles[a45] == 45.0 && angles[a135] == 135.0 {
            let (w45, w135) = (
                at(a45).and_then(|p| p.b_w_ms),
                at(a135).and_then(|p| p.b_w_ms),
            );
            let (d45, d135) = (
                at(a45).and_then(|p| p.b_d_ms),
                at(a135).and_then(|p| p.b_d_ms),
            );
            let safer = |lo: Option<f64>, hi: Option<f64>| match (lo, hi) {
                (Some(a), Some(b)) => b > a,
                (Some(_), None) => true, // not reached at 135°
                _ => false,
            };
            let n = safer(w45, w135) as u8 + safer(d45, d135) as u8;
            f.push(Finding {
                id: "F6",
                paper: "running against the wind (135°) is safer than with it (45°)",
                xwind: format!(
                    "B_W {} vs {} m/s, B_D {} vs {} m/s (45° vs 135°)",
                    fmt(w45),
                    fmt(w135),
                    fmt(d45),
                    fmt(d135)
                ),
                verdict: match n {
                    2 => Verdict::Reproduced,
                    1 => Verdict::Partly,
                    _ => Verdict::NotReproduced,
                },
                figure: "fig12b/, fig10/".into(),
            });
        }
    }
    // §4.3 — wheel rise over V_T × U.
    if let Some(st) = &r.fig11 {
        let ax = &st.axes;
        let limit = st.results.get("wheel_rise").and_then(|c| match c.limit {
            Some(xwind_solver::outcome::Limit::Upper(l)) => Some(l),
            _ => None,
        });
        let mut firsts = Vec::new();
        for si in 0..ax.vehicle_speed_kmh.len() {
            let first = (0..ax.wind_speed_ms.len()).find(|&wi| {
                st.value("wheel_rise", si, 0, wi)
                    .zip(limit)
                    .is_some_and(|(v, l)| v > l)
            });
            firsts.push((
                ax.vehicle_speed_kmh[si],
                first.map(|wi| ax.wind_speed_ms[wi]),
            ));
        }
        let (verdict, text) = wheel_rise_verdict(&firsts, &ax.wind_speed_ms);
        f.push(Finding {
            id: "F7",
            paper: "Z_up exceeds its limit (28.272 mm) for U > 25 m/s at every vehicle speed",
            xwind: text,
            verdict,
            figure: "fig11/".into(),
        });
    }
    // §5 — boundaries vs vehicle speed.
    if let Some(b) = &r.fig12a {
        let bw: Vec<Option<f64>> = b.points.iter().map(|p| p.b_w_ms).collect();
        let bd: Vec<Option<f64>> = b.points.iter().map(|p| p.b_d_ms).collect();
        let falling = |v: &[Option<f64>]| {
            v.windows(2)
                .all(|w| matches!((w[0], w[1]), (Some(a), Some(b)) if b <= a + 0.5))
        };
        let n = falling(&bw) as u8 + falling(&bd) as u8;
        f.push(Finding {
            id: "F8",
            paper: "the critical wind speeds decrease as the vehicle speed increases",
            xwind: format!(
                "B_W {} m/s and B_D {} m/s from {} to {} km/h",
                bw.iter().map(|x| fmt(*x)).collect::<Vec<_>>().join(" → "),
                bd.iter().map(|x| fmt(*x)).collect::<Vec<_>>().join(" → "),
                b.grid.vehicle_speed_kmh.first().copied().unwrap_or(0.0),
                b.grid.vehicle_speed_kmh.last().copied().unwrap_or(0.0)
            ),
            verdict: match n {
                2 => Verdict::Reproduced,
                1 => Verdict::Partly,
                _ => Verdict::NotReproduced,
            },
            figure: "fig12a/".into(),
        });
    }
    let cmp_source = r.fig13.as_ref().or(r.fig12a.as_ref());
    if let Some(b) = cmp_source {
        let c = Comparison::from_boundaries(b);
        let ranked: Vec<&str> = c
            .rows
            .iter()
            .filter(|r| r.mean_u_cr_ms.is_some())
            .map(|r| r.criterion.as_str())
            .collect();
        let lowest = ranked.first().copied().unwrap_or("—");
        f.push(Finding {
            id: "F9",
            paper:
                "the ΔV/V (unloading) boundary is the lowest of all criteria (most conservative)",
            xwind: format!(
                "lowest mean U_cr over the {} grid: {lowest} (order: {})",
                b.name,
                ranked.join(", ")
            ),
            verdict: if lowest == "unloading" {
                Verdict::Reproduced
            } else if ranked.iter().take(2).any(|k| *k == "unloading") {
                Verdict::Partly
            } else {
                Verdict::NotReproduced
            },
            figure: format!("{}/compare.svg", b.name),
        });
        // Closest to B_D among the criteria with a value below derailment at every point.
        let closest = c
            .rows
            .iter()
            .filter(|r| {
                r.criterion != "derailment"
                    && r.points_with_value > 0
                    && r.surplus_mean_ms.is_some_and(|s| s >= 0.0)
            })
            .min_by(|a, b| {
                a.surplus_mean_ms
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.surplus_mean_ms.unwrap_or(f64::INFINITY))
            });
        let ycon = c.rows.iter().find(|r| r.criterion == "contact_position");
        f.push(Finding {
            id: "F10",
            paper: "the y_con (contact position) boundary is the closest to B_D",
            xwind: format!(
                "closest below B_D: {} (mean surplus {} m/s); contact_position: {} points with a value, {} not reached, {} above derailment",
                closest.map_or("—", |r| r.criterion.as_str()),
                fmt(closest.and_then(|r| r.surplus_mean_ms)),
                ycon.map_or(0, |r| r.points_with_value),
                ycon.map_or(0, |r| r.points_not_reached),
                ycon.map_or(0, |r| r.points_above_derailment)
            ),
            verdict: if closest.is_some_and(|r| r.criterion == "contact_position") { Verdict::Reproduced } else { Verdict::NotReproduced },
            figure: format!("{}/compare.svg", b.name),
        });
    }
    f
}

fn findings_markdown(f: &[Finding], quick: bool, estimate: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Findings of Xiao et al. (2014) and what xwind finds{}\n",
        if quick { " (quick, coarse grids)" } else { "" }
    );
    let _ = writeln!(
        s,
        "Written by `xwind reproduce{}`; numbers from the runs in this directory.\n",
        if quick { " --quick" } else { "" }
    );
    if estimate {
        let _ = writeln!(s, "> The aerodynamic coefficients are an **estimate** (ICE2 shape guess), not the paper's data: differences in absolute wind speeds are expected.\n");
    }
    let _ = writeln!(
        s,
        "| | paper | xwind | verdict | figure |\n|---|---|---|---|---|"
    );
    for x in f {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | `{}` |",
            x.id,
            x.paper,
            x.xwind,
            x.verdict.label(),
            x.figure
        );
    }
    s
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
    let model = Model::default_model();
    println!("§4.1 time histories (Figs. 6–9): 300 km/h, α_w = 90°, U = 12, 16, 20, 24 m/s");
    let mut runs = Vec::new();
    let hist_dir = out.join("fig6-9");
    for u in SECTION_41_WINDS {
        let sc = Scenario {
            vehicle_speed_kmh: 300.0,
            wind_speed_ms: u,
            attack_angle_deg: 90.0,
            wind_entry_s: 0.2,
            duration_s: 3.0,
        };
        let opt = Options {
            history_interval_s: Some(1e-3),
            ..Options::default()
        };
        let o = simulate(&model, &sc, &opt).map_err(|e| crate::BadInput(e.to_string()))?;
        let d = hist_dir.join(format!("u{u}"));
        std::fs::create_dir_all(&d)?;
        if let Some(h) = &o.history {
            write_history_csv(&d.join("history.csv"), h)?;
        }
        write_json(&d.join("summary.json"), &o.summary)?;
        println!(
            "  U = {u} m/s: max ΔV/V {:.3}, Z_up {:.2} mm, roll {:.2}°, lateral {:.1} mm, {}",
            o.summary.criteria["unloading"].value.unwrap_or(f64::NAN),
            o.summary.criteria["wheel_rise"].value.unwrap_or(f64::NAN),
            o.summary.peaks.carbody_roll_deg,
            o.summary.peaks.carbody_lateral_mm,
            if o.summary.derailment.derailed {
                "DERAILED"
            } else {
                "no derailment"
            }
        );
        runs.push((u, o.summary));
    }
    crate::plot_cmd::draw(&hist_dir)?;
    let mut results = Results {
        runs,
        fig10: None,
        fig11: None,
        fig12a: None,
        fig12b: None,
        fig13: None,
    };
    for (name, text) in SWEEPS {
        let mut file =
            SweepFile::from_json(text).map_err(|e| anyhow::anyhow!("built-in {name}.json: {e}"))?;
        if a.quick {
            quicken(&mut file);
        }
        let spec = SweepSpec::from_file(file, None)
            .map_err(|e| anyhow::anyhow!("built-in {name}.json: {e}"))?;
        println!("\n{}: {}", name, spec.description);
        let dir = out.join(name);
        let src = PathBuf::from(format!("sweeps/{name}.json (built in)"));
        let report =
            crate::sweep_cmd::run_spec(&spec, &src, &dir, a.jobs, a.fresh, false, a.quiet, true)?;
        match (name, report.output) {
            ("fig10", SweepOutput::Study(s)) => results.fig10 = Some(s),
            ("fig11", SweepOutput::Study(s)) => results.fig11 = Some(s),
            ("fig12a", SweepOutput::Boundaries(b)) => results.fig12a = Some(b),
            ("fig12b", SweepOutput::Boundaries(b)) => results.fig12b = Some(b),
            ("fig13", SweepOutput::Boundaries(b)) => {
                let c = Comparison::from_boundaries(&b);
                std::fs::write(dir.join("compare.md"), c.to_markdown())?;
                std::fs::write(dir.join("compare.json"), c.to_json() + "\n")?;
                // compare.svg is already drawn with the sweep's figures.
                results.fig13 = Some(b)
            }
            _ => {}
        }
    }
    let f = findings(&results);
    let md = findings_markdown(&f, a.quick, model.aero.estimate);
    std::fs::write(out.join("FINDINGS.md"), &md)?;
    write_json(&out.join("findings.json"), &f)?;
    println!("\n{md}");
    println!("wrote {}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wheel_rise_verdict_needs_a_grid_fine_enough_to_test_the_claim() {
        let fine = [25.0, 27.5, 30.0, 32.5];
        let (v, _) = wheel_rise_verdict(&[(200.0, Some(27.5)), (300.0, Some(25.0))], &fine);
        assert_eq!(v, Verdict::Reproduced);
        let (v, _) = wheel_rise_verdict(&[(200.0, Some(32.5)), (300.0, Some(27.5))], &fine);
        assert_eq!(v, Verdict::Partly);
        let (v, _) = wheel_rise_verdict(&[(200.0, None), (300.0, Some(27.5))], &fine);
        assert_eq!(v, Verdict::NotReproduced);
        // The quick grid (10, 25, 40 m/s) cannot tell 25 from 40 m/s.
        let (v, text) = wheel_rise_verdict(&[(200.0, Some(40.0))], &[10.0, 25.0, 40.0]);
        assert_eq!(v, Verdict::Partly);
        assert!(
            text.contains("cannot separate 25 m/s from 40 m/s"),
            "{text}"
        );
    }
}

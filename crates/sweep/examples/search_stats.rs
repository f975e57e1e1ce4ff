//! Simulations per grid point of the critical-speed search on the synthetic, physics-shaped
//! criteria ([`xwind_sweep::synthetic`]) over the Fig. 13 grid (9 speeds × 7 angles), all 11
//! criteria, U in [0, 60] m/s, tolerance 0.1 m/s; every converged bracket is checked against the
//! true root.
//!
//! `cargo run --release -p xwind-sweep --example search_stats [-- --verbose]`

use std::collections::BTreeMap;

use xwind_solver::CRITERIA;
use xwind_sweep::synthetic::SyntheticPhysics;
use xwind_sweep::{PointSearch, SearchConfig, SearchStatus, SecantVariable, Step};

fn main() {
    let verbose = std::env::args().any(|a| a == "--verbose");
    let suites = [
        ("reference", SyntheticPhysics::default()),
        (
            "weak x0.6",
            SyntheticPhysics {
                roll_scale: 0.6,
                side_scale: 0.6,
                ..Default::default()
            },
        ),
        (
            "strong x1.6",
            SyntheticPhysics {
                roll_scale: 1.6,
                side_scale: 1.6,
                ..Default::default()
            },
        ),
    ];
    for var in [SecantVariable::WindSquared, SecantVariable::Wind] {
        for (label, phys) in &suites {
            let cfg = SearchConfig {
                u_min_ms: 0.0,
                u_max_ms: 60.0,
                tolerance_ms: 0.1,
                criteria: CRITERIA.iter().map(|s| s.to_string()).collect(),
                secant_variable: var,
                warm_start: false,
            };
            let (mut runs, mut reached, mut worst) = (Vec::new(), 0usize, 0.0f64);
            let mut by_method: BTreeMap<String, usize> = BTreeMap::new();
            let mut derailment_runs = 0usize;
            for v in [
                200.0, 225.0, 250.0, 275.0, 300.0, 325.0, 350.0, 375.0, 400.0,
            ] {
                for a in [45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0] {
                    let mut s = PointSearch::new(cfg.clone());
                    while let Step::Run(u) = s.next() {
                        let p = s.proposal().expect("a step has a proposal");
                        *by_method.entry(format!("{:?}", p.method)).or_default() += 1;
                        derailment_runs += usize::from(p.criterion == "derailment");
                        s.observe(u, phys.record(v, a, u));
                    }
                    runs.push(s.runs());
                    let mut line = format!("V={v:>3} a={a:>3} runs={:>2}:", s.runs());
                    for (k, r) in s.results() {
                        let truth = phys.true_critical(&k, v, a, 0.0, 60.0);
                        match (r.status, truth) {
                            (SearchStatus::Converged, Some(t)) => {
                                reached += 1;
                                let (lo, hi) = (r.lo_ms.unwrap(), r.hi_ms.unwrap());
                                assert!(
                                    lo <= t && t <= hi + 1e-9 && hi - lo <= 0.1,
                                    "{k} at {v},{a}"
                                );
                                worst = worst.max(hi - t);
                                line += &format!(" {k}={:.2}", hi);
                            }
                            (SearchStatus::NotReached, None) => line += &format!(" {k}=-"),
                            (st, t) => panic!("{k} at {v},{a}: {st:?} vs truth {t:?}"),
                        }
                    }
                    if verbose {
                        println!("{line}");
                    }
                }
            }
            let n = runs.len() as f64;
            let mean = runs.iter().sum::<usize>() as f64 / n;
            let methods: Vec<String> = by_method
                .iter()
                .map(|(m, c)| format!("{m} {:.1}", *c as f64 / n))
                .collect();
            println!(
                "{var:?} {label:<11}: runs/point mean {mean:.2} max {} min {} | criteria reached/point {:.1} | per point: {}, of which for derailment {:.1} | worst U_cr − truth {worst:.3} m/s",
                runs.iter().max().unwrap(),
                runs.iter().min().unwrap(),
                reached as f64 / n,
                methods.join(", "),
                derailment_runs as f64 / n,
            );
        }
    }
}

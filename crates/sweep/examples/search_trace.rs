//! Trace of one search on the synthetic criteria: `cargo run --example search_trace -- 300 90`;
//! a third argument dv (km/h) warm-starts it from the true critical speeds at V ± dv.
use xwind_solver::CRITERIA;
use xwind_sweep::synthetic::SyntheticPhysics;
use xwind_sweep::{Hint, PointSearch, SearchConfig, Step};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (v, a) = (
        args.first().copied().unwrap_or(300.0),
        args.get(1).copied().unwrap_or(90.0),
    );
    let phys = SyntheticPhysics::default();
    let cfg = SearchConfig {
        u_min_ms: 0.0,
        u_max_ms: 60.0,
        tolerance_ms: 0.1,
        criteria: CRITERIA.iter().map(|s| s.to_string()).collect(),
        secant_variable: Default::default(),
        warm_start: false,
    };
    let hints: Vec<Option<Hint>> = match args.get(2) {
        None => Vec::new(),
        Some(&dv) => CRITERIA
            .iter()
            .map(|k| {
                let a0 = phys.true_critical(k, v - dv, a, 0.0, 60.0)?;
                let a1 = phys.true_critical(k, v + dv, a, 0.0, 60.0)?;
                Some(Hint {
                    wind_ms: 0.5 * (a0 + a1),
                    step_ms: 0.05f64.max(0.1 * (a1 - a0).abs()),
                })
            })
            .collect(),
    };
    let mut s = PointSearch::with_hints(cfg, hints);
    while let Step::Run(u) = s.next() {
        let p = s.proposal().unwrap();
        println!(
            "{:>2} U={u:>8.4} for {:<16} {:?} width {:?}",
            s.runs() + 1,
            p.criterion,
            p.method,
            p.width_ms
        );
        s.observe(u, phys.record(v, a, u));
    }
    for (k, r) in s.results() {
        println!(
            "{k:<16} {:?} U_cr={:?} [{:?}, {:?}] runs {}",
            r.status, r.u_cr_ms, r.lo_ms, r.hi_ms, r.runs
        );
    }
}

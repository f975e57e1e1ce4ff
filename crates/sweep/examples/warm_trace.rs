//! Warm start on the synthetic criteria over the fig13 grid, level by level as the executor does
//! it, with the trace of one point: `cargo run --release --example warm_trace -- 7`.
use xwind_solver::CRITERIA;
use xwind_sweep::synthetic::SyntheticPhysics;
use xwind_sweep::warm::Schedule;
use xwind_sweep::{grid, Hint, PointBoundaries, PointSearch, SearchConfig, Step, WindRange};

fn main() {
    let trace: usize = std::env::args()
        .nth(1)
        .map_or(7, |a| a.parse().expect("point index"));
    let speeds = [
        200.0, 225.0, 250.0, 275.0, 300.0, 325.0, 350.0, 375.0, 400.0,
    ];
    let angles = [45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0];
    let points = grid::grid_points(&speeds, &angles);
    let phys = SyntheticPhysics::default();
    let cfg = SearchConfig {
        u_min_ms: 0.0,
        u_max_ms: 60.0,
        tolerance_ms: 0.1,
        criteria: CRITERIA.iter().map(|s| s.to_string()).collect(),
        secant_variable: Default::default(),
        warm_start: true,
    };
    let range = WindRange {
        min: 0.0,
        max: 60.0,
        tolerance: 0.1,
        warm_start: true,
    };
    let schedule = Schedule::new(&speeds, &angles);
    let mut solved: Vec<Option<PointBoundaries>> = vec![None; points.len()];
    let mut used: Vec<Vec<Option<Hint>>> = vec![Vec::new(); points.len()];
    for (l, level) in schedule.levels().iter().enumerate() {
        for &i in level {
            used[i] = schedule.hints(&points[i], &cfg, &solved);
        }
        let mut total = 0;
        for &i in level {
            let p = &points[i];
            let mut s = PointSearch::with_hints(cfg.clone(), used[i].clone());
            while let Step::Run(u) = s.next() {
                if i == trace {
                    let pr = s.proposal().unwrap();
                    println!(
                        "{:>2} U={u:>8.4} for {:<16} {:?}",
                        s.runs() + 1,
                        pr.criterion,
                        pr.method
                    );
                }
                s.observe(u, phys.record(p.vehicle_speed_kmh, p.attack_angle_deg, u));
            }
            if i == trace {
                for ((k, r), h) in s.results().iter().zip(&used[i]) {
                    let truth =
                        phys.true_critical(k, p.vehicle_speed_kmh, p.attack_angle_deg, 0.0, 60.0);
                    println!(
                        "  {k:<16} {:?} U_cr={:?} runs {} hint {:?} true {:?}",
                        r.status,
                        r.u_cr_ms,
                        r.runs,
                        h.map(|h| (h.wind_ms, h.step_ms)),
                        truth
                    );
                }
            }
            total += s.runs();
            solved[i] = Some(PointBoundaries::from_search(p, &s, &range));
        }
        println!(
            "level {l}: {} points, {:.1} runs per point",
            level.len(),
            total as f64 / level.len() as f64
        );
    }
}

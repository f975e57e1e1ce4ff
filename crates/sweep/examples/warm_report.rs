//! How well the warm start predicted each point of a finished sweep: for every point of level
//! ≥ 1, the predicted U_cr and probe step per criterion beside the result, and the runs.
//! `cargo run --release --example warm_report -- results/fig13 [point|-] [u]` (`u`: interpolate the
//! critical speeds themselves instead of the default model's overturning moment).
use xwind_sweep::Schedule;
use xwind_sweep::{Boundaries, SearchConfig};

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().expect("results folder"));
    let only: Option<usize> = args
        .next()
        .filter(|a| a != "-")
        .map(|a| a.parse().expect("point index"));
    let plain = args.next().is_some_and(|a| a == "u");
    let overturning = xwind_solver::SteadyOverturning::new(&xwind_solver::Model::default_model());
    let index: Option<&dyn xwind_sweep::LoadIndex> = (!plain).then_some(&overturning);
    let b = Boundaries::read(&dir.join("boundaries.json")).expect("boundaries.json");
    let g = &b.grid;
    let schedule = Schedule::new(&g.vehicle_speed_kmh, &g.attack_angle_deg);
    let cfg = SearchConfig {
        u_min_ms: b.wind_speed_ms.min,
        u_max_ms: b.wind_speed_ms.max,
        tolerance_ms: b.wind_speed_ms.tolerance,
        criteria: b.criteria.clone(),
        secant_variable: b.secant_variable,
        warm_start: true,
    };
    let solved: Vec<Option<_>> = b.points.iter().map(|p| Some(&p.criteria)).collect();
    let points = xwind_sweep::grid::grid_points(&g.vehicle_speed_kmh, &g.attack_angle_deg);
    let mut per_level = vec![(0usize, 0usize); schedule.levels().len()];
    let mut errors: Vec<f64> = Vec::new();
    for p in &points {
        let level = schedule.level(p.index);
        per_level[level].0 += 1;
        per_level[level].1 += b.points[p.index].runs;
        let hints = schedule.hints(p, &cfg, &solved, index);
        let show = only.is_none_or(|i| i == p.index);
        if show {
            println!(
                "point {} ({} km/h, {}°) level {level}: {} runs",
                p.index, p.vehicle_speed_kmh, p.attack_angle_deg, b.points[p.index].runs
            );
        }
        for (key, h) in cfg.criteria.iter().zip(hints) {
            let c = &b.points[p.index].criteria[key];
            let mid = c.lo_ms.zip(c.hi_ms).map(|(l, h)| 0.5 * (l + h));
            if let (Some(h), Some(m)) = (h, mid.filter(|_| c.u_cr_ms.is_some())) {
                errors.push((h.wind_ms - m).abs() / h.step_ms);
            }
            if show && only.is_some() {
                println!(
                    "  {key:<16} hint {:<24} result {:?} {:?} (runs {})",
                    h.map_or("-".into(), |h| format!(
                        "{:.3} ± {:.3}",
                        h.wind_ms, h.step_ms
                    )),
                    c.status,
                    mid.map(|m| (m * 1000.0).round() / 1000.0),
                    c.runs
                );
            }
        }
    }
    for (l, (n, runs)) in per_level.iter().enumerate() {
        println!(
            "level {l}: {n} points, {:.1} runs per point",
            *runs as f64 / *n as f64
        );
    }
    errors.sort_by(f64::total_cmp);
    let q = |f: f64| errors[((errors.len() - 1) as f64 * f) as usize];
    println!(
        "|prediction − result| / step over {} predictions: median {:.2}, 90 % {:.2}, max {:.2}",
        errors.len(),
        q(0.5),
        q(0.9),
        q(1.0)
    );
}

//! `xwind sweep --check FILE`: validate a sweep file as `xwind sweep` does (the file, the model,
//! every grid speed against the model's stability limit) and estimate its cost without running
//! it or touching its results folder.

use std::path::Path;

use xwind_solver::TrackKind;
use xwind_sweep::SweepSpec;

/// Simulations per grid point of a search, as measured (`sweeps/fig13.json` 19.4,
/// `sweeps/fig12a.json` 22.3, `sweeps/quick.json` 19.8; README, Performance).
pub const RUNS_PER_POINT: (f64, f64) = (19.0, 23.0);

/// Wall time of one default run (3.2 s simulated at Δt = 1e-4 s) on one thread of the 2-core
/// development machine, s: ballasted track 0.45 s, rigid 0.22 s (`xwind bench`; README).
fn seconds_per_run(spec: &SweepSpec, below: &[(f64, f64)]) -> f64 {
    let base = match spec.model.track.kind {
        TrackKind::Ballasted => 0.45,
        TrackKind::Rigid => 0.22,
    };
    let sim = &spec.simulation;
    // Steps per run, averaged over the grid speeds (they differ only for "auto" below the
    // stability limit).
    let speeds = &spec.grid.vehicle_speed_kmh;
    let dt = sim.dt_s.seconds(&spec.model, sim.integrator);
    let steps_per_s: f64 = speeds
        .iter()
        .map(|v| 1.0 / below.iter().find(|(b, _)| b == v).map_or(dt, |&(_, d)| d))
        .sum::<f64>()
        / speeds.len().max(1) as f64;
    base * (sim.wind_entry_s + sim.duration_s) / 3.2 * (1e-4 * steps_per_s)
}

/// What `"dt_s": "auto"` takes, in words: the evaluation's step, and the speeds whose stability
/// limit is below it with their steps (`below`, [`SweepSpec::steps_below_limit`]).
fn auto_step_words(below: &[(f64, f64)]) -> String {
    if below.is_empty() {
        return String::from(" (auto: the step of the evaluation)");
    }
    let list: Vec<String> = below
        .iter()
        .map(|(v, dt)| format!("{dt:.4e} s at {v} km/h"))
        .collect();
    format!(
        " (auto: the step of the evaluation; below the stability limit {})",
        list.join(", ")
    )
}

/// A duration in words: `45 s`, `3.8 min`, `1.6 h`.
fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// Print what the sweep would do.
pub fn report(spec: &SweepSpec, file: &Path, jobs: usize) {
    let points = spec.points().len();
    let (ns, na) = (
        spec.grid.vehicle_speed_kmh.len(),
        spec.grid.attack_angle_deg.len(),
    );
    let threads = if jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        jobs
    };
    // Points are what the threads share: fewer points than threads leave threads idle (a point's
    // runs follow one another).
    let parallel = threads.min(points.max(1)) as f64;
    outln!("{}: valid ({})", file.display(), spec.name);
    if spec.method == xwind_sweep::SweepMethod::QuasiStatic {
        outln!(
            "  grid: {ns} vehicle speed(s) × {na} attack angle(s) = {points} grid points, quasi-static method (EN 14067-6): no runs, about 25 ms per point"
        );
        outln!("  nothing was run; the results folder was not touched");
        return;
    }
    // Each speed below the limit builds the model once to find its step: worked out once here.
    let below = spec.steps_below_limit();
    let per_run = seconds_per_run(spec, &below);
    outln!(
        "  grid: {ns} vehicle speed(s) × {na} attack angle(s) = {points} grid points, {} track, Δt = {} s{}, {} s simulated per run",
        match spec.model.track.kind {
            TrackKind::Ballasted => "ballasted",
            TrackKind::Rigid => "rigid",
        },
        spec.simulation
            .dt_s
            .seconds(&spec.model, spec.simulation.integrator),
        match spec.simulation.dt_s {
            xwind_sweep::TimeStep::Auto(_) => auto_step_words(&below),
            xwind_sweep::TimeStep::Seconds(_) => String::new(),
        },
        spec.simulation.wind_entry_s + spec.simulation.duration_s
    );
    // A sweep over alignments runs the grid once per alignment, one after the other.
    let sweeps = spec.alignments.len().max(1);
    if sweeps > 1 {
        outln!(
            "  alignments: {sweeps} (one sweep of the grid each, into alignments/<label>/: {})",
            spec.alignments
                .iter()
                .map(xwind_sweep::alignment_label)
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let points = points * sweeps;
    match spec.simulations_total() {
        Some(n) => {
            outln!("  runs: {n} (a parameter study: every grid point at every listed wind)");
            outln!(
                "  time: about {} on {threads} thread(s) ({per_run:.2} s per run per thread)",
                duration(n as f64 * per_run / parallel)
            );
        }
        None => {
            let (lo, hi) = RUNS_PER_POINT;
            let (rlo, rhi) = (lo * points as f64, hi * points as f64);
            outln!(
                "  runs: about {rlo:.0} – {rhi:.0} (a search: {lo:.0} – {hi:.0} per grid point as measured; it depends on what it finds)"
            );
            outln!(
                "  time: about {} – {} on {threads} thread(s) ({per_run:.2} s per run per thread; runs stopped early cost less)",
                duration(rlo * per_run / parallel),
                duration(rhi * per_run / parallel)
            );
        }
    }
    outln!("  nothing was run; the results folder was not touched");
}

//! SPEC §9: no allocation in the time-step loop. Its own test binary: the counting allocator is
//! the binary's global one, and its counts are process-wide, so no other test may run beside it.
//!
//! The check: the heap blocks allocated by a whole run (set-up, static solve, summary) do not
//! depend on how long it runs (after a first run of the case, which also fills what is built once
//! per process). A run 0.25 s longer takes 2500 more steps at 1e-4 s; one allocation per step or
//! per contact scan would add thousands of blocks, one per output sample or criterion update tens.
//! Measured with the built-in model at 300 km/h, 90°, 20 m/s: the same block count for 0.05 s and
//! 0.30 s after the wind entry on every case below. The strip normal law allocated its list of
//! segments at every contact evaluation until that list became a per-thread work buffer. A run to
//! 35 m/s adds two blocks between 0.8 and 1.6 s (event records, not the loop; not a case here).

use xwind_solver::{
    simulate, ChineseHat, CriteriaFilterKind, Integrator, Model, Options, Scenario, TrackKind,
    WindScenario,
};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Heap blocks allocated by one run of `duration_s` after the wind entry.
fn blocks(model: &Model, options: &Options, duration_s: f64) -> u64 {
    let sc = Scenario {
        duration_s,
        ..Scenario::default()
    };
    let before = dhat::HeapStats::get().total_blocks;
    let out = simulate(model, &sc, options).expect("valid case");
    let after = dhat::HeapStats::get().total_blocks;
    assert!(out.summary.run.steps > 0);
    drop(out);
    after - before
}

#[test]
fn the_time_step_loop_does_not_allocate() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let ballasted = Model::default_model();
    let rigid = ballasted.clone().with_track(TrackKind::Rigid);
    let mut filtered = rigid.clone();
    filtered.criteria.filter.kind = CriteriaFilterKind::En14363;
    let mut gust = rigid.clone();
    gust.wind = WindScenario::ChineseHat(ChineseHat {
        gust_at_s: 0.25,
        mean_ramp_s: 0.1,
        ..ChineseHat::default()
    });
    let mut strip = ballasted.clone();
    strip.contact.normal_law = xwind_solver::model::NormalLaw::Strip;
    let mut turbulent = rigid.clone();
    turbulent.wind = WindScenario::Turbulent(xwind_solver::Turbulent::default());
    let zhai = Options::default();
    let newmark = Options {
        integrator: Integrator::NewmarkTrack,
        dt_s: 5e-5,
        ..Options::default()
    };
    let cases = [
        ("ballasted, zhai", &ballasted, &zhai),
        ("rigid, zhai", &rigid, &zhai),
        ("rigid, filtered criteria", &filtered, &zhai),
        ("rigid, chinese hat gust", &gust, &zhai),
        ("rigid, turbulent wind", &turbulent, &zhai),
        ("ballasted, newmark-track", &ballasted, &newmark),
        ("ballasted, strip normal law", &strip, &zhai),
    ];
    for (name, model, options) in cases {
        // A first run fills what is built once per process (embedded tables), then the two.
        blocks(model, options, 0.01);
        let short = blocks(model, options, 0.05);
        let long = blocks(model, options, 0.30);
        assert_eq!(
            long, short,
            "{name}: {short} heap blocks in a run of 0.05 s, {long} in one of 0.30 s"
        );
    }
}

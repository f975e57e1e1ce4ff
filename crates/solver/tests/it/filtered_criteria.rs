//! The filtered evaluation of the criteria (`criteria.filter: en14363`, issue 21 part 3): its
//! values converge with the time step where the paper's raw per-step peaks do not.
//!
//! Reference: the same run at Δt = 5e-5 s (SPEC §3.5's reference step). Tolerance: SPEC §3.5's
//! rule, every criterion within 1 % of the reference (an absolute floor of 1e-6 for values that
//! are 0, the L/V durations of runs that never reach L/V 0.8); a band criterion on both ends.
//! The raw criteria of the same runs are asserted to miss it somewhere: that is what the filter
//! buys (the raw peaks hold the kHz content of the wheel on its Hertz spring, which a larger
//! step does not resolve). They are not pinned to numbers: the contact code may change them.

use std::collections::BTreeMap;

use xwind_solver::outcome::Summary;
use xwind_solver::{
    simulate, step_for_evaluation, CriteriaFilter, CriterionResult, Integrator, Model, Options,
    Scenario, TrackKind, RIGID_FILTERED_STEP_S,
};

fn model(track: TrackKind) -> Model {
    let mut m = Model::default_model().with_track(track);
    m.criteria.filter = CriteriaFilter::en14363();
    m
}

fn run(model: &Model, wind_ms: f64, duration_s: f64, dt_s: f64) -> Summary {
    run_at(model, 300.0, 90.0, wind_ms, duration_s, dt_s)
}

fn run_at(
    model: &Model,
    speed_kmh: f64,
    angle_deg: f64,
    wind_ms: f64,
    duration_s: f64,
    dt_s: f64,
) -> Summary {
    let sc = Scenario {
        vehicle_speed_kmh: speed_kmh,
        wind_speed_ms: wind_ms,
        attack_angle_deg: angle_deg,
        wind_entry_s: 0.2,
        duration_s,
    };
    let opt = Options {
        dt_s,
        ..Options::default()
    };
    simulate(model, &sc, &opt).expect("valid run").summary
}

/// Every value of a criteria map (a band gives its two ends), by name.
fn values(m: &BTreeMap<String, CriterionResult>) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for (k, c) in m {
        if k == "derailment" {
            continue;
        }
        match (c.value, c.min, c.max) {
            (_, Some(lo), Some(hi)) => {
                out.push((format!("{k}.min"), lo));
                out.push((format!("{k}.max"), hi));
            }
            (Some(v), _, _) => out.push((k.clone(), v)),
            _ => {}
        }
    }
    out
}

/// The relative change of each value from `reference` (1e-6 floor for zeros).
fn changes(
    reference: &BTreeMap<String, CriterionResult>,
    other: &BTreeMap<String, CriterionResult>,
) -> Vec<(String, f64)> {
    let other = values(other);
    values(reference)
        .into_iter()
        .map(|(k, r)| {
            let v = other
                .iter()
                .find(|(n, _)| *n == k)
                .map_or(f64::NAN, |(_, v)| *v);
            let change = if r == 0.0 {
                if v.abs() <= 1e-6 {
                    0.0
                } else {
                    f64::INFINITY
                }
            } else {
                (v - r) / r.abs()
            };
            (k, change)
        })
        .collect()
}

fn worst(c: &[(String, f64)]) -> (String, f64) {
    c.iter()
        .map(|(k, v)| (k.clone(), if v.is_nan() { f64::INFINITY } else { v.abs() }))
        .fold((String::new(), 0.0), |a, b| if b.1 > a.1 { b } else { a })
}

#[test]
fn filtered_criteria_on_the_rigid_track_are_within_one_percent_at_ten_times_the_step() {
    // Below lift (24 m/s: ΔV/V 0.78) and with the windward wheels lifted 70 mm and landed again
    // (35 m/s), 300 km/h, 90°, rigid track: Δt = 5e-4 s against 5e-5 s.
    let m = model(TrackKind::Rigid);
    let mut raw_misses = Vec::new();
    for (wind, duration) in [(24.0, 1.5), (35.0, 3.0)] {
        let reference = run(&m, wind, duration, 5e-5);
        // The step `--dt-s auto` takes for this evaluation (tied to it here).
        let coarse = run(&m, wind, duration, RIGID_FILTERED_STEP_S);
        let filtered = changes(&reference.criteria, &coarse.criteria);
        assert_eq!(filtered.len(), 12, "{wind} m/s: every criterion compared");
        let (key, w) = worst(&filtered);
        assert!(
            w < 0.01,
            "{wind} m/s: filtered {key} changes by {:.3} % at 5e-4 s: {filtered:?}",
            100.0 * w
        );
        let raw = changes(
            reference
                .criteria_raw
                .as_ref()
                .expect("raw beside filtered"),
            coarse.criteria_raw.as_ref().expect("raw beside filtered"),
        );
        let (key, w) = worst(&raw);
        raw_misses.push((wind, key, w));
    }
    // The paper's raw evaluation of the same runs is not accurate at this step.
    for (wind, key, w) in &raw_misses {
        assert!(
            *w > 0.01,
            "{wind} m/s: raw criteria within {:.3} % ({key}) at 5e-4 s: the filter buys nothing here",
            100.0 * w
        );
    }
}

#[test]
fn filtered_lv_family_converges_with_the_step_after_a_landing() {
    // Issue 17 part 2's cases. 300 km/h, 90°, 35 m/s on both tracks: the windward wheels rise
    // 70 mm and land again. 350 km/h, 75°, 28 m/s on the rigid track: the leeward wheelset
    // chatters against its flange root. The raw L/V peaks change by tens of per cent between
    // 1e-4, 5e-5 and 2.5e-5 s (they are ill-conditioned: README Limitations); the filtered ones
    // must stay within SPEC §3.5's 2 % after a landing, and monotone or within 0.1 %. About 15 s.
    let cases = [
        (TrackKind::Rigid, 300.0, 90.0, 35.0),
        (TrackKind::Ballasted, 300.0, 90.0, 35.0),
        (TrackKind::Rigid, 350.0, 75.0, 28.0),
    ];
    for (track, speed, angle, wind) in cases {
        let m = model(track);
        let runs: Vec<Summary> = [1e-4, 5e-5, 2.5e-5]
            .iter()
            .map(|&dt| run_at(&m, speed, angle, wind, 3.0, dt))
            .collect();
        let rise = runs[2].criteria["wheel_rise"].value.unwrap();
        assert!(
            rise > if wind > 30.0 { 28.0 } else { 5.0 },
            "{track:?} {wind} m/s: lifted {rise} mm"
        );
        let track = format!("{track:?} {speed}/{angle}/{wind}");
        for key in ["nadal", "axle_sum", "bogie_side", "prudhomme", "unloading"] {
            let v: Vec<f64> = runs
                .iter()
                .map(|s| s.criteria[key].value.unwrap())
                .collect();
            let (d1, d2) = ((v[1] - v[0]) / v[1], (v[2] - v[1]) / v[2]);
            eprintln!(
                "{track:?} {key}: {:.5} {:.5} {:.5} ({:+.3} %, {:+.3} %)",
                v[0],
                v[1],
                v[2],
                100.0 * d1,
                100.0 * d2
            );
            assert!(d1.abs() < 0.02 && d2.abs() < 0.02, "{track:?} {key}: {v:?}");
            assert!(
                d1 * d2 >= 0.0 || d1.abs().max(d2.abs()) < 1e-3,
                "{track:?} {key}: not monotone {v:?}"
            );
        }
        let n: Vec<f64> = runs
            .iter()
            .map(|s| s.peaks.max_normal_force_filtered_n.unwrap())
            .collect();
        eprintln!("{track:?} max normal force filtered, N: {n:?}");
        assert!(
            ((n[2] - n[1]) / n[2]).abs() < 0.02,
            "{track:?} filtered max normal force: {n:?}"
        );
    }
}

#[test]
fn the_raw_criteria_of_a_filtered_run_are_those_of_the_unfiltered_run() {
    // The filter changes what is judged, not the run: the raw set beside the filtered one sees
    // the same samples as the paper's evaluation, so it must equal it bit for bit.
    let filtered = run(&model(TrackKind::Rigid), 24.0, 1.0, 5e-4);
    let plain = run(
        &Model::default_model().with_track(TrackKind::Rigid),
        24.0,
        1.0,
        5e-4,
    );
    assert!(plain.criteria_raw.is_none() && plain.criteria_filter.is_none());
    let mut raw = filtered.criteria_raw.clone().unwrap();
    raw.insert("derailment".into(), filtered.criteria["derailment"].clone());
    assert_eq!(raw, plain.criteria);
    assert_eq!(
        filtered.peaks.max_normal_force_n,
        plain.peaks.max_normal_force_n
    );
    // The filtered values carry the flag, and a 20 Hz low-pass lowers the peaks it smooths.
    let note = &filtered.criteria_filter.as_ref().unwrap().note;
    assert!(note.contains("RECALLED"), "{note}");
    for key in ["nadal", "unloading", "overturning"] {
        let (f, r) = (&filtered.criteria[key], &plain.criteria[key]);
        assert!(
            f.note.as_deref().unwrap_or("").contains("RECALLED"),
            "{key}"
        );
        assert!(f.value.unwrap() < r.value.unwrap(), "{key}: {f:?} vs {r:?}");
    }
    assert_eq!(
        filtered.criteria["wheel_rise"],
        plain.criteria["wheel_rise"]
    );
}

#[test]
fn the_step_from_the_evaluation_is_the_validated_one_and_respects_the_stability_limit() {
    // `--dt-s auto` (issue 21 part 3): 5e-4 s only on the rigid track with the filtered
    // evaluation (validated above); the default 1e-4 s for the raw evaluation and the ballasted
    // track; and below the stability limit wherever the limit is lower (60 km/h on the ballasted
    // track: 1e-4/3 s, the default step's own rule; the staggered Newmark step at 300 km/h).
    let at = |kmh: f64| Scenario {
        vehicle_speed_kmh: kmh,
        ..Scenario::default()
    };
    let step = |m: &Model, kmh: f64, i: Integrator| step_for_evaluation(m, &at(kmh), i).unwrap();
    let raw = |t: TrackKind| Model::default_model().with_track(t);
    for kmh in [200.0, 300.0, 400.0] {
        assert_eq!(
            step(&model(TrackKind::Rigid), kmh, Integrator::Zhai),
            RIGID_FILTERED_STEP_S
        );
        assert_eq!(step(&raw(TrackKind::Rigid), kmh, Integrator::Zhai), 1e-4);
        assert_eq!(
            step(&model(TrackKind::Ballasted), kmh, Integrator::Zhai),
            1e-4
        );
    }
    let low = step(&raw(TrackKind::Ballasted), 60.0, Integrator::Zhai);
    assert!((low - 1e-4 / 3.0).abs() < 1e-15, "{low}");
    // `newmark-track`: its limit (the vehicle's, ≈ 8.8e-4 s) allows the default step, which
    // `auto` keeps (no accuracy table accepts a larger one yet).
    let implicit = step(&raw(TrackKind::Ballasted), 300.0, Integrator::NewmarkTrack);
    let limit = xwind_solver::stability_limit_for(
        &raw(TrackKind::Ballasted),
        &at(300.0),
        Integrator::NewmarkTrack,
    )
    .unwrap();
    assert!(implicit == 1e-4 && limit > 5e-4, "{implicit} vs {limit}");
}

//! The real adapter around `xwind_solver::simulate`, with the solver function stubbed: scenario
//! building, outcome mapping (diverged → no numbers, non-finite margins dropped), error passing.

use serde_json::json;
use xwind_solver::{CriteriaSet, InputError, Model, Options, Outcome, Scenario, StopWhen};
use xwind_sweep::{GridPoint, RunRecord, SimulationSection, Simulator, SolverSimulator, TimeStep};

fn outcome(status: serde_json::Value, margin: f64, exceeded: bool) -> Outcome {
    let crit = |m: f64, e: bool| {
        json!({ "value": m + 1.0, "limit": 0.8, "unit": "-", "exceeded": e, "at_s": 1.0,
                "where": "w1 L", "first_exceeded_s": null, "margin": m })
    };
    serde_json::from_value(json!({
        "summary": {
            "scenario": { "vehicle_speed_kmh": 300.0, "wind_speed_ms": 20.0, "attack_angle_deg": 90.0,
                          "wind_entry_s": 0.2, "duration_s": 3.0 },
            "track": "rigid",
            "outcome": status,
            "static": { "wheel_load_n": [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0], "weight_share_n": 1.0 },
            "criteria": { "unloading": crit(margin, exceeded), "nadal": crit(-0.5, false) },
            "derailment": { "derailed": false, "mode": null, "at_s": null, "wheel": null },
            "peaks": { "carbody_roll_deg": 0.0, "carbody_lateral_mm": 0.0, "max_normal_force_n": 0.0 },
            "run": { "steps": 1, "simulated_s": 3.2, "wall_s": 0.1, "real_time_factor": 32.0 },
            "aero": { "name": "ice2-estimate", "estimate": true, "note": "" }
        },
        "history": null
    }))
    .expect("outcome JSON matches the solver's types")
}

fn stub(_m: &Model, sc: &Scenario, opt: &Options, stop: StopWhen) -> Result<Outcome, InputError> {
    assert_eq!(opt.history_interval_s, None, "sweeps keep no histories");
    assert!(opt.stop_at_derailment);
    assert_eq!(opt.dt_s, 5e-5);
    assert_eq!((sc.vehicle_speed_kmh, sc.attack_angle_deg), (325.0, 75.0));
    assert_eq!((sc.wind_entry_s, sc.duration_s), (0.3, 2.5));
    match sc.wind_speed_ms {
        w if w > 50.0 => Ok(outcome(
            json!({ "status": "diverged", "at_s": 1.5, "reason": "NaN" }),
            9.0,
            true,
        )),
        w if w > 40.0 => Err(InputError::new("dt_s", "beyond the stability limit")),
        // Told to stop once `unloading` is exceeded: the solver's stopped outcome.
        w if w == 30.0 && stop.exceeded == CriteriaSet::of(["unloading"]).unwrap() => Ok(outcome(
            json!({ "status": "stopped", "at_s": 0.9 }),
            0.05,
            true,
        )),
        w => Ok(outcome(
            json!({ "status": "completed" }),
            w / 20.0 - 1.0,
            w > 20.0,
        )),
    }
}

fn point() -> GridPoint {
    GridPoint {
        index: 3,
        speed_index: 1,
        angle_index: 1,
        vehicle_speed_kmh: 325.0,
        attack_angle_deg: 75.0,
    }
}

fn sim() -> SolverSimulator {
    let section = SimulationSection {
        duration_s: 2.5,
        dt_s: TimeStep::Seconds(5e-5),
        wind_entry_s: 0.3,
        settled_stop: false,
        integrator: xwind_solver::Integrator::Zhai,
    };
    SolverSimulator::new(Model::default_model(), section, stub)
}

#[test]
fn a_stopped_run_keeps_only_the_criteria_exceeded_by_the_stop() {
    // The criteria not exceeded when a run stopped early were not watched to its end: the record
    // leaves them out (the search then learns nothing about them from this run).
    let stop = StopWhen {
        exceeded: CriteriaSet::of(["unloading"]).unwrap(),
    };
    let rec = sim().run(&point(), 30.0, stop).unwrap();
    assert!(rec.is_stopped());
    assert_eq!(rec.status_word(), "stopped");
    let u = rec.criterion("unloading").unwrap();
    assert!(u.exceeded);
    assert_eq!(u.margin, Some(0.05), "the margin up to the stop is kept");
    assert!(rec.criterion("nadal").is_none());
    assert!(rec.criterion("derailment").is_none());
    // The same wind without a stop is a complete record with every criterion.
    let full = sim().run(&point(), 30.0, StopWhen::NEVER).unwrap();
    assert!(!full.is_stopped() && full.criterion("nadal").is_some());
}

#[test]
fn builds_the_scenario_and_maps_the_outcome() {
    let rec = sim().run(&point(), 25.0, StopWhen::NEVER).unwrap();
    let u = rec.criterion("unloading").unwrap();
    assert!(u.exceeded);
    assert_eq!(u.margin, Some(0.25));
    assert_eq!(u.value, Some(1.25));
    assert!(!rec.criterion("nadal").unwrap().exceeded);
    // No derailment entry in the summary: derived from the status.
    let d = rec.criterion("derailment").unwrap();
    assert_eq!((d.exceeded, d.margin), (false, Some(-1.0)));
    // Limits are kept for reporting (study.json); the yes/no derailment has none.
    assert_eq!(u.limit, Some(xwind_solver::outcome::Limit::Upper(0.8)));
    assert_eq!(d.limit, None);
    assert_eq!(rec.status_word(), "completed");
}

#[test]
fn a_diverged_run_carries_no_numbers() {
    let rec = sim().run(&point(), 55.0, StopWhen::NEVER).unwrap();
    assert!(rec.is_diverged());
    assert!(rec.criteria.is_empty());
    assert!(rec.criterion("unloading").is_none());
    let text = serde_json::to_string(&rec).unwrap();
    assert!(
        text.contains("\"status\":\"diverged\"") && text.contains("\"criteria\":{}"),
        "{text}"
    );
}

#[test]
fn input_errors_are_passed_on() {
    let e = sim().run(&point(), 45.0, StopWhen::NEVER).unwrap_err();
    assert_eq!(e.key, "dt_s");
}

#[test]
fn non_finite_margins_are_dropped() {
    let mut o = outcome(json!({ "status": "completed" }), 0.0, false);
    o.summary.criteria.get_mut("unloading").unwrap().margin = Some(f64::NAN);
    o.summary.criteria.get_mut("nadal").unwrap().value = Some(f64::INFINITY);
    let rec = RunRecord::from_outcome(&o);
    assert_eq!(rec.criterion("unloading").unwrap().margin, None);
    assert_eq!(rec.criterion("nadal").unwrap().value, None);
}

#[test]
fn the_shared_prelude_gives_the_records_of_runs_from_scratch() {
    // The real solver, short runs on the rigid track: the second and third winds continue from the
    // prelude the first built; every record equals the one of a run from scratch.
    let model = Model::default_model().with_track(xwind_solver::TrackKind::Rigid);
    let section = SimulationSection {
        duration_s: 0.6,
        dt_s: TimeStep::Seconds(1e-4),
        wind_entry_s: 0.1,
        settled_stop: false,
        integrator: xwind_solver::Integrator::Zhai,
    };
    let shared = SolverSimulator::solver(model.clone(), section.clone());
    let scratch = SolverSimulator::new(model, section, xwind_solver::simulate_until);
    assert!(shared.share_prelude && !scratch.share_prelude);
    let unloading = StopWhen {
        exceeded: CriteriaSet::of(["unloading"]).unwrap(),
    };
    // (At 50 m/s the vehicle is past the point of no return before any wheel unloads by 0.8:
    // the moment exceeds its static capacity; the early stop is tried at 35 m/s.)
    for (wind, stop) in [
        (20.0, StopWhen::NEVER),
        (28.0, StopWhen::NEVER),
        (35.0, unloading),
    ] {
        let a = shared.run(&point(), wind, stop).unwrap();
        let b = scratch.run(&point(), wind, stop).unwrap();
        assert_eq!(
            a.is_stopped(),
            stop != StopWhen::NEVER,
            "U = {wind}: {:?}",
            a.outcome
        );
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap(),
            "U = {wind}"
        );
    }
}

/// A solver stand-in that reports the step it was given (as an input error, the one thing a
/// [`SimulateFn`](xwind_sweep::SimulateFn) can hand back without an outcome).
fn report_step(
    _m: &Model,
    _sc: &Scenario,
    opt: &Options,
    _stop: StopWhen,
) -> Result<Outcome, InputError> {
    Err(InputError::new("step", format!("{:e}", opt.dt_s)))
}

#[test]
fn auto_takes_a_smaller_step_only_at_speeds_whose_stability_limit_is_below_it() {
    // `"dt_s": "auto"` on the ballasted track: the default 1e-4 s where the explicit limit allows
    // it; at 60 km/h the creep damping on the rail puts the limit below 1e-4 s, and the runs there
    // take the largest 1e-4/n below it (as `xwind simulate --dt-s auto` does), not a refusal.
    let model = Model::default_model();
    let section = SimulationSection {
        duration_s: 0.1,
        dt_s: TimeStep::Auto(xwind_sweep::AutoStep::Auto),
        wind_entry_s: 0.1,
        settled_stop: false,
        integrator: xwind_solver::Integrator::Zhai,
    };
    let sim = SolverSimulator::new(model.clone(), section, report_step);
    let step_at = |v: f64| {
        let p = GridPoint {
            vehicle_speed_kmh: v,
            ..point()
        };
        let e = sim.run(&p, 20.0, StopWhen::NEVER).unwrap_err();
        assert_eq!(e.key, "step");
        e.message.parse::<f64>().unwrap()
    };
    let limit = |v: f64| {
        let sc = Scenario {
            vehicle_speed_kmh: v,
            ..Scenario::default()
        };
        xwind_solver::stability_limit_s(&model, &sc).unwrap()
    };
    assert!(limit(300.0) >= 1e-4);
    assert_eq!(step_at(300.0), 1e-4);
    let l60 = limit(60.0);
    assert!(l60 < 1e-4, "the case needs a limit below 1e-4 s: {l60:e}");
    let n = (1e-4 / l60).ceil();
    let dt = step_at(60.0);
    assert!((dt - 1e-4 / n).abs() <= 1e-18, "{dt:e} against 1e-4/{n}");
    assert!(
        dt <= l60 && 1e-4 / (n - 1.0) > l60,
        "largest 1e-4/n below {l60:e}"
    );
    // Asked again (the cache), the same.
    assert_eq!(step_at(60.0), dt);
}

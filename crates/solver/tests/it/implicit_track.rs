//! The `newmark-track` integrator (issue 21 part 2, stages 1 and 3: the track on Newmark's average
//! acceleration method at physical masses, the contact implicit in the rail) against the paper's
//! explicit reference, its contact equation, its stability limit and its option handling.
//!
//! Reference: Zhai's method at Δt = 5e-5 s (SPEC §3.5). Tolerance: SPEC §3.5's time-step rule,
//! every criterion within 1 % (absolute floor 1e-4 for values near zero). Measured (0.5 s after
//! the entry, 300 km/h, 20 m/s; stage 1): Nadal 0.2460 against 0.2463, unloading 0.39010 against
//! 0.39021.

use xwind_solver::outcome::{Outcome, Summary};
use xwind_solver::{
    simulate, stability_limit_for, stability_limit_s, Integrator, Model, Options, Scenario,
};

fn scenario() -> Scenario {
    Scenario {
        vehicle_speed_kmh: 300.0,
        wind_speed_ms: 20.0,
        attack_angle_deg: 90.0,
        wind_entry_s: 0.2,
        duration_s: 0.3,
    }
}

fn outcome(integrator: Integrator, dt_s: f64) -> Outcome {
    let opt = Options {
        dt_s,
        integrator,
        ..Options::default()
    };
    simulate(&Model::default_model(), &scenario(), &opt).expect("valid run")
}

fn run(integrator: Integrator, dt_s: f64) -> Summary {
    outcome(integrator, dt_s).summary
}

#[test]
fn a_short_coupled_run_agrees_with_the_explicit_reference() {
    let reference = run(Integrator::Zhai, 5e-5);
    let implicit = run(Integrator::NewmarkTrack, 5e-5);
    assert_eq!(implicit.outcome, reference.outcome);
    let mut compared = 0;
    for (key, r) in &reference.criteria {
        let (Some(x), Some(x_ref)) = (implicit.criteria[key].value, r.value) else {
            continue;
        };
        let tol = (0.01 * x_ref.abs()).max(1e-4);
        assert!(
            (x - x_ref).abs() <= tol,
            "{key}: newmark-track {x}, Zhai {x_ref}"
        );
        compared += 1;
    }
    assert!(compared >= 8, "{compared} criteria compared");
    // The static loads are the same state (the static solve does not depend on the masses).
    for (a, b) in implicit
        .static_loads
        .wheel_load_n
        .iter()
        .zip(&reference.static_loads.wheel_load_n)
    {
        assert!((a - b).abs() <= 1e-6 * b.abs(), "{a} vs {b}");
    }
}

#[test]
fn every_step_solves_its_contact_equation() {
    // The contact forces of every step satisfy F = G(rail at ũ + R·(F − f̃)) to the solver's
    // tolerance (1e-6 of the static wheel load, `implicit::contact::RESIDUAL_TOLERANCE`), in few
    // Newton iterations (measured by `xwind bench --integrator newmark-track --dt-s 5e-5
    // --duration-s 0.5` at 20 m/s: 2.0 evaluations per step, 2 Jacobians in 14 000 steps).
    let out = outcome(Integrator::NewmarkTrack, 5e-5);
    let c = out.work.contact_solve;
    let p0 = out.summary.static_loads.wheel_load_n[0];
    assert!(c.steps > 0 && c.unconverged == 0, "{c:?}");
    assert!(
        c.max_residual_n <= xwind_solver::implicit::contact::RESIDUAL_TOLERANCE * 1.1 * p0,
        "{c:?}, P0 {p0}"
    );
    let per_step = c.iterations as f64 / c.steps as f64;
    assert!(
        (1.0..3.0).contains(&per_step),
        "{per_step} evaluations per step"
    );
    assert!(c.jacobians <= 10, "{c:?}");
}

#[test]
fn the_limit_is_the_vehicles_and_is_checked() {
    // With the contact implicit in the rail, the limit is the wheelset's roll on its two Hertz
    // springs (ω² = 2k·s0²/I_x at 3·P0, Zhai's ωΔt < 2, the 20 % margin): 8.77e-4 s at 300 km/h,
    // 7.8 × Zhai's explicit limit of the conditioned track (the issue expects ≈ 1.1e-3 s before
    // the margin). A run at the limit is stable; a step above it is refused, naming the spring.
    let (model, sc) = (Model::default_model(), scenario());
    let zhai = stability_limit_s(&model, &sc).unwrap();
    let limit = stability_limit_for(&model, &sc, Integrator::NewmarkTrack).unwrap();
    assert!(
        (limit - 8.771e-4).abs() < 1e-6 && limit > 7.0 * zhai,
        "Zhai {zhai:e}, newmark-track {limit:e}"
    );
    let at = run(Integrator::NewmarkTrack, limit);
    assert_eq!(at.outcome, run(Integrator::Zhai, 5e-5).outcome);
    for (key, c) in &at.criteria {
        assert!(c.value.is_none_or(f64::is_finite), "{key}: {:?}", c.value);
    }
    let e = simulate(
        &model,
        &sc,
        &Options {
            dt_s: 1.05 * limit,
            integrator: Integrator::NewmarkTrack,
            ..Options::default()
        },
    )
    .expect_err("beyond the limit");
    assert!(
        e.key == "dt_s" && e.message.contains("Hertz contact spring"),
        "{e}"
    );
}

#[test]
fn a_bad_integrator_value_is_refused_naming_the_allowed_ones() {
    let e = serde_json::from_str::<Options>(r#"{"dt_s": 1e-4, "history_interval_s": null, "stop_at_derailment": true, "integrator": "newmark"}"#)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("newmark") && e.contains("zhai") && e.contains("newmark-track"),
        "{e}"
    );
    let e = "runge-kutta".parse::<Integrator>().unwrap_err();
    assert!(e.contains("zhai, newmark-track, zhai-physical"), "{e}");
    assert_eq!(
        "newmark-track".parse::<Integrator>(),
        Ok(Integrator::NewmarkTrack)
    );
    // The default is Zhai and is not written (configuration hashes of existing sweeps).
    let text = serde_json::to_string(&Options::default()).unwrap();
    assert!(!text.contains("integrator"), "{text}");
}

#[test]
fn wind_from_the_right_mirrors_wind_from_the_left() {
    // Mirror symmetry of the whole step (track, receptance, contact equation). The Jacobian's
    // forward differences are not mirror-symmetric, so the two runs' Newton iterates differ
    // within the solver's tolerance (≈ 0.07 N on 70 kN): criteria agree to 1e-5, not bit for bit.
    let mirrored = |angle: f64| {
        let sc = Scenario {
            attack_angle_deg: angle,
            ..scenario()
        };
        let opt = Options {
            dt_s: 2e-4,
            integrator: Integrator::NewmarkTrack,
            ..Options::default()
        };
        simulate(&Model::default_model(), &sc, &opt)
            .expect("valid run")
            .summary
    };
    let (l, r) = (mirrored(90.0), mirrored(270.0));
    let mut compared = 0;
    for (key, c) in &l.criteria {
        let (Some(a), Some(b)) = (c.value, r.criteria[key].value) else {
            continue;
        };
        assert!(
            (a - b).abs() <= 1e-5 * a.abs().max(1e-3),
            "{key}: {a} vs {b}"
        );
        compared += 1;
    }
    assert!(compared >= 8, "{compared} criteria compared");
    let (wl, wr) = (
        l.criteria["unloading"].location.clone().unwrap(),
        r.criteria["unloading"].location.clone().unwrap(),
    );
    assert_eq!(wl.replace('L', "R"), wr, "mirrored wheel");
}

use super::*;
use crate::model::{Alignment, CurveDirection};

fn crh() -> Model {
    Model::default_model()
}

/// The default model with every suspension stiffness (and bump-stop force) scaled by `s`.
fn stiffened(s: f64) -> Model {
    let mut m = crh();
    let p = &mut m.vehicle.primary;
    for k in [
        &mut p.kx_n_per_m,
        &mut p.ky_n_per_m,
        &mut p.kz_n_per_m,
        &mut p.node_kx_n_per_m,
        &mut p.node_ky_n_per_m,
    ] {
        *k *= s;
    }
    let c = &mut m.vehicle.secondary;
    for k in [
        &mut c.kx_n_per_m,
        &mut c.ky_n_per_m,
        &mut c.kz_n_per_m,
        &mut c.traction_rod_kx_n_per_m,
        &mut c.anti_roll_bar_nm_per_rad,
    ] {
        *k *= s;
    }
    for row in &mut c.lateral_bump_stop.force_table_m_n {
        row[1] *= s;
    }
    m
}

#[test]
fn no_wind_and_no_lateral_acceleration_unload_nothing() {
    let r = quasi_static(&crh(), 300.0, 0.0, 90.0, 0.0).unwrap();
    assert_eq!(r.unloading, [0.0, 0.0]);
    assert_eq!(r.iterations, 0);
    let share = Vehicle::new(&crh().vehicle).weight_share();
    for q in r.wheel_loads_n {
        assert!((q / share - 1.0).abs() < 1e-12, "{q} vs {share}");
    }
    assert!(!r.bump_stop_engaged[0] && !r.bump_stop_engaged[1]);
}

#[test]
fn wind_from_the_right_mirrors_wind_from_the_left() {
    let m = crh();
    for (v, u, a_q) in [(300.0, 20.0, 0.0), (250.0, 30.0, 0.5)] {
        let l = quasi_static(&m, v, u, 90.0, a_q).unwrap();
        let r = quasi_static(&m, v, u, 270.0, a_q).unwrap();
        assert_eq!((l.windward, r.windward), (Side::Left, Side::Right));
        for g in 0..2 {
            assert!(
                (l.unloading[g] - r.unloading[g]).abs() < 1e-9,
                "{l:?} {r:?}"
            );
        }
        for w in 0..4 {
            let (a, b) = (l.wheel_loads_n[2 * w], r.wheel_loads_n[2 * w + 1]);
            assert!((a - b).abs() < 1e-6 * a.abs(), "wheel {w}: {a} vs {b}");
        }
        assert!((l.carbody_roll_rad + r.carbody_roll_rad).abs() < 1e-12);
        assert!((l.carbody_lateral_m + r.carbody_lateral_m).abs() < 1e-12);
        assert!(
            l.carbody_roll_rad > 0.0 && l.carbody_lateral_m > 0.0,
            "toward leeward"
        );
    }
}

#[test]
fn stiff_suspensions_tend_to_the_moment_balance_about_the_leeward_rail() {
    // Rigid-body limit (analytic): without suspension deflection the windward wheels of the
    // whole vehicle unload by ΔQ·2b = M_x,lee + a_q·Σ m_k·h_k, i.e. the mean unloading of the
    // two running gears is (M_x,lee + a_q·Σ m_k·h_k)/(b·W), W the vehicle's weight. The CoG-shift
    // term falls with the stiffness (×10⁴ here): expected within 10⁻³.
    let m = stiffened(1e4);
    let vehicle = Vehicle::new(&m.vehicle);
    let b = vehicle.rolling_circle_half_spacing;
    let weight = vehicle.total_mass * crate::vehicle::GRAVITY;
    let sum_mh: f64 = vehicle.bodies.iter().map(|x| x.mass * -x.z).sum();
    let aero = Aero::new(
        &m.aero,
        m.vehicle.carbody.cog_height_m,
        m.vehicle.layout.car_length_m,
    );
    for (v, u, alpha, a_q) in [
        (300.0, 20.0, 90.0, 0.0),
        (360.0, 35.0, 60.0, 0.0),
        (250.0, 25.0, 270.0, 1.0),
    ] {
        let r = quasi_static(&m, v, u, alpha, a_q).unwrap();
        let wind = relative_wind(v / 3.6, u, f64::to_radians(alpha));
        let expected = (aero.lee_rail_moment(wind, b) + a_q * sum_mh) / (b * weight);
        let mean = 0.5 * (r.unloading[0] + r.unloading[1]);
        assert!(
            (mean / expected - 1.0).abs() < 1e-3,
            "V {v} U {u} α {alpha} a_q {a_q}: {mean} vs {expected}"
        );
    }
    // Without yaw and pitch moments each running gear carries half: each unloads as the mean.
    let mut m = m;
    for row in &mut m.aero.coefficients {
        row.cmy = 0.0;
        row.cmz = 0.0;
    }
    let r = quasi_static(&m, 300.0, 30.0, 90.0, 0.0).unwrap();
    assert!(
        (r.unloading[0] / r.unloading[1] - 1.0).abs() < 1e-6,
        "{r:?}"
    );
}

#[test]
fn the_rigid_car_body_splits_the_side_force_by_the_yaw_moment() {
    // F_y,1 = F_y/2 + M_z/(2·l_c), F_y,2 = F_y/2 − M_z/(2·l_c); the air springs' longitudinal
    // stiffness and the bogie frames' yaw take a small part of M_z as couples: within 1 % of F_y.
    let m = crh();
    let lc = m.vehicle.layout.half_bogie_spacing_m;
    for (v, u) in [(300.0, 20.0), (250.0, 35.0)] {
        let r = quasi_static(&m, v, u, 90.0, 0.0).unwrap();
        let rule = [
            r.aero_fy_n / 2.0 + r.aero_mz_nm / (2.0 * lc),
            r.aero_fy_n / 2.0 - r.aero_mz_nm / (2.0 * lc),
        ];
        for g in 0..2 {
            let err = (r.rail_lateral_force_n[g] - rule[g]).abs() / r.aero_fy_n;
            assert!(err < 0.01, "gear {}: {r:?} vs {rule:?}", g + 1);
        }
        assert!(
            r.unloading[0] > r.unloading[1],
            "the leading bogie unloads more"
        );
    }
}

#[test]
fn the_critical_wind_is_where_the_unloading_reaches_the_limit() {
    let m = crh();
    let u = quasi_static_critical_wind(&m, 300.0, 90.0, 0.0, 0.9, 60.0)
        .unwrap()
        .expect("reached below 60 m/s");
    let at = quasi_static(&m, 300.0, u, 90.0, 0.0).unwrap();
    assert!((at.max_unloading().0 - 0.9).abs() < 1e-4, "{at:?}");
    let below = quasi_static(&m, 300.0, u - 0.01, 90.0, 0.0).unwrap();
    assert!(below.max_unloading().0 < 0.9);
    // Not reached below a small u_max: None, not a number.
    assert_eq!(
        quasi_static_critical_wind(&m, 300.0, 90.0, 0.0, 0.9, 10.0).unwrap(),
        None
    );
    // A lateral acceleration toward leeward lowers the critical wind.
    let curve = quasi_static_critical_wind(&m, 300.0, 90.0, 1.0, 0.9, 60.0)
        .unwrap()
        .unwrap();
    assert!(curve < u, "{curve} vs {u}");
}

#[test]
fn bad_input_names_the_key_and_the_range() {
    let m = crh();
    let e = quasi_static(&m, 300.0, f64::NAN, 90.0, 0.0).unwrap_err();
    assert_eq!(e.key, "wind_speed_ms");
    let e = quasi_static(&m, 300.0, 20.0, 90.0, 9.0).unwrap_err();
    assert_eq!(e.key, "a_q_ms2");
    assert!(e.message.contains("[-3, 3]"), "{}", e.message);
    let e = quasi_static_critical_wind(&m, 300.0, 90.0, 0.0, 1.5, 60.0).unwrap_err();
    assert_eq!(e.key, "limit");
    let e = quasi_static_critical_wind(&m, 300.0, 90.0, 0.0, 0.9, -1.0).unwrap_err();
    assert_eq!(e.key, "u_max_ms");
    let e = quasi_static_critical_wind(&m, 5.0, 90.0, 0.0, 0.9, 60.0).unwrap_err();
    assert_eq!(e.key, "vehicle_speed_kmh");
}

#[test]
fn a_curve_acts_through_its_uncompensated_acceleration_toward_the_outer_rail() {
    // A curve in `track.alignment` gives the balance its a_q = V²/R − g·h/1.5 m at the speed,
    // toward the outer rail. Reference: the tangent model with that a_q given explicitly
    // (toward leeward when the wind blows from the inside, toward windward from the outside);
    // and the wheel-load sum against the static one. Tolerance 1e-9 (the curve's a_q is
    // recomputed from the radius it resolves to).
    let (v, u, alpha) = (300.0, 20.0, 90.0); // wind from the left
    let curve = |direction, a_q| {
        let mut m = crh();
        m.track.alignment = Alignment::Curve(crate::model::CurveSpec {
            direction,
            radius_m: None,
            cant_mm: Some(110.0),
            a_q_ms2: Some(a_q),
            transition_m: None,
            start_before_transition_m: None,
        });
        m
    };
    let close = |a: &QuasiStatic, b: &QuasiStatic, what: &str| {
        for g in 0..2 {
            assert!(
                (a.unloading[g] - b.unloading[g]).abs() < 1e-9,
                "{what}: gear {g}: {} vs {}",
                a.unloading[g],
                b.unloading[g]
            );
        }
        for (x, y) in a.wheel_loads_n.iter().zip(&b.wheel_loads_n) {
            assert!((x - y).abs() < 1e-6, "{what}: wheel load {x} vs {y} N");
        }
    };
    // Left curve, wind from the left: from the inside, a_q toward leeward.
    let inside = quasi_static(&curve(CurveDirection::Left, 1.0), v, u, alpha, 0.0).unwrap();
    let explicit = quasi_static(&crh(), v, u, alpha, 1.0).unwrap();
    close(&inside, &explicit, "wind from the inside");
    // Right curve, wind from the left: from the outside, a_q toward windward.
    let outside = quasi_static(&curve(CurveDirection::Right, 1.0), v, u, alpha, 0.0).unwrap();
    let explicit = quasi_static(&crh(), v, u, alpha, -1.0).unwrap();
    close(&outside, &explicit, "wind from the outside");
    // Physically: from the inside the windward wheels unload more than on tangent track, from
    // the outside less; the total vertical load stays the car's weight.
    let tangent = quasi_static(&crh(), v, u, alpha, 0.0).unwrap();
    assert!(inside.unloading[0] > tangent.unloading[0] + 0.05);
    assert!(outside.unloading[0] < tangent.unloading[0] - 0.05);
    let total = |r: &QuasiStatic| r.wheel_loads_n.iter().sum::<f64>();
    assert!((total(&inside) - total(&tangent)).abs() < 1e-6 * total(&tangent));
    // A balanced curve (a_q = 0) is tangent track.
    let balanced = quasi_static(&curve(CurveDirection::Left, 0.0), v, u, alpha, 0.0).unwrap();
    close(&balanced, &tangent, "balanced curve");
}

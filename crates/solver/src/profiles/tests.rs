//! Profile tests against the reference data in `data/profiles/` (features listed in its README).

use super::*;

const S1002_BENCH: &str = include_str!("../../data/profiles/s1002_mbench_v3_points.csv");
const UIC60_BENCH: &str = include_str!("../../data/profiles/uic60_mbench_v3_canted_points.csv");

fn csv_points_mm(text: &str) -> Vec<[f64; 2]> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut f = l.split(',');
            Some([
                f.next()?.trim().parse().ok()?,
                f.next()?.trim().parse().ok()?,
            ])
        })
        .collect()
}

/// Radius of the mean curvature on [lo, hi] mm, m (signed: z'' > 0 positive).
fn mean_radius(t: &ProfileTable, lo_mm: f64, hi_mm: f64) -> f64 {
    let (mut sum, mut n) = (0.0, 0);
    let mut y = lo_mm * 1e-3;
    while y <= hi_mm * 1e-3 {
        let p = t.eval(y);
        sum += p.ddz / (1.0 + p.dz * p.dz).powf(1.5);
        n += 1;
        y += 1e-5;
    }
    n as f64 / sum
}

/// Largest relative deviation of the local radius from `r_mm` on [lo, hi] mm.
fn radius_worst(t: &ProfileTable, lo_mm: f64, hi_mm: f64, r_mm: f64) -> f64 {
    let mut worst = 0.0f64;
    let mut y = lo_mm * 1e-3;
    while y <= hi_mm * 1e-3 {
        let p = t.eval(y);
        let k = p.ddz / (1.0 + p.dz * p.dz).powf(1.5);
        worst = worst.max((1.0 / k.abs() / (r_mm * 1e-3) - 1.0).abs());
        y += 1e-5;
    }
    worst
}

#[test]
fn lma_features_match_the_reference() {
    let w = wheel_profile(&ProfileSpec::Builtin("LMA".into())).expect("LMA");
    let mm = |v: f64| v * 1e3;
    println!(
        "LMA: flange {:.4} mm at {:.3} mm; flank {:.3}° at {:.3} mm; tread end {:.3} mm; y range [{:.3}, {:.3}] mm",
        mm(w.flange_height_m),
        mm(w.flange_tip_y_m),
        w.steepest_flank_angle_rad.to_degrees(),
        mm(w.steepest_flank_y_m),
        mm(w.tread_end_y_m),
        mm(w.table.y_min()),
        mm(w.table.y_max())
    );
    assert!((mm(w.flange_height_m) - 28.025).abs() < 0.01);
    assert!((mm(w.flange_tip_y_m) - (-53.64)).abs() < 0.1);
    assert!((w.steepest_flank_angle_rad.to_degrees() - 81.7).abs() < 0.5);
    assert!((mm(w.steepest_flank_y_m) - (-38.75)).abs() < 0.2);
    assert!((mm(w.tread_end_y_m) - 65.0).abs() < 0.3);
    assert!(w.table.eval(0.0).z.abs() < 1e-12);
    // Tread slope 1:40 on 0–30 mm: the R450 arc (centre y = 15.5 mm) meets the 1:40 line
    // tangentially at y = 15.5 − 450·sin(atan(1/40)) = 4.25 mm, and the smoothing spreads the
    // 1:40 / 1:15 kink at 30 mm by ~1.5 mm: check 5–28 mm.
    let mut y = 5.0e-3;
    while y < 28.0e-3 {
        let s = w.table.eval(y).dz;
        assert!((s / -0.025 - 1.0).abs() < 0.03, "slope {s} at {y}");
        y += 0.1e-3;
    }
    // 1:15 on 30–65 mm.
    let s = w.table.eval(50e-3).dz;
    assert!((s / (-1.0 / 15.0) - 1.0).abs() < 0.01, "{s}");
    // Arcs: centre parts of each range (README: R450 ~[-10.5,0], R90 [-28.5,-10.5],
    // R14 [-38.7,-28.5], R15 [-53.6,-38.8]); R15 is convex (z'' < 0).
    for (lo, hi, r) in [
        (-8.5f64, -2.0f64, 450.0f64),
        (-26.5, -12.5, 90.0),
        (-37.5, -29.5, 14.0),
        (-52.5, -40.0, -15.0),
    ] {
        let mean_r = mean_radius(&w.table, lo, hi);
        let worst = radius_worst(&w.table, lo, hi, r.abs());
        println!(
            "LMA arc R{r}: mean radius {:.2} mm, worst local deviation {:.1} %",
            mean_r * 1e3,
            100.0 * worst
        );
        assert!(
            (mean_r * 1e3 / r - 1.0).abs() < 0.02,
            "R{r}: {}",
            mean_r * 1e3
        );
        assert!(worst < 0.10, "R{r}: worst {worst}");
    }
}

#[test]
fn s1002_features_and_benchmark_points() {
    let w = wheel_profile(&ProfileSpec::Builtin("S1002".into())).expect("S1002");
    println!(
        "S1002: flange {:.5} mm at {:.4} mm; flank {:.4}° at {:.3} mm; tread end {:.2} mm; y from {:.3} mm",
        w.flange_height_m * 1e3,
        w.flange_tip_y_m * 1e3,
        w.steepest_flank_angle_rad.to_degrees(),
        w.steepest_flank_y_m * 1e3,
        w.tread_end_y_m * 1e3,
        w.table.y_min() * 1e3
    );
    assert!((w.flange_height_m - 0.028).abs() < 1e-7);
    assert!((w.flange_tip_y_m - -0.055).abs() < 2e-5);
    assert!((w.steepest_flank_angle_rad.to_degrees() - 70.0).abs() < 0.01);
    assert!(w.steepest_flank_y_m < -0.03842 && w.steepest_flank_y_m > -0.03977);
    assert!((w.table.eval(0.060).z - -2.6357e-3).abs() < 1e-7);
    assert!((w.tread_end_y_m - 0.060).abs() < 1e-9);
    // Benchmark points (y_file = −S) against the table, vertical deviation.
    let mut worst: f64 = 0.0;
    for [yf, zf] in csv_points_mm(S1002_BENCH) {
        let y = -yf * 1e-3;
        if y < w.table.y_min() {
            continue;
        }
        worst = worst.max((w.table.eval(y).z - zf * 1e-3).abs());
    }
    println!(
        "S1002 analytic table vs benchmark points: max |dz| = {:.2e} mm",
        worst * 1e3
    );
    assert!(worst < 1e-5);
}

#[test]
fn smoothed_s1002_points_reproduce_the_analytic_profile() {
    // The user-points path (smoothing spline) on the benchmark points, mirrored to the wheel
    // convention, against the analytic S1002: a check of the smoothing itself.
    let pts: Vec<[f64; 2]> = csv_points_mm(S1002_BENCH)
        .iter()
        .map(|p| [-p[0], p[1]])
        .collect();
    let spec = ProfileSpec::Points {
        name: "S1002 points".into(),
        points_mm: pts,
    };
    let w = wheel_profile(&spec).expect("points");
    let exact = wheel_profile(&ProfileSpec::Builtin("S1002".into())).unwrap();
    let (mut dz_n, mut dk, mut dk_tread) = (0.0f64, 0.0f64, 0.0f64);
    let mut y = -0.065;
    while y < 0.059 {
        let (p, e) = (w.table.eval(y), exact.table.eval(y));
        dz_n = dz_n.max((p.z - e.z).abs() / (1.0 + e.dz * e.dz).sqrt());
        // Curvature away from the section joints (−35, −38.4, −39.8, −49.7, −62.8, 32.2 mm).
        let near_joint = [-62.765, -49.663, -39.764, -38.427, -35.0, -26.0, 32.158]
            .iter()
            .any(|j| (y * 1e3 - j).abs() < 1.5);
        if !near_joint {
            // Flange arcs (|k| ≥ 10 1/m, R ≤ 100 mm): relative error; tread: absolute error.
            let k = |q: ProfilePoint| q.ddz / (1.0 + q.dz * q.dz).powf(1.5);
            let (kp, ke) = (k(p), k(e));
            if ke.abs() >= 10.0 {
                dk = dk.max((kp - ke).abs() / ke.abs());
            } else {
                dk_tread = dk_tread.max((kp - ke).abs());
            }
        }
        y += 1e-5;
    }
    println!(
        "S1002 smoothed points vs analytic: max normal deviation {:.2e} mm; > 1.5 mm from joints: flange-arc curvature rel. error {:.2e}, tread curvature abs. error {:.3} 1/m; flange {:.4} mm, flank {:.3}°",
        dz_n * 1e3,
        dk,
        dk_tread,
        w.flange_height_m * 1e3,
        w.steepest_flank_angle_rad.to_degrees()
    );
    assert!(dz_n < 5e-6);
    assert!(dk < 0.02);
    // 0.15 1/m: the curvature of a 6.7 m radius, 3 % of the tread's R200 curvature.
    assert!(dk_tread < 0.15);
    assert!((w.flange_height_m - 0.028).abs() < 5e-6);
    assert!((w.steepest_flank_angle_rad.to_degrees() - 70.0).abs() < 0.2);
}

fn benchmark_deviation(r: &RailProfile) -> (f64, f64) {
    // The benchmark file has its highest point at y = 0: align it with ours.
    let t = &r.table;
    let mut best = (t.y_min(), f64::INFINITY);
    let mut y = t.y_min();
    while y < t.y_max() {
        let z = t.eval(y).z;
        if z < best.1 {
            best = (y, z);
        }
        y += 1e-6;
    }
    let (mut normal, mut vertical) = (0.0f64, 0.0f64);
    for [yb, zb] in csv_points_mm(UIC60_BENCH) {
        let y = yb * 1e-3 + best.0;
        let p = t.eval(y);
        let dz = p.z - zb * 1e-3;
        vertical = vertical.max(dz.abs());
        normal = normal.max(dz.abs() / (1.0 + p.dz * p.dz).sqrt());
    }
    (normal, vertical)
}

#[test]
fn uic60_canted_matches_the_benchmark_points() {
    let r = rail_profile(
        &ProfileSpec::Builtin("60E1".into()),
        1.435,
        0.014,
        0.025,
        0.09,
    )
    .unwrap();
    let (normal, vertical) = benchmark_deviation(&r);
    println!(
        "60E1 vs canted benchmark: max normal deviation {:.4} mm, max vertical {:.4} mm; y range [{:.3}, {:.3}] mm",
        normal * 1e3,
        vertical * 1e3,
        r.table.y_min() * 1e3,
        r.table.y_max() * 1e3
    );
    assert!(normal < 5e-5);
    // Gauge point at gauge/2 and 14 mm below the crown.
    assert!((r.table.eval(0.7175).z - 0.014).abs() < 1e-9);
    // The crown's highest point sits R300·sin(θ) ≈ 7.5 mm to the field side of the axis.
    let (mut y_top, mut z_top) = (0.0, f64::INFINITY);
    let mut y = r.table.y_min();
    while y < r.table.y_max() {
        if r.table.eval(y).z < z_top {
            (y_top, z_top) = (y, r.table.eval(y).z);
        }
        y += 1e-6;
    }
    assert!(z_top.abs() < 1e-9);
    let offset = y_top - r.centreline_y_m;
    println!(
        "60E1: centreline {:.3} mm, highest point {:.3} mm field side of it",
        r.centreline_y_m * 1e3,
        offset * 1e3
    );
    assert!((offset - 0.3 * (0.025f64).atan().sin()).abs() < 2e-5);
    // Torsion centre on the canted axis 90 mm below the head top, toward the field side.
    let th = 0.025f64.atan();
    let (ty, tz) = r.torsion_centre_m;
    assert!((ty - (r.centreline_y_m + 0.09 * th.sin())).abs() < 1e-9);
    assert!((tz - 0.09 * th.cos()).abs() < 2e-4);
    // Usable down the gauge face: single-valued and steep (dz/dy ≈ −40 canted) 20 mm down.
    let mut y = 0.7175;
    while r.table.eval(y).z < 0.020 {
        y -= 1e-6;
    }
    let p = r.table.eval(y);
    println!(
        "60E1 gauge face 20 mm below crown: y = {:.4} mm, dz/dy = {:.2}",
        y * 1e3,
        p.dz
    );
    assert!(y > r.table.y_min() && p.dz < -30.0 && p.dz > -50.0);
}

#[test]
fn uncanted_benchmark_points_give_the_same_rail() {
    // Remove the 1:40 cant from the benchmark points and feed them as user points: after our
    // cant they must match the file again.
    let th = 0.025f64.atan();
    let pts: Vec<[f64; 2]> = csv_points_mm(UIC60_BENCH)
        .iter()
        .map(|&[y, z]| [th.cos() * y - th.sin() * z, th.sin() * y + th.cos() * z])
        .collect();
    let spec = ProfileSpec::Points {
        name: "UIC60 points".into(),
        points_mm: pts,
    };
    let r = rail_profile(&spec, 1.435, 0.014, 0.025, 0.09).unwrap();
    let (normal, vertical) = benchmark_deviation(&r);
    let builtin = rail_profile(
        &ProfileSpec::Builtin("60E1".into()),
        1.435,
        0.014,
        0.025,
        0.09,
    )
    .unwrap();
    let mut worst = 0.0f64;
    let mut y = 0.7175 - 0.0005;
    while y < 0.7175 + 0.07 {
        let (a, b) = (r.table.eval(y), builtin.table.eval(y));
        worst = worst.max((a.z - b.z).abs() / (1.0 + b.dz * b.dz).sqrt());
        y += 1e-5;
    }
    println!(
        "UIC60 points (uncanted, smoothed, re-canted) vs benchmark: normal {:.4} mm, vertical {:.4} mm; vs built-in 60E1: {:.4} mm",
        normal * 1e3,
        vertical * 1e3,
        worst * 1e3
    );
    assert!(normal < 5e-5);
    assert!(worst < 5e-5);
}

#[test]
fn chn60_is_flagged_and_placed() {
    let r = rail_profile(
        &ProfileSpec::Builtin("CHN60".into()),
        1.435,
        0.014,
        0.025,
        0.09453,
    )
    .unwrap();
    assert!(r.name.contains("estimated"));
    assert!((r.table.eval(0.7175).z - 0.014).abs() < 1e-9);
    // 73 mm head vs 72 mm (60E1): the axis lies 0.5 mm further from the gauge point.
    let uic = rail_profile(
        &ProfileSpec::Builtin("60E1".into()),
        1.435,
        0.014,
        0.025,
        0.09453,
    )
    .unwrap();
    let (half, half_uic) = (r.centreline_y_m - 0.7175, uic.centreline_y_m - 0.7175);
    println!(
        "CHN60: axis {:.3} mm from the gauge point (60E1: {:.3} mm)",
        half * 1e3,
        half_uic * 1e3
    );
    assert!((half - half_uic - 0.0005).abs() < 5e-5);
}

#[test]
fn bad_profiles_are_input_errors() {
    let pts = |v: Vec<[f64; 2]>| ProfileSpec::Points {
        name: "p".into(),
        points_mm: v,
    };
    let line: Vec<[f64; 2]> = (0..20).map(|i| [i as f64 - 10.0, 0.0]).collect();
    let mut nan = line.clone();
    nan[3][1] = f64::NAN;
    let mut back = line.clone();
    back[5][0] = back[3][0];
    let cases = [
        (pts(vec![[0.0, 0.0]; 3]), "at least"),
        (pts(nan), "finite"),
        (pts(back), "monotone"),
        (
            ProfileSpec::File {
                file: "w.txt".into(),
            },
            "read by the caller",
        ),
        (ProfileSpec::Builtin("XYZ".into()), "unknown"),
        (pts(line.clone()), "no flange"),
    ];
    for (spec, msg) in cases {
        let e = wheel_profile(&spec).unwrap_err();
        assert_eq!(e.key, "contact.wheel_profile");
        assert!(e.message.contains(msg), "expected {msg:?}: {e}");
    }
    // A wheel with the flange on the +y side (e.g. the S1002 benchmark file as stored).
    let e = wheel_profile(&pts(csv_points_mm(S1002_BENCH))).unwrap_err();
    assert!(e.message.contains("mirror"), "{e}");
    // Rails.
    let e = rail_profile(&pts(vec![[f64::NAN, 0.0]; 12]), 1.435, 0.014, 0.025, 0.09).unwrap_err();
    assert_eq!(e.key, "contact.rail_profile");
    let e = rail_profile(
        &ProfileSpec::Builtin("UIC54".into()),
        1.435,
        0.014,
        0.025,
        0.09,
    )
    .unwrap_err();
    assert!(e.message.contains("allowed"));
    let flat: Vec<[f64; 2]> = (0..20)
        .map(|i| [i as f64 - 10.0, 0.01 * (i as f64 - 10.0).powi(2)])
        .collect();
    let e = rail_profile(&pts(flat), 1.435, 0.014, 0.025, 0.09).unwrap_err();
    assert!(e.message.contains("gauge"), "{e}");
    let e = rail_profile(
        &ProfileSpec::Builtin("60E1".into()),
        f64::NAN,
        0.014,
        0.025,
        0.09,
    )
    .unwrap_err();
    assert_eq!(e.key, "track.gauge_m");

    // Pathological but well-formed inputs: Ok or Err, never a panic or a NaN table.
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut shapes: Vec<Vec<[f64; 2]>> = vec![
        (0..40)
            .map(|i| [i as f64 - 20.0, if i % 2 == 0 { 0.0 } else { 30.0 }])
            .collect(),
        (0..40).map(|i| [(i as f64 - 20.0) * 1e-3, 0.0]).collect(),
        (0..12)
            .map(|i| [i as f64 - 6.0, (i as f64 - 6.0).powi(2)])
            .collect(),
        (0..50)
            .map(|i| {
                [
                    -70.0 + 140.0 * i as f64 / 49.0,
                    28.0 * (-(i as f64 - 10.0).powi(2) / 4.0).exp(),
                ]
            })
            .collect(),
    ];
    for _ in 0..20 {
        let n = 10 + (rnd() * 60.0) as usize;
        let mut y = -70.0;
        shapes.push(
            (0..n)
                .map(|_| {
                    y += 0.01 + 5.0 * rnd();
                    [y, 40.0 * (rnd() - 0.5)]
                })
                .collect(),
        );
    }
    for s in shapes {
        let spec = pts(s);
        if let Ok(w) = wheel_profile(&spec) {
            assert!(w.flange_height_m.is_finite() && w.table.eval(0.0).z.is_finite());
        }
        if let Ok(r) = rail_profile(&spec, 1.435, 0.014, 0.025, 0.09) {
            assert!(r.table.eval(0.7175).z.is_finite() && r.centreline_y_m.is_finite());
        }
    }
}

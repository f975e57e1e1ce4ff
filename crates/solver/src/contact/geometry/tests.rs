use super::*;
use crate::model::Model;
use crate::profiles::{rail_profile, wheel_profile};

/// The default model's wheel (LMA) on its rail (CHN60), right wheel.
fn lma() -> ContactGeometry {
    let m = Model::default_model();
    ContactGeometry::new(
        wheel_profile(&m.contact.wheel_profile).unwrap(),
        rail_profile(&m.contact.rail_profile, 1.435, 0.014, 0.025, 0.09453).unwrap(),
        0.43,
        0.7465,
    )
}

#[test]
fn tracking_between_scans_finds_the_loaded_points_of_a_scan() {
    // From poses over the tread and toward the flange, a small move (below the rescan
    // thresholds of `WheelRail::evaluate`): every point a fresh scan finds in contact
    // (gap < 0) is found by tracking at the same gap, and tracking reports no contact the scan
    // does not. Zones standing off the rail may be kept where they were (not refined).
    let g = lma();
    let mut checked = [0usize; 2];
    for i in 0..60 {
        let f = i as f64;
        let pose = WheelsetPose {
            y: -0.009 + 0.0003 * f,
            z: 2.0e-5 + 1.0e-6 * (f * 0.7).sin(),
            roll: 0.004 * (f * 1.3).sin(),
            yaw: 0.002 * (f * 0.9).cos(),
        };
        let rail = RailMotion {
            y: 2e-4 * (f * 0.4).sin(),
            z: 1e-4,
            roll: 1e-3 * (f * 0.6).cos(),
            ..RailMotion::default()
        };
        let mut first = [GapPoint::default(); MAX_POINTS];
        let n0 = g.minima(&pose, &rail, &mut first);
        let moved = WheelsetPose {
            y: pose.y + 6e-5,
            roll: pose.roll + 1e-4,
            ..pose
        };
        let c = g.ctx(&moved, &rail);
        let (mut scanned, mut tracked) = (
            [GapPoint::default(); MAX_POINTS],
            [GapPoint::default(); MAX_POINTS],
        );
        let ns = g.minima_at(&c, &mut scanned);
        let nt = g.track_minima(&c, &first[..n0], &mut tracked);
        for p in scanned[..ns].iter().filter(|p| p.gap < 0.0) {
            let q = tracked[..nt].iter().find(|q| q.zone == p.zone);
            let q = q.unwrap_or_else(|| panic!("pose {i}: zone {} not tracked", p.zone));
            assert!(
                (q.gap - p.gap).abs() < 1e-9,
                "pose {i}: {} vs {}",
                q.gap,
                p.gap
            );
            checked[p.zone] += 1;
        }
        for q in tracked[..nt].iter().filter(|q| q.gap < 0.0) {
            assert!(
                scanned[..ns]
                    .iter()
                    .any(|p| p.zone == q.zone && p.gap < 0.0),
                "pose {i}: tracked contact in zone {} the scan does not have",
                q.zone
            );
        }
    }
    assert!(
        checked[0] >= 25 && checked[1] >= 1,
        "contacts checked (tread, flange): {checked:?}"
    );
}

#[test]
fn analytic_gap_slope_matches_finite_differences() {
    let g = lma();
    let poses = [
        (
            WheelsetPose {
                y: 0.008,
                z: 0.0,
                roll: 0.004,
                yaw: 0.003,
            },
            RailMotion {
                y: 0.0005,
                z: 0.0003,
                roll: 0.002,
                ..RailMotion::default()
            },
        ),
        (
            WheelsetPose {
                y: -0.002,
                z: 0.0,
                roll: -0.01,
                yaw: -0.006,
            },
            RailMotion::default(),
        ),
    ];
    for (pose, rail) in poses {
        let c = g.ctx(&pose, &rail);
        let mut yw = -0.05;
        while yw < 0.05 {
            let (_, d, _, _) = g.gap_slope(&c, yw);
            let h = 1e-7;
            let fd = (g.gap_at(&c, yw + h).0 - g.gap_at(&c, yw - h).0) / (2.0 * h);
            assert!(
                (d - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                "yw {yw}: analytic {d} vs fd {fd}"
            );
            yw += 0.0013;
        }
    }
}

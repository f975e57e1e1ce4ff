//! One test per finding: small hand-built results on either side of the paper's statement, and
//! `FINDINGS.md` / `findings.json` rendered from fixed results compared with the text the
//! findings gave when they were still part of the command-line tool.

use std::path::{Path, PathBuf};

use xwind_solver::outcome::{DerailmentMode, Limit};
use xwind_solver::{Criterion, RunStatus, Summary};

use super::*;
use crate::{Areas, Boundaries, Comparison, ComparisonRow, PointBoundaries, Study};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/findings")
        .join(name)
}

fn read(name: &str) -> String {
    std::fs::read_to_string(fixture(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A §4.1 run at wind `u` with max ΔV/V `unloading`, completed (a real summary underneath).
fn run(u: f64, unloading: f64) -> (f64, Summary) {
    let mut s: Summary = serde_json::from_str(&read("u24.summary.json")).unwrap();
    s.scenario.wind_speed_ms = u;
    s.outcome = RunStatus::Completed;
    s.criteria
        .get_mut(Criterion::Unloading.key())
        .unwrap()
        .value = Some(unloading);
    (u, s)
}

fn runs(unloading: [f64; 4]) -> Vec<(f64, Summary)> {
    SECTION_41_WINDS_MS
        .iter()
        .zip(unloading)
        .map(|(&u, x)| run(u, x))
        .collect()
}

/// Boundaries over `speeds` × `angles`, with (B_W, B_D) of each point, row-major.
fn boundaries(speeds: &[f64], angles: &[f64], b: &[(Option<f64>, Option<f64>)]) -> Boundaries {
    let mut out = Boundaries::from_json(&read("fig12a.boundaries.json")).unwrap();
    out.grid.vehicle_speed_kmh = speeds.to_vec();
    out.grid.attack_angle_deg = angles.to_vec();
    out.points = b
        .iter()
        .enumerate()
        .map(|(index, &(b_w_ms, b_d_ms))| PointBoundaries {
            index,
            speed_index: index / angles.len(),
            angle_index: index % angles.len(),
            vehicle_speed_kmh: speeds[index / angles.len()],
            attack_angle_deg: angles[index % angles.len()],
            runs: 0,
            stopped_runs: 0,
            diverged_winds_ms: Vec::new(),
            b_w_ms,
            b_d_ms,
            areas: Areas {
                safe_ms: None,
                warning_ms: None,
                derailment_ms: None,
                note: None,
            },
            criteria: Default::default(),
        })
        .collect();
    out
}

/// Boundaries at 300 km/h over the attack angles.
fn over_angle(angles: &[f64], b: &[(Option<f64>, Option<f64>)]) -> Boundaries {
    boundaries(&[300.0], angles, b)
}

/// A speed × wind study at 90° with Z_up `values[speed][wind]`, mm, and the LMA limit.
fn study(speeds: &[f64], winds: &[f64], values: &[&[f64]]) -> Study {
    let mut s = Study::from_json(&read("fig11.study.json")).unwrap();
    s.axes.vehicle_speed_kmh = speeds.to_vec();
    s.axes.attack_angle_deg = vec![90.0];
    s.axes.wind_speed_ms = winds.to_vec();
    let c = s.results.get_mut(Criterion::WheelRise.key()).unwrap();
    c.limit = Some(Limit::Upper(LMA_WHEEL_RISE_M * 1e3));
    c.values = Some(
        values
            .iter()
            .map(|v| vec![v.iter().map(|&x| Some(x)).collect()])
            .collect(),
    );
    s
}

/// A comparison row: criterion, mean U_cr, mean surplus to B_D, points with a value.
fn row(criterion: Criterion, mean: Option<f64>, surplus: Option<f64>) -> ComparisonRow {
    ComparisonRow {
        rank: 0,
        criterion: criterion.key().into(),
        mean_u_cr_ms: mean,
        mean_is_lower_bound: false,
        min_u_cr_ms: mean,
        max_u_cr_ms: mean,
        surplus_mean_ms: surplus,
        surplus_min_ms: surplus,
        points_with_value: usize::from(mean.is_some()),
        points_not_reached: usize::from(mean.is_none()),
        points_above_derailment: 0,
        points_unresolved: 0,
        surplus_points: usize::from(surplus.is_some()),
    }
}

fn comparison(rows: Vec<ComparisonRow>) -> Comparison {
    Comparison {
        name: "fig13".into(),
        points: 1,
        u_max_ms: 60.0,
        aero_estimate: true,
        criteria_filter: None,
        rows,
        note: String::new(),
    }
}

#[test]
fn f1_needs_overturning_at_24_ms() {
    let mut r = runs([0.3, 0.4, 0.5, 0.6]);
    let verdict = |r: &[(f64, Summary)]| f1_overturning(r, None).unwrap().verdict;
    assert_eq!(verdict(&r), Verdict::NotReproduced);
    r[3].1.outcome = RunStatus::Derailed {
        mode: DerailmentMode::Overturned,
        at_s: 1.0,
        wheel: "w1 L".into(),
    };
    assert_eq!(verdict(&r), Verdict::Reproduced);
    r[3].1.outcome = RunStatus::Derailed {
        mode: DerailmentMode::FlangeClimb,
        at_s: 1.0,
        wheel: "w1 L".into(),
    };
    assert_eq!(verdict(&r), Verdict::NotReproduced);
    assert!(f1_overturning(&r[..3], None).is_none(), "no run at 24 m/s");
}

#[test]
fn f2_needs_unloading_above_its_limit_at_every_wind() {
    let v = |x| f2_unloading_above_limit(&runs(x)).unwrap().verdict;
    assert_eq!(v([0.81, 0.9, 1.0, 1.0]), Verdict::Reproduced);
    assert_eq!(v([UNLOADING_LIMIT, 0.9, 1.0, 1.0]), Verdict::Partly);
    assert_eq!(v([0.5, 0.6, 0.7, UNLOADING_LIMIT]), Verdict::NotReproduced);
    assert!(f2_unloading_above_limit(&[]).is_none());
}

#[test]
fn f3_needs_lifted_wheels_above_16_ms() {
    let v = |x| f3_windward_wheels_lift(&runs(x)).unwrap().verdict;
    // 12 and 16 m/s do not count.
    assert_eq!(v([0.5, 0.6, 1.0, 1.0]), Verdict::Reproduced);
    assert_eq!(v([0.5, 0.6, 1.0, 0.998]), Verdict::Partly);
    assert_eq!(v([1.0, 1.0, 0.998, 0.998]), Verdict::NotReproduced);
    assert!(f3_windward_wheels_lift(&[]).is_none());
}

#[test]
fn f4_needs_roll_and_lateral_motion_beyond_the_papers() {
    let v = |roll: f64, lateral: f64| {
        let mut r = runs([0.5; 4]);
        r[3].1.peaks.carbody_roll_deg = roll;
        r[3].1.peaks.carbody_lateral_mm = lateral;
        f4_carbody_motion(&r).unwrap().verdict
    };
    assert_eq!(v(-3.1, 50.1), Verdict::Reproduced);
    assert_eq!(v(CARBODY_ROLL_DEG, 50.1), Verdict::Partly);
    assert_eq!(v(3.1, CARBODY_LATERAL_MM), Verdict::Partly);
    assert_eq!(
        v(CARBODY_ROLL_DEG, CARBODY_LATERAL_MM),
        Verdict::NotReproduced
    );
}

#[test]
fn f5_needs_the_lowest_boundaries_at_75_to_90_degrees() {
    let angles = [45.0, 60.0, 75.0, 90.0, 105.0];
    let v = |bw: [f64; 5], bd: [f64; 5]| {
        let b: Vec<_> = bw
            .iter()
            .zip(bd)
            .map(|(w, d)| (Some(*w), Some(d)))
            .collect();
        f5_worst_attack_angles(&over_angle(&angles, &b)).verdict
    };
    let ok_w = [30.0, 26.0, 24.0, 24.5, 27.0];
    let ok_d = [44.0, 38.0, 36.0, 35.0, 39.0];
    assert_eq!(v(ok_w, ok_d), Verdict::Reproduced);
    assert_eq!(v([30.0, 23.0, 24.0, 24.5, 27.0], ok_d), Verdict::Partly);
    assert_eq!(
        v(
            [30.0, 26.0, 24.0, 24.5, 23.0],
            [44.0, 38.0, 36.0, 35.0, 34.0]
        ),
        Verdict::NotReproduced
    );
}

#[test]
fn f6_needs_higher_boundaries_against_the_wind() {
    let angles = [45.0, 90.0, 135.0];
    let v = |at45: (Option<f64>, Option<f64>), at135: (Option<f64>, Option<f64>)| {
        let b = over_angle(&angles, &[at45, (Some(24.0), Some(36.0)), at135]);
        f6_against_the_wind_safer(&b).unwrap().verdict
    };
    let at45 = (Some(30.0), Some(44.0));
    assert_eq!(v(at45, (Some(42.0), None)), Verdict::Reproduced);
    assert_eq!(v(at45, (Some(42.0), Some(44.0))), Verdict::Partly);
    assert_eq!(v(at45, (Some(30.0), Some(43.0))), Verdict::NotReproduced);
    let no_135 = over_angle(&[45.0, 90.0], &[at45, at45]);
    assert!(f6_against_the_wind_safer(&no_135).is_none());
}

#[test]
fn f7_needs_wheel_rise_beyond_its_limit_above_25_ms_at_every_speed() {
    let winds = [20.0, 25.0, 27.5, 30.0];
    let v = |slow: &[f64], fast: &[f64]| {
        f7_wheel_rise_above_25(&study(&[200.0, 300.0], &winds, &[slow, fast])).verdict
    };
    let lma = LMA_WHEEL_RISE_M * 1e3;
    let fast = [5.0, 30.0, 40.0, 50.0];
    assert_eq!(v(&[1.0, 10.0, 28.3, 40.0], &fast), Verdict::Reproduced);
    assert_eq!(v(&[1.0, 10.0, lma, 40.0], &fast), Verdict::Partly);
    assert_eq!(v(&[1.0, 10.0, 20.0, lma], &fast), Verdict::NotReproduced);
    let f = f7_wheel_rise_above_25(&study(&[200.0], &winds, &[&fast]));
    assert!(
        f.paper.contains("(28.272 mm) for U > 25 m/s"),
        "{}",
        f.paper
    );
}

#[test]
fn wheel_rise_verdict_needs_a_grid_fine_enough_to_test_the_claim() {
    let fine = [25.0, 27.5, 30.0, 32.5];
    let (v, _) = wheel_rise_verdict(&[(200.0, Some(27.5)), (300.0, Some(25.0))], &fine);
    assert_eq!(v, Verdict::Reproduced);
    let (v, _) = wheel_rise_verdict(&[(200.0, Some(32.5)), (300.0, Some(27.5))], &fine);
    assert_eq!(v, Verdict::Partly);
    let (v, _) = wheel_rise_verdict(&[(200.0, None), (300.0, Some(27.5))], &fine);
    assert_eq!(v, Verdict::NotReproduced);
    // The quick grid (10, 25, 40 m/s) cannot tell 25 from 40 m/s.
    let (v, text) = wheel_rise_verdict(&[(200.0, Some(40.0))], &[10.0, 25.0, 40.0]);
    assert_eq!(v, Verdict::Partly);
    assert!(
        text.contains("cannot separate 25 m/s from 40 m/s"),
        "{text}"
    );
}

#[test]
fn f8_needs_both_boundaries_to_decrease_with_speed() {
    let speeds = [200.0, 300.0, 400.0];
    let v = |bw: [f64; 3], bd: [Option<f64>; 3]| {
        let b: Vec<_> = bw.iter().zip(bd).map(|(w, d)| (Some(*w), d)).collect();
        f8_boundaries_decrease_with_speed(&boundaries(&speeds, &[90.0], &b)).verdict
    };
    let bd = [Some(43.0), Some(36.0), Some(32.0)];
    assert_eq!(v([30.0, 24.0, 21.0], bd), Verdict::Reproduced);
    // A rise within the slack still counts as decreasing; beyond it does not.
    assert_eq!(
        v([30.0, 24.0, 24.0 + DECREASE_SLACK_MS], bd),
        Verdict::Reproduced
    );
    assert_eq!(v([30.0, 24.0, 24.6], bd), Verdict::Partly);
    assert_eq!(
        v([30.0, 24.0, 24.6], [Some(43.0), None, Some(32.0)]),
        Verdict::NotReproduced
    );
}

#[test]
fn f9_needs_unloading_lowest() {
    let v = |order: [Criterion; 3]| {
        let rows = order
            .iter()
            .zip([20.0, 22.0, 24.0])
            .map(|(c, u)| row(*c, Some(u), Some(40.0 - u)))
            .chain([row(Criterion::Nadal, None, None)])
            .collect();
        f9_unloading_most_conservative(&comparison(rows)).verdict
    };
    use Criterion::{Nadal, Overturning, Prudhomme, Unloading};
    assert_eq!(v([Unloading, Overturning, Prudhomme]), Verdict::Reproduced);
    assert_eq!(v([Overturning, Unloading, Prudhomme]), Verdict::Partly);
    assert_eq!(
        v([Overturning, Prudhomme, Unloading]),
        Verdict::NotReproduced
    );
    // A criterion without a value is not ranked, even listed first.
    let rows = vec![
        row(Nadal, None, None),
        row(Unloading, Some(20.0), Some(16.0)),
    ];
    assert_eq!(
        f9_unloading_most_conservative(&comparison(rows)).verdict,
        Verdict::Reproduced
    );
}

#[test]
fn f10_needs_contact_position_closest_below_derailment() {
    let v = |ycon_surplus: Option<f64>| {
        let rows = vec![
            row(Criterion::Unloading, Some(24.0), Some(12.0)),
            row(Criterion::AxleSum, Some(35.0), Some(1.0)),
            row(Criterion::ContactPosition, Some(35.5), ycon_surplus),
            row(Criterion::Derailment, Some(36.0), Some(0.0)),
        ];
        f10_contact_position_closest_to_derailment(&comparison(rows)).verdict
    };
    assert_eq!(v(Some(0.5)), Verdict::Reproduced);
    assert_eq!(v(Some(1.5)), Verdict::NotReproduced);
    assert_eq!(
        v(Some(-0.5)),
        Verdict::NotReproduced,
        "above B_D on average"
    );
    assert_eq!(v(None), Verdict::NotReproduced);
}

/// The fixed results: the §4.1 runs, Fig. 11 and Figs. 12a/12b of a paper run (no Fig. 13: F9
/// and F10 compare on Fig. 12a's grid).
fn paper_results() -> PaperResults {
    PaperResults {
        runs: SECTION_41_WINDS_MS
            .iter()
            .map(|&u| {
                let s = serde_json::from_str(&read(&format!("u{u}.summary.json"))).unwrap();
                (u, s)
            })
            .collect(),
        fig11: Some(Study::from_json(&read("fig11.study.json")).unwrap()),
        fig12a: Some(Boundaries::from_json(&read("fig12a.boundaries.json")).unwrap()),
        fig12b: Some(Boundaries::from_json(&read("fig12b.boundaries.json")).unwrap()),
        fig13: None,
    }
}

/// The fixed results changed so that other branches of the texts are taken: a derailment at
/// 24 m/s, lifted wheels, B_W not reached at 135°, B_D rising with the speed.
fn changed_results() -> PaperResults {
    let mut r = paper_results();
    for (u, s) in r.runs.iter_mut() {
        let v = match *u as i64 {
            12 => 0.85,
            16 => 0.9,
            20 => 1.0,
            _ => 0.95,
        };
        s.criteria
            .get_mut(Criterion::Unloading.key())
            .unwrap()
            .value = Some(v);
        if *u == 24.0 {
            s.outcome = RunStatus::Derailed {
                mode: DerailmentMode::Overturned,
                at_s: 1.23,
                wheel: "w1 L".into(),
            };
            s.peaks.carbody_roll_deg = 2.5;
            s.peaks.carbody_lateral_mm = 60.0;
        }
    }
    r.fig12b.as_mut().unwrap().points[6].b_w_ms = None;
    r.fig12a.as_mut().unwrap().points[1].b_d_ms = Some(50.0);
    r
}

/// Compare with a stored file (`XWIND_BLESS=1` rewrites it).
fn same_as_stored(name: &str, actual: &str) {
    if std::env::var_os("XWIND_BLESS").is_some() {
        std::fs::write(fixture(name), actual).unwrap();
    }
    let expected = read(name);
    assert!(
        expected == actual,
        "{name} differs:\n--- expected\n{expected}\n--- actual\n{actual}"
    );
}

#[test]
fn findings_md_and_json_are_those_of_the_command_line_tool() {
    let f = findings(&paper_results());
    assert_eq!(f.len(), 10);
    same_as_stored("expected_paper.md", &markdown(&f, false, true));
    same_as_stored(
        "expected_paper.json",
        &serde_json::to_string_pretty(&f).unwrap(),
    );
    let f = findings(&changed_results());
    same_as_stored("expected_changed.md", &markdown(&f, true, false));
    same_as_stored(
        "expected_changed.json",
        &serde_json::to_string_pretty(&f).unwrap(),
    );
}

//! Warm start across the grid: grid points are searched in steps of a hierarchical (bisecting)
//! order, and each point gets, per criterion, a predicted critical speed interpolated from the
//! points of earlier steps around it ([`crate::search::Hint`]).
//!
//! # Order
//! Two words: an index of a grid axis has an *axis level*; a grid point has a *step*, its place
//! in the search order (a step holds the points that may be searched together).
//! On each grid axis (speeds, angles) the two ends have level 0; the middle index of a span
//! between two indices of lower level gets the next level (9 speeds: ends 0, then 4, then 2 and
//! 6, then the odd ones). The grid is searched row by row (a row: one vehicle speed), the rows in
//! order of speed level (the two end speeds, the middle one, …), and in a row its two end angles
//! first, then the others bisecting the angle spans: the step is the angle level plus the speed
//! level times (largest angle level + 1); the four corners are step 0, searched from scratch. The
//! ends of a row are predicted along speed from the rows of lower level; its other points along
//! angle from the row's solved points, or, for a criterion not reached at an end of the row,
//! along speed. Through the load index (below) the predictions along angle are the most accurate
//! ones (measurements: `docs/DESIGN-NOTES.md`).
//!
//! A point is searched once every point it may be predicted from has finished
//! ([`Schedule::dependencies`], all of earlier steps; the executor starts the ready point of
//! lowest step first), so its prediction does not depend on timing, and the results do not depend
//! on the thread count or on interruptions.
//!
//! # Prediction
//! Along its line (the other coordinate fixed), by the Lagrange polynomial through indices of
//! lower axis level that have a converged result for the criterion: the nearest on each side and
//! the next nearest (a straight line when there is no third); those points belong to earlier
//! steps. There is no extrapolation: without a result on both sides there is no prediction.
//!
//! Interpolation is in the axis values (km/h, degrees) of the middles of the converged brackets
//! (U_cr is their upper end, up to a tolerance above the crossing); points where the criterion
//! has no converged result (not reached, above derailment, exceeded at U_min, diverged) are
//! skipped.
//!
//! # Load index
//! What is interpolated is not the critical wind speed itself but a steady wind-load index at it
//! ([`LoadIndex`]; for the solver, the aerodynamic overturning moment about the leeward rail,
//! `xwind_solver::SteadyOverturning`, Eqs. 26–33): the index of each node at its critical speed is
//! interpolated to the point and inverted there for the wind speed. A criterion is reached at
//! roughly the same load wherever it is reached, while the wind speed that produces that load
//! changes sharply with the attack angle (through V_res² and β); the predictions of the index
//! are far closer than those of the critical speeds (`docs/DESIGN-NOTES.md`). Where the index does not increase with the wind over the search range at the point, the
//! critical speeds are interpolated directly (synthetic simulators offer no index by default).
//!
//! # Probe distance
//! The first probes lie δ on either side of the prediction. For a quadratic prediction δ is half
//! the difference between it and the straight line through the two points either side (the
//! classic error indicator of an interpolation: the difference to the next lower order); for a
//! straight line, a tenth of the difference of its two values (both as wind speeds at the point:
//! with a load index, the nodes' loads inverted there). δ is never below 0.45·tol, so that an
//! exact prediction is bracketed within the tolerance by two runs; a wrong one costs a doubling
//! of δ per probe until the crossing is bracketed (what was tried instead:
//! `docs/DESIGN-NOTES.md`).

use std::collections::BTreeMap;

use crate::grid::GridPoint;
use crate::search::{CriticalSpeed, Hint, SearchConfig, SearchStatus};

/// Probe distance of a straight-line prediction as a fraction of the range of the stencil values.
const STEP_PER_SPREAD: f64 = 0.1;
/// Probe distance as a fraction of the difference between the quadratic and straight-line
/// predictions.
const STEP_PER_ORDER_DIFFERENCE: f64 = 0.5;
/// Smallest probe distance, in tolerances (two probes bracket an exact prediction within it).
const MIN_STEP_PER_TOL: f64 = 0.45;

/// Level of every index of an axis of `n` values: the ends 0, the middle of a span between
/// indices of lower levels one more than the span's.
fn axis_levels(n: usize) -> Vec<u32> {
    fn bisect(a: usize, b: usize, level: u32, out: &mut Vec<u32>) {
        if b < a + 2 {
            return;
        }
        let m = (a + b) / 2;
        out[m] = level;
        bisect(a, m, level + 1, out);
        bisect(m, b, level + 1, out);
    }
    let mut out = vec![0; n];
    if n > 2 {
        bisect(0, n - 1, 1, &mut out);
    }
    out
}

/// Lagrange weights at `x` through the nodes `(point, coordinate)`.
fn lagrange(x: f64, nodes: &[(usize, f64)]) -> Vec<(usize, f64)> {
    nodes
        .iter()
        .map(|&(p, xp)| {
            let w: f64 = nodes
                .iter()
                .filter(|&&(q, _)| q != p)
                .map(|&(_, xq)| (x - xq) / (xp - xq))
                .product();
            (p, w)
        })
        .collect()
}

/// A line of the grid through a point, along one axis: the point's coordinate on the axis and
/// the points of earlier steps on the line, nearest first (ties: the lower coordinate).
#[derive(Debug, Clone)]
struct Line {
    /// The point's coordinate (km/h or degrees).
    x: f64,
    /// (point index, coordinate), nearest first.
    nodes: Vec<(usize, f64)>,
}

/// The search order of a grid and the lines along which every point is predicted.
#[derive(Debug, Clone)]
pub struct Schedule {
    /// Point indices (row-major) per step, ascending; empty steps dropped.
    steps: Vec<Vec<usize>>,
    /// Per point: its step (position in `steps`).
    step_of: Vec<usize>,
    /// Per point: the lines to predict it along, in order of preference (none at step 0).
    lines: Vec<Vec<Line>>,
    /// Per point: (vehicle speed km/h, attack angle °), where a node's load index is taken
    /// (empty for a cold schedule, which has no lines).
    at: Vec<(f64, f64)>,
}

/// A steady wind-load index at a grid point: a function of the wind speed that the critical
/// condition of a criterion depends on far more smoothly across the grid than the critical wind
/// speed does (e.g. the aerodynamic overturning moment). It must increase with the wind speed at
/// the point over the search range for predictions to use it.
pub trait LoadIndex: Sync {
    /// The index at vehicle speed `speed_kmh`, attack angle `angle_deg` and wind `wind_ms`.
    fn load(&self, speed_kmh: f64, angle_deg: f64, wind_ms: f64) -> f64;
}

impl LoadIndex for xwind_solver::SteadyOverturning {
    fn load(&self, speed_kmh: f64, angle_deg: f64, wind_ms: f64) -> f64 {
        self.moment(speed_kmh, wind_ms, angle_deg)
    }
}

/// Samples of the index over the search range when checking that it increases at a point.
const MONOTONE_SAMPLES: usize = 64;

/// The wind speeds of a load index at one point: its inverse over [lo, hi], where it increases.
struct Inverse<'a> {
    index: &'a dyn LoadIndex,
    at: (f64, f64),
    range: (f64, f64),
    values: (f64, f64),
}

impl<'a> Inverse<'a> {
    /// None when the index does not increase strictly over [lo, hi] at `at` (or is not finite).
    fn new(index: &'a dyn LoadIndex, at: (f64, f64), lo: f64, hi: f64) -> Option<Self> {
        let f = |u: f64| index.load(at.0, at.1, u);
        let first = f(lo);
        if !first.is_finite() {
            return None;
        }
        let mut prev = first;
        for i in 1..=MONOTONE_SAMPLES {
            let v = f(lo + (hi - lo) * i as f64 / MONOTONE_SAMPLES as f64);
            if !(v.is_finite() && v > prev) {
                return None;
            }
            prev = v;
        }
        Some(Inverse {
            index,
            at,
            range: (lo, hi),
            values: (first, prev),
        })
    }

    /// The wind speed with index `load`, by bisection; None outside the range's values.
    fn wind(&self, load: f64) -> Option<f64> {
        if !(load >= self.values.0 && load <= self.values.1) {
            return None;
        }
        // 60 halvings (no tolerance): the bracket shrinks to the last bits of the range.
        let (a, b) = xwind_solver::roots::bisect(self.range.0, self.range.1, 60, 0.0, |m| {
            self.index.load(self.at.0, self.at.1, m) < load
        });
        Some(0.5 * (a + b))
    }
}

impl Schedule {
    /// The hierarchical order of a `speeds × angles` grid (row-major point indices).
    pub fn new(speeds_kmh: &[f64], angles_deg: &[f64]) -> Schedule {
        let (sl, al) = (axis_levels(speeds_kmh.len()), axis_levels(angles_deg.len()));
        let na = angles_deg.len();
        let n = speeds_kmh.len() * na;
        let mut by_step: Vec<Vec<usize>> = Vec::new();
        let mut lines = vec![Vec::new(); n];
        let mut at = Vec::with_capacity(n);
        // Nodes of lower axis level than `level` along an axis, nearest to index `i` first.
        let nodes =
            |values: &[f64], levels: &[u32], i: usize, level: u32, at: &dyn Fn(usize) -> usize| {
                let mut near: Vec<usize> =
                    (0..values.len()).filter(|&j| levels[j] < level).collect();
                near.sort_by_key(|&j| (j.abs_diff(i), j));
                Line {
                    x: values[i],
                    nodes: near.into_iter().map(|j| (at(j), values[j])).collect(),
                }
            };
        let steps_per_row = al.iter().copied().max().unwrap_or(0) as usize + 1;
        for (si, &ls) in sl.iter().enumerate() {
            for (ai, &la) in al.iter().enumerate() {
                let p = si * na + ai;
                at.push((speeds_kmh[si], angles_deg[ai]));
                // Rows by speed level; in a row its two end angles first, then the others
                // bisecting the angle spans (step = speed level · steps_per_row + angle level).
                let step = ls as usize * steps_per_row + la as usize;
                if by_step.len() <= step {
                    by_step.resize(step + 1, Vec::new());
                }
                by_step[step].push(p);
                // Interior points of a row along angle, with the row's solved points; failing
                // that (a criterion not reached at an end of the row), along speed with the
                // rows of lower level. The row ends along speed.
                if la > 0 {
                    lines[p].push(nodes(angles_deg, &al, ai, la, &|j| si * na + j));
                }
                if ls > 0 {
                    lines[p].push(nodes(speeds_kmh, &sl, si, ls, &|j| j * na + ai));
                }
            }
        }
        by_step.retain(|l| !l.is_empty());
        let mut step_of = vec![0; n];
        for (l, pts) in by_step.iter().enumerate() {
            for &p in pts {
                step_of[p] = l;
            }
        }
        Schedule {
            steps: by_step,
            step_of,
            lines,
            at,
        }
    }

    /// Every point in one step: no warm start (a cold search at every point).
    pub fn cold(points: usize) -> Schedule {
        Schedule {
            steps: vec![(0..points).collect()],
            step_of: vec![0; points],
            lines: vec![Vec::new(); points],
            at: Vec::new(),
        }
    }

    /// Point indices per step (steps of the search order, not axis levels), in the order they
    /// are searched.
    pub fn levels(&self) -> &[Vec<usize>] {
        &self.steps
    }

    /// The step of a point (its position in [`Self::levels`]).
    pub fn level(&self, point: usize) -> usize {
        self.step_of[point]
    }

    /// The points a point's prediction may use (every node of its lines, all of earlier steps):
    /// it can be searched once these have finished.
    pub fn dependencies(&self, point: usize) -> Vec<usize> {
        let mut d: Vec<usize> = self.lines[point]
            .iter()
            .flat_map(|l| l.nodes.iter().map(|n| n.0))
            .collect();
        d.sort_unstable();
        d.dedup();
        d
    }

    /// The predictions for `point` (configuration order) from the results of the finished points
    /// `solved` (indexed by point, each [`crate::PointSearch::results_map`]; every point of
    /// [`Self::dependencies`] must be there). With a load index that
    /// increases with the wind at the point, the index at the neighbours' critical speeds is
    /// interpolated and inverted at the point (module docs); otherwise the critical speeds
    /// themselves.
    pub fn hints(
        &self,
        point: &GridPoint,
        config: &SearchConfig,
        solved: &[Option<&BTreeMap<String, CriticalSpeed>>],
        index: Option<&dyn LoadIndex>,
    ) -> Vec<Option<Hint>> {
        let lines = &self.lines[point.index];
        let inverse = index.and_then(|ix| {
            Inverse::new(
                ix,
                (point.vehicle_speed_kmh, point.attack_angle_deg),
                config.u_min_ms,
                config.u_max_ms,
            )
        });
        // The middle of a converged bracket: U_cr (its upper end) is up to a tolerance above
        // the crossing, the middle is the unbiased estimate.
        let converged = |p: usize, key: &str| {
            let cs = solved[p]?.get(key)?;
            let (lo, hi) = (cs.lo_ms?, cs.hi_ms?);
            (cs.status == SearchStatus::Converged).then_some(0.5 * (lo + hi))
        };
        // (point, axis coordinate, value to interpolate) → the interpolated value.
        let predict = |x: f64, nodes: &[(usize, f64, f64)]| -> f64 {
            let at: Vec<(usize, f64)> = nodes.iter().map(|&(p, xp, _)| (p, xp)).collect();
            lagrange(x, &at)
                .iter()
                .zip(nodes)
                .map(|(&(_, w), &(_, _, u))| w * u)
                .sum()
        };
        // Prediction and probe distance from nodes carrying the values to interpolate, mapped
        // back to a wind speed by `wind`.
        let from = |x: f64, nodes: &[(usize, f64, f64)], wind: &dyn Fn(f64) -> Option<f64>| {
            let u = wind(predict(x, nodes))?;
            let step = if nodes.len() == 3 {
                STEP_PER_ORDER_DIFFERENCE * (u - wind(predict(x, &nodes[..2]))?).abs()
            } else {
                STEP_PER_SPREAD * (wind(nodes[0].2)? - wind(nodes[1].2)?).abs()
            };
            Some((u, step))
        };
        // Along a line: the (up to) three nearest nodes with a converged result.
        let hint = |line: &Line, key: &str| -> Option<Hint> {
            // Interpolation only: the nearest node with a result on each side, then the next
            // nearest (extrapolated predictions cost more runs than they save).
            let available: Vec<(usize, f64, f64)> = line
                .nodes
                .iter()
                .filter_map(|&(p, xp)| Some((p, xp, converged(p, key)?)))
                .collect();
            let below = available.iter().position(|n| n.1 < line.x)?;
            let above = available.iter().position(|n| n.1 > line.x)?;
            let third = (0..available.len()).find(|&i| i != below && i != above);
            let mut nodes = vec![available[below.min(above)], available[below.max(above)]];
            nodes.extend(third.map(|i| available[i]));
            let by_load = inverse.as_ref().and_then(|inv| {
                // The load index of each node at its own coordinates.
                let loads: Vec<(usize, f64, f64)> = nodes
                    .iter()
                    .map(|&(p, xp, u)| {
                        let (speed_kmh, angle_deg) = self.at[p];
                        (p, xp, inv.index.load(speed_kmh, angle_deg, u))
                    })
                    .collect();
                from(line.x, &loads, &|l| inv.wind(l))
            });
            let (wind, step) = by_load.or_else(|| from(line.x, &nodes, &Some))?;
            (wind.is_finite() && wind > 0.0).then_some(Hint {
                wind_ms: wind,
                step_ms: step.max(MIN_STEP_PER_TOL * config.tolerance_ms),
            })
        };
        config
            .criteria
            .iter()
            .map(|key| lines.iter().find_map(|l| hint(l, key)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Index(fn(f64, f64, f64) -> f64);
    impl LoadIndex for Index {
        fn load(&self, v: f64, a: f64, u: f64) -> f64 {
            (self.0)(v, a, u)
        }
    }

    #[test]
    fn a_load_index_is_inverted_where_it_increases_and_refused_elsewhere() {
        // V_res²-like index: inverted to 1e-9 m/s; values outside the range have no wind.
        let sq = Index(|v, _, u| (v / 3.6 + 0.3 * u).powi(2) + u * u);
        let inv = Inverse::new(&sq, (300.0, 90.0), 0.0, 60.0).expect("increasing");
        for u in [0.0, 0.1, 17.3, 42.0, 60.0] {
            let w = inv.wind(sq.load(300.0, 90.0, u)).unwrap();
            assert!((w - u).abs() < 1e-9, "{w} vs {u}");
        }
        assert!(inv.wind(sq.load(300.0, 90.0, 60.5)).is_none());
        assert!(inv.wind(-1.0).is_none() && inv.wind(f64::NAN).is_none());
        // Not increasing somewhere in the range, or not finite: no inverse (plain predictions).
        let wavy = Index(|_, _, u| u + 8.0 * (u / 4.0).sin());
        assert!(Inverse::new(&wavy, (300.0, 90.0), 0.0, 60.0).is_none());
        let flat = Index(|_, _, u| u.min(30.0));
        assert!(Inverse::new(&flat, (300.0, 90.0), 0.0, 60.0).is_none());
        let nan = Index(|_, _, u| if u > 50.0 { f64::NAN } else { u });
        assert!(Inverse::new(&nan, (300.0, 90.0), 0.0, 60.0).is_none());
    }

    #[test]
    fn the_models_overturning_moment_increases_with_the_wind_over_the_paper_grid() {
        // The solver's load index must be usable at every point of the paper's maps.
        let m = xwind_solver::SteadyOverturning::new(&xwind_solver::Model::default_model());
        for v in [200.0, 300.0, 400.0] {
            for a in [45.0, 90.0, 135.0] {
                assert!(
                    Inverse::new(&m, (v, a), 0.0, 60.0).is_some(),
                    "{v} km/h, {a}°"
                );
            }
        }
    }

    #[test]
    fn nine_values_bisect_in_four_levels() {
        assert_eq!(axis_levels(9), [0, 3, 2, 3, 1, 3, 2, 3, 0]);
        assert_eq!(axis_levels(7), [0, 2, 3, 1, 2, 3, 0]);
        assert_eq!(axis_levels(2), [0, 0]);
        assert_eq!(axis_levels(1), [0]);
    }

    #[test]
    fn every_line_node_is_searched_earlier_and_quadratics_are_reproduced() {
        let speeds = [
            200.0, 225.0, 250.0, 275.0, 300.0, 325.0, 350.0, 375.0, 400.0,
        ];
        let angles = [45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0];
        let s = Schedule::new(&speeds, &angles);
        let mut all = s.levels().concat();
        all.sort_unstable();
        assert_eq!(
            all,
            (0..63).collect::<Vec<_>>(),
            "every point scheduled once"
        );
        assert_eq!(s.levels()[0], [0, 6, 56, 62], "the four corners first");
        assert_eq!(
            s.levels().len(),
            16,
            "rows of 4 speed levels, each in 4 angle steps"
        );
        for (p, lines) in s.lines.iter().enumerate() {
            assert_eq!(lines.is_empty(), s.level(p) == 0);
            for line in lines {
                assert!(line.nodes.len() >= 2);
                for &(q, _) in &line.nodes {
                    assert!(s.level(q) < s.level(p), "node {q} of {p}");
                }
            }
        }
        // The Lagrange weights reproduce a quadratic through any three nodes (also beyond them).
        let f = |x: f64| 1e-3 * x * x - 0.7 * x + 12.0;
        for x in [225.0, 325.0, 410.0] {
            let nodes = [(0, 200.0), (1, 250.0), (2, 300.0)];
            let p: f64 = lagrange(x, &nodes)
                .iter()
                .map(|&(i, w)| w * f(nodes[i].1))
                .sum();
            assert!((p - f(x)).abs() < 1e-9, "x = {x}");
        }
        // 225 km/h at 45° (speed level 3, a row end): only along speed, 200 and 250 km/h first.
        assert_eq!(s.lines[7].len(), 1);
        let first: Vec<usize> = s.lines[7][0].nodes.iter().map(|n| n.0).collect();
        assert_eq!(&first[..3], [0, 14, 28]);
        assert_eq!(s.level(7), 3 * 4);
        // 325 km/h at 120° (speed level 3, angle level 3): along angle in its row, through 105°,
        // 135° and 90°; failing that along speed at 120°, through 300, 350 and 250 km/h. It waits
        // for the five points of angle level < 3 in its row and the five of speed level < 3 at
        // 120°, nothing else.
        let first: Vec<usize> = s.lines[40][0].nodes.iter().map(|n| n.0).take(3).collect();
        assert_eq!(first, [39, 41, 38]);
        let first: Vec<usize> = s.lines[40][1].nodes.iter().map(|n| n.0).take(3).collect();
        assert_eq!(first, [33, 47, 19]);
        assert_eq!(s.dependencies(40), [5, 19, 33, 35, 36, 38, 39, 41, 47, 61]);
        assert_eq!(s.level(40), 3 * 4 + 3);
        // 200 km/h at 60° (end speed, angle level 2): along angle at 200 km/h.
        let first: Vec<usize> = s.lines[1][0].nodes.iter().map(|n| n.0).take(3).collect();
        assert_eq!(first, [0, 3, 6]);
        assert_eq!(s.level(1), 2);
    }
}

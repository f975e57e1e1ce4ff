//! Warm start across the grid: grid points are searched in levels of a hierarchical (bisecting)
//! order, and each point of a level gets, per criterion, a predicted critical speed
//! interpolated from the points of lower levels around it ([`crate::search::Hint`]).
//!
//! # Order
//! On each grid axis (speeds, angles) the two ends have level 0; the middle index of a span
//! between two indices of lower level gets the next level (9 speeds: ends 0, then 4, then 2 and
//! 6, then the odd ones). The critical speeds vary smoothly with the vehicle speed and sharply
//! with the attack angle, so most points are predicted along speed: first the rows of the two end
//! speeds, along angle (step = angle level; the four corners are step 0, searched from scratch),
//! then every other speed along speed at its angle (step = largest angle level + speed level).
//! A point is searched once every point it may be predicted from has finished
//! ([`Schedule::dependencies`], all of earlier steps; the executor starts the ready point of
//! lowest step first), so its prediction does not depend on timing, and the results do not depend
//! on the thread count or on interruptions. (Predicting along both axes in alternating steps, with
//! the middle speeds' rows also along angle, took as many runs on fig13: 27.0 against 26.9 per
//! point.)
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
//! # Probe distance
//! The first probes lie δ on either side of the prediction. For a quadratic prediction δ is half
//! the difference between it and the straight line through the two points either side (the
//! classic error indicator of an interpolation: the difference to the next lower order); for a
//! straight line, a tenth of the difference of its two values. δ is never below 0.45·tol, so that an exact prediction is bracketed within the
//! tolerance by two runs; a wrong one costs a doubling of δ per probe until the crossing is
//! bracketed. (A Newton step with the margin slope of the neighbours' final brackets was tried
//! instead of the doubling: those 0.1 m/s brackets give too noisy a slope, and fig12a took 26.9
//! instead of 24.6 runs per point.)

use crate::boundaries::PointBoundaries;
use crate::grid::GridPoint;
use crate::search::{Hint, SearchConfig, SearchStatus};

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
    levels: Vec<Vec<usize>>,
    /// Per point: its step (position in `levels`).
    level_of: Vec<usize>,
    /// Per point: the line to predict it along (none at step 0).
    lines: Vec<Vec<Line>>,
}

impl Schedule {
    /// The hierarchical order of a `speeds × angles` grid (row-major point indices).
    pub fn new(speeds_kmh: &[f64], angles_deg: &[f64]) -> Schedule {
        let (sl, al) = (axis_levels(speeds_kmh.len()), axis_levels(angles_deg.len()));
        let na = angles_deg.len();
        let n = speeds_kmh.len() * na;
        let mut by_level: Vec<Vec<usize>> = Vec::new();
        let mut lines = vec![Vec::new(); n];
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
        let max_la = al.iter().copied().max().unwrap_or(0) as usize;
        for (si, &ls) in sl.iter().enumerate() {
            for (ai, &la) in al.iter().enumerate() {
                let p = si * na + ai;
                // The end speeds first, along angle (step = angle level); then every other
                // speed along speed at its angle (step = max angle level + speed level).
                let step = if ls == 0 {
                    la as usize
                } else {
                    max_la + ls as usize
                };
                if by_level.len() <= step {
                    by_level.resize(step + 1, Vec::new());
                }
                by_level[step].push(p);
                if ls > 0 {
                    lines[p].push(nodes(speeds_kmh, &sl, si, ls, &|j| j * na + ai));
                } else if la > 0 {
                    lines[p].push(nodes(angles_deg, &al, ai, la, &|j| si * na + j));
                }
            }
        }
        by_level.retain(|l| !l.is_empty());
        let mut level_of = vec![0; n];
        for (l, pts) in by_level.iter().enumerate() {
            for &p in pts {
                level_of[p] = l;
            }
        }
        Schedule {
            levels: by_level,
            level_of,
            lines,
        }
    }

    /// Every point in one level: no warm start (a cold search at every point).
    pub fn cold(points: usize) -> Schedule {
        Schedule {
            levels: vec![(0..points).collect()],
            level_of: vec![0; points],
            lines: vec![Vec::new(); points],
        }
    }

    /// Point indices per level, in the order they are searched.
    pub fn levels(&self) -> &[Vec<usize>] {
        &self.levels
    }

    /// The step of a point (its position in [`Self::levels`]).
    pub fn level(&self, point: usize) -> usize {
        self.level_of[point]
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

    /// The predictions for `point` (configuration order) from the finished points `solved`
    /// (indexed by point; every point of a lower level must be there).
    pub fn hints(
        &self,
        point: &GridPoint,
        config: &SearchConfig,
        solved: &[Option<PointBoundaries>],
    ) -> Vec<Option<Hint>> {
        let lines = &self.lines[point.index];
        // The middle of a converged bracket: U_cr (its upper end) is up to a tolerance above
        // the crossing, the middle is the unbiased estimate.
        let converged = |p: usize, key: &str| {
            let cs = solved[p].as_ref()?.criteria.get(key)?;
            let (lo, hi) = (cs.lo_ms?, cs.hi_ms?);
            (cs.status == SearchStatus::Converged).then_some(0.5 * (lo + hi))
        };
        let predict = |x: f64, nodes: &[(usize, f64, f64)]| -> f64 {
            let at: Vec<(usize, f64)> = nodes.iter().map(|&(p, xp, _)| (p, xp)).collect();
            lagrange(x, &at)
                .iter()
                .zip(nodes)
                .map(|(&(_, w), &(_, _, u))| w * u)
                .sum()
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
            let wind = predict(line.x, &nodes);
            let step = if nodes.len() == 3 {
                STEP_PER_ORDER_DIFFERENCE * (wind - predict(line.x, &nodes[..2])).abs()
            } else {
                let (a, b) = (nodes[0].2, nodes[1].2);
                STEP_PER_SPREAD * (a - b).abs()
            };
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
            7,
            "end-speed rows in 4 steps, then 3 speed levels"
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
        // 225 km/h at 45° (speed level 3, angle level 0): along speed, 200 and 250 km/h first.
        let first: Vec<usize> = s.lines[7][0].nodes.iter().map(|n| n.0).collect();
        assert_eq!(&first[..3], [0, 14, 28]);
        // 325 km/h at 120°: along speed at 120°, through 300, 350 and 250 km/h; it waits for
        // the five points of speed level < 3 at 120° (step ≤ 5), nothing else.
        let first: Vec<usize> = s.lines[40][0].nodes.iter().map(|n| n.0).take(3).collect();
        assert_eq!(first, [33, 47, 19]);
        assert_eq!(s.dependencies(40), [5, 19, 33, 47, 61]);
        // 200 km/h at 60° (end speed, angle level 2): along angle at 200 km/h.
        let first: Vec<usize> = s.lines[1][0].nodes.iter().map(|n| n.0).take(3).collect();
        assert_eq!(first, [0, 3, 6]);
        assert_eq!(s.level(1), 2);
        assert_eq!(s.level(40), 3 + 3);
    }
}

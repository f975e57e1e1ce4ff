//! Ranking of the criteria by conservativeness (`xwind compare`, SPEC §6; paper §5): for each
//! criterion its mean U_cr over the grid and its safety surplus U_cr,derailment − U_cr,c (mean and
//! minimum over the grid). The most conservative criterion (lowest mean U_cr) comes first.
//!
//! **Treatment of points without a number.** A criterion *not reached below U_max* counts as U_max
//! in its mean U_cr, which is then a lower bound (marked `≥`); a criterion *unresolved* at a point
//! (diverged in bracket) is left out there. The surplus is taken only at points where both the
//! criterion and `derailment` have a U_cr. The counts of each kind are part of every row.

use serde::{Deserialize, Serialize};

use crate::boundaries::{Boundaries, DERAILMENT_CRITERION};
use crate::search::SearchStatus;

/// One criterion's line of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComparisonRow {
    /// 1 = most conservative (lowest mean U_cr).
    pub rank: usize,
    /// Criterion key.
    pub criterion: String,
    /// Mean U_cr over the grid, m/s (not-reached points counted as U_max; `null`: no point has a
    /// value).
    pub mean_u_cr_ms: Option<f64>,
    /// `true` when not-reached points were counted as U_max (the true mean is higher).
    pub mean_is_lower_bound: bool,
    /// Smallest U_cr over the grid, m/s.
    pub min_u_cr_ms: Option<f64>,
    /// Largest U_cr over the grid (not reached: U_max), m/s.
    pub max_u_cr_ms: Option<f64>,
    /// Mean safety surplus U_cr,derailment − U_cr,c, m/s.
    pub surplus_mean_ms: Option<f64>,
    /// Smallest safety surplus, m/s (negative: the criterion was exceeded only after derailment).
    pub surplus_min_ms: Option<f64>,
    /// Points where the criterion has a U_cr.
    pub points_with_value: usize,
    /// Points where it was not reached below U_max.
    pub points_not_reached: usize,
    /// Grid points where the criterion was not reached before the vehicle derailed (counted at
    /// B_D, surplus 0).
    pub points_above_derailment: usize,
    /// Points where it is unresolved (diverged in bracket or open).
    pub points_unresolved: usize,
    /// Points entering the surplus.
    pub surplus_points: usize,
}

/// The comparison table of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    /// Sweep name.
    pub name: String,
    /// Grid points.
    pub points: usize,
    /// Upper end of the search range, m/s.
    pub u_max_ms: f64,
    /// `true` when the aerodynamic coefficients are an estimate.
    pub aero_estimate: bool,
    /// The filter of the criteria when the sweep used one (`Boundaries::criteria_filter`; absent:
    /// the paper's raw evaluation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub criteria_filter: Option<String>,
    /// Rows, most conservative first.
    pub rows: Vec<ComparisonRow>,
    /// How points without a number are treated.
    pub note: String,
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn min(v: &[f64]) -> Option<f64> {
    v.iter().copied().reduce(f64::min)
}

fn max(v: &[f64]) -> Option<f64> {
    v.iter().copied().reduce(f64::max)
}

impl Comparison {
    /// Build the table from a sweep's boundaries.
    pub fn from_boundaries(b: &Boundaries) -> Comparison {
        let u_max = b.wind_speed_ms.max;
        let mut rows = Vec::new();
        for key in &b.criteria {
            let mut levels = Vec::new();
            let mut surplus = Vec::new();
            let (mut with_value, mut not_reached, mut unresolved, mut above) = (0, 0, 0, 0);
            for p in &b.points {
                let Some(c) = p.criteria.get(key) else {
                    continue;
                };
                match (c.status, c.u_cr_ms) {
                    (SearchStatus::Converged | SearchStatus::ExceededAtMin, Some(u)) => {
                        with_value += 1;
                        levels.push(u);
                        let d = p.criteria.get(DERAILMENT_CRITERION).and_then(|d| d.u_cr_ms);
                        if let Some(d) = d {
                            surplus.push(d - u);
                        }
                    }
                    (SearchStatus::NotReached, _) => {
                        not_reached += 1;
                        levels.push(u_max);
                    }
                    // Not reached before derailment: at least B_D, no surplus.
                    (SearchStatus::AboveDerailment, _) => match p.b_d_ms {
                        Some(d) => {
                            above += 1;
                            levels.push(d);
                            surplus.push(0.0);
                        }
                        None => unresolved += 1,
                    },
                    _ => unresolved += 1,
                }
            }
            rows.push(ComparisonRow {
                rank: 0,
                criterion: key.clone(),
                mean_u_cr_ms: mean(&levels),
                mean_is_lower_bound: not_reached > 0 || above > 0,
                min_u_cr_ms: min(&levels),
                max_u_cr_ms: max(&levels),
                surplus_mean_ms: mean(&surplus),
                surplus_min_ms: min(&surplus),
                points_with_value: with_value,
                points_not_reached: not_reached,
                points_above_derailment: above,
                points_unresolved: unresolved,
                surplus_points: surplus.len(),
            });
        }
        // Stable sort: ties keep the criteria order; criteria without any value go last.
        rows.sort_by(|a, b| match (a.mean_u_cr_ms, b.mean_u_cr_ms) {
            (Some(x), Some(y)) => x.total_cmp(&y),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => std::cmp::Ordering::Equal,
        });
        for (i, r) in rows.iter_mut().enumerate() {
            r.rank = i + 1;
        }
        Comparison {
            name: b.name.clone(),
            points: b.points.len(),
            u_max_ms: u_max,
            aero_estimate: b.aero_estimate,
            criteria_filter: b.criteria_filter.clone(),
            rows,
            note: format!(
                "Mean U_cr counts points where a criterion is not reached below U_max as U_max = {u_max} m/s (shown as ≥: a lower bound) and points where it is not reached before the vehicle derails as B_D (surplus 0); unresolved points (diverged) are left out. The surplus U_cr,derailment − U_cr is taken only where both have a value."
            ),
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("comparison serialises");
        s.push('\n');
        s
    }

    /// A Markdown table (also readable in a terminal).
    pub fn to_markdown(&self) -> String {
        let f = |x: Option<f64>| x.map_or(String::from("–"), |v| format!("{v:.2}"));
        let mut s = format!(
            "Criteria ranked by conservativeness — sweep `{}`, {} grid points\n\n",
            self.name, self.points
        );
        s.push_str("| rank | criterion | mean U_cr (m/s) | min U_cr (m/s) | max U_cr (m/s) | surplus mean (m/s) | surplus min (m/s) | points: value / not reached / above B_D / unresolved |\n");
        s.push_str("|---:|---|---:|---:|---:|---:|---:|---:|\n");
        for r in &self.rows {
            let mean = match (r.mean_u_cr_ms, r.mean_is_lower_bound) {
                (Some(m), true) => format!("≥ {m:.2}"),
                (m, _) => f(m),
            };
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} / {} / {} / {} |\n",
                r.rank,
                r.criterion,
                mean,
                f(r.min_u_cr_ms),
                f(r.max_u_cr_ms),
                f(r.surplus_mean_ms),
                f(r.surplus_min_ms),
                r.points_with_value,
                r.points_not_reached,
                r.points_above_derailment,
                r.points_unresolved
            ));
        }
        s.push('\n');
        s.push_str(&self.note);
        s.push('\n');
        if let Some(f) = &self.criteria_filter {
            s.push_str(&format!(
                "\nFiltered criteria: every U_cr is of the {f}. The paper's evaluation is raw: \
                 compare with the same sweep run without the filter (`xwind compare RAW_DIR \
                 --against THIS_DIR` shows both).\n"
            ));
        }
        if self.aero_estimate {
            s.push_str("\nThe aerodynamic coefficients are an ESTIMATE (see manifest.json).\n");
        }
        s
    }

    /// Two sweeps of the same grid side by side (`xwind compare DIR --against OTHER`): each
    /// criterion's mean and smallest U_cr in this one and the other, and the differences
    /// (other − this) — `unloading` is B_W and `derailment` B_D; e.g. the paper's raw criteria
    /// against the same sweep with `criteria.filter`. Rows in this sweep's order of
    /// conservativeness.
    pub fn side_by_side(&self, other: &Comparison) -> String {
        let f = |x: Option<f64>| x.map_or(String::from("–"), |v| format!("{v:.2}"));
        let mean = |r: Option<&ComparisonRow>| match r {
            Some(r) if r.mean_is_lower_bound => r
                .mean_u_cr_ms
                .map_or(String::from("–"), |m| format!("≥ {m:.2}")),
            Some(r) => f(r.mean_u_cr_ms),
            None => String::from("–"),
        };
        let label = |c: &Comparison| match &c.criteria_filter {
            Some(_) => format!("`{}` (filtered)", c.name),
            None => format!("`{}` (raw)", c.name),
        };
        let mut s = format!(
            "Criteria of {} beside {} — mean and smallest U_cr over the grid, m/s (Δ = second − first)\n\n",
            label(self),
            label(other)
        );
        s.push_str("| criterion | mean U_cr, first | mean U_cr, second | Δ mean | min U_cr, first | min U_cr, second | Δ min |\n");
        s.push_str("|---|---:|---:|---:|---:|---:|---:|\n");
        let diff = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => format!("{:+.2}", b - a),
            _ => String::from("–"),
        };
        let mut keys: Vec<&str> = self.rows.iter().map(|r| r.criterion.as_str()).collect();
        for r in &other.rows {
            if !keys.contains(&r.criterion.as_str()) {
                keys.push(&r.criterion);
            }
        }
        for k in keys {
            let a = self.rows.iter().find(|r| r.criterion == k);
            let b = other.rows.iter().find(|r| r.criterion == k);
            s.push_str(&format!(
                "| {k} | {} | {} | {} | {} | {} | {} |\n",
                mean(a),
                mean(b),
                diff(
                    a.and_then(|r| r.mean_u_cr_ms),
                    b.and_then(|r| r.mean_u_cr_ms)
                ),
                f(a.and_then(|r| r.min_u_cr_ms)),
                f(b.and_then(|r| r.min_u_cr_ms)),
                diff(a.and_then(|r| r.min_u_cr_ms), b.and_then(|r| r.min_u_cr_ms)),
            ));
        }
        for c in [self, other] {
            if let Some(n) = &c.criteria_filter {
                s.push_str(&format!("\n`{}`: {n}.\n", c.name));
            }
        }
        if self.points != other.points {
            s.push_str(&format!(
                "\nThe sweeps have different grids ({} and {} points): the means are not of the same points.\n",
                self.points, other.points
            ));
        }
        s
    }
}

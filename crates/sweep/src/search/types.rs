//! The search's vocabulary: its configuration, what to do next and why, how a criterion's search
//! ended and what it found, and the observations it is fed.

use serde::{Deserialize, Serialize};

use super::record::RunRecord;

/// Winds asked for are rounded to this resolution, m/s (journal values stay readable).
pub const WIND_RESOLUTION_MS: f64 = 1e-4;

/// `1 / WIND_RESOLUTION_MS`, exactly.
const STEPS_PER_MS: f64 = 10_000.0;

/// The smallest tolerance a sweep may ask for, m/s (keeps every step clear of the rounding).
pub const MIN_TOLERANCE_MS: f64 = 1e-3;

/// A margin falling by more than this (normalised units, i.e. 0.1 % of the limit) as the wind
/// rises flags the criterion as non-monotone.
pub const MARGIN_NOISE: f64 = 1e-3;

/// The variable in which the secant (Illinois) step interpolates the margin.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum SecantVariable {
    /// The wind speed U itself.
    Wind,
    /// U² (default): aerodynamic forces grow with the square of the wind.
    #[default]
    WindSquared,
}

/// What the search looks for at one grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SearchConfig {
    /// Lowest wind of the search range U_min, m/s.
    pub u_min_ms: f64,
    /// Highest wind of the search range U_max, m/s.
    pub u_max_ms: f64,
    /// Bracket width at which a critical speed is converged, m/s.
    pub tolerance_ms: f64,
    /// Criterion keys, in [`xwind_solver::CRITERIA`] order.
    pub criteria: Vec<String>,
    /// Variable of the secant step.
    #[serde(default)]
    pub secant_variable: SecantVariable,
    /// Whether the sweep warm-starts points from their neighbours
    /// ([`crate::search::schedule`]).
    #[serde(default = "yes")]
    pub warm_start: bool,
}

fn yes() -> bool {
    true
}

/// A criterion's predicted critical speed at a grid point (warm start, from neighbouring grid
/// points already solved): the search first probes `wind_ms ± step_ms` and widens the step by
/// doubling until the crossing is bracketed, instead of bracketing from U_max down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Hint {
    /// Predicted U_cr, m/s.
    pub wind_ms: f64,
    /// First probe distance from the prediction, m/s (> 0).
    pub step_ms: f64,
}

/// What to do next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// Simulate at this wind speed, m/s.
    Run(f64),
    /// Every criterion is resolved.
    Done,
}

/// How a proposed wind was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StepMethod {
    /// U_max or U_min, to bracket.
    Bracketing,
    /// Illinois step on the margin.
    Secant,
    /// Midpoint.
    Bisection,
    /// A step moved to close the bracket within the tolerance.
    Closing,
    /// A probe beside the criterion's predicted critical speed (warm start, [`Hint`]).
    Hint,
}

/// The next wind and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Proposal {
    /// Wind to simulate, m/s.
    pub wind_ms: f64,
    /// The criterion whose own step this is.
    pub criterion: String,
    /// The criterion with the widest open interval (the same, unless a bisection of `widest`
    /// borrowed `criterion`'s step).
    pub widest: String,
    /// Width of `criterion`'s interval before the step, m/s (`null`: bracketing).
    pub width_ms: Option<f64>,
    /// How the wind was chosen.
    pub method: StepMethod,
}

/// How a criterion's search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SearchStatus {
    /// Still searching.
    Open,
    /// Bracket `[lo, hi]` no wider than the tolerance; U_cr = hi.
    Converged,
    /// Not exceeded at U_max; U_cr is `null` ("not reached below U_max").
    NotReached,
    /// Exceeded already at U_min; U_cr = U_min (the true value is at or below it).
    ExceededAtMin,
    /// A run inside the bracket diverged (or did not evaluate the criterion) and the criterion was
    /// not exceeded below it; U_cr is `null`.
    DivergedInBracket,
    /// Not exceeded up to the derailment boundary B_D: the vehicle derails first (runs stop at
    /// derailment), so the criterion's boundary lies in the derailment area; U_cr is `null`.
    /// Without `derailment` among the searched criteria: not exceeded below the lowest wind at
    /// which a run derailed (`unknown_at_ms`, found to the tolerance).
    AboveDerailment,
}

/// A remark on a criterion's observations.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum SearchFlag {
    /// Not exceeded at some wind above a wind where it was exceeded.
    NonMonotoneExceedance,
    /// The margin fell by more than [`MARGIN_NOISE`] as the wind rose.
    NonMonotoneMargin,
    /// A margin's sign disagreed with the exceeded flag (the search then bisects).
    InconsistentMargin,
    /// The final bracket's lower end is zero wind, taken as not exceeded without a run.
    AssumedSafeAtZero,
}

/// The result for one criterion at one grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CriticalSpeed {
    /// How the search ended.
    pub status: SearchStatus,
    /// Critical wind speed U_cr, m/s: `hi` when converged, U_min when exceeded at U_min, else `null`.
    pub u_cr_ms: Option<f64>,
    /// Why `u_cr_ms` is `null` (or only a bound).
    pub reason: Option<String>,
    /// Largest wind known not exceeded (below `hi`), m/s.
    pub lo_ms: Option<f64>,
    /// Smallest wind known exceeded, m/s.
    pub hi_ms: Option<f64>,
    /// Margin observed at `lo`.
    pub margin_lo: Option<f64>,
    /// Margin observed at `hi`.
    pub margin_hi: Option<f64>,
    /// The diverged (unknown) wind that bounds the search, for `diverged_in_bracket`; for
    /// `above_derailment` in a search without `derailment`, the lowest wind at which the vehicle
    /// derailed before the criterion was exceeded; m/s.
    pub unknown_at_ms: Option<f64>,
    /// Simulations at this grid point up to the one that resolved this criterion.
    pub runs: usize,
    /// Remarks on the observations (sorted).
    pub flags: Vec<SearchFlag>,
}

/// One observation: a wind and what the run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Observation {
    /// Wind speed, m/s.
    pub wind_ms: f64,
    /// The run.
    pub record: RunRecord,
}

/// Round a wind to [`WIND_RESOLUTION_MS`].
pub fn round_wind(u: f64) -> f64 {
    // Dividing by an exact integer gives the double nearest to the decimal (23.4375, 17.1234).
    (u * STEPS_PER_MS).round() / STEPS_PER_MS
}

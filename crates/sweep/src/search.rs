//! The critical-wind-speed search at one grid point, as a plain serializable state machine
//! (STYLE §6): [`PointSearch::next`] says which wind to simulate, [`PointSearch::observe`] takes the
//! run's record. The sequence of winds depends only on the observations, so a resumed search that
//! replays journaled records asks for exactly the same winds, on any machine and thread count.
//!
//! # Algorithm (SPEC §5)
//!
//! For each criterion c the search looks for U_cr,c, the smallest wind at which c exceeds its
//! limit, in `[U_min, U_max]`. One run informs every criterion. Per criterion each observed wind
//! is *exceeded*, *not exceeded* or *unknown* (the run diverged, or did not evaluate c):
//!
//! - `hi` = the smallest wind known exceeded; `lo` = the largest wind known not exceeded below `hi`.
//! - **Bracketing.** The first run is at U_max. Not exceeded there → *not reached below U_max*
//!   (done). U_min is simulated when a criterion is exceeded at U_max and U_min > 0; **U_min = 0 is
//!   not simulated**: zero wind puts no crosswind load on the vehicle, so it is taken as not
//!   exceeded (margin −1 is used there only to shape the interpolation; a bracket that ends on this
//!   assumption carries the flag `assumed_safe_at_zero`). Exceeded at U_min → *exceeded at U_min*.
//! - **Choice.** The next wind serves the criterion whose open interval is widest (ties: the first
//!   in [`xwind_solver::CRITERIA`] order).
//! - **Step.** In a bracket `[lo, hi]`: a safeguarded secant step on the criterion's margin
//!   (Illinois: the end that stayed put for `k ≥ 2` of the criterion's own consecutive steps has
//!   its margin scaled by 2^−(k−1)), in the variable U² ([`SecantVariable`]; aerodynamic loads
//!   grow with the square of the wind). Since every run gives every margin, the step **reuses the
//!   other observations**: the straight secant is upgraded to the monotone cubic (Fritsch–Carlson
//!   PCHIP) whose end slopes come from the nearest observations outside the bracket. **Bisection**
//!   instead for yes/no outcomes (bracket-end margins exactly −1 and +1, as `derailment` reports
//!   them; a graded derailment margin would be interpolated), when a margin is missing or has the
//!   wrong sign,
//!   and as a safeguard when the criterion's last three steps did not reduce its bracket to a
//!   quarter (one closing step, below, is still allowed). A bisection step may take another
//!   criterion's proposed wind if that lies in the middle half of its interval (one run serving
//!   two brackets).
//! - **Closing.** The step is kept at least `0.9·tol` from both ends (every run removes at least
//!   that much), and in a bracket at most `1.8·tol` wide it is placed so that either outcome closes
//!   it. Winds are rounded to [`WIND_RESOLUTION_MS`].
//! - **Done** when every criterion is resolved ([`SearchStatus`]): bracket no wider than the
//!   tolerance (*converged*, U_cr = `hi`), not exceeded at U_max, exceeded at U_min, or *diverged
//!   in bracket* (below).
//!
//! **Warm start** ([`PointSearch::with_hints`], used by the sweep from the grid points around
//! this one, see [`crate::warm`]). A criterion with a predicted U_cr h and probe step δ is first
//! probed beside the prediction instead of bracketed from U_max: at the smallest h + δ·2^k
//! (k = 0, 1, …) above its largest wind not exceeded while nothing near h is exceeded, then at
//! the largest h − δ·2^k below its smallest exceeded wind. The probes stop when the bracket is no
//! wider than 2.5·δ (or a probe would leave the range, come within 0.1·tol of an observed wind,
//! or a run was unknown), and the steps above take over. Warm-start probes are chosen before any
//! other step (widest interval first). An exact prediction with δ ≤ tol/2 is bracketed by two
//! runs; an error e costs about log₂(e/δ) more. Hints never change what a result means: U_cr is
//! still the exceeded end of a bracket of observed runs no wider than the tolerance.
//!
//! **Above derailment.** A criterion not exceeded below the lowest derailing wind is not searched
//! above it: there the vehicle has derailed (runs stop at derailment, so their criteria are cut
//! short) and the paper's boundaries lie between B_W and B_D. It waits until the `derailment`
//! bracket has converged and is then resolved *above derailment* (U_cr `null`, with B_D in the
//! reason). This is the one coupling between criteria; it saves the runs a search above B_D would
//! spend on criteria such as the L/V durations.
//!
//! **Unknown (diverged) runs** are walls: the search bisects the gap between `lo` and the lowest
//! unknown wind above it (if the criterion is monotone, the lowest crossing is there or beyond the
//! wall). If that gap closes to the tolerance with no exceedance, the criterion is *diverged in
//! bracket*: U_cr is `null`, and the result says up to which wind it was not exceeded and where the
//! run diverged. A diverged run is never turned into a number.
//!
//! **Early stop** ([`PointSearch::stop_when`]). A run can only tell something about the criteria
//! not yet resolved whose interval (lo, hi) contains its wind. It is told to stop as soon as all of
//! those have exceeded their limits ([`xwind_solver::StopWhen`]; with `derailment` among them,
//! only at derailment). A stopped run's record keeps just the criteria exceeded by then: a
//! criterion it left out has no sample at that wind (it is not an unknown wall). The margins it
//! keeps are maxima up to the stop, lower bounds of the whole run's: they steer secant steps like
//! any other margin but never raise a non-monotone margin flag. Stopped runs end about 1 s into
//! a 3.2 s run; on the paper's Fig. 13 grid a third of the runs stop early. A non-monotone
//! criterion may then go unobserved at a wind above its bracket; that changes which crossing it
//! reports (as the order of the probes does), not what a result means.
//!
//! **Non-monotone observations** are flagged per criterion ([`SearchFlag`]), never hidden: a wind
//! not exceeded above one that was, or a margin that falls by more than [`MARGIN_NOISE`] as the
//! wind rises. The reported U_cr is then the crossing found inside the final bracket.
//!
//! **Termination** is guaranteed: every requested wind lies inside an interval wider than the
//! tolerance and at least `0.1·tol` from every observed wind, so no more than
//! `(U_max − U_min)/(0.1·tol) + 2` runs can ever be asked for; the safeguard keeps the practical
//! worst case near bisection (≈ 3·log₂(range/tol) per criterion), and typical searches take
//! 2 runs per criterion reached plus the bisection of `derailment`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use xwind_solver::{CriteriaSet, StopWhen};

use crate::record::RunRecord;

/// Winds asked for are rounded to this resolution, m/s (journal values stay readable).
pub const WIND_RESOLUTION_MS: f64 = 1e-4;

/// `1 / WIND_RESOLUTION_MS`, exactly.
const STEPS_PER_MS: f64 = 10_000.0;

/// The smallest tolerance a sweep may ask for, m/s (keeps every step clear of the rounding).
pub const MIN_TOLERANCE_MS: f64 = 1e-3;

/// A margin falling by more than this (normalised units, i.e. 0.1 % of the limit) as the wind
/// rises flags the criterion as non-monotone.
pub const MARGIN_NOISE: f64 = 1e-3;

/// Key of the dynamic derailment outcome.
const DERAILMENT: &str = "derailment";

/// Margins of a yes/no outcome (`derailment`): −1 not exceeded, +1 exceeded. A bracket whose
/// ends carry exactly these margins is bisected (they carry nothing to interpolate).
pub const YES_NO_MARGINS: (f64, f64) = (-1.0, 1.0);

/// Fraction of the tolerance that a step keeps from the bracket ends.
const CLOSE: f64 = 0.9;

/// At most this many Illinois halvings of a stale margin.
const MAX_HALVINGS: u32 = 60;

/// Margin assumed at zero wind (only to shape the interpolation; never reported).
const ZERO_WIND_MARGIN: f64 = -1.0;

/// The variable in which the secant (Illinois) step interpolates the margin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SecantVariable {
    /// The wind speed U itself.
    Wind,
    /// U² (default): aerodynamic forces grow with the square of the wind.
    #[default]
    WindSquared,
}

impl SecantVariable {
    fn forward(self, u: f64) -> f64 {
        match self {
            SecantVariable::Wind => u,
            SecantVariable::WindSquared => u * u,
        }
    }

    fn inverse(self, t: f64) -> f64 {
        match self {
            SecantVariable::Wind => t,
            SecantVariable::WindSquared => t.max(0.0).sqrt(),
        }
    }
}

/// What the search looks for at one grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// Whether the sweep warm-starts points from their neighbours ([`crate::warm`]).
    #[serde(default = "yes")]
    pub warm_start: bool,
}

fn yes() -> bool {
    true
}

/// A criterion's predicted critical speed at a grid point (warm start, from neighbouring grid
/// points already solved): the search first probes `wind_ms ± step_ms` and widens the step by
/// doubling until the crossing is bracketed, instead of bracketing from U_max down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
    AboveDerailment,
}

/// A remark on a criterion's observations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// The diverged (unknown) wind that bounds the search, for `diverged_in_bracket`, m/s.
    pub unknown_at_ms: Option<f64>,
    /// Simulations at this grid point up to the one that resolved this criterion.
    pub runs: usize,
    /// Remarks on the observations (sorted).
    pub flags: Vec<SearchFlag>,
}

/// One observation: a wind and what the run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Observation {
    /// Wind speed, m/s.
    pub wind_ms: f64,
    /// The run.
    pub record: RunRecord,
}

/// Per-criterion memory that is not a plain function of the set of observations (it depends on
/// their order): Illinois staleness and the safeguard's record of steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CriterionState {
    key: String,
    lo: Option<f64>,
    hi: Option<f64>,
    /// Consecutive narrowings of `hi` since `lo` last moved.
    stale_lo: u32,
    /// Consecutive narrowings of `lo` since `hi` last moved.
    stale_hi: u32,
    /// Width of the interval each time this criterion chose the wind (finite widths only).
    targeted_widths: Vec<f64>,
    /// How the last wind chosen for this criterion was chosen.
    last_method: Option<StepMethod>,
    /// Number of observations when the criterion was (last) resolved.
    resolved_at: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Class {
    Exceeded,
    NotExceeded,
    Unknown,
}

#[derive(Debug, Clone, Copy)]
struct Sample {
    wind: f64,
    class: Class,
    margin: Option<f64>,
    /// Zero wind taken as not exceeded, without a run.
    assumed: bool,
    /// From a run stopped early: its margin is the largest up to the stop, a lower bound.
    cut: bool,
}

#[derive(Debug, Clone, Copy)]
struct End {
    wind: f64,
    margin: Option<f64>,
    assumed: bool,
}

impl End {
    fn of(s: &Sample) -> End {
        End {
            wind: s.wind,
            margin: s.margin,
            assumed: s.assumed,
        }
    }
}

/// The two known ends of a criterion's bracket.
#[derive(Debug, Clone, Copy)]
struct Ends {
    lo: Option<End>,
    hi: Option<End>,
}

/// A criterion's plan: resolved, or the wind it would ask for, or waiting for the derailment
/// boundary (a criterion not exceeded below the lowest derailing wind).
#[derive(Debug, Clone)]
enum Plan {
    Resolved {
        status: SearchStatus,
        unknown_at: Option<f64>,
    },
    Waiting,
    Open {
        width: f64,
        wind: f64,
        method: StepMethod,
        /// The interval the step refines.
        interval: (f64, f64),
    },
}

/// The search at one grid point (see the module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSearch {
    config: SearchConfig,
    observations: Vec<Observation>,
    states: Vec<CriterionState>,
    /// Warm-start predictions per criterion (configuration order; empty: none).
    #[serde(default)]
    hints: Vec<Option<Hint>>,
}

/// Round a wind to [`WIND_RESOLUTION_MS`].
pub fn round_wind(u: f64) -> f64 {
    // Dividing by an exact integer gives the double nearest to the decimal (23.4375, 17.1234).
    (u * STEPS_PER_MS).round() / STEPS_PER_MS
}

impl PointSearch {
    /// A fresh search. The configuration is assumed valid (see [`crate::SweepSpec`]):
    /// `0 ≤ u_min < u_max`, `tolerance ≥ MIN_TOLERANCE_MS`.
    pub fn new(config: SearchConfig) -> PointSearch {
        let states = config
            .criteria
            .iter()
            .map(|k| CriterionState {
                key: k.clone(),
                lo: None,
                hi: None,
                stale_lo: 0,
                stale_hi: 0,
                targeted_widths: Vec::new(),
                last_method: None,
                resolved_at: None,
            })
            .collect();
        PointSearch {
            config,
            observations: Vec::new(),
            states,
            hints: Vec::new(),
        }
    }

    /// A fresh search warm-started with predicted critical speeds (configuration order; `None`:
    /// no prediction for that criterion). Hints only change which winds are simulated first:
    /// every result is still a bracket of observed runs no wider than the tolerance.
    pub fn with_hints(config: SearchConfig, hints: Vec<Option<Hint>>) -> PointSearch {
        let n = config.criteria.len();
        let mut s = PointSearch::new(config);
        s.hints = hints
            .into_iter()
            .chain(std::iter::repeat(None))
            .take(n)
            .map(|h| {
                h.filter(|h| h.wind_ms.is_finite() && h.step_ms.is_finite() && h.step_ms > 0.0)
            })
            .collect();
        s
    }

    /// The configuration.
    pub fn config(&self) -> &SearchConfig {
        &self.config
    }

    /// Observations so far, in the order they were made.
    pub fn observations(&self) -> &[Observation] {
        &self.observations
    }

    /// Number of runs so far.
    pub fn runs(&self) -> usize {
        self.observations.len()
    }

    /// The next step.
    pub fn next(&self) -> Step {
        match self.proposal() {
            Some(p) => Step::Run(p.wind_ms),
            None => Step::Done,
        }
    }

    /// Whether every criterion is resolved.
    pub fn is_done(&self) -> bool {
        self.proposal().is_none()
    }

    /// The next wind with its reason, or `None` when done.
    pub fn proposal(&self) -> Option<Proposal> {
        struct Open {
            width: f64,
            wind: f64,
            method: StepMethod,
            interval: (f64, f64),
        }
        let plans: Vec<Option<Open>> = (0..self.states.len())
            .map(|i| match self.plan(i) {
                Plan::Open {
                    width,
                    wind,
                    method,
                    interval,
                } => Some(Open {
                    width,
                    wind,
                    method,
                    interval,
                }),
                Plan::Resolved { .. } | Plan::Waiting => None,
            })
            .collect();
        // The widest open interval (ties: the first criterion). Warm-start probes go first: the
        // brackets they find often settle other criteria too (those above the derailment
        // boundary need no run at U_max once `derailment` is bracketed).
        let probing = plans
            .iter()
            .any(|p| p.as_ref().is_some_and(|p| p.method == StepMethod::Hint));
        let mut widest: Option<usize> = None;
        for (i, p) in plans.iter().enumerate() {
            if let Some(p) = p
                .as_ref()
                .filter(|p| !probing || p.method == StepMethod::Hint)
            {
                let wider = match widest.and_then(|w| plans[w].as_ref()) {
                    Some(best) => p.width > best.width,
                    None => true,
                };
                if wider {
                    widest = Some(i);
                }
            }
        }
        let widest = widest?;
        let w = plans[widest].as_ref().expect("open plan");
        let mut chosen = widest;
        // A bisection only needs a wind near the middle: if another criterion's own (secant or
        // closing) step lies in the middle half of the interval, take it: one run serves both.
        if w.method == StepMethod::Bisection {
            let (a, b) = w.interval;
            let mid = 0.5 * (a + b);
            let mut best_dist = f64::INFINITY;
            for (i, p) in plans.iter().enumerate() {
                let Some(p) = p else { continue };
                let own_step = matches!(
                    p.method,
                    StepMethod::Secant | StepMethod::Closing | StepMethod::Hint
                );
                let inside = p.wind >= a + 0.25 * w.width && p.wind <= b - 0.25 * w.width;
                if i != widest && own_step && inside && (p.wind - mid).abs() < best_dist {
                    best_dist = (p.wind - mid).abs();
                    chosen = i;
                }
            }
        }
        let c = plans[chosen].as_ref().expect("open plan");
        Some(Proposal {
            wind_ms: c.wind,
            criterion: self.states[chosen].key.clone(),
            widest: self.states[widest].key.clone(),
            width_ms: c.width.is_finite().then_some(c.width),
            method: c.method,
        })
    }

    /// When a run at `wind_ms` may stop early: once every criterion it can still tell something
    /// about has exceeded its limit. Those are the criteria not yet resolved (open, or waiting for
    /// the derailment bracket) whose interval (lo, hi) contains the wind (an end not yet known
    /// counts as unbounded). The others are resolved, or already known at this wind: not exceeded
    /// at a wind above it (lo ≥ U) or exceeded at one below it (hi ≤ U). What such a criterion
    /// shows after the stop is not needed, and a stopped run's record leaves it out rather than
    /// report a value cut short.
    ///
    /// NOTE: a run above every open criterion's crossing stops at the last first exceedance,
    /// about 1 s into a 3.2 s run (the peaks follow the car body's entry into the wind); in the
    /// paper's Fig. 13 sweep a third of the runs (480 of 1432) are such runs.
    pub fn stop_when(&self, wind_ms: f64) -> StopWhen {
        let keys = (0..self.states.len()).filter(|&i| {
            let samples = self.samples(i);
            let ends = self.ends(&samples);
            let inside = ends.lo.is_none_or(|e| e.wind < wind_ms)
                && ends.hi.is_none_or(|e| wind_ms < e.wind);
            inside && !matches!(self.plan_from(i, &samples, ends), Plan::Resolved { .. })
        });
        match CriteriaSet::of(keys.map(|i| self.states[i].key.as_str())) {
            Some(exceeded) => StopWhen { exceeded },
            // A criterion unknown to the solver: never stop early.
            None => StopWhen::NEVER,
        }
    }

    /// Record the result of a run at `wind_ms` (normally the wind [`Self::next`] asked for; any
    /// wind is accepted).
    pub fn observe(&mut self, wind_ms: f64, record: RunRecord) {
        let mut target = None;
        if let Some(p) = self.proposal() {
            if p.wind_ms == wind_ms {
                if let Some(i) = self.states.iter().position(|s| s.key == p.criterion) {
                    let s = &mut self.states[i];
                    if let (Some(w), false) = (p.width_ms, p.method == StepMethod::Hint) {
                        s.targeted_widths.push(w);
                    }
                    s.last_method = Some(p.method);
                    target = Some(i);
                }
            }
        }
        self.observations.push(Observation { wind_ms, record });
        let n = self.observations.len();
        for i in 0..self.states.len() {
            let samples = self.samples(i);
            let ends = self.ends(&samples);
            let (lo, hi) = (ends.lo.map(|e| e.wind), ends.hi.map(|e| e.wind));
            let resolved = matches!(self.plan_from(i, &samples, ends), Plan::Resolved { .. });
            let s = &mut self.states[i];
            // Illinois counts the criterion's own steps only: a bracket end moved by a run chosen
            // for another criterion says nothing about this criterion's iterates stagnating.
            let own = target == Some(i);
            match (lo != s.lo, hi != s.hi) {
                (true, true) => {
                    s.stale_lo = 0;
                    s.stale_hi = 0;
                }
                (true, false) if own => {
                    s.stale_hi += 1;
                    s.stale_lo = 0;
                }
                (false, true) if own => {
                    s.stale_lo += 1;
                    s.stale_hi = 0;
                }
                (true, false) => s.stale_lo = 0,
                (false, true) => s.stale_hi = 0,
                (false, false) => {}
            }
            s.lo = lo;
            s.hi = hi;
            if !resolved {
                s.resolved_at = None;
            } else if s.resolved_at.is_none() {
                s.resolved_at = Some(n);
            }
        }
    }

    /// Step the search to completion, with `simulate` giving the record of a wind (tests and
    /// benchmarks; the sweep executor does the same with journal replay and progress).
    pub fn run_with(mut self, mut simulate: impl FnMut(f64) -> RunRecord) -> PointSearch {
        while let Step::Run(u) = self.next() {
            let rec = simulate(u);
            self.observe(u, rec);
        }
        self
    }

    /// Results per criterion, in configuration order (criteria still open have status `open`).
    pub fn results(&self) -> Vec<(String, CriticalSpeed)> {
        (0..self.states.len())
            .map(|i| (self.states[i].key.clone(), self.result(i)))
            .collect()
    }

    /// Results per criterion as a map.
    pub fn results_map(&self) -> BTreeMap<String, CriticalSpeed> {
        self.results().into_iter().collect()
    }

    /// Winds of the runs that diverged, ascending.
    pub fn diverged_winds(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self
            .observations
            .iter()
            .filter(|o| o.record.is_diverged())
            .map(|o| o.wind_ms)
            .collect();
        v.sort_by(f64::total_cmp);
        v
    }

    // ---------------------------------------------------------------------------------------------

    /// The criterion's observations, sorted by wind (with zero wind assumed not exceeded when
    /// U_min = 0 and no run was made there).
    fn samples(&self, i: usize) -> Vec<Sample> {
        let key = &self.states[i].key;
        // A run stopped early says nothing of the criteria it left out (not exceeded by the stop).
        let mut v: Vec<Sample> = self
            .observations
            .iter()
            .filter(|o| !o.record.is_stopped() || o.record.criterion(key).is_some())
            .map(|o| {
                let (class, margin) = match o.record.criterion(key) {
                    None => (Class::Unknown, None),
                    Some(c) if c.exceeded => (Class::Exceeded, c.margin),
                    Some(c) => (Class::NotExceeded, c.margin),
                };
                Sample {
                    wind: o.wind_ms,
                    class,
                    margin,
                    assumed: false,
                    cut: o.record.is_stopped(),
                }
            })
            .collect();
        if self.config.u_min_ms == 0.0 && !v.iter().any(|s| s.wind == 0.0) {
            v.push(Sample {
                wind: 0.0,
                class: Class::NotExceeded,
                margin: Some(ZERO_WIND_MARGIN),
                assumed: true,
                cut: false,
            });
        }
        v.sort_by(|a, b| a.wind.total_cmp(&b.wind));
        v
    }

    fn ends(&self, samples: &[Sample]) -> Ends {
        let hi = samples
            .iter()
            .find(|s| s.class == Class::Exceeded)
            .map(End::of);
        let lo = samples
            .iter()
            .rev()
            .filter(|s| s.class == Class::NotExceeded)
            .find(|s| hi.is_none_or(|h| s.wind < h.wind))
            .map(End::of);
        Ends { lo, hi }
    }

    fn plan(&self, i: usize) -> Plan {
        let samples = self.samples(i);
        let ends = self.ends(&samples);
        self.plan_from(i, &samples, ends)
    }

    /// Index of the `derailment` criterion, if searched.
    fn derailment_index(&self) -> Option<usize> {
        self.states.iter().position(|s| s.key == DERAILMENT)
    }

    /// (lo, hi) winds of criterion `i`'s bracket.
    fn result_ends(&self, i: usize) -> (Option<f64>, Option<f64>) {
        let e = self.ends(&self.samples(i));
        (e.lo.map(|x| x.wind), e.hi.map(|x| x.wind))
    }

    fn plan_from(&self, i: usize, samples: &[Sample], ends: Ends) -> Plan {
        // NOTE: a criterion not exceeded below the lowest derailing wind needs no runs above it:
        // the vehicle has derailed there (runs stop at derailment) and the paper's boundaries lie
        // between B_W and B_D. It waits for the derailment bracket and is then resolved as
        // "above derailment".
        if let Some(d) = self.derailment_index().filter(|&d| d != i) {
            let d_samples = self.samples(d);
            let d_ends = self.ends(&d_samples);
            if let Some(dh) = d_ends.hi {
                let exceeded_below = ends.hi.is_some_and(|h| h.wind < dh.wind);
                if !exceeded_below {
                    match self.plan_from(d, &d_samples, d_ends) {
                        Plan::Resolved {
                            status: SearchStatus::Converged,
                            ..
                        } => {
                            return Plan::Resolved {
                                status: SearchStatus::AboveDerailment,
                                unknown_at: None,
                            }
                        }
                        Plan::Open { .. } | Plan::Waiting => return Plan::Waiting,
                        Plan::Resolved { .. } => {}
                    }
                }
            }
        }
        self.plan_criterion(i, samples, ends)
    }

    fn plan_criterion(&self, i: usize, samples: &[Sample], ends: Ends) -> Plan {
        let cfg = &self.config;
        let (u_min, u_max, tol) = (cfg.u_min_ms, cfg.u_max_ms, cfg.tolerance_ms);
        let class_at = |u: f64| samples.iter().find(|s| s.wind == u).map(|s| s.class);
        let Ends { lo, hi } = ends;
        let bracketing = |wind: f64| Plan::Open {
            width: f64::INFINITY,
            wind,
            method: StepMethod::Bracketing,
            interval: (u_min, u_max),
        };
        let resolved = |status, unknown_at| Plan::Resolved { status, unknown_at };
        if let Some(probe) = self.hint_probe(i, samples, ends) {
            return probe;
        }

        match hi {
            None => match class_at(u_max) {
                None => return bracketing(u_max),
                Some(Class::NotExceeded) => return resolved(SearchStatus::NotReached, None),
                _ => {} // unknown at U_max: search below it
            },
            Some(h) if h.wind <= u_min => return resolved(SearchStatus::ExceededAtMin, None),
            Some(_) => {}
        }
        let anchor = match lo {
            Some(l) => l.wind,
            None => match class_at(u_min) {
                None => return bracketing(u_min),
                // Unknown at U_min (not exceeded would be `lo`, exceeded would be `hi`).
                Some(_) => u_min,
            },
        };
        let ceiling = hi.map_or(f64::INFINITY, |h| h.wind);
        let barrier = samples
            .iter()
            .find(|s| s.class == Class::Unknown && s.wind > anchor && s.wind < ceiling)
            .map(|s| s.wind);

        match (lo, hi, barrier) {
            (Some(l), Some(h), None) => {
                let width = h.wind - l.wind;
                if width <= tol {
                    return resolved(SearchStatus::Converged, None);
                }
                let mid = 0.5 * (l.wind + h.wind);
                let (x, method) = match self.secant(i, samples, l, h) {
                    Some(x) => {
                        let placed = place(l.wind, h.wind, x, tol);
                        let method = if placed != x {
                            StepMethod::Closing
                        } else {
                            StepMethod::Secant
                        };
                        // Safeguard: the criterion's last three steps must have cut its bracket
                        // to a quarter, unless this is a closing step and the last one was not.
                        let s = &self.states[i];
                        let n = s.targeted_widths.len();
                        let halving = n < 3 || width <= 0.25 * s.targeted_widths[n - 3];
                        let fresh_closing = method == StepMethod::Closing
                            && s.last_method != Some(StepMethod::Closing);
                        if halving || fresh_closing {
                            (placed, method)
                        } else {
                            (place(l.wind, h.wind, mid, tol), StepMethod::Bisection)
                        }
                    }
                    None => (place(l.wind, h.wind, mid, tol), StepMethod::Bisection),
                };
                Plan::Open {
                    width,
                    wind: round_wind(x),
                    method,
                    interval: (l.wind, h.wind),
                }
            }
            _ => {
                // A gap bounded by an unknown (diverged) wind: bisect it from below.
                let top = barrier.unwrap_or(ceiling);
                let width = top - anchor;
                if width <= tol || !width.is_finite() {
                    let unknown_at = barrier.or((lo.is_none()).then_some(anchor));
                    return resolved(SearchStatus::DivergedInBracket, unknown_at);
                }
                let mid = 0.5 * (anchor + top);
                let placed = place(anchor, top, mid, tol);
                Plan::Open {
                    width,
                    wind: round_wind(placed),
                    method: StepMethod::Bisection,
                    interval: (anchor, top),
                }
            }
        }
    }

    /// Warm start: the next probe beside criterion `i`'s predicted critical speed h, or `None`
    /// to search as without a hint. With probe step δ: while nothing is exceeded, probe the
    /// smallest of h + δ·2^k (k = 0, 1, …) above the largest wind not exceeded; once the crossing
    /// is known to lie below h + δ, probe the largest of h − δ·2^k below the smallest exceeded
    /// wind. The hint phase ends (the secant takes over) when the bracket is no wider than 2.5·δ,
    /// when a probe would leave the search range or come within 0.1·tol of an observed wind, or
    /// when a run of this criterion was unknown.
    fn hint_probe(&self, i: usize, samples: &[Sample], ends: Ends) -> Option<Plan> {
        let h = (*self.hints.get(i)?)?;
        if samples.iter().any(|s| s.class == Class::Unknown) {
            return None;
        }
        let cfg = &self.config;
        let (u_min, u_max, tol) = (cfg.u_min_ms, cfg.u_max_ms, cfg.tolerance_ms);
        let lo = ends.lo.map_or(u_min, |e| e.wind);
        let hi = ends.hi.map(|e| e.wind);
        let top = hi.unwrap_or(u_max);
        if top - lo <= 2.5 * h.step_ms {
            return None;
        }
        let (c, d) = (h.wind_ms, h.step_ms);
        // A probe may come close to a bracket end (that is its purpose), but no closer than the
        // 0.1·tol every requested wind keeps from every observed one.
        let gap = 0.1 * tol;
        let wind = if hi.is_none_or(|x| x > c + 1.25 * d) {
            // Nothing exceeded near the prediction yet: probe above it (widening past `lo`).
            let mut k = d;
            while c + k <= lo + gap {
                k *= 2.0;
            }
            c + k
        } else {
            // The crossing lies below c + 1.25·δ: probe below it (widening below `hi`).
            let mut k = d;
            while c - k >= top - gap {
                k *= 2.0;
            }
            c - k
        };
        let wind = round_wind(wind);
        let clear = wind >= lo + gap && wind <= top - gap;
        let in_range = wind > u_min && wind < u_max;
        let fresh = samples.iter().all(|s| (s.wind - wind).abs() >= gap);
        (clear && in_range && fresh).then_some(Plan::Open {
            width: hi.map_or(f64::INFINITY, |x| x - lo),
            wind,
            method: StepMethod::Hint,
            interval: (lo, top),
        })
    }

    /// Illinois step in the configured variable, or `None` to bisect.
    ///
    /// The margin is interpolated between the bracket ends by a monotone cubic (Fritsch–Carlson
    /// PCHIP) whose end slopes come from the nearest observations outside the bracket; without
    /// such neighbours the cubic is the straight secant. The end that stayed put for `k ≥ 2`
    /// consecutive narrowings has its margin scaled by 2^−(k−1) (Illinois).
    fn secant(&self, i: usize, samples: &[Sample], lo: End, hi: End) -> Option<f64> {
        let s = &self.states[i];
        let (mut f_lo, mut f_hi) = (lo.margin?, hi.margin?);
        if !(f_lo < 0.0 && f_hi > 0.0) || (f_lo, f_hi) == YES_NO_MARGINS {
            return None;
        }
        let var = self.config.secant_variable;
        let (t_lo, t_hi) = (var.forward(lo.wind), var.forward(hi.wind));
        // End slopes of the cubic from the nearest observations with margins outside the
        // bracket (Fritsch–Carlson); without a neighbour, the secant slope (a straight line).
        let known = |s: &&Sample| s.class != Class::Unknown && s.margin.is_some();
        let below = samples
            .iter()
            .rev()
            .filter(known)
            .find(|s| s.wind < lo.wind);
        let above = samples.iter().filter(known).find(|s| s.wind > hi.wind);
        let h = t_hi - t_lo;
        let delta = (f_hi - f_lo) / h;
        let d_lo = match below.and_then(|b| Some((var.forward(b.wind), b.margin?))) {
            Some((t_b, f_b)) => fc_slope(t_lo - t_b, (f_lo - f_b) / (t_lo - t_b), h, delta),
            None => delta,
        };
        let d_hi = match above.and_then(|a| Some((var.forward(a.wind), a.margin?))) {
            Some((t_a, f_a)) => fc_slope(h, delta, t_a - t_hi, (f_a - f_hi) / (t_a - t_hi)),
            None => delta,
        };
        f_lo *= halving(s.stale_lo);
        f_hi *= halving(s.stale_hi);
        let t = t_lo + h * hermite_root(f_lo, f_hi, d_lo * h, d_hi * h);
        let x = var.inverse(t);
        (x.is_finite() && x > lo.wind && x < hi.wind).then_some(x)
    }

    fn result(&self, i: usize) -> CriticalSpeed {
        let cfg = &self.config;
        let samples = self.samples(i);
        let ends = self.ends(&samples);
        let (status, unknown_at) = match self.plan_from(i, &samples, ends) {
            Plan::Resolved { status, unknown_at } => (status, unknown_at),
            Plan::Open { .. } | Plan::Waiting => (SearchStatus::Open, None),
        };
        let lo = ends.lo.map(|e| e.wind);
        let hi = ends.hi.map(|e| e.wind);
        let (u_cr, reason) = match status {
            SearchStatus::Converged => (hi, None),
            SearchStatus::ExceededAtMin => (
                Some(cfg.u_min_ms),
                Some(format!(
                    "exceeded already at U_min = {} m/s (U_cr is at or below it)",
                    cfg.u_min_ms
                )),
            ),
            SearchStatus::NotReached => (
                None,
                Some(format!("not reached below U_max = {} m/s", cfg.u_max_ms)),
            ),
            SearchStatus::DivergedInBracket => {
                let at = unknown_at.map_or(String::from("?"), |u| u.to_string());
                let below = lo.map_or(String::new(), |l| format!("; not exceeded up to {l} m/s"));
                (
                    None,
                    Some(format!(
                        "the run at U = {at} m/s diverged (or did not evaluate the criterion) inside the bracket{below}"
                    )),
                )
            }
            SearchStatus::AboveDerailment => {
                let d = self.derailment_index().map(|d| self.result_ends(d));
                let at = d
                    .and_then(|(_, h)| h)
                    .map_or(String::from("?"), |h| h.to_string());
                (
                    None,
                    Some(format!(
                        "not reached before the vehicle derails (B_D = {at} m/s): the boundary lies in the derailment area"
                    )),
                )
            }
            SearchStatus::Open => (None, Some(String::from("search not finished"))),
        };
        CriticalSpeed {
            status,
            u_cr_ms: u_cr,
            reason,
            lo_ms: lo,
            hi_ms: hi,
            margin_lo: ends.lo.filter(|e| !e.assumed).and_then(|e| e.margin),
            margin_hi: ends.hi.and_then(|e| e.margin),
            unknown_at_ms: unknown_at,
            runs: self.states[i]
                .resolved_at
                .unwrap_or(self.observations.len()),
            flags: flags(&samples, ends),
        }
    }
}

/// Fritsch–Carlson slope at a point between a segment of width `h1`, slope `d1` (left) and one of
/// width `h2`, slope `d2` (right): weighted harmonic mean, 0 where the slopes disagree in sign.
fn fc_slope(h1: f64, d1: f64, h2: f64, d2: f64) -> f64 {
    if !d1.is_finite() || !d2.is_finite() || d1 * d2 <= 0.0 {
        return 0.0;
    }
    let w1 = 2.0 * h2 + h1;
    let w2 = h2 + 2.0 * h1;
    (w1 + w2) / (w1 / d1 + w2 / d2)
}

/// Root in [0, 1] of the cubic Hermite p with p(0) = f0 < 0 < p(1) = f1 and end derivatives
/// m0, m1 (per unit of the segment), by 40 bisections (p is monotone for Fritsch–Carlson slopes;
/// in any case a sign change is bracketed); 2^−40 of the bracket is far below the wind rounding.
fn hermite_root(f0: f64, f1: f64, m0: f64, m1: f64) -> f64 {
    let p = |t: f64| {
        let t2 = t * t;
        let t3 = t2 * t;
        (2.0 * t3 - 3.0 * t2 + 1.0) * f0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * f1
            + (t3 - t2) * m1
    };
    let (mut a, mut b) = (0.0_f64, 1.0_f64);
    for _ in 0..40 {
        let mid = 0.5 * (a + b);
        if p(mid) > 0.0 {
            b = mid;
        } else {
            a = mid;
        }
    }
    0.5 * (a + b)
}

/// Illinois factor 2^−(k−1) for a margin left in place for `k ≥ 2` consecutive narrowings.
fn halving(stale: u32) -> f64 {
    let mut f = 1.0;
    for _ in 1..stale.min(MAX_HALVINGS) {
        f *= 0.5;
    }
    f
}

/// Keep a step clear of the bracket ends (at least `CLOSE·tol`), or, in a bracket at most
/// `2·CLOSE·tol` wide, place it so that either outcome closes the bracket.
fn place(lo: f64, hi: f64, x: f64, tol: f64) -> f64 {
    let k = CLOSE * tol;
    if hi - lo <= 2.0 * k {
        x.clamp(hi - k, lo + k)
    } else if x - lo < k {
        lo + k
    } else if hi - x < k {
        hi - k
    } else {
        x
    }
}

fn flags(samples: &[Sample], ends: Ends) -> Vec<SearchFlag> {
    let mut out = Vec::new();
    if let Some(h) = ends.hi {
        if samples
            .iter()
            .any(|s| s.class == Class::NotExceeded && s.wind > h.wind)
        {
            out.push(SearchFlag::NonMonotoneExceedance);
        }
    }
    let resolved_on_assumption = ends.lo.is_some_and(|l| l.assumed) && ends.hi.is_some();
    if resolved_on_assumption {
        out.push(SearchFlag::AssumedSafeAtZero);
    }
    let mut running_max = f64::NEG_INFINITY;
    let mut falls = false;
    let mut inconsistent = false;
    for s in samples.iter().filter(|s| !s.assumed) {
        if let Some(m) = s.margin {
            // A margin cut short by an early stop is only a lower bound: it cannot show a fall
            // (it still raises the running maximum, which the whole run's margin would too).
            if m < running_max - MARGIN_NOISE && !s.cut {
                falls = true;
            }
            running_max = running_max.max(m);
            match s.class {
                Class::Exceeded if m <= 0.0 => inconsistent = true,
                Class::NotExceeded if m > 0.0 => inconsistent = true,
                _ => {}
            }
        }
    }
    if falls {
        out.push(SearchFlag::NonMonotoneMargin);
    }
    if inconsistent {
        out.push(SearchFlag::InconsistentMargin);
    }
    out.sort();
    out
}

//! What a criterion's search found: its [`CriticalSpeed`] (status, U_cr and why it may be
//! `null`, the bracket, runs) and the flags on its observations.

use super::bracket::{Class, Ends, Plan, Sample};
use super::types::{CriticalSpeed, SearchFlag, SearchStatus, MARGIN_NOISE};
use super::PointSearch;

impl PointSearch {
    pub(super) fn result(&self, i: usize) -> CriticalSpeed {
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
            SearchStatus::AboveDerailment => match self.derailment_index() {
                Some(d) => {
                    let at = self
                        .result_ends(d)
                        .1
                        .map_or(String::from("?"), |h| h.to_string());
                    (
                        None,
                        Some(format!(
                            "not reached before the vehicle derails (B_D = {at} m/s): the boundary lies in the derailment area"
                        )),
                    )
                }
                // Without `derailment` searched: the lowest derailing wind found by the gap's
                // bisection (within the tolerance).
                None => {
                    let at = unknown_at.map_or(String::from("?"), |u| u.to_string());
                    let below =
                        lo.map_or(String::new(), |l| format!("; not exceeded up to {l} m/s"));
                    (
                        None,
                        Some(format!(
                            "not reached before the vehicle derails (at U = {at} m/s; `derailment` not searched){below}"
                        )),
                    )
                }
            },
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

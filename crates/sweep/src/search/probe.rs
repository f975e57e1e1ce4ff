//! Warm start at one grid point: probes beside a criterion's predicted critical speed
//! ([`Hint`](super::Hint)) before the bracket steps take over.

use super::bracket::{Class, Ends, Plan, Sample};
use super::types::{round_wind, StepMethod};
use super::PointSearch;

impl PointSearch {
    /// Warm start: the next probe beside criterion `i`'s predicted critical speed h, or `None`
    /// to search as without a hint. With probe step δ: while nothing is exceeded, probe the
    /// smallest of h + δ·2^k (k = 0, 1, …) above the largest wind not exceeded; once the crossing
    /// is known to lie below h + δ, probe the largest of h − δ·2^k below the smallest exceeded
    /// wind. The hint phase ends (the secant takes over) when the bracket is no wider than 2.5·δ,
    /// when a probe would leave the search range or come within 0.1·tol of an observed wind, or
    /// when a run of this criterion was unknown.
    pub(super) fn hint_probe(&self, i: usize, samples: &[Sample], ends: Ends) -> Option<Plan> {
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
}

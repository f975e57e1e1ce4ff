//! What a criterion's observations say: the samples sorted by wind, the two ends of its bracket,
//! and its plan (resolved, waiting for the derailment bracket, or the wind it would ask for:
//! bracketing from U_max/U_min, a step inside the bracket, or the bisection of a gap below an
//! unknown run).

use super::step::place;
use super::types::{round_wind, SearchStatus, StepMethod};
use super::PointSearch;

/// Key of the dynamic derailment outcome.
const DERAILMENT: &str = xwind_solver::Criterion::Derailment.key();

/// Margin assumed at zero wind (only to shape the interpolation; never reported).
const ZERO_WIND_MARGIN: f64 = -1.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Class {
    Exceeded,
    NotExceeded,
    Unknown,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Sample {
    pub(super) wind: f64,
    pub(super) class: Class,
    pub(super) margin: Option<f64>,
    /// Zero wind taken as not exceeded, without a run.
    pub(super) assumed: bool,
    /// From a run stopped early: its margin is the largest up to the stop, a lower bound.
    pub(super) cut: bool,
    /// From a run in which the vehicle derailed before the criterion was exceeded, in a search
    /// without `derailment`: [`Class::Unknown`] (the run ended at derailment, so the criterion was
    /// not watched to the end), and the gap below it closes as "above derailment".
    pub(super) derailed: bool,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct End {
    pub(super) wind: f64,
    pub(super) margin: Option<f64>,
    pub(super) assumed: bool,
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
pub(super) struct Ends {
    pub(super) lo: Option<End>,
    pub(super) hi: Option<End>,
}

/// A criterion's plan: resolved, or the wind it would ask for, or waiting for the derailment
/// boundary (a criterion not exceeded below the lowest derailing wind).
#[derive(Debug, Clone)]
pub(super) enum Plan {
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

impl PointSearch {
    /// The criterion's observations, sorted by wind (with zero wind assumed not exceeded when
    /// U_min = 0 and no run was made there).
    pub(super) fn samples(&self, i: usize) -> Vec<Sample> {
        let key = &self.states[i].key;
        // NOTE: without `derailment` among the searched criteria, a derailed run whose criterion
        // was not exceeded says only that the vehicle derailed first: taken as not exceeded, it
        // would report "not reached below U_max" for a vehicle that derails below U_max. With
        // `derailment` searched, `plan_from` handles such runs (above derailment).
        let derailment_searched = self.derailment_index().is_some();
        // A run stopped early says nothing of the criteria it left out (not exceeded by the stop).
        let mut v: Vec<Sample> = self
            .observations
            .iter()
            .filter(|o| !o.record.is_stopped() || o.record.criterion(key).is_some())
            .map(|o| {
                let derailed_first = !derailment_searched && o.record.is_derailed();
                let (class, margin) = match o.record.criterion(key) {
                    None => (Class::Unknown, None),
                    Some(c) if c.exceeded => (Class::Exceeded, c.margin),
                    Some(_) if derailed_first => (Class::Unknown, None),
                    Some(c) => (Class::NotExceeded, c.margin),
                };
                Sample {
                    wind: o.wind_ms,
                    class,
                    margin,
                    assumed: false,
                    cut: o.record.is_stopped(),
                    derailed: derailed_first && class == Class::Unknown,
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
                derailed: false,
            });
        }
        v.sort_by(|a, b| a.wind.total_cmp(&b.wind));
        v
    }

    pub(super) fn ends(&self, samples: &[Sample]) -> Ends {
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

    pub(super) fn plan(&self, i: usize) -> Plan {
        let samples = self.samples(i);
        let ends = self.ends(&samples);
        self.plan_from(i, &samples, ends)
    }

    /// Index of the `derailment` criterion, if searched.
    pub(super) fn derailment_index(&self) -> Option<usize> {
        self.states.iter().position(|s| s.key == DERAILMENT)
    }

    /// (lo, hi) winds of criterion `i`'s bracket.
    pub(super) fn result_ends(&self, i: usize) -> (Option<f64>, Option<f64>) {
        let e = self.ends(&self.samples(i));
        (e.lo.map(|x| x.wind), e.hi.map(|x| x.wind))
    }

    pub(super) fn plan_from(&self, i: usize, samples: &[Sample], ends: Ends) -> Plan {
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
        let barrier_sample = samples
            .iter()
            .find(|s| s.class == Class::Unknown && s.wind > anchor && s.wind < ceiling);
        let barrier = barrier_sample.map(|s| s.wind);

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
                // A gap bounded by an unknown (diverged, or derailed first) wind: bisect it from
                // below.
                let top = barrier.unwrap_or(ceiling);
                let width = top - anchor;
                if width <= tol || !width.is_finite() {
                    if barrier_sample.is_some_and(|s| s.derailed) {
                        return resolved(SearchStatus::AboveDerailment, barrier);
                    }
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
}

//! Running extreme of a criterion: value, time, place, first exceedance. The only state a monitor
//! keeps besides what its own definition needs (SPEC §4: streaming monitors).

use crate::outcome::{CriterionResult, Limit};

/// Tracks the maximum of a signal against an upper limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Extreme {
    /// Largest value so far.
    pub value: Option<f64>,
    /// Time of the largest value, s.
    pub at_s: Option<f64>,
    /// Location code of the largest value (see [`super::Place`]).
    pub place: Option<super::Place>,
    /// First time above the limit, s.
    pub first_exceeded_s: Option<f64>,
    /// Upper limit.
    pub limit: f64,
}

impl Extreme {
    /// A tracker for an upper limit.
    pub fn new(limit: f64) -> Extreme {
        Extreme {
            value: None,
            at_s: None,
            place: None,
            first_exceeded_s: None,
            limit,
        }
    }

    /// Observe value `v` at time `t` at `place`.
    #[inline]
    pub fn observe(&mut self, v: f64, t: f64, place: super::Place) {
        if !v.is_finite() {
            return;
        }
        if self.value.is_none_or(|m| v > m) {
            self.value = Some(v);
            self.at_s = Some(t);
            self.place = Some(place);
        }
        if v > self.limit && self.first_exceeded_s.is_none() {
            self.first_exceeded_s = Some(t);
        }
    }

    /// Report with `unit`.
    pub fn result(&self, unit: &str, note: Option<String>) -> CriterionResult {
        let exceeded = self.value.is_some_and(|v| v > self.limit);
        CriterionResult {
            value: self.value,
            min: None,
            max: None,
            limit: Limit::Upper(self.limit),
            unit: unit.to_string(),
            exceeded,
            at_s: self.at_s,
            location: self.place.map(|p| p.to_string()),
            first_exceeded_s: self.first_exceeded_s,
            margin: self.value.map(|v| v / self.limit - 1.0),
            note,
        }
    }
}

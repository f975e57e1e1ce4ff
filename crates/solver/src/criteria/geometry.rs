//! (9) Wheel rise Z_up and (10) contact position y_con: criteria on the contact geometry.

use super::extreme::Extreme;
use super::{Criterion, Place, Sample};
use crate::outcome::{CriterionResult, Limit};

/// Wheel rise relative to the rail head, reported in mm.
#[derive(Debug, Clone)]
pub struct WheelRise {
    pub(super) ext: Extreme,
    note: Option<String>,
}

impl WheelRise {
    /// Limit in m.
    pub fn new(limit_m: f64, note: Option<String>) -> Self {
        WheelRise {
            ext: Extreme::new(limit_m),
            note,
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for w in 0..4 {
            for side in 0..2 {
                self.ext
                    .observe(s.wheels[w][side].rise, s.t, Place::Wheel(w, side));
            }
        }
    }

    /// Result (mm).
    pub fn result(&self) -> CriterionResult {
        let mut r = self
            .ext
            .result(Criterion::WheelRise.unit(), self.note.clone());
        r.value = r.value.map(|v| v * 1000.0);
        r.limit = Limit::Upper(self.ext.limit * 1000.0);
        r
    }
}

/// Contact position band on the wheel profile, reported in mm.
#[derive(Debug, Clone)]
pub struct ContactPosition {
    band: [f64; 2],
    min: Option<(f64, f64, Place)>,
    max: Option<(f64, f64, Place)>,
    pub(super) first_exceeded_s: Option<f64>,
    note: Option<String>,
}

impl ContactPosition {
    /// Band `[min, max]` in m.
    pub fn new(band: [f64; 2], note: Option<String>) -> Self {
        ContactPosition {
            band,
            min: None,
            max: None,
            first_exceeded_s: None,
            note,
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for w in 0..4 {
            for side in 0..2 {
                let [lo, hi] = s.wheels[w][side].contact_y;
                if lo.is_nan() {
                    continue;
                }
                if self.min.is_none_or(|m| lo < m.0) {
                    self.min = Some((lo, s.t, Place::Wheel(w, side)));
                }
                if self.max.is_none_or(|m| hi > m.0) {
                    self.max = Some((hi, s.t, Place::Wheel(w, side)));
                }
                if (lo < self.band[0] || hi > self.band[1]) && self.first_exceeded_s.is_none() {
                    self.first_exceeded_s = Some(s.t);
                }
            }
        }
    }

    /// Margin of a (min, max) pair against the band: the worse side relative to its limit.
    fn margin(&self, lo: f64, hi: f64) -> f64 {
        let m_lo = (self.band[0] - lo) / self.band[0].abs();
        let m_hi = (hi - self.band[1]) / self.band[1].abs();
        m_lo.max(m_hi)
    }

    /// Result (mm).
    pub fn result(&self) -> CriterionResult {
        let (min, max) = (self.min, self.max);
        let margin = match (min, max) {
            (Some(a), Some(b)) => Some(self.margin(a.0, b.0)),
            _ => None,
        };
        // Time and place of the side nearer its limit.
        let worse = match (min, max) {
            (Some(a), Some(b)) => {
                let lo_side = (self.band[0] - a.0) / self.band[0].abs();
                let hi_side = (b.0 - self.band[1]) / self.band[1].abs();
                Some(if lo_side >= hi_side { a } else { b })
            }
            _ => None,
        };
        CriterionResult {
            value: None,
            min: min.map(|m| m.0 * 1000.0),
            max: max.map(|m| m.0 * 1000.0),
            limit: Limit::Band([self.band[0] * 1000.0, self.band[1] * 1000.0]),
            unit: Criterion::ContactPosition.unit().into(),
            exceeded: margin.is_some_and(|m| m > 0.0),
            at_s: worse.map(|w| w.1),
            location: worse.map(|w| w.2.to_string()),
            first_exceeded_s: self.first_exceeded_s,
            margin,
            note: self.note.clone(),
        }
    }
}

super::extreme_monitor!(WheelRise => Criterion::WheelRise);

impl super::Monitor for ContactPosition {
    fn observe(&mut self, s: &Sample) {
        ContactPosition::observe(self, s);
    }

    fn exceeded(&self) -> super::CriteriaSet {
        super::CriteriaSet::when(Criterion::ContactPosition, self.first_exceeded_s.is_some())
    }

    fn report(&self, out: &mut dyn FnMut(Criterion, CriterionResult)) {
        out(Criterion::ContactPosition, self.result());
    }

    fn clone_box(&self) -> Box<dyn super::Monitor> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::uniform;
    use super::*;

    #[test]
    fn contact_position_reports_the_band_side_nearest_its_limit() {
        let mut m = ContactPosition::new([-38.875e-3, 57.0e-3], None);
        let mut w = uniform(60e3);
        w[0][1].contact_y = [-35.0e-3, -35.0e-3];
        w[3][0].contact_y = [10.0e-3, 12.0e-3];
        w[2][0].contact_y = [f64::NAN, f64::NAN];
        m.observe(&Sample { t: 0.7, wheels: &w });
        let r = m.result();
        assert!((r.min.unwrap() + 35.0).abs() < 1e-9);
        assert!((r.max.unwrap() - 12.0).abs() < 1e-9);
        assert!(!r.exceeded);
        assert_eq!(r.location.as_deref(), Some("w1 R"));
        assert!((r.margin.unwrap() - (-38.875 + 35.0) / 38.875).abs() < 1e-12);
    }

    #[test]
    fn wheel_rise_in_millimetres() {
        let mut m = WheelRise::new(crate::LMA_WHEEL_RISE_M, None);
        let mut w = uniform(60e3);
        w[0][0].rise = 30e-3;
        m.observe(&Sample { t: 0.7, wheels: &w });
        let r = m.result();
        assert!((r.value.unwrap() - 30.0).abs() < 1e-9);
        assert!(r.exceeded);
    }
}

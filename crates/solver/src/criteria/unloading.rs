//! (7) Wheel unloading ΔV/V = (P0 − P)/P0 and (8) overturning coefficient
//! (ΣP_lee − ΣP_wind)/(ΣP_lee + ΣP_wind) per bogie.

use super::extreme::Extreme;
use super::{Criterion, Place, Sample};
use crate::outcome::CriterionResult;

/// Wheel unloading: 1.0 for a lifted wheel (P clipped at 0).
#[derive(Debug, Clone)]
pub struct Unloading {
    pub(super) ext: Extreme,
    p0: [[f64; 2]; 4],
}

impl Unloading {
    /// Limit and static loads.
    pub fn new(limit: f64, p0: [[f64; 2]; 4]) -> Self {
        Unloading {
            ext: Extreme::new(limit),
            p0,
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for w in 0..4 {
            for side in 0..2 {
                let p0 = self.p0[w][side];
                let p = s.wheels[w][side].p.max(0.0);
                self.ext.observe((p0 - p) / p0, s.t, Place::Wheel(w, side));
            }
        }
    }

    /// Result.
    pub fn result(&self) -> CriterionResult {
        self.ext.result(Criterion::Unloading.unit(), None)
    }
}

/// Overturning coefficient per bogie.
#[derive(Debug, Clone)]
pub struct Overturning {
    pub(super) ext: Extreme,
    windward: Option<usize>,
}

impl Overturning {
    /// Limit and windward side (None: use |ΔP|).
    pub fn new(limit: f64, windward: Option<usize>) -> Self {
        Overturning {
            ext: Extreme::new(limit),
            windward,
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for b in 0..2 {
            let side_sum = |side: usize| {
                s.wheels[2 * b][side].p.max(0.0) + s.wheels[2 * b + 1][side].p.max(0.0)
            };
            let (l, r) = (side_sum(0), side_sum(1));
            if l + r <= 0.0 {
                continue;
            }
            let v = match self.windward {
                Some(0) => (r - l) / (r + l),
                Some(_) => (l - r) / (r + l),
                None => (r - l).abs() / (r + l),
            };
            self.ext.observe(v, s.t, Place::Bogie(b));
        }
    }

    /// Result.
    pub fn result(&self) -> CriterionResult {
        self.ext.result(Criterion::Overturning.unit(), None)
    }
}

super::extreme_monitor!(Unloading => Criterion::Unloading);
super::extreme_monitor!(Overturning => Criterion::Overturning);

#[cfg(test)]
mod tests {
    use super::super::test_support::uniform;
    use super::*;

    #[test]
    fn a_lifted_wheel_has_unloading_one() {
        let mut m = Unloading::new(0.8, [[65e3; 2]; 4]);
        let mut w = uniform(65e3);
        w[0][0].p = 0.0;
        m.observe(&Sample { t: 0.5, wheels: &w });
        let r = m.result();
        assert_eq!(r.value, Some(1.0));
        assert!(r.exceeded);
        assert_eq!(r.location.as_deref(), Some("w1 L"));
    }

    #[test]
    fn overturning_coefficient_of_a_bogie() {
        // Bogie 1: windward (left) 20 + 30 kN, leeward 100 + 110 kN → (210 − 50)/260.
        let mut m = Overturning::new(0.8, Some(0));
        let mut w = uniform(65e3);
        w[0][0].p = 20e3;
        w[1][0].p = 30e3;
        w[0][1].p = 100e3;
        w[1][1].p = 110e3;
        m.observe(&Sample { t: 0.5, wheels: &w });
        assert!((m.result().value.unwrap() - 160.0 / 260.0).abs() < 1e-12);
    }
}

//! L/V ratio criteria: (1) Nadal single-wheel, (2) Weinstock axle sum, (5) bogie-side sum.
//!
//! Each is judged instant by instant (the paper's evaluation) or, under `criteria.filter`, as a
//! trailing sliding mean of its ratio over a track length (`filter` module docs), where an
//! instant without a ratio (a wheel below the load threshold) counts 0.

use super::extreme::Extreme;
use super::filter::SlidingMean;
use super::{Criterion, Place, Sample};
use crate::outcome::CriterionResult;

/// (1) Nadal: max over wheels of Q/P, Q toward the field side, while P ≥ threshold·P0.
#[derive(Debug, Clone)]
pub struct Nadal {
    pub(super) ext: Extreme,
    p_min: [[f64; 2]; 4],
    mean: Option<Vec<SlidingMean>>,
}

fn thresholds(thr: f64, p0: [[f64; 2]; 4]) -> [[f64; 2]; 4] {
    p0.map(|a| a.map(|p| thr * p))
}

/// `k` sliding means over `window` samples (`None`: judged instant by instant).
fn means(window: Option<usize>, k: usize) -> Option<Vec<SlidingMean>> {
    window.map(|n| vec![SlidingMean::new(n); k])
}

impl Nadal {
    /// Limit, load threshold fraction, static loads, sliding-mean window in samples (`None`:
    /// instant by instant).
    pub fn new(limit: f64, thr: f64, p0: [[f64; 2]; 4], window: Option<usize>) -> Self {
        Nadal {
            ext: Extreme::new(limit),
            p_min: thresholds(thr, p0),
            mean: means(window, 8),
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for w in 0..4 {
            for side in 0..2 {
                let x = &s.wheels[w][side];
                let loaded = x.p >= self.p_min[w][side] && x.p > 0.0;
                match self.mean.as_mut() {
                    None if loaded => {
                        self.ext
                            .observe(x.q_field / x.p, s.t, Place::Wheel(w, side));
                    }
                    None => {}
                    Some(m) => {
                        let v = if loaded { x.q_field / x.p } else { 0.0 };
                        let v = m[2 * w + side].step(v);
                        self.ext.observe(v, s.t, Place::Wheel(w, side));
                    }
                }
            }
        }
    }

    /// Result.
    pub fn result(&self) -> CriterionResult {
        self.ext.result(Criterion::Nadal.unit(), None)
    }
}

/// (2) Weinstock: max over axles of |Q_L|/P_L + |Q_R|/P_R, both wheels above the threshold.
#[derive(Debug, Clone)]
pub struct AxleSum {
    pub(super) ext: Extreme,
    p_min: [[f64; 2]; 4],
    mean: Option<Vec<SlidingMean>>,
}

impl AxleSum {
    /// Limit, load threshold fraction, static loads, sliding-mean window in samples (`None`:
    /// instant by instant).
    pub fn new(limit: f64, thr: f64, p0: [[f64; 2]; 4], window: Option<usize>) -> Self {
        AxleSum {
            ext: Extreme::new(limit),
            p_min: thresholds(thr, p0),
            mean: means(window, 4),
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for w in 0..4 {
            let [l, r] = s.wheels[w];
            let loaded =
                l.p >= self.p_min[w][0] && r.p >= self.p_min[w][1] && l.p > 0.0 && r.p > 0.0;
            match self.mean.as_mut() {
                None if loaded => {
                    self.ext
                        .observe(l.q.abs() / l.p + r.q.abs() / r.p, s.t, Place::Axle(w));
                }
                None => {}
                Some(m) => {
                    let v = if loaded {
                        l.q.abs() / l.p + r.q.abs() / r.p
                    } else {
                        0.0
                    };
                    let v = m[w].step(v);
                    self.ext.observe(v, s.t, Place::Axle(w));
                }
            }
        }
    }

    /// Result.
    pub fn result(&self) -> CriterionResult {
        self.ext.result(Criterion::AxleSum.unit(), None)
    }
}

/// (5) Bogie-side sum: max over bogie sides of ΣQ/ΣP (Q toward the field side), both wheels of the
/// side above the threshold.
#[derive(Debug, Clone)]
pub struct BogieSide {
    pub(super) ext: Extreme,
    p_min: [[f64; 2]; 4],
    mean: Option<Vec<SlidingMean>>,
}

impl BogieSide {
    /// Limit, load threshold fraction, static loads, sliding-mean window in samples (`None`:
    /// instant by instant).
    pub fn new(limit: f64, thr: f64, p0: [[f64; 2]; 4], window: Option<usize>) -> Self {
        BogieSide {
            ext: Extreme::new(limit),
            p_min: thresholds(thr, p0),
            mean: means(window, 4),
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for b in 0..2 {
            for side in 0..2 {
                let (w1, w2) = (2 * b, 2 * b + 1);
                let (a, c) = (s.wheels[w1][side], s.wheels[w2][side]);
                let loaded =
                    a.p >= self.p_min[w1][side] && c.p >= self.p_min[w2][side] && a.p + c.p > 0.0;
                let ratio = || (a.q_field + c.q_field) / (a.p + c.p);
                match self.mean.as_mut() {
                    None if loaded => self.ext.observe(ratio(), s.t, Place::BogieSide(b, side)),
                    None => {}
                    Some(m) => {
                        let v = m[2 * b + side].step(if loaded { ratio() } else { 0.0 });
                        self.ext.observe(v, s.t, Place::BogieSide(b, side));
                    }
                }
            }
        }
    }

    /// Result.
    pub fn result(&self) -> CriterionResult {
        self.ext.result(Criterion::BogieSide.unit(), None)
    }
}

super::extreme_monitor!(Nadal => Criterion::Nadal);
super::extreme_monitor!(AxleSum => Criterion::AxleSum);
super::extreme_monitor!(BogieSide => Criterion::BogieSide);

#[cfg(test)]
mod tests {
    use super::super::test_support::uniform;
    use super::*;

    const P0: [[f64; 2]; 4] = [[65e3; 2]; 4];

    #[test]
    fn nadal_takes_the_field_side_ratio_and_skips_unloaded_wheels() {
        let mut m = Nadal::new(0.8, 0.05, P0, None);
        let mut w = uniform(60e3);
        w[1][1].q_field = 30e3; // 0.5
        w[0][0].p = 1e3; // below 5 % of P0: not judged even with a large Q
        w[0][0].q_field = 5e3;
        m.observe(&Sample { t: 0.3, wheels: &w });
        let r = m.result();
        assert!((r.value.unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(r.location.as_deref(), Some("w2 R"));
        assert!(!r.exceeded);
        assert!((r.margin.unwrap() - (0.5 / 0.8 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn axle_sum_adds_both_wheels() {
        let mut m = AxleSum::new(1.5, 0.05, P0, None);
        let mut w = uniform(50e3);
        w[2][0].q = -20e3;
        w[2][1].q = 40e3;
        m.observe(&Sample { t: 1.0, wheels: &w });
        let r = m.result();
        assert!((r.value.unwrap() - 1.2).abs() < 1e-12);
        assert_eq!(r.location.as_deref(), Some("axle 3"));
    }

    #[test]
    fn bogie_side_sums_forces_of_one_side() {
        // Bogie 2 right side: (20 + 10) kN / (40 + 60) kN = 0.3.
        let mut m = BogieSide::new(0.6, 0.05, P0, None);
        let mut w = uniform(50e3);
        w[2][1] = super::super::WheelSample {
            p: 40e3,
            q_field: 20e3,
            ..w[2][1]
        };
        w[3][1] = super::super::WheelSample {
            p: 60e3,
            q_field: 10e3,
            ..w[3][1]
        };
        m.observe(&Sample { t: 1.0, wheels: &w });
        let r = m.result();
        assert!((r.value.unwrap() - 0.3).abs() < 1e-12);
        assert_eq!(r.location.as_deref(), Some("bogie 2 R side"));
    }

    #[test]
    fn the_sliding_mean_counts_a_lifted_wheel_as_zero() {
        // A 4-sample window started at the static state (L/V 0); then w1 L at 0.6 for two
        // samples and lifted for one: means 0.15, 0.3, 0.3 (0 + 0 + 0.6 + 0.6 and a 0 in), so
        // the largest is 0.3, not the raw 0.6.
        let mut m = Nadal::new(0.8, 0.05, P0, Some(4));
        let mut w = uniform(60e3);
        m.observe(&Sample { t: 0.0, wheels: &w });
        m.observe(&Sample { t: 0.1, wheels: &w });
        w[0][0].q_field = 36e3;
        m.observe(&Sample { t: 0.2, wheels: &w });
        m.observe(&Sample { t: 0.3, wheels: &w });
        w[0][0].p = 0.0;
        m.observe(&Sample { t: 0.4, wheels: &w });
        let r = m.result();
        assert!((r.value.unwrap() - 0.3).abs() < 1e-12, "{:?}", r.value);
        assert_eq!(r.at_s, Some(0.3));
        assert_eq!(r.location.as_deref(), Some("w1 L"));
    }
}

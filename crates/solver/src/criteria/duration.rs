//! (3) L/V time duration (JNR) and (4) L/V distance duration (FRA): the longest continuous time a
//! wheel's Nadal L/V stays above the level (default 0.8), and that time × V_T.

use super::{Criterion, Place, Sample};
use crate::outcome::{CriterionResult, Limit};

/// Both duration criteria (they share their running state).
#[derive(Debug, Clone)]
pub struct LvDuration {
    level: f64,
    time_limit: f64,
    distance_limit: f64,
    p_min: [[f64; 2]; 4],
    speed: f64,
    dt: f64,
    run: [[u64; 2]; 4],
    best: u64,
    best_end_s: Option<f64>,
    best_place: Option<Place>,
    pub(super) first_time_exceeded: Option<f64>,
    pub(super) first_distance_exceeded: Option<f64>,
}

impl LvDuration {
    /// Level, limits (s, m), load threshold, static loads, speed (m/s), time step (s).
    pub fn new(
        level: f64,
        time_limit: f64,
        distance_limit: f64,
        thr: f64,
        p0: [[f64; 2]; 4],
        speed: f64,
        dt: f64,
    ) -> Self {
        LvDuration {
            level,
            time_limit,
            distance_limit,
            p_min: p0.map(|a| a.map(|p| thr * p)),
            speed,
            dt,
            run: [[0; 2]; 4],
            best: 0,
            best_end_s: None,
            best_place: None,
            first_time_exceeded: None,
            first_distance_exceeded: None,
        }
    }

    /// Observe (one call per time step).
    pub fn observe(&mut self, s: &Sample) {
        for w in 0..4 {
            for side in 0..2 {
                let x = &s.wheels[w][side];
                let above = x.p >= self.p_min[w][side] && x.p > 0.0 && x.q_field / x.p > self.level;
                if above {
                    self.run[w][side] += 1;
                    let n = self.run[w][side];
                    if n > self.best {
                        self.best = n;
                        self.best_end_s = Some(s.t);
                        self.best_place = Some(Place::Wheel(w, side));
                    }
                    let time = n as f64 * self.dt;
                    if time > self.time_limit && self.first_time_exceeded.is_none() {
                        self.first_time_exceeded = Some(s.t);
                    }
                    if time * self.speed > self.distance_limit
                        && self.first_distance_exceeded.is_none()
                    {
                        self.first_distance_exceeded = Some(s.t);
                    }
                } else {
                    self.run[w][side] = 0;
                }
            }
        }
    }

    /// Results (lv_time, lv_distance).
    pub fn results(&self) -> (CriterionResult, CriterionResult) {
        let time = self.best as f64 * self.dt;
        let dist = time * self.speed;
        let make = |v: f64, limit: f64, unit: &str, first: Option<f64>| CriterionResult {
            value: Some(v),
            min: None,
            max: None,
            limit: Limit::Upper(limit),
            unit: unit.into(),
            exceeded: v > limit,
            at_s: self.best_end_s,
            location: self.best_place.map(|p| p.to_string()),
            first_exceeded_s: first,
            margin: Some(v / limit - 1.0),
            note: Some(format!(
                "longest continuous time with Nadal L/V > {}",
                self.level
            )),
        };
        (
            make(
                time,
                self.time_limit,
                Criterion::LvTime.unit(),
                self.first_time_exceeded,
            ),
            make(
                dist,
                self.distance_limit,
                Criterion::LvDistance.unit(),
                self.first_distance_exceeded,
            ),
        )
    }
}

impl super::Monitor for LvDuration {
    fn observe(&mut self, s: &Sample) {
        LvDuration::observe(self, s);
    }

    fn exceeded(&self) -> super::CriteriaSet {
        super::CriteriaSet::when(Criterion::LvTime, self.first_time_exceeded.is_some()).union(
            super::CriteriaSet::when(
                Criterion::LvDistance,
                self.first_distance_exceeded.is_some(),
            ),
        )
    }

    fn report(&self, out: &mut dyn FnMut(Criterion, CriterionResult)) {
        let (time, distance) = self.results();
        out(Criterion::LvTime, time);
        out(Criterion::LvDistance, distance);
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
    fn forty_milliseconds_above_the_level_at_300_kmh() {
        // One wheel above L/V 0.8 for 40 ms: lv_time = 0.040 s, lv_distance = 83.33 m/s × 0.04 s.
        let dt = 1e-4;
        let v = 300.0 / 3.6;
        let mut m = LvDuration::new(0.8, 0.05, 1.5, 0.05, [[65e3; 2]; 4], v, dt);
        let quiet = uniform(60e3);
        let mut loud = uniform(60e3);
        loud[0][1].q_field = 0.85 * 60e3;
        for i in 0..2000 {
            let t = i as f64 * dt;
            let above = (500..900).contains(&i);
            m.observe(&Sample {
                t,
                wheels: if above { &loud } else { &quiet },
            });
        }
        let (time, dist) = m.results();
        assert!((time.value.unwrap() - 0.040).abs() < 1e-12);
        assert!((dist.value.unwrap() - 3.3333333).abs() < 1e-6);
        assert!(!time.exceeded);
        assert!(dist.exceeded, "3.33 m > 1.5 m");
        assert_eq!(time.location.as_deref(), Some("w1 R"));
    }
}

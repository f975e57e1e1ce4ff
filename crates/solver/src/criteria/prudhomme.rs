//! (6) Prud'homme: axle lateral force |Q_L + Q_R| as a sliding mean over a track length (default
//! 2 m), limit 10 + P0/3 kN with P0 the static axle load in kN.

use super::extreme::Extreme;
use super::{Criterion, Place, Sample};
use crate::outcome::CriterionResult;

/// Sliding-mean axle lateral force.
#[derive(Debug, Clone)]
pub struct Prudhomme {
    pub(super) ext: Extreme,
    window: usize,
    buf: Vec<[f64; 4]>,
    head: usize,
    filled: usize,
    sum: [f64; 4],
    window_m: f64,
}

impl Prudhomme {
    /// Limit (N), window length (m), speed (m/s), time step (s).
    pub fn new(limit_n: f64, window_m: f64, speed: f64, dt: f64) -> Self {
        let window = ((window_m / speed / dt).round() as usize).max(1);
        Prudhomme {
            ext: Extreme::new(limit_n),
            window,
            buf: vec![[0.0; 4]; window],
            head: 0,
            filled: 0,
            sum: [0.0; 4],
            window_m,
        }
    }

    /// Observe (one call per time step). The mean is reported once the window is full.
    pub fn observe(&mut self, s: &Sample) {
        let mut v = [0.0; 4];
        for (w, vw) in v.iter_mut().enumerate() {
            *vw = s.wheels[w][0].q + s.wheels[w][1].q;
        }
        let old = self.buf[self.head];
        for w in 0..4 {
            self.sum[w] += v[w]
                - if self.filled == self.window {
                    old[w]
                } else {
                    0.0
                };
        }
        self.buf[self.head] = v;
        self.head = (self.head + 1) % self.window;
        self.filled = (self.filled + 1).min(self.window);
        if self.filled == self.window {
            for w in 0..4 {
                let mean = (self.sum[w] / self.window as f64).abs();
                self.ext.observe(mean, s.t, Place::Axle(w));
            }
        }
    }

    /// Result (kN).
    pub fn result(&self) -> CriterionResult {
        let mut r = self.ext.result(
            Criterion::Prudhomme.unit(),
            Some(format!("sliding mean over {} m", self.window_m)),
        );
        r.value = r.value.map(|v| v / 1000.0);
        r.limit = crate::outcome::Limit::Upper(self.ext.limit / 1000.0);
        r
    }
}

super::extreme_monitor!(Prudhomme => Criterion::Prudhomme);

#[cfg(test)]
mod tests {
    use super::super::test_support::uniform;
    use super::*;

    #[test]
    fn sliding_mean_of_a_step_ramps_over_the_window() {
        // 2 m at 100 m/s and dt = 1 ms: a 20-sample window. A step of 30 kN on axle 1: after k
        // samples of the step the mean is 30·k/20 kN; the maximum is the full 30 kN.
        let mut m = Prudhomme::new(53.3e3, 2.0, 100.0, 1e-3);
        let quiet = uniform(60e3);
        let mut step = uniform(60e3);
        step[0][0].q = 10e3;
        step[0][1].q = 20e3;
        for i in 0..30 {
            m.observe(&Sample {
                t: i as f64 * 1e-3,
                wheels: &quiet,
            });
        }
        for i in 0..5 {
            m.observe(&Sample {
                t: (30 + i) as f64 * 1e-3,
                wheels: &step,
            });
        }
        assert!((m.result().value.unwrap() - 30.0 * 5.0 / 20.0).abs() < 1e-9);
        for i in 5..40 {
            m.observe(&Sample {
                t: (30 + i) as f64 * 1e-3,
                wheels: &step,
            });
        }
        let r = m.result();
        assert!((r.value.unwrap() - 30.0).abs() < 1e-9);
        assert_eq!(r.location.as_deref(), Some("axle 1"));
    }
}

//! Hydraulic damper with a bilinear force–velocity law in series with its joint stiffness (a
//! Maxwell element).
//!
//! NOTE: with total deformation Δ and damper stroke s, the force is f = k_s·(Δ − s) and the damper
//! obeys f = D(ṡ); so ṡ = D⁻¹(f). The stroke s is a first-order state. D is odd and piecewise
//! linear (slope c1 up to the knee velocity, c2 above), hence invertible in closed form.

use crate::model::vehicle::SeriesDamper as Params;

/// A series damper ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesDamper {
    /// Joint stiffness, N/m.
    pub k: f64,
    /// Slope below the knee, N·s/m.
    pub c1: f64,
    /// Knee velocity, m/s.
    pub v_knee: f64,
    /// Slope above the knee, N·s/m.
    pub c2: f64,
}

impl SeriesDamper {
    /// From parameters.
    pub fn new(p: &Params) -> Self {
        SeriesDamper {
            k: p.series_stiffness_n_per_m,
            c1: p.damping.c1_ns_per_m,
            v_knee: p.damping.knee_velocity_ms,
            c2: p.damping.c2_ns_per_m,
        }
    }

    /// Damper force at stroke velocity v, N.
    pub fn damper_force(&self, v: f64) -> f64 {
        let a = v.abs();
        let f = if a <= self.v_knee {
            self.c1 * a
        } else {
            self.c1 * self.v_knee + self.c2 * (a - self.v_knee)
        };
        f.copysign(v)
    }

    /// Stroke velocity at damper force f (inverse law), m/s.
    pub fn stroke_rate(&self, f: f64) -> f64 {
        let a = f.abs();
        let f_knee = self.c1 * self.v_knee;
        let v = if a <= f_knee {
            a / self.c1
        } else {
            self.v_knee + (a - f_knee) / self.c2
        };
        v.copysign(f)
    }

    /// Force and stroke rate for total deformation `d` and stroke `s`.
    #[inline]
    pub fn force_and_rate(&self, d: f64, s: f64) -> (f64, f64) {
        let f = self.k * (d - s);
        (f, self.stroke_rate(f))
    }

    /// Shortest relaxation time of the element, s (for the explicit stability limit).
    pub fn min_time_constant(&self) -> f64 {
        self.c1.min(self.c2) / self.k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn antiyaw() -> SeriesDamper {
        SeriesDamper {
            k: 8.82e6,
            c1: 2.4525e6,
            v_knee: 0.004,
            c2: 49950.0,
        }
    }

    #[test]
    fn force_at_knee_matches_reference() {
        // Reference note: anti-yaw damper "force 9810 N at 0.004 m/s, then +49.95 kN/(m/s)".
        let d = antiyaw();
        assert!((d.damper_force(0.004) - 9810.0).abs() < 1e-6);
        assert!((d.damper_force(-0.104) + 9810.0 + 4995.0).abs() < 1e-6);
    }

    #[test]
    fn inverse_law_round_trips() {
        let d = antiyaw();
        for v in [-0.3, -0.004, -1e-4, 0.0, 2e-3, 0.004, 0.05, 0.4] {
            let back = d.stroke_rate(d.damper_force(v));
            assert!((back - v).abs() < 1e-12, "v = {v}, back = {back}");
        }
    }

    #[test]
    fn steady_stroke_rate_gives_damper_force() {
        // Δ growing at constant rate u: after the transient the series element transmits D(u).
        let d = SeriesDamper {
            k: 1.7e7,
            c1: 58800.0,
            v_knee: 0.1,
            c2: 24600.0,
        };
        let u = 0.05;
        let (mut s, dt) = (0.0, 1e-5);
        let mut f = 0.0;
        for i in 0..20000 {
            let delta = u * (i as f64) * dt;
            let (ff, rate) = d.force_and_rate(delta, s);
            f = ff;
            s += rate * dt;
        }
        assert!(
            (f - d.damper_force(u)).abs() / d.damper_force(u) < 1e-3,
            "f = {f}"
        );
    }
}

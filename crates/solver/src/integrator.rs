//! Zhai's explicit two-step integration method (Zhai 1996, "Two simple fast integration methods for
//! large-scale dynamic problems in engineering", IJNME 39), with ψ = φ = 1/2 (SPEC §3.5).
//!
//! The integrator knows nothing of wheels or rails (STYLE §2): a [`Dynamics`] exposes second-order
//! coordinates q (with velocities v) and first-order auxiliary states y (e.g. the internal
//! deformation of a damper in series with a stiffness), and evaluates their derivatives.
//!
//! NOTE: the scheme, with a = q̈ and h = Δt,
//!   q_{n+1} = q_n + v_n h + (1/2 + ψ) a_n h² − ψ a_{n−1} h²
//!   v_{n+1} = v_n + (1 + φ) a_n h − φ a_{n−1} h
//! and, for the auxiliary states, the same velocity formula (second-order Adams–Bashforth):
//!   y_{n+1} = y_n + (1 + φ) ẏ_n h − φ ẏ_{n−1} h.
//! The first step uses ψ = φ = 0 (a_{−1} is unknown). Linear stability: see [`zhai_limit`]
//! (undamped ω·h < 2; damped (ωh)²/4 + λh < 1), first-order h/τ < 1.

/// Largest stable time step of Zhai's method (ψ = φ = 1/2), s, for an oscillator of undamped
/// angular frequency ω and damping rate λ (ẍ + λẋ + ω²x = 0; for a system, ω² and λ are the
/// largest eigenvalues of M⁻¹K and M⁻¹C):
///
///   Δt < 2 / (λ + √(λ² + ω²)),  i.e.  (ωΔt)²/4 + λΔt < 1.
///
/// NOTE: the scheme is explicit in both position and velocity (Zhai 1996, IJNME 39:4199–4214,
/// "Two simple fast integration methods for large-scale dynamic problems in engineering"). For
/// a_n = −ω²q_n − λv_n its step is the linear map of (q_n, v_n, a_{n−1}) whose characteristic
/// polynomial has a root on the unit circle at z = −1 exactly when (ωΔt)²/4 + λΔt = 1; that is
/// the bound (for λ = 0 the undamped ωΔt < 2, for ω = 0 the Adams–Bashforth λΔt < 1). The
/// tests check it on damped oscillators on both sides of the bound.
pub fn zhai_limit(omega: f64, lambda: f64) -> f64 {
    2.0 / (lambda + (lambda * lambda + omega * omega).sqrt())
}

/// A system of second-order coordinates and first-order auxiliary states.
pub trait Dynamics {
    /// Number of second-order coordinates q.
    fn n_q(&self) -> usize;
    /// Number of first-order auxiliary states y.
    fn n_y(&self) -> usize;
    /// Evaluate accelerations `a` = q̈ and auxiliary rates `ydot` = ẏ at time `t`.
    fn eval(&mut self, t: f64, q: &[f64], v: &[f64], y: &[f64], a: &mut [f64], ydot: &mut [f64]);
}

/// The integrator's state: a plain struct (checkpointable), owned by the caller.
#[derive(Debug, Clone, PartialEq)]
pub struct ZhaiState {
    /// Current time, s.
    pub t: f64,
    /// Steps taken.
    pub steps: u64,
    /// Coordinates.
    pub q: Vec<f64>,
    /// Velocities.
    pub v: Vec<f64>,
    /// Accelerations at the current state.
    pub a: Vec<f64>,
    /// Accelerations at the previous state.
    pub a_prev: Vec<f64>,
    /// Auxiliary states.
    pub y: Vec<f64>,
    /// Auxiliary rates at the current state.
    pub ydot: Vec<f64>,
    /// Auxiliary rates at the previous state.
    pub ydot_prev: Vec<f64>,
}

/// Zhai's explicit method with parameters ψ and φ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zhai {
    /// Time step h, s.
    pub dt: f64,
    /// ψ (1/2 by default).
    pub psi: f64,
    /// φ (1/2 by default).
    pub phi: f64,
}

impl Zhai {
    /// The method with ψ = φ = 1/2.
    pub fn new(dt: f64) -> Self {
        Zhai {
            dt,
            psi: 0.5,
            phi: 0.5,
        }
    }

    /// Start from (q0, v0, y0) at t0: evaluates the initial derivatives.
    pub fn start<D: Dynamics>(
        &self,
        sys: &mut D,
        t0: f64,
        q0: Vec<f64>,
        v0: Vec<f64>,
        y0: Vec<f64>,
    ) -> ZhaiState {
        let nq = sys.n_q();
        let ny = sys.n_y();
        assert_eq!(q0.len(), nq, "q0 length");
        assert_eq!(v0.len(), nq, "v0 length");
        assert_eq!(y0.len(), ny, "y0 length");
        let mut a = vec![0.0; nq];
        let mut ydot = vec![0.0; ny];
        sys.eval(t0, &q0, &v0, &y0, &mut a, &mut ydot);
        ZhaiState {
            t: t0,
            steps: 0,
            a_prev: a.clone(),
            ydot_prev: ydot.clone(),
            q: q0,
            v: v0,
            a,
            y: y0,
            ydot,
        }
    }

    /// Advance one step and evaluate the derivatives at the new state.
    pub fn step<D: Dynamics>(&self, sys: &mut D, s: &mut ZhaiState) {
        let h = self.dt;
        let (psi, phi) = if s.steps == 0 {
            (0.0, 0.0)
        } else {
            (self.psi, self.phi)
        };
        let cq0 = (0.5 + psi) * h * h;
        let cq1 = psi * h * h;
        let cv0 = (1.0 + phi) * h;
        let cv1 = phi * h;
        update(&mut s.q, &mut s.v, &s.a, &s.a_prev, [h, cq0, cq1, cv0, cv1]);
        for i in 0..s.y.len() {
            s.y[i] += cv0 * s.ydot[i] - cv1 * s.ydot_prev[i];
        }
        std::mem::swap(&mut s.a, &mut s.a_prev);
        std::mem::swap(&mut s.ydot, &mut s.ydot_prev);
        s.t += h;
        s.steps += 1;
        sys.eval(s.t, &s.q, &s.v, &s.y, &mut s.a, &mut s.ydot);
    }
}

/// The position and velocity update of one step, `c` = [h, (½ + ψ)h², ψh², (1 + φ)h, φh]:
/// q += v·h + c₁·a − c₂·a_prev, v += c₃·a − c₄·a_prev, element by element.
///
/// NOTE (CPU dispatch): compiled for the x86-64 baseline and for AVX2, chosen at run time (no FMA,
/// no reassociation: the same bits on every CPU; see `track/ballasted/forces.rs`).
#[multiversion::multiversion(targets("x86_64+avx+avx2"))]
pub(crate) fn update(q: &mut [f64], v: &mut [f64], a: &[f64], a_prev: &[f64], c: [f64; 5]) {
    let [h, cq0, cq1, cv0, cv1] = c;
    for (((qi, vi), &ai), &api) in q.iter_mut().zip(v.iter_mut()).zip(a).zip(a_prev) {
        *qi += *vi * h + cq0 * ai - cq1 * api;
        *vi += cv0 * ai - cv1 * api;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Damped oscillator q̈ = −ω² q − 2ζω q̇ and a first-order decay ẏ = −y/τ.
    struct Osc {
        w: f64,
        zeta: f64,
        tau: f64,
    }

    impl Dynamics for Osc {
        fn n_q(&self) -> usize {
            1
        }
        fn n_y(&self) -> usize {
            1
        }
        fn eval(
            &mut self,
            _t: f64,
            q: &[f64],
            v: &[f64],
            y: &[f64],
            a: &mut [f64],
            yd: &mut [f64],
        ) {
            a[0] = -self.w * self.w * q[0] - 2.0 * self.zeta * self.w * v[0];
            yd[0] = -y[0] / self.tau;
        }
    }

    fn run(w: f64, zeta: f64, tau: f64, dt: f64, t_end: f64) -> ZhaiState {
        let mut sys = Osc { w, zeta, tau };
        let z = Zhai::new(dt);
        let mut s = z.start(&mut sys, 0.0, vec![1.0], vec![0.0], vec![1.0]);
        let n = (t_end / dt).round() as usize;
        for _ in 0..n {
            z.step(&mut sys, &mut s);
        }
        s
    }

    #[test]
    fn undamped_oscillator_matches_cosine() {
        // Analytic: q(t) = cos(ωt). Second-order accurate: error ~ (ωh)² per unit phase.
        let w = 2.0 * std::f64::consts::PI * 5.0;
        let s = run(w, 0.0, 1.0, 1e-4, 1.0);
        assert!((s.q[0] - (w * 1.0).cos()).abs() < 1e-3, "q = {}", s.q[0]);
    }

    #[test]
    fn first_order_state_decays_exponentially() {
        let s = run(1.0, 0.0, 0.05, 1e-4, 0.2);
        let exact = (-0.2f64 / 0.05).exp();
        assert!(
            (s.y[0] - exact).abs() / exact < 1e-3,
            "y = {} vs {}",
            s.y[0],
            exact
        );
    }

    #[test]
    fn halving_the_step_reduces_the_error_at_least_fourfold() {
        // Damped oscillator, analytic solution exp(−ζωt)(cos ω_d t + ζω/ω_d sin ω_d t).
        let (w, zeta): (f64, f64) = (2.0 * std::f64::consts::PI * 20.0, 0.1);
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let t = 0.5;
        let exact = (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
        let e1 = (run(w, zeta, 1.0, 4e-4, t).q[0] - exact).abs();
        let e2 = (run(w, zeta, 1.0, 2e-4, t).q[0] - exact).abs();
        let ratio = e1 / e2;
        assert!(
            ratio > 3.5,
            "convergence ratio {ratio} (second order or better expected)"
        );
    }

    /// q̈ = −ω²q − λq̇ from q = 1, v = 1: the largest |q| over `steps` steps of size h.
    fn damped_peak(w: f64, lambda: f64, h: f64, steps: usize) -> f64 {
        struct Damped {
            w: f64,
            lambda: f64,
        }
        impl Dynamics for Damped {
            fn n_q(&self) -> usize {
                1
            }
            fn n_y(&self) -> usize {
                0
            }
            fn eval(
                &mut self,
                _t: f64,
                q: &[f64],
                v: &[f64],
                _y: &[f64],
                a: &mut [f64],
                _: &mut [f64],
            ) {
                a[0] = -self.w * self.w * q[0] - self.lambda * v[0];
            }
        }
        let mut sys = Damped { w, lambda };
        let z = Zhai::new(h);
        let mut s = z.start(&mut sys, 0.0, vec![1.0], vec![1.0], vec![]);
        let mut peak: f64 = 1.0;
        for _ in 0..steps {
            z.step(&mut sys, &mut s);
            peak = peak.max(s.q[0].abs());
        }
        if peak.is_finite() {
            peak
        } else {
            f64::INFINITY
        }
    }

    #[test]
    fn damped_stability_limit_holds_on_both_sides() {
        // (ω, λ) from undamped to damping only, as on the rail under a wheel (ω = 0, λ = f22/(V·m)).
        for (w, lambda) in [
            (1.0, 0.0),
            (1.0, 0.5),
            (1.0, 3.0),
            (0.0, 1.0),
            (8078.0, 21439.0),
        ] {
            let h = zhai_limit(w, lambda);
            let inside = damped_peak(w, lambda, 0.97 * h, 20_000);
            let beyond = damped_peak(w, lambda, 1.03 * h, 20_000);
            assert!(
                inside < 10.0,
                "(ω, λ) = ({w}, {lambda}): 0.97·limit grows to {inside}"
            );
            assert!(
                beyond > 1e6,
                "(ω, λ) = ({w}, {lambda}): 1.03·limit stays at {beyond}"
            );
        }
    }

    #[test]
    fn stability_limit_of_undamped_oscillator_is_omega_h_two() {
        // ω h = 1.9 stays bounded, ω h = 2.1 grows without bound.
        let stable = run(1.9, 0.0, 1.0, 1.0, 2000.0);
        assert!(stable.q[0].abs() < 10.0);
        let unstable = run(2.1, 0.0, 1.0, 1.0, 2000.0);
        assert!(unstable.q[0].is_nan() || unstable.q[0].abs() >= 1e6);
    }
}

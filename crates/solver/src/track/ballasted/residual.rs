//! The static flexibility that the modal rail leaves out at a wheel point (harmonics beyond K and
//! the dropped shear branch), computed on demand.

use super::BallastedTrack;
use crate::track::timoshenko::{TimoshenkoSection, TorsionSection};

impl BallastedTrack {
    /// Static flexibility of one rail at a wheel point that the modal model leaves out (harmonics
    /// beyond K, and the shear branch of the retained ones): [lateral m/N, vertical m/N, roll
    /// rad/(N·m)], at the torsion centre. The same at every point of the ring. A contact model may
    /// put it in series with the Hertz spring; the track itself does not use it. Computed on each
    /// call (two series of 2·10⁴ terms each), not when the track is built.
    pub fn residual_compliance(&self) -> [f64; 3] {
        [
            residual_bending(&self.lateral, self.length, self.k_max),
            residual_bending(&self.vertical, self.length, self.k_max),
            residual_torsion(&self.torsion, self.length, self.k_max),
        ]
    }
}

/// Residual vertical/lateral flexibility at a point of the ring: Σ over harmonics of
/// (2/L)·(exact static flexibility − retained flexibility); the retained part is the bending
/// branch for k ≤ K and nothing beyond. The sum runs to K + 2·10⁴ with the 1/κ² tail added in closed
/// form.
fn residual_bending(sec: &TimoshenkoSection, length: f64, k_max: usize) -> f64 {
    let kappa = |k: usize| 2.0 * std::f64::consts::PI * k as f64 / length;
    let mut r = 0.0;
    for k in 1..=k_max {
        let kk = kappa(k);
        r += (1.0 / sec.static_stiffness_per_length(kk)
            - 1.0 / sec.bending_mode(kk).stiffness_per_length)
            * 2.0
            / length;
    }
    let k_end = k_max + 20_000;
    for k in k_max + 1..=k_end {
        r += 2.0 / (length * sec.static_stiffness_per_length(kappa(k)));
    }
    // NOTE: Σ_{k>k_end} (2/L)/(κGA·κ²) ≈ L/(2π²·κGA·k_end).
    r + length / (2.0 * std::f64::consts::PI.powi(2) * sec.kga * k_end as f64)
}

/// Residual torsional flexibility at a point: Σ_{k>K} (2/L)/(GK·κ²), rad/(N·m).
fn residual_torsion(sec: &TorsionSection, length: f64, k_max: usize) -> f64 {
    // NOTE: Σ_{k>K} 1/k² = ψ′(K+1), summed directly with a closed-form tail.
    let k_end = k_max + 20_000;
    let mut s = 0.0;
    for k in k_max + 1..=k_end {
        s += 1.0 / (k as f64 * k as f64);
    }
    s += 1.0 / k_end as f64;
    2.0 / length * s * (length / (2.0 * std::f64::consts::PI)).powi(2) / sec.gk
}

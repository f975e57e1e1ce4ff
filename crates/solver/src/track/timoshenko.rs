//! Modal properties of one rail for harmonic deflection shapes: a Timoshenko beam in each bending
//! plane (paper Eqs. 16–17) and a Saint-Venant torsion bar (Eq. 18).
//!
//! For a deflection w = cos(κx) (or sin(κx)) and a section rotation ψ = α·w′ (α = 1 for
//! Euler–Bernoulli), the free Timoshenko equations reduce per wavenumber κ to the 2×2 problem
//!
//! ```text
//!   [ κGA·κ²   κGA·κ      ] [W]        [ ρA  0  ] [W]
//!   [ κGA·κ    EI·κ²+κGA  ] [Ψ]  = ω²  [ 0   ρI ] [Ψ]
//! ```
//!
//! whose two roots are the **bending branch** (ω → √(EI/ρA)·κ² at small κ) and the **shear branch**
//! (ω → √(κGA/ρI), about 5–6 kHz for a CHN60 rail). The track keeps only the bending branch: the
//! explicit integrator at Δt = 1e-4 s cannot carry the shear branch, and it carries a negligible part
//! of the static flexibility at the retained wavelengths. Each bending harmonic is one degree of
//! freedom with deflection amplitude 1; its generalised mass includes the rotary inertia of the
//! section, ρA + ρI·(κα)².
//!
//! The same functions give the simply supported beam of span l (modes sin(nπx/l), κ = nπ/l), which
//! is how they are tested against textbook values.

/// Section properties of a Timoshenko beam in one bending plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimoshenkoSection {
    /// Bending stiffness E·I, N·m².
    pub ei: f64,
    /// Shear stiffness κ·G·A (κ: Timoshenko shear coefficient), N.
    pub kga: f64,
    /// Mass per length ρ·A, kg/m.
    pub rho_a: f64,
    /// Rotary inertia per length ρ·I, kg·m.
    pub rho_i: f64,
}

/// One harmonic of the bending branch, per unit length of beam and unit deflection amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendingMode {
    /// Angular frequency of the free (unsupported) beam, rad/s.
    pub omega: f64,
    /// α: the section rotation is α times the slope of the deflection shape (1 for Euler–Bernoulli,
    /// < 1 when shear deformation takes part of the slope).
    pub rotation_ratio: f64,
    /// Generalised mass per length for unit deflection amplitude, ρA + ρI·(κα)², kg/m (multiply by
    /// ∫ shape² dx for the modal mass).
    pub mass_per_length: f64,
    /// Generalised stiffness per length for unit deflection amplitude, ω²·mass_per_length, N/m².
    pub stiffness_per_length: f64,
}

impl TimoshenkoSection {
    /// The two roots ω² (bending, shear) of the 2×2 dispersion problem at wavenumber κ, (rad/s)².
    fn dispersion_roots(&self, kappa: f64) -> (f64, f64) {
        let k2 = kappa * kappa;
        // NOTE: Eqs. 16–17 with w = W cos κx, ψ = Ψ sin κx: det(K − ω² M) = 0 is
        //   ρA·ρI·λ² − (P + Q)·λ + κGA·EI·κ⁴ = 0, P = ρA(EIκ² + κGA), Q = ρI·κGA·κ²,
        // discriminant (P − Q)² + 4ρA·ρI·(κGA·κ)² (written so that it cannot cancel).
        let a = self.rho_a * self.rho_i;
        let p = self.rho_a * (self.ei * k2 + self.kga);
        let q = self.rho_i * self.kga * k2;
        let c = self.kga * self.ei * k2 * k2;
        let disc = ((p - q) * (p - q) + 4.0 * a * self.kga * self.kga * k2).sqrt();
        let b = p + q;
        // Small root by the cancellation-free form 2c / (b + √disc).
        (2.0 * c / (b + disc), (b + disc) / (2.0 * a))
    }

    /// The bending-branch harmonic at wavenumber κ (rad/m). κ = 0 is the rigid translation.
    pub fn bending_mode(&self, kappa: f64) -> BendingMode {
        if kappa == 0.0 {
            return BendingMode {
                omega: 0.0,
                rotation_ratio: 1.0,
                mass_per_length: self.rho_a,
                stiffness_per_length: 0.0,
            };
        }
        let (lambda, _) = self.dispersion_roots(kappa);
        // NOTE: first row of the 2×2 problem: (κGA·κ² − λρA)·W + κGA·κ·Ψ = 0, so with Ψ = −κα·W
        // (ψ = α·w′ for w = cos κx): α = 1 − λρA / (κGA·κ²).
        let alpha = 1.0 - lambda * self.rho_a / (self.kga * kappa * kappa);
        let mass = self.rho_a + self.rho_i * (kappa * alpha).powi(2);
        BendingMode {
            omega: lambda.sqrt(),
            rotation_ratio: alpha,
            mass_per_length: mass,
            stiffness_per_length: lambda * mass,
        }
    }

    /// Angular frequency of the shear branch at wavenumber κ, rad/s (dropped by the track; for
    /// reports and tests).
    pub fn shear_branch_omega(&self, kappa: f64) -> f64 {
        self.dispersion_roots(kappa).1.sqrt()
    }

    /// Exact static stiffness per length of the beam (both branches) against a transverse load
    /// distribution of wavenumber κ, N/m²: 1 / (1/(EI·κ⁴) + 1/(κGA·κ²)) (bending and shear
    /// flexibility in series).
    pub fn static_stiffness_per_length(&self, kappa: f64) -> f64 {
        let k2 = kappa * kappa;
        1.0 / (1.0 / (self.ei * k2 * k2) + 1.0 / (self.kga * k2))
    }

    /// Euler–Bernoulli angular frequency √(EI/ρA)·κ², rad/s (for comparison).
    pub fn euler_bernoulli_omega(&self, kappa: f64) -> f64 {
        (self.ei / self.rho_a).sqrt() * kappa * kappa
    }

    /// Natural frequencies of the simply supported beam of span `span_m`, modes 1..=n, Hz.
    pub fn simply_supported_frequencies_hz(&self, span_m: f64, n: usize) -> Vec<f64> {
        (1..=n)
            .map(|i| {
                let kappa = i as f64 * std::f64::consts::PI / span_m;
                self.bending_mode(kappa).omega / (2.0 * std::f64::consts::PI)
            })
            .collect()
    }
}

/// Section properties of a Saint-Venant torsion bar (Eq. 18): one degree of freedom per harmonic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionSection {
    /// Torsional stiffness G·K, N·m².
    pub gk: f64,
    /// Polar rotary inertia per length ρ·I₀, kg·m.
    pub rho_ip: f64,
}

impl TorsionSection {
    /// Angular frequency of the free bar at wavenumber κ, √(GK/ρI₀)·κ, rad/s.
    pub fn omega(&self, kappa: f64) -> f64 {
        (self.gk / self.rho_ip).sqrt() * kappa
    }

    /// Generalised stiffness per length for unit twist amplitude, GK·κ², N·m/m.
    pub fn stiffness_per_length(&self, kappa: f64) -> f64 {
        self.gk * kappa * kappa
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Steel bar, square 0.1 m × 0.1 m: E = 210 GPa, ν = 0.3 (G = E/2(1+ν) = 80.77 GPa),
    /// ρ = 7850 kg/m³, κ = 5/6 (the rectangular-section value). With span 1 m these reproduce the
    /// textbook simply supported values 230.7 / 881.5 / 1857 Hz (Timoshenko) and
    /// 234.5 / 938.1 / 2110.8 Hz (Euler–Bernoulli). (κ = 10(1+ν)/(12+11ν) = 0.8497 gives
    /// 230.7 / 882.3 / 1860.3 Hz, 0.2 % off at mode 3, so the reference uses 5/6.)
    fn steel_bar(shear_coefficient: f64) -> TimoshenkoSection {
        let (e, nu, rho, b): (f64, f64, f64, f64) = (210e9, 0.3, 7850.0, 0.1);
        let g = e / (2.0 * (1.0 + nu));
        let area = b * b;
        let inertia = b.powi(4) / 12.0;
        TimoshenkoSection {
            ei: e * inertia,
            kga: shear_coefficient * g * area,
            rho_a: rho * area,
            rho_i: rho * inertia,
        }
    }

    #[test]
    fn simply_supported_timoshenko_frequencies_match_textbook() {
        let f = steel_bar(5.0 / 6.0).simply_supported_frequencies_hz(1.0, 3);
        println!("simply supported Timoshenko: {f:.2?} Hz");
        for (got, want) in f.iter().zip([230.7, 881.5, 1857.0]) {
            let rel = (got - want).abs() / want;
            assert!(
                rel < 5e-4,
                "Timoshenko {got:.2} Hz vs {want} Hz ({:.3} %)",
                rel * 100.0
            );
        }
    }

    #[test]
    fn euler_bernoulli_limit_matches_textbook() {
        let s = steel_bar(5.0 / 6.0);
        // Direct formula, and the Timoshenko branch with shear and rotary inertia switched off.
        let stiff = TimoshenkoSection {
            kga: s.kga * 1e9,
            rho_i: s.rho_i * 1e-12,
            ..s
        };
        let f_stiff = stiff.simply_supported_frequencies_hz(1.0, 3);
        for (n, want) in [234.5, 938.1, 2110.8].into_iter().enumerate() {
            let kappa = (n + 1) as f64 * PI;
            let f_eb = s.euler_bernoulli_omega(kappa) / (2.0 * PI);
            println!(
                "Euler–Bernoulli mode {}: {f_eb:.2} Hz (limit {:.2} Hz)",
                n + 1,
                f_stiff[n]
            );
            assert!((f_eb - want).abs() / want < 5e-4, "EB {f_eb:.2} vs {want}");
            assert!(
                (f_stiff[n] - want).abs() / want < 5e-4,
                "limit {:.2} vs {want}",
                f_stiff[n]
            );
        }
    }

    #[test]
    fn bending_mode_is_an_eigenvector_and_branches_are_ordered() {
        let s = steel_bar(5.0 / 6.0);
        for kappa in [0.5, 3.0, 10.0, 40.0] {
            let m = s.bending_mode(kappa);
            // Residual of the 2×2 problem with (W, Ψ) = (1, −κα).
            let (w, psi) = (1.0, -kappa * m.rotation_ratio);
            let l = m.omega * m.omega;
            let r1 = s.kga * kappa * kappa * w + s.kga * kappa * psi - l * s.rho_a * w;
            let r2 = s.kga * kappa * w + (s.ei * kappa * kappa + s.kga) * psi - l * s.rho_i * psi;
            let scale = s.kga * kappa * kappa;
            assert!(
                r1.abs() / scale < 1e-10 && r2.abs() / scale < 1e-10,
                "κ = {kappa}"
            );
            assert!(m.omega < s.euler_bernoulli_omega(kappa));
            assert!(m.omega < s.shear_branch_omega(kappa));
            assert!(m.rotation_ratio > 0.0 && m.rotation_ratio <= 1.0);
            // The bending branch alone is at least as stiff statically as the full beam.
            assert!(m.stiffness_per_length >= s.static_stiffness_per_length(kappa) * (1.0 - 1e-12));
        }
    }
}

//! Tangential contact forces: Kalker's linear creep law saturated by Shen–Hedrick–Elkins (1983).
//!
//! Sign convention (contact frame, forces on the wheel): creepages ξx (longitudinal), ξy
//! (lateral), φ (spin, 1/m) are relative velocities of the wheel over the rail divided by the
//! rolling speed; the creep forces oppose them.

use super::kalker::CreepCoefficients;

/// Creep forces and spin moment at one contact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepForces {
    /// Longitudinal creep force, N.
    pub fx: f64,
    /// Lateral creep force, N.
    pub fy: f64,
    /// Spin creep moment about the contact normal, N·m.
    pub mz: f64,
}

/// Kalker's linear creep law: F_x = −f11 ξx, F_y = −f22 ξy − f23 φ, M_z = f23 ξy − f33 φ.
/// Creepages ξx, ξy dimensionless, spin φ in 1/m.
#[inline]
pub fn linear_creep(c: &CreepCoefficients, xi_x: f64, xi_y: f64, spin: f64) -> CreepForces {
    // NOTE: Kalker (1967) linear theory, as in contact_models.md (C32 = −C23).
    CreepForces {
        fx: -c.f11 * xi_x,
        fy: -c.f22 * xi_y - c.f23 * spin,
        mz: c.f23 * xi_y - c.f33 * spin,
    }
}

/// Shen–Hedrick–Elkins saturation of linear creep forces for friction coefficient μ and normal
/// force N (N): with F_R = |(F_x, F_y)| and x = F_R/(μN),
/// F'_R = μN·(x − x²/3 + x³/27) for x ≤ 3, μN beyond; every component (F_x, F_y and M_z) is
/// scaled by ε = F'_R/F_R, so the direction is preserved and |F'| ≤ μN.
///
/// ε is evaluated as 1 − x/3 + x²/27 (x ≤ 3) or 1/x (x > 3), which is exact, continuous with
/// continuous slope at x = 3, and finite at F_R = 0 (ε = 1). N ≤ 0 or μ ≤ 0 (or NaN) gives zero
/// forces.
#[inline]
pub fn shen_hedrick_elkins(linear: CreepForces, friction: f64, normal_force_n: f64) -> CreepForces {
    let mu_n = friction * normal_force_n;
    if mu_n.is_nan() || mu_n <= 0.0 {
        return CreepForces::default();
    }
    let x = linear.fx.hypot(linear.fy) / mu_n;
    // NOTE: Shen, Hedrick & Elkins (1983): F'_R/μN = x − x²/3 + x³/27 (x ≤ 3), 1 (x > 3).
    let eps = if x <= 3.0 {
        1.0 - x / 3.0 + x * x / 27.0
    } else if x.is_finite() {
        1.0 / x
    } else {
        0.0
    };
    CreepForces {
        fx: eps * linear.fx,
        fy: eps * linear.fy,
        mz: eps * linear.mz,
    }
}

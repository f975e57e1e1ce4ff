//! Normal contact: the Hertz spring of the paper (Eqs. 24–25) and the Hertz contact ellipse
//! (classical elliptical Hertz theory) that sizes the Kalker creep coefficients.
//!
//! Two separate models, as in Zhai's and Xiao et al.'s formulation:
//! - the **normal force** follows from the penetration with the empirical constant of Eq. 25
//!   (G = 3.86·r^−0.115·10⁻⁸ m/N^(2/3)), not from the local curvatures;
//! - the **ellipse** (semi-axes a, b) follows from the normal force and the principal curvatures
//!   at the contact point by Hertz theory; it feeds Kalker's coefficients (SPEC §3.3).
//!   [`hertz_contact`] also gives the Hertz approach for that force, to cross-check Eq. 25.
//!
//! The ellipse solve uses a table of the Hertz coefficients m, n (and the approach factor)
//! over u = ln(B/A), built once from the exact elliptic-integral equations and interpolated by
//! cubic Hermite pieces with exact slopes: relative error < 1e-8 against the exact solution
//! (tested) at ~50 ns per ellipse (one ln, one cbrt), instead of ~1 µs for iterating on the
//! eccentricity with elliptic integrals at every call.

use std::f64::consts::PI;
use std::sync::OnceLock;

use crate::roots;

/// Largest curvature ratio B/A handled (a/b ≈ 1/460); beyond, the smaller curvature sum is
/// raised to (larger sum)/`MAX_CURVATURE_RATIO`.
pub const MAX_CURVATURE_RATIO: f64 = 1e4;

/// Curvature sum (1/m) used when both sums are ≤ 0 (two flat or concave surfaces, not a Hertz
/// contact): a flat 1000 m radius, giving a large but finite ellipse.
pub const MIN_CURVATURE: f64 = 1e-3;

/// Hertz contact constant of Eq. 25, m/N^(2/3): G = `coefficient`·r^`exponent` with r the
/// wheel's rolling radius at the contact point, m (default 3.86e-8, −0.115).
#[inline]
pub fn hertz_constant(coefficient: f64, exponent: f64, rolling_radius_m: f64) -> f64 {
    // NOTE: Eq. 25, G = 3.86·r^−0.115 × 10⁻⁸ (LM-type tread; r = 0.43 m gives 4.253e-8).
    coefficient * rolling_radius_m.powf(exponent)
}

/// Normal force of the Hertz spring with unilateral constraint, N (Eq. 24): (δ/G)^(3/2) for a
/// penetration δ > 0 (m), else 0. `g` is the Hertz constant, m/N^(2/3).
#[inline]
pub fn normal_force(penetration_m: f64, g: f64) -> f64 {
    // NOTE: Eq. 24, P = [δZ/G]^(3/2) for δZ > 0, 0 otherwise (wheel lift).
    if penetration_m > 0.0 && g > 0.0 {
        let x = penetration_m / g;
        x * x.sqrt()
    } else {
        0.0
    }
}

/// Semi-axes of the Hertz contact ellipse, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ellipse {
    /// Semi-axis in the rolling direction, m.
    pub a: f64,
    /// Semi-axis in the lateral direction, m.
    pub b: f64,
}

/// Hertz solution of one contact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HertzContact {
    /// Contact ellipse, m.
    pub ellipse: Ellipse,
    /// Mutual approach (penetration) of the two bodies that Hertz theory gives for the force, m.
    pub approach_m: f64,
    /// Maximum contact pressure p0 = 3N/(2πab), Pa.
    pub peak_pressure_pa: f64,
}

/// Hertz coefficients of one curvature ratio (Timoshenko & Goodier notation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzCoefficients {
    /// Major semi-axis factor m: a_major = m·(3N/(4E*(A+B)))^(1/3).
    pub m: f64,
    /// Minor semi-axis factor n: a_minor = n·(3N/(4E*(A+B)))^(1/3).
    pub n: f64,
    /// Approach factor r: δ = r·(A+B)·(3N/(4E*(A+B)))^(2/3) (1 for a circle).
    pub r: f64,
}

/// Complete elliptic integrals K(p), E(p) of parameter p = e² ∈ [0, 1) by the
/// arithmetic–geometric mean.
fn elliptic_ke(p: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, (1.0 - p).sqrt());
    let mut sum = 0.5 * p; // Σ 2^(n−1) c_n², starting with c_0² = p
    let mut pow = 0.5;
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
        if c.abs() < 1e-17 {
            break;
        }
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Curvature ratio B/A ≥ 1 produced by an ellipse of eccentricity² p (Hertz):
/// B/A = [E/(1−p) − K]/(K − E), with K, E of parameter p.
fn ratio_of(p: f64) -> f64 {
    let (k, e) = elliptic_ke(p);
    (e / (1.0 - p) - k) / (k - e)
}

/// Exact Hertz coefficients for the curvature ratio `ratio` = B/A ≥ 1 (A ≤ B the half curvature
/// sums in the two principal directions): solves B/A = [E/(1−e²) − K]/(K − E) for the
/// eccentricity e of the ellipse (bisection on ln(1 − e²), 0.2 µs–2 µs; use
/// [`hertz_coefficients`] in loops).
///
/// NOTE: Johnson, Contact Mechanics §3.5 (Eqs. 3.63–3.69): with a ≥ b, e² = 1 − b²/a²,
/// A = (p0 b/E*)(K − E)/(e² a²), δ = (p0 b/E*)K, N = (2/3)π a b p0; hence
/// m³ = 2(K − E)(1 + B/A)/(π e²), n = m·sqrt(1 − e²), r = 2K/(π m).
pub fn hertz_coefficients_exact(ratio: f64) -> HertzCoefficients {
    let ratio = if ratio.is_finite() {
        ratio.max(1.0)
    } else {
        1.0
    };
    if ratio - 1.0 < 1e-12 {
        return HertzCoefficients {
            m: 1.0,
            n: 1.0,
            r: 1.0,
        };
    }
    // Bisection on q = ln(1 − p) ∈ (q_lo, 0): ratio increases as q decreases.
    let (lo, hi) = roots::bisect(-60.0, 0.0, 200, 1e-15, |q| ratio_of(-q.exp_m1()) > ratio);
    let p = -(0.5 * (lo + hi)).exp_m1();
    let (k, e) = elliptic_ke(p);
    // K − E for small p by its series (avoids cancellation): πp/4·(1 + 3p/8 + 45p²/256…)
    let k_minus_e = if p < 1e-4 {
        0.25 * PI * p * (1.0 + p * (3.0 / 8.0 + p * 45.0 / 256.0))
    } else {
        k - e
    };
    let m = (2.0 * k_minus_e * (1.0 + ratio) / (PI * p)).cbrt();
    HertzCoefficients {
        m,
        n: m * (1.0 - p).sqrt(),
        r: 2.0 * k / (PI * m),
    }
}

/// Table of m, n, r over u = ln(B/A) with slopes, for cubic Hermite interpolation.
struct HertzTable {
    du: f64,
    nodes: Vec<[f64; 6]>,
}

const TABLE_STEP: f64 = 0.02;

fn hertz_table() -> &'static HertzTable {
    static TABLE: OnceLock<HertzTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        let u_max = MAX_CURVATURE_RATIO.ln();
        let n = (u_max / TABLE_STEP).ceil() as usize + 1;
        let du = u_max / (n - 1) as f64;
        let logs = |u: f64| {
            let c = hertz_coefficients_exact(u.exp());
            [c.m, c.n, c.r]
        };
        let h = 1e-4;
        let nodes = (0..n)
            .map(|i| {
                let u = i as f64 * du;
                let v = logs(u);
                // Slopes by central differences of the exact solution (one-sided, second order,
                // at the ends); the functions are smooth in u (analytic in e²).
                let d = if i == 0 {
                    let (v1, v2) = (logs(h), logs(2.0 * h));
                    [0, 1, 2].map(|k| (-3.0 * v[k] + 4.0 * v1[k] - v2[k]) / (2.0 * h))
                } else {
                    let (vp, vm) = (logs(u + h), logs(u - h));
                    [0, 1, 2].map(|k| (vp[k] - vm[k]) / (2.0 * h))
                };
                [v[0], v[1], v[2], d[0], d[1], d[2]]
            })
            .collect();
        HertzTable { du, nodes }
    })
}

/// Hertz coefficients m, n, r for the curvature ratio B/A ≥ 1 (values below 1 are taken as 1,
/// above [`MAX_CURVATURE_RATIO`] as that), from the precomputed table.
#[inline]
pub fn hertz_coefficients(ratio: f64) -> HertzCoefficients {
    let t = hertz_table();
    let u = ratio.clamp(1.0, MAX_CURVATURE_RATIO).ln();
    let x = u / t.du;
    let i = (x as usize).min(t.nodes.len() - 2);
    let s = x - i as f64;
    let (n0, n1) = (&t.nodes[i], &t.nodes[i + 1]);
    // Cubic Hermite basis.
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let f = |k: usize| h00 * n0[k] + h10 * t.du * n0[k + 3] + h01 * n1[k] + h11 * t.du * n1[k + 3];
    HertzCoefficients {
        m: f(0),
        n: f(1),
        r: f(2),
    }
}

/// Hertz solution for a normal force (N) and the sums of the principal curvatures of both
/// bodies in the rolling and in the lateral direction (1/m; convex positive, concave negative),
/// for two bodies of the same steel (Young's modulus `young_pa`, Pa; Poisson's ratio `poisson`).
///
/// Each sum must be > 0 for a Hertz contact. A sum ≤ 0 (conformal contact, e.g. a hollow tread
/// on a rail of larger radius) is raised to (the other sum)/[`MAX_CURVATURE_RATIO`], i.e. the
/// longest ellipse the table handles; if both are ≤ 0, both become [`MIN_CURVATURE`]. A force
/// ≤ 0 (or NaN) gives a zero ellipse. Principal directions are assumed aligned with the rolling
/// and lateral directions (wheel and rail axes at right angles, small yaw).
pub fn hertz_contact(
    normal_force_n: f64,
    curvature_rolling: f64,
    curvature_lateral: f64,
    young_pa: f64,
    poisson: f64,
) -> HertzContact {
    if normal_force_n.is_nan() || normal_force_n <= 0.0 {
        return HertzContact::default();
    }
    let (mut kx, mut ky) = (curvature_rolling.max(0.0), curvature_lateral.max(0.0));
    let kmax = kx.max(ky);
    if !kmax.is_finite() || kmax <= 0.0 {
        kx = MIN_CURVATURE;
        ky = MIN_CURVATURE;
    } else {
        let floor = kmax / MAX_CURVATURE_RATIO;
        kx = kx.max(floor);
        ky = ky.max(floor);
    }
    // NOTE: gap h = A x² + B y² with A, B = half the curvature sums; E* = E/(2(1 − ν²)) for two
    // bodies of the same material (1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂).
    let e_star = young_pa / (2.0 * (1.0 - poisson * poisson));
    let sum_ab = 0.5 * (kx + ky);
    let c = hertz_coefficients(kx.max(ky) / kx.min(ky));
    let l = (3.0 * normal_force_n / (4.0 * e_star * sum_ab)).cbrt();
    let (major, minor) = (c.m * l, c.n * l);
    // The major axis lies in the direction of the smaller curvature sum.
    let ellipse = if kx <= ky {
        Ellipse { a: major, b: minor }
    } else {
        Ellipse { a: minor, b: major }
    };
    HertzContact {
        ellipse,
        approach_m: c.r * sum_ab * l * l,
        peak_pressure_pa: 3.0 * normal_force_n / (2.0 * PI * major * minor),
    }
}

/// Hertz contact ellipse, m; see [`hertz_contact`] for the arguments and the clamping of
/// non-Hertzian curvatures.
#[inline]
pub fn hertz_ellipse(
    normal_force_n: f64,
    curvature_rolling: f64,
    curvature_lateral: f64,
    young_pa: f64,
    poisson: f64,
) -> Ellipse {
    hertz_contact(
        normal_force_n,
        curvature_rolling,
        curvature_lateral,
        young_pa,
        poisson,
    )
    .ellipse
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq25_constant_and_eq24_force() {
        let g = hertz_constant(3.86e-8, -0.115, 0.43);
        assert!((g - 4.253e-8).abs() < 5e-12, "{g}");
        assert_eq!(normal_force(-1e-5, g), 0.0);
        assert_eq!(normal_force(0.0, g), 0.0);
        let n = normal_force(1e-4, g);
        assert!((n - (1e-4 / g).powf(1.5)).abs() < 1e-9 * n);
    }

    #[test]
    fn elliptic_integrals() {
        let (k, e) = elliptic_ke(0.0);
        assert!((k - PI / 2.0).abs() < 1e-15 && (e - PI / 2.0).abs() < 1e-15);
        // K(1/2) = 1.854074677301372, E(1/2) = 1.350643881047675 (parameter m = 1/2).
        let (k, e) = elliptic_ke(0.5);
        assert!((k - 1.854074677301372).abs() < 1e-14 && (e - 1.350643881047675).abs() < 1e-14);
    }

    #[test]
    fn table_matches_exact_solution() {
        let mut worst = 0.0f64;
        for j in 0..3000 {
            let ratio = (MAX_CURVATURE_RATIO.ln() * (j as f64 + 0.31) / 3000.0).exp();
            let (t, e) = (hertz_coefficients(ratio), hertz_coefficients_exact(ratio));
            for (a, b) in [(t.m, e.m), (t.n, e.n), (t.r, e.r)] {
                worst = worst.max((a / b - 1.0).abs());
            }
        }
        println!("Hertz table vs exact: worst relative error {worst:.2e}");
        assert!(worst < 1e-9);
    }
}

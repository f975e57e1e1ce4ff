//! Smoothing of measured or tabulated profile points for use in contact mechanics.
//!
//! Choice: a **parametric cubic smoothing spline** (Reinsch 1967) of y(s) and z(s) over the
//! chord length s. Reasons:
//! - the contact needs the profile *curvature* (Hertz ellipse). Differentiating points twice
//!   amplifies their rounding noise: for the LMA file (4 decimals in mm, 0.34 mm spacing) the
//!   noise of an interpolating spline's curvature is of the order of the R450 tread curvature
//!   itself. A smoothing spline filters it with a well-defined length scale.
//! - smoothing y(s), z(s) rather than z(y) treats steep parts (flange, gauge corner, back face)
//!   exactly like flat ones: the filter acts along the curve, not across it.
//! - the smoothing spline's equivalent kernel is of fourth order (Silverman 1984), so straight
//!   lines and circular arcs keep their slope and curvature inside each section; only joints
//!   between sections (where the curvature jumps) are spread over about the smoothing length.
//!
//! The penalty is λ∫(f'')² ds with λ = ℓ⁴ and data weights equal to the length each point
//! represents, so ℓ is a length (the equivalent-kernel bandwidth) independent of point spacing.
//! ℓ = [`SMOOTHING_LENGTH_MM`] = 0.4 mm was chosen on the data (tests in `profiles/tests.rs`):
//! - LMA (4 decimals, 0.34 mm spacing): mean radii of R450/R90/R14/R15 within 0.3 %, local
//!   curvature within 7 % / 8 % / 3 % / 0.2 % (rounding noise; ℓ = 0.3 mm gives 12 % on R450),
//!   steepest flank 81.3° (the flank-angle peak at the R14/R15 inflection flattens as ℓ grows:
//!   81.6° at 0.3 mm, 81.0° at 0.5 mm);
//! - S1002 benchmark points: analytic profile reproduced within 2 µm (normal), curvature of the
//!   flange arcs within 2 % farther than 1.5 mm from the section joints, where the curvature
//!   jumps and the smoothing spreads the jump over ~±1.5 mm.

use super::curve::{CurvePoint, PlaneCurve};

/// Smoothing length ℓ of point profiles, mm (see the module docs).
pub const SMOOTHING_LENGTH_MM: f64 = 0.4;

/// One coordinate as a natural cubic spline on knots `s`: value and second derivative at knots.
#[derive(Debug, Clone)]
struct Spline1 {
    f: Vec<f64>,
    g: Vec<f64>,
}

/// A smoothed profile: two smoothing splines y(s), z(s) sharing the chord-length knots.
#[derive(Debug, Clone)]
pub(crate) struct SmoothedCurve {
    s: Vec<f64>,
    y: Spline1,
    z: Spline1,
}

impl SmoothedCurve {
    /// Smooth the polyline `pts` (any consistent length unit; `ell` in the same unit). Needs at
    /// least 4 distinct consecutive points (checked by the caller).
    pub fn new(pts: &[[f64; 2]], ell: f64) -> Self {
        let n = pts.len();
        let mut s = vec![0.0; n];
        for i in 1..n {
            let (dy, dz) = (pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]);
            s[i] = s[i - 1] + dy.hypot(dz);
        }
        let mut w = vec![0.0; n];
        for i in 0..n {
            let left = if i > 0 { s[i] - s[i - 1] } else { 0.0 };
            let right = if i + 1 < n { s[i + 1] - s[i] } else { 0.0 };
            w[i] = 0.5 * (left + right);
        }
        let lambda = ell.powi(4);
        let ys: Vec<f64> = pts.iter().map(|p| p[0]).collect();
        let zs: Vec<f64> = pts.iter().map(|p| p[1]).collect();
        Self {
            y: smoothing_spline(&s, &ys, &w, lambda),
            z: smoothing_spline(&s, &zs, &w, lambda),
            s,
        }
    }

    fn segment(&self, s: f64) -> usize {
        // Binary search: used only while building tables, never in the time loop.
        let n = self.s.len();
        match self.s.binary_search_by(|k| k.total_cmp(&s)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        }
    }
}

fn eval1(sp: &Spline1, h: f64, i: usize, t: f64) -> (f64, f64, f64) {
    let (f0, f1, g0, g1) = (sp.f[i], sp.f[i + 1], sp.g[i], sp.g[i + 1]);
    let b = (f1 - f0) / h - h * (2.0 * g0 + g1) / 6.0;
    let c3 = (g1 - g0) / (6.0 * h);
    (
        f0 + t * (b + t * (0.5 * g0 + t * c3)),
        b + t * (g0 + 3.0 * c3 * t),
        g0 + 6.0 * c3 * t,
    )
}

impl PlaneCurve for SmoothedCurve {
    fn s_range(&self) -> (f64, f64) {
        (0.0, self.s[self.s.len() - 1])
    }
    fn at(&self, s: f64) -> CurvePoint {
        let i = self.segment(s);
        let h = self.s[i + 1] - self.s[i];
        let t = s - self.s[i];
        let (y, dy, ddy) = eval1(&self.y, h, i, t);
        let (z, dz, ddz) = eval1(&self.z, h, i, t);
        CurvePoint {
            y,
            z,
            dy,
            dz,
            ddy,
            ddz,
        }
    }
}

/// Cubic smoothing spline (Reinsch): minimise Σ wᵢ(Yᵢ − f(sᵢ))² + λ∫f''² ds.
///
/// NOTE: Green & Silverman (1994) §2.3: (R + λ QᵀW⁻¹Q) γ = QᵀY, f = Y − λ W⁻¹ Q γ, with γ the
/// second derivatives at the interior knots (natural spline: γ = 0 at the ends). The matrix is
/// symmetric positive definite and pentadiagonal; it is solved by a banded LDLᵀ factorisation.
fn smoothing_spline(s: &[f64], yv: &[f64], w: &[f64], lambda: f64) -> Spline1 {
    let n = s.len();
    let h: Vec<f64> = (0..n - 1).map(|i| s[i + 1] - s[i]).collect();
    let m = n - 2;
    // Bands of M: diagonal d, first and second super-diagonals e, f (index = row).
    let mut d = vec![0.0; m];
    let mut e = vec![0.0; m];
    let mut f = vec![0.0; m];
    let mut rhs = vec![0.0; m];
    // Column j of Q belongs to interior knot i = j + 1 and has entries at rows i−1, i, i+1.
    let q = |j: usize| -> [f64; 3] {
        let i = j + 1;
        [1.0 / h[i - 1], -1.0 / h[i - 1] - 1.0 / h[i], 1.0 / h[i]]
    };
    for j in 0..m {
        let i = j + 1;
        let qj = q(j);
        d[j] = (h[i - 1] + h[i]) / 3.0
            + lambda * (qj[0] * qj[0] / w[i - 1] + qj[1] * qj[1] / w[i] + qj[2] * qj[2] / w[i + 1]);
        if j + 1 < m {
            let qk = q(j + 1);
            // Overlapping rows: i (qj[1], qk[0]) and i+1 (qj[2], qk[1]).
            e[j] = h[i] / 6.0 + lambda * (qj[1] * qk[0] / w[i] + qj[2] * qk[1] / w[i + 1]);
        }
        if j + 2 < m {
            let qk = q(j + 2);
            f[j] = lambda * qj[2] * qk[0] / w[i + 1];
        }
        rhs[j] = (yv[i + 1] - yv[i]) / h[i] - (yv[i] - yv[i - 1]) / h[i - 1];
    }
    let gamma_inner = solve_pentadiagonal(&d, &e, &f, &rhs);
    let mut g = vec![0.0; n];
    g[1..(m + 1)].copy_from_slice(&gamma_inner);
    let mut fv = vec![0.0; n];
    for r in 0..n {
        let mut qg = 0.0;
        if r + 1 < n {
            qg += (g[r + 1] - g[r]) / h[r];
        }
        if r > 0 {
            qg -= (g[r] - g[r - 1]) / h[r - 1];
        }
        fv[r] = yv[r] - lambda / w[r] * qg;
    }
    Spline1 { f: fv, g }
}

/// Solve M x = b for symmetric positive-definite pentadiagonal M given by its diagonal `d`,
/// first super-diagonal `e` and second super-diagonal `f` (LDLᵀ without pivoting).
fn solve_pentadiagonal(d: &[f64], e: &[f64], f: &[f64], b: &[f64]) -> Vec<f64> {
    let m = d.len();
    // L has unit diagonal and sub-diagonals l1 (i, i−1) and l2 (i, i−2).
    let mut dd = vec![0.0; m];
    let mut l1 = vec![0.0; m];
    let mut l2 = vec![0.0; m];
    for i in 0..m {
        let mut di = d[i];
        if i >= 2 {
            l2[i] = f[i - 2] / dd[i - 2];
        }
        if i >= 1 {
            let mut v = e[i - 1];
            if i >= 2 {
                v -= l2[i] * dd[i - 2] * l1[i - 1];
            }
            l1[i] = v / dd[i - 1];
            di -= l1[i] * l1[i] * dd[i - 1];
        }
        if i >= 2 {
            di -= l2[i] * l2[i] * dd[i - 2];
        }
        dd[i] = di;
    }
    let mut x = b.to_vec();
    for i in 0..m {
        if i >= 1 {
            x[i] -= l1[i] * x[i - 1];
        }
        if i >= 2 {
            x[i] -= l2[i] * x[i - 2];
        }
    }
    for i in 0..m {
        x[i] /= dd[i];
    }
    for i in (0..m).rev() {
        if i + 1 < m {
            x[i] -= l1[i + 1] * x[i + 1];
        }
        if i + 2 < m {
            x[i] -= l2[i + 2] * x[i + 2];
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pentadiagonal_solver_matches_dense_product() {
        let m = 7;
        let d: Vec<f64> = (0..m).map(|i| 6.0 + i as f64).collect();
        let e: Vec<f64> = (0..m).map(|i| -1.0 - 0.1 * i as f64).collect();
        let f: Vec<f64> = (0..m).map(|i| 0.5 + 0.05 * i as f64).collect();
        let b: Vec<f64> = (0..m).map(|i| (i as f64).sin() + 1.0).collect();
        let x = solve_pentadiagonal(&d, &e, &f, &b);
        for i in 0..m {
            let mut r = d[i] * x[i];
            if i + 1 < m {
                r += e[i] * x[i + 1];
            }
            if i >= 1 {
                r += e[i - 1] * x[i - 1];
            }
            if i + 2 < m {
                r += f[i] * x[i + 2];
            }
            if i >= 2 {
                r += f[i - 2] * x[i - 2];
            }
            assert!((r - b[i]).abs() < 1e-12, "row {i}: {r} vs {}", b[i]);
        }
    }

    #[test]
    fn smoothing_keeps_an_arc_and_a_line() {
        // Points on a circle of radius 14 (mm) with rounding noise of 4 decimals.
        let pts: Vec<[f64; 2]> = (0..200)
            .map(|i| {
                let a = -0.8 + 1.6 * i as f64 / 199.0;
                let round = |v: f64| (v * 1e4).round() / 1e4;
                [round(14.0 * a.sin()), round(-14.0 * a.cos())]
            })
            .collect();
        let c = SmoothedCurve::new(&pts, SMOOTHING_LENGTH_MM);
        let (s0, s1) = c.s_range();
        // Away from the ends (the natural end condition f'' = 0 bends the last ~3ℓ).
        for k in 0..=50 {
            let s = s0 + 0.2 * (s1 - s0) + 0.6 * (s1 - s0) * k as f64 / 50.0;
            let p = c.at(s);
            let kappa = (p.ddz * p.dy - p.dz * p.ddy) / (p.dy * p.dy + p.dz * p.dz).powf(1.5);
            assert!(
                (kappa * 14.0 - 1.0).abs() < 2e-3,
                "s={s}: R={}",
                1.0 / kappa
            );
            assert!(((p.y * p.y + p.z * p.z).sqrt() - 14.0).abs() < 2e-4);
        }
    }
}

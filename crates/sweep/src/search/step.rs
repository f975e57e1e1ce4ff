//! The step inside a bracket `[lo, hi]`: a safeguarded secant (Illinois) step on the margin in
//! the configured variable, upgraded to a monotone cubic (Fritsch–Carlson PCHIP) by the nearest
//! observations outside the bracket, and the placement that keeps a step clear of the ends.

use super::bracket::{Class, End, Sample};
use super::types::SecantVariable;
use super::PointSearch;

/// Margins of a yes/no outcome (`derailment`): −1 not exceeded, +1 exceeded. A bracket whose
/// ends carry exactly these margins is bisected (they carry nothing to interpolate).
pub const YES_NO_MARGINS: (f64, f64) = (-1.0, 1.0);

/// Fraction of the tolerance that a step keeps from the bracket ends.
const CLOSE: f64 = 0.9;

/// At most this many Illinois halvings of a stale margin.
const MAX_HALVINGS: u32 = 60;

impl SecantVariable {
    fn forward(self, u: f64) -> f64 {
        match self {
            SecantVariable::Wind => u,
            SecantVariable::WindSquared => u * u,
        }
    }

    fn inverse(self, t: f64) -> f64 {
        match self {
            SecantVariable::Wind => t,
            SecantVariable::WindSquared => t.max(0.0).sqrt(),
        }
    }
}

impl PointSearch {
    /// Illinois step in the configured variable, or `None` to bisect.
    ///
    /// The margin is interpolated between the bracket ends by a monotone cubic (Fritsch–Carlson
    /// PCHIP) whose end slopes come from the nearest observations outside the bracket; without
    /// such neighbours the cubic is the straight secant. The end that stayed put for `k ≥ 2`
    /// consecutive narrowings has its margin scaled by 2^−(k−1) (Illinois).
    pub(super) fn secant(&self, i: usize, samples: &[Sample], lo: End, hi: End) -> Option<f64> {
        let s = &self.states[i];
        let (mut f_lo, mut f_hi) = (lo.margin?, hi.margin?);
        if !(f_lo < 0.0 && f_hi > 0.0) || (f_lo, f_hi) == YES_NO_MARGINS {
            return None;
        }
        let var = self.config.secant_variable;
        let (t_lo, t_hi) = (var.forward(lo.wind), var.forward(hi.wind));
        // End slopes of the cubic from the nearest observations with margins outside the
        // bracket (Fritsch–Carlson); without a neighbour, the secant slope (a straight line).
        let known = |s: &&Sample| s.class != Class::Unknown && s.margin.is_some();
        let below = samples
            .iter()
            .rev()
            .filter(known)
            .find(|s| s.wind < lo.wind);
        let above = samples.iter().filter(known).find(|s| s.wind > hi.wind);
        let h = t_hi - t_lo;
        let delta = (f_hi - f_lo) / h;
        let d_lo = match below.and_then(|b| Some((var.forward(b.wind), b.margin?))) {
            Some((t_b, f_b)) => fc_slope(t_lo - t_b, (f_lo - f_b) / (t_lo - t_b), h, delta),
            None => delta,
        };
        let d_hi = match above.and_then(|a| Some((var.forward(a.wind), a.margin?))) {
            Some((t_a, f_a)) => fc_slope(h, delta, t_a - t_hi, (f_a - f_hi) / (t_a - t_hi)),
            None => delta,
        };
        f_lo *= halving(s.stale_lo);
        f_hi *= halving(s.stale_hi);
        let t = t_lo + h * hermite_root(f_lo, f_hi, d_lo * h, d_hi * h);
        let x = var.inverse(t);
        (x.is_finite() && x > lo.wind && x < hi.wind).then_some(x)
    }
}

/// Fritsch–Carlson slope at a point between a segment of width `h1`, slope `d1` (left) and one of
/// width `h2`, slope `d2` (right): weighted harmonic mean, 0 where the slopes disagree in sign.
fn fc_slope(h1: f64, d1: f64, h2: f64, d2: f64) -> f64 {
    if !d1.is_finite() || !d2.is_finite() || d1 * d2 <= 0.0 {
        return 0.0;
    }
    let w1 = 2.0 * h2 + h1;
    let w2 = h2 + 2.0 * h1;
    (w1 + w2) / (w1 / d1 + w2 / d2)
}

/// Root in [0, 1] of the cubic Hermite p with p(0) = f0 < 0 < p(1) = f1 and end derivatives
/// m0, m1 (per unit of the segment), by 40 bisections (p is monotone for Fritsch–Carlson slopes;
/// in any case a sign change is bracketed); 2^−40 of the bracket is far below the wind rounding.
fn hermite_root(f0: f64, f1: f64, m0: f64, m1: f64) -> f64 {
    let p = |t: f64| {
        let t2 = t * t;
        let t3 = t2 * t;
        (2.0 * t3 - 3.0 * t2 + 1.0) * f0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * f1
            + (t3 - t2) * m1
    };
    let (mut a, mut b) = (0.0_f64, 1.0_f64);
    for _ in 0..40 {
        let mid = 0.5 * (a + b);
        if p(mid) > 0.0 {
            b = mid;
        } else {
            a = mid;
        }
    }
    0.5 * (a + b)
}

/// Illinois factor 2^−(k−1) for a margin left in place for `k ≥ 2` consecutive narrowings.
fn halving(stale: u32) -> f64 {
    let mut f = 1.0;
    for _ in 1..stale.min(MAX_HALVINGS) {
        f *= 0.5;
    }
    f
}

/// Keep a step clear of the bracket ends (at least `CLOSE·tol`), or, in a bracket at most
/// `2·CLOSE·tol` wide, place it so that either outcome closes the bracket.
pub(super) fn place(lo: f64, hi: f64, x: f64, tol: f64) -> f64 {
    let k = CLOSE * tol;
    if hi - lo <= 2.0 * k {
        x.clamp(hi - k, lo + k)
    } else if x - lo < k {
        lo + k
    } else if hi - x < k {
        hi - k
    } else {
        x
    }
}

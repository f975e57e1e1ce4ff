//! Bracketed root finders of one variable, shared by the profile resampling (`profiles/`), the
//! contact ellipse (`contact/hertz.rs`), the contact-geometry settle (`contact/geometry/settle.rs`)
//! the conditioning of the ballasted track (`track/ballasted/conditioning.rs`) and the sweep's warm
//! start (`xwind_sweep::Schedule`, the wind speed of a predicted load).
//!
//! Every finder keeps the root inside a bracket on which the function changes sign, so it cannot
//! run away. The stopping rules stay with the callers (they differ, and each caller's results are
//! part of the golden baseline): [`bisect`] and [`newton_bracketed`] take theirs as arguments,
//! [`Illinois`] is a bracket that the caller steps in its own loop.

/// Root of `f` on `[a, b]` where f(a), f(b) have opposite signs (or one is zero): Newton steps
/// with a bisection safeguard. `f` returns (value, derivative). Stops when the Newton step is below
/// 10⁻¹⁵·(1 + |x|), when the bracket is narrower than 10⁻¹⁶·(1 + |x|), or after 200 steps.
pub fn newton_bracketed(mut a: f64, mut b: f64, f: impl Fn(f64) -> (f64, f64)) -> f64 {
    let (fa, _) = f(a);
    let (fb, _) = f(b);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let rising = fb > fa;
    let mut x = 0.5 * (a + b);
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == rising {
            b = x;
        } else {
            a = x;
        }
        let newton = x - fx / dfx;
        if dfx != 0.0 && (fx / dfx).abs() <= 1e-15 * (1.0 + x.abs()) {
            return newton.clamp(a.min(b), a.max(b));
        }
        x = if dfx != 0.0 && newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        if (b - a).abs() <= 1e-16 * (1.0 + x.abs()) {
            break;
        }
    }
    x
}

/// Bisection of `[lo, hi]` for a root located by a predicate: `root_above(x)` is true when the
/// root lies above x. At most `max_iter` halvings; stops as soon as the bracket is narrower than
/// `tol`. Returns the final bracket (lo, hi).
pub fn bisect(
    mut lo: f64,
    mut hi: f64,
    max_iter: usize,
    tol: f64,
    mut root_above: impl FnMut(f64) -> bool,
) -> (f64, f64) {
    for _ in 0..max_iter {
        let mid = 0.5 * (lo + hi);
        if root_above(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < tol {
            break;
        }
    }
    (lo, hi)
}

/// Which end of an [`Illinois`] bracket the last update replaced.
#[derive(Debug, Clone, Copy, PartialEq)]
enum End {
    Lo,
    Hi,
}

/// A bracket `[lo, hi]` of a root of a continuous function f with the values of f at its ends,
/// refined by the Illinois method (regula falsi that halves the value kept at one end when the
/// other end has been replaced twice in a row, so that a convex f does not stall).
///
/// The caller evaluates f at a point it chooses — usually [`Self::secant`], safeguarded — and
/// passes the value to [`Self::update`]; it decides when to stop.
#[derive(Debug, Clone, Copy)]
pub struct Illinois {
    lo: f64,
    f_lo: f64,
    hi: f64,
    f_hi: f64,
    /// f ≤ 0 at `lo` (rising through the root), else f > 0 at `lo` (falling).
    rising: bool,
    last: Option<End>,
}

impl Illinois {
    /// A bracket lo < hi with f(lo) and f(hi) of opposite signs; a zero value counts as negative,
    /// and the sign of f(lo) fixes the orientation.
    pub fn new(lo: f64, f_lo: f64, hi: f64, f_hi: f64) -> Self {
        Illinois {
            lo,
            f_lo,
            hi,
            f_hi,
            rising: f_lo <= 0.0,
            last: None,
        }
    }

    /// Lower end of the bracket.
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper end of the bracket.
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// Width hi − lo of the bracket.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// The false-position point: where the chord through the two ends (with their current,
    /// possibly halved, values) crosses zero. Not safeguarded: it may fall outside the bracket or
    /// be NaN when both values are equal.
    pub fn secant(&self) -> f64 {
        self.hi - self.f_hi * (self.hi - self.lo) / (self.f_hi - self.f_lo)
    }

    /// Replace the end on the same side of the root as x by (x, fx): the end where f > 0 if
    /// fx > 0, else the other. When the same end is replaced twice in a row, the value at the
    /// other end is halved.
    pub fn update(&mut self, x: f64, fx: f64) {
        if (fx > 0.0) == self.rising {
            self.hi = x;
            self.f_hi = fx;
            if self.last == Some(End::Hi) {
                self.f_lo *= 0.5;
            }
            self.last = Some(End::Hi);
        } else {
            self.lo = x;
            self.f_lo = fx;
            if self.last == Some(End::Lo) {
                self.f_hi *= 0.5;
            }
            self.last = Some(End::Lo);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drive an Illinois bracket with the secant point clamped to the bracket until it is narrower
    /// than `tol` or f vanishes; returns the last point and the number of evaluations.
    fn illinois_root(f: impl Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> (f64, usize) {
        let mut br = Illinois::new(lo, f(lo), hi, f(hi));
        let mut x = 0.5 * (lo + hi);
        for n in 1..=200 {
            x = br.secant().clamp(br.lo(), br.hi());
            let fx = f(x);
            if fx == 0.0 || br.width() < tol {
                return (x, n);
            }
            br.update(x, fx);
            assert!(br.lo() <= br.hi(), "bracket inverted at {n}");
        }
        (x, 200)
    }

    #[test]
    fn newton_bracketed_finds_analytic_roots_to_1e_15() {
        // Rising: x³ = 2.
        let r = newton_bracketed(0.0, 3.0, |x: f64| (x * x * x - 2.0, 3.0 * x * x));
        assert!((r - 2.0f64.cbrt()).abs() < 1e-15, "{r}");
        // Falling, derivative of the wrong sign at the start: sin x = 1/2.
        let r = newton_bracketed(-1.0, 2.0, |x: f64| (0.5 - x.sin(), -x.cos()));
        assert!((r - 0.5f64.asin()).abs() < 1e-15, "{r}");
        // Zero derivative inside the bracket (at 0): bisection steps take over; x³ = 10⁻³.
        let r = newton_bracketed(-1.0, 1.0, |x: f64| (x * x * x - 1e-3, 3.0 * x * x));
        assert!((r - 0.1).abs() < 1e-15, "{r}");
        // A root at an end is returned exactly.
        assert_eq!(newton_bracketed(1.0, 4.0, |x: f64| (x - 1.0, 1.0)), 1.0);
        assert_eq!(newton_bracketed(0.0, 1.0, |x: f64| (x - 1.0, 1.0)), 1.0);
    }

    #[test]
    fn bisect_halves_to_the_tolerance_or_the_step_limit() {
        // √2 from x² < 2, to 10⁻¹⁵ (the bracket ends are then within one or two ulps of √2).
        let (lo, hi) = bisect(0.0, 2.0, 200, 1e-15, |x| x * x < 2.0);
        let root = std::f64::consts::SQRT_2;
        assert!(lo <= root && root <= hi, "[{lo}, {hi}]");
        assert!(hi - lo < 1e-15);
        // Falling predicate orientation: root of e^(−x) = 1/2 at ln 2, bracket [0, 1].
        let (lo, hi) = bisect(0.0, 1.0, 200, 1e-14, |x| (-x).exp() > 0.5);
        assert!((0.5 * (lo + hi) - std::f64::consts::LN_2).abs() < 1e-14);
        // Ten halvings of [0, 2]: width 2/2¹⁰ exactly, whatever the tolerance.
        let (lo, hi) = bisect(0.0, 2.0, 10, 0.0, |x| x * x < 2.0);
        assert_eq!(hi - lo, 2.0 / 1024.0);
        assert!(lo <= root && root <= hi);
    }

    #[test]
    fn illinois_finds_analytic_roots_faster_than_bisection() {
        // Falling: cos x = x (Dottie number), to 10⁻¹².
        let dottie = 0.739_085_133_215_160_6;
        let (x, n) = illinois_root(|x| x.cos() - x, 0.0, 1.0, 1e-12);
        assert!((x - dottie).abs() < 1e-12, "{x}");
        // Rising: x³ = 2 on [0, 2], to 10⁻¹².
        let (x, m) = illinois_root(|x| x * x * x - 2.0, 0.0, 2.0, 1e-12);
        assert!((x - 2.0f64.cbrt()).abs() < 1e-12, "{x}");
        // Strongly convex, where plain regula falsi keeps one end for ever: x¹⁰ = 1/2 on [0, 1].
        let (x, k) = illinois_root(|x| x.powi(10) - 0.5, 0.0, 1.0, 1e-12);
        assert!((x - 0.5f64.powf(0.1)).abs() < 1e-12, "{x}");
        // Bisection needs 40 halvings for 10⁻¹² on a unit bracket.
        assert!(n < 20 && m < 20 && k < 40, "evaluations {n}, {m}, {k}");
    }

    #[test]
    fn illinois_halves_the_kept_end_after_two_updates_on_one_side() {
        // f(x) = x − 0.1 on [0, 1], fed points on the high side only.
        let mut br = Illinois::new(0.0, -0.1, 1.0, 0.9);
        assert_eq!(br.secant(), 1.0 - 0.9 * (1.0 - 0.0) / (0.9 - -0.1));
        br.update(0.5, 0.4);
        assert_eq!((br.lo(), br.hi()), (0.0, 0.5));
        assert_eq!(br.f_lo, -0.1);
        br.update(0.3, 0.2);
        assert_eq!((br.lo(), br.hi()), (0.0, 0.3));
        assert_eq!(br.f_lo, -0.05, "kept end halved");
        // Then a point on the low side: the high end's value is not halved.
        br.update(0.05, -0.05);
        assert_eq!((br.lo(), br.hi(), br.f_hi), (0.05, 0.3, 0.2));
        // Zero counts as negative.
        br.update(0.1, 0.0);
        assert_eq!((br.lo(), br.hi()), (0.1, 0.3));
    }
}

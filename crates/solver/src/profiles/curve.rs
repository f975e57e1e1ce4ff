//! Profiles as parametric plane curves (y(s), z(s)), and their resampling into a [`ProfileTable`]
//! on a uniform lateral grid.
//!
//! A parametric form handles steep and near-vertical parts (rail gauge face, wheel flange back)
//! that a function z(y) cannot be fitted on directly; the table is then built from the exact
//! curve by solving y(s) = y_k at every grid node.

use super::table::{grid, ProfilePoint, ProfileTable};
use crate::roots::newton_bracketed;

/// A point of a parametric curve and its first two derivatives with respect to the parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CurvePoint {
    pub y: f64,
    pub z: f64,
    pub dy: f64,
    pub dz: f64,
    pub ddy: f64,
    pub ddz: f64,
}

impl CurvePoint {
    /// The point as a graph z(y): slope dz/dy and second derivative d²z/dy².
    pub fn as_graph(&self) -> ProfilePoint {
        ProfilePoint {
            z: self.z,
            dz: self.dz / self.dy,
            ddz: (self.ddz * self.dy - self.dz * self.ddy) / (self.dy * self.dy * self.dy),
        }
    }
}

/// A plane curve parametrised by s on `[s_min, s_max]` (s need not be the arc length, but must
/// be of the same order: the resampler marches in steps of s).
pub(crate) trait PlaneCurve {
    /// Parameter range.
    fn s_range(&self) -> (f64, f64);
    /// Point and derivatives at parameter s.
    fn at(&self, s: f64) -> CurvePoint;
}

impl<C: PlaneCurve + ?Sized> PlaneCurve for &C {
    fn s_range(&self) -> (f64, f64) {
        (**self).s_range()
    }
    fn at(&self, s: f64) -> CurvePoint {
        (**self).at(s)
    }
}

/// A curve rotated by angle `theta` (z down, y lateral: y' = cos·y + sin·z, z' = −sin·y + cos·z)
/// and then translated by (`shift_y`, `shift_z`).
pub(crate) struct Placed<C> {
    pub inner: C,
    pub cos: f64,
    pub sin: f64,
    pub shift_y: f64,
    pub shift_z: f64,
}

impl<C: PlaneCurve> PlaneCurve for Placed<C> {
    fn s_range(&self) -> (f64, f64) {
        self.inner.s_range()
    }
    fn at(&self, s: f64) -> CurvePoint {
        let p = self.inner.at(s);
        let (c, sn) = (self.cos, self.sin);
        CurvePoint {
            y: c * p.y + sn * p.z + self.shift_y,
            z: -sn * p.y + c * p.z + self.shift_z,
            dy: c * p.dy + sn * p.dz,
            dz: -sn * p.dy + c * p.dz,
            ddy: c * p.ddy + sn * p.ddz,
            ddz: -sn * p.ddy + c * p.ddz,
        }
    }
}

/// Dense samples of a curve, used to bracket roots.
pub(crate) struct Samples {
    pub s: Vec<f64>,
    pub p: Vec<CurvePoint>,
}

impl Samples {
    /// Sample `curve` with parameter steps of at most `ds`.
    pub fn new(curve: &impl PlaneCurve, ds: f64) -> Self {
        let (s0, s1) = curve.s_range();
        let n = (((s1 - s0) / ds).ceil() as usize).max(1);
        let s: Vec<f64> = (0..=n)
            .map(|i| s0 + (s1 - s0) * i as f64 / n as f64)
            .collect();
        let p = s.iter().map(|&si| curve.at(si)).collect();
        Self { s, p }
    }

    /// Index of the sample with the smallest z (the highest point when z points down).
    pub fn argmin_z(&self) -> usize {
        let mut best = 0;
        for i in 1..self.p.len() {
            if self.p[i].z < self.p[best].z {
                best = i;
            }
        }
        best
    }

    /// Index of the sample whose y is closest to `y`.
    pub fn nearest_y(&self, y: f64) -> usize {
        let mut best = 0;
        for i in 1..self.p.len() {
            if (self.p[i].y - y).abs() < (self.p[best].y - y).abs() {
                best = i;
            }
        }
        best
    }

    /// The largest index range around `anchor` on which y increases strictly and the graph slope
    /// |dz/dy| stays at or below `max_slope`.
    pub fn graph_range(&self, anchor: usize, max_slope: f64) -> (usize, usize) {
        let ok = |p: &CurvePoint| p.dy > 0.0 && p.dz.abs() <= max_slope * p.dy;
        let mut lo = anchor;
        while lo > 0 && ok(&self.p[lo - 1]) && self.p[lo - 1].y < self.p[lo].y {
            lo -= 1;
        }
        let mut hi = anchor;
        while hi + 1 < self.p.len() && ok(&self.p[hi + 1]) && self.p[hi + 1].y > self.p[hi].y {
            hi += 1;
        }
        (lo, hi)
    }
}

/// Resample the part `[lo, hi]` of the samples (y strictly increasing there) at the multiples of
/// `dy` inside it.
pub(crate) fn resample(
    name: &str,
    curve: &impl PlaneCurve,
    samples: &Samples,
    (lo, hi): (usize, usize),
    dy: f64,
) -> ProfileTable {
    let (first, n) = grid(samples.p[lo].y, samples.p[hi].y, dy);
    let mut nodes = Vec::with_capacity(n);
    let mut j = lo;
    for k in 0..n {
        let y = (first + k as i64) as f64 * dy;
        while j + 1 < hi && samples.p[j + 1].y < y {
            j += 1;
        }
        let s = newton_bracketed(samples.s[j], samples.s[(j + 1).min(hi)], |s| {
            let p = curve.at(s);
            (p.y - y, p.dy)
        });
        let mut p = curve.at(s);
        p.y = y;
        nodes.push(p.as_graph());
    }
    ProfileTable::from_nodes(name, first as f64 * dy, dy, nodes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle of radius r around the origin, upper half (z down: z = −sqrt(r² − y²)),
    /// parametrised by the angle times r.
    struct Circle(f64);
    impl PlaneCurve for Circle {
        fn s_range(&self) -> (f64, f64) {
            (
                -0.5 * std::f64::consts::PI * self.0,
                0.5 * std::f64::consts::PI * self.0,
            )
        }
        fn at(&self, s: f64) -> CurvePoint {
            let r = self.0;
            let phi = s / r;
            CurvePoint {
                y: r * phi.sin(),
                z: -r * phi.cos(),
                dy: phi.cos(),
                dz: phi.sin(),
                ddy: -phi.sin() / r,
                ddz: phi.cos() / r,
            }
        }
    }

    #[test]
    fn circle_resampled_as_a_graph() {
        let c = Circle(0.013);
        let smp = Samples::new(&c, 2e-5);
        let range = smp.graph_range(smp.argmin_z(), 20.0);
        let t = resample("circle", &c, &smp, range, 5e-5);
        // Slope 20 is reached at |y| = r·sin(atan 20).
        let y_end = 0.013 * (20.0f64).atan().sin();
        assert!((t.y_max() - y_end).abs() < 6e-5, "{} vs {y_end}", t.y_max());
        for j in 0..1000 {
            let y = t.y_min() + (t.y_max() - t.y_min()) * (j as f64 + 0.5) / 1000.0;
            let p = t.eval(y);
            let z = -(0.013f64 * 0.013 - y * y).sqrt();
            let curvature = p.ddz / (1.0 + p.dz * p.dz).powf(1.5);
            assert!(
                ((p.z - z) / (1.0 + p.dz * p.dz).sqrt()).abs() < 1e-7,
                "y={y}"
            );
            // Curvature within 0.1 % up to slope 5 (79°), 1 % up to 10, 2 % up to 20 (87°).
            let tol = match p.dz.abs() {
                s if s < 5.0 => 1e-3,
                s if s < 10.0 => 1e-2,
                _ => 2e-2,
            };
            assert!((curvature * 0.013 - 1.0).abs() < tol, "y={y} k={curvature}");
        }
    }
}

//! A profile sampled on a uniform lateral grid, interpolated by quintic Hermite pieces.

/// Height, slope and second derivative of a profile at one lateral position (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProfilePoint {
    /// Profile height z(y), m (meaning of z set by the owner: wheel radius increase or rail depth).
    pub z: f64,
    /// Slope dz/dy, dimensionless.
    pub dz: f64,
    /// Second derivative d²z/dy², 1/m. The curvature of the profile line is
    /// `ddz / (1 + dz²)^1.5`.
    pub ddz: f64,
}

/// A profile sampled on a uniform lateral grid with first and second derivatives (SI).
///
/// Between nodes the profile is the quintic Hermite polynomial matching z, dz/dy and d²z/dy² at
/// both ends of the cell, so z, dz and ddz are all continuous (ddz is a usable curvature for the
/// Hertz ellipse). Evaluation is index arithmetic plus one polynomial: no search, no allocation.
/// Outside `[y_min, y_max]` the profile continues as a straight line with the end slope and
/// `ddz = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileTable {
    name: String,
    y0: f64,
    dy: f64,
    inv_dy: f64,
    /// Nodes `[z, dz, ddz]`.
    nodes: Vec<[f64; 3]>,
    /// Per cell, the quintic's coefficients c0…c5 in the local coordinate u ∈ [0, 1]
    /// (precomputed so that `eval` is one load and three Horner schemes).
    cells: Vec<[f64; 6]>,
}

/// Index of the first multiple of `dy` at or above `y_min` and the number of multiples in
/// `[y_min, y_max]` (at least 2).
pub(crate) fn grid(y_min: f64, y_max: f64, dy: f64) -> (i64, usize) {
    let first = (y_min / dy - 1e-9).ceil() as i64;
    let last = (y_max / dy + 1e-9).floor() as i64;
    (first, ((last - first + 1).max(2)) as usize)
}

impl ProfileTable {
    /// Build a table from node values at `y0 + i·dy` (m). Needs at least two nodes and `dy > 0`;
    /// those are checked by the profile builders, so a violation here is a programming error.
    pub fn from_nodes(name: impl Into<String>, y0: f64, dy: f64, nodes: Vec<ProfilePoint>) -> Self {
        assert!(
            nodes.len() >= 2 && dy > 0.0,
            "profile table needs >= 2 nodes and dy > 0"
        );
        let h = dy;
        let cells = nodes
            .windows(2)
            .map(|w| {
                let (p0, v0, a0) = (w[0].z, w[0].dz, w[0].ddz);
                let (p1, v1, a1) = (w[1].z, w[1].dz, w[1].ddz);
                // NOTE: quintic Hermite in u ∈ [0, 1]: p(u) = c0 + c1 u + … + c5 u⁵ with p, p', p''
                // matching both nodes (p' = h·dz, p'' = h²·ddz).
                let c1 = h * v0;
                let c2 = 0.5 * h * h * a0;
                let rem = p1 - p0 - c1 - c2;
                let d1 = h * v1 - c1 - 2.0 * c2;
                let d2 = h * h * a1 - 2.0 * c2;
                [
                    p0,
                    c1,
                    c2,
                    10.0 * rem - 4.0 * d1 + 0.5 * d2,
                    -15.0 * rem + 7.0 * d1 - d2,
                    6.0 * rem - 3.0 * d1 + 0.5 * d2,
                ]
            })
            .collect();
        Self {
            name: name.into(),
            y0,
            dy,
            inv_dy: 1.0 / dy,
            nodes: nodes.iter().map(|p| [p.z, p.dz, p.ddz]).collect(),
            cells,
        }
    }

    /// Sample an analytic profile `f(y)` (exact z, dz, ddz) at the multiples of `dy` inside
    /// `[y_min, y_max]`, m (nodes on a global grid, so y = 0 is a node when it is in range).
    pub fn from_fn(
        name: impl Into<String>,
        y_min: f64,
        y_max: f64,
        dy: f64,
        f: impl Fn(f64) -> ProfilePoint,
    ) -> Self {
        let (first, n) = grid(y_min, y_max, dy);
        let nodes = (0..n).map(|i| f((first + i as i64) as f64 * dy)).collect();
        Self::from_nodes(name, first as f64 * dy, dy, nodes)
    }

    /// Profile name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// First grid node, m.
    pub fn y_min(&self) -> f64 {
        self.y0
    }

    /// Last grid node, m.
    pub fn y_max(&self) -> f64 {
        self.y0 + (self.nodes.len() - 1) as f64 * self.dy
    }

    /// Grid spacing, m.
    pub fn dy(&self) -> f64 {
        self.dy
    }

    /// Number of grid nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false (a table has at least two nodes); present for API completeness.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node at index `i` (y = y_min + i·dy).
    pub fn node(&self, i: usize) -> ProfilePoint {
        let [z, dz, ddz] = self.nodes[i];
        ProfilePoint { z, dz, ddz }
    }

    /// Height, slope and second derivative at lateral position `y`, m.
    #[inline]
    pub fn eval(&self, y: f64) -> ProfilePoint {
        let t = (y - self.y0) * self.inv_dy;
        let last = self.nodes.len() - 1;
        if t < 0.0 {
            let [z, dz, _] = self.nodes[0];
            return ProfilePoint {
                z: z + dz * (y - self.y0),
                dz,
                ddz: 0.0,
            };
        }
        if t > last as f64 {
            let [z, dz, _] = self.nodes[last];
            return ProfilePoint {
                z: z + dz * (y - self.y_max()),
                dz,
                ddz: 0.0,
            };
        }
        if t.is_nan() {
            return ProfilePoint {
                z: f64::NAN,
                dz: f64::NAN,
                ddz: f64::NAN,
            };
        }
        let i = (t as usize).min(last - 1);
        let u = t - i as f64;
        let [c0, c1, c2, c3, c4, c5] = self.cells[i];
        let z = c0 + u * (c1 + u * (c2 + u * (c3 + u * (c4 + u * c5))));
        let dp = c1 + u * (2.0 * c2 + u * (3.0 * c3 + u * (4.0 * c4 + u * 5.0 * c5)));
        let ddp = 2.0 * c2 + u * (6.0 * c3 + u * (12.0 * c4 + u * 20.0 * c5));
        ProfilePoint {
            z,
            dz: dp * self.inv_dy,
            ddz: ddp * self.inv_dy * self.inv_dy,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(y: f64) -> ProfilePoint {
        let k = 200.0;
        ProfilePoint {
            z: 1e-3 * (k * y).sin(),
            dz: 1e-3 * k * (k * y).cos(),
            ddz: -1e-3 * k * k * (k * y).sin(),
        }
    }

    #[test]
    fn reproduces_nodes_and_a_smooth_function() {
        let t = ProfileTable::from_fn("sine", -0.05, 0.05, 1e-4, sine);
        assert_eq!(t.len(), 1001);
        assert!((t.y_min() + 0.05).abs() < 1e-15 && (t.y_max() - 0.05).abs() < 1e-15);
        for i in [0, 17, 500, 1000] {
            let y = t.y_min() + i as f64 * t.dy();
            let p = t.eval(y);
            let e = sine(y);
            assert!((p.z - e.z).abs() < 1e-15 && (p.dz - e.dz).abs() < 1e-12);
            assert!((p.ddz - e.ddz).abs() < 1e-9);
        }
        let mut max = [0.0f64; 3];
        for j in 0..10_000 {
            let y = -0.05 + 0.1 * (j as f64 + 0.37) / 10_000.0;
            let (p, e) = (t.eval(y), sine(y));
            max[0] = max[0].max((p.z - e.z).abs());
            max[1] = max[1].max((p.dz - e.dz).abs());
            max[2] = max[2].max((p.ddz - e.ddz).abs());
        }
        // z amplitude 1e-3 m, slope 0.2, ddz 40 1/m: relative errors ~1e-8 or better.
        assert!(max[0] < 1e-13, "{max:?}");
        assert!(max[1] < 1e-9, "{max:?}");
        assert!(max[2] < 1e-4, "{max:?}");
    }

    #[test]
    fn linear_extension_outside_the_range() {
        let t = ProfileTable::from_fn("sine", 0.0, 0.01, 1e-4, sine);
        let end = sine(0.01);
        let p = t.eval(0.02);
        assert!((p.z - (end.z + end.dz * 0.01)).abs() < 1e-12);
        assert_eq!(p.dz, end.dz);
        assert_eq!(p.ddz, 0.0);
        let start = sine(0.0);
        let q = t.eval(-0.01);
        assert!((q.z - (start.z - start.dz * 0.01)).abs() < 1e-12);
        assert_eq!(q.ddz, 0.0);
    }
}

//! One-dimensional suspension elements between two bodies.
//!
//! Every suspension element of the vehicle (springs, dampers, bump stops, traction rods, the anti-roll
//! bar) is a force law acting along one axis between two attachment points. With the small-angle
//! kinematics of §2.1, the relative displacement of the points along the axis is a *linear* function
//! of the body coordinates: Δ = Σ_i J_i q_i, at most six non-zero terms. The element's force f acts
//! back through the same row: Q_i −= f·J_i. One mechanism therefore carries the kinematics of every
//! element, including the longitudinal components produced by yaw and pitch (§2.1, last paragraph).

use super::bump_stop::BumpStop;
use super::damper::SeriesDamper;

/// A sparse kinematic row: Δ = Σ `coef[k]·q[idx[k]]` (up to six terms).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Row {
    /// Number of terms used.
    pub len: usize,
    /// Coordinate indices.
    pub idx: [usize; 6],
    /// Coefficients.
    pub coef: [f64; 6],
}

impl Row {
    /// Add a term.
    pub fn push(&mut self, i: usize, c: f64) {
        if c == 0.0 {
            return;
        }
        for k in 0..self.len {
            if self.idx[k] == i {
                self.coef[k] += c;
                return;
            }
        }
        assert!(self.len < 6, "kinematic row overflow");
        self.idx[self.len] = i;
        self.coef[self.len] = c;
        self.len += 1;
    }

    /// Δ = Σ coef·x.
    #[inline]
    pub fn dot(&self, x: &[f64]) -> f64 {
        let mut s = 0.0;
        for k in 0..self.len {
            s += self.coef[k] * x[self.idx[k]];
        }
        s
    }

    /// Q −= f·J.
    #[inline]
    pub fn apply(&self, f: f64, q: &mut [f64]) {
        for k in 0..self.len {
            q[self.idx[k]] -= f * self.coef[k];
        }
    }
}

/// The force law of an element.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// f = preload + k·Δ + c·Δ̇.
    Linear {
        /// Stiffness, N/m (N·m/rad for a rotational element).
        k: f64,
        /// Damping, N·s/m.
        c: f64,
        /// Force at Δ = 0 (design-height preload), N.
        preload: f64,
    },
    /// A damper in series with a joint stiffness; carries one auxiliary state (damper stroke).
    Series(SeriesDamper),
    /// Free gap, then a stiffening table.
    BumpStop(BumpStop),
}

/// What an element connects and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Name for diagnostics, e.g. `air spring z, bogie 1 L`.
    pub name: String,
    /// Kinematic row.
    pub row: Row,
    /// Force law.
    pub law: Law,
    /// Index of the auxiliary state (series dampers only).
    pub aux: Option<usize>,
    /// Load transfer of a vertical preload across the element's lateral and longitudinal relative
    /// displacement (the P-Δ couple), for preloaded vertical elements.
    pub p_delta: Option<PDelta>,
}

/// Second-order (geometric) moments of a vertical element carrying the static load `load` from an
/// upper body A to a lower body B.
///
/// NOTE: the element is linearised about its design position, where both ends coincide. To second
/// order the preload P acts at the displaced attachment points: on each body the lever arm r from
/// its centre of mass turns with the body, adding (θ × r) × F (F = −P·e_z on A, +P·e_z on B); and
/// the two vertical forces, now a lateral Δy (and longitudinal Δx) apart, are balanced by the
/// element's own couple, which is given to the lower body: +P·Δy about x, −P·Δx about y. With
/// these the wheel loads balance the moment Σ m·g·y of the laterally displaced centres of mass
/// (the CoG-shift term of EN 14067-6's quasi-static model), which a linear model drops; in
/// crosswinds it is about a third of the aerodynamic roll moment.
#[derive(Debug, Clone, PartialEq)]
pub struct PDelta {
    /// Static vertical load carried (compression), N.
    pub load: f64,
    /// Kinematic row of the lateral relative displacement Δy.
    pub dy: Row,
    /// Kinematic row of the longitudinal relative displacement Δx.
    pub dx: Row,
    /// Upper body: coordinate offset of its first coordinate and its lever arm (rx, ry, rz), m.
    pub upper: (usize, [f64; 3], bool),
    /// Lower body: coordinate offset and lever arm; the flag marks a wheelset (its pitch is the
    /// spin and takes no moment).
    pub lower: (usize, [f64; 3], bool),
}

impl PDelta {
    /// Add the second-order moments for coordinates `q` to `force` (roll at +2, pitch +3, yaw +4
    /// from a body's first coordinate).
    pub fn apply(&self, q: &[f64], force: &mut [f64]) {
        let p = self.load;
        for (base, r, wheelset, sign) in [
            (self.upper.0, self.upper.1, self.upper.2, -1.0),
            (self.lower.0, self.lower.1, self.lower.2, 1.0),
        ] {
            let (phi, beta, psi) = (
                q[base + 2],
                if wheelset { 0.0 } else { q[base + 3] },
                q[base + 4],
            );
            // (θ × r) × (sign·P·e_z): x = sign·P·(θ×r)_y, y = −sign·P·(θ×r)_x.
            let ty = psi * r[0] - phi * r[2];
            let tx = beta * r[2] - psi * r[1];
            force[base + 2] += sign * p * ty;
            if !wheelset {
                force[base + 3] -= sign * p * tx;
            }
        }
        let (base, _, wheelset) = self.lower;
        force[base + 2] += p * self.dy.dot(q);
        if !wheelset {
            force[base + 3] -= p * self.dx.dot(q);
        }
    }
}

impl Element {
    /// Force of the element for relative displacement `d`, rate `dd` and auxiliary state `s`;
    /// returns (force, auxiliary rate).
    #[inline]
    pub fn force(&self, d: f64, dd: f64, s: f64) -> (f64, f64) {
        match &self.law {
            Law::Linear { k, c, preload } => (preload + k * d + c * dd, 0.0),
            Law::Series(m) => m.force_and_rate(d, s),
            Law::BumpStop(b) => (b.force(d), 0.0),
        }
    }
}

//! The contact trace line: the point of the wheel at profile coordinate y_w that can touch the
//! rail for the pose, the vertical gap to the rail there and its derivative dg/dy_w, and the
//! contact point built from a gap minimum. See the NOTE (contact trace line) in [`super`].

use super::{ContactGeometry, GapPoint, PoseCtx};

/// Evaluated trace-line point.
#[derive(Debug, Clone, Copy)]
pub(super) struct Trace {
    pub(super) p: [f64; 3],
    pub(super) r: f64,
    pub(super) slope: f64,
    pub(super) ddz: f64,
    /// x = −r'·k_θ, sin θ and cos θ of the trace-line angle.
    pub(super) x: f64,
    pub(super) sth: f64,
    pub(super) cth: f64,
}

impl ContactGeometry {
    #[inline]
    pub(super) fn trace(&self, c: &PoseCtx, yw: f64) -> Trace {
        self.trace_with(c, yw, self.wheel.table.eval(yw))
    }

    #[inline]
    pub(super) fn trace_with(
        &self,
        c: &PoseCtx,
        yw: f64,
        wp: crate::profiles::ProfilePoint,
    ) -> Trace {
        let r = self.r0 + wp.z;
        let s = self.s0 + yw;
        let x = (-wp.dz * c.k_theta).clamp(-1.0, 1.0);
        // asin(x) by its series: |x| ≤ |r'·ψ| stays small (≤ 0.1 even on a 70° flank at 2° yaw).
        let asin = if x.abs() < 0.1 {
            let x2 = x * x;
            x * (1.0 + x2 * (1.0 / 6.0 + x2 * (3.0 / 40.0 + x2 * 5.0 / 112.0)))
        } else {
            x.asin()
        };
        let th = asin - c.gamma;
        // sin/cos by series for the small angle (|θ| < 0.1: error < 2e-11).
        let (sth, cth) = if th.abs() < 0.1 {
            let t2 = th * th;
            (
                th * (1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0))),
                1.0 - t2 / 2.0 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0)),
            )
        } else {
            th.sin_cos()
        };
        let px = -s * c.spsi * c.cphi + r * (cth * c.sphi * c.spsi + sth * c.cpsi);
        let py = c.y + s * c.cpsi * c.cphi + r * (-cth * c.sphi * c.cpsi + sth * c.spsi);
        let pz = c.zc + s * c.sphi + r * cth * c.cphi;
        Trace {
            p: [px, py, pz],
            r,
            slope: wp.dz,
            ddz: wp.ddz,
            x,
            sth,
            cth,
        }
    }

    /// Gap at wheel coordinate `yw`: (gap, trace, rail-frame y).
    #[inline]
    pub(super) fn gap_at(&self, c: &PoseCtx, yw: f64) -> (f64, Trace, f64) {
        let t = self.trace(c, yw);
        let m = &c.rail;
        // NOTE: rail point (y_p, z_p) moves to (y_p + v − θ(z_p − z_tc), z_p + w + θ(y_p − y_tc));
        // inverted to first order to find the wheel point in the rail's own frame.
        let yl = t.p[1] - m.y + m.roll * (t.p[2] - m.z - c.tc.1);
        let zl = t.p[2] - m.z - m.roll * (t.p[1] - m.y - c.tc.0);
        let zr = self.rail.table.eval(yl).z;
        (zr - zl, t, yl)
    }

    /// Gap and its derivative dg/dy_w at wheel coordinate `yw` (exact path).
    ///
    /// NOTE: with θ = asin(x) − γ, x = −r'·sψcφ/√(A²+B²), dθ/dy_w = −r''·k_θ/√(1−x²), and from the
    /// trace-line point
    ///   dp_y = cψcφ + r'·(−cθ·sφcψ + sθ·sψ) + r·θ'·(sθ·sφcψ + cθ·sψ),
    ///   dp_z = sφ + r'·cθ·cφ − r·θ'·sθ·cφ;
    /// in the rail frame dy_l = dp_y + θ_r·dp_z, dz_l = dp_z − θ_r·dp_y, and g' = z_r'(y_l)·dy_l − dz_l.
    #[inline]
    pub(super) fn gap_slope(&self, c: &PoseCtx, yw: f64) -> (f64, f64, Trace, f64) {
        let t = self.trace(c, yw);
        let m = &c.rail;
        let yl = t.p[1] - m.y + m.roll * (t.p[2] - m.z - c.tc.1);
        let zl = t.p[2] - m.z - m.roll * (t.p[1] - m.y - c.tc.0);
        let rp = self.rail.table.eval(yl);
        let dth = -t.ddz * c.k_theta / (1.0 - t.x * t.x).max(1e-6).sqrt();
        let (sth, cth) = (t.sth, t.cth);
        let dpy = c.cpsi * c.cphi
            + t.slope * (-cth * c.sphi * c.cpsi + sth * c.spsi)
            + t.r * dth * (sth * c.sphi * c.cpsi + cth * c.spsi);
        let dpz = c.sphi + t.slope * cth * c.cphi - t.r * dth * sth * c.cphi;
        let dyl = dpy + m.roll * dpz;
        let dzl = dpz - m.roll * dpy;
        (rp.z - zl, rp.dz * dyl - dzl, t, yl)
    }

    pub(super) fn point(
        &self,
        c: &PoseCtx,
        zone: usize,
        yw: f64,
        gap: f64,
        t: Trace,
        yl: f64,
    ) -> GapPoint {
        let rp = self.rail.table.eval(yl);
        let norm = (1.0 + rp.dz * rp.dz).sqrt();
        // Rail normal into the wheel in the rail frame: (0, z', −1)/√(1+z'²); rotated by the rail roll.
        let (ny, nz) = (rp.dz / norm, -1.0 / norm);
        let th = c.rail.roll;
        let normal = [0.0, ny - th * nz, nz + th * ny];
        let wn = (1.0 + t.slope * t.slope).sqrt();
        GapPoint {
            wheel_y: yw,
            gap,
            r: [t.p[0], t.p[1] - c.y, t.p[2] - c.zc],
            p: t.p,
            rail_y: yl,
            normal,
            radius: t.r,
            wheel_slope: t.slope,
            // NOTE: wheel material lies above its profile (z down): r'' < 0 is convex.
            wheel_curvature: -t.ddz / (wn * wn * wn),
            rail_curvature: rp.ddz / (norm * norm * norm),
            cos_delta: 1.0 / norm,
            zone,
            alt_y: f64::NAN,
        }
    }
}

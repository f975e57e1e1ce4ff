//! Wheel–rail contact geometry solved online, in space, for every wheel at every step (paper §2.3,
//! after Chen & Zhai 2004; SPEC §3.3).
//!
//! Everything is computed in the frame of a **right** wheel (flange toward −y, the track centre);
//! a left wheel is mirrored (y → −y, roll and yaw change sign) by the caller.
//!
//! NOTE (contact trace line): the wheel is a surface of revolution about the axle a. A point of the
//! wheel can touch the prismatic rail only where the wheel's surface normal has no x component.
//! With a = R_z(ψ)R_x(φ)e_y = (−sψcφ, cψcφ, sφ), e1 = (sφsψ, −sφcψ, cφ) the "down" direction normal
//! to the axle and e2 = (cψ, sψ, 0), the point on the circle of radius r at axle coordinate s is
//!   p = c + s·a + r·(cos θ·e1 + sin θ·e2),
//! and the normal condition u_x = r'·a_x gives A cos θ + B sin θ = C with A = sφsψ, B = cψ,
//! C = −r'·sψ·cφ, hence θ = asin(C/√(A²+B²)) − atan2(A, B). The vertical gap between this trace
//! line and the (deflected) rail profile, g(y_w) = z_rail − z_wheel (z down), is minimised over
//! the wheel's profile coordinate y_w; at a minimum the slopes match and the normal penetration is
//! −g·cos δ (δ the contact angle). g > 0 everywhere means the wheel has lifted.
//!
//! NOTE (two-point contact): the wheel profile is split into a **tread zone** and a **flange zone**
//! at the point where the profile slope reaches 45° (between the throat and the flank). Each zone
//! contributes its *global* minimum of the gap (when it is an interior minimum of the zone, i.e. not
//! just the zone edge leaning on the other zone's minimum). Tread and flange can therefore both carry
//! load (two-point contact), and the penetration of each zone — hence each normal force — is a
//! continuous function of the pose even where the location of the minimum jumps between competing
//! local minima of a near-conformal profile pair (LMA on CHN60). Counting every local minimum as a
//! contact would make the total force jump whenever a shallow ripple appears or vanishes.
//!
//! NOTE (search): every step, the gap is sampled along the wheel profile at 2 mm over the part of
//! the wheel above the rail head. Each zone's lowest sample — ranked both by the vertical gap and by
//! the gap scaled to the normal direction, which stays a wide valley on a steep flank — starts an
//! Illinois search for the root of the analytic dg/dy_w, bracketed by the neighbouring samples
//! (subdivided when a second shallow extremum hides the sign change). A zone whose best sample is
//! more than 1 mm from the rail is not refined (it cannot carry load). A precomputed table of
//! minima over (lateral shift, roll) was tried and rejected: on the near-conformal LMA/CHN60 throat
//! the zone minimum jumps between local minima a few mm apart whose depths differ by up to ~0.1 mm,
//! which a table start misses. A test checks the coarse search against a 0.05 mm scan over random
//! poses with yaw and rail motion.
//!
//! Limitation: where two minima of one zone compete (conformal throat contact), the penetration is
//! continuous but the contact point and angle jump when the deeper one changes; the lateral force
//! then jumps by a few kN and excites the wheelset's contact modes briefly.

use crate::profiles::{RailProfile, WheelProfile};
use crate::track::RailMotion;

/// Largest number of simultaneous contact points per wheel (tread zone and flange zone).
pub const MAX_POINTS: usize = 2;

/// Pose of the wheelset in the right-wheel frame, relative to the design position.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelsetPose {
    /// Lateral displacement of the centre, m.
    pub y: f64,
    /// Vertical displacement of the centre (down), m.
    pub z: f64,
    /// Roll, rad.
    pub roll: f64,
    /// Yaw, rad.
    pub yaw: f64,
}

/// A candidate contact point: the gap minimum of one zone.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GapPoint {
    /// Wheel profile coordinate y_w (from the rolling circle, negative toward the flange), m.
    pub wheel_y: f64,
    /// Vertical gap (negative: penetration), m.
    pub gap: f64,
    /// Point on the wheel in the track frame, relative to the wheelset centre, m.
    pub r: [f64; 3],
    /// Same point, absolute track coordinates (x, y, z), m.
    pub p: [f64; 3],
    /// Rail lateral coordinate in the rail's own (undeflected) profile frame, m.
    pub rail_y: f64,
    /// Unit normal of the rail surface pointing into the wheel, track frame.
    pub normal: [f64; 3],
    /// Rolling radius at the point, m.
    pub radius: f64,
    /// Wheel profile slope dr/dy_w.
    pub wheel_slope: f64,
    /// Wheel profile curvature (convex positive), 1/m.
    pub wheel_curvature: f64,
    /// Rail profile curvature (convex positive), 1/m.
    pub rail_curvature: f64,
    /// cos of the contact angle in the rail's frame.
    pub cos_delta: f64,
    /// Zone: 0 tread, 1 flange.
    pub zone: usize,
    /// Location of a competing local minimum in the same zone (another basin of nearly the same
    /// depth, tracked too between scans), m; NaN when there is none.
    pub alt_y: f64,
}

/// Geometry of one wheel on one rail, in the right-wheel frame.
#[derive(Debug, Clone)]
pub struct ContactGeometry {
    /// Wheel profile.
    pub wheel: WheelProfile,
    /// Rail profile (right rail, track frame).
    pub rail: RailProfile,
    /// Nominal rolling radius r0, m.
    pub r0: f64,
    /// Lateral position of the rolling circle from the wheelset centre, m.
    pub s0: f64,
    /// Design height offset: the wheelset centre sits at z = −r0 + z_design so that the centred,
    /// unloaded wheel just touches the rail (smallest gap 0), m.
    pub z_design: f64,
    /// Lateral position of the rail crown (highest point of the undeflected rail), m.
    pub crown_y: f64,
    /// Wheel coordinate splitting the flange zone (below) from the tread zone (above), m.
    pub zone_split: f64,
    /// Step of the scan along the wheel profile that brackets each zone's minimum, m.
    pub scan_step: f64,
    /// Wheel samples (y_w, z, dz) at multiples of `scan_step`.
    wheel_samples: Vec<[f64; 3]>,
    wheel_samples_y0: f64,
    /// Wheel profile at the rolling circle and at the flange tip (for the heights).
    wheel_at_rolling_circle: crate::profiles::ProfilePoint,
    wheel_at_tip: crate::profiles::ProfilePoint,
    /// Rail depth and cos of the surface angle on a fine uniform grid for the scan:
    /// (y0, 1/dy, [z, cos δ]).
    rail_fast: (f64, f64, Vec<[f64; 2]>),
}

/// Scan step along the wheel profile, m.
const SCAN_STEP: f64 = 2.0e-3;

/// A second basin of a zone is tracked when it is less than this shallower than the deepest, m.
const COMPETE_GAP: f64 = 50.0e-6;

/// Half width of the bracket around the previous minimum when tracking between scans, m.
const TRACK_BRACKET: f64 = 0.5e-3;

/// A zone whose lowest sample is further than this from the rail is not refined (no force), m.
const SETTLE_GAP: f64 = 1.0e-3;

/// A wheelset pose on its rail prepared for the geometry queries (trigonometry done once).
#[derive(Debug, Clone, Copy)]
pub struct PoseCtx {
    sphi: f64,
    cphi: f64,
    spsi: f64,
    cpsi: f64,
    /// sψ·cφ/√(A²+B²): θ ≈ −r'·k − γ.
    k_theta: f64,
    gamma: f64,
    y: f64,
    zc: f64,
    rail: RailMotion,
    tc: (f64, f64),
}

impl PoseCtx {
    /// Direction of the axle a = R_z(ψ)R_x(φ)e_y = (−sψcφ, cψcφ, sφ) (track frame).
    pub fn axle(&self) -> [f64; 3] {
        [-self.spsi * self.cphi, self.cpsi * self.cphi, self.sphi]
    }
}

/// Evaluated trace-line point.
#[derive(Debug, Clone, Copy)]
struct Trace {
    p: [f64; 3],
    r: f64,
    slope: f64,
    ddz: f64,
    /// x = −r'·k_θ, sin θ and cos θ of the trace-line angle.
    x: f64,
    sth: f64,
    cth: f64,
}

impl ContactGeometry {
    /// Set up the geometry of a wheel profile on a rail profile. `s0` is the lateral distance of the
    /// rolling circle from the wheelset centre.
    pub fn new(wheel: WheelProfile, rail: RailProfile, r0: f64, s0: f64) -> ContactGeometry {
        // Crown: the highest point (smallest z) of the rail table.
        let (mut crown_y, mut zmin) = (rail.centreline_y_m, f64::INFINITY);
        let (a, b) = (rail.table.y_min(), rail.table.y_max());
        let n = ((b - a) / 1e-5) as usize;
        for i in 0..=n {
            let y = a + (b - a) * i as f64 / n as f64;
            let z = rail.table.eval(y).z;
            if z < zmin {
                zmin = z;
                crown_y = y;
            }
        }
        // Zone split: from the rolling circle toward the flange, the first point with slope 45°.
        let mut zone_split = wheel.flange_tip_y_m;
        let mut y = 0.0;
        while y > wheel.flange_tip_y_m {
            if -wheel.table.eval(y).dz >= 1.0 {
                zone_split = y;
                break;
            }
            y -= 1e-5;
        }
        let at_rolling_circle = wheel.table.eval(0.0);
        let at_tip = wheel.table.eval(wheel.flange_tip_y_m);
        let mut g = ContactGeometry {
            wheel,
            rail,
            r0,
            s0,
            z_design: 0.0,
            crown_y,
            zone_split,
            scan_step: SCAN_STEP,
            wheel_at_rolling_circle: at_rolling_circle,
            wheel_at_tip: at_tip,
            wheel_samples: Vec::new(),
            wheel_samples_y0: 0.0,
            rail_fast: (0.0, 1.0, Vec::new()),
        };
        let h = g.scan_step;
        let k0 = (g.wheel.table.y_min() / h).ceil() as i64;
        let k1 = (g.wheel.table.y_max() / h).floor() as i64;
        g.wheel_samples_y0 = k0 as f64 * h;
        g.wheel_samples = (k0..=k1)
            .map(|k| {
                let y = k as f64 * h;
                let p = g.wheel.table.eval(y);
                [y, p.z, p.dz]
            })
            .collect();
        let (ra, rb) = (g.rail.table.y_min(), g.rail.table.y_max());
        let dr = 2.5e-5;
        let n = ((rb - ra) / dr).ceil() as usize + 1;
        g.rail_fast = (
            ra,
            1.0 / dr,
            (0..n)
                .map(|i| {
                    let p = g.rail.table.eval(ra + dr * i as f64);
                    [p.z, 1.0 / (1.0 + p.dz * p.dz).sqrt()]
                })
                .collect(),
        );
        let c = g.ctx(&WheelsetPose::default(), &RailMotion::default());
        let centred = g.scan(&c, 0.25e-3);
        g.z_design = centred
            .iter()
            .flatten()
            .map(|p| p.gap)
            .fold(f64::INFINITY, f64::min);
        g
    }

    /// Prepare a pose for the queries below.
    pub fn ctx(&self, pose: &WheelsetPose, rail: &RailMotion) -> PoseCtx {
        let (sphi, cphi) = pose.roll.sin_cos();
        let (spsi, cpsi) = pose.yaw.sin_cos();
        let a = sphi * spsi;
        let b = cpsi;
        PoseCtx {
            sphi,
            cphi,
            spsi,
            cpsi,
            k_theta: spsi * cphi / (a * a + b * b).sqrt(),
            gamma: a.atan2(b),
            y: pose.y,
            zc: -self.r0 + self.z_design + pose.z,
            rail: *rail,
            tc: self.rail.torsion_centre_m,
        }
    }

    #[inline]
    fn trace(&self, c: &PoseCtx, yw: f64) -> Trace {
        self.trace_with(c, yw, self.wheel.table.eval(yw))
    }

    #[inline]
    fn trace_with(&self, c: &PoseCtx, yw: f64, wp: crate::profiles::ProfilePoint) -> Trace {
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
    fn gap_at(&self, c: &PoseCtx, yw: f64) -> (f64, Trace, f64) {
        let t = self.trace(c, yw);
        let m = &c.rail;
        // NOTE: rail point (y_p, z_p) moves to (y_p + v − θ(z_p − z_tc), z_p + w + θ(y_p − y_tc));
        // inverted to first order to find the wheel point in the rail's own frame.
        let yl = t.p[1] - m.y + m.roll * (t.p[2] - m.z - c.tc.1);
        let zl = t.p[2] - m.z - m.roll * (t.p[1] - m.y - c.tc.0);
        let zr = self.rail.table.eval(yl).z;
        (zr - zl, t, yl)
    }

    /// Wheel coordinates over which the wheel can be above the rail head for this pose.
    fn scan_range(&self, c: &PoseCtx) -> Option<(f64, f64)> {
        let shift = c.y - c.rail.y + self.s0 - self.r0 * (c.sphi - c.rail.roll);
        let margin = 6.0e-3;
        let lo = (self.rail.table.y_min() - shift - margin).max(self.wheel.table.y_min());
        let hi = (self.rail.table.y_max() - shift + margin).min(self.wheel.table.y_max());
        (hi > lo).then_some((lo, hi))
    }

    /// Zone bounds [lo, hi] within the scan range.
    fn zone_bounds(&self, zone: usize, lo: f64, hi: f64) -> (f64, f64) {
        if zone == 0 {
            (lo.max(self.zone_split), hi)
        } else {
            (lo, hi.min(self.zone_split))
        }
    }

    /// Gap from precomputed wheel values (z, dz) and the linear rail table: the cheap path of the
    /// scan. Same kinematics as [`Self::gap_at`]. Returns the vertical gap scaled to the normal
    /// direction with the rail slope (g·cos δ) and the vertical gap g: on a steep flank the vertical
    /// gap is a very narrow valley, its normal counterpart is not, so coarse samples rank and
    /// threshold it reliably.
    #[inline]
    fn scan_gap(&self, c: &PoseCtx, yw: f64, z: f64, dz: f64) -> (f64, f64) {
        let r = self.r0 + z;
        let s = self.s0 + yw;
        let th = -dz * c.k_theta - c.gamma;
        let t2 = th * th;
        let (sth, cth) = (th * (1.0 - t2 / 6.0), 1.0 - t2 / 2.0);
        let py = c.y + s * c.cpsi * c.cphi + r * (-cth * c.sphi * c.cpsi + sth * c.spsi);
        let pz = c.zc + s * c.sphi + r * cth * c.cphi;
        let m = &c.rail;
        let yl = py - m.y + m.roll * (pz - m.z - c.tc.1);
        let zl = pz - m.z - m.roll * (py - m.y - c.tc.0);
        let f = ((yl - self.rail_fast.0) * self.rail_fast.1)
            .clamp(0.0, (self.rail_fast.2.len() - 2) as f64);
        let i = f as usize;
        let w = f - i as f64;
        let ([z0, cos_delta], [z1, _]) = (self.rail_fast.2[i], self.rail_fast.2[i + 1]);
        let g = z0 * (1.0 - w) + z1 * w - zl;
        (g * cos_delta, g)
    }

    /// cos δ of the rail surface at rail coordinate `yl`, from the scan's table.
    #[inline]
    fn rail_cos_fast(&self, yl: f64) -> f64 {
        let (y0, inv, t) = &self.rail_fast;
        let i = ((yl - y0) * inv).clamp(0.0, (t.len() - 1) as f64) as usize;
        t[i][1]
    }

    /// Scan each zone and settle its lowest sample: each zone's interior global minimum. With
    /// `step` equal to `scan_step` the precomputed samples are used; any other step (a fine
    /// reference) samples the exact gap.
    fn scan(&self, c: &PoseCtx, step: f64) -> [Option<GapPoint>; MAX_POINTS] {
        let mut out = [None; MAX_POINTS];
        let Some((lo, hi)) = self.scan_range(c) else {
            return out;
        };
        let fast = step == self.scan_step && !self.wheel_samples.is_empty();
        for (zone, o) in out.iter_mut().enumerate() {
            let (zlo, zhi) = self.zone_bounds(zone, lo, hi);
            if zhi <= zlo {
                continue;
            }
            let (mut best, mut gbest) = (zlo, f64::INFINITY);
            let (mut best_v, mut gbest_v) = (zlo, f64::INFINITY);
            // The two lowest discrete local minima of the vertical gap (competing basins).
            let mut minima: [(f64, f64); 2] = [(f64::NAN, f64::INFINITY); 2];
            if fast {
                let k0 = ((zlo - self.wheel_samples_y0) / step).ceil().max(0.0) as usize;
                let k1 = (((zhi - self.wheel_samples_y0) / step).floor() as usize)
                    .min(self.wheel_samples.len() - 1);
                let (mut g_prev2, mut g_prev, mut y_prev) = (f64::INFINITY, f64::INFINITY, zlo);
                for k in k0..=k1.max(k0) + 1 {
                    let (g, gv, yw) = if k <= k1.max(k0) {
                        let [yw, z, dz] = self.wheel_samples[k.min(self.wheel_samples.len() - 1)];
                        let (g, gv) = self.scan_gap(c, yw, z, dz);
                        (g, gv, yw)
                    } else {
                        (f64::INFINITY, f64::INFINITY, zhi)
                    };
                    if g < gbest {
                        gbest = g;
                        best = yw;
                    }
                    if gv < gbest_v {
                        gbest_v = gv;
                        best_v = yw;
                    }
                    if g_prev <= g_prev2 && g_prev < gv {
                        if g_prev < minima[0].1 {
                            minima[1] = minima[0];
                            minima[0] = (y_prev, g_prev);
                        } else if g_prev < minima[1].1 {
                            minima[1] = (y_prev, g_prev);
                        }
                    }
                    (g_prev2, g_prev, y_prev) = (g_prev, gv, yw);
                }
            } else {
                let n = ((zhi - zlo) / step).ceil().max(1.0) as usize;
                let h = (zhi - zlo) / n as f64;
                for i in 0..=n {
                    let x = zlo + h * i as f64;
                    let g = self.gap_at(c, x).0;
                    if g < gbest {
                        gbest = g;
                        best = x;
                    }
                }
            }
            *o = if gbest > SETTLE_GAP && gbest_v > SETTLE_GAP && fast {
                // Far from the rail: no force can act; the vertically closest sample is precise
                // enough for diagnostics.
                let x = best_v.clamp(zlo, zhi);
                let (g, t, yl) = self.gap_at(c, x);
                Some(self.point(c, zone, x, g, t, yl))
            } else if !fast {
                self.settle(c, zone, best, step, zlo, zhi, lo, hi)
            } else {
                // Settle from the sample nearest in the normal direction (a steep flank's narrow
                // valley), from the vertically nearest one and from the runner-up basin; keep the
                // deepest and remember a competing basin (conformal throat contact) for tracking.
                let mut starts = [best, best_v, minima[0].0, minima[1].0];
                let mut found: [Option<GapPoint>; 4] = [None; 4];
                for i in 0..starts.len() {
                    let x = starts[i];
                    if x.is_nan() || starts[..i].iter().any(|&y| (y - x).abs() < 0.5 * step) {
                        starts[i] = f64::NAN;
                        continue;
                    }
                    found[i] = self.settle(c, zone, x, step, zlo, zhi, lo, hi);
                }
                choose_with_alternative(&found)
            };
        }
        out
    }

    /// Gap and its derivative dg/dy_w at wheel coordinate `yw` (exact path).
    ///
    /// NOTE: with θ = asin(x) − γ, x = −r'·sψcφ/√(A²+B²), dθ/dy_w = −r''·k_θ/√(1−x²), and from the
    /// trace-line point
    ///   dp_y = cψcφ + r'·(−cθ·sφcψ + sθ·sψ) + r·θ'·(sθ·sφcψ + cθ·sψ),
    ///   dp_z = sφ + r'·cθ·cφ − r·θ'·sθ·cφ;
    /// in the rail frame dy_l = dp_y + θ_r·dp_z, dz_l = dp_z − θ_r·dp_y, and g' = z_r'(y_l)·dy_l − dz_l.
    #[inline]
    fn gap_slope(&self, c: &PoseCtx, yw: f64) -> (f64, f64, Trace, f64) {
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

    /// One Newton step on g' from the previous minimum `x0` (which moves by micrometres per
    /// step): accepted if it stays within the tracking bracket and does not raise the gap;
    /// otherwise None (the caller falls back to the bracketed search).
    fn newton_step(
        &self,
        c: &PoseCtx,
        zone: usize,
        x0: f64,
        zlo: f64,
        zhi: f64,
    ) -> Option<GapPoint> {
        if x0 <= zlo || x0 >= zhi {
            return None;
        }
        let h = 1e-6;
        let (g0, d0, _, _) = self.gap_slope(c, x0);
        let (_, d1, _, _) = self.gap_slope(c, x0 + h);
        let d2 = (d1 - d0) / h;
        if d2.is_nan() || d2 <= 0.0 {
            return None;
        }
        let x = x0 - d0 / d2;
        if (x - x0).abs() > TRACK_BRACKET || x <= zlo || x >= zhi {
            return None;
        }
        let (g, _, t, yl) = self.gap_slope(c, x);
        if g > g0 + 1e-12 {
            return None;
        }
        Some(self.point(c, zone, x, g, t, yl))
    }

    /// The zone minimum near sample `x0` (scan step `step`): the root of g' bracketed by the
    /// neighbouring samples, by the Illinois method on the exact derivative; a bracket without a
    /// sign change gives its lower end. None when the minimum is the zone's edge toward the other
    /// zone (not a contact of this zone).
    #[allow(clippy::too_many_arguments)]
    fn settle(
        &self,
        c: &PoseCtx,
        zone: usize,
        x0: f64,
        step: f64,
        zlo: f64,
        zhi: f64,
        lo: f64,
        hi: f64,
    ) -> Option<GapPoint> {
        let (lo_b, hi_b) = ((x0 - step).max(zlo), (x0 + step).min(zhi));
        let mid = x0.clamp(lo_b, hi_b);
        let ev = |x: f64| self.gap_slope(c, x);
        let (pa, pm, pb) = (ev(lo_b), ev(mid), ev(hi_b));
        let mut best = [(lo_b, pa), (mid, pm), (hi_b, pb)]
            .into_iter()
            .min_by(|u, v| u.1 .0.total_cmp(&v.1 .0))
            .map(|(x, p)| (x, p.0, p.2, p.3))
            .expect("three samples");
        // A sign change of g' from − to + brackets the minimum: left half first, then right; if
        // neither half has one (a second shallow extremum inside, as in the conformal LMA throat),
        // the interval is subdivided and the lowest bracketing sub-interval taken.
        let mut bracket = if pa.1 < 0.0 && pm.1 > 0.0 {
            Some((lo_b, pa.1, mid, pm.1))
        } else if pm.1 < 0.0 && pb.1 > 0.0 {
            Some((mid, pm.1, hi_b, pb.1))
        } else {
            None
        };
        // NOTE: when all three samples are more than SETTLE_GAP from the rail, vertically and in
        // the normal-scaled measure of the scan, the subdivision is skipped: no hidden valley
        // between samples 2 mm apart can reach the rail (the normal distance along a profile
        // curves at most by ~1/(10 mm), a dip of ~0.05 mm between samples), and the zone carries
        // no force. It searched such far zones (a flange standing off the rail) in ~60 % of all
        // settles of a crosswind run and almost never found a bracket there.
        let far = |p: &(f64, f64, Trace, f64)| {
            p.0 > SETTLE_GAP && p.0 * self.rail_cos_fast(p.3) > SETTLE_GAP
        };
        if bracket.is_none() && hi_b > lo_b && !(far(&pa) && far(&pm) && far(&pb)) {
            const SUB: usize = 8;
            let h = (hi_b - lo_b) / SUB as f64;
            let mut prev = (lo_b, pa);
            let mut lowest = f64::INFINITY;
            for k in 1..=SUB {
                let x = lo_b + h * k as f64;
                let p = if k == SUB { pb } else { ev(x) };
                if p.0 < best.1 {
                    best = (x, p.0, p.2, p.3);
                }
                let (x0, p0) = prev;
                if p0.1 < 0.0 && p.1 > 0.0 && p0.0.min(p.0) < lowest {
                    lowest = p0.0.min(p.0);
                    bracket = Some((x0, p0.1, x, p.1));
                }
                prev = (x, p);
            }
        }
        if let Some((mut a, mut da, mut b, mut db)) = bracket {
            let mut side = 0i8;
            for _ in 0..40 {
                let x = (b - db * (b - a) / (db - da)).clamp(a, b);
                let (g, d, t, yl) = ev(x);
                if g < best.1 {
                    best = (x, g, t, yl);
                }
                if (b - a) < 1e-9 || d.abs() < 1e-13 {
                    break;
                }
                if d > 0.0 {
                    b = x;
                    db = d;
                    if side == 1 {
                        da *= 0.5;
                    }
                    side = 1;
                } else {
                    a = x;
                    da = d;
                    if side == -1 {
                        db *= 0.5;
                    }
                    side = -1;
                }
            }
        }
        let (x, g, t, yl) = best;
        let edge = self.zone_split;
        let at_inner_edge = (x - edge).abs() < 1e-9 && edge > lo && edge < hi;
        if at_inner_edge {
            return None;
        }
        Some(self.point(c, zone, x, g, t, yl))
    }

    fn point(&self, c: &PoseCtx, zone: usize, yw: f64, gap: f64, t: Trace, yl: f64) -> GapPoint {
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

    /// Smallest vertical gap over the wheel (negative: penetration), m; infinite when the wheel is
    /// off the rail head.
    pub fn min_gap(&self, pose: &WheelsetPose, rail: &RailMotion) -> f64 {
        let mut pts = [GapPoint::default(); MAX_POINTS];
        let n = self.minima(pose, rail, &mut pts);
        pts[..n].iter().map(|p| p.gap).fold(f64::INFINITY, f64::min)
    }

    /// The contact candidates (zone minima), deepest first; returns their number (0: the wheel is
    /// off the rail head).
    pub fn minima(
        &self,
        pose: &WheelsetPose,
        rail: &RailMotion,
        out: &mut [GapPoint; MAX_POINTS],
    ) -> usize {
        self.minima_at(&self.ctx(pose, rail), out)
    }

    /// [`Self::minima`] for a prepared pose.
    pub fn minima_at(&self, c: &PoseCtx, out: &mut [GapPoint; MAX_POINTS]) -> usize {
        let mut n = 0;
        for p in self.scan(c, self.scan_step).into_iter().flatten() {
            out[n] = p;
            n += 1;
        }
        if n == 2 && out[1].gap < out[0].gap {
            out.swap(0, 1);
        }
        n
    }

    /// The contact candidates tracked from the previous step's points `prev` without a new scan:
    /// each zone's minimum is re-found within ±0.5 mm of where it was. Used between full scans:
    /// between scans a zone's minimum moves by micrometres, and a basin switch in a conformal zone
    /// or a far zone closing in is picked up by the next scan, within a fraction of a millisecond.
    pub fn track_minima(
        &self,
        c: &PoseCtx,
        prev: &[GapPoint],
        out: &mut [GapPoint; MAX_POINTS],
    ) -> usize {
        let c = *c;
        let Some((lo, hi)) = self.scan_range(&c) else {
            return 0;
        };
        let mut n = 0;
        for p in prev {
            let (zlo, zhi) = self.zone_bounds(p.zone, lo, hi);
            if zhi <= zlo {
                continue;
            }
            // NOTE: a point without a minimum near it (Newton finds no convex valley: a flange
            // standing off the rail, its trace line over the rail's gauge side) that is more than
            // SETTLE_GAP = 1 mm from the rail, vertically and in the normal-scaled measure of the
            // scan, is kept where it is, re-evaluated: before it could close that gap the relative
            // pose moves by more than the rescan thresholds of the caller (0.1 mm, 0.2 mrad), and
            // the next scan looks at the whole zone again. Refining it cost ~12 gap evaluations
            // per step and found no contact. Nearer points are always refined: a point far from
            // the rail in the vertical can be close in the normal direction on a steep flank. A
            // competing basin is tracked as well.
            let far = |x: f64| {
                let (g, t, yl) = self.gap_at(&c, x);
                let q = self.point(&c, p.zone, x, g, t, yl);
                (g > SETTLE_GAP && g * q.cos_delta > SETTLE_GAP).then_some(q)
            };
            let follow = |x: f64| {
                self.newton_step(&c, p.zone, x, zlo, zhi)
                    .or_else(|| far(x.clamp(zlo, zhi)))
                    .or_else(|| self.settle(&c, p.zone, x, TRACK_BRACKET, zlo, zhi, lo, hi))
            };
            let main = follow(p.wheel_y);
            let found = if p.alt_y.is_nan() {
                main
            } else {
                choose_with_alternative(&[main, follow(p.alt_y)])
            };
            if let Some(q) = found {
                out[n] = q;
                n += 1;
            }
        }
        if n == 2 && out[1].gap < out[0].gap {
            out.swap(0, 1);
        }
        n
    }

    /// [`Self::minima`] with another scan step (fine reference for tests).
    pub fn minima_by_scan(
        &self,
        pose: &WheelsetPose,
        rail: &RailMotion,
        step: f64,
        out: &mut [GapPoint; MAX_POINTS],
    ) -> usize {
        let c = self.ctx(pose, rail);
        let mut n = 0;
        for p in self.scan(&c, step).into_iter().flatten() {
            out[n] = p;
            n += 1;
        }
        if n == 2 && out[1].gap < out[0].gap {
            out.swap(0, 1);
        }
        n
    }

    /// Height of the wheel's nominal rolling circle (its lowest point) above the rail crown, m.
    pub fn rolling_circle_height(&self, pose: &WheelsetPose, rail: &RailMotion) -> f64 {
        self.heights(&self.ctx(pose, rail))[0]
    }

    /// Height of the flange tip above the rail crown, m (negative: below the crown).
    pub fn flange_tip_height(&self, pose: &WheelsetPose, rail: &RailMotion) -> f64 {
        self.heights(&self.ctx(pose, rail))[1]
    }

    /// Heights above the rail crown of the rolling circle and of the flange tip, m.
    pub fn heights(&self, c: &PoseCtx) -> [f64; 2] {
        [
            self.height_above_crown(c, 0.0, self.wheel_at_rolling_circle),
            self.height_above_crown(c, self.wheel.flange_tip_y_m, self.wheel_at_tip),
        ]
    }

    fn height_above_crown(&self, c: &PoseCtx, yw: f64, wp: crate::profiles::ProfilePoint) -> f64 {
        let t = self.trace_with(c, yw, wp);
        let m = &c.rail;
        let crown_z = m.z + m.roll * (self.crown_y - c.tc.0);
        crown_z - t.p[2]
    }
}

/// The deepest of several settled candidates, with the location of a competing minimum (another
/// basin, more than 1 mm away, less than [`COMPETE_GAP`] shallower) in `alt_y`.
fn choose_with_alternative(found: &[Option<GapPoint>]) -> Option<GapPoint> {
    let mut best: Option<GapPoint> = None;
    for p in found.iter().flatten() {
        if best.is_none_or(|b| p.gap < b.gap) {
            best = Some(*p);
        }
    }
    let mut b = best?;
    let mut alt: Option<GapPoint> = None;
    for p in found.iter().flatten() {
        if (p.wheel_y - b.wheel_y).abs() > 1e-3
            && p.gap < b.gap + COMPETE_GAP
            && alt.is_none_or(|a| p.gap < a.gap)
        {
            alt = Some(*p);
        }
    }
    b.alt_y = alt.map_or(f64::NAN, |a| a.wheel_y);
    Some(b)
}

#[cfg(test)]
mod tests_support {
    use super::*;
    use crate::model::Model;
    use crate::profiles::{rail_profile, wheel_profile};

    pub fn lma() -> ContactGeometry {
        let m = Model::default_model();
        ContactGeometry::new(
            wheel_profile(&m.contact.wheel_profile).unwrap(),
            rail_profile(&m.contact.rail_profile, 1.435, 0.014, 0.025, 0.09453).unwrap(),
            0.43,
            0.7465,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::tests_support::lma;
    use super::*;

    #[test]
    fn tracking_between_scans_finds_the_loaded_points_of_a_scan() {
        // From poses over the tread and toward the flange, a small move (below the rescan
        // thresholds of `WheelRail::evaluate`): every point a fresh scan finds in contact
        // (gap < 0) is found by tracking at the same gap, and tracking reports no contact the scan
        // does not. Zones standing off the rail may be kept where they were (not refined).
        let g = lma();
        let mut checked = [0usize; 2];
        for i in 0..60 {
            let f = i as f64;
            let pose = WheelsetPose {
                y: -0.009 + 0.0003 * f,
                z: 2.0e-5 + 1.0e-6 * (f * 0.7).sin(),
                roll: 0.004 * (f * 1.3).sin(),
                yaw: 0.002 * (f * 0.9).cos(),
            };
            let rail = RailMotion {
                y: 2e-4 * (f * 0.4).sin(),
                z: 1e-4,
                roll: 1e-3 * (f * 0.6).cos(),
                ..RailMotion::default()
            };
            let mut first = [GapPoint::default(); MAX_POINTS];
            let n0 = g.minima(&pose, &rail, &mut first);
            let moved = WheelsetPose {
                y: pose.y + 6e-5,
                roll: pose.roll + 1e-4,
                ..pose
            };
            let c = g.ctx(&moved, &rail);
            let (mut scanned, mut tracked) = (
                [GapPoint::default(); MAX_POINTS],
                [GapPoint::default(); MAX_POINTS],
            );
            let ns = g.minima_at(&c, &mut scanned);
            let nt = g.track_minima(&c, &first[..n0], &mut tracked);
            for p in scanned[..ns].iter().filter(|p| p.gap < 0.0) {
                let q = tracked[..nt].iter().find(|q| q.zone == p.zone);
                let q = q.unwrap_or_else(|| panic!("pose {i}: zone {} not tracked", p.zone));
                assert!(
                    (q.gap - p.gap).abs() < 1e-9,
                    "pose {i}: {} vs {}",
                    q.gap,
                    p.gap
                );
                checked[p.zone] += 1;
            }
            for q in tracked[..nt].iter().filter(|q| q.gap < 0.0) {
                assert!(
                    scanned[..ns]
                        .iter()
                        .any(|p| p.zone == q.zone && p.gap < 0.0),
                    "pose {i}: tracked contact in zone {} the scan does not have",
                    q.zone
                );
            }
        }
        assert!(
            checked[0] >= 25 && checked[1] >= 1,
            "contacts checked (tread, flange): {checked:?}"
        );
    }

    #[test]
    fn analytic_gap_slope_matches_finite_differences() {
        let g = lma();
        let poses = [
            (
                WheelsetPose {
                    y: 0.008,
                    z: 0.0,
                    roll: 0.004,
                    yaw: 0.003,
                },
                RailMotion {
                    y: 0.0005,
                    z: 0.0003,
                    roll: 0.002,
                    ..RailMotion::default()
                },
            ),
            (
                WheelsetPose {
                    y: -0.002,
                    z: 0.0,
                    roll: -0.01,
                    yaw: -0.006,
                },
                RailMotion::default(),
            ),
        ];
        for (pose, rail) in poses {
            let c = g.ctx(&pose, &rail);
            let mut yw = -0.05;
            while yw < 0.05 {
                let (_, d, _, _) = g.gap_slope(&c, yw);
                let h = 1e-7;
                let fd = (g.gap_at(&c, yw + h).0 - g.gap_at(&c, yw - h).0) / (2.0 * h);
                assert!(
                    (d - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                    "yw {yw}: analytic {d} vs fd {fd}"
                );
                yw += 0.0013;
            }
        }
    }
}

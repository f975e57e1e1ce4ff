//! The point of no return of overturning (SPEC §3.6): the energy test of a rigid body rocking
//! about one edge, applied to the whole vehicle rocking about its leeward rail.
//!
//! # The rigid body on an edge
//! A rigid body of mass m pivots about an edge P (the leeward wheel–rail contact line). Its centre
//! of mass G lies a horizontal distance b to the windward side of P and a height h above it, so
//! R = √(b² + h²) from P at the angle α = atan(b/h) from the vertical. A constant overturning
//! moment M acts about P (the aerodynamic moment of this instant). Rotating the body rigidly by δ
//! toward leeward, gravity and M leave the potential
//!
//! ```text
//!   U(δ) = m·g·R·[cos(δ − α) − cos α] − M·δ,     U'(δ) = m·g·R·sin(α − δ) − M,
//! ```
//!
//! whose maximum is at the **static tipping angle under M**, δ* = α − asin(M / (m·g·R)): beyond it
//! gravity can no longer bring the body back. The **barrier** left from the present state is
//! ΔU = U(δ*) − U(0) ≥ 0. With the body's rotation rate θ̇ about P and its inertia I_P about P, its
//! kinetic energy of rotation is T = ½·I_P·θ̇². Energy conservation (damping only lowers the
//! energy) gives the classic criterion of rocking blocks (Housner 1963, "The behavior of
//! inverted pendulum structures during earthquakes", Bull. Seism. Soc. Am. 53(2):403–417; for
//! vehicles the same energy balance is the "dynamic overturning" of rigid-body rollover models,
//! e.g. Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992, the chapter on rollover):
//!
//! - on the stable side (δ* > 0), the body tips over iff it rotates toward leeward and T > ΔU;
//! - beyond the top (δ* ≤ 0), it tips over unless it rotates back with T > ΔU;
//! - with M ≥ m·g·R there is no top: no angle holds the body.
//!
//! # The vehicle as that body
//! The seven bodies are taken together as one rigid body about the leeward contact line at the
//! nominal rolling circle (y = ±e0, z = 0 at the top of rail): G, m and I_P = Σ(I_x,i + m_i·r_i²)
//! from the present positions (so the car body's sway and roll on its suspension are in b and h),
//! and the rate θ̇ = L_P / I_P from the angular momentum about P,
//! L_P = Σ(I_x,i·φ̇_i + m_i·(r_y·ż − r_z·ẏ)_i): T = L_P² / (2·I_P) is the part of the kinetic energy
//! that is a rigid roll about the rail. The aerodynamic moment M about P is that of the car-body
//! loads acting now. Assumptions (NOTE): M stays as it is while the body rolls on (a growing wind,
//! as in the ramp-in, is judged again at the next step); the suspension neither gives back nor
//! absorbs energy during the rest of the roll (a rigid rotation does not deform it); the track
//! does not move. The test is then a physical point of no return of the rigid model, not a
//! threshold fitted to runs.

use crate::aero::BodyLoads;
use crate::vehicle::{dof, ix, BodyFrame, GRAVITY, N_BODIES};

/// A rigid body rocking about an edge, in the plane normal to the edge (leeward positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockingBody {
    /// Mass, kg.
    pub mass: f64,
    /// Moment of inertia about the edge, kg·m².
    pub inertia_about_edge: f64,
    /// Horizontal distance of the centre of mass from the edge, toward windward (restoring side), m.
    pub arm_m: f64,
    /// Height of the centre of mass above the edge, m.
    pub height_m: f64,
    /// Rotation rate about the edge, rad/s, positive toward leeward (overturning).
    pub rate: f64,
    /// Constant overturning moment about the edge, N·m, positive toward leeward.
    pub moment: f64,
}

/// The energy balance of a [`RockingBody`] at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tipping {
    /// Rotation to the static tipping angle under the moment, δ* (rad; ≤ 0: beyond it already;
    /// `None`: the moment alone overturns the body at any angle).
    pub to_top_rad: Option<f64>,
    /// Potential barrier left to the top, ΔU, J.
    pub barrier_j: f64,
    /// Kinetic energy of the rotation about the edge, T, J.
    pub kinetic_j: f64,
    /// Whether the body has passed the point of no return.
    pub past: bool,
}

impl Tipping {
    /// T / ΔU on the stable side of the top (the point of no return at 1 while rotating toward
    /// leeward; 0 while rotating back); `None` at or beyond the top, where the ratio means nothing.
    pub fn ratio(&self) -> Option<f64> {
        match self.to_top_rad {
            Some(d) if d > 0.0 && self.barrier_j > 0.0 => Some(self.kinetic_j / self.barrier_j),
            _ => None,
        }
    }
}

impl RockingBody {
    /// Potential U(δ) of a rigid rotation by δ (rad) toward leeward, relative to now, J.
    pub fn potential(&self, delta: f64) -> f64 {
        let (r, alpha) = self.polar();
        self.mass * GRAVITY * r * ((delta - alpha).cos() - alpha.cos()) - self.moment * delta
    }

    /// R and α of the centre of mass about the edge.
    fn polar(&self) -> (f64, f64) {
        (
            self.arm_m.hypot(self.height_m),
            self.arm_m.atan2(self.height_m),
        )
    }

    /// The same body under a body force per unit mass (f_y, f_z) in its frame (m/s², y toward
    /// the right, z down) instead of gravity g along z, about the edge on the `leeward` side (+1
    /// right, −1 left): on a canted curve, gravity and the frame's centripetal acceleration
    /// (`crate::curve`). The test is that of gravity g_eff = |f| along f: the centre of mass is
    /// seen in axes turned by β = atan2(f_y, f_z) about the edge (the aerodynamic moment, the
    /// angular momentum and the inertia about the edge do not change with the axes), and the
    /// weight is m·g_eff (kept as the mass m·g_eff/g, since [`Self::potential`] uses g).
    /// An outward f_y with the wind from the outside moves the centre of mass toward windward
    /// over the edge (a larger barrier); with the wind from the inside, toward the edge.
    pub fn under_body_force(self, leeward: f64, fy: f64, fz: f64) -> RockingBody {
        let (sb, cb) = fy.atan2(fz).sin_cos();
        let (gy, gz) = (-leeward * self.arm_m, -self.height_m);
        let (gy2, gz2) = (gy * cb - gz * sb, gy * sb + gz * cb);
        RockingBody {
            mass: self.mass * fy.hypot(fz) / GRAVITY,
            arm_m: -leeward * gy2,
            height_m: -gz2,
            ..self
        }
    }

    /// The energy test (module docs).
    pub fn tipping(&self) -> Tipping {
        let (r, alpha) = self.polar();
        let kinetic = 0.5 * self.inertia_about_edge * self.rate * self.rate;
        let capacity = self.mass * GRAVITY * r;
        // NOTE: a NaN moment (never from finite loads) is judged as no top at all.
        if self.moment >= capacity || self.moment.is_nan() {
            return Tipping {
                to_top_rad: None,
                barrier_j: 0.0,
                kinetic_j: kinetic,
                past: true,
            };
        }
        let top = alpha - (self.moment / capacity).asin();
        let barrier = self.potential(top).max(0.0);
        let over = kinetic > barrier;
        let past = if top > 0.0 {
            self.rate > 0.0 && over
        } else {
            !(self.rate < 0.0 && over)
        };
        let kinetic_j = if self.rate > 0.0 || top <= 0.0 {
            kinetic
        } else {
            0.0
        };
        Tipping {
            to_top_rad: Some(top),
            barrier_j: barrier,
            kinetic_j,
            past,
        }
    }
}

/// The vehicle seen as one [`RockingBody`] about its leeward rail (module docs).
///
/// `bodies`: the design frames; `q`, `v`: the vehicle coordinates and velocities (at least the
/// 35 of the vehicle); `wind`: the aerodynamic loads on the car body about its centre of mass;
/// `leeward`: +1 for the right rail (wind from the left), −1 for the left; `e0`: half the
/// distance of the rolling circles, m.
pub fn vehicle_on_leeward_rail(
    bodies: &[BodyFrame; N_BODIES],
    q: &[f64],
    v: &[f64],
    wind: &BodyLoads,
    leeward: f64,
    e0: f64,
) -> RockingBody {
    let py = leeward * e0;
    let (mut m, mut my, mut mz, mut ip, mut lp) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (b, body) in bodies.iter().enumerate() {
        let ry = q[ix(b, dof::Y)] - py;
        let rz = body.z + q[ix(b, dof::Z)];
        let (vy, vz) = (v[ix(b, dof::Y)], v[ix(b, dof::Z)]);
        m += body.mass;
        my += body.mass * ry;
        mz += body.mass * rz;
        ip += body.inertia[0] + body.mass * (ry * ry + rz * rz);
        // NOTE: (r × v)_x = r_y·v_z − r_z·v_y; a roll φ about x turns y into z (SPEC §2).
        lp += body.inertia[0] * v[ix(b, dof::ROLL)] + body.mass * (ry * vz - rz * vy);
    }
    let (gy, gz) = (my / m, mz / m);
    // NOTE: moment about P of the car-body loads F = (0, F_y, F_z) at G_c plus M_x:
    //   M_P = M_x + r_y·F_z − r_z·F_y, with r = G_c − P.
    let ry = q[ix(0, dof::Y)] - py;
    let rz = bodies[0].z + q[ix(0, dof::Z)];
    let moment = wind.mx + ry * wind.fz - rz * wind.fy;
    RockingBody {
        mass: m,
        inertia_about_edge: ip,
        arm_m: -leeward * gy,
        height_m: -gz,
        rate: leeward * lp / ip,
        moment: leeward * moment,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rigid box 2b wide and 2h high (uniform, mass m) on its leeward edge: I about the edge
    /// = m·(4/3)·(b² + h²).
    fn box_on_edge(rate: f64, moment: f64) -> RockingBody {
        let (m, b, h) = (1000.0, 0.75, 1.5);
        RockingBody {
            mass: m,
            inertia_about_edge: m * 4.0 / 3.0 * (b * b + h * h),
            arm_m: b,
            height_m: h,
            rate,
            moment,
        }
    }

    #[test]
    fn a_tilted_body_force_is_gravity_along_it() {
        // The box on its right (leeward) edge under f = g_eff·(sin β, cos β), β < 0: f_y points
        // to the windward side. Its potential of a rotation δ toward leeward is, by hand, that of
        // vertical gravity g_eff with the centre of mass turned away from the edge by −β:
        // U(δ) = m·g_eff·R·[cos(δ − α′) − cos α′] − M·δ, α′ = α − β.
        let b = box_on_edge(0.0, 2.0e4);
        let (g_eff, beta) = (10.5_f64, -0.12_f64);
        let t = b.under_body_force(1.0, g_eff * beta.sin(), g_eff * beta.cos());
        let alpha = (0.75_f64).atan2(1.5) - beta;
        let r = 0.75_f64.hypot(1.5);
        for delta in [0.05, 0.2, 0.4] {
            let u = 1000.0 * g_eff * r * ((delta - alpha).cos() - alpha.cos()) - 2.0e4 * delta;
            assert!((t.potential(delta) - u).abs() < 1e-9 * u.abs(), "{delta}");
        }
        // Mirror: the left edge with the mirrored force is the same body.
        let m = b.under_body_force(-1.0, -g_eff * beta.sin(), g_eff * beta.cos());
        assert!((m.arm_m - t.arm_m).abs() < 1e-12 && (m.height_m - t.height_m).abs() < 1e-12);
        // No tilt, g_eff = g: unchanged.
        let same = b.under_body_force(1.0, 0.0, GRAVITY);
        assert!((same.arm_m - b.arm_m).abs() < 1e-15 && (same.mass - b.mass).abs() < 1e-9);
    }

    /// Integrate the rigid rocking of the box (exact equation of motion I·δ̈ = −U'(δ), RK4, fine
    /// steps) until it has tipped (δ > α + 0.2) or come back (δ < 0); true if it tipped.
    fn tips(body: &RockingBody) -> bool {
        let (r, alpha) = (
            body.arm_m.hypot(body.height_m),
            body.arm_m.atan2(body.height_m),
        );
        let acc = |d: f64| {
            (body.moment - body.mass * GRAVITY * r * (alpha - d).sin()) / body.inertia_about_edge
        };
        let (mut d, mut w, h) = (0.0f64, body.rate, 1e-4);
        for _ in 0..2_000_000 {
            let (k1d, k1w) = (w, acc(d));
            let (k2d, k2w) = (w + 0.5 * h * k1w, acc(d + 0.5 * h * k1d));
            let (k3d, k3w) = (w + 0.5 * h * k2w, acc(d + 0.5 * h * k2d));
            let (k4d, k4w) = (w + h * k3w, acc(d + h * k3d));
            d += h / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
            w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
            if d > alpha + 0.2 {
                return true;
            }
            if d < 0.0 {
                return false;
            }
        }
        panic!("neither tipped nor returned");
    }

    #[test]
    fn a_box_without_moment_tips_just_above_the_analytic_rate() {
        // Analytic: ΔU = m·g·(R − h), ω_crit = sqrt(2·ΔU / I).
        let b = box_on_edge(0.0, 0.0);
        let r = b.arm_m.hypot(b.height_m);
        let barrier = b.mass * GRAVITY * (r - b.height_m);
        let t = b.tipping();
        assert!((t.barrier_j - barrier).abs() < 1e-9 * barrier, "{t:?}");
        assert!((t.to_top_rad.unwrap() - b.arm_m.atan2(b.height_m)).abs() < 1e-12);
        let crit = (2.0 * barrier / b.inertia_about_edge).sqrt();
        for (f, tipped) in [(1.01, true), (0.99, false)] {
            let body = box_on_edge(f * crit, 0.0);
            assert_eq!(body.tipping().past, tipped, "rate {f}·ω_crit");
            assert_eq!(tips(&body), tipped, "integrated, rate {f}·ω_crit");
        }
    }

    #[test]
    fn an_overturning_moment_lowers_the_barrier_as_the_energy_balance_says() {
        // With M = 0.6·m·g·b: δ* = α − asin(M/(m g R)), ΔU = m g R (cos(δ*−α) − cos α) − M δ*;
        // rates 1 % above / below sqrt(2ΔU/I) tip / return, in the exact rigid rocking too.
        let b0 = box_on_edge(0.0, 0.0);
        let m = 0.6 * b0.mass * GRAVITY * b0.arm_m;
        let body = box_on_edge(0.0, m);
        let (r, alpha) = (b0.arm_m.hypot(b0.height_m), b0.arm_m.atan2(b0.height_m));
        let top = alpha - (m / (b0.mass * GRAVITY * r)).asin();
        let barrier = b0.mass * GRAVITY * r * ((top - alpha).cos() - alpha.cos()) - m * top;
        let t = body.tipping();
        assert!((t.barrier_j - barrier).abs() < 1e-9 * barrier, "{t:?}");
        assert!(barrier < b0.tipping().barrier_j * 0.3);
        let crit = (2.0 * barrier / body.inertia_about_edge).sqrt();
        for (f, tipped) in [(1.01, true), (0.99, false)] {
            let body = box_on_edge(f * crit, m);
            assert_eq!(body.tipping().past, tipped, "rate {f}·ω_crit");
            assert_eq!(tips(&body), tipped, "integrated, rate {f}·ω_crit");
        }
        // Rolling back toward windward is never past the point of no return on the stable side.
        assert!(!box_on_edge(-10.0 * crit, m).tipping().past);
        // A moment beyond m·g·R leaves no top at all.
        let over = box_on_edge(0.0, 1.01 * b0.mass * GRAVITY * r).tipping();
        assert!(over.past && over.to_top_rad.is_none());
    }

    #[test]
    fn beyond_the_top_only_a_fast_return_saves_the_body() {
        // CoG already past the edge (arm < 0): tips unless rolling back with T > ΔU.
        let mut b = box_on_edge(0.0, 0.0);
        b.arm_m = -0.05;
        let t = b.tipping();
        assert!(t.past && t.to_top_rad.unwrap() < 0.0);
        let crit = (2.0 * t.barrier_j / b.inertia_about_edge).sqrt();
        b.rate = -1.01 * crit;
        assert!(!b.tipping().past);
        b.rate = -0.99 * crit;
        assert!(b.tipping().past);
    }
}

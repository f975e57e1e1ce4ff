//! The transition into a curve (SPEC §3.8, issue 16): a clothoid with a cant ramp, on which a run
//! starts from tangent track and meets the wind in the curve (`track.alignment.transition_m`,
//! `track.alignment.start_before_transition_m`; absent: the run is in the circular curve from its
//! start, [`crate::curve`], and nothing here is evaluated).
//!
//! # Geometry along the track
//! s is the distance along the track from the start of the transition (negative before it), L its
//! length, κ_R = ±1/R and h_R the curve's signed curvature and cant.
//! - **Curvature (clothoid):** κ(s) = κ_R·s/L on 0 ≤ s ≤ L, 0 before, κ_R after. Heading
//!   ψ(s) = ∫κ, lateral offset ∫ψ (both piecewise polynomials, exact): on the clothoid
//!   y = κ_R·s³/(6·L), the classical clothoid offset s³/(6·L·R).
//! - **Cant:** a linear ramp from 0 to h_R whose two kinks are rounded by parabolas over
//!   ℓ = min(L/10, [`ROUNDING_MAX_M`]) each, inside [0, L]: h(s) = h_R·(s − ℓ/2)/(L − ℓ) on
//!   ℓ ≤ s ≤ L − ℓ, exactly 0 before s = 0 and h_R after s = L. The rounding stands for the
//!   vertical rounding of the rail at the ends of a real ramp: at a sharp kink the cant rate, and
//!   with it every body's roll rate in its frame, would jump, which no finite force can do.
//!   Cant angle θ(s) = asin(h(s)/1.5 m).
//!
//! # Every body in its own frame
//! Body i (car body, bogies, wheelsets) is at s_i(t) = s_i0 + V·t, s_i0 = x_i − x_1 − d (x_i its
//! design position, x_1 that of the leading wheelset, d = `start_before_transition_m`), so every
//! body is on tangent track at t = 0 and the run starts from the tangent static state. Each
//! body's coordinates are taken in the track-following frame at s_i (x along the local tangent,
//! y in the local plane of the rails, rolled by θ(s_i)), as on the circular curve, but now every
//! body has its own κ_i = κ(s_i) and θ_i = θ(s_i). Evaluated at every force evaluation:
//! - **Body force:** gravity minus the frame's centripetal acceleration,
//!   f_y = g·sin θ_i − κ_i·V²·cos θ_i, f_z = g·cos θ_i + κ_i·V²·sin θ_i (per unit mass). Its
//!   quasi-static lateral part is −(V²·κ_i − g·h_i/1.5 m) to first order in θ.
//! - **The frame's rotation rates:** roll rate θ̇_i = V·θ'(s_i), yaw rate κ_i·V·cos θ_i. Their
//!   rates of change act on every body as inertial (Euler) loads: −I_xx·θ̈_i on the roll and
//!   m·z_i·θ̈_i on the lateral coordinate (the frame rolls about the track centre line at rail
//!   level, the centre of mass is at height −z_i above it), −I_zz·κ'·V²·cos θ_i on the yaw
//!   (κ' = κ_R/L on the clothoid). θ̈ = V²·θ'' is non-zero only on the two roundings.
//! - **Wheelset spin:** the roll moment Ω_z·I_wy·(−V/r0) of the circular curve, with the
//!   wheelset's own Ω_z = κ_w·V·cos θ_w, and the yaw moment −I_wy·(−V/r0)·θ̇_w of the axle tilting
//!   with the ramp.
//! - **Creepages:** the contact sees each wheelset's yaw rate plus its frame's κ_w·V·cos θ_w. The
//!   frame's roll rate does not enter: the rail surface in the frame rises along x by the
//!   ramp's slope, which carries the wheel's vertical velocity ±b·θ̇ without creep.
//! - **Reference poses (chord offsets and twist):** seen from the car body's frame (at s_c,
//!   cant θ_c), body b's frame is offset laterally by
//!   Y_b = cos θ_c·[Y(s_b) − Y(s_c) − ψ(s_c)·x_b] − z_b·(θ_b − θ_c), yawed by
//!   ψ_b = cos θ_c·(ψ(s_b) − ψ(s_c)) and rolled by θ_b − θ_c (the track twist between the bodies).
//!   The suspension elements see the coordinates plus these poses, and their dampers the
//!   velocities plus the poses' rates (V·d/ds). Their forces, found in the car body's frame, are
//!   turned into each body's own frame (the lateral and vertical components by θ_b − θ_c).
//!   Reached the circular curve (every body at s ≥ L), these are the circular curve's
//!   κ·x²/2, κ·x and 0.
//! - **Contact and twist:** each wheelset's contact is evaluated in its own frame, in which its
//!   two rails lie in its own cross-section: the rails need no roll input. The twist between
//!   the wheelsets (a cant difference h_R·2a/L over a wheelbase 2a: 2.75 mm over 2.5 m on a
//!   100 m ramp of 110 mm) is in the reference roll the primary suspension sees.
//! - **The ballasted ring** stays straight in one track frame (as on the circular curve) and
//!   takes each wheel's load in that wheel's own frame. The twist between the wheelsets of the
//!   vehicle (θ_1 − θ_4 = h_R·(2·(a + c))/(L·1.5 m), 8 mrad for 17.5 m + 2.5 m on a 180 m ramp of
//!   110 mm) tilts one load against another by that angle: it moves the vertical wheel load by
//!   the factor cos 8 mrad = 1 − 3·10⁻⁵ and puts ≤ 8·10⁻³ of it into the lateral rail load.
//!   Neglected.
//! - **The wind** keeps the rule of the circular curve: the attack angle relative to the track is
//!   the one given, held for the run. A wind entry on the transition or the tangent before it
//!   therefore meets the vehicle at the given angle to the local track there; the track's turn
//!   until the end of the run (ψ(s) = κ_R·s²/(2·L) on the clothoid, V·t/R after) is left out.
//!
//! # Neglected (as on the circular curve, plus)
//! Products of the frame rates (ω²-terms and Coriolis terms: θ̇² ≤ 10⁻³ 1/s², θ̇·κV), the
//! roundings' effect on the pitch and yaw moments of the suspension forces (only the forces are
//! turned), the change of cos θ_c in the reference's rates.

use crate::curve::Curve;
use crate::vehicle::{dof, ix, wheelset_body, Vehicle, GRAVITY, N_BODIES, N_DOF};

/// Longest rounding of each kink of the cant ramp, m (at most a tenth of the transition).
pub const ROUNDING_MAX_M: f64 = 10.0;

/// A transition of length `length` into `curve`, and where each body starts on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// The curve it leads into (resolved at the run's speed).
    pub curve: Curve,
    /// Its length L, m.
    pub length: f64,
    /// Length ℓ of each rounding of the cant ramp, m.
    pub rounding: f64,
    /// Each body's position s_i0 on the track at t = 0 (from the start of the transition), m.
    pub s0: [f64; N_BODIES],
}

/// The frame of one body at one position s: curvature, cant angle and their derivatives along s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Frame {
    /// Signed curvature κ, 1/m.
    pub curvature: f64,
    /// dκ/ds, 1/m².
    pub curvature_rate: f64,
    /// Heading ψ(s) = ∫κ ds from the start of the transition, rad.
    pub heading: f64,
    /// Lateral offset ∫ψ ds of the track centre line from the tangent before the transition, m.
    pub offset: f64,
    /// Signed cant angle θ, rad.
    pub cant_angle: f64,
    /// dθ/ds, rad/m.
    pub cant_rate: f64,
    /// d²θ/ds², rad/m².
    pub cant_curvature: f64,
}

impl Transition {
    /// The transition of length `length` m into `curve`, with the leading wheelset of `vehicle`
    /// `start_before` m before its start at t = 0.
    pub fn new(curve: Curve, length: f64, start_before: f64, vehicle: &Vehicle) -> Transition {
        let lead = vehicle.wheelset_x[0];
        Transition {
            curve,
            length,
            rounding: (0.1 * length).min(ROUNDING_MAX_M),
            s0: std::array::from_fn(|b| vehicle.bodies[b].x - lead - start_before),
        }
    }

    /// Fraction u(s) of the full cant and its first two derivatives along s: the rounded ramp.
    fn cant_fraction(&self, s: f64) -> (f64, f64, f64) {
        let (l, r) = (self.length, self.rounding);
        let k = 1.0 / (l - r);
        if s <= 0.0 {
            (0.0, 0.0, 0.0)
        } else if s < r {
            (0.5 * k * s * s / r, k * s / r, k / r)
        } else if s <= l - r {
            (k * (s - 0.5 * r), k, 0.0)
        } else if s < l {
            let e = l - s;
            (1.0 - 0.5 * k * e * e / r, k * e / r, -k / r)
        } else {
            (1.0, 0.0, 0.0)
        }
    }

    /// The frame at track position `s` (m from the start of the transition).
    pub fn frame(&self, s: f64) -> Frame {
        let (kr, l) = (self.curve.curvature, self.length);
        let (curvature, curvature_rate, heading, offset) = if s <= 0.0 {
            (0.0, 0.0, 0.0, 0.0)
        } else if s < l {
            (
                kr * s / l,
                kr / l,
                kr * s * s / (2.0 * l),
                kr * s * s * s / (6.0 * l),
            )
        } else {
            let e = s - l;
            (
                kr,
                0.0,
                kr * (0.5 * l + e),
                kr * (l * l / 6.0 + 0.5 * l * e + 0.5 * e * e),
            )
        };
        let sin_full = self.curve.cant_angle.sin();
        let (u, du, ddu) = self.cant_fraction(s);
        let sin_t = u * sin_full;
        let cant_angle = sin_t.clamp(-1.0, 1.0).asin();
        let c = cant_angle.cos();
        Frame {
            curvature,
            curvature_rate,
            heading,
            offset,
            cant_angle,
            cant_rate: du * sin_full / c,
            cant_curvature: ddu * sin_full / c,
        }
    }

    /// Position of body `b` at time `t`, m from the start of the transition.
    pub fn position(&self, b: usize, t: f64) -> f64 {
        self.s0[b] + self.curve.speed * t
    }

    /// Time at which the last body (the trailing wheelset) reaches the circular curve, s.
    pub fn time_in_curve(&self) -> f64 {
        let last = self.s0.iter().copied().fold(f64::INFINITY, f64::min);
        (self.length - last) / self.curve.speed
    }

    /// Body force per unit mass (lateral, vertical) in the frame `f`, m/s²: gravity minus the
    /// frame's centripetal acceleration.
    pub fn body_acceleration(&self, f: &Frame) -> (f64, f64) {
        let (s, c) = f.cant_angle.sin_cos();
        let centripetal = f.curvature * self.curve.speed * self.curve.speed;
        (GRAVITY * s - centripetal * c, GRAVITY * c + centripetal * s)
    }

    /// The body force per unit mass on the car body at time `t` (lateral, vertical), m/s².
    pub fn carbody_acceleration(&self, t: f64) -> (f64, f64) {
        self.body_acceleration(&self.frame(self.position(0, t)))
    }

    /// Every body's frame at time `t`.
    pub fn frames(&self, t: f64) -> [Frame; N_BODIES] {
        std::array::from_fn(|b| self.frame(self.position(b, t)))
    }

    /// Put the vehicle at time `t`: its frame loads (body forces, the frames' inertial loads,
    /// the wheelsets' gyroscopic moments) into `vehicle.gravity`, its reference poses into
    /// `vehicle.reference`; returns the reference poses' rates and each wheelset's frame yaw rate.
    pub fn place(&self, frames: &[Frame; N_BODIES], vehicle: &mut Vehicle) -> Placed {
        let v = self.curve.speed;
        let v2 = v * v;
        let c = &frames[0];
        let cos_c = c.cant_angle.cos();
        let spin_h = vehicle.wheelset_spin_inertia * (-v / vehicle.r0);
        let mut reference = [0.0; N_DOF];
        let mut rate = [0.0; N_DOF];
        let mut yaw_rate = [0.0; 4];
        for (b, f) in frames.iter().enumerate() {
            let body = vehicle.bodies[b];
            let (fy, fz) = self.body_acceleration(f);
            let cos_b = f.cant_angle.cos();
            let theta_dd = v2 * f.cant_curvature;
            let mut load = [0.0; 5];
            load[dof::Y] = body.mass * (fy + body.z * theta_dd);
            load[dof::Z] = body.mass * fz;
            load[dof::ROLL] = -body.inertia[0] * theta_dd;
            load[dof::YAW] = -body.inertia[2] * f.curvature_rate * v2 * cos_b;
            if body.is_wheelset {
                let omega_z = f.curvature * v * cos_b;
                load[dof::ROLL] += omega_z * spin_h;
                load[dof::YAW] -= spin_h * v * f.cant_rate;
                yaw_rate[b - wheelset_body(0)] = omega_z;
            }
            for (k, l) in load.iter().enumerate() {
                vehicle.gravity[ix(b, k)] = *l;
            }
            let x = body.x;
            let d_theta = f.cant_angle - c.cant_angle;
            reference[ix(b, dof::Y)] =
                cos_c * (f.offset - c.offset - c.heading * x) - body.z * d_theta;
            reference[ix(b, dof::YAW)] = cos_c * (f.heading - c.heading);
            reference[ix(b, dof::ROLL)] = d_theta;
            let d_rate = v * (f.cant_rate - c.cant_rate);
            rate[ix(b, dof::Y)] =
                v * cos_c * (f.heading - c.heading - c.curvature * x) - body.z * d_rate;
            rate[ix(b, dof::YAW)] = v * cos_c * (f.curvature - c.curvature);
            rate[ix(b, dof::ROLL)] = d_rate;
        }
        vehicle.reference = Some(reference);
        Placed { rate, yaw_rate }
    }
}

/// What [`Transition::place`] returns besides what it writes into the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    /// Rates of the reference poses, per vehicle coordinate.
    pub rate: [f64; N_DOF],
    /// Each wheelset's frame yaw rate about the track normal, κ_w·V·cos θ_w, rad/s.
    pub yaw_rate: [f64; 4],
}

/// The vehicle's suspension forces and frame loads at time `t` on the transition `tr`, in each
/// body's own frame (replaces [`Vehicle::forces`] there): places the vehicle
/// ([`Transition::place`]), adds the poses' rates to the velocities the dampers see, and turns
/// each body's suspension forces from the car body's frame into its own. Returns the wheelsets'
/// frame yaw rates for the contact.
#[allow(clippy::too_many_arguments)]
pub fn vehicle_forces(
    tr: &Transition,
    t: f64,
    vehicle: &mut Vehicle,
    q: &[f64],
    v: &[f64],
    y: &[f64],
    force: &mut [f64; N_DOF],
    ydot: &mut [f64],
) -> [f64; 4] {
    let frames = tr.frames(t);
    let placed = tr.place(&frames, vehicle);
    let shifted: [f64; N_DOF] = std::array::from_fn(|i| v[i] + placed.rate[i]);
    vehicle.forces(q, &shifted, y, force, ydot);
    for (b, f) in frames.iter().enumerate().skip(1) {
        let (s, c) = (f.cant_angle - frames[0].cant_angle).sin_cos();
        let (iy, iz) = (ix(b, dof::Y), ix(b, dof::Z));
        let ey = force[iy] - vehicle.gravity[iy];
        let ez = force[iz] - vehicle.gravity[iz];
        force[iy] = vehicle.gravity[iy] + c * ey + s * ez;
        force[iz] = vehicle.gravity[iz] - s * ey + c * ez;
    }
    placed.yaw_rate
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::alignment::{CurveDirection, ResolvedCurve};
    use crate::model::Model;

    fn transition(direction: CurveDirection, length: f64) -> (Transition, Vehicle) {
        let vehicle = Vehicle::new(&Model::default_model().vehicle);
        let g = ResolvedCurve {
            radius_m: 2000.0,
            cant_m: 0.12,
            direction,
        };
        let curve = Curve::new(g, 60.0);
        (Transition::new(curve, length, 3.0, &vehicle), vehicle)
    }

    #[test]
    fn the_geometry_is_a_clothoid_with_a_rounded_linear_cant_ramp() {
        // References: the clothoid's offset s³/(6·L·R) and heading s²/(2·L·R); the heading and
        // offset as numerical integrals of κ (trapezoid, 10⁵ steps: error ~1e-12); continuity
        // of the offset, heading and cant at both ends; the cant's derivatives against central
        // differences (1e-6 relative; the second 1e-3 of the roundings' value); the linear ramp h_R·(s − ℓ/2)/(L − ℓ) between roundings.
        let (tr, _) = transition(CurveDirection::Right, 150.0);
        let (l, r) = (150.0, 2000.0);
        for s in [10.0, 75.0, 149.0] {
            let f = tr.frame(s);
            assert!((f.offset - s * s * s / (6.0 * l * r)).abs() < 1e-15 * (1.0 + s * s * s));
            assert!((f.heading - s * s / (2.0 * l * r)).abs() < 1e-15 * (1.0 + s * s));
        }
        let n = 100_000;
        let ds = 250.0 / n as f64;
        let (mut psi, mut y) = (0.0, 0.0);
        for i in 0..n {
            let (a, b) = (i as f64 * ds, (i + 1) as f64 * ds);
            let psi_b = psi + 0.5 * ds * (tr.frame(a).curvature + tr.frame(b).curvature);
            y += 0.5 * ds * (psi + psi_b);
            psi = psi_b;
        }
        let f = tr.frame(250.0);
        assert!((f.heading - psi).abs() < 1e-10, "{} vs {psi}", f.heading);
        assert!((f.offset - y).abs() < 1e-8, "{} vs {y}", f.offset);
        let eps = 1e-9;
        for s in [0.0, l] {
            let (a, b) = (tr.frame(s - eps), tr.frame(s + eps));
            for (x, z) in [
                (a.heading, b.heading),
                (a.offset, b.offset),
                (a.cant_angle, b.cant_angle),
            ] {
                assert!((x - z).abs() < 1e-9, "jump at {s}: {x} vs {z}");
            }
        }
        let theta_r = (0.12f64 / 1.5).asin();
        assert!((tr.frame(l + 1.0).cant_angle - theta_r).abs() < 1e-15);
        assert_eq!(tr.frame(-1.0).cant_angle, 0.0);
        let rounding = tr.rounding;
        assert_eq!(rounding, 10.0);
        for s in [3.0, 40.0, 100.0, 145.0] {
            let h = 1e-4;
            let (a, f, b) = (tr.frame(s - h), tr.frame(s), tr.frame(s + h));
            let d1 = (b.cant_angle - a.cant_angle) / (2.0 * h);
            assert!((d1 - f.cant_rate).abs() < 1e-6 * f.cant_rate.abs(), "{s}");
            let d2 = (b.cant_rate - a.cant_rate) / (2.0 * h);
            // θ'' leaves out (u'·sin θ_R)²·sin θ/cos³ θ (5·10⁻⁴ of the roundings' θ'').
            let rounded = theta_r / ((l - rounding) * rounding);
            assert!((d2 - f.cant_curvature).abs() < 1e-3 * rounded, "{s}");
            if (rounding..=l - rounding).contains(&s) {
                let lin = 0.12 * (s - 0.5 * rounding) / (l - rounding);
                assert!((f.cant_angle.sin() * 1.5 - lin).abs() < 1e-15, "{s}");
            }
        }
    }

    #[test]
    fn in_the_curve_the_frames_are_the_circular_curves() {
        // Reference: the circular curve (`Curve::apply`): once every body is past the transition,
        // the placed vehicle has its body forces, gyroscopic roll, reference poses and yaw rate,
        // and the poses no longer change (1e-12 relative); a left transition mirrors a right one.
        for d in [CurveDirection::Right, CurveDirection::Left] {
            let (tr, mut v) = transition(d, 80.0);
            let mut circ = v.clone();
            tr.curve.apply(&mut circ);
            let t = tr.time_in_curve() + 0.5;
            let placed = tr.place(&tr.frames(t), &mut v);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
            for i in 0..N_DOF {
                assert!(close(v.gravity[i], circ.gravity[i]), "{d:?} load {i}");
                let (a, b) = (v.reference.unwrap()[i], circ.reference.unwrap()[i]);
                assert!((a - b).abs() < 1e-12, "{d:?} pose {i}: {a} vs {b}");
                assert!(placed.rate[i].abs() < 1e-12, "{d:?} rate {i}");
            }
            for w in 0..4 {
                assert!(close(placed.yaw_rate[w], tr.curve.yaw_rate()));
            }
        }
        let (right, mut vr) = transition(CurveDirection::Right, 80.0);
        let (left, mut vl) = transition(CurveDirection::Left, 80.0);
        let t = 0.9;
        right.place(&right.frames(t), &mut vr);
        left.place(&left.frames(t), &mut vl);
        for b in 0..N_BODIES {
            for (k, sign) in [
                (dof::Y, -1.0),
                (dof::Z, 1.0),
                (dof::ROLL, -1.0),
                (dof::YAW, -1.0),
            ] {
                let i = ix(b, k);
                assert_eq!(vr.gravity[i], sign * vl.gravity[i], "load {b}/{k}");
                assert_eq!(vr.reference.unwrap()[i], sign * vl.reference.unwrap()[i]);
            }
        }
    }
}

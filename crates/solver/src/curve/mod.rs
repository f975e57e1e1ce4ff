//! The vehicle on a circular curve with cant (SPEC §3.8; beyond the paper: EN 14067-6 asks for
//! characteristic wind curves at several uncompensated lateral accelerations a_q).
//!
//! # Frame
//! Every body's coordinates are taken in a **track-following frame**: x along the local tangent
//! of the track centre line at the body's design position, y in the plane of the rails (right
//! positive), z normal to it (down). The plane of the rails is rolled by the cant angle θ,
//! sin θ = h / 1.5 m, lowering the inner rail: θ > 0 (right side down) on a right curve. The
//! signed curvature κ = ±1/R is positive on a right curve. The vehicle runs at constant speed V,
//! so every frame turns at the constant yaw rate Ω = κ·V about the vertical; in the rolled frame
//! its component about z is κ·V·cos θ.
//!
//! # What the curve adds to the equations of motion
//! - **Gravity and inertia in the track plane.** The frame accelerates toward the curve's centre
//!   by V²/R (horizontal). In the rolled frame the body force per unit mass, gravity minus that
//!   acceleration, is f_y = g·sin θ − κV²·cos θ and f_z = g·cos θ + κV²·sin θ, on every body's
//!   centre of mass (`Vehicle::gravity`). f_y = −(V²/R − g·tan θ)·cos θ ≈ −a_q (outward);
//!   at balance (a_q = 0) f_y = g·sin θ·(1 − cos θ), 0.2 % of g·sin θ at h = 110 mm.
//! - **Reference poses on the curve (chord offsets).** Body b's design position is on the curve
//!   at x_b; seen from one common frame (the tangent at the car's centre) its reference is
//!   Y_b = κ·x_b²/2 and ψ_b = κ·x_b (times cos θ in the rolled plane). The suspension elements
//!   see the displacements plus these reference poses (`Vehicle::reference`): a lateral element
//!   between bodies a and b at x_p sees the offset κ·(x_a − x_b)·(x_p − (x_a + x_b)/2), a
//!   longitudinal one at y_p the yaw offset −κ·(x_a − x_b)·y_p. The car body thus sits on the
//!   chord between its bogies, and the wheelsets' reference is radial.
//! - **Creepages.** The contact sees each wheelset's yaw rate plus the frame's κ·V·cos θ
//!   (`CoupledSystem::curve`): the wheel material velocity gains Ω×r, i.e. the longitudinal
//!   creepage ∓κ·b of the inner and outer wheel that a rolling-radius difference Δr = 2·r0·b/R
//!   cancels (pure rolling at y = r0·b/(λ_e·R)), and the spin creepage κ·cos δ.
//! - **Wheelset gyroscopic moment.** The spin angular momentum H = I_wy·(−V/r0) about the axle,
//!   carried round at the frame's yaw rate, needs the roll moment Ω×H: the constant
//!   M_x = −κ·V²·cos θ·I_wy/r0 on every wheelset (it loads the outer wheel).
//!
//! # Neglected (documented)
//! - Terms of order Ω²: the bodies' ω×(I·ω) and the Coriolis terms of their lateral velocities
//!   (Ω = V/R ≤ 0.03 1/s: below 10⁻³ of the suspension forces).
//! - The vertical components of the chord offsets in the rolled plane (κ·x²/2·sin θ ≤ 0.5 mm at
//!   R = 7000 m, h = 110 mm) and the frame's yaw-rate component about y (κ·V·sin θ, added to the
//!   wheelset spin of V/r0: 10⁻⁴ of it).
//! - The levelling valves: the suspension preloads stay those of tangent track (the vertical body
//!   force grows by (f_z − g)/g ≤ 0.3 % at balance), so the static solve finds a slightly larger sag.
//! - Rails: in the rolled track frame the rails keep their 1:40 inclination to the track plane, so
//!   the contact geometry is that of tangent track. The ballasted ring (64 sleepers, 38.4 m) stays
//!   straight in the track frame: the rails' curvature couples their lateral bending and torsion by
//!   terms of relative size (deflection length)/R (≈ 2 m / 1000 m = 0.2 %), and the track's own
//!   weight only shifts its (linear) static state; see the README.
//! - The wind: its direction is fixed in space and the attack angle relative to the track is the
//!   one at the wind entry, held for the run (the track turns by V·T/R, 2.4° over 3 s at 350 km/h
//!   on R = 7000 m); the wind stays horizontal while the car body is rolled by θ (its lateral
//!   component in the track plane is cos θ = 0.997 of it at h = 110 mm): both are left out.

use crate::equilibrium::Equilibrium;
use crate::error::InputError;
use crate::model::alignment::{
    Alignment, CurveDirection, ResolvedCurve, BALLASTED_MIN_RADIUS_M, CANT_BASE_M,
};
use crate::model::{Model, TrackKind};
use crate::outcome::CurveNote;
use crate::system::CoupledSystem;
use crate::vehicle::{dof, ix, wheelset_body, Vehicle, GRAVITY, N_DOF};

pub mod relax;
pub mod sides;
pub mod transition;

/// The transition of the model's curve (`track.alignment.transition_m`) resolved into `curve`
/// for `vehicle`, `None` without one (or on tangent track).
pub fn transition_from_model(
    model: &Model,
    curve: Option<Curve>,
    vehicle: &Vehicle,
) -> Option<transition::Transition> {
    let (Alignment::Curve(spec), Some(c)) = (&model.track.alignment, curve) else {
        return None;
    };
    let length = spec.transition_m?;
    let start = spec.start_before_transition_m.unwrap_or(0.0);
    Some(transition::Transition::new(c, length, start, vehicle))
}

/// The vehicle's generalized forces at positions `q` and velocities `v` (the steady curving
/// state's wheelset spin rates), series-damper strokes `y`, gyroscopic moments included, with the
/// current rail motion: the residual of the curving static solve.
pub fn vehicle_forces(
    sys: &mut CoupledSystem,
    q: &[f64],
    v: &[f64; N_DOF],
    y: &[f64],
    out: &mut [f64; N_DOF],
) {
    let mut ydot = vec![0.0; sys.vehicle.n_aux];
    let mut force = [0.0; N_DOF];
    sys.vehicle.forces(q, v, y, &mut force, &mut ydot);
    sys.vehicle.add_gyroscopic(sys.speed, v, &mut force);
    sys.contact_forces(q, v, &mut force);
    *out = force;
}

impl Model {
    /// The model's curve resolved at the vehicle speed `vehicle_speed_kmh` (`None` on tangent
    /// track); an error names the `track.alignment` key that puts the radius or cant out of range.
    pub fn curve_at(&self, vehicle_speed_kmh: f64) -> Result<Option<ResolvedCurve>, InputError> {
        Ok(from_model(self, vehicle_speed_kmh / 3.6)?.map(|c| c.geometry))
    }
}

/// The model's curve at forward speed `speed` (m/s), `None` on tangent track. Errors name the
/// `track.alignment` key whose value puts the derived radius or cant out of range.
pub fn from_model(model: &Model, speed: f64) -> Result<Option<Curve>, InputError> {
    let spec = match &model.track.alignment {
        Alignment::Tangent => return Ok(None),
        Alignment::Curve(s) => s,
    };
    let g = spec.resolve(speed)?;
    if model.track.kind == TrackKind::Ballasted && g.radius_m < BALLASTED_MIN_RADIUS_M {
        let key = if spec.radius_m.is_some() {
            "track.alignment.radius_m"
        } else {
            "track.alignment.a_q_ms2"
        };
        return Err(InputError::new(
            key,
            format!(
                "the radius is {:.0} m at {:.1} km/h; the ballasted track needs at least \
                 {BALLASTED_MIN_RADIUS_M} m (its ring of sleepers is taken as straight in the \
                 track frame): use the rigid track, or a smaller a_q or larger cant",
                g.radius_m,
                speed * 3.6
            ),
        ));
    }
    Ok(Some(Curve::new(g, speed)))
}

/// A curve as the equations of motion see it, at one forward speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curve {
    /// Radius, cant and direction.
    pub geometry: ResolvedCurve,
    /// Signed curvature κ, 1/m: positive on a right curve.
    pub curvature: f64,
    /// Signed cant angle θ of the track plane about x, rad: positive (right side down) on a right
    /// curve.
    pub cant_angle: f64,
    /// Forward speed V, m/s.
    pub speed: f64,
}

impl Curve {
    /// The curve `geometry` run at `speed` (m/s).
    pub fn new(geometry: ResolvedCurve, speed: f64) -> Curve {
        let sign = match geometry.direction {
            CurveDirection::Left => -1.0,
            CurveDirection::Right => 1.0,
        };
        let theta = (geometry.cant_m / CANT_BASE_M).clamp(-1.0, 1.0).asin();
        Curve {
            geometry,
            curvature: sign / geometry.radius_m,
            cant_angle: sign * theta,
            speed,
        }
    }

    /// The same curve with curvature and cant angle scaled by `s` (0: tangent track), for the
    /// continuation of the static solve.
    pub fn scaled(&self, s: f64) -> Curve {
        Curve {
            curvature: s * self.curvature,
            cant_angle: s * self.cant_angle,
            ..*self
        }
    }

    /// Uncompensated lateral acceleration a_q = V²/R − g·h/1.5 m, m/s².
    pub fn a_q(&self) -> f64 {
        self.geometry.a_q(self.speed)
    }

    /// Inner side: 0 left, 1 right (wheel order of [`crate::track::PerWheel`]).
    pub fn inner_side(&self) -> usize {
        match self.geometry.direction {
            CurveDirection::Left => 0,
            CurveDirection::Right => 1,
        }
    }

    /// Body force per unit mass in the track frame, (lateral, vertical), m/s²: gravity minus the
    /// frame's centripetal acceleration.
    pub fn body_acceleration(&self) -> (f64, f64) {
        let (s, c) = self.cant_angle.sin_cos();
        let centripetal = self.curvature * self.speed * self.speed;
        (GRAVITY * s - centripetal * c, GRAVITY * c + centripetal * s)
    }

    /// The frame's yaw rate about the track normal, κ·V·cos θ, rad/s.
    pub fn yaw_rate(&self) -> f64 {
        self.curvature * self.speed * self.cant_angle.cos()
    }

    /// Reference pose of every body on the curve (lateral κ·x²/2 and yaw κ·x in the rolled plane,
    /// seen from the tangent at the car's centre), as a vector of vehicle coordinates.
    pub fn reference_pose(&self, vehicle: &Vehicle) -> [f64; N_DOF] {
        let k = self.curvature * self.cant_angle.cos();
        let mut q = [0.0; N_DOF];
        for (b, body) in vehicle.bodies.iter().enumerate() {
            q[ix(b, dof::Y)] = 0.5 * k * body.x * body.x;
            q[ix(b, dof::YAW)] = k * body.x;
        }
        q
    }

    /// Roll moment on each wheelset from its spin carried round the curve, N·m.
    pub fn wheelset_gyroscopic_roll(&self, vehicle: &Vehicle) -> f64 {
        let spin = -self.speed / vehicle.r0;
        self.yaw_rate() * vehicle.wheelset_spin_inertia * spin
    }

    /// Put the vehicle on the curve: body forces in the track frame and the reference poses of its
    /// suspension elements.
    pub fn apply(&self, vehicle: &mut Vehicle) {
        let (fy, fz) = self.body_acceleration();
        for (b, body) in vehicle.bodies.iter().enumerate() {
            vehicle.gravity[ix(b, dof::Y)] = body.mass * fy;
            vehicle.gravity[ix(b, dof::Z)] = body.mass * fz;
        }
        let gyro = self.wheelset_gyroscopic_roll(vehicle);
        for w in 0..4 {
            vehicle.gravity[ix(wheelset_body(w), dof::ROLL)] = gyro;
        }
        vehicle.reference = Some(self.reference_pose(vehicle));
    }
}

/// The run's [`CurveNote`]: the curve, its inner side, and the steady curving state `eq` of
/// `sys` (just solved: its contacts are those of `eq`); `windward` is the wind's side (0 left).
pub fn note(
    curve: &Curve,
    sys: &CoupledSystem,
    eq: &Equilibrium,
    windward: Option<usize>,
) -> CurveNote {
    let inner = curve.inner_side();
    let side_name = |s: usize| if s == 0 { "left" } else { "right" };
    let mut flange = Vec::new();
    for w in 0..4 {
        for s in 0..2 {
            let c = &sys.contacts[w][s];
            if c.points[..c.n_points]
                .iter()
                .any(|p| p.normal_force > 0.0 && p.geometry.zone == 1)
            {
                flange.push(format!("w{}{}", w + 1, if s == 0 { "L" } else { "R" }));
            }
        }
    }
    CurveNote {
        radius_m: curve.geometry.radius_m,
        cant_mm: curve.geometry.cant_m * 1e3,
        a_q_ms2: curve.a_q(),
        inner_side: side_name(inner).to_string(),
        wind_from: windward.map(|s| if s == inner { "inside" } else { "outside" }.to_string()),
        steady_wheel_load_n: eq.wheel_loads,
        steady_wheelset_y_m: std::array::from_fn(|w| eq.q[ix(wheelset_body(w), dof::Y)]),
        steady_wheelset_yaw_rad: std::array::from_fn(|w| eq.q[ix(wheelset_body(w), dof::YAW)]),
        steady_carbody_y_m: eq.q[ix(0, dof::Y)],
        steady_flange_contact: flange,
        steady_limit_cycle_m: eq.limit_cycle_m,
    }
}

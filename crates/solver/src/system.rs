//! The coupled vehicle–track system (paper §2, SPEC §3): vehicle, track, wheel–rail contact and
//! aerodynamics assembled into one [`Dynamics`] for the integrator.
//!
//! This is the glue layer (STYLE §1): each subsystem owns its slice of the state; here the rail
//! motion under each wheel goes to the contact, the contact forces go to the wheelsets and (reversed)
//! to the rails, and the aerodynamic loads go to the car body.
//!
//! State layout: q = [vehicle (35) | track], v likewise; y = the vehicle's series-damper strokes.

use crate::aero::{relative_wind, Aero, BodyLoads};
use crate::contact::geometry::ContactGeometry;
use crate::contact::geometry::WheelsetPose;
use crate::contact::wheel_rail::{WheelContact, WheelRail, WheelsetMotion};
use crate::error::InputError;
use crate::implicit::Integrator;
use crate::integrator::Dynamics;
use crate::model::{Model, TrackKind};
use crate::profiles;
use crate::scenario::Scenario;
use crate::track::ballasted::{BallastedTrack, Inertia};
use crate::track::{PerWheel, RailLoad, RailMotion, RigidTrack, Track};
use crate::vehicle::{dof, ix, wheelset_body, Vehicle, N_DOF};
use crate::wind::{WindField, WindScenario};

/// Build the coupled system for a model and scenario (no equilibrium yet), for Zhai's method.
pub fn build_system(model: &Model, scenario: &Scenario) -> Result<CoupledSystem, InputError> {
    build_system_for(model, scenario, Integrator::Zhai)
}

/// [`build_system`] for an integrator: with an implicit track, the ballasted track is built at
/// its physical masses ([`Inertia::Physical`]); the implicit step itself is set up by the run.
pub fn build_system_for(
    model: &Model,
    scenario: &Scenario,
    integrator: Integrator,
) -> Result<CoupledSystem, InputError> {
    // NOTE: a library caller may set `model.wind` after validation; a bad scenario is an error
    // here, never a panic in the field's construction.
    let mut check = crate::error::Checker::new();
    check.scope("wind", |c| model.wind.check(c));
    check.finish()?;
    let c = &model.contact;
    let t = &model.track;
    let wheel = profiles::wheel_profile(&c.wheel_profile)?;
    let rail = profiles::rail_profile(
        &c.rail_profile,
        t.gauge_m,
        t.gauge_depth_m,
        t.rail_cant,
        t.rail.torsion_centre_depth_m,
    )?;
    let mut vehicle = Vehicle::new(&model.vehicle);
    // NOTE (curve): a curve changes the body forces and the elements' reference poses only.
    let mut curve = crate::curve::from_model(model, scenario.speed_ms())?;
    // NOTE (transition): a run entering the curve through a transition starts on tangent track;
    // its frames are placed at every evaluation (`crate::curve::transition`).
    let transition = crate::curve::transition_from_model(model, curve, &vehicle);
    if transition.is_some() {
        curve = None;
    }
    if let Some(c) = &curve {
        c.apply(&mut vehicle);
    }
    let rail_half = rail.centreline_y_m;
    let geometry =
        ContactGeometry::new(wheel, rail, vehicle.r0, vehicle.rolling_circle_half_spacing);
    let contact = WheelRail::new(c, geometry);
    let speed = scenario.speed_ms();
    let track: Box<dyn Track> = match t.kind {
        TrackKind::Rigid => Box::new(RigidTrack),
        TrackKind::Ballasted => Box::new(BallastedTrack::with_inertia(
            t,
            rail_half,
            speed,
            vehicle.wheelset_x,
            if integrator.physical_track() {
                Inertia::Physical
            } else {
                Inertia::Conditioned
            },
        )?),
    };
    let aero = Aero::new(
        &model.aero,
        model.vehicle.carbody.cog_height_m,
        model.vehicle.layout.car_length_m,
    );
    let mut sys = CoupledSystem::new(
        vehicle,
        track,
        contact,
        aero,
        BodyLoads::default(),
        scenario.wind_entry_s,
        speed,
    );
    sys.wind_scenario = model.wind.clone();
    sys.curve = curve;
    sys.transition = transition;
    sys.set_wind(scenario);
    Ok(sys)
}

pub use crate::stability::{stability_limit, StabilityLimit, STABILITY_MARGIN};

/// Mirror a right-wheel-frame quantity to the left wheel (y → −y; roll, yaw change sign).
fn mirror_motion(m: &RailMotion) -> RailMotion {
    RailMotion {
        y: -m.y,
        z: m.z,
        roll: -m.roll,
        vy: -m.vy,
        vz: m.vz,
        vroll: -m.vroll,
    }
}

/// Wheelset `(q5, v5)` = (Y, Z, φ, β, ψ) and rates on the rails `rail` (left, right): evaluates both
/// wheels' contacts (left mirrored into the right-wheel frame), writes them and the loads on the
/// rails (actual frame) and returns the generalized forces on the wheelset's five coordinates.
///
/// NOTE: the spin coordinate β receives the moment about the axle, M·a with a = (−sψcφ, cψcφ, sφ);
/// this carries the r·ψ·F_y terms of Eq. 14.
pub fn wheelset_contact(
    contact: &WheelRail,
    q5: &[f64],
    v5: &[f64],
    speed: f64,
    creep: bool,
    scan: bool,
    rail: &[RailMotion; 2],
    contacts: &mut [WheelContact; 2],
    loads: &mut [RailLoad; 2],
) -> [f64; 5] {
    let (sphi, cphi) = q5[dof::ROLL].sin_cos();
    let (spsi, cpsi) = q5[dof::YAW].sin_cos();
    let axle = [-spsi * cphi, cpsi * cphi, sphi];
    let spin = -speed / contact.geometry.r0 + v5[dof::PITCH];
    let mut gen = [0.0; 5];
    for side in 0..2 {
        let s = if side == 0 { -1.0 } else { 1.0 };
        let m = WheelsetMotion {
            pose: WheelsetPose {
                y: s * q5[dof::Y],
                z: q5[dof::Z],
                roll: s * q5[dof::ROLL],
                yaw: s * q5[dof::YAW],
            },
            vy: s * v5[dof::Y],
            vz: v5[dof::Z],
            vroll: s * v5[dof::ROLL],
            vyaw: s * v5[dof::YAW],
            spin,
        };
        let rm = if side == 0 {
            mirror_motion(&rail[0])
        } else {
            rail[1]
        };
        let c = &mut contacts[side];
        contact.evaluate(&m, &rm, speed, creep, scan, c);
        // Back to the actual frame.
        let f = [c.force[0], s * c.force[1], c.force[2]];
        let mo = [s * c.moment[0], c.moment[1], s * c.moment[2]];
        gen[dof::Y] += f[1];
        gen[dof::Z] += f[2];
        gen[dof::ROLL] += mo[0];
        gen[dof::YAW] += mo[2];
        gen[dof::PITCH] += mo[0] * axle[0] + mo[1] * axle[1] + mo[2] * axle[2];
        loads[side] = RailLoad {
            fy: s * c.rail_load.fy,
            fz: c.rail_load.fz,
            mx: s * c.rail_load.mx,
        };
    }
    gen
}

/// Default: full contact scan every this many evaluations (tracking in between).
pub const CONTACT_SCAN_INTERVAL: u64 = crate::scenario::Options::DEFAULT_CONTACT_SCAN_EVERY as u64;

/// The assembled system with its work buffers.
#[derive(Debug, Clone)]
pub struct CoupledSystem {
    /// Vehicle.
    pub vehicle: Vehicle,
    /// Track.
    pub track: Box<dyn Track>,
    /// Contact model (right-wheel frame; left wheels are mirrored).
    pub contact: WheelRail,
    /// Aerodynamics.
    pub aero: Aero,
    /// Steady aerodynamic loads F0 about the car body's centre of mass.
    pub steady_wind: BodyLoads,
    /// Time the car body's nose enters the wind, s.
    pub wind_entry_s: f64,
    /// The model's wind scenario.
    pub wind_scenario: WindScenario,
    /// Its field and strips (`None` for `steady`, which keeps the ramp of Eq. 26).
    pub wind_field: Option<WindField>,
    /// Forward speed, m/s.
    pub speed: f64,
    /// The curve the vehicle runs on (`None`: tangent track); its yaw rate enters the creepages.
    pub curve: Option<crate::curve::Curve>,
    /// The transition into the curve the run starts before (`None`: none; `curve` is then the
    /// circular curve or tangent track, and `None` while a transition is run).
    pub transition: Option<crate::curve::transition::Transition>,
    /// On a transition, each wheelset's frame yaw rate at the last evaluation, rad/s.
    frame_yaw_rate: [f64; 4],
    /// Whether creep forces act (false in the static solve).
    pub creep_on: bool,
    /// Full contact scan every this many evaluations (tracked in between); 1 = always scan.
    pub contact_scan_interval: u64,
    /// The track is integrated implicitly ([`crate::implicit`]): [`Dynamics::eval`] leaves the
    /// track accelerations alone.
    pub track_implicit: bool,
    /// Evaluations so far (for the scan interval).
    evals: u64,
    /// Work buffer: vehicle generalized forces.
    force: [f64; N_DOF],
    /// Last evaluation: rail motion under each wheel (actual frame).
    pub rail_motion: PerWheel<RailMotion>,
    /// Last evaluation: wheel loads on the rails (actual frame).
    pub rail_loads: PerWheel<RailLoad>,
    /// Last evaluation: contact of each wheel, in each wheel's right-wheel frame.
    pub contacts: PerWheel<WheelContact>,
    /// Last evaluation: aerodynamic loads applied.
    pub wind_loads: BodyLoads,
    /// Inputs and generalized forces of each wheelset's last contact evaluation, for reuse while
    /// every evaluation scans (see `contact_forces`).
    memo: [Option<ContactMemo>; 4],
    /// Wheel contact evaluations and full scans so far (a work count, independent of the machine).
    pub work: ContactWork,
}

/// Work counts of the wheel–rail contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ContactWork {
    /// Wheel contact evaluations (one per wheel per evaluation of the system).
    pub evaluations: u64,
    /// Of them, full scans of the wheel profile (the rest tracked their points).
    pub scans: u64,
}

/// The inputs of a wheelset's contact evaluation, bit for bit, and what it gave.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ContactMemo {
    inputs: [u64; MEMO_INPUTS],
    gen: [f64; 5],
}

/// Inputs of a wheelset's contact: its five coordinates and rates, the speed, the six motion
/// components of each rail under it, and the creep switch.
const MEMO_INPUTS: usize = 5 + 5 + 1 + 2 * 6 + 1;

impl ContactMemo {
    fn inputs(
        q5: &[f64],
        v5: &[f64],
        speed: f64,
        creep: bool,
        rail: &[RailMotion; 2],
    ) -> [u64; MEMO_INPUTS] {
        let values = q5
            .iter()
            .chain(v5)
            .copied()
            .chain([speed])
            .chain(
                rail.iter()
                    .flat_map(|r| [r.y, r.z, r.roll, r.vy, r.vz, r.vroll]),
            )
            .map(f64::to_bits)
            .chain([u64::from(creep)]);
        let mut k = [0u64; MEMO_INPUTS];
        let mut n = 0;
        for (slot, x) in k.iter_mut().zip(values) {
            *slot = x;
            n += 1;
        }
        debug_assert_eq!(n, MEMO_INPUTS, "every input in the key");
        k
    }
}

impl CoupledSystem {
    /// Assemble.
    pub fn new(
        vehicle: Vehicle,
        track: Box<dyn Track>,
        contact: WheelRail,
        aero: Aero,
        steady_wind: BodyLoads,
        wind_entry_s: f64,
        speed: f64,
    ) -> CoupledSystem {
        CoupledSystem {
            vehicle,
            track,
            contact,
            aero,
            steady_wind,
            wind_entry_s,
            wind_scenario: WindScenario::Steady,
            wind_field: None,
            speed,
            curve: None,
            transition: None,
            frame_yaw_rate: [0.0; 4],
            creep_on: true,
            contact_scan_interval: CONTACT_SCAN_INTERVAL,
            track_implicit: false,
            evals: 0,
            force: [0.0; N_DOF],
            rail_motion: [[RailMotion::default(); 2]; 4],
            rail_loads: [[RailLoad::default(); 2]; 4],
            contacts: [[WheelContact::default(); 2]; 4],
            wind_loads: BodyLoads::default(),
            memo: [None; 4],
            work: ContactWork::default(),
        }
    }

    /// Set the steady aerodynamic loads F0 of the scenario's wind (relative wind, Eqs. 32–33, then
    /// the coefficients, Eqs. 27–31); the ramp of Eq. 26 scales them at every evaluation. For
    /// another wind scenario, its field over the car body's strips ([`crate::wind`]), and F0 at
    /// its mean wind (the reference of the `aero_ramp` channel).
    pub fn set_wind(&mut self, scenario: &Scenario) {
        self.wind_field = WindField::new(
            &self.wind_scenario,
            scenario.wind_speed_ms,
            scenario.attack_angle_deg,
            scenario.speed_ms(),
            scenario.wind_entry_s,
            self.aero.car_length(),
            scenario.duration_s,
        );
        let mean = self
            .wind_field
            .as_ref()
            .map_or(scenario.wind_speed_ms, |f| f.mean_and_peak().0);
        let wind = relative_wind(
            scenario.speed_ms(),
            mean,
            scenario.attack_angle_deg.to_radians(),
        );
        self.steady_wind = self.aero.steady_loads(wind);
    }

    /// Rail motion under every wheel for the track state (zero for a rigid track).
    pub fn update_rail_motion(&mut self, t: f64, q: &[f64], v: &[f64]) {
        self.track
            .rail_motion(t, &q[N_DOF..], &v[N_DOF..], &mut self.rail_motion);
    }

    /// Evaluate all wheel–rail contacts for vehicle state (q, v) with the current rail motion; adds
    /// the wheelset generalized forces to `force` and stores the rail loads.
    pub(crate) fn contact_forces(&mut self, q: &[f64], v: &[f64], force: &mut [f64; N_DOF]) {
        let scan = self.next_contact_scan();
        self.contact_forces_scan(q, v, scan, force);
    }

    /// Count one evaluation of the system for the scan interval: whether it is due to scan.
    pub(crate) fn next_contact_scan(&mut self) -> bool {
        let stateless = self.contact_scan_interval <= 1;
        if !stateless && self.memo.iter().any(Option::is_some) {
            // Tracking between scans: results depend on the previous step, nothing is reused.
            self.memo = [None; 4];
        }
        let scan = stateless || self.evals.is_multiple_of(self.contact_scan_interval);
        self.evals += 1;
        scan
    }

    /// [`Self::contact_forces`] with the scan decided by the caller (always, while every
    /// evaluation scans) and the evaluation count left alone: the repeated evaluations of one
    /// implicit step ([`crate::implicit`]).
    pub(crate) fn contact_forces_scan(
        &mut self,
        q: &[f64],
        v: &[f64],
        scan: bool,
        force: &mut [f64; N_DOF],
    ) {
        let speed = self.speed;
        let stateless = self.contact_scan_interval <= 1;
        let scan = scan || stateless;
        for w in 0..4 {
            let b = wheelset_body(w);
            let r = 5 * b..5 * b + 5;
            // NOTE (curve): the contact sees the wheelset's yaw rate plus the frame's.
            let mut v5 = [0.0; 5];
            v5.copy_from_slice(&v[r.clone()]);
            if let Some(c) = &self.curve {
                v5[dof::YAW] += c.yaw_rate();
            } else if self.transition.is_some() {
                v5[dof::YAW] += self.frame_yaw_rate[w];
            }
            // NOTE: while every evaluation scans (the static solve), a contact is a function of
            // its inputs alone, so a wheelset whose inputs are bit for bit those of its last
            // evaluation keeps that result (its contacts and rail loads are still stored). The
            // static solve's finite-difference Jacobian perturbs one coordinate at a time: this
            // spares the three wheelsets it does not move, and every wheelset for the 15 car-body
            // and bogie coordinates.
            let key = stateless.then(|| {
                ContactMemo::inputs(
                    &q[r.clone()],
                    &v5,
                    speed,
                    self.creep_on,
                    &self.rail_motion[w],
                )
            });
            if let (Some(k), Some(m)) = (key, self.memo[w]) {
                if k == m.inputs {
                    for (f, g) in force[r].iter_mut().zip(m.gen) {
                        *f += g;
                    }
                    continue;
                }
            }
            let gen = wheelset_contact(
                &self.contact,
                &q[r.clone()],
                &v5,
                speed,
                self.creep_on,
                scan,
                &self.rail_motion[w],
                &mut self.contacts[w],
                &mut self.rail_loads[w],
            );
            if let Some(inputs) = key {
                self.memo[w] = Some(ContactMemo { inputs, gen });
            }
            self.work.evaluations += 2;
            self.work.scans += self.contacts[w]
                .iter()
                .map(|c| u64::from(c.scanned))
                .sum::<u64>();
            for (f, g) in force[r].iter_mut().zip(gen) {
                *f += g;
            }
        }
    }

    /// Aerodynamic ramp at time `t`: 0 before the car body's nose enters the wind, 1 once the
    /// whole body is in it.
    pub fn wind_ramp(&self, t: f64) -> f64 {
        self.aero.ramp(t, self.wind_entry_s, self.speed)
    }

    /// Vehicle accelerations only (rails as given by `rail_motion`); used by the static solve.
    pub fn vehicle_residual(&mut self, q: &[f64], y: &[f64], out: &mut [f64; N_DOF]) {
        let zeros = [0.0; N_DOF];
        let mut ydot = vec![0.0; self.vehicle.n_aux];
        let mut force = [0.0; N_DOF];
        self.vehicle.forces(q, &zeros, y, &mut force, &mut ydot);
        self.contact_forces(q, &zeros, &mut force);
        *out = force;
    }
}

impl Dynamics for CoupledSystem {
    fn n_q(&self) -> usize {
        N_DOF + self.track.n_dof()
    }

    fn n_y(&self) -> usize {
        self.vehicle.n_aux
    }

    fn eval(&mut self, t: f64, q: &[f64], v: &[f64], y: &[f64], a: &mut [f64], ydot: &mut [f64]) {
        self.update_rail_motion(t, q, v);
        let mut force = self.vehicle_forces(t, q, v, y, ydot);
        self.contact_forces(q, v, &mut force);
        self.vehicle_accelerations(t, force, a);
        if self.track_implicit {
            return;
        }
        self.track.accelerations(
            t,
            &q[N_DOF..],
            &v[N_DOF..],
            &self.rail_loads,
            &mut a[N_DOF..],
        );
    }
}

impl CoupledSystem {
    /// The vehicle's own generalized forces at (t, q, v, y) (suspension, gyroscopic; no contact,
    /// no wind) and its auxiliary rates `ydot`: the first part of [`Dynamics::eval`].
    pub(crate) fn vehicle_forces(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        y: &[f64],
        ydot: &mut [f64],
    ) -> [f64; N_DOF] {
        let mut force = self.force;
        if let Some(tr) = &self.transition {
            self.frame_yaw_rate = crate::curve::transition::vehicle_forces(
                tr,
                t,
                &mut self.vehicle,
                q,
                v,
                y,
                &mut force,
                ydot,
            );
        } else {
            self.vehicle.forces(q, v, y, &mut force, ydot);
        }
        self.vehicle.add_gyroscopic(self.speed, v, &mut force);
        force
    }

    /// The last part of [`Dynamics::eval`]: the wind loads at `t` added to the vehicle's forces
    /// `force` (its own and the contact's), and its accelerations into `a`.
    pub(crate) fn vehicle_accelerations(&mut self, t: f64, mut force: [f64; N_DOF], a: &mut [f64]) {
        let (w, on) = match &self.wind_field {
            None => {
                let ramp = self.wind_ramp(t);
                (self.steady_wind.scaled(ramp), ramp > 0.0)
            }
            Some(field) => field.loads(&self.aero, t),
        };
        self.wind_loads = w;
        // NOTE: before the wind entry nothing is added (not even a signed zero), so that the
        // state up to there does not depend on the wind at all (see `simulate::Prelude`).
        if on {
            force[ix(0, dof::Y)] += w.fy;
            force[ix(0, dof::Z)] += w.fz;
            force[ix(0, dof::ROLL)] += w.mx;
            force[ix(0, dof::PITCH)] += w.my;
            force[ix(0, dof::YAW)] += w.mz;
        }
        for i in 0..N_DOF {
            a[i] = force[i] * self.vehicle.inv_mass[i];
        }
        self.force = force;
    }

    /// Forget the memo of the last contact evaluations (after trial evaluations whose contacts
    /// the caller put back: the memo may hold the trials').
    pub(crate) fn forget_contact_memo(&mut self) {
        self.memo = [None; 4];
    }
}

#[cfg(test)]
#[path = "system_tests.rs"]
mod tests;

//! Faster integrators beside the paper's explicit one (SPEC §3.5, issue 21 part 2): the choice
//! [`Integrator`] and the step of [`Integrator::NewmarkTrack`].
//!
//! # `newmark-track` (stages 1 and 3)
//! The vehicle stays on Zhai's method (ψ = φ = 1/2, [`crate::integrator`]); the track alone is
//! integrated by Newmark's average acceleration method (γ = 1/2, β = 1/4, unconditionally stable)
//! at its physical masses ([`crate::track::ballasted::Inertia::Physical`]: no mass scaling of the
//! quasi-static band, no conditioning raise), factorised once per model and step
//! (`track/ballasted/newmark.rs`). The wheel–rail contact is implicit in the rail (stage 3,
//! [`contact`]): its forces at t_{n+1} are solved at the rail state they produce.
//!
//! NOTE (time level of the loads): Newmark's step to t_{n+1} needs the wheel loads f_{n+1}, which
//! depend on the rail state being solved for. One step here:
//! 1. the vehicle's coordinates to t_{n+1} by Zhai's formulas (explicit, from a_n and a_{n−1});
//! 2. a trial track step with the loads linearly extrapolated, f̃ = 2·F_n − F_{n−1} (F_n: the loads
//!    of the evaluation at t_n; the first step takes F_0);
//! 3. the contact forces F_{n+1} at the vehicle's new state, solved (Newton, [`contact`]) with the
//!    rail at the trial state moved by the step receptance times F_{n+1} − f̃ (stage 1: one
//!    evaluation at the trial rail state, the "staggered" step); the vehicle accelerations
//!    a_{n+1} from the same final evaluation;
//! 4. the track step corrected to the loads F_{n+1} (the step is linear in them:
//!    Δa = S⁻¹·(F_{n+1} − f̃), no new internal forces).
//!
//! The vehicle and the track thus see the same loads F_{n+1} (momentum is exchanged exactly), and
//! the rail position the contact saw differs from the final one by the step receptance times the
//! residual of the contact equation (stage 1: times F_{n+1} − f̃, second order in Δt). Why the
//! extrapolation and the correction (stage 1): with f_{n+1} = F_n the trapezoidal
//! load of the step, (F_{n−1} + F_n)/2, lags by one step, a negative damping −k_H·Δt on the stiff
//! Hertz spring (≈ −1.5e5 N·s/m at 1e-4 s, more than the fastener damping) that grows at every
//! step size; with f_{n+1} = 2F_n − F_{n−1} alone (no correction) the rail point mass on the
//! Hertz spring grows slowly at every step size too (measured: unstable at 3.3e-5 s over 1.7 s).
//! With the correction the stage-1 scheme was stable below half Zhai's explicit limit for the
//! contact spring and the creep damping on the (now physical, lighter) rail point mass
//! (6.44e-5 s at 300 km/h); with the contact implicit the limit is the vehicle's,
//! [`implicit_contact_limit`]. Stage-1 cost per step: one contact evaluation, one internal-force evaluation of the track and two
//! block solves (the correction's on the rail columns only). Measured (callgrind, 300 km/h,
//! 20 m/s, Δt = 5e-5 s, 14 000 steps): 319 k instructions per step, of which the trial track step
//! 131 k (its block solve 80 k, internal forces 21 k), the correction 78 k (its solve 66 k) and
//! the coupled evaluation 76 k.
//!
//! NOTE (the step receptance, [`crate::track::ballasted::BallastedTrack::step_receptance`]): the
//! rail at the wheel points after the correction is the trial one plus R·(F_{n+1} − f̃), R the
//! tabulated 12 × 12 receptance per ring (≈ 1.5 k instructions per evaluation for both rings,
//! against ≈ 1.2 M for the 24 block solves of the direct computation). It does not make this
//! step cheaper: the next step's internal forces need the corrected state on every coordinate,
//! S⁻¹·Pᵀ·ΔF, which is the correction's block solve, and the trial state is needed for the same
//! reason. Its use is the next stage, the implicit contact: F_{n+1} from the contact at the rail
//! state ũ + R·(F_{n+1} − f̃), linearised in the Hertz stiffness and the creep damping.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::integrator::{update, Zhai, ZhaiState};
use crate::model::Model;
use crate::scenario::Scenario;
use crate::system::CoupledSystem;
use crate::track::{PerWheel, RailLoad};
use crate::vehicle::N_DOF;

pub mod contact;
pub use contact::{ContactSolve, ContactSolveStats};

/// The time integration of a run (`simulation.integrator`, `--integrator`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// The paper's explicit two-step method for the whole system (Zhai, ψ = φ = 1/2): the
    /// reference (default).
    #[default]
    Zhai,
    /// The vehicle on Zhai's method, the track on Newmark's average acceleration method at
    /// physical masses, the contact implicit in the rail (its forces solved at the rail state
    /// they produce).
    NewmarkTrack,
    /// Zhai's method for the whole system on the track at physical masses (no mass raise): the
    /// explicit reference of the physical-mass model (its stability limit is set by the fastest
    /// rail harmonic, far below 1e-4 s).
    ZhaiPhysical,
}

impl Integrator {
    /// Every value, for messages.
    pub const ALL: [Integrator; 3] = [
        Integrator::Zhai,
        Integrator::NewmarkTrack,
        Integrator::ZhaiPhysical,
    ];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Zhai => "zhai",
            Integrator::NewmarkTrack => "newmark-track",
            Integrator::ZhaiPhysical => "zhai-physical",
        }
    }

    /// Whether this is the default (serialisation skips it).
    pub fn is_default(&self) -> bool {
        *self == Integrator::Zhai
    }

    /// Whether the track is integrated implicitly (at physical masses).
    pub fn implicit_track(self) -> bool {
        self == Integrator::NewmarkTrack
    }

    /// Whether the track is built at physical masses.
    pub fn physical_track(self) -> bool {
        self != Integrator::Zhai
    }
}

impl std::fmt::Display for Integrator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Integrator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Integrator::ALL
            .into_iter()
            .find(|i| i.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Integrator::ALL.iter().map(|i| i.name()).collect();
                format!("unknown integrator {s:?}; allowed: {}", names.join(", "))
            })
    }
}

/// Largest stable step of [`NewmarkTrackStep`] for a wheel of contact frequency ω (its Hertz
/// springs on the wheelset's mass, rail held) and damping rate λ (its creep dampers), s: Zhai's
/// own limit, Δt < 2/(λ + √(λ² + ω²)), i.e. (ωΔt)²/4 + λΔt < 1.
///
/// NOTE (derivation): with the contact implicit in the rail, the only explicit part of the step
/// is the vehicle on Zhai's method; the rail, on Newmark's average acceleration under a contact
/// solved at its own new state, is unconditionally stable. For a wheel mass m_w on the contact
/// (spring k, damper c) over a rail mass m_r on a track spring k_t, the wheel sees per step the
/// contact in series with the rail's step compliance, a stiffness below k: the bound of the
/// rigid rail, ω² = k/m_w, λ = c/m_w, is the limit as m_r, k_t → ∞ and conservative otherwise.
/// Iterating that two-mass step numerically (test `implicit_contact_limit_holds_on_both_sides`):
/// bounded at 0.95× and unbounded at 1.05× the bound on a held rail, for the spring alone, the
/// damper alone and both, and bounded at 0.95× on the default track's light rail point mass.
pub fn implicit_contact_limit(omega: f64, lambda: f64) -> f64 {
    crate::integrator::zhai_limit(omega, lambda)
}

/// [`crate::stability_limit_s`] for an integrator: with the track implicit, the contact and creep
/// terms of [`implicit_contact_limit`] on the wheelset.
pub fn stability_limit_for(
    model: &Model,
    scenario: &Scenario,
    integrator: Integrator,
) -> Result<f64, InputError> {
    crate::simulate::build_checked(model, scenario, integrator).map(|(_, l)| l.dt_s())
}

/// [`crate::default_time_step`] for an integrator: 1e-4 s where [`stability_limit_for`] allows
/// it, else the largest 1e-4/n below it.
pub fn default_time_step_for(
    model: &Model,
    scenario: &Scenario,
    integrator: Integrator,
) -> Result<f64, InputError> {
    stability_limit_for(model, scenario, integrator).map(crate::simulate::default_step_below)
}

/// The step of [`Integrator::NewmarkTrack`] (module docs): its state is the previous loads and
/// the contact equation's solver.
#[derive(Debug, Clone)]
pub struct NewmarkTrackStep {
    /// Wheel loads of the evaluation before the last (F_{n−1}), once there is one.
    prev_loads: Option<PerWheel<RailLoad>>,
    /// The contact equation's solver (its Jacobian and counts).
    pub contact: ContactSolve,
}

impl NewmarkTrackStep {
    /// Prepare `sys` (its track must have been built with physical masses) for the step with
    /// step `zhai.dt`: factorises the track's Newmark matrix and stops the system's evaluation
    /// from computing explicit track accelerations. Call after [`Zhai::start`] (whose evaluation
    /// gives the track's initial accelerations a_0 = M⁻¹(f_0 − K·q_0 − C·v_0)).
    pub fn new(zhai: &Zhai, sys: &mut CoupledSystem) -> Result<NewmarkTrackStep, String> {
        sys.track.set_implicit(zhai.dt)?;
        sys.track_implicit = true;
        Ok(NewmarkTrackStep {
            prev_loads: None,
            contact: ContactSolve::new(),
        })
    }

    /// The step for a run with `integrator` (`None` for Zhai's method), set up after
    /// [`Zhai::start`] as in [`Self::new`].
    pub(crate) fn for_run(
        integrator: Integrator,
        zhai: &Zhai,
        sys: &mut CoupledSystem,
    ) -> Result<Option<NewmarkTrackStep>, InputError> {
        if !integrator.implicit_track() {
            return Ok(None);
        }
        Self::new(zhai, sys)
            .map(Some)
            .map_err(|e| InputError::new("integrator", e))
    }

    /// Advance one step (module docs): vehicle coordinates and auxiliary states by Zhai's
    /// formulas, a trial track step under the extrapolated loads, the contact equation solved at
    /// the new vehicle state with the rail through the step receptance ([`contact`]), the
    /// vehicle's accelerations from its final evaluation and the track step corrected to its
    /// loads.
    ///
    /// NOTE: the rail motion and loads stored in `sys` after the step are those of the final
    /// evaluation; the track coordinates in `s` are the corrected ones (their rail motion at
    /// the wheel points differs from the stored one by R times the final residual).
    pub fn step(&mut self, zhai: &Zhai, sys: &mut CoupledSystem, s: &mut ZhaiState) {
        let h = zhai.dt;
        let (psi, phi) = if s.steps == 0 {
            (0.0, 0.0)
        } else {
            (zhai.psi, zhai.phi)
        };
        let c = [
            h,
            (0.5 + psi) * h * h,
            psi * h * h,
            (1.0 + phi) * h,
            phi * h,
        ];
        update(
            &mut s.q[..N_DOF],
            &mut s.v[..N_DOF],
            &s.a[..N_DOF],
            &s.a_prev[..N_DOF],
            c,
        );
        for i in 0..s.y.len() {
            s.y[i] += c[3] * s.ydot[i] - c[4] * s.ydot_prev[i];
        }
        let now = sys.rail_loads;
        let mut f = now;
        if let Some(prev) = &self.prev_loads {
            for (fw, pw) in f.iter_mut().zip(prev) {
                for (fs, ps) in fw.iter_mut().zip(pw) {
                    fs.fy = 2.0 * fs.fy - ps.fy;
                    fs.fz = 2.0 * fs.fz - ps.fz;
                    fs.mx = 2.0 * fs.mx - ps.mx;
                }
            }
        }
        self.prev_loads = Some(now);
        sys.track.implicit_step(
            s.t + h,
            &mut s.q[N_DOF..],
            &mut s.v[N_DOF..],
            &mut s.a[N_DOF..],
            &f,
        );
        std::mem::swap(&mut s.a, &mut s.a_prev);
        std::mem::swap(&mut s.ydot, &mut s.ydot_prev);
        let (a, a_prev) = (&mut s.a, &s.a_prev);
        a[N_DOF..].copy_from_slice(&a_prev[N_DOF..]);
        s.t += h;
        s.steps += 1;
        sys.update_rail_motion(s.t, &s.q, &s.v);
        let base = sys.vehicle_forces(s.t, &s.q, &s.v, &s.y, &mut s.ydot);
        // The step counts as one evaluation for the scan interval; its iterations all scan.
        sys.next_contact_scan();
        // Newmark's velocity per unit displacement of a load change: γ/(βh).
        let cv = 0.5 / (0.25 * h);
        let force = self
            .contact
            .solve(sys, &s.q[..N_DOF], &s.v[..N_DOF], base, &f, cv, s.t);
        sys.vehicle_accelerations(s.t, force, &mut s.a);
        let mut df = sys.rail_loads;
        for (dw, fw) in df.iter_mut().zip(&f) {
            for (ds, fs) in dw.iter_mut().zip(fw) {
                ds.fy -= fs.fy;
                ds.fz -= fs.fz;
                ds.mx -= fs.mx;
            }
        }
        sys.track.implicit_correct(
            s.t,
            &mut s.q[N_DOF..],
            &mut s.v[N_DOF..],
            &mut s.a[N_DOF..],
            &df,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step of [`NewmarkTrackStep`] on a wheel (mass 1, Zhai's method) on the contact
    /// (f = ω²·(u_w − u_r) + λ·(u̇_w − u̇_r) on the rail) over a rail of mass `mr` on a track
    /// spring `kt` (Newmark γ = 1/2, β = 1/4, the contact solved at the rail's new state, exact
    /// for this linear contact). From u_w = 1, u̇_w = 1/h: the largest |u_w| + h·|u̇_w| over the
    /// steps (infinite once past 1e12).
    fn peak(omega: f64, lambda: f64, mr: f64, kt: f64, h: f64, steps: usize) -> f64 {
        let (k, c) = (omega * omega, lambda);
        let (mut uw, mut vw) = (1.0, 1.0 / h);
        let (mut ur, mut vr, mut ar) = (0.0, 0.0, 0.0);
        let mut aw = -k * uw - c * vw;
        let mut aw_prev = aw;
        let mut peak: f64 = 2.0;
        for n in 0..steps {
            let (psi, phi) = if n == 0 { (0.0, 0.0) } else { (0.5, 0.5) };
            uw += h * vw + (0.5 + psi) * h * h * aw - psi * h * h * aw_prev;
            vw += (1.0 + phi) * h * aw - phi * h * aw_prev;
            let (us, vs) = (ur + h * vr + 0.25 * h * h * ar, vr + 0.5 * h * ar);
            ar = (k * (uw - us) + c * (vw - vs) - kt * us)
                / (mr + (k + kt) * 0.25 * h * h + c * 0.5 * h);
            (ur, vr) = (us + 0.25 * h * h * ar, vs + 0.5 * h * ar);
            let f = k * (uw - ur) + c * (vw - vr);
            aw_prev = aw;
            aw = -f;
            peak = peak.max(uw.abs() + h * vw.abs());
            if !peak.is_finite() || peak > 1e12 {
                return f64::INFINITY;
            }
        }
        peak
    }

    #[test]
    fn implicit_contact_limit_holds_on_both_sides() {
        // A held rail (mass and track spring 1e12 times the wheel's): bounded at 0.95 × the
        // limit, unbounded at 1.05 ×, for the spring alone, the damper alone and both (the
        // wheelset at 300 km/h: ω ≈ 1350 rad/s, λ ≈ 130 1/s).
        let held = (1e12, 1e12 * 1.4e6);
        for (w, lambda) in [
            (1.0, 0.0),
            (0.0, 1.0),
            (1.0, 0.5),
            (0.5, 3.0),
            (1350.0, 130.0),
        ] {
            let h = implicit_contact_limit(w, lambda);
            let inside = peak(w, lambda, held.0, held.1, 0.95 * h, 20_000);
            let beyond = peak(w, lambda, held.0, held.1, 1.05 * h, 20_000);
            assert!(
                inside < 100.0,
                "(ω, λ) = ({w}, {lambda}): 0.95·limit grows to {inside}"
            );
            assert!(
                beyond > 1e6,
                "(ω, λ) = ({w}, {lambda}): 1.05·limit stays at {beyond}"
            );
        }
        // A light rail on a soft track (the default: rail point mass ≈ 1/15 of a wheelset's
        // half, track ≈ 1/20 of the Hertz spring, per unit wheel mass) and a heavy one: the
        // rail only softens the contact the wheel sees, stable at 0.95 × the bound.
        for (mr, kt) in [(0.07, 0.05 * 1350.0 * 1350.0), (10.0, 1350.0 * 1350.0)] {
            for lambda in [0.0, 130.0] {
                let h = implicit_contact_limit(1350.0, lambda);
                let inside = peak(1350.0, lambda, mr, kt, 0.95 * h, 20_000);
                assert!(
                    inside < 100.0,
                    "rail ({mr}, {kt}), λ {lambda}: grows to {inside}"
                );
            }
        }
    }
}

//! The wheel–rail contact implicit in the rail (issue 21 part 2, stage 3): the step of
//! [`crate::implicit::Integrator::NewmarkTrack`] with the contact forces F_{n+1} solved from their
//! own equation at the rail state they produce.
//!
//! NOTE (the equation): after the trial track step under the extrapolated loads f̃ (module docs
//! of [`crate::implicit`]), the rail at the wheel points under loads F is, exactly (the step is
//! linear in its loads),
//!   u(F) = ũ + R·(F − f̃),   u̇(F) = ṽ + (γ/(βh))·R·(F − f̃),
//! with R the step receptance (12 × 12 per ring,
//! [`crate::track::ballasted::BallastedTrack::step_receptance`]). The contact at the vehicle's new
//! state (q_{n+1}, v_{n+1}, explicit) is a function G of that rail motion, so F solves
//!   r(ΔF) = G(ũ + R·ΔF, ṽ + (γ/(βh))·R·ΔF) − f̃ − ΔF = 0,   ΔF = F − f̃.
//! Newton: (I − A·R)·δ = r, ΔF += δ, with A = ∂G/∂u + (γ/(βh))·∂G/∂u̇ the load's rate of change
//! along the rail's motion within the step. A wheel's load depends only on the motion of its own
//! rail under it, so A is block diagonal: one 3 × 3 block per wheel (vertical, lateral, roll),
//! which holds the Hertz normal stiffness along the contact normal (dN/dδ = 3N/(2δ)), the creep
//! damping (f_ij/V) on the rail velocity, the lever of both about the torsion centre, and zero
//! for a lifted wheel. It is computed by forward differences (three trial evaluations of every
//! wheel, each direction's displacement and velocity together, from the tracked contact points)
//! and kept while it converges: it is refreshed when a step's residual falls by less than
//! [`SLOW_CONVERGENCE`] per iteration. A stale A changes the speed of convergence, never the
//! answer: the residual decides. Why differences rather than the analytic derivative: they hold
//! every term of the contact (two-point and flange contacts, the strip law, saturation, the
//! lever arms) without touching its code, and at one refresh per many steps they cost little.
//!
//! NOTE (measured, 300 km/h, 90°; reference Zhai at 5e-5 s on the conditioned track, and
//! `zhai-physical` at 1.25e-5 s on this physical-mass model): at 5e-5 s, 2.0 evaluations per step
//! (2.15 at 35 m/s), ≈ 540 k instructions per step (callgrind); at 30 m/s (wheel lift) every
//! criterion within 0.3 % of Zhai's up to the stability limit, 8.77e-4 s; at 20 m/s the
//! single-sample peaks of the L/V family (a wheel whose contact point jumps between two basins)
//! within 1.1 % of `zhai-physical` at 5e-5 s but 4–17 % low from 1e-4 s up, every other
//! criterion within 0.25 %. So `--dt-s auto` keeps the default step for `newmark-track`.
//!
//! NOTE (active set): none is needed explicitly. A lifted wheel has G = 0 and a zero block of A;
//! a point that comes into or out of contact during the iteration changes G and, through the
//! slow-convergence rule, A. With the Hertz law (C¹ at δ = 0) Newton converges through it.
//!
//! NOTE (scans): every iteration scans the whole wheel (the trial evaluations of the Jacobian
//! track from the points just found; their contacts are put back). Newton needs G to be a
//! function of the rail state; a tracked contact is not (it follows the basin of the previous
//! evaluation, so the iteration's path picks the contact point where two basins compete).
//! Measured (300 km/h, 90°, 20 m/s, 1.5 s, Δt = 5e-5 s; reference `zhai-physical` at 1.25e-5 s:
//! axle sum 0.4774, Nadal 0.3252, bogie side 0.2978): with the iterations after the first
//! tracking, 0.4031, 0.3050, 0.2575 (and 0.3951, 0.3049, 0.2545 at 2.5e-5 s: not a step error);
//! scanning in every iteration, 0.4770, 0.3258, 0.2945. The step still counts as one
//! evaluation of the system for the scan interval (`CoupledSystem::contact_forces` of the
//! default path is not used), so `contact_scan_every` does not apply to `newmark-track`.

use nalgebra::{SMatrix, SVector};

use crate::system::CoupledSystem;
use crate::track::ballasted::{ring_component, RingReceptance, RING_COMPONENTS};
use crate::track::{PerWheel, RailLoad, RailMotion};
use crate::vehicle::N_DOF;

/// Iterations of the contact equation per step at most; a step that has not converged by then
/// keeps its last evaluation (vehicle and track still see the same loads) and is counted.
pub const MAX_ITERATIONS: usize = 20;

/// Convergence: the residual's largest component at most this fraction of the static wheel load
/// (≈ 0.07 N at the default 70 kN; the rail's position error R·r is then below 1e-10 m).
pub const RESIDUAL_TOLERANCE: f64 = 1e-6;

/// The Jacobian is refreshed when an iteration reduces the residual by less than this factor.
/// Measured (`xwind bench --integrator newmark-track --duration-s 0.5`, 20 m/s): at Δt = 8.77e-4 s
/// 0.05 takes 3.5 evaluations per step and 19 Jacobians, 0.25 took 5.0 and 5 (a refresh, three
/// trial evaluations, costs less than an iteration, which scans); at 5e-5 s both 2.0.
pub const SLOW_CONVERGENCE: f64 = 0.05;

/// Halvings of a Newton step that did not reduce the residual, at most, before it is taken.
const MAX_HALVINGS: usize = 4;

/// Difference steps of the Jacobian: rail displacement (m) and roll (rad). About 1e-3 of the
/// Hertz approach at the static load (≈ 9e-5 m) and well inside the contact's tracking range
/// (0.1 mm, 0.2 mrad).
const FD_STEP: [f64; 3] = [1e-7, 1e-7, 1e-6];

/// One wheel's A block: `[load dir][motion dir]`, dirs as [`ring_component`] (z, y, roll).
type Block = [[f64; 3]; 3];

/// Counts of the implicit contact over a run (for measurement; not serialised).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactSolveStats {
    /// Steps taken.
    pub steps: u64,
    /// Evaluations of the contact equation (every iteration, not the Jacobian's trials).
    pub iterations: u64,
    /// Jacobian refreshes (three trial evaluations each).
    pub jacobians: u64,
    /// Steps that stopped at [`MAX_ITERATIONS`] above the tolerance.
    pub unconverged: u64,
    /// Largest final residual of a step, N.
    pub max_residual_n: f64,
}

/// The contact equation's solver state: the last Jacobian and the counts.
#[derive(Debug, Clone, Default)]
pub struct ContactSolve {
    /// Per wheel (wheelset·2 + side), once computed.
    jacobian: Option<[Block; 8]>,
    /// Counts.
    pub stats: ContactSolveStats,
    /// Newton iterations allowed after the first evaluation (default [`MAX_ITERATIONS`] − 1);
    /// 0 gives the staggered step of stage 1 (one evaluation at the trial rail state).
    pub max_newton: usize,
}

/// Component of a load in direction `dir` (z, y, roll).
fn load_dir(l: &RailLoad, dir: usize) -> f64 {
    [l.fz, l.fy, l.mx][dir]
}

/// The loads as one 12-vector per ring.
pub(crate) fn ring_vectors(loads: &PerWheel<RailLoad>) -> [[f64; RING_COMPONENTS]; 2] {
    let mut out = [[0.0; RING_COMPONENTS]; 2];
    for (ws, wl) in loads.iter().enumerate() {
        for (side, l) in wl.iter().enumerate() {
            for dir in 0..3 {
                out[ws / 2][ring_component(ws % 2, side, dir)] = load_dir(l, dir);
            }
        }
    }
    out
}

/// `base` moved by `du` (a 12-vector per ring of displacements) and its velocity by `cv·du`.
fn moved(
    base: &PerWheel<RailMotion>,
    du: &[[f64; RING_COMPONENTS]; 2],
    cv: f64,
) -> PerWheel<RailMotion> {
    let mut m = *base;
    for (ws, wm) in m.iter_mut().enumerate() {
        for (side, r) in wm.iter_mut().enumerate() {
            let d = |dir| du[ws / 2][ring_component(ws % 2, side, dir)];
            r.z += d(0);
            r.y += d(1);
            r.roll += d(2);
            r.vz += cv * d(0);
            r.vy += cv * d(1);
            r.vroll += cv * d(2);
        }
    }
    m
}

/// R·x per ring.
fn apply(r: &[RingReceptance; 2], x: &[[f64; RING_COMPONENTS]; 2]) -> [[f64; RING_COMPONENTS]; 2] {
    let mut out = [[0.0; RING_COMPONENTS]; 2];
    for ring in 0..2 {
        for (o, row) in out[ring].iter_mut().zip(&r[ring]) {
            *o = row.iter().zip(&x[ring]).map(|(a, b)| a * b).sum();
        }
    }
    out
}

/// Largest |component|.
fn largest(x: &[[f64; RING_COMPONENTS]; 2]) -> f64 {
    x.iter().flatten().fold(0.0, |m, v| m.max(v.abs()))
}

impl ContactSolve {
    /// A solver with the default iteration limit.
    pub fn new() -> ContactSolve {
        ContactSolve {
            max_newton: MAX_ITERATIONS - 1,
            ..ContactSolve::default()
        }
    }

    /// Solve the contact equation (module docs) at time `t` for the vehicle state (q, v) (the
    /// vehicle's part of the state vectors), with the rail's trial motion in `sys.rail_motion`,
    /// the vehicle's own forces `base` and the extrapolated loads `trial` (f̃); `cv` = γ/(βh).
    /// Every iteration scans (module docs).
    /// Returns the vehicle's generalized forces of the final evaluation (own + contact); its
    /// contacts, rail loads (F_{n+1}) and rail motion are left in `sys`.
    pub(crate) fn solve(
        &mut self,
        sys: &mut CoupledSystem,
        q: &[f64],
        v: &[f64],
        base: [f64; N_DOF],
        trial: &PerWheel<RailLoad>,
        cv: f64,
        t: f64,
    ) -> [f64; N_DOF] {
        self.stats.steps += 1;
        let receptance = sys.track.step_receptance(t);
        let rail0 = sys.rail_motion;
        let ft = ring_vectors(trial);
        let tol = RESIDUAL_TOLERANCE * sys.vehicle.weight_share();
        let mut df = [[0.0; RING_COMPONENTS]; 2];
        let mut last_norm = f64::INFINITY;
        let (mut accepted, mut delta) = (df, df);
        let mut halvings = 0;
        let mut k = 0;
        loop {
            let mut force = base;
            sys.contact_forces_scan(q, v, true, &mut force);
            self.stats.iterations += 1;
            let Some(r_mat) = &receptance else {
                return force;
            };
            let f = ring_vectors(&sys.rail_loads);
            let mut res = [[0.0; RING_COMPONENTS]; 2];
            for ring in 0..2 {
                for i in 0..RING_COMPONENTS {
                    res[ring][i] = f[ring][i] - ft[ring][i] - df[ring][i];
                }
            }
            let norm = largest(&res);
            if norm <= tol || k >= self.max_newton || !norm.is_finite() {
                if norm > tol {
                    self.stats.unconverged += 1;
                }
                self.stats.max_residual_n = self.stats.max_residual_n.max(norm);
                return force;
            }
            k += 1;
            if norm >= last_norm && halvings < MAX_HALVINGS {
                // The full step did not reduce the residual (a contact point came or went within
                // it): back along it by halves from the last accepted iterate.
                halvings += 1;
                for ring in 0..2 {
                    for i in 0..RING_COMPONENTS {
                        delta[ring][i] *= 0.5;
                        df[ring][i] = accepted[ring][i] + delta[ring][i];
                    }
                }
                sys.rail_motion = moved(&rail0, &apply(r_mat, &df), cv);
                continue;
            }
            if self.jacobian.is_none() || norm > SLOW_CONVERGENCE * last_norm {
                self.jacobian = Some(jacobian(sys, q, v, cv));
                self.stats.jacobians += 1;
            }
            let a = self.jacobian.as_ref().expect("set above");
            let Some(step) = newton_step(a, r_mat, &res) else {
                self.stats.unconverged += 1;
                self.stats.max_residual_n = self.stats.max_residual_n.max(norm);
                return force;
            };
            (accepted, delta, halvings, last_norm) = (df, step, 0, norm);
            for ring in 0..2 {
                for i in 0..RING_COMPONENTS {
                    df[ring][i] = accepted[ring][i] + delta[ring][i];
                }
            }
            sys.rail_motion = moved(&rail0, &apply(r_mat, &df), cv);
        }
    }
}

/// The Newton correction δ of both rings: (I − A·R)·δ = r. `None` if a ring's matrix is
/// singular.
fn newton_step(
    a: &[Block; 8],
    r: &[RingReceptance; 2],
    res: &[[f64; RING_COMPONENTS]; 2],
) -> Option<[[f64; RING_COMPONENTS]; 2]> {
    let mut out = [[0.0; RING_COMPONENTS]; 2];
    for ring in 0..2 {
        let m = SMatrix::<f64, RING_COMPONENTS, RING_COMPONENTS>::from_fn(|row, col| {
            let (wheel, side, i) = (row / 6, (row / 3) % 2, row % 3);
            let blk = &a[(2 * ring + wheel) * 2 + side];
            let ar: f64 = (0..3)
                .map(|j| blk[i][j] * r[ring][ring_component(wheel, side, j)][col])
                .sum();
            f64::from(u8::from(row == col)) - ar
        });
        let b = SVector::<f64, RING_COMPONENTS>::from_column_slice(&res[ring]);
        let x = m.lu().solve(&b)?;
        out[ring].copy_from_slice(x.as_slice());
    }
    Some(out)
}

/// A by forward differences at the state of the last evaluation (module docs); the contacts,
/// loads and rail motion of that evaluation are put back.
fn jacobian(sys: &mut CoupledSystem, q: &[f64], v: &[f64], cv: f64) -> [Block; 8] {
    let (contacts, loads, motion) = (sys.contacts, sys.rail_loads, sys.rail_motion);
    let mut a = [[[0.0; 3]; 3]; 8];
    for (dir, eps) in FD_STEP.iter().enumerate() {
        let mut m = motion;
        for r in m.iter_mut().flatten() {
            match dir {
                0 => (r.z, r.vz) = (r.z + eps, r.vz + cv * eps),
                1 => (r.y, r.vy) = (r.y + eps, r.vy + cv * eps),
                _ => (r.roll, r.vroll) = (r.roll + eps, r.vroll + cv * eps),
            }
        }
        sys.rail_motion = m;
        sys.contacts = contacts;
        let mut scratch = [0.0; N_DOF];
        sys.contact_forces_scan(q, v, false, &mut scratch);
        for ws in 0..4 {
            for side in 0..2 {
                for i in 0..3 {
                    let d = load_dir(&sys.rail_loads[ws][side], i) - load_dir(&loads[ws][side], i);
                    a[ws * 2 + side][i][dir] = d / eps;
                }
            }
        }
    }
    sys.contacts = contacts;
    sys.rail_loads = loads;
    sys.rail_motion = motion;
    sys.forget_contact_memo();
    a
}

//! Static equilibrium under gravity before the wind (SPEC §3.5): the run starts from rest, not from
//! a transient.
//!
//! Method: Newton's method on the 31 vehicle coordinates that have static stiffness (all but the
//! four wheelset spin perturbations, which are free at rest), with a finite-difference Jacobian and
//! a halving line search, creep forces off. For a flexible track the rails' static deflection
//! under the resulting wheel loads is solved directly ([`BallastedTrack::static_solution`]) and the
//! two solves alternate until the rail motion under the wheels changes by less than 1e-10 m.
//!
//! [`BallastedTrack::static_solution`]: crate::track::ballasted::BallastedTrack::static_solution

use nalgebra::{DMatrix, DVector};

use crate::curve::relax::relax;
use crate::system::CoupledSystem;
use crate::vehicle::{dof, ix, N_BODIES, N_DOF};

/// The equilibrium found.
#[derive(Debug, Clone)]
pub struct Equilibrium {
    /// Coordinates of the whole system (vehicle then track).
    pub q: Vec<f64>,
    /// Series-damper strokes (relaxed: zero damper force).
    pub y: Vec<f64>,
    /// Vertical wheel loads P0, order w1L, w1R, …, w4R, N.
    pub wheel_loads: [f64; 8],
    /// Largest residual generalized force of the vehicle at the solution, N or N·m.
    pub residual: f64,
    /// On a curve, the wheelsets' spin-rate perturbations of the steady curving state (velocity
    /// coordinate β̇ of each wheelset), rad/s; `None` on tangent track (free rolling at rest).
    pub spin_rates: Option<[f64; 4]>,
    /// On a curve where the steady curving state is a small limit cycle (the outer wheels in the
    /// conformal throat, [`crate::curve::relax`]): the largest lateral excursion of a wheelset
    /// from the mean state the run starts from, m; `residual` is then the time-mean force.
    pub limit_cycle_m: Option<f64>,
}

/// Vehicle coordinates solved for (wheelset spin excluded).
fn unknowns() -> Vec<usize> {
    (0..N_BODIES)
        .flat_map(|b| (0..5).map(move |d| (b, d)))
        .filter(|&(b, d)| !(b >= 3 && d == dof::PITCH))
        .map(|(b, d)| ix(b, d))
        .collect()
}

fn residual(sys: &mut CoupledSystem, q: &[f64], idx: &[usize]) -> DVector<f64> {
    let y = sys.vehicle.relaxed_aux(q);
    let mut f = [0.0; N_DOF];
    sys.vehicle_residual(q, &y, &mut f);
    DVector::from_iterator(idx.len(), idx.iter().map(|&i| f[i]))
}

/// On a curve ([`crate::curve`]): the residual with creep, the wheelsets spinning at `spin`
/// (perturbations of the spin rate, rad/s); rows `idx`, then the four spin moments.
fn curving_residual(
    sys: &mut CoupledSystem,
    q: &[f64],
    spin: &[f64; 4],
    idx: &[usize],
) -> DVector<f64> {
    let y = sys.vehicle.relaxed_aux(q);
    let mut v = [0.0; N_DOF];
    for (w, s) in spin.iter().enumerate() {
        v[ix(3 + w, dof::PITCH)] = *s;
    }
    let mut f = [0.0; N_DOF];
    crate::curve::vehicle_forces(sys, q, &v, &y, &mut f);
    let spin_rows = (0..4).map(|w| f[ix(3 + w, dof::PITCH)]);
    DVector::from_iterator(idx.len() + 4, idx.iter().map(|&i| f[i]).chain(spin_rows))
}

/// The unknowns of the Newton solve: vehicle coordinates `idx` and, on a curve, the wheelsets'
/// spin-rate perturbations (the steady curving state rolls them at the speeds that balance their
/// longitudinal creep forces).
struct Unknowns<'a> {
    q: &'a mut [f64; N_DOF],
    spin: Option<&'a mut [f64; 4]>,
}

impl Unknowns<'_> {
    /// Finite-difference step of unknown `j`.
    fn step(&self, j: usize, n_pos: usize) -> f64 {
        if j < n_pos {
            1e-7
        } else {
            1e-5
        }
    }

    fn get(&self, j: usize, idx: &[usize]) -> f64 {
        match (&self.spin, j < idx.len()) {
            (_, true) => self.q[idx[j]],
            (Some(s), false) => s[j - idx.len()],
            (None, false) => unreachable!("no spin unknowns on tangent track"),
        }
    }

    fn set(&mut self, j: usize, idx: &[usize], x: f64) {
        if j < idx.len() {
            self.q[idx[j]] = x;
        } else if let Some(s) = self.spin.as_deref_mut() {
            s[j - idx.len()] = x;
        }
    }

    fn residual(&mut self, sys: &mut CoupledSystem, idx: &[usize]) -> DVector<f64> {
        match self.spin.as_deref() {
            None => residual(sys, &self.q[..], idx),
            Some(s) => {
                let s = *s;
                curving_residual(sys, &self.q[..], &s, idx)
            }
        }
    }
}

/// Newton solve of the vehicle with the current rail motion; returns the final residual norm.
/// With `spin` (on a curve) the wheelsets' spin rates are solved for too.
fn solve_vehicle(
    sys: &mut CoupledSystem,
    q: &mut [f64; N_DOF],
    spin: Option<&mut [f64; 4]>,
) -> Result<f64, String> {
    let idx = unknowns();
    let mut x = Unknowns { q, spin };
    let n = idx.len() + if x.spin.is_some() { 4 } else { 0 };
    let mut r = x.residual(sys, &idx);
    for _ in 0..40 {
        let norm = r.amax();
        if norm < 1e-4 {
            return Ok(norm);
        }
        let mut jac = DMatrix::zeros(n, n);
        for j in 0..n {
            let h = x.step(j, idx.len());
            let save = x.get(j, &idx);
            x.set(j, &idx, save + h);
            let rp = x.residual(sys, &idx);
            x.set(j, &idx, save - h);
            let rm = x.residual(sys, &idx);
            x.set(j, &idx, save);
            jac.set_column(j, &((rp - rm) / (2.0 * h)));
        }
        // Levenberg fallback when a coordinate has no stiffness at this iterate (e.g. a wheel that
        // is momentarily off its rail).
        let step = match jac.clone().lu().solve(&(-&r)) {
            Some(s) if s.iter().all(|x| x.is_finite()) => s,
            _ => {
                let scale = jac.diagonal().amax().max(1.0);
                let damped = jac + DMatrix::identity(n, n) * (1e-6 * scale);
                damped
                    .lu()
                    .solve(&(-&r))
                    .ok_or("singular Jacobian in the static solve")?
            }
        };
        let mut alpha = 1.0;
        let base: Vec<f64> = (0..n).map(|j| x.get(j, &idx)).collect();
        loop {
            for j in 0..n {
                x.set(j, &idx, base[j] + alpha * step[j]);
            }
            let rn = x.residual(sys, &idx);
            if rn.amax() < norm || alpha < 1e-4 {
                r = rn;
                break;
            }
            alpha *= 0.5;
        }
    }
    let norm = r.amax();
    if norm < 1.0 {
        Ok(norm)
    } else {
        Err(if norm.is_finite() {
            format!("static solve did not converge (residual {norm:.3e})")
        } else {
            String::from("static solve diverged (the residual is not a finite number)")
        })
    }
}

/// The steady curving state by continuation from tangent track: first the vertical balance
/// without creep on tangent track (no wheel carries load at the start, so there is no creep
/// stiffness yet), then the curve's curvature and cant in four steps to their values, with creep
/// and the spin rates.
fn solve_curving(
    sys: &mut CoupledSystem,
    q: &mut [f64; N_DOF],
    spin: &mut [f64; 4],
) -> Result<Solved, String> {
    let full = sys.curve.ok_or("no curve")?;
    let stage = |sys: &mut CoupledSystem, s: f64| {
        let c = full.scaled(s);
        c.apply(&mut sys.vehicle);
        sys.curve = Some(c);
    };
    stage(sys, 0.0);
    sys.creep_on = false;
    let mut result = solve_vehicle(sys, q, None);
    sys.creep_on = true;
    for s in [0.25, 0.5, 0.75, 1.0] {
        if result.is_err() {
            break;
        }
        stage(sys, s);
        result = solve_vehicle(sys, q, Some(spin));
    }
    stage(sys, 1.0);
    sys.curve = Some(full);
    match result {
        Ok(r) => Ok(Solved::at_rest(r)),
        Err(_) => solve_or_relax(sys, q, spin),
    }
}

/// On a curve: Newton from `q`; where it stalls, dynamic relaxation ([`relax`]) and Newton again;
/// where that stalls too (a contact point jumping between two minima), the relaxed state with its
/// residual, if below [`RELAXED_RESIDUAL_N`]; where the relaxation settled into a small limit
/// cycle instead of a rest state ([`crate::curve::relax`]), its mean state, if the time-mean
/// generalized force balances within [`RELAXED_RESIDUAL_N`] and the cycle is smaller than
/// [`LIMIT_CYCLE_MAX_M`].
fn solve_or_relax(
    sys: &mut CoupledSystem,
    q: &mut [f64; N_DOF],
    spin: &mut [f64; 4],
) -> Result<Solved, String> {
    let start = (*q, *spin);
    if let Ok(r) = solve_vehicle(sys, q, Some(spin)) {
        return Ok(Solved::at_rest(r));
    }
    (*q, *spin) = start;
    let cycle = relax(sys, q, spin)?;
    let relaxed = (*q, *spin);
    let idx = unknowns();
    let norm = curving_residual(sys, &q[..], spin, &idx).amax();
    match solve_vehicle(sys, q, Some(spin)) {
        Ok(r) => Ok(Solved::at_rest(r)),
        Err(_) if norm < RELAXED_RESIDUAL_N => {
            (*q, *spin) = relaxed;
            Ok(Solved::at_rest(
                curving_residual(sys, &q[..], spin, &idx).amax(),
            ))
        }
        Err(_)
            if cycle.mean_residual < RELAXED_RESIDUAL_N
                && cycle.amplitude_m < LIMIT_CYCLE_MAX_M =>
        {
            (*q, *spin) = (cycle.mean_q, cycle.mean_spin);
            // Evaluate the contacts at the mean state (the caller reads the wheel loads there).
            curving_residual(sys, &q[..], spin, &idx);
            Ok(Solved {
                residual: cycle.mean_residual,
                limit_cycle_m: Some(cycle.amplitude_m),
            })
        }
        Err(e) => Err(format!(
            "{e}; relaxed to a residual of {norm:.3e} (time-mean {:.3e} over its last {} s, \
             wheelsets oscillating by {:.3} mm)",
            cycle.mean_residual,
            crate::curve::relax::AVERAGE_S,
            cycle.amplitude_m * 1e3
        )),
    }
}

/// A solved balance: its residual and, where the steady curving state is a small limit cycle
/// rather than a rest state, the cycle's amplitude.
#[derive(Debug, Clone, Copy)]
struct Solved {
    residual: f64,
    limit_cycle_m: Option<f64>,
}

impl Solved {
    fn at_rest(residual: f64) -> Solved {
        Solved {
            residual,
            limit_cycle_m: None,
        }
    }
}

/// Largest lateral excursion of a wheelset in a limit cycle accepted as the steady curving state
/// (its mean), m: 0.1 mm, well below the flange clearance and the 1 mm of the wheel-profile
/// features the contact resolves.
const LIMIT_CYCLE_MAX_M: f64 = 0.1e-3;

/// Largest residual generalized force accepted for a relaxed curving state, N or N·m (0.15 % of
/// a wheel load).
const RELAXED_RESIDUAL_N: f64 = 100.0;

/// Newton on tangent track; on a curve with the relaxation fallback of [`solve_or_relax`].
fn solve_at(
    sys: &mut CoupledSystem,
    q: &mut [f64; N_DOF],
    curving: bool,
    spin: &mut [f64; 4],
) -> Result<Solved, String> {
    if curving {
        solve_or_relax(sys, q, spin)
    } else {
        solve_vehicle(sys, q, None).map(Solved::at_rest)
    }
}

/// Find the static equilibrium at time `t0` (the track's wheel positions at that time).
///
/// On a curve ([`crate::curve`]) this is the steady curving state: creep forces act (the frame's
/// yaw rate and the wheelsets' spin give them at rest in the track frame) and the wheelsets' spin
/// rates are unknowns too ([`Equilibrium::spin_rates`]).
pub fn static_equilibrium(sys: &mut CoupledSystem, t0: f64) -> Result<Equilibrium, String> {
    let curving = sys.curve.is_some();
    sys.creep_on = curving;
    let mut spin = [0.0; 4];
    let interval = sys.contact_scan_interval;
    // Every evaluation scans (the finite-difference Jacobian needs a stateless contact).
    sys.contact_scan_interval = 1;
    let n_track = sys.track.n_dof();
    let mut q = [0.0; N_DOF];
    let mut q_track = vec![0.0; n_track];
    let mut solved = Solved::at_rest(f64::INFINITY);
    for outer in 0..20 {
        let full: Vec<f64> = q.iter().copied().chain(q_track.iter().copied()).collect();
        let zeros = vec![0.0; full.len()];
        sys.update_rail_motion(t0, &full, &zeros);
        let before = sys.rail_motion;
        solved = if curving && outer == 0 {
            solve_curving(sys, &mut q, &mut spin)?
        } else {
            solve_at(sys, &mut q, curving, &mut spin)?
        };
        match sys.track.static_solution(t0, &sys.rail_loads) {
            None => break,
            Some(new) => {
                let new = new?;
                let full: Vec<f64> = q.iter().copied().chain(new.iter().copied()).collect();
                let zeros = vec![0.0; full.len()];
                q_track = new;
                sys.update_rail_motion(t0, &full, &zeros);
                let mut change: f64 = 0.0;
                // Move the vehicle down with its rails (a rigid translation per wheelset, the mean for
                // the bogies and the car body), so that no wheel starts the next solve off its rail.
                let mut dz = [0.0; 4];
                for w in 0..4 {
                    for s in 0..2 {
                        let (a, b) = (before[w][s], sys.rail_motion[w][s]);
                        change = change.max((a.y - b.y).abs()).max((a.z - b.z).abs());
                        dz[w] += 0.5 * (b.z - a.z);
                    }
                }
                for (w, d) in dz.iter().enumerate() {
                    q[ix(3 + w, dof::Z)] += d;
                }
                if curving {
                    // NOTE (curve): the rails' lateral loads roll and shift them unequally; each
                    // wheelset follows its rails (lateral mean, roll from the height difference).
                    let half = sys.vehicle.rolling_circle_half_spacing;
                    for w in 0..4 {
                        let (a, b) = (before[w], sys.rail_motion[w]);
                        let dzl = b[0].z - a[0].z;
                        let dzr = b[1].z - a[1].z;
                        q[ix(3 + w, dof::ROLL)] += (dzr - dzl) / (2.0 * half);
                        q[ix(3 + w, dof::Y)] += 0.5 * (b[0].y - a[0].y + b[1].y - a[1].y);
                    }
                }
                q[ix(1, dof::Z)] += 0.5 * (dz[0] + dz[1]);
                q[ix(2, dof::Z)] += 0.5 * (dz[2] + dz[3]);
                q[ix(0, dof::Z)] += 0.25 * dz.iter().sum::<f64>();
                // NOTE: a limit-cycle state is a time mean, which moves by ~0.1 µm from one
                // relaxation to the next: there the rails count as settled when they move by
                // less than 1 % of the cycle's amplitude.
                let tolerance = solved
                    .limit_cycle_m
                    .map_or(1e-10, |a| (0.01 * a).max(1e-10));
                if change < tolerance {
                    solved = solve_at(sys, &mut q, curving, &mut spin)?;
                    break;
                }
            }
        }
    }
    sys.creep_on = true;
    sys.contact_scan_interval = interval;
    let mut wheel_loads = [0.0; 8];
    for w in 0..4 {
        for s in 0..2 {
            wheel_loads[2 * w + s] = sys.contacts[w][s].vertical();
        }
    }
    let y = sys.vehicle.relaxed_aux(&q);
    Ok(Equilibrium {
        q: q.iter().copied().chain(q_track).collect(),
        y,
        wheel_loads,
        residual: solved.residual,
        spin_rates: curving.then_some(spin),
        limit_cycle_m: solved.limit_cycle_m,
    })
}

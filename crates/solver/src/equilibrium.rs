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

/// Newton solve of the vehicle with the current rail motion; returns the final residual norm.
fn solve_vehicle(sys: &mut CoupledSystem, q: &mut [f64; N_DOF]) -> Result<f64, String> {
    let idx = unknowns();
    let n = idx.len();
    let mut r = residual(sys, q, &idx);
    for _ in 0..40 {
        let norm = r.amax();
        if norm < 1e-4 {
            return Ok(norm);
        }
        let mut jac = DMatrix::zeros(n, n);
        for (j, &k) in idx.iter().enumerate() {
            let h = 1e-7;
            let save = q[k];
            q[k] = save + h;
            let rp = residual(sys, q, &idx);
            q[k] = save - h;
            let rm = residual(sys, q, &idx);
            q[k] = save;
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
        let base: Vec<f64> = idx.iter().map(|&k| q[k]).collect();
        loop {
            for (j, &k) in idx.iter().enumerate() {
                q[k] = base[j] + alpha * step[j];
            }
            let rn = residual(sys, q, &idx);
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

/// Find the static equilibrium at time `t0` (the track's wheel positions at that time).
pub fn static_equilibrium(sys: &mut CoupledSystem, t0: f64) -> Result<Equilibrium, String> {
    sys.creep_on = false;
    let interval = sys.contact_scan_interval;
    // Every evaluation scans (the finite-difference Jacobian needs a stateless contact).
    sys.contact_scan_interval = 1;
    let n_track = sys.track.n_dof();
    let mut q = [0.0; N_DOF];
    let mut q_track = vec![0.0; n_track];
    let mut residual_norm = f64::INFINITY;
    for _outer in 0..20 {
        let full: Vec<f64> = q.iter().copied().chain(q_track.iter().copied()).collect();
        let zeros = vec![0.0; full.len()];
        sys.update_rail_motion(t0, &full, &zeros);
        let before = sys.rail_motion;
        residual_norm = solve_vehicle(sys, &mut q)?;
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
                q[ix(1, dof::Z)] += 0.5 * (dz[0] + dz[1]);
                q[ix(2, dof::Z)] += 0.5 * (dz[2] + dz[3]);
                q[ix(0, dof::Z)] += 0.25 * dz.iter().sum::<f64>();
                if change < 1e-10 {
                    residual_norm = solve_vehicle(sys, &mut q)?;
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
        residual: residual_norm,
    })
}

//! The steady curving state by dynamic relaxation, where Newton's method stalls: on a tight curve
//! the wheelsets run near their flanges, where the LMA/CHN60 contact point can jump between two
//! competing minima of one zone (README, Limitations), so the static forces are not smooth in the
//! wheelset's lateral position and the Newton step is no descent direction. The vehicle is then
//! run on its (frozen) rails, without wind, with creep, until it settles: each coordinate but the
//! wheelsets' spin gets an artificial mass-proportional damping ζ·v on top of the creep forces'
//! own damping (a relaxation, not a physical damper: it vanishes at rest), the series dampers are
//! taken relaxed. The state it settles to is the steady curving state; its remaining generalized
//! force is reported as the residual.
//!
//! NOTE (limit cycle): on the ballasted track at 200 km/h, a_q = 1 m/s² (R = 1795 m) the outer
//! wheels run in the conformal throat, where the contact point moves about five times as fast as
//! the wheelset; the relaxation does not come to rest there but settles into a small self-excited
//! oscillation (measured: wheelsets ±10–20 µm lateral, ±15 µrad yaw, ≈ 29 Hz), so no
//! snapshot of it is an equilibrium (the bogie's yaw moment swings by ±1.5 kN·m). Over the last
//! [`AVERAGE_S`] of the relaxation the coordinates and the generalized forces are averaged
//! ([`Relaxed`]); where the averaged force balances, the caller may take the mean state as the
//! steady curving state and report the oscillation's amplitude.

use crate::integrator::{Dynamics, Zhai};
use crate::system::CoupledSystem;
use crate::vehicle::{dof, ix, wheelset_body, N_DOF};

/// Simulated time of the relaxation, s.
const RELAX_S: f64 = 3.0;
/// Its time step, s (half the default; the frozen rails leave only the vehicle's limits).
const RELAX_DT_S: f64 = 5e-5;
/// Artificial damping rate ζ, 1/s: a 1 Hz car-body mode decays by e^(−ζ·T/2) ≈ 5·10⁻⁴ in T.
const RELAX_DAMPING: f64 = 5.0;

/// Length of the averaging window at the end of the relaxation, s (about 15 periods of the
/// limit cycle described above).
pub const AVERAGE_S: f64 = 0.5;

/// What the relaxation settled to, over its last [`AVERAGE_S`].
#[derive(Debug, Clone)]
pub struct Relaxed {
    /// Time-mean of the vehicle coordinates.
    pub mean_q: [f64; N_DOF],
    /// Time-mean of the wheelsets' spin-rate perturbations, rad/s.
    pub mean_spin: [f64; 4],
    /// Largest time-mean generalized force of the vehicle (relaxation damping excluded), N or N·m.
    pub mean_residual: f64,
    /// Largest lateral excursion of a wheelset from its mean over the window, m.
    pub amplitude_m: f64,
}

/// The vehicle on frozen rails with relaxation damping.
struct Relaxing<'a> {
    sys: &'a mut CoupledSystem,
}

impl Dynamics for Relaxing<'_> {
    fn n_q(&self) -> usize {
        N_DOF
    }

    fn n_y(&self) -> usize {
        0
    }

    fn eval(&mut self, _t: f64, q: &[f64], v: &[f64], _y: &[f64], a: &mut [f64], _yd: &mut [f64]) {
        let y = self.sys.vehicle.relaxed_aux(q);
        let mut vv = [0.0; N_DOF];
        vv.copy_from_slice(&v[..N_DOF]);
        let mut f = [0.0; N_DOF];
        crate::curve::vehicle_forces(self.sys, q, &vv, &y, &mut f);
        for i in 0..N_DOF {
            a[i] = f[i] * self.sys.vehicle.inv_mass[i] - RELAX_DAMPING * v[i];
        }
        for w in 0..4 {
            let i = ix(wheelset_body(w), dof::PITCH);
            a[i] = f[i] * self.sys.vehicle.inv_mass[i];
        }
    }
}

/// Relax the vehicle from `q` with the wheelsets spinning at `spin` (perturbations, rad/s) on the
/// current rail motion; on return `q` and `spin` hold the settled state (the last one), and the
/// result the averages over the last [`AVERAGE_S`].
pub fn relax(
    sys: &mut CoupledSystem,
    q: &mut [f64; N_DOF],
    spin: &mut [f64; 4],
) -> Result<Relaxed, String> {
    let mut v0 = vec![0.0; N_DOF];
    for (w, s) in spin.iter().enumerate() {
        v0[ix(wheelset_body(w), dof::PITCH)] = *s;
    }
    let zhai = Zhai::new(RELAX_DT_S);
    let mut model = Relaxing { sys };
    let mut st = zhai.start(&mut model, 0.0, q.to_vec(), v0, Vec::new());
    let steps = (RELAX_S / RELAX_DT_S).round() as u64;
    let window = (AVERAGE_S / RELAX_DT_S).round() as u64;
    let mut sum_q = [0.0; N_DOF];
    let mut sum_f = [0.0; N_DOF];
    let mut sum_spin = [0.0; 4];
    let spin_rows: [usize; 4] = std::array::from_fn(|w| ix(wheelset_body(w), dof::PITCH));
    let mut y_range = [[f64::INFINITY, f64::NEG_INFINITY]; 4];
    for k in 0..steps {
        zhai.step(&mut model, &mut st);
        if k >= steps - window {
            let inv_mass = &model.sys.vehicle.inv_mass;
            for i in 0..N_DOF {
                sum_q[i] += st.q[i];
                // The generalized force without the relaxation damping: m·(a + ζ·v); the spin
                // rows carry no relaxation damping: m·a.
                let damping = if spin_rows.contains(&i) {
                    0.0
                } else {
                    RELAX_DAMPING
                };
                sum_f[i] += (st.a[i] + damping * st.v[i]) / inv_mass[i];
            }
            for (s, &i) in sum_spin.iter_mut().zip(&spin_rows) {
                *s += st.v[i];
            }
            for (w, r) in y_range.iter_mut().enumerate() {
                let y = st.q[ix(wheelset_body(w), dof::Y)];
                *r = [r[0].min(y), r[1].max(y)];
            }
        }
    }
    if st.q.iter().chain(&st.v).any(|x| !x.is_finite()) {
        return Err(String::from(
            "the relaxation to the steady curving state diverged",
        ));
    }
    q.copy_from_slice(&st.q);
    for (w, s) in spin.iter_mut().enumerate() {
        *s = st.v[ix(wheelset_body(w), dof::PITCH)];
    }
    let n = window as f64;
    let mut mean_q: [f64; N_DOF] = std::array::from_fn(|i| sum_q[i] / n);
    // The wheelsets' spin angles are no state of the balance (a wheel is round): keep the last.
    for &i in &spin_rows {
        mean_q[i] = st.q[i];
    }
    let mean_spin = sum_spin.map(|s| s / n);
    let mean_residual = sum_f.iter().map(|f| (f / n).abs()).fold(0.0, f64::max);
    let amplitude_m = y_range
        .iter()
        .enumerate()
        .map(|(w, r)| {
            let m = mean_q[ix(wheelset_body(w), dof::Y)];
            (r[1] - m).max(m - r[0])
        })
        .fold(0.0, f64::max);
    Ok(Relaxed {
        mean_q,
        mean_spin,
        mean_residual,
        amplitude_m,
    })
}

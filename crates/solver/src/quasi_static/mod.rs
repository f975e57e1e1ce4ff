//! The quasi-static method of EN 14067-6 for the running-gear wheel unloading: a static balance
//! of the car body and the two bogies on their suspensions under the steady aerodynamic loads, no
//! time integration.
//!
//! # Source and status
//! EN 14067-6 allows a simplified quasi-static "three-mass" model (car body, bogies, wheelsets)
//! beside multibody simulation. Its text was not available to this project: the formulation here
//! follows the generic description written for the project (`reference/en14067_6.md` §3, "derived",
//! structure from textbook knowledge), not the standard's own equations, mass split or load split.
//! Treat the results as this project's implementation of the method, not as the standard's.
//!
//! # Model
//! - **Bodies.** The car body and the two bogie frames, five coordinates each (Y, Z, φ, β, ψ;
//!   SPEC §2: y right, z down), 15 unknowns. The four wheelsets stay centred on rigid rails.
//! - **Suspension.** The very elements of the dynamic model ([`crate::vehicle::Vehicle`], same
//!   model file): secondary air springs (lateral, vertical at their lateral span: the roll
//!   stiffness), anti-roll bar, traction rods, the lateral bump stops with their free gap and
//!   stiffening table; primary springs and rotary-arm nodes between the bogie frames and the
//!   wheelsets. Dampers carry no static force (their strokes are relaxed).
//! - **Second order.** Gravity acts through the displaced centres of mass: each preloaded vertical
//!   spring carries its static load across its lateral deflection (the P-Δ couple of
//!   [`crate::vehicle::element::PDelta`]), so the wheel loads balance Σ m·g·Δy_k of the shifted
//!   masses as well as the wind. The bump stops make the balance nonlinear: it is solved by Newton's
//!   method with a finite-difference Jacobian and a halving line search.
//! - **Loads.** The steady aerodynamic loads of [`Aero::steady_loads`] for the relative wind of
//!   [`relative_wind`] (Eqs. 27–33, the coefficients and the moment transfer to the car body's centre
//!   of mass of the dynamic solver, without the ramp-in of Eq. 26), on the car body; an
//!   uncompensated lateral acceleration a_q as an inertia force m_k·a_q on every body, wheelsets
//!   included, **toward leeward** (the wind blowing from the inside of the curve, EN's worst case;
//!   negative a_q: toward windward; with no wind, toward +y). On a curve (`track.alignment`) the
//!   curve's own a_q = V²/R − g·h/1.5 m at each speed acts as well, toward its outer rail, so that
//!   wind from the inside unloads the inner wheels further (the vertical loads' +1 % from the cant
//!   is left out: see `curve_lateral_acceleration`).
//! - **Split between the running gears.** The car body is one rigid body on two secondary
//!   suspensions, so its statics splits the aerodynamic loads: lateral F_y,1 = F_y/2 + M_z/(2·l_c),
//!   F_y,2 = F_y/2 − M_z/(2·l_c); vertical (down) F_z,1 = F_z/2 − M_y/(2·l_c), F_z,2 = F_z/2 + M_y/(2·l_c),
//!   with l_c the half bogie spacing, bogie 1 leading, M_z positive nose toward +y and M_y positive
//!   nose up (solver frame). The roll moment is shared in proportion to the running gears' roll
//!   stiffness, which a single car-body roll angle settles (not a fixed half each). The air springs'
//!   longitudinal stiffness and the traction rods take a small part of M_z and M_y as couples (the
//!   lateral rule holds within 1 % of F_y, tested; [`QuasiStatic::rail_lateral_force_n`] is the
//!   split found).
//! - **Wheel loads.** From each wheelset's balance: the suspension, gravity and a_q loads on it are
//!   reacted at the two contact points, at rail level and ±b from the track centre (b: half the
//!   distance of the nominal rolling circles): Q_L + Q_R = F_Z, Q_L − Q_R = −(M_X + h_w·F_Y)/b,
//!   h_w the wheelset's centre height. EN's Q is the vertical wheel force (the paper's P).
//! - **Criterion.** Per running gear i (bogie 1 = leading): ΔQ/Q0 = 1 − (Q_w1 + Q_w2)/(2·Q0) over its
//!   two windward wheels, Q0 the static wheel load (the same balance without wind and a_q). EN's
//!   limit is 0.9. Above 1 the windward wheels would pull on the rails: the balance does not model
//!   wheel lift.
//!
//! # What it neglects
//! Dynamics of every kind (the roll overshoot of a gust, damping, the wheel–rail contact's creep
//! and its lateral play: the wheelsets' lateral shift of a few millimetres, the contact points'
//! travel across the profiles), the track's flexibility, the car body's torsion, filters.

use serde::Serialize;

use crate::aero::{relative_wind, Aero, BodyLoads};
use crate::error::{Checker, InputError};
use crate::model::{Alignment, CurveDirection, Model};
use crate::roots::Illinois;
use crate::scenario::Scenario;
use crate::vehicle::element::Law;
use crate::vehicle::{dof, ix, wheelset_body, Vehicle, N_DOF};

/// Unknowns: car body and the two bogie frames, five coordinates each (indices 0..15).
const N: usize = 15;

/// Allowed uncompensated lateral accelerations a_q, m/s² (`[min, max]`, inclusive).
pub const A_Q_RANGE_MS2: (f64, f64) = (-3.0, 3.0);
/// Allowed unloading limits for [`quasi_static_critical_wind`] (EN 14067-6: 0.9).
pub const UNLOADING_LIMIT_RANGE: (f64, f64) = (0.05, 1.0);
/// Allowed upper ends of the wind-speed search, m/s.
pub const U_MAX_RANGE_MS: (f64, f64) = (1.0, 100.0);
/// Step of the scan that brackets the smallest critical wind, m/s.
const SCAN_STEP_MS: f64 = 1.0;
/// Width of the final bracket of the critical wind, m/s.
const WIND_TOLERANCE_MS: f64 = 1e-4;

/// The side of the vehicle the wind blows from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Left (−y): attack angles in (0°, 180°), and by convention no wind or a wind along the track.
    Left,
    /// Right (+y): attack angles in (180°, 360°).
    Right,
}

/// The quasi-static balance at one operating point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuasiStatic {
    /// EN running-gear unloading ΔQ/Q0 = 1 − (Q_w1 + Q_w2)/(2·Q0) of the windward wheels, per
    /// running gear (bogie 1 leading, bogie 2).
    pub unloading: [f64; 2],
    /// The windward side.
    pub windward: Side,
    /// Vertical loads Q of the windward wheels, `[running gear][wheelset of the gear, front first]`, N.
    pub windward_wheel_loads_n: [[f64; 2]; 2],
    /// Vertical loads of all wheels, order w1L, w1R, …, w4R, N.
    pub wheel_loads_n: [f64; 8],
    /// Static wheel load Q0 of each running gear's windward wheels (no wind, no a_q), N.
    pub static_wheel_load_n: [f64; 2],
    /// Lateral force each running gear passes to the rails (the split of F_y, plus a_q), N.
    pub rail_lateral_force_n: [f64; 2],
    /// Car body roll, rad (positive: toward +y, the right).
    pub carbody_roll_rad: f64,
    /// Lateral shift of the car body's centre of mass, m (positive: toward +y).
    pub carbody_lateral_m: f64,
    /// Roll of the bogie frames, rad.
    pub bogie_roll_rad: [f64; 2],
    /// Lateral shift of the bogie frames' centres of mass, m.
    pub bogie_lateral_m: [f64; 2],
    /// Deflection of each bogie's lateral bump stop (car body relative to bogie at the stop), m.
    pub bump_stop_deflection_m: [f64; 2],
    /// Whether the deflection is beyond the bump stop's free gap.
    pub bump_stop_engaged: [bool; 2],
    /// The steady aerodynamic loads about the car body's centre of mass (solver frame).
    pub aero_fy_n: f64,
    /// Vertical aerodynamic force (down positive), N.
    pub aero_fz_n: f64,
    /// Aerodynamic roll moment about the car body's centre of mass, N·m.
    pub aero_mx_nm: f64,
    /// Aerodynamic pitch moment, N·m (positive nose up).
    pub aero_my_nm: f64,
    /// Aerodynamic yaw moment, N·m (positive nose toward +y).
    pub aero_mz_nm: f64,
    /// Newton iterations taken.
    pub iterations: u32,
}

impl QuasiStatic {
    /// The larger running-gear unloading and the running gear (1 or 2) that has it.
    pub fn max_unloading(&self) -> (f64, usize) {
        if self.unloading[1] > self.unloading[0] {
            (self.unloading[1], 2)
        } else {
            (self.unloading[0], 1)
        }
    }
}

/// The quasi-static balance of `model` at vehicle speed `vehicle_speed_kmh`, natural wind
/// `wind_ms` (m/s) at attack angle `attack_angle_deg` (Eqs. 32–33) and uncompensated lateral
/// acceleration `a_q_ms2` (toward leeward; 0 on tangent track). See the module docs.
pub fn quasi_static(
    model: &Model,
    vehicle_speed_kmh: f64,
    wind_ms: f64,
    attack_angle_deg: f64,
    a_q_ms2: f64,
) -> Result<QuasiStatic, InputError> {
    check_point(vehicle_speed_kmh, attack_angle_deg, a_q_ms2, |c| {
        let (lo, hi) = Scenario::WIND_SPEED_RANGE_MS;
        c.range("wind_speed_ms", wind_ms, lo, hi);
    })?;
    Balance::new(model).solve(vehicle_speed_kmh, wind_ms, attack_angle_deg, a_q_ms2)
}

/// The wind speed, m/s, at which the larger running-gear unloading ΔQ/Q0 first reaches `limit`
/// (EN 14067-6: 0.9), for one vehicle speed, attack angle and a_q: a scan in 1 m/s steps from
/// 0 finds the first bracket, the Illinois method ([`crate::roots::Illinois`]) narrows it to
/// 10⁻⁴ m/s. `Some(0.0)` when the limit is reached without wind (a large a_q); `None` when it is not
/// reached at or below `u_max_ms`.
pub fn quasi_static_critical_wind(
    model: &Model,
    vehicle_speed_kmh: f64,
    attack_angle_deg: f64,
    a_q_ms2: f64,
    limit: f64,
    u_max_ms: f64,
) -> Result<Option<f64>, InputError> {
    check_point(vehicle_speed_kmh, attack_angle_deg, a_q_ms2, |c| {
        let (lo, hi) = UNLOADING_LIMIT_RANGE;
        c.range("limit", limit, lo, hi);
        let (lo, hi) = U_MAX_RANGE_MS;
        c.range("u_max_ms", u_max_ms, lo, hi);
    })?;
    let balance = Balance::new(model);
    let excess = |u: f64| -> Result<f64, InputError> {
        let r = balance.solve(vehicle_speed_kmh, u, attack_angle_deg, a_q_ms2)?;
        Ok(r.max_unloading().0 - limit)
    };
    let mut lo = 0.0;
    let mut f_lo = excess(lo)?;
    if f_lo >= 0.0 {
        return Ok(Some(0.0));
    }
    loop {
        let hi = (lo + SCAN_STEP_MS).min(u_max_ms);
        let f_hi = excess(hi)?;
        if f_hi >= 0.0 {
            let mut br = Illinois::new(lo, f_lo, hi, f_hi);
            for _ in 0..100 {
                if br.width() <= WIND_TOLERANCE_MS {
                    break;
                }
                let s = br.secant();
                let mid = 0.5 * (br.lo() + br.hi());
                let x = if s.is_finite() && s > br.lo() && s < br.hi() {
                    s
                } else {
                    mid
                };
                let fx = excess(x)?;
                if fx == 0.0 {
                    return Ok(Some(x));
                }
                br.update(x, fx);
            }
            return Ok(Some(br.hi()));
        }
        if hi >= u_max_ms {
            return Ok(None);
        }
        (lo, f_lo) = (hi, f_hi);
    }
}

/// Validate the inputs common to both calls, naming the key and the allowed range.
fn check_point(
    vehicle_speed_kmh: f64,
    attack_angle_deg: f64,
    a_q_ms2: f64,
    more: impl FnOnce(&mut Checker),
) -> Result<(), InputError> {
    let mut c = Checker::new();
    let (lo, hi) = Scenario::VEHICLE_SPEED_RANGE_KMH;
    c.range("vehicle_speed_kmh", vehicle_speed_kmh, lo, hi);
    let (lo, hi) = Scenario::ATTACK_ANGLE_RANGE_DEG;
    c.range("attack_angle_deg", attack_angle_deg, lo, hi);
    let (lo, hi) = A_Q_RANGE_MS2;
    c.range("a_q_ms2", a_q_ms2, lo, hi);
    more(&mut c);
    c.finish()
}

/// The static model of one vehicle: its suspension elements and its aerodynamics.
struct Balance {
    vehicle: Vehicle,
    /// The track's alignment (`track.alignment`): on a curve its a_q acts too.
    alignment: Alignment,
    aero: Aero,
    /// Half distance of the contact points (nominal rolling circles), m.
    b: f64,
    /// Bump stops: element index and free gap, bogie 1 then 2.
    bump_stops: Vec<(usize, f64)>,
}

impl Balance {
    fn new(model: &Model) -> Balance {
        let p = &model.vehicle;
        let vehicle = Vehicle::new(p);
        let bump_stops = vehicle
            .elements
            .iter()
            .enumerate()
            .filter_map(|(i, e)| match &e.law {
                Law::BumpStop(s) => Some((i, s.free_gap())),
                _ => None,
            })
            .collect();
        Balance {
            alignment: model.track.alignment.clone(),
            aero: Aero::new(&model.aero, p.carbody.cog_height_m, p.layout.car_length_m),
            b: vehicle.rolling_circle_half_spacing,
            vehicle,
            bump_stops,
        }
    }

    /// Generalised forces (suspension, gravity and the external loads `ext`) at car body and bogie
    /// coordinates `x`, wheelsets at rest on the rails.
    fn forces(&self, x: &[f64; N], ext: &[f64; N_DOF]) -> [f64; N_DOF] {
        let mut q = [0.0; N_DOF];
        q[..N].copy_from_slice(x);
        let y = self.vehicle.relaxed_aux(&q);
        let mut ydot = vec![0.0; self.vehicle.n_aux];
        let mut f = [0.0; N_DOF];
        self.vehicle
            .forces(&q, &[0.0; N_DOF], &y, &mut f, &mut ydot);
        for (fi, e) in f.iter_mut().zip(ext) {
            *fi += e;
        }
        f
    }

    fn residual(&self, x: &[f64; N], ext: &[f64; N_DOF]) -> nalgebra::SVector<f64, N> {
        let f = self.forces(x, ext);
        nalgebra::SVector::<f64, N>::from_fn(|i, _| f[i])
    }

    /// Newton's method on the 15 unknowns; returns the solution and the iterations taken.
    fn equilibrium(&self, ext: &[f64; N_DOF]) -> Result<([f64; N], u32), InputError> {
        let mut x = [0.0; N];
        let mut r = self.residual(&x, ext);
        // NOTE: forces are of the order of the vehicle's weight; 10⁻⁹ of a wheel load is far below
        // any effect on the unloading (the loads are printed to 10⁻⁵ of Q0).
        let tol = 1e-9 * self.vehicle.weight_share();
        for it in 0..60 {
            let norm = r.amax();
            if norm <= tol {
                return Ok((x, it));
            }
            let mut jac = nalgebra::SMatrix::<f64, N, N>::zeros();
            for j in 0..N {
                let h = 1e-7;
                let mut xp = x;
                xp[j] += h;
                let mut xm = x;
                xm[j] -= h;
                let col = (self.residual(&xp, ext) - self.residual(&xm, ext)) / (2.0 * h);
                jac.set_column(j, &col);
            }
            let step = jac.lu().solve(&(-r)).ok_or_else(|| {
                InputError::new(
                    "vehicle",
                    "the suspension has no static stiffness in some direction (singular \
                     quasi-static balance); check the stiffnesses against `xwind model show`",
                )
            })?;
            let mut alpha = 1.0;
            loop {
                let mut xn = x;
                for (k, s) in xn.iter_mut().zip(step.iter()) {
                    *k += alpha * s;
                }
                let rn = self.residual(&xn, ext);
                if rn.amax() < norm || alpha < 1e-6 {
                    x = xn;
                    r = rn;
                    break;
                }
                alpha *= 0.5;
            }
        }
        if r.amax() <= 1e-6 * self.vehicle.weight_share() && r.iter().all(|v| v.is_finite()) {
            return Ok((x, 60));
        }
        Err(InputError::new(
            "vehicle",
            format!(
                "the quasi-static balance did not converge (residual {:.3e} N); a stiffness or \
                 bump-stop table far outside its usual range?",
                r.amax()
            ),
        ))
    }

    /// Wheel loads (w1L, w1R, …, w4R) for car body and bogie coordinates `x` and the lateral
    /// acceleration `a_lat` (m/s², +y), with the lateral force each wheelset passes to the rails.
    fn wheel_loads(&self, x: &[f64; N], a_lat: f64) -> ([f64; 8], [f64; 4]) {
        let f = self.forces(x, &[0.0; N_DOF]);
        let mut loads = [0.0; 8];
        let mut lateral = [0.0; 4];
        for w in 0..4 {
            let wb = wheelset_body(w);
            let body = &self.vehicle.bodies[wb];
            let fy = f[ix(wb, dof::Y)] + body.mass * a_lat;
            let fz = f[ix(wb, dof::Z)];
            let mx = f[ix(wb, dof::ROLL)];
            // NOTE: contact forces at (0, ∓b, h_w) from the centre (z down): roll balance
            // M_X + b·(Q_L − Q_R) + h_w·F_Y = 0, vertical Q_L + Q_R = F_Z.
            let h_w = -body.z;
            let d = (mx + h_w * fy) / self.b;
            loads[2 * w] = 0.5 * (fz - d);
            loads[2 * w + 1] = 0.5 * (fz + d);
            lateral[w] = fy;
        }
        (loads, lateral)
    }

    /// On a curve (`track.alignment`), its uncompensated lateral acceleration at `v_kmh` in the
    /// track frame (+y right): toward the outer rail, a_q = V²/R − g·h/1.5 m. 0 on tangent track.
    ///
    /// NOTE: the balance is set up in the track plane. The cant also turns a little of the
    /// centripetal acceleration into the normal direction: g·cos θ + (V²/R)·sin θ instead of g,
    /// +1.0 % at h = 110 mm and a_q = 1 m/s². That change of the vertical loads is left out here;
    /// the dynamic model has it.
    fn curve_lateral_acceleration(&self, v_kmh: f64) -> Result<f64, InputError> {
        let Alignment::Curve(spec) = &self.alignment else {
            return Ok(0.0);
        };
        let v = v_kmh / 3.6;
        let g = spec.resolve(v)?;
        let a_q = g.a_q(v);
        Ok(match g.direction {
            CurveDirection::Left => a_q,
            CurveDirection::Right => -a_q,
        })
    }

    fn solve(
        &self,
        v_kmh: f64,
        u: f64,
        alpha_deg: f64,
        a_q: f64,
    ) -> Result<QuasiStatic, InputError> {
        let s = alpha_deg.to_radians().sin();
        let windward = if u > 0.0 && s < -1e-12 {
            Side::Right
        } else {
            Side::Left
        };
        let a_lat = match windward {
            Side::Left => a_q,
            Side::Right => -a_q,
        } + self.curve_lateral_acceleration(v_kmh)?;
        let wind = relative_wind(v_kmh / 3.6, u, alpha_deg.to_radians());
        let l: BodyLoads = self.aero.steady_loads(wind);
        let mut ext = [0.0; N_DOF];
        ext[ix(0, dof::Y)] = l.fy;
        ext[ix(0, dof::Z)] = l.fz;
        ext[ix(0, dof::ROLL)] = l.mx;
        ext[ix(0, dof::PITCH)] = l.my;
        ext[ix(0, dof::YAW)] = l.mz;
        for b in 0..3 {
            ext[ix(b, dof::Y)] += self.vehicle.bodies[b].mass * a_lat;
        }
        let (x, iterations) = self.equilibrium(&ext)?;
        let (loads, lateral) = self.wheel_loads(&x, a_lat);
        let (static_loads, _) = self.wheel_loads(&[0.0; N], 0.0);
        let side = match windward {
            Side::Left => 0,
            Side::Right => 1,
        };
        let mut unloading = [0.0; 2];
        let mut windward_loads = [[0.0; 2]; 2];
        let mut q0 = [0.0; 2];
        for g in 0..2 {
            let (wa, wb) = (2 * g, 2 * g + 1);
            windward_loads[g] = [loads[2 * wa + side], loads[2 * wb + side]];
            q0[g] = 0.5 * (static_loads[2 * wa + side] + static_loads[2 * wb + side]);
            unloading[g] = 1.0 - (windward_loads[g][0] + windward_loads[g][1]) / (2.0 * q0[g]);
        }
        let mut q = [0.0; N_DOF];
        q[..N].copy_from_slice(&x);
        let mut deflection = [0.0; 2];
        let mut engaged = [false; 2];
        for (k, &(i, gap)) in self.bump_stops.iter().take(2).enumerate() {
            deflection[k] = self.vehicle.elements[i].row.dot(&q);
            engaged[k] = deflection[k].abs() > gap;
        }
        let result = QuasiStatic {
            unloading,
            windward,
            windward_wheel_loads_n: windward_loads,
            wheel_loads_n: loads,
            static_wheel_load_n: q0,
            rail_lateral_force_n: [lateral[0] + lateral[1], lateral[2] + lateral[3]],
            carbody_roll_rad: x[ix(0, dof::ROLL)],
            carbody_lateral_m: x[ix(0, dof::Y)],
            bogie_roll_rad: [x[ix(1, dof::ROLL)], x[ix(2, dof::ROLL)]],
            bogie_lateral_m: [x[ix(1, dof::Y)], x[ix(2, dof::Y)]],
            bump_stop_deflection_m: deflection,
            bump_stop_engaged: engaged,
            aero_fy_n: l.fy,
            aero_fz_n: l.fz,
            aero_mx_nm: l.mx,
            aero_my_nm: l.my,
            aero_mz_nm: l.mz,
            iterations,
        };
        if result.unloading.iter().all(|v| v.is_finite()) {
            Ok(result)
        } else {
            Err(InputError::new(
                "vehicle",
                "the quasi-static balance gave no finite wheel load; check the model's masses \
                 and stiffnesses against `xwind model show`",
            ))
        }
    }
}

#[cfg(test)]
mod tests;

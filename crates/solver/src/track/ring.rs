//! The flexible ballasted track as periodic track sections ("rings") travelling with the vehicle
//! (paper §2.2 and the tracking window of §2.4; SPEC §3.2).
//!
//! # Model
//! Per rail: rail → fastener (pad) → sleeper → ballast bodies → subgrade.
//! - **Window.** One ring of N uniformly spaced sleepers (spacing s, length L = N·s) under each
//!   bogie: wheelsets 0, 1 run on ring 0, wheelsets 2, 3 on ring 1. The beams are Lagrangian and
//!   the wheels move round the ring: x_i(t) = x_i0 + V·t (mod L). The leading wheelset of each ring
//!   starts `start_offset_per_spacing`·s past sleeper 0; the trailing one is the bogie wheelbase
//!   behind it. Sleeper j sits at x_j = j·s.
//! - **Rails** (Eqs. 16–18): Timoshenko beams in vertical and lateral bending and Saint-Venant
//!   torsion, by modal superposition in the ring harmonics 1, cos κx, sin κx, κ = 2πk/L,
//!   k = 0..K, K = round(`mode_cutoff_per_nyquist`·N/2). Bending keeps only the bending branch of
//!   the Timoshenko dispersion ([`super::timoshenko`]); k = 0 is the rigid translation (and the
//!   rigid twist in torsion). The rail reference point is the torsion (shear) centre.
//! - **Fasteners**: vertical stiffness/damping split equally between two reaction points at
//!   ±`foot_reaction_half_width_m` at the rail foot (`foot_below_torsion_centre_m` below the torsion
//!   centre) — the rail's roll restraint — and a lateral spring/damper at the foot, which couples
//!   lateral bending and torsion.
//! - **Sleepers** (Eqs. 19–21): rigid, lateral Y, vertical Z, roll Φ. Rail seats at ±d_r (the rail
//!   centrelines) on the sleeper top (`half_height_m` above its centre); ballast-shoulder lateral
//!   spring/damper at the sleeper bottom; vertical spring/damper to the two ballast bodies at
//!   ±`ballast_half_distance_m`.
//! - **Ballast** (Eqs. 22–23): two bodies per sleeper, vertical only, shear spring/damper to the
//!   front and rear neighbours on the same side and to the opposite body (F_zLR), subgrade
//!   spring/damper to the ground.
//! - **Wheel loads** act at the moving wheel points on the rail of the wheel's side of its ring;
//!   the rail motion under each wheel is returned at the rail torsion centre.
//!
//! # How it is computed
//! A uniformly spaced ring is invariant under a shift by one sleeper, so the real DFT over the
//! sleeper index block-diagonalises it. Sleeper and ballast coordinates are stored as their
//! orthonormal real-DFT amplitudes ("slots": m = 0, cos m, sin m, …, N/2): masses stay diagonal,
//! the neighbour shear becomes 2(1 − cos 2πm/N)·k, and rail harmonic k couples only to slot
//! m = k mod N (sin terms of the aliases N − m with a minus sign). The step therefore needs no
//! transform: the rail displacement at the seats in a slot is a sum of one or two modal
//! coordinates (stored so that this map is a few contiguous runs), the support forces are
//! evaluated for all slots at once with the local element formulas of a physical sleeper, and only
//! the moving wheel points need sums over all harmonics (a cos/sin recurrence from the
//! fundamental). No allocation happens in [`BallastedTrack::rail_motion`] or
//! [`BallastedTrack::accelerations`]. A plain physical-domain evaluation (sleepers in physical
//! space, direct mode-shape sums) is kept as a test oracle. The static solution is a direct solve
//! block by block (one block per slot with its rail harmonics).
//!
//! # Harmonics beyond the sleeper Nyquist wavelength (quasi-static band)
//! The static deflection under a point load on a discretely supported Timoshenko beam converges
//! slowly in the harmonics (the shear flexibility falls off only as 1/κ², torsion likewise): with
//! the harmonics up to the sleeper Nyquist wavelength 2s (`mode_cutoff_per_nyquist` = 1) the
//! vertical deflection under a wheel at mid-span is 4 % short of the exact one, with 2 it is 1.5 %
//! short (see `tests/track.rs`). The shorter wavelengths vibrate faster than the explicit
//! integrator can follow, so harmonics whose free frequency exceeds ω_lim — the highest free-rail
//! frequency at the sleeper Nyquist wavenumber π/s over the three branches — keep their exact
//! stiffness but get their generalised mass raised to K_k/ω_lim² (mass scaling): their static
//! flexibility is exact, their dynamics above ω_lim is not represented, and the explicit stability
//! limit does not depend on the cutoff. With `mode_cutoff_per_nyquist` ≤ 1 no harmonic is scaled.
//! The flexibility still missing at a wheel point (harmonics beyond K and the dropped shear branch)
//! is reported by [`BallastedTrack::residual_compliance`] (the track does not add it itself: it
//! would sit in series with the contact spring).
//!
//! # Conditioning for the explicit integrator
//! The rail's polar inertia is small, and the fastener damping acts on it through the lateral pad
//! at the foot and the vertical reaction points; near the Nyquist wavelength the resulting damping
//! rate λ (≈ 9000 1/s with the default data) is more than Zhai's method carries at Δt = 1e-4 s
//! (stable for (ωΔt)²/4 + λΔt < 1). In each block whose effective frequency λ + √(λ² + ω²)
//! exceeds 2·ω_lim, the generalised masses of the block's highest rail harmonics (torsion first)
//! are raised by the least common factor that brings it to 2·ω_lim. With the defaults this is one
//! harmonic (torsion at the Nyquist wavelength, inertia × 2.5); with `mode_cutoff_per_nyquist` = 2
//! also the harmonics beyond the Nyquist one (× 2.5–5). [`TrackInfo::conditioned_modes`] counts
//! them; [`BallastedTrack::max_angular_frequency`] is the resulting effective frequency.
//!
//! # Assumptions and limits
//! - Bending branch only (shear branch, ≥ ~5 kHz, dropped); no rail material damping; Saint-Venant
//!   torsion (no warping stiffness), as Eq. 18.
//! - Periodic window: the track under each bogie repeats every L; the periodic images of a bogie's
//!   wheels are L − 2·l_b away (checked ≥ 2·l_b). Both rings start with the same sleeper phase.
//! - Track self-weight is the reference state (not modelled): deflections are due to wheel loads.
//! - Small displacements and rotations; linear springs and dampers.
//! - The rail motion under a wheel is given with the material (Lagrangian) velocity of the rail
//!   section, Σ q̇_k·φ_k(x_w), without the convective term V·∂u/∂x, and without the rail slope.

use nalgebra::{DMatrix, DVector};

use super::timoshenko::{TimoshenkoSection, TorsionSection};
use super::{PerWheel, RailLoad, RailMotion};
use crate::error::InputError;
use crate::model::track::TrackParams;

/// Rail directions in each rail's coordinate block: vertical bending z, lateral bending y, torsion.
const DIR_Z: usize = 0;
const DIR_Y: usize = 1;
const DIR_ROLL: usize = 2;
/// Rails × directions: index `side * 3 + dir`.
const RAIL_BLOCKS: usize = 6;
/// Sleeper-slot coordinates: lateral Y, vertical Z, roll Φ, left ballast, right ballast.
const SLOT_DOF: usize = 5;
const S_Y: usize = 0;
const S_Z: usize = 1;
const S_ROLL: usize = 2;
const S_BL: usize = 3;
const S_BR: usize = 4;
/// Cap of every block's Zhai-effective frequency λ + √(λ² + ω²), as a multiple of ω_lim (the
/// free-rail frequency at the sleeper Nyquist wavenumber); see the module docs.
const EFFECTIVE_OMEGA_CAP_PER_LIMIT: f64 = 2.0;

/// Sizes of the track model, for reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackInfo {
    /// Sleepers per ring (N).
    pub sleepers_per_ring: usize,
    /// Sleeper spacing s, m.
    pub sleeper_spacing_m: f64,
    /// Ring length L = N·s, m.
    pub ring_length_m: f64,
    /// Highest rail harmonic K (modes per rail and direction: 2K + 1).
    pub harmonics: usize,
    /// Harmonics (per direction) in the quasi-static band, with raised generalised mass.
    pub quasi_static_harmonics: [usize; 3],
    /// Rail modes per direction (z, y, roll) whose generalised mass was raised so that the explicit
    /// integrator carries their damping (see [`BallastedTrack::max_angular_frequency`]).
    pub conditioned_modes: [usize; 3],
    /// ω_lim: highest free-rail angular frequency at the sleeper Nyquist wavenumber, rad/s.
    pub mass_scaling_omega: f64,
    /// Coordinates per ring.
    pub dof_per_ring: usize,
    /// Coordinates of the whole track (two rings).
    pub dof: usize,
}

/// One rail harmonic's coupling to a sleeper slot: rail displacement at the seats in slot `slot`
/// = Σ g·q_mode.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Coupling {
    mode: usize,
    slot: usize,
    g: f64,
}

/// Where each rail harmonic sits in a rail coordinate block, and how it couples to the sleeper
/// slots.
///
/// NOTE: at the sleepers x_j = j·s, cos(2πk·j/N) = √(N/2)·c_m(j) with m = k mod N (or N minus
/// that), and sin picks s_m with the sign of the alias; at m = 0 and m = N/2 the cos vector is √N
/// times the unit vector and the sin vector vanishes (those sin harmonics do not touch the
/// sleepers). The modes are stored in "bands": band b holds, in slot order, the b-th harmonic
/// that reaches each slot (band 0: k ≤ N/2, band 1: the aliases N/2 < k ≤ N, …), so that the
/// rail-to-slot map is a few contiguous runs (vectorisable) instead of a scatter list. Harmonics
/// that reach no sleeper come last.
#[derive(Debug, Clone, PartialEq)]
struct ModeLayout {
    /// Position of cos k (k = 0: the constant) and of sin k (unused for k = 0).
    pos_cos: Vec<usize>,
    pos_sin: Vec<usize>,
    /// Harmonic number and sin flag of each position.
    mode_k: Vec<usize>,
    mode_sin: Vec<bool>,
    /// Coupling coefficient of each position to its slot (0 if none).
    g: Vec<f64>,
    /// Contiguous runs (first slot, first position, length).
    runs: Vec<(usize, usize, usize)>,
    /// All couplings, by position.
    couplings: Vec<Coupling>,
}

/// A rail mode before layout: harmonic k, sin (else cos), and its slot and coefficient if any.
type ModeSpec = (usize, bool, Option<(usize, f64)>);

impl ModeLayout {
    fn new(n: usize, k_max: usize) -> Self {
        let half = (n as f64 / 2.0).sqrt();
        let full = (n as f64).sqrt();
        // (harmonic, is_sin, slot and coefficient if any) in increasing k.
        let mut modes: Vec<ModeSpec> = vec![(0, false, Some((0, full)))];
        for k in 1..=k_max {
            let kk = k % n;
            let (c, s) = if kk == 0 {
                (Some((0, full)), None)
            } else if 2 * kk == n {
                (Some((n - 1, full)), None)
            } else if 2 * kk < n {
                (Some((2 * kk - 1, half)), Some((2 * kk, half)))
            } else {
                let m = n - kk;
                (Some((2 * m - 1, half)), Some((2 * m, -half)))
            };
            modes.push((k, false, c));
            modes.push((k, true, s));
        }
        // Bands: the b-th harmonic to reach a slot goes to band b.
        let mut count = vec![0usize; n];
        let mut bands: Vec<Vec<(usize, usize)>> = Vec::new(); // (slot, index into modes)
        for (i, m) in modes.iter().enumerate() {
            if let Some((slot, _)) = m.2 {
                let b = count[slot];
                count[slot] += 1;
                if bands.len() <= b {
                    bands.push(Vec::new());
                }
                bands[b].push((slot, i));
            }
        }
        let nb = modes.len();
        let mut position = vec![usize::MAX; nb];
        let mut runs = Vec::new();
        let mut next = 0;
        for mut band in bands {
            band.sort_unstable();
            let mut start = 0;
            for i in 0..band.len() {
                position[band[i].1] = next + i - start;
                let end_of_run = i + 1 == band.len() || band[i + 1].0 != band[i].0 + 1;
                if end_of_run {
                    runs.push((band[start].0, next, i + 1 - start));
                    next += i + 1 - start;
                    start = i + 1;
                }
            }
        }
        for p in position.iter_mut().filter(|p| **p == usize::MAX) {
            *p = next;
            next += 1;
        }
        let mut layout = ModeLayout {
            pos_cos: vec![0; k_max + 1],
            pos_sin: vec![0; k_max + 1],
            mode_k: vec![0; nb],
            mode_sin: vec![false; nb],
            g: vec![0.0; nb],
            runs,
            couplings: Vec::new(),
        };
        for (i, &(k, is_sin, c)) in modes.iter().enumerate() {
            let p = position[i];
            if is_sin {
                layout.pos_sin[k] = p;
            } else {
                layout.pos_cos[k] = p;
            }
            layout.mode_k[p] = k;
            layout.mode_sin[p] = is_sin;
            if let Some((slot, g)) = c {
                layout.g[p] = g;
                layout.couplings.push(Coupling { mode: p, slot, g });
            }
        }
        layout.couplings.sort_by_key(|c| (c.slot, c.mode));
        layout
    }

    /// Value of the mode at position `p` at ring coordinate x (direct evaluation).
    #[cfg(test)]
    fn shape(&self, p: usize, x: f64, length: f64) -> f64 {
        let th = 2.0 * std::f64::consts::PI * self.mode_k[p] as f64 * x / length;
        if self.mode_sin[p] {
            th.sin()
        } else {
            th.cos()
        }
    }
}

/// Spring, damper, mass and geometry constants of the supports (one rail seat / one sleeper).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Supports {
    /// Fastener vertical stiffness and damping per seat, and their roll equivalents kv·b², cv·b².
    kv: f64,
    cv: f64,
    kv_b2: f64,
    cv_b2: f64,
    /// Fastener lateral stiffness and damping.
    kh: f64,
    ch: f64,
    /// Half lateral distance of the fastener reaction points (b) and their depth below the torsion
    /// centre (a).
    foot_b: f64,
    foot_a: f64,
    /// Rail centreline half distance d_r, sleeper half height b_s, ballast half distance d_b.
    dr: f64,
    hs: f64,
    db: f64,
    /// Ballast shoulder (lateral, at the sleeper bottom).
    ksh: f64,
    csh: f64,
    /// Sleeper–ballast vertical.
    kb: f64,
    cb: f64,
    /// Ballast shear (neighbours and opposite body).
    kw: f64,
    cw: f64,
    /// Subgrade.
    kf: f64,
    cf: f64,
    /// Sleeper mass, roll inertia, ballast body mass.
    ms: f64,
    is: f64,
    mb: f64,
}

impl Supports {
    /// Forces of the supports at one physical sleeper, written point by point (two vertical
    /// reaction points per seat): the test oracle's independent version of the slot loop in
    /// `internal_forces`.
    ///
    /// `rq`, `rv`: rail displacement and rate at the seat, `[side * 3 + dir]`;
    /// `sq`, `sv`: sleeper/ballast coordinates `[Y, Z, Φ, Z_bL, Z_bR]` and rates; `lambda`: the
    /// neighbour-shear factor of the slot, 2(1 − cos 2πm/N) (0 for a physical sleeper, whose
    /// neighbour shear the caller adds).
    /// Out: `fr` forces on the rails `[side * 3 + dir]` (Fz, Fy, Mx at the torsion centre) and `fs`
    /// generalised forces on the sleeper/ballast coordinates.
    #[cfg(test)]
    fn forces(
        &self,
        rq: &[f64; 6],
        rv: &[f64; 6],
        sq: &[f64; 5],
        sv: &[f64; 5],
        lambda: f64,
        fr: &mut [f64; 6],
        fs: &mut [f64; 5],
    ) {
        let (b, a, hs, db) = (self.foot_b, self.foot_a, self.hs, self.db);
        *fr = [0.0; 6];
        *fs = [0.0; 5];
        for side in 0..2 {
            let sg = if side == 0 { -1.0 } else { 1.0 };
            let o = side * 3;
            let (zr, yr, pr) = (rq[o + DIR_Z], rq[o + DIR_Y], rq[o + DIR_ROLL]);
            let (vzr, vyr, vpr) = (rv[o + DIR_Z], rv[o + DIR_Y], rv[o + DIR_ROLL]);
            // NOTE: small-angle kinematics: a point at (0, ry, rz) from a section reference with
            // motion (y, z, φ) moves by (y − φ·rz, z + φ·ry); a force (Fy, Fz) there gives the
            // moment ry·Fz − rz·Fy.
            // Vertical pad: two reaction points at the rail foot, rail offsets (±b, a), sleeper
            // offsets (σ·d_r ± b, −b_s); compression δ = rail point − sleeper point (down +).
            for pm in [-1.0, 1.0] {
                let ry_r = pm * b;
                let ry_s = sg * self.dr + pm * b;
                let d = zr + pr * ry_r - (sq[S_Z] + sq[S_ROLL] * ry_s);
                let dd = vzr + vpr * ry_r - (sv[S_Z] + sv[S_ROLL] * ry_s);
                let f = 0.5 * (self.kv * d + self.cv * dd);
                fr[o + DIR_Z] -= f;
                fr[o + DIR_ROLL] -= ry_r * f;
                fs[S_Z] += f;
                fs[S_ROLL] += ry_s * f;
            }
            // Lateral pad: rail foot (0, a) against the seat on the sleeper top (σ·d_r, −b_s).
            let d = yr - a * pr - (sq[S_Y] + hs * sq[S_ROLL]);
            let dd = vyr - a * vpr - (sv[S_Y] + hs * sv[S_ROLL]);
            let f = self.kh * d + self.ch * dd;
            fr[o + DIR_Y] -= f;
            fr[o + DIR_ROLL] += a * f;
            fs[S_Y] += f;
            fs[S_ROLL] += hs * f;
        }
        // NOTE: Eq. 19 F_ysb: ballast shoulder at the sleeper bottom (0, +b_s).
        let d = sq[S_Y] - hs * sq[S_ROLL];
        let dd = sv[S_Y] - hs * sv[S_ROLL];
        let f = self.ksh * d + self.csh * dd;
        fs[S_Y] -= f;
        fs[S_ROLL] += hs * f;
        // NOTE: Eqs. 20–21 F_zb: sleeper bottom points (∓d_b, +b_s) to the ballast bodies.
        for (side, sg) in [(0, -1.0), (1, 1.0)] {
            let d = sq[S_Z] + sg * db * sq[S_ROLL] - sq[S_BL + side];
            let dd = sv[S_Z] + sg * db * sv[S_ROLL] - sv[S_BL + side];
            let f = self.kb * d + self.cb * dd;
            fs[S_Z] -= f;
            fs[S_ROLL] -= sg * db * f;
            fs[S_BL + side] += f;
        }
        // NOTE: Eqs. 22–23: subgrade F_zg, shear to the opposite body F_zLR, and shear to the
        // neighbours F_zf, F_zr (2(1 − cos θ_m)·k in the slot).
        let (zl, zr) = (sq[S_BL], sq[S_BR]);
        let (vl, vr) = (sv[S_BL], sv[S_BR]);
        let flr = self.kw * (zl - zr) + self.cw * (vl - vr);
        fs[S_BL] -= self.kf * zl + self.cf * vl + flr + lambda * (self.kw * zl + self.cw * vl);
        fs[S_BR] -= self.kf * zr + self.cf * vr - flr + lambda * (self.kw * zr + self.cw * vr);
    }

    /// Masses of the slot coordinates.
    fn slot_mass(&self) -> [f64; 5] {
        [self.ms, self.ms, self.is, self.mb, self.mb]
    }
}

/// A block of coupled coordinates (within one ring) with its stiffness matrix, for the direct
/// static solve.
#[derive(Debug, Clone)]
struct Block {
    dofs: Vec<usize>,
    stiffness: DMatrix<f64>,
}

/// The flexible ballasted track: two periodic rings (front and rear bogie), each with two rails,
/// N sleepers and 2N ballast bodies. See the module docs for the model.
///
/// State layout per ring (ring 1 follows ring 0): rail blocks `[side][dir]` (side 0 left,
/// 1 right; dir z, y, roll) of 2K + 1 modal coordinates each (the harmonics 1, cos k, sin k in
/// the internal band order), then the real-DFT amplitudes of the sleeper and ballast coordinates
/// `[Y, Z, Φ, Z_bL, Z_bR]`, each as a run of N slots. The layout is internal: use
/// [`Self::rail_motion`], [`Self::sleeper_displacements`] and [`Self::ballast_displacements`] to
/// read physical quantities.
#[derive(Debug, Clone)]
pub struct BallastedTrack {
    n_sleepers: usize,
    spacing: f64,
    length: f64,
    k_max: usize,
    /// Modes per rail and direction, 2K + 1.
    nb: usize,
    ring_dof: usize,
    speed: f64,
    /// Ring coordinate of each wheelset at t = 0, m.
    x0: [f64; 4],
    /// Generalised stiffness of the rail modes per direction (beam only), N/m or N·m/rad.
    modal_stiffness: [Vec<f64>; 3],
    /// Generalised mass per direction (after mass scaling), kg or kg·m².
    modal_mass: [Vec<f64>; 3],
    /// 1 / mass of every coordinate of one ring.
    inv_mass: Vec<f64>,
    layout: ModeLayout,
    /// Neighbour-shear factor 2(1 − cos 2πm/N) per slot.
    lambda: Vec<f64>,
    /// DFT frequency index m of each slot.
    slot_m: Vec<usize>,
    sup: Supports,
    blocks: Vec<Block>,
    omega_max: f64,
    omega_lim: f64,
    quasi_static: [usize; 3],
    /// Rail modes per direction whose mass was raised for the explicit integrator.
    conditioned: [usize; 3],
    residual: [f64; 3],
    // Work buffers (no allocation in the step).
    cache_t: f64,
    /// Mode-shape values at each wheelset's position, `[wheelset * nb + mode]`.
    shapes: Vec<f64>,
    /// Rail displacement/rate at the seats per slot, `[(block * 2 + (0 disp, 1 rate)) * N + slot]`.
    seat: Vec<f64>,
    /// Rail forces at the seats per slot, `[block * N + slot]`.
    seat_force: Vec<f64>,
}

impl BallastedTrack {
    /// Build the track for the parameters, the lateral position of the rail centrelines
    /// (`rail_half_distance_m`, d_r), the vehicle speed and the wheelset positions relative to the
    /// car centre (front positive, e.g. [lc + lb, lc − lb, −lc + lb, −lc − lb]).
    pub fn new(
        p: &TrackParams,
        rail_half_distance_m: f64,
        speed_ms: f64,
        wheelset_x_m: [f64; 4],
    ) -> Result<Self, InputError> {
        let mut checker = crate::error::Checker::new();
        checker.scope("track", |c| p.check(c));
        checker.finish()?;
        if !rail_half_distance_m.is_finite()
            || rail_half_distance_m <= p.rail.foot_reaction_half_width_m
            || rail_half_distance_m > 1.5
        {
            return Err(InputError::new(
                "track.rail_half_distance_m",
                format!(
                    "rail centreline half distance must be a finite number in (foot reaction half \
                     width, 1.5] m, got {rail_half_distance_m}"
                ),
            ));
        }
        if !speed_ms.is_finite() || speed_ms < 0.0 {
            return Err(InputError::new(
                "scenario.vehicle_speed_kmh",
                format!("must be a finite number >= 0, got {} km/h", speed_ms * 3.6),
            ));
        }
        let n = p.window.sleepers_per_ring as usize;
        let s = p.sleeper.spacing_m;
        let length = n as f64 * s;
        let mut x0 = [0.0; 4];
        for ring in 0..2 {
            let (lead, trail) = (wheelset_x_m[2 * ring], wheelset_x_m[2 * ring + 1]);
            let wheelbase = lead - trail;
            if !wheelbase.is_finite() || wheelbase <= 0.0 {
                return Err(InputError::new(
                    "vehicle.layout.half_wheelbase_m",
                    format!("bogie {ring}: wheelsets must be ordered front to rear, got {wheelset_x_m:?}"),
                ));
            }
            if length < 2.0 * wheelbase {
                return Err(InputError::new(
                    "track.window.sleepers_per_ring",
                    format!(
                        "ring length {length:.2} m must be at least twice the bogie wheelbase \
                         {wheelbase:.2} m (increase sleepers_per_ring)"
                    ),
                ));
            }
            let lead_x = p.window.start_offset_per_spacing * s;
            x0[2 * ring] = lead_x;
            x0[2 * ring + 1] = (lead_x - wheelbase).rem_euclid(length);
        }
        let k_max = ((p.window.mode_cutoff_per_nyquist * n as f64 / 2.0).round() as usize).max(1);
        let nb = 2 * k_max + 1;

        let r = &p.rail;
        let vertical = TimoshenkoSection {
            ei: r.young_modulus_pa * r.i_vertical_m4,
            kga: r.shear_coefficient_vertical * r.shear_modulus_pa * r.area_m2,
            rho_a: r.density_kg_m3 * r.area_m2,
            rho_i: r.density_kg_m3 * r.i_vertical_m4,
        };
        let lateral = TimoshenkoSection {
            ei: r.young_modulus_pa * r.i_lateral_m4,
            kga: r.shear_coefficient_lateral * r.shear_modulus_pa * r.area_m2,
            rho_a: r.density_kg_m3 * r.area_m2,
            rho_i: r.density_kg_m3 * r.i_lateral_m4,
        };
        let torsion = TorsionSection {
            gk: r.torsional_stiffness_nm2,
            rho_ip: r.density_kg_m3 * r.i_polar_m4,
        };
        let kappa_nyq = std::f64::consts::PI / s;
        let omega_lim = vertical
            .bending_mode(kappa_nyq)
            .omega
            .max(lateral.bending_mode(kappa_nyq).omega)
            .max(torsion.omega(kappa_nyq));

        // Sleeper slots: 0 ↔ m = 0; 2m−1, 2m ↔ cos, sin m (0 < m < N/2); N−1 ↔ m = N/2 (N even).
        let mut slot_m = vec![0usize; n];
        for m in 1..n.div_ceil(2) {
            slot_m[2 * m - 1] = m;
            slot_m[2 * m] = m;
        }
        if n % 2 == 0 {
            slot_m[n - 1] = n / 2;
        }
        let lambda: Vec<f64> = slot_m
            .iter()
            .map(|&m| 2.0 * (1.0 - (2.0 * std::f64::consts::PI * m as f64 / n as f64).cos()))
            .collect();
        let layout = ModeLayout::new(n, k_max);

        // Rail modal properties per direction and mode position.
        let mut modal_stiffness: [Vec<f64>; 3] = Default::default();
        let mut modal_mass: [Vec<f64>; 3] = Default::default();
        let mut quasi_static = [0usize; 3];
        for dir in 0..3 {
            let mut ks = vec![0.0; nb];
            let mut ms = vec![0.0; nb];
            for k in 0..=k_max {
                let kappa = 2.0 * std::f64::consts::PI * k as f64 / length;
                // ∫ shape² dx over the ring: L for k = 0, L/2 for cos and sin.
                let norm = if k == 0 { length } else { length / 2.0 };
                let (omega, m_len, k_len) = match dir {
                    DIR_ROLL => (
                        torsion.omega(kappa),
                        torsion.rho_ip,
                        torsion.stiffness_per_length(kappa),
                    ),
                    _ => {
                        let sec = if dir == DIR_Z { &vertical } else { &lateral };
                        let m = sec.bending_mode(kappa);
                        (m.omega, m.mass_per_length, m.stiffness_per_length)
                    }
                };
                let (stiff, mut mass) = (k_len * norm, m_len * norm);
                if omega > omega_lim * (1.0 + 1e-12) {
                    // NOTE: mass scaling of the quasi-static band: frequency capped at ω_lim,
                    // stiffness (static flexibility) exact.
                    mass = stiff / (omega_lim * omega_lim);
                    quasi_static[dir] += 1;
                }
                let idx: &[usize] = if k == 0 {
                    &[layout.pos_cos[0]]
                } else {
                    &[layout.pos_cos[k], layout.pos_sin[k]]
                };
                for &j in idx {
                    ks[j] = stiff;
                    ms[j] = mass;
                }
            }
            modal_stiffness[dir] = ks;
            modal_mass[dir] = ms;
        }

        let f = &p.fastener;
        let sl = &p.sleeper;
        let bl = &p.ballast;
        let sup = Supports {
            kv: f.kv_n_per_m,
            cv: f.cv_ns_per_m,
            kv_b2: f.kv_n_per_m * r.foot_reaction_half_width_m.powi(2),
            cv_b2: f.cv_ns_per_m * r.foot_reaction_half_width_m.powi(2),
            kh: f.kh_n_per_m,
            ch: f.ch_ns_per_m,
            foot_b: r.foot_reaction_half_width_m,
            foot_a: r.foot_below_torsion_centre_m,
            dr: rail_half_distance_m,
            hs: sl.half_height_m,
            db: sl.ballast_half_distance_m,
            ksh: sl.lateral_kh_n_per_m,
            csh: sl.lateral_ch_ns_per_m,
            kb: bl.kv_n_per_m,
            cb: bl.cv_ns_per_m,
            kw: bl.shear_k_n_per_m,
            cw: bl.shear_c_ns_per_m,
            kf: bl.subgrade_k_n_per_m,
            cf: bl.subgrade_c_ns_per_m,
            ms: sl.mass_kg,
            is: sl.roll_inertia_kgm2,
            mb: bl.mass_kg,
        };

        let ring_dof = RAIL_BLOCKS * nb + SLOT_DOF * n;
        let mut inv_mass = vec![0.0; ring_dof];
        for blk in 0..RAIL_BLOCKS {
            for j in 0..nb {
                inv_mass[blk * nb + j] = 1.0 / modal_mass[blk % 3][j];
            }
        }
        let sm = sup.slot_mass();
        for slot in 0..n {
            for i in 0..SLOT_DOF {
                inv_mass[RAIL_BLOCKS * nb + i * n + slot] = 1.0 / sm[i];
            }
        }

        // Residual compliance at a wheel point: dropped shear branch (k ≤ K) and harmonics > K.
        let residual = [
            residual_bending(&vertical, length, k_max),
            residual_bending(&lateral, length, k_max),
            residual_torsion(&torsion, length, k_max),
        ];

        let mut track = BallastedTrack {
            n_sleepers: n,
            spacing: s,
            length,
            k_max,
            nb,
            ring_dof,
            speed: speed_ms,
            x0,
            modal_stiffness,
            modal_mass,
            inv_mass,
            layout,
            lambda,
            slot_m,
            sup,
            blocks: Vec::new(),
            omega_max: 0.0,
            omega_lim,
            quasi_static,
            conditioned: [0; 3],
            residual,
            cache_t: f64::NAN,
            shapes: vec![0.0; 4 * nb],
            seat: vec![0.0; 12 * n],
            seat_force: vec![0.0; 6 * n],
        };
        track.build_blocks();
        Ok(track)
    }

    /// Number of track coordinates (both rings).
    pub fn n_dof(&self) -> usize {
        2 * self.ring_dof
    }

    /// Rail motion under each wheel at time t, at the rail torsion centre (material velocity of the
    /// rail section). Also caches the mode-shape values at the wheel points for
    /// [`Self::accelerations`] at the same t.
    pub fn rail_motion(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut PerWheel<RailMotion>) {
        self.update_shapes(t);
        let nb = self.nb;
        for ws in 0..4 {
            let ring = ws / 2;
            let base = ring * self.ring_dof;
            let sh = &self.shapes[ws * nb..(ws + 1) * nb];
            for side in 0..2 {
                let o = base + side * 3 * nb;
                let d = |x: &[f64]| dot(&x[o..o + nb], sh);
                let m = [
                    d(q),
                    d(&q[nb..]),
                    d(&q[2 * nb..]),
                    d(v),
                    d(&v[nb..]),
                    d(&v[2 * nb..]),
                ];
                out[ws][side] = RailMotion {
                    y: m[1],
                    z: m[0],
                    roll: m[2],
                    vy: m[4],
                    vz: m[3],
                    vroll: m[5],
                };
            }
        }
    }

    /// Track accelerations `a` for the state (q, v) under the wheel loads at time t.
    pub fn accelerations(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        loads: &PerWheel<RailLoad>,
        a: &mut [f64],
    ) {
        self.update_shapes(t);
        let nb = self.nb;
        for ring in 0..2 {
            let r = ring * self.ring_dof..(ring + 1) * self.ring_dof;
            let (qr, vr) = (&q[r.clone()], &v[r.clone()]);
            let ar = &mut a[r];
            self.internal_forces(qr, vr, ar);
            for ws in 2 * ring..2 * ring + 2 {
                let sh = &self.shapes[ws * nb..(ws + 1) * nb];
                for side in 0..2 {
                    let l = loads[ws][side];
                    let o = side * 3 * nb;
                    let (fz, fy, mx) = (l.fz, l.fy, l.mx);
                    // NOTE: Eqs. 16–18 δ(x − x_w) terms: generalised force φ_k(x_w)·F.
                    for j in 0..nb {
                        let f = sh[j];
                        ar[o + j] += fz * f;
                        ar[o + nb + j] += fy * f;
                        ar[o + 2 * nb + j] += mx * f;
                    }
                }
            }
            for (ai, im) in ar.iter_mut().zip(&self.inv_mass) {
                *ai *= im;
            }
        }
    }

    /// Static state q (v = 0) in equilibrium with the given wheel loads at the wheel positions at
    /// time t (direct solve, block by block).
    ///
    /// Errors when a block's stiffness matrix cannot be factorised (a track stiffness so small
    /// that the track cannot carry a load).
    pub fn static_solution(&self, t: f64, loads: &PerWheel<RailLoad>) -> Result<Vec<f64>, String> {
        let mut q = vec![0.0; self.n_dof()];
        let f = self.wheel_generalised_forces(t, loads);
        for ring in 0..2 {
            let base = ring * self.ring_dof;
            for b in &self.blocks {
                let rhs = DVector::from_iterator(b.dofs.len(), b.dofs.iter().map(|&i| f[base + i]));
                if rhs.iter().all(|x| *x == 0.0) {
                    continue;
                }
                let x = b
                    .stiffness
                    .clone()
                    .lu()
                    .solve(&rhs)
                    .filter(|x| x.iter().all(|v| v.is_finite()))
                    .ok_or_else(|| {
                        String::from(
                            "the track cannot carry the wheel loads: its static stiffness is                              singular (check the stiffnesses and section properties under                              track.rail, track.fastener, track.sleeper and track.ballast)",
                        )
                    })?;
                for (k, &i) in b.dofs.iter().enumerate() {
                    q[base + i] = x[k];
                }
            }
        }
        Ok(q)
    }

    /// Effective angular frequency for the explicit stability limit Δt < 2/ω, rad/s: the largest
    /// over the blocks of λ + √(λ² + ω²), with ω the block's highest undamped frequency and λ its
    /// highest damping rate (eigenvalue of M⁻¹C). For a damped oscillator, Zhai's method
    /// (ψ = φ = 1/2) is stable for (ωΔt)²/4 + λΔt < 1, i.e. Δt < 2/(λ + √(λ² + ω²)); for an
    /// undamped system this is ω itself.
    pub fn max_angular_frequency(&self) -> f64 {
        self.omega_max
    }

    /// Effective mass of one rail seen at a point in vertical motion, 1/Σ_k φ_k(x)²/m_k, kg (for
    /// the contact-stiffness stability estimate). With equal cos and sin masses it is the same at
    /// every point (cos² + sin² = 1); where they differ the lighter one is taken, so this is the
    /// smallest point mass anywhere on the ring.
    pub fn point_modal_mass_kg(&self) -> f64 {
        let (m, l) = (&self.modal_mass[DIR_Z], &self.layout);
        let mut s = 1.0 / m[l.pos_cos[0]];
        for k in 1..=self.k_max {
            s += (1.0 / m[l.pos_cos[k]]).max(1.0 / m[l.pos_sin[k]]);
        }
        1.0 / s
    }

    /// Static flexibility of one rail at a wheel point that the modal model leaves out (harmonics
    /// beyond K, and the shear branch of the retained ones): [lateral m/N, vertical m/N, roll
    /// rad/(N·m)], at the torsion centre. The same at every point of the ring. A contact model may
    /// put it in series with the Hertz spring; the track itself does not use it.
    pub fn residual_compliance(&self) -> [f64; 3] {
        [
            self.residual[DIR_Y],
            self.residual[DIR_Z],
            self.residual[DIR_ROLL],
        ]
    }

    /// Sizes for reports: sleepers per ring, ring length, harmonics, coordinates.
    pub fn info(&self) -> TrackInfo {
        TrackInfo {
            sleepers_per_ring: self.n_sleepers,
            sleeper_spacing_m: self.spacing,
            ring_length_m: self.length,
            harmonics: self.k_max,
            quasi_static_harmonics: self.quasi_static,
            conditioned_modes: self.conditioned,
            mass_scaling_omega: self.omega_lim,
            dof_per_ring: self.ring_dof,
            dof: self.n_dof(),
        }
    }

    /// Physical sleeper displacements of ring `ring` (0 front, 1 rear): (lateral, vertical, roll)
    /// per sleeper, m and rad.
    pub fn sleeper_displacements(&self, ring: usize, q: &[f64]) -> Vec<[f64; 3]> {
        let u = self.physical_slots(&q[ring * self.ring_dof..(ring + 1) * self.ring_dof]);
        u.iter().map(|s| [s[S_Y], s[S_Z], s[S_ROLL]]).collect()
    }

    /// Physical ballast-body displacements of ring `ring`: (left, right) vertical per sleeper, m.
    pub fn ballast_displacements(&self, ring: usize, q: &[f64]) -> Vec<[f64; 2]> {
        let u = self.physical_slots(&q[ring * self.ring_dof..(ring + 1) * self.ring_dof]);
        u.iter().map(|s| [s[S_BL], s[S_BR]]).collect()
    }

    /// Ring coordinate of wheelset `ws` at time t, m.
    pub fn wheel_position_m(&self, ws: usize, t: f64) -> f64 {
        (self.x0[ws] + self.speed * t).rem_euclid(self.length)
    }

    // ---- internals ----

    /// Basis vector value of slot `slot` at sleeper j (orthonormal real DFT).
    fn dft_basis(&self, slot: usize, j: usize) -> f64 {
        let n = self.n_sleepers;
        let m = self.slot_m[slot];
        let th = 2.0 * std::f64::consts::PI * (m * j % n) as f64 / n as f64;
        if m == 0 || 2 * m == n {
            th.cos() / (n as f64).sqrt()
        } else if slot % 2 == 1 {
            (2.0 / n as f64).sqrt() * th.cos()
        } else {
            (2.0 / n as f64).sqrt() * th.sin()
        }
    }

    /// Physical sleeper/ballast coordinates `[Y, Z, Φ, Z_bL, Z_bR]` per sleeper of one ring.
    fn physical_slots(&self, qr: &[f64]) -> Vec<[f64; 5]> {
        let n = self.n_sleepers;
        let off = RAIL_BLOCKS * self.nb;
        (0..n)
            .map(|j| {
                let mut u = [0.0; 5];
                for slot in 0..n {
                    let e = self.dft_basis(slot, j);
                    for i in 0..SLOT_DOF {
                        u[i] += e * qr[off + i * n + slot];
                    }
                }
                u
            })
            .collect()
    }

    /// Mode-shape values (1, cos κ_k·x, sin κ_k·x at their layout positions) at x, by the
    /// angle-addition recurrence.
    fn shapes_at(&self, x: f64, out: &mut [f64]) {
        let (s1, c1) = (2.0 * std::f64::consts::PI * x / self.length).sin_cos();
        let l = &self.layout;
        out[l.pos_cos[0]] = 1.0;
        let (mut c, mut s) = (c1, s1);
        for k in 1..=self.k_max {
            out[l.pos_cos[k]] = c;
            out[l.pos_sin[k]] = s;
            let cn = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = cn;
        }
    }

    fn update_shapes(&mut self, t: f64) {
        if t.to_bits() == self.cache_t.to_bits() {
            return;
        }
        // The four wheelsets' recurrences interleaved (independent dependency chains).
        let nb = self.nb;
        let mut c1 = [0.0; 4];
        let mut s1 = [0.0; 4];
        for ws in 0..4 {
            let th = 2.0 * std::f64::consts::PI * self.wheel_position_m(ws, t) / self.length;
            (s1[ws], c1[ws]) = th.sin_cos();
            self.shapes[ws * nb + self.layout.pos_cos[0]] = 1.0;
        }
        let (mut c, mut s) = (c1, s1);
        for k in 1..=self.k_max {
            let (pc, ps) = (self.layout.pos_cos[k], self.layout.pos_sin[k]);
            for ws in 0..4 {
                self.shapes[ws * nb + pc] = c[ws];
                self.shapes[ws * nb + ps] = s[ws];
                let cn = c[ws] * c1[ws] - s[ws] * s1[ws];
                s[ws] = s[ws] * c1[ws] + c[ws] * s1[ws];
                c[ws] = cn;
            }
        }
        self.cache_t = t;
    }

    /// Generalised forces of the wheel loads at time t on all track coordinates.
    fn wheel_generalised_forces(&self, t: f64, loads: &PerWheel<RailLoad>) -> Vec<f64> {
        let nb = self.nb;
        let mut f = vec![0.0; self.n_dof()];
        let mut sh = vec![0.0; nb];
        for ws in 0..4 {
            self.shapes_at(self.wheel_position_m(ws, t), &mut sh);
            let base = (ws / 2) * self.ring_dof;
            for side in 0..2 {
                let l = loads[ws][side];
                let o = base + side * 3 * nb;
                for j in 0..nb {
                    f[o + j] += l.fz * sh[j];
                    f[o + nb + j] += l.fy * sh[j];
                    f[o + 2 * nb + j] += l.mx * sh[j];
                }
            }
        }
        f
    }

    /// Internal generalised forces of one ring (beam stiffness and supports, no wheel loads):
    /// f = −K·q − C·v, in the Fourier (slot) domain. The hot path: structure-of-arrays over the
    /// slots so that the support loop vectorises; the same physics as [`Supports::forces`] with the
    /// two vertical pad points combined into a seat force and a seat moment.
    fn internal_forces(&mut self, qr: &[f64], vr: &[f64], f: &mut [f64]) {
        let nb = self.nb;
        let n = self.n_sleepers;
        // Beam stiffness (modal, diagonal).
        for blk in 0..RAIL_BLOCKS {
            let k = &self.modal_stiffness[blk % 3];
            let o = blk * nb;
            for ((fj, kj), qj) in f[o..o + nb].iter_mut().zip(k).zip(&qr[o..o + nb]) {
                *fj = -kj * qj;
            }
        }
        // Rail displacement and rate at the seats per slot: `seat[(2·blk + 0|1)·n + slot]`, from
        // the contiguous runs of the mode layout.
        for blk in 0..RAIL_BLOCKS {
            let o = blk * nb;
            let (dq, dv) = self.seat[2 * blk * n..(2 * blk + 2) * n].split_at_mut(n);
            // The first run covers every slot when K ≥ N/2: assign it, then add the rest.
            let runs = &self.layout.runs;
            let first_full = runs[0] == (0, 0, n);
            if first_full {
                let g = &self.layout.g[..n];
                let (mq, mv) = (&qr[o..o + n], &vr[o..o + n]);
                for i in 0..n {
                    dq[i] = g[i] * mq[i];
                    dv[i] = g[i] * mv[i];
                }
            } else {
                dq.fill(0.0);
                dv.fill(0.0);
            }
            for &(slot0, pos0, len) in &runs[usize::from(first_full)..] {
                let g = &self.layout.g[pos0..pos0 + len];
                let (mq, mv) = (&qr[o + pos0..o + pos0 + len], &vr[o + pos0..o + pos0 + len]);
                let (sq, sv) = (&mut dq[slot0..slot0 + len], &mut dv[slot0..slot0 + len]);
                for i in 0..len {
                    sq[i] += g[i] * mq[i];
                    sv[i] += g[i] * mv[i];
                }
            }
        }
        // Supports, all slots at once.
        let sp = self.sup;
        let off = RAIL_BLOCKS * nb;
        let seat = &self.seat;
        let col = |i: usize| &seat[i * n..(i + 1) * n];
        let sq = |i: usize| &qr[off + i * n..off + (i + 1) * n];
        let sv = |i: usize| &vr[off + i * n..off + (i + 1) * n];
        let (yq, zq, pq, blq, brq) = (sq(S_Y), sq(S_Z), sq(S_ROLL), sq(S_BL), sq(S_BR));
        let (yv, zv, pv, blv, brv) = (sv(S_Y), sv(S_Z), sv(S_ROLL), sv(S_BL), sv(S_BR));
        let lambda = &self.lambda[..n];
        let mut fsl = f[off..off + SLOT_DOF * n].chunks_exact_mut(n);
        let (fy, fz, fp, fbl, fbr) = (
            fsl.next().expect("slot forces"),
            fsl.next().expect("slot forces"),
            fsl.next().expect("slot forces"),
            fsl.next().expect("slot forces"),
            fsl.next().expect("slot forces"),
        );
        // Sleeper and ballast forces not involving the rails.
        for s in 0..n {
            // NOTE: Eq. 19 F_ysb: shoulder at the sleeper bottom (0, +b_s).
            let fsh = sp.ksh * (yq[s] - sp.hs * pq[s]) + sp.csh * (yv[s] - sp.hs * pv[s]);
            // NOTE: Eqs. 20–21 F_zb: sleeper bottom points (∓d_b, +b_s) to the ballast bodies.
            let fl =
                sp.kb * (zq[s] - sp.db * pq[s] - blq[s]) + sp.cb * (zv[s] - sp.db * pv[s] - blv[s]);
            let fr =
                sp.kb * (zq[s] + sp.db * pq[s] - brq[s]) + sp.cb * (zv[s] + sp.db * pv[s] - brv[s]);
            // NOTE: Eqs. 22–23: F_zLR across, F_zg subgrade, F_zf + F_zr neighbours (λ_m·k).
            let flr = sp.kw * (blq[s] - brq[s]) + sp.cw * (blv[s] - brv[s]);
            let gk = sp.kf + lambda[s] * sp.kw;
            let gc = sp.cf + lambda[s] * sp.cw;
            fy[s] = -fsh;
            fz[s] = -(fl + fr);
            fp[s] = sp.hs * fsh + sp.db * (fl - fr);
            fbl[s] = fl - flr - gk * blq[s] - gc * blv[s];
            fbr[s] = fr + flr - gk * brq[s] - gc * brv[s];
        }
        // Fasteners, per rail.
        let mut fr_it = self.seat_force.chunks_exact_mut(n);
        for side in 0..2 {
            let sg = if side == 0 { -1.0 } else { 1.0 };
            let sdr = sg * sp.dr;
            let o = side * 3;
            let (zr, vzr) = (col(2 * (o + DIR_Z)), col(2 * (o + DIR_Z) + 1));
            let (yr, vyr) = (col(2 * (o + DIR_Y)), col(2 * (o + DIR_Y) + 1));
            let (pr, vpr) = (col(2 * (o + DIR_ROLL)), col(2 * (o + DIR_ROLL) + 1));
            let rz = fr_it.next().expect("seat forces");
            let ry = fr_it.next().expect("seat forces");
            let rp = fr_it.next().expect("seat forces");
            for s in 0..n {
                // NOTE: the two vertical reaction points (±b, a) → (σd_r ± b, −b_s), each kv/2,
                // combine into a seat force kv·e₁ and moment kv·b²·e₂ with
                // e₁ = z_r − Z − σd_r·Φ, e₂ = φ_r − Φ; the lateral pad acts on the foot,
                // e₃ = y_r − a·φ_r − (Y + b_s·Φ).
                let e1 = zr[s] - zq[s] - sdr * pq[s];
                let de1 = vzr[s] - zv[s] - sdr * pv[s];
                let e2 = pr[s] - pq[s];
                let de2 = vpr[s] - pv[s];
                let e3 = yr[s] - sp.foot_a * pr[s] - yq[s] - sp.hs * pq[s];
                let de3 = vyr[s] - sp.foot_a * vpr[s] - yv[s] - sp.hs * pv[s];
                let fv = sp.kv * e1 + sp.cv * de1;
                let mr = sp.kv_b2 * e2 + sp.cv_b2 * de2;
                let fl = sp.kh * e3 + sp.ch * de3;
                rz[s] = -fv;
                ry[s] = -fl;
                rp[s] = sp.foot_a * fl - mr;
                fy[s] += fl;
                fz[s] += fv;
                fp[s] += sdr * fv + mr + sp.hs * fl;
            }
        }
        // Seat forces back onto the rail modes (transpose of the gather).
        for blk in 0..RAIL_BLOCKS {
            let o = blk * nb;
            let fr = &self.seat_force[blk * n..(blk + 1) * n];
            for &(slot0, pos0, len) in &self.layout.runs {
                let g = &self.layout.g[pos0..pos0 + len];
                let (fm, fs) = (&mut f[o + pos0..o + pos0 + len], &fr[slot0..slot0 + len]);
                for i in 0..len {
                    fm[i] += g[i] * fs[i];
                }
            }
        }
    }

    /// Internal generalised forces of one ring evaluated in the physical domain: sleepers in
    /// physical space (inverse DFT), rail displacement at each sleeper by direct mode-shape sums,
    /// explicit neighbour shear. Test oracle for [`Self::internal_forces`].
    #[cfg(test)]
    fn internal_forces_physical(&self, qr: &[f64], vr: &[f64]) -> Vec<f64> {
        let nb = self.nb;
        let n = self.n_sleepers;
        let off = RAIL_BLOCKS * nb;
        let mut f = vec![0.0; self.ring_dof];
        for blk in 0..RAIL_BLOCKS {
            for j in 0..nb {
                f[blk * nb + j] = -self.modal_stiffness[blk % 3][j] * qr[blk * nb + j];
            }
        }
        let uq = self.physical_slots(qr);
        let uv = self.physical_slots(vr);
        let shape = |mode: usize, x: f64| -> f64 { self.layout.shape(mode, x, self.length) };
        let mut fs_phys = vec![[0.0; 5]; n];
        for j in 0..n {
            let x = j as f64 * self.spacing;
            let mut rq = [0.0; 6];
            let mut rv = [0.0; 6];
            for blk in 0..RAIL_BLOCKS {
                for mode in 0..nb {
                    let ph = shape(mode, x);
                    rq[blk] += qr[blk * nb + mode] * ph;
                    rv[blk] += vr[blk * nb + mode] * ph;
                }
            }
            let mut fr = [0.0; 6];
            let mut fs = [0.0; 5];
            self.sup
                .forces(&rq, &rv, &uq[j], &uv[j], 0.0, &mut fr, &mut fs);
            // Neighbour shear (F_zf, F_zr), explicitly.
            let (jp, jm) = ((j + 1) % n, (j + n - 1) % n);
            for i in [S_BL, S_BR] {
                let d = 2.0 * uq[j][i] - uq[jp][i] - uq[jm][i];
                let dd = 2.0 * uv[j][i] - uv[jp][i] - uv[jm][i];
                fs[i] -= self.sup.kw * d + self.sup.cw * dd;
            }
            fs_phys[j] = fs;
            for blk in 0..RAIL_BLOCKS {
                for mode in 0..nb {
                    f[blk * nb + mode] += shape(mode, x) * fr[blk];
                }
            }
        }
        // Sleeper forces to slots (forward orthonormal DFT).
        for slot in 0..n {
            for (j, fsj) in fs_phys.iter().enumerate() {
                let e = self.dft_basis(slot, j);
                for i in 0..SLOT_DOF {
                    f[off + i * n + slot] += e * fsj[i];
                }
            }
        }
        f
    }

    /// Probe the stiffness (`rates = false`) or damping (`rates = true`) matrix of one ring:
    /// column i = −f(e_i). Dense, for tests; the blocks are probed by [`Self::block_matrices`].
    #[cfg(test)]
    fn ring_matrix(&mut self, rates: bool) -> DMatrix<f64> {
        let nd = self.ring_dof;
        let mut kmat = DMatrix::zeros(nd, nd);
        let mut e = vec![0.0; nd];
        let zeros = vec![0.0; nd];
        let mut f = vec![0.0; nd];
        for i in 0..nd {
            e[i] = 1.0;
            if rates {
                self.internal_forces(&zeros, &e, &mut f);
            } else {
                self.internal_forces(&e, &zeros, &mut f);
            }
            for r in 0..nd {
                kmat[(r, i)] = -f[r];
            }
            e[i] = 0.0;
        }
        kmat
    }

    /// The stiffness matrix of one ring.
    #[cfg(test)]
    fn ring_stiffness(&mut self) -> DMatrix<f64> {
        self.ring_matrix(false)
    }

    /// The stiffness (`rates = false`) or damping (`rates = true`) matrix of each block of
    /// coordinates in `groups` (each sorted), probed for all blocks at once: probe c sets the c-th
    /// coordinate of every block to 1, and block g's column c is −f on its own coordinates.
    ///
    /// NOTE: no force of one block depends on another block's coordinates (the slot domain
    /// decouples them; `stiffness_is_symmetric_and_block_diagonal` checks the exact zeros), so
    /// each entry is computed from the same terms as with a single unit coordinate, bit for bit:
    /// as many probes as the largest block has coordinates (≈ 17) instead of one per coordinate
    /// of the ring (≈ 550).
    fn block_matrices(&mut self, groups: &[Vec<usize>], rates: bool) -> Vec<DMatrix<f64>> {
        let nd = self.ring_dof;
        let mut out: Vec<DMatrix<f64>> = groups
            .iter()
            .map(|g| DMatrix::zeros(g.len(), g.len()))
            .collect();
        let width = groups.iter().map(Vec::len).max().unwrap_or(0);
        let mut e = vec![0.0; nd];
        let zeros = vec![0.0; nd];
        let mut f = vec![0.0; nd];
        for c in 0..width {
            for g in groups.iter().filter(|g| g.len() > c) {
                e[g[c]] = 1.0;
            }
            if rates {
                self.internal_forces(&zeros, &e, &mut f);
            } else {
                self.internal_forces(&e, &zeros, &mut f);
            }
            for (g, m) in groups
                .iter()
                .zip(out.iter_mut())
                .filter(|(g, _)| g.len() > c)
            {
                for (r, &d) in g.iter().enumerate() {
                    m[(r, c)] = -f[d];
                }
                e[g[c]] = 0.0;
            }
        }
        out
    }

    /// Largest ω (undamped) and damping rate λ (eigenvalue of M⁻¹C) of a block with the current
    /// masses, and its Zhai-effective frequency λ + √(λ² + ω²).
    fn block_rates(&self, dofs: &[usize], k: &DMatrix<f64>, c: &DMatrix<f64>) -> (f64, f64, f64) {
        let nd = dofs.len();
        let largest = |m: &DMatrix<f64>| {
            let scaled = DMatrix::from_fn(nd, nd, |r, cc| {
                m[(r, cc)] * (self.inv_mass[dofs[r]] * self.inv_mass[dofs[cc]]).sqrt()
            });
            scaled
                .symmetric_eigenvalues()
                .iter()
                .cloned()
                .fold(0.0, f64::max)
        };
        let omega = largest(k).sqrt();
        let lambda = largest(c);
        (
            omega,
            lambda,
            lambda + (lambda * lambda + omega * omega).sqrt(),
        )
    }

    /// The least factor f ≥ 1 (to 1 %, up to 10⁴) by which multiplying the masses of the
    /// coordinates `set` brings the block's effective frequency (`eff_unscaled` at f = 1) to `cap`;
    /// None if even 10⁴ does not. Leaves `inv_mass` unchanged.
    fn condition_block(
        &mut self,
        dofs: &[usize],
        k: &DMatrix<f64>,
        c: &DMatrix<f64>,
        set: &[usize],
        eff_unscaled: f64,
        cap: f64,
    ) -> Option<f64> {
        let base: Vec<f64> = set.iter().map(|&d| self.inv_mass[d]).collect();
        let eff = |this: &mut Self, f: f64| {
            for (&d, &b) in set.iter().zip(&base) {
                this.inv_mass[d] = b / f;
            }
            this.block_rates(dofs, k, c).2
        };
        // Illinois (safeguarded regula falsi) on u = ln f for eff(f) − cap, to 1 % in f.
        let (mut a, mut b) = (0.0f64, 1e4f64.ln());
        let mut ga = eff_unscaled - cap;
        let mut gb = eff(self, b.exp()) - cap;
        let result = if gb > 0.0 {
            None
        } else {
            // Typical factors are below 16: narrow the bracket first.
            let u16 = 16f64.ln();
            let g16 = eff(self, 16.0) - cap;
            if g16 > 0.0 {
                (a, ga) = (u16, g16);
            } else {
                (b, gb) = (u16, g16);
            }
            let mut side = 0;
            while b - a > 1e-2 {
                let mut u = b - gb * (b - a) / (gb - ga);
                if !(u > a && u < b) {
                    u = 0.5 * (a + b);
                }
                let gu = eff(self, u.exp()) - cap;
                if gu > 0.0 {
                    a = u;
                    ga = gu;
                    if side == -1 {
                        gb *= 0.5;
                    }
                    side = -1;
                } else {
                    b = u;
                    gb = gu;
                    if side == 1 {
                        ga *= 0.5;
                    }
                    side = 1;
                }
            }
            Some(b.exp())
        };
        for (&d, &b) in set.iter().zip(&base) {
            self.inv_mass[d] = b;
        }
        result
    }

    /// Blocks of coupled coordinates (one per sleeper slot with its rail harmonics; rail harmonics
    /// that touch no sleeper alone), their stiffness matrices, the explicit-integration
    /// conditioning of the rail torsion inertia, and the largest effective frequency.
    fn build_blocks(&mut self) {
        let nb = self.nb;
        let n = self.n_sleepers;
        let mut groups: Vec<Vec<usize>> = (0..n)
            .map(|slot| {
                (0..SLOT_DOF)
                    .map(|i| RAIL_BLOCKS * nb + i * n + slot)
                    .collect()
            })
            .collect();
        let mut coupled = vec![false; nb];
        for c in &self.layout.couplings {
            coupled[c.mode] = true;
            for blk in 0..RAIL_BLOCKS {
                groups[c.slot].push(blk * nb + c.mode);
            }
        }
        for (mode, &is_coupled) in coupled.iter().enumerate() {
            if !is_coupled {
                for blk in 0..RAIL_BLOCKS {
                    groups.push(vec![blk * nb + mode]);
                }
            }
        }
        for g in &mut groups {
            g.sort_unstable();
        }
        let kmats = self.block_matrices(&groups, false);
        let cmats = self.block_matrices(&groups, true);
        let cap = EFFECTIVE_OMEGA_CAP_PER_LIMIT * self.omega_lim;
        let mut omega_eff_max: f64 = 0.0;
        let mut blocks = Vec::with_capacity(groups.len());
        for ((dofs, k), c) in groups.into_iter().zip(kmats).zip(cmats) {
            let (_, _, mut w_eff) = self.block_rates(&dofs, &k, &c);
            if w_eff > cap {
                // NOTE: explicit-integration conditioning. The rail's polar inertia is small and the
                // fastener damping acts on it through the foot (lever a) and the reaction points
                // (±b); near the sleeper Nyquist wavelength the damping rate exceeds what Zhai's
                // method carries ((ωΔt)²/4 + λΔt < 1). Raise the generalised mass of some of this
                // block's rail harmonics by the least common factor that brings the block's
                // effective frequency to the cap, trying in turn: torsion harmonics at or beyond the
                // Nyquist harmonic, all harmonics there, all torsion harmonics, all harmonics.
                let rail: Vec<usize> = dofs
                    .iter()
                    .copied()
                    .filter(|&d| d < RAIL_BLOCKS * nb)
                    .collect();
                let is_torsion = |d: usize| (d / nb) % 3 == DIR_ROLL;
                let is_high = |d: usize| 2 * self.layout.mode_k[d % nb] >= n;
                let tries: [Vec<usize>; 4] = [
                    rail.iter()
                        .copied()
                        .filter(|&d| is_torsion(d) && is_high(d))
                        .collect(),
                    rail.iter().copied().filter(|&d| is_high(d)).collect(),
                    rail.iter().copied().filter(|&d| is_torsion(d)).collect(),
                    rail.clone(),
                ];
                for set in tries.iter().filter(|s| !s.is_empty()) {
                    if let Some(factor) = self.condition_block(&dofs, &k, &c, set, w_eff, cap) {
                        for &d in set {
                            let (dir, mode) = ((d / nb) % 3, d % nb);
                            // Each (dir, mode) appears once per rail; scale the shared mass once.
                            if d / nb < 3 {
                                self.modal_mass[dir][mode] *= factor;
                                self.conditioned[dir] += 1;
                            }
                        }
                        for &d in set {
                            self.inv_mass[d] = 1.0 / self.modal_mass[(d / nb) % 3][d % nb];
                        }
                        break;
                    }
                }
                w_eff = self.block_rates(&dofs, &k, &c).2;
            }
            omega_eff_max = omega_eff_max.max(w_eff);
            blocks.push(Block { dofs, stiffness: k });
        }
        self.blocks = blocks;
        self.omega_max = omega_eff_max;
    }
}

/// Dot product with four independent partial sums (vectorises; the order of summation is fixed,
/// so results are deterministic).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    let mut tail = 0.0;
    for (x, y) in ra.iter().zip(rb) {
        tail += x * y;
    }
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

/// Residual vertical/lateral flexibility at a point of the ring: Σ over harmonics of
/// (2/L)·(exact static flexibility − retained flexibility); the retained part is the bending
/// branch for k ≤ K and nothing beyond. The sum runs to K + 2·10⁴ with the 1/κ² tail added in closed
/// form.
fn residual_bending(sec: &TimoshenkoSection, length: f64, k_max: usize) -> f64 {
    let kappa = |k: usize| 2.0 * std::f64::consts::PI * k as f64 / length;
    let mut r = 0.0;
    for k in 1..=k_max {
        let kk = kappa(k);
        r += (1.0 / sec.static_stiffness_per_length(kk)
            - 1.0 / sec.bending_mode(kk).stiffness_per_length)
            * 2.0
            / length;
    }
    let k_end = k_max + 20_000;
    for k in k_max + 1..=k_end {
        r += 2.0 / (length * sec.static_stiffness_per_length(kappa(k)));
    }
    // NOTE: Σ_{k>k_end} (2/L)/(κGA·κ²) ≈ L/(2π²·κGA·k_end).
    r + length / (2.0 * std::f64::consts::PI.powi(2) * sec.kga * k_end as f64)
}

/// Residual torsional flexibility at a point: Σ_{k>K} (2/L)/(GK·κ²), rad/(N·m).
fn residual_torsion(sec: &TorsionSection, length: f64, k_max: usize) -> f64 {
    // NOTE: Σ_{k>K} 1/k² = ψ′(K+1), summed directly with a closed-form tail.
    let k_end = k_max + 20_000;
    let mut s = 0.0;
    for k in k_max + 1..=k_end {
        s += 1.0 / (k as f64 * k as f64);
    }
    s += 1.0 / k_end as f64;
    2.0 / length * s * (length / (2.0 * std::f64::consts::PI)).powi(2) / sec.gk
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Model;

    fn default_track(n: u32, cutoff: f64) -> BallastedTrack {
        let mut p = Model::default_model().track;
        p.window.sleepers_per_ring = n;
        p.window.mode_cutoff_per_nyquist = cutoff;
        BallastedTrack::new(&p, 0.7530, 83.33, [10.5, 8.0, -8.0, -10.5]).expect("valid track")
    }

    /// Deterministic pseudo-random numbers in [−1, 1) (no external crate).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn random_state(tr: &BallastedTrack, rng: &mut Lcg) -> (Vec<f64>, Vec<f64>) {
        let n = tr.n_dof();
        let q = (0..n).map(|_| 1e-4 * rng.next()).collect();
        let v = (0..n).map(|_| 1e-2 * rng.next()).collect();
        (q, v)
    }

    fn random_loads(rng: &mut Lcg) -> PerWheel<RailLoad> {
        let mut l = [[RailLoad::default(); 2]; 4];
        for w in l.iter_mut() {
            for s in w.iter_mut() {
                *s = RailLoad {
                    fy: 2e4 * rng.next(),
                    fz: 7e4 * (1.0 + 0.3 * rng.next()),
                    mx: 2e3 * rng.next(),
                };
            }
        }
        l
    }

    #[test]
    fn fourier_domain_forces_equal_physical_oracle() {
        for (n, cutoff) in [(32, 1.0), (32, 2.0), (33, 1.5), (16, 4.0)] {
            let mut tr = default_track(n, cutoff);
            let mut rng = Lcg(42 + n as u64);
            let (q, v) = random_state(&tr, &mut rng);
            let nd = tr.ring_dof;
            for ring in 0..2 {
                let r = ring * nd..(ring + 1) * nd;
                let mut f = vec![0.0; nd];
                tr.internal_forces(&q[r.clone()], &v[r.clone()], &mut f);
                let g = tr.internal_forces_physical(&q[r.clone()], &v[r]);
                let scale = g.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for i in 0..nd {
                    assert!(
                        (f[i] - g[i]).abs() <= 1e-9 * scale,
                        "N {n} cutoff {cutoff} ring {ring} dof {i}: {} vs {}",
                        f[i],
                        g[i]
                    );
                }
            }
        }
    }

    #[test]
    fn accelerations_with_loads_equal_physical_oracle() {
        let mut tr = default_track(32, 2.0);
        let mut rng = Lcg(7);
        let (q, v) = random_state(&tr, &mut rng);
        let loads = random_loads(&mut rng);
        let t = 0.0123;
        let mut a = vec![0.0; tr.n_dof()];
        tr.accelerations(t, &q, &v, &loads, &mut a);
        // Oracle: physical-domain internal forces, wheel loads by direct cos/sin.
        let nd = tr.ring_dof;
        let nb = tr.nb;
        let mut scale: f64 = 0.0;
        let mut oracle = vec![0.0; tr.n_dof()];
        for ring in 0..2 {
            let r = ring * nd..(ring + 1) * nd;
            let mut f = tr.internal_forces_physical(&q[r.clone()], &v[r]);
            for ws in 2 * ring..2 * ring + 2 {
                let x = tr.wheel_position_m(ws, t);
                for side in 0..2 {
                    let l = loads[ws][side];
                    for mode in 0..nb {
                        let ph = tr.layout.shape(mode, x, tr.length);
                        let o = side * 3 * nb;
                        f[o + mode] += l.fz * ph;
                        f[o + nb + mode] += l.fy * ph;
                        f[o + 2 * nb + mode] += l.mx * ph;
                    }
                }
            }
            for i in 0..nd {
                oracle[ring * nd + i] = f[i] * tr.inv_mass[i];
                scale = scale.max(oracle[ring * nd + i].abs());
            }
        }
        for i in 0..tr.n_dof() {
            assert!(
                (a[i] - oracle[i]).abs() <= 1e-9 * scale.max(1e-30),
                "dof {i}: {} vs {}",
                a[i],
                oracle[i]
            );
        }
    }

    #[test]
    fn zero_state_and_zero_loads_give_zero_accelerations() {
        let mut tr = default_track(32, 1.0);
        let n = tr.n_dof();
        let mut a = vec![1.0; n];
        let zero = vec![0.0; n];
        tr.accelerations(0.3, &zero, &zero, &[[RailLoad::default(); 2]; 4], &mut a);
        assert!(a.iter().all(|x| *x == 0.0));
    }

    #[test]
    fn stiffness_is_symmetric_and_block_diagonal() {
        let mut tr = default_track(32, 2.0);
        let k = tr.ring_stiffness();
        let nd = tr.ring_dof;
        let scale = k.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut in_block = vec![vec![false; nd]; nd];
        for b in &tr.blocks {
            for &r in &b.dofs {
                for &c in &b.dofs {
                    in_block[r][c] = true;
                }
            }
        }
        for r in 0..nd {
            for c in 0..nd {
                assert!(
                    (k[(r, c)] - k[(c, r)]).abs() <= 1e-12 * scale,
                    "asymmetric at {r},{c}"
                );
                if !in_block[r][c] {
                    assert!(k[(r, c)] == 0.0, "coupling outside the blocks at {r},{c}");
                }
            }
        }
        // Every coordinate in exactly one block.
        let mut count = vec![0; nd];
        for b in &tr.blocks {
            for &i in &b.dofs {
                count[i] += 1;
            }
        }
        assert!(count.iter().all(|&c| c == 1));
    }

    #[test]
    fn blocks_probed_together_equal_the_dense_matrix_bit_for_bit() {
        for cutoff in [1.0, 2.0] {
            let mut tr = default_track(32, cutoff);
            let groups: Vec<Vec<usize>> = tr.blocks.iter().map(|b| b.dofs.clone()).collect();
            for rates in [false, true] {
                let dense = tr.ring_matrix(rates);
                let blocks = tr.block_matrices(&groups, rates);
                for (g, m) in groups.iter().zip(&blocks) {
                    for (r, &dr) in g.iter().enumerate() {
                        for (c, &dc) in g.iter().enumerate() {
                            assert_eq!(m[(r, c)].to_bits(), dense[(dr, dc)].to_bits());
                        }
                    }
                }
                if !rates {
                    for (b, m) in tr.blocks.iter().zip(&blocks) {
                        assert_eq!(&b.stiffness, m);
                    }
                }
            }
        }
    }

    #[test]
    fn static_solution_is_in_equilibrium() {
        let mut tr = default_track(32, 2.0);
        let mut rng = Lcg(3);
        let loads = random_loads(&mut rng);
        let t = 0.0071;
        let q = tr.static_solution(t, &loads).expect("solvable track");
        let zero = vec![0.0; q.len()];
        let mut a = vec![0.0; q.len()];
        tr.accelerations(t, &q, &zero, &loads, &mut a);
        // Residual force relative to the applied generalised force.
        let f = tr.wheel_generalised_forces(t, &loads);
        let fmax = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..q.len() {
            let res = a[i] / tr.inv_mass[i % tr.ring_dof];
            assert!(res.abs() < 1e-8 * fmax, "dof {i}: residual {res}");
        }
        // Global vertical balance: subgrade reactions carry the total vertical load.
        for ring in 0..2 {
            let b = tr.ballast_displacements(ring, &q);
            let reaction: f64 = b.iter().map(|z| tr.sup.kf * (z[0] + z[1])).sum();
            let load: f64 = (2 * ring..2 * ring + 2)
                .map(|w| loads[w][0].fz + loads[w][1].fz)
                .sum();
            assert!(
                (reaction - load).abs() < 1e-9 * load,
                "{reaction} vs {load}"
            );
        }
    }

    /// Mirror y → −y: left and right rails swap, lateral and roll change sign, ballast L ↔ R.
    fn mirror_state(tr: &BallastedTrack, q: &[f64]) -> Vec<f64> {
        let nb = tr.nb;
        let nd = tr.ring_dof;
        let mut m = vec![0.0; q.len()];
        for ring in 0..2 {
            let b = ring * nd;
            for side in 0..2 {
                let (from, to) = (b + side * 3 * nb, b + (1 - side) * 3 * nb);
                for j in 0..nb {
                    m[to + j] = q[from + j];
                    m[to + nb + j] = -q[from + nb + j];
                    m[to + 2 * nb + j] = -q[from + 2 * nb + j];
                }
            }
            for slot in 0..tr.n_sleepers {
                let n = tr.n_sleepers;
                let o = b + RAIL_BLOCKS * nb + slot;
                m[o + S_Y * n] = -q[o + S_Y * n];
                m[o + S_Z * n] = q[o + S_Z * n];
                m[o + S_ROLL * n] = -q[o + S_ROLL * n];
                m[o + S_BL * n] = q[o + S_BR * n];
                m[o + S_BR * n] = q[o + S_BL * n];
            }
        }
        m
    }

    fn mirror_loads(l: &PerWheel<RailLoad>) -> PerWheel<RailLoad> {
        let mut m = *l;
        for w in 0..4 {
            for s in 0..2 {
                let o = l[w][1 - s];
                m[w][s] = RailLoad {
                    fy: -o.fy,
                    fz: o.fz,
                    mx: -o.mx,
                };
            }
        }
        m
    }

    #[test]
    fn mirrored_state_and_loads_give_mirrored_accelerations_and_motion() {
        let mut tr = default_track(32, 1.0);
        let mut rng = Lcg(11);
        let (q, v) = random_state(&tr, &mut rng);
        let loads = random_loads(&mut rng);
        let t = 0.05;
        let n = q.len();
        let mut a = vec![0.0; n];
        let mut am = vec![0.0; n];
        tr.accelerations(t, &q, &v, &loads, &mut a);
        let (qm, vm) = (mirror_state(&tr, &q), mirror_state(&tr, &v));
        tr.accelerations(t, &qm, &vm, &mirror_loads(&loads), &mut am);
        let a_m = mirror_state(&tr, &a);
        let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            assert!((am[i] - a_m[i]).abs() <= 1e-12 * scale, "dof {i}");
        }
        let mut m1 = [[RailMotion::default(); 2]; 4];
        let mut m2 = m1;
        tr.rail_motion(t, &q, &v, &mut m1);
        tr.rail_motion(t, &qm, &vm, &mut m2);
        for w in 0..4 {
            for s in 0..2 {
                let (x, y) = (m1[w][s], m2[w][1 - s]);
                assert!((x.z - y.z).abs() < 1e-15 && (x.y + y.y).abs() < 1e-15);
                assert!((x.roll + y.roll).abs() < 1e-15 && (x.vy + y.vy).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn symmetric_vertical_loads_give_no_lateral_motion_one_sided_load_does() {
        let tr = default_track(32, 1.0);
        let mut loads = [[RailLoad::default(); 2]; 4];
        for w in loads.iter_mut() {
            *w = [RailLoad {
                fy: 0.0,
                fz: 7e4,
                mx: 0.0,
            }; 2];
        }
        let t = 0.0;
        let q = tr.static_solution(t, &loads).expect("solvable track");
        let mut tr2 = tr.clone();
        let zero = vec![0.0; q.len()];
        let mut m = [[RailMotion::default(); 2]; 4];
        tr2.rail_motion(t, &q, &zero, &mut m);
        for w in 0..4 {
            for s in 0..2 {
                assert!(m[w][s].z > 0.5e-3 && m[w][s].z < 2e-3, "z = {}", m[w][s].z);
                assert!(m[w][s].y.abs() < 1e-15 && m[w][s].roll.abs() < 1e-15);
            }
        }
        for ring in 0..2 {
            for sl in tr.sleeper_displacements(ring, &q) {
                assert!(sl[0].abs() < 1e-15 && sl[2].abs() < 1e-15);
            }
        }
        // One rail loaded: the sleeper rolls, the seat points move unequally, the rail twists and
        // (through the lateral pad at the foot) moves sideways. This coupling is physical.
        let mut one = [[RailLoad::default(); 2]; 4];
        one[0][1].fz = 7e4;
        let q = tr.static_solution(t, &one).expect("solvable track");
        tr2.rail_motion(t, &q, &zero, &mut m);
        assert!(m[0][1].roll.abs() > 1e-7, "roll {}", m[0][1].roll);
        assert!(m[0][1].y.abs() > 1e-9, "lateral {}", m[0][1].y);
        // The other ring is untouched.
        assert!(m[2][1].z == 0.0 && m[3][0].z == 0.0);
    }

    #[test]
    fn reciprocity_of_static_deflections() {
        // Maxwell–Betti: deflection at wheel A under a unit load at B equals that at B under A.
        let mut tr = default_track(32, 2.0);
        let t = 0.0;
        let zero = vec![0.0; tr.n_dof()];
        let mut m = [[RailMotion::default(); 2]; 4];
        let mut la = [[RailLoad::default(); 2]; 4];
        la[0][0].fy = 1.0;
        let mut lb = [[RailLoad::default(); 2]; 4];
        lb[1][1].fz = 1.0;
        let qa = tr.static_solution(t, &la).expect("solvable track");
        tr.rail_motion(t, &qa, &zero, &mut m);
        let ab = m[1][1].z;
        let qb = tr.static_solution(t, &lb).expect("solvable track");
        tr.rail_motion(t, &qb, &zero, &mut m);
        let ba = m[0][0].y;
        assert!(ab.abs() > 1e-16, "coupling {ab}");
        assert!((ab - ba).abs() < 1e-9 * ab.abs(), "{ab} vs {ba}");
    }

    #[test]
    fn quasi_static_band_caps_the_frequency() {
        let t1 = default_track(32, 1.0);
        let t2 = default_track(32, 2.0);
        assert_eq!(t1.info().quasi_static_harmonics, [0, 0, 0]);
        assert!(t2.info().quasi_static_harmonics.iter().all(|&c| c > 0));
        // The explicit stability limit does not tighten with the quasi-static band.
        let (w1, w2) = (t1.max_angular_frequency(), t2.max_angular_frequency());
        assert!(w2 < 1.1 * w1, "ω_max {w1} → {w2}");
        assert!(w1 * 1e-4 < 1.5, "ω_max·Δt = {}", w1 * 1e-4);
    }

    #[test]
    fn rejects_a_ring_shorter_than_two_wheelbases() {
        let mut p = Model::default_model().track;
        p.window.sleepers_per_ring = 8;
        let e = BallastedTrack::new(&p, 0.753, 80.0, [10.5, 8.0, -8.0, -10.5]).unwrap_err();
        assert_eq!(e.key, "track.window.sleepers_per_ring");
    }
}

//! The hot path: rail motion under the wheels, and the accelerations of the track coordinates
//! (internal forces in the Fourier slot domain plus the wheel loads). No allocation here.

use super::{
    BallastedTrack, DIR_ROLL, DIR_Y, DIR_Z, RAIL_BLOCKS, SLOT_DOF, S_BL, S_BR, S_ROLL, S_Y, S_Z,
};
use crate::track::{PerWheel, RailLoad, RailMotion};
use multiversion::multiversion;

impl BallastedTrack {
    /// Rail motion under each wheel at time t, at the rail torsion centre (material velocity of the
    /// rail section). Also caches the mode-shape values at the wheel points for
    /// [`Self::accelerations`] at the same t.
    pub fn rail_motion(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut PerWheel<RailMotion>) {
        self.update_shapes(t);
        rail_motion_dispatched(self, q, v, out);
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
        accelerations_dispatched(self, q, v, loads, a);
    }

    /// Internal generalised forces of one ring (beam stiffness and supports, no wheel loads):
    /// f = −K·q − C·v, in the Fourier (slot) domain. The hot path: structure-of-arrays over the
    /// slots so that the support loop vectorises; the same physics as [`Supports::forces`] with the
    /// two vertical pad points combined into a seat force and a seat moment.
    pub(super) fn internal_forces(&mut self, qr: &[f64], vr: &[f64], f: &mut [f64]) {
        internal_forces_dispatched(self, qr, vr, f);
    }
}

// NOTE (CPU dispatch): the three kernels are compiled twice, for the x86-64 baseline (SSE2) and
// for AVX2 (`multiversion`, chosen once at run time by the CPU). FMA is not enabled and Rust does
// not reassociate floating-point operations, so both versions do the same IEEE operations in the
// same order: the results are bit-identical on every CPU (`tests.rs` compares them). Each body is
// `#[inline(always)]` into its dispatched wrapper and into the baseline wrappers of `baseline`.
// Measured (callgrind, 0.5 s ballasted run at 20 m/s): see the README's performance section.

#[multiversion(targets("x86_64+avx+avx2"))]
fn rail_motion_dispatched(
    tr: &BallastedTrack,
    q: &[f64],
    v: &[f64],
    out: &mut PerWheel<RailMotion>,
) {
    rail_motion_body(tr, q, v, out);
}

#[multiversion(targets("x86_64+avx+avx2"))]
fn accelerations_dispatched(
    tr: &mut BallastedTrack,
    q: &[f64],
    v: &[f64],
    loads: &PerWheel<RailLoad>,
    a: &mut [f64],
) {
    accelerations_body(tr, q, v, loads, a);
}

#[multiversion(targets("x86_64+avx+avx2"))]
fn internal_forces_dispatched(tr: &mut BallastedTrack, qr: &[f64], vr: &[f64], f: &mut [f64]) {
    internal_forces_body(tr, qr, vr, f);
}

#[inline(always)]
fn rail_motion_body(tr: &BallastedTrack, q: &[f64], v: &[f64], out: &mut PerWheel<RailMotion>) {
    let nb = tr.nb;
    for ws in 0..4 {
        let ring = ws / 2;
        let base = ring * tr.ring_dof;
        let sh = &tr.shapes[ws * nb..(ws + 1) * nb];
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

#[inline(always)]
fn accelerations_body(
    tr: &mut BallastedTrack,
    q: &[f64],
    v: &[f64],
    loads: &PerWheel<RailLoad>,
    a: &mut [f64],
) {
    let nb = tr.nb;
    for ring in 0..2 {
        let r = ring * tr.ring_dof..(ring + 1) * tr.ring_dof;
        let (qr, vr) = (&q[r.clone()], &v[r.clone()]);
        let ar = &mut a[r];
        internal_forces_body(tr, qr, vr, ar);
        for ws in 2 * ring..2 * ring + 2 {
            let sh = &tr.shapes[ws * nb..(ws + 1) * nb];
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
        for (ai, im) in ar.iter_mut().zip(&tr.inv_mass) {
            *ai *= im;
        }
    }
}

#[inline(always)]
fn internal_forces_body(tr: &mut BallastedTrack, qr: &[f64], vr: &[f64], f: &mut [f64]) {
    let nb = tr.nb;
    let n = tr.n_sleepers;
    // Beam stiffness (modal, diagonal).
    for blk in 0..RAIL_BLOCKS {
        let k = &tr.modal_stiffness[blk % 3];
        let o = blk * nb;
        for ((fj, kj), qj) in f[o..o + nb].iter_mut().zip(k).zip(&qr[o..o + nb]) {
            *fj = -kj * qj;
        }
    }
    // Rail displacement and rate at the seats per slot: `seat[(2·blk + 0|1)·n + slot]`, from
    // the contiguous runs of the mode layout.
    for blk in 0..RAIL_BLOCKS {
        let o = blk * nb;
        let (dq, dv) = tr.seat[2 * blk * n..(2 * blk + 2) * n].split_at_mut(n);
        // The first run covers every slot when K ≥ N/2: assign it, then add the rest.
        let runs = &tr.layout.runs;
        let first_full = runs[0] == (0, 0, n);
        if first_full {
            let g = &tr.layout.g[..n];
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
            let g = &tr.layout.g[pos0..pos0 + len];
            let (mq, mv) = (&qr[o + pos0..o + pos0 + len], &vr[o + pos0..o + pos0 + len]);
            let (sq, sv) = (&mut dq[slot0..slot0 + len], &mut dv[slot0..slot0 + len]);
            for i in 0..len {
                sq[i] += g[i] * mq[i];
                sv[i] += g[i] * mv[i];
            }
        }
    }
    // Supports, all slots at once.
    let sp = tr.sup;
    let off = RAIL_BLOCKS * nb;
    let seat = &tr.seat;
    let col = |i: usize| &seat[i * n..(i + 1) * n];
    let sq = |i: usize| &qr[off + i * n..off + (i + 1) * n];
    let sv = |i: usize| &vr[off + i * n..off + (i + 1) * n];
    let (yq, zq, pq, blq, brq) = (sq(S_Y), sq(S_Z), sq(S_ROLL), sq(S_BL), sq(S_BR));
    let (yv, zv, pv, blv, brv) = (sv(S_Y), sv(S_Z), sv(S_ROLL), sv(S_BL), sv(S_BR));
    let lambda = &tr.lambda[..n];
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
    let mut fr_it = tr.seat_force.chunks_exact_mut(n);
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
        let fr = &tr.seat_force[blk * n..(blk + 1) * n];
        for &(slot0, pos0, len) in &tr.layout.runs {
            let g = &tr.layout.g[pos0..pos0 + len];
            let (fm, fs) = (&mut f[o + pos0..o + pos0 + len], &fr[slot0..slot0 + len]);
            for i in 0..len {
                fm[i] += g[i] * fs[i];
            }
        }
    }
}

/// Dot product with four independent partial sums (vectorises; the order of summation is fixed,
/// so results are deterministic).
#[inline(always)]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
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

/// The kernels compiled for the baseline target only, to check the dispatched ones against.
#[cfg(test)]
pub(super) mod baseline {
    use super::*;

    /// [`BallastedTrack::rail_motion`] without dispatch (shapes already at t).
    pub(in crate::track::ballasted) fn rail_motion(
        tr: &BallastedTrack,
        q: &[f64],
        v: &[f64],
        out: &mut PerWheel<RailMotion>,
    ) {
        rail_motion_body(tr, q, v, out);
    }

    /// [`BallastedTrack::accelerations`] without dispatch (shapes already at t).
    pub(in crate::track::ballasted) fn accelerations(
        tr: &mut BallastedTrack,
        q: &[f64],
        v: &[f64],
        loads: &PerWheel<RailLoad>,
        a: &mut [f64],
    ) {
        accelerations_body(tr, q, v, loads, a);
    }
}

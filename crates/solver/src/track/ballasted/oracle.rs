//! Test oracles: the same physics evaluated the plain way (sleepers in physical space, direct
//! mode-shape sums, support forces point by point, dense matrices by probing), to check the hot
//! path against.

use nalgebra::DMatrix;

use super::layout::ModeLayout;
use super::supports::Supports;
use super::{
    BallastedTrack, DIR_ROLL, DIR_Y, DIR_Z, RAIL_BLOCKS, SLOT_DOF, S_BL, S_BR, S_ROLL, S_Y, S_Z,
};

impl ModeLayout {
    /// Value of the mode at position `p` at ring coordinate x (direct evaluation).
    pub(super) fn shape(&self, p: usize, x: f64, length: f64) -> f64 {
        let th = 2.0 * std::f64::consts::PI * self.mode_k[p] as f64 * x / length;
        if self.mode_sin[p] {
            th.sin()
        } else {
            th.cos()
        }
    }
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
}

impl BallastedTrack {
    /// Internal generalised forces of one ring evaluated in the physical domain: sleepers in
    /// physical space (inverse DFT), rail displacement at each sleeper by direct mode-shape sums,
    /// explicit neighbour shear. Test oracle for [`Self::internal_forces`].
    pub(super) fn internal_forces_physical(&self, qr: &[f64], vr: &[f64]) -> Vec<f64> {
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
    pub(super) fn ring_matrix(&mut self, rates: bool) -> DMatrix<f64> {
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
    pub(super) fn ring_stiffness(&mut self) -> DMatrix<f64> {
        self.ring_matrix(false)
    }
}

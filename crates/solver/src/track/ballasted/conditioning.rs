//! The blocks of coupled coordinates, their stiffness matrices for the static solve, and the
//! conditioning of the rail inertia for the explicit integrator (see the module docs of
//! [`super`]).

use nalgebra::DMatrix;

use super::static_solve::Block;
use super::{BallastedTrack, DIR_ROLL, RAIL_BLOCKS, SLOT_DOF};
use crate::roots::Illinois;

/// Cap of every block's Zhai-effective frequency λ + √(λ² + ω²), as a multiple of ω_lim (the
/// free-rail frequency at the sleeper Nyquist wavenumber); see the module docs.
const EFFECTIVE_OMEGA_CAP_PER_LIMIT: f64 = 2.0;

impl BallastedTrack {
    /// The stiffness (`rates = false`) or damping (`rates = true`) matrix of each block of
    /// coordinates in `groups` (each sorted), probed for all blocks at once: probe c sets the c-th
    /// coordinate of every block to 1, and block g's column c is −f on its own coordinates.
    ///
    /// NOTE: no force of one block depends on another block's coordinates (the slot domain
    /// decouples them; `stiffness_is_symmetric_and_block_diagonal` checks the exact zeros), so
    /// each entry is computed from the same terms as with a single unit coordinate, bit for bit:
    /// as many probes as the largest block has coordinates (≈ 17) instead of one per coordinate
    /// of the ring (≈ 550).
    pub(super) fn block_matrices(
        &mut self,
        groups: &[Vec<usize>],
        rates: bool,
    ) -> Vec<DMatrix<f64>> {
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
            let mut br = Illinois::new(a, ga, b, gb);
            while br.width() > 1e-2 {
                let mut u = br.secant();
                if !(u > br.lo() && u < br.hi()) {
                    u = 0.5 * (br.lo() + br.hi());
                }
                let gu = eff(self, u.exp()) - cap;
                br.update(u, gu);
            }
            Some(br.hi().exp())
        };
        for (&d, &b) in set.iter().zip(&base) {
            self.inv_mass[d] = b;
        }
        result
    }

    /// Blocks of coupled coordinates (one per sleeper slot with its rail harmonics; rail harmonics
    /// that touch no sleeper alone), their stiffness matrices, the explicit-integration
    /// conditioning of the rail torsion inertia, and the largest effective frequency.
    pub(super) fn build_blocks(&mut self) {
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
            if w_eff > cap && self.inertia == super::Inertia::Conditioned {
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

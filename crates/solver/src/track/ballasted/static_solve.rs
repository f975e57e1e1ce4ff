//! The static state under given wheel loads: a direct solve block by block.

use nalgebra::{DMatrix, DVector};

use super::BallastedTrack;
use crate::track::{PerWheel, RailLoad};

/// A block of coupled coordinates (within one ring) with its stiffness matrix, for the direct
/// static solve.
#[derive(Debug, Clone)]
pub(super) struct Block {
    pub(super) dofs: Vec<usize>,
    pub(super) stiffness: DMatrix<f64>,
}

impl BallastedTrack {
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
                            "the track cannot carry the wheel loads: its static stiffness is \
                             singular (check the stiffnesses and section properties under \
                             track.rail, track.fastener, track.sleeper and track.ballast)",
                        )
                    })?;
                for (k, &i) in b.dofs.iter().enumerate() {
                    q[base + i] = x[k];
                }
            }
        }
        Ok(q)
    }

    /// Generalised forces of the wheel loads at time t on all track coordinates.
    pub(super) fn wheel_generalised_forces(&self, t: f64, loads: &PerWheel<RailLoad>) -> Vec<f64> {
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
}

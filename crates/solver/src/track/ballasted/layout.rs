//! Where each rail harmonic sits in the state, how it couples to the sleeper slots, and the mode
//! shapes at the wheel points.

use super::BallastedTrack;

/// One rail harmonic's coupling to a sleeper slot: rail displacement at the seats in slot `slot`
/// = Σ g·q_mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Coupling {
    pub(super) mode: usize,
    pub(super) slot: usize,
    pub(super) g: f64,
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
pub(super) struct ModeLayout {
    /// Position of cos k (k = 0: the constant) and of sin k (unused for k = 0).
    pub(super) pos_cos: Vec<usize>,
    pub(super) pos_sin: Vec<usize>,
    /// Harmonic number and sin flag of each position.
    pub(super) mode_k: Vec<usize>,
    pub(super) mode_sin: Vec<bool>,
    /// Coupling coefficient of each position to its slot (0 if none).
    pub(super) g: Vec<f64>,
    /// Contiguous runs (first slot, first position, length).
    pub(super) runs: Vec<(usize, usize, usize)>,
    /// All couplings, by position.
    pub(super) couplings: Vec<Coupling>,
}

/// A rail mode before layout: harmonic k, sin (else cos), and its slot and coefficient if any.
type ModeSpec = (usize, bool, Option<(usize, f64)>);

impl ModeLayout {
    pub(super) fn new(n: usize, k_max: usize) -> Self {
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
}

impl BallastedTrack {
    /// Mode-shape values (1, cos κ_k·x, sin κ_k·x at their layout positions) at x, by the
    /// angle-addition recurrence.
    pub(super) fn shapes_at(&self, x: f64, out: &mut [f64]) {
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

    pub(super) fn update_shapes(&mut self, t: f64) {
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
}

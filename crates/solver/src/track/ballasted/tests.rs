use super::*;
use crate::track::{PerWheel, RailLoad, RailMotion};
use crate::Model;

fn default_track(n: u32, cutoff: f64) -> BallastedTrack {
    let mut p = Model::default_model().track;
    p.window.sleepers_per_ring = n;
    p.window.mode_cutoff_per_nyquist = cutoff;
    BallastedTrack::new(&p, 0.7530, 83.33, [10.5, 8.0, -8.0, -10.5]).expect("valid track")
}

/// Deterministic pseudo-random numbers in [−1, 1) (no external crate).
pub(super) struct Lcg(pub(super) u64);
impl Lcg {
    pub(super) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

pub(super) fn random_state(tr: &BallastedTrack, rng: &mut Lcg) -> (Vec<f64>, Vec<f64>) {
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

#[test]
fn the_dispatched_kernels_give_the_bits_of_the_baseline_build() {
    // The hot kernels run as AVX2 code where the CPU has it (`forces.rs`, CPU dispatch); they
    // must give the same bits as the baseline (SSE2) compilation, so that results do not depend
    // on the machine. Default track, random state with exact zeros of both signs, random loads,
    // at several times (shape phases).
    let m = Model::default_model().track;
    let mut tr = default_track(m.window.sleepers_per_ring, m.window.mode_cutoff_per_nyquist);
    let mut rng = Lcg(7);
    let (mut q, v) = random_state(&tr, &mut rng);
    for (i, x) in q.iter_mut().enumerate() {
        if i % 5 == 0 {
            *x = if i % 2 == 0 { 0.0 } else { -0.0 };
        }
    }
    let loads = random_loads(&mut rng);
    let n = tr.n_dof();
    let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    for k in 0..5 {
        let t = 0.0123 * k as f64;
        let (mut a1, mut a2) = (vec![0.0; n], vec![0.0; n]);
        tr.accelerations(t, &q, &v, &loads, &mut a1);
        super::forces::baseline::accelerations(&mut tr, &q, &v, &loads, &mut a2);
        assert!(same(&a1, &a2), "accelerations at t = {t}");
        let (mut m1, mut m2) = (PerWheel::default(), PerWheel::default());
        tr.rail_motion(t, &q, &v, &mut m1);
        super::forces::baseline::rail_motion(&tr, &q, &v, &mut m2);
        for ws in 0..4 {
            for side in 0..2 {
                let (x, y) = (m1[ws][side], m2[ws][side]);
                let bits =
                    |r: RailMotion| [r.y, r.z, r.roll, r.vy, r.vz, r.vroll].map(f64::to_bits);
                assert_eq!(
                    bits(x),
                    bits(y),
                    "rail motion at t = {t}, wheelset {ws}, side {side}"
                );
            }
        }
    }
}

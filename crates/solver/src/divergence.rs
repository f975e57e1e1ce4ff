//! Divergence checks of a run's state (SPEC §3.5: a diverged run is reported, never turned into
//! numbers): non-finite values and states beyond physical bounds.

use crate::vehicle::{dof, ix, N_BODIES, N_DOF};

/// The track state (over a thousand coordinates) is checked for non-finite values every this
/// many steps; the vehicle every step. A non-finite track reaches the vehicle through the contact
/// within a step, so this delays no detection that matters.
pub(crate) const TRACK_CHECK_EVERY: u64 = 16;

/// NaN or a state beyond physical bounds (the track part only if `track`).
pub(crate) fn diverged(q: &[f64], v: &[f64], track: bool) -> Option<String> {
    if let Some(i) = q[..N_DOF]
        .iter()
        .chain(&v[..N_DOF])
        .position(|x| !x.is_finite())
    {
        return Some(format!(
            "non-finite vehicle state (coordinate {})",
            i % N_DOF
        ));
    }
    if track && (!all_finite(&q[N_DOF..]) || !all_finite(&v[N_DOF..])) {
        return Some("non-finite track state".into());
    }
    for b in 0..N_BODIES {
        let y = q[ix(b, dof::Y)].abs();
        let z = q[ix(b, dof::Z)].abs();
        let roll = q[ix(b, dof::ROLL)].abs();
        if y > 1.0 || z > 1.0 || roll > 1.0 {
            return Some(format!(
                "body {b} beyond physical bounds (|y| or |z| > 1 m or |roll| > 1 rad)"
            ));
        }
    }
    None
}

/// Whether every value is finite. A branch-free OR over the exponent bits (all ones for ±∞ and
/// NaN), which the compiler vectorizes: this runs over the whole track state at every step.
fn all_finite(x: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    x.iter().fold(0u64, |bad, v| {
        bad | u64::from(v.to_bits() & EXPONENT == EXPONENT)
    }) == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_finds_nan_and_infinities_anywhere() {
        let mut x = vec![0.0, -1.5e300, 1e-310, f64::MAX, -0.0];
        assert!(all_finite(&x));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for i in 0..x.len() {
                let keep = x[i];
                x[i] = bad;
                assert!(!all_finite(&x), "{bad} at {i}");
                x[i] = keep;
            }
        }
        assert!(all_finite(&[]));
    }
}

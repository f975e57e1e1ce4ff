//! On a curve the summary names each side it mentions as the inner or the outer one (SPEC §3.8:
//! "criteria name the inner and outer side"): `w1 L` becomes `w1 L (inner)` on a left curve,
//! `bogie 2 R side` becomes `bogie 2 R side (outer)`. The criteria still judge the windward side;
//! the name says which side of the curve that is. Places without a side (`axle 3`, `bogie 1`,
//! `vehicle`) are left as they are. Tangent track is never touched. [`name_sides`] is applied
//! to a finished run's summary by its caller (`xwind simulate`); a sweep's journal records no
//! places.

use crate::outcome::{RunStatus, Summary};

/// `place` with `(inner)` or `(outer)` appended when it ends in a side (`L`, `R`, `L side`,
/// `R side`); `inner` is the inner side (0 left, 1 right).
pub fn with_curve_side(place: &str, inner: usize) -> String {
    let words: Vec<&str> = place.split_whitespace().collect();
    let side = match words.as_slice() {
        [.., s, "side"] | [.., s] => match *s {
            "L" => Some(0),
            "R" => Some(1),
            _ => None,
        },
        [] => None,
    };
    match side {
        Some(s) if words.len() > 1 => {
            format!("{place} ({})", if s == inner { "inner" } else { "outer" })
        }
        _ => place.to_string(),
    }
}

/// On a curve (`summary.curve`), name the curve side of every place in `summary` (criteria,
/// the raw criteria beside filtered ones, derailment, the run's status); on tangent track nothing. `xwind simulate` calls it on the
/// summary it writes and prints.
// NOTE: called by the caller of `simulate`, not inside it: any call added to the run's code in
// `simulate.rs` (tried in `finish`, in `simulate_until`, with and without `#[inline(never)]`)
// moved tangent track's results by ≈ 1e-7 relative (other inlining of the hot path, the
// golden baseline no longer byte-identical).
pub fn name_sides(summary: &mut Summary) {
    let Some(inner) = summary
        .curve
        .as_ref()
        .map(|c| usize::from(c.inner_side == "right"))
    else {
        return;
    };
    let name = |p: &mut String| *p = with_curve_side(p, inner);
    let raw = summary.criteria_raw.iter_mut().flat_map(|m| m.values_mut());
    for c in summary.criteria.values_mut().chain(raw) {
        if let Some(p) = c.location.as_mut() {
            name(p);
        }
    }
    if let Some(w) = summary.derailment.wheel.as_mut() {
        name(w);
    }
    if let Some(l) = summary.derailment.wheel_lift_exceeded.as_mut() {
        name(&mut l.wheel);
    }
    if let RunStatus::Derailed { wheel, .. } = &mut summary.outcome {
        name(wheel);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_are_named_inner_or_outer_and_other_places_are_left_alone() {
        // Left curve: the left rail is the inner one.
        assert_eq!(with_curve_side("w1 L", 0), "w1 L (inner)");
        assert_eq!(with_curve_side("w4 R", 0), "w4 R (outer)");
        assert_eq!(
            with_curve_side("bogie 2 R side", 0),
            "bogie 2 R side (outer)"
        );
        assert_eq!(
            with_curve_side("bogie 1 L side", 1),
            "bogie 1 L side (outer)"
        );
        assert_eq!(with_curve_side("w2 R", 1), "w2 R (inner)");
        for p in ["axle 3", "bogie 1", "vehicle", "", "R"] {
            assert_eq!(with_curve_side(p, 0), p);
        }
    }
}

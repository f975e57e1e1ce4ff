//! The settle: a zone's gap minimum near a sample, as the bracketed root of dg/dy_w, and the choice
//! among several settled candidates.

use super::trace::Trace;
use super::{ContactGeometry, GapPoint, PoseCtx, COMPETE_GAP, SETTLE_GAP};
use crate::roots::Illinois;

impl ContactGeometry {
    /// The zone minimum near sample `x0` (scan step `step`): the root of g' bracketed by the
    /// neighbouring samples, by the Illinois method on the exact derivative; a bracket without a
    /// sign change gives its lower end. None when the minimum is the zone's edge toward the other
    /// zone (not a contact of this zone).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn settle(
        &self,
        c: &PoseCtx,
        zone: usize,
        x0: f64,
        step: f64,
        zlo: f64,
        zhi: f64,
        lo: f64,
        hi: f64,
    ) -> Option<GapPoint> {
        let (lo_b, hi_b) = ((x0 - step).max(zlo), (x0 + step).min(zhi));
        let mid = x0.clamp(lo_b, hi_b);
        let ev = |x: f64| self.gap_slope(c, x);
        let (pa, pm, pb) = (ev(lo_b), ev(mid), ev(hi_b));
        let mut best = [(lo_b, pa), (mid, pm), (hi_b, pb)]
            .into_iter()
            .min_by(|u, v| u.1 .0.total_cmp(&v.1 .0))
            .map(|(x, p)| (x, p.0, p.2, p.3))
            .expect("three samples");
        // A sign change of g' from − to + brackets the minimum: left half first, then right; if
        // neither half has one (a second shallow extremum inside, as in the conformal LMA throat),
        // the interval is subdivided and the lowest bracketing sub-interval taken.
        let mut bracket = if pa.1 < 0.0 && pm.1 > 0.0 {
            Some((lo_b, pa.1, mid, pm.1))
        } else if pm.1 < 0.0 && pb.1 > 0.0 {
            Some((mid, pm.1, hi_b, pb.1))
        } else {
            None
        };
        // NOTE: when all three samples are more than SETTLE_GAP from the rail, vertically and in
        // the normal-scaled measure of the scan, the subdivision is skipped: no hidden valley
        // between samples 2 mm apart can reach the rail (the normal distance along a profile
        // curves at most by ~1/(10 mm), a dip of ~0.05 mm between samples), and the zone carries
        // no force.
        let far = |p: &(f64, f64, Trace, f64)| {
            p.0 > SETTLE_GAP && p.0 * self.rail_cos_fast(p.3) > SETTLE_GAP
        };
        if bracket.is_none() && hi_b > lo_b && !(far(&pa) && far(&pm) && far(&pb)) {
            const SUB: usize = 8;
            let h = (hi_b - lo_b) / SUB as f64;
            let mut prev = (lo_b, pa);
            let mut lowest = f64::INFINITY;
            for k in 1..=SUB {
                let x = lo_b + h * k as f64;
                let p = if k == SUB { pb } else { ev(x) };
                if p.0 < best.1 {
                    best = (x, p.0, p.2, p.3);
                }
                let (x0, p0) = prev;
                if p0.1 < 0.0 && p.1 > 0.0 && p0.0.min(p.0) < lowest {
                    lowest = p0.0.min(p.0);
                    bracket = Some((x0, p0.1, x, p.1));
                }
                prev = (x, p);
            }
        }
        if let Some((a, da, b, db)) = bracket {
            let mut br = Illinois::new(a, da, b, db);
            for _ in 0..40 {
                let x = br.secant().clamp(br.lo(), br.hi());
                let (g, d, t, yl) = ev(x);
                if g < best.1 {
                    best = (x, g, t, yl);
                }
                if br.width() < 1e-9 || d.abs() < 1e-13 {
                    break;
                }
                br.update(x, d);
            }
        }
        let (x, g, t, yl) = best;
        let edge = self.zone_split;
        let at_inner_edge = (x - edge).abs() < 1e-9 && edge > lo && edge < hi;
        if at_inner_edge {
            return None;
        }
        Some(self.point(c, zone, x, g, t, yl))
    }
}

/// The deepest of several settled candidates, with the location of a competing minimum (another
/// basin, more than 1 mm away, less than [`COMPETE_GAP`] shallower) in `alt_y`.
pub(super) fn choose_with_alternative(found: &[Option<GapPoint>]) -> Option<GapPoint> {
    let mut best: Option<GapPoint> = None;
    for p in found.iter().flatten() {
        if best.is_none_or(|b| p.gap < b.gap) {
            best = Some(*p);
        }
    }
    let mut b = best?;
    let mut alt: Option<GapPoint> = None;
    for p in found.iter().flatten() {
        if (p.wheel_y - b.wheel_y).abs() > 1e-3
            && p.gap < b.gap + COMPETE_GAP
            && alt.is_none_or(|a| p.gap < a.gap)
        {
            alt = Some(*p);
        }
    }
    b.alt_y = alt.map_or(f64::NAN, |a| a.wheel_y);
    Some(b)
}

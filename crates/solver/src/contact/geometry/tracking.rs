//! Tracking between scans: each zone's minimum re-found near where it was at the previous step.

use super::settle::choose_with_alternative;
use super::{ContactGeometry, GapPoint, PoseCtx, MAX_POINTS, SETTLE_GAP, TRACK_BRACKET};

impl ContactGeometry {
    /// One Newton step on g' from the previous minimum `x0` (which moves by micrometres per
    /// step): accepted if it stays within the tracking bracket and does not raise the gap;
    /// otherwise None (the caller falls back to the bracketed search).
    fn newton_step(
        &self,
        c: &PoseCtx,
        zone: usize,
        x0: f64,
        zlo: f64,
        zhi: f64,
    ) -> Option<GapPoint> {
        if x0 <= zlo || x0 >= zhi {
            return None;
        }
        let h = 1e-6;
        let (g0, d0, _, _) = self.gap_slope(c, x0);
        let (_, d1, _, _) = self.gap_slope(c, x0 + h);
        let d2 = (d1 - d0) / h;
        if d2.is_nan() || d2 <= 0.0 {
            return None;
        }
        let x = x0 - d0 / d2;
        if (x - x0).abs() > TRACK_BRACKET || x <= zlo || x >= zhi {
            return None;
        }
        let (g, _, t, yl) = self.gap_slope(c, x);
        if g > g0 + 1e-12 {
            return None;
        }
        Some(self.point(c, zone, x, g, t, yl))
    }

    /// The contact candidates tracked from the previous step's points `prev` without a new scan:
    /// each zone's minimum is re-found within ±0.5 mm of where it was. Used between full scans:
    /// between scans a zone's minimum moves by micrometres, and a basin switch in a conformal zone
    /// or a far zone closing in is picked up by the next scan, within a fraction of a millisecond.
    pub fn track_minima(
        &self,
        c: &PoseCtx,
        prev: &[GapPoint],
        out: &mut [GapPoint; MAX_POINTS],
    ) -> usize {
        let c = *c;
        let Some((lo, hi)) = self.scan_range(&c) else {
            return 0;
        };
        let mut n = 0;
        for p in prev {
            let (zlo, zhi) = self.zone_bounds(p.zone, lo, hi);
            if zhi <= zlo {
                continue;
            }
            // NOTE: a point without a minimum near it (Newton finds no convex valley: a flange
            // standing off the rail, its trace line over the rail's gauge side) that is more than
            // SETTLE_GAP = 1 mm from the rail, vertically and in the normal-scaled measure of the
            // scan, is kept where it is, re-evaluated: before it could close that gap the relative
            // pose moves by more than the rescan thresholds of the caller (0.1 mm, 0.2 mrad), and
            // the next scan looks at the whole zone again. Nearer points are always refined: a
            // point far from the rail in the vertical can be close in the normal direction on a
            // steep flank. A competing basin is tracked as well.
            let far = |x: f64| {
                let (g, t, yl) = self.gap_at(&c, x);
                let q = self.point(&c, p.zone, x, g, t, yl);
                (g > SETTLE_GAP && g * q.cos_delta > SETTLE_GAP).then_some(q)
            };
            let follow = |x: f64| {
                self.newton_step(&c, p.zone, x, zlo, zhi)
                    .or_else(|| far(x.clamp(zlo, zhi)))
                    .or_else(|| self.settle(&c, p.zone, x, TRACK_BRACKET, zlo, zhi, lo, hi))
            };
            let main = follow(p.wheel_y);
            let found = if p.alt_y.is_nan() {
                main
            } else {
                choose_with_alternative(&[main, follow(p.alt_y)])
            };
            if let Some(q) = found {
                out[n] = q;
                n += 1;
            }
        }
        if n == 2 && out[1].gap < out[0].gap {
            out.swap(0, 1);
        }
        n
    }
}

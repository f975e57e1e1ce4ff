//! The interpenetration strip of a zone (opt-in normal law `contact.normal_law: "strip"`): the
//! contact point, angle, radius and curvatures taken as load-weighted means over the strip where
//! the wheel and rail profiles interpenetrate, instead of at the zone's deepest point.
//!
//! NOTE (why): in the near-conformal LMA/CHN60 pair a zone can hold two competing gap minima. The
//! zone's penetration (its smallest gap) is continuous in the pose, but its argmin — and with it
//! the contact point, angle and rolling radius — jumps when the deeper basin changes, and the
//! lateral force jumps by kN (issue 17 part 2). Means over the strip are continuous in the pose by
//! construction: they are sums over a *fixed* grid of wheel coordinates of weights that are
//! continuous in the sampled gaps and vanish at the strip's edges.
//!
//! NOTE (the strip, after Kik & Piotrowski): following the virtual-penetration idea of Piotrowski
//! & Kik (2008, "A simplified model of wheel/rail contact mechanics for non-Hertzian problems and
//! its application in rail vehicle dynamic simulations", Vehicle System Dynamics 46, 27–48;
//! RECALLED, not read here), the strip is where the gap g(y_w) lies less than ε·δ above the
//! strip's smallest gap g_min (δ = −g_min the vertical penetration), with ε = 0.55 (RECALLED: KP's
//! value of the virtual-penetration factor, quoted from memory). At a wheel coordinate inside the
//! strip the interpenetration of the displaced profiles in the rolling direction has the
//! semi-length L(y) = √(2·r(y)·(g_min + ε·δ − g(y))) (the wheel circle of radius r against the
//! straight rail), and KP's pressure p₀·√(1 − x²/L²) gives a line load ∝ L(y). The weights are
//! therefore w(y) = √(r(y)·(g_min + ε·δ − g(y))⁺): zero at the strip's edges, continuous in the
//! pose.
//!
//! What is *not* KP here: the normal force stays the paper's Hertz law (Eqs. 24–25), on the
//! penetration −g_min·cos δ̄ with the strip's mean cos δ̄ (continuous in the pose; on one basin it
//! is the point law's −g_min·cos δ to second order). NOTE: the strip's largest −g(y)·cos δ(y) was
//! tried first; it overestimates the normal penetration of a deep flange interpenetration (−g·cos δ
//! holds only for small gaps) and raised the landing forces by ≈ 40 %. The creep forces stay
//! Kalker/Shen–Hedrick–Elkins on a Hertz ellipse from the strip's mean curvature sum. For one narrow
//! smooth basin (tread contact of normal running) the strip is symmetric about the minimum to first
//! order and the means reduce to the point values; a test checks it.
//!
//! NOTE (sampling): the grid nodes are fixed wheel coordinates, every 0.25 mm in the flange zone
//! and every 1 mm in the tread zone, over the whole scan range, so that a second basin enters the
//! strip with zero weight wherever it is (a window moving with the minimum would cut a wide
//! conformal strip at a moving edge). A cheap pass with the scan's sampled gap selects the
//! segments that can reach the strip (`SELECT_MARGIN` above the threshold, or on the flange
//! `SELECT_NORMAL` in the normal-scaled gap); only those are evaluated exactly (gap and dg/dy_w).
//! Within a segment the gap is the cubic Hermite interpolant of the two nodes' (g, g'), sampled at
//! `SUB` fixed midpoints, so that a narrow flange strip (≈ ±0.8 mm) is still resolved; the point
//! attributes are interpolated linearly between the nodes.
//!
//! Limits: the strip does not remove the discontinuities of the point *set* (a zone minimum born
//! or dropped while it penetrates, as in the point law), and where a tread and a flange point are
//! both loaded their strips are their own zones'. Cost: 2.4× the instructions of the point law on
//! the default run (report of the `strip` helper, issue 17). Known defect in flange contact: see
//! `docs/DESIGN-NOTES.md` ("the strip normal law").

use super::{ContactGeometry, GapPoint, PoseCtx};

/// Grid step of the strip along the wheel profile, m.
pub(super) const STRIP_STEP: f64 = 0.25e-3;

/// Virtual-penetration factor ε of the strip (RECALLED: Piotrowski & Kik 2008, ε ≈ 0.55).
const EPSILON: f64 = 0.55;

/// Segments whose sampled nodes both lie more than this above the strip threshold are skipped, m:
/// it covers the dip of the gap between two nodes (≈ g''·h²/8: 0.4 µm on the tread, g'' ≈ 3 1/m
/// at h = 1 mm; on the flange see `SELECT_NORMAL`) and the scan's sampled-gap error (< 0.1 µm).
const SELECT_MARGIN: f64 = 20.0e-6;

/// Flange segments are also evaluated when a node is nearer the rail than this in the
/// normal-scaled sampled gap, m.
const SELECT_NORMAL: f64 = 50.0e-6;

/// The tread zone's grid takes every this many fine samples.
const TREAD_STRIDE: i64 = 4;

/// Midpoint samples per grid segment.
const SUB: usize = 8;

/// Number of averaged attributes.
const NA: usize = 14;

/// A node of the strip: (g, g', attributes).
type Node = (f64, f64, [f64; NA]);

/// A selected segment: its length, its two nodes and the interpolated gaps at its midpoints.
type Segment = (f64, Node, Node, [f64; SUB]);

thread_local! {
    /// The work list of [`ContactGeometry::strip_point`], kept per thread so that a contact
    /// evaluation does not allocate (SPEC §9: no allocation in the time-step loop).
    static SEGMENTS: std::cell::RefCell<Vec<Segment>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The attributes of a contact point that the strip averages.
fn attrs(p: &GapPoint) -> [f64; NA] {
    [
        p.wheel_y,
        p.r[0],
        p.r[1],
        p.r[2],
        p.p[0],
        p.p[1],
        p.p[2],
        p.rail_y,
        p.normal[1],
        p.normal[2],
        p.radius,
        p.wheel_slope,
        p.wheel_curvature + p.rail_curvature,
        p.cos_delta,
    ]
}

impl ContactGeometry {
    /// The strip's grid nodes: every `STRIP_STEP` up to the zone split (flange), every
    /// `TREAD_STRIDE`-th beyond it (tread). Built once with the geometry.
    pub(super) fn strip_nodes(&self) -> Vec<[f64; 3]> {
        let h = STRIP_STEP;
        let k0 = (self.wheel.table.y_min() / h).ceil() as i64;
        let k1 = (self.wheel.table.y_max() / h).floor() as i64;
        (k0..=k1)
            .filter(|k| *k as f64 * h <= self.zone_split || k.rem_euclid(TREAD_STRIDE) == 0)
            .map(|k| {
                let y = k as f64 * h;
                let p = self.wheel.table.eval(y);
                [y, p.z, p.dz]
            })
            .collect()
    }

    /// The strip-mean contact point of the zone point `gp` (a zone's minimum, settled or tracked):
    /// zone and competing basin as `gp`, the gap the strip's sampled minimum (continuous in the
    /// pose), every other attribute the load-weighted mean over the interpenetration strip around
    /// it; the penetration −gap·cos δ̄ then uses the strip's mean cos δ̄. A point that does not penetrate, or a strip narrower than the sampling resolution
    /// (a force of a few newtons), is returned unchanged.
    ///
    /// NOTE (zones): with `whole` (no other point of the wheel penetrates) the strip spans both
    /// zones, so that a minimum moving across the zone split (its point changes zone) keeps the
    /// same strip. With two penetrating points (two-point contact) each strip is its own zone's;
    /// the switch happens when the second point starts to penetrate, where the first strip has no
    /// weight in the second point's zone unless the two are one merged region.
    pub fn strip_point(&self, c: &PoseCtx, gp: &GapPoint, whole: bool) -> GapPoint {
        if gp.gap.is_nan() || gp.gap >= 0.0 || self.strip_samples.len() < 2 {
            return *gp;
        }
        let Some((lo, hi)) = self.scan_range(c) else {
            return *gp;
        };
        let (lo, hi) = if whole {
            (lo, hi)
        } else {
            self.zone_bounds(gp.zone, lo, hi)
        };
        let nodes = &self.strip_samples;
        let k0 = nodes.partition_point(|n| n[0] < lo);
        let k1 = nodes.partition_point(|n| n[0] <= hi);
        if k1 < k0 + 2 {
            return *gp;
        }
        // The selected segments go into a per-thread work list: no allocation per evaluation.
        SEGMENTS.with_borrow_mut(|segs| {
            segs.clear();
            self.strip_mean(c, gp, (k0, k1), segs)
        })
    }

    /// [`Self::strip_point`] over the nodes `k0..k1`, with `segs` the work list of the selected
    /// segments.
    fn strip_mean(
        &self,
        c: &PoseCtx,
        gp: &GapPoint,
        (k0, k1): (usize, usize),
        segs: &mut Vec<Segment>,
    ) -> GapPoint {
        let nodes = &self.strip_samples;
        let sel = gp.gap * (1.0 - EPSILON) + SELECT_MARGIN;
        let sampled = |k: usize| {
            let [yw, z, dz] = nodes[k];
            self.scan_gap(c, yw, z, dz)
        };
        // Exact node: (g, g', attributes).
        let exact = |k: usize| {
            let yw = nodes[k][0];
            let (g, d, t, yl) = self.gap_slope(c, yw);
            (g, d, attrs(&self.point(c, gp.zone, yw, g, t, yl)))
        };
        // Pass 1: the selected segments' interpolated gaps at the midpoints, and their minimum.
        let mut g_min = f64::INFINITY;
        let mut g_prev = sampled(k0);
        let mut node: Option<(usize, Node)> = None;
        for k in k0..k1 - 1 {
            let g_next = sampled(k + 1);
            // NOTE: on a steep flank the vertical gap is a narrow valley that can reach the strip
            // between two nodes far above it; the normal-scaled gap there stays a wide valley
            // (as in the scan), so flange segments are also selected by it.
            let flange = nodes[k][0] < self.zone_split;
            let skip =
                g_prev.1.min(g_next.1) > sel && (!flange || g_prev.0.min(g_next.0) > SELECT_NORMAL);
            g_prev = g_next;
            if skip {
                continue;
            }
            let a = match node {
                Some((j, v)) if j == k => v,
                _ => exact(k),
            };
            let b = exact(k + 1);
            node = Some((k + 1, b));
            let h = nodes[k + 1][0] - nodes[k][0];
            let (ga, da, gb, db) = (a.0, a.1, b.0, b.1);
            let mut gs = [0.0; SUB];
            for (j, g) in gs.iter_mut().enumerate() {
                let s = (j as f64 + 0.5) / SUB as f64;
                let (s2, s3) = (s * s, s * s * s);
                *g = (2.0 * s3 - 3.0 * s2 + 1.0) * ga
                    + (s3 - 2.0 * s2 + s) * h * da
                    + (-2.0 * s3 + 3.0 * s2) * gb
                    + (s3 - s2) * h * db;
                g_min = g_min.min(*g);
            }
            segs.push((h, a, b, gs));
        }
        // Pass 2: the weights from the sampled strip's own minimum (continuous in the pose; the
        // settled minimum can differ by a fraction of a micrometre where the scan changes basin).
        if g_min >= 0.0 {
            return *gp;
        }
        let thr = g_min * (1.0 - EPSILON);
        let mut sum_w = 0.0;
        let mut sum = [0.0; NA];
        for (h, (_, _, xa), (_, _, xb), gs) in segs.iter() {
            // The attributes are linear in s within a segment: two weight moments per segment.
            let (mut w0, mut w1) = (0.0, 0.0);
            for (j, &g) in gs.iter().enumerate() {
                if g >= thr {
                    continue;
                }
                let s = (j as f64 + 0.5) / SUB as f64;
                let w = ((thr - g) * (xa[10] + s * (xb[10] - xa[10]))).sqrt() * h;
                w0 += w;
                w1 += w * s;
            }
            if w0 > 0.0 {
                sum_w += w0;
                for (i, v) in sum.iter_mut().enumerate() {
                    *v += w0 * xa[i] + w1 * (xb[i] - xa[i]);
                }
            }
        }
        if sum_w <= 0.0 {
            return *gp;
        }
        let m = sum.map(|v| v / sum_w);
        let (ny, nz) = (m[8], m[9]);
        let nn = (ny * ny + nz * nz).sqrt();
        // The two curvatures enter only through their sum (the Hertz ellipse's lateral curvature
        // sum); the mean sum is carried on the wheel and the rail's share set to zero.
        GapPoint {
            wheel_y: m[0],
            gap: g_min,
            r: [m[1], m[2], m[3]],
            p: [m[4], m[5], m[6]],
            rail_y: m[7],
            normal: [0.0, ny / nn, nz / nn],
            radius: m[10],
            wheel_slope: m[11],
            wheel_curvature: m[12],
            rail_curvature: 0.0,
            cos_delta: m[13],
            zone: gp.zone,
            alt_y: gp.alt_y,
        }
    }
}

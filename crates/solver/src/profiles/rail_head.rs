//! Rail heads built from tangent circular arcs and straight flanks (uncanted rail frame).
//!
//! Frame: y lateral from the head's symmetry axis, m, **−y toward the gauge side**; z downward
//! from the crown (z = 0 at the top of the axis). The head is symmetric: crown arc (R300),
//! then on each side a shoulder arc (R80), the gauge-corner arc (R13) and a straight flank
//! inclined 1:20 (the head widens downward), which runs down to [`FLANK_END_DEPTH_M`].
//!
//! Arc centres are taken from `data/profiles/rail_head_geometry.json`; the chain is rebuilt from
//! the crown outward with exact tangency (consecutive arcs share their normal at the joint), so
//! the surface is C¹ and its curvature is piecewise constant.

use serde_json::Value;

use super::curve::{CurvePoint, PlaneCurve};

/// Embedded head geometry.
const RAIL_HEAD_JSON: &str = include_str!("../../data/profiles/rail_head_geometry.json");

/// Depth below the crown (uncanted frame) at which the straight flanks end, m. The real head
/// turns under at about 37 mm (60E1); below, the table continues the flank line.
pub const FLANK_END_DEPTH_M: f64 = 0.040;

/// Inclination of the flanks, dy/dz (1:20 for 60E1; assumed the same for CHN60).
pub const FLANK_DY_DZ: f64 = 0.05;

#[derive(Debug, Clone, Copy)]
enum Segment {
    /// Straight line from `p` in direction (cos φ, sin φ), length `len`.
    Line { p: (f64, f64), phi: f64, len: f64 },
    /// Arc with centre `c`, radius `r`, tangent angle from `phi0` to `phi1` (φ increasing with y);
    /// point = c + r (sin φ, −cos φ).
    Arc {
        c: (f64, f64),
        r: f64,
        phi0: f64,
        phi1: f64,
    },
}

impl Segment {
    fn len(&self) -> f64 {
        match *self {
            Segment::Line { len, .. } => len,
            Segment::Arc { r, phi0, phi1, .. } => r * (phi1 - phi0),
        }
    }
    fn at(&self, t: f64) -> CurvePoint {
        match *self {
            Segment::Line { p, phi, .. } => CurvePoint {
                y: p.0 + t * phi.cos(),
                z: p.1 + t * phi.sin(),
                dy: phi.cos(),
                dz: phi.sin(),
                ddy: 0.0,
                ddz: 0.0,
            },
            Segment::Arc { c, r, phi0, .. } => {
                let phi = phi0 + t / r;
                let (sn, cs) = phi.sin_cos();
                CurvePoint {
                    y: c.0 + r * sn,
                    z: c.1 - r * cs,
                    dy: cs,
                    dz: sn,
                    ddy: -sn / r,
                    ddz: cs / r,
                }
            }
        }
    }
}

/// Arc data of one rail head (uncanted, m): crown radius, shoulder and corner arcs (radius and
/// centre of the +y side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HeadArcs {
    pub crown_r: f64,
    pub shoulder_r: f64,
    pub shoulder_c: (f64, f64),
    pub corner_r: f64,
    pub corner_c: (f64, f64),
}

impl HeadArcs {
    /// Arcs of the head named `key` in the embedded JSON (`UIC60_60E1` or `CHN60`), converted to
    /// m. None if the entry is missing or malformed (the tests check both entries).
    pub fn embedded(key: &str) -> Option<Self> {
        let root: Value = serde_json::from_str(RAIL_HEAD_JSON).ok()?;
        let arcs = root[key]["arcs"].as_array()?;
        let get = |i: usize, k: &str| arcs.get(i).and_then(|a| a[k].as_f64());
        Some(Self {
            crown_r: get(0, "R")? * 1e-3,
            shoulder_r: get(1, "R")? * 1e-3,
            shoulder_c: (get(1, "centre_y")? * 1e-3, get(1, "centre_z")? * 1e-3),
            corner_r: get(2, "R")? * 1e-3,
            corner_c: (get(2, "centre_y")? * 1e-3, get(2, "centre_z")? * 1e-3),
        })
    }
}

/// The head surface as a parametric curve (arc length s from the gauge-side flank end).
#[derive(Debug, Clone)]
pub(crate) struct RailHead {
    segments: Vec<Segment>,
    /// Start parameter of each segment.
    starts: Vec<f64>,
    total: f64,
    /// Arc centres of the +y side as rebuilt with exact tangency (crown, shoulder, corner), m.
    #[cfg_attr(not(test), allow(dead_code))]
    pub centres: [(f64, f64); 3],
    /// Tangent angles of the +y side joints: crown/shoulder, shoulder/corner, corner/flank, rad.
    #[cfg_attr(not(test), allow(dead_code))]
    pub joint_angles: [f64; 3],
}

impl RailHead {
    /// Build the chain from the arc data.
    pub fn new(arcs: &HeadArcs) -> Self {
        let c0 = (0.0, arcs.crown_r);
        // NOTE: internal tangency: the smaller circle's centre lies on the common normal,
        // c1 = c0 + (R0 − R1)(sin φ, −cos φ), so the joint angle is the direction c0 → c1.
        let phi1 = (arcs.shoulder_c.0 - c0.0).atan2(c0.1 - arcs.shoulder_c.1);
        let phi2 = (arcs.corner_c.0 - arcs.shoulder_c.0).atan2(arcs.shoulder_c.1 - arcs.corner_c.1);
        let phi3 = 1.0f64.atan2(FLANK_DY_DZ);
        let step = |c: (f64, f64), dr: f64, phi: f64| (c.0 + dr * phi.sin(), c.1 - dr * phi.cos());
        let c1 = step(c0, arcs.crown_r - arcs.shoulder_r, phi1);
        let c2 = step(c1, arcs.shoulder_r - arcs.corner_r, phi2);
        let p3 = step(c2, arcs.corner_r, phi3);
        let flank_len = (FLANK_END_DEPTH_M - p3.1).max(0.0) / phi3.sin();
        let mirror = |c: (f64, f64)| (-c.0, c.1);
        let p_end = (p3.0 + flank_len * phi3.cos(), p3.1 + flank_len * phi3.sin());
        let segments = vec![
            Segment::Line {
                p: mirror(p_end),
                phi: -phi3,
                len: flank_len,
            },
            Segment::Arc {
                c: mirror(c2),
                r: arcs.corner_r,
                phi0: -phi3,
                phi1: -phi2,
            },
            Segment::Arc {
                c: mirror(c1),
                r: arcs.shoulder_r,
                phi0: -phi2,
                phi1: -phi1,
            },
            Segment::Arc {
                c: c0,
                r: arcs.crown_r,
                phi0: -phi1,
                phi1,
            },
            Segment::Arc {
                c: c1,
                r: arcs.shoulder_r,
                phi0: phi1,
                phi1: phi2,
            },
            Segment::Arc {
                c: c2,
                r: arcs.corner_r,
                phi0: phi2,
                phi1: phi3,
            },
            Segment::Line {
                p: p3,
                phi: phi3,
                len: flank_len,
            },
        ];
        let mut starts = Vec::with_capacity(segments.len());
        let mut total = 0.0;
        for s in &segments {
            starts.push(total);
            total += s.len();
        }
        Self {
            segments,
            starts,
            total,
            centres: [c0, c1, c2],
            joint_angles: [phi1, phi2, phi3],
        }
    }

    /// Half width of the head at the corner/flank tangent point, m, and that point's depth.
    #[cfg(test)]
    pub fn corner_flank_point(&self) -> (f64, f64) {
        let [_, _, c2] = self.centres;
        let phi3 = self.joint_angles[2];
        let r = match self.segments[5] {
            Segment::Arc { r, .. } => r,
            Segment::Line { .. } => 0.0,
        };
        (c2.0 + r * phi3.sin(), c2.1 - r * phi3.cos())
    }
}

impl PlaneCurve for RailHead {
    fn s_range(&self) -> (f64, f64) {
        (0.0, self.total)
    }
    fn at(&self, s: f64) -> CurvePoint {
        let mut k = 0;
        while k + 1 < self.segments.len() && s >= self.starts[k + 1] {
            k += 1;
        }
        self.segments[k].at(s - self.starts[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uic60_chain_matches_the_derived_geometry() {
        let arcs = HeadArcs::embedded("UIC60_60E1").expect("60E1 entry");
        let head = RailHead::new(&arcs);
        let [_, c1, c2] = head.centres;
        // Rebuilt centres vs the fitted ones in the JSON (rounded to 0.001 mm there).
        assert!((c1.0 - arcs.shoulder_c.0).abs() < 2e-6 && (c1.1 - arcs.shoulder_c.1).abs() < 2e-6);
        assert!((c2.0 - arcs.corner_c.0).abs() < 2e-6 && (c2.1 - arcs.corner_c.1).abs() < 2e-6);
        // Tangent points listed in the JSON: R300/R80 (10.5, 0.184), R80/R13 (25.988, 2.253),
        // R13/flank (36.0, 14.26) mm.
        let p1 = head.at(head.starts[4]);
        let p2 = head.at(head.starts[5]);
        let p3 = head.at(head.starts[6]);
        for (p, e) in [
            (p1, (10.5, 0.184)),
            (p2, (25.988, 2.253)),
            (p3, (36.0, 14.26)),
        ] {
            assert!(
                (p.y * 1e3 - e.0).abs() < 0.01 && (p.z * 1e3 - e.1).abs() < 0.01,
                "{p:?} vs {e:?}"
            );
        }
        // 72 mm head width at the corner/flank tangent point.
        let (w, _) = head.corner_flank_point();
        assert!((2e3 * w - 72.0).abs() < 0.01);
        // Symmetric, continuous and C¹ across the joints.
        for &s0 in &head.starts[1..] {
            let (a, b) = (head.at(s0 - 1e-12), head.at(s0 + 1e-12));
            assert!((a.y - b.y).abs() < 1e-9 && (a.z - b.z).abs() < 1e-9);
            assert!((a.dy - b.dy).abs() < 1e-9 && (a.dz - b.dz).abs() < 1e-9);
        }
        let mid = 0.5 * head.total;
        for ds in [0.001, 0.01, 0.03, 0.05] {
            let (a, b) = (head.at(mid - ds), head.at(mid + ds));
            assert!((a.y + b.y).abs() < 1e-12 && (a.z - b.z).abs() < 1e-12);
        }
    }

    #[test]
    fn chn60_estimate_is_73_mm_wide() {
        let arcs = HeadArcs::embedded("CHN60").expect("CHN60 entry");
        let head = RailHead::new(&arcs);
        let (w, _) = head.corner_flank_point();
        assert!((2e3 * w - 73.0).abs() < 0.05, "{}", 2e3 * w);
        let [_, _, c2] = head.centres;
        assert!((c2.0 - arcs.corner_c.0).abs() < 2e-6 && (c2.1 - arcs.corner_c.1).abs() < 2e-6);
    }
}

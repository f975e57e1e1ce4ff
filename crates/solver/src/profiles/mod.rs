//! Wheel and rail profiles (paper §2.3, SPEC §3.3) as fast lookup tables for the contact search.
//!
//! - [`ProfileTable`]: a profile z(y) on a uniform lateral grid with exact or smoothed slope and
//!   second derivative at the nodes, quintic Hermite in between (z, dz/dy, d²z/dy² continuous).
//! - [`wheel_profile`]: LMA (points, smoothed), S1002 (analytic EN 13715), or user points.
//! - [`rail_profile`]: 60E1 (arcs derived from the Manchester benchmark points), CHN60
//!   (**estimated** arcs), or user points; canted and placed in the track frame.
//!
//! Conventions (SI inside; mm only in the data files and in [`ProfileSpec::Points`]):
//! - **Wheel**: y = lateral coordinate from the nominal rolling circle, m, **negative toward the
//!   flange**; z = radius increase above the nominal rolling radius, m (r = r0 + z). The same for
//!   user points (mm). Files that store the mirrored coordinate (the S1002 benchmark file,
//!   y_file = −S) must be mirrored first.
//! - **Rail**: right rail in the track frame: y = lateral distance from the track centre line, m
//!   (positive toward the field side), z = depth below the highest point of the canted rail, m.
//!   User points are given for the **uncanted** rail in mm: y from the head's symmetry axis with
//!   **−y toward the gauge side** (the orientation of the Manchester benchmark file), z downward
//!   (any origin); the track's cant is applied here.
//!
//! Point profiles are smoothed by a parametric smoothing spline (see `smoothing.rs` for the
//! choice of method and of the 0.4 mm smoothing length).

mod curve;
mod rail_head;
mod s1002;
mod smoothing;
mod table;

pub use rail_head::{FLANK_DY_DZ, FLANK_END_DEPTH_M};
pub use smoothing::SMOOTHING_LENGTH_MM;
pub use table::{ProfilePoint, ProfileTable};

use crate::error::InputError;
use crate::model::ProfileSpec;
use crate::roots::newton_bracketed;
use curve::{resample, Placed, PlaneCurve, Samples};
use rail_head::{HeadArcs, RailHead};
use s1002::S1002;
use smoothing::SmoothedCurve;

/// Grid spacing of wheel tables, m (0.1 mm).
pub const WHEEL_GRID_M: f64 = 1e-4;
/// Grid spacing of rail tables, m (0.05 mm): the canted gauge corner reaches slopes of 40, where
/// 0.1 mm cells would leave ~10 µm normal interpolation error; 0.05 mm leaves < 2 µm.
pub const RAIL_GRID_M: f64 = 5e-5;
/// Wheel tables stop where the flange back (or a chamfer) gets steeper than this slope |dz/dy|
/// (87°); the back face never touches the rail head before derailment, and beyond the table the
/// profile continues linearly with this end slope.
pub const WHEEL_MAX_SLOPE: f64 = 20.0;
/// Rail tables stop where the surface would turn under (slope beyond this, or y going back).
pub const RAIL_MAX_SLOPE: f64 = 1000.0;
/// Slope |dz/dy| beyond which the field side of the wheel counts as the chamfer (≈14°; treads
/// are 1:40 to 1:15, chamfers ~45°).
pub const TREAD_END_SLOPE: f64 = 0.25;

const WHEEL_KEY: &str = "contact.wheel_profile";
const RAIL_KEY: &str = "contact.rail_profile";
/// Minimum number of points of a user profile.
const MIN_POINTS: usize = 10;

/// Embedded LMA wheel points.
const LMA_CSV: &str = include_str!("../../data/profiles/lma_wheel_points.csv");

/// A wheel profile with its derailment-relevant features (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelProfile {
    /// Profile name (as in the model).
    pub name: String,
    /// y: lateral coordinate from the nominal rolling circle, m, NEGATIVE toward the flange; z:
    /// radius increase above the rolling-circle radius, m (r = r0 + z).
    pub table: ProfileTable,
    /// Flange height: the highest z of the flange, m (28.0 mm for S1002). Limit of `wheel_rise`.
    pub flange_height_m: f64,
    /// Lateral position of the flange tip (where z is highest), m.
    pub flange_tip_y_m: f64,
    /// Lateral position of the steepest point of the flange's inner flank, m (middle of the
    /// straight flank if there is one). Lower limit of `contact_position`.
    pub steepest_flank_y_m: f64,
    /// Steepest flank angle atan(−dz/dy) between flange tip and tread, rad (70° for S1002).
    pub steepest_flank_angle_rad: f64,
    /// Field-side end of the tread (start of the chamfer), m: the first y > 0 where
    /// |dz/dy| exceeds [`TREAD_END_SLOPE`], or the end of the profile.
    pub tread_end_y_m: f64,
}

/// A rail profile placed in the track frame (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct RailProfile {
    /// Profile name; estimated geometries say so in the name.
    pub name: String,
    /// Right rail in the TRACK frame: y = lateral distance from the track centre line, m
    /// (positive toward the field side); z = depth below the crown of the canted rail, m (z down,
    /// 0 at the highest point).
    pub table: ProfileTable,
    /// Lateral position of the rail centreline (head symmetry axis at the crown), m.
    pub centreline_y_m: f64,
    /// Position (y, z) of the rail's torsion centre in this frame, m: on the canted symmetry axis,
    /// `torsion_centre_depth_m` below the top of the head.
    pub torsion_centre_m: (f64, f64),
}

/// Build a wheel profile from the model's spec (key `contact.wheel_profile`).
///
/// Built-ins: `LMA` (embedded points, smoothed) and `S1002` (analytic, exact derivatives).
/// [`ProfileSpec::Points`]: y, z in mm in the wheel convention of the module docs, at least 10
/// points, strictly monotone y. [`ProfileSpec::File`] is refused: the command line reads files.
pub fn wheel_profile(spec: &ProfileSpec) -> Result<WheelProfile, InputError> {
    let table = match spec {
        ProfileSpec::Builtin(name) => match name.to_ascii_uppercase().as_str() {
            "LMA" => wheel_from_points("LMA", &lma_points_m())?,
            "S1002" => s1002_table(),
            _ => {
                return Err(InputError::new(
                    WHEEL_KEY,
                    format!("unknown built-in wheel profile {name:?}; allowed: \"LMA\", \"S1002\", or {{\"name\", \"points_mm\"}}"),
                ))
            }
        },
        ProfileSpec::Points { name, points_mm } => {
            let pts = check_points(WHEEL_KEY, points_mm).map_err(|e| naming(e, name))?;
            wheel_from_points(name, &pts).map_err(|e| naming(e, name))?
        }
        ProfileSpec::File { file } => return Err(file_refused(WHEEL_KEY, file)),
    };
    wheel_features(spec.name(), table)
}

/// Build the right rail of the track from the model's spec (key `contact.rail_profile`): cant the
/// head inward by atan(`cant`) (its top tilts toward the track centre) and place it so that the
/// gauge-face point `gauge_depth_m` below the crown is at y = `gauge_m`/2.
///
/// Built-ins: `60E1` (alias `UIC60`) and `CHN60` (estimated head arcs, flagged in the name).
/// [`ProfileSpec::Points`]: the uncanted head in mm, see the module docs.
pub fn rail_profile(
    spec: &ProfileSpec,
    gauge_m: f64,
    gauge_depth_m: f64,
    cant: f64,
    torsion_centre_depth_m: f64,
) -> Result<RailProfile, InputError> {
    for (key, v, lo, hi) in [
        ("track.gauge_m", gauge_m, 0.5, 2.0),
        ("track.gauge_depth_m", gauge_depth_m, 0.0, 0.03),
        ("track.rail_cant", cant, -0.2, 0.2),
        (
            "track.rail.torsion_centre_depth_m",
            torsion_centre_depth_m,
            0.0,
            0.3,
        ),
    ] {
        if !v.is_finite() || v < lo || v > hi {
            return Err(InputError::new(
                key,
                format!("must be a finite number in [{lo}, {hi}], got {v}"),
            ));
        }
    }
    let place = |name: &str, curve: &dyn PlaneCurve| {
        place_rail(
            name,
            curve,
            gauge_m,
            gauge_depth_m,
            cant,
            torsion_centre_depth_m,
        )
    };
    match spec {
        ProfileSpec::Builtin(name) => {
            let (key, label) = match name.to_ascii_uppercase().as_str() {
                "60E1" | "UIC60" => ("UIC60_60E1", "60E1".to_string()),
                "CHN60" => ("CHN60", "CHN60 (estimated head arcs)".to_string()),
                _ => {
                    return Err(InputError::new(
                        RAIL_KEY,
                        format!("unknown built-in rail profile {name:?}; allowed: \"CHN60\", \"60E1\", or {{\"name\", \"points_mm\"}}"),
                    ))
                }
            };
            let arcs = HeadArcs::embedded(key).ok_or_else(|| {
                InputError::new(RAIL_KEY, format!("embedded arcs of {key} unreadable"))
            })?;
            place(&label, &RailHead::new(&arcs))
        }
        ProfileSpec::Points { name, points_mm } => {
            let pts = check_points(RAIL_KEY, points_mm).map_err(|e| naming(e, name))?;
            let curve = SmoothedCurve::new(&pts, SMOOTHING_LENGTH_MM * 1e-3);
            place(name, &curve)
        }
        ProfileSpec::File { file } => Err(file_refused(RAIL_KEY, file)),
    }
}

fn file_refused(key: &str, file: &str) -> InputError {
    InputError::new(
        key,
        format!("profile file {file:?} must be read by the caller (the command line turns files into {{\"name\", \"points_mm\"}}); the solver accepts built-in names or points"),
    )
}

/// `e` with the profile's name (a file name when the command line read it) in the message.
fn naming(e: InputError, name: &str) -> InputError {
    InputError::new(e.key, format!("profile {name:?}: {}", e.message))
}

/// Validate user points (mm) and return them in m, ordered by increasing y.
fn check_points(key: &str, pts: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, InputError> {
    if pts.len() < MIN_POINTS {
        return Err(InputError::new(
            key,
            format!(
                "needs at least {MIN_POINTS} points [y_mm, z_mm], got {}",
                pts.len()
            ),
        ));
    }
    for (i, p) in pts.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() || p[0].abs() > 500.0 || p[1].abs() > 500.0 {
            return Err(InputError::new(
                key,
                format!(
                    "point {i} [{}, {}] must be finite and within ±500 mm (coordinates are in mm)",
                    p[0], p[1]
                ),
            ));
        }
    }
    let increasing = pts[1][0] > pts[0][0];
    for i in 1..pts.len() {
        let d = pts[i][0] - pts[i - 1][0];
        if !((increasing && d > 0.0) || (!increasing && d < 0.0)) {
            return Err(InputError::new(
                key,
                format!("y must be strictly monotone along the profile (a single-valued z(y)); point {i} (y = {} mm) breaks the order", pts[i][0]),
            ));
        }
    }
    // NOTE: the span is taken from the input before converting; an earlier form indexed the
    // converted, conditionally reversed vector and was miscompiled by rustc 1.95 in release builds
    // (valgrind: a read one element past the allocation), which made a test flaky.
    let span_mm = (pts[pts.len() - 1][0] - pts[0][0]).abs();
    if span_mm < 5.0 {
        return Err(InputError::new(
            key,
            "the profile must span at least 5 mm laterally",
        ));
    }
    let mut out: Vec<[f64; 2]> = pts.iter().map(|p| [p[0] * 1e-3, p[1] * 1e-3]).collect();
    if !increasing {
        out.reverse();
    }
    Ok(out)
}

/// The embedded LMA points in m, without the closing point flagged in the file.
fn lma_points_m() -> Vec<[f64; 2]> {
    LMA_CSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("y_mm"))
        .filter_map(|l| {
            let mut f = l.split(',');
            let y: f64 = f.next()?.trim().parse().ok()?;
            let z: f64 = f.next()?.trim().parse().ok()?;
            let flag = f.next().unwrap_or("").trim();
            (flag != "closing").then_some([y * 1e-3, z * 1e-3])
        })
        .collect()
}

/// Smooth wheel points (m), resample them and set z(0) = 0.
fn wheel_from_points(name: &str, pts: &[[f64; 2]]) -> Result<ProfileTable, InputError> {
    let key = WHEEL_KEY;
    if pts.first().is_none_or(|p| p[0] > 0.0) || pts.last().is_none_or(|p| p[0] < 0.0) {
        return Err(InputError::new(
            key,
            "the points must include the nominal rolling circle y = 0 (y from the rolling circle, negative toward the flange)",
        ));
    }
    let smooth = SmoothedCurve::new(pts, SMOOTHING_LENGTH_MM * 1e-3);
    let smp = Samples::new(&smooth, 0.25 * WHEEL_GRID_M);
    let anchor = smp.nearest_y(0.0);
    let (lo, hi) = smp.graph_range(anchor, WHEEL_MAX_SLOPE);
    if hi < lo + 2 || smp.p[lo].y > 0.0 || smp.p[hi].y < 0.0 {
        return Err(InputError::new(
            key,
            "the profile is too steep around y = 0 (slope beyond 20)",
        ));
    }
    // z at the nominal rolling circle, to be removed (r = r0 + z exactly at y = 0).
    let j = (lo..hi).find(|&j| smp.p[j + 1].y >= 0.0).unwrap_or(lo);
    let s0 = newton_bracketed(smp.s[j], smp.s[j + 1], |s| {
        let p = smooth.at(s);
        (p.y, p.dy)
    });
    let placed = Placed {
        inner: &smooth,
        cos: 1.0,
        sin: 0.0,
        shift_y: 0.0,
        shift_z: -smooth.at(s0).z,
    };
    Ok(resample(name, &placed, &smp, (lo, hi), WHEEL_GRID_M))
}

/// S1002 sampled from its analytic definition (exact z, dz, ddz at the nodes).
fn s1002_table() -> ProfileTable {
    let p = S1002::embedded();
    let (lo, hi) = p.range_mm();
    // Start where the flange back gets flatter than WHEEL_MAX_SLOPE (section H is vertical at
    // S = −70 mm).
    let mut y_lo = lo;
    while y_lo < hi && p.eval_mm(y_lo).1.abs() > WHEEL_MAX_SLOPE {
        y_lo += 1e-4;
    }
    let y_lo = newton_bracketed(y_lo - 1e-4, y_lo, |s| {
        let (_, d, dd) = p.eval_mm(s);
        (d.abs() - WHEEL_MAX_SLOPE, d.signum() * dd)
    });
    ProfileTable::from_fn("S1002", y_lo * 1e-3, hi * 1e-3, WHEEL_GRID_M, |y| {
        let (f, d, dd) = p.eval_mm(y * 1e3);
        ProfilePoint {
            z: f * 1e-3,
            dz: d,
            ddz: dd * 1e3,
        }
    })
}

/// Maximise `f` over y near node `i` of `t` by sampling the two neighbouring cells finely.
fn refine_max(t: &ProfileTable, i: usize, f: impl Fn(&ProfilePoint) -> f64) -> (f64, f64) {
    let y_c = t.y_min() + i as f64 * t.dy();
    let mut best = (y_c, f(&t.eval(y_c)));
    for k in 0..=400 {
        let y = y_c - t.dy() + 2.0 * t.dy() * k as f64 / 400.0;
        let v = f(&t.eval(y));
        if v > best.1 {
            best = (y, v);
        }
    }
    best
}

/// Find flange tip, steepest flank and tread end on a wheel table.
fn wheel_features(name: &str, table: ProfileTable) -> Result<WheelProfile, InputError> {
    let n = table.len();
    let y_at = |i: usize| table.y_min() + i as f64 * table.dy();
    let overall = (0..n)
        .max_by(|&a, &b| table.node(a).z.total_cmp(&table.node(b).z))
        .unwrap_or(0);
    if y_at(overall) >= 0.0 || table.node(overall).z < 0.005 {
        return Err(InputError::new(
            WHEEL_KEY,
            "no flange found: the highest point (flange tip, ≥ 5 mm above the rolling circle) must lie at negative y; mirror y if the file counts y positive toward the flange (the S1002 benchmark file stores y = −S)",
        ));
    }
    let (tip_y, tip_z) = refine_max(&table, overall, |p| p.z);
    // Steepest point of the inner flank: largest −dz/dy between the tip and the rolling circle.
    let flank: Vec<usize> = (0..n)
        .filter(|&i| y_at(i) > tip_y && y_at(i) < 0.0)
        .collect();
    let imax = flank
        .iter()
        .copied()
        .max_by(|&a, &b| (-table.node(a).dz).total_cmp(&-table.node(b).dz))
        .unwrap_or(overall);
    let smax = -table.node(imax).dz;
    let plateau: Vec<usize> = flank
        .iter()
        .copied()
        .filter(|&i| -table.node(i).dz >= smax - 1e-6 * smax.abs().max(1.0))
        .collect();
    let (flank_y, flank_slope) =
        if plateau.len() >= 3 && plateau.windows(2).all(|w| w[1] == w[0] + 1) {
            (
                0.5 * (y_at(plateau[0]) + y_at(plateau[plateau.len() - 1])),
                smax,
            )
        } else {
            refine_max(&table, imax, |p| -p.dz)
        };
    let tread_end = (0..n)
        .find(|&i| y_at(i) > 0.0 && table.node(i).dz.abs() > TREAD_END_SLOPE)
        .map(|i| {
            // Linear interpolation of the crossing between nodes i−1 and i.
            let (a, b) = (table.node(i - 1).dz.abs(), table.node(i).dz.abs());
            y_at(i - 1) + table.dy() * ((TREAD_END_SLOPE - a) / (b - a)).clamp(0.0, 1.0)
        })
        .unwrap_or(table.y_max());
    Ok(WheelProfile {
        name: name.to_string(),
        table,
        flange_height_m: tip_z,
        flange_tip_y_m: tip_y,
        steepest_flank_y_m: flank_y,
        steepest_flank_angle_rad: flank_slope.atan(),
        tread_end_y_m: tread_end,
    })
}

/// Cant, place and tabulate a rail head given in the uncanted head frame (m).
fn place_rail(
    name: &str,
    head: &dyn PlaneCurve,
    gauge_m: f64,
    gauge_depth_m: f64,
    cant: f64,
    torsion_centre_depth_m: f64,
) -> Result<RailProfile, InputError> {
    let key = RAIL_KEY;
    let theta = cant.atan();
    // NOTE: rotation by θ = atan(cant) with y' = cosθ·y + sinθ·z, z' = −sinθ·y + cosθ·z: the
    // head's upward normal (0, −1) becomes (−sinθ, −cosθ), i.e. the top tilts toward −y, the
    // track centre (inward cant). The crown's highest point moves R·sinθ ≈ 7.5 mm (R300, 1:40)
    // to the field side of the axis, as in the canted benchmark file.
    let canted = Placed {
        inner: head,
        cos: theta.cos(),
        sin: theta.sin(),
        shift_y: 0.0,
        shift_z: 0.0,
    };
    let ds = 0.25 * RAIL_GRID_M;
    let smp = Samples::new(&canted, ds);
    let top = smp.argmin_z();
    if top == 0 || top + 1 == smp.p.len() {
        return Err(InputError::new(
            key,
            "no crown: after canting, the highest point is at an end of the profile (give the whole head, gauge side at −y)",
        ));
    }
    let s_top = newton_bracketed(smp.s[top - 1], smp.s[top + 1], |s| {
        let p = canted.at(s);
        (p.dz, p.ddz)
    });
    let crown = canted.at(s_top);
    // Gauge point: on the gauge side (toward −y, decreasing s), gauge_depth below the crown.
    let j = (0..top)
        .rev()
        .find(|&j| smp.p[j].z - crown.z >= gauge_depth_m)
        .ok_or_else(|| {
            InputError::new(
                key,
                format!("the gauge side of the profile does not reach {:.1} mm below the crown (gauge measuring depth)", gauge_depth_m * 1e3),
            )
        })?;
    let s_g = newton_bracketed(smp.s[j], smp.s[j + 1], |s| {
        let p = canted.at(s);
        (p.z - crown.z - gauge_depth_m, p.dz)
    });
    let y_g = canted.at(s_g).y;
    let placed = Placed {
        shift_y: 0.5 * gauge_m - y_g,
        shift_z: -crown.z,
        ..canted
    };
    let smp = Samples::new(&placed, ds);
    let top = smp.argmin_z();
    let range = smp.graph_range(top, RAIL_MAX_SLOPE);
    if range.1 < range.0 + 2 || smp.p[range.0].z < gauge_depth_m {
        return Err(InputError::new(
            key,
            "the profile is not a single-valued z(y) down to the gauge point (it turns back or gets vertical)",
        ));
    }
    let table = resample(name, &placed, &smp, range, RAIL_GRID_M);
    // Head axis at the crown: the uncanted curve's point at y = 0.
    let hs = Samples::new(&head, ds);
    let k = (0..hs.p.len() - 1)
        .find(|&k| hs.p[k].y <= 0.0 && hs.p[k + 1].y >= 0.0)
        .ok_or_else(|| InputError::new(key, "the profile must contain the head axis y = 0"))?;
    let s_a = newton_bracketed(hs.s[k], hs.s[k + 1], |s| {
        let p = head.at(s);
        (p.y, p.dy)
    });
    let z_axis = head.at(s_a).z;
    let to_track = |y: f64, z: f64| {
        (
            placed.cos * y + placed.sin * z + placed.shift_y,
            -placed.sin * y + placed.cos * z + placed.shift_z,
        )
    };
    let (centreline_y, _) = to_track(0.0, z_axis);
    Ok(RailProfile {
        name: name.to_string(),
        table,
        centreline_y_m: centreline_y,
        torsion_centre_m: to_track(0.0, z_axis + torsion_centre_depth_m),
    })
}

#[cfg(test)]
mod tests;

//! Safety boundaries (paper §5, SPEC §5): per grid point and criterion the critical wind U_cr; the
//! warning boundary B_W = U_cr of `unloading`, the derailment boundary B_D = U_cr of `derailment`;
//! the safe area A_S below B_W, the warning area A_W between, the derailment area A_D above B_D;
//! per-criterion surfaces over the grid. Written as `boundaries.json`, deterministically: fixed
//! key order, no times, so that a resumed sweep and an uninterrupted one give identical bytes.
//! The schema is documented in `crates/sweep/BOUNDARIES.md`.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::SweepError;
use crate::grid::GridPoint;
use xwind_solver::Criterion;

use crate::search::{CriticalSpeed, PointSearch, SearchStatus, SecantVariable};
use crate::spec::{GridSection, SweepSpec, WindRange};

/// Schema identifier of `boundaries.json`.
pub const BOUNDARIES_SCHEMA: &str = "xwind.boundaries/1";
/// Key of the criterion that defines the warning boundary B_W (paper §5, [`Criterion::WARNING`]).
pub const WARNING_CRITERION: &str = Criterion::WARNING.key();
/// Key of the criterion that defines the derailment boundary B_D ([`Criterion::DERAILMENT`]).
pub const DERAILMENT_CRITERION: &str = Criterion::DERAILMENT.key();

/// The three areas at one grid point, as wind intervals `[from, to]` in m/s (`null`: empty or
/// unknown; see `note`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Areas {
    /// Safe area A_S: from U_min up to B_W (or B_D, if lower; or U_max if neither is reached).
    pub safe_ms: Option<[f64; 2]>,
    /// Warning area A_W: from B_W up to B_D (or U_max).
    pub warning_ms: Option<[f64; 2]>,
    /// Derailment area A_D: from B_D up to U_max.
    pub derailment_ms: Option<[f64; 2]>,
    /// Why an area is unknown, or a remark (e.g. B_D below B_W).
    pub note: Option<String>,
}

/// Everything found at one grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PointBoundaries {
    /// Grid point index (row-major `[speed][angle]`).
    pub index: usize,
    /// Index into the grid's speeds.
    pub speed_index: usize,
    /// Index into the grid's angles.
    pub angle_index: usize,
    /// Vehicle speed V_T, km/h.
    pub vehicle_speed_kmh: f64,
    /// Attack angle α_w, degrees.
    pub attack_angle_deg: f64,
    /// Simulations at this point.
    pub runs: usize,
    /// Of these, runs stopped early because every criterion they could still inform had
    /// exceeded its limit (see the search's early stop; 0 in files written before it existed).
    #[serde(default)]
    pub stopped_runs: usize,
    /// Winds of the runs that diverged, ascending, m/s.
    pub diverged_winds_ms: Vec<f64>,
    /// Warning boundary B_W = U_cr of `unloading`, m/s (`null`: not reached, unresolved or not
    /// searched; see the criterion's `reason`).
    pub b_w_ms: Option<f64>,
    /// Derailment boundary B_D = U_cr of `derailment`, m/s.
    pub b_d_ms: Option<f64>,
    /// The three areas.
    pub areas: Areas,
    /// Critical speed of each criterion, by key.
    pub criteria: BTreeMap<String, CriticalSpeed>,
}

/// The wind scenario of a sweep other than `steady` (SPEC §3.7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoundaryWind {
    /// `chinese_hat`, `double_exponential`, `time_series`.
    pub kind: String,
    /// What the critical speeds are: `peak` (û of a gust) or `series_peak` (a time series'
    /// largest speed).
    pub reference: String,
    /// ū/û: multiply a critical speed by it for the mean wind ū.
    pub mean_per_reference: f64,
    /// Recalled constants, when they are.
    pub note: Option<String>,
}

/// Per-criterion arrays over the grid, indexed `[speed index][angle index]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Surfaces {
    /// U_cr of each criterion, m/s (`null` where it has none).
    pub u_cr_ms: BTreeMap<String, Vec<Vec<Option<f64>>>>,
    /// Search status of each criterion.
    pub status: BTreeMap<String, Vec<Vec<SearchStatus>>>,
    /// B_W, m/s.
    pub b_w_ms: Vec<Vec<Option<f64>>>,
    /// B_D, m/s.
    pub b_d_ms: Vec<Vec<Option<f64>>>,
    /// Simulations per point.
    pub runs: Vec<Vec<usize>>,
}

/// Totals over the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepTotals {
    /// Grid points.
    pub points: usize,
    /// Simulations over all points.
    pub simulations: usize,
    /// Mean simulations per point.
    pub simulations_per_point_mean: f64,
    /// Most simulations at one point.
    pub simulations_per_point_max: usize,
    /// Runs stopped early (all the criteria they could still inform exceeded).
    #[serde(default)]
    pub stopped_runs: usize,
    /// Runs that diverged.
    pub diverged_runs: usize,
    /// (criterion, point) results that carry at least one flag.
    pub flagged_results: usize,
}

/// The content of `boundaries.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Boundaries {
    /// [`BOUNDARIES_SCHEMA`].
    pub schema: String,
    /// Sweep name.
    pub name: String,
    /// Configuration hash of the sweep (as in the journal header and manifest).
    pub config_hash: String,
    /// `true` when the aerodynamic coefficients are an estimate (the default ICE2 table).
    pub aero_estimate: bool,
    /// The wind scenario when not `steady`: the critical speeds are of its reference speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<BoundaryWind>,
    /// When the criteria were filtered (`criteria.filter` of the model): what was filtered, and
    /// whether its constants are recalled; every U_cr is then of the filtered criteria (absent:
    /// the paper's raw evaluation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub criteria_filter: Option<String>,
    /// The grid.
    pub grid: GridSection,
    /// The search range and tolerance.
    pub wind_speed_ms: WindRange,
    /// Criteria searched, in [`xwind_solver::CRITERIA`] order.
    pub criteria: Vec<String>,
    /// Criterion defining B_W.
    pub warning_criterion: String,
    /// Criterion defining B_D.
    pub derailment_criterion: String,
    /// Variable of the secant step (search setting).
    pub secant_variable: SecantVariable,
    /// Totals.
    pub totals: SweepTotals,
    /// Per grid point, row-major.
    pub points: Vec<PointBoundaries>,
    /// Arrays over the grid.
    pub surfaces: Surfaces,
}

/// A boundary value as the areas see it.
enum Bound {
    /// At this wind.
    At(f64),
    /// Not reached below U_max.
    Beyond,
    /// Unresolved (diverged, open) or not searched.
    Unknown(String),
}

fn bound(results: &BTreeMap<String, CriticalSpeed>, key: &str) -> Bound {
    match results.get(key) {
        None => Bound::Unknown(format!("'{key}' was not searched")),
        Some(c) => match (c.status, c.u_cr_ms) {
            (SearchStatus::Converged | SearchStatus::ExceededAtMin, Some(u)) => Bound::At(u),
            (SearchStatus::NotReached | SearchStatus::AboveDerailment, _) => Bound::Beyond,
            _ => Bound::Unknown(format!(
                "'{key}' is unresolved ({})",
                c.reason.as_deref().unwrap_or("no reason")
            )),
        },
    }
}

fn interval(from: f64, to: f64) -> Option<[f64; 2]> {
    (to > from).then_some([from, to])
}

/// The areas at one point from B_W (the criterion `warning`), B_D and the range.
fn areas(results: &BTreeMap<String, CriticalSpeed>, range: &WindRange, warning: &str) -> Areas {
    let (u_min, u_max) = (range.min, range.max);
    let bw = bound(results, warning);
    let bd = bound(results, DERAILMENT_CRITERION);
    let mut notes = Vec::new();
    let level = |b: &Bound| match b {
        Bound::At(u) => Some(*u),
        Bound::Beyond => Some(u_max),
        Bound::Unknown(_) => None,
    };
    let (w, d) = (level(&bw), level(&bd));
    for b in [&bw, &bd] {
        if let Bound::Unknown(why) = b {
            notes.push(why.clone());
        }
    }
    let safe = match (w, d) {
        (Some(w), Some(d)) => interval(u_min, w.min(d)),
        _ => None,
    };
    let warning = match (&bw, d) {
        (Bound::At(w), Some(d)) => interval(*w, d),
        _ => None,
    };
    let derailment = match bd {
        Bound::At(d) => interval(d, u_max),
        _ => None,
    };
    if let (Bound::At(w), Bound::At(d)) = (&bw, &bd) {
        if d < w {
            notes.push(format!(
                "the derailment boundary B_D = {d} m/s lies below the warning boundary B_W = {w} m/s"
            ));
        }
    }
    Areas {
        safe_ms: safe,
        warning_ms: warning,
        derailment_ms: derailment,
        note: (!notes.is_empty()).then(|| notes.join("; ")),
    }
}

impl PointBoundaries {
    /// The boundaries of one finished (or interrupted) point search; B_W is the U_cr of the
    /// criterion `warning` (the sweep's `boundary_criterion`).
    pub fn from_search(
        point: &GridPoint,
        search: &PointSearch,
        range: &WindRange,
        warning: &str,
    ) -> Self {
        let criteria = search.results_map();
        let u = |k: &str| criteria.get(k).and_then(|c| c.u_cr_ms);
        PointBoundaries {
            index: point.index,
            speed_index: point.speed_index,
            angle_index: point.angle_index,
            vehicle_speed_kmh: point.vehicle_speed_kmh,
            attack_angle_deg: point.attack_angle_deg,
            runs: search.runs(),
            stopped_runs: search
                .observations()
                .iter()
                .filter(|o| o.record.is_stopped())
                .count(),
            diverged_winds_ms: search.diverged_winds(),
            b_w_ms: u(warning),
            b_d_ms: u(DERAILMENT_CRITERION),
            areas: areas(&criteria, range, warning),
            criteria,
        }
    }
}

impl Boundaries {
    /// Assemble the boundaries of a search sweep from its point results (in grid order); `range`
    /// is the sweep's search range ([`SweepSpec::search_range`]).
    pub fn build(spec: &SweepSpec, range: &WindRange, points: Vec<PointBoundaries>) -> Boundaries {
        let ns = spec.grid.vehicle_speed_kmh.len();
        let na = spec.grid.attack_angle_deg.len();
        let grid_of = |f: &dyn Fn(&PointBoundaries) -> Option<f64>| -> Vec<Vec<Option<f64>>> {
            let mut g = vec![vec![None; na]; ns];
            for p in &points {
                g[p.speed_index][p.angle_index] = f(p);
            }
            g
        };
        let mut u_cr_ms = BTreeMap::new();
        let mut status = BTreeMap::new();
        for k in &spec.criteria {
            u_cr_ms.insert(
                k.clone(),
                grid_of(&|p| p.criteria.get(k).and_then(|c| c.u_cr_ms)),
            );
            let mut s = vec![vec![SearchStatus::Open; na]; ns];
            for p in &points {
                if let Some(c) = p.criteria.get(k) {
                    s[p.speed_index][p.angle_index] = c.status;
                }
            }
            status.insert(k.clone(), s);
        }
        let mut runs = vec![vec![0; na]; ns];
        for p in &points {
            runs[p.speed_index][p.angle_index] = p.runs;
        }
        let simulations: usize = points.iter().map(|p| p.runs).sum();
        let totals = SweepTotals {
            points: points.len(),
            simulations,
            simulations_per_point_mean: if points.is_empty() {
                0.0
            } else {
                simulations as f64 / points.len() as f64
            },
            simulations_per_point_max: points.iter().map(|p| p.runs).max().unwrap_or(0),
            stopped_runs: points.iter().map(|p| p.stopped_runs).sum(),
            diverged_runs: points.iter().map(|p| p.diverged_winds_ms.len()).sum(),
            flagged_results: points
                .iter()
                .flat_map(|p| p.criteria.values())
                .filter(|c| !c.flags.is_empty())
                .count(),
        };
        let surfaces = Surfaces {
            u_cr_ms,
            status,
            b_w_ms: grid_of(&|p| p.b_w_ms),
            b_d_ms: grid_of(&|p| p.b_d_ms),
            runs,
        };
        Boundaries {
            schema: BOUNDARIES_SCHEMA.to_string(),
            name: spec.name.clone(),
            config_hash: spec.config_hash(),
            aero_estimate: aero_estimate(spec),
            wind: (!spec.model.wind.is_steady()).then(|| {
                let w = &spec.model.wind;
                BoundaryWind {
                    kind: w.kind().to_string(),
                    reference: String::from(match w {
                        xwind_solver::WindScenario::TimeSeries(_) => "series_peak",
                        xwind_solver::WindScenario::Turbulent(_) => "mean",
                        _ => "peak",
                    }),
                    mean_per_reference: w.mean_and_peak(1.0).0,
                    note: w.estimate_note(),
                }
            }),
            criteria_filter: spec.model.criteria.filter.note(),
            grid: spec.grid.clone(),
            wind_speed_ms: range.clone(),
            criteria: spec.criteria.clone(),
            warning_criterion: spec.boundary_criterion.clone(),
            derailment_criterion: DERAILMENT_CRITERION.to_string(),
            secant_variable: spec
                .search_config()
                .map(|c| c.secant_variable)
                .unwrap_or_default(),
            totals,
            points,
            surfaces,
        }
    }

    /// The JSON text written to `boundaries.json` (pretty, trailing newline).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("boundaries serialise");
        s.push('\n');
        s
    }

    /// Parse `boundaries.json` text.
    ///
    /// Besides the JSON structure this checks what the figures and tables rely on: the schema
    /// version, a finite wind range, grid indices and values that match the grid, and every wind
    /// speed finite and inside the range (a hand-edited `1e308` would otherwise hang the contour
    /// plots or print infinities).
    pub fn from_json(text: &str) -> Result<Boundaries, String> {
        let b: Boundaries = serde_json::from_str(text).map_err(|e| e.to_string())?;
        b.check()?;
        Ok(b)
    }

    fn check(&self) -> Result<(), String> {
        if self.schema != BOUNDARIES_SCHEMA {
            return Err(format!(
                "schema: '{}' is not supported (this xwind reads '{BOUNDARIES_SCHEMA}')",
                self.schema
            ));
        }
        let (lo, hi) = (self.wind_speed_ms.min, self.wind_speed_ms.max);
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(format!(
                "wind_speed_ms: min {lo} and max {hi} must be finite with min < max"
            ));
        }
        let wind = |key: &str, v: Option<f64>| match v {
            Some(u) if !(u.is_finite() && (lo..=hi).contains(&u)) => Err(format!(
                "{key}: {u} m/s is outside the sweep's wind range [{lo}, {hi}] m/s"
            )),
            _ => Ok(()),
        };
        let (speeds, angles) = (&self.grid.vehicle_speed_kmh, &self.grid.attack_angle_deg);
        for (i, p) in self.points.iter().enumerate() {
            let at = format!("points[{i}]");
            let on_grid = speeds.get(p.speed_index) == Some(&p.vehicle_speed_kmh)
                && angles.get(p.angle_index) == Some(&p.attack_angle_deg);
            if !on_grid {
                return Err(format!(
                    "{at}: V_T = {} km/h, α_w = {}° (indices {}, {}) is not a point of the grid",
                    p.vehicle_speed_kmh, p.attack_angle_deg, p.speed_index, p.angle_index
                ));
            }
            wind(&format!("{at}.b_w_ms"), p.b_w_ms)?;
            wind(&format!("{at}.b_d_ms"), p.b_d_ms)?;
            for u in &p.diverged_winds_ms {
                wind(&format!("{at}.diverged_winds_ms"), Some(*u))?;
            }
            for (name, area) in [
                ("safe_ms", p.areas.safe_ms),
                ("warning_ms", p.areas.warning_ms),
                ("derailment_ms", p.areas.derailment_ms),
            ] {
                for u in area.into_iter().flatten() {
                    wind(&format!("{at}.areas.{name}"), Some(u))?;
                }
            }
            for (k, c) in &p.criteria {
                let key = format!("{at}.criteria.{k}");
                wind(&format!("{key}.u_cr_ms"), c.u_cr_ms)?;
                wind(&format!("{key}.lo_ms"), c.lo_ms)?;
                wind(&format!("{key}.hi_ms"), c.hi_ms)?;
                wind(&format!("{key}.unknown_at_ms"), c.unknown_at_ms)?;
            }
        }
        let surfaces = self
            .surfaces
            .u_cr_ms
            .iter()
            .map(|(k, v)| (format!("surfaces.u_cr_ms.{k}"), v))
            .chain([
                (String::from("surfaces.b_w_ms"), &self.surfaces.b_w_ms),
                (String::from("surfaces.b_d_ms"), &self.surfaces.b_d_ms),
            ]);
        for (key, rows) in surfaces {
            for u in rows.iter().flatten() {
                wind(&key, *u)?;
            }
        }
        Ok(())
    }

    /// Read a `boundaries.json` file (for `xwind plot` / `xwind compare`).
    pub fn read(path: &Path) -> Result<Boundaries, SweepError> {
        let text = std::fs::read_to_string(path).map_err(|e| SweepError::io(path, e))?;
        Boundaries::from_json(&text).map_err(|message| SweepError::Parse {
            path: path.to_path_buf(),
            message,
        })
    }

    /// The point at `[speed_index][angle_index]`.
    pub fn point(&self, speed_index: usize, angle_index: usize) -> Option<&PointBoundaries> {
        self.points
            .iter()
            .find(|p| p.speed_index == speed_index && p.angle_index == angle_index)
    }
}

/// Whether the model's aerodynamic coefficients are flagged as an estimate (`model.aero.estimate`).
pub fn aero_estimate(spec: &SweepSpec) -> bool {
    serde_json::to_value(&spec.model)
        .ok()
        .and_then(|v| v.pointer("/aero/estimate").and_then(|e| e.as_bool()))
        .unwrap_or(false)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cs(status: SearchStatus, u: Option<f64>) -> CriticalSpeed {
        CriticalSpeed {
            status,
            u_cr_ms: u,
            reason: Some(String::from("test")),
            lo_ms: None,
            hi_ms: u,
            margin_lo: None,
            margin_hi: None,
            unknown_at_ms: None,
            runs: 1,
            flags: vec![],
        }
    }

    fn areas_with(m: &BTreeMap<String, CriticalSpeed>, range: &WindRange) -> Areas {
        areas(m, range, WARNING_CRITERION)
    }

    fn areas_of(bw: CriticalSpeed, bd: CriticalSpeed) -> Areas {
        let mut m = BTreeMap::new();
        m.insert(WARNING_CRITERION.to_string(), bw);
        m.insert(DERAILMENT_CRITERION.to_string(), bd);
        areas_with(
            &m,
            &WindRange {
                min: 0.0,
                max: 60.0,
                tolerance: 0.1,
                warm_start: true,
            },
        )
    }

    #[test]
    fn areas_of_a_regular_point() {
        let a = areas_of(
            cs(SearchStatus::Converged, Some(20.0)),
            cs(SearchStatus::Converged, Some(30.0)),
        );
        assert_eq!(a.safe_ms, Some([0.0, 20.0]));
        assert_eq!(a.warning_ms, Some([20.0, 30.0]));
        assert_eq!(a.derailment_ms, Some([30.0, 60.0]));
        assert_eq!(a.note, None);
    }

    #[test]
    fn not_reached_boundaries_extend_to_u_max() {
        let a = areas_of(
            cs(SearchStatus::Converged, Some(20.0)),
            cs(SearchStatus::NotReached, None),
        );
        assert_eq!(a.warning_ms, Some([20.0, 60.0]));
        assert_eq!(a.derailment_ms, None);
        let a = areas_of(
            cs(SearchStatus::NotReached, None),
            cs(SearchStatus::NotReached, None),
        );
        assert_eq!(a.safe_ms, Some([0.0, 60.0]));
        assert_eq!((a.warning_ms, a.derailment_ms), (None, None));
    }

    #[test]
    fn unresolved_boundaries_leave_areas_unknown_with_a_note() {
        let a = areas_of(
            cs(SearchStatus::DivergedInBracket, None),
            cs(SearchStatus::Converged, Some(30.0)),
        );
        assert_eq!((a.safe_ms, a.warning_ms), (None, None));
        assert_eq!(a.derailment_ms, Some([30.0, 60.0]));
        assert!(a.note.unwrap().contains("'unloading' is unresolved"));
    }

    #[test]
    fn derailment_below_warning_is_remarked() {
        let a = areas_of(
            cs(SearchStatus::Converged, Some(30.0)),
            cs(SearchStatus::Converged, Some(25.0)),
        );
        assert_eq!(a.safe_ms, Some([0.0, 25.0]));
        assert_eq!(a.warning_ms, None);
        assert!(a.note.unwrap().contains("below the warning boundary"));
    }

    #[test]
    fn exceeded_at_u_min_leaves_no_safe_area() {
        let mut m = BTreeMap::new();
        m.insert(
            WARNING_CRITERION.to_string(),
            cs(SearchStatus::ExceededAtMin, Some(5.0)),
        );
        m.insert(
            DERAILMENT_CRITERION.to_string(),
            cs(SearchStatus::Converged, Some(30.0)),
        );
        let a = areas_with(
            &m,
            &WindRange {
                min: 5.0,
                max: 60.0,
                tolerance: 0.1,
                warm_start: true,
            },
        );
        assert_eq!(a.safe_ms, None);
        assert_eq!(a.warning_ms, Some([5.0, 30.0]));
    }
}

//! Sweep files (SPEC §5). Two-phase input (STYLE §4): [`SweepFile`] is the raw serde form
//! (`deny_unknown_fields`); [`SweepSpec::from_file`] validates it and resolves the model, with errors
//! that name the key and the allowed range.
//!
//! ```json
//! {
//!   "name": "fig12a",
//!   "description": "Safety boundaries vs vehicle speed, wind perpendicular (paper Fig. 12a)",
//!   "model": { "vehicle": "crh380a", "track": "ballasted", "aero": "ice2-estimate",
//!              "overrides": { "criteria.unloading": 0.9 } },
//!   "simulation": { "duration_s": 3.0, "dt_s": 1e-4, "wind_entry_s": 0.2 },
//!   "grid": { "vehicle_speed_kmh": [200, 250, 300, 350, 400], "attack_angle_deg": [90] },
//!   "wind_speed_ms": { "min": 0.0, "max": 60.0, "tolerance": 0.1 },
//!   "criteria": "all"
//! }
//! ```
//!
//! A **parameter study** (paper Figs. 10–11) replaces the search range by a list of winds:
//! `"study": { "wind_speed_ms": [12, 16, 20, 24] }` simulates every grid point at every listed
//! wind and records the criteria values ([`crate::study`]); it searches nothing, so a study has no
//! `wind_speed_ms` search range (giving both is an error). A sweep is one or the other
//! ([`SweepMode`]).

use std::collections::BTreeMap;

use serde::de::{self, Deserializer};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use xwind_solver::{Model, Options, Scenario, TrackKind, CRITERIA};

use crate::error::SpecError;
use crate::grid::{grid_points, GridPoint};
use crate::hash::config_hash;
use crate::overrides::apply_override;
use crate::search::{SearchConfig, SecantVariable, MIN_TOLERANCE_MS};
use crate::{PROGRAM_VERSION, SEARCH_VERSION};

/// The only built-in vehicle.
pub const BUILTIN_VEHICLE: &str = "crh380a";
/// The only built-in aerodynamic coefficient set.
pub const BUILTIN_AERO: &str = "ice2-estimate";

/// Allowed vehicle speeds, km/h (the solver's scenario range).
pub const SPEED_RANGE_KMH: (f64, f64) = Scenario::VEHICLE_SPEED_RANGE_KMH;
/// Allowed attack angles, degrees.
pub const ANGLE_RANGE_DEG: (f64, f64) = Scenario::ATTACK_ANGLE_RANGE_DEG;
/// Allowed wind speeds, m/s.
pub const WIND_RANGE_MS: (f64, f64) = Scenario::WIND_SPEED_RANGE_MS;

/// Which model to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    /// Built-in vehicle: `crh380a` (default when no `file` is given). Not allowed with `file`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<String>,
    /// `ballasted` or `rigid`; replaces the base model's track kind (default: keep it; the
    /// built-in model is ballasted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<TrackKind>,
    /// Built-in aerodynamic coefficients: `ice2-estimate` (default when no `file` is given). Not
    /// allowed with `file` (the file holds its own table).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero: Option<String>,
    /// A model JSON file (as printed by `xwind model show`), relative to the sweep file. The
    /// caller reads it and passes the [`Model`] to [`SweepSpec::from_file`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Values replaced in the resolved model, by dotted key path (`"vehicle.carbody.mass_kg"`;
    /// list items by index, `"aero.coefficients.3.cy"`). Applied after `track`; the model is then
    /// validated again.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub overrides: BTreeMap<String, Value>,
}

/// Time settings of every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Simulated time after wind entry, s (default 3.0; allowed 0.001 … 600).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Integration time step, s (default 1e-4; allowed 1e-7 … 1e-2, and below the model's
    /// stability limit, which the solver checks).
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Time at which the car body enters the wind, s (default 0.2; allowed 0 … 10).
    #[serde(default = "default_entry")]
    pub wind_entry_s: f64,
}

fn default_duration() -> f64 {
    Scenario::DEFAULT_DURATION_S
}
fn default_dt() -> f64 {
    Options::DEFAULT_DT_S
}
fn default_entry() -> f64 {
    Scenario::DEFAULT_WIND_ENTRY_S
}
fn default_min() -> f64 {
    0.0
}
fn default_tolerance() -> f64 {
    0.1
}

fn default_warm_start() -> bool {
    true
}

impl Default for SimulationSection {
    fn default() -> Self {
        SimulationSection {
            duration_s: default_duration(),
            dt_s: default_dt(),
            wind_entry_s: default_entry(),
        }
    }
}

/// The grid: every vehicle speed with every attack angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSection {
    /// Vehicle speeds V_T, km/h, strictly increasing (allowed 10 … 600).
    pub vehicle_speed_kmh: Vec<f64>,
    /// Wind attack angles α_w, degrees, strictly increasing (allowed 0 … 360).
    pub attack_angle_deg: Vec<f64>,
}

/// The wind-speed search range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindRange {
    /// Lowest wind U_min, m/s (default 0; allowed 0 … 100, below `max`).
    #[serde(default = "default_min")]
    pub min: f64,
    /// Highest wind U_max, m/s (allowed 0 … 100, above `min`).
    pub max: f64,
    /// Width of the final bracket of each critical speed, m/s (default 0.1; allowed 0.001 …
    /// max − min).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Warm start (default true): search the grid points in hierarchical levels and start each
    /// point's search from critical speeds interpolated from the points around it (see
    /// `xwind_sweep::search::schedule`); false searches every point from scratch, all in parallel.
    #[serde(default = "default_warm_start")]
    pub warm_start: bool,
}

/// The winds of a parameter study (`"study": { "wind_speed_ms": [..] }`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// Wind speeds U simulated at every grid point, m/s, strictly increasing (allowed 0 … 100).
    pub wind_speed_ms: Vec<f64>,
}

/// What a sweep does at every grid point.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepMode {
    /// Search the critical wind speed of every criterion in this range (`boundaries.json`).
    Search(WindRange),
    /// Simulate every listed wind and record the criteria values (`study.json`).
    Study(StudySection),
}

/// `"all"` or a list of criterion keys.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum CriteriaSelection {
    /// Every criterion of [`CRITERIA`].
    #[default]
    All,
    /// These keys.
    List(Vec<String>),
}

impl Serialize for CriteriaSelection {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            CriteriaSelection::All => s.serialize_str("all"),
            CriteriaSelection::List(v) => v.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for CriteriaSelection {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match Value::deserialize(d)? {
            Value::String(s) if s == "all" => Ok(CriteriaSelection::All),
            Value::Array(items) => items
                .into_iter()
                .map(|v| match v {
                    Value::String(s) => Ok(s),
                    other => Err(de::Error::custom(format!(
                        "expected a criterion key (string), got {other}"
                    ))),
                })
                .collect::<Result<Vec<_>, _>>()
                .map(CriteriaSelection::List),
            other => Err(de::Error::custom(format!(
                "expected \"all\" or a list of criterion keys ({}), got {other}",
                CRITERIA.join(", ")
            ))),
        }
    }
}

/// A sweep file as read (unvalidated).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Name; also the results folder `results/<name>/` (letters, digits, `-`, `_`, `.`).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Which model.
    #[serde(default)]
    pub model: ModelSection,
    /// Time settings of every run.
    #[serde(default)]
    pub simulation: SimulationSection,
    /// The grid.
    pub grid: GridSection,
    /// The wind-speed search range (required unless `study` is given; not allowed with it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_speed_ms: Option<WindRange>,
    /// A parameter study instead of a search: the winds simulated at every grid point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study: Option<StudySection>,
    /// Criteria to search, or to report in a study (default `"all"`).
    #[serde(default)]
    pub criteria: CriteriaSelection,
}

impl SweepFile {
    /// Parse sweep-file JSON. Errors name the key path (`grid.vehicle_speed_kmh[2]`).
    pub fn from_json(text: &str) -> Result<SweepFile, SpecError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let file = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
            let path = e.path().to_string();
            let key = if path == "." {
                String::from("(top level)")
            } else {
                path
            };
            SpecError::new(key, e.into_inner().to_string())
        })?;
        // Text after the sweep's object is refused, not ignored (SPEC §10).
        de.end().map_err(|e| {
            SpecError::new(
                "(top level)",
                format!("{e} after the sweep's JSON object: a sweep file holds one object"),
            )
        })?;
        Ok(file)
    }

    /// The model file named by the sweep, if any (the caller reads it).
    pub fn model_file(&self) -> Option<&str> {
        self.model.file.as_deref()
    }
}

/// A validated sweep with its resolved model.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Name (results folder).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The model section as given (the record of where the model came from).
    pub model_section: ModelSection,
    /// The resolved, validated model (base, then track, then overrides).
    pub model: Model,
    /// Time settings.
    pub simulation: SimulationSection,
    /// The grid.
    pub grid: GridSection,
    /// Search (with its range) or study (with its winds).
    pub mode: SweepMode,
    /// Criterion keys, in [`CRITERIA`] order.
    pub criteria: Vec<String>,
}

/// The resolved sweep as written to manifests (the model is written beside it).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolvedSweep<'a> {
    /// Name.
    pub name: &'a str,
    /// Description.
    pub description: &'a str,
    /// Model section as given.
    pub model: &'a ModelSection,
    /// Time settings.
    pub simulation: &'a SimulationSection,
    /// Grid.
    pub grid: &'a GridSection,
    /// Search range (search sweeps).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_speed_ms: Option<&'a WindRange>,
    /// Study winds (parameter studies).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study: Option<&'a StudySection>,
    /// Criteria (resolved list).
    pub criteria: &'a [String],
}

fn check_range(key: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), SpecError> {
    if !v.is_finite() || v < lo || v > hi {
        return Err(SpecError::new(
            key,
            format!("must be a finite number in [{lo}, {hi}] {unit}, got {v}"),
        ));
    }
    Ok(())
}

/// A list of distinct values in increasing order within `range` (grid axes, study winds).
fn check_axis(key: &str, values: &[f64], range: (f64, f64), unit: &str) -> Result<(), SpecError> {
    if values.is_empty() {
        return Err(SpecError::new(
            key,
            format!(
                "the list is empty: give at least one value in [{}, {}] {unit}",
                range.0, range.1
            ),
        ));
    }
    for (i, &v) in values.iter().enumerate() {
        check_range(&format!("{key}[{i}]"), v, range, unit)?;
    }
    for (i, &v) in values.iter().enumerate() {
        if let Some(j) = values[..i].iter().position(|&w| w == v) {
            return Err(SpecError::new(
                format!("{key}[{i}]"),
                format!("duplicate value {v} (also at [{j}]); every value must be distinct"),
            ));
        }
    }
    for i in 1..values.len() {
        if values[i] < values[i - 1] {
            return Err(SpecError::new(
                format!("{key}[{i}]"),
                format!(
                    "values must be in increasing order ({} after {})",
                    values[i],
                    values[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

fn check_name(name: &str) -> Result<(), SpecError> {
    let ok = !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        Ok(())
    } else {
        Err(SpecError::new(
            "name",
            format!(
                "'{name}' is not a valid name: use 1–100 letters, digits, '-', '_' or '.' (not starting with '.'); it names the results folder"
            ),
        ))
    }
}

fn resolve_criteria(sel: &CriteriaSelection) -> Result<Vec<String>, SpecError> {
    let list = match sel {
        CriteriaSelection::All => return Ok(CRITERIA.iter().map(|s| s.to_string()).collect()),
        CriteriaSelection::List(v) => v,
    };
    if list.is_empty() {
        return Err(SpecError::new(
            "criteria",
            format!(
                "the list is empty: use \"all\" or some of {}",
                CRITERIA.join(", ")
            ),
        ));
    }
    for (i, k) in list.iter().enumerate() {
        if !CRITERIA.contains(&k.as_str()) {
            return Err(SpecError::new(
                format!("criteria[{i}]"),
                format!("unknown criterion '{k}' (allowed: {})", CRITERIA.join(", ")),
            ));
        }
        if list[..i].contains(k) {
            return Err(SpecError::new(
                format!("criteria[{i}]"),
                format!("criterion '{k}' is listed twice"),
            ));
        }
    }
    Ok(CRITERIA
        .iter()
        .filter(|c| list.iter().any(|k| k == *c))
        .map(|s| s.to_string())
        .collect())
}

fn resolve_model(section: &ModelSection, base: Option<Model>) -> Result<Model, SpecError> {
    let model = match (&section.file, base) {
        (Some(_), Some(m)) => {
            for (key, v) in [
                ("model.vehicle", &section.vehicle),
                ("model.aero", &section.aero),
            ] {
                if v.is_some() {
                    return Err(SpecError::new(
                        key,
                        "not allowed together with model.file (the model file defines it; change it there or with model.overrides)",
                    ));
                }
            }
            m
        }
        (Some(f), None) => {
            return Err(SpecError::new(
                "model.file",
                format!(
                    "the model file '{f}' was not read (the caller reads it and passes the model)"
                ),
            ))
        }
        (None, Some(_)) => {
            return Err(SpecError::new(
                "model.file",
                "a base model was supplied but the sweep names no model file",
            ))
        }
        (None, None) => {
            if let Some(v) = &section.vehicle {
                if v != BUILTIN_VEHICLE {
                    return Err(SpecError::new(
                        "model.vehicle",
                        format!("unknown vehicle '{v}' (built in: {BUILTIN_VEHICLE}; other vehicles via model.file)"),
                    ));
                }
            }
            if let Some(a) = &section.aero {
                if a != BUILTIN_AERO {
                    return Err(SpecError::new(
                        "model.aero",
                        format!("unknown aerodynamic set '{a}' (built in: {BUILTIN_AERO}; other tables via model.file)"),
                    ));
                }
            }
            Model::default_model()
        }
    };
    let model = match section.track {
        Some(kind) => model.with_track(kind),
        None => model,
    };
    if section.overrides.is_empty() {
        return Ok(model);
    }
    let mut value = serde_json::to_value(model.to_file())
        .map_err(|e| SpecError::new("model", format!("cannot represent the model as JSON: {e}")))?;
    for (path, v) in &section.overrides {
        apply_override(&mut value, path, v.clone())
            .map_err(|m| SpecError::new(format!("model.overrides.{path}"), m))?;
    }
    Model::from_json(&value.to_string()).map_err(|e| {
        SpecError::new(
            "model.overrides",
            format!("the overridden model is invalid: {e}"),
        )
    })
}

fn check_search_range(w: WindRange) -> Result<WindRange, SpecError> {
    check_range("wind_speed_ms.min", w.min, WIND_RANGE_MS, "m/s")?;
    check_range("wind_speed_ms.max", w.max, WIND_RANGE_MS, "m/s")?;
    if w.min >= w.max {
        return Err(SpecError::new(
            "wind_speed_ms.min",
            format!(
                "must be below wind_speed_ms.max (got min = {}, max = {})",
                w.min, w.max
            ),
        ));
    }
    if !w.tolerance.is_finite() || w.tolerance < MIN_TOLERANCE_MS || w.tolerance > w.max - w.min {
        return Err(SpecError::new(
            "wind_speed_ms.tolerance",
            format!(
                "must be a finite number in [{MIN_TOLERANCE_MS}, max − min = {}] m/s, got {}",
                w.max - w.min,
                w.tolerance
            ),
        ));
    }
    Ok(w)
}

/// A sweep searches (`wind_speed_ms` range) or studies (`study.wind_speed_ms` list), never both.
fn resolve_mode(
    range: Option<WindRange>,
    study: Option<StudySection>,
) -> Result<SweepMode, SpecError> {
    match (range, study) {
        (Some(w), None) => check_search_range(w).map(SweepMode::Search),
        (None, Some(s)) => {
            check_axis(
                "study.wind_speed_ms",
                &s.wind_speed_ms,
                WIND_RANGE_MS,
                "m/s",
            )?;
            Ok(SweepMode::Study(s))
        }
        (Some(_), Some(_)) => Err(SpecError::new(
            "wind_speed_ms",
            "not used by a parameter study: `study` simulates the winds listed in \
             study.wind_speed_ms and searches nothing. Remove `wind_speed_ms`, or remove `study` \
             to search for critical wind speeds",
        )),
        (None, None) => Err(SpecError::new(
            "wind_speed_ms",
            "missing: give the search range, e.g. \"wind_speed_ms\": { \"max\": 60 }, or a \
             parameter study, e.g. \"study\": { \"wind_speed_ms\": [12, 16, 20] }",
        )),
    }
}

impl SweepSpec {
    /// Parse and validate sweep JSON with the built-in model (no `model.file`).
    pub fn from_json(text: &str) -> Result<SweepSpec, SpecError> {
        SweepSpec::from_file(SweepFile::from_json(text)?, None)
    }

    /// Validate a sweep file. `base_model` is the model read from `model.file` (required exactly
    /// when the sweep names one); otherwise the built-in model is used.
    pub fn from_file(file: SweepFile, base_model: Option<Model>) -> Result<SweepSpec, SpecError> {
        check_name(&file.name)?;
        let sim = &file.simulation;
        check_range(
            "simulation.duration_s",
            sim.duration_s,
            Scenario::DURATION_RANGE_S,
            "s",
        )?;
        check_range("simulation.dt_s", sim.dt_s, Options::DT_RANGE_S, "s")?;
        check_range(
            "simulation.wind_entry_s",
            sim.wind_entry_s,
            Scenario::WIND_ENTRY_RANGE_S,
            "s",
        )?;
        check_axis(
            "grid.vehicle_speed_kmh",
            &file.grid.vehicle_speed_kmh,
            SPEED_RANGE_KMH,
            "km/h",
        )?;
        check_axis(
            "grid.attack_angle_deg",
            &file.grid.attack_angle_deg,
            ANGLE_RANGE_DEG,
            "degrees",
        )?;
        let mode = resolve_mode(file.wind_speed_ms, file.study)?;
        let criteria = resolve_criteria(&file.criteria)?;
        // Backstop: every scenario of the grid must pass the solver's own checks.
        let winds = match &mode {
            SweepMode::Search(w) => vec![w.min, w.max],
            SweepMode::Study(s) => s.wind_speed_ms.clone(),
        };
        for p in grid_points(&file.grid.vehicle_speed_kmh, &file.grid.attack_angle_deg) {
            for &u in &winds {
                let sc = Scenario {
                    vehicle_speed_kmh: p.vehicle_speed_kmh,
                    wind_speed_ms: u,
                    attack_angle_deg: p.attack_angle_deg,
                    wind_entry_s: sim.wind_entry_s,
                    duration_s: sim.duration_s,
                };
                sc.validate().map_err(|e| {
                    SpecError::new(
                        "grid",
                        format!("the solver refuses the scenario V_T = {} km/h, α_w = {}°, U = {u} m/s: {e}", p.vehicle_speed_kmh, p.attack_angle_deg),
                    )
                })?;
            }
        }
        let model = resolve_model(&file.model, base_model)?;
        Ok(SweepSpec {
            name: file.name,
            description: file.description,
            model_section: file.model,
            model,
            simulation: file.simulation,
            grid: file.grid,
            mode,
            criteria,
        })
    }

    /// The search range, for a search sweep.
    pub fn search_range(&self) -> Option<&WindRange> {
        match &self.mode {
            SweepMode::Search(w) => Some(w),
            SweepMode::Study(_) => None,
        }
    }

    /// The study section, for a parameter study.
    pub fn study(&self) -> Option<&StudySection> {
        match &self.mode {
            SweepMode::Study(s) => Some(s),
            SweepMode::Search(_) => None,
        }
    }

    /// Whether this sweep is a parameter study.
    pub fn is_study(&self) -> bool {
        self.study().is_some()
    }

    /// The search configuration of every grid point (`None` for a study).
    pub fn search_config(&self) -> Option<SearchConfig> {
        self.search_range().map(|w| SearchConfig {
            u_min_ms: w.min,
            u_max_ms: w.max,
            tolerance_ms: w.tolerance,
            criteria: self.criteria.clone(),
            secant_variable: SecantVariable::default(),
            warm_start: w.warm_start,
        })
    }

    /// Simulations of the whole sweep when known up front: grid points × study winds for a study,
    /// `None` for a search (its run count depends on what it finds).
    pub fn simulations_total(&self) -> Option<usize> {
        self.study()
            .map(|s| self.points().len() * s.wind_speed_ms.len())
    }

    /// Grid points, row-major over `[speed][angle]`.
    pub fn points(&self) -> Vec<GridPoint> {
        grid_points(&self.grid.vehicle_speed_kmh, &self.grid.attack_angle_deg)
    }

    /// The resolved sweep (for manifests).
    pub fn resolved(&self) -> ResolvedSweep<'_> {
        ResolvedSweep {
            name: &self.name,
            description: &self.description,
            model: &self.model_section,
            simulation: &self.simulation,
            grid: &self.grid,
            wind_speed_ms: self.search_range(),
            study: self.study(),
            criteria: &self.criteria,
        }
    }

    /// Hash of everything that determines the results: the resolved model, simulation settings,
    /// grid and program version; for a search also the search range, criteria, search
    /// configuration and algorithm; for a study the study winds. Name and description are left
    /// out (renaming a sweep does not invalidate its journal), and so are a study's criteria:
    /// every run records every criterion, so choosing other criteria reuses the journal.
    pub fn config_hash(&self) -> String {
        config_hash(&self.hash_input())
    }

    /// The JSON value that [`Self::config_hash`] hashes.
    pub fn hash_input(&self) -> Value {
        match &self.mode {
            SweepMode::Search(_) => json!({
                "program_version": PROGRAM_VERSION,
                "search_version": SEARCH_VERSION,
                "search": self.search_config(),
                "simulation": self.simulation,
                "grid": self.grid,
                "model": self.model,
            }),
            SweepMode::Study(study) => json!({
                "program_version": PROGRAM_VERSION,
                "mode": "study",
                "study": study,
                "simulation": self.simulation,
                "grid": self.grid,
                "model": self.model,
            }),
        }
    }
}

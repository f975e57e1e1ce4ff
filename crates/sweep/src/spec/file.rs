//! The raw serde form of a sweep file (`deny_unknown_fields`), as read and before validation.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;
use xwind_solver::model::Alignment;
use xwind_solver::{Integrator, Options, Scenario, TrackKind, WindScenario};

use super::CriteriaSelection;
use crate::error::SpecError;

/// Which model to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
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
    /// caller reads it and passes the [`Model`](xwind_solver::Model) to
    /// [`SweepSpec::from_file`](super::SweepSpec::from_file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Values replaced in the resolved model, by dotted key path (`"vehicle.carbody.mass_kg"`;
    /// list items by index, `"aero.coefficients.3.cy"`). Applied after `track`; the model is then
    /// validated again.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub overrides: BTreeMap<String, Value>,
}

/// Time settings of every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Simulated time after wind entry, s (default 3.0; allowed 0.001 … 600).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Integration time step, s (default 1e-4; allowed 1e-7 … 1e-2, and below the model's
    /// stability limit, which the solver checks), or `"auto"`: the step the evaluation allows
    /// (`xwind_solver::accurate_step`: 5e-4 s on the rigid track with filtered criteria, else
    /// 1e-4 s), and at a grid speed whose stability limit is below that step the largest 1e-4/n s
    /// below the limit (low speeds on the ballasted track).
    #[serde(default = "default_dt")]
    pub dt_s: TimeStep,
    /// Time at which the car body enters the wind, s (default 0.2; allowed 0 … 10).
    #[serde(default = "default_entry")]
    pub wind_entry_s: f64,
    /// Stop a run once it has settled (`xwind_solver::settle`: from 1.5 s after the wind entry,
    /// every criterion unchanged for 0.5 s, no wheel risen by 20 mm and none without load; only
    /// steady winds settle). Default `true`: fig12a, fig12b and fig13 give byte-identical
    /// `boundaries.json` with and without it (`docs/DESIGN-NOTES.md`); `false` runs every run to
    /// its end time (and is part of the configuration hash).
    #[serde(default = "default_settled_stop", skip_serializing_if = "is_true")]
    pub settled_stop: bool,
    /// Time integration (SPEC §3.5): `zhai` (the paper's explicit method, the reference and
    /// default), `newmark-track` (the track implicit at physical masses; issue 21 stage 1) or
    /// `zhai-physical` (Zhai's method at physical track masses, a reference; tiny steps).
    /// Skipped when default, so configuration hashes of existing sweeps do not change.
    #[serde(default, skip_serializing_if = "Integrator::is_default")]
    pub integrator: Integrator,
}

fn default_settled_stop() -> bool {
    true
}
#[allow(clippy::trivially_copy_pass_by_ref)] // serde's skip_serializing_if passes a reference
fn is_true(b: &bool) -> bool {
    *b
}

fn default_duration() -> f64 {
    Scenario::DEFAULT_DURATION_S
}
fn default_dt() -> TimeStep {
    TimeStep::Seconds(Options::DEFAULT_DT_S)
}

/// `simulation.dt_s`: a time step in seconds, or `"auto"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum TimeStep {
    /// This step, s.
    Seconds(f64),
    /// The step the evaluation allows (`"auto"`).
    Auto(AutoStep),
}

/// The word `auto` of [`TimeStep::Auto`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum AutoStep {
    /// `"auto"`.
    Auto,
}

impl TimeStep {
    /// The step of a run of `model` with `integrator`, s: the given one, or
    /// [`xwind_solver::accurate_step`].
    pub fn seconds(self, model: &xwind_solver::Model, integrator: Integrator) -> f64 {
        match self {
            TimeStep::Seconds(s) => s,
            TimeStep::Auto(_) => xwind_solver::accurate_step(model, integrator),
        }
    }

    /// The step of a run of `model` with `integrator` at `vehicle_speed_kmh`, s: the given one;
    /// for `"auto"` [`Self::seconds`] where the model's stability limit at that speed allows it,
    /// else the default step's rule below the limit, 1e-4/n s
    /// ([`xwind_solver::step_for_evaluation`], as `xwind simulate --dt-s auto`). The limit falls
    /// at low speeds (the creep damping on the rail, f22/V), so the grid's low speeds can take a
    /// smaller step than its high ones. Errors where the model cannot be built at that speed.
    pub fn at_speed(
        self,
        model: &xwind_solver::Model,
        integrator: Integrator,
        vehicle_speed_kmh: f64,
    ) -> Result<f64, xwind_solver::InputError> {
        match self {
            TimeStep::Seconds(s) => Ok(s),
            TimeStep::Auto(_) => {
                let scenario = Scenario {
                    vehicle_speed_kmh,
                    ..Scenario::default()
                };
                xwind_solver::step_for_evaluation(model, &scenario, integrator)
            }
        }
    }
}

impl<'de> Deserialize<'de> for TimeStep {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<TimeStep, D::Error> {
        match Value::deserialize(d)? {
            Value::Number(n) => n
                .as_f64()
                .map(TimeStep::Seconds)
                .ok_or_else(|| serde::de::Error::custom("not a finite number")),
            Value::String(w) if w == "auto" => Ok(TimeStep::Auto(AutoStep::Auto)),
            other => Err(serde::de::Error::custom(format!(
                "expected a time step in seconds (e.g. 1e-4) or \"auto\", got {other}"
            ))),
        }
    }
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
            settled_stop: default_settled_stop(),
            integrator: Integrator::Zhai,
        }
    }
}

/// The grid: every vehicle speed with every attack angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GridSection {
    /// Vehicle speeds V_T, km/h, strictly increasing (allowed 10 … 600).
    pub vehicle_speed_kmh: Vec<f64>,
    /// Wind attack angles α_w, degrees, strictly increasing (allowed 0 … 360).
    pub attack_angle_deg: Vec<f64>,
}

/// The wind-speed search range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// Wind speeds U simulated at every grid point, m/s, strictly increasing (allowed 0 … 100).
    pub wind_speed_ms: Vec<f64>,
}

/// A sweep file as read (unvalidated).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// Criteria to search, or to report in a study (default `"all"`: the paper's ten and
    /// `derailment`).
    #[serde(default)]
    pub criteria: CriteriaSelection,
    /// The wind scenario of every run (`xwind_solver::WindScenario`; replaces the model's
    /// `wind`; default: the model's, `steady` for the built-in model). The searched wind speed is
    /// the scenario's reference speed (the gust peak û for a gust).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindScenario>,
    /// The track alignment of every run (`xwind_solver::model::Alignment`; replaces the model's
    /// `track.alignment`; default: the model's, tangent for the built-in model). A curve given by
    /// `a_q_ms2` and `cant_mm` takes its radius from each grid speed (SPEC §3.8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alignment: Option<Alignment>,
    /// Several track alignments (not with `alignment`): the sweep runs once per alignment, each
    /// into `alignments/<label>/` of the results folder, and writes the index `alignments.json`
    /// (`xwind_sweep::alignments`). A search only; not with `seeds`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alignments: Option<Vec<Alignment>>,
    /// The criterion that defines the warning boundary B_W (default `unloading`, the paper's;
    /// `running_gear_unloading` for the EN 14067-6 characteristic wind curve). Searched too.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary_criterion: Option<String>,
    /// Seeds of a `turbulent` wind: the sweep runs once per seed and reports the critical winds'
    /// median, 5 % and 95 % over them (`seeds.json`, `xwind_sweep::seeds`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<Vec<u64>>,
    /// How the boundaries are found: `dynamic` (default: time-domain runs and a search) or
    /// `quasi_static` (EN 14067-6's quasi-static method, `xwind_solver::quasi_static_critical_wind`:
    /// the wind at which the running-gear unloading of a static balance reaches its limit, no runs,
    /// milliseconds per point; writes `cwc_quasi_static.csv` as `xwind cwc --method quasi-static`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<SweepMethod>,
}

/// How a sweep finds its boundaries (`method` of a sweep file).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum SweepMethod {
    /// Time-domain runs of the coupled model and a search over the wind speed.
    #[default]
    Dynamic,
    /// The quasi-static balance of EN 14067-6 (running-gear unloading only).
    QuasiStatic,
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

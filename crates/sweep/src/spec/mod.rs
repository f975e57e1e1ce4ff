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

mod criteria;
mod file;
mod mode;
mod model;
mod validate;

use serde::Serialize;
use serde_json::{json, Value};

use crate::grid::{grid_points, GridPoint};
use crate::hash::config_hash;
use crate::search::{SearchConfig, SecantVariable};
use crate::{PROGRAM_VERSION, SEARCH_VERSION};
use xwind_solver::{Criterion, Model, Scenario};

pub use criteria::CriteriaSelection;
pub use file::{
    AutoStep, GridSection, ModelSection, SimulationSection, StudySection, SweepFile, SweepMethod,
    TimeStep, WindRange,
};
pub use mode::SweepMode;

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
    /// Criterion keys, in [`CRITERIA`](xwind_solver::CRITERIA) order.
    pub criteria: Vec<String>,
    /// The criterion of the warning boundary B_W (default [`Criterion::WARNING`], `unloading`).
    pub boundary_criterion: String,
    /// Seeds of a turbulent wind (empty: one sweep; [`crate::seeds`]).
    pub seeds: Vec<u64>,
    /// Track alignments of a sweep over alignments (empty: one sweep with the model's;
    /// [`crate::alignments`]).
    pub alignments: Vec<xwind_solver::model::Alignment>,
    /// Dynamic runs (default) or the quasi-static method.
    pub method: SweepMethod,
}

/// The resolved sweep as written to manifests (the model is written beside it).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
    /// The wind scenario, when not `steady`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind: Option<&'a xwind_solver::WindScenario>,
    /// The track alignment, when not tangent (informational: the model holds it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alignment: Option<&'a xwind_solver::model::Alignment>,
    /// The criterion of B_W, when not `unloading`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boundary_criterion: Option<&'a str>,
}

impl SweepSpec {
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
            wind: (!self.model.wind.is_steady()).then_some(&self.model.wind),
            alignment: (!self.model.track.alignment.is_tangent())
                .then_some(&self.model.track.alignment),
            boundary_criterion: (self.boundary_criterion != Criterion::WARNING.key())
                .then_some(self.boundary_criterion.as_str()),
        }
    }

    /// The sweep a `manifest.json` was written for, from its `sweep` and `model` values (what a
    /// merge of shards runs on, [`crate::merge`]). The caller checks [`Self::config_hash`]
    /// against the manifest's, which proves the rebuild exact.
    pub fn from_manifest(sweep: &Value, model: &Value) -> Result<SweepSpec, String> {
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Resolved {
            name: String,
            description: String,
            model: ModelSection,
            simulation: SimulationSection,
            grid: GridSection,
            #[serde(default)]
            wind_speed_ms: Option<WindRange>,
            #[serde(default)]
            study: Option<StudySection>,
            criteria: Vec<String>,
            // Informational: the resolved model (rebuilt below) holds the wind.
            #[serde(default, rename = "wind")]
            _wind: Option<Value>,
            // Informational too: the model holds the alignment.
            #[serde(default, rename = "alignment")]
            _alignment: Option<Value>,
            #[serde(default)]
            boundary_criterion: Option<String>,
        }
        let r: Resolved =
            serde_json::from_value(sweep.clone()).map_err(|e| format!("sweep: {e}"))?;
        let model = Model::from_json(&model.to_string()).map_err(|e| format!("model: {e}"))?;
        let mode = match (r.wind_speed_ms, r.study) {
            (Some(w), None) => SweepMode::Search(w),
            (None, Some(s)) => SweepMode::Study(s),
            _ => {
                return Err(String::from(
                    "sweep: needs exactly one of wind_speed_ms and study",
                ))
            }
        };
        Ok(SweepSpec {
            name: r.name,
            description: r.description,
            model_section: r.model,
            model,
            simulation: r.simulation,
            grid: r.grid,
            mode,
            criteria: r.criteria,
            boundary_criterion: r
                .boundary_criterion
                .unwrap_or_else(|| Criterion::WARNING.key().to_string()),
            seeds: Vec::new(),
            alignments: Vec::new(),
            method: SweepMethod::Dynamic,
        })
    }

    /// Hash of everything that determines the results: the resolved model, simulation settings,
    /// grid and program version; for a search also the search range, criteria, search
    /// configuration and algorithm; for a study the study winds. Name and description are left
    /// out (renaming a sweep does not invalidate its journal), and so are a study's criteria:
    /// every run records every criterion, so choosing other criteria reuses the journal.
    pub fn config_hash(&self) -> String {
        config_hash(&self.hash_input())
    }

    /// The time step of the runs at grid speed `vehicle_speed_kmh`, s ([`TimeStep::at_speed`]).
    pub fn time_step_at(&self, vehicle_speed_kmh: f64) -> Result<f64, xwind_solver::InputError> {
        self.simulation
            .dt_s
            .at_speed(&self.model, self.simulation.integrator, vehicle_speed_kmh)
    }

    /// The grid speeds whose step differs from the evaluation's (`"dt_s": "auto"` below the
    /// stability limit), as (km/h, s) in grid order; empty for a numeric step. A speed whose
    /// model cannot be built is left out (the sweep refuses it before any run).
    pub fn steps_below_limit(&self) -> Vec<(f64, f64)> {
        if !matches!(self.simulation.dt_s, TimeStep::Auto(_)) {
            return Vec::new();
        }
        let step = self
            .simulation
            .dt_s
            .seconds(&self.model, self.simulation.integrator);
        self.grid
            .vehicle_speed_kmh
            .iter()
            .filter_map(|&v| self.time_step_at(v).ok().map(|dt| (v, dt)))
            .filter(|&(_, dt)| dt != step)
            .collect()
    }

    /// The simulation section as hashed: as written, and with `"dt_s": "auto"` also the step it
    /// stands for (`dt_s_auto`) and, where a grid speed's stability limit is below it, that
    /// speed's step (`dt_s_auto_below_limit`, [km/h, s] pairs; absent when there is none), so
    /// that a change of either rule changes the hash.
    fn simulation_hash_input(&self) -> Value {
        let mut v = json!(self.simulation);
        if let TimeStep::Auto(_) = self.simulation.dt_s {
            v["dt_s_auto"] = json!(self
                .simulation
                .dt_s
                .seconds(&self.model, self.simulation.integrator));
            let below = self.steps_below_limit();
            if !below.is_empty() {
                v["dt_s_auto_below_limit"] = json!(below);
            }
        }
        v
    }

    /// The JSON value that [`Self::config_hash`] hashes.
    pub fn hash_input(&self) -> Value {
        match &self.mode {
            SweepMode::Search(_) => json!({
                "program_version": PROGRAM_VERSION,
                "search_version": SEARCH_VERSION,
                "search": self.search_config(),
                "simulation": self.simulation_hash_input(),
                "grid": self.grid,
                "model": self.model,
            }),
            SweepMode::Study(study) => json!({
                "program_version": PROGRAM_VERSION,
                "mode": "study",
                "study": study,
                "simulation": self.simulation_hash_input(),
                "grid": self.grid,
                "model": self.model,
            }),
        }
    }
}

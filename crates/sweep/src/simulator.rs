//! The one thing the sweep needs from the physics: "simulate this grid point at this wind".
//!
//! [`Simulator`] is a trait so that the search, journal and executor can be tested with synthetic
//! functions ([`crate::synthetic`]); [`SolverSimulator`] is the real adapter around
//! `xwind_solver::simulate`.

use xwind_solver::{InputError, Model, Options, Outcome, Scenario};

use crate::grid::GridPoint;
use crate::record::RunRecord;
use crate::spec::SimulationSection;

/// Runs one simulation. Implementations must be deterministic (same point and wind → same
/// record) for resume and thread-count independence to hold.
pub trait Simulator: Sync {
    /// Simulate `point` at wind `wind_ms` (m/s). An `Err` (invalid input, e.g. a time step beyond
    /// the stability limit) stops the sweep; derailment and divergence are records, not errors.
    fn run(&self, point: &GridPoint, wind_ms: f64) -> Result<RunRecord, InputError>;
}

/// Signature of `xwind_solver::simulate`.
pub type SimulateFn = fn(&Model, &Scenario, &Options) -> Result<Outcome, InputError>;

/// The real simulator: builds the [`Scenario`] of a grid point and calls the solver.
///
/// The solver function is injected (`SolverSimulator::new(model, sim, xwind_solver::simulate)`)
/// so that this crate does not depend on when `simulate` lands, and so that tests can stub it.
#[derive(Debug, Clone)]
pub struct SolverSimulator {
    /// The resolved, validated model.
    pub model: Model,
    /// Integration options (`history_interval_s = None`: sweeps keep no histories).
    pub options: Options,
    /// Wind entry and duration of every run.
    pub simulation: SimulationSection,
    /// The solver entry point.
    pub simulate: SimulateFn,
}

impl SolverSimulator {
    /// A simulator for `model` with the sweep's simulation settings; runs stop at derailment and
    /// record no history.
    pub fn new(model: Model, simulation: SimulationSection, simulate: SimulateFn) -> Self {
        let options = Options {
            dt_s: simulation.dt_s,
            history_interval_s: None,
            stop_at_derailment: true,
            ..Options::default()
        };
        SolverSimulator {
            model,
            options,
            simulation,
            simulate,
        }
    }

    /// The scenario of one run.
    pub fn scenario(&self, point: &GridPoint, wind_ms: f64) -> Scenario {
        Scenario {
            vehicle_speed_kmh: point.vehicle_speed_kmh,
            wind_speed_ms: wind_ms,
            attack_angle_deg: point.attack_angle_deg,
            wind_entry_s: self.simulation.wind_entry_s,
            duration_s: self.simulation.duration_s,
        }
    }
}

impl Simulator for SolverSimulator {
    fn run(&self, point: &GridPoint, wind_ms: f64) -> Result<RunRecord, InputError> {
        let scenario = self.scenario(point, wind_ms);
        let outcome = (self.simulate)(&self.model, &scenario, &self.options)?;
        Ok(RunRecord::from_outcome(&outcome))
    }
}

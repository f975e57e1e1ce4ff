//! The one thing the sweep needs from the physics: "simulate this grid point at this wind".
//!
//! [`Simulator`] is a trait so that the search, journal and executor can be tested with synthetic
//! functions ([`crate::synthetic`]); [`SolverSimulator`] is the real adapter around the solver's
//! run entry points (`xwind_solver::simulate_from_until` from a shared [`Prelude`], or an
//! injected [`SimulateFn`]).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use xwind_solver::{
    InputError, Model, Options, Outcome, Prelude, Scenario, SettleRule, SteadyOverturning, StopWhen,
};

use crate::grid::GridPoint;
use crate::manifest::SimulatedTime;
use crate::search::record::RunRecord;
use crate::search::schedule::LoadIndex;
use crate::spec::{SimulationSection, TimeStep};

/// Runs one simulation. Implementations must be deterministic (same point and wind → same
/// record) for resume and thread-count independence to hold.
pub trait Simulator: Sync {
    /// Simulate `point` at wind `wind_ms` (m/s), stopping early once every criterion of `stop`
    /// has exceeded its limit (a stopped run's record keeps only its exceeded criteria, see
    /// [`RunRecord::from_outcome`]). An `Err` (invalid input, e.g. a time step beyond the
    /// stability limit) stops the sweep; derailment and divergence are records, not errors.
    fn run(&self, point: &GridPoint, wind_ms: f64, stop: StopWhen)
        -> Result<RunRecord, InputError>;

    /// A steady wind-load index of the model for warm-start predictions
    /// ([`crate::search::schedule`]); None: predictions interpolate the critical wind speeds
    /// themselves.
    fn load_index(&self) -> Option<&dyn LoadIndex> {
        None
    }

    /// The simulated time of the runs so far (None: not counted).
    fn simulated(&self) -> Option<SimulatedTime> {
        None
    }
}

/// Signature of `xwind_solver::simulate_until`.
pub type SimulateFn = fn(&Model, &Scenario, &Options, StopWhen) -> Result<Outcome, InputError>;

/// The real simulator: builds the [`Scenario`] of a grid point and calls the solver.
///
/// Two ways to run, chosen by [`Self::share_prelude`]:
/// - [`SolverSimulator::solver`] (what the CLI uses, `share_prelude = true`): every run of a grid
///   point continues from that point's [`Prelude`] (built by `Prelude::new` and kept for the
///   last [`PRELUDES_KEPT`] points) through `xwind_solver::simulate_from_until`. The
///   [`Self::simulate`] field is then never called.
/// - [`SolverSimulator::new`] (`share_prelude = false`): every run calls the injected
///   [`Self::simulate`] from scratch, e.g. `xwind_solver::simulate_until`, or a stub in tests.
#[derive(Debug, Clone)]
pub struct SolverSimulator {
    /// The resolved, validated model.
    pub model: Model,
    /// Integration options (`history_interval_s = None`: sweeps keep no histories).
    pub options: Options,
    /// Wind entry and duration of every run.
    pub simulation: SimulationSection,
    /// The solver entry point of a run from scratch; used only when `share_prelude` is false.
    pub simulate: SimulateFn,
    /// Continue every run of a grid point from one shared [`Prelude`] (static equilibrium and
    /// the roll-up to the wind entry, which do not depend on the wind speed) through
    /// `xwind_solver::simulate_from_until`, instead of calling `simulate`; bit-identical results,
    /// and each run saves the static solve and the time before the wind entry (measured:
    /// `docs/DESIGN-NOTES.md`).
    pub share_prelude: bool,
    /// The steady overturning moment of the model's car body: the load index of the warm start.
    pub overturning: SteadyOverturning,
    /// Recently built preludes, by grid point index (at most [`PRELUDES_KEPT`]).
    preludes: Arc<Mutex<Kept>>,
    /// The steps of `"dt_s": "auto"` worked out so far, (km/h, s).
    steps: Arc<Mutex<Vec<(f64, f64)>>>,
    /// Simulated time of the runs so far.
    counts: Arc<Counts>,
}

/// Simulated time in whole microseconds (integers: the sums do not depend on the order in which
/// the threads finish).
#[derive(Debug, Default)]
struct Counts {
    runs: AtomicU64,
    simulated_us: AtomicU64,
    settled_runs: AtomicU64,
    saved_us: AtomicU64,
}

impl Counts {
    fn add(&self, outcome: &Outcome) {
        let us = |s: f64| (s.max(0.0) * 1e6).round() as u64;
        let run = &outcome.summary.run;
        self.runs.fetch_add(1, Ordering::Relaxed);
        self.simulated_us
            .fetch_add(us(run.simulated_s), Ordering::Relaxed);
        if let Some(at) = run.settled_at_s {
            self.settled_runs.fetch_add(1, Ordering::Relaxed);
            let end = outcome.summary.scenario.end_s();
            self.saved_us.fetch_add(us(end - at), Ordering::Relaxed);
        }
    }

    fn get(&self) -> SimulatedTime {
        let s = |a: &AtomicU64| a.load(Ordering::Relaxed) as f64 * 1e-6;
        SimulatedTime {
            runs: self.runs.load(Ordering::Relaxed),
            simulated_s: s(&self.simulated_us),
            settled_runs: self.settled_runs.load(Ordering::Relaxed),
            settled_saved_s: s(&self.saved_us),
        }
    }
}

/// Preludes kept, by grid point index.
type Kept = Vec<(usize, Arc<Prelude>)>;

/// Preludes kept by a [`SolverSimulator`] (a grid point's runs are sequential, so this only has
/// to cover the points in flight).
pub const PRELUDES_KEPT: usize = 16;

impl SolverSimulator {
    /// A simulator for `model` with the sweep's simulation settings; runs stop at derailment and
    /// record no history.
    pub fn new(model: Model, simulation: SimulationSection, simulate: SimulateFn) -> Self {
        let options = Options {
            dt_s: simulation.dt_s.seconds(&model, simulation.integrator),
            history_interval_s: None,
            stop_at_derailment: true,
            settle: simulation.settled_stop.then_some(SettleRule::SWEEP),
            integrator: simulation.integrator,
            ..Options::default()
        };
        SolverSimulator {
            overturning: SteadyOverturning::new(&model),
            model,
            options,
            simulation,
            simulate,
            share_prelude: false,
            preludes: Arc::new(Mutex::new(Vec::new())),
            steps: Arc::new(Mutex::new(Vec::new())),
            counts: Arc::new(Counts::default()),
        }
    }

    /// The simulator of `xwind_solver`, sharing one prelude per grid point (see
    /// [`Self::share_prelude`]).
    pub fn solver(model: Model, simulation: SimulationSection) -> Self {
        SolverSimulator {
            share_prelude: true,
            ..SolverSimulator::new(model, simulation, xwind_solver::simulate_until)
        }
    }

    /// The step of the runs at `vehicle_speed_kmh` where it is not [`Self::options`]' (a
    /// `"dt_s": "auto"` below the stability limit at that speed, [`TimeStep::at_speed`]); worked
    /// out once per speed.
    fn step_at(&self, vehicle_speed_kmh: f64) -> Result<Option<f64>, InputError> {
        if !matches!(self.simulation.dt_s, TimeStep::Auto(_)) {
            return Ok(None);
        }
        let lock = || self.steps.lock().unwrap_or_else(|e| e.into_inner());
        let known = lock()
            .iter()
            .find(|(v, _)| *v == vehicle_speed_kmh)
            .map(|&(_, dt)| dt);
        let dt = match known {
            Some(dt) => dt,
            None => {
                let dt = self.simulation.dt_s.at_speed(
                    &self.model,
                    self.simulation.integrator,
                    vehicle_speed_kmh,
                )?;
                lock().push((vehicle_speed_kmh, dt));
                dt
            }
        };
        Ok((dt != self.options.dt_s).then_some(dt))
    }

    /// The prelude of `point` (built from `scenario` with `options` if not kept).
    fn prelude(
        &self,
        point: &GridPoint,
        scenario: &Scenario,
        options: &Options,
    ) -> Result<Arc<Prelude>, InputError> {
        let kept = |list: &Kept| {
            list.iter()
                .find(|(i, p)| *i == point.index && p.fits(&self.model, scenario, options))
                .map(|(_, p)| Arc::clone(p))
        };
        if let Some(p) = kept(&self.preludes.lock().unwrap_or_else(|e| e.into_inner())) {
            return Ok(p);
        }
        // Built outside the lock: other points' runs go on meanwhile.
        let p = Arc::new(Prelude::new(&self.model, scenario, options)?);
        let mut list = self.preludes.lock().unwrap_or_else(|e| e.into_inner());
        list.retain(|(i, _)| *i != point.index);
        if list.len() >= PRELUDES_KEPT {
            list.remove(0);
        }
        list.push((point.index, Arc::clone(&p)));
        Ok(p)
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
    fn run(
        &self,
        point: &GridPoint,
        wind_ms: f64,
        stop: StopWhen,
    ) -> Result<RunRecord, InputError> {
        let scenario = self.scenario(point, wind_ms);
        let at_speed;
        let options = match self.step_at(point.vehicle_speed_kmh)? {
            Some(dt_s) => {
                at_speed = Options {
                    dt_s,
                    ..self.options.clone()
                };
                &at_speed
            }
            None => &self.options,
        };
        let outcome = if self.share_prelude {
            let prelude = self.prelude(point, &scenario, options)?;
            xwind_solver::simulate_from_until(&prelude, &self.model, &scenario, options, stop)?
        } else {
            (self.simulate)(&self.model, &scenario, options, stop)?
        };
        self.counts.add(&outcome);
        Ok(RunRecord::from_outcome(&outcome))
    }

    fn load_index(&self) -> Option<&dyn LoadIndex> {
        Some(&self.overturning)
    }

    fn simulated(&self) -> Option<SimulatedTime> {
        Some(self.counts.get())
    }
}

//! One crosswind run: build the coupled system, find the static equilibrium, integrate with Zhai's
//! method, stream the criteria and the derailment detector, and summarise (SPEC §3.5, §3.6, §7).

use std::time::Instant;

use crate::channels;
use crate::criteria::{Judge, JudgeSetup, StopWhen};
use crate::divergence::{diverged, TRACK_CHECK_EVERY};
use crate::equilibrium::static_equilibrium;
use crate::error::InputError;
use crate::implicit::{Integrator, NewmarkTrackStep};
use crate::integrator::{Dynamics, Zhai, ZhaiState};
use crate::model::Model;
use crate::outcome::{
    AeroNote, History, ModelNote, Outcome, RunStats, RunStatus, StaticReport, Summary,
};
use crate::scenario::{Options, Scenario};
use crate::settle::SettleWatch;
use crate::system::{build_system_for, stability_limit, CoupledSystem, StabilityLimit};
use crate::vehicle::{dof, ix, wheelset_body};

/// Windward side for the wind direction: 0 left for α in (0°, 180°), 1 right for (180°, 360°).
fn windward(scenario: &Scenario) -> Option<usize> {
    let s = scenario.attack_angle_deg.to_radians().sin();
    if scenario.wind_speed_ms == 0.0 || s.abs() < 1e-9 {
        None
    } else if s > 0.0 {
        Some(0)
    } else {
        Some(1)
    }
}

/// Validate the inputs and build the system, checking the time step against the model's explicit
/// stability limit.
fn prepare(
    model: &Model,
    scenario: &Scenario,
    options: &Options,
) -> Result<CoupledSystem, InputError> {
    scenario.validate()?;
    options.validate()?;
    model.criteria.filter.check_step(options.dt_s)?;
    let (sys, limit) = build_checked(model, scenario, options.integrator)?;
    let dt_max = limit.dt_s();
    if options.dt_s > dt_max {
        return Err(InputError::new(
            "dt_s",
            format!(
                "{} s is beyond the explicit stability limit of this model at {} km/h ({dt_max:.3e} s, \
                 {}; {}, kept with a 20 % margin); allowed {:.0e} … {dt_max:.3e} s: use a time step ≤ {dt_max:.2e} s, \
                 e.g. {:.4e} s",
                options.dt_s,
                scenario.vehicle_speed_kmh,
                limit.binding(),
                limit.rule(),
                Options::DT_RANGE_S.0,
                default_step_below(dt_max),
            ),
        ));
    }
    Ok(sys)
}

/// Validate the scenario, build the system and compute its explicit stability limit; a model
/// that no time step can integrate is refused.
pub(crate) fn build_checked(
    model: &Model,
    scenario: &Scenario,
    integrator: Integrator,
) -> Result<(CoupledSystem, StabilityLimit), InputError> {
    scenario.validate()?;
    let mut sys = build_system_for(model, scenario, integrator)?;
    // The implicit track has no explicit limit of its own (the run sets up its step).
    sys.track_implicit = integrator.implicit_track();
    let limit = stability_limit(&sys, model);
    sys.track_implicit = false;
    let dt = limit.dt_s();
    // NOTE: no time step can integrate a model whose stiffest mode is this fast: some mass,
    // inertia or stiffness is far outside its physical range (a typing slip of many decades).
    if dt.is_nan() || dt < Options::DT_RANGE_S.0 {
        return Err(InputError::new(
            "model",
            format!(
                "the explicit stability limit of this model is {dt:.3e} s (its stiffest mode \
                 is too fast for any time step): a mass or inertia is far too small, or a \
                 stiffness far too large; check the values against `xwind model show`"
            ),
        ));
    }
    Ok((sys, limit))
}

/// The default time step for a stability limit `dt_max`: [`Options::DEFAULT_DT_S`] where it is
/// stable, else the largest DEFAULT_DT_S/n (n = 2, 3, …) within the limit, so that every output
/// time of the default grid stays a time of the finer one.
pub(crate) fn default_step_below(dt_max: f64) -> f64 {
    let d = Options::DEFAULT_DT_S;
    if d <= dt_max {
        d
    } else {
        d / (d / dt_max).ceil()
    }
}

/// The explicit stability limit of Zhai's method for `model` at the speed of `scenario`, s
/// (SPEC §3.5, §10): a time step beyond it is refused. It falls at low speeds, where the creep
/// damping f22/V of the wheels on the light rail grows (see `system::stability_limit`).
pub fn stability_limit_s(model: &Model, scenario: &Scenario) -> Result<f64, InputError> {
    crate::implicit::stability_limit_for(model, scenario, Integrator::Zhai)
}

/// The time step to use when none is given, s: [`Options::DEFAULT_DT_S`] (1e-4 s) wherever the
/// model's explicit stability limit allows it — with the default model every speed from
/// 140 km/h up, on both tracks — and below the limit DEFAULT_DT_S/n with the smallest integer n
/// that is stable (e.g. 5e-5 s at 100 km/h on the ballasted track).
pub fn default_time_step(model: &Model, scenario: &Scenario) -> Result<f64, InputError> {
    stability_limit_s(model, scenario).map(default_step_below)
}

/// Check a model, scenario and options without running: everything [`simulate`] checks before
/// its first step. Sweeps call it for every grid speed before any run (SPEC §10).
pub fn preflight(model: &Model, scenario: &Scenario, options: &Options) -> Result<(), InputError> {
    prepare(model, scenario, options).map(|_| ())
}

/// Run one crosswind simulation (SPEC §3.5): static equilibrium, then Zhai's method until the end
/// time, derailment (unless told to continue) or divergence.
pub fn simulate(
    model: &Model,
    scenario: &Scenario,
    options: &Options,
) -> Result<Outcome, InputError> {
    simulate_until(model, scenario, options, StopWhen::NEVER)
}

/// [`simulate`], stopping early once every criterion of `stop` has exceeded its limit
/// ([`RunStatus::Stopped`]). Up to the stop the run is bit-identical to [`simulate`]'s.
pub fn simulate_until(
    model: &Model,
    scenario: &Scenario,
    options: &Options,
    stop: StopWhen,
) -> Result<Outcome, InputError> {
    let clock = Instant::now();
    let mut run = Run::start(model, scenario, options)?;
    run.advance(options, false, stop);
    Ok(run.finish(model, clock.elapsed().as_secs_f64()))
}

/// The state of a run just before the wind reaches the car body: static equilibrium solved and
/// the vehicle rolled up to the last time step whose evaluation carries no aerodynamic load.
///
/// Up to that step a run does not depend on the wind speed, so runs of a sweep that differ only
/// in U (and share the windward side) can all continue from one prelude ([`simulate_from`]);
/// their results are bit-identical to [`simulate`]'s, which runs through the same code.
#[derive(Debug, Clone)]
pub struct Prelude {
    model: Model,
    options: Options,
    run: Run,
}

impl Prelude {
    /// Solve the static equilibrium and roll the vehicle up to the wind entry of `scenario`.
    pub fn new(
        model: &Model,
        scenario: &Scenario,
        options: &Options,
    ) -> Result<Prelude, InputError> {
        let mut run = Run::start(model, scenario, options)?;
        run.advance(options, true, StopWhen::NEVER);
        Ok(Prelude {
            model: model.clone(),
            options: options.clone(),
            run,
        })
    }

    /// Whether a run of `scenario` can continue from this prelude: the same model and options, the
    /// same scenario but for the wind speed and attack angle, the same windward side, and a
    /// prelude that stopped at the wind entry (not at a derailment, a divergence or the end).
    pub fn fits(&self, model: &Model, scenario: &Scenario, options: &Options) -> bool {
        let a = &self.run.scenario;
        self.run.paused
            && a.vehicle_speed_kmh == scenario.vehicle_speed_kmh
            && a.wind_entry_s == scenario.wind_entry_s
            && a.duration_s == scenario.duration_s
            && windward(a) == windward(scenario)
            && self.options == *options
            && self.model == *model
    }
}

/// Run one crosswind simulation from a [`Prelude`] (see there); falls back to [`simulate`] when
/// the prelude does not fit the run. The run's `wall_s` counts only the time spent here.
pub fn simulate_from(
    prelude: &Prelude,
    model: &Model,
    scenario: &Scenario,
    options: &Options,
) -> Result<Outcome, InputError> {
    simulate_from_until(prelude, model, scenario, options, StopWhen::NEVER)
}

/// [`simulate_from`] with an early stop (see [`simulate_until`]).
pub fn simulate_from_until(
    prelude: &Prelude,
    model: &Model,
    scenario: &Scenario,
    options: &Options,
    stop: StopWhen,
) -> Result<Outcome, InputError> {
    if !prelude.fits(model, scenario, options) {
        return simulate_until(model, scenario, options, stop);
    }
    let clock = Instant::now();
    scenario.validate()?;
    let mut run = prelude.run.clone();
    run.sys.set_wind(scenario);
    run.scenario = scenario.clone();
    run.advance(options, false, stop);
    Ok(run.finish(model, clock.elapsed().as_secs_f64()))
}

/// Everything the step loop reads and changes (cloned to share a [`Prelude`]).
#[derive(Debug, Clone)]
struct Run {
    scenario: Scenario,
    sys: CoupledSystem,
    zhai: Zhai,
    st: ZhaiState,
    /// The staggered implicit-track step (`None`: Zhai's method for everything).
    staggered: Option<NewmarkTrackStep>,
    p0_flat: [f64; 8],
    p0: [[f64; 2]; 4],
    judge: Judge,
    history: Option<History>,
    rec_every: Option<u64>,
    status: RunStatus,
    step: u64,
    /// Stopped by [`Run::advance`] at the wind entry (not at the end).
    paused: bool,
    /// The curve's steady state (`None` on tangent track).
    curve: Option<crate::outcome::CurveNote>,
    /// The wind is steady: the settled-run stop may apply ([`crate::settle`]).
    steady_wind: bool,
    /// Stopped as settled at this time, s.
    settled_at_s: Option<f64>,
}

impl Run {
    /// Validate, build, solve the static equilibrium and set up the monitors (state at t = 0).
    fn start(model: &Model, scenario: &Scenario, options: &Options) -> Result<Run, InputError> {
        let mut sys = prepare(model, scenario, options)?;
        sys.contact_scan_interval = u64::from(options.contact_scan_every);
        let eq = static_equilibrium(&mut sys, 0.0).map_err(|e| {
            InputError::new(
                "model",
                format!(
                    "no static equilibrium: {e}; the vehicle cannot stand on the track with these \
                     parameters (a mass, stiffness or geometry value far outside its usual range?); \
                     check the values against `xwind model show`"
                ),
            )
        })?;
        // NOTE (curve): the criteria's static loads P0 are those of tangent track (EN 14067-6's
        // Q0), so that the curve's steady load transfer counts in the unloading; the run starts
        // from the steady curving state `eq`.
        let curve_note = sys
            .curve
            .map(|c| crate::curve::note(&c, &sys, &eq, windward(scenario)));
        let p0_flat = match &curve_note {
            None => eq.wheel_loads,
            Some(_) => tangent_wheel_loads(model, scenario, options)?,
        };
        let p0 = [
            [p0_flat[0], p0_flat[1]],
            [p0_flat[2], p0_flat[3]],
            [p0_flat[4], p0_flat[5]],
            [p0_flat[6], p0_flat[7]],
        ];
        if p0_flat.iter().any(|p| p.is_nan() || *p <= 0.0) {
            return Err(InputError::new(
                "model",
                "the static equilibrium has a wheel without load (check the profiles, gauge and back-to-back)",
            ));
        }
        // Free rolling: spin perturbation so that each wheelset rolls at its static contact radius.
        let speed = sys.speed;
        let mut v0 = vec![0.0; sys.n_q()];
        for w in 0..4 {
            let r = 0.5
                * (sys.contacts[w][0].points[0].geometry.radius
                    + sys.contacts[w][1].points[0].geometry.radius);
            if r > 0.0 {
                v0[ix(wheelset_body(w), dof::PITCH)] = speed / sys.vehicle.r0 - speed / r;
            }
        }
        // On a curve the steady spin rates were solved with the equilibrium.
        if let Some(spin) = eq.spin_rates {
            for (w, s) in spin.iter().enumerate() {
                v0[ix(wheelset_body(w), dof::PITCH)] = *s;
            }
        }

        let judge = Judge::new(
            model,
            &JudgeSetup {
                p0,
                static_contacts: &sys.contacts,
                wheel: &sys.contact.geometry.wheel,
                rolling_circle_half_spacing_m: sys.vehicle.rolling_circle_half_spacing,
                speed,
                dt: options.dt_s,
                windward: windward(scenario),
                from_s: scenario.wind_entry_s,
                end_s: scenario.end_s(),
                bodies: &sys.vehicle.bodies,
                steady_window_s: options.steady_window_s,
                steady_tolerance: options.steady_tolerance,
                transition: sys.transition.as_ref(),
            },
        );

        let zhai = Zhai::new(options.dt_s);
        let st = zhai.start(&mut sys, 0.0, eq.q.clone(), v0, eq.y.clone());
        let staggered = NewmarkTrackStep::for_run(options.integrator, &zhai, &mut sys)?;
        let history = options.history_interval_s.map(|_| History {
            columns: channels::history_columns(),
            rows: Vec::new(),
        });
        let rec_every = options
            .history_interval_s
            .map(|h| ((h / options.dt_s).round() as u64).max(1));
        Ok(Run {
            scenario: scenario.clone(),
            sys,
            zhai,
            st,
            staggered,
            p0_flat,
            p0,
            judge,
            history,
            rec_every,
            status: RunStatus::Completed,
            step: 0,
            paused: false,
            curve: curve_note,
            steady_wind: model.wind.is_steady(),
            settled_at_s: None,
        })
    }

    /// Step until the end time, derailment (if the options stop there), divergence or the early
    /// stop `stop`; with `pause_at_wind`, stop instead at the last state before the first
    /// evaluation that carries aerodynamic load (see [`Prelude`]).
    fn advance(&mut self, options: &Options, pause_at_wind: bool, stop: StopWhen) {
        let scenario = &self.scenario;
        let n_steps = (scenario.end_s() / options.dt_s).round() as u64;
        self.paused = false;
        let mut settle = options
            .settle
            .filter(|_| self.steady_wind && !pause_at_wind)
            .map(|rule| {
                // NOTE (transition): nothing settles before the whole vehicle is in the curve.
                let from = match &self.sys.transition {
                    Some(tr) => scenario.wind_entry_s.max(tr.time_in_curve()),
                    None => scenario.wind_entry_s,
                };
                SettleWatch::new(rule, options.dt_s, from)
            });
        loop {
            if pause_at_wind && self.sys.wind_ramp(self.st.t + self.zhai.dt) > 0.0 {
                self.paused = true;
                return;
            }
            // Sample the state just evaluated (time st.t).
            let (sys, st) = (&self.sys, &self.st);
            let t = st.t;
            self.judge.sample(&sys.contacts);
            if let (Some(h), Some(every)) = (self.history.as_mut(), self.rec_every) {
                if self.step.is_multiple_of(every) {
                    let aero = (sys.wind_loads, sys.steady_wind);
                    let row = channels::history_row(t, &st.q, self.judge.samples(), &self.p0, aero);
                    h.rows.push(row);
                }
            }
            if let Some(reason) =
                diverged(&st.q, &st.v, self.step.is_multiple_of(TRACK_CHECK_EVERY))
            {
                self.status = RunStatus::Diverged { at_s: t, reason };
                return;
            }
            if self
                .judge
                .observe(t, &sys.contacts, &st.q, &st.v, &sys.wind_loads)
                && options.stop_at_derailment
            {
                return;
            }
            if self.judge.stop_met(stop) {
                self.status = RunStatus::Stopped { at_s: t };
                return;
            }
            if let Some(watch) = settle.as_mut() {
                if watch.settled(self.step, t, &self.judge) {
                    self.settled_at_s = Some(t);
                    return;
                }
            }
            if self.step >= n_steps {
                return;
            }
            match self.staggered.as_mut() {
                None => self.zhai.step(&mut self.sys, &mut self.st),
                Some(nm) => nm.step(&self.zhai, &mut self.sys, &mut self.st),
            }
            self.step += 1;
        }
    }

    /// The outcome of a finished run; `wall` is the wall-clock time to report, s.
    fn finish(self, model: &Model, wall: f64) -> Outcome {
        let Run {
            scenario,
            sys,
            st,
            p0_flat,
            judge,
            history,
            mut status,
            curve,
            settled_at_s,
            staggered,
            ..
        } = self;
        if let Some(ev) = judge.derailment() {
            if matches!(status, RunStatus::Completed | RunStatus::Stopped { .. }) {
                status = RunStatus::Derailed {
                    mode: ev.mode,
                    at_s: ev.at_s,
                    wheel: ev.wheel.clone(),
                };
            }
        }
        let (criteria, derailment, peaks) = judge.report();
        let criteria_raw = judge.report_raw();
        let steady = judge.steady();
        let f = &model.criteria.filter;
        let criteria_filter = f.note().map(|note| crate::outcome::FilterNote {
            filter: *f,
            recalled: !f.recalled_keys().is_empty(),
            note,
        });
        let simulated = st.t;
        let wind = (!model.wind.is_steady()).then(|| {
            let (mean_ms, peak_ms) = model.wind.mean_and_peak(scenario.wind_speed_ms);
            let note = model.wind.estimate_note();
            crate::outcome::WindNote {
                kind: model.wind.kind().to_string(),
                mean_ms,
                peak_ms,
                estimate: note.is_some(),
                note,
            }
        });
        let summary = Summary {
            scenario,
            model: ModelNote {
                name: model.name.clone(),
                vehicle: model.vehicle.name.clone(),
                track_set: model.track.name.clone(),
                profiles: format!(
                    "{} on {}",
                    model.contact.wheel_profile.name(),
                    model.contact.rail_profile.name()
                ),
            },
            track: model.track.kind.to_string(),
            outcome: status,
            static_loads: StaticReport {
                wheel_load_n: p0_flat,
                weight_share_n: sys.vehicle.weight_share(),
            },
            criteria,
            criteria_filter,
            contact_law_note: model.contact.normal_law.note(),
            criteria_raw,
            derailment,
            peaks,
            steady,
            run: RunStats {
                steps: st.steps,
                simulated_s: simulated,
                wall_s: wall,
                real_time_factor: if wall > 0.0 { simulated / wall } else { 0.0 },
                settled_at_s,
            },
            wind,
            curve,
            aero: AeroNote {
                name: model.aero.name.clone(),
                estimate: model.aero.estimate,
                note: if model.aero.estimate {
                    "aerodynamic coefficients are an ESTIMATE, not measured data".into()
                } else {
                    "aerodynamic coefficients as supplied".into()
                },
            },
        };
        let work = crate::outcome::Work {
            steps: st.steps,
            contact_evaluations: sys.work.evaluations,
            contact_scans: sys.work.scans,
            contact_solve: staggered.map(|s| s.contact.stats).unwrap_or_default(),
        };
        Outcome {
            summary,
            history,
            work,
        }
    }
}

/// Static wheel loads of the model on tangent track at the scenario's speed (the criteria's P0 on
/// a curve).
fn tangent_wheel_loads(
    model: &Model,
    scenario: &Scenario,
    options: &Options,
) -> Result<[f64; 8], InputError> {
    let mut tangent = model.clone();
    tangent.track.alignment = crate::model::Alignment::Tangent;
    let mut sys = prepare(&tangent, scenario, options)?;
    let eq = static_equilibrium(&mut sys, 0.0).map_err(|e| {
        InputError::new(
            "model",
            format!("no static equilibrium on tangent track: {e}"),
        )
    })?;
    Ok(eq.wheel_loads)
}

//! The one place where a run is judged: the samples cut from the contacts, the monitors of every
//! criterion, the derailment detector (with the point-of-no-return test of the vehicle rocking
//! about its leeward rail), the motion peaks, the steady state, and the report of them all (the
//! `derailment` entry included). The run loop only feeds it.
//!
//! Under `criteria.filter` (`super::filter`) the monitors judge the filtered wheel forces (the
//! criteria of the report, of the early stop and of the sweeps) and a second set judges the raw
//! ones beside them ([`Judge::report_raw`]); the derailment detector, the motion peaks and the
//! steady block always read the raw state.

use std::collections::BTreeMap;

use super::derailment::{DerailmentDetector, DerailmentEvent, DetectorLimits};
use super::filter::{SlidingMean, WheelForceFilter};
use super::limits::GeometryLimits;
use super::steady::SteadyTracker;
use super::tipping::vehicle_on_leeward_rail;
use super::{Criterion, MonitorSetup, Monitors, Sample, StopWhen, WheelSample};
use crate::aero::BodyLoads;
use crate::contact::wheel_rail::WheelContact;
use crate::model::Model;
use crate::outcome::{CriterionResult, DerailmentReport, LiftEvent, Limit, Peaks, SteadyReport};
use crate::profiles::WheelProfile;
use crate::track::PerWheel;
use crate::vehicle::{dof, ix, BodyFrame, N_BODIES};

/// What the judge needs to know of the run before its first step.
#[derive(Debug, Clone, Copy)]
pub struct JudgeSetup<'a> {
    /// Static wheel loads P0 `[wheelset][side]`, N.
    pub p0: [[f64; 2]; 4],
    /// The static contacts (their rolling-circle heights are the zero of the wheel rise).
    pub static_contacts: &'a PerWheel<WheelContact>,
    /// The wheel profile in use.
    pub wheel: &'a WheelProfile,
    /// Half the distance between the rolling circles, m.
    pub rolling_circle_half_spacing_m: f64,
    /// Forward speed, m/s.
    pub speed: f64,
    /// Time step, s.
    pub dt: f64,
    /// Windward side: Some(0) left, Some(1) right, None no lateral wind component.
    pub windward: Option<usize>,
    /// Criteria are evaluated from this time on, s.
    pub from_s: f64,
    /// End time of the run, s (the steady block's windows end there).
    pub end_s: f64,
    /// The vehicle's bodies (design positions, masses, inertias): the point of no return.
    pub bodies: &'a [BodyFrame; N_BODIES],
    /// Window of the steady block, s.
    pub steady_window_s: f64,
    /// Tolerance of the steady block's settled rule.
    pub steady_tolerance: f64,
    /// The transition into the curve the run starts before, if any: the point of no return
    /// takes the car body's body force where it is at each time.
    pub transition: Option<&'a crate::curve::transition::Transition>,
}

/// Monitors, derailment detector and peaks of one run.
#[derive(Debug, Clone)]
pub struct Judge {
    from_s: f64,
    static_rise: [[f64; 2]; 4],
    samples: [[WheelSample; 2]; 4],
    rise: [[f64; 2]; 4],
    monitors: Monitors,
    /// The low-pass of the wheel forces, its output, and the raw monitors (filtered runs only).
    filter: Option<WheelForceFilter>,
    filtered: [[WheelSample; 2]; 4],
    raw: Option<Monitors>,
    max_normal_filtered: f64,
    detector: DerailmentDetector,
    bodies: [BodyFrame; N_BODIES],
    e0: f64,
    /// On a curve, the body force per unit mass in the track frame (lateral, vertical), m/s²:
    /// the point of no return is judged against it ([`RockingBody::under_body_force`]).
    body_force: Option<(f64, f64)>,
    /// On a transition, where the car body is at each time (its body force replaces
    /// `body_force`).
    transition: Option<crate::curve::transition::Transition>,
    p0: [[f64; 2]; 4],
    windward: Option<usize>,
    steady: SteadyTracker,
    peak_roll: f64,
    peak_lat: f64,
    max_normal: f64,
}

impl Judge {
    /// Resolve the limits (SPEC §4) and set up the monitors and the detector (SPEC §3.6).
    pub fn new(model: &Model, s: &JudgeSetup) -> Judge {
        let lma = model.contact.wheel_profile.name() == "LMA";
        let limits = GeometryLimits::resolve(&model.criteria, s.wheel, lma);
        let raw_setup = MonitorSetup {
            p0: s.p0,
            speed: s.speed,
            dt: s.dt,
            windward: s.windward,
            wheel_rise_limit: limits.wheel_rise_m,
            contact_band: limits.contact_band_m,
            geometry_note: limits.note,
            ratio_window: None,
            filter_note: None,
        };
        let f = &model.criteria.filter;
        let (monitors, raw, filter) = if f.is_active() {
            let setup = MonitorSetup {
                ratio_window: SlidingMean::samples(f.window_m, s.speed, s.dt),
                filter_note: f.note(),
                ..raw_setup.clone()
            };
            (
                Monitors::new(&model.criteria, &setup),
                Some(Monitors::new(&model.criteria, &raw_setup)),
                Some(WheelForceFilter::new(f, s.dt)),
            )
        } else {
            (Monitors::new(&model.criteria, &raw_setup), None, None)
        };
        let h_c = model.vehicle.carbody.cog_height_m;
        let tipping = model.derailment.tipping_roll_deg.map_or(
            (s.rolling_circle_half_spacing_m / h_c).atan(),
            f64::to_radians,
        );
        let detector = DerailmentDetector::new(
            DetectorLimits {
                lift: model.derailment.overturn_lift_mm * 1e-3,
                tipping_roll: tipping,
                margin: model.derailment.flange_climb_margin_mm * 1e-3,
                flange_tip_y: s.wheel.flange_tip_y_m,
                rule: model.derailment.overturning_rule,
            },
            s.windward,
        );
        Judge {
            from_s: s.from_s,
            static_rise: s
                .static_contacts
                .map(|w| w.map(|c| c.rolling_circle_height)),
            samples: [[WheelSample::default(); 2]; 4],
            rise: [[0.0; 2]; 4],
            monitors,
            filter,
            filtered: [[WheelSample::default(); 2]; 4],
            raw,
            max_normal_filtered: 0.0,
            detector,
            bodies: *s.bodies,
            e0: s.rolling_circle_half_spacing_m,
            // NOTE (curve): checked when the run was built, so an error here cannot happen.
            body_force: crate::curve::from_model(model, s.speed)
                .ok()
                .flatten()
                .map(|c| c.body_acceleration()),
            transition: s.transition.cloned(),
            p0: s.p0,
            windward: s.windward,
            steady: SteadyTracker::new(s.steady_window_s, s.steady_tolerance, s.end_s, s.from_s),
            peak_roll: 0.0,
            peak_lat: 0.0,
            max_normal: 0.0,
        }
    }

    /// Cut the samples of this instant from the contacts (read by [`Self::samples`] and
    /// [`Self::observe`]).
    pub fn sample(&mut self, contacts: &PerWheel<WheelContact>) {
        for w in 0..4 {
            for s in 0..2 {
                let c = &contacts[w][s];
                let sign = if s == 0 { -1.0 } else { 1.0 };
                self.rise[w][s] = c.rolling_circle_height - self.static_rise[w][s];
                let normal: f64 = c.points[..c.n_points].iter().map(|p| p.normal_force).sum();
                self.samples[w][s] = WheelSample {
                    p: c.vertical(),
                    q_field: -c.lateral(),
                    q: sign * c.lateral(),
                    rise: self.rise[w][s],
                    contact_y: c.contact_y,
                    normal,
                };
            }
        }
    }

    /// The samples of the last [`Self::sample`], `[wheelset][side]`.
    pub fn samples(&self) -> &[[WheelSample; 2]; 4] {
        &self.samples
    }

    /// Judge the instant `t` last sampled: the criteria, peaks and steady state from the wind
    /// entry on, the derailment detector always. `q`, `v`: the vehicle coordinates and velocities
    /// (the first 35 are read); `wind`: the aerodynamic loads on the car body acting now. Returns
    /// whether the vehicle has derailed.
    pub fn observe(
        &mut self,
        t: f64,
        contacts: &PerWheel<WheelContact>,
        q: &[f64],
        v: &[f64],
        wind: &BodyLoads,
    ) -> bool {
        let car_roll = q[ix(0, dof::ROLL)];
        let car_lat = q[ix(0, dof::Y)];
        // The filter runs from the first step (the static state), so that it has settled when
        // the criteria start at the wind entry.
        if let Some(f) = self.filter.as_mut() {
            f.step(&self.samples, &mut self.filtered);
        }
        if t >= self.from_s - 1e-12 {
            self.steady
                .observe(t, &self.samples, &self.p0, self.windward, car_roll, car_lat);
            let judged = if self.filter.is_some() {
                &self.filtered
            } else {
                &self.samples
            };
            self.monitors.observe(&Sample { t, wheels: judged });
            if let Some(raw) = self.raw.as_mut() {
                raw.observe(&Sample {
                    t,
                    wheels: &self.samples,
                });
                for w in self.filtered.iter().flatten() {
                    self.max_normal_filtered = self.max_normal_filtered.max(w.normal);
                }
            }
            if car_roll.abs() > self.peak_roll.abs() {
                self.peak_roll = car_roll;
            }
            if car_lat.abs() > self.peak_lat.abs() {
                self.peak_lat = car_lat;
            }
            for w in self.samples.iter().flatten() {
                self.max_normal = self.max_normal.max(w.normal);
            }
        }
        let mut rocking = [None; 2];
        for (slot, &lee) in rocking.iter_mut().zip(self.detector.leeward_signs()) {
            let body = vehicle_on_leeward_rail(&self.bodies, q, v, wind, lee, self.e0);
            let body_force = match &self.transition {
                Some(tr) => Some(tr.carbody_acceleration(t)),
                None => self.body_force,
            };
            *slot = Some(match body_force {
                Some((fy, fz)) => body.under_body_force(lee, fy, fz),
                None => body,
            });
        }
        self.detector
            .observe(t, contacts, &self.rise, car_roll, &rocking)
    }

    /// The raw criteria by key beside the filtered ones of [`Self::report`] (`None` when the
    /// criteria are not filtered: the report's are the raw ones). No `derailment` entry.
    pub fn report_raw(&self) -> Option<BTreeMap<String, CriterionResult>> {
        self.raw.as_ref().map(Monitors::report)
    }

    /// The steady block (see [`SteadyTracker::report`]).
    pub fn steady(&self) -> Option<SteadyReport> {
        self.steady.report()
    }

    /// Whether the early stop `stop` is met now.
    pub fn stop_met(&self, stop: StopWhen) -> bool {
        stop.met_by(&self.monitors)
    }

    /// The first derailment event, if any.
    pub fn derailment(&self) -> Option<&DerailmentEvent> {
        self.detector.event.as_ref()
    }

    /// Every criterion by key (see [`Criterion::ALL`]), the derailment block and the peaks.
    pub fn report(&self) -> (BTreeMap<String, CriterionResult>, DerailmentReport, Peaks) {
        let mut criteria = self.monitors.report();
        let event = self.detector.event.as_ref();
        let derailed = event.is_some();
        criteria.insert(
            Criterion::Derailment.key().into(),
            CriterionResult {
                value: Some(if derailed { 1.0 } else { 0.0 }),
                min: None,
                max: None,
                limit: Limit::None,
                unit: Criterion::Derailment.unit().into(),
                exceeded: derailed,
                at_s: event.map(|e| e.at_s),
                location: event.map(|e| e.wheel.clone()),
                first_exceeded_s: event.map(|e| e.at_s),
                margin: Some(if derailed { 1.0 } else { -1.0 }),
                note: event.map(|e| e.mode.key().to_string()),
            },
        );
        let derailment = DerailmentReport {
            derailed,
            mode: event.map(|e| e.mode),
            at_s: event.map(|e| e.at_s),
            wheel: event.map(|e| e.wheel.clone()),
            wheel_lift_exceeded: self.detector.wheel_lift.as_ref().map(|e| LiftEvent {
                at_s: e.at_s,
                wheel: e.wheel.clone(),
            }),
            energy_ratio_max: self.detector.energy_ratio_max,
        };
        let peaks = Peaks {
            carbody_roll_deg: self.peak_roll.to_degrees(),
            carbody_lateral_mm: self.peak_lat * 1000.0,
            max_normal_force_n: self.max_normal,
            max_normal_force_filtered_n: self.filter.is_some().then_some(self.max_normal_filtered),
        };
        (criteria, derailment, peaks)
    }
}

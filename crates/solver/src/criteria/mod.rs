//! The ten derailment criteria of the paper's §3 as streaming monitors (SPEC §4), plus the
//! derailment outcome of [`crate::derailment`].
//!
//! Conventions (documented choices where the paper is silent):
//! - P is the vertical and Q the lateral wheel–rail force of one wheel, track frame, summed over its
//!   contact points; P0 the static wheel load of the initial equilibrium.
//! - Ratios with P are evaluated only while P ≥ `min_load_fraction`·P0 (default 5 %); an unloaded or
//!   lifted wheel is judged by `unloading` (ΔV/V = 1 when lifted) and `wheel_rise`.
//! - Q for Nadal and the bogie-side sum is the force the wheel exerts on the rail toward the field
//!   side (the flange-climbing direction); the axle sum uses |Q| of each wheel; Prud'homme the
//!   absolute sum of the lateral forces of an axle, as a sliding mean over `prudhomme_window_m`.
//! - L/V durations count consecutive time steps with Nadal L/V above `lv_duration_level` on one
//!   wheel (a wheel below the load threshold breaks the run); the distance is V_T × that time.
//! - The overturning coefficient uses the windward/leeward sides given by the wind direction
//!   (α_w in (0°, 180°): windward left); with no lateral wind component it uses |ΔP|.
//! - Wheel rise Z_up is the rise of the wheel's nominal rolling circle relative to the rail crown,
//!   from its value in the static equilibrium (0 in nominal contact).
//! - The contact position y_con is the wheel-profile coordinate of each loaded contact point, from the
//!   nominal rolling circle, negative toward the flange; a lifted wheel has none.
//! - All criteria are evaluated from the wind entry time on.

mod duration;
pub mod extreme;
mod geometry;
mod prudhomme;
mod ratios;
mod unloading;

use std::collections::BTreeMap;

use crate::model::CriteriaLimits;
use crate::outcome::CriterionResult;

pub use duration::LvDuration;
pub use geometry::{ContactPosition, WheelRise};
pub use prudhomme::Prudhomme;
pub use ratios::{AxleSum, BogieSide, Nadal};
pub use unloading::{Overturning, Unloading};

/// Where an extreme occurred.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// Wheel of wheelset `w` (0-based), side 0 = L, 1 = R.
    Wheel(usize, usize),
    /// Axle (wheelset) `w`.
    Axle(usize),
    /// Side `s` of bogie `b` (0-based).
    BogieSide(usize, usize),
    /// Bogie `b`.
    Bogie(usize),
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let side = |s: usize| if s == 0 { "L" } else { "R" };
        match *self {
            Place::Wheel(w, s) => write!(f, "w{} {}", w + 1, side(s)),
            Place::Axle(w) => write!(f, "axle {}", w + 1),
            Place::BogieSide(b, s) => write!(f, "bogie {} {} side", b + 1, side(s)),
            Place::Bogie(b) => write!(f, "bogie {}", b + 1),
        }
    }
}

/// What the monitors see of one wheel at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelSample {
    /// Vertical force P (upward on the wheel), N.
    pub p: f64,
    /// Lateral force of the wheel on the rail toward the field side, N.
    pub q_field: f64,
    /// Lateral force of the rail on the wheel, track frame (+y right), N.
    pub q: f64,
    /// Wheel rise Z_up relative to the static state, m.
    pub rise: f64,
    /// Smallest / largest contact position of loaded points, m (NaN: no contact).
    pub contact_y: [f64; 2],
    /// Total normal force over the contact points, N.
    pub normal: f64,
}

/// One instant of the run as the monitors see it.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Time, s.
    pub t: f64,
    /// Per wheel `[wheelset][side]`.
    pub wheels: &'a [[WheelSample; 2]; 4],
}

/// Constants the monitors need.
#[derive(Debug, Clone)]
pub struct MonitorSetup {
    /// Static wheel loads P0 `[wheelset][side]`, N.
    pub p0: [[f64; 2]; 4],
    /// Forward speed, m/s.
    pub speed: f64,
    /// Time step, s.
    pub dt: f64,
    /// Windward side: Some(0) left, Some(1) right, None no lateral wind component.
    pub windward: Option<usize>,
    /// Wheel-rise limit, m.
    pub wheel_rise_limit: f64,
    /// Contact-position band, m.
    pub contact_band: [f64; 2],
    /// Note on how the geometric limits were obtained.
    pub geometry_note: Option<String>,
}

/// All ten criteria together.
#[derive(Debug, Clone)]
pub struct Monitors {
    nadal: Nadal,
    axle_sum: AxleSum,
    lv: LvDuration,
    bogie_side: BogieSide,
    prudhomme: Prudhomme,
    unloading: Unloading,
    overturning: Overturning,
    wheel_rise: WheelRise,
    contact_position: ContactPosition,
}

impl Monitors {
    /// Set up all monitors.
    pub fn new(l: &CriteriaLimits, s: &MonitorSetup) -> Monitors {
        let thr = l.min_load_fraction;
        let p0_axle: Vec<f64> = s.p0.iter().map(|a| a[0] + a[1]).collect();
        let mean_axle = p0_axle.iter().sum::<f64>() / 4.0;
        Monitors {
            nadal: Nadal::new(l.nadal, thr, s.p0),
            axle_sum: AxleSum::new(l.axle_sum, thr, s.p0),
            lv: LvDuration::new(
                l.lv_duration_level,
                l.lv_time_s,
                l.lv_distance_m,
                thr,
                s.p0,
                s.speed,
                s.dt,
            ),
            bogie_side: BogieSide::new(l.bogie_side, thr, s.p0),
            prudhomme: Prudhomme::new(
                (l.prudhomme_constant_kn + mean_axle / 1000.0 / l.prudhomme_axle_load_divisor)
                    * 1000.0,
                l.prudhomme_window_m,
                s.speed,
                s.dt,
            ),
            unloading: Unloading::new(l.unloading, s.p0),
            overturning: Overturning::new(l.overturning, s.windward),
            wheel_rise: WheelRise::new(s.wheel_rise_limit, s.geometry_note.clone()),
            contact_position: ContactPosition::new(s.contact_band, s.geometry_note.clone()),
        }
    }

    /// Observe one instant.
    pub fn observe(&mut self, s: &Sample) {
        self.nadal.observe(s);
        self.axle_sum.observe(s);
        self.lv.observe(s);
        self.bogie_side.observe(s);
        self.prudhomme.observe(s);
        self.unloading.observe(s);
        self.overturning.observe(s);
        self.wheel_rise.observe(s);
        self.contact_position.observe(s);
    }

    /// The criteria exceeded so far, as a set over [`crate::CRITERIA`] (never `derailment`, which
    /// is not a monitor). Cheap: read at every step by an early stop ([`StopWhen`]).
    pub fn exceeded(&self) -> CriteriaSet {
        let flags = [
            self.nadal.ext.first_exceeded_s,
            self.axle_sum.ext.first_exceeded_s,
            self.lv.first_time_exceeded,
            self.lv.first_distance_exceeded,
            self.bogie_side.ext.first_exceeded_s,
            self.prudhomme.ext.first_exceeded_s,
            self.unloading.ext.first_exceeded_s,
            self.overturning.ext.first_exceeded_s,
            self.wheel_rise.ext.first_exceeded_s,
            self.contact_position.first_exceeded_s,
        ];
        let mut set = CriteriaSet::EMPTY;
        for (i, f) in flags.iter().enumerate() {
            if f.is_some() {
                set.0 |= 1 << i;
            }
        }
        set
    }

    /// Results by key (the derailment entry is added by the caller).
    pub fn report(&self) -> BTreeMap<String, CriterionResult> {
        let mut m = BTreeMap::new();
        m.insert("nadal".into(), self.nadal.result());
        m.insert("axle_sum".into(), self.axle_sum.result());
        let (time, dist) = self.lv.results();
        m.insert("lv_time".into(), time);
        m.insert("lv_distance".into(), dist);
        m.insert("bogie_side".into(), self.bogie_side.result());
        m.insert("prudhomme".into(), self.prudhomme.result());
        m.insert("unloading".into(), self.unloading.result());
        m.insert("overturning".into(), self.overturning.result());
        m.insert("wheel_rise".into(), self.wheel_rise.result());
        m.insert("contact_position".into(), self.contact_position.result());
        m
    }
}

/// A set of criteria, by their index in [`crate::CRITERIA`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct CriteriaSet(u16);

impl CriteriaSet {
    /// No criterion.
    pub const EMPTY: CriteriaSet = CriteriaSet(0);

    /// The set of the given keys; None if a key is not one of [`crate::CRITERIA`].
    pub fn of<'a>(keys: impl IntoIterator<Item = &'a str>) -> Option<CriteriaSet> {
        let mut set = CriteriaSet::EMPTY;
        for k in keys {
            let i = crate::CRITERIA.iter().position(|c| *c == k)?;
            set.0 |= 1 << i;
        }
        Some(set)
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Whether every criterion of `other` is in this set.
    pub fn contains_all(self, other: CriteriaSet) -> bool {
        self.0 & other.0 == other.0
    }
}

/// When to end a run before its end time besides derailment: once every criterion of the set has
/// exceeded its limit (a sweep's run needs no more once the criteria it was run for are all
/// exceeded; a criterion's *value* is then the largest up to the stop, not over the whole run).
/// The empty set (default) never stops a run; a set with `derailment` stops only at derailment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StopWhen {
    /// The criteria that must all have exceeded their limits.
    pub exceeded: CriteriaSet,
}

impl StopWhen {
    /// Never stop early.
    pub const NEVER: StopWhen = StopWhen {
        exceeded: CriteriaSet::EMPTY,
    };

    /// Whether a run whose monitors report `exceeded` should stop now.
    pub fn met(self, exceeded: CriteriaSet) -> bool {
        !self.exceeded.is_empty() && exceeded.contains_all(self.exceeded)
    }

    /// [`Self::met`] for the monitors of a run (read only when there is something to watch).
    pub fn met_by(self, monitors: &Monitors) -> bool {
        !self.exceeded.is_empty() && self.met(monitors.exceeded())
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    /// A sample where every wheel carries `p` with no lateral force.
    pub fn uniform(p: f64) -> [[WheelSample; 2]; 4] {
        [[WheelSample {
            p,
            normal: p,
            contact_y: [0.0, 0.0],
            ..WheelSample::default()
        }; 2]; 4]
    }
}

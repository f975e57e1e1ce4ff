//! The ten derailment criteria of the paper's §3 as streaming monitors (SPEC §4), the derailment
//! detector (SPEC §3.6) with its point-of-no-return test ([`tipping`]), the steady state of a run
//! ([`steady`]), and the [`Judge`] that runs them all over a run.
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

mod catalogue;
pub(crate) mod derailment;
mod duration;
pub mod extreme;
pub mod filter;
mod geometry;
mod judge;
mod limits;
mod prudhomme;
mod ratios;
pub mod running_gear;
pub mod steady;
pub mod tipping;
mod unloading;

use std::collections::BTreeMap;

use crate::outcome::CriterionResult;

pub use catalogue::{Criterion, CriterionKind, LimitSource, Monitor, CRITERIA};
pub use derailment::DerailmentEvent;
pub use duration::LvDuration;
pub use filter::{CriteriaFilter, CriteriaFilterKind, LowPass, SlidingMean, WheelForceFilter};
pub use geometry::{ContactPosition, WheelRise};
pub use judge::{Judge, JudgeSetup};
pub use limits::{GeometryLimits, LMA_CONTACT_BAND_M, LMA_WHEEL_RISE_M};
pub use prudhomme::Prudhomme;
pub use ratios::{AxleSum, BogieSide, Nadal};
pub use running_gear::{RunningGearFilter, RunningGearUnloading};
pub use unloading::{Overturning, Unloading};

/// [`Monitor`] for a monitor whose state is one [`extreme::Extreme`] in a field `ext` and whose
/// inherent `observe`/`result` evaluate criterion `$criterion`.
macro_rules! extreme_monitor {
    ($monitor:ty => $criterion:expr) => {
        impl super::Monitor for $monitor {
            fn observe(&mut self, s: &super::Sample) {
                <$monitor>::observe(self, s);
            }

            fn exceeded(&self) -> super::CriteriaSet {
                super::CriteriaSet::when($criterion, self.ext.first_exceeded_s.is_some())
            }

            fn report(&self, out: &mut dyn FnMut(Criterion, crate::outcome::CriterionResult)) {
                out($criterion, self.result());
            }

            fn clone_box(&self) -> Box<dyn super::Monitor> {
                Box::new(self.clone())
            }
        }
    };
}
use extreme_monitor;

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
    /// Sliding-mean window of the L/V family in samples (`None`: instant by instant, the
    /// paper's evaluation; `criteria.filter`).
    pub ratio_window: Option<usize>,
    /// Note added to every force criterion's report when the samples it sees are filtered.
    pub filter_note: Option<String>,
}

/// The monitors of every criterion of [`Criterion::ALL`] but `derailment` (see
/// the criteria catalogue's `monitors`).
#[derive(Debug, Clone)]
pub struct Monitors {
    monitors: Vec<Box<dyn Monitor>>,
    filter_note: Option<String>,
}

impl Monitors {
    /// Set up all monitors.
    pub fn new(l: &crate::model::CriteriaLimits, s: &MonitorSetup) -> Monitors {
        Monitors {
            monitors: catalogue::monitors(l, s),
            filter_note: s.filter_note.clone(),
        }
    }

    /// Observe one instant.
    pub fn observe(&mut self, s: &Sample) {
        for m in &mut self.monitors {
            m.observe(s);
        }
    }

    /// The criteria exceeded so far (never `derailment`, which is not a monitor). Cheap: read at
    /// every step by an early stop ([`StopWhen`]).
    pub fn exceeded(&self) -> CriteriaSet {
        self.monitors
            .iter()
            .fold(CriteriaSet::EMPTY, |set, m| set.union(m.exceeded()))
    }

    /// Results by key (the derailment entry is added by the caller).
    pub fn report(&self) -> BTreeMap<String, CriterionResult> {
        let mut m = BTreeMap::new();
        for monitor in &self.monitors {
            monitor.report(&mut |c, mut r| {
                if let Some(f) = self
                    .filter_note
                    .as_ref()
                    .filter(|_| CriteriaFilter::applies_to(c))
                {
                    r.note = Some(match r.note.take() {
                        Some(n) => format!("{n}; {f}"),
                        None => f.clone(),
                    });
                }
                m.insert(c.key().to_string(), r);
            });
        }
        m
    }
}

/// A set of criteria (a bit per [`Criterion::index`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct CriteriaSet(u16);

impl CriteriaSet {
    /// No criterion.
    pub const EMPTY: CriteriaSet = CriteriaSet(0);

    /// The set of the given keys; None if a key is not one of [`CRITERIA`].
    pub fn of<'a>(keys: impl IntoIterator<Item = &'a str>) -> Option<CriteriaSet> {
        let mut set = CriteriaSet::EMPTY;
        for k in keys {
            set.0 |= 1 << Criterion::from_key(k)?.index();
        }
        Some(set)
    }

    /// `{criterion}` if `yes`, else the empty set.
    pub fn when(criterion: Criterion, yes: bool) -> CriteriaSet {
        CriteriaSet(u16::from(yes) << criterion.index())
    }

    /// The criteria in either set.
    pub fn union(self, other: CriteriaSet) -> CriteriaSet {
        CriteriaSet(self.0 | other.0)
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

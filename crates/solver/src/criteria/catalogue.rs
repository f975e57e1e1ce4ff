//! The criteria catalogue: every criterion xwind judges a run by, declared once (key, paper
//! symbol, unit, kind, how its limit is resolved) together with the monitor that evaluates it.
//! Everything else — the monitors' report, the early stop, the sweep's search and boundaries, the
//! figures' legends — keys by [`Criterion`].
//!
//! Adding a criterion: a variant here with its rows in the `match`es below and one line in
//! [`monitors`], plus the monitor's own file implementing [`Monitor`].

use serde::{Deserialize, Serialize};

use super::{
    AxleSum, BogieSide, ContactPosition, LvDuration, MonitorSetup, Nadal, Overturning, Prudhomme,
    RunningGearUnloading, Unloading, WheelRise,
};
use crate::model::CriteriaLimits;
use crate::outcome::CriterionResult;

/// One criterion of a run (paper §3, SPEC §4), in the paper's order, then the dynamic
/// derailment outcome. The serde names are the keys of every file (`summary.json`, the journal,
/// `boundaries.json`, `study.json`) and of the command line.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// (1) Nadal single-wheel L/V.
    Nadal,
    /// (2) Weinstock axle-sum L/V.
    AxleSum,
    /// (3) L/V time duration (JNR), s.
    LvTime,
    /// (4) L/V distance duration (FRA), m.
    LvDistance,
    /// (5) Bogie-side-sum L/V.
    BogieSide,
    /// (6) Prud'homme axle lateral force, kN.
    Prudhomme,
    /// (7) Wheel unloading ΔV/V; the warning boundary B_W.
    Unloading,
    /// (8) Overturning coefficient V_D/V_0.
    Overturning,
    /// (9) Wheel rise Z_up, mm.
    WheelRise,
    /// (10) Contact position y_con on the wheel profile, mm (a band).
    ContactPosition,
    /// EN 14067-6 running-gear wheel unloading ΔQ/Q0 (beyond the paper; filtered).
    RunningGearUnloading,
    /// The run's derailment outcome (SPEC §3.6); the derailment boundary B_D.
    Derailment,
}

/// What kind of quantity a criterion is, which decides how it is searched and drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CriterionKind {
    /// A dimensionless or force ratio with an upper limit.
    Ratio,
    /// A duration (time or distance) with an upper limit.
    Duration,
    /// A position that must stay inside a `[min, max]` band.
    Band,
    /// A yes/no outcome (no limit).
    YesNo,
}

/// Where a criterion's limit comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitSource {
    /// A number of the model's `criteria` block.
    Model,
    /// The wheel profile: the paper's LMA values, or derived from another profile (flange height;
    /// steepest flank and end of tread), unless the model's `criteria` block gives it.
    Profile,
    /// None: an outcome of the run.
    Outcome,
}

impl Criterion {
    /// Every criterion, in the paper's order (§3), then `derailment`.
    pub const ALL: [Criterion; 12] = [
        Criterion::Nadal,
        Criterion::AxleSum,
        Criterion::LvTime,
        Criterion::LvDistance,
        Criterion::BogieSide,
        Criterion::Prudhomme,
        Criterion::Unloading,
        Criterion::Overturning,
        Criterion::WheelRise,
        Criterion::ContactPosition,
        Criterion::RunningGearUnloading,
        Criterion::Derailment,
    ];

    /// The criteria a sweep's `"criteria": "all"` searches: the paper's ten and `derailment`
    /// (the EN criterion is searched when named, or as a sweep's `boundary_criterion`, so that
    /// the paper's sweeps, their journals and results stay as they were).
    pub const PAPER: [Criterion; 11] = {
        let mut out = [Criterion::Nadal; 11];
        let (mut i, mut n) = (0, 0);
        while i < Criterion::ALL.len() {
            if !matches!(Criterion::ALL[i], Criterion::RunningGearUnloading) {
                out[n] = Criterion::ALL[i];
                n += 1;
            }
            i += 1;
        }
        assert!(n == out.len(), "PAPER is ALL without the EN criterion");
        out
    };

    /// The criterion that defines the warning boundary B_W.
    pub const WARNING: Criterion = Criterion::Unloading;

    /// The criterion that defines the derailment boundary B_D.
    pub const DERAILMENT: Criterion = Criterion::Derailment;

    /// The key in files and on the command line (the serde name).
    pub const fn key(self) -> &'static str {
        match self {
            Criterion::Nadal => "nadal",
            Criterion::AxleSum => "axle_sum",
            Criterion::LvTime => "lv_time",
            Criterion::LvDistance => "lv_distance",
            Criterion::BogieSide => "bogie_side",
            Criterion::Prudhomme => "prudhomme",
            Criterion::Unloading => "unloading",
            Criterion::Overturning => "overturning",
            Criterion::WheelRise => "wheel_rise",
            Criterion::ContactPosition => "contact_position",
            Criterion::RunningGearUnloading => "running_gear_unloading",
            Criterion::Derailment => "derailment",
        }
    }

    /// The criterion of a key; `None` for a key that is not one.
    pub fn from_key(key: &str) -> Option<Criterion> {
        Criterion::ALL.into_iter().find(|c| c.key() == key)
    }

    /// Position in [`Criterion::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The paper's symbol, with `_{…}` marking a subscript (figures draw it as one).
    pub const fn symbol(self) -> &'static str {
        match self {
            Criterion::Nadal => "L/V",
            Criterion::AxleSum => "(L/V)_{s}",
            Criterion::LvTime => "T_{[L/V>0.8]}",
            Criterion::LvDistance => "Dis_{[L/V>0.8]}",
            Criterion::BogieSide => "(L/V)_{B}",
            Criterion::Prudhomme => "F_{ys}",
            Criterion::Unloading => "ΔV/V",
            Criterion::Overturning => "V_{D}/V_{0}",
            Criterion::WheelRise => "Z_{up}",
            Criterion::ContactPosition => "y_{con}",
            Criterion::RunningGearUnloading => "ΔQ/Q_{0}",
            Criterion::Derailment => "derailment",
        }
    }

    /// The unit of its value and limit as reported (`-` for ratios).
    pub const fn unit(self) -> &'static str {
        match self {
            Criterion::LvTime => "s",
            Criterion::LvDistance => "m",
            Criterion::Prudhomme => "kN",
            Criterion::WheelRise | Criterion::ContactPosition => "mm",
            Criterion::Nadal
            | Criterion::AxleSum
            | Criterion::BogieSide
            | Criterion::Unloading
            | Criterion::Overturning
            | Criterion::RunningGearUnloading
            | Criterion::Derailment => "-",
        }
    }

    /// What kind of quantity it is.
    pub const fn kind(self) -> CriterionKind {
        match self {
            Criterion::LvTime | Criterion::LvDistance => CriterionKind::Duration,
            Criterion::ContactPosition => CriterionKind::Band,
            Criterion::Derailment => CriterionKind::YesNo,
            Criterion::Nadal
            | Criterion::AxleSum
            | Criterion::BogieSide
            | Criterion::Prudhomme
            | Criterion::Unloading
            | Criterion::Overturning
            | Criterion::RunningGearUnloading
            | Criterion::WheelRise => CriterionKind::Ratio,
        }
    }

    /// Where its limit comes from.
    pub const fn limit_source(self) -> LimitSource {
        match self {
            Criterion::WheelRise | Criterion::ContactPosition => LimitSource::Profile,
            Criterion::Derailment => LimitSource::Outcome,
            _ => LimitSource::Model,
        }
    }

    /// Whether its value is a `[min, max]` pair judged against a band.
    pub const fn is_band(self) -> bool {
        matches!(self.kind(), CriterionKind::Band)
    }
}

impl std::fmt::Display for Criterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// The keys of [`Criterion::ALL`], in that order.
pub const CRITERIA: [&str; Criterion::ALL.len()] = {
    let mut keys = [""; Criterion::ALL.len()];
    let mut i = 0;
    while i < keys.len() {
        keys[i] = Criterion::ALL[i].key();
        i += 1;
    }
    keys
};

/// A streaming monitor of one or more criteria (SPEC §4): observes every instant from the wind
/// entry on and reports the criteria it judges.
pub trait Monitor: std::fmt::Debug + Send + Sync {
    /// Observe one instant.
    fn observe(&mut self, s: &super::Sample);
    /// The criteria it has seen exceeded so far (read at every step by an early stop).
    fn exceeded(&self) -> super::CriteriaSet;
    /// Its criteria's results.
    fn report(&self, out: &mut dyn FnMut(Criterion, CriterionResult));
    /// A boxed copy (runs are cloned to share a prelude).
    fn clone_box(&self) -> Box<dyn Monitor>;
}

impl Clone for Box<dyn Monitor> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// The monitors of every criterion but `derailment` (the derailment detector's outcome).
pub(super) fn monitors(l: &CriteriaLimits, s: &MonitorSetup) -> Vec<Box<dyn Monitor>> {
    let thr = l.min_load_fraction;
    let p0_axle: Vec<f64> = s.p0.iter().map(|a| a[0] + a[1]).collect();
    let mean_axle = p0_axle.iter().sum::<f64>() / 4.0;
    vec![
        Box::new(Nadal::new(l.nadal, thr, s.p0, s.ratio_window)),
        Box::new(AxleSum::new(l.axle_sum, thr, s.p0, s.ratio_window)),
        Box::new(LvDuration::new(
            l.lv_duration_level,
            l.lv_time_s,
            l.lv_distance_m,
            thr,
            s.p0,
            s.speed,
            s.dt,
        )),
        Box::new(BogieSide::new(l.bogie_side, thr, s.p0, s.ratio_window)),
        Box::new(Prudhomme::new(
            (l.prudhomme_constant_kn + mean_axle / 1000.0 / l.prudhomme_axle_load_divisor) * 1000.0,
            l.prudhomme_window_m,
            s.speed,
            s.dt,
        )),
        Box::new(Unloading::new(l.unloading, s.p0)),
        Box::new(Overturning::new(l.overturning, s.windward)),
        Box::new(WheelRise::new(s.wheel_rise_limit, s.geometry_note.clone())),
        Box::new(ContactPosition::new(
            s.contact_band,
            s.geometry_note.clone(),
        )),
        Box::new(RunningGearUnloading::new(
            l.running_gear_unloading,
            &l.running_gear_filter,
            s.dt,
            s.p0,
            s.windward,
        )),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_round_trip_through_serde_and_from_key() {
        for c in Criterion::ALL {
            let json = serde_json::to_string(&c).unwrap();
            assert_eq!(json, format!("\"{}\"", c.key()));
            assert_eq!(Criterion::from_key(c.key()), Some(c));
            assert_eq!(CRITERIA[c.index()], c.key());
        }
        assert_eq!(Criterion::from_key("unknown"), None);
    }

    #[test]
    fn units_and_kinds_follow_the_spec_table() {
        // SPEC §4: ratios dimensionless, durations in s and m, Prud'homme in kN, geometry in mm.
        let unit = |c: Criterion| c.unit();
        assert_eq!(unit(Criterion::Unloading), "-");
        assert_eq!(unit(Criterion::WheelRise), "mm");
        assert_eq!(unit(Criterion::ContactPosition), "mm");
        assert_eq!(unit(Criterion::Prudhomme), "kN");
        assert_eq!(unit(Criterion::LvTime), "s");
        assert_eq!(unit(Criterion::LvDistance), "m");
        let bands: Vec<_> = Criterion::ALL.into_iter().filter(|c| c.is_band()).collect();
        assert_eq!(bands, [Criterion::ContactPosition]);
        assert_eq!(Criterion::Derailment.kind(), CriterionKind::YesNo);
        assert_eq!(Criterion::WARNING, Criterion::Unloading);
    }
}

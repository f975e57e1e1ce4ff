//! Limits of the ten derailment criteria (paper §3, SPEC §4) and of the derailment detector
//! (SPEC §3.6).

use serde::{Deserialize, Serialize};

use crate::criteria::{CriteriaFilter, RunningGearFilter};
use crate::error::Checker;

/// Limits of the safety criteria. `None` for `wheel_rise_mm` / `contact_position_mm` means "derive
/// from the wheel profile" (flange height; steepest flank and end of tread).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CriteriaLimits {
    /// (1) Nadal single-wheel L/V limit.
    pub nadal: f64,
    /// (2) Weinstock axle-sum L/V limit.
    pub axle_sum: f64,
    /// L/V level above which the duration criteria (3) and (4) count.
    pub lv_duration_level: f64,
    /// (3) L/V time-duration limit (JNR), s.
    pub lv_time_s: f64,
    /// (4) L/V distance-duration limit (FRA), m.
    pub lv_distance_m: f64,
    /// (5) Bogie-side-sum L/V limit.
    pub bogie_side: f64,
    /// (6) Prud'homme: constant term of the axle lateral-force limit 10 + P0/3, kN.
    pub prudhomme_constant_kn: f64,
    /// (6) Prud'homme: divisor of the static axle load P0 (kN), i.e. 3 in 10 + P0/3.
    pub prudhomme_axle_load_divisor: f64,
    /// (6) Prud'homme sliding-mean window length, m.
    pub prudhomme_window_m: f64,
    /// (7) Wheel unloading ΔV/V limit.
    pub unloading: f64,
    /// (8) Overturning coefficient limit.
    pub overturning: f64,
    /// (9) Wheel rise limit, mm (`null`: the paper's LMA value [`crate::criteria::LMA_WHEEL_RISE_M`]
    /// for the LMA wheel, else the wheel's flange height).
    pub wheel_rise_mm: Option<f64>,
    /// (10) Contact-position limits on the wheel `[min, max]`, mm from the rolling circle, negative
    /// toward the flange (LMA: [−38.875, 57.0]; `null`: steepest flank and end of tread).
    pub contact_position_mm: Option<[f64; 2]>,
    /// Ratios with the vertical force P are evaluated only while P ≥ this fraction of P0.
    pub min_load_fraction: f64,
    /// EN 14067-6 running-gear wheel unloading ΔQ/Q0 limit (default 0.9; not written when it is
    /// the default, so that model files and hashes of before it stay the same).
    #[serde(
        default = "default_running_gear_unloading",
        skip_serializing_if = "is_default_running_gear_unloading"
    )]
    pub running_gear_unloading: f64,
    /// Its filter (default: 2nd-order Butterworth at 2 Hz, recalled; not written when default).
    #[serde(default, skip_serializing_if = "RunningGearFilter::is_default")]
    pub running_gear_filter: RunningGearFilter,
    /// How the criteria read the wheel forces: `{"kind": "none"}` (default: the paper's raw
    /// evaluation of every step; not written, so that model files and hashes stay) or
    /// `{"kind": "en14363"}` (20 Hz low-pass of the wheel forces and a 2 m sliding mean of the
    /// L/V family, recalled and flagged; `criteria::filter`). The run's summary then gives the
    /// filtered criteria in `criteria` and the raw ones in `criteria_raw`.
    #[serde(default, skip_serializing_if = "CriteriaFilter::is_default")]
    pub filter: CriteriaFilter,
}

/// Default EN 14067-6 running-gear unloading limit (0.9: certain, `reference/en14067_6.md` §2).
pub const DEFAULT_RUNNING_GEAR_UNLOADING: f64 = 0.9;

fn default_running_gear_unloading() -> f64 {
    DEFAULT_RUNNING_GEAR_UNLOADING
}

fn is_default_running_gear_unloading(v: &f64) -> bool {
    *v == DEFAULT_RUNNING_GEAR_UNLOADING
}

impl CriteriaLimits {
    /// Validate every field, naming the key and the allowed range.
    pub fn check(&self, c: &mut Checker) {
        c.range("nadal", self.nadal, 0.05, 5.0);
        c.range("axle_sum", self.axle_sum, 0.05, 10.0);
        c.range("lv_duration_level", self.lv_duration_level, 0.05, 5.0);
        c.range("lv_time_s", self.lv_time_s, 1e-4, 10.0);
        c.range("lv_distance_m", self.lv_distance_m, 1e-3, 100.0);
        c.range("bogie_side", self.bogie_side, 0.05, 5.0);
        c.range(
            "prudhomme_constant_kn",
            self.prudhomme_constant_kn,
            0.0,
            100.0,
        );
        c.range(
            "prudhomme_axle_load_divisor",
            self.prudhomme_axle_load_divisor,
            0.5,
            20.0,
        );
        c.range("prudhomme_window_m", self.prudhomme_window_m, 0.0, 20.0);
        c.range("unloading", self.unloading, 0.05, 1.0);
        c.range("overturning", self.overturning, 0.05, 1.0);
        if let Some(v) = self.wheel_rise_mm {
            c.range("wheel_rise_mm", v, 0.5, 60.0);
        }
        if let Some([lo, hi]) = self.contact_position_mm {
            c.range("contact_position_mm[0]", lo, -80.0, 0.0);
            c.range("contact_position_mm[1]", hi, 0.0, 80.0);
        }
        c.range("min_load_fraction", self.min_load_fraction, 0.0, 0.5);
        c.range(
            "running_gear_unloading",
            self.running_gear_unloading,
            0.05,
            1.0,
        );
        let (lo, hi) = RunningGearFilter::CUTOFF_RANGE_HZ;
        c.range(
            "running_gear_filter.cutoff_hz",
            self.running_gear_filter.cutoff_hz,
            lo,
            hi,
        );
        self.filter.check(c);
    }
}

/// Dynamic derailment detection (SPEC §3.6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DerailmentParams {
    /// Overturning: rise of a windward wheel above the rail head (with all windward wheels of its
    /// bogie out of contact) that counts as overturning, mm.
    pub overturn_lift_mm: f64,
    /// Overturning: car-body roll relative to the track beyond which the car counts as tipped over,
    /// degrees (`null`: the static tipping angle of the vehicle, atan(half contact spacing / CoG height)).
    pub tipping_roll_deg: Option<f64>,
    /// Flange climb: margin by which the flange tip must be above the rail top, mm.
    pub flange_climb_margin_mm: f64,
    /// Which overturning rule defines the derailment (B_D): `point_of_no_return` (default; the
    /// energy test of the vehicle rocking about its leeward rail, `criteria::tipping`) or
    /// `wheel_lift` (the older rule of `overturn_lift_mm`, which fires on runs that land again).
    /// Absent in model files written before it (read as the default). Always written, so that a
    /// sweep journal of the older rule is not resumed by this one (its configuration hash
    /// differs).
    #[serde(default)]
    pub overturning_rule: OverturningRule,
}

/// The overturning rule of the derailment outcome (SPEC §3.6).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum OverturningRule {
    /// Overturned once the vehicle is past the point of no return (its roll kinetic energy about
    /// the leeward rail exceeds the potential barrier left to the static tipping angle under the
    /// aerodynamic moment acting then), or the car-body roll exceeds the tipping angle. The wheel
    /// lift of `overturn_lift_mm` is then recorded as an event (`wheel_lift_exceeded`), not a
    /// derailment.
    #[default]
    PointOfNoReturn,
    /// The older rule: derailed (`wheel_lift_exceeded`) once every windward wheel of a bogie is
    /// off the rail and one has risen more than `overturn_lift_mm`, or overturned when the
    /// car-body roll exceeds the tipping angle.
    WheelLift,
}

impl DerailmentParams {
    /// Validate every field, naming the key and the allowed range.
    pub fn check(&self, c: &mut Checker) {
        c.range("overturn_lift_mm", self.overturn_lift_mm, 1.0, 1000.0);
        if let Some(v) = self.tipping_roll_deg {
            c.range("tipping_roll_deg", v, 1.0, 89.0);
        }
        c.range(
            "flange_climb_margin_mm",
            self.flange_climb_margin_mm,
            0.0,
            50.0,
        );
    }
}

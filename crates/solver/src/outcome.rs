//! What a run produced. An outcome is not an error (STYLE §5): a derailed or diverged run is an
//! [`Outcome`] with its [`RunStatus`], its criteria and peaks up to the moment it stopped.

use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;

pub use crate::criteria::CRITERIA;

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum RunStatus {
    /// The run reached its end time.
    Completed,
    /// The vehicle derailed (SPEC §3.6); the run stopped there unless told to continue.
    Derailed {
        /// `overturned`, `flange_climb`, or `wheel_lift_exceeded` (the older rule, when chosen).
        mode: DerailmentMode,
        /// Time of derailment, s.
        at_s: f64,
        /// Wheel that triggered the detection, e.g. `w1 L`.
        wheel: String,
    },
    /// Stopped before the end time because every criterion the caller asked to watch had exceeded
    /// its limit ([`crate::criteria::StopWhen`], used by sweeps). The criteria not exceeded by
    /// then say nothing about the rest of the run, and the values of all are maxima up to `at_s`.
    Stopped {
        /// Time of the stop, s.
        at_s: f64,
    },
    /// The numerical solution left physical bounds (NaN or beyond limits). Never a number in a
    /// boundary.
    Diverged {
        /// Time at which divergence was detected, s.
        at_s: f64,
        /// What went out of bounds.
        reason: String,
    },
}

/// Mode of derailment (SPEC §3.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DerailmentMode {
    /// Past the point of no return of overturning: the roll kinetic energy of the vehicle about
    /// its leeward rail exceeded the potential barrier left to the static tipping angle under the
    /// aerodynamic moment of that instant, or the car-body roll exceeded the tipping angle.
    Overturned,
    /// The older overturning rule: every windward wheel of a bogie off the rail and one risen
    /// more than `overturn_lift_mm`. A derailment only under `overturning_rule: wheel_lift`;
    /// by default an event of the run ([`DerailmentReport::wheel_lift_exceeded`]). Files
    /// written before the point of no return (mode `overturning`, the lift or roll rule) read
    /// as this mode.
    #[serde(alias = "overturning")]
    WheelLiftExceeded,
    /// A flange climbed over the rail head.
    FlangeClimb,
}

impl schemars::JsonSchema for DerailmentMode {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "DerailmentMode".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "Mode of derailment (SPEC §3.6).",
            "oneOf": [
                { "const": "overturned", "type": "string",
                  "description": "Past the point of no return of overturning (roll energy about the leeward rail beyond the barrier left to the tipping angle), or car-body roll beyond the tipping angle." },
                { "const": "wheel_lift_exceeded", "type": "string",
                  "description": "The older overturning rule (every windward wheel of a bogie off the rail, one risen more than overturn_lift_mm); a derailment only under overturning_rule wheel_lift." },
                { "const": "flange_climb", "type": "string",
                  "description": "A flange climbed over the rail head." },
                { "const": "overturning", "type": "string",
                  "description": "Written before the point of no return (the older lift or roll rule); read as wheel_lift_exceeded." }
            ]
        })
    }
}

impl DerailmentMode {
    /// The name in files (`overturned`, `wheel_lift_exceeded`, `flange_climb`).
    pub fn key(self) -> &'static str {
        match self {
            DerailmentMode::Overturned => "overturned",
            DerailmentMode::WheelLiftExceeded => "wheel_lift_exceeded",
            DerailmentMode::FlangeClimb => "flange_climb",
        }
    }
}

/// A criterion limit: a single upper value, or a `[min, max]` band (contact position).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum Limit {
    /// Upper limit.
    Upper(f64),
    /// Allowed band `[min, max]`.
    Band([f64; 2]),
    /// A yes/no outcome (derailment).
    None,
}

/// Result of one criterion over a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CriterionResult {
    /// Extreme value over the run (`null` when the criterion could not be evaluated, e.g. every
    /// wheel unloaded below the evaluation threshold). Units: as in the key's documentation.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub value: Option<f64>,
    /// Smallest value (contact position only), mm.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub min: Option<f64>,
    /// Largest value (contact position only), mm.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub max: Option<f64>,
    /// The limit.
    pub limit: Limit,
    /// Unit of value and limit.
    pub unit: String,
    /// Whether the limit was exceeded at any time.
    pub exceeded: bool,
    /// Time of the extreme value (for a band: of the value furthest beyond / nearest to its limit), s.
    pub at_s: Option<f64>,
    /// Where the extreme value occurred, e.g. `w1 R`, `bogie 1 R side`, `axle 2`.
    #[serde(rename = "where")]
    pub location: Option<String>,
    /// First time the limit was exceeded, s.
    pub first_exceeded_s: Option<f64>,
    /// Normalised margin: > 0 exceeded, < 0 safe; value/limit − 1 (band: the worse side, relative
    /// to that side's limit). `null` when the value is `null`; ±1 for the yes/no derailment.
    pub margin: Option<f64>,
    /// Remarks, e.g. how a limit was derived from the wheel profile.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub note: Option<String>,
}

/// Derailment summary block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct DerailmentReport {
    /// Whether the vehicle derailed.
    pub derailed: bool,
    /// Mode, if derailed.
    pub mode: Option<DerailmentMode>,
    /// Time, if derailed, s.
    pub at_s: Option<f64>,
    /// Wheel, if derailed.
    pub wheel: Option<String>,
    /// When the older wheel-lift rule (`overturn_lift_mm`) was first met, and at which wheel,
    /// whether or not it derailed (absent in files written before it).
    #[serde(default)]
    pub wheel_lift_exceeded: Option<LiftEvent>,
    /// Largest ratio T/ΔU over the run of the point-of-no-return test while the vehicle was on
    /// the stable side of its tipping angle: roll kinetic energy about the leeward rail over the
    /// potential barrier left (≥ 1 while rolling toward leeward: overturned). `null` under the
    /// older rule, and in files written before it.
    #[serde(default)]
    pub energy_ratio_max: Option<f64>,
}

/// A wheel-lift event of the older overturning rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct LiftEvent {
    /// Time, s.
    pub at_s: f64,
    /// Wheel, e.g. `w1 L`.
    pub wheel: String,
}

/// Peaks of the motion after wind entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Peaks {
    /// Largest car-body roll magnitude, degrees (sign: positive = toward leeward for wind from the left).
    pub carbody_roll_deg: f64,
    /// Largest car-body lateral displacement magnitude, mm.
    pub carbody_lateral_mm: f64,
    /// Largest wheel–rail normal force of any wheel, N.
    pub max_normal_force_n: f64,
    /// The same of the low-pass filtered normal force, N, when the criteria are filtered
    /// (`criteria.filter`; absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_normal_force_filtered_n: Option<f64>,
}

/// The steady state of a run (`crate::criteria::steady`, settled rule there).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SteadyReport {
    /// Window length N, s ([`crate::Options::steady_window_s`]).
    pub window_s: f64,
    /// Relative tolerance of the settled rule ([`crate::Options::steady_tolerance`]).
    pub tolerance: f64,
    /// Whether every quantity's mean over the last window differs from the one before by at most
    /// the tolerance (relative to the mean, or to the quantity's scale floor near zero).
    pub settled: bool,
    /// By quantity: `unloading`, `overturning`, `running_gear_unloading` (unfiltered),
    /// `carbody_roll_deg`, `carbody_lateral_mm` (roll and lateral positive toward leeward).
    pub quantities: std::collections::BTreeMap<String, SteadyLevel>,
}

/// One quantity's steady level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SteadyLevel {
    /// Time average over the last window [T − N, T].
    pub mean: f64,
    /// Time average over the window before, [T − 2N, T − N].
    pub previous_mean: f64,
    /// |mean − previous_mean| / max(|mean|, scale floor).
    pub relative_change: f64,
    /// Largest instantaneous value over the whole run (after the wind entry; signed).
    pub peak: f64,
    /// Ramp-in amplification: peak / mean (`null` when the mean is below the scale floor).
    pub amplification: Option<f64>,
}

/// Cost of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RunStats {
    /// Time steps taken.
    pub steps: u64,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Wall-clock time of the run (including static equilibrium), s.
    pub wall_s: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// The run stopped here as settled ([`crate::settle`]), s: its status is `completed` and its
    /// values are those up to this time (absent: it was not stopped as settled).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settled_at_s: Option<f64>,
}

/// Static equilibrium before the wind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StaticReport {
    /// Wheel loads P0, N, order w1L, w1R, w2L, …, w4R.
    pub wheel_load_n: [f64; 8],
    /// Total weight of the vehicle / 8, N (the weight share).
    pub weight_share_n: f64,
}

/// Everything `simulate --json` prints (SPEC §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Summary {
    /// The scenario that was run.
    pub scenario: Scenario,
    /// Which model was run (absent in files written before it was added).
    #[serde(default)]
    pub model: ModelNote,
    /// Track kind (`ballasted` or `rigid`).
    pub track: String,
    /// How the run ended.
    pub outcome: RunStatus,
    /// Static equilibrium.
    #[serde(rename = "static")]
    pub static_loads: StaticReport,
    /// Criteria by key (see [`CRITERIA`]): the ones the run is judged by — filtered when
    /// `criteria_filter` is present (these decide the outcome of a sweep's search), else the
    /// paper's raw evaluation.
    pub criteria: std::collections::BTreeMap<String, CriterionResult>,
    /// The filter of the criteria, when the model chose one (`criteria.filter`; absent: raw).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub criteria_filter: Option<FilterNote>,
    /// The flag of an experimental normal contact law (`contact.normal_law` other than the
    /// paper's `point`; absent for the point law).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_law_note: Option<String>,
    /// The paper's raw evaluation of the same run beside the filtered `criteria` (every key but
    /// `derailment`; `wheel_rise` and `contact_position` are geometric and equal in both); absent
    /// when the criteria are not filtered.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub criteria_raw: Option<std::collections::BTreeMap<String, CriterionResult>>,
    /// Derailment.
    pub derailment: DerailmentReport,
    /// Peaks.
    pub peaks: Peaks,
    /// The steady state over the last two windows of the run and the ramp-in amplification
    /// (`crate::criteria::steady`); `null` for a run that did not reach its end time or whose
    /// windows do not fit after the wind entry (absent in files written before it).
    #[serde(default)]
    pub steady: Option<SteadyReport>,
    /// Run statistics.
    pub run: RunStats,
    /// Aerodynamic coefficient set and whether it is an estimate.
    pub aero: AeroNote,
    /// The wind scenario, when not `steady` (SPEC §3.7).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindNote>,
    /// The curve and its steady state, on a curved track (SPEC §3.8; absent on tangent track).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<CurveNote>,
}

/// The filter of a run's criteria (`criteria.filter`, `crate::criteria::filter`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FilterNote {
    /// The filter as the model gives it.
    pub filter: crate::criteria::CriteriaFilter,
    /// `true` when a constant is a recalled default, not verified against EN 14363.
    pub recalled: bool,
    /// A sentence for users (what is filtered, and the flag).
    pub note: String,
}

/// A run on a curve: its geometry, which side is inner, and the steady curving state the run
/// starts from. The criteria's static loads P0 (`static`) are those of tangent track; their
/// windward side is the inner side when the wind blows from the inside of the curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CurveNote {
    /// Radius R, m.
    pub radius_m: f64,
    /// Cant h, mm.
    pub cant_mm: f64,
    /// Uncompensated lateral acceleration a_q = V²/R − g·h/1.5 m, m/s².
    pub a_q_ms2: f64,
    /// Inner side of the curve: `left` or `right`.
    pub inner_side: String,
    /// Where the wind blows from: `inside` or `outside` of the curve (absent: no lateral wind);
    /// the criteria's windward wheels are the inner wheels for `inside`, the outer for `outside`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_from: Option<String>,
    /// Steady curving wheel loads, N, order w1L, w1R, …, w4R.
    pub steady_wheel_load_n: [f64; 8],
    /// Steady lateral wheelset offsets from the track centre line, m (+ right), w1 … w4.
    pub steady_wheelset_y_m: [f64; 4],
    /// Steady wheelset yaw angles to the local track tangent, rad (+ toward the right), w1 … w4.
    pub steady_wheelset_yaw_rad: [f64; 4],
    /// Steady lateral offset of the car body's centre of mass from the track centre under it, m.
    pub steady_carbody_y_m: f64,
    /// Whether a wheel's flange carries load in the steady state (names of the wheels, e.g. `w1L`).
    pub steady_flange_contact: Vec<String>,
    /// Where the steady curving state is a small limit cycle rather than a rest state (outer
    /// wheels in the conformal throat of the profile pair): the largest lateral excursion of a
    /// wheelset from the mean state the run starts from, m. Absent: a rest state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steady_limit_cycle_m: Option<f64>,
}

/// The wind scenario of a run other than `steady`: its kind, the mean ū and peak û of the
/// scenario's reference speed, and the flag of recalled constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WindNote {
    /// `chinese_hat`, `double_exponential`, `time_series`, …
    pub kind: String,
    /// Mean wind ū, m/s.
    pub mean_ms: f64,
    /// Peak wind û (the reference speed of a gust), m/s.
    pub peak_ms: f64,
    /// `true` when the scenario's constants are recalled defaults, not the standard's values.
    pub estimate: bool,
    /// A sentence for users (why it is an estimate).
    pub note: Option<String>,
}

impl Summary {
    /// The result of criterion `c` (`None` if the run did not report it).
    pub fn criterion(&self, c: crate::criteria::Criterion) -> Option<&CriterionResult> {
        self.criteria.get(c.key())
    }
}

/// Which model a run used (names only; `xwind model show` prints the data).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ModelNote {
    /// Model name.
    pub name: String,
    /// Vehicle parameter set.
    pub vehicle: String,
    /// Track parameter set.
    pub track_set: String,
    /// Wheel and rail profiles.
    pub profiles: String,
}

/// Which aerodynamic coefficients were used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct AeroNote {
    /// Name of the coefficient set.
    pub name: String,
    /// `true`: the coefficients are an estimate, not measured data.
    pub estimate: bool,
    /// Remark shown to users.
    pub note: String,
}

/// A recorded time history: one row per record time, columns named with units.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct History {
    /// Column names with units, e.g. `carbody_roll_deg`.
    pub columns: Vec<String>,
    /// Rows of values, same length as `columns`.
    pub rows: Vec<Vec<f64>>,
}

impl History {
    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// All values of a column.
    pub fn series(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.column(name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// The result of [`crate::simulate()`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Outcome {
    /// Summary (criteria, peaks, status).
    pub summary: Summary,
    /// Time history, when [`crate::Options::history_interval_s`] asked for one.
    pub history: Option<History>,
    /// Work counts of the run (not serialised: `xwind bench` reports them).
    #[serde(skip)]
    #[schemars(skip)]
    pub work: Work,
}

/// What a run computed, in counts that do not depend on the machine or its load.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Work {
    /// Time steps (from t = 0, a run continued from a prelude included).
    pub steps: u64,
    /// Wheel contact evaluations (8 per evaluation of the system; the static solve included).
    pub contact_evaluations: u64,
    /// Of them, full scans of the wheel profile.
    pub contact_scans: u64,
    /// `newmark-track`: the implicit contact's counts (iterations, Jacobians, unconverged steps;
    /// [`crate::implicit::ContactSolveStats`]); zero for the other integrators.
    pub contact_solve: crate::implicit::ContactSolveStats,
}

//! What to simulate ([`Scenario`]: vehicle speed, wind) and how ([`Options`]: time step, history).

use serde::{Deserialize, Serialize};

use crate::error::{Checker, InputError};

/// One crosswind run: a vehicle at constant speed runs into a steady wind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Vehicle speed V_T, km/h.
    pub vehicle_speed_kmh: f64,
    /// Mean wind speed U, m/s.
    pub wind_speed_ms: f64,
    /// Wind attack angle α_w between the wind direction and the direction of travel, degrees
    /// (Eqs. 32–33): 90° = perpendicular from the left; 180°–360° puts the wind on the right.
    pub attack_angle_deg: f64,
    /// Time at which the car body's nose enters the wind, s.
    pub wind_entry_s: f64,
    /// Simulated time after wind entry, s.
    pub duration_s: f64,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            vehicle_speed_kmh: 300.0,
            wind_speed_ms: 20.0,
            attack_angle_deg: 90.0,
            wind_entry_s: 0.2,
            duration_s: 3.0,
        }
    }
}

impl Scenario {
    /// Vehicle speed in m/s.
    pub fn speed_ms(&self) -> f64 {
        self.vehicle_speed_kmh / 3.6
    }

    /// End time of the run, s.
    pub fn end_s(&self) -> f64 {
        self.wind_entry_s + self.duration_s
    }

    /// Validate, naming the key and the allowed range.
    pub fn validate(&self) -> Result<(), InputError> {
        let mut c = Checker::new();
        c.range("vehicle_speed_kmh", self.vehicle_speed_kmh, 10.0, 600.0);
        c.range("wind_speed_ms", self.wind_speed_ms, 0.0, 100.0);
        c.range("attack_angle_deg", self.attack_angle_deg, 0.0, 360.0);
        c.range("wind_entry_s", self.wind_entry_s, 0.0, 10.0);
        c.range("duration_s", self.duration_s, 0.001, 600.0);
        c.finish()
    }
}

/// How to run: integration and recording options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// Time step of Zhai's explicit method, s.
    pub dt_s: f64,
    /// Record a time history every this many seconds (`None`: no history, as in sweeps).
    pub history_interval_s: Option<f64>,
    /// Stop the run when the vehicle derails (default); `false` keeps it running, for plotting.
    pub stop_at_derailment: bool,
    /// Full wheel–rail contact scan every this many steps; in between each contact point is
    /// tracked from the previous step (1 = scan every step; default 8: criteria within 0.4 % of a
    /// scan at every step, see the contact geometry and `tests/vehicle_dynamics.rs`).
    #[serde(default = "default_scan_every")]
    pub contact_scan_every: u32,
}

fn default_scan_every() -> u32 {
    8
}

impl Default for Options {
    fn default() -> Self {
        Options {
            dt_s: 1e-4,
            history_interval_s: None,
            stop_at_derailment: true,
            contact_scan_every: default_scan_every(),
        }
    }
}

impl Options {
    /// Validate the value ranges (the stability limit is checked against the model in
    /// [`crate::simulate()`]).
    pub fn validate(&self) -> Result<(), InputError> {
        let mut c = Checker::new();
        c.range("dt_s", self.dt_s, 1e-7, 1e-2);
        if let Some(h) = self.history_interval_s {
            c.range("history_interval_s", h, 1e-6, 1.0);
        }
        if !(1..=50).contains(&self.contact_scan_every) {
            c.fail(
                "contact_scan_every",
                format!("must be in 1..=50, got {}", self.contact_scan_every),
            );
        }
        c.finish()
    }
}

//! EN 14067-6 running-gear wheel unloading (SPEC §4, beyond the paper): per bogie, the mean
//! unloading of its windward wheels ΔQ/Q0 = 1 − (P1 + P2)/(2·P0) (EN writes Q for the vertical
//! wheel force, the paper's P), low-pass filtered, the largest over the bogies; limit 0.9.
//!
//! The filter is recalled, not verified against the standard (`reference/en14067_6.md`: "a
//! low-pass of a few hertz or a sliding mean"): a second-order Butterworth low-pass at
//! `running_gear_filter.cutoff_hz` (default 2 Hz), discretised by the bilinear transform with
//! pre-warping (the textbook design, e.g. Oppenheim & Schafer, *Discrete-Time Signal
//! Processing*, §7.1), started at rest at the first sample (the static state, so no start-up
//! transient), or no filter (`kind: none`). The filtered value is capped at 1 (the filter's
//! overshoot when both wheels lift). Without a lateral wind component (no windward side)
//! both sides are judged and the larger taken.

use serde::{Deserialize, Serialize};

use super::extreme::Extreme;
use super::{Criterion, Place, Sample};
use crate::outcome::CriterionResult;

/// The filter of the running-gear unloading (`criteria.running_gear_filter`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunningGearFilter {
    /// `butterworth2` (second-order Butterworth low-pass) or `none`.
    pub kind: FilterKind,
    /// Cut-off frequency, Hz (Butterworth; default 2, recalled).
    pub cutoff_hz: f64,
}

/// Kind of filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FilterKind {
    /// Second-order Butterworth low-pass.
    Butterworth2,
    /// No filter: the raw wheel forces.
    None,
}

impl Default for RunningGearFilter {
    fn default() -> Self {
        RunningGearFilter {
            kind: FilterKind::Butterworth2,
            cutoff_hz: RunningGearFilter::DEFAULT_CUTOFF_HZ,
        }
    }
}

impl RunningGearFilter {
    /// Default cut-off, Hz (recalled, not verified against EN 14067-6).
    pub const DEFAULT_CUTOFF_HZ: f64 = 2.0;
    /// Allowed cut-off frequencies, Hz.
    pub const CUTOFF_RANGE_HZ: (f64, f64) = (0.01, 1000.0);

    /// Whether this is the default (not written to model files, which keeps their hashes).
    pub fn is_default(&self) -> bool {
        *self == RunningGearFilter::default()
    }

    /// A note for every output: the default filter is recalled.
    pub fn note(&self) -> String {
        match self.kind {
            FilterKind::None => String::from("unfiltered wheel forces"),
            FilterKind::Butterworth2 => format!(
                "2nd-order Butterworth low-pass at {} Hz{}",
                self.cutoff_hz,
                if self.is_default() {
                    " (default RECALLED, not verified against EN 14067-6)"
                } else {
                    ""
                }
            ),
        }
    }
}

/// A second-order low-pass section y = (b0·x + b1·x₁ + b2·x₂ − a1·y₁ − a2·y₂).
#[derive(Debug, Clone, Copy)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
    started: bool,
}

impl Biquad {
    /// Butterworth low-pass at `fc` Hz for the sample interval `dt` s (bilinear, pre-warped).
    pub fn butterworth(fc: f64, dt: f64) -> Biquad {
        Biquad::low_pass(fc, std::f64::consts::FRAC_1_SQRT_2, dt)
    }

    /// Second-order low-pass section of quality factor `q` at `fc` Hz for the sample interval
    /// `dt` s (bilinear, pre-warped; `q` = 1/√2 is the Butterworth section, the sections of a
    /// higher-order Butterworth filter have the `q` of [`crate::criteria::LowPass`]).
    pub fn low_pass(fc: f64, q: f64, dt: f64) -> Biquad {
        let k = (std::f64::consts::PI * fc * dt).tan();
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        Biquad {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm],
            x: [0.0; 2],
            y: [0.0; 2],
            started: false,
        }
    }

    /// The pass-through "filter" (no filtering).
    pub fn identity() -> Biquad {
        Biquad {
            b: [1.0, 0.0, 0.0],
            a: [0.0, 0.0],
            x: [0.0; 2],
            y: [0.0; 2],
            started: false,
        }
    }

    /// Filter one sample (the first sets the state at rest at its value).
    pub fn step(&mut self, x: f64) -> f64 {
        if !self.started {
            self.x = [x; 2];
            self.y = [x; 2];
            self.started = true;
        }
        let y = self.b[0] * x + self.b[1] * self.x[0] + self.b[2] * self.x[1]
            - self.a[0] * self.y[0]
            - self.a[1] * self.y[1];
        self.x = [x, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }
}

/// The monitor: per bogie and side, the filtered mean unloading of the side's two wheels.
#[derive(Debug, Clone)]
pub struct RunningGearUnloading {
    pub(super) ext: Extreme,
    p0: [[f64; 2]; 4],
    sides: Vec<usize>,
    filters: [[Biquad; 2]; 2],
    note: String,
}

impl RunningGearUnloading {
    /// Limit, filter, time step, static loads and windward side (None: both sides).
    pub fn new(
        limit: f64,
        filter: &RunningGearFilter,
        dt: f64,
        p0: [[f64; 2]; 4],
        windward: Option<usize>,
    ) -> Self {
        let f = match filter.kind {
            FilterKind::Butterworth2 => Biquad::butterworth(filter.cutoff_hz, dt),
            FilterKind::None => Biquad::identity(),
        };
        RunningGearUnloading {
            ext: Extreme::new(limit),
            p0,
            sides: windward.map_or_else(|| vec![0, 1], |s| vec![s]),
            filters: [[f; 2]; 2],
            note: filter.note(),
        }
    }

    /// Observe.
    pub fn observe(&mut self, s: &Sample) {
        for b in 0..2 {
            for &side in &self.sides {
                let (w1, w2) = (2 * b, 2 * b + 1);
                let load = s.wheels[w1][side].p.max(0.0) + s.wheels[w2][side].p.max(0.0);
                let p0 = self.p0[w1][side] + self.p0[w2][side];
                // NOTE: the filter's overshoot on a sudden lift is capped: both wheels off the
                // rail is an unloading of 1, not more.
                let v = self.filters[b][side].step(1.0 - load / p0).min(1.0);
                self.ext.observe(v, s.t, Place::BogieSide(b, side));
            }
        }
    }

    /// Result.
    pub fn result(&self) -> CriterionResult {
        self.ext.result(
            Criterion::RunningGearUnloading.unit(),
            Some(self.note.clone()),
        )
    }
}

super::extreme_monitor!(RunningGearUnloading => Criterion::RunningGearUnloading);

#[cfg(test)]
mod tests {
    use super::super::test_support::uniform;
    use super::*;

    #[test]
    fn the_butterworth_filter_has_unit_gain_at_dc_and_minus_3_db_at_its_cut_off() {
        let dt = 1e-4;
        let mut f = Biquad::butterworth(2.0, dt);
        let mut y = 0.0;
        for _ in 0..200_000 {
            y = f.step(1.0);
        }
        assert!((y - 1.0).abs() < 1e-9);
        // Amplitude of a steady 2 Hz sine after the transient: 1/√2 (analytic).
        let mut f = Biquad::butterworth(2.0, dt);
        let mut peak: f64 = 0.0;
        for i in 0..100_000 {
            let t = i as f64 * dt;
            let y = f.step((2.0 * std::f64::consts::PI * 2.0 * t).sin());
            if t > 5.0 {
                peak = peak.max(y.abs());
            }
        }
        assert!(
            (peak - std::f64::consts::FRAC_1_SQRT_2).abs() < 2e-3,
            "{peak}"
        );
    }

    #[test]
    fn the_mean_of_the_windward_wheels_of_a_bogie_is_judged() {
        // Bogie 1 windward (left) wheels at 20 and 30 kN of 65: 1 − 50/130; unfiltered.
        let none = RunningGearFilter {
            kind: FilterKind::None,
            cutoff_hz: 2.0,
        };
        let mut m = RunningGearUnloading::new(0.9, &none, 1e-4, [[65e3; 2]; 4], Some(0));
        let mut w = uniform(65e3);
        w[0][0].p = 20e3;
        w[1][0].p = 30e3;
        w[2][1].p = 0.0; // leeward of bogie 2: not judged
        m.observe(&Sample { t: 0.5, wheels: &w });
        let r = m.result();
        assert!((r.value.unwrap() - (1.0 - 50.0 / 130.0)).abs() < 1e-12);
        assert_eq!(r.location.as_deref(), Some("bogie 1 L side"));
        assert!(!r.exceeded);
    }
}

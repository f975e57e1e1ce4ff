//! The filtered evaluation of the criteria (`criteria.filter`, SPEC §4; beyond the paper).
//!
//! The paper judges the raw wheel forces of every time step (`kind: none`, the default). With
//! `kind: en14363` the criteria judge the wheel forces as EN 14363 processes measured ones:
//! 1. every wheel's vertical force P, lateral force Q (both signs used) and normal force are
//!    low-pass filtered — a Butterworth filter of `order` (default 4) at `cutoff_hz` (default
//!    20 Hz), realised as a cascade of second-order sections ([`Biquad::low_pass`], bilinear
//!    transform with pre-warping), started at rest at the first sample (the static state of the
//!    run, so there is no start-up transient); the ratios are formed from the filtered forces;
//! 2. the flange-climb L/V family — Nadal, axle sum, bogie side — is judged as a sliding mean of
//!    its ratio over `window_m` of track (default 2 m; 0: no sliding mean), trailing (the value at
//!    time t is the mean over the last `window_m`/V_T), started full of its first value (the
//!    static state at the wind entry). An instant at which the ratio is not evaluated (a wheel
//!    below the load threshold, SPEC §4) counts 0 in the mean: a lifted wheel carries no guiding
//!    force, and is judged by `unloading` and `wheel_rise`;
//! 3. the other force criteria — the L/V durations, Prud'homme (its own sliding mean over
//!    `prudhomme_window_m`), unloading, overturning and the running-gear unloading (its own
//!    filter after this one) — read the filtered forces of step 1;
//! 4. `wheel_rise` and `contact_position` are geometric and judged unfiltered, as is the
//!    derailment detector (an outcome, not a criterion) and the steady block.
//!
//! **Causal, with a lag.** The judge streams, so the filter is causal (forward only), unlike the
//! zero-phase (forward–backward) filtering of recorded signals. Its group delay at low frequency
//! is Σ 1/(ω_c·Q_k) over its sections: 11.3 ms for order 2 and 20.8 ms for order 4 at 20 Hz
//! (0.9 and 1.7 m at 300 km/h), which shifts the times of the extremes (`at_s`) by about that
//! much; the sliding mean adds half its window (1 m). The extremes of a crosswind run vary over
//! the 0.3–1.6 s of the car's roll and lateral modes, well inside the pass band, so their values
//! are those of the zero-phase filter within the filter's small gain ripple near the extreme.
//!
//! **Recalled constants.** The 20 Hz cut-off and the 2 m sliding mean are the values EN 14363
//! practice is recalled to use for wheel forces and the derailment quotient Y/Q (e.g. the UIC
//! 518 / EN 14363 assessment quantities listed on GENSYS's course page); the filter order and
//! type are not taken from the standard, whose text was not available. Every output of a run that
//! uses them says so (the criteria's notes, `summary.criteria_filter`, the sweep manifest's
//! `criteria_filter_note`) until they are verified.

use serde::{Deserialize, Serialize};

use super::running_gear::Biquad;
use super::{Criterion, WheelSample};
use crate::error::{Checker, InputError};

/// How the criteria read the wheel forces (`criteria.filter`; module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CriteriaFilter {
    /// `none` (the paper's raw evaluation of every step; default) or `en14363` (low-pass
    /// filtered wheel forces and the sliding mean of the L/V family).
    pub kind: CriteriaFilterKind,
    /// Low-pass cut-off frequency, Hz (default 20, RECALLED; allowed 1 … 200 and at most a tenth
    /// of the sampling rate 1/Δt).
    #[serde(default = "default_cutoff_hz")]
    pub cutoff_hz: f64,
    /// Order of the Butterworth low-pass (default 4, a choice; allowed 2, 4, 6, 8).
    #[serde(default = "default_order")]
    pub order: u32,
    /// Sliding-mean window of the L/V family (Nadal, axle sum, bogie side), m of track (default
    /// 2, RECALLED; 0: no sliding mean; allowed 0 … 20).
    #[serde(default = "default_window_m")]
    pub window_m: f64,
}

/// Kind of evaluation of the criteria.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CriteriaFilterKind {
    /// The raw wheel forces of every time step (the paper's evaluation).
    None,
    /// EN 14363-style: low-pass filtered wheel forces and the sliding mean of the L/V family.
    En14363,
}

fn default_cutoff_hz() -> f64 {
    CriteriaFilter::DEFAULT_CUTOFF_HZ
}

fn default_order() -> u32 {
    CriteriaFilter::DEFAULT_ORDER
}

fn default_window_m() -> f64 {
    CriteriaFilter::DEFAULT_WINDOW_M
}

impl Default for CriteriaFilter {
    fn default() -> Self {
        CriteriaFilter {
            kind: CriteriaFilterKind::None,
            cutoff_hz: CriteriaFilter::DEFAULT_CUTOFF_HZ,
            order: CriteriaFilter::DEFAULT_ORDER,
            window_m: CriteriaFilter::DEFAULT_WINDOW_M,
        }
    }
}

impl CriteriaFilter {
    /// Default cut-off, Hz (recalled EN 14363 practice, not verified).
    pub const DEFAULT_CUTOFF_HZ: f64 = 20.0;
    /// Default filter order (a choice: the standard's order was not available).
    pub const DEFAULT_ORDER: u32 = 4;
    /// Default sliding-mean window of the L/V family, m (recalled EN 14363 practice).
    pub const DEFAULT_WINDOW_M: f64 = 2.0;
    /// Allowed cut-off frequencies, Hz.
    pub const CUTOFF_RANGE_HZ: (f64, f64) = (1.0, 200.0);
    /// Allowed filter orders.
    pub const ORDERS: [u32; 4] = [2, 4, 6, 8];
    /// Allowed sliding-mean windows, m.
    pub const WINDOW_RANGE_M: (f64, f64) = (0.0, 20.0);
    /// The cut-off may be at most this fraction of the sampling rate 1/Δt.
    pub const MAX_CUTOFF_PER_SAMPLING_RATE: f64 = 0.1;

    /// The EN 14363-style filter with its default constants.
    pub fn en14363() -> CriteriaFilter {
        CriteriaFilter {
            kind: CriteriaFilterKind::En14363,
            ..CriteriaFilter::default()
        }
    }

    /// Whether this is the default (`none`, not written to model files: their hashes stay).
    pub fn is_default(&self) -> bool {
        *self == CriteriaFilter::default()
    }

    /// Whether the criteria are filtered.
    pub fn is_active(&self) -> bool {
        self.kind != CriteriaFilterKind::None
    }

    /// The keys whose values are recalled defaults rather than the standard's (empty for `none`).
    pub fn recalled_keys(&self) -> Vec<&'static str> {
        let mut keys = Vec::new();
        if self.is_active() {
            if self.cutoff_hz == Self::DEFAULT_CUTOFF_HZ {
                keys.push("cutoff_hz");
            }
            if self.window_m == Self::DEFAULT_WINDOW_M {
                keys.push("window_m");
            }
        }
        keys
    }

    /// A sentence for every output that uses the filter (`None` for `none`).
    pub fn note(&self) -> Option<String> {
        if !self.is_active() {
            return None;
        }
        let mean = if self.window_m > 0.0 {
            format!(
                ", the L/V family (nadal, axle_sum, bogie_side) as a {} m sliding mean",
                self.window_m
            )
        } else {
            String::new()
        };
        let recalled = self.recalled_keys();
        let flag = if recalled.is_empty() {
            String::new()
        } else {
            format!(
                " ({} RECALLED as EN 14363 practice, not verified against the standard)",
                recalled.join(" and ")
            )
        };
        Some(format!(
            "criteria.filter en14363: wheel forces low-pass filtered at {} Hz (order-{} \
             Butterworth, causal){mean}{flag}",
            self.cutoff_hz, self.order
        ))
    }

    /// Validate the fields (keys `filter.<key>` in the `criteria` scope).
    pub fn check(&self, c: &mut Checker) {
        let (lo, hi) = Self::CUTOFF_RANGE_HZ;
        c.range("filter.cutoff_hz", self.cutoff_hz, lo, hi);
        if !Self::ORDERS.contains(&self.order) {
            c.fail(
                "filter.order",
                format!("must be one of 2, 4, 6, 8, got {}", self.order),
            );
        }
        let (lo, hi) = Self::WINDOW_RANGE_M;
        c.range("filter.window_m", self.window_m, lo, hi);
    }

    /// Check the cut-off against the time step `dt` s (a filter near the Nyquist frequency is
    /// no low-pass).
    pub fn check_step(&self, dt: f64) -> Result<(), InputError> {
        let max = Self::MAX_CUTOFF_PER_SAMPLING_RATE / dt;
        if self.is_active() && self.cutoff_hz > max {
            return Err(InputError::new(
                "criteria.filter.cutoff_hz",
                format!(
                    "{} Hz is above a tenth of the sampling rate of the time step {dt} s: allowed \
                     {} … {max} Hz at this step (or use a smaller dt_s)",
                    self.cutoff_hz,
                    Self::CUTOFF_RANGE_HZ.0
                ),
            ));
        }
        Ok(())
    }

    /// Whether a criterion's value depends on the filter (the force criteria).
    pub fn applies_to(c: Criterion) -> bool {
        !matches!(
            c,
            Criterion::WheelRise | Criterion::ContactPosition | Criterion::Derailment
        )
    }
}

/// A Butterworth low-pass of even order as a cascade of second-order sections.
#[derive(Debug, Clone, Copy)]
pub struct LowPass {
    sections: [Biquad; 4],
    n: usize,
}

impl LowPass {
    /// Order `order` (2, 4, 6 or 8) at `fc` Hz for the sample interval `dt` s. NOTE: the
    /// Butterworth poles of order n lie at angles (2k − 1)π/(2n) from the imaginary axis; the
    /// section of the pole pair k has Q_k = 1/(2·sin((2k − 1)π/(2n))), k = 1 … n/2.
    pub fn butterworth(order: u32, fc: f64, dt: f64) -> LowPass {
        let n = (order as usize / 2).clamp(1, 4);
        let mut sections = [Biquad::identity(); 4];
        for (k, s) in sections.iter_mut().enumerate().take(n) {
            let angle = (2 * k + 1) as f64 * std::f64::consts::PI / (4 * n) as f64;
            *s = Biquad::low_pass(fc, 0.5 / angle.sin(), dt);
        }
        LowPass { sections, n }
    }

    /// Filter one sample (the first sets every section at rest at its value).
    pub fn step(&mut self, x: f64) -> f64 {
        self.sections[..self.n].iter_mut().fold(x, |y, s| s.step(y))
    }
}

/// The low-pass of every wheel's forces (module docs, step 1).
#[derive(Debug, Clone)]
pub struct WheelForceFilter {
    /// `[wheelset][side][P, Q, Q toward the field side, normal]`.
    filters: [[[LowPass; 4]; 2]; 4],
}

impl WheelForceFilter {
    /// The filter of `f` for the sample interval `dt` s.
    pub fn new(f: &CriteriaFilter, dt: f64) -> WheelForceFilter {
        WheelForceFilter {
            filters: [[[LowPass::butterworth(f.order, f.cutoff_hz, dt); 4]; 2]; 4],
        }
    }

    /// Filter the samples of one instant into `out` (rise and contact positions are copied).
    pub fn step(&mut self, raw: &[[WheelSample; 2]; 4], out: &mut [[WheelSample; 2]; 4]) {
        for w in 0..4 {
            for s in 0..2 {
                let x = &raw[w][s];
                let f = &mut self.filters[w][s];
                out[w][s] = WheelSample {
                    p: f[0].step(x.p),
                    q: f[1].step(x.q),
                    q_field: f[2].step(x.q_field),
                    normal: f[3].step(x.normal),
                    ..*x
                };
            }
        }
    }
}

/// A trailing sliding mean over a fixed number of samples, started full of its first value.
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingMean {
    buf: Vec<f64>,
    head: usize,
    sum: f64,
    started: bool,
}

impl SlidingMean {
    /// A mean over `n` ≥ 1 samples.
    pub fn new(n: usize) -> SlidingMean {
        SlidingMean {
            buf: vec![0.0; n.max(1)],
            head: 0,
            sum: 0.0,
            started: false,
        }
    }

    /// The number of samples for a window of `window_m` m at `speed` m/s and step `dt` s
    /// (`None` for a window of 0: no mean).
    pub fn samples(window_m: f64, speed: f64, dt: f64) -> Option<usize> {
        (window_m > 0.0)
            .then(|| ((window_m / (speed.abs().max(1e-9) * dt)).round() as usize).max(1))
    }

    /// Add one sample and return the mean of the last `n`.
    pub fn step(&mut self, x: f64) -> f64 {
        let n = self.buf.len();
        if !self.started {
            self.buf.fill(x);
            self.sum = x * n as f64;
            self.started = true;
        }
        self.sum += x - self.buf[self.head];
        self.buf[self.head] = x;
        self.head = (self.head + 1) % n;
        self.sum / n as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fourth_order_butterworth_has_unit_dc_gain_and_minus_3_db_at_its_cut_off() {
        // |H(f)|² = 1/(1 + (f/fc)^8) (analytic Butterworth magnitude; the bilinear transform
        // with pre-warping keeps the cut-off exact): 1/√2 at fc, 1/√(1 + 2^8) at 2·fc.
        let dt = 1e-4;
        for (f, gain) in [
            (20.0, std::f64::consts::FRAC_1_SQRT_2),
            (40.0, 1.0 / 257f64.sqrt()),
        ] {
            let mut lp = LowPass::butterworth(4, 20.0, dt);
            let mut peak: f64 = 0.0;
            for i in 0..40_000 {
                let t = i as f64 * dt;
                let y = lp.step((2.0 * std::f64::consts::PI * f * t).sin());
                if t > 2.0 {
                    peak = peak.max(y.abs());
                }
            }
            assert!(
                (peak - gain).abs() < 2e-3 * gain.max(0.1),
                "{f} Hz: {peak} vs {gain}"
            );
        }
        let mut lp = LowPass::butterworth(4, 20.0, dt);
        let y = (0..20_000).map(|_| lp.step(3.0)).last().unwrap();
        assert!((y - 3.0).abs() < 1e-9, "started at rest, unit DC gain: {y}");
    }

    #[test]
    fn the_group_delay_of_the_default_filter_is_that_of_the_module_docs() {
        // A slow ramp x = a·t is followed with the lag τ = Σ 1/(ω_c·Q_k) (analytic low-frequency
        // group delay of the cascade): 2.613/(2π·20 Hz) = 20.8 ms for order 4.
        let dt = 1e-4;
        let mut lp = LowPass::butterworth(4, 20.0, dt);
        let mut y = 0.0;
        let n = 20_000;
        for i in 0..=n {
            y = lp.step(i as f64 * dt);
        }
        let lag = n as f64 * dt - y;
        let q_sum: f64 = (1..=2)
            .map(|k| 2.0 * ((2 * k - 1) as f64 * std::f64::consts::PI / 8.0).sin())
            .sum();
        let tau = q_sum / (2.0 * std::f64::consts::PI * 20.0);
        assert!((lag - tau).abs() < 1e-5, "{lag} vs {tau}");
        assert!((tau - 0.0208).abs() < 1e-4);
    }

    #[test]
    fn the_sliding_mean_of_a_step_ramps_over_its_window_from_a_full_start() {
        let mut m = SlidingMean::new(4);
        assert_eq!(m.step(2.0), 2.0);
        assert_eq!(m.step(2.0), 2.0);
        assert_eq!(m.step(6.0), 3.0);
        assert_eq!(m.step(6.0), 4.0);
        assert_eq!(m.step(6.0), 5.0);
        assert_eq!(m.step(6.0), 6.0);
        // 2 m at 300 km/h and 1e-4 s: 240 samples.
        assert_eq!(SlidingMean::samples(2.0, 300.0 / 3.6, 1e-4), Some(240));
        assert_eq!(SlidingMean::samples(0.0, 80.0, 1e-4), None);
    }

    #[test]
    fn bad_filter_values_are_refused_naming_the_key_and_range() {
        let mut c = Checker::new();
        let bad = CriteriaFilter {
            kind: CriteriaFilterKind::En14363,
            cutoff_hz: 0.1,
            order: 3,
            window_m: -1.0,
        };
        bad.check(&mut c);
        let msgs: Vec<String> = c.errors().iter().map(|e| e.to_string()).collect();
        assert_eq!(msgs.len(), 3, "{msgs:?}");
        assert!(msgs[0].contains("filter.cutoff_hz") && msgs[0].contains("[1, 200]"));
        assert!(msgs[1].contains("filter.order") && msgs[1].contains("2, 4, 6, 8"));
        assert!(msgs[2].contains("filter.window_m") && msgs[2].contains("[0, 20]"));
        let e = CriteriaFilter::en14363().check_step(1e-2).unwrap_err();
        assert!(e.to_string().contains("criteria.filter.cutoff_hz"), "{e}");
        assert!(CriteriaFilter::en14363().check_step(5e-4).is_ok());
        assert!(CriteriaFilter::default().check_step(1e-2).is_ok());
    }

    #[test]
    fn the_default_is_not_written_and_the_recalled_constants_are_flagged() {
        assert!(CriteriaFilter::default().is_default());
        assert_eq!(CriteriaFilter::default().note(), None);
        let note = CriteriaFilter::en14363().note().unwrap();
        assert!(note.contains("RECALLED") && note.contains("20 Hz") && note.contains("2 m"));
        let own = CriteriaFilter {
            cutoff_hz: 30.0,
            window_m: 3.0,
            ..CriteriaFilter::en14363()
        };
        assert!(!own.note().unwrap().contains("RECALLED"));
        let f: CriteriaFilter = serde_json::from_str(r#"{"kind": "en14363"}"#).unwrap();
        assert_eq!(f, CriteriaFilter::en14363());
    }
}

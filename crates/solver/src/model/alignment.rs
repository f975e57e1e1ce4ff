//! Track alignment (SPEC §3.8): the `track.alignment` keys. Tangent track (the default, whose
//! results never change), or a circular curve of radius R with cant h, curving left or right.
//!
//! A curve is given by two of its radius R (m), its cant h (mm over the 1500 mm contact-point
//! base) and a target uncompensated lateral acceleration a_q = V²/R − g·h/1.5 m at the run's
//! speed V (m/s²); the third follows at the speed of the run ([`CurveSpec::resolve`]), so that a
//! sweep file can fix a_q and h and let R follow the speed. The physics of the curve is in
//! [`crate::curve`].

use serde::{Deserialize, Serialize};

use crate::error::{Checker, InputError};
use crate::vehicle::GRAVITY;

/// Lateral distance between the contact points the cant is measured over, m (1500 mm).
pub const CANT_BASE_M: f64 = 1.5;
/// Allowed radii, m (`[min, max]`, inclusive). 10⁷ m is as good as tangent.
pub const RADIUS_RANGE_M: (f64, f64) = (100.0, 1e7);
/// Smallest radius on the ballasted track, m: its ring of sleepers (38.4 m by default) stays
/// locally straight in the track frame ([`crate::curve`]).
pub const BALLASTED_MIN_RADIUS_M: f64 = 1000.0;
/// Allowed cants, mm (EN 13803 allows at most 180 mm on ballasted track; 200 mm leaves room).
pub const CANT_RANGE_MM: (f64, f64) = (0.0, 200.0);
/// Allowed target uncompensated lateral accelerations, m/s² (negative: cant excess).
pub const A_Q_RANGE_MS2: (f64, f64) = (-2.0, 3.0);
/// Allowed transition lengths, m (`[min, max]`, inclusive; [`crate::curve::transition`]).
pub const TRANSITION_RANGE_M: (f64, f64) = (10.0, 1000.0);
/// Allowed distances of the leading wheelset before the transition at the start of a run, m.
pub const START_BEFORE_TRANSITION_RANGE_M: (f64, f64) = (0.0, 2000.0);

/// The horizontal alignment of the track (`track.alignment`; absent: `tangent`).
#[derive(Debug, Clone, PartialEq, Serialize, Default, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Alignment {
    /// Straight, level track (default; results as before curves existed).
    #[default]
    Tangent,
    /// A circular curve with cant, run at constant speed from the start of the run.
    Curve(CurveSpec),
}

impl<'de> Deserialize<'de> for Alignment {
    /// As derived, but tangent track refuses every other key (a `transition_m` or `radius_m`
    /// beside `"kind": "tangent"` is an error naming the key, not silently dropped).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
        enum Keys {
            Tangent {},
            Curve(CurveSpec),
        }
        Ok(match Keys::deserialize(d)? {
            Keys::Tangent {} => Alignment::Tangent,
            Keys::Curve(c) => Alignment::Curve(c),
        })
    }
}

impl Alignment {
    /// Whether this is tangent track (not serialised then, so that files and hashes of tangent
    /// models are those of before curves existed).
    pub fn is_tangent(&self) -> bool {
        matches!(self, Alignment::Tangent)
    }

    /// Validate (keys relative to `track.alignment`).
    pub fn check(&self, c: &mut Checker) {
        if let Alignment::Curve(s) = self {
            s.check(c);
        }
    }
}

/// The side the curve turns to, seen in the direction of travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum CurveDirection {
    /// Curving to the left: the inner rail is the left rail (−y).
    Left,
    /// Curving to the right: the inner rail is the right rail (+y).
    Right,
}

/// A circular curve: `direction` and two of `radius_m`, `cant_mm`, `a_q_ms2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    /// `left` or `right`, seen in the direction of travel.
    pub direction: CurveDirection,
    /// Radius R, m (allowed 100 … 10⁷; on ballasted track at least 1000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// Cant h, mm over the 1500 mm contact-point base (allowed 0 … 200): the outer rail is raised.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cant_mm: Option<f64>,
    /// Target uncompensated lateral acceleration a_q = V²/R − g·h/1.5 m at the run's speed, m/s²
    /// (allowed −2 … 3): gives R (with `cant_mm`) or h (with `radius_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_q_ms2: Option<f64>,
    /// Length of a transition into the curve, m (allowed 10 … 1000; absent: the run is in the
    /// curve from its start): a clothoid (curvature rising linearly from 0 to 1/R) with a linear
    /// cant ramp from 0 to h, on which the run starts from tangent track
    /// ([`crate::curve::transition`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transition_m: Option<f64>,
    /// With `transition_m`: distance of the leading wheelset before the start of the transition at
    /// the start of the run, m (allowed 0 … 2000; absent: 0, the leading wheelset at the start).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_before_transition_m: Option<f64>,
}

/// A curve resolved at a speed: radius, cant and direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedCurve {
    /// Radius, m.
    pub radius_m: f64,
    /// Cant, m over [`CANT_BASE_M`].
    pub cant_m: f64,
    /// Direction.
    pub direction: CurveDirection,
}

impl CurveSpec {
    /// Validate (keys relative to `track.alignment`).
    pub fn check(&self, c: &mut Checker) {
        let given = [self.radius_m, self.cant_mm, self.a_q_ms2]
            .iter()
            .filter(|x| x.is_some())
            .count();
        if given != 2 {
            c.fail(
                "",
                format!(
                    "a curve needs exactly two of radius_m, cant_mm and a_q_ms2 (the third follows \
                     from a_q = V²/R − g·h/1.5 m at the run's speed), got {given}"
                ),
            );
        }
        if let Some(r) = self.radius_m {
            c.range("radius_m", r, RADIUS_RANGE_M.0, RADIUS_RANGE_M.1);
        }
        if let Some(h) = self.cant_mm {
            c.range("cant_mm", h, CANT_RANGE_MM.0, CANT_RANGE_MM.1);
        }
        if let Some(a) = self.a_q_ms2 {
            c.range("a_q_ms2", a, A_Q_RANGE_MS2.0, A_Q_RANGE_MS2.1);
        }
        if let Some(l) = self.transition_m {
            c.range(
                "transition_m",
                l,
                TRANSITION_RANGE_M.0,
                TRANSITION_RANGE_M.1,
            );
        }
        if let Some(d) = self.start_before_transition_m {
            if self.transition_m.is_none() {
                c.fail(
                    "start_before_transition_m",
                    "is the start before a transition: give transition_m too (without a \
                     transition the run starts in the curve)",
                );
            }
            // NOTE: a start inside the transition or the curve would need the steady state of
            // a vehicle on a clothoid; the run starts on tangent track (all wheelsets before it).
            if d < START_BEFORE_TRANSITION_RANGE_M.0 {
                c.fail(
                    "start_before_transition_m",
                    format!(
                        "{d} m would start the leading wheelset inside the transition; allowed \
                         {} … {} m (the run starts on tangent track, every wheelset before the \
                         transition)",
                        START_BEFORE_TRANSITION_RANGE_M.0, START_BEFORE_TRANSITION_RANGE_M.1
                    ),
                );
            } else {
                c.range(
                    "start_before_transition_m",
                    d,
                    START_BEFORE_TRANSITION_RANGE_M.0,
                    START_BEFORE_TRANSITION_RANGE_M.1,
                );
            }
        }
    }

    /// Radius and cant at the forward speed `speed` (m/s). Errors name the key under
    /// `track.alignment` whose value makes the third quantity leave its range.
    pub fn resolve(&self, speed: f64) -> Result<ResolvedCurve, InputError> {
        let key = |k: &str| {
            if k.is_empty() {
                String::from("track.alignment")
            } else {
                format!("track.alignment.{k}")
            }
        };
        let v2 = speed * speed;
        let (radius_m, cant_m) = match (self.radius_m, self.cant_mm, self.a_q_ms2) {
            (Some(r), Some(h), None) => (r, h * 1e-3),
            (Some(r), None, Some(a)) => {
                let h = (v2 / r - a) * CANT_BASE_M / GRAVITY;
                let h_mm = h * 1e3;
                if !(CANT_RANGE_MM.0..=CANT_RANGE_MM.1).contains(&h_mm) {
                    return Err(InputError::new(
                        key("a_q_ms2"),
                        format!(
                            "a_q = {a} m/s² at {:.1} km/h on R = {r} m needs a cant of {h_mm:.1} mm, \
                             outside {} … {} mm; give a_q between {:.3} and {:.3} m/s² or another radius",
                            speed * 3.6,
                            CANT_RANGE_MM.0,
                            CANT_RANGE_MM.1,
                            v2 / r - CANT_RANGE_MM.1 * 1e-3 * GRAVITY / CANT_BASE_M,
                            v2 / r - CANT_RANGE_MM.0 * 1e-3 * GRAVITY / CANT_BASE_M,
                        ),
                    ));
                }
                (r, h)
            }
            (None, Some(h), Some(a)) => {
                let h = h * 1e-3;
                let denom = a + GRAVITY * h / CANT_BASE_M;
                let r = if denom > 0.0 {
                    v2 / denom
                } else {
                    f64::INFINITY
                };
                if !(RADIUS_RANGE_M.0..=RADIUS_RANGE_M.1).contains(&r) {
                    return Err(InputError::new(
                        key("a_q_ms2"),
                        format!(
                            "a_q = {a} m/s² with a cant of {} mm at {:.1} km/h needs a radius of \
                             {r:.0} m, outside {} … {} m",
                            h * 1e3,
                            speed * 3.6,
                            RADIUS_RANGE_M.0,
                            RADIUS_RANGE_M.1
                        ),
                    ));
                }
                (r, h)
            }
            _ => {
                return Err(InputError::new(
                    key(""),
                    "a curve needs exactly two of radius_m, cant_mm and a_q_ms2",
                ))
            }
        };
        Ok(ResolvedCurve {
            radius_m,
            cant_m,
            direction: self.direction,
        })
    }
}

impl ResolvedCurve {
    /// Uncompensated lateral acceleration a_q = V²/R − g·h/1.5 m at `speed` (m/s), m/s².
    pub fn a_q(&self, speed: f64) -> f64 {
        speed * speed / self.radius_m - GRAVITY * self.cant_m / CANT_BASE_M
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Model, TrackKind};

    fn spec(r: Option<f64>, h: Option<f64>, a: Option<f64>) -> CurveSpec {
        CurveSpec {
            direction: CurveDirection::Right,
            radius_m: r,
            cant_mm: h,
            a_q_ms2: a,
            transition_m: None,
            start_before_transition_m: None,
        }
    }

    #[test]
    fn the_third_quantity_follows_from_a_q() {
        // a_q = V²/R − g·h/1.5 m (EN 14067-6) at 300 km/h.
        let v = 300.0 / 3.6;
        let c = spec(None, Some(110.0), Some(1.0)).resolve(v).unwrap();
        let expected_r = v * v / (1.0 + GRAVITY * 0.110 / 1.5);
        assert!((c.radius_m - expected_r).abs() < 1e-9 * expected_r);
        assert!((c.a_q(v) - 1.0).abs() < 1e-12);
        let c = spec(Some(7000.0), None, Some(0.5)).resolve(v).unwrap();
        assert!((c.cant_m - (v * v / 7000.0 - 0.5) * 1.5 / GRAVITY).abs() < 1e-12);
        assert!((c.a_q(v) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn bad_curves_are_errors_naming_the_key() {
        let mut m = Model::default_model();
        m.track.alignment = Alignment::Curve(spec(Some(7000.0), Some(110.0), Some(1.0)));
        let e = m.validate().unwrap_err();
        assert_eq!(e.key, "track.alignment");
        assert!(e.message.contains("exactly two"), "{e}");
        m.track.alignment = Alignment::Curve(spec(Some(500.0), Some(110.0), None));
        assert_eq!(m.validate().unwrap_err().key, "track.alignment.radius_m");
        assert!(m.clone().with_track(TrackKind::Rigid).validate().is_ok());
        m.track.alignment = Alignment::Curve(spec(Some(7000.0), Some(250.0), None));
        assert_eq!(m.validate().unwrap_err().key, "track.alignment.cant_mm");
        // At 200 km/h on R = 7000 m, a_q = 1 m/s² would need a negative cant.
        let e = spec(Some(7000.0), None, Some(1.0))
            .resolve(200.0 / 3.6)
            .unwrap_err();
        assert_eq!(e.key, "track.alignment.a_q_ms2");
        assert!(e.message.contains("cant of -"), "{e}");
    }

    #[test]
    fn tangent_track_is_not_written() {
        // Files and configuration hashes of tangent models stay those of before curves existed.
        let text = serde_json::to_string(&Model::default_model()).unwrap();
        assert!(!text.contains("alignment"));
        let mut m = Model::default_model();
        m.track.alignment = Alignment::Curve(spec(None, Some(110.0), Some(0.5)));
        let text = serde_json::to_string(&m.to_file()).unwrap();
        assert!(
            text.contains(
                r#""alignment":{"kind":"curve","direction":"right","cant_mm":110.0,"a_q_ms2":0.5}"#
            ),
            "{text}"
        );
        assert_eq!(Model::from_json(&text).unwrap(), m);
    }

    #[test]
    fn bad_transitions_are_errors_naming_the_key_and_the_range() {
        let with = |l: Option<f64>, d: Option<f64>| {
            let mut m = Model::default_model();
            let mut c = spec(Some(7000.0), Some(110.0), None);
            c.transition_m = l;
            c.start_before_transition_m = d;
            m.track.alignment = Alignment::Curve(c);
            m.validate()
        };
        assert!(with(Some(100.0), None).is_ok());
        assert!(with(Some(100.0), Some(50.0)).is_ok());
        let e = with(Some(-5.0), None).unwrap_err();
        assert_eq!(e.key, "track.alignment.transition_m");
        assert!(e.message.contains("[10, 1000]"), "{e}");
        let e = with(Some(100.0), Some(-1.0)).unwrap_err();
        assert_eq!(e.key, "track.alignment.start_before_transition_m");
        assert!(e.message.contains("inside the transition"), "{e}");
        assert!(e.message.contains("0 … 2000 m"), "{e}");
        let e = with(None, Some(10.0)).unwrap_err();
        assert_eq!(e.key, "track.alignment.start_before_transition_m");
        assert!(e.message.contains("give transition_m"), "{e}");
        // A transition needs a curve: tangent track takes no transition keys.
        let text = r#"{"kind": "tangent", "transition_m": 100}"#;
        let e = serde_json::from_str::<Alignment>(text).unwrap_err();
        assert!(e.to_string().contains("transition_m"), "{e}");
        let tangent = serde_json::from_str::<Alignment>(r#"{"kind": "tangent"}"#).unwrap();
        assert_eq!(tangent, Alignment::Tangent);
    }
}

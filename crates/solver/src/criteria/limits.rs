//! Where the geometric limits come from: wheel rise (9) and contact position (10) depend on the
//! wheel profile. The model's `criteria` block wins; otherwise the paper's LMA values for the LMA
//! wheel, and for any other wheel the values derived from its profile (flange height; steepest
//! flank and end of tread).

use crate::model::CriteriaLimits;
use crate::profiles::WheelProfile;

/// The paper's wheel-rise limit for the LMA wheel (§3, after Jin et al. 2013), m.
pub const LMA_WHEEL_RISE_M: f64 = 28.272e-3;
/// The paper's contact-position band for the LMA wheel (§3, after Jin et al. 2013), m from the
/// rolling circle, negative toward the flange.
pub const LMA_CONTACT_BAND_M: [f64; 2] = [-38.875e-3, 57.0e-3];

/// Resolved geometric limits of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryLimits {
    /// Wheel-rise limit, m.
    pub wheel_rise_m: f64,
    /// Contact-position band, m.
    pub contact_band_m: [f64; 2],
    /// How they were obtained (`None`: both given by the model).
    pub note: Option<String>,
}

impl GeometryLimits {
    /// The limits for `wheel` (`lma`: it is the LMA profile) under the model's `criteria`.
    pub fn resolve(criteria: &CriteriaLimits, wheel: &WheelProfile, lma: bool) -> GeometryLimits {
        let band_m = |v: [f64; 2]| [v[0] * 1e-3, v[1] * 1e-3];
        let (rise, band, note) = match (criteria.wheel_rise_mm, criteria.contact_position_mm) {
            (Some(r), Some(b)) => (r * 1e-3, band_m(b), None),
            (r, b) if lma => (
                r.map_or(LMA_WHEEL_RISE_M, |v| v * 1e-3),
                b.map_or(LMA_CONTACT_BAND_M, band_m),
                Some("LMA limits of the paper (§3, after Jin et al. 2013)".to_string()),
            ),
            (r, b) => (
                r.map_or(wheel.flange_height_m, |v| v * 1e-3),
                b.map_or([wheel.steepest_flank_y_m, wheel.tread_end_y_m], band_m),
                Some(format!(
                    "limits derived from the {} profile: flange height {:.3} mm; steepest flank \
                     at {:.3} mm ({:.1}°), end of tread {:.3} mm",
                    wheel.table.name(),
                    wheel.flange_height_m * 1e3,
                    wheel.steepest_flank_y_m * 1e3,
                    wheel.steepest_flank_angle_rad.to_degrees(),
                    wheel.tread_end_y_m * 1e3
                )),
            ),
        };
        GeometryLimits {
            wheel_rise_m: rise,
            contact_band_m: band,
            note,
        }
    }
}

//! Search or study: what a sweep does at every grid point, and the check of its wind range or
//! list.

use super::validate::{check_axis, check_range};
use super::{StudySection, WindRange, WIND_RANGE_MS};
use crate::error::SpecError;
use crate::search::MIN_TOLERANCE_MS;

/// What a sweep does at every grid point.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepMode {
    /// Search the critical wind speed of every criterion in this range (`boundaries.json`).
    Search(WindRange),
    /// Simulate every listed wind and record the criteria values (`study.json`).
    Study(StudySection),
}

pub(super) fn check_search_range(w: WindRange) -> Result<WindRange, SpecError> {
    check_range("wind_speed_ms.min", w.min, WIND_RANGE_MS, "m/s")?;
    check_range("wind_speed_ms.max", w.max, WIND_RANGE_MS, "m/s")?;
    if w.min >= w.max {
        return Err(SpecError::new(
            "wind_speed_ms.min",
            format!(
                "must be below wind_speed_ms.max (got min = {}, max = {})",
                w.min, w.max
            ),
        ));
    }
    if !w.tolerance.is_finite() || w.tolerance < MIN_TOLERANCE_MS || w.tolerance > w.max - w.min {
        return Err(SpecError::new(
            "wind_speed_ms.tolerance",
            format!(
                "must be a finite number in [{MIN_TOLERANCE_MS}, max − min = {}] m/s, got {}",
                w.max - w.min,
                w.tolerance
            ),
        ));
    }
    Ok(w)
}

/// A sweep searches (`wind_speed_ms` range) or studies (`study.wind_speed_ms` list), never both.
pub(super) fn resolve_mode(
    range: Option<WindRange>,
    study: Option<StudySection>,
) -> Result<SweepMode, SpecError> {
    match (range, study) {
        (Some(w), None) => check_search_range(w).map(SweepMode::Search),
        (None, Some(s)) => {
            check_axis(
                "study.wind_speed_ms",
                &s.wind_speed_ms,
                WIND_RANGE_MS,
                "m/s",
            )?;
            Ok(SweepMode::Study(s))
        }
        (Some(_), Some(_)) => Err(SpecError::new(
            "wind_speed_ms",
            "not used by a parameter study: `study` simulates the winds listed in \
             study.wind_speed_ms and searches nothing. Remove `wind_speed_ms`, or remove `study` \
             to search for critical wind speeds",
        )),
        (None, None) => Err(SpecError::new(
            "wind_speed_ms",
            "missing: give the search range, e.g. \"wind_speed_ms\": { \"max\": 60 }, or a \
             parameter study, e.g. \"study\": { \"wind_speed_ms\": [12, 16, 20] }",
        )),
    }
}

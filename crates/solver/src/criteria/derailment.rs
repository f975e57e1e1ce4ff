//! Dynamic derailment detection (SPEC §3.6): the outcome that defines the derailment boundary B_D.
//!
//! - **Overturning**: every windward wheel of a bogie has lost contact and one of them has risen more
//!   than `overturn_lift_mm` above its static position relative to the rail head; or the car body's
//!   roll relative to the track exceeds the tipping angle (default: the static tipping angle of the
//!   vehicle, atan(half distance of the rolling circles / car-body CoG height)).
//! - **Flange climb**: a wheel's flange tip is above the rail crown (by `flange_climb_margin_mm`)
//!   with its contact (closest) point beyond the flange tip, or the wheel has left the rail head
//!   laterally altogether — the rail no longer guides it.
//!
//! With no lateral wind component both sides are checked for overturning.

use super::Place;
use crate::contact::wheel_rail::WheelContact;
use crate::outcome::DerailmentMode;
use crate::track::PerWheel;

/// The first derailment event of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct DerailmentEvent {
    /// Mode.
    pub mode: DerailmentMode,
    /// Time, s.
    pub at_s: f64,
    /// Wheel (or `car body`).
    pub wheel: String,
}

/// Streaming detector.
#[derive(Debug, Clone)]
pub struct DerailmentDetector {
    lift: f64,
    tipping_roll: f64,
    margin: f64,
    windward: Option<usize>,
    flange_tip_y: f64,
    /// First event, once detected.
    pub event: Option<DerailmentEvent>,
}

impl DerailmentDetector {
    /// Lift limit (m), tipping roll (rad), flange-climb margin (m), windward side, flange tip y (m).
    pub fn new(
        lift: f64,
        tipping_roll: f64,
        margin: f64,
        windward: Option<usize>,
        flange_tip_y: f64,
    ) -> Self {
        DerailmentDetector {
            lift,
            tipping_roll,
            margin,
            windward,
            flange_tip_y,
            event: None,
        }
    }

    /// Observe the contacts, wheel rises (m, relative to static) and the car body's roll relative to
    /// the track (rad) at time `t`. Returns true when a derailment is detected now or earlier.
    pub fn observe(
        &mut self,
        t: f64,
        contacts: &PerWheel<WheelContact>,
        rise: &[[f64; 2]; 4],
        car_roll: f64,
    ) -> bool {
        if self.event.is_some() {
            return true;
        }
        let sides: &[usize] = match self.windward {
            Some(0) => &[0],
            Some(_) => &[1],
            None => &[0, 1],
        };
        for b in 0..2 {
            for &s in sides {
                let (w1, w2) = (2 * b, 2 * b + 1);
                let lifted = !contacts[w1][s].in_contact() && !contacts[w2][s].in_contact();
                let (w, r) = if rise[w1][s] >= rise[w2][s] {
                    (w1, rise[w1][s])
                } else {
                    (w2, rise[w2][s])
                };
                if lifted && r > self.lift {
                    self.event = Some(DerailmentEvent {
                        mode: DerailmentMode::Overturning,
                        at_s: t,
                        wheel: Place::Wheel(w, s).to_string(),
                    });
                    return true;
                }
            }
        }
        if car_roll.abs() > self.tipping_roll {
            self.event = Some(DerailmentEvent {
                mode: DerailmentMode::Overturning,
                at_s: t,
                wheel: "car body".into(),
            });
            return true;
        }
        for w in 0..4 {
            for s in 0..2 {
                let c = &contacts[w][s];
                let off_head = c.n_points == 0;
                let climbed =
                    c.flange_tip_height > self.margin && c.min_gap_wheel_y <= self.flange_tip_y;
                if off_head || climbed {
                    self.event = Some(DerailmentEvent {
                        mode: DerailmentMode::FlangeClimb,
                        at_s: t,
                        wheel: Place::Wheel(w, s).to_string(),
                    });
                    return true;
                }
            }
        }
        false
    }
}

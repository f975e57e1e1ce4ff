//! Wheel–rail contact (paper §2.3, SPEC §3.3): geometry solved online in space, Hertz normal force
//! (Eqs. 24–25), Kalker linear creep with the Hertz ellipse, saturated by Shen–Hedrick–Elkins.

pub mod creep;
pub mod geometry;
pub mod hertz;
pub mod kalker;
pub mod wheel_rail;

//! The track under the vehicle (paper §2.2, §2.4; SPEC §3.2) and its interface to the contact.
//!
//! The contact sees the track only through this interface: for each wheel, the motion of the rail
//! cross-section under it ([`RailMotion`]) goes in to the contact geometry; the wheel's load on the
//! rail ([`RailLoad`]) comes back. A rigid track returns zero motion and ignores loads.
//!
//! Wheel order everywhere: wheelset 0..4 (front to rear), side 0 = left, 1 = right.

pub mod ballasted;
mod contract;
pub mod timoshenko;

pub use ballasted::BallastedTrack;
pub use contract::{RigidTrack, Track};

/// Motion of one rail's cross-section at a wheel's longitudinal position, in the track frame
/// (y right, z down, roll about x by the right-hand rule), at the rail's torsion (shear) centre.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RailMotion {
    /// Lateral displacement, m.
    pub y: f64,
    /// Vertical displacement (down positive), m.
    pub z: f64,
    /// Roll (torsion) angle, rad.
    pub roll: f64,
    /// Lateral velocity, m/s.
    pub vy: f64,
    /// Vertical velocity, m/s.
    pub vz: f64,
    /// Roll rate, rad/s.
    pub vroll: f64,
}

/// Load of one wheel on one rail, in the track frame: the force the wheel exerts on the rail and its
/// moment about the rail's torsion centre.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RailLoad {
    /// Lateral force on the rail, N.
    pub fy: f64,
    /// Vertical force on the rail (down positive), N.
    pub fz: f64,
    /// Moment about the rail's torsion centre (about +x), N·m.
    pub mx: f64,
}

/// Per-wheel arrays: `[wheelset][side]`.
pub type PerWheel<T> = [[T; 2]; 4];

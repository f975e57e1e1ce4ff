//! Spring, damper, mass and geometry constants of the rail seats, sleepers and ballast bodies.

/// Spring, damper, mass and geometry constants of the supports (one rail seat / one sleeper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Supports {
    /// Fastener vertical stiffness and damping per seat, and their roll equivalents kv·b², cv·b².
    pub(super) kv: f64,
    pub(super) cv: f64,
    pub(super) kv_b2: f64,
    pub(super) cv_b2: f64,
    /// Fastener lateral stiffness and damping.
    pub(super) kh: f64,
    pub(super) ch: f64,
    /// Half lateral distance of the fastener reaction points (b) and their depth below the torsion
    /// centre (a).
    pub(super) foot_b: f64,
    pub(super) foot_a: f64,
    /// Rail centreline half distance d_r, sleeper half height b_s, ballast half distance d_b.
    pub(super) dr: f64,
    pub(super) hs: f64,
    pub(super) db: f64,
    /// Ballast shoulder (lateral, at the sleeper bottom).
    pub(super) ksh: f64,
    pub(super) csh: f64,
    /// Sleeper–ballast vertical.
    pub(super) kb: f64,
    pub(super) cb: f64,
    /// Ballast shear (neighbours and opposite body).
    pub(super) kw: f64,
    pub(super) cw: f64,
    /// Subgrade.
    pub(super) kf: f64,
    pub(super) cf: f64,
    /// Sleeper mass, roll inertia, ballast body mass.
    pub(super) ms: f64,
    pub(super) is: f64,
    pub(super) mb: f64,
}

impl Supports {
    /// Masses of the slot coordinates.
    pub(super) fn slot_mass(&self) -> [f64; 5] {
        [self.ms, self.ms, self.is, self.mb, self.mb]
    }
}

//! The contract every track model meets (STYLE §1, OpenFAST-style): it owns its slice of the state
//! (q, v after the vehicle's coordinates), takes the wheels' loads on the rails as input and gives
//! the rails' motion under the wheels as output. The glue (`system.rs`) sees a track only through
//! this trait.

use super::ballasted::{BallastedTrack, NewmarkParams, RingReceptance};
use super::{PerWheel, RailLoad, RailMotion};

/// A track under the vehicle.
pub trait Track: std::fmt::Debug + Send + Sync {
    /// Number of track coordinates (0 for a rigid track).
    fn n_dof(&self) -> usize;

    /// Motion of the rails under every wheel for the track state (q, v) at time `t`.
    fn rail_motion(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut PerWheel<RailMotion>);

    /// Track accelerations `a` for the state (q, v) under the wheel loads at time `t`.
    fn accelerations(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        loads: &PerWheel<RailLoad>,
        a: &mut [f64],
    );

    /// The static track state in equilibrium with the wheel loads at time `t`; `None` for a track
    /// that does not deflect. Errors when the track cannot carry the loads.
    fn static_solution(
        &self,
        t: f64,
        loads: &PerWheel<RailLoad>,
    ) -> Option<Result<Vec<f64>, String>>;

    /// Highest angular frequency of the track's own modes, rad/s (0 for a rigid track); for the
    /// explicit stability limit.
    fn max_angular_frequency(&self) -> f64;

    /// Modal mass of the rail at a wheel, kg, which lowers the contact frequency; `None` for a
    /// rigid track (infinite mass).
    fn point_modal_mass_kg(&self) -> Option<f64>;

    /// Modal mass of the rail at a wheel in lateral motion, kg, on which the wheel's creep
    /// damping f22/V acts; `None` for a rigid track.
    fn lateral_point_modal_mass_kg(&self) -> Option<f64>;

    /// A boxed copy (runs are cloned to share a prelude).
    fn clone_box(&self) -> Box<dyn Track>;

    /// Set up the implicit (Newmark average acceleration) integration of the track with step
    /// `dt_s` ([`crate::implicit`]); errors when the track has none or cannot be factorised.
    fn set_implicit(&mut self, dt_s: f64) -> Result<(), String>;

    /// One implicit step of the track to `t_next` under the loads `loads` (f_{n+1}): q, v and the
    /// accelerations a at t_n in, at t_{n+1} out. Only after [`Self::set_implicit`].
    fn implicit_step(
        &mut self,
        t_next: f64,
        q: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
        loads: &PerWheel<RailLoad>,
    );

    /// Correct the last [`Self::implicit_step`] (to `t_next`) for a change `dloads` of its loads
    /// (the step is linear in them).
    fn implicit_correct(
        &mut self,
        t_next: f64,
        q: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
        dloads: &PerWheel<RailLoad>,
    );

    /// The step receptance of both rings at the wheel points at `t`
    /// ([`BallastedTrack::step_receptance`]); `None` for a track that does not move or before
    /// [`Self::set_implicit`].
    fn step_receptance(&self, _t: f64) -> Option<[RingReceptance; 2]> {
        None
    }
}

impl Clone for Box<dyn Track> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Rails fixed in space: zero motion, loads ignored.
#[derive(Debug, Clone, Copy, Default)]
pub struct RigidTrack;

impl Track for RigidTrack {
    fn n_dof(&self) -> usize {
        0
    }

    fn rail_motion(&mut self, _t: f64, _q: &[f64], _v: &[f64], out: &mut PerWheel<RailMotion>) {
        *out = [[RailMotion::default(); 2]; 4];
    }

    fn accelerations(
        &mut self,
        _t: f64,
        _q: &[f64],
        _v: &[f64],
        _loads: &PerWheel<RailLoad>,
        _a: &mut [f64],
    ) {
    }

    fn static_solution(
        &self,
        _t: f64,
        _loads: &PerWheel<RailLoad>,
    ) -> Option<Result<Vec<f64>, String>> {
        None
    }

    fn max_angular_frequency(&self) -> f64 {
        0.0
    }

    fn point_modal_mass_kg(&self) -> Option<f64> {
        None
    }

    fn lateral_point_modal_mass_kg(&self) -> Option<f64> {
        None
    }

    fn clone_box(&self) -> Box<dyn Track> {
        Box::new(*self)
    }

    fn set_implicit(&mut self, _dt_s: f64) -> Result<(), String> {
        Ok(())
    }

    fn implicit_step(
        &mut self,
        _t_next: f64,
        _q: &mut [f64],
        _v: &mut [f64],
        _a: &mut [f64],
        _loads: &PerWheel<RailLoad>,
    ) {
    }

    fn implicit_correct(
        &mut self,
        _t_next: f64,
        _q: &mut [f64],
        _v: &mut [f64],
        _a: &mut [f64],
        _dloads: &PerWheel<RailLoad>,
    ) {
    }
}

impl Track for BallastedTrack {
    fn n_dof(&self) -> usize {
        BallastedTrack::n_dof(self)
    }

    fn rail_motion(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut PerWheel<RailMotion>) {
        BallastedTrack::rail_motion(self, t, q, v, out);
    }

    fn accelerations(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        loads: &PerWheel<RailLoad>,
        a: &mut [f64],
    ) {
        BallastedTrack::accelerations(self, t, q, v, loads, a);
    }

    fn static_solution(
        &self,
        t: f64,
        loads: &PerWheel<RailLoad>,
    ) -> Option<Result<Vec<f64>, String>> {
        Some(BallastedTrack::static_solution(self, t, loads))
    }

    fn max_angular_frequency(&self) -> f64 {
        BallastedTrack::max_angular_frequency(self)
    }

    fn point_modal_mass_kg(&self) -> Option<f64> {
        Some(BallastedTrack::point_modal_mass_kg(self))
    }

    fn lateral_point_modal_mass_kg(&self) -> Option<f64> {
        Some(BallastedTrack::lateral_point_modal_mass_kg(self))
    }

    fn clone_box(&self) -> Box<dyn Track> {
        Box::new(self.clone())
    }

    fn set_implicit(&mut self, dt_s: f64) -> Result<(), String> {
        self.set_newmark(dt_s, NewmarkParams::AVERAGE_ACCELERATION)
    }

    fn implicit_step(
        &mut self,
        t_next: f64,
        q: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
        loads: &PerWheel<RailLoad>,
    ) {
        self.newmark_step(t_next, q, v, a, loads);
    }

    fn implicit_correct(
        &mut self,
        t_next: f64,
        q: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
        dloads: &PerWheel<RailLoad>,
    ) {
        self.newmark_correct(t_next, q, v, a, dloads);
    }

    fn step_receptance(&self, t: f64) -> Option<[RingReceptance; 2]> {
        BallastedTrack::step_receptance(self, t)
    }
}

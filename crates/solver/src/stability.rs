//! The explicit stability limit of the coupled system (Zhai's scheme): the largest step the track
//! modes, the wheel–rail contact spring, the creep damping on the rail and the series dampers allow
//! ([`stability_limit`]). Moved out of `system.rs`; the names stay reachable there.

use crate::integrator::zhai_limit;
use crate::model::Model;
use crate::system::CoupledSystem;
use crate::vehicle::wheelset_body;

/// Fraction of each explicit limit that [`stability_limit`] allows (a 20 % margin for the load
/// and the contact position varying along a run).
pub const STABILITY_MARGIN: f64 = 0.8;

/// The terms of the explicit stability limit of a coupled system (see [`stability_limit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityLimit {
    /// Track modes: the largest damped effective frequency λ + √(λ² + ω²) of the track's
    /// blocks, rad/s (0 for a rigid track).
    pub track_omega: f64,
    /// Wheel–rail contact: Hertz normal stiffness at three times the static wheel load on the
    /// wheel and rail point masses in series, rad/s.
    pub contact_omega: f64,
    /// Creep damping: one wheel's lateral creep coefficient f22/V (at the static wheel load, on
    /// the centred wheel) on the rail's lateral point mass and the wheelset's lateral mass, 1/s.
    pub creep_lambda: f64,
    /// Shortest relaxation time of the vehicle's series dampers, s.
    pub damper_tau_s: f64,
    /// The contact is implicit in an implicitly integrated track ([`crate::implicit`]): the
    /// contact and creep terms are those of the explicit vehicle, on the wheelset alone.
    pub implicit_contact: bool,
}

impl StabilityLimit {
    /// The limit of the track's own modes, s (infinite for a rigid track).
    pub fn track_s(&self) -> f64 {
        STABILITY_MARGIN * zhai_limit(self.track_omega, 0.0)
    }

    /// The limit of the Hertz contact spring, s.
    pub fn contact_s(&self) -> f64 {
        STABILITY_MARGIN * self.limit(self.contact_omega, 0.0)
    }

    /// The explicit limit of the scheme for (ω, λ), s.
    fn limit(&self, omega: f64, lambda: f64) -> f64 {
        if self.implicit_contact {
            crate::implicit::implicit_contact_limit(omega, lambda)
        } else {
            zhai_limit(omega, lambda)
        }
    }

    /// The limit of the creep damping on the rail, s.
    pub fn creep_s(&self) -> f64 {
        STABILITY_MARGIN * self.limit(0.0, self.creep_lambda)
    }

    /// The limit of the series dampers (first order, Δt < τ), s.
    pub fn dampers_s(&self) -> f64 {
        STABILITY_MARGIN * self.damper_tau_s
    }

    /// The largest stable time step, s: the smallest of the four.
    pub fn dt_s(&self) -> f64 {
        self.track_s()
            .min(self.contact_s())
            .min(self.creep_s())
            .min(self.dampers_s())
    }

    /// The stability rule of the scheme, in words, for error messages.
    pub fn rule(&self) -> &'static str {
        if self.implicit_contact {
            "the vehicle of `newmark-track` (Zhai's method, the rail side of the contact \
             implicit) needs (ωΔt)²/4 + λΔt < 1 for the Hertz spring and the creep damping on \
             the wheelset"
        } else {
            "Zhai's method needs (ωΔt)²/4 + λΔt < 1 for every mode"
        }
    }

    /// What sets [`Self::dt_s`], in words, for error messages.
    pub fn binding(&self) -> String {
        let dt = self.dt_s();
        if dt == self.creep_s() {
            format!(
                "set by the creep damping f22/V of the wheels on the {}, λ = {:.0} 1/s, which \
                 grows as the speed falls",
                if self.implicit_contact {
                    "wheelset"
                } else {
                    "rail"
                },
                self.creep_lambda
            )
        } else if dt == self.track_s() {
            format!(
                "set by the track's fastest mode, λ + √(λ² + ω²) = {:.0} rad/s",
                self.track_omega
            )
        } else if dt == self.contact_s() {
            format!(
                "set by the Hertz contact spring, ω = {:.0} rad/s",
                self.contact_omega
            )
        } else {
            format!(
                "set by the vehicle's series dampers, τ = {:.3e} s",
                self.damper_tau_s
            )
        }
    }
}

/// The explicit stability limit of Zhai's method for this system (SPEC §3.5, §10): each term by
/// [`zhai_limit`](crate::integrator::zhai_limit) with the margin [`STABILITY_MARGIN`].
///
/// - **Track**: the largest effective frequency of the track's blocks (fastener damping included,
///   see [`Track::max_angular_frequency`](crate::track::Track::max_angular_frequency)).
/// - **Contact**: the Hertz spring dP/dδ = 1.5·P^(1/3)/G at P = 3·P0 on the wheel and the rail
///   point mass in series (vertical, along the tread contact's normal), undamped:
///   ω_c = √(k/m).
/// - **Creep damping**: the lateral creep force F_y = −f22·(ẏ_w − ẏ_r)/V is a damper c = f22/V
///   between the wheelset and the rail under each wheel, on the rail's lateral point mass m_r
///   and the wheelset's lateral mass m_w (shared by two wheels): λ_c = (f22/V)·(1/m_r + 2/m_w),
///   with f22 at the static wheel load P0 on the centred wheel; Δt < 1/λ_c (ω = 0: the rail's
///   lateral stiffness is in the track term, and on the tread the Hertz spring acts across the
///   creep direction). λ_c ∝ 1/V on the light rail: this is what binds below ≈ 250 km/h.
/// - **Series dampers**: first order, Δt < τ_min.
/// - **`newmark-track`** (the track implicit, the contact implicit in the rail): no track term;
///   the contact and creep terms on the wheelset alone ([`crate::implicit::implicit_contact_limit`]).
pub fn stability_limit(sys: &CoupledSystem, model: &Model) -> StabilityLimit {
    let p0 = sys.vehicle.weight_share();
    let g = crate::contact::hertz::hertz_constant(
        model.contact.hertz.coefficient,
        model.contact.hertz.exponent,
        sys.vehicle.r0,
    );
    // Contact stiffness at three times the static load (transient peaks), dP/dδ = 1.5·P^(1/3)/G.
    let k = 1.5 * (3.0 * p0).powf(1.0 / 3.0) / g;
    let ws = &sys.vehicle.bodies[wheelset_body(0)];
    let s0 = sys.vehicle.rolling_circle_half_spacing;
    let f22 = sys.contact.centred_creep_coefficients(p0).f22;
    let implicit = sys.track_implicit;
    let (m, inv_lateral_mass) = if implicit {
        // NOTE (`crate::implicit::contact`): the rail side of the contact is implicit; the
        // wheelset (explicit) bounces and rolls on its two wheels' springs, ω² = 2k/m_w and
        // 2k·s0²/I_x, and carries two wheels' creep dampers, λ = 2·(f22/V)/m_w.
        (0.5 * ws.mass.min(ws.inertia[0] / (s0 * s0)), 2.0 / ws.mass)
    } else {
        let mut m = ws.mass.min(ws.inertia[0] / (s0 * s0));
        if let Some(mr) = sys.track.point_modal_mass_kg() {
            m = 1.0 / (1.0 / m + 1.0 / mr);
        }
        let lateral = sys.track.lateral_point_modal_mass_kg();
        (m, 2.0 / ws.mass + lateral.map_or(0.0, |mr| 1.0 / mr))
    };
    StabilityLimit {
        // NOTE: an implicitly integrated track (`crate::implicit`) has no explicit limit of its
        // own.
        track_omega: if implicit {
            0.0
        } else {
            sys.track.max_angular_frequency()
        },
        contact_omega: (k / m).sqrt(),
        creep_lambda: f22 / sys.speed.max(1e-3) * inv_lateral_mass,
        damper_tau_s: sys.vehicle.min_damper_time_constant(),
        implicit_contact: implicit,
    }
}

//! # xwind-solver
//!
//! Physics of a high-speed railway vehicle running into a steady crosswind, following Xiao et al.
//! (2014), "Study on the safety of operating high-speed railway vehicles subjected to crosswinds",
//! J. Zhejiang Univ-Sci A 15(9):694–710 (equation numbers below are that paper's).
//!
//! No file or terminal I/O happens here. The main call is [`simulate()`].

pub mod error;
pub mod integrator;
pub mod model;
pub mod scenario;

pub use error::InputError;
pub use model::{Model, ModelFile, TrackKind};
pub use scenario::{Options, Scenario};
pub mod outcome;
pub use outcome::{CriterionResult, Outcome, RunStatus, Summary, CRITERIA};
pub mod aero;
pub mod channels;
pub mod contact;
pub mod criteria;
pub mod equilibrium;
pub mod profiles;
mod roots;
pub mod simulate;
pub mod system;
pub mod track;
pub mod vehicle;
pub use aero::SteadyOverturning;
pub use criteria::{CriteriaSet, Criterion, CriterionKind, StopWhen};
pub use simulate::{
    preflight, simulate, simulate_from, simulate_from_until, simulate_until, Prelude,
};

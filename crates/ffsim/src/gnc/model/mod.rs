//! The flight software's own models, shared by guidance, navigation and
//! control (each of which looks down to this level and never sideways):
//!
//! - [`chief`]: the chief as the flight software sees it — its inertial
//!   state, the gravitational parameter and the field it assumes (two-body
//!   or J2), its Hill frame and the SDC model's view of its motion;
//! - [`target`]: what guidance produces and control consumes (ρ_T, ρ̇_T, ρ̈_T,
//!   the target frame and its rates);
//! - [`sdc`]: the state-dependent coefficient model of the coupled orbit and
//!   attitude error dynamics;
//! - [`actuation`]: how the N control inputs act on the body (D, G).
//!
//! Nothing here knows the truth: every constant comes from the flight
//! software's configuration ([`crate::gnc::config`]).

pub mod actuation;
pub mod chief;
pub mod sdc;
pub mod target;

pub use actuation::{ActuationError, ActuationModel};
pub use chief::{ChiefGravity, ChiefState};
pub use sdc::{ChiefMotion, SdcModel, SdcOptions, SdcSystem};
pub use target::{AttitudeState, RelativeState, TargetRates, TargetState};

//! State-dependent coefficient (SDC) models (DESIGN §6.2): the nonlinear
//! error dynamics of one deputy written exactly as
//! `ẋ = A(x) x + d(x, t) + B(x) u`, the form the SDRE controller solves a
//! Riccati equation for at every gain update.
//!
//! - [`orbit`]: relative motion about a Keplerian (elliptic) chief in the Hill
//!   frame, two exact SDC forms and their convex combination;
//! - [`attitude`]: MRP attitude and rate errors relative to a moving target
//!   frame, two forms of the gyroscopic term;
//! - [`model`]: the coupled 12-state model with optional integral states
//!   (orders 12 to 24) and N inputs acting on the body through the
//!   actuation model ([`super::actuation`]);
//! - [`scaling`]: the diagonal non-dimensional scaling applied before the
//!   CARE.

pub mod attitude;
pub mod model;
pub mod orbit;
pub mod scaling;

pub use attitude::{BodyModel, GyroscopicForm};
pub use model::{IntegralRows, IntegralStates, SdcModel, SdcOptions, SdcSystem};
pub use orbit::{ChiefMotion, OrbitForm};

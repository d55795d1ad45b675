//! ffsim: a simulator and design tool for spacecraft formation flying.
//!
//! Layers look down only. The truth side: [`astro`] → [`env`] →
//! [`dynamics`]; the flight software [`gnc`] looks down to `astro` and `env`
//! only (never to the truth); [`sensors`] and [`actuators`] sit between the
//! two (they read or drive the truth and speak the flight software's
//! messages); [`scenario`] describes a run and [`sim`] runs it. [`random`]
//! and [`event_log`] are utilities at the bottom; [`eval`] exposes
//! individual models as a JSON batch interface.

pub mod actuators;
pub mod astro;
pub mod dynamics;
pub mod env;
pub mod eval;
pub mod event_log;
pub mod gnc;
pub mod random;
pub mod scenario;
pub mod sensors;
pub mod sim;

//! Flight software (DESIGN §2, §6): what runs on board. It sees only
//! measurements ([`measurement`]) and produces commands ([`command`]), through
//! one entry point per deputy, [`FlightSoftware::tick`]; its constants are its
//! own configuration ([`config`]).
//!
//! Inside, each layer looks down only: [`model`] (the chief, targets, the SDC
//! model, the actuation model) ← [`guidance`], [`nav`], [`control`] ←
//! [`flight_software`]. `gnc` itself imports nothing from the truth side
//! (`dynamics`, `sensors`, `actuators`, `sim`): only `astro`, `env` models of
//! its own and `riccati` (`tests/layering.rs`).

pub mod command;
pub mod config;
pub mod control;
pub mod flight_software;
pub mod guidance;
pub mod measurement;
pub mod model;
pub mod nav;

pub use command::Command;
pub use config::{FlightSoftwareConfig, ModelConstants};
pub use flight_software::{FlightSoftware, FswError, FswEvent, FswEventKind, FswSetupError};
pub use measurement::{Measurement, MeasurementKind};

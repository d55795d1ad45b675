//! Navigation (DESIGN §6.4): from measurements to the flight software's
//! knowledge of the state. Today [`direct`]: a complete set of noiseless
//! measurements read as they are (the "ideal sensors" case); the SDRE
//! Kalman filter comes with the sensors issue.

pub mod direct;

pub use direct::{Knowledge, NavError};

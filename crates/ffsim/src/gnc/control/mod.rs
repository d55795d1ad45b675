//! Control (DESIGN §6.3): the SDRE controller built on the SDC model of
//! [`crate::gnc::model::sdc`] ([`sdre`]), with its parts: the feed-forward
//! ([`feedforward`]), the linear baselines' model (`lqr`), the
//! controllability margin ([`margin`]), the
//! closed-loop rates of a gain ([`bandwidth`]) and the wall time of the
//! updates ([`timing`]).

pub mod bandwidth;
pub mod feedforward;
mod lqr;
pub mod margin;
pub mod sdre;
pub mod timing;

pub use bandwidth::LoopRates;
pub use sdre::{Design, GainFailure, SdreController, SdreSettings, SdreSetupError, SdreWeights, TickOutcome};

//! Telemetry: what a flight logs and where it goes (CSV, rerun, memory).
//!
//! The flight loop builds one [`StepRecord`] per logged step and hands it to every
//! [`Recorder`]. Recorders never change the flight.

pub mod paths;
mod record;
#[cfg(feature = "rerun")]
mod rerun;
mod rerun_mode;

#[cfg(feature = "rerun")]
pub use self::rerun::{RerunParameters, RerunRecorder, APPLICATION_ID};
pub use record::*;
pub use rerun_mode::*;

//! Telemetry: what a flight logs and where it goes (CSV, rerun, memory).
//!
//! The flight loop builds one [`StepRecord`] per logged step and hands it to every
//! [`Recorder`]. Recorders never change the flight.

mod record;

pub use record::*;

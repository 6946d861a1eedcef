//! The tick: one flight from t = 0 to the end, every part at its declared rate.

mod articulated;
mod batch;
mod craft;
mod fault;
mod flight;
mod schedule;
mod setup;

pub use articulated::{JointControl, JointLimitHits, JointMode, JointReference, AT_LIMIT};
pub use batch::fly_batch;
pub use craft::vehicle_seed;
pub use fault::{Fault, FaultKind};
pub use flight::{
    body_wrench, body_wrench_from, fly, Flight, FlightResult, FlightStats, PairSeparation,
    SetupError, VehicleResult,
};
pub use schedule::{RateError, Rates, Schedule};
pub use setup::{FlightSetup, GroundPolicy, VehicleSetup};

//! Airframes: URDF (plus quadlab's rotor/motor/aero extension or a sidecar) → [`AirframeModel`].

mod error;
mod extension;
mod mass;
mod model;
mod urdf;

pub use error::AirframeError;
pub use extension::{AeroEntry, AirframeExtension, MotorEntry, PropellerEntry, RotorEntry};
pub use mass::{check_inertia, merge, LinkMass, TRIANGLE_SLACK};
pub use model::*;
pub use urdf::{load_airframe, parse_airframe, LoadedAirframe};

//! Airframes: URDF (plus quadlab's rotor/motor/aero extension or a sidecar) → [`AirframeModel`].

mod model;

pub use model::*;

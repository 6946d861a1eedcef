//! Airframes: URDF (plus quadlab's rotor/motor/aero extension or a sidecar) → [`AirframeModel`].

mod attributes;
mod error;
mod extension;
mod mass;
mod model;
mod urdf;
mod xml_guard;

pub use error::AirframeError;
pub use extension::{AeroEntry, AirframeExtension, MotorEntry, PropellerEntry, RotorEntry};
pub use mass::{check_inertia, merge, LinkMass, TRIANGLE_SLACK};
pub use model::*;
pub use urdf::{load_airframe, parse_airframe, LoadedAirframe, MAX_URDF_BYTES};
pub use xml_guard::MAX_XML_DEPTH;

#[cfg(test)]
pub(crate) mod tests {
    /// The paper's airframe from `models/`, for unit tests that need a real airframe.
    pub(crate) fn paper_airframe() -> super::AirframeModel {
        let text = include_str!("../../models/zeghlache_quadrotor.urdf");
        let path = std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/models/zeghlache_quadrotor.urdf"
        ));
        super::parse_airframe(text, path, None)
            .expect("the paper model loads")
            .model
    }
}

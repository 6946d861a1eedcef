//! Airframes: URDF (plus quadlab's rotor/motor/aero extension or a sidecar) → [`AirframeModel`].

mod articulation;
mod attributes;
mod cache;
mod coefficients;
mod collision_mesh;
mod error;
mod extension;
mod link_mass;
mod mass;
mod meshes;
mod model;
mod rotors;
mod tree;
mod urdf;
mod xml_guard;

pub use articulation::{ArticulatedJoint, ArticulatedLink, Articulation, JointKind};
pub use cache::AirframeCache;
pub use collision_mesh::{MeshCollision, HULL_MESH_FORMATS};
pub use error::AirframeError;
pub use extension::{
    AeroEntry, AirframeExtension, InertiaEntry, MassOverride, MotorEntry, PropellerEntry,
    RotorEntry, RotorPoint, Source, Sources,
};
pub use mass::{check_inertia, check_link_inertia, merge, LinkMass, TRIANGLE_SLACK};
pub use meshes::{can_show, PackagePath, SHOWN_MESH_FORMATS};
pub use model::*;
pub use urdf::{
    load_airframe, load_airframe_with, parse_airframe, parse_airframe_with, LoadOptions,
    LoadedAirframe, MAX_URDF_BYTES,
};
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

//! The world of a flight: one rapier pipeline holding the vehicle, passive bodies (payloads),
//! the joints of their attachments (rope, rod, spring, chain, fixed), obstacles and the ground.
//!
//! The scenario layer writes a [`WorldLayout`] (names resolved into indices once); [`World`]
//! is built from it and stepped once per tick. The vehicle is index 0 of the world's vehicles:
//! the single-vehicle flight is the N = 1 case, and with an empty layout the world holds
//! exactly what the paper's flights always had.

mod contact;
mod engine;
mod joints;
mod layout;
mod multibody;
mod multibody_momentum;
mod shape;
mod solver_passes;
mod spec;
mod stats;

pub use contact::{ContactEvent, Entity};
pub use engine::{shape_extent, AttachmentState, BodyState, World, WorldParams};
pub use layout::{Anchor, AttachmentLayout, Link, Release, WorldLayout};
pub use multibody::{JointDrive, JointState, RotorLoad, SystemState};
pub use multibody_momentum::MomentumCorrection;
pub(crate) use shape::mass_properties;
pub use spec::*;
pub use stats::{
    entity_name, AttachmentMetrics, ContactRecord, ObstacleMetrics, WorldMetrics, WorldStats,
};

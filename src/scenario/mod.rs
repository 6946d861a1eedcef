//! Scenarios: the TOML a user writes, validated into typed parameters, built into a flight.

mod build;
mod error;
mod fleet;
mod joints;
mod load;
mod mismatch;
mod schema;
mod toml_error;
mod validate;
mod welded;
mod world_layout;

pub use error::ScenarioError;
pub use fleet::ScenarioVehicle;
pub use joints::{JointModeKind, JointReferenceSpec, JointSpec};
pub use load::{
    describe_toml_error, load_scenario, parse_scenario, parse_scenario_with, Scenario,
    MAX_SCENARIO_BYTES,
};
pub use mismatch::apply as apply_mismatch;
pub use schema::*;

//! Helpers shared by the integration tests.
#![allow(dead_code)]

use quadlab::airframe::{load_airframe, AirframeModel};
use std::path::PathBuf;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The paper's airframe file.
pub fn paper_model_path() -> PathBuf {
    root().join("models/zeghlache_quadrotor.urdf")
}

/// The paper's airframe, loaded.
pub fn paper_airframe() -> AirframeModel {
    load_airframe(&paper_model_path(), None)
        .expect("paper model loads")
        .model
}

/// The paper airframe's URDF text (for tests that write broken variants of it).
pub fn paper_urdf_text() -> String {
    std::fs::read_to_string(paper_model_path()).expect("paper model readable")
}

pub mod campaign;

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

/// Flies a shipped scenario with `overrides` into a temporary directory (no CSV, no rerun) and
/// returns its summary and log.
pub fn fly_scenario(name: &str, overrides: &[&str]) -> quadlab::runner::RunOutput {
    let path = root().join("scenarios").join(name);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scenario = quadlab::scenario::load_scenario(&path, &overrides).expect("scenario loads");
    let dir = tempfile::tempdir().unwrap();
    let opts = quadlab::runner::RunOptions {
        out_dir: dir.path().to_path_buf(),
        csv: false,
        rerun: vec![],
        progress: false,
        seed: None,
    };
    quadlab::runner::run_scenario(&scenario, &opts).expect("flight runs")
}

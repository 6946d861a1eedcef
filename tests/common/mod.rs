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

/// Runs the `quadlab` binary with `args` in `cwd`.
pub fn quadlab(args: &[&str], cwd: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("quadlab runs")
}

/// A finished process's stdout and stderr as text.
pub fn output_text(o: &std::process::Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Flies the scenario file at `path` with `overrides` into `dir` (`summary.json` only: no CSV,
/// no rerun) and returns its summary and log.
pub fn fly_scenario_file_in(
    path: &std::path::Path,
    overrides: &[&str],
    dir: &std::path::Path,
) -> quadlab::runner::RunOutput {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scenario = quadlab::scenario::load_scenario(path, &overrides).expect("scenario loads");
    let opts = quadlab::runner::RunOptions {
        out_dir: dir.to_path_buf(),
        csv: false,
        rerun: vec![],
        progress: false,
        seed: None,
    };
    quadlab::runner::run_scenario(&scenario, &opts).expect("flight runs")
}

/// Flies scenario `text` (its paths absolute: it is written to a temporary directory first)
/// with no CSV and no rerun, and returns its summary and log.
pub fn fly_scenario_text(text: &str) -> quadlab::runner::RunOutput {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    fly_scenario_file_in(&path, &[], dir.path())
}

/// Flies a shipped scenario with `overrides` into a temporary directory (no CSV, no rerun) and
/// returns its summary and log.
pub fn fly_scenario(name: &str, overrides: &[&str]) -> quadlab::runner::RunOutput {
    let dir = tempfile::tempdir().unwrap();
    fly_scenario_file_in(&root().join("scenarios").join(name), overrides, dir.path())
}

/// Equilibrium z offset under a constant unmodelled acceleration `delta` (per unit nominal
/// mass) with switching gain `k`: BSMC holds where k·sign(s) + q·α·e = δ (no offset once
/// k > δ, the sliding-mode robustness condition); fuzzy BSMC, whose switching is linear inside
/// its boundary layer, where K·sig(α·e/Φ) + q·α·e = δ.
pub fn predicted_z_offset(fuzzy: bool, k: f64, delta: f64) -> f64 {
    let (q, alpha, phi, r) = (3.0, 3.0, 0.5, 0.5);
    let sig = |z: f64| {
        if z >= 1.0 {
            1.0
        } else if z >= r / 2.0 {
            (z + 1.0 - r) / (2.0 - r)
        } else {
            z / r
        }
    };
    let switching = |e: f64| {
        if fuzzy {
            k * sig(alpha * e / phi)
        } else if e > 0.0 {
            k
        } else {
            0.0
        }
    };
    if !fuzzy && k >= delta {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..100 {
        let e = 0.5 * (lo + hi);
        if switching(e) + q * alpha * e > delta {
            hi = e
        } else {
            lo = e
        }
    }
    lo
}

pub mod campaign;

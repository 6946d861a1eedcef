//! Property tests of the two entry points a user's files go through, `parse_scenario` and
//! `parse_airframe`: whatever the text, they return (never panic), and a refusal starts with the
//! file's path. The same entry points are fuzzed by `tests/fuzz/`; these run in CI, with case
//! counts kept to a few seconds.

mod common;

use proptest::prelude::*;
use quadlab::airframe::parse_airframe;
use quadlab::scenario::parse_scenario;
use std::path::{Path, PathBuf};

/// Scenarios are parsed as if they sat in `scenarios/`, so the shipped relative model path
/// resolves and validation runs past the airframe load.
fn scenario_path() -> PathBuf {
    common::root().join("scenarios/proptest.toml")
}

fn urdf_path() -> PathBuf {
    common::root().join("models/proptest.urdf")
}

fn shipped_scenario() -> String {
    std::fs::read_to_string(common::root().join("scenarios/paper_step_fuzzy.toml"))
        .expect("shipped scenario")
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 128,
        // Shrinking re-parses the airframe per step; a short budget keeps a failure readable.
        max_shrink_iters: 256,
        ..ProptestConfig::default()
    }
}

/// The message contract of every refusal.
fn starts_with_path(message: &str, path: &Path) -> Result<(), TestCaseError> {
    prop_assert!(
        message.starts_with(&path.display().to_string()),
        "message does not start with the file: {}",
        message
    );
    Ok(())
}

/// Text that looks enough like TOML to get past the first byte: keys, tables, brackets,
/// numbers (including `nan`, `inf`, `1e999`), strings, newlines.
fn toml_like() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("duration_s".to_string()),
        Just("[airframe]".to_string()),
        Just("model = \"../models/zeghlache_quadrotor.urdf\"".to_string()),
        Just("[controller]".to_string()),
        Just("kind = \"pid\"".to_string()),
        Just("[reference]".to_string()),
        Just("kind = \"hover\"".to_string()),
        Just("p_w".to_string()),
        Just("[[fault]]".to_string()),
        Just("=".to_string()),
        Just("\n".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just("{".to_string()),
        Just("}".to_string()),
        Just(",".to_string()),
        Just("\"".to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e999".to_string()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
        "[a-z_.]{1,12}",
    ];
    prop::collection::vec(token, 0..40).prop_map(|t| t.join(" "))
}

/// An edit of a valid text: the byte range `[start, start+len)` (clamped to char boundaries)
/// replaced by `insert`.
fn mutate(text: &str, start: usize, len: usize, insert: &str) -> String {
    let mut a = start % (text.len() + 1);
    while !text.is_char_boundary(a) {
        a -= 1;
    }
    let mut b = (a + len).min(text.len());
    while !text.is_char_boundary(b) {
        b += 1;
    }
    format!("{}{insert}{}", &text[..a], &text[b..])
}

/// Short insertions that matter to TOML and XML.
fn insertion() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just("\"".to_string()),
        Just("=".to_string()),
        Just("\n[".to_string()),
        Just("<".to_string()),
        Just("/>".to_string()),
        Just("nan".to_string()),
        Just("-1e308".to_string()),
        Just("0".to_string()),
        any::<f64>().prop_map(|v| v.to_string()),
        "\\PC{0,8}",
    ]
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn scenario_from_arbitrary_text_never_panics(text in "\\PC{0,200}") {
        if let Err(e) = parse_scenario(&text, &scenario_path(), &[]) {
            starts_with_path(&e.to_string(), &scenario_path())?;
        }
    }

    #[test]
    fn scenario_from_toml_like_text_never_panics(text in toml_like()) {
        if let Err(e) = parse_scenario(&text, &scenario_path(), &[]) {
            starts_with_path(&e.to_string(), &scenario_path())?;
        }
    }

    #[test]
    fn edited_shipped_scenario_loads_or_is_refused_by_name(
        start in any::<usize>(), len in 0usize..16, insert in insertion(),
    ) {
        let text = mutate(&shipped_scenario(), start, len, &insert);
        match parse_scenario(&text, &scenario_path(), &[]) {
            // Whatever loads has passed validation: the numbers the tick divides by are sane.
            Ok(s) => {
                prop_assert!(s.file.duration_s.is_finite() && s.file.duration_s > 0.0);
                prop_assert!(s.rates.physics_hz.is_finite() && s.rates.physics_hz > 0.0);
                prop_assert!(s.airframe.mass_kg.is_finite() && s.airframe.mass_kg > 0.0);
            }
            Err(e) => starts_with_path(&e.to_string(), &scenario_path())?,
        }
    }

    /// A number in range loads, anything else is refused naming the field.
    #[test]
    fn duration_is_accepted_exactly_when_finite_and_positive(v in any::<f64>()) {
        let text = shipped_scenario().replacen("duration_s = 20.0", &format!("duration_s = {v:?}"), 1);
        let result = parse_scenario(&text, &scenario_path(), &[]);
        if v.is_finite() && v > 0.0 {
            prop_assert!(result.is_ok(), "{v}: {}", result.err().map(|e| e.to_string()).unwrap_or_default());
        } else {
            let message = result.err().map(|e| e.to_string()).unwrap_or_default();
            starts_with_path(&message, &scenario_path())?;
            prop_assert!(message.contains("duration_s"), "{}", message);
        }
    }

    /// `--set` arguments of any shape: applied, or refused naming the argument or the file.
    #[test]
    fn arbitrary_overrides_never_panic(key in "[a-z_.0-9]{0,24}", value in "\\PC{0,16}") {
        let assignment = format!("{key}={value}");
        let text = shipped_scenario();
        if let Err(e) = parse_scenario(&text, &scenario_path(), std::slice::from_ref(&assignment)) {
            let message = e.to_string();
            prop_assert!(
                message.starts_with(&scenario_path().display().to_string())
                    || message.starts_with(&format!("--set {assignment}")),
                "{}", message
            );
        }
    }

    /// A loaded scenario written back as TOML loads to the same thing. (TOML integers are i64:
    /// a scenario can hold seeds up to 2^63 − 1; larger ones are given with `--seed`.)
    #[test]
    fn loaded_scenarios_round_trip_through_toml(duration in 0.1f64..100.0, seed in 0..=i64::MAX as u64) {
        let text = format!(
            "seed = {seed}\n{}",
            shipped_scenario()
                .replacen("duration_s = 20.0", &format!("duration_s = {duration:?}"), 1)
                .replacen("seed = 1\n", "", 1)
        );
        let a = parse_scenario(&text, &scenario_path(), &[]).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let written = toml::to_string(&a.file).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let b = parse_scenario(&written, &scenario_path(), &[]).map_err(|e| TestCaseError::fail(format!("{e}\n{written}")))?;
        prop_assert_eq!(a.file, b.file);
    }

    #[test]
    fn urdf_from_arbitrary_text_never_panics(text in "\\PC{0,200}") {
        if let Err(e) = parse_airframe(&text, &urdf_path(), None) {
            starts_with_path(&e.to_string(), &urdf_path())?;
        }
    }

    #[test]
    fn edited_paper_urdf_loads_or_is_refused_by_name(
        start in any::<usize>(), len in 0usize..16, insert in insertion(),
    ) {
        let text = mutate(&common::paper_urdf_text(), start, len, &insert);
        match parse_airframe(&text, &urdf_path(), None) {
            Ok(a) => {
                let m = &a.model;
                prop_assert!(m.mass_kg.is_finite() && m.mass_kg > 0.0);
                prop_assert!(m.inertia_b.iter().all(|v| v.is_finite()));
                prop_assert!(m.rotors.len() >= 3);
            }
            Err(e) => starts_with_path(&e.to_string(), &urdf_path())?,
        }
    }

    /// Any value in any numeric attribute of the paper model: loads or is refused by name.
    #[test]
    fn any_number_in_any_urdf_attribute(which in 0usize..64, v in any::<f64>()) {
        let text = common::paper_urdf_text();
        let numbers: Vec<(usize, usize)> = attribute_values(&text);
        let (a, b) = numbers[which % numbers.len()];
        let text = format!("{}{v:?}{}", &text[..a], &text[b..]);
        match parse_airframe(&text, &urdf_path(), None) {
            Ok(a) => prop_assert!(a.model.mass_kg.is_finite() && a.model.mass_kg > 0.0),
            Err(e) => starts_with_path(&e.to_string(), &urdf_path())?,
        }
    }
}

/// Byte ranges of the attribute values of the paper model that hold a single number.
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(q) = text[i..].find("=\"") {
        let a = i + q + 2;
        let Some(len) = text[a..].find('"') else {
            break;
        };
        let b = a + len;
        if text[a..b].parse::<f64>().is_ok() {
            out.push((a, b));
        }
        i = b;
    }
    assert!(out.len() > 20, "the paper model has many numbers");
    out
}

//! Scenario text → `parse_scenario` (TOML, overrides-free validation, airframe load). Any input
//! must either load or be refused with a message that starts with the scenario's path; a panic,
//! a hang or a stack overflow is a bug.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Placed in scenarios/ so that the shipped `model = "../models/…"` resolves and the fuzzer
    // reaches the validation past the airframe load.
    let path = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fuzz.toml"
    ));
    if let Err(e) = quadlab::scenario::parse_scenario(text, &path, &[]) {
        let message = e.to_string();
        assert!(
            message.starts_with(&path.display().to_string()),
            "message does not name the file: {message}"
        );
    }
});

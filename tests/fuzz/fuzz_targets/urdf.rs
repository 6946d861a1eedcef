//! URDF text → `parse_airframe`. Any input must either load or be refused with a message that
//! starts with the file's path; a panic, a hang or a stack overflow is a bug.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Beside the shipped model, so relative mesh paths resolve against a real folder.
    let path = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/fuzz.urdf"
    ));
    if let Err(e) = quadlab::airframe::parse_airframe(text, &path, None) {
        let message = e.to_string();
        assert!(
            message.starts_with(&path.display().to_string()),
            "message does not name the file: {message}"
        );
    }
});

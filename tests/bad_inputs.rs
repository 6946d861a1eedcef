//! `quadlab check` refuses every malformed file clearly: exit code 2, a message that starts with
//! the file and names the line or the field, and never a panic, a hang or a stack overflow.
//!
//! The committed corpus is `tests/bad_inputs/` with its manifest `EXPECTED.toml`; the inputs
//! that are bad by their size (50 MB files, 100 000 nested elements) are generated here.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

/// How one `quadlab check` ended.
struct Checked {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    took: Duration,
}

/// Runs `quadlab check FILE` in `dir`, with `file` relative to it as a user would type it.
fn check(dir: &Path, file: &str) -> Checked {
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .arg("check")
        .arg(file)
        .current_dir(dir)
        .output()
        .expect("quadlab runs");
    Checked {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        took: started.elapsed(),
    }
}

/// The common expectations of a refused file: exit 2 (not a signal, not 101 from a panic), the
/// file named first, every needle present, nothing reported as ok.
fn assert_refused(c: &Checked, file: &str, needles: &[&str]) {
    let context = format!("{file}: stderr:\n{}\nstdout:\n{}", c.stderr, c.stdout);
    assert_eq!(c.code, Some(2), "{context}");
    assert!(!c.stderr.contains("panicked"), "{context}");
    assert!(
        c.stderr.starts_with(&format!("error: {file}")),
        "message must start with the file: {context}"
    );
    for n in needles {
        assert!(c.stderr.contains(n), "lacks {n:?}: {context}");
    }
    assert!(!c.stdout.contains("ok "), "{context}");
}

/// Corpus files relative to the corpus folder: `*.toml` (but the manifest) and `urdf/*.urdf`.
fn corpus_files() -> Vec<String> {
    let mut files = Vec::new();
    for (sub, ext) in [("", "toml"), ("urdf", "urdf")] {
        let dir = corpus_dir().join(sub);
        for entry in std::fs::read_dir(&dir).expect("corpus folder") {
            let path = entry.expect("entry").path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if path.extension().is_some_and(|e| e == ext) && name != "EXPECTED.toml" {
                files.push(if sub.is_empty() {
                    name
                } else {
                    format!("{sub}/{name}")
                });
            }
        }
    }
    files.sort();
    files
}

#[test]
fn every_corpus_file_is_refused_as_its_manifest_says() {
    let manifest: toml::Table = toml::from_str(
        &std::fs::read_to_string(corpus_dir().join("EXPECTED.toml")).expect("manifest"),
    )
    .expect("manifest parses");
    let files = corpus_files();
    let listed: Vec<&String> = manifest.keys().collect();
    for f in &files {
        assert!(manifest.contains_key(f), "{f} is not in EXPECTED.toml");
    }
    for f in &listed {
        assert!(
            files.contains(f),
            "EXPECTED.toml lists {f}, which is not in the corpus"
        );
    }
    assert!(files.len() >= 30, "the corpus must hold at least 30 files");
    for file in &files {
        let case = manifest[file].as_table().expect("a table per file");
        let exit = case["exit"].as_integer().expect("exit");
        assert_eq!(exit, 2, "{file}: every corpus file is bad input");
        let needles: Vec<&str> = case["contains"]
            .as_array()
            .expect("contains")
            .iter()
            .map(|v| v.as_str().expect("string"))
            .collect();
        let c = check(&corpus_dir(), file);
        assert_refused(&c, file, &needles);
    }
}

/// A valid scenario over the paper airframe, for the generated cases to spoil.
fn valid_scenario(model: &str) -> String {
    format!(
        "duration_s = 5.0\n[airframe]\nmodel = \"{model}\"\n[controller]\nkind = \"pid\"\n\
         [reference]\nkind = \"hover\"\np_w = [0.0, 0.0, 1.0]\n"
    )
}

fn paper_urdf() -> String {
    std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/zeghlache_quadrotor.urdf"),
    )
    .expect("paper model")
}

/// Generated inputs must be refused quickly too: nothing is parsed that need not be.
const QUICK: Duration = Duration::from_secs(20);

#[test]
fn a_50_mb_scenario_is_refused_before_it_is_parsed() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = valid_scenario("nowhere.urdf");
    text.push_str(&format!("description = \"{}\"\n", "x".repeat(50 << 20)));
    std::fs::write(dir.path().join("huge.toml"), text).unwrap();
    let c = check(dir.path(), "huge.toml");
    assert_refused(&c, "huge.toml", &["file:", "larger than"]);
    assert!(c.took < QUICK, "took {:?}", c.took);
}

#[test]
fn a_50_mb_urdf_is_refused_before_it_is_parsed() {
    let dir = tempfile::tempdir().unwrap();
    let padding = format!("<!-- {} -->", "x".repeat(50 << 20));
    let text = paper_urdf().replacen("<robot ", &format!("{padding}\n<robot "), 1);
    std::fs::write(dir.path().join("huge.urdf"), text).unwrap();
    std::fs::write(dir.path().join("s.toml"), valid_scenario("huge.urdf")).unwrap();
    let c = check(dir.path(), "huge.urdf");
    assert_refused(&c, "huge.urdf", &["file:", "larger than"]);
    assert!(c.took < QUICK, "took {:?}", c.took);
    // Through a scenario, both files are named.
    let c = check(dir.path(), "s.toml");
    assert_refused(&c, "s.toml", &["airframe: huge.urdf", "larger than"]);
}

#[test]
fn a_urdf_nested_100k_deep_is_refused_without_overflowing_the_stack() {
    let dir = tempfile::tempdir().unwrap();
    let n = 100_000;
    // Inside a link, where urdf-rs would descend, and right under the root.
    let inner = format!("{}{}", "<a>".repeat(n), "</a>".repeat(n));
    let text = paper_urdf().replacen(
        "<link name=\"rotor_1\">",
        &format!("<link name=\"rotor_1\">\n{inner}"),
        1,
    );
    std::fs::write(dir.path().join("deep.urdf"), text).unwrap();
    let c = check(dir.path(), "deep.urdf");
    assert_refused(&c, "deep.urdf", &["nested more than 64 deep"]);
    assert!(c.took < QUICK, "took {:?}", c.took);
    std::fs::write(
        dir.path().join("deep_root.urdf"),
        format!("<robot name=\"r\">\n{inner}</robot>"),
    )
    .unwrap();
    let c = check(dir.path(), "deep_root.urdf");
    assert_refused(&c, "deep_root.urdf", &["deep_root.urdf:2:", "nested"]);
}

#[test]
fn a_scenario_nested_100k_deep_is_refused_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let n = 100_000;
    for (name, open, close) in [("arrays.toml", "[", "]"), ("tables.toml", "{a=", "}")] {
        let text = format!(
            "{}x = {}{}\n",
            valid_scenario("nowhere.urdf"),
            open.repeat(n),
            close.repeat(n)
        );
        std::fs::write(dir.path().join(name), text).unwrap();
        let c = check(dir.path(), name);
        assert_refused(&c, name, &["line 9", "recurs"]);
        assert!(c.took < QUICK, "took {:?}", c.took);
    }
}

#[test]
fn a_good_file_before_a_bad_one_does_not_hide_it() {
    let scenario =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_step_fuzzy.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .arg("check")
        .arg(&scenario)
        .arg("urdf/zero_arm.urdf")
        .current_dir(corpus_dir())
        .output()
        .expect("quadlab runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("ok "));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: urdf/zero_arm.urdf"));
}

#[test]
fn the_shipped_airframe_checks_alone() {
    let out = Command::new(env!("CARGO_BIN_EXE_quadlab"))
        .args(["check", "models/zeghlache_quadrotor.urdf"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("quadlab runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("ok       models/"));
}

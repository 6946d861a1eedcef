//! A small, fast campaign for the campaign tests: 3 s flights of the paper step with every
//! kind of distribution, including a controller choice.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Writes the test campaign into `dir` and returns its path.
pub fn write_small_campaign(dir: &Path, flights: u64) -> PathBuf {
    let base = super::root().join("scenarios/paper_step_fuzzy.toml");
    let text = format!(
        r#"
name = "small"
base = "{base}"
flights = {flights}
seed = 99
on_invalid = "redraw"

[set]
duration_s = 3.0
"rates.log_hz" = 100.0
wind = [{{ kind = "gust", start_s = 0.5, duration_s = 1.0, peak_w = [0.0, 0.0, 0.0] }}]

[[sample]]
key = "mismatch.mass"
dist = "uniform"
low = 0.8
high = 1.2

[[sample]]
key = "mismatch.inertia"
dist = "normal"
mean = 1.0
std = 0.15
low = 0.7
high = 1.3
dim = 3

[[sample]]
key = "mismatch.com_offset_m"
dist = "ball"
radius = 0.01

[[sample]]
key = "wind.0.peak_w"
dist = "horizontal_vector"
magnitude_low = 0.0
magnitude_high = 3.0

[[sample]]
key = "controller.kind"
dist = "choice"
values = ["fuzzy_bsmc", "bsmc", "pid"]

[criteria]
max_tilt_rad = 0.6108652382
max_rms_error_m = 0.7
"#,
        base = base.display()
    );
    let path = dir.join("small.toml");
    std::fs::write(&path, text).expect("write test campaign");
    path
}

/// The lines of a results file, sorted by flight index.
pub fn sorted_lines(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).expect("results readable");
    let mut lines: Vec<(u64, String)> = text
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("a JSON line");
            (v["index"].as_u64().expect("an index"), l.to_string())
        })
        .collect();
    lines.sort();
    lines.into_iter().map(|(_, l)| l).collect()
}

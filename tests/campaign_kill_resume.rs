//! A campaign killed with SIGKILL mid-way loses nothing it finished, and `--resume` completes
//! it to exactly the results of an uninterrupted run.

mod common;

use common::campaign::{sorted_lines, write_small_campaign};
use quadlab::campaign::RESULTS_FILE;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const FLIGHTS: u64 = 60;

fn lines_in(path: &std::path::Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |t| t.matches('\n').count())
}

#[test]
fn sigkill_then_resume_equals_an_uninterrupted_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let campaign = write_small_campaign(dir.path(), FLIGHTS);
    let c = campaign.to_str().expect("utf-8 path");
    let bin = env!("CARGO_BIN_EXE_quadlab");
    let killed = dir.path().join("killed");
    let k = killed.to_str().expect("utf-8 path");
    let results = killed.join(RESULTS_FILE);

    let mut child = Command::new(bin)
        .args(["campaign", c, "--jobs", "2", "--out", k, "--no-progress"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("campaign starts");
    let started = Instant::now();
    while lines_in(&results) < 5 {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no results after 2 minutes"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().expect("SIGKILL"); // Child::kill is SIGKILL on Unix
    let status = child.wait().expect("reaped");
    assert!(
        !status.success(),
        "the campaign finished before it was killed"
    );
    let at_kill = sorted_lines(&results).len();
    assert!(
        (5..FLIGHTS as usize).contains(&at_kill),
        "{at_kill} flights at the kill: not mid-way"
    );

    let resumed = Command::new(bin)
        .args([
            "campaign",
            c,
            "--jobs",
            "2",
            "--out",
            k,
            "--resume",
            "--no-progress",
        ])
        .output()
        .expect("resume runs");
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let stdout = String::from_utf8_lossy(&resumed.stdout);
    assert!(
        stdout.contains(&format!("{at_kill} resumed")),
        "resume did not skip the {at_kill} finished flights: {stdout}"
    );

    let whole = dir.path().join("whole");
    let w = whole.to_str().expect("utf-8 path");
    let ok = Command::new(bin)
        .args(["campaign", c, "--jobs", "2", "--out", w, "--no-progress"])
        .output()
        .expect("uninterrupted run");
    assert!(ok.status.success());
    let (a, b) = (
        sorted_lines(&results),
        sorted_lines(&whole.join(RESULTS_FILE)),
    );
    assert_eq!(a.len(), FLIGHTS as usize);
    assert_eq!(a, b, "killed + resumed differs from uninterrupted");
    println!("killed after {at_kill} of {FLIGHTS} flights; resumed to identical results");
}

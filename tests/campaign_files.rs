//! Shipped campaign files load, the three standard ones agree on everything but the
//! controller, and bad campaign input exits 2 naming the file and the key.

mod common;

use quadlab::campaign::{load_campaign, CampaignFile};
use std::process::Command;

fn campaigns_dir() -> std::path::PathBuf {
    common::root().join("scenarios/campaigns")
}

#[test]
fn every_shipped_campaign_loads() {
    let mut n = 0;
    for entry in std::fs::read_dir(campaigns_dir()).expect("campaigns dir") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            load_campaign(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 4, "{n} campaigns");
}

#[test]
fn the_standard_campaigns_differ_only_in_the_controller() {
    let strip = |c: &str| -> CampaignFile {
        let path = campaigns_dir().join(format!("standard_mismatch_{c}.toml"));
        let mut f = load_campaign(&path).expect("loads").file;
        f.name = None;
        f.description.clear();
        let kind = f
            .set
            .remove("controller.kind")
            .expect("controller.kind is set");
        assert!(
            kind.as_str().is_some_and(|k| k.starts_with(c)),
            "{c}: {kind}"
        );
        f
    };
    let fuzzy = strip("fuzzy");
    assert_eq!(fuzzy.flights, 1000);
    assert_eq!(strip("bsmc"), fuzzy);
    assert_eq!(strip("pid"), fuzzy);
}

#[test]
fn bad_campaign_input_exits_2_and_names_file_and_key() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = common::root().join("scenarios/paper_step_fuzzy.toml");
    let cases = [
        (
            "[[sample]]\nkey = \"mismatch.mas\"\ndist = \"uniform\"\nlow = 0.9\nhigh = 1.1\n",
            "mas",
        ),
        (
            "[[sample]]\nkey = \"mismatch.mass\"\ndist = \"uniform\"\nlow = 1.1\nhigh = 0.9\n",
            "sample[0].high",
        ),
        (
            "[[sample]]\nkey = \"mismatch.mass\"\ndist = \"uniform\"\nlow = -1.0\nhigh = -0.5\n",
            "mismatch.mass",
        ),
        ("[criteria]\nmax_tilt = 0.5\n", "max_tilt_rad"),
    ];
    for (i, (tail, expect)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{i}.toml"));
        let text = format!("base = \"{}\"\nflights = 3\n{tail}", base.display());
        std::fs::write(&path, text).expect("write");
        let out = Command::new(env!("CARGO_BIN_EXE_quadlab"))
            .args(["campaign", path.to_str().expect("utf-8"), "--out"])
            .arg(dir.path().join(format!("out{i}")))
            .output()
            .expect("quadlab runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "case {i}: {err}");
        assert!(
            err.contains(&format!("bad{i}.toml")),
            "case {i} names no file: {err}"
        );
        assert!(err.contains(expect), "case {i} names no `{expect}`: {err}");
    }
}

/// A campaign loads its airframe once (`AirframeCache`): every flight flies the URDF as it was
/// when the campaign was loaded, even if the file is edited while the campaign runs; a campaign
/// loaded after the edit flies the new one.
#[test]
fn a_campaign_flies_the_airframe_it_was_loaded_with() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = dir.path().join("quad.urdf");
    let original = std::fs::read_to_string(root.join("models/zeghlache_quadrotor.urdf")).unwrap();
    std::fs::write(&urdf, &original).unwrap();
    let base = std::fs::read_to_string(root.join("scenarios/paper_step_fuzzy.toml"))
        .unwrap()
        .replace("../models/zeghlache_quadrotor.urdf", "quad.urdf");
    std::fs::write(dir.path().join("base.toml"), base).unwrap();
    let campaign_path = dir.path().join("campaign.toml");
    std::fs::write(
        &campaign_path,
        r#"base = "base.toml"
flights = 2
seed = 3
[set]
duration_s = 0.5
"rates.log_hz" = 100.0
[[sample]]
key = "mismatch.mass"
dist = "uniform"
low = 0.9
high = 1.1
"#,
    )
    .unwrap();
    let campaign = load_campaign(&campaign_path).expect("campaign loads");
    let before = campaign.fly(1).expect("flies");
    // The body twice as heavy: a different flight if it were read again.
    assert_eq!(original.matches(r#"<mass value="0.486"/>"#).count(), 1);
    std::fs::write(
        &urdf,
        original.replace(r#"<mass value="0.486"/>"#, r#"<mass value="0.972"/>"#),
    )
    .unwrap();
    let after_edit = campaign.fly(1).expect("flies");
    assert_eq!(
        serde_json::to_string(&before).unwrap(),
        serde_json::to_string(&after_edit).unwrap()
    );
    let reloaded = load_campaign(&campaign_path).expect("campaign loads");
    let heavier = reloaded.fly(1).expect("flies");
    assert_ne!(
        serde_json::to_string(&before.metrics).unwrap(),
        serde_json::to_string(&heavier.metrics).unwrap()
    );
}

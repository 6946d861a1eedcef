//! A recording made by `RerunRecorder`, read back with rerun's own Python reader, holds every
//! entity, one row per logged step on `sim_time`, and the values that were recorded.
//!
//! Needs python3 with venv and (first run) PyPI: `tests/rerun/setup_venv.sh` installs
//! rerun-sdk 0.36.3 into `<target>/rerun-venv`. CI runs this test; set `QUADLAB_SKIP_PYTHON=1`
//! to skip it where Python is unavailable (it then says so loudly).
//!
//! Flights: a recording made by `quadlab run` itself (checked against the run's own
//! `timeseries.csv`), a synthetic flight that exercises every collision-shape kind and the
//! ground, a third-party mesh, an articulated airframe, and a three-vehicle fleet (each
//! vehicle's entities and series under its own paths, checked against its own CSV, and a tab
//! of plots per vehicle in the blueprint).
#![cfg(feature = "rerun")]

#[path = "rerun/synthetic_flight.rs"]
mod synthetic_flight;

use quadlab::outcome::Outcome;
use quadlab::telemetry::{
    paths, FlightInfo, Recorder, RerunMode, RerunParameters, RerunRecorder, StepRecord,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const LOG_RATE_HZ: f64 = 50.0;
const DURATION_S: f64 = 4.0;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The CSV the Python side compares against: `t` plus the columns of the future
/// `timeseries.csv`, printed with Rust's shortest round-trip formatting.
fn write_csv(path: &Path, records: &[StepRecord]) {
    let mut s = String::from("t,x,y,z,phi,theta,psi,u1,u2,u3,u4,omega1,omega2,omega3,omega4\n");
    for r in records {
        let mut row = vec![
            r.t, r.p_w.x, r.p_w.y, r.p_w.z, r.euler.x, r.euler.y, r.euler.z,
        ];
        row.extend(r.command.u);
        row.extend(r.rotor_speeds.iter().copied());
        let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        writeln!(s, "{}", cells.join(",")).unwrap();
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn python_reader_sees_every_series_with_the_recorded_values() {
    if skip_python() {
        return;
    }
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let dir = tmp.join("rerun_readback");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let rrd = dir.join("recording.rrd");
    let csv = dir.join("timeseries.csv");

    let airframe = synthetic_flight::airframe();
    let reference_path: Vec<_> = synthetic_flight::times(10.0, DURATION_S)
        .into_iter()
        .map(synthetic_flight::reference_position)
        .collect();
    let records: Vec<StepRecord> = synthetic_flight::times(LOG_RATE_HZ, DURATION_S)
        .into_iter()
        .map(synthetic_flight::record)
        .collect();

    let mut rec = RerunRecorder::new(&[RerunMode::Save(rrd.clone())]).unwrap();
    assert_eq!(rec.live_modes(), [RerunMode::Save(rrd.clone())]);
    rec.begin(&FlightInfo {
        name: "synthetic readback",
        airframe: &airframe,
        physics_rate_hz: 1000.0,
        log_rate_hz: LOG_RATE_HZ,
        duration_s: DURATION_S,
        reference_path: &reference_path,
        ground: true,
        vehicles: &[],
        attachments: false,
    })
    .unwrap();
    rec.event(1.0, "synthetic event at t = 1 s").unwrap();
    for r in &records {
        rec.record(r).unwrap();
    }
    rec.finish(&Outcome::Completed).unwrap();
    write_csv(&csv, &records);

    let venv = python_venv();

    let mut entities = paths::scalar_series();
    entities.extend(
        [
            paths::QUAD,
            paths::QUAD_BOXES,
            paths::QUAD_CYLINDERS,
            paths::QUAD_SPHERES,
            paths::QUAD_CAPSULES,
            paths::TRAIL_HEAD,
            paths::REFERENCE_PATH,
            paths::REFERENCE_POINT,
            paths::GROUND,
            paths::GROUND_GRID,
            paths::WIND_ARROW,
            paths::EVENTS,
        ]
        .map(String::from),
    );
    entities.push(paths::trail_level(0));
    for i in 1..=airframe.rotors.len() {
        entities.extend([paths::rotor_disc(i), paths::rotor_thrust(i)]);
    }

    read_back(&venv, &rrd, &csv, LOG_RATE_HZ, DURATION_S, &entities);
}

fn skip_python() -> bool {
    if std::env::var("QUADLAB_SKIP_PYTHON").as_deref() == Ok("1") {
        eprintln!(
            "\n!!!!!!!!!! SKIPPED rerun Python readback: QUADLAB_SKIP_PYTHON=1 !!!!!!!!!!\n\
             !!!!!!!!!! the .rrd was NOT checked                              !!!!!!!!!!\n"
        );
        return true;
    }
    false
}

/// The venv with rerun-sdk (made once in the target dir; CARGO_TARGET_TMPDIR is <target>/tmp).
fn python_venv() -> String {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).parent().unwrap();
    let setup = Command::new("bash")
        .arg(repo().join("tests/rerun/setup_venv.sh"))
        .env("CARGO_TARGET_DIR", target)
        .output()
        .expect("cannot run bash");
    assert!(
        setup.status.success(),
        "setup_venv.sh failed:\n{}",
        String::from_utf8_lossy(&setup.stderr)
    );
    String::from_utf8_lossy(&setup.stdout).trim().to_owned()
}

/// `quadlab run SCENARIO --out DIR --rerun save --no-progress`, with `--set` of each of `sets`
/// (`key=value`).
fn run_saving(scenario: &Path, dir: &Path, sets: &[String]) -> std::process::Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_quadlab"));
    cmd.arg("run").arg(scenario).arg("--out").arg(dir);
    cmd.args(["--rerun", "save", "--no-progress"]);
    for set in sets {
        cmd.args(["--set", set]);
    }
    cmd.output().expect("cannot run quadlab")
}

/// `scenario` flown for `duration` s logged at `rate` Hz (and `sets`), saved to a fresh
/// `<target tmp>/<dir>`, which it returns. Cut short of its scenario's duration, a flight
/// completes (exit 0) or misses the scenario's criteria (exit 3), both with all their files.
fn fly_short(scenario: &str, dir: &str, rate: f64, duration: f64, sets: &[&str]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(dir);
    let _ = std::fs::remove_dir_all(&dir);
    let mut all = vec![
        format!("duration_s={duration}"),
        format!("rates.log_hz={rate}"),
    ];
    all.extend(sets.iter().map(|s| s.to_string()));
    let o = run_saving(&repo().join("scenarios").join(scenario), &dir, &all);
    assert!(
        matches!(o.status.code(), Some(0 | 3)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    dir
}

fn read_back(venv: &str, rrd: &Path, csv: &Path, rate: f64, duration: f64, entities: &[String]) {
    read_back_with(venv, rrd, csv, rate, duration, entities, &[]);
}

/// [`read_back_with`] on the `recording.rrd` and `timeseries.csv` a run wrote into `dir`.
fn read_back_run(dir: &Path, rate: f64, duration: f64, entities: &[String], checks: &[String]) {
    read_back_with(
        &python_venv(),
        &dir.join("recording.rrd"),
        &dir.join("timeseries.csv"),
        rate,
        duration,
        entities,
        checks,
    );
}

/// [`read_back`] with more of read_back.py's checks (`--moving`, `--sliding`, `--bodies`).
fn read_back_with(
    venv: &str,
    rrd: &Path,
    csv: &Path,
    rate: f64,
    duration: f64,
    entities: &[String],
    checks: &[String],
) {
    let out = Command::new(Path::new(venv).join("bin/python"))
        .arg(repo().join("tests/rerun/read_back.py"))
        .arg(rrd)
        .arg(csv)
        .args(["--log-rate", &rate.to_string()])
        .args(["--duration", &duration.to_string()])
        .args(["--paths", &entities.join(",")])
        .args(checks)
        .output()
        .expect("cannot run the venv's python");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}");
    eprintln!("{stderr}");
    assert!(
        out.status.success(),
        "read_back.py failed:\n{stdout}\n{stderr}"
    );
}

#[test]
fn a_quadlab_run_recording_reads_back_and_matches_its_csv() {
    if skip_python() {
        return;
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rerun_readback_run");
    let _ = std::fs::remove_dir_all(&dir);
    let (rate, duration) = (100.0, 3.0);
    let o = run_saving(
        &repo().join("scenarios/gust_hover_fuzzy.toml"),
        &dir,
        &[
            format!("duration_s={duration}"),
            format!("rates.log_hz={rate}"),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut entities = paths::scalar_series();
    entities.extend(
        [
            paths::QUAD,
            paths::QUAD_BOXES,
            paths::QUAD_CYLINDERS,
            paths::TRAIL_HEAD,
            paths::REFERENCE_PATH,
            paths::WIND_ARROW,
            paths::EVENTS,
        ]
        .map(String::from),
    );
    for i in 1..=4 {
        entities.extend([paths::rotor_disc(i), paths::rotor_thrust(i)]);
    }
    // A flight without cables or joints gets no tab to plot them in; its trail and thrust
    // arrows are drawn from its positions and thrusts as the recorder's parameters say.
    let drawn = RerunParameters::default();
    // 301 records go to the file in one batch: one chunk per moving entity.
    let mut batched = paths::scalar_series();
    batched.extend([paths::QUAD, paths::TRAIL_HEAD].map(String::from));
    let checks = [
        "--views=x vs x_ref,rotor speeds,wind".to_string(),
        "--no-views=swing,tension,joints".to_string(),
        format!("--trail-segment={}", drawn.trail_segment_len),
        format!("--thrust-scale={}", drawn.thrust_scale_m_per_n),
        format!("--chunks=1:{}", batched.join(",")),
    ];
    read_back_run(&dir, rate, duration, &entities, &checks);
}

/// A third-party airframe whose visual mesh exists: the recording draws the mesh (rerun's
/// `Asset3D` under the body transform) instead of the primitive stand-ins.
#[test]
fn a_third_party_airframe_records_its_visual_mesh_as_an_asset() {
    if skip_python() {
        return;
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rerun_readback_mesh");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let models = repo().join("models/third_party/bullet3_quadrotor");
    let scenario = dir.join("bullet_hover.toml");
    std::fs::write(
        &scenario,
        format!(
            "duration_s = 1.0\n[airframe]\nmodel = {:?}\nsidecar = {:?}\n[motors]\nkind = \"ideal\"\n[controller]\nkind = \"fuzzy_bsmc\"\n[reference]\nkind = \"hover\"\np_w = [0.0, 0.0, 1.0]\n[initial]\nposition = [0.0, 0.0, 1.0]\n[rates]\nlog_hz = 100.0\n",
            models.join("quadrotor.urdf").display().to_string(),
            models.join("quadrotor.sidecar.toml").display().to_string(),
        ),
    )
    .unwrap();
    let out = dir.join("run");
    let o = run_saving(&scenario, &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut entities = paths::scalar_series();
    entities.extend([paths::quad_mesh(1), paths::QUAD.to_string()]);
    read_back_run(&out, 100.0, 1.0, &entities, &[]);
}

/// An articulated airframe draws each moving link on its own entity below the vehicle, moved
/// by a transform of its own: a short `arm_reach_fuzzy` (the arm starts reaching at 2 s)
/// holds both arm links' shapes (the gripper with the forearm) and a transform per logged
/// step for each that turns as the arm reaches (0.749 and 0.264 rad at 3 s).
#[test]
fn an_articulated_airframe_records_every_link_with_its_own_transform() {
    if skip_python() {
        return;
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rerun_readback_arm");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run");
    let o = run_saving(
        &repo().join("scenarios/arm_reach_fuzzy.toml"),
        &out,
        &[
            "duration_s=3.0".to_string(),
            "joint.0.sensor={ position = { noise_std = 0.001 } }".to_string(),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut entities = paths::scalar_series();
    // The shoulder's encoder (set above) is plotted beside its truth, one row per record.
    entities.extend([
        paths::QUAD.to_string(),
        paths::joint("shoulder"),
        paths::joint_sensed("shoulder"),
    ]);
    for link in ["arm_upper", "arm_fore"] {
        entities.push(paths::quad_link(link));
        entities.push(format!("{}/body/cylinders", paths::quad_link(link)));
    }
    // The gripper is fixed to the forearm: it is drawn with it.
    entities.push(format!("{}/body/spheres", paths::quad_link("arm_fore")));
    let links = [paths::quad_link("arm_upper"), paths::quad_link("arm_fore")];
    read_back_run(
        &out,
        100.0,
        3.0,
        &entities,
        &[
            "--moving".to_string(),
            links.join(","),
            "--views=joints".to_string(),
            "--no-views=swing,tension".to_string(),
        ],
    );
}

/// A moving obstacle (`platform_landing_fuzzy`'s platform, swaying on a sine) is drawn where it
/// is at every logged step: only a static obstacle has its pose logged once, since a static
/// pose would hide every pose logged over time (the platform stood still in the viewer until
/// 2026-12-25).
#[test]
fn a_moving_obstacle_is_drawn_where_it_is_at_every_step() {
    if skip_python() {
        return;
    }
    let (rate, duration) = (100.0, 3.0);
    // Three seconds into the approach the vehicle has not landed.
    let dir = fly_short(
        "platform_landing_fuzzy.toml",
        "rerun_readback_platform",
        rate,
        duration,
        &[],
    );
    let platform = paths::obstacle("platform");
    let mut entities = paths::scalar_series();
    entities.extend([paths::QUAD.to_string(), platform.clone()]);
    read_back_run(
        &dir,
        rate,
        duration,
        &entities,
        &["--sliding".to_string(), platform],
    );
}

/// A payload on a cable, dropped at 4 s (`[[release]]`): the payload is drawn where
/// `bodies.csv` has it at every step, the cable's line, swing and tension are recorded while it
/// holds, and its line is cleared once, when it lets go. Logged at 1 kHz for 4.2 s, its 4201
/// records go to the file in two equal batches: two chunks per moving entity.
#[test]
fn a_dropped_payload_s_cable_is_drawn_until_it_lets_go() {
    if skip_python() {
        return;
    }
    let (rate, duration) = (1000.0, 4.2);
    let dir = fly_short(
        "payload_hover_fuzzy.toml",
        "rerun_readback_drop",
        rate,
        duration,
        &[r#"release=[{ attachment = "cable", at_s = 4.0 }]"#],
    );
    // The cable's swing and tension end at the release: --bodies checks them, not as series
    // of one row per step.
    let mut entities = paths::scalar_series();
    entities.extend([paths::body("payload"), paths::attachment("cable")]);
    let mut batched = paths::scalar_series();
    batched.extend([paths::QUAD.to_string(), paths::body("payload")]);
    read_back_run(
        &dir,
        rate,
        duration,
        &entities,
        &[
            "--bodies".to_string(),
            dir.join("bodies.csv").display().to_string(),
            "--views=swing,tension".to_string(),
            format!("--chunks=2:{}", batched.join(",")),
        ],
    );
}

/// A fleet recording: each of `cooperative_transport_fuzzy`'s three vehicles (a, b, c) has its
/// body, trail, reference path and point, and every plotted series under its own roots
/// (vehicle 0 under `world` and `plots` as a single vehicle is, b and c under `world/<name>`
/// and `plots/<name>`), each series one row per logged step and equal to that vehicle's own
/// `timeseries_<name>.csv`; the blueprint has a tab of plots per vehicle, holding only that
/// vehicle's series, beside the one 3D view of every vehicle.
#[test]
fn a_fleet_recording_holds_each_vehicle_s_trail_reference_and_plots_under_its_own_paths() {
    if skip_python() {
        return;
    }
    let (rate, duration) = (100.0, 2.0);
    // Two seconds into a twenty-second transport the payload is not at its goal.
    let dir = fly_short(
        "cooperative_transport_fuzzy.toml",
        "rerun_readback_fleet",
        rate,
        duration,
        &[],
    );
    let names = ["a", "b", "c"];
    let mut entities = Vec::new();
    for (v, name) in names.iter().enumerate() {
        let (world, plots) = match v {
            0 => (paths::WORLD.to_string(), paths::PLOTS.to_string()),
            _ => (paths::vehicle_root(name), paths::vehicle_plots(name)),
        };
        entities.extend(
            paths::scalar_series()
                .iter()
                .map(|p| paths::plots_at(&plots, p)),
        );
        for p in [
            paths::QUAD,
            paths::QUAD_BOXES,
            paths::TRAIL_HEAD,
            paths::REFERENCE_PATH,
            paths::REFERENCE_POINT,
            paths::WIND_ARROW,
        ] {
            entities.push(paths::at(&world, p));
        }
        entities.push(paths::at(&world, &paths::trail_level(0)));
        for i in 1..=4 {
            entities.push(paths::at(&world, &paths::rotor_disc(i)));
            entities.push(paths::at(&world, &paths::rotor_thrust(i)));
        }
    }
    entities.extend([paths::swing("rope_a"), paths::tension("rope_a")]);
    let venv = python_venv();
    let others: Vec<String> = names[1..]
        .iter()
        .map(|n| {
            format!(
                "{},{},{}",
                dir.join(format!("timeseries_{n}.csv")).display(),
                paths::vehicle_plots(n),
                paths::vehicle_root(n)
            )
        })
        .collect();
    let mut cmd = Command::new(Path::new(&venv).join("bin/python"));
    cmd.arg(repo().join("tests/rerun/read_back.py"))
        .arg(dir.join("recording.rrd"))
        .arg(dir.join("timeseries_a.csv"))
        .args(["--log-rate", &rate.to_string()])
        .args(["--duration", &duration.to_string()])
        .args(["--paths", &entities.join(",")])
        .arg("--bodies")
        .arg(dir.join("bodies.csv"))
        .args(["--views", "swing,tension", "--no-views", "joints"])
        .args(["--blueprint-vehicles", &names.join(",")]);
    for o in &others {
        cmd.args(["--vehicle", o]);
    }
    let out = cmd.output().expect("cannot run the venv's python");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}");
    eprintln!("{stderr}");
    assert!(
        out.status.success(),
        "read_back.py failed:\n{stdout}\n{stderr}"
    );
    let rrd = std::fs::read(dir.join("recording.rrd")).unwrap();
    let holds = |p: &str| rrd.windows(p.len()).any(|w| w == p.as_bytes());
    assert!(
        !holds("world/a/") && !holds("plots/a/"),
        "vehicle 0 keeps today's paths"
    );
}

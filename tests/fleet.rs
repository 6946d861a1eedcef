//! Several vehicles in one world (issue 13): collisions between vehicles end both flights at the
//! step of first contact, naming each other; the other vehicles fly on; adding a vehicle leaves
//! another's sensor noise alone; a fleet of one is today's flight byte for byte; a formation
//! keeps its shape.

mod common;

use quadlab::outcome::Outcome;
use quadlab::scenario::{parse_scenario, Scenario};
use quadlab::sim::Flight;
use std::path::Path;

/// rapier counts a contact once shapes are within its prediction distance (2 cm at length
/// unit 1), m (as in tests/wall_crash.rs).
const PREDICTION_M: f64 = 0.02;

fn model() -> String {
    common::paper_model_path().display().to_string()
}

fn scenario(text: &str, overrides: &[&str]) -> Scenario {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    parse_scenario(text, Path::new("fleet_test.toml"), &overrides).expect("scenario loads")
}

/// Two vehicles 3 m apart at 1 m, each told to hover where the other starts; a third hovers
/// well away from both.
fn collision_text() -> String {
    format!(
        r#"name = "head_on"
duration_s = 10.0
seed = 1

[airframe]
model = "{}"

[rates]
log_hz = 1000.0

[controller]
kind = "fuzzy_bsmc"

[[vehicle]]
name = "west"
initial = {{ position = [-1.5, 0.0, 1.0] }}
reference = {{ kind = "hover", p_w = [1.5, 0.0, 1.0] }}

[[vehicle]]
name = "east"
initial = {{ position = [1.5, 0.0, 1.0] }}
reference = {{ kind = "hover", p_w = [-1.5, 0.0, 1.0] }}

[[vehicle]]
name = "bystander"
initial = {{ position = [0.0, 5.0, 1.0] }}
reference = {{ kind = "hover", p_w = [0.0, 5.0, 1.0] }}
"#,
        model()
    )
}

#[test]
fn two_vehicles_flown_into_each_other_crash_naming_each_other_at_the_first_contact() {
    let sc = scenario(&collision_text(), &[]);
    let mut flight = Flight::new(sc.flight(1).unwrap()).unwrap();
    let dt = sc.rates.dt();
    let mut gaps = Vec::new();
    while flight.vehicle_outcome(0).is_none() {
        assert!(
            flight.step(&mut []).unwrap().is_none(),
            "the bystander still flies"
        );
        // The flight's clock: tick k (from 0) read the state at k·dt.
        let k = gaps.len() as f64;
        assert!(
            (flight.time() - k * dt).abs() < 1e-9,
            "tick {k}: {}",
            flight.time()
        );
        gaps.push(
            flight
                .world()
                .vehicle_gap(0, 1)
                .expect("fleet vehicles have shapes"),
        );
    }
    let (west, east) = (
        flight.vehicle_outcome(0).cloned(),
        flight.vehicle_outcome(1).cloned(),
    );
    let (t_w, t_e) = match (&west, &east) {
        (
            Some(Outcome::Crashed {
                t: t_w, hit: h_w, ..
            }),
            Some(Outcome::Crashed {
                t: t_e, hit: h_e, ..
            }),
        ) => {
            assert_eq!((h_w.as_str(), h_e.as_str()), ("east", "west"));
            assert!(west
                .as_ref()
                .unwrap()
                .to_string()
                .contains("into vehicle `east`"));
            (*t_w, *t_e)
        }
        other => panic!("both must crash into each other: {other:?}"),
    };
    assert_eq!(t_w, t_e, "one contact, one step, both outcomes");
    // gaps[k] is the gap after k + 1 steps, the state the tick at t = (k + 1)·dt reads.
    let k = (t_w / dt).round() as usize;
    let at_crash = gaps[k - 1];
    let before = gaps[k - 2];
    let closing = (before - at_crash) / dt;
    println!(
        "head-on at t = {t_w:.3} s: gap {:.2} mm at the crash step, {:.2} mm one step before, \
         closing at {closing:.2} m/s",
        at_crash * 1e3,
        before * 1e3
    );
    assert!(
        gaps[..k - 1].iter().all(|g| *g > 0.0),
        "no overlap before the crash"
    );
    // Reported in the step in which they touched: the state before it was clear, the state
    // after it within that step's closing distance of touching (and of rapier's prediction).
    assert!(before > 0.0);
    assert!(
        at_crash < closing * dt && at_crash <= PREDICTION_M,
        "{at_crash} m"
    );
    // The bystander flies on; the two wrecks stay in the world and fall with their rotors
    // spinning down.
    assert!(
        flight.vehicle_outcome(2).is_none(),
        "bystander still flying"
    );
    let z0 = flight.world().vehicle_truth(0).p_w.z;
    for _ in 0..500 {
        if flight.step(&mut []).unwrap().is_some() {
            break;
        }
    }
    let fall = z0 - flight.world().vehicle_truth(0).p_w.z;
    let bystander = flight.world().vehicle_truth(2).p_w;
    println!("0.5 s after the crash: west fell {fall:.3} m; bystander at {bystander:?}");
    // Free fall over 0.5 s is 1.23 m; the spin-down costs a little of it.
    assert!(fall > 0.8, "{fall}");
    assert!((bystander - nalgebra::Vector3::new(0.0, 5.0, 1.0)).norm() < 0.05);
}

#[test]
fn a_crash_ends_the_flight_for_those_two_only() {
    let sc = scenario(&collision_text(), &["duration_s=4.0"]);
    let result = quadlab::sim::fly(sc.flight(1).unwrap(), &mut []).unwrap();
    let outcomes: Vec<String> = result
        .vehicles
        .iter()
        .map(|v| v.outcome.to_string())
        .collect();
    println!("{outcomes:?}; fleet: {}", result.outcome);
    assert!(matches!(
        result.vehicles[0].outcome,
        Outcome::Crashed { .. }
    ));
    assert!(matches!(
        result.vehicles[1].outcome,
        Outcome::Crashed { .. }
    ));
    assert_eq!(result.vehicles[2].outcome, Outcome::Completed);
    assert_eq!(result.outcome, result.vehicles[0].outcome);
    assert_eq!(
        result.t_end, 4.0,
        "the flight went on to its end for the bystander"
    );
    assert_eq!(
        result.stats.steps, 4000,
        "every physics step of 4 s at 1 kHz counted"
    );
    // The contact is recorded with its time, pair and impulse.
    let contacts = &result
        .stats
        .world
        .as_ref()
        .expect("a fleet's world figures")
        .contacts;
    let first = contacts.first().expect("the collision is listed");
    println!(
        "contact at t = {:.3} s: {} – {}, impulse {:.4} N·s",
        first.t, first.a, first.b, first.impulse_n_s
    );
    assert_eq!((first.a.as_str(), first.b.as_str()), ("west", "east"));
    assert!((first.t - 0.85).abs() < 1e-9 && first.impulse_n_s > 0.0);
    let closest = result
        .separations
        .iter()
        .map(|p| p.min_m)
        .fold(f64::MAX, f64::min);
    assert!(
        closest < 0.75,
        "the two touched: centres within a span: {closest}"
    );
    for p in &result.separations {
        println!("{} – {}: {:.4} m at {:.3} s", p.a, p.b, p.min_m, p.at_s);
    }
    // The closest approach of the two is where they met, not where their wrecks lay; the
    // bystander 5 m away was never near either.
    let met = &result.separations[0];
    assert_eq!((met.a.as_str(), met.b.as_str()), ("west", "east"));
    // (They touch at the rotor arms first and close a little further as they tumble.)
    let after = met.at_s - first.t;
    assert!(
        met.min_m == closest && (0.0..0.1).contains(&after),
        "{met:?}"
    );
    assert!(result.separations[1..].iter().all(|p| p.min_m > 4.0));
}

fn noisy_single() -> String {
    format!(
        r#"name = "noisy"
duration_s = 2.0
seed = 7

[airframe]
model = "{}"

[rates]
log_hz = 100.0

[initial]
position = [0.0, 0.0, 1.0]

[controller]
kind = "fuzzy_bsmc"

[reference]
kind = "hover"
p_w = [0.0, 0.0, 1.0]

[sensors.position]
noise_std = 0.01

[sensors.attitude]
noise_std = 0.002
"#,
        model()
    )
}

/// The sensed-minus-true position of every logged row.
fn position_noise(log: &quadlab::telemetry::FlightLog) -> Vec<[f64; 3]> {
    log.records
        .iter()
        .map(|r| (r.sensed.p_w - r.p_w).into())
        .collect()
}

fn fly_log(sc: &Scenario, vehicle: usize) -> quadlab::telemetry::FlightLog {
    let mut memory = quadlab::telemetry::ForVehicle {
        vehicle,
        inner: quadlab::telemetry::MemoryRecorder::new(),
    };
    quadlab::sim::fly(sc.flight(sc.file.seed).unwrap(), &mut [&mut memory]).unwrap();
    memory.inner.into_log()
}

#[test]
fn adding_a_second_vehicle_leaves_the_first_ones_sensor_noise_alone() {
    let alone = scenario(&noisy_single(), &[]);
    let fleet_text = noisy_single()
        + "\n[[vehicle]]\nname = \"first\"\n\n[[vehicle]]\nname = \"second\"\n\
           initial = { position = [3.0, 0.0, 1.0] }\nformation_offset = [3.0, 0.0, 0.0]\n";
    let fleet = scenario(&fleet_text, &[]);
    assert_eq!(fleet.vehicles.len(), 2);
    let (a, f0, f1) = (fly_log(&alone, 0), fly_log(&fleet, 0), fly_log(&fleet, 1));
    let (na, n0, n1) = (position_noise(&a), position_noise(&f0), position_noise(&f1));
    assert_eq!(na.len(), 201);
    assert_eq!(
        na, n0,
        "vehicle 0's noise is the single vehicle's, draw for draw"
    );
    let same_path = a
        .records
        .iter()
        .zip(&f0.records)
        .all(|(x, y)| x.p_w == y.p_w);
    let differing = na.iter().zip(&n1).filter(|(x, y)| x != y).count();
    let rms = |n: &[[f64; 3]]| (n.iter().map(|v| v[0] * v[0]).sum::<f64>() / n.len() as f64).sqrt();
    println!(
        "vehicle 0: noise identical; path identical: {same_path}; vehicle 1: {differing} of {} \
         rows differ, x noise RMS {:.6} m vs {:.6} m",
        na.len(),
        rms(&na),
        rms(&n1)
    );
    assert!(
        same_path,
        "far apart, the second vehicle does not touch the first's physics"
    );
    assert!(differing > 190, "vehicle 1 draws its own stream");
    assert!(
        (rms(&n1) / 0.01 - 1.0).abs() < 0.25,
        "and the same distribution"
    );
}

#[test]
fn a_fleet_of_one_is_todays_flight_byte_for_byte() {
    let path = common::root().join("scenarios/paper_helix_fuzzy.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let one = text.replace(
        "../models/",
        &format!("{}/models/", common::root().display()),
    ) + "\n[[vehicle]]\nname = \"solo\"\n";
    let dir = tempfile::tempdir().unwrap();
    let fleet_path = dir.path().join("paper_helix_fuzzy.toml");
    std::fs::write(&fleet_path, one).unwrap();
    let run = |p: &Path, out: &str| {
        let sc = quadlab::scenario::load_scenario(p, &["duration_s=3.0".to_string()]).unwrap();
        let opts = quadlab::runner::RunOptions {
            out_dir: dir.path().join(out),
            csv: true,
            rerun: vec![],
            progress: false,
            seed: None,
        };
        quadlab::runner::run_scenario(&sc, &opts).unwrap();
        std::fs::read(dir.path().join(out).join("timeseries.csv")).unwrap()
    };
    let fleet = run(&fleet_path, "fleet");
    let today = run(&path, "today");
    println!("timeseries.csv: {} bytes each", today.len());
    assert!(today.len() > 100_000);
    assert!(fleet == today, "a fleet of one writes today's bytes");
}

#[test]
fn set_reaches_a_vehicle_by_name_or_index_and_names_the_nearest_when_unknown() {
    let formation = common::root().join("scenarios/formation_fuzzy.toml");
    let load = |set: &[&str]| {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        quadlab::scenario::load_scenario(&formation, &set)
    };
    let by_name = load(&["vehicle.south_west.controller.kind=pid"]).unwrap();
    let by_index = load(&["vehicle.2.controller.kind=pid"]).unwrap();
    let kinds = |s: &Scenario| -> Vec<String> {
        s.vehicles
            .iter()
            .map(|v| v.controller.kind.clone())
            .collect()
    };
    assert_eq!(
        kinds(&by_name),
        ["fuzzy_bsmc", "fuzzy_bsmc", "pid", "fuzzy_bsmc"]
    );
    assert_eq!(kinds(&by_name), kinds(&by_index));
    let out = common::quadlab(
        &[
            "run",
            "scenarios/formation_fuzzy.toml",
            "--set",
            "vehicle.south_wst.controller.kind=pid",
        ],
        &common::root(),
    );
    let (_, stderr) = common::output_text(&out);
    println!("{stderr}");
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    for needle in [
        "vehicle.south_wst.controller.kind",
        "scenarios/formation_fuzzy.toml",
        "no vehicle is named `south_wst`",
        "the nearest is `south_west`",
    ] {
        assert!(stderr.contains(needle), "lacks {needle:?}: {stderr}");
    }
}

#[test]
fn three_vehicles_carry_one_payload_to_its_target_and_hold_it_in_static_equilibrium() {
    let path = common::root().join("scenarios/cooperative_transport_fuzzy.toml");
    let sc = quadlab::scenario::load_scenario(&path, &[]).unwrap();
    let mut flight = Flight::new(sc.flight(sc.file.seed).unwrap()).unwrap();
    let mut min_gap = f64::INFINITY;
    while flight.step(&mut []).unwrap().is_none() {
        for (a, b) in [(0, 1), (1, 2), (0, 2)] {
            min_gap = min_gap.min(flight.world().vehicle_gap(a, b).unwrap());
        }
    }
    assert_eq!(flight.outcome(), Some(&Outcome::Completed));
    let world = flight.world();
    let payload = world.body_state(0);
    let mass_kg = sc.layout.bodies[0].mass_kg;
    let weight_w = nalgebra::Vector3::new(0.0, 0.0, -mass_kg * sc.file.physics.gravity);
    // At the end the load has hung at rest for 8 s: the three rope forces (tension along each
    // rope, towards its vehicle) carry its weight.
    let mut ropes = nalgebra::Vector3::zeros();
    for i in 0..3 {
        let s = world.attachment_state(i);
        assert!(s.taut, "rope {i} carries the load");
        ropes += s.tension_n * (s.from_w - s.to_w).normalize();
        println!(
            "rope {i}: tension {:.4} N at {:.2}° from the vertical",
            s.tension_n,
            s.swing_rad.to_degrees()
        );
    }
    let imbalance = (ropes + weight_w).norm() / weight_w.norm();
    let target = nalgebra::Vector3::new(2.0, 1.0, 1.5);
    let error = (payload.p_w - target).norm();
    println!(
        "payload ends {:.2} mm from its target, at {:.4} m/s; rope forces + weight = {:.3} % of \
         the weight; closest shapes of two vehicles {:.3} m",
        error * 1e3,
        payload.v_w.norm(),
        imbalance * 100.0,
        min_gap
    );
    assert!(payload.v_w.norm() < 1e-2, "at rest");
    assert!(
        imbalance < 0.01,
        "static equilibrium within 1 % of the weight"
    );
    assert!(error < 0.1, "the scenario's stated tolerance");
    assert!(min_gap > 0.3, "the vehicles never came near touching");
}

/// The recording of a fleet draws every vehicle: vehicle 0 where a single vehicle always was
/// (`world/quad`, `world/trail`, plots), each other under `world/<name>` with its own body,
/// trail and reference, and its series under `plots/<name>`. (Entity paths are stored as plain strings in the `.rrd`; the Python
/// read-back of tests/rerun_readback.rs checks values, this checks that every tree exists.)
#[cfg(feature = "rerun")]
#[test]
fn a_fleet_recording_holds_every_vehicle_under_its_own_entity_path() {
    let path = common::root().join("scenarios/formation_fuzzy.toml");
    let sc = quadlab::scenario::load_scenario(&path, &["duration_s=3.0".to_string()]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = quadlab::runner::RunOptions {
        out_dir: dir.path().to_path_buf(),
        csv: true,
        rerun: vec![quadlab::telemetry::RerunMode::Save("recording.rrd".into())],
        progress: false,
        seed: None,
    };
    quadlab::runner::run_scenario(&sc, &opts).unwrap();
    let rrd = std::fs::read(dir.path().join("recording.rrd")).unwrap();
    let holds = |p: &str| rrd.windows(p.len()).any(|w| w == p.as_bytes());
    let mut wanted = vec![
        "world/quad/body/boxes".to_string(),
        "world/trail/head".into(),
    ];
    for v in &sc.vehicles[1..] {
        for leaf in [
            "quad/body/boxes",
            "quad/rotor_1/disc",
            "trail/head",
            "reference_path",
        ] {
            wanted.push(format!("world/{}/{leaf}", v.name));
        }
        wanted.push(format!("plots/{}/position/x", v.name));
    }
    let missing: Vec<&String> = wanted.iter().filter(|p| !holds(p)).collect();
    println!(
        "{} entity trees checked in {} bytes",
        wanted.len(),
        rrd.len()
    );
    assert!(
        missing.is_empty(),
        "missing from the recording: {missing:?}"
    );
    assert!(!holds("world/north_east/"), "vehicle 0 keeps today's paths");
    for v in &sc.vehicles {
        assert!(dir
            .path()
            .join(format!("timeseries_{}.csv", v.name))
            .exists());
    }
    assert!(!dir.path().join("timeseries.csv").exists());
}

/// A fleet is a campaign's base like any scenario (each vehicle is judged on its own:
/// `tests/campaign_fleet.rs`); a per-vehicle sample naming a vehicle the fleet does not have is
/// refused before anything flies (exit 2, naming the sample's key).
#[test]
fn a_campaign_over_a_fleet_is_checked_and_its_vehicle_keys_must_name_a_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let base = common::root().join("scenarios/formation_fuzzy.toml");
    let write = |name: &str, vehicle: &str| {
        std::fs::write(
            dir.path().join(name),
            format!(
                "base = {:?}\nflights = 2\nseed = 1\n\n[[sample]]\nkey = \"vehicle.{vehicle}.mismatch.mass\"\n\
                 dist = \"uniform\"\nlow = 0.9\nhigh = 1.1\n",
                base.display().to_string()
            ),
        )
        .unwrap();
    };
    write("good.toml", "north_east");
    let out = common::quadlab(&["check", "good.toml"], dir.path());
    let (stdout, stderr) = common::output_text(&out);
    assert_eq!(out.status.code(), Some(0), "{stdout}{stderr}");
    write("typo.toml", "nort_east");
    let out = common::quadlab(&["check", "typo.toml"], dir.path());
    let (_, stderr) = common::output_text(&out);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("typo.toml: sample[0].key"), "{stderr}");
    assert!(stderr.contains("nort_east"), "{stderr}");
}

/// Each side of a vehicle–vehicle contact decides by its own `contact` policy: `east` (crash,
/// the default) ends naming `west`; `west` (allowed) flies on past the wreck to its point.
#[test]
fn each_vehicle_s_contact_policy_decides_its_own_outcome() {
    let sc = scenario(&collision_text(), &["vehicle.west.contact=allowed"]);
    let result = quadlab::sim::fly(sc.flight(1).unwrap(), &mut []).unwrap();
    let outcome = |v: usize| &result.vehicles[v].outcome;
    println!("west: {}; east: {}", outcome(0), outcome(1));
    match outcome(1) {
        Outcome::Crashed { hit, vehicle, .. } => assert!(*vehicle && hit == "west"),
        other => panic!("east must crash into west: {other}"),
    }
    assert!(
        !matches!(outcome(0), Outcome::Crashed { .. }),
        "west allows the contact"
    );
    assert_eq!(
        result.vehicles[0].stats.first_contact_s, None,
        "no ground or obstacle"
    );
}

/// A path given on the command line for one vehicle is read from the current directory, as for
/// the top-level airframe (the test runs in the repository root; the file is in scenarios/).
#[test]
fn a_vehicle_s_airframe_path_on_the_command_line_is_relative_to_the_current_directory() {
    let formation = common::root().join("scenarios/formation_fuzzy.toml");
    for key in ["vehicle.north_west", "vehicle.1"] {
        let set = format!("{key}.airframe.model=models/zeghlache_quadrotor.urdf");
        let sc = quadlab::scenario::load_scenario(&formation, &[set]).expect("found from cwd");
        assert!(Path::new(&sc.vehicles[1].airframe_section.model).is_absolute());
    }
}

/// A vehicle's first contact is its first, whatever it touches later: `west` takes off from an
/// allowed ground (first contact at its first step) and later flies into `east` in the air; its crash
/// keeps t = 0 as its first contact, while `east`, which touched nothing before, gets the
/// crash's instant.
#[test]
fn a_crash_after_a_take_off_keeps_the_ground_as_first_contact() {
    let sc = scenario(
        &collision_text(),
        &[
            "duration_s=4.0",
            "physics.ground=\"allowed\"",
            "vehicle.west.initial.position=[-1.5, 0.0, 0.025]",
        ],
    );
    let result = quadlab::sim::fly(sc.flight(1).unwrap(), &mut []).unwrap();
    let (west, east) = (&result.vehicles[0], &result.vehicles[1]);
    println!(
        "west: {} (first contact {:?} s); east: {} (first contact {:?} s)",
        west.outcome, west.stats.first_contact_s, east.outcome, east.stats.first_contact_s
    );
    let Outcome::Crashed { t, ref hit, .. } = west.outcome else {
        panic!("west crashes: {}", west.outcome);
    };
    assert_eq!(hit, "east");
    assert!(t > 0.5, "in the air, after the take-off: {t}");
    // Standing on the ground from the start, the contact is reported from the first step on.
    let first = west
        .stats
        .first_contact_s
        .expect("west stood on the ground");
    assert!(first <= 1e-3 + 1e-12, "{first}");
    assert_eq!(east.stats.first_contact_s, Some(t));
}

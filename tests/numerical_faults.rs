//! Numerical faults end as an [`Outcome`], never as a panic or a frozen body, and the outputs
//! written up to that point are complete: `summary.json` says how the flight ended and
//! `timeseries.csv` is flushed down to its last logged step.

mod common;

use nalgebra::Vector3;
use quadlab::airframe::load_airframe;
use quadlab::outcome::Outcome;
use quadlab::plant::{InitialState, Plant, PlantError, PlantParams};
use quadlab::runner::{run_scenario, RunOptions, RunOutput};
use quadlab::scenario::parse_scenario;
use quadlab::telemetry::RerunMode;

/// A hover at 1 m over the paper airframe, logged at 100 Hz; `extra` is appended (tables) and
/// `overrides` are `--set` arguments.
fn fly(extra: &str, overrides: &[&str]) -> (tempfile::TempDir, RunOutput) {
    let text = format!(
        "duration_s = 4.0\nseed = 3\n\
         [airframe]\nmodel = \"../models/zeghlache_quadrotor.urdf\"\n\
         [physics]\nrate_hz = 1000.0\nenvelope_radius_m = 50.0\n\
         [rates]\nlog_hz = 100.0\n\
         [outputs]\nrerun = \"off\"\n\
         [initial]\nposition = [0.0, 0.0, 1.0]\n\
         [reference]\nkind = \"hover\"\np_w = [0.0, 0.0, 1.0]\n\
         {extra}\n"
    );
    let text = if text.contains("[controller]") {
        text
    } else {
        format!("{text}\n[controller]\nkind = \"fuzzy_bsmc\"\n")
    };
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let path = common::root().join("scenarios/numerical_faults.toml");
    let scenario = parse_scenario(&text, &path, &overrides).expect("the scenario is valid input");
    let dir = tempfile::tempdir().expect("temp dir");
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        csv: true,
        rerun: vec![RerunMode::Off],
        progress: false,
        seed: None,
    };
    let output = run_scenario(&scenario, &opts).expect("outputs written");
    assert_outputs_flushed(dir.path(), &output);
    (dir, output)
}

/// `summary.json` agrees with the returned summary, and the CSV holds every logged row up to
/// the end (the last one at `t_end`, forced by the tick whatever the log rate).
fn assert_outputs_flushed(dir: &std::path::Path, output: &RunOutput) {
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("summary.json")).expect("summary.json written"),
    )
    .expect("summary.json parses");
    assert_eq!(
        summary["outcome"]["kind"].as_str(),
        Some(output.summary.outcome.label())
    );
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).expect("timeseries.csv");
    assert!(csv.ends_with('\n'), "the CSV ends in a whole row");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(
        rows.len(),
        output.log.len(),
        "every logged step is in the CSV"
    );
    let last_t: f64 = rows
        .last()
        .and_then(|r| r.split(',').next())
        .and_then(|t| t.parse().ok())
        .expect("a last row with a time");
    assert_eq!(last_t, output.summary.t_end_s);
}

fn ended(output: &RunOutput) -> &Outcome {
    &output.summary.outcome
}

#[test]
fn absurd_gains_end_as_an_outcome() {
    // k = 1e9 on roll with ideal motors: the roll loop bangs between the rotor-speed limits
    // of the mixer clip, and α = 1e9 on z asks for unbounded thrust.
    let (_dir, out) = fly(
        "[motors]\nkind = \"ideal\"\n",
        &[
            "controller.gains.phi={alpha=10.0,q=10.0,k=1e9,boundary_layer=0.5,r=0.5}",
            "controller.gains.z={alpha=1e9,q=1e9,k=1e9,boundary_layer=0.5,r=0.5}",
        ],
    );
    println!("absurd gains: {}", ended(&out));
    assert!(
        matches!(
            ended(&out),
            Outcome::Diverged { .. } | Outcome::LeftEnvelope { .. }
        ),
        "{}",
        ended(&out)
    );
    assert!(
        out.summary.t_end_s < 4.0,
        "ended early: {}",
        out.summary.t_end_s
    );
}

#[test]
fn absurd_gains_without_an_envelope_still_end_as_an_outcome() {
    // With no envelope to leave, the same gains fly on: the mixer clips and the speeds stay
    // below the divergence bounds, so the run completes (with poor metrics) rather than
    // panicking; its outputs are checked by `fly` like every other.
    let (_dir, out) = fly(
        "[motors]\nkind = \"ideal\"\n",
        &[
            "controller.gains.phi={alpha=10.0,q=10.0,k=1e9,boundary_layer=0.5,r=0.5}",
            "controller.gains.z={alpha=1e9,q=1e9,k=1e9,boundary_layer=0.5,r=0.5}",
            "physics.envelope_radius_m=1e12",
        ],
    );
    println!(
        "absurd gains, no envelope: {}, mixer clips {}",
        ended(&out),
        out.summary.stats.mixer_clipped
    );
    assert!(out.summary.stats.mixer_clipped > 0);
}

#[test]
fn a_start_outside_the_envelope_ends_at_once() {
    // Used to panic: the tick ended before the sensors had been sampled once.
    let (_dir, out) = fly("", &["initial.position=[80.0, 0.0, 1.0]"]);
    println!("outside the envelope: {}", ended(&out));
    assert!(matches!(ended(&out), Outcome::LeftEnvelope { t, .. } if *t == 0.0));
}

#[test]
fn a_runaway_state_ends_as_diverged_with_its_reason() {
    // A body rate or a speed beyond any flight, each on its own (well inside the envelope).
    for runaway in [
        "initial.body_rates=[2000.0, 0.0, 0.0]",
        "initial.velocity=[0.0, 0.0, 1500.0]",
    ] {
        let (_dir, out) = fly("", &[runaway]);
        println!("runaway ({runaway}): {}", ended(&out));
        match ended(&out) {
            Outcome::Diverged { t, reason } => {
                assert_eq!(*t, 0.0);
                assert!(reason.contains("beyond any flight"), "{reason}");
            }
            other => panic!("expected Diverged, got {other}"),
        }
    }
}

#[test]
fn nan_in_the_sensors_ends_as_diverged_at_the_fault() {
    let (_dir, out) = fly("[[fault]]\nat_s = 2.0\nkind = \"sensor_nan\"\n", &[]);
    println!("sensor_nan: {}", ended(&out));
    match ended(&out) {
        Outcome::Diverged { t, reason } => {
            assert!((2.0..2.01).contains(t), "t = {t}");
            assert!(reason.contains("non-finite"), "{reason}");
        }
        other => panic!("expected Diverged, got {other}"),
    }
    assert_eq!(out.summary.stats.faults.len(), 1);
}

/// A sensor dropout of 0.3 s at 0.5 s: the controller reads the last measurement from before
/// it (the ideal sensors read the truth exactly otherwise) while the vehicle climbs from 0.5 m
/// to its 1 m hover, and reads the truth again from 0.8 s on.
#[test]
fn a_sensor_dropout_holds_the_last_measurement_for_its_duration() {
    let (_dir, out) = fly(
        "[[fault]]\nat_s = 0.5\nkind = \"sensor_dropout\"\nduration_s = 0.3\n",
        &["initial.position=[0.0, 0.0, 0.5]", "duration_s=1.0"],
    );
    assert!(ended(&out).is_completed(), "{}", ended(&out));
    let records = &out.log.records;
    let at = |t: f64| {
        records
            .iter()
            .find(|r| (r.t - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("a record at {t} s"))
    };
    let held = at(0.5).sensed.p_w;
    assert!(held.z < at(0.5).p_w.z, "climbing: held {} m", held.z);
    assert!(
        held.z > at(0.49).p_w.z,
        "from the last step before the fault"
    );
    for r in records
        .iter()
        .filter(|r| r.t > 0.5 - 1e-9 && r.t < 0.8 - 1e-9)
    {
        assert_eq!(r.sensed.p_w, held, "held at {} s", r.t);
    }
    let climbed = at(0.79).p_w.z - held.z;
    println!(
        "sensor dropout 0.5–0.8 s: sensed z held at {:.4} m while the body climbed {:.1} mm",
        held.z,
        climbed * 1e3
    );
    assert!(climbed > 0.01, "{climbed}");
    for r in records.iter().filter(|r| r.t > 0.8 + 1e-9) {
        assert_eq!(r.sensed.p_w, r.p_w, "the truth again at {} s", r.t);
    }
    assert_eq!(out.summary.stats.faults.len(), 1);
}

/// The flight's counters: one controller update per control period (250 Hz here, physics at
/// 1 kHz; the first at t = 0, the last at the end), and the DC motors' steps at their voltage
/// limits as the full-rate log shows them: a climb of 1 m from rest saturates them at 12 V, a
/// descent of 1 m at 0 V.
#[test]
fn the_flight_counts_its_control_updates_and_its_motor_steps_at_the_limits() {
    for (start_z, climbing) in [(0.0, true), (2.0, false)] {
        let start = format!("initial.position=[0.0, 0.0, {start_z}]");
        let (_dir, out) = fly(
            "",
            &[
                &start,
                "duration_s=2.0",
                "rates.control_hz=250.0",
                "rates.log_hz=1000.0",
            ],
        );
        assert!(ended(&out).is_completed(), "{}", ended(&out));
        let stats = &out.summary.stats;
        let count = |at_limit: &dyn Fn(f64) -> bool| -> u64 {
            out.log
                .records
                .iter()
                .skip(1)
                .map(|r| r.voltages.iter().filter(|&&u| at_limit(u)).count() as u64)
                .sum()
        };
        let (high, low) = (count(&|u| u >= 12.0), count(&|u| u <= 0.0));
        println!(
            "from z = {start_z} m: {} physics steps, {} control updates; motor steps at 12 V \
             {} (log {high}), at 0 V {} (log {low})",
            stats.steps, stats.control_updates, stats.voltage_at_max, stats.voltage_at_min
        );
        assert_eq!(stats.steps, 2000);
        assert_eq!(stats.control_updates, 501);
        assert!(if climbing { high > 0 } else { low > 0 }, "{high}, {low}");
        assert_eq!((stats.voltage_at_max, stats.voltage_at_min), (high, low));
    }
}

#[test]
fn a_rotor_at_zero_thrust_ends_the_hover() {
    let (_dir, out) = fly(
        "[[fault]]\nat_s = 1.0\nkind = \"rotor_thrust_loss\"\nrotor = 1\nfraction = 1.0\n",
        &["duration_s=8.0", "physics.envelope_radius_m=10.0"],
    );
    println!("rotor thrust lost: {}", ended(&out));
    assert!(!ended(&out).is_completed(), "{}", ended(&out));
}

#[test]
fn a_stopped_motor_stuck_at_zero_ends_as_an_outcome() {
    // All rotors start at rest; rotor 2 is stuck from the first step and never spins up.
    let (_dir, out) = fly(
        "[[fault]]\nat_s = 0.0\nkind = \"motor_stuck\"\nrotor = 2\n",
        &[
            "initial.rotor_speed=0.0",
            "duration_s=8.0",
            "physics.envelope_radius_m=10.0",
        ],
    );
    println!("motor stuck at zero: {}", ended(&out));
    assert!(!ended(&out).is_completed(), "{}", ended(&out));
    let last = out.log.records.last().expect("logged");
    assert_eq!(last.rotor_speeds[1], 0.0, "the stuck rotor stayed at rest");
}

#[test]
fn flipped_over_trips_the_tilt_guard_and_counts_it() {
    let (dir, out) = fly("", &["initial.attitude=[3.0, 0.0, 0.0]"]);
    println!(
        "flipped: {}, guards {:?}",
        ended(&out),
        out.summary.stats.guards
    );
    assert!(out.summary.stats.guards.tilt_denominator > 0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert!(summary["stats"]["guards"]["tilt_denominator"].as_u64() > Some(0));
}

#[test]
fn violent_tumble_ends_as_an_outcome() {
    let (_dir, out) = fly(
        "",
        &[
            "initial.attitude=[3.0, 1.5, 0.0]",
            "initial.body_rates=[50.0, -80.0, 200.0]",
        ],
    );
    println!("tumble: {}", ended(&out));
}

#[test]
fn an_unreachable_step_clips_the_arcsin_and_counts_it() {
    // 40 m sideways with stiff position gains: the wanted horizontal acceleration exceeds what
    // any tilt gives, so the desired-angle arcsin is clipped.
    let (dir, out) = fly(
        "",
        &[
            "reference={kind=\"step\",p_w=[40.0,0.0,1.0],initial_p_w=[0.0,0.0,1.0]}",
            "controller.gains.x={alpha=5.0,q=5.0,k=5.0,boundary_layer=0.5,r=0.5}",
            "duration_s=1.0",
        ],
    );
    println!(
        "unreachable step: {}, guards {:?}",
        ended(&out),
        out.summary.stats.guards
    );
    assert!(out.summary.stats.guards.arcsin_clipped > 0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert!(summary["stats"]["guards"]["arcsin_clipped"].as_u64() > Some(0));
}

#[test]
fn the_plant_reports_a_blow_up_instead_of_freezing_the_body() {
    let airframe = load_airframe(&common::paper_model_path(), None)
        .expect("paper model")
        .model;
    let params = PlantParams {
        dt: 1e-3,
        gravity: 9.81,
        ground: false,
    };
    let mut plant = Plant::new(&airframe, &params, &InitialState::default());
    assert_eq!(
        plant.set_wrench(&Vector3::new(f64::NAN, 0.0, 0.0), &Vector3::zeros()),
        Err(PlantError::NonFiniteInput { what: "force" })
    );
    // A finite but absurd force overflows the velocity: rapier quarantines the body (or its
    // state reads non-finite); either way the step says so rather than leaving it frozen.
    let mut result = Ok(());
    for _ in 0..10 {
        plant
            .set_wrench(
                &Vector3::new(1e308, 0.0, 0.0),
                &Vector3::new(0.0, 1e308, 0.0),
            )
            .expect("finite input accepted");
        result = plant.step();
        if result.is_err() {
            break;
        }
    }
    println!("plant blow-up: {result:?}");
    assert!(
        matches!(
            result,
            Err(PlantError::Quarantined | PlantError::NonFiniteState)
        ),
        "{result:?}"
    );
}

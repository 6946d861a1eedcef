//! A flight into a `crash` wall ends as `Crashed`, naming the wall, at the first step with any
//! contact, and stops there. The reach is checked independently of rapier's contact events: the
//! last two logged poses are put back into a world holding only the vehicle and the wall, and
//! parry measures the distance between their shapes. rapier counts a contact once the shapes
//! are within its prediction distance (speculative contacts), so the crash comes a few
//! millimetres before the shapes touch; the test prints by how much.

mod common;

use quadlab::outcome::Outcome;
use quadlab::plant::InitialState;
use quadlab::world::{ObstacleSpec, ShapeSpec, World, WorldLayout, WorldParams};

/// The wall's near face, world x, m.
const FACE_X: f64 = 1.45;
/// rapier reports a contact once the shapes are within its prediction distance (2 cm at
/// length unit 1), m.
const PREDICTION_M: f64 = 0.02;

fn wall() -> ObstacleSpec {
    ObstacleSpec {
        name: "wall".into(),
        shape: ShapeSpec::Box {
            size_m: [0.1, 3.0, 3.0],
        },
        position: [FACE_X + 0.05, 0.0, 1.5],
        attitude: [0.0; 3],
        contact: quadlab::world::ContactPolicy::Crash,
        friction: 0.8,
        restitution: 0.0,
        motion: None,
    }
}

fn scenario_text() -> String {
    scenario_text_with("crash", 10.0)
}

/// The flight towards x = 3 m with the wall's `contact` policy, flown `duration_s`.
fn scenario_text_with(contact: &str, duration_s: f64) -> String {
    format!(
        r#"name = "wall_crash"
duration_s = {duration_s}
seed = 1

[airframe]
model = "{}"

[physics]
rate_hz = 1000.0

[rates]
log_hz = 1000.0

[initial]
position = [0.0, 0.0, 1.0]

[controller]
kind = "fuzzy_bsmc"

[reference]
kind = "hover"
p_w = [3.0, 0.0, 1.0]

[[obstacle]]
name = "wall"
shape = {{ kind = "box", size_m = [0.1, 3.0, 3.0] }}
position = [{}, 0.0, 1.5]
contact = "{contact}"
"#,
        common::paper_model_path().display(),
        FACE_X + 0.05
    )
}

/// Distance between the vehicle's shapes at a logged pose and the wall, m.
fn clearance_at(record: &quadlab::telemetry::StepRecord) -> f64 {
    let airframe = common::paper_airframe();
    let initial = InitialState {
        position: record.p_w.into(),
        attitude: record.euler.into(),
        ..Default::default()
    };
    let layout = WorldLayout {
        obstacles: vec![wall()],
        ..Default::default()
    };
    let world = World::new(
        &WorldParams {
            dt: 1e-3,
            gravity: 9.81,
            ground: false,
        },
        &[(&airframe, &initial)],
        &layout,
    );
    world
        .clearance(0, 0)
        .expect("vehicle colliders with an obstacle")
}

#[test]
fn a_flight_into_a_wall_crashes_at_the_first_contact_step() {
    let out = common::fly_scenario_text(&scenario_text());
    let Outcome::Crashed { t, ref hit, .. } = out.summary.outcome else {
        panic!("expected a crash, got {:?}", out.summary.outcome);
    };
    let log = &out.log.records;
    let last = log.last().expect("a log");
    let before = &log[log.len() - 2];
    let (d_last, d_before) = (clearance_at(last), clearance_at(before));
    println!(
        "wall crash: hit `{hit}` at t = {t:.3} s (first contact {:?} s), x = {:.4} m at \
         {:.2} m/s; shapes {:.2} mm from the wall then, {:.2} mm one step before; log ends at \
         {:.3} s",
        out.summary.stats.first_contact_s,
        last.p_w.x,
        last.v_w.x,
        d_last * 1e3,
        d_before * 1e3,
        last.t
    );
    assert_eq!(hit, "wall");
    assert_eq!(
        out.summary.stats.first_contact_s,
        Some(t),
        "the crash is the first step in contact"
    );
    assert!((last.t - t).abs() < 1e-9, "the flight stops at the crash");
    assert!(d_last <= PREDICTION_M, "reached the wall: {d_last} m");
    assert!(
        d_before > d_last,
        "still approaching one step before ({d_before} m)"
    );
}

/// The same flight with the wall's `contact = "allowed"`: identical up to the step of the
/// crash above, it touches the wall at that instant and flies on against it.
#[test]
fn an_allowed_wall_is_touched_and_flown_against() {
    let fly =
        |contact, duration_s| common::fly_scenario_text(&scenario_text_with(contact, duration_s));
    let crashed = fly("crash", 10.0);
    let Outcome::Crashed { t, .. } = crashed.summary.outcome else {
        panic!("expected a crash, got {:?}", crashed.summary.outcome);
    };
    let touched = fly("allowed", t + 0.5);
    let in_contact = touched.log.records.iter().filter(|r| r.in_contact).count();
    println!(
        "allowed wall: {:?}, first contact {:?} s (the crash wall's at {t:.3} s), {in_contact} \
         of {} records in contact",
        touched.summary.outcome,
        touched.summary.stats.first_contact_s,
        touched.log.records.len()
    );
    assert!(matches!(touched.summary.outcome, Outcome::Completed));
    assert_eq!(touched.summary.stats.first_contact_s, Some(t));
    assert!(in_contact > 100, "{in_contact}");
}

//! The ground: resting without drift or jitter, contact reported, and a drop that settles.

mod common;

use nalgebra::Vector3;
use quadlab::plant::{InitialState, Plant, PlantParams};

const G: f64 = 9.81;

/// Height of the centre of mass when the lowest collision shape touches z = 0.
fn resting_height() -> f64 {
    // The hub box of the paper model is 0.05 m tall and centred on the CoM.
    0.025
}

#[test]
fn resting_on_the_ground_with_rotors_off_stays_put() {
    let a = common::paper_airframe();
    let initial = InitialState {
        position: [0.0, 0.0, resting_height()],
        ..Default::default()
    };
    let mut p = Plant::new(
        &a,
        &PlantParams {
            dt: 1e-3,
            gravity: G,
            ground: true,
        },
        &initial,
    );
    let mut worst_drift: f64 = 0.0;
    let mut worst_speed: f64 = 0.0;
    let mut contact_steps = 0;
    for k in 0..10_000 {
        p.set_wrench(&Vector3::zeros(), &Vector3::zeros()).unwrap();
        p.step().unwrap();
        let t = p.truth();
        if k > 500 {
            worst_drift = worst_drift
                .max((t.p_w.xy()).norm())
                .max((t.p_w.z - resting_height()).abs());
            worst_speed = worst_speed.max(t.v_w.norm()).max(t.omega_b.norm());
        }
        contact_steps += t.in_contact as usize;
    }
    println!("resting: drift {worst_drift:.2e} m, speed {worst_speed:.2e}, contact in {contact_steps} of 10000 steps");
    assert!(worst_drift < 1e-3, "drift {worst_drift} m");
    assert!(worst_speed < 1e-3, "jitter {worst_speed}");
    assert!(contact_steps > 9_900);
}

#[test]
fn a_drop_from_half_a_metre_comes_to_rest_on_the_ground() {
    let a = common::paper_airframe();
    let initial = InitialState {
        position: [0.0, 0.0, 0.5 + resting_height()],
        ..Default::default()
    };
    let mut p = Plant::new(
        &a,
        &PlantParams {
            dt: 1e-3,
            gravity: G,
            ground: true,
        },
        &initial,
    );
    let mut first_contact = None;
    for k in 0..5_000 {
        p.set_wrench(&Vector3::zeros(), &Vector3::zeros()).unwrap();
        p.step().unwrap();
        if first_contact.is_none() && p.truth().in_contact {
            first_contact = Some(k as f64 * 1e-3);
        }
    }
    let t = p.truth();
    let expect = (2.0 * 0.5 / G).sqrt();
    println!("drop: first contact at {:?} s (free-fall time {expect:.3} s), final z {:.4} m, speed {:.2e} m/s", first_contact, t.p_w.z, t.v_w.norm());
    let tc = first_contact.expect("touches the ground");
    assert!((tc - expect).abs() < 0.02);
    assert!(t.in_contact);
    assert!((t.p_w.z - resting_height()).abs() < 2e-3, "z = {}", t.p_w.z);
    assert!(t.v_w.norm() < 1e-3 && t.omega_b.norm() < 1e-2);
}

/// A paper airframe whose four rotors lose all their thrust at t = 0, 0.5 m up, over a ground
/// of `policy` (`crash` or `allowed`), flown 1 s at 1 kHz.
fn rotorless_drop_text(policy: &str) -> String {
    let faults: String = (1..=4)
        .map(|i| {
            format!("[[fault]]\nat_s = 0.0\nkind = \"rotor_thrust_loss\"\nrotor = {i}\nfraction = 1.0\n")
        })
        .collect();
    format!(
        r#"name = "drop"
duration_s = 1.0
seed = 1
[airframe]
model = "{}"
[physics]
rate_hz = 1000.0
ground = "{policy}"
[rates]
log_hz = 1000.0
[initial]
position = [0.0, 0.0, 0.5]
[controller]
kind = "fuzzy_bsmc"
[reference]
kind = "hover"
p_w = [0.0, 0.0, 0.5]
{faults}"#,
        common::paper_model_path().display()
    )
}

/// With `ground = "crash"` the fall ends at touchdown as `Crashed` on the ground, at the free
/// fall's time and speed (the hub 0.025 m below the centre of mass touches after 0.475 m, less
/// up to rapier's 2 cm prediction distance); with `ground = "allowed"` the same fall, identical
/// up to that step, touches the ground at the same instant and the flight goes on to rest there.
#[test]
fn a_crash_ground_ends_the_fall_at_touchdown_and_an_allowed_one_is_landed_on() {
    let crashed = common::fly_scenario_text(&rotorless_drop_text("crash"));
    let quadlab::outcome::Outcome::Crashed {
        t,
        vertical_speed,
        ref hit,
        vehicle,
    } = crashed.summary.outcome
    else {
        panic!("expected a crash, got {:?}", crashed.summary.outcome);
    };
    let (t_far, t_near) = (
        (2.0 * (0.5 - resting_height()) / G).sqrt(),
        (2.0 * (0.5 - resting_height() - 0.02) / G).sqrt(),
    );
    println!(
        "crash ground: hit `{hit}` at t = {t:.3} s at {vertical_speed:.3} m/s (free fall: \
         {t_near:.3}–{t_far:.3} s, g·t = {:.3} m/s)",
        G * t
    );
    assert_eq!((hit.as_str(), vehicle), ("ground", false));
    assert!(t >= t_near - 1e-3 && t <= t_far + 1e-3, "{t}");
    assert!(
        (vertical_speed + G * t).abs() < 0.01 * G * t,
        "{vertical_speed}"
    );
    assert_eq!(crashed.summary.stats.first_contact_s, Some(t));

    let landed = common::fly_scenario_text(&rotorless_drop_text("allowed"));
    let last = landed.log.records.last().unwrap();
    println!(
        "allowed ground: {:?}, first contact {:?} s, at rest z = {:.4} m, |v| = {:.2e} m/s",
        landed.summary.outcome,
        landed.summary.stats.first_contact_s,
        last.p_w.z,
        last.v_w.norm()
    );
    assert!(matches!(
        landed.summary.outcome,
        quadlab::outcome::Outcome::Completed
    ));
    assert_eq!(landed.summary.stats.first_contact_s, Some(t));
    assert!(
        (last.p_w.z - resting_height()).abs() < 0.01,
        "{}",
        last.p_w.z
    );
}

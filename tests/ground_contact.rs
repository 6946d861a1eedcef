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

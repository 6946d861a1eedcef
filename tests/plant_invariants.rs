//! The rapier plant obeys rigid-body physics: hover, free fall, τ/I, conservation of angular
//! momentum, and the rotors' gyroscopic torque with its sign.

mod common;

use nalgebra::Vector3;
use quadlab::actuation::{rotor_wrench, MotorBank, MotorKind};
use quadlab::plant::{InitialState, Plant, PlantParams};
use quadlab::sim::body_wrench;

const G: f64 = 9.81;

fn plant(dt: f64, gravity: f64, initial: InitialState) -> Plant {
    let a = common::paper_airframe();
    Plant::new(
        &a,
        &PlantParams {
            dt,
            gravity,
            ground: false,
        },
        &initial,
    )
}

fn at(z: f64) -> InitialState {
    InitialState {
        position: [0.0, 0.0, z],
        ..Default::default()
    }
}

#[test]
fn hover_speed_holds_the_body_still_for_ten_seconds() {
    let a = common::paper_airframe();
    let w_h = (a.mass_kg * G / (4.0 * a.rotor.lift_b)).sqrt();
    assert!(
        (w_h - 199.85).abs() < 0.01,
        "spec §4: ω_h = 199.85 rad/s, got {w_h}"
    );
    let mut p = plant(1e-3, G, at(1.0));
    let motors = MotorBank::new(MotorKind::Ideal, 4, a.motor, a.motor, w_h);
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        let truth = p.truth();
        let (f, t) = body_wrench(&a, &truth, &motors, &[1.0; 4], &Vector3::zeros());
        p.set_wrench(&f, &t).unwrap();
        p.step().unwrap();
        worst = worst.max((p.truth().p_w - Vector3::new(0.0, 0.0, 1.0)).norm());
    }
    println!("hover: worst displacement over 10 s = {worst:.3e} m");
    assert!(worst < 1e-4);
}

#[test]
fn free_fall_matches_half_g_t_squared_to_first_order() {
    // rapier integrates with symplectic Euler: z_n = z0 − g·dt²·n(n+1)/2, which differs from
    // ½·g·t² by ½·g·dt·t. Check the analytic value within that bound and that it halves with dt.
    let mut errors = Vec::new();
    for dt in [2e-3, 1e-3, 5e-4] {
        let mut p = plant(dt, G, at(100.0));
        let n = (2.0 / dt).round() as usize;
        for _ in 0..n {
            p.set_wrench(&Vector3::zeros(), &Vector3::zeros()).unwrap();
            p.step().unwrap();
        }
        let t = n as f64 * dt;
        let z = p.truth().p_w.z;
        let err = (z - (100.0 - 0.5 * G * t * t)).abs();
        println!(
            "free fall dt = {dt:e}: z(2 s) error {err:.4e} m (bound ½·g·dt·t = {:.4e})",
            0.5 * G * dt * t
        );
        assert!(err <= 0.5 * G * dt * t * (1.0 + 1e-6));
        assert!(
            (p.truth().v_w.z + G * t).abs() < 1e-9,
            "velocity is exact: {}",
            p.truth().v_w.z
        );
        errors.push(err);
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((ratio - 2.0).abs() < 0.05, "first order: ratio {ratio}");
    }
}

#[test]
fn pure_torque_gives_tau_over_i() {
    let a = common::paper_airframe();
    for (axis, inertia) in [
        (0, a.inertia_b[(0, 0)]),
        (1, a.inertia_b[(1, 1)]),
        (2, a.inertia_b[(2, 2)]),
    ] {
        let mut torque = Vector3::zeros();
        torque[axis] = 1e-3;
        let mut p = plant(1e-3, 0.0, at(0.0));
        for _ in 0..500 {
            p.set_wrench(&Vector3::zeros(), &torque).unwrap();
            p.step().unwrap();
        }
        let omega = p.truth().omega_b;
        let expect = torque[axis] / inertia * 0.5;
        assert!(
            ((omega[axis] - expect) / expect).abs() < 1e-9,
            "axis {axis}: {} vs {expect}",
            omega[axis]
        );
        assert!(omega.norm() - omega[axis].abs() < 1e-12);
    }
}

#[test]
fn torque_free_tumbling_conserves_world_angular_momentum() {
    let a = common::paper_airframe();
    let initial = InitialState {
        body_rates: [2.0, -1.0, 3.0],
        attitude: [0.3, -0.2, 0.1],
        ..Default::default()
    };
    let mut p = plant(1e-3, 0.0, initial);
    let momentum = |p: &Plant| {
        let t = p.truth();
        t.q_wb * (a.inertia_b * t.omega_b)
    };
    let l0 = momentum(&p);
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        p.set_wrench(&Vector3::zeros(), &Vector3::zeros()).unwrap();
        p.step().unwrap();
        worst = worst.max((momentum(&p) - l0).norm() / l0.norm());
    }
    println!("torque-free tumbling: worst relative change of world angular momentum over 10 s = {worst:.3e}");
    assert!(worst < 1e-3);
}

#[test]
fn roll_rate_with_unequal_rotors_gives_the_physical_gyroscopic_pitch_acceleration() {
    // Rotors 1, 3 (CW) at 230 rad/s, 2, 4 (CCW) at 170 rad/s: Ω̄ = ω1 − ω2 + ω3 − ω4 = 120 rad/s.
    // Physics (spec Decisions): h = Σ s·Jr·ω·z = −Jr·Ω̄·z, torque −Ω × h, so with Ω = (p, 0, 0)
    // the pitch torque is −Jr·Ω̄·p and θ̈ = −Jr·Ω̄·p/Iy (the paper prints the opposite sign).
    let a = common::paper_airframe();
    let speeds = [230.0, 170.0, 230.0, 170.0];
    let omega_bar = speeds[0] - speeds[1] + speeds[2] - speeds[3];
    let p_rate = 1.5;
    let expect = -a.rotor.inertia_jr * omega_bar * p_rate / a.inertia_b[(1, 1)];
    let dt = 1e-5;
    let initial = InitialState {
        body_rates: [p_rate, 0.0, 0.0],
        ..Default::default()
    };
    let mut p = plant(dt, 0.0, initial);
    let w = rotor_wrench(&a, &speeds, &[0.0; 4], &[1.0; 4], &p.truth().omega_b);
    // Only torques matter here: hold the thrust out so the body does not accelerate.
    p.set_wrench(&Vector3::zeros(), &w.torque_b).unwrap();
    p.step().unwrap();
    let q_dot = p.truth().omega_b.y / dt;
    println!(
        "gyroscopic pitch acceleration: measured {q_dot:.6} rad/s², expected {expect:.6} rad/s²"
    );
    assert!(expect < 0.0);
    assert!(((q_dot - expect) / expect).abs() < 0.01);
}

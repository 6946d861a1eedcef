//! The paper's airframe file loads with the published numbers and the mixer (14).

mod common;

use nalgebra::{DMatrix, Vector3};
use quadlab::actuation::{AllocationMatrix, Mixer};
use quadlab::airframe::Spin;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn paper_model_has_the_published_mass_properties() {
    let a = common::paper_airframe();
    assert!(rel(a.mass_kg, 0.486) < 1e-9, "mass {}", a.mass_kg);
    let i = a.inertia_b;
    assert!(rel(i[(0, 0)], 3.8278e-3) < 1e-9);
    assert!(rel(i[(1, 1)], 3.8278e-3) < 1e-9);
    assert!(rel(i[(2, 2)], 7.6566e-3) < 1e-9);
    for (r, c) in [(0, 1), (0, 2), (1, 2)] {
        assert_eq!(i[(r, c)], 0.0);
        assert_eq!(i[(c, r)], 0.0);
    }
    assert!(a.com_base.norm() < 1e-12);
}

#[test]
fn rotors_sit_where_the_spec_puts_them() {
    let a = common::paper_airframe();
    let expect = [
        (Vector3::new(-0.25, 0.0, 0.0), Spin::Cw),
        (Vector3::new(0.0, -0.25, 0.0), Spin::Ccw),
        (Vector3::new(0.25, 0.0, 0.0), Spin::Cw),
        (Vector3::new(0.0, 0.25, 0.0), Spin::Ccw),
    ];
    assert_eq!(a.rotors.len(), 4);
    for (r, (p, spin)) in a.rotors.iter().zip(expect) {
        assert!((r.p_b - p).norm() < 1e-12, "{} at {:?}", r.link, r.p_b);
        assert!((r.axis_b.into_inner() - Vector3::z()).norm() < 1e-12);
        assert_eq!(r.spin, spin);
    }
    assert!(rel(a.arm_length(), 0.25) < 1e-12);
    assert_eq!(a.rotor.lift_b, 2.9842e-5);
    assert_eq!(a.rotor.drag_d, 3.232e-7);
    assert_eq!(a.rotor.inertia_jr, 2.8385e-5);
    assert_eq!(a.motor.unwrap().beta0, 189.63);
    assert_eq!(a.motor.unwrap().gain_bm, 280.19);
    assert_eq!(a.motor.unwrap().voltage_max, 12.0);
    assert_eq!(
        a.aero.translational_drag,
        Vector3::new(5.567e-4, 5.567e-4, 6.354e-4)
    );
    assert!(!a.collision.is_empty());
}

#[test]
fn allocation_matrix_equals_the_papers_mixer_14() {
    let a = common::paper_airframe();
    let (b, d) = (a.rotor.lift_b, a.rotor.drag_d);
    #[rustfmt::skip]
    let paper = DMatrix::from_row_slice(4, 4, &[
        b, b, b, b,
        0.0, -b, 0.0, b,
        b, 0.0, -b, 0.0,
        d, -d, d, -d,
    ]);
    let m = AllocationMatrix::from_airframe(&a).matrix;
    assert!((&m - &paper).abs().max() < 1e-18, "{m} vs {paper}");
}

#[test]
fn mixer_round_trips_and_clips_negative_requests() {
    let a = common::paper_airframe();
    let mixer = Mixer::new(&a).unwrap();
    let u = [5.0, 0.1, -0.05, 0.01];
    let out = mixer.speeds(&u);
    assert_eq!(out.clipped, 0);
    let back = mixer.inputs(&out.speeds);
    for k in 0..4 {
        assert!(
            (back[k] - u[k]).abs() < 1e-12 * (1.0 + u[k].abs()),
            "{back:?} vs {u:?}"
        );
    }
    // The spec's inverse (§3) by hand, for rotor 1: ω1² = U1/(4b) + U3/(2b) + U4/(4d).
    let (b, d) = (a.rotor.lift_b, a.rotor.drag_d);
    let w1 = (u[0] / (4.0 * b) + u[2] / (2.0 * b) + u[3] / (4.0 * d)).sqrt();
    assert!(rel(out.speeds[0], w1) < 1e-12);
    // A yaw torque larger than the thrust allows needs negative ω² on two rotors.
    let out = mixer.speeds(&[1.0, 0.0, 0.0, 0.1]);
    assert_eq!(out.clipped, 2);
    assert_eq!(out.speeds[1], 0.0);
    assert_eq!(out.speeds[3], 0.0);
    // Asking for nothing (rotors off, a landed vehicle) is not a clip: ω² = 0 is reachable.
    let out = mixer.speeds(&[0.0; 4]);
    assert_eq!(out.clipped, 0);
    assert!(out.speeds.iter().all(|w| *w == 0.0));
}

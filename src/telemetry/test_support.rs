//! Synthetic airframes and records for the telemetry and metrics unit tests.

use super::record::{FlightInfo, StepRecord};
use crate::airframe::{
    AeroCoefficients, AirframeModel, MotorCoefficients, RotorCoefficients, RotorGeometry, Spin,
};
use crate::types::{Command, ControlDiagnostics, Reference, SensedState};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::path::PathBuf;

/// A plus-layout airframe with `n` rotors on a 0.25 m arm (numbers of the paper's vehicle).
pub(crate) fn test_airframe(n: usize) -> AirframeModel {
    let rotors = (0..n)
        .map(|i| {
            let a = std::f64::consts::PI + i as f64 * std::f64::consts::TAU / n as f64;
            RotorGeometry {
                link: format!("rotor{}", i + 1),
                p_b: Vector3::new(0.25 * a.cos(), 0.25 * a.sin(), 0.0),
                axis_b: Vector3::z_axis(),
                spin: if i % 2 == 0 { Spin::Cw } else { Spin::Ccw },
            }
        })
        .collect();
    AirframeModel {
        name: "test".into(),
        source: PathBuf::from("test.urdf"),
        mass_kg: 0.486,
        com_base: Vector3::zeros(),
        inertia_b: Matrix3::from_diagonal(&Vector3::new(3.83e-3, 3.83e-3, 7.65e-3)),
        rotors,
        rotor: RotorCoefficients {
            lift_b: 2.98e-5,
            drag_d: 3.232e-7,
            inertia_jr: 2.83e-5,
        },
        motor: Some(MotorCoefficients {
            beta0: 189.63,
            beta1: 6.0612,
            beta2: 0.0122,
            gain_bm: 280.19,
            voltage_min: 0.0,
            voltage_max: 12.0,
        }),
        first_order: Default::default(),
        aero: AeroCoefficients {
            translational_drag: Vector3::repeat(5.5670e-4),
            rotational_friction: Vector3::repeat(5.5670e-4),
        },
        collision: Vec::new(),
        visuals: Vec::new(),
        articulation: Default::default(),
    }
}

/// Flight info for `airframe` at 1 kHz.
pub(crate) fn flight_info(airframe: &AirframeModel) -> FlightInfo<'_> {
    FlightInfo {
        name: "test",
        airframe,
        physics_rate_hz: 1000.0,
        log_rate_hz: 1000.0,
        duration_s: 1.0,
        reference_path: &[],
        ground: false,
        vehicles: &[],
        attachments: false,
    }
}

/// A record full of awkward values (most need all 17 significant digits; a few are tiny,
/// subnormal or huge), derived from `t` so two records differ.
pub(crate) fn synthetic_record(t: f64, n_rotors: usize) -> StepRecord {
    let mut k = 0.0;
    let mut next = move || {
        k += 1.0;
        (t + 0.1) * k / 3.0 + 1e-7 * k * k
    };
    let mut v3 = || Vector3::new(next(), next(), next());
    let (p_w, v_w, euler, omega_b, wind_w) = (v3(), v3(), v3(), v3(), v3());
    let (s_euler, s_rates, s_p, s_v) = (v3(), v3(), v3(), v3());
    let (ref_p, ref_v, ref_a) = (v3(), v3(), v3());
    let mut rotors = || (0..n_rotors).map(|_| 200.0 + next()).collect();
    let (speeds, wanted, volts, thrusts, sensed_speeds) =
        (rotors(), rotors(), rotors(), rotors(), rotors());
    StepRecord {
        t,
        p_w,
        v_w,
        q_wb: UnitQuaternion::from_euler_angles(euler.x, euler.y, euler.z),
        euler,
        omega_b,
        sensed: SensedState {
            t,
            euler: s_euler,
            euler_rates: s_rates,
            p_w: s_p,
            v_w: s_v,
            rotor_speeds: sensed_speeds,
            bodies: Default::default(),
            joints: Default::default(),
        },
        reference: Reference {
            p_w: ref_p,
            v_w: ref_v,
            a_w: ref_a,
            yaw: 0.5 + t,
            yaw_rate: 0.1,
            yaw_accel: 0.0,
        },
        command: Command {
            u: [4.767 + t, -0.031 - t, 1e-300, -5e-324],
            rotor_speeds: None,
            diagnostics: ControlDiagnostics {
                surfaces: [0.1, -0.2, 0.3 + t, 1.0 / 3.0, -2.0 / 3.0, 1e20 / 3.0],
                roll_pitch_desired: [0.01 + t, -0.02],
                guards: Default::default(),
            },
        },
        rotor_speeds_wanted: wanted,
        rotor_speeds: speeds,
        voltages: volts,
        thrusts,
        wind_w,
        in_contact: t > 0.0,
    }
}

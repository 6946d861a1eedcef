//! Closed-loop flights on the paper's simplified model (13)/(32), ideal actuators, RK4 at 1 ms
//! with control every step (spec §11, §13.3). They validate the laws before the rapier plant.

use nalgebra::Vector3;

use super::model::tests::paper_model;
use super::testkit::{fly, settling_time, total_variation_per_s, Sample};
use super::{
    BacksteppingSmc, BsmcParams, Controller, DesiredAngleDerivatives, FuzzyBsmcParams, GyroSign,
    Pid, PidParams,
};
use crate::types::Reference;

const DT: f64 = 1e-3;
const T_END: f64 = 20.0;

/// STEP of §13.1: x = y = z = 1 m, ψ = 0.5 rad from rest, pure steps.
fn step_reference(_t: f64) -> Reference {
    Reference {
        p_w: Vector3::new(1.0, 1.0, 1.0),
        yaw: 0.5,
        ..Reference::default()
    }
}

/// HELIX of §13.1: x = sin t, y = cos t, z = 0.1 t, ψ = 0.1 t, analytic derivatives.
fn helix_reference(t: f64) -> Reference {
    Reference {
        p_w: Vector3::new(t.sin(), t.cos(), 0.1 * t),
        v_w: Vector3::new(t.cos(), -t.sin(), 0.1),
        a_w: Vector3::new(-t.sin(), -t.cos(), 0.0),
        yaw: 0.1 * t,
        yaw_rate: 0.1,
        yaw_accel: 0.0,
    }
}

struct StepReport {
    settling: [f64; 4],
    final_error: [f64; 4],
    overshoot: [f64; 4],
    tv_u1: f64,
    max_tilt_deg: f64,
}

/// State index and target of x, y, z, ψ in the STEP scenario, and their 2 % bands.
const TRACKED: [(usize, f64); 4] = [(6, 1.0), (8, 1.0), (10, 1.0), (4, 0.5)];

fn step_report(log: &[Sample]) -> StepReport {
    let last = log.last().expect("flight logged");
    StepReport {
        settling: TRACKED.map(|(i, target)| settling_time(log, i, target, 0.02 * target)),
        final_error: TRACKED.map(|(i, target)| (last.x[i] - target).abs()),
        overshoot: TRACKED
            .map(|(i, target)| log.iter().map(|s| s.x[i] - target).fold(0.0, f64::max) / target),
        tv_u1: total_variation_per_s(log, 0, T_END - 5.0),
        max_tilt_deg: log
            .iter()
            .map(|s| s.x[0].abs().max(s.x[2].abs()).to_degrees())
            .fold(0.0, f64::max),
    }
}

fn print(name: &str, r: &StepReport) {
    println!(
        "{name}: settling (2 %) x {:.3} s, y {:.3} s, z {:.3} s, ψ {:.3} s; \
         final |e| x {:.2e} m, y {:.2e} m, z {:.2e} m, ψ {:.2e} rad; overshoot x {:.2} %, \
         z {:.2} %, ψ {:.2} %; max tilt {:.2}°; U1 TV (last 5 s) {:.4e} N/s",
        r.settling[0],
        r.settling[1],
        r.settling[2],
        r.settling[3],
        r.final_error[0],
        r.final_error[1],
        r.final_error[2],
        r.final_error[3],
        100.0 * r.overshoot[0],
        100.0 * r.overshoot[2],
        100.0 * r.overshoot[3],
        r.max_tilt_deg,
        r.tv_u1
    );
}

fn fly_step(controller: &mut dyn Controller) -> StepReport {
    let log = fly(
        &paper_model(),
        GyroSign::Physical,
        controller,
        step_reference,
        T_END,
        DT,
    );
    step_report(&log)
}

#[test]
fn bsmc_flies_the_step_and_chatters() {
    let mut c = BacksteppingSmc::bsmc(paper_model(), &BsmcParams::default()).unwrap();
    let r = fly_step(&mut c);
    print("STEP BSMC", &r);
    // Spec §13.3: settling x, y 3.2 s, z 1.6 s, ψ 2.3 s; overshoot ≤ 0.5 %; ≈ 4 mm
    // chattering-induced offset; U1 switches ≈ 0.98 N per step (TV 976 N/s).
    let expected = [3.2, 3.2, 1.6, 2.3];
    for (got, want) in r.settling.iter().zip(expected) {
        assert!((got - want).abs() < 0.3, "settling {got} s, spec {want} s");
    }
    assert!(
        r.final_error.iter().all(|&e| e < 1e-2),
        "{:?}",
        r.final_error
    );
    assert!(r.overshoot.iter().all(|&o| o < 0.01), "{:?}", r.overshoot);
    assert!(r.tv_u1 > 500.0 && r.tv_u1 < 1100.0, "TV {}", r.tv_u1);
}

#[test]
fn fuzzy_bsmc_flies_the_step_without_chattering() {
    let mut c = BacksteppingSmc::fuzzy(paper_model(), &FuzzyBsmcParams::default()).unwrap();
    let r = fly_step(&mut c);
    print("STEP FSMC", &r);
    // Spec §13.3: settling x, y 3.4 s, z 1.65 s, ψ 2.4 s; no overshoot; error → 0; TV ≈ 1e-12.
    let expected = [3.4, 3.4, 1.65, 2.4];
    for (got, want) in r.settling.iter().zip(expected) {
        assert!((got - want).abs() < 0.3, "settling {got} s, spec {want} s");
    }
    assert!(
        r.final_error.iter().all(|&e| e < 1e-6),
        "{:?}",
        r.final_error
    );
    assert!(r.overshoot.iter().all(|&o| o < 1e-3), "{:?}", r.overshoot);
    assert!(r.tv_u1 < 1e-6, "TV {}", r.tv_u1);
}

fn helix_rms_and_tv(params: &FuzzyBsmcParams) -> (f64, f64) {
    let mut c = BacksteppingSmc::fuzzy(paper_model(), params).unwrap();
    let log = fly(
        &paper_model(),
        GyroSign::Physical,
        &mut c,
        helix_reference,
        T_END,
        DT,
    );
    let tail: Vec<&Sample> = log.iter().filter(|s| s.t > 5.0).collect();
    let sq: f64 = tail
        .iter()
        .map(|s| {
            let r = helix_reference(s.t).p_w;
            (Vector3::new(s.x[6], s.x[8], s.x[10]) - r).norm_squared()
        })
        .sum();
    let rms = (sq / tail.len() as f64).sqrt();
    (rms, total_variation_per_s(&log, 0, T_END - 5.0))
}

#[test]
fn fuzzy_bsmc_tracks_the_helix() {
    let (rms, tv) = helix_rms_and_tv(&FuzzyBsmcParams::default());
    println!("HELIX FSMC: position RMS (t > 5 s) {rms:.4} m; U1 TV (last 5 s) {tv:.3e} N/s");
    // Spec §13.3: RMS 2.7 cm, TV ≈ 1e-3 (smooth).
    assert!(rms > 0.015 && rms < 0.04, "RMS {rms}");
    assert!(tv < 0.1, "TV {tv}");
}

#[test]
fn pid_flies_the_step() {
    let mut c = Pid::new(paper_model(), &PidParams::default()).unwrap();
    let r = fly_step(&mut c);
    print("STEP PID", &r);
    // "Settling in a few seconds": the defaults give ≈ 2.8 s (x, y), 1.7 s (z), 1.5 s (ψ).
    assert!(r.settling.iter().all(|&t| t < 4.0), "{:?}", r.settling);
    assert!(
        r.final_error.iter().all(|&e| e < 1e-4),
        "{:?}",
        r.final_error
    );
    assert!(r.overshoot.iter().all(|&o| o < 0.05), "{:?}", r.overshoot);
}

#[test]
fn filtered_desired_derivatives_reduce_the_helix_lag() {
    // Spec §13.3 attributes the fuzzy helix error to the neglected φ̇d, θ̇d; supplying them
    // through the differentiator (ωn = 50 rad/s, spec §8) must shrink it.
    let (rms_zero, _) = helix_rms_and_tv(&FuzzyBsmcParams::default());
    let params = FuzzyBsmcParams {
        desired_angle_derivatives: DesiredAngleDerivatives::Filtered {
            natural_frequency_rad_s: 50.0,
            damping: 0.7,
        },
        ..FuzzyBsmcParams::default()
    };
    let (rms, tv) = helix_rms_and_tv(&params);
    println!("HELIX FSMC filtered φ̇d/θ̇d: position RMS {rms:.4} m (zero: {rms_zero:.4} m); U1 TV {tv:.3e} N/s");
    assert!(rms < rms_zero, "{rms} vs {rms_zero}");
    assert!(tv < 0.1, "TV {tv}");
}

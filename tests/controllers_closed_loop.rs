//! The paper's controllers flying the rapier plant through the DC motors, on sensed states.

mod common;

use quadlab::metrics::AxisMetrics;
use quadlab::runner::RunOutput;

fn axes(out: &RunOutput) -> [(&'static str, AxisMetrics); 4] {
    let m = &out.summary.metrics;
    [("x", m.x), ("y", m.y), ("z", m.z), ("psi", m.psi)]
}

fn print_step(label: &str, out: &RunOutput) {
    for (name, a) in axes(out) {
        println!(
            "{label} {name}: settling {:?} s, overshoot {:?} %, final error {:?}, rms {:?}",
            a.settling_time_s, a.overshoot_percent, a.final_error, a.rms_error
        );
    }
}

/// STEP: 2 % settling under 5 s on every axis, overshoot under 5 %, final error under 1 cm and
/// 0.01 rad.
fn assert_step_spec(label: &str, out: &RunOutput) {
    assert!(
        out.summary.outcome.is_completed(),
        "{label}: {}",
        out.summary.outcome
    );
    print_step(label, out);
    for (name, a) in axes(out) {
        let settle = a.settling_time_s.unwrap_or(f64::INFINITY);
        assert!(settle < 5.0, "{label} {name}: settling {settle} s");
        assert!(
            a.overshoot_percent.unwrap_or(f64::INFINITY) < 5.0,
            "{label} {name}: overshoot {:?}",
            a.overshoot_percent
        );
        // 1 cm on x, y, z; 0.01 rad on ψ.
        let fe = a.final_error.unwrap_or(f64::INFINITY).abs();
        assert!(fe < 0.01, "{label} {name}: final error {fe}");
    }
}

#[test]
fn bsmc_and_fuzzy_bsmc_reach_the_step_set_point() {
    assert_step_spec("BSMC", &common::fly_scenario("paper_step_bsmc.toml", &[]));
    assert_step_spec(
        "fuzzy BSMC",
        &common::fly_scenario("paper_step_fuzzy.toml", &[]),
    );
}

#[test]
fn both_track_the_helix_within_five_centimetres() {
    for (label, file) in [
        ("BSMC", "paper_helix_bsmc.toml"),
        ("fuzzy BSMC", "paper_helix_fuzzy.toml"),
    ] {
        let out = common::fly_scenario(file, &[]);
        assert!(out.summary.outcome.is_completed());
        let rms = out.summary.metrics.position_rms_error.unwrap();
        println!(
            "{label} helix: position RMS error over t > 5 s = {:.2} cm",
            rms * 100.0
        );
        assert!(rms < 0.05, "{label}: {rms} m");
    }
}

#[test]
fn bsmc_chatters_at_least_a_hundred_times_more_than_fuzzy_bsmc() {
    let bsmc = common::fly_scenario("paper_step_bsmc.toml", &[]);
    let fuzzy = common::fly_scenario("paper_step_fuzzy.toml", &[]);
    let (cb, cf) = (
        &bsmc.summary.metrics.chattering,
        &fuzzy.summary.metrics.chattering,
    );
    let u1 = (cb.u_tv_per_s[0].unwrap(), cf.u_tv_per_s[0].unwrap());
    println!("U1 total variation per second (last 5 s, every physics step): BSMC {:.3e} N/s, fuzzy {:.3e} N/s, ratio {:.3e}", u1.0, u1.1, u1.0 / u1.1);
    assert!(u1.0 >= 100.0 * u1.1);
    for i in 0..4 {
        let (b, f) = (
            cb.rotor_speed_tv_per_s[i].unwrap(),
            cf.rotor_speed_tv_per_s[i].unwrap(),
        );
        println!(
            "rotor {} speed TV/s: BSMC {b:.3e} rad/s², fuzzy {f:.3e} rad/s², ratio {:.3e}",
            i + 1,
            b / f
        );
        assert!(b >= 100.0 * f);
    }
    // The chattering is real switching, not a slow drift: BSMC's U1 moves by at least 10 N/s.
    assert!(u1.0 > 10.0);
}

#[test]
fn fuzzy_bsmc_converges_with_noisy_delayed_sensors() {
    let out = common::fly_scenario("noisy_sensors_fuzzy.toml", &[]);
    assert!(out.summary.outcome.is_completed());
    print_step("fuzzy BSMC, noisy sensors + 5 ms delay", &out);
    for (name, a) in axes(&out) {
        let fe = a.final_error.unwrap().abs();
        assert!(fe < 0.05, "{name}: final error {fe}");
    }
}

#[test]
fn pid_baseline_flies_the_step() {
    let out = common::fly_scenario("paper_step_fuzzy.toml", &["controller.kind=pid"]);
    assert!(out.summary.outcome.is_completed());
    print_step("PID", &out);
    // Stated tolerance for the baseline: settles (2 %) within 6 s, overshoot under 10 %, final
    // error under 1 cm / 0.01 rad.
    for (name, a) in axes(&out) {
        assert!(a.settling_time_s.unwrap_or(f64::INFINITY) < 6.0, "{name}");
        assert!(
            a.overshoot_percent.unwrap_or(f64::INFINITY) < 10.0,
            "{name}"
        );
        assert!(a.final_error.unwrap().abs() < 0.01, "{name}");
    }
}

/// With 20 % more mass than the controller believes, the missing weight is a constant
/// disturbance of 0.2·g = 1.96 m/s² in z. The spec's k_z = 1 m/s² is below it, so both laws
/// converge to an equilibrium *offset* (predicted above and checked here); raising k_z to
/// 2.5 m/s² removes BSMC's offset and shrinks fuzzy BSMC's to its boundary-layer value.
#[test]
fn heavier_plant_with_the_nominal_controller_still_converges() {
    let delta = 0.2 * 9.81;
    for (file, fuzzy) in [
        ("paper_step_bsmc.toml", false),
        ("paper_step_fuzzy.toml", true),
    ] {
        for k in [1.0, 2.5] {
            let gains = if fuzzy {
                format!("controller.gains.z={{alpha = 3.0, q = 3.0, k = {k}, boundary_layer = 0.5, r = 0.5}}")
            } else {
                format!("controller.gains.z={{alpha = 3.0, q = 3.0, k = {k}}}")
            };
            let out = common::fly_scenario(file, &["mismatch.mass=1.2", &gains]);
            assert!(out.summary.outcome.is_completed());
            let z_err = out.summary.metrics.z.final_error.unwrap();
            let offset = common::predicted_z_offset(fuzzy, k, delta);
            // Converged: over the last 2 s z stays within 2 mm of where it ends (BSMC chatters
            // around its equilibrium, so the instantaneous speed is not zero).
            let tail: Vec<f64> = out
                .log
                .records
                .iter()
                .filter(|r| r.t > 18.0)
                .map(|r| r.p_w.z)
                .collect();
            let spread = tail
                .iter()
                .fold(0.0f64, |m, z| m.max((z - tail[tail.len() - 1]).abs()));
            println!("{file}, +20 % mass, k_z = {k}: z offset {z_err:.4} m, predicted −{offset:.4} m, spread over the last 2 s {spread:.1e} m");
            assert!(spread < 2e-3, "converged: spread {spread}");
            assert!(
                (z_err + offset).abs() < 0.1 * offset + 2e-3,
                "offset {z_err} vs predicted −{offset}"
            );
            for (name, a) in axes(&out).into_iter().filter(|(n, _)| *n != "z") {
                assert!(
                    a.final_error.unwrap().abs() < 0.01,
                    "{file} {name}: {:?}",
                    a.final_error
                );
            }
        }
    }
}

#[test]
fn the_controller_flies_on_what_it_senses_not_on_the_truth() {
    // A constant 0.3 m position bias on x: a controller on sensed states settles where the
    // *measurement* reads 1 m, i.e. the true x settles at 0.7 m.
    let out = common::fly_scenario(
        "paper_step_fuzzy.toml",
        &["sensors.position.bias=[0.3, 0.0, 0.0]", "rates.log_hz=100"],
    );
    let x_final = out.log.records.last().unwrap().p_w.x;
    println!("true x with a +0.3 m sensed bias: {x_final:.4} m");
    assert!((x_final - 0.7).abs() < 0.01);
}

//! Statistical and determinism tests of the Dryden term. The long runs print their figures
//! (`cargo test --lib wind:: -- --nocapture`).

use super::*;

const SIGMA: [f64; 3] = [1.5, 1.0, 0.6];
const LENGTH_M: [f64; 3] = [2.5, 2.5, 1.5];
const AIRSPEED_MPS: f64 = 10.0;
const DIRECTION_RAD: f64 = 0.7;

fn test_params() -> DrydenParameters {
    DrydenParameters {
        w20_mps: 10.0,
        direction_rad: DIRECTION_RAD,
        airspeed_mps: Some(AIRSPEED_MPS),
        sigma_uvw_mps: Some(SIGMA),
        length_uvw_m: Some(LENGTH_M),
    }
}

/// Analytic normalised autocorrelation of the Dryden forms at lag `lag_s` for time scale `t_s`.
fn rho_analytic(component: usize, lag_s: f64, t_s: f64) -> f64 {
    let s = lag_s / t_s;
    if component == 0 {
        (-s).exp()
    } else {
        (1.0 - s / 2.0) * (-s).exp()
    }
}

/// Lag (in units of T) where the analytic autocorrelation falls to 1/e: 1 for u; the root of
/// (1 − s/2) e^{−s} = e^{−1} (≈ 0.625) for v and w, found by bisection.
fn crossing_analytic(component: usize) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rho_analytic(component, mid, 1.0) > (-1.0f64).exp() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Flies a hovering vehicle through the term for `duration_s` at step `dt_s` and returns the
/// [u, v, w] components (projected on the test's own axes) every `every` steps.
fn sample_uvw(dt_s: f64, duration_s: f64, every: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut wind = Dryden::new(test_params(), seed);
    let (s, c) = DIRECTION_RAD.sin_cos();
    let (e_u, e_v) = (Vector3::new(c, s, 0.0), Vector3::new(-s, c, 0.0));
    let p_w = Vector3::new(0.0, 0.0, 10.0);
    let n = (duration_s / dt_s).round() as usize;
    (0..n)
        .map(|k| wind.velocity(k as f64 * dt_s, &p_w))
        .step_by(every)
        .map(|v| [v.dot(&e_u), v.dot(&e_v), v.z])
        .collect()
}

struct Stats {
    mean: [f64; 3],
    sigma: [f64; 3],
    /// Lag where the measured autocorrelation crosses 1/e, in units of T = L/V.
    crossing: [f64; 3],
    /// max |ρ_measured − ρ_analytic| over lags 0..3T.
    max_rho_error: [f64; 3],
    /// Correlation coefficient of u with v at zero lag.
    uv_correlation: f64,
}

fn stats(x: &[[f64; 3]], sample_s: f64) -> Stats {
    let n = x.len() as f64;
    let mean: [f64; 3] = std::array::from_fn(|c| x.iter().map(|s| s[c]).sum::<f64>() / n);
    let var: [f64; 3] =
        std::array::from_fn(|c| x.iter().map(|s| (s[c] - mean[c]).powi(2)).sum::<f64>() / n);
    let rho = |c: usize, lag: usize| {
        x.iter()
            .zip(&x[lag..])
            .map(|(a, b)| (a[c] - mean[c]) * (b[c] - mean[c]))
            .sum::<f64>()
            / n
            / var[c]
    };
    let mut crossing = [f64::NAN; 3];
    let mut max_rho_error = [0.0f64; 3];
    for c in 0..3 {
        let t_s = LENGTH_M[c] / AIRSPEED_MPS;
        let max_lag = (3.0 * t_s / sample_s).ceil() as usize;
        let r: Vec<f64> = (0..=max_lag).map(|k| rho(c, k)).collect();
        for (k, rk) in r.iter().enumerate() {
            let err = (rk - rho_analytic(c, k as f64 * sample_s, t_s)).abs();
            max_rho_error[c] = max_rho_error[c].max(err);
        }
        let target = (-1.0f64).exp();
        if let Some(k) = r.windows(2).position(|w| w[0] >= target && w[1] < target) {
            let frac = (r[k] - target) / (r[k] - r[k + 1]);
            crossing[c] = (k as f64 + frac) * sample_s / t_s;
        }
    }
    let uv = x
        .iter()
        .map(|s| (s[0] - mean[0]) * (s[1] - mean[1]))
        .sum::<f64>()
        / n
        / (var[0] * var[1]).sqrt();
    Stats {
        mean,
        sigma: var.map(f64::sqrt),
        crossing,
        max_rho_error,
        uv_correlation: uv,
    }
}

fn check_stats(label: &str, st: &Stats, rho_tolerance: f64) {
    for c in 0..3 {
        let name = ["u", "v", "w"][c];
        let want_crossing = crossing_analytic(c);
        println!(
            "{label} {name}: mean {:+.4} m/s, σ {:.4} (want {:.4}, {:+.2} %), 1/e lag {:.4} T \
             (want {:.4} T, {:+.2} %), max |Δρ| over 0..3T {:.4}",
            st.mean[c],
            st.sigma[c],
            SIGMA[c],
            100.0 * (st.sigma[c] / SIGMA[c] - 1.0),
            st.crossing[c],
            want_crossing,
            100.0 * (st.crossing[c] / want_crossing - 1.0),
            st.max_rho_error[c],
        );
        assert!(
            (st.sigma[c] / SIGMA[c] - 1.0).abs() < 0.10,
            "{label} σ_{name}"
        );
        assert!(
            (st.crossing[c] / want_crossing - 1.0).abs() < 0.10,
            "{label} 1/e lag of {name}"
        );
        assert!(st.max_rho_error[c] < rho_tolerance, "{label} ρ_{name}");
        assert!(st.mean[c].abs() < 0.1 * SIGMA[c], "{label} mean of {name}");
    }
    println!("{label} corr(u, v) = {:+.4}", st.uv_correlation);
    assert!(
        st.uv_correlation.abs() < 0.05,
        "{label} u and v independent"
    );
}

#[test]
fn dryden_sigma_and_correlation_length_at_1khz() {
    // 2000 s = 8000 T_u: the standard error of σ is ~1 % and of ρ(τ) ~0.01.
    let x = sample_uvw(1e-3, 2000.0, 10, 7);
    check_stats("1 kHz", &stats(&x, 10e-3), 0.05);
}

#[test]
fn dryden_statistics_do_not_depend_on_the_step() {
    let fine = stats(&sample_uvw(0.5e-3, 2000.0, 20, 11), 10e-3);
    let coarse = stats(&sample_uvw(2e-3, 2000.0, 5, 11), 10e-3);
    check_stats("2 kHz", &fine, 0.05);
    check_stats("500 Hz", &coarse, 0.05);
    for c in 0..3 {
        let ratio = fine.sigma[c] / coarse.sigma[c];
        println!("σ(2 kHz) / σ(500 Hz), component {c}: {ratio:.4}");
        assert!((ratio - 1.0).abs() < 0.05);
    }
    // A step of T/5 (u) and T/3 (w): an exactly sampled process keeps σ and ρ(one step);
    // holding noise of variance 1/dt over the step would not.
    let dt = 0.05;
    let x = sample_uvw(dt, 4000.0, 1, 13);
    let st = stats(&x, dt);
    for c in 0..3 {
        let t_s = LENGTH_M[c] / AIRSPEED_MPS;
        let n = x.len() as f64;
        let lag1 = x
            .iter()
            .zip(&x[1..])
            .map(|(a, b)| (a[c] - st.mean[c]) * (b[c] - st.mean[c]))
            .sum::<f64>()
            / n
            / st.sigma[c].powi(2);
        let want = rho_analytic(c, dt, t_s);
        println!(
            "20 Hz component {c}: σ {:.4} (want {:.4}), ρ(dt) {lag1:.4} (want {want:.4})",
            st.sigma[c], SIGMA[c]
        );
        assert!((st.sigma[c] / SIGMA[c] - 1.0).abs() < 0.05);
        assert!((lag1 - want).abs() < 0.02);
    }
}

#[test]
fn same_seed_same_sequence_different_seed_different() {
    let run = |seed: u64| -> Vec<Vector3<f64>> {
        let mut wind = Dryden::new(test_params(), seed);
        (0..5000)
            .map(|k| wind.velocity(f64::from(k) * 1e-3, &Vector3::new(0.0, 0.0, 3.0)))
            .collect()
    };
    let a = run(1);
    assert_eq!(a, run(1), "bitwise identical for the same seed");
    let b = run(2);
    let differing = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert_eq!(differing, a.len(), "every sample differs for another seed");
}

#[test]
fn reset_replays_and_repeated_time_does_not_advance() {
    let mut wind = Dryden::new(test_params(), 5);
    let p_w = Vector3::new(1.0, 2.0, 3.0);
    let first: Vec<_> = (0..100)
        .map(|k| wind.velocity(f64::from(k) * 1e-3, &p_w))
        .collect();
    let again = wind.velocity(99e-3, &p_w);
    assert_eq!(again, first[99], "same t, same value");
    // No noise drawn either: the sequence goes on as if the repeat had not been asked for.
    let next = wind.velocity(100e-3, &p_w);
    let mut straight = Dryden::new(test_params(), 5);
    let want = (0..=100)
        .map(|k| straight.velocity(f64::from(k) * 1e-3, &p_w))
        .last();
    assert_eq!(
        Some(next),
        want,
        "a repeated instant left the random stream alone"
    );
    wind.reset();
    let replay: Vec<_> = (0..100)
        .map(|k| wind.velocity(f64::from(k) * 1e-3, &p_w))
        .collect();
    assert_eq!(first, replay);
}

#[test]
fn mil_f_8785c_intensities_and_scales() {
    // At 1000 ft the low-altitude form meets the high-altitude one: L = 1000 ft, isotropic σ.
    let top = mil_f_8785c_low_altitude(10.0, 1000.0 * M_PER_FT);
    assert!(top.sigma_mps.iter().all(|s| (s - 1.0).abs() < 1e-12));
    assert!(top.length_m.iter().all(|l| (l - 304.8).abs() < 1e-9));
    // At 100 ft = 30.48 m: σ_u/σ_w = 1/0.2593^0.4 = 1.71585, L_u = 100/0.2593^1.2 = 505.17 ft.
    let mid = mil_f_8785c_low_altitude(10.0, 30.48);
    assert!((mid.sigma_mps[2] - 1.0).abs() < 1e-12);
    assert!((mid.sigma_mps[0] - 1.71585).abs() < 1e-4);
    assert_eq!(mid.sigma_mps[0], mid.sigma_mps[1]);
    assert!((mid.length_m[0] / M_PER_FT - 505.17).abs() < 0.01);
    assert!((mid.length_m[2] - 30.48).abs() < 1e-12, "L_w = h");
    // Clamped at the ground and for a non-finite altitude.
    let ground = mil_f_8785c_low_altitude(10.0, DRYDEN_MIN_ALTITUDE_M);
    assert_eq!(mil_f_8785c_low_altitude(10.0, -4.0), ground);
    assert_eq!(mil_f_8785c_low_altitude(10.0, f64::NAN), ground);
    assert_eq!(mil_f_8785c_low_altitude(10.0, 2000.0), top);
}

#[test]
fn intensity_follows_the_vehicle_altitude() {
    // Same seed, same (overridden) length scales, different altitudes: the filters see the same
    // noise and time scales, so every sample differs by exactly the ratio of the σ's.
    let params = DrydenParameters {
        length_uvw_m: Some(LENGTH_M),
        sigma_uvw_mps: None,
        ..test_params()
    };
    let (low, high) = (5.0, 100.0);
    let (s_low, s_high) = (
        mil_f_8785c_low_altitude(10.0, low).sigma_mps,
        mil_f_8785c_low_altitude(10.0, high).sigma_mps,
    );
    let mut a = Dryden::new(params, 3);
    let mut b = Dryden::new(params, 3);
    for k in 0..1000 {
        let t = f64::from(k) * 1e-3;
        let va = a.velocity(t, &Vector3::new(0.0, 0.0, low));
        let vb = b.velocity(t, &Vector3::new(0.0, 0.0, high));
        assert!((va.z * s_high[2] - vb.z * s_low[2]).abs() < 1e-12);
        let horizontal = va.xy().norm();
        assert!((vb.xy().norm() - horizontal * s_high[0] / s_low[0]).abs() < 1e-12);
    }
}

#[test]
fn default_airspeed_has_a_floor() {
    let calm = DrydenParameters {
        w20_mps: 0.2,
        direction_rad: 0.0,
        airspeed_mps: None,
        sigma_uvw_mps: None,
        length_uvw_m: None,
    };
    assert_eq!(calm.airspeed(), DRYDEN_MIN_AIRSPEED_MPS);
    assert_eq!(
        DrydenParameters {
            w20_mps: 7.0,
            ..calm
        }
        .airspeed(),
        7.0
    );
}

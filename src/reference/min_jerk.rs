//! The minimum-jerk (quintic) blend: the rest-to-rest motion that minimises ∫ jerk² dt.

/// The normalised quintic `σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵` and its first two derivatives with respect
/// to τ, for τ clamped to [0, 1]. `σ(0) = 0`, `σ(1) = 1`, and `σ'`, `σ''` vanish at both ends, so
/// segments joined at rest have continuous position, velocity and acceleration.
pub fn min_jerk(tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    (
        t3 * (10.0 - 15.0 * t + 6.0 * t2),
        30.0 * t2 * (1.0 - 2.0 * t + t2),
        60.0 * t * (1.0 - 3.0 * t + 2.0 * t2),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_are_exact_and_at_rest() {
        assert_eq!(min_jerk(0.0), (0.0, 0.0, 0.0));
        assert_eq!(min_jerk(1.0), (1.0, 0.0, 0.0));
        assert_eq!(min_jerk(-3.0), (0.0, 0.0, 0.0));
        assert_eq!(min_jerk(4.0), (1.0, 0.0, 0.0));
        let (s, ds, dds) = min_jerk(0.5);
        assert_eq!(s, 0.5);
        assert_eq!(ds, 1.875); // peak speed: 15/8 of the mean
        assert_eq!(dds, 0.0);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = 1e-5;
        for i in 1..100 {
            let t = i as f64 / 100.0;
            let (_, ds, dds) = min_jerk(t);
            let d1 = (min_jerk(t + h).0 - min_jerk(t - h).0) / (2.0 * h);
            let d2 = (min_jerk(t + h).1 - min_jerk(t - h).1) / (2.0 * h);
            // Truncation h²·σ'''/6 with |σ'''| ≤ 60, |σ''''| ≤ 360: below 1e-8.
            assert!((d1 - ds).abs() < 1e-8, "τ={t}: {d1} vs {ds}");
            assert!((d2 - dds).abs() < 1e-8, "τ={t}: {d2} vs {dds}");
        }
    }
}

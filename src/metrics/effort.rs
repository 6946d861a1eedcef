//! Control effort and actuator saturation.

use super::series::Series;

/// `∫ x² dt` by the trapezoidal rule, unit of x² · s (N²·s for U1); `None` when empty.
///
/// Defined as an energy-like integral rather than mean |u| because it weighs large excursions
/// (and hence switching) more, and adds up across time windows. A single sample spans no time
/// and integrates to 0.
pub fn integral_of_square(s: Series<'_>) -> Option<f64> {
    if s.is_empty() {
        return None;
    }
    let (t, x) = (s.t(), s.x());
    let sum = t
        .windows(2)
        .zip(x.windows(2))
        .map(|(t, x)| 0.5 * (x[0] * x[0] + x[1] * x[1]) * (t[1] - t[0]))
        .sum();
    Some(sum)
}

/// Number of samples with `x ≤ threshold` (NaN samples are not counted).
///
/// With the threshold at a driver's lower voltage limit (which it clamps to exactly) this
/// counts the samples a motor was saturated low.
pub fn count_at_or_below(x: &[f64], threshold: f64) -> u64 {
    x.iter().filter(|&&v| v <= threshold).count() as u64
}

/// Number of samples with `x ≥ threshold` (NaN samples are not counted).
pub fn count_at_or_above(x: &[f64], threshold: f64) -> u64 {
    x.iter().filter(|&&v| v >= threshold).count() as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::MetricsError;

    #[test]
    fn integral_of_a_constant_and_of_a_ramp() -> Result<(), MetricsError> {
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
        let c = vec![2.0; t.len()];
        let i = integral_of_square(Series::new(&t, &c)?).unwrap_or(f64::NAN);
        assert!((i - 4.0).abs() < 1e-12, "{i}");
        // ∫0^1 t² dt = 1/3; trapezoid error is dt²/6 = 1.7e-7.
        let i = integral_of_square(Series::new(&t, &t)?).unwrap_or(f64::NAN);
        assert!((i - 1.0 / 3.0).abs() < 2e-7, "{i}");
        assert_eq!(integral_of_square(Series::new(&[], &[])?), None);
        Ok(())
    }

    #[test]
    fn counts_include_the_limits() {
        let v = [0.0, 0.5, 12.0, 11.999, f64::NAN, 12.0];
        assert_eq!(count_at_or_below(&v, 0.0), 1);
        assert_eq!(count_at_or_above(&v, 12.0), 2);
    }
}

//! Tracking error and attitude excursion: RMS, max |e|, mean, tilt.

use super::series::MetricsError;
use std::f64::consts::{PI, TAU};

fn check_lengths(x: &[f64], x_ref: &[f64]) -> Result<(), MetricsError> {
    if x.len() == x_ref.len() {
        Ok(())
    } else {
        Err(MetricsError::LengthMismatch {
            what: "reference",
            expected: x.len(),
            got: x_ref.len(),
        })
    }
}

/// The tracking error `e_k = x_k − x_ref,k`, same unit as `x`.
pub fn tracking_error(x: &[f64], x_ref: &[f64]) -> Result<Vec<f64>, MetricsError> {
    check_lengths(x, x_ref)?;
    Ok(x.iter().zip(x_ref).map(|(a, r)| a - r).collect())
}

/// The tracking error of an angle, wrapped into [−π, π), rad.
///
/// Euler angles are reported in (−π, π] while a yaw reference may ramp past π (the helix's
/// ψ_d = 0.1 t does after 31 s); the plain difference would then jump by 2π.
pub fn angle_tracking_error(x: &[f64], x_ref: &[f64]) -> Result<Vec<f64>, MetricsError> {
    check_lengths(x, x_ref)?;
    Ok(x.iter()
        .zip(x_ref)
        .map(|(a, r)| wrap_angle(a - r))
        .collect())
}

/// `a` wrapped into [−π, π), rad.
pub fn wrap_angle(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Root mean square `sqrt(Σ e_k² / n)`, same unit as `e`; `None` when empty.
///
/// A sample mean, not a time integral: with the uniform log of a flight the two agree, and the
/// sample mean needs no times. Take a window first (e.g. `series.since(5.0).x()` to leave out
/// the helix's initial transient).
pub fn rms(e: &[f64]) -> Option<f64> {
    (!e.is_empty()).then(|| (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt())
}

/// Largest `|e_k|`, same unit as `e`; `None` when empty, NaN if any sample is NaN.
pub fn max_abs(e: &[f64]) -> Option<f64> {
    max_or_nan(e.iter().map(|v| v.abs()))
}

/// The largest value, NaN if any value is NaN; `None` when empty. `f64::max` would skip a NaN
/// and hide a diverged sample.
pub(super) fn max_or_nan(values: impl Iterator<Item = f64>) -> Option<f64> {
    values.reduce(|m, v| {
        if m.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            m.max(v)
        }
    })
}

/// Sample mean `Σ e_k / n`; `None` when empty.
pub fn mean(e: &[f64]) -> Option<f64> {
    (!e.is_empty()).then(|| e.iter().sum::<f64>() / e.len() as f64)
}

/// Tilt of the body z axis from the world z axis for roll `phi` and pitch `theta` (ZYX), rad.
///
/// Equal to `acos(cos φ · cos θ)`, computed as `atan2(√(sin²φ + cos²φ·sin²θ), cos φ · cos θ)`
/// (the horizontal and vertical parts of the body z axis in the world) so that small tilts keep
/// full precision, where acos near 1 loses half the digits. Independent of yaw.
pub fn tilt_angle(phi: f64, theta: f64) -> f64 {
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    (sp * sp + cp * cp * st * st).sqrt().atan2(cp * ct)
}

/// Largest [`tilt_angle`] over paired roll and pitch samples, rad; `None` when empty.
pub fn peak_tilt(phi: &[f64], theta: &[f64]) -> Result<Option<f64>, MetricsError> {
    check_lengths(phi, theta)?;
    let tilts: Vec<f64> = phi
        .iter()
        .zip(theta)
        .map(|(&p, &t)| tilt_angle(p, t))
        .collect();
    Ok(max_abs(&tilts))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_of_a_sine_is_amplitude_over_root_two() {
        // 3 whole periods of a 2 Hz sine at 1 kHz.
        let a = 0.7;
        let e: Vec<f64> = (0..1500)
            .map(|k| a * (TAU * 2.0 * k as f64 * 1e-3).sin())
            .collect();
        let r = rms(&e).unwrap_or(f64::NAN);
        assert!((r - a / 2f64.sqrt()).abs() < 1e-12, "rms = {r}");
        assert!((max_abs(&e).unwrap_or(0.0) - a).abs() < 1e-6);
        assert!(mean(&e).is_some_and(|m| m.abs() < 1e-12));
    }

    #[test]
    fn empty_is_none_and_nan_propagates() {
        assert_eq!(rms(&[]), None);
        assert_eq!(max_abs(&[]), None);
        assert!(max_abs(&[1.0, f64::NAN, 3.0]).is_some_and(f64::is_nan));
        assert!(rms(&[1.0, f64::NAN]).is_some_and(f64::is_nan));
        assert_eq!(max_abs(&[-4.0, 3.0]), Some(4.0));
    }

    #[test]
    fn yaw_error_wraps() -> Result<(), MetricsError> {
        let e = angle_tracking_error(&[-3.1, 0.2], &[3.1, 0.1])?;
        assert!((e[0] - (TAU - 6.2)).abs() < 1e-12 && (e[1] - 0.1).abs() < 1e-12);
        assert_eq!(tracking_error(&[2.0], &[0.5])?, vec![1.5]);
        assert!(tracking_error(&[2.0], &[]).is_err());
        assert_eq!(wrap_angle(PI), -PI);
        Ok(())
    }

    #[test]
    fn tilt_matches_acos_form_and_single_axes() -> Result<(), MetricsError> {
        for (p, t) in [
            (0.3, 0.0),
            (0.0, -0.4),
            (0.2, 0.25),
            (-1.0, 0.7),
            (1e-9, 0.0),
        ] {
            let acos_form = (f64::cos(p) * f64::cos(t)).acos();
            assert!((tilt_angle(p, t) - acos_form).abs() < 1e-8, "{p} {t}");
        }
        assert!((tilt_angle(0.3, 0.0) - 0.3).abs() < 1e-15);
        assert!((tilt_angle(1e-9, 0.0) - 1e-9).abs() < 1e-24);
        assert_eq!(
            peak_tilt(&[0.1, -0.3], &[0.0, 0.0])?,
            Some(tilt_angle(-0.3, 0.0))
        );
        Ok(())
    }
}

//! Desired roll and pitch from the virtual inputs `Ux`, `Uy` — (47) and the non-singular form of
//! (48) — and the optional filtered differentiator that supplies `φ̇d, φ̈d, θ̇d, θ̈d` (spec A4).

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use super::error::check;
use super::ControlError;

/// Desired roll/pitch extracted from the wanted thrust direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesiredRollPitch {
    /// φ_d, rad.
    pub roll: f64,
    /// θ_d, rad.
    pub pitch: f64,
    /// How many of the two arcsin arguments had to be clipped into [−1, 1].
    pub clipped: u64,
}

/// Inverts (34) for `φ_d`, `θ_d` at the measured yaw `ψ` (spec §8, A3).
///
/// From (34): `Ux sψ − Uy cψ = sφ` and `Ux cψ + Uy sψ = cφ sθ`, so
/// `φd = asin(Ux sψ − Uy cψ)` (47) and `θd = asin((Ux cψ + Uy sψ)/cos φd)` — the printed (48)
/// divides by `cos ψ` and is singular at ψ = ±π/2; this form is the same wherever (48) is defined.
/// Each argument is clipped to [−1, 1] (counted): a request for more horizontal acceleration than
/// the thrust can give is met with the largest tilt instead of a NaN.
pub fn desired_roll_pitch(ux: f64, uy: f64, yaw: f64) -> DesiredRollPitch {
    let (s_psi, c_psi) = yaw.sin_cos();
    let mut clipped = 0;
    let mut clip = |arg: f64| {
        // NaN passes through: a broken state must not turn into a level attitude. cos φd never
        // reaches 0 (asin(±1) = ±π/2 has cos ≈ 6e-17), so the division below stays finite or ±∞.
        if arg.abs() > 1.0 {
            clipped += 1;
            arg.clamp(-1.0, 1.0)
        } else {
            arg
        }
    };
    let roll = clip(ux * s_psi - uy * c_psi).asin();
    let pitch = clip((ux * c_psi + uy * s_psi) / roll.cos()).asin();
    DesiredRollPitch {
        roll,
        pitch,
        clipped,
    }
}

/// Where the law gets `φ̇d, φ̈d, θ̇d, θ̈d` from (spec A4; the paper never defines them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DesiredAngleDerivatives {
    /// All zero: the quasi-static, time-scale-separation assumption (default).
    #[default]
    Zero,
    /// A second-order filter `ÿ = ωn²(φd − y) − 2ζωn ẏ` on each of φd, θd; its ẏ and ÿ are used.
    /// The spec warns this is harmful with `sign()` (it differentiates the chattering).
    Filtered {
        /// ωn, rad/s (the spec suggests ≈ 50).
        natural_frequency_rad_s: f64,
        /// ζ, dimensionless.
        damping: f64,
    },
}

impl DesiredAngleDerivatives {
    /// Checks the filter parameters; `path` names this option in the scenario.
    pub fn validate(&self, path: &str) -> Result<(), ControlError> {
        if let DesiredAngleDerivatives::Filtered {
            natural_frequency_rad_s,
            damping,
        } = *self
        {
            check::positive(
                &format!("{path}.natural_frequency_rad_s"),
                natural_frequency_rad_s,
            )?;
            check::positive(&format!("{path}.damping"), damping)?;
        }
        Ok(())
    }
}

/// First and second derivative of one desired angle, rad/s and rad/s².
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AngleDerivatives {
    /// First derivative.
    pub rate: f64,
    /// Second derivative.
    pub accel: f64,
}

/// The filtered differentiator of one signal: state `[y, ẏ]` of `ÿ = ωn²(u − y) − 2ζωn ẏ`,
/// advanced by the trapezoidal (Tustin) rule so it stays stable at any control period.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DerivativeFilter {
    a: Matrix2<f64>,
    b: Vector2<f64>,
    state: Option<Vector2<f64>>,
    last_input: f64,
}

impl DerivativeFilter {
    pub(crate) fn new(natural_frequency_rad_s: f64, damping: f64) -> Self {
        let w = natural_frequency_rad_s;
        Self {
            a: Matrix2::new(0.0, 1.0, -w * w, -2.0 * damping * w),
            b: Vector2::new(0.0, w * w),
            state: None,
            last_input: 0.0,
        }
    }

    /// Advances the filter by `dt` to the new input `u` and returns its derivative estimates.
    /// The first call starts the filter at rest on `u` (no derivative kick); `dt ≤ 0` holds it.
    pub(crate) fn update(&mut self, dt: f64, u: f64) -> AngleDerivatives {
        let x = match self.state {
            None => Vector2::new(u, 0.0),
            Some(x) if dt.is_nan() || dt <= 0.0 => x,
            Some(x) => {
                let i = Matrix2::identity();
                let half = self.a * (0.5 * dt);
                // (I − A dt/2) is invertible for every dt > 0: its determinant is
                // 1 + ζωn dt + (ωn dt/2)² > 0.
                let lhs = (i - half).try_inverse().unwrap_or(i);
                lhs * ((i + half) * x + self.b * (0.5 * dt * (u + self.last_input)))
            }
        };
        self.state = Some(x);
        self.last_input = u;
        let xdot = self.a * x + self.b * u;
        AngleDerivatives {
            rate: x.y,
            accel: xdot.y,
        }
    }

    pub(crate) fn reset(&mut self) {
        self.state = None;
        self.last_input = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// (34): the horizontal thrust direction of attitude (φ, θ, ψ).
    fn ux_uy(phi: f64, theta: f64, psi: f64) -> (f64, f64) {
        let (sf, cf) = phi.sin_cos();
        let (st, _) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        (cf * st * cp + sf * sp, cf * st * sp - sf * cp)
    }

    #[test]
    fn extraction_inverts_34_including_yaw_at_plus_minus_half_pi() {
        let yaws = [
            0.0,
            0.5,
            -2.5,
            FRAC_PI_2,
            -FRAC_PI_2,
            FRAC_PI_2 - 1e-9,
            FRAC_PI_2 + 1e-9,
            -FRAC_PI_2 + 1e-7,
            3.1,
        ];
        for &psi in &yaws {
            for &phi in &[-0.6, -0.1, 0.0, 0.2, 0.7] {
                for &theta in &[-0.5, 0.0, 0.05, 0.4] {
                    let (ux, uy) = ux_uy(phi, theta, psi);
                    let d = desired_roll_pitch(ux, uy, psi);
                    assert_eq!(d.clipped, 0);
                    assert!((d.roll - phi).abs() < 1e-12, "ψ={psi} φ={phi}: {}", d.roll);
                    assert!(
                        (d.pitch - theta).abs() < 1e-12,
                        "ψ={psi} θ={theta}: {}",
                        d.pitch
                    );
                }
            }
        }
    }

    #[test]
    fn impossible_requests_are_clipped_and_counted() {
        let d = desired_roll_pitch(0.0, -3.0, 0.0);
        assert_eq!(d.roll, FRAC_PI_2);
        assert_eq!(d.clipped, 1);
        let d = desired_roll_pitch(2.0, 0.0, 0.0);
        assert_eq!((d.roll, d.pitch, d.clipped), (0.0, FRAC_PI_2, 1));
        // The other way: the largest tilt towards the request, not away from it.
        let d = desired_roll_pitch(0.0, 3.0, 0.0);
        assert_eq!((d.roll, d.clipped), (-FRAC_PI_2, 1));
        let d = desired_roll_pitch(-2.0, 0.0, 0.0);
        assert_eq!((d.roll, d.pitch, d.clipped), (0.0, -FRAC_PI_2, 1));
        // Exactly the largest tilt is feasible: met, not counted as a clip.
        let d = desired_roll_pitch(0.0, -1.0, 0.0);
        assert_eq!((d.roll, d.clipped), (FRAC_PI_2, 0));
        let d = desired_roll_pitch(1.0, 0.0, 0.0);
        assert_eq!((d.roll, d.pitch, d.clipped), (0.0, FRAC_PI_2, 0));
        let d = desired_roll_pitch(f64::NAN, 0.0, 0.0);
        assert!(d.roll.is_nan(), "NaN input must not be hidden");
    }

    #[test]
    fn filter_tracks_derivatives_of_a_slow_sine() {
        let (w, dt) = (1.0, 1e-3);
        let mut f = DerivativeFilter::new(50.0, 1.0);
        let mut worst: f64 = 0.0;
        for k in 0..5000 {
            let t = k as f64 * dt;
            let d = f.update(dt, (w * t).sin());
            if t > 1.0 {
                // First-order lag of a critically damped filter: 2ζ/ωn = 0.04 s, so ≈ 4 % of
                // the derivative amplitude.
                worst = worst.max((d.rate - w * (w * t).cos()).abs());
            }
        }
        assert!(worst < 0.05, "rate error {worst}");
    }

    #[test]
    fn filter_starts_at_rest_and_reset_clears_it() {
        let mut f = DerivativeFilter::new(50.0, 0.7);
        assert_eq!(f.update(0.0, 0.3), AngleDerivatives::default());
        let moved = f.update(1e-2, 0.5);
        assert!(moved.rate > 0.0);
        f.reset();
        assert_eq!(f.update(1e-2, 0.9), AngleDerivatives::default());
    }

    #[test]
    fn a_backward_or_nan_step_holds_the_filter() {
        let mut f = DerivativeFilter::new(50.0, 0.7);
        f.update(0.0, 0.0);
        let moving = f.update(1e-2, 0.4);
        assert!(moving.rate > 0.0);
        // Time that did not advance moves nothing: the same rate, and a NaN step (a broken
        // clock) does not poison the estimates that follow.
        for dt in [-1e-2, f64::NAN, 0.0] {
            let held = f.update(dt, 0.4);
            assert_eq!(held.rate, moving.rate, "dt = {dt}");
            assert!(held.accel.is_finite(), "dt = {dt}");
        }
        assert!(f.update(1e-2, 0.4).rate.is_finite());
    }

    #[test]
    fn filter_is_stable_at_a_coarse_period() {
        let mut f = DerivativeFilter::new(50.0, 0.7);
        f.update(0.0, 0.0);
        let mut d = AngleDerivatives::default();
        for _ in 0..2000 {
            d = f.update(0.1, 1.0); // ωn·dt = 5: explicit Euler would blow up
        }
        assert!(d.rate.abs() < 1e-9 && d.accel.abs() < 1e-6, "{d:?}");
    }
}

//! A periodic wind, for frequency-response style disturbance tests.

use super::WindField;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// `v(t) = amplitude_w · sin(2π·frequency_hz·t + phase_rad)`, uniform in space.
///
/// One scalar phase for all three axes: the disturbance is a single direction oscillating, which
/// is what a disturbance-rejection test wants; sum two terms for an elliptical one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// Peak air velocity, world frame, m/s.
    pub amplitude_w: Vector3<f64>,
    /// Frequency, Hz. Must stay below the physics Nyquist frequency (checked by
    /// [`build_wind`](super::build_wind)).
    pub frequency_hz: f64,
    /// Phase at `t = 0`, rad (0 → the wind starts at zero and rises).
    #[serde(default)]
    pub phase_rad: f64,
}

impl WindField for Sinusoid {
    fn velocity(&mut self, t: f64, _p_w: &Vector3<f64>) -> Vector3<f64> {
        self.amplitude_w * (TAU * self.frequency_hz * t + self.phase_rad).sin()
    }

    fn reset(&mut self) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinusoid_values_at_quarter_periods() {
        let a = Vector3::new(2.0, 0.0, -1.0);
        let mut wind = Sinusoid {
            amplitude_w: a,
            frequency_hz: 0.5,
            phase_rad: 0.0,
        };
        let p = Vector3::zeros();
        // Period 2 s: 0, +peak, 0, −peak.
        assert!(wind.velocity(0.0, &p).norm() < 1e-12);
        assert!((wind.velocity(0.5, &p) - a).norm() < 1e-12);
        assert!(wind.velocity(1.0, &p).norm() < 1e-12);
        assert!((wind.velocity(1.5, &p) + a).norm() < 1e-12);
        wind.phase_rad = std::f64::consts::FRAC_PI_2;
        assert!((wind.velocity(0.0, &p) - a).norm() < 1e-12, "phase shifts");
    }
}

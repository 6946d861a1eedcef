//! The discrete "1 − cosine" gust of MIL-F-8785C §3.7.4, optionally with a plateau.

use super::WindField;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A discrete gust: `peak_w · g(t)` with a shape `g` rising smoothly from 0 to 1 and back.
///
/// With `τ = t − start_s`, `d = duration_s`, `h = hold_s`:
///
/// ```text
/// g = ½(1 − cos(2π τ / d))          0 ≤ τ ≤ d/2          (rise)
/// g = 1                             d/2 < τ ≤ d/2 + h    (hold)
/// g = ½(1 − cos(2π (τ − h) / d))    d/2 + h < τ ≤ d + h  (fall)
/// g = 0                             otherwise
/// ```
///
/// With `hold_s = 0` (the default) this is the classic 1-cosine gust of full width `duration_s`,
/// peaking at mid-duration; a positive hold gives the MIL "rise–hold–fall" gust whose rise and
/// fall each take `duration_s / 2`. The shape and its first derivative are continuous, so the
/// gust excites the vehicle without the infinite jerk of a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OneMinusCosine {
    /// Time the gust begins, s.
    pub start_s: f64,
    /// Full width of the 1-cosine (rise plus fall, plateau excluded), s. Must be > 0.
    pub duration_s: f64,
    /// Air velocity at the top of the gust, world frame, m/s.
    pub peak_w: Vector3<f64>,
    /// Time held at the peak between rise and fall, s. Must be ≥ 0.
    #[serde(default)]
    pub hold_s: f64,
}

impl OneMinusCosine {
    /// Time the gust is over, s: `start_s + duration_s + hold_s`.
    pub fn end_s(&self) -> f64 {
        self.start_s + self.duration_s + self.hold_s
    }

    /// The shape `g(t) ∈ [0, 1]` defined on the type.
    pub fn shape(&self, t: f64) -> f64 {
        let tau = t - self.start_s;
        let (d, h) = (self.duration_s, self.hold_s);
        if !(0.0..=d + h).contains(&tau) {
            0.0
        } else if tau <= 0.5 * d {
            0.5 * (1.0 - (TAU * tau / d).cos())
        } else if tau <= 0.5 * d + h {
            1.0
        } else {
            0.5 * (1.0 - (TAU * (tau - h) / d).cos())
        }
    }
}

impl WindField for OneMinusCosine {
    fn velocity(&mut self, t: f64, _p_w: &Vector3<f64>) -> Vector3<f64> {
        self.peak_w * self.shape(t)
    }

    fn reset(&mut self) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gust(hold_s: f64) -> OneMinusCosine {
        OneMinusCosine {
            start_s: 2.0,
            duration_s: 4.0,
            peak_w: Vector3::new(6.0, -2.0, 1.0),
            hold_s,
        }
    }

    #[test]
    fn one_minus_cosine_shape() {
        let mut g = gust(0.0);
        let p = Vector3::zeros();
        assert_eq!(g.velocity(1.99, &p), Vector3::zeros(), "before start");
        assert!(g.velocity(2.0, &p).norm() < 1e-12, "zero at start");
        assert!(
            (g.velocity(4.0, &p) - g.peak_w).norm() < 1e-12,
            "peak at mid"
        );
        assert!(g.velocity(6.0, &p).norm() < 1e-12, "zero at end");
        assert_eq!(g.velocity(6.01, &p), Vector3::zeros(), "after end");
        // Quarter width: ½(1 − cos(π/2)) = ½.
        assert!((g.shape(3.0) - 0.5).abs() < 1e-12);
        // Symmetric about the peak, and never above it.
        for k in 0..=400 {
            let s = 0.01 * f64::from(k) - 2.0;
            assert!((g.shape(4.0 + s) - g.shape(4.0 - s)).abs() < 1e-12);
            assert!(g.shape(4.0 + s) <= 1.0);
        }
    }

    #[test]
    fn shape_is_continuous_with_and_without_hold() {
        for hold in [0.0, 1.5] {
            let g = gust(hold);
            let dt = 1e-4;
            // Max jump between neighbouring samples over the whole gust: a continuous function
            // with bounded slope π/d moves at most (π/d)·dt per sample.
            let max_jump = (0..=100_000)
                .map(|k| 1.5 + f64::from(k) * dt)
                .map(|t| (g.shape(t + dt) - g.shape(t)).abs())
                .fold(0.0, f64::max);
            let bound = std::f64::consts::PI / g.duration_s * dt * 1.001;
            println!("hold {hold} s: max sample-to-sample jump {max_jump:.3e} (bound {bound:.3e})");
            assert!(max_jump <= bound, "jump {max_jump} > {bound}");
        }
    }

    #[test]
    fn hold_plateau_sits_between_rise_and_fall() {
        let g = gust(1.5);
        assert_eq!(g.end_s(), 7.5);
        assert!((g.shape(4.0) - 1.0).abs() < 1e-12, "top of the rise");
        assert_eq!(g.shape(4.75), 1.0, "held");
        assert_eq!(g.shape(5.5), 1.0, "end of hold");
        assert!((g.shape(6.5) - 0.5).abs() < 1e-12, "half-way down the fall");
        assert!(g.shape(7.5).abs() < 1e-12, "zero at end");
    }
}

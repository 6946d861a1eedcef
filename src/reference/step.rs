//! A pure step, as in the paper's step responses (Figs. 7, 12; spec §13.1 STEP).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::error::{finite, ReferenceError};
use super::Trajectory;
use crate::types::Reference;

/// `initial` before `start_time_s`, the target from then on. Derivatives are zero throughout:
/// the step is not smoothed, so the controller sees the full error at once (what the paper
/// simulates). For a flyable transition use [`super::Waypoints`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Target position, world frame, m.
    pub p_w: Vector3<f64>,
    /// Target yaw, rad.
    #[serde(default)]
    pub yaw: f64,
    /// Time of the step, s (the target holds from this instant on).
    #[serde(default)]
    pub start_time_s: f64,
    /// Position before the step, world frame, m.
    #[serde(default)]
    pub initial_p_w: Vector3<f64>,
    /// Yaw before the step, rad.
    #[serde(default)]
    pub initial_yaw: f64,
}

impl Step {
    /// Checks that every number is finite.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        finite(
            "reference",
            [
                ("p_w[0]", self.p_w.x),
                ("p_w[1]", self.p_w.y),
                ("p_w[2]", self.p_w.z),
                ("yaw", self.yaw),
                ("start_time_s", self.start_time_s),
                ("initial_p_w[0]", self.initial_p_w.x),
                ("initial_p_w[1]", self.initial_p_w.y),
                ("initial_p_w[2]", self.initial_p_w.z),
                ("initial_yaw", self.initial_yaw),
            ],
        )
    }
}

impl Trajectory for Step {
    fn at(&self, t: f64) -> Reference {
        let (p_w, yaw) = if t >= self.start_time_s {
            (self.p_w, self.yaw)
        } else {
            (self.initial_p_w, self.initial_yaw)
        };
        Reference {
            p_w,
            yaw,
            ..Reference::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switches_at_the_start_time_with_zero_derivatives() {
        let s = Step {
            p_w: Vector3::new(1.0, 1.0, 1.0),
            yaw: 0.5,
            start_time_s: 2.0,
            initial_p_w: Vector3::new(0.0, 0.0, 0.5),
            initial_yaw: -0.1,
        };
        let before = s.at(1.999);
        assert_eq!((before.p_w, before.yaw), (s.initial_p_w, -0.1));
        for t in [2.0, 10.0] {
            let r = s.at(t);
            assert_eq!((r.p_w, r.yaw), (s.p_w, 0.5));
            assert_eq!((r.v_w, r.a_w), (Vector3::zeros(), Vector3::zeros()));
            assert_eq!((r.yaw_rate, r.yaw_accel), (0.0, 0.0));
        }
    }
}

//! Hold a point.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::error::{finite, ReferenceError};
use super::Trajectory;
use crate::types::Reference;

/// Hover at `p_w` with yaw `yaw`; all derivatives zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hover {
    /// Position, world frame, m.
    pub p_w: Vector3<f64>,
    /// Yaw, rad.
    #[serde(default)]
    pub yaw: f64,
}

impl Hover {
    /// Checks that every number is finite.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        finite(
            "reference",
            [
                ("p_w[0]", self.p_w.x),
                ("p_w[1]", self.p_w.y),
                ("p_w[2]", self.p_w.z),
                ("yaw", self.yaw),
            ],
        )
    }
}

impl Trajectory for Hover {
    fn at(&self, _t: f64) -> Reference {
        Reference {
            p_w: self.p_w,
            yaw: self.yaw,
            ..Reference::default()
        }
    }
}

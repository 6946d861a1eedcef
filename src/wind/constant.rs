//! A steady, uniform wind.

use super::WindField;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The same air velocity everywhere, always: the mean wind a gust or turbulence rides on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constant {
    /// Air velocity, world frame (ENU), m/s.
    pub velocity_w: Vector3<f64>,
}

impl Constant {
    /// A steady wind of `velocity_w` (world, m/s).
    pub fn new(velocity_w: Vector3<f64>) -> Self {
        Self { velocity_w }
    }
}

impl WindField for Constant {
    fn velocity(&mut self, _t: f64, _p_w: &Vector3<f64>) -> Vector3<f64> {
        self.velocity_w
    }

    fn reset(&mut self) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_is_constant_everywhere() {
        let v = Vector3::new(3.0, -1.0, 0.25);
        let mut wind = Constant::new(v);
        for (t, p) in [(0.0, 0.0), (1.5, 10.0), (1e4, -3.0)] {
            assert_eq!(wind.velocity(t, &Vector3::new(p, p, p)), v);
        }
    }
}

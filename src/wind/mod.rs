//! (placeholder until the wind models land)
use nalgebra::Vector3;
/// Placeholder.
pub trait WindField: Send {
    /// Placeholder.
    fn velocity(&mut self, t: f64, p_w: &Vector3<f64>) -> Vector3<f64>;
}

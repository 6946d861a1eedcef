//! (placeholder until the references land)
use crate::types::Reference;
/// Placeholder.
pub trait Trajectory: Send + Sync {
    /// Placeholder.
    fn at(&self, t: f64) -> Reference;
}

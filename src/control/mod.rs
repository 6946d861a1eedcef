//! (placeholder until the controllers land)
use crate::types::{Command, Reference, SensedState};
/// Placeholder.
pub trait Controller: Send {
    /// Placeholder.
    fn update(&mut self, t: f64, sensed: &SensedState, reference: &Reference) -> Command;
    /// Placeholder.
    fn reset(&mut self);
}

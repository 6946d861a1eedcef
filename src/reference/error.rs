//! Errors of reference construction, named by the scenario field.

/// A reference could not be built from its configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// A number is out of range or not finite. `field` is the scenario path, e.g.
    /// `reference.waypoints[2].time_s`.
    #[error("{field} = {value} must be {requirement}")]
    InvalidValue {
        /// Path of the offending field.
        field: String,
        /// The value found.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// Waypoint times must increase strictly.
    #[error(
        "reference.waypoints[{index}].time_s = {time_s} must be greater than the previous \
         waypoint's {previous_s}"
    )]
    TimesNotIncreasing {
        /// Index of the offending waypoint.
        index: usize,
        /// Its time, s.
        time_s: f64,
        /// The previous waypoint's time, s.
        previous_s: f64,
    },
    /// A waypoint list needs at least one waypoint.
    #[error("reference.waypoints must hold at least one waypoint")]
    NoWaypoints,
}

/// Checks that every listed number is finite.
pub(crate) fn finite<const N: usize>(
    prefix: &str,
    fields: [(&str, f64); N],
) -> Result<(), ReferenceError> {
    for (name, value) in fields {
        if !value.is_finite() {
            return Err(ReferenceError::InvalidValue {
                field: format!("{prefix}.{name}"),
                value,
                requirement: "finite",
            });
        }
    }
    Ok(())
}

//! Timed fault events injected into a flight.

use serde::{Deserialize, Serialize};

/// What goes wrong.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultKind {
    /// Rotor `rotor` (1-based) loses `fraction` of its thrust (a damaged propeller).
    RotorThrustLoss {
        /// 1-based rotor number.
        rotor: usize,
        /// Fraction of thrust lost, in [0, 1].
        fraction: f64,
    },
    /// Motor `rotor` (1-based) freezes at its current speed.
    MotorStuck {
        /// 1-based rotor number.
        rotor: usize,
    },
    /// The sensors hold their last measurement for `duration_s`.
    SensorDropout {
        /// s.
        duration_s: f64,
    },
    /// The sensors report NaN from then on.
    SensorNan,
}

/// A fault and when it happens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    /// Simulation time of the fault, s.
    pub at_s: f64,
    /// What happens.
    #[serde(flatten)]
    pub kind: FaultKind,
}

impl std::fmt::Display for FaultKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FaultKind::RotorThrustLoss { rotor, fraction } => {
                write!(
                    f,
                    "rotor {rotor} loses {:.0} % of its thrust",
                    fraction * 100.0
                )
            }
            FaultKind::MotorStuck { rotor } => write!(f, "motor {rotor} stuck"),
            FaultKind::SensorDropout { duration_s } => {
                write!(f, "sensors drop out for {duration_s} s")
            }
            FaultKind::SensorNan => write!(f, "sensors report NaN"),
        }
    }
}

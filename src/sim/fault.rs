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

/// A fault and when it happens. In TOML one `[[fault]]` table: `at_s`, `kind` and the kind's
/// fields side by side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "FaultEntry", into = "FaultEntry")]
pub struct Fault {
    /// Simulation time of the fault, s.
    pub at_s: f64,
    /// What happens.
    pub kind: FaultKind,
}

/// The flat TOML form of a [`Fault`] (serde cannot combine a flattened tagged enum with
/// `deny_unknown_fields`, so the table is read through this and converted).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum FaultEntry {
    RotorThrustLoss {
        at_s: f64,
        rotor: usize,
        fraction: f64,
    },
    MotorStuck {
        at_s: f64,
        rotor: usize,
    },
    SensorDropout {
        at_s: f64,
        duration_s: f64,
    },
    SensorNan {
        at_s: f64,
    },
}

impl From<FaultEntry> for Fault {
    fn from(e: FaultEntry) -> Fault {
        match e {
            FaultEntry::RotorThrustLoss {
                at_s,
                rotor,
                fraction,
            } => Fault {
                at_s,
                kind: FaultKind::RotorThrustLoss { rotor, fraction },
            },
            FaultEntry::MotorStuck { at_s, rotor } => Fault {
                at_s,
                kind: FaultKind::MotorStuck { rotor },
            },
            FaultEntry::SensorDropout { at_s, duration_s } => Fault {
                at_s,
                kind: FaultKind::SensorDropout { duration_s },
            },
            FaultEntry::SensorNan { at_s } => Fault {
                at_s,
                kind: FaultKind::SensorNan,
            },
        }
    }
}

impl From<Fault> for FaultEntry {
    fn from(f: Fault) -> FaultEntry {
        let at_s = f.at_s;
        match f.kind {
            FaultKind::RotorThrustLoss { rotor, fraction } => FaultEntry::RotorThrustLoss {
                at_s,
                rotor,
                fraction,
            },
            FaultKind::MotorStuck { rotor } => FaultEntry::MotorStuck { at_s, rotor },
            FaultKind::SensorDropout { duration_s } => {
                FaultEntry::SensorDropout { at_s, duration_s }
            }
            FaultKind::SensorNan => FaultEntry::SensorNan { at_s },
        }
    }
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

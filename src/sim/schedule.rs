//! Rates of the flight's parts, each a whole divisor of the physics rate (like Drake's periodic
//! update events: declared once, not scattered `if i % n == 0` in a loop).

use serde::{Deserialize, Serialize};

/// The declared rates, Hz.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rates {
    /// Physics (rapier step, motors, wind), Hz.
    pub physics_hz: f64,
    /// Controller updates, Hz.
    pub control_hz: f64,
    /// Sensor samples, Hz.
    pub sensor_hz: f64,
    /// Logged steps, Hz.
    pub log_hz: f64,
}

/// A rate that does not fit the physics rate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RateError {
    /// Not a finite positive number.
    #[error("{name} = {value} Hz must be a finite number > 0")]
    NotPositive {
        /// Field name.
        name: &'static str,
        /// Value given.
        value: f64,
    },
    /// Does not divide the physics rate.
    #[error("{name} = {value} Hz does not divide the physics rate {physics} Hz (the ratio must be a whole number)")]
    NotDivisor {
        /// Field name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// The physics rate.
        physics: f64,
    },
}

/// Steps between updates of each part.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// Physics steps between controller updates.
    pub control_every: u64,
    /// Physics steps between sensor samples.
    pub sensor_every: u64,
    /// Physics steps between logged records.
    pub log_every: u64,
}

impl Rates {
    /// Checks the rates and turns them into step counts.
    pub fn schedule(&self) -> Result<Schedule, RateError> {
        let physics = self.physics_hz;
        if !(physics.is_finite() && physics > 0.0) {
            return Err(RateError::NotPositive {
                name: "physics_hz",
                value: physics,
            });
        }
        let every = |name: &'static str, value: f64| -> Result<u64, RateError> {
            if !(value.is_finite() && value > 0.0) {
                return Err(RateError::NotPositive { name, value });
            }
            let ratio = physics / value;
            let whole = ratio.round();
            if whole < 1.0 || (ratio - whole).abs() > 1e-9 * ratio {
                return Err(RateError::NotDivisor {
                    name,
                    value,
                    physics,
                });
            }
            Ok(whole as u64)
        };
        Ok(Schedule {
            control_every: every("control_hz", self.control_hz)?,
            sensor_every: every("sensor_hz", self.sensor_hz)?,
            log_every: every("log_hz", self.log_hz)?,
        })
    }

    /// The physics timestep, s.
    pub fn dt(&self) -> f64 {
        1.0 / self.physics_hz
    }
}

impl Schedule {
    /// Whether the controller updates at step `k`.
    pub fn control_due(&self, k: u64) -> bool {
        k.is_multiple_of(self.control_every)
    }
    /// Whether the sensors sample at step `k`.
    pub fn sensor_due(&self, k: u64) -> bool {
        k.is_multiple_of(self.sensor_every)
    }
    /// Whether step `k` is logged.
    pub fn log_due(&self, k: u64) -> bool {
        k.is_multiple_of(self.log_every)
    }
}

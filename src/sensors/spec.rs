//! What a sensor suite is asked to do (serde, straight from the scenario's `[sensors]`).

use serde::{Deserialize, Serialize};

/// Imperfections of a three-axis channel. All zero: an ideal channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelSpec {
    /// White-noise standard deviation per sample, in the channel's unit.
    pub noise_std: f64,
    /// Constant bias per axis, in the channel's unit.
    pub bias: [f64; 3],
    /// Bias random-walk intensity, unit/√s (the bias drifts by `σ·√Δt·N(0,1)` per sample).
    pub bias_walk_std: f64,
    /// Quantisation step, in the channel's unit (0: none).
    pub quantization: f64,
}

/// Imperfections of the rotor-speed measurement (ESC telemetry), rad/s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RotorSpeedSpec {
    /// White-noise standard deviation, rad/s.
    pub noise_std: f64,
    /// Quantisation step, rad/s.
    pub quantization: f64,
}

/// The whole suite. Units: position m, velocity m/s, attitude rad, euler_rates rad/s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorSpec {
    /// Position of the centre of mass, world, m.
    pub position: ChannelSpec,
    /// Velocity, world, m/s.
    pub velocity: ChannelSpec,
    /// ZYX Euler angles, rad.
    pub attitude: ChannelSpec,
    /// Euler-angle rates, rad/s.
    pub euler_rates: ChannelSpec,
    /// Rotor speeds, rad/s.
    pub rotor_speed: RotorSpeedSpec,
    /// Measurement delay, s; must be a whole number of physics steps.
    pub delay_s: f64,
}

impl SensorSpec {
    /// Every imperfection is zero.
    pub fn is_ideal(&self) -> bool {
        *self == SensorSpec::default()
    }
}

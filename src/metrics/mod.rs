//! Flight metrics: tracking error, step response, chattering, effort, saturation, tilt.
//!
//! Everything here is a pure function of sampled signals. Functions that need only values take
//! `&[f64]` ([`rms`], [`max_abs`], [`mean`]); functions that need time take a [`Series`],
//! which pairs times with values and is checked once at construction (equal lengths, finite and
//! strictly increasing times). Windows are taken with [`Series::since`] and [`Series::last`].
//!
//! Units are those of the signal (SI: m, rad, N, N·m, rad/s, V); times are in s. Errors are
//! always *measured − wanted* (`e = x − x_ref`); yaw errors are wrapped into [−π, π).
//!
//! **Undefined is `None`, broken is NaN.** A metric that has no meaning for its input (an empty
//! window, a step of size zero) is `None`. Non-finite samples propagate into the result, so a
//! diverged flight never shows a flattering number; [`FlightMetrics`] stores such results as
//! `None` because JSON has no NaN, and the flight's outcome says why.
//!
//! **Chattering needs every physics step.** A sign()-based sliding-mode controller switches with
//! period 2·dt; a log taken every 2nd or 10th step aliases that switching into a near-constant
//! and the chattering measures read almost zero. Log at the physics rate when they matter.
//!
//! The [`FlightMetrics`] summary of one flight is computed from a
//! [`FlightLog`](crate::telemetry::FlightLog) by [`FlightMetrics::from_log`].

mod chattering;
mod effort;
mod flight;
mod series;
mod step;
mod tracking;

pub use chattering::{
    spectral_power_above, total_variation, total_variation_rate, SpectralPower,
    DEFAULT_CHATTERING_WINDOW_S,
};
pub use effort::{count_at_or_above, count_at_or_below, integral_of_square};
pub use flight::{AxisMetrics, ChatteringMetrics, FlightMetrics, MetricsOptions, RotorSaturation};
pub use series::{MetricsError, Series};
pub use step::{final_error, overshoot_percent, settling_time, Step, DEFAULT_SETTLING_BAND};
pub use tracking::{
    angle_tracking_error, max_abs, mean, peak_tilt, rms, tilt_angle, tracking_error, wrap_angle,
};

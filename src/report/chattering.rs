//! The chattering index of one flight: total variation per second and high-frequency power of
//! U1..U4 and of every rotor speed, over the last seconds of the flight.
//!
//! Two measures because each misleads alone. TV/s counts every wiggle, so a fast but smooth
//! manoeuvre also scores; the power above a cutoff isolates what no flight manoeuvre of these
//! references can produce (the references move at ≤ 1 rad/s, the loops at ≤ 10 1/s, so
//! anything above 50 Hz is switching). The *fraction* of power above the cutoff is reported but
//! not used alone: it is relative to the signal's own power, so a signal that is constant up to
//! rounding (white noise) can have a large fraction of a negligible power, and a chattering
//! signal riding on a slow oscillation a small fraction of a large one.

use crate::metrics::{
    spectral_power_above, tilt_angle, total_variation_rate, MetricsError, Series,
};
use crate::telemetry::FlightLog;
use serde::Serialize;

/// Chattering is measured over the last this many seconds: the transients of both references
/// are over by then (STEP settles in < 4 s, HELIX locks on in < 5 s).
pub const CHATTERING_WINDOW_S: f64 = 5.0;

/// Power above this frequency counts as chattering, Hz. sign() switching at 1 kHz sits at
/// 500 Hz (period 2·dt); the slowest loop pole is 1.5 1/s and the fastest 10 1/s.
pub const CHATTERING_CUTOFF_HZ: f64 = 50.0;

/// Chattering measures of one signal over the window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SignalChattering {
    /// Total variation per second, signal unit per s.
    pub tv_per_s: f64,
    /// RMS of the part of the de-meaned signal above the cutoff, signal unit.
    pub hf_rms: f64,
    /// Fraction of the de-meaned signal's power above the cutoff, in [0, 1].
    pub hf_fraction: f64,
}

/// The chattering of U1..U4 and of each actual rotor speed.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ChatteringIndex {
    /// U1, U2, U3 (N) and U4 (N·m).
    pub u: [SignalChattering; 4],
    /// Actual rotor speeds, rad/s.
    pub rotor_speeds: Vec<SignalChattering>,
    /// Largest tilt over the window, rad. Chattering that the motors filter can still show
    /// as a slow attitude limit cycle; at STEP's hover this is 0 without one.
    pub late_peak_tilt_rad: f64,
}

impl ChatteringIndex {
    /// Measures `log` over its last [`CHATTERING_WINDOW_S`] seconds.
    pub fn from_log(log: &FlightLog) -> Result<Self, MetricsError> {
        let t = log.times();
        let measure = |x: Vec<f64>| -> Result<SignalChattering, MetricsError> {
            let window = Series::new(&t, &x)?.last(CHATTERING_WINDOW_S);
            let power = spectral_power_above(window, CHATTERING_CUTOFF_HZ)?;
            Ok(SignalChattering {
                tv_per_s: total_variation_rate(window).unwrap_or(f64::NAN),
                hf_rms: power.above_cutoff.sqrt(),
                hf_fraction: power.fraction_above,
            })
        };
        let mut u = [SignalChattering::default(); 4];
        for (i, slot) in u.iter_mut().enumerate() {
            *slot = measure(log.column(|r| r.command.u[i]))?;
        }
        let rotor_speeds = (0..log.rotor_count())
            .map(|i| measure(log.rotor_column(|r| &r.rotor_speeds, i)))
            .collect::<Result<_, _>>()?;
        let t_from = t.last().map_or(0.0, |t| t - CHATTERING_WINDOW_S);
        let late_peak_tilt_rad = log
            .records
            .iter()
            .filter(|r| r.t >= t_from)
            .map(|r| tilt_angle(r.euler.x, r.euler.y))
            .fold(0.0, f64::max);
        Ok(Self {
            u,
            rotor_speeds,
            late_peak_tilt_rad,
        })
    }

    /// The largest TV/s over the rotors, rad/s².
    pub fn max_rotor_tv_per_s(&self) -> f64 {
        self.rotor_speeds
            .iter()
            .map(|s| s.tv_per_s)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The smallest TV/s over the rotors, rad/s².
    pub fn min_rotor_tv_per_s(&self) -> f64 {
        self.rotor_speeds
            .iter()
            .map(|s| s.tv_per_s)
            .fold(f64::INFINITY, f64::min)
    }
}

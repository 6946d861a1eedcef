//! The metrics of one flight, computed from its in-memory log.

use super::chattering::{total_variation_rate, DEFAULT_CHATTERING_WINDOW_S};
use super::effort::{count_at_or_above, count_at_or_below, integral_of_square};
use super::series::{MetricsError, Series};
use super::step::{final_error, overshoot_percent, settling_time, Step, DEFAULT_SETTLING_BAND};
use super::tracking::{angle_tracking_error, max_abs, peak_tilt, rms, tracking_error};
use crate::telemetry::{FlightLog, StepRecord};
use crate::types::GuardCounts;
use serde::{Deserialize, Serialize};

/// How to read a flight: what the reference was and which windows to use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricsOptions {
    /// `Some(t)` when the reference is a step at `t` s: settling time and overshoot are then
    /// computed. `None` for a tracking reference (helix, waypoints), where they mean nothing.
    pub step_time_s: Option<f64>,
    /// RMS and max errors use samples with `t ≥` this, s (5 s leaves out the helix's start).
    pub error_window_start_s: f64,
    /// Final error is the mean error over the last this many seconds, s.
    pub final_window_s: f64,
    /// Chattering is measured over the last this many seconds, s.
    pub chattering_window_s: f64,
    /// Settling band as a fraction of the step size (0.02 for 2 %).
    pub settling_band: f64,
    /// Steps smaller than this (m or rad) get no settling time or overshoot: an axis the
    /// reference did not move has no step to settle from.
    pub min_step_size: f64,
    /// Motor voltages at or below this count as saturated low, V.
    pub voltage_min: f64,
    /// Motor voltages at or above this count as saturated high, V.
    pub voltage_max: f64,
    /// Wanted rotor speeds at or below this count as clipped to zero by the mixer, rad/s.
    pub speed_zero_threshold: f64,
}

impl Default for MetricsOptions {
    /// A tracking flight, errors over the whole record, the paper's 0–12 V motor driver.
    fn default() -> Self {
        Self {
            step_time_s: None,
            error_window_start_s: 0.0,
            final_window_s: 1.0,
            chattering_window_s: DEFAULT_CHATTERING_WINDOW_S,
            settling_band: DEFAULT_SETTLING_BAND,
            min_step_size: 1e-6,
            voltage_min: 0.0,
            voltage_max: 12.0,
            speed_zero_threshold: 0.0,
        }
    }
}

impl MetricsOptions {
    /// Defaults for a step reference applied at `t_step` s.
    pub fn step(t_step: f64) -> Self {
        Self {
            step_time_s: Some(t_step),
            ..Self::default()
        }
    }

    /// Defaults for a tracking reference, errors counted from `error_window_start_s` s.
    pub fn tracking(error_window_start_s: f64) -> Self {
        Self {
            error_window_start_s,
            ..Self::default()
        }
    }
}

/// Tracking and step-response metrics of one axis (x, y, z in m; ψ in rad).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AxisMetrics {
    /// RMS of `x − x_ref` over the error window, axis unit.
    pub rms_error: Option<f64>,
    /// Largest `|x − x_ref|` over the error window, axis unit.
    pub max_abs_error: Option<f64>,
    /// Mean of `x − x_ref` over the final window, axis unit (signed).
    pub final_error: Option<f64>,
    /// Settling time from the step, s (step references only).
    pub settling_time_s: Option<f64>,
    /// Overshoot, % of the step size (step references only).
    pub overshoot_percent: Option<f64>,
}

/// Total variation per second over the chattering window.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChatteringMetrics {
    /// Window length asked for, s (the whole record if shorter).
    pub window_s: f64,
    /// TV/s of U1, U2, U3 (N/s) and U4 (N·m/s).
    pub u_tv_per_s: [Option<f64>; 4],
    /// TV/s of each actual rotor speed, rad/s².
    pub rotor_speed_tv_per_s: Vec<Option<f64>>,
}

/// How many logged samples a rotor spent at a limit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RotorSaturation {
    /// Wanted speed at or below the zero threshold: the mixer clipped a negative ω².
    pub speed_zero: u64,
    /// Motor voltage at or below the lower limit.
    pub voltage_min: u64,
    /// Motor voltage at or above the upper limit.
    pub voltage_max: u64,
}

/// The numbers of one flight, as written to `summary.json`.
///
/// Every `Option<f64>` is `None` when the quantity is undefined (empty window, no step) or came
/// out non-finite (a diverged flight); the flight's outcome tells which.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlightMetrics {
    /// Number of logged samples.
    pub samples: usize,
    /// Time from the first to the last sample, s.
    pub duration_s: Option<f64>,
    /// x axis, m.
    pub x: AxisMetrics,
    /// y axis, m.
    pub y: AxisMetrics,
    /// z axis, m.
    pub z: AxisMetrics,
    /// Yaw ψ, rad (errors wrapped into [−π, π)).
    pub psi: AxisMetrics,
    /// RMS of the position error norm `|p − p_ref|` over the error window, m.
    pub position_rms_error: Option<f64>,
    /// Chattering of the commands and rotor speeds.
    pub chattering: ChatteringMetrics,
    /// Largest tilt `acos(cos φ cos θ)` over the flight, rad.
    pub peak_tilt_rad: Option<f64>,
    /// Control effort `∫ U_i² dt` over the flight: N²·s for U1..U3, N²·m²·s for U4.
    pub effort_u_squared: [Option<f64>; 4],
    /// Per rotor, samples at a limit.
    pub saturation: Vec<RotorSaturation>,
    /// Control-law guards summed over the logged records. Exact when the log rate equals the
    /// control rate; otherwise each logged sample counts the guards of the command it holds.
    pub guards: GuardCounts,
    /// The options these numbers were computed with.
    pub options: MetricsOptions,
}

/// JSON has no NaN: a non-finite result is stored as "no number".
fn finite(v: Option<f64>) -> Option<f64> {
    v.filter(|v| v.is_finite())
}

impl FlightMetrics {
    /// Computes every metric from `log`.
    ///
    /// Fails only on a malformed log (times not finite and strictly increasing); an empty or
    /// cut-short log gives `None`s. For step references, each axis's step goes from the
    /// signal's value at the step time to the reference's last value.
    pub fn from_log(log: &FlightLog, opts: &MetricsOptions) -> Result<Self, MetricsError> {
        let t = log.times();
        let time = Series::new(&t, &t)?;
        let axis = |x: fn(&StepRecord) -> f64, x_ref: fn(&StepRecord) -> f64, angle: bool| {
            axis_metrics(&t, &log.column(x), &log.column(x_ref), angle, opts)
        };
        let x = axis(|r| r.p_w.x, |r| r.reference.p_w.x, false)?;
        let y = axis(|r| r.p_w.y, |r| r.reference.p_w.y, false)?;
        let z = axis(|r| r.p_w.z, |r| r.reference.p_w.z, false)?;
        let psi = axis(|r| r.euler.z, |r| r.reference.yaw, true)?;
        let position_rms_error = match (x.rms_error, y.rms_error, z.rms_error) {
            (Some(a), Some(b), Some(c)) => Some((a * a + b * b + c * c).sqrt()),
            _ => None,
        };

        let u: Vec<Vec<f64>> = (0..4).map(|i| log.column(|r| r.command.u[i])).collect();
        let tv_rate = |v: &[f64]| -> Result<Option<f64>, MetricsError> {
            Ok(finite(total_variation_rate(
                Series::new(&t, v)?.last(opts.chattering_window_s),
            )))
        };
        let n_rotors = log.rotor_count();
        let mut chattering = ChatteringMetrics {
            window_s: opts.chattering_window_s,
            u_tv_per_s: [None; 4],
            rotor_speed_tv_per_s: Vec::with_capacity(n_rotors),
        };
        let mut effort_u_squared = [None; 4];
        for (i, u_i) in u.iter().enumerate() {
            chattering.u_tv_per_s[i] = tv_rate(u_i)?;
            effort_u_squared[i] = finite(integral_of_square(Series::new(&t, u_i)?));
        }
        let mut saturation = Vec::with_capacity(n_rotors);
        for i in 0..n_rotors {
            chattering
                .rotor_speed_tv_per_s
                .push(tv_rate(&log.rotor_column(|r| &r.rotor_speeds, i))?);
            let wanted = log.rotor_column(|r| &r.rotor_speeds_wanted, i);
            let volts = log.rotor_column(|r| &r.voltages, i);
            saturation.push(RotorSaturation {
                speed_zero: count_at_or_below(&wanted, opts.speed_zero_threshold),
                voltage_min: count_at_or_below(&volts, opts.voltage_min),
                voltage_max: count_at_or_above(&volts, opts.voltage_max),
            });
        }

        let peak_tilt_rad = finite(peak_tilt(
            &log.column(|r| r.euler.x),
            &log.column(|r| r.euler.y),
        )?);
        let mut guards = GuardCounts::default();
        for r in &log.records {
            guards.accumulate(&r.command.diagnostics.guards);
        }
        Ok(Self {
            samples: log.len(),
            duration_s: time.span(),
            x,
            y,
            z,
            psi,
            position_rms_error,
            chattering,
            peak_tilt_rad,
            effort_u_squared,
            saturation,
            guards,
            options: opts.clone(),
        })
    }
}

/// The metrics of one axis from its signal `x` and reference `x_ref` sampled at `t`.
fn axis_metrics(
    t: &[f64],
    x: &[f64],
    x_ref: &[f64],
    angle: bool,
    opts: &MetricsOptions,
) -> Result<AxisMetrics, MetricsError> {
    let e = if angle {
        angle_tracking_error(x, x_ref)?
    } else {
        tracking_error(x, x_ref)?
    };
    let errors = Series::new(t, &e)?;
    let window = errors.since(opts.error_window_start_s).x();
    let mut m = AxisMetrics {
        rms_error: finite(rms(window)),
        max_abs_error: finite(max_abs(window)),
        final_error: finite(final_error(errors, opts.final_window_s)),
        settling_time_s: None,
        overshoot_percent: None,
    };
    let (Some(t_step), Some(&target)) = (opts.step_time_s, x_ref.last()) else {
        return Ok(m);
    };
    // The response seen from the reference, `x_ref + e`: equal to x, except that a yaw angle
    // is unwrapped onto the reference's branch.
    let y: Vec<f64> = x_ref.iter().zip(&e).map(|(r, e)| r + e).collect();
    let at_step = t.partition_point(|&t| t <= t_step).saturating_sub(1);
    let step = Step {
        t_step,
        initial: y[at_step],
        target,
    };
    if step.size().abs() >= opts.min_step_size {
        let response = Series::new(t, &y)?;
        m.settling_time_s = finite(settling_time(response, &step, opts.settling_band));
        m.overshoot_percent = finite(overshoot_percent(response, &step));
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::telemetry::test_support::synthetic_record;
    use crate::types::rotor_zeros;

    const TAU_X: f64 = 0.4;

    /// 20 s at 1 kHz of a step flight: x, y, z follow 1 − e^{−t/τ} to 1 m, ψ to 0.5 rad;
    /// U1 switches ±0.49 N every step; rotor 1 sits at 12 V for the first 100 samples.
    fn step_flight() -> FlightLog {
        let mut log = FlightLog::default();
        for k in 0..=20_000 {
            let t = k as f64 * 1e-3;
            let s = 1.0 - (-t / TAU_X).exp();
            let mut r = synthetic_record(t, 4);
            r.p_w = nalgebra::Vector3::new(s, s, s);
            r.euler = nalgebra::Vector3::new(0.1 * (t * 3.0).sin(), 0.0, 0.5 * s);
            r.reference.p_w = nalgebra::Vector3::new(1.0, 1.0, 1.0);
            r.reference.yaw = 0.5;
            let switch = if k % 2 == 0 { 0.49 } else { -0.49 };
            r.command.u = [4.767 + switch, 0.0, 0.0, 0.0];
            r.rotor_speeds = (0..4).map(|_| 200.0).collect();
            r.rotor_speeds_wanted = r.rotor_speeds.clone();
            r.voltages = (0..4)
                .map(|i| if i == 0 && k < 100 { 12.0 } else { 6.0 })
                .collect();
            r.command.diagnostics.guards.arcsin_clipped = u64::from(k % 1000 == 0);
            log.records.push(r);
        }
        log
    }

    #[test]
    fn step_flight_metrics() -> Result<(), MetricsError> {
        let m = FlightMetrics::from_log(&step_flight(), &MetricsOptions::step(0.0))?;
        let settle = TAU_X * 50f64.ln();
        for a in [&m.x, &m.y, &m.z, &m.psi] {
            let ts = a.settling_time_s.unwrap_or(f64::NAN);
            assert!((ts - settle).abs() < 1e-3, "{a:?}");
            assert_eq!(a.overshoot_percent, Some(0.0));
            assert!(a.final_error.is_some_and(|e| e.abs() < 1e-12), "{a:?}");
        }
        assert_eq!(m.x.max_abs_error, Some(1.0));
        let position = m.position_rms_error.unwrap_or(f64::NAN);
        assert!((position - 3f64.sqrt() * m.x.rms_error.unwrap_or(f64::NAN)).abs() < 1e-12);
        let tv_u1 = m.chattering.u_tv_per_s[0].unwrap_or(f64::NAN);
        assert!((tv_u1 - 2.0 * 0.49 * 1000.0).abs() < 1e-6, "{tv_u1}");
        assert_eq!(m.chattering.u_tv_per_s[1], Some(0.0));
        assert_eq!(m.chattering.rotor_speed_tv_per_s, vec![Some(0.0); 4]);
        // Roll 0.1 sin(3t), pitch 0: the peak tilt is the peak roll.
        assert!(m.peak_tilt_rad.is_some_and(|p| (p - 0.1).abs() < 1e-6));
        // ∫ (4.767 ± 0.49)² dt over 20 s.
        let effort = (4.767f64.powi(2) + 0.49f64.powi(2)) * 20.0;
        assert!(m.effort_u_squared[0].is_some_and(|e| (e - effort).abs() < 1e-3 * effort));
        assert_eq!(
            m.saturation[0],
            RotorSaturation {
                speed_zero: 0,
                voltage_min: 0,
                voltage_max: 100
            }
        );
        assert_eq!(m.saturation[1], RotorSaturation::default());
        assert_eq!(m.guards.arcsin_clipped, 21);
        assert_eq!(m.samples, 20_001);
        assert_eq!(m.duration_s, Some(20.0));
        Ok(())
    }

    #[test]
    fn tracking_flight_has_no_step_metrics_and_windows_the_error() -> Result<(), MetricsError> {
        let log = step_flight();
        let m = FlightMetrics::from_log(&log, &MetricsOptions::tracking(5.0))?;
        assert_eq!(m.x.settling_time_s, None);
        assert_eq!(m.x.overshoot_percent, None);
        // After 5 s the error is at most e^{−12.5}.
        assert!(
            m.x.max_abs_error.is_some_and(|e| e < 4e-6 && e > 0.0),
            "{:?}",
            m.x
        );
        Ok(())
    }

    #[test]
    fn an_axis_the_reference_does_not_move_has_no_step() -> Result<(), MetricsError> {
        let mut log = step_flight();
        for r in &mut log.records {
            r.p_w.z = 0.0;
            r.reference.p_w.z = 0.0;
        }
        let m = FlightMetrics::from_log(&log, &MetricsOptions::step(0.0))?;
        assert_eq!((m.z.settling_time_s, m.z.overshoot_percent), (None, None));
        assert_eq!(m.z.rms_error, Some(0.0));
        Ok(())
    }

    #[test]
    fn empty_and_diverged_logs_give_nones_that_serialize() -> Result<(), Box<dyn std::error::Error>>
    {
        let empty = FlightMetrics::from_log(&FlightLog::default(), &MetricsOptions::step(0.0))?;
        assert_eq!(
            (empty.samples, empty.x, empty.duration_s),
            (0, AxisMetrics::default(), None)
        );
        assert!(empty.saturation.is_empty());

        let mut log = step_flight();
        log.records.truncate(3000);
        if let Some(r) = log.records.last_mut() {
            r.p_w.x = f64::NAN;
            r.command.u[0] = f64::INFINITY;
            r.voltages = rotor_zeros(0);
        }
        let m = FlightMetrics::from_log(&log, &MetricsOptions::step(0.0))?;
        assert_eq!((m.x.rms_error, m.x.settling_time_s), (None, None));
        assert_eq!(m.chattering.u_tv_per_s[0], None);
        assert!(m.y.rms_error.is_some());
        let json = serde_json::to_string(&m)?;
        let back: FlightMetrics = serde_json::from_str(&json)?;
        assert_eq!(back, m);
        Ok(())
    }

    #[test]
    fn malformed_times_are_an_error() {
        let mut log = step_flight();
        log.records[10].t = log.records[9].t;
        let err = FlightMetrics::from_log(&log, &MetricsOptions::default());
        assert!(matches!(err, Err(MetricsError::BadTime { index: 10, .. })));
    }
}

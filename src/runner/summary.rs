//! `summary.json` and the table printed after a run.

use crate::metrics::{AxisMetrics, FlightMetrics};
use crate::outcome::Outcome;
use crate::scenario::Scenario;
use crate::sim::{FlightResult, FlightStats};
use serde::{Deserialize, Serialize};

/// Everything a run reports about itself.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunSummary {
    /// quadlab version that flew it.
    pub quadlab_version: String,
    /// Scenario name.
    pub scenario: String,
    /// Scenario file.
    pub scenario_file: String,
    /// Seed flown.
    pub seed: u64,
    /// Controller kind.
    pub controller: String,
    /// How it ended.
    pub outcome: Outcome,
    /// Simulated time reached, s.
    pub t_end_s: f64,
    /// Flight duration asked for, s.
    pub duration_s: f64,
    /// Counters from the tick.
    pub stats: FlightStats,
    /// Metrics from the log.
    pub metrics: FlightMetrics,
    /// Wall-clock time of the flight (not of writing outputs), s.
    pub wall_time_s: f64,
    /// Simulated seconds per wall-clock second. Machine-dependent: compare only within one run
    /// of a benchmark.
    pub real_time_factor: f64,
    /// Warnings from validation.
    pub warnings: Vec<String>,
}

impl RunSummary {
    /// Assembles the summary of a finished flight.
    pub fn new(
        scenario: &Scenario,
        seed: u64,
        result: FlightResult,
        metrics: FlightMetrics,
        wall_time_s: f64,
    ) -> RunSummary {
        let controller = toml::Value::try_from(&scenario.file.controller)
            .ok()
            .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(str::to_string))
            .unwrap_or_default();
        RunSummary {
            quadlab_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario: scenario.name.clone(),
            scenario_file: scenario.path.display().to_string(),
            seed,
            controller,
            outcome: result.outcome,
            t_end_s: result.t_end,
            duration_s: scenario.file.duration_s,
            stats: result.stats,
            metrics,
            wall_time_s,
            real_time_factor: if wall_time_s > 0.0 {
                result.t_end / wall_time_s
            } else {
                f64::INFINITY
            },
            warnings: scenario.warnings.clone(),
        }
    }
}

fn num(v: Option<f64>, unit: &str) -> String {
    match v {
        Some(v) => format!("{v:.4} {unit}"),
        None => "—".to_string(),
    }
}

fn axis_row(name: &str, unit: &str, a: &AxisMetrics) -> String {
    format!(
        "  {name:<4} {:>14} {:>14} {:>14} {:>10} {:>10}\n",
        num(a.rms_error, unit),
        num(a.max_abs_error, unit),
        num(a.final_error, unit),
        a.settling_time_s
            .map_or("—".into(), |s| format!("{s:.2} s")),
        a.overshoot_percent
            .map_or("—".into(), |s| format!("{s:.2} %")),
    )
}

/// The human-readable summary printed by `quadlab run`.
pub fn format_summary_table(s: &RunSummary) -> String {
    let m = &s.metrics;
    let mut out = String::new();
    out += &format!(
        "scenario   {} ({}), controller {}, seed {}\n",
        s.scenario, s.scenario_file, s.controller, s.seed
    );
    out += &format!("outcome    {}\n", s.outcome);
    out += &format!(
        "           {:>14} {:>14} {:>14} {:>10} {:>10}\n",
        "RMS error", "max error", "final error", "settling", "overshoot"
    );
    out += &axis_row("x", "m", &m.x);
    out += &axis_row("y", "m", &m.y);
    out += &axis_row("z", "m", &m.z);
    out += &axis_row("psi", "rad", &m.psi);
    let tv = |v: Option<f64>| v.map_or("—".into(), |v| format!("{v:.3e}"));
    out += &format!(
        "chattering TV/s over last {} s: U1 {} N/s, U2 {} N/s, U3 {} N/s, U4 {} N·m/s\n",
        m.chattering.window_s,
        tv(m.chattering.u_tv_per_s[0]),
        tv(m.chattering.u_tv_per_s[1]),
        tv(m.chattering.u_tv_per_s[2]),
        tv(m.chattering.u_tv_per_s[3]),
    );
    let rotors: Vec<String> = m
        .chattering
        .rotor_speed_tv_per_s
        .iter()
        .map(|v| tv(*v))
        .collect();
    out += &format!("           rotor speeds {} rad/s²\n", rotors.join(", "));
    out += &format!(
        "peak tilt  {}\n",
        m.peak_tilt_rad.map_or("—".into(), |v| format!(
            "{:.2}° ({v:.4} rad)",
            v.to_degrees()
        ))
    );
    let sat: Vec<String> = m
        .saturation
        .iter()
        .map(|r| format!("{}/{}/{}", r.speed_zero, r.voltage_min, r.voltage_max))
        .collect();
    out += &format!(
        "saturation per rotor (ω²<0 clipped / V at min / V at max, logged samples): {}; mixer clips {}\n",
        sat.join(", "),
        s.stats.mixer_clipped
    );
    out += &format!(
        "guards     arcsin clipped {}, |U1|≈0 {}, tilt denominator {}\n",
        s.stats.guards.arcsin_clipped,
        s.stats.guards.thrust_near_zero,
        s.stats.guards.tilt_denominator
    );
    out += &format!(
        "time       {:.2} s simulated in {:.3} s wall ({:.0}× real time)\n",
        s.t_end_s, s.wall_time_s, s.real_time_factor
    );
    for w in &s.warnings {
        out += &format!("warning    {w}\n");
    }
    out
}

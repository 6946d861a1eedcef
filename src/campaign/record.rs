//! One line of `results.jsonl`: a finished flight, its parameters, outcome, key metrics and
//! verdict. Nothing machine- or time-dependent goes in, so a flight's line is the same bytes
//! whoever flies it, in whatever order, on however many threads.

use crate::metrics::FlightMetrics;
use crate::outcome::Outcome;
use serde::{Deserialize, Serialize};
use serde_json::Value as Json;
use std::collections::BTreeMap;

/// A finished flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightRecord {
    /// Flight index in the campaign.
    pub index: u64,
    /// The seed it flew with: `derive_seed(campaign seed, index)`.
    pub seed: u64,
    /// Sampled key → value applied.
    pub params: BTreeMap<String, Json>,
    /// Sampled scalars, for success-against-factor analysis.
    pub factors: BTreeMap<String, Json>,
    /// Draws rejected as invalid scenarios before this one (`on_invalid = "redraw"`).
    pub redraws: u64,
    /// How it ended.
    pub outcome: Outcome,
    /// Simulated time reached, s.
    pub t_end_s: f64,
    /// The numbers the criteria and the summary use.
    pub metrics: KeyMetrics,
    /// True when every criterion held.
    pub passed: bool,
    /// One line per failed criterion, `criterion: value > limit`.
    pub reasons: Vec<String>,
}

/// The metrics a campaign keeps per flight (`None`: undefined or non-finite).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyMetrics {
    /// Norm of the final x, y, z errors (mean over the final window), m.
    pub final_error_m: Option<f64>,
    /// |final yaw error|, rad.
    pub final_yaw_error_rad: Option<f64>,
    /// RMS of the position error norm over the error window, m.
    pub rms_error_m: Option<f64>,
    /// Peak tilt, rad.
    pub peak_tilt_rad: Option<f64>,
    /// Slowest of the x, y, z settling times (step references; `None` if one never settles), s.
    pub settling_time_s: Option<f64>,
    /// Total variation per second of the thrust command U1 over the chattering window, N/s.
    pub thrust_tv_per_s: Option<f64>,
    /// First ground contact, s.
    pub first_contact_s: Option<f64>,
}

impl KeyMetrics {
    /// The key numbers of a flight's full metrics.
    pub fn new(m: &FlightMetrics, first_contact_s: Option<f64>) -> KeyMetrics {
        let final_error_m = match (m.x.final_error, m.y.final_error, m.z.final_error) {
            (Some(x), Some(y), Some(z)) => Some((x * x + y * y + z * z).sqrt()),
            _ => None,
        };
        let settling_time_s = match (
            m.x.settling_time_s,
            m.y.settling_time_s,
            m.z.settling_time_s,
        ) {
            (Some(x), Some(y), Some(z)) => Some(x.max(y).max(z)),
            _ => None,
        };
        KeyMetrics {
            final_error_m,
            final_yaw_error_rad: m.psi.final_error.map(f64::abs),
            rms_error_m: m.position_rms_error,
            peak_tilt_rad: m.peak_tilt_rad,
            settling_time_s,
            thrust_tv_per_s: m.chattering.u_tv_per_s[0],
            first_contact_s,
        }
    }

    /// `(name, value)` of every metric, in a fixed order (for percentiles and plots).
    pub fn named(&self) -> [(&'static str, Option<f64>); 6] {
        [
            ("final_error_m", self.final_error_m),
            ("final_yaw_error_rad", self.final_yaw_error_rad),
            ("rms_error_m", self.rms_error_m),
            ("peak_tilt_rad", self.peak_tilt_rad),
            ("settling_time_s", self.settling_time_s),
            ("thrust_tv_per_s", self.thrust_tv_per_s),
        ]
    }
}

impl FlightRecord {
    /// The record as one JSON line, newline included.
    pub fn to_line(&self) -> String {
        // A record holds only strings, finite numbers and options: serialising cannot fail.
        let mut s = serde_json::to_string(self).unwrap_or_default();
        s.push('\n');
        s
    }

    /// The sampled parameters as `key=value, …` (for tables).
    pub fn params_text(&self) -> String {
        self.params
            .iter()
            .map(|(k, v)| format!("{k}={}", compact(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A JSON value with numbers to 4 significant digits, for reading rather than reproducing.
pub fn compact(v: &Json) -> String {
    match v {
        Json::Number(n) => n.as_f64().map_or(n.to_string(), |x| format!("{x:.4}")),
        Json::Array(a) => format!("[{}]", a.iter().map(compact).collect::<Vec<_>>().join(", ")),
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

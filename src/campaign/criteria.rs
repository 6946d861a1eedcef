//! Pass or fail: the campaign's `[criteria]` applied to one flight.

use super::record::KeyMetrics;
use super::spec::Criteria;
use crate::outcome::Outcome;

impl Criteria {
    /// The failed criteria of a flight, one message each (empty: it passed). A flight that
    /// did not complete fails on `outcome` alone: its metrics describe a partial flight. A
    /// bound on a metric that came out undefined fails too — a number nobody can read is not
    /// within bounds.
    pub fn failures(&self, outcome: &Outcome, m: &KeyMetrics) -> Vec<String> {
        if !outcome.is_completed() {
            return vec![format!("outcome: {outcome}")];
        }
        let mut out = Vec::new();
        let mut bound = |name: &str, value: Option<f64>, limit: Option<f64>| {
            let Some(limit) = limit else { return };
            match value {
                Some(v) if v <= limit => {}
                Some(v) => out.push(format!("{name}: {v:.4} > {limit}")),
                None => out.push(format!("{name}: undefined (limit {limit})")),
            }
        };
        bound("max_final_error_m", m.final_error_m, self.max_final_error_m);
        bound(
            "max_final_yaw_error_rad",
            m.final_yaw_error_rad,
            self.max_final_yaw_error_rad,
        );
        bound("max_tilt_rad", m.peak_tilt_rad, self.max_tilt_rad);
        bound("max_rms_error_m", m.rms_error_m, self.max_rms_error_m);
        if self.contact_free {
            if let Some(t) = m.first_contact_s {
                out.push(format!("contact_free: touched the ground at t = {t:.3} s"));
            }
        }
        out
    }
}

/// The criterion a failure message is about (the text before the first `:`).
pub fn criterion_of(reason: &str) -> &str {
    reason.split(':').next().unwrap_or(reason)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_bound_is_checked_and_named() {
        let c = Criteria {
            max_final_error_m: Some(0.05),
            max_tilt_rad: Some(0.6),
            max_rms_error_m: Some(0.5),
            ..Criteria::default()
        };
        let mut m = KeyMetrics {
            final_error_m: Some(0.01),
            peak_tilt_rad: Some(0.2),
            rms_error_m: Some(0.4),
            ..KeyMetrics::default()
        };
        assert!(c.failures(&Outcome::Completed, &m).is_empty());
        m.final_error_m = Some(0.12);
        m.rms_error_m = None;
        m.first_contact_s = Some(1.5);
        let f = c.failures(&Outcome::Completed, &m);
        let names: Vec<&str> = f.iter().map(|r| criterion_of(r)).collect();
        assert_eq!(
            names,
            ["max_final_error_m", "max_rms_error_m", "contact_free"]
        );
        let diverged = Outcome::Diverged {
            t: 1.0,
            reason: "x".into(),
        };
        assert_eq!(criterion_of(&c.failures(&diverged, &m)[0]), "outcome");
    }
}

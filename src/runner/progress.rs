//! A progress bar as a recorder: it sees the simulated time of every logged step.

use crate::outcome::Outcome;
use crate::telemetry::{FlightInfo, Recorder, StepRecord, TelemetryError};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// Draws simulated time against the flight's duration, on an interactive stderr only.
pub struct ProgressRecorder {
    bar: Option<ProgressBar>,
}

impl ProgressRecorder {
    /// `enabled` and stderr is a terminal: a bar; otherwise nothing at all.
    pub fn new(enabled: bool, duration_s: f64) -> ProgressRecorder {
        let bar = (enabled && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new((duration_s * 1000.0).round() as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} sim {msg} [{bar:40}] {percent:>3}% eta {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        });
        ProgressRecorder { bar }
    }
}

impl Recorder for ProgressRecorder {
    fn begin(&mut self, _info: &FlightInfo<'_>) -> Result<(), TelemetryError> {
        Ok(())
    }

    fn record(&mut self, record: &StepRecord) -> Result<(), TelemetryError> {
        if let Some(bar) = &self.bar {
            let ms = (record.t * 1000.0).round() as u64;
            if ms.is_multiple_of(100) {
                bar.set_position(ms);
                bar.set_message(format!("{:.1} s", record.t));
            }
        }
        Ok(())
    }

    fn event(&mut self, _t: f64, _text: &str) -> Result<(), TelemetryError> {
        Ok(())
    }

    fn finish(&mut self, _outcome: &Outcome) -> Result<(), TelemetryError> {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        Ok(())
    }
}

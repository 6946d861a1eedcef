//! What can stop the paper reproduction from producing its report.

use crate::runner::RunError;
use crate::scenario::ScenarioError;
use std::path::PathBuf;

/// Why `run_paper` could not finish. A negative verdict is *not* an error: it is a result.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A paper scenario did not load (a missing or broken file in `scenarios/`).
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// A flight could not write its outputs.
    #[error("{run}: {source}")]
    Run {
        /// Which run.
        run: String,
        /// The cause.
        source: RunError,
    },
    /// A flight ended early (diverged, crashed): its figures and numbers would mislead.
    #[error("{run} did not complete: {outcome}")]
    NotCompleted {
        /// Which run.
        run: String,
        /// How it ended.
        outcome: String,
    },
    /// A metric could not be computed from a log (a malformed log: a bug).
    #[error("{run}: {source}")]
    Metrics {
        /// Which run.
        run: String,
        /// The cause.
        source: crate::metrics::MetricsError,
    },
    /// A figure could not be drawn or written.
    #[error("figure {path}: {message}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
    /// A report file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

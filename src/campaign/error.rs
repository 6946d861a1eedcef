//! What can be wrong with a campaign. Each variant names the file and the field, line or flight.

use crate::scenario::ScenarioError;
use std::path::PathBuf;

/// A campaign that cannot be run, or results that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// TOML syntax, a wrong type, a missing or unknown field in the campaign file.
    #[error("{path}: {message}")]
    Toml {
        /// The campaign file.
        path: PathBuf,
        /// toml's message (line, column) with the nearest valid key for an unknown one.
        message: String,
    },
    /// A campaign field that parses but is out of range.
    #[error("{path}: {field}: {message}")]
    Invalid {
        /// The campaign file.
        path: PathBuf,
        /// Dotted field, e.g. `sample[2].high`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The base scenario, with the campaign's `[set]` values, is not a valid scenario.
    #[error("{campaign}: base scenario: {source}")]
    Base {
        /// The campaign file.
        campaign: PathBuf,
        /// The scenario's own error (names its file and key). Boxed: it is large and rare.
        source: Box<ScenarioError>,
    },
    /// The values sampled for one flight make an invalid scenario (a distribution reaching
    /// outside what the key allows).
    #[error("{campaign}: flight {index}: sampled values {params}: {source}")]
    Flight {
        /// The campaign file.
        campaign: PathBuf,
        /// Flight index.
        index: u64,
        /// The sampled `key=value` assignments.
        params: String,
        /// The scenario's error (names the key).
        source: Box<ScenarioError>,
    },
    /// A flight could not be flown for a reason inside quadlab (a bug).
    #[error("flight {index}: {message}")]
    Run {
        /// Flight index.
        index: u64,
        /// What went wrong.
        message: String,
    },
    /// A results file line that is not a flight record (other than a torn last line).
    #[error("{path}:{line}: {message}")]
    Results {
        /// The results file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A plot could not be drawn or written.
    #[error("{path}: plot: {message}")]
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
    /// A command-line value that makes no sense (`--shard 3/2`, `--jobs 0`).
    #[error("{0}")]
    Usage(String),
}

impl CampaignError {
    /// True when the error is the user's input (exit code 2), false for I/O and internal ones.
    pub fn is_bad_input(&self) -> bool {
        !matches!(
            self,
            CampaignError::Io { .. } | CampaignError::Run { .. } | CampaignError::Plot { .. }
        )
    }
}

//! What can be wrong with an airframe file. Every variant names the file and the element.

use std::path::PathBuf;

/// An airframe that cannot be loaded. The `Display` text starts with the file (and line where
/// known) and names the element or field, so a user can go straight to it.
#[derive(Debug, thiserror::Error)]
pub enum AirframeError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not well-formed XML (or not valid UTF-8).
    #[error("{path}:{line}:{column}: not well-formed XML: {message}")]
    Xml {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// The parser's message.
        message: String,
    },
    /// The XML is well-formed but not a URDF urdf-rs understands.
    #[error("{path}: not a valid URDF: {message}")]
    Urdf {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A sidecar TOML could not be parsed.
    #[error("{path}: {message}")]
    Sidecar {
        /// The sidecar file.
        path: PathBuf,
        /// What is wrong, with line and field.
        message: String,
    },
    /// A value or element is present but wrong.
    #[error("{path}{}: {element}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// 1-based line of the element, where known.
        line: Option<u32>,
        /// The element, e.g. `link "base_link" <inertial>/<mass value>`.
        element: String,
        /// What is wrong with it.
        message: String,
    },
}

impl AirframeError {
    pub(crate) fn invalid(
        path: &std::path::Path,
        line: Option<u32>,
        element: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        AirframeError::Invalid {
            path: path.to_path_buf(),
            line,
            element: element.into(),
            message: message.into(),
        }
    }
}

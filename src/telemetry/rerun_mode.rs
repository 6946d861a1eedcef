//! Where a rerun recording goes: [`RerunMode`], parsed from the CLI and scenario files.
//!
//! This is compiled with or without the `rerun` feature, so that scenario files and command
//! lines that mention rerun still parse in a build without the SDK (which can then say that
//! rerun is not built in, rather than fail on an unknown field).

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// rerun's default gRPC address of a viewer (`rerun` listens there unless told otherwise).
/// Kept here rather than taken from the SDK so that modes parse in builds without the `rerun`
/// feature; a test of the recorder checks it against the SDK's constant.
pub const DEFAULT_CONNECT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// File name of a saved recording inside a run directory (`--rerun save`).
pub const DEFAULT_RECORDING_FILE: &str = "recording.rrd";

/// One destination of a rerun recording. Several may be combined (save *and* spawn): see
/// `RerunRecorder::new` (feature `rerun`).
///
/// Text form (CLI `--rerun MODE`, scenario files): `off`, `save`, `save=PATH`, `spawn`,
/// `connect`, `connect=ADDR`. `ADDR` is `host:port` or a full `rerun+http://host:port/proxy`
/// URL. Serde uses the same text form, so a scenario says `rerun = "connect=10.0.0.2:9876"`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum RerunMode {
    /// No recording.
    Off,
    /// Write an `.rrd` file. A relative path is relative to the run directory (see
    /// [`RerunMode::resolved_in`]); plain `save` means [`DEFAULT_RECORDING_FILE`].
    Save(PathBuf),
    /// Start a viewer (the `rerun` binary on `PATH`, e.g. from `pip install rerun-sdk`) and
    /// stream to it. An already running viewer on the default port is reused.
    Spawn,
    /// Stream to a running viewer; `None` is rerun's default `127.0.0.1:9876`.
    Connect(Option<String>),
}

/// A `--rerun` value that is none of the known modes.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown rerun mode {0:?}: expected off, save, save=PATH, spawn, connect or connect=ADDR")]
pub struct ParseRerunModeError(pub String);

impl RerunMode {
    /// The mode with a relative save path joined onto `dir` (the run directory), so that
    /// nothing is written outside the chosen output directory.
    #[must_use]
    pub fn resolved_in(&self, dir: &Path) -> RerunMode {
        match self {
            RerunMode::Save(p) if p.is_relative() => RerunMode::Save(dir.join(p)),
            other => other.clone(),
        }
    }

    /// The gRPC URL a `Connect` mode streams to, or `None` for the other modes.
    ///
    /// A bare `host:port` becomes `rerun+http://host:port/proxy`, as the viewer expects.
    pub fn connect_url(&self) -> Option<String> {
        match self {
            RerunMode::Connect(None) => Some(DEFAULT_CONNECT_URL.to_owned()),
            RerunMode::Connect(Some(addr)) if addr.contains("://") => Some(addr.clone()),
            RerunMode::Connect(Some(addr)) => Some(format!("rerun+http://{addr}/proxy")),
            _ => None,
        }
    }
}

impl FromStr for RerunMode {
    type Err = ParseRerunModeError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        let (head, arg) = match s.split_once('=') {
            Some((h, a)) => (h.trim(), Some(a.trim())),
            None => (s, None),
        };
        let bad = || ParseRerunModeError(s.to_owned());
        match (head.to_ascii_lowercase().as_str(), arg) {
            ("off", None) => Ok(RerunMode::Off),
            ("save", None) => Ok(RerunMode::Save(PathBuf::from(DEFAULT_RECORDING_FILE))),
            ("save", Some(p)) if !p.is_empty() => Ok(RerunMode::Save(PathBuf::from(p))),
            ("spawn", None) => Ok(RerunMode::Spawn),
            ("connect", None) => Ok(RerunMode::Connect(None)),
            ("connect", Some(a)) if !a.is_empty() => Ok(RerunMode::Connect(Some(a.to_owned()))),
            _ => Err(bad()),
        }
    }
}

impl fmt::Display for RerunMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RerunMode::Off => write!(f, "off"),
            RerunMode::Save(p) if p.as_os_str() == DEFAULT_RECORDING_FILE => write!(f, "save"),
            RerunMode::Save(p) => write!(f, "save={}", p.display()),
            RerunMode::Spawn => write!(f, "spawn"),
            RerunMode::Connect(None) => write!(f, "connect"),
            RerunMode::Connect(Some(a)) => write!(f, "connect={a}"),
        }
    }
}

impl TryFrom<String> for RerunMode {
    type Error = ParseRerunModeError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<RerunMode> for String {
    fn from(m: RerunMode) -> String {
        m.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_cli_form_and_round_trips() {
        let cases = [
            ("off", RerunMode::Off),
            ("save", RerunMode::Save(DEFAULT_RECORDING_FILE.into())),
            ("save=out/f.rrd", RerunMode::Save("out/f.rrd".into())),
            ("spawn", RerunMode::Spawn),
            ("connect", RerunMode::Connect(None)),
            (
                "connect=127.0.0.1:9877",
                RerunMode::Connect(Some("127.0.0.1:9877".into())),
            ),
        ];
        for (text, mode) in cases {
            assert_eq!(text.parse::<RerunMode>(), Ok(mode.clone()), "{text}");
            assert_eq!(mode.to_string(), text);
        }
        assert_eq!(" Spawn ".parse::<RerunMode>(), Ok(RerunMode::Spawn));
    }

    #[test]
    fn rejects_unknown_and_empty_arguments() {
        for bad in ["", "live", "spawn=1", "connect=", "save=", "off=yes"] {
            assert!(bad.parse::<RerunMode>().is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn serde_uses_the_text_form() {
        let m: Vec<RerunMode> = serde_json::from_str(r#"["save","connect=h:1"]"#).unwrap();
        assert_eq!(
            m,
            [
                RerunMode::Save(DEFAULT_RECORDING_FILE.into()),
                RerunMode::Connect(Some("h:1".into()))
            ]
        );
        assert_eq!(
            serde_json::to_string(&m).unwrap(),
            r#"["save","connect=h:1"]"#
        );
        assert!(serde_json::from_str::<RerunMode>(r#""nope""#).is_err());
    }

    #[test]
    fn connect_urls_and_run_directory() {
        assert_eq!(
            RerunMode::Connect(Some("10.0.0.2:9876".into())).connect_url(),
            Some("rerun+http://10.0.0.2:9876/proxy".into())
        );
        assert_eq!(
            RerunMode::Connect(None).connect_url(),
            Some("rerun+http://127.0.0.1:9876/proxy".into())
        );
        let m = RerunMode::Save(DEFAULT_RECORDING_FILE.into()).resolved_in(Path::new("/runs/a"));
        assert_eq!(m, RerunMode::Save("/runs/a/recording.rrd".into()));
        let abs = RerunMode::Save("/tmp/x.rrd".into());
        assert_eq!(abs.resolved_in(Path::new("/runs/a")), abs);
    }
}

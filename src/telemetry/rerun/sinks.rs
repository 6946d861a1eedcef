//! Opening the destinations of a recording: files (quadlab's own sink, `rrd_file.rs`), a
//! spawned viewer, a remote viewer.
//!
//! All destinations feed one `RecordingStream` through the SDK's `MultiSink`, so saving and
//! live viewing share one encoding of each step. A viewer that cannot be reached is left out
//! with one warning on stderr: a flight never fails or stalls because nobody is watching. That
//! check has to happen *before* the gRPC sink joins the stream: the SDK's gRPC client retries
//! an absent server forever while its 100-message queue fills, after which every log call
//! would block.

use super::rrd_file::{RrdFile, RrdFileSink};
use super::RerunParameters;
use crate::telemetry::{RerunMode, TelemetryError};
use ::rerun::external::re_uri::ProxyUri;
use ::rerun::sink::{GrpcSink, GrpcSinkConnectionState, LogSink};
use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::time::{Duration, Instant};

/// The sinks that are live, and which modes they serve.
pub(super) struct Destinations {
    pub sinks: Vec<Box<dyn LogSink>>,
    pub live: Vec<RerunMode>,
    /// The `.rrd` files among them.
    pub files: Vec<RrdFile>,
}

/// Opens every requested destination. A file that cannot be created is an error (the user
/// asked for it and would otherwise find nothing); an unreachable viewer is a warning.
pub(super) fn open(
    modes: &[RerunMode],
    params: &RerunParameters,
) -> Result<Destinations, TelemetryError> {
    let mut out = Destinations {
        sinks: Vec::new(),
        live: Vec::new(),
        files: Vec::new(),
    };
    for mode in modes {
        if *mode == RerunMode::Off || out.live.contains(mode) {
            continue;
        }
        let sink: Option<Box<dyn LogSink>> = match mode {
            RerunMode::Off => None,
            RerunMode::Save(path) => {
                let (sink, file) =
                    RrdFileSink::create(path).map_err(|source| TelemetryError::Io {
                        path: path.clone(),
                        source,
                    })?;
                out.files.push(file);
                Some(Box::new(sink))
            }
            RerunMode::Spawn => spawn_viewer(params)
                .map_err(|why| warn_no_viewer(mode, &why, modes))
                .ok()
                .map(|s| Box::new(s) as Box<dyn LogSink>),
            RerunMode::Connect(_) => {
                let url = mode.connect_url().unwrap_or_default();
                let uri: ProxyUri = url.parse().map_err(|e| {
                    TelemetryError::Other(format!("bad rerun viewer address {url:?}: {e}"))
                })?;
                connect(uri, params.connect_timeout_s)
                    .map_err(|why| warn_no_viewer(mode, &why, modes))
                    .ok()
                    .map(|s| Box::new(s) as Box<dyn LogSink>)
            }
        };
        if let Some(sink) = sink {
            out.sinks.push(sink);
            out.live.push(mode.clone());
        }
    }
    Ok(out)
}

/// The one warning for a viewer that is not there. Says what still happens, so the user
/// knows whether the flight's recording is kept.
fn warn_no_viewer(mode: &RerunMode, why: &str, all: &[RerunMode]) {
    let saving: Vec<String> = all
        .iter()
        .filter_map(|m| match m {
            RerunMode::Save(p) => Some(p.display().to_string()),
            _ => None,
        })
        .collect();
    let still = if saving.is_empty() {
        "flying on without a live view".to_owned()
    } else {
        format!("flying on, still saving to {}", saving.join(", "))
    };
    eprintln!("warning: rerun viewer ({mode}): {why}; {still}");
}

/// Starts `rerun` (or finds one already listening on the default port) and connects to it.
fn spawn_viewer(params: &RerunParameters) -> Result<GrpcSink, String> {
    // `wait_for_bind` is left off: when the viewer does not come up the SDK asserts in debug
    // builds. We wait for the port ourselves below.
    let opts = ::rerun::SpawnOptions {
        wait_for_bind: false,
        hide_welcome_screen: true,
        ..Default::default()
    };
    let info = ::rerun::spawn(&opts).map_err(|e| match e {
        ::rerun::SpawnError::ExecutableNotFoundInPath { .. } => {
            "cannot start a viewer: `rerun` is not on PATH (pip install rerun-sdk==0.36.3)"
                .to_owned()
        }
        other => format!("cannot start a viewer: {other}"),
    })?;
    let addr = SocketAddr::from(([127, 0, 0, 1], info.port));
    let deadline = Instant::now() + Duration::from_secs_f64(params.spawn_timeout_s);
    while TcpStream::connect_timeout(&addr, Duration::from_millis(200)).is_err() {
        if Instant::now() > deadline {
            return Err(format!(
                "the spawned viewer did not listen on {addr} within {} s",
                params.spawn_timeout_s
            ));
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let uri: ProxyUri = format!("rerun+http://{addr}/proxy")
        .parse()
        .map_err(|e| format!("internal: bad viewer address: {e}"))?;
    connect(uri, params.connect_timeout_s)
}

/// Connects a gRPC sink to `uri` and waits until the connection is up.
fn connect(uri: ProxyUri, timeout_s: f64) -> Result<GrpcSink, String> {
    // A plain TCP probe first: an absent server is refused at once, whereas an unconnected
    // gRPC sink takes seconds to give up when dropped.
    let host = uri.origin.host.to_string();
    let host = host.trim_start_matches('[').trim_end_matches(']');
    let addr = (host, uri.origin.port)
        .to_socket_addrs()
        .ok()
        .and_then(|mut a| a.next())
        .ok_or_else(|| format!("cannot resolve {}", uri.origin))?;
    let timeout = Duration::from_secs_f64(timeout_s);
    TcpStream::connect_timeout(&addr, timeout)
        .map_err(|e| format!("no viewer at {}: {e}", uri.origin))?;

    let sink = GrpcSink::new(uri.clone());
    let deadline = Instant::now() + timeout;
    loop {
        match sink.status() {
            GrpcSinkConnectionState::Connected => return Ok(sink),
            GrpcSinkConnectionState::Disconnected(r) => {
                return Err(format!(
                    "viewer at {} refused the stream: {r:?}",
                    uri.origin
                ));
            }
            GrpcSinkConnectionState::Connecting { .. } if Instant::now() > deadline => {
                return Err(format!(
                    "no gRPC answer from {} within {timeout_s} s",
                    uri.origin
                ));
            }
            GrpcSinkConnectionState::Connecting { .. } => {
                std::thread::sleep(Duration::from_millis(20));
            }
        }
    }
}

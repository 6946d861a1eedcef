//! The `.rrd` file a saved recording goes to: rerun's own encoder, on a writer thread of ours.
//!
//! The SDK's `FileSink` only logs a write that fails: a full disk left a truncated recording
//! and a run that exited 0. This sink keeps the first failed write and the recorder's `finish`
//! returns it, so the run fails (exit 1) and says which file. It writes exactly what the SDK's
//! sink writes — the same encoder, LZ4-compressed chunks, the footer (the manifest of every
//! chunk that lets rerun load a large file lazily and that `rerun rrd verify` checks) — but
//! through a buffer instead of a system call or two per chunk.

use ::rerun::external::re_build_info::CrateVersion;
use ::rerun::external::re_log_encoding::{EncodeError, Encoder, EncodingOptions};
use ::rerun::external::re_log_types::LogMsg;
use ::rerun::sink::{LogSink, SinkFlushError};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

/// What the sink and the recorder that opened it share.
#[derive(Debug)]
struct Shared {
    path: PathBuf,
    /// The first write that failed.
    error: Mutex<Option<std::io::Error>>,
}

/// The recorder's hold on an open `.rrd` file, to collect a failed write after the flight.
#[derive(Debug, Clone)]
pub(super) struct RrdFile(Arc<Shared>);

impl RrdFile {
    /// The first failed write, once the sink is gone (its writer thread joined); `Ok` if the
    /// file is complete.
    pub fn take_error(&self) -> Result<(), crate::telemetry::TelemetryError> {
        match self.0.error.lock().map(|mut e| e.take()) {
            Ok(Some(source)) => Err(crate::telemetry::TelemetryError::Io {
                path: self.0.path.clone(),
                source,
            }),
            _ => Ok(()),
        }
    }
}

enum Command {
    Send(Box<LogMsg>),
    Flush(SyncSender<()>),
}

/// A [`LogSink`] writing one `.rrd` file. Dropping it closes the queue and joins the writer,
/// which finishes the file.
pub(super) struct RrdFileSink {
    tx: Option<SyncSender<Command>>,
    writer: Option<JoinHandle<()>>,
    shared: Arc<Shared>,
}

impl RrdFileSink {
    /// Creates (or truncates) `path` and starts its writer thread.
    pub fn create(path: &Path) -> std::io::Result<(Self, RrdFile)> {
        let file = BufWriter::with_capacity(1 << 16, File::create(path)?);
        Self::start(path, file)
    }

    /// Writes the stream to `out`, reporting failures as writes to `path`.
    fn start<W: Write + Send + 'static>(path: &Path, out: W) -> std::io::Result<(Self, RrdFile)> {
        let mut encoder = Encoder::new_eager(
            CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            out,
        )
        .map_err(into_io)?;
        // The stream header goes out now, so a file that takes no bytes at all fails before
        // the flight instead of after it.
        encoder.flush_blocking().map_err(into_io)?;
        let shared = Arc::new(Shared {
            path: path.to_owned(),
            error: Mutex::new(None),
        });
        // Bounded like the SDK's sink, so a slow disk holds the flight back instead of memory
        // filling up.
        let (tx, rx) = sync_channel(1024);
        let writer = std::thread::Builder::new()
            .name("quadlab-rrd".into())
            .spawn({
                let shared = shared.clone();
                move || write_stream(encoder, &rx, &shared)
            })?;
        let handle = RrdFile(shared.clone());
        let sink = Self {
            tx: Some(tx),
            writer: Some(writer),
            shared,
        };
        Ok((sink, handle))
    }
}

fn into_io(e: EncodeError) -> std::io::Error {
    match e {
        EncodeError::Write(io) => io,
        other => std::io::Error::other(other.to_string()),
    }
}

/// The writer thread: every message in order, then the footer once the queue closes. After a
/// failed write it only drains the queue, so the flight is never blocked.
fn write_stream<W: Write>(mut encoder: Encoder<W>, rx: &Receiver<Command>, shared: &Shared) {
    let fail = |e: std::io::Error| {
        if let Ok(mut slot) = shared.error.lock() {
            slot.get_or_insert(e);
        }
    };
    let mut failed = false;
    while let Ok(cmd) = rx.recv() {
        match cmd {
            Command::Send(msg) => {
                if !failed {
                    if let Err(e) = encoder.append(&msg) {
                        fail(into_io(e));
                        failed = true;
                    }
                }
            }
            Command::Flush(done) => {
                if !failed {
                    if let Err(e) = encoder.flush_blocking() {
                        fail(into_io(e));
                        failed = true;
                    }
                }
                let _ = done.send(());
            }
        }
    }
    if failed {
        return;
    }
    let finished = encoder
        .finish()
        .and_then(|()| encoder.into_inner())
        .map_err(into_io)
        .and_then(|mut w| w.flush());
    if let Err(e) = finished {
        fail(e);
    }
}

impl LogSink for RrdFileSink {
    fn send(&self, msg: LogMsg) {
        if let Some(tx) = &self.tx {
            // The writer only stops when this sink drops; a send cannot fail before.
            let _ = tx.send(Command::Send(Box::new(msg)));
        }
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        let stopped = || SinkFlushError::failed("the .rrd writer thread has stopped");
        let tx = self.tx.as_ref().ok_or_else(stopped)?;
        let (done_tx, done_rx) = sync_channel(1);
        tx.send(Command::Flush(done_tx)).map_err(|_| stopped())?;
        done_rx.recv_timeout(timeout).map_err(|e| match e {
            std::sync::mpsc::RecvTimeoutError::Timeout => SinkFlushError::Timeout,
            std::sync::mpsc::RecvTimeoutError::Disconnected => stopped(),
        })?;
        match self
            .shared
            .error
            .lock()
            .ok()
            .and_then(|e| e.as_ref().map(|e| e.to_string()))
        {
            Some(e) => Err(SinkFlushError::failed(format!(
                "cannot write {}: {e}",
                self.shared.path.display()
            ))),
            None => Ok(()),
        }
    }

    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

impl Drop for RrdFileSink {
    fn drop(&mut self) {
        drop(self.tx.take());
        if let Some(writer) = self.writer.take() {
            let _ = writer.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outcome::Outcome;
    use crate::telemetry::test_support::{flight_info, synthetic_record, test_airframe};
    use crate::telemetry::{Recorder, RerunMode, RerunRecorder, TelemetryError};
    use ::rerun::external::re_log_encoding::{Decodable, StreamFooter};

    /// Whether `path` ends with rerun's stream footer (which points at the manifest).
    fn has_footer(path: &Path) -> bool {
        let bytes = std::fs::read(path).unwrap();
        let n = StreamFooter::ENCODED_SIZE_BYTES;
        bytes.len() >= n
            && StreamFooter::from_rrd_bytes(&bytes[bytes.len() - n..])
                .is_ok_and(|f| f.identifier == StreamFooter::RRD_IDENTIFIER)
    }

    /// Flies `records` synthetic records of a `duration_s` flight into a recorder saving to
    /// `path`, and returns what `finish` said.
    fn save(path: &Path, duration_s: f64, records: usize) -> Result<(), TelemetryError> {
        let airframe = test_airframe(4);
        let mut info = flight_info(&airframe);
        info.duration_s = duration_s;
        let mut rec = RerunRecorder::new(&[RerunMode::Save(path.to_owned())])?;
        rec.begin(&info)?;
        for i in 0..records {
            rec.record(&synthetic_record(i as f64 / info.log_rate_hz, 4))?;
        }
        rec.finish(&Outcome::Completed)
    }

    /// A saved recording is what the SDK's sink would write: it ends with rerun's stream
    /// footer, whose manifest `rerun rrd verify` checks.
    #[test]
    fn a_saved_recording_ends_with_its_footer() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("flight.rrd");
        save(&path, 1.0, 20).unwrap();
        assert!(has_footer(&path));
    }

    /// A file that cannot be created or takes no bytes fails the recorder before the flight:
    /// /dev/full accepts the open and refuses every write.
    #[test]
    fn a_file_that_takes_no_bytes_fails_before_the_flight() {
        let full = Path::new("/dev/full");
        if std::fs::OpenOptions::new().write(true).open(full).is_err() {
            eprintln!("skipped: no writable /dev/full here");
            return;
        }
        match RerunRecorder::new(&[RerunMode::Save(full.to_owned())]) {
            Err(TelemetryError::Io { path, source }) => {
                assert_eq!(path, full);
                assert_eq!(source.raw_os_error(), Some(28), "{source}"); // ENOSPC
            }
            Err(other) => panic!("expected a write error, got {other:?}"),
            Ok(_) => panic!("expected a write error, got a recorder"),
        }
    }

    /// A flush (what a flight a viewer watches asks for at its end) puts everything sent so
    /// far into the file, not only into the sink's buffer; the footer follows at the close.
    #[test]
    fn a_flush_writes_everything_sent_so_far_into_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("flushed.rrd");
        let (sink, file) = RrdFileSink::create(&path).unwrap();
        let rec = ::rerun::RecordingStreamBuilder::new("quadlab_test")
            .set_sinks(vec![Box::new(sink) as Box<dyn LogSink>])
            .unwrap();
        let size = || std::fs::metadata(&path).unwrap().len();
        let header = size();
        for i in 0..100 {
            rec.set_time_sequence("step", i);
            rec.log("x", &::rerun::Scalars::single(f64::from(i).sin()))
                .unwrap();
        }
        rec.flush_blocking().unwrap();
        let flushed = size();
        assert!(
            flushed > header + 800,
            "{header} B, then {flushed} B after the flush"
        );
        drop(rec);
        assert!(size() > flushed, "the footer comes last");
        assert!(file.take_error().is_ok());
    }

    /// Takes `room` bytes, then fails every write as a full disk does.
    struct FillsUp {
        room: usize,
    }

    impl Write for FillsUp {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if buf.len() > self.room {
                return Err(std::io::Error::from_raw_os_error(28));
            }
            self.room -= buf.len();
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// A disk that fills up during the flight leaves the first failed write for `finish` to
    /// report, instead of a truncated file nobody hears of; the flight is not held up.
    #[test]
    fn a_disk_that_fills_up_mid_flight_is_reported_once_the_file_is_closed() {
        let path = Path::new("mid_flight.rrd");
        let (sink, file) = RrdFileSink::start(path, FillsUp { room: 4096 }).unwrap();
        let rec = ::rerun::RecordingStreamBuilder::new("quadlab_test")
            .set_sinks(vec![Box::new(sink) as Box<dyn LogSink>])
            .unwrap();
        for i in 0..2000 {
            rec.set_time_sequence("step", i);
            rec.log("x", &::rerun::Scalars::single(f64::from(i).sin()))
                .unwrap();
        }
        drop(rec);
        match file.take_error() {
            Err(TelemetryError::Io { path: p, source }) => {
                assert_eq!(p, path);
                assert_eq!(source.raw_os_error(), Some(28), "{source}");
            }
            other => panic!("expected the full disk, got {other:?}"),
        }
        // Reported once.
        assert!(file.take_error().is_ok());
    }
}

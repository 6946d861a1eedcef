//! `timeseries.csv` rows formatted and written on a thread of their own.
//!
//! Formatting is nearly all a CSV costs: the shortest round-trip digits of some 60 numbers a
//! row. Logged at 1 kHz that is more instructions than the flight itself (the paper's 20 s
//! run: 774 M of the process's 1340 M, BENCHMARKS.md "2026-12-25 afternoon"). The flight's
//! thread only copies each row's values into a batch; one writer thread formats and writes
//! the batches in the order they were sent, so the file is byte for byte what a single thread
//! writes, and a second core, where there is one, does the work beside the flight.

use super::write_f64;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::JoinHandle;

/// Rows per batch handed to the writer. Small, so that what is left to format when the flight
/// ends (its last batch) is quick; a batch costs the flight one channel send.
const ROWS_PER_BATCH: usize = 64;

/// Batches that may wait for the writer before the flight waits for it: bounds the memory a
/// slow disk can make the rows take.
const QUEUED_BATCHES: usize = 8;

/// The flight's end of the writer thread.
#[derive(Debug)]
pub(in crate::telemetry) struct RowWriter {
    width: usize,
    batch: Vec<f64>,
    to_writer: Option<SyncSender<Vec<f64>>>,
    /// Batches the writer has written, returned for reuse, so a flight does not allocate a
    /// buffer per batch.
    written: Receiver<Vec<f64>>,
    thread: Option<JoinHandle<Result<(), ::csv::Error>>>,
}

impl RowWriter {
    /// Starts the writer thread on `writer` (the header already written) for rows of `width`
    /// values.
    ///
    /// The rows are written as their numbers joined by commas, a line each: the text the csv
    /// crate writes for them (a formatted number never holds a comma, a quote or a line break,
    /// so nothing is quoted), without its per-field work (the bench run's CSV thread: 31.8 M
    /// instructions through the crate with its quoting check off, BENCHMARKS.md "2026-12-25
    /// evening"). The header went through `writer`, which quotes what needs it.
    pub fn spawn(writer: ::csv::Writer<File>, width: usize) -> std::io::Result<RowWriter> {
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        let writer = BufWriter::new(file);
        let (to_writer, batches) = mpsc::sync_channel::<Vec<f64>>(QUEUED_BATCHES);
        let (give_back, written) = mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("quadlab-csv".into())
            .spawn(move || write_batches(writer, width, &batches, &give_back))?;
        Ok(RowWriter {
            width,
            batch: Vec::with_capacity(ROWS_PER_BATCH * width),
            to_writer: Some(to_writer),
            written,
            thread: Some(thread),
        })
    }

    /// Queues one row of `width` values; a row of any other length is refused (as the csv
    /// crate refuses a record longer or shorter than the header), since the writer cuts its
    /// batches into rows by length.
    pub fn push(&mut self, values: impl Iterator<Item = f64>) -> Result<(), ::csv::Error> {
        let start = self.batch.len();
        self.batch.extend(values);
        let got = self.batch.len() - start;
        if got != self.width {
            self.batch.truncate(start);
            let why = format!("a row of {got} values for {} columns", self.width);
            return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, why).into());
        }
        if self.batch.len() >= ROWS_PER_BATCH * self.width {
            self.send()?;
        }
        Ok(())
    }

    /// Writes every queued row and flushes the file; the writer's first error, if any.
    pub fn finish(mut self) -> Result<(), ::csv::Error> {
        if !self.batch.is_empty() {
            self.send()?;
        }
        self.join()
    }

    fn send(&mut self) -> Result<(), ::csv::Error> {
        let capacity = ROWS_PER_BATCH * self.width;
        let next = self
            .written
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(capacity));
        let batch = std::mem::replace(&mut self.batch, next);
        let sent = self.to_writer.as_ref().map(|tx| tx.send(batch).is_ok());
        if sent == Some(true) {
            return Ok(());
        }
        // The writer stopped at an error: that error is the answer.
        match self.join() {
            Err(e) => Err(e),
            Ok(()) => Err(std::io::Error::other("the CSV writer thread stopped early").into()),
        }
    }

    /// Lets the writer finish what is queued and returns how it ended.
    fn join(&mut self) -> Result<(), ::csv::Error> {
        self.to_writer = None;
        match self.thread.take().map(JoinHandle::join) {
            None => Ok(()),
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(std::io::Error::other("the CSV writer thread panicked").into()),
        }
    }
}

impl Drop for RowWriter {
    /// A recorder dropped without `finish` (a flight that failed) still leaves a complete file
    /// of the rows it was given, and no thread behind.
    fn drop(&mut self) {
        if !self.batch.is_empty() {
            let _ = self.send();
        }
        let _ = self.join();
    }
}

/// The writer thread: formats and writes each batch, hands its buffer back, flushes at the end.
fn write_batches(
    mut out: BufWriter<File>,
    width: usize,
    batches: &Receiver<Vec<f64>>,
    give_back: &mpsc::Sender<Vec<f64>>,
) -> Result<(), ::csv::Error> {
    let mut text = String::new();
    for mut batch in batches {
        for row in batch.chunks(width) {
            for (k, &v) in row.iter().enumerate() {
                if k > 0 {
                    text.push(',');
                }
                write_f64(&mut text, v);
            }
            text.push('\n');
        }
        out.write_all(text.as_bytes())?;
        text.clear();
        batch.clear();
        // The flight may be gone already; then the buffer is simply freed.
        let _ = give_back.send(batch);
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values of every kind the formatter distinguishes: integers, fractions, tiny and huge
    /// magnitudes, negative zero, NaN and infinities.
    fn value(i: usize, j: usize) -> f64 {
        let kinds = [
            i as f64,
            0.1 * i as f64 + j as f64,
            1e-300 * (i + 1) as f64,
            -1.5e17 * j as f64,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            std::f64::consts::PI / (i + 1) as f64,
        ];
        kinds[(i + j) % kinds.len()]
    }

    /// What one thread writing each row as it comes puts in the file.
    fn written_in_place(rows: usize, width: usize) -> Vec<u8> {
        let mut writer = ::csv::Writer::from_writer(Vec::new());
        let mut cell = String::new();
        for i in 0..rows {
            for j in 0..width {
                cell.clear();
                write_f64(&mut cell, value(i, j));
                writer.write_field(&cell).unwrap();
            }
            writer.write_record(None::<&[u8]>).unwrap();
        }
        writer.into_inner().unwrap()
    }

    fn writer_to(path: &std::path::Path) -> ::csv::Writer<File> {
        ::csv::Writer::from_writer(File::create(path).unwrap())
    }

    #[test]
    fn the_file_is_byte_for_byte_what_one_thread_writing_in_place_writes() {
        let dir = tempfile::tempdir().unwrap();
        // Not a whole number of batches, and enough of them to fill the queue.
        let (rows, width) = (ROWS_PER_BATCH * (QUEUED_BATCHES + 3) + 17, 7);
        let path = dir.path().join("rows.csv");
        let mut w = RowWriter::spawn(writer_to(&path), width).unwrap();
        for i in 0..rows {
            w.push((0..width).map(|j| value(i, j))).unwrap();
        }
        w.finish().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), written_in_place(rows, width));
    }

    #[test]
    fn the_header_is_quoted_where_it_needs_it_and_the_rows_never_are() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        let mut header = writer_to(&path);
        header.write_record(["load, kg", "t"]).unwrap();
        let mut w = RowWriter::spawn(header, 2).unwrap();
        w.push([-1.5e-300, f64::NAN].into_iter()).unwrap();
        w.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "\"load, kg\",t\n-1.5e-300,NaN\n");
    }

    #[test]
    fn a_row_of_the_wrong_length_is_refused_and_the_rows_before_it_kept() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        let mut w = RowWriter::spawn(writer_to(&path), 3).unwrap();
        w.push((0..3).map(|j| value(0, j))).unwrap();
        for bad in [2, 4] {
            let e = w.push((0..bad).map(|j| j as f64)).unwrap_err();
            assert!(
                e.to_string()
                    .contains(&format!("a row of {bad} values for 3 columns")),
                "{e}"
            );
        }
        w.finish().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), written_in_place(1, 3));
    }

    #[test]
    fn a_writer_dropped_without_finish_still_writes_every_row_it_was_given() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        let mut w = RowWriter::spawn(writer_to(&path), 4).unwrap();
        for i in 0..(ROWS_PER_BATCH + 5) {
            w.push((0..4).map(|j| value(i, j))).unwrap();
        }
        drop(w);
        assert_eq!(
            std::fs::read(&path).unwrap(),
            written_in_place(ROWS_PER_BATCH + 5, 4)
        );
    }

    /// A writer of rows of `width` onto Linux's /dev/full, which accepts the open and fails
    /// every write with "no space left on device"; `None` where there is no /dev/full.
    fn writer_onto_a_full_disk(width: usize) -> Option<RowWriter> {
        let full = File::options().write(true).open("/dev/full").ok()?;
        Some(RowWriter::spawn(::csv::Writer::from_writer(full), width).unwrap())
    }

    /// `e` is the "no space left on device" that every write to /dev/full gets.
    fn assert_no_space_left(e: &::csv::Error) {
        match e.kind() {
            ::csv::ErrorKind::Io(io) => assert_eq!(io.raw_os_error(), Some(28), "{io}"),
            other => panic!("not an I/O error: {other:?}"),
        }
    }

    #[test]
    fn a_write_that_fails_only_at_the_end_is_reported_by_finish() {
        // Fewer rows than a batch and than the csv crate's buffer: nothing reaches the disk
        // before `finish`, which must still say that it failed.
        let Some(mut w) = writer_onto_a_full_disk(2) else {
            return;
        };
        w.push([1.0, 2.0].into_iter()).unwrap();
        let e = w.finish().unwrap_err();
        assert_no_space_left(&e);
    }

    #[test]
    fn a_write_that_fails_is_reported_not_lost() {
        let Some(mut w) = writer_onto_a_full_disk(8) else {
            return;
        };
        let mut failed = None;
        for i in 0..(ROWS_PER_BATCH * (QUEUED_BATCHES + 4)) {
            if let Err(e) = w.push((0..8).map(|j| value(i, j))) {
                failed = Some(e);
                break;
            }
        }
        let e = match failed {
            Some(e) => e,
            None => w.finish().unwrap_err(),
        };
        assert_no_space_left(&e);
    }
}

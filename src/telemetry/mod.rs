//! Telemetry: what a flight logs and where it goes (CSV, rerun, memory).
//!
//! The flight loop builds one [`StepRecord`] per logged step and hands it to every
//! [`Recorder`]. Recorders never change the flight. The CSV column table ([`csv_columns`]) is
//! the one place where logged quantities get their names and units; other recorders and the
//! docs take them from there.

mod csv;
mod memory;
mod record;
#[cfg(test)]
pub(crate) mod test_support;

pub use self::csv::{columns_markdown_table, csv_columns, ColumnDef, CsvRecorder, TIMESERIES_FILE};
pub use memory::{FlightLog, MemoryRecorder};
pub use record::*;

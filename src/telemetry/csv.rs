//! `timeseries.csv`: one row per logged step, columns from one table.
//!
//! The column table ([`csv_columns`]) is the single definition of what each logged quantity
//! is called, its unit and how it is read from a [`StepRecord`]. The CSV header, the units
//! table of the docs ([`columns_markdown_table`]) and other recorders use it, so a name or a
//! unit cannot drift between outputs.
//!
//! Numbers are written deterministically: the same value always gives the same bytes, and the
//! text parses back to the bit-identical `f64`. Rust's shortest round-trip formatting is used,
//! in plain decimal for magnitudes in `[1e-5, 1e16)` and in exponent form (`1e-300`)
//! otherwise, so that tiny values do not print as hundreds of zeros.

pub(super) mod rows;

use super::record::{FlightInfo, Recorder, StepRecord, TelemetryError};
use crate::outcome::Outcome;
use crate::types::RotorVec;
use std::fmt::Write as _;
use std::fs::File;
use std::path::{Path, PathBuf};

/// File name of the time series inside a run directory.
pub const TIMESERIES_FILE: &str = "timeseries.csv";

/// How a column's value is read from a record.
#[derive(Clone, Copy, Debug)]
enum Accessor {
    /// A scalar field.
    Scalar(fn(&StepRecord) -> f64),
    /// Rotor `i` (0-based) of a per-rotor vector.
    Rotor(fn(&StepRecord) -> &RotorVec, usize),
}

/// One logged quantity: its column name, unit and meaning, and how to read it.
#[derive(Clone, Debug)]
pub struct ColumnDef {
    /// Column name, e.g. `omega1`.
    pub name: String,
    /// SI unit, e.g. `rad/s`; `1` for dimensionless values and flags.
    pub unit: &'static str,
    /// What the value is, one line.
    pub description: String,
    accessor: Accessor,
}

impl ColumnDef {
    fn scalar(
        name: &str,
        unit: &'static str,
        description: &str,
        f: fn(&StepRecord) -> f64,
    ) -> Self {
        Self {
            name: name.to_owned(),
            unit,
            description: description.to_owned(),
            accessor: Accessor::Scalar(f),
        }
    }

    /// The column's value in `record`.
    ///
    /// A per-rotor column whose rotor the record's vector lacks (an ideal motor logs no
    /// voltages) reads NaN rather than failing the flight's telemetry.
    pub fn value(&self, record: &StepRecord) -> f64 {
        match self.accessor {
            Accessor::Scalar(f) => f(record),
            Accessor::Rotor(vector, i) => vector(record).get(i).copied().unwrap_or(f64::NAN),
        }
    }
}

/// `(name, unit, description, accessor)` of a scalar column.
type ScalarRow = (
    &'static str,
    &'static str,
    &'static str,
    fn(&StepRecord) -> f64,
);

// The tables below are kept one row per line (rustfmt would break them up): they are the
// documentation of the CSV and read best as tables.

/// State, reference and command columns, before the actual rotor speeds.
#[rustfmt::skip]
const HEAD: &[ScalarRow] = &[
    ("t",       "s",   "simulation time",                      |r| r.t),
    ("x",       "m",   "true position x, world",               |r| r.p_w.x),
    ("y",       "m",   "true position y, world",               |r| r.p_w.y),
    ("z",       "m",   "true position z (up), world",          |r| r.p_w.z),
    ("phi",     "rad", "true roll φ (ZYX Euler)",              |r| r.euler.x),
    ("theta",   "rad", "true pitch θ (ZYX Euler)",             |r| r.euler.y),
    ("psi",     "rad", "true yaw ψ (ZYX Euler)",               |r| r.euler.z),
    ("x_ref",   "m",   "reference x, world",                   |r| r.reference.p_w.x),
    ("y_ref",   "m",   "reference y, world",                   |r| r.reference.p_w.y),
    ("z_ref",   "m",   "reference z, world",                   |r| r.reference.p_w.z),
    ("psi_ref", "rad", "reference yaw ψ_d",                    |r| r.reference.yaw),
    ("u1",      "N",   "commanded total thrust U1",            |r| r.command.u[0]),
    ("u2",      "N",   "commanded roll thrust difference U2",  |r| r.command.u[1]),
    ("u3",      "N",   "commanded pitch thrust difference U3", |r| r.command.u[2]),
    ("u4",      "N·m", "commanded yaw torque U4",              |r| r.command.u[3]),
];

/// Velocities, desired angles and sensed states, between the actual and wanted rotor speeds.
#[rustfmt::skip]
const MIDDLE: &[ScalarRow] = &[
    ("vx",              "m/s",   "true velocity x, world",          |r| r.v_w.x),
    ("vy",              "m/s",   "true velocity y, world",          |r| r.v_w.y),
    ("vz",              "m/s",   "true velocity z, world",          |r| r.v_w.z),
    ("p_b",             "rad/s", "true body rate about body x",     |r| r.omega_b.x),
    ("q_b",             "rad/s", "true body rate about body y",     |r| r.omega_b.y),
    ("r_b",             "rad/s", "true body rate about body z",     |r| r.omega_b.z),
    ("phi_des",         "rad",   "desired roll φ_d (position loop)",  |r| r.command.diagnostics.roll_pitch_desired[0]),
    ("theta_des",       "rad",   "desired pitch θ_d (position loop)", |r| r.command.diagnostics.roll_pitch_desired[1]),
    ("x_meas",          "m",     "sensed position x, world",        |r| r.sensed.p_w.x),
    ("y_meas",          "m",     "sensed position y, world",        |r| r.sensed.p_w.y),
    ("z_meas",          "m",     "sensed position z, world",        |r| r.sensed.p_w.z),
    ("phi_meas",        "rad",   "sensed roll φ",                   |r| r.sensed.euler.x),
    ("theta_meas",      "rad",   "sensed pitch θ",                  |r| r.sensed.euler.y),
    ("psi_meas",        "rad",   "sensed yaw ψ",                    |r| r.sensed.euler.z),
    ("phi_rate_meas",   "rad/s", "sensed Euler rate φ̇",             |r| r.sensed.euler_rates.x),
    ("theta_rate_meas", "rad/s", "sensed Euler rate θ̇",             |r| r.sensed.euler_rates.y),
    ("psi_rate_meas",   "rad/s", "sensed Euler rate ψ̇",             |r| r.sensed.euler_rates.z),
    ("vx_meas",         "m/s",   "sensed velocity x, world",        |r| r.sensed.v_w.x),
    ("vy_meas",         "m/s",   "sensed velocity y, world",        |r| r.sensed.v_w.y),
    ("vz_meas",         "m/s",   "sensed velocity z, world",        |r| r.sensed.v_w.z),
];

/// Wind, sliding surfaces and contact, after the per-rotor thrusts.
#[rustfmt::skip]
const TAIL: &[ScalarRow] = &[
    ("wind_x",  "m/s",   "wind (air velocity) x at the vehicle, world", |r| r.wind_w.x),
    ("wind_y",  "m/s",   "wind (air velocity) y at the vehicle, world", |r| r.wind_w.y),
    ("wind_z",  "m/s",   "wind (air velocity) z at the vehicle, world", |r| r.wind_w.z),
    ("s_phi",   "rad/s", "sliding surface s_φ",                         |r| r.command.diagnostics.surfaces[0]),
    ("s_theta", "rad/s", "sliding surface s_θ",                         |r| r.command.diagnostics.surfaces[1]),
    ("s_psi",   "rad/s", "sliding surface s_ψ",                         |r| r.command.diagnostics.surfaces[2]),
    ("s_x",     "m/s",   "sliding surface s_x",                         |r| r.command.diagnostics.surfaces[3]),
    ("s_y",     "m/s",   "sliding surface s_y",                         |r| r.command.diagnostics.surfaces[4]),
    ("s_z",     "m/s",   "sliding surface s_z",                         |r| r.command.diagnostics.surfaces[5]),
    ("contact", "1",     "1 when the body touches the ground or an obstacle, else 0", |r| f64::from(u8::from(r.in_contact))),
    ("qw",      "1",     "true attitude quaternion w (body → world)",   |r| r.q_wb.w),
    ("qx",      "1",     "true attitude quaternion x",                  |r| r.q_wb.i),
    ("qy",      "1",     "true attitude quaternion y",                  |r| r.q_wb.j),
    ("qz",      "1",     "true attitude quaternion z",                  |r| r.q_wb.k),
];

fn speeds(r: &StepRecord) -> &RotorVec {
    &r.rotor_speeds
}
fn speeds_wanted(r: &StepRecord) -> &RotorVec {
    &r.rotor_speeds_wanted
}
fn voltages(r: &StepRecord) -> &RotorVec {
    &r.voltages
}
fn thrusts(r: &StepRecord) -> &RotorVec {
    &r.thrusts
}

/// `prefix1..prefixN`, one column per rotor.
fn push_rotor_group(
    columns: &mut Vec<ColumnDef>,
    n_rotors: usize,
    (prefix, unit, what): (&str, &'static str, &str),
    vector: fn(&StepRecord) -> &RotorVec,
) {
    columns.extend((0..n_rotors).map(|i| ColumnDef {
        name: format!("{prefix}{}", i + 1),
        unit,
        description: format!("{what} of rotor {}", i + 1),
        accessor: Accessor::Rotor(vector, i),
    }));
}

/// Every column of `timeseries.csv`, in file order, for an airframe with `n_rotors` rotors.
///
/// Order: `t, x, y, z, phi, theta, psi, x_ref, y_ref, z_ref, psi_ref, u1..u4, omega1..N`, then
/// `vx, vy, vz, p_b, q_b, r_b, phi_des, theta_des`, the sensed states (`*_meas`),
/// `omega_wanted1..N, voltage1..N, thrust1..N, wind_x, wind_y, wind_z`, the six sliding
/// surfaces `s_*`, `contact` and the attitude quaternion `qw, qx, qy, qz` (ZYX angles are
/// singular at θ = ±90°). The first 19 columns are fixed for quadrotors so that
/// scripts written against the paper's plots keep working.
pub fn csv_columns(n_rotors: usize) -> Vec<ColumnDef> {
    let scalars = |rows: &[ScalarRow]| {
        rows.iter()
            .map(|&(name, unit, what, f)| ColumnDef::scalar(name, unit, what, f))
            .collect::<Vec<_>>()
    };
    let mut columns = scalars(HEAD);
    let n = n_rotors;
    push_rotor_group(&mut columns, n, ("omega", "rad/s", "actual speed"), speeds);
    columns.extend(scalars(MIDDLE));
    push_rotor_group(
        &mut columns,
        n,
        ("omega_wanted", "rad/s", "mixer-requested speed"),
        speeds_wanted,
    );
    push_rotor_group(&mut columns, n, ("voltage", "V", "motor voltage"), voltages);
    push_rotor_group(&mut columns, n, ("thrust", "N", "thrust"), thrusts);
    columns.extend(scalars(TAIL));
    columns
}

/// A Markdown table `| column | unit | meaning |` of `columns`, for the scenario docs.
pub fn columns_markdown_table(columns: &[ColumnDef]) -> String {
    let mut out = String::from("| column | unit | meaning |\n|---|---|---|\n");
    for c in columns {
        // Writing into a String cannot fail.
        let _ = writeln!(out, "| `{}` | {} | {} |", c.name, c.unit, c.description);
    }
    out
}

/// Appends `v` so that it parses back to the same bits: shortest round-trip digits, plain
/// decimal for ordinary magnitudes, exponent form for the very small and very large.
///
/// The text is that of `format!("{v}")` for ordinary magnitudes and `format!("{v:e}")` for
/// the others, made by `zmij`: the same shortest digits, and zmij switches to the exponent form
/// at the same magnitudes, but writes an integral value as `1.0` where `core::fmt` writes `1`,
/// and a positive exponent as `e+16` where `core::fmt` writes `e16`; both are mended here.
/// One exception: when two shortest candidates are equally near the value (an exact decimal
/// tie: 113 of 1.2 M test values, none below 10¹²), the two may take different
/// last digits; both read back as the same bits. Formatting was a fifth of a whole `quadlab
/// run` of the bench scenario with `core::fmt`; zmij takes half the time `ryu` took (which
/// wrote the same text, but for the `+`) and, on this two-vCPU machine, a thread formatting
/// beside the flight slows the flight by most of what it spends.
pub(crate) fn write_f64(out: &mut String, v: f64) {
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format(v);
    let text = text.strip_suffix(".0").unwrap_or(text);
    // Only magnitudes from 10¹⁶ up have a positive exponent (a `str` pattern search per cell
    // would cost more than the formatting saves).
    let exponent_sign = if v.abs() >= 1e16 {
        text.split_once('+')
    } else {
        None
    };
    match exponent_sign {
        Some((mantissa, exponent)) => {
            out.push_str(mantissa);
            out.push_str(exponent);
        }
        None => out.push_str(text),
    }
}

/// Writes `timeseries.csv`: a header from [`csv_columns`], then one row per logged step.
///
/// The file is created (truncated) and its header written at [`Recorder::begin`]; the rows
/// are formatted and written through the csv crate's buffer on a writer thread of the
/// recorder's own (`csv/rows.rs`), and [`Recorder::finish`] waits for the last of them and the
/// flush. Events are not part of the time series; the run summary and the rerun recording
/// carry them.
#[derive(Debug)]
pub struct CsvRecorder {
    path: PathBuf,
    columns: Vec<ColumnDef>,
    rows: Option<rows::RowWriter>,
}

impl CsvRecorder {
    /// A recorder that will write to the file `path`.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self {
            path: path.into(),
            columns: Vec::new(),
            rows: None,
        }
    }

    /// A recorder that will write `dir/timeseries.csv`.
    pub fn in_dir(dir: impl AsRef<Path>) -> Self {
        Self::new(dir.as_ref().join(TIMESERIES_FILE))
    }

    /// The file written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn csv_error(&self, e: ::csv::Error) -> TelemetryError {
        match e.into_kind() {
            ::csv::ErrorKind::Io(source) => TelemetryError::Io {
                path: self.path.clone(),
                source,
            },
            other => TelemetryError::Other(format!("{}: {other:?}", self.path.display())),
        }
    }

    fn io_error(&self, source: std::io::Error) -> TelemetryError {
        TelemetryError::Io {
            path: self.path.clone(),
            source,
        }
    }

    fn not_begun(&self) -> TelemetryError {
        TelemetryError::Other(format!(
            "{}: CSV recorder used before begin() or after finish()",
            self.path.display()
        ))
    }
}

impl Recorder for CsvRecorder {
    fn begin(&mut self, info: &FlightInfo<'_>) -> Result<(), TelemetryError> {
        let file = File::create(&self.path).map_err(|e| self.io_error(e))?;
        let mut writer = ::csv::Writer::from_writer(file);
        self.columns = csv_columns(info.airframe.rotors.len());
        writer
            .write_record(self.columns.iter().map(|c| c.name.as_str()))
            .map_err(|e| self.csv_error(e))?;
        let rows =
            rows::RowWriter::spawn(writer, self.columns.len()).map_err(|e| self.io_error(e))?;
        self.rows = Some(rows);
        Ok(())
    }

    fn record(&mut self, record: &StepRecord) -> Result<(), TelemetryError> {
        let Some(rows) = self.rows.as_mut() else {
            return Err(self.not_begun());
        };
        let result = rows.push(self.columns.iter().map(|c| c.value(record)));
        result.map_err(|e| self.csv_error(e))
    }

    fn event(&mut self, _t: f64, _text: &str) -> Result<(), TelemetryError> {
        Ok(())
    }

    fn finish(&mut self, _outcome: &Outcome) -> Result<(), TelemetryError> {
        let Some(rows) = self.rows.take() else {
            return Err(self.not_begun());
        };
        rows.finish().map_err(|e| self.csv_error(e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::telemetry::test_support::{flight_info, synthetic_record, test_airframe};

    const HEADER_4: &str = "t,x,y,z,phi,theta,psi,x_ref,y_ref,z_ref,psi_ref,u1,u2,u3,u4,\
        omega1,omega2,omega3,omega4,vx,vy,vz,p_b,q_b,r_b,phi_des,theta_des,\
        x_meas,y_meas,z_meas,phi_meas,theta_meas,psi_meas,\
        phi_rate_meas,theta_rate_meas,psi_rate_meas,vx_meas,vy_meas,vz_meas,\
        omega_wanted1,omega_wanted2,omega_wanted3,omega_wanted4,\
        voltage1,voltage2,voltage3,voltage4,thrust1,thrust2,thrust3,thrust4,\
        wind_x,wind_y,wind_z,s_phi,s_theta,s_psi,s_x,s_y,s_z,contact,qw,qx,qy,qz";

    #[test]
    fn header_for_four_rotors_is_exact() {
        let names: Vec<String> = csv_columns(4).into_iter().map(|c| c.name).collect();
        assert_eq!(names.join(","), HEADER_4);
    }

    #[test]
    fn rotor_groups_follow_the_rotor_count() {
        let names: Vec<String> = csv_columns(6).into_iter().map(|c| c.name).collect();
        assert_eq!(names.len(), HEADER_4.split(',').count() + 4 * 2);
        assert!(names.contains(&"omega6".to_owned()) && names.contains(&"thrust6".to_owned()));
        let table = columns_markdown_table(&csv_columns(4));
        assert!(table.contains("| `voltage3` | V | motor voltage of rotor 3 |"));
    }

    #[test]
    fn round_trip_is_bit_exact() -> Result<(), Box<dyn std::error::Error>> {
        let dir = tempfile::tempdir()?;
        let airframe = test_airframe(4);
        let records = [synthetic_record(0.0, 4), synthetic_record(0.001, 4)];
        let mut rec = CsvRecorder::in_dir(dir.path());
        rec.begin(&flight_info(&airframe))?;
        for r in &records {
            rec.record(r)?;
        }
        rec.finish(&Outcome::Completed)?;

        let mut reader = ::csv::Reader::from_path(dir.path().join(TIMESERIES_FILE))?;
        assert_eq!(
            reader.headers()?.iter().collect::<Vec<_>>().join(","),
            HEADER_4
        );
        let columns = csv_columns(4);
        let mut rows = 0;
        for (row, record) in reader.records().zip(&records) {
            let row = row?;
            assert_eq!(row.len(), columns.len());
            for (cell, c) in row.iter().zip(&columns) {
                let parsed: f64 = cell.parse()?;
                assert_eq!(
                    parsed.to_bits(),
                    c.value(record).to_bits(),
                    "{} = {cell}",
                    c.name
                );
            }
            rows += 1;
        }
        assert_eq!(rows, 2);
        Ok(())
    }

    #[test]
    fn same_values_give_same_bytes_and_short_cells() {
        let mut a = String::new();
        for v in [
            0.1 + 0.2,
            1e-300,
            5e-324,
            -0.0,
            1.0,
            2.5e20,
            123.456,
            f64::NAN,
        ] {
            write_f64(&mut a, v);
            a.push(' ');
        }
        assert_eq!(
            a,
            "0.30000000000000004 1e-300 5e-324 -0 1 2.5e20 123.456 NaN "
        );
    }

    /// The formatting `write_f64` had before it used ryu: the text the CSV files always had.
    fn with_core_fmt(v: f64) -> String {
        let a = v.abs();
        if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    #[test]
    fn cells_read_back_exactly_and_are_the_text_core_fmt_writes_but_for_ties() {
        // Random bit patterns (every magnitude), random values of the magnitudes flights log,
        // integers, and the edges of the plain-decimal range.
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut values = vec![
            0.0,
            -0.0,
            1e-5,
            -1e-5,
            9.999999999999999e-6,
            1e16,
            9.999999999999998e15,
            1e15,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            f64::MAX,
            5e-324,
        ];
        for _ in 0..400_000 {
            let bits = next();
            values.push(f64::from_bits(bits));
            values.push((bits >> 11) as f64 / (1u64 << 53) as f64 * 2000.0 - 1000.0);
            values.push(((bits >> 40) as i64 - (1 << 23)) as f64);
        }
        let mut cell = String::new();
        let mut ties = 0;
        let mut min_tie = f64::INFINITY;
        for v in &values {
            cell.clear();
            write_f64(&mut cell, *v);
            let core = with_core_fmt(*v);
            let back: f64 = cell.parse().expect("a cell parses");
            assert!(
                back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()),
                "{cell} does not read back as {v:e}"
            );
            if cell != core {
                // Two shortest candidates equally near the value: zmij and core::fmt may take
                // either last digit. Same length, same digits but the last, one apart.
                let (a, b) = (cell.as_bytes(), core.as_bytes());
                let last = a.iter().zip(b).rposition(|(x, y)| x != y);
                assert!(
                    a.len() == b.len()
                        && last.is_some_and(|i| {
                            a[..i] == b[..i]
                                && a[i + 1..] == b[i + 1..]
                                && a[i].abs_diff(b[i]) == 1
                                && (i + 1 == a.len() || a[i + 1] == b'e')
                        }),
                    "{:#x}: zmij {cell}, core::fmt {core}",
                    v.to_bits()
                );
                ties += 1;
                min_tie = min_tie.min(v.abs());
            }
        }
        println!(
            "{ties} ties in {} values, the smallest at {min_tie:e}",
            values.len()
        );
        assert!(ties * 10_000 < values.len(), "{ties} differences");
    }

    #[test]
    fn uncreatable_file_is_an_io_error_naming_the_path() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("no_such_dir").join(TIMESERIES_FILE);
        let airframe = test_airframe(4);
        let err = CsvRecorder::new(&path).begin(&flight_info(&airframe));
        match err {
            Err(e @ TelemetryError::Io { .. }) => {
                assert!(e.to_string().contains(&path.display().to_string()), "{e}");
                assert!(matches!(e, TelemetryError::Io { path: ref p, .. } if *p == path));
            }
            other => panic!("expected TelemetryError::Io, got {other:?}"),
        }
    }

    #[test]
    fn record_before_begin_is_an_error() {
        let mut rec = CsvRecorder::new("unused.csv");
        assert!(matches!(
            rec.record(&synthetic_record(0.0, 4)),
            Err(TelemetryError::Other(_))
        ));
    }
}

//! `bodies.csv`: the world besides the vehicle — every body's position, attitude (quaternion
//! and ZYX angles), velocity and contact flag, every attachment's tension, length, swing and
//! taut flag — and an articulated vehicle's joints (true state, drive effort, and the sensed
//! readings of joints with a sensor) — one row per logged step, beside `timeseries.csv`.

use super::csv::rows::RowWriter;
use super::record::{FlightInfo, Recorder, StepRecord, TelemetryError, WorldRecord};
use crate::outcome::Outcome;
use crate::world::{AttachmentState, BodyState, WorldLayout};
use std::fs::File;
use std::path::PathBuf;

/// File name of the bodies and attachments table inside a run directory.
pub const BODIES_FILE: &str = "bodies.csv";

type BodyField = (
    &'static str,
    &'static str,
    &'static str,
    fn(&BodyState, bool) -> f64,
);
type AttachmentField = (
    &'static str,
    &'static str,
    &'static str,
    fn(&AttachmentState) -> f64,
);

/// Per-body columns, `<body>.<suffix>`.
#[rustfmt::skip]
pub const BODY_FIELDS: &[BodyField] = &[
    ("x",       "m",   "position x, world",                 |b, _| b.p_w.x),
    ("y",       "m",   "position y, world",                 |b, _| b.p_w.y),
    ("z",       "m",   "position z (up), world",            |b, _| b.p_w.z),
    ("qw",      "1",   "attitude quaternion w (body → world)", |b, _| b.q_wb.w),
    ("qx",      "1",   "attitude quaternion x",             |b, _| b.q_wb.i),
    ("qy",      "1",   "attitude quaternion y",             |b, _| b.q_wb.j),
    ("qz",      "1",   "attitude quaternion z",             |b, _| b.q_wb.k),
    ("phi",     "rad", "roll φ (ZYX Euler)",                |b, _| b.q_wb.euler_angles().0),
    ("theta",   "rad", "pitch θ (ZYX Euler)",               |b, _| b.q_wb.euler_angles().1),
    ("psi",     "rad", "yaw ψ (ZYX Euler)",                 |b, _| b.q_wb.euler_angles().2),
    ("vx",      "m/s", "velocity x, world",                 |b, _| b.v_w.x),
    ("vy",      "m/s", "velocity y, world",                 |b, _| b.v_w.y),
    ("vz",      "m/s", "velocity z, world",                 |b, _| b.v_w.z),
    ("contact", "1",   "1 when the body touches anything",  |_, c| f64::from(u8::from(c))),
];

/// Per-attachment columns, `<attachment>.<suffix>`.
#[rustfmt::skip]
pub const ATTACHMENT_FIELDS: &[AttachmentField] = &[
    ("tension_n", "N",   "force at the upper end (joint impulse / dt)",             |a| a.tension_n),
    ("length_m",  "m",   "distance between the two attachment points",              |a| a.length_m),
    ("swing_rad", "rad", "angle of the lower point from the vertical below the upper", |a| a.swing_rad),
    ("taut",      "1",   "1 while the link carries force (a rope is taut)",         |a| f64::from(u8::from(a.taut))),
    ("released",  "1",   "1 once released",                                         |a| f64::from(u8::from(a.released))),
];

type JointField = (
    &'static str,
    &'static str,
    &'static str,
    fn(&crate::world::JointState) -> f64,
);

/// Per-joint columns of an articulated vehicle, `<joint>.<suffix>` (units: rad for revolute and
/// continuous joints, m for prismatic ones).
#[rustfmt::skip]
pub const JOINT_FIELDS: &[JointField] = &[
    ("q",      "rad or m",     "joint position (0 at the URDF's zero)",                      |j| j.position),
    ("qdot",   "rad/s or m/s", "joint velocity",                                             |j| j.velocity),
    ("effort", "N·m or N",     "what the drive applies (its law at this state, capped; 0 passive)", |j| j.effort),
];

/// Per-joint columns of a joint with a `[[joint]] sensor`, after its [`JOINT_FIELDS`]: the
/// reading the controller was given at the logged step (`SensedState::joints`).
#[rustfmt::skip]
pub const JOINT_SENSOR_FIELDS: &[(&str, &str, &str)] = &[
    ("q_meas",    "rad or m",     "sensed joint position"),
    ("qdot_meas", "rad/s or m/s", "sensed joint velocity"),
];

/// Column names of `bodies.csv` for `layout`, in file order.
pub fn bodies_columns(layout: &WorldLayout) -> Vec<String> {
    let mut names = vec!["t".to_string()];
    for b in &layout.bodies {
        names.extend(BODY_FIELDS.iter().map(|f| format!("{}.{}", b.name, f.0)));
    }
    for a in &layout.attachments {
        names.extend(
            ATTACHMENT_FIELDS
                .iter()
                .map(|f| format!("{}.{}", a.name, f.0)),
        );
    }
    for (k, j) in layout.joints.iter().enumerate() {
        names.extend(JOINT_FIELDS.iter().map(|f| format!("{j}.{}", f.0)));
        if layout.sensed_joints.contains(&k) {
            names.extend(JOINT_SENSOR_FIELDS.iter().map(|f| format!("{j}.{}", f.0)));
        }
    }
    names
}

/// Writes `bodies.csv` (created at `begin_world`, so a flight without bodies writes nothing).
#[derive(Debug)]
pub struct BodiesCsvRecorder {
    path: PathBuf,
    /// The rows' writer thread (see `csv/rows.rs`), from `begin_world` to `finish`.
    rows: Option<RowWriter>,
    /// The row being assembled.
    row: Vec<f64>,
    /// Per moving joint: whether it is sensed, and its last reading (position, velocity).
    readings: Vec<Option<(f64, f64)>>,
}

impl BodiesCsvRecorder {
    /// A recorder that will write to `path`.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self {
            path: path.into(),
            rows: None,
            row: Vec::new(),
            readings: Vec::new(),
        }
    }

    fn error(&self, e: ::csv::Error) -> TelemetryError {
        match e.into_kind() {
            ::csv::ErrorKind::Io(source) => TelemetryError::Io {
                path: self.path.clone(),
                source,
            },
            other => TelemetryError::Other(format!("{}: {other:?}", self.path.display())),
        }
    }
}

impl Recorder for BodiesCsvRecorder {
    fn begin(&mut self, _info: &FlightInfo<'_>) -> Result<(), TelemetryError> {
        Ok(())
    }

    fn begin_world(&mut self, layout: &WorldLayout) -> Result<(), TelemetryError> {
        let file = File::create(&self.path).map_err(|source| TelemetryError::Io {
            path: self.path.clone(),
            source,
        })?;
        let mut writer = ::csv::Writer::from_writer(file);
        let columns = bodies_columns(layout);
        writer.write_record(&columns).map_err(|e| self.error(e))?;
        let rows =
            RowWriter::spawn(writer, columns.len()).map_err(|source| TelemetryError::Io {
                path: self.path.clone(),
                source,
            })?;
        self.rows = Some(rows);
        self.readings = (0..layout.joints.len())
            .map(|k| {
                layout
                    .sensed_joints
                    .contains(&k)
                    .then_some((f64::NAN, f64::NAN))
            })
            .collect();
        Ok(())
    }

    /// Vehicle 0's record comes before the world's at the same step: its joint readings are
    /// kept for that row.
    fn record(&mut self, record: &StepRecord) -> Result<(), TelemetryError> {
        for r in &record.sensed.joints {
            if let Some(Some(slot)) = self.readings.get_mut(r.joint) {
                *slot = (r.position, r.velocity);
            }
        }
        Ok(())
    }

    fn record_world(&mut self, r: &WorldRecord<'_>) -> Result<(), TelemetryError> {
        let Some(rows) = self.rows.as_mut() else {
            return Ok(());
        };
        let row = &mut self.row;
        row.clear();
        row.push(r.t);
        for (b, contact) in r.bodies.iter().zip(r.body_contact) {
            row.extend(BODY_FIELDS.iter().map(|f| (f.3)(b, *contact)));
        }
        for a in r.attachments {
            row.extend(ATTACHMENT_FIELDS.iter().map(|f| (f.3)(a)));
        }
        for (k, j) in r.joints.iter().enumerate() {
            row.extend(JOINT_FIELDS.iter().map(|f| (f.3)(j)));
            if let Some(Some((q, qdot))) = self.readings.get(k) {
                row.extend([*q, *qdot]);
            }
        }
        let result = rows.push(row.drain(..));
        result.map_err(|e| self.error(e))
    }

    fn event(&mut self, _t: f64, _text: &str) -> Result<(), TelemetryError> {
        Ok(())
    }

    fn finish(&mut self, _outcome: &Outcome) -> Result<(), TelemetryError> {
        match self.rows.take() {
            Some(rows) => rows.finish().map_err(|e| self.error(e)),
            None => Ok(()),
        }
    }
}

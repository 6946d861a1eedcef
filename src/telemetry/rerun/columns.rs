//! Per-record values buffered for one entity and sent to rerun as one column chunk.
//!
//! Logged one row at a time, every value costs the SDK a row for its batcher thread to gather
//! into chunks (about 4 µs each); buffered and sent with `send_columns`, a few hundred records
//! are one chunk and the batcher does nothing. The vehicle's plots and scene, the world's
//! bodies, obstacles, cables and plots, and the links of an articulated vehicle all go out
//! this way.

use super::{f3, quat};
use ::rerun::{
    EntityPath, RecordingStream, RecordingStreamResult, Scalars, SerializedComponentColumn,
    TimeColumn, TimelineName, Transform3D,
};
use nalgebra::{UnitQuaternion, Vector3};

/// The time column of `times` on `timeline`.
pub(super) fn time_column(timeline: TimelineName, times: &[f64]) -> TimeColumn {
    TimeColumn::new_duration_secs(timeline, times.iter().copied())
}

/// Sends the `columns` built for the buffered `times` to `path` as one chunk and empties
/// `times`; nothing at all when no time is buffered.
pub(super) fn send_at<C>(
    rec: &RecordingStream,
    path: &EntityPath,
    timeline: TimelineName,
    times: &mut Vec<f64>,
    columns: impl FnOnce() -> ::rerun::SerializationResult<C>,
) -> RecordingStreamResult<()>
where
    C: IntoIterator<Item = SerializedComponentColumn>,
{
    if times.is_empty() {
        return Ok(());
    }
    rec.send_columns(path.clone(), [time_column(timeline, times)], columns()?)?;
    times.clear();
    Ok(())
}

/// An entity's transform (translation and rotation) at each record.
#[derive(Default)]
pub(super) struct Poses {
    times: Vec<f64>,
    translations: Vec<[f32; 3]>,
    rotations: Vec<::rerun::Quaternion>,
}

impl Poses {
    pub fn push(&mut self, t: f64, p: &Vector3<f64>, q: &UnitQuaternion<f64>) {
        self.times.push(t);
        self.translations.push(f3(p));
        self.rotations.push(quat(q));
    }

    /// Sends what is buffered to `path` and empties the buffer.
    pub fn send(
        &mut self,
        rec: &RecordingStream,
        path: &EntityPath,
        timeline: TimelineName,
    ) -> RecordingStreamResult<()> {
        send_at(rec, path, timeline, &mut self.times, || {
            Transform3D::update_fields()
                .with_many_translation(self.translations.drain(..))
                .with_many_quaternion(self.rotations.drain(..))
                .columns_of_unit_batches()
        })
    }
}

/// A one-line plotted series: a scalar at each record.
#[derive(Default)]
pub(super) struct ScalarColumn {
    times: Vec<f64>,
    values: Vec<f64>,
}

impl ScalarColumn {
    pub fn push(&mut self, t: f64, value: f64) {
        self.times.push(t);
        self.values.push(value);
    }

    /// Sends what is buffered to `path` and empties the buffer.
    pub fn send(
        &mut self,
        rec: &RecordingStream,
        path: &EntityPath,
        timeline: TimelineName,
    ) -> RecordingStreamResult<()> {
        send_at(rec, path, timeline, &mut self.times, || {
            Scalars::new(self.values.drain(..)).columns_of_unit_batches()
        })
    }
}

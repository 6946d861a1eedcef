//! One vehicle's per-record entities in a recording: its moving 3D scene (body transform,
//! links, thrust and wind arrows, reference point, trail) and its plotted series, buffered and
//! sent as one column chunk per entity (see [`columns`](super::columns)).

use super::columns::{send_at, time_column, Poses};
use super::series::{Series, Signal};
use super::trail::{LevelChange, Trail};
use super::{f3, scene, RerunParameters};
use crate::telemetry::{paths, FlightInfo, StepRecord};
use ::rerun::{
    Arrows3D, EntityPath, LineStrip3D, LineStrips3D, Points3D, RecordingStream, Scalars,
    SeriesLines, TimelineName,
};
use nalgebra::Vector3;

/// One vehicle's moving 3D entities: body transform, thrust arrows, wind arrow, reference
/// point, trail.
///
/// Their per-record values are buffered and sent as one column chunk per entity whenever the
/// recorder sends its batch, like the scalars: logged row by row they were seven SDK rows a
/// record (a transform, four arrows, the wind, the reference point) plus the trail head, and
/// most of a saved recording's cost.
pub(super) struct VehicleScene {
    root: String,
    quad: EntityPath,
    thrust: Vec<(EntityPath, Vector3<f64>)>,
    wind: EntityPath,
    reference: EntityPath,
    trail_head: EntityPath,
    trail: Trail,
    /// The trail's levels (see [`trail`](super::trail)), created as the trail grows.
    trail_levels: Vec<TrailLevel>,
    trail_radius_m: f32,
    /// The body's transform at each record.
    pose: Poses,
    /// An articulated airframe's moving links (`world/quad/links/<link>`), by link index,
    /// and their transforms relative to the body (from the world records).
    pub links: Vec<(EntityPath, Poses)>,
    /// What has been recorded since the last [`VehicleScene::send`].
    pending: PendingScene,
}

/// A vehicle's buffered 3D values, one entry per record (per rotor for the thrust arrows).
#[derive(Default)]
struct PendingScene {
    times: Vec<f64>,
    /// Per rotor: (times, arrow vectors); a record lacking a rotor's thrust leaves a gap.
    thrusts: Vec<(Vec<f64>, Vec<[f32; 3]>)>,
    wind_origins: Vec<[f32; 3]>,
    wind_vectors: Vec<[f32; 3]>,
    reference: Vec<[f32; 3]>,
    trail_heads: Vec<LineStrip3D>,
}

/// One level of the trail: its entity and its changes not yet sent, each a time and the
/// strips the level holds from then on (one, or none once merged into a higher level).
struct TrailLevel {
    path: EntityPath,
    times: Vec<f64>,
    strips: Vec<LineStrip3D>,
    strips_per_change: Vec<usize>,
}

impl TrailLevel {
    fn push(&mut self, t: f64, change: LevelChange<'_>) {
        self.times.push(t);
        let strips = match change {
            LevelChange::Set(points) => {
                self.strips
                    .push(LineStrip3D::from_iter(points.iter().copied()));
                1
            }
            LevelChange::Cleared => 0,
        };
        self.strips_per_change.push(strips);
    }

    /// Sends the buffered changes as one chunk, each strip in the trail's colour.
    fn send(
        &mut self,
        rec: &RecordingStream,
        timeline: TimelineName,
        radius_m: f32,
    ) -> ::rerun::RecordingStreamResult<()> {
        let TrailLevel {
            path,
            times,
            strips,
            strips_per_change,
        } = self;
        let n = strips.len();
        let counts = std::mem::take(strips_per_change);
        send_at(rec, path, timeline, times, || {
            LineStrips3D::update_fields()
                .with_strips(strips.drain(..))
                .with_colors(std::iter::repeat_n(scene::trail_color(), n))
                .with_radii(std::iter::repeat_n(radius_m, n))
                .columns(counts)
        })
    }
}

impl VehicleScene {
    /// The entities of the vehicle `info` describes, under `root`.
    pub fn new(info: &FlightInfo<'_>, root: &str, params: &RerunParameters) -> VehicleScene {
        let at = |p: &str| EntityPath::from(paths::at(root, p));
        let n_rotors = info.airframe.rotors.len();
        VehicleScene {
            root: root.to_string(),
            quad: at(paths::QUAD),
            thrust: (0..n_rotors)
                .map(|i| {
                    let mount = scene::rotor_mount(info.airframe, i);
                    (at(&paths::thrust_of(&mount.entity)), mount.axis)
                })
                .collect(),
            wind: at(paths::WIND_ARROW),
            reference: at(paths::REFERENCE_POINT),
            trail_head: at(paths::TRAIL_HEAD),
            trail: Trail::new(params.trail_segment_len),
            trail_levels: Vec::new(),
            trail_radius_m: params.trail_radius_m as f32,
            links: info
                .airframe
                .articulation
                .links
                .iter()
                .map(|l| (at(&paths::quad_link(&l.name)), Poses::default()))
                .collect(),
            pose: Poses::default(),
            pending: PendingScene {
                thrusts: vec![(Vec::new(), Vec::new()); n_rotors],
                ..PendingScene::default()
            },
        }
    }

    /// Buffers the record's pose, arrows, reference point and trail.
    pub fn step(&mut self, r: &StepRecord, params: &RerunParameters) {
        self.pose.push(r.t, &r.p_w, &r.q_wb);
        let p = &mut self.pending;
        p.times.push(r.t);
        for (i, ((times, vectors), (_, axis))) in p.thrusts.iter_mut().zip(&self.thrust).enumerate()
        {
            if let Some(thrust) = r.thrusts.get(i) {
                times.push(r.t);
                vectors.push(f3(&(axis * (thrust * params.thrust_scale_m_per_n))));
            }
        }
        p.wind_origins.push(f3(&r.p_w));
        p.wind_vectors.push(f3(&(r.wind_w * params.wind_scale_s)));
        p.reference.push(f3(&r.reference.p_w));

        let (root, levels, t) = (&self.root, &mut self.trail_levels, r.t);
        self.trail.push(f3(&r.p_w), |j, change| {
            if j == levels.len() {
                levels.push(TrailLevel {
                    path: paths::at(root, &paths::trail_level(j)).into(),
                    times: Vec::new(),
                    strips: Vec::new(),
                    strips_per_change: Vec::new(),
                });
            }
            levels[j].push(t, change);
        });
        self.pending
            .trail_heads
            .push(LineStrip3D::from_iter(self.trail.head().iter().copied()));
    }

    /// Sends everything buffered, one column chunk per entity.
    pub fn send(
        &mut self,
        rec: &RecordingStream,
        timeline: TimelineName,
    ) -> ::rerun::RecordingStreamResult<()> {
        self.pose.send(rec, &self.quad, timeline)?;
        for (path, poses) in &mut self.links {
            poses.send(rec, path, timeline)?;
        }
        for level in &mut self.trail_levels {
            level.send(rec, timeline, self.trail_radius_m)?;
        }
        let p = &mut self.pending;
        if p.times.is_empty() {
            return Ok(());
        }
        let index = |times: &[f64]| time_column(timeline, times);
        for ((times, vectors), (path, _)) in p.thrusts.iter_mut().zip(&self.thrust) {
            send_at(rec, path, timeline, times, || {
                Arrows3D::update_fields()
                    .with_vectors(vectors.drain(..))
                    .columns_of_unit_batches()
            })?;
        }
        rec.send_columns(
            self.wind.clone(),
            [index(&p.times)],
            Arrows3D::update_fields()
                .with_origins(p.wind_origins.drain(..))
                .with_vectors(p.wind_vectors.drain(..))
                .columns_of_unit_batches()?,
        )?;
        rec.send_columns(
            self.reference.clone(),
            [index(&p.times)],
            Points3D::update_fields()
                .with_positions(p.reference.drain(..))
                .columns_of_unit_batches()?,
        )?;
        rec.send_columns(
            self.trail_head.clone(),
            [index(&p.times)],
            LineStrips3D::update_fields()
                .with_strips(p.trail_heads.drain(..))
                .columns_of_unit_batches()?,
        )?;
        p.times.clear();
        Ok(())
    }
}

/// One vehicle's plotted series: where each goes and the values not yet sent.
pub(super) struct VehiclePlots {
    series: Vec<(Series, EntityPath)>,
    /// Per series, the times and the values (one per line, row after row) not yet sent
    /// (see [`LIVE_BATCH`](super::LIVE_BATCH)).
    pending: Vec<(Vec<f64>, Vec<f64>)>,
}

impl VehiclePlots {
    /// The series of a vehicle with `n_rotors` rotors under `root` (`plots` for vehicle 0,
    /// `plots/<name>` for a fleet's others), their lines' names, units and colours logged once.
    pub fn begin(
        rec: &RecordingStream,
        n_rotors: usize,
        root: &str,
    ) -> ::rerun::RecordingStreamResult<VehiclePlots> {
        let series: Vec<(Series, EntityPath)> = Series::all(n_rotors)
            .into_iter()
            .map(|s| {
                let path = EntityPath::from(paths::plots_at(root, &s.path));
                (s, path)
            })
            .collect();
        for (s, path) in &series {
            let styles: Vec<_> = s.signals.iter().map(|l| l.style()).collect();
            rec.log_static(
                path.clone(),
                &SeriesLines::new()
                    .with_names(s.signals.iter().map(|l| l.label()))
                    .with_colors(styles.iter().map(|(color, _)| *color))
                    .with_widths(styles.iter().map(|(_, width)| *width)),
            )?;
        }
        Ok(VehiclePlots {
            pending: vec![(Vec::new(), Vec::new()); series.len()],
            series,
        })
    }

    /// Buffers the record's values.
    pub fn push(&mut self, r: &StepRecord) {
        for ((series, _), (times, values)) in self.series.iter().zip(&mut self.pending) {
            times.push(r.t);
            let value = |line: &Signal| line.value(r).unwrap_or(f64::NAN);
            values.extend(series.signals.iter().map(value));
        }
    }

    /// Sends every buffered row as one column chunk per series, on `timeline`: a row per
    /// record, an instance per line.
    pub fn send(
        &mut self,
        rec: &RecordingStream,
        timeline: TimelineName,
    ) -> ::rerun::RecordingStreamResult<()> {
        for ((series, path), (times, values)) in self.series.iter().zip(&mut self.pending) {
            let rows = std::iter::repeat_n(series.signals.len(), times.len());
            send_at(rec, path, timeline, times, || {
                Scalars::new(values.drain(..)).columns(rows)
            })?;
        }
        Ok(())
    }
}

//! The rerun recorder: a flight as a scrubbable 3D scene with its signals plotted beside it.
//!
//! [`RerunRecorder`] streams every logged step to any mix of destinations ([`RerunMode`]):
//! an `.rrd` file, a viewer it spawns, a viewer at an address. All of them hang off one
//! `RecordingStream` through the SDK's multi-sink, so `save` + `spawn` costs one encoding.
//! A viewer that cannot be reached is reported once on stderr and left out; the flight goes
//! on and a requested file is still written.
//!
//! # What is logged
//!
//! On the `sim_time` duration timeline (the SDK's wall-clock `log_time` and `log_tick`
//! timelines are turned off, so a recording depends on the flight only), with entity paths
//! from [`paths`](super::paths):
//!
//! * once, at [`Recorder::begin`]: z-up view coordinates; the airframe's collision shapes
//!   and rotor discs (green CCW, red CW) as children of [`paths::QUAD`](super::paths::QUAD),
//!   so they move with its transform; the reference path; the ground with a 1 m grid; the
//!   names, units and colours of every plotted series; the viewer layout (see below). An
//!   articulated airframe's moving links draw their shapes (in their own frames) below
//!   [`paths::quad_link`](super::paths::quad_link) instead, each moved by its own transform;
//!   so does a rotor that rides a moving link (a tilt-rotor: its disc and thrust arrow below
//!   [`paths::link_rotor`](super::paths::link_rotor), turning with the link as its thrust does).
//! * every record: the body transform (`p_w`, `q_wb`); each rotor's thrust arrow in the body
//!   frame (only its vector: origin and colour are static); the wind arrow at the vehicle;
//!   the current reference point; the trail; the plotted signals, one entity per plot with
//!   one `Scalars` instance per line ([`series::Series`]: each position with its reference
//!   and sensed value, each angle with its wanted and sensed value, U1…U4, rotor speeds
//!   actual then wanted, voltages, attitude and position sliding surfaces, wind). All of
//!   these are buffered and sent as one column chunk per entity every [`LIVE_BATCH`] records
//!   (one simulated second at 100 Hz) while a viewer watches, in equal parts of at most
//!   [`FILE_BATCH`] when only files receive them ([`batch_records`]), which is what keeps a
//!   saved recording cheap; only a finished trail segment is logged when it ends.
//! * every world record of an articulated vehicle 0: each moving link's `Transform3D`
//!   relative to the body (its pose in the body frame, so the hierarchy below the body
//!   transform places it in the world), and its joint's position as a plotted series.
//! * every record of vehicle 0 with joint sensors: each sensed joint position beside its truth
//!   (`plots/joints/<joint>/sensed`).
//! * a fleet's vehicles 1..N the same, each under its own roots: its airframe, trail,
//!   reference path and point, thrust and wind arrows under
//!   [`paths::vehicle_root`](super::paths::vehicle_root) (`world/<name>/…`), its series
//!   under [`paths::vehicle_plots`](super::paths::vehicle_plots) (`plots/<name>/…`); vehicle
//!   0 keeps the single-vehicle paths.
//! * events and the outcome as a text log on [`paths::EVENTS`](super::paths::EVENTS), plus
//!   ground contact starting and ending.
//!
//! The trail is cut into finished segments of [`RerunParameters::trail_segment_len`] steps,
//! counted in binary on a few *level* entities (level `j` holds `2^j` segments or nothing;
//! see [`trail`]), plus a short head that ends at the vehicle. Scrubbing back hides what was
//! not yet flown, and no record re-sends the history.
//!
//! # Layout
//!
//! A blueprint built with the SDK (3D view and event log on the left; tabs of plots —
//! positions, angles, controls, rotor speeds, voltages, sliding surfaces, wind — on the right;
//! a fleet has one such set of tabs per vehicle, selected by the vehicle's name)
//! travels in the same stream, so `rerun recording.rrd` opens with it. It is sent as the
//! application's *default* layout, not forced active: a layout the user arranged in a live
//! viewer survives the next flight, and `rerun recording.rrd my_layout.rbl` still wins.
//! (The Rust SDK 0.36 blueprint API cannot set view properties such as the 3D camera; the
//! first camera frames the whole scene — double-click the vehicle to close in.)

mod blueprint;
mod columns;
mod rrd_file;
mod scene;
mod series;
mod sinks;
mod trail;
mod vehicle;
mod world;

use super::{paths, FlightInfo, Recorder, RerunMode, StepRecord, TelemetryError};
use crate::outcome::Outcome;
use ::rerun::{
    EntityPath, RecordingStream, RecordingStreamBuilder, SeriesLines, TextLog, TimelineName,
};
use columns::ScalarColumn;
use nalgebra::{UnitQuaternion, Vector3};
use vehicle::{VehiclePlots, VehicleScene};

/// Application id of quadlab recordings; the viewer keys remembered layouts on it.
pub const APPLICATION_ID: &str = "quadlab";

/// How the recording draws a flight. Plain numbers; the defaults suit a ~0.5 m quadrotor.
#[derive(Clone, Debug, PartialEq)]
pub struct RerunParameters {
    /// Length of a thrust arrow per newton of thrust, m/N.
    pub thrust_scale_m_per_n: f64,
    /// Length of the wind arrow per m/s of wind, m/(m/s).
    pub wind_scale_s: f64,
    /// Steps per finished trail segment (at least 1). The head, the points since the last
    /// finished segment, is re-sent at each record, so a record costs up to this many points;
    /// the finished part of a flight of `n` records is `log₂(n / trail_segment_len) + 1`
    /// entities, each point sent at most once per entity (see `rerun/trail.rs`).
    pub trail_segment_len: usize,
    /// Line radius of the trail, m.
    pub trail_radius_m: f64,
    /// How long to wait for a viewer at an address to accept the stream, s.
    pub connect_timeout_s: f64,
    /// How long to wait for a spawned viewer to start listening, s.
    pub spawn_timeout_s: f64,
}

impl Default for RerunParameters {
    fn default() -> Self {
        Self {
            thrust_scale_m_per_n: 0.05,
            wind_scale_s: 0.1,
            trail_segment_len: 16,
            trail_radius_m: 0.008,
            connect_timeout_s: 2.0,
            spawn_timeout_s: 15.0,
        }
    }
}

/// A [`Recorder`] writing to rerun (file and/or live viewers).
pub struct RerunRecorder {
    params: RerunParameters,
    live: Vec<RerunMode>,
    /// The `.rrd` files among the destinations, whose failed writes `finish` reports.
    files: Vec<rrd_file::RrdFile>,
    state: State,
}

enum State {
    /// Destinations open, stream not yet built (it needs the flight's name and geometry).
    Ready(Vec<Box<dyn ::rerun::sink::LogSink>>),
    /// Flying (or nowhere to send anything: `None`).
    Flying(Option<Box<Flight>>),
    /// `finish` was called.
    Done,
}

/// Everything needed per step, resolved once at `begin` so a step does no path parsing.
struct Flight {
    rec: RecordingStream,
    timeline: TimelineName,
    /// Vehicle 0's moving 3D entities (under `world`).
    scene: VehicleScene,
    /// Vehicle 0's plotted series (under `plots`).
    plots: VehiclePlots,
    /// A fleet's other vehicles, by index − 1: each one's 3D entities under `world/<name>`
    /// and its series under `plots/<name>`.
    others: Vec<Option<(VehicleScene, VehiclePlots)>>,
    events: EntityPath,
    in_contact: Option<bool>,
    last_t: f64,
    /// Bodies, obstacles and attachments (flights with a world besides the vehicle).
    world: Option<world::WorldScene>,
    /// Per moving joint of vehicle 0, where its sensed position is plotted (logged only for
    /// the joints a scenario declares a sensor for).
    joint_sensed: Vec<SensedJoint>,
    /// Records to buffer before everything buffered is sent ([`batch_records`]).
    batch: usize,
    /// Vehicle 0's records buffered since the last send: one count for every vehicle and the
    /// world, which are recorded at the same instants.
    pending_records: usize,
    /// Whether the static rows logged before the first record have been pushed on
    /// ([`Flight::step`]).
    statics_pushed: bool,
}

/// Where a joint's sensed position is plotted, and the readings not yet sent.
struct SensedJoint {
    path: EntityPath,
    name: String,
    /// The series is named when its first reading comes, since only then is it known to
    /// exist.
    styled: bool,
    positions: ScalarColumn,
}

impl RerunRecorder {
    /// Opens the destinations in `modes` with default drawing parameters.
    ///
    /// `Off` entries are ignored (all `Off` or empty: a recorder that does nothing); duplicate
    /// modes count once. Relative save paths are taken as given: resolve them against the run
    /// directory first with [`RerunMode::resolved_in`].
    ///
    /// # Errors
    /// A `.rrd` file that cannot be created, or a `connect=` address that is not one. An
    /// unreachable viewer is *not* an error: it is reported once on stderr and left out
    /// ([`Self::live_modes`] tells what is left).
    pub fn new(modes: &[RerunMode]) -> Result<Self, TelemetryError> {
        Self::with_parameters(modes, RerunParameters::default())
    }

    /// [`Self::new`] with explicit drawing and timeout parameters.
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn with_parameters(
        modes: &[RerunMode],
        params: RerunParameters,
    ) -> Result<Self, TelemetryError> {
        let d = sinks::open(modes, &params)?;
        Ok(Self {
            params,
            live: d.live,
            files: d.files,
            state: State::Ready(d.sinks),
        })
    }

    /// A recorder that records nothing (rerun off).
    pub fn disabled() -> Self {
        Self {
            params: RerunParameters::default(),
            live: Vec::new(),
            files: Vec::new(),
            state: State::Ready(Vec::new()),
        }
    }

    /// The destinations actually receiving the recording (requested minus unreachable).
    pub fn live_modes(&self) -> &[RerunMode] {
        &self.live
    }

    /// Whether anything is being recorded.
    pub fn is_enabled(&self) -> bool {
        !self.live.is_empty()
    }

    fn flight(&mut self) -> Result<Option<&mut Flight>, TelemetryError> {
        match &mut self.state {
            State::Flying(f) => Ok(f.as_deref_mut()),
            State::Ready(_) => Err(TelemetryError::Other(
                "rerun recorder used before begin()".into(),
            )),
            State::Done => Err(TelemetryError::Other(
                "rerun recorder used after finish()".into(),
            )),
        }
    }
}

fn sdk_err(e: impl std::fmt::Display) -> TelemetryError {
    TelemetryError::Other(format!("rerun: {e}"))
}

/// Body/world vectors as the f32 triples rerun draws.
pub(super) fn f3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// A nalgebra rotation as rerun's (x, y, z, w) quaternion.
pub(super) fn quat(q: &UnitQuaternion<f64>) -> ::rerun::Quaternion {
    ::rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
}

impl Recorder for RerunRecorder {
    fn begin(&mut self, info: &FlightInfo<'_>) -> Result<(), TelemetryError> {
        let sinks = match std::mem::replace(&mut self.state, State::Done) {
            State::Ready(s) => s,
            other => {
                self.state = other;
                return Err(TelemetryError::Other(
                    "rerun recorder: begin() twice".into(),
                ));
            }
        };
        if sinks.is_empty() {
            self.state = State::Flying(None);
            return Ok(());
        }
        let rec = RecordingStreamBuilder::new(APPLICATION_ID)
            .recording_name(info.name)
            .with_default_blueprint(blueprint::layout(
                info.vehicles,
                info.attachments,
                !info.airframe.articulation.links.is_empty(),
            ))
            .set_sinks(sinks)
            .map_err(sdk_err)?;
        rec.set_log_time_enabled(false);
        rec.set_log_tick_enabled(false);
        let timeline = TimelineName::from_static_str(blueprint::TIMELINE);
        rec.set_duration_secs(timeline, 0.0);

        scene::log_static(&rec, info, &self.params).map_err(sdk_err)?;
        let n = info.airframe.rotors.len();
        let plots = VehiclePlots::begin(&rec, n, paths::PLOTS).map_err(sdk_err)?;
        let flight = Flight {
            timeline,
            scene: VehicleScene::new(info, paths::WORLD, &self.params),
            plots,
            others: Vec::new(),
            events: paths::EVENTS.into(),
            in_contact: None,
            last_t: 0.0,
            world: None,
            batch: batch_records(&self.live, expected_records(info)),
            pending_records: 0,
            statics_pushed: false,
            joint_sensed: info
                .airframe
                .articulation
                .links
                .iter()
                .map(|l| SensedJoint {
                    path: EntityPath::from(paths::joint_sensed(&l.joint.name)),
                    name: format!("{} sensed", l.joint.name),
                    styled: false,
                    positions: ScalarColumn::default(),
                })
                .collect(),
            rec,
        };
        let text = format!(
            "flight {:?} begins: airframe {:?}, {} rotors, log rate {} Hz, {} s",
            info.name, info.airframe.name, n, info.log_rate_hz, info.duration_s
        );
        flight
            .rec
            .log(
                flight.events.clone(),
                &TextLog::new(text).with_level("INFO"),
            )
            .map_err(sdk_err)?;
        self.state = State::Flying(Some(Box::new(flight)));
        Ok(())
    }

    fn begin_vehicle(
        &mut self,
        vehicle: usize,
        name: &str,
        info: &FlightInfo<'_>,
    ) -> Result<(), TelemetryError> {
        if vehicle == 0 {
            return self.begin(info);
        }
        let params = self.params.clone();
        let Some(f) = self.flight()? else {
            return Ok(());
        };
        let root = paths::vehicle_root(name);
        scene::log_vehicle(&f.rec, info, &params, &root).map_err(sdk_err)?;
        let plots = VehiclePlots::begin(
            &f.rec,
            info.airframe.rotors.len(),
            &paths::vehicle_plots(name),
        )
        .map_err(sdk_err)?;
        if f.others.len() < vehicle {
            f.others.resize_with(vehicle, || None);
        }
        f.others[vehicle - 1] = Some((VehicleScene::new(info, &root, &params), plots));
        Ok(())
    }

    fn record_vehicle(&mut self, vehicle: usize, r: &StepRecord) -> Result<(), TelemetryError> {
        if vehicle == 0 {
            return self.record(r);
        }
        let params = self.params.clone();
        let Some(f) = self.flight()? else {
            return Ok(());
        };
        let Some(Some((scene, plots))) = f.others.get_mut(vehicle - 1) else {
            return Ok(());
        };
        f.rec.set_duration_secs(f.timeline, r.t);
        scene.step(r, &params);
        plots.push(r);
        Ok(())
    }

    fn record(&mut self, r: &StepRecord) -> Result<(), TelemetryError> {
        let params = self.params.clone();
        let Some(f) = self.flight()? else {
            return Ok(());
        };
        f.step(r, &params).map_err(sdk_err)
    }

    fn event(&mut self, t: f64, text: &str) -> Result<(), TelemetryError> {
        let Some(f) = self.flight()? else {
            return Ok(());
        };
        // The buffered columns carry their own times: an event need not send them first
        // (which cost a chunk per entity for every event).
        f.rec.set_duration_secs(f.timeline, t);
        f.rec
            .log(f.events.clone(), &TextLog::new(text).with_level("INFO"))
            .map_err(sdk_err)
    }

    fn begin_world(&mut self, layout: &crate::world::WorldLayout) -> Result<(), TelemetryError> {
        let Some(f) = self.flight()? else {
            return Ok(());
        };
        let gravity = crate::STANDARD_GRAVITY;
        f.world = Some(world::WorldScene::begin(&f.rec, layout, gravity).map_err(sdk_err)?);
        Ok(())
    }

    fn record_world(&mut self, r: &super::WorldRecord<'_>) -> Result<(), TelemetryError> {
        let Some(f) = self.flight()? else {
            return Ok(());
        };
        // Vehicle 0's links move under its body transform, so it takes their poses relative
        // to it; they go out with the vehicle's scene.
        for ((_, poses), x) in f.scene.links.iter_mut().zip(r.links) {
            poses.push(r.t, &x.translation.vector, &x.rotation);
        }
        match &mut f.world {
            Some(w) => w.record(&f.rec, r).map_err(sdk_err),
            None => Ok(()),
        }
    }

    fn finish(&mut self, outcome: &Outcome) -> Result<(), TelemetryError> {
        let state = std::mem::replace(&mut self.state, State::Done);
        let State::Flying(flight) = state else {
            self.state = state;
            return Err(TelemetryError::Other(
                "rerun recorder: finish() without begin(), or twice".into(),
            ));
        };
        let Some(mut f) = flight else {
            return Ok(());
        };
        let t = match outcome {
            Outcome::Completed => f.last_t,
            Outcome::Diverged { t, .. }
            | Outcome::Crashed { t, .. }
            | Outcome::LeftEnvelope { t, .. } => *t,
        };
        let level = if outcome.is_completed() {
            "INFO"
        } else {
            "ERROR"
        };
        f.send_buffered().map_err(sdk_err)?;
        f.rec.set_duration_secs(f.timeline, t);
        f.rec
            .log(
                f.events.clone(),
                &TextLog::new(format!("outcome: {outcome}")).with_level(level),
            )
            .map_err(sdk_err)?;
        // A viewer is waiting for the last records; a file gets them when the stream drops.
        if a_viewer_watches(&self.live) {
            if let Err(e) = f.rec.flush_blocking() {
                // A viewer closed mid-flight; files are still complete once the stream drops.
                eprintln!("warning: rerun: not everything reached the viewer: {e}");
            }
        }
        // Dropping the stream drops its sinks; each file's joins its writer, which finishes
        // the file.
        drop(f);
        self.files
            .iter()
            .try_for_each(rrd_file::RrdFile::take_error)
    }
}

/// Records buffered before they are sent, while a viewer is watching: one column chunk per
/// entity each time.
///
/// Logged one row at a time, the ~40 scalars of a record cost the SDK ~40 rows to batch
/// (about 4 µs each), which made a saved recording six times slower than the flight itself;
/// as columns they are a few chunks per second of flight. 100 records are one simulated
/// second at the default 100 Hz log rate, a few milliseconds of wall time, so live viewers
/// see no difference.
const LIVE_BATCH: usize = 100;

/// At most this many records are buffered before they are sent when the recording only goes
/// to files.
///
/// Nobody is waiting for the data, and what a chunk costs the SDK's file encoder is mostly
/// per chunk (its schema and metadata), not per row: ten times fewer chunks took a saved
/// 10 s flight's whole process from 710.7 M to 555.8 M instructions and its `.rrd` from
/// 2.17 MB to 1.67 MB, and batches of 4000 records instead of 1000 took the encoder's thread of
/// the 20 s paper run (1 kHz) from 736 M to 603 M instructions (BENCHMARKS.md). 4000 records
/// are 40 simulated seconds at 100 Hz, 4 s at 1 kHz: long flights still send while they fly,
/// so the encoder works beside the flight, and what is left for it after the flight stays a
/// few milliseconds (10 000 measured no better).
const FILE_BATCH: usize = 4000;

/// The records a flight like `info` logs, both ends included (`duration × rate + 1`).
fn expected_records(info: &FlightInfo<'_>) -> usize {
    (info.duration_s * info.log_rate_hz).round().max(0.0) as usize + 1
}

/// Whether a viewer (spawned or at an address) is among the live destinations.
fn a_viewer_watches(live: &[RerunMode]) -> bool {
    live.iter()
        .any(|m| matches!(m, RerunMode::Spawn | RerunMode::Connect(_)))
}

/// How many records to buffer for these destinations, for a flight expected to log
/// `expected` records: [`LIVE_BATCH`] if a viewer receives them; else the flight cut into
/// equal parts of at most [`FILE_BATCH`]. Equal parts, because a chunk of one row costs the
/// encoder as much as one of a thousand: a 10 s flight at 100 Hz logged 1001 records, which in
/// batches of 1000 left a one-row chunk per entity at the end (BENCHMARKS.md, 2026-12-25);
/// a 20 s flight at 1 kHz logs 20 001, six sends of 3334.
fn batch_records(live: &[RerunMode], expected: usize) -> usize {
    if a_viewer_watches(live) {
        LIVE_BATCH
    } else {
        let expected = expected.max(1);
        expected.div_ceil(expected.div_ceil(FILE_BATCH))
    }
}

impl Flight {
    /// Sends every vehicle's and the world's buffered values.
    fn send_buffered(&mut self) -> ::rerun::RecordingStreamResult<()> {
        self.pending_records = 0;
        self.plots.send(&self.rec, self.timeline)?;
        self.scene.send(&self.rec, self.timeline)?;
        for (scene, plots) in self.others.iter_mut().flatten() {
            plots.send(&self.rec, self.timeline)?;
            scene.send(&self.rec, self.timeline)?;
        }
        for j in &mut self.joint_sensed {
            j.positions.send(&self.rec, &j.path, self.timeline)?;
        }
        if let Some(w) = &mut self.world {
            w.send(&self.rec, self.timeline)?;
        }
        Ok(())
    }

    fn step(
        &mut self,
        r: &StepRecord,
        params: &RerunParameters,
    ) -> ::rerun::RecordingStreamResult<()> {
        // A full batch goes out when vehicle 0's next record comes, so that every vehicle's
        // and the world's records of the batch's last instant are in it.
        if self.pending_records >= self.batch {
            self.send_buffered()?;
        }
        if !self.statics_pushed {
            // The static rows every `begin` logged (meshes, series names and colours, …) wait
            // in the SDK's batcher for its 200 ms tick, which a short saved flight never sees:
            // they were batched, forwarded and encoded after its last tick, ~30 chunks that
            // kept the flight's process waiting. Pushed on now, they are encoded while it
            // flies. Only the flush's start waits (the batcher building those chunks); a file
            // that fails to take them is reported by `finish`.
            let _ = self.rec.flush_async();
            self.statics_pushed = true;
        }
        self.pending_records += 1;
        let rec = &self.rec;
        rec.set_duration_secs(self.timeline, r.t);
        self.last_t = r.t;

        self.scene.step(r, params);
        self.plots.push(r);
        for j in &r.sensed.joints {
            if let Some(sensed) = self.joint_sensed.get_mut(j.joint) {
                if !sensed.styled {
                    let name = SeriesLines::new().with_names([sensed.name.clone()]);
                    rec.log_static(sensed.path.clone(), &name)?;
                    sensed.styled = true;
                }
                sensed.positions.push(r.t, j.position);
            }
        }

        if self.in_contact != Some(r.in_contact) {
            // Only changes are news; the first record says nothing unless it starts on ground.
            if self.in_contact.is_some() || r.in_contact {
                let text = if r.in_contact {
                    "ground contact"
                } else {
                    "left the ground"
                };
                rec.log(self.events.clone(), &TextLog::new(text).with_level("WARN"))?;
            }
            self.in_contact = Some(r.in_contact);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{RerunRecorder, State};
    use crate::telemetry::test_support::{flight_info, synthetic_record, test_airframe};
    use crate::telemetry::{paths, Recorder, RerunMode, RerunParameters};
    use ::rerun::log::{ChunkBatcherConfig, LogMsg};
    use ::rerun::sink::{LogSink, SinkFlushError};
    use std::sync::{Arc, Mutex};
    use std::time::{Duration, Instant};

    /// The entity path and row count of every chunk a [`Tap`] received.
    type Received = Arc<Mutex<Vec<(String, usize)>>>;

    /// Keeps what it receives; its batcher never flushes on its own (only when asked to and
    /// when the stream drops).
    struct Tap(Received);
    impl LogSink for Tap {
        fn send(&self, msg: LogMsg) {
            if let LogMsg::ArrowMsg(_, a) = &msg {
                if let Some(p) = a.batch.schema().metadata().get("rerun:entity_path") {
                    self.0.lock().unwrap().push((p.clone(), a.batch.num_rows()));
                }
            }
        }
        fn flush_blocking(&self, _: Duration) -> Result<(), SinkFlushError> {
            Ok(())
        }
        fn default_batcher_config(&self) -> ChunkBatcherConfig {
            ChunkBatcherConfig::NEVER
        }
    }

    /// A recorder saving "to a file" whose only sink is a [`Tap`].
    fn tapped() -> (RerunRecorder, Received) {
        let received = Received::default();
        let rec = RerunRecorder {
            params: RerunParameters::default(),
            live: vec![RerunMode::Save("tap.rrd".into())],
            files: Vec::new(),
            state: State::Ready(vec![Box::new(Tap(received.clone()))]),
        };
        (rec, received)
    }

    /// The static rows the begins log (series names and colours, meshes) leave the SDK's
    /// batcher with the first record, so a saved flight encodes them while it flies instead
    /// of after its last tick: a sink whose batcher never flushes on its own receives them
    /// while the flight is still going.
    #[test]
    fn static_rows_leave_the_batcher_with_the_first_record() {
        let (mut rec, received) = tapped();
        let airframe = test_airframe(4);
        rec.begin(&flight_info(&airframe)).unwrap();
        rec.record(&synthetic_record(0.0, 4)).unwrap();
        // A series' name and colour are static rows of its entity.
        let styled = format!("/{}/x", paths::PLOTS_POSITION);
        let deadline = Instant::now() + Duration::from_secs(30);
        while !received.lock().unwrap().iter().any(|(p, _)| *p == styled) {
            assert!(
                Instant::now() < deadline,
                "{styled} not received while flying; got {:?}",
                received.lock().unwrap()
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        rec.finish(&crate::outcome::Outcome::Completed).unwrap();
    }

    /// The event log says that the flight begins, when the vehicle touches the ground and when
    /// it leaves it (and that it starts on it, if it does), once per change, every event the
    /// flight reports (a fault, a gust), then the flight's outcome.
    #[test]
    fn the_event_log_holds_each_change_of_contact_and_the_outcome() {
        // (contact at each record, events reported at the first record, events expected: the
        // beginning + changes of contact + those reported + the outcome)
        let cases: [(&[bool], usize, usize); 3] = [
            (&[false, false, true, true, false, false], 2, 1 + 2 + 2 + 1),
            (&[true, true, false, true], 0, 1 + 3 + 1),
            (&[false, false, false], 0, 1 + 1),
        ];
        for (contacts, reported, expected) in cases {
            let (mut rec, received) = tapped();
            let airframe = test_airframe(4);
            rec.begin(&flight_info(&airframe)).unwrap();
            for (i, &contact) in contacts.iter().enumerate() {
                let mut r = synthetic_record(i as f64 * 0.01, 4);
                r.in_contact = contact;
                rec.record(&r).unwrap();
                if i == 0 {
                    for k in 0..reported {
                        rec.event(r.t, &format!("event {k}")).unwrap();
                    }
                }
            }
            rec.finish(&crate::outcome::Outcome::Completed).unwrap();
            let events = format!("/{}", paths::EVENTS);
            let logged: usize = received
                .lock()
                .unwrap()
                .iter()
                .filter(|(p, _)| *p == events)
                .map(|(_, rows)| rows)
                .sum();
            assert_eq!(logged, expected, "contacts {contacts:?}");
        }
    }

    /// A recorder with somewhere to send says it records; one with nowhere (off, nothing
    /// asked, or disabled) says it does not.
    #[test]
    fn a_recorder_is_enabled_exactly_when_something_receives_it() {
        let dir = tempfile::tempdir().unwrap();
        let file = RerunMode::Save(dir.path().join("a.rrd"));
        let saving = RerunRecorder::new(std::slice::from_ref(&file)).unwrap();
        assert!(saving.is_enabled());
        assert_eq!(saving.live_modes(), [file]);
        assert!(!RerunRecorder::new(&[RerunMode::Off]).unwrap().is_enabled());
        assert!(!RerunRecorder::new(&[]).unwrap().is_enabled());
        assert!(!RerunRecorder::disabled().is_enabled());
    }

    #[test]
    fn default_address_matches_the_sdk() {
        assert_eq!(
            super::super::DEFAULT_CONNECT_URL,
            ::rerun::DEFAULT_CONNECT_URL
        );
    }

    /// A watching viewer gets each simulated second (at 100 Hz) as it is flown; a recording
    /// that only goes to files is sent in fewer, larger chunks, whatever else was asked for.
    #[test]
    fn a_viewer_is_fed_every_second_and_files_in_equal_larger_chunks() {
        use super::{batch_records, RerunMode, FILE_BATCH, LIVE_BATCH};
        let file = RerunMode::Save("a.rrd".into());
        let files = |expected| batch_records(std::slice::from_ref(&file), expected);
        assert_eq!(files(FILE_BATCH), FILE_BATCH);
        assert_eq!(batch_records(&[], FILE_BATCH), FILE_BATCH);
        // 20 s at 1 kHz: six sends of 3334, not five of 4000 and a lone last record.
        assert_eq!(files(20_001), 3334);
        assert_eq!(files(4001), 2001);
        assert_eq!(files(8000), 4000);
        assert_eq!(files(1001), 1001);
        assert_eq!(files(0), 1);
        for expected in [1, 3999, 4000, 4001, 7999, 8001, 20_001, 600_001] {
            let batch = files(expected);
            let sends = expected.div_ceil(batch);
            assert!(batch <= FILE_BATCH, "{expected}: {batch}");
            assert_eq!(
                sends,
                expected.div_ceil(FILE_BATCH),
                "{expected}: {sends} sends"
            );
            // The last send is as full as the others, give or take one record per send.
            assert!(
                expected - (sends - 1) * batch + sends >= batch,
                "{expected}"
            );
        }
        for viewer in [RerunMode::Spawn, RerunMode::Connect(None)] {
            assert_eq!(
                batch_records(&[file.clone(), viewer.clone()], 1001),
                LIVE_BATCH
            );
            assert_eq!(batch_records(&[viewer, file.clone()], 1001), LIVE_BATCH);
        }
        const { assert!(LIVE_BATCH <= 100 && FILE_BATCH > LIVE_BATCH) };
    }
}

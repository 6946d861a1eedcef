//! The per-step record and the recorder interface.

use crate::airframe::AirframeModel;
use crate::outcome::Outcome;
use crate::types::{Command, Reference, RotorVec, SensedState};
use crate::world::{AttachmentState, BodyState, WorldLayout};
use nalgebra::{UnitQuaternion, Vector3};

/// Everything logged at one instant of a flight.
#[derive(Clone, Debug)]
pub struct StepRecord {
    /// Simulation time, s.
    pub t: f64,
    /// True position of the centre of mass, world, m.
    pub p_w: Vector3<f64>,
    /// True velocity, world, m/s.
    pub v_w: Vector3<f64>,
    /// True attitude, body → world.
    pub q_wb: UnitQuaternion<f64>,
    /// True ZYX Euler angles `[φ, θ, ψ]`, rad.
    pub euler: Vector3<f64>,
    /// True body angular velocity, body frame, rad/s.
    pub omega_b: Vector3<f64>,
    /// What the controller last saw.
    pub sensed: SensedState,
    /// The reference at `t`.
    pub reference: Reference,
    /// The command held at `t` (with the controller's diagnostics).
    pub command: Command,
    /// Rotor speeds the mixer asked for, rad/s.
    pub rotor_speeds_wanted: RotorVec,
    /// Actual rotor speeds, rad/s.
    pub rotor_speeds: RotorVec,
    /// Motor voltages, V.
    pub voltages: RotorVec,
    /// Rotor thrusts, N.
    pub thrusts: RotorVec,
    /// Wind (air velocity) at the vehicle, world, m/s.
    pub wind_w: Vector3<f64>,
    /// The body touches the ground.
    pub in_contact: bool,
}

/// What a recorder may want to know before the first step.
#[derive(Clone, Debug)]
pub struct FlightInfo<'a> {
    /// Scenario name.
    pub name: &'a str,
    /// The true (plant) airframe.
    pub airframe: &'a AirframeModel,
    /// Physics rate, Hz.
    pub physics_rate_hz: f64,
    /// Log rate, Hz.
    pub log_rate_hz: f64,
    /// Flight duration, s.
    pub duration_s: f64,
    /// Reference positions sampled over the flight (for drawing the wanted path), world, m.
    pub reference_path: &'a [Vector3<f64>],
    /// Whether there is a ground plane at z = 0.
    pub ground: bool,
    /// Every vehicle's name, in index order, when the flight is a fleet of two or more (the
    /// same list for each vehicle's `begin_vehicle`, so a recorder can lay out a view per
    /// vehicle from the first call); empty or one name: a single vehicle.
    pub vehicles: &'a [String],
    /// Whether the world holds attachments (ropes, rods, chains), whose swing and tension a
    /// recorder may plot: known here, before [`Recorder::begin_world`], so a recorder can lay
    /// out its views once, at `begin`.
    pub attachments: bool,
}

/// The world besides the vehicle at one logged instant, borrowed from buffers the tick keeps
/// (nothing is allocated per record). Indices follow the scenario's `[[body]]`,
/// `[[attachment]]` and `[[obstacle]]` lists.
#[derive(Clone, Copy, Debug)]
pub struct WorldRecord<'a> {
    /// Simulation time, s.
    pub t: f64,
    /// Every passive body's state.
    pub bodies: &'a [BodyState],
    /// Whether each body touches anything.
    pub body_contact: &'a [bool],
    /// Every attachment's tension, length and swing.
    pub attachments: &'a [AttachmentState],
    /// Vehicle 0's moving joints (position, velocity, drive effort), by joint index.
    pub joints: &'a [crate::world::JointState],
    /// Vehicle 0's moving links' frames in its body frame (`articulation.links[k]`), so a
    /// recorder can draw each link under the vehicle's own transform.
    pub links: &'a [nalgebra::Isometry3<f64>],
    /// Every obstacle's pose (position, attitude), world.
    pub obstacles: &'a [(Vector3<f64>, UnitQuaternion<f64>)],
}

/// A sink for flight telemetry.
pub trait Recorder {
    /// Called once before the first record.
    fn begin(&mut self, info: &FlightInfo<'_>) -> Result<(), TelemetryError>;
    /// Called at every logged step, in time order.
    fn record(&mut self, record: &StepRecord) -> Result<(), TelemetryError>;
    /// A discrete event (fault injected, contact, guard), at time `t`.
    fn event(&mut self, t: f64, text: &str) -> Result<(), TelemetryError>;
    /// Called once at the end, also after a divergence; flushes everything.
    fn finish(&mut self, outcome: &Outcome) -> Result<(), TelemetryError>;
    /// Called once per vehicle before the first record, with that vehicle's name, airframe and
    /// reference. A recorder that knows nothing of fleets sees vehicle 0 as its one vehicle.
    fn begin_vehicle(
        &mut self,
        vehicle: usize,
        _name: &str,
        info: &FlightInfo<'_>,
    ) -> Result<(), TelemetryError> {
        if vehicle == 0 {
            self.begin(info)
        } else {
            Ok(())
        }
    }
    /// Vehicle `vehicle`'s logged step. A recorder that knows nothing of fleets records
    /// vehicle 0's rows only, as it always has.
    fn record_vehicle(
        &mut self,
        vehicle: usize,
        record: &StepRecord,
    ) -> Result<(), TelemetryError> {
        if vehicle == 0 {
            self.record(record)
        } else {
            Ok(())
        }
    }
    /// Called once after `begin` when the world holds bodies, attachments or obstacles.
    fn begin_world(&mut self, _layout: &WorldLayout) -> Result<(), TelemetryError> {
        Ok(())
    }
    /// Called right after `record` at every logged step of a world with bodies, attachments or
    /// obstacles.
    fn record_world(&mut self, _record: &WorldRecord<'_>) -> Result<(), TelemetryError> {
        Ok(())
    }
}

/// One vehicle of a fleet's telemetry into a recorder that records one vehicle (a CSV file, a
/// memory log for its metrics): that vehicle's `begin` and rows as if it were the only one;
/// events, the world and `finish` pass through.
pub struct ForVehicle<R> {
    /// The vehicle whose rows pass.
    pub vehicle: usize,
    /// Where they go.
    pub inner: R,
}

impl<R: Recorder> Recorder for ForVehicle<R> {
    fn begin(&mut self, info: &FlightInfo<'_>) -> Result<(), TelemetryError> {
        self.begin_vehicle(0, "", info)
    }
    fn record(&mut self, record: &StepRecord) -> Result<(), TelemetryError> {
        self.record_vehicle(0, record)
    }
    fn begin_vehicle(
        &mut self,
        vehicle: usize,
        _name: &str,
        info: &FlightInfo<'_>,
    ) -> Result<(), TelemetryError> {
        if vehicle == self.vehicle {
            self.inner.begin(info)
        } else {
            Ok(())
        }
    }
    fn record_vehicle(
        &mut self,
        vehicle: usize,
        record: &StepRecord,
    ) -> Result<(), TelemetryError> {
        if vehicle == self.vehicle {
            self.inner.record(record)
        } else {
            Ok(())
        }
    }
    fn event(&mut self, t: f64, text: &str) -> Result<(), TelemetryError> {
        self.inner.event(t, text)
    }
    fn finish(&mut self, outcome: &Outcome) -> Result<(), TelemetryError> {
        self.inner.finish(outcome)
    }
    fn begin_world(&mut self, layout: &WorldLayout) -> Result<(), TelemetryError> {
        self.inner.begin_world(layout)
    }
    fn record_world(&mut self, record: &WorldRecord<'_>) -> Result<(), TelemetryError> {
        self.inner.record_world(record)
    }
}

/// Telemetry failures (an output file could not be written, a viewer went away).
#[derive(Debug, thiserror::Error)]
pub enum TelemetryError {
    /// Writing a file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Any other recorder failure.
    #[error("{0}")]
    Other(String),
}

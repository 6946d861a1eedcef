//! One flight: the physics tick of DESIGN.md, from t = 0 to the end, ending in an [`Outcome`].

use super::craft::Craft;
use super::fault::FaultKind;
use super::schedule::{RateError, Schedule};
use super::setup::{FlightSetup, GroundPolicy};
use crate::actuation::{rotor_wrench, MotorBank, MotorKind, WakeSource};
use crate::airframe::AirframeModel;
use crate::outcome::Outcome;
use crate::plant::{PlantError, TruthState};
use crate::reference::Trajectory;
use crate::sensors::{BodySensors, JointSensors};
use crate::telemetry::{FlightInfo, Recorder, StepRecord, TelemetryError};
use crate::types::GuardCounts;
use crate::world::{
    AttachmentState, BodyState, ContactPolicy, Entity, Release, World, WorldMetrics, WorldParams,
    WorldStats,
};
use nalgebra::Vector3;

/// Counters over a whole flight.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlightStats {
    /// Physics steps taken.
    pub steps: u64,
    /// Controller updates.
    pub control_updates: u64,
    /// Mixer requests where some rotor's ω² was negative (clipped to 0), counted per rotor.
    pub mixer_clipped: u64,
    /// Physics steps × rotors with the motor voltage at its upper limit.
    pub voltage_at_max: u64,
    /// Physics steps × rotors with the motor voltage at its lower limit.
    pub voltage_at_min: u64,
    /// Control-law guards hit.
    pub guards: GuardCounts,
    /// Faults injected (time, description).
    pub faults: Vec<(f64, String)>,
    /// First time the body touched the ground (or an obstacle), s.
    pub first_contact_s: Option<f64>,
    /// Swing, tension, slack, clearance and contacts of a world with bodies or obstacles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world: Option<WorldMetrics>,
    /// An articulated airframe's joint limit hits, per moving joint (empty: rigid).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joint_limits: Vec<super::articulated::JointLimitHits>,
}

/// How a flight went.
#[derive(Clone, Debug)]
pub struct FlightResult {
    /// How it ended.
    pub outcome: Outcome,
    /// Simulated time reached, s.
    pub t_end: f64,
    /// Counters (vehicle 0's, with the world's figures).
    pub stats: FlightStats,
    /// Every vehicle's outcome and counters, by index (one entry for a single vehicle).
    pub vehicles: Vec<VehicleResult>,
    /// The smallest centre-to-centre distance of every pair of vehicles (empty for one).
    pub separations: Vec<PairSeparation>,
    /// Every passive body's final centre position, world, m (by `[[body]]` index).
    pub bodies_final_p_w: Vec<Vector3<f64>>,
}

/// How one vehicle of a flight went.
#[derive(Clone, Debug)]
pub struct VehicleResult {
    /// Its name.
    pub name: String,
    /// How its flight ended.
    pub outcome: Outcome,
    /// Its counters.
    pub stats: FlightStats,
}

/// The closest two vehicles came, centre to centre.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairSeparation {
    /// One vehicle's name.
    pub a: String,
    /// The other's.
    pub b: String,
    /// Smallest distance between their centres of mass over the flight, m.
    pub min_m: f64,
    /// When, s.
    pub at_s: f64,
}

/// Speeds beyond which the simulation is no longer a flight but a numerical blow-up.
const MAX_SPEED_MPS: f64 = 1e3;
const MAX_BODY_RATE_RAD_S: f64 = 1e3;

/// Flies `setup`, handing every logged step to each recorder. Telemetry failures end the flight
/// with an error (after the recorders were asked to finish); everything else is an [`Outcome`].
///
/// This is [`Flight::step`] in a loop between the recorders' `begin` and `finish`: there is one
/// code path for the tick, whether a flight is flown whole or stepped by a benchmark. Every
/// vehicle of a fleet is announced with [`Recorder::begin_vehicle`].
pub fn fly(
    setup: FlightSetup,
    recorders: &mut [&mut dyn Recorder],
) -> Result<FlightResult, TelemetryError> {
    let mut flight = Flight::new(setup).map_err(|e| TelemetryError::Other(e.to_string()))?;
    begin_recorders(&mut flight, recorders)?;
    let outcome = loop {
        match flight.step(recorders) {
            Ok(Some(outcome)) => break outcome,
            Ok(None) => {}
            Err(e) => {
                abort_recorders(recorders, flight.time(), &e);
                return Err(e);
            }
        }
    };
    // The outcome reaches each recorder once, through `finish` (the rerun recorder writes it to
    // the event log there, with its level); it is not also sent as an event.
    for r in recorders.iter_mut() {
        r.finish(&outcome)?;
    }
    Ok(flight.into_result())
}

/// Announces every vehicle of `flight` (and its world) to each recorder, before the first tick.
pub(super) fn begin_recorders(
    flight: &mut Flight,
    recorders: &mut [&mut dyn Recorder],
) -> Result<(), TelemetryError> {
    let n = flight.setup.vehicle_count();
    let names: Vec<String> = match n {
        1 => Vec::new(),
        _ => (0..n)
            .map(|v| flight.setup.vehicle_name(v).to_string())
            .collect(),
    };
    for v in 0..n {
        let setup = &mut flight.setup;
        let duration_s = setup.duration_s;
        let reference_path = sample_reference_path(setup.parts(v).trajectory, duration_s);
        let setup = &flight.setup;
        let plant = match v {
            0 => &setup.plant_airframe,
            _ => &setup.fleet[v - 1].plant_airframe,
        };
        let info = FlightInfo {
            name: &setup.name,
            airframe: plant,
            physics_rate_hz: setup.rates.physics_hz,
            log_rate_hz: setup.rates.log_hz,
            duration_s,
            reference_path: &reference_path,
            ground: setup.ground != GroundPolicy::None,
            vehicles: &names,
            attachments: !setup.world.attachments.is_empty(),
        };
        for r in recorders.iter_mut() {
            r.begin_vehicle(v, setup.vehicle_name(v), &info)?;
            if v == 0 && setup.world.logs_world() {
                r.begin_world(&setup.world)?;
            }
        }
    }
    Ok(())
}

/// Tells each recorder the flight ended at `t` because telemetry failed with `e` (their own
/// failures to finish are moot then).
pub(super) fn abort_recorders(recorders: &mut [&mut dyn Recorder], t: f64, e: &TelemetryError) {
    for r in recorders.iter_mut() {
        let _ = r.finish(&Outcome::Diverged {
            t,
            reason: format!("telemetry failed: {e}"),
        });
    }
}

fn sample_reference_path(trajectory: &dyn Trajectory, duration_s: f64) -> Vec<Vector3<f64>> {
    let n = ((duration_s * 20.0).ceil() as usize).clamp(2, 20_000);
    (0..=n)
        .map(|k| trajectory.at(duration_s * k as f64 / n as f64).p_w)
        .collect()
}

/// A flight setup that cannot be flown (the scenario layer refuses these before; a setup
/// assembled by hand may not have been checked).
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// A rate does not fit the physics rate.
    #[error("flight setup: {0}")]
    Rates(#[from] RateError),
    /// The nominal airframe's rotors cannot be mixed.
    #[error("flight setup: {0}")]
    Mixer(#[from] crate::actuation::AllocationError),
    /// The motor model lacks a number it needs.
    #[error("flight setup: {0}")]
    Motors(#[from] crate::actuation::MotorSetupError),
    /// Downwash needs a rotor radius the airframe does not give.
    #[error("flight setup: downwash: {0}")]
    Downwash(String),
}

/// A flight advanced one physics tick at a time: what [`fly`] runs, opened up so benchmarks
/// and tools can time or inspect single ticks without a second copy of the loop.
///
/// Recorders passed to [`Flight::step`] are only fed records; calling their `begin` and
/// `finish` is the caller's business ([`fly`] does it).
pub struct Flight {
    setup: FlightSetup,
    tick: Tick,
    /// Index of the next tick (the state at `k·dt` is the one it reads).
    k: u64,
    outcome: Option<Outcome>,
}

impl Flight {
    /// Builds the plant, motors, sensors and mixer of every vehicle of `setup` and resets their
    /// controllers; the flight stands at t = 0, nothing stepped yet.
    pub fn new(mut setup: FlightSetup) -> Result<Flight, SetupError> {
        let schedule = setup.rates.schedule()?;
        let tick = Tick::new(&mut setup, schedule)?;
        Ok(Flight {
            setup,
            tick,
            k: 0,
            outcome: None,
        })
    }

    /// One tick of DESIGN.md: per vehicle read the truth, check it, inject due faults, sense,
    /// control, wind, log when due; then every vehicle's motors and wrench, and one rapier step.
    /// Returns the outcome once the flight has ended (every vehicle has ended, by completing
    /// the duration or otherwise); after that, further calls do nothing and return it again.
    pub fn step(
        &mut self,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<Option<Outcome>, TelemetryError> {
        if self.outcome.is_none() {
            self.outcome = self.tick.step(self.k, &mut self.setup, recorders)?;
            self.k += 1;
        }
        Ok(self.outcome.clone())
    }

    /// [`Flight::step`] up to the physics step (`sim::fly_batch` steps the world itself):
    /// `Some` when the flight has ended, before or at this tick.
    pub(super) fn before_physics(
        &mut self,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<Option<Outcome>, TelemetryError> {
        if self.outcome.is_none() {
            self.outcome = self
                .tick
                .before_physics(self.k, &mut self.setup, recorders)?;
            if self.outcome.is_some() {
                self.k += 1;
            }
        }
        Ok(self.outcome.clone())
    }

    /// The vehicles' motors and wrenches into the world, for the step after
    /// [`Flight::before_physics`].
    pub(super) fn apply_wrenches(&mut self) -> Result<(), PlantError> {
        self.tick.apply_wrenches(&mut self.setup)
    }

    /// The rest of the tick once the world has stepped (`stepped`: how that went for this
    /// flight's vehicle): `Some` when the flight ends at it.
    pub(super) fn after_physics(&mut self, stepped: Result<(), PlantError>) -> Option<Outcome> {
        self.outcome = self.tick.after_physics(stepped, &self.setup);
        self.k += 1;
        self.outcome.clone()
    }

    /// The world this flight steps, as the box `fly_batch` swaps with a shared one.
    pub(super) fn world_box(&mut self) -> &mut Box<World> {
        &mut self.tick.world
    }

    /// Simulated time of the state the last tick read, s.
    pub fn time(&self) -> f64 {
        self.tick.t
    }

    /// Vehicle 0's current state (after the last rapier step).
    pub fn truth(&self) -> TruthState {
        self.tick.world.vehicle_truth(0)
    }

    /// The world: vehicles, bodies, attachments, obstacles (tests measure through it).
    pub fn world(&self) -> &World {
        &self.tick.world
    }

    /// The world, to change how it integrates (benches turn the articulated vehicles' momentum
    /// projection off to price it). Changing what is in it mid-flight is not supported.
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.tick.world
    }

    /// How the flight ended, or `None` while it is still flying.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }

    /// How vehicle `v`'s flight ended, or `None` while it flies.
    pub fn vehicle_outcome(&self, v: usize) -> Option<&Outcome> {
        self.tick.crafts[v].outcome.as_ref()
    }

    /// Vehicle 0's counters so far.
    pub fn stats(&self) -> &FlightStats {
        &self.tick.crafts[0].stats
    }

    /// What the flight was built from.
    pub fn setup(&self) -> &FlightSetup {
        &self.setup
    }

    /// The result. A flight stopped before it ended (a benchmark's chunk of ticks) is not
    /// `Completed`: it reports `Diverged` with "stopped before its end", so a partial flight can
    /// never pass for a finished one.
    pub fn into_result(self) -> FlightResult {
        let t_end = self.tick.t;
        let stopped = || Outcome::Diverged {
            t: t_end,
            reason: "the flight was stopped before its end".into(),
        };
        let world = (!self.setup.world.is_empty() || self.setup.world.is_fleet())
            .then(|| self.tick.world_stats.metrics(&self.setup.world));
        let bodies_final_p_w = (0..self.tick.world.counts().0)
            .map(|i| self.tick.world.body_state(i).p_w)
            .collect();
        let names: Vec<String> = (0..self.setup.vehicle_count())
            .map(|v| self.setup.vehicle_name(v).to_string())
            .collect();
        let separations = self
            .tick
            .separations
            .iter()
            .map(|&(a, b, min_m, at_s)| PairSeparation {
                a: names[a].clone(),
                b: names[b].clone(),
                min_m,
                at_s,
            })
            .collect();
        let vehicles: Vec<VehicleResult> = self
            .tick
            .crafts
            .into_iter()
            .zip(names)
            .enumerate()
            .map(|(v, (mut craft, name))| {
                if v == 0 {
                    craft.stats.world = world.clone();
                    craft.stats.joint_limits = self.tick.joints.hits().to_vec();
                }
                VehicleResult {
                    name,
                    outcome: craft.outcome.unwrap_or_else(stopped),
                    stats: craft.stats,
                }
            })
            .collect();
        FlightResult {
            outcome: self.outcome.unwrap_or_else(stopped),
            t_end,
            stats: vehicles[0].stats.clone(),
            vehicles,
            separations,
            bodies_final_p_w,
        }
    }
}

/// The fleet's outcome: `Completed` when every vehicle completed, otherwise the outcome of the
/// first vehicle (by index) that did not.
fn fleet_outcome(crafts: &[Craft]) -> Outcome {
    crafts
        .iter()
        .filter_map(|c| c.outcome.as_ref())
        .find(|o| !matches!(o, Outcome::Completed))
        .cloned()
        .unwrap_or(Outcome::Completed)
}

/// The flight's running state between ticks: the world, and one [`Craft`] per vehicle.
struct Tick {
    /// Boxed so that `fly_batch` can lend the flight a shared world by swapping two pointers.
    world: Box<World>,
    world_stats: WorldStats,
    pending_releases: Vec<Release>,
    body_buffer: Vec<BodyState>,
    body_contact_buffer: Vec<bool>,
    attachment_buffer: Vec<AttachmentState>,
    obstacle_buffer: Vec<(Vector3<f64>, nalgebra::UnitQuaternion<f64>)>,
    joint_buffer: Vec<crate::world::JointState>,
    /// Vehicle 0's moving links' frames in its body frame, for the recorders.
    link_buffer: Vec<::nalgebra::Isometry3<f64>>,
    joints: super::articulated::LimitWatch,
    crafts: Vec<Craft>,
    /// Per pair `(a, b)` with a < b: smallest centre distance so far, m, and when, s.
    separations: Vec<(usize, usize, f64, f64)>,
    /// Every vehicle's position at `t` (sized once), for the separations.
    positions: Vec<Vector3<f64>>,
    /// With downwash: every vehicle as a wake source at `t`, its state, and per vehicle the
    /// disc area of one rotor, m², and that rotor's hover induced velocity, m/s (sized once;
    /// empty without downwash).
    wake_sources: Vec<WakeSource>,
    wake_truths: Vec<TruthState>,
    rotor_discs: Vec<(f64, f64)>,
    schedule: Schedule,
    dt: f64,
    n_steps: u64,
    t: f64,
}

impl Tick {
    fn new(setup: &mut FlightSetup, schedule: Schedule) -> Result<Tick, SetupError> {
        let dt = setup.rates.dt();
        let params = WorldParams {
            dt,
            gravity: setup.gravity,
            ground: setup.ground != GroundPolicy::None,
        };
        let mut in_world = vec![(&setup.plant_airframe, &setup.initial)];
        in_world.extend(setup.fleet.iter().map(|f| (&f.plant_airframe, &f.initial)));
        let world = Box::new(World::new(&params, &in_world, &setup.world));
        let n_vehicles = setup.vehicle_count();
        let (gravity, rates, seed) = (setup.gravity, setup.rates, setup.seed);
        let mut crafts = Vec::with_capacity(n_vehicles);
        for v in 0..n_vehicles {
            let body_sensors = BodySensors::new(&setup.world.body_sensors, v);
            // `[[joint]]` is vehicle 0's (the loader refuses it for a fleet).
            let joint_sensors = JointSensors::new(
                setup
                    .joints
                    .iter()
                    .filter(|_| v == 0)
                    .filter_map(|j| j.sensor),
            );
            crafts.push(Craft::new(
                setup.parts(v),
                gravity,
                &rates,
                seed,
                &world,
                v,
                (body_sensors, joint_sensors),
            )?);
        }
        let layout = &setup.world;
        let mut pending_releases = layout.releases.clone();
        pending_releases.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
        pending_releases.reverse();
        let separations = (0..n_vehicles)
            .flat_map(|a| (a + 1..n_vehicles).map(move |b| (a, b, f64::INFINITY, 0.0)))
            .collect();
        let mut rotor_discs = Vec::new();
        if let Some(dw) = &setup.downwash {
            for v in 0..n_vehicles {
                let plant = setup.plant_airframe(v);
                let r = dw.rotor_radius(plant).ok_or_else(|| {
                    SetupError::Downwash(format!(
                        "{} has no rotor collision cylinder: set physics.downwash.rotor_radius_m",
                        plant.source.display()
                    ))
                })?;
                let area = std::f64::consts::PI * r * r;
                let rotor_hover_n = plant.mass_kg * gravity / plant.rotors.len() as f64;
                rotor_discs.push((area, dw.induced_velocity(rotor_hover_n, area)));
            }
        }
        let wake_sources = rotor_discs
            .iter()
            .map(|_| WakeSource {
                p_w: Vector3::zeros(),
                thrust_n: 0.0,
                disc_area_m2: 0.0,
            })
            .collect();
        let wake_truths = rotor_discs.iter().map(|_| world.vehicle_truth(0)).collect();
        Ok(Tick {
            wake_sources,
            wake_truths,
            rotor_discs,
            world,
            world_stats: WorldStats::new(layout, dt),
            pending_releases,
            body_buffer: Vec::with_capacity(layout.bodies.len()),
            joint_buffer: Vec::with_capacity(setup.plant_airframe.articulation.links.len()),
            link_buffer: Vec::with_capacity(setup.plant_airframe.articulation.links.len()),
            joints: super::articulated::LimitWatch::new(&setup.plant_airframe),
            body_contact_buffer: Vec::with_capacity(layout.bodies.len()),
            attachment_buffer: Vec::with_capacity(layout.attachments.len()),
            obstacle_buffer: Vec::with_capacity(layout.obstacles.len()),
            positions: vec![Vector3::zeros(); crafts.len()],
            crafts,
            separations,
            schedule,
            dt,
            n_steps: (setup.duration_s * setup.rates.physics_hz).round() as u64,
            t: 0.0,
        })
    }

    /// Tick `k`; `Some` when the flight ends at it.
    fn step(
        &mut self,
        k: u64,
        setup: &mut FlightSetup,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<Option<Outcome>, TelemetryError> {
        if let Some(outcome) = self.before_physics(k, setup, recorders)? {
            return Ok(Some(outcome));
        }
        let stepped = self.apply_wrenches(setup).and_then(|()| self.world.step());
        Ok(self.after_physics(stepped, setup))
    }

    /// Tick `k` up to the physics step: every vehicle's truth, checks, faults, sensors,
    /// control and log. `Some` when the flight ends here (every vehicle has ended).
    fn before_physics(
        &mut self,
        k: u64,
        setup: &mut FlightSetup,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<Option<Outcome>, TelemetryError> {
        // Times are k·dt, not a running sum, so logs line up exactly with the schedule.
        self.t = k as f64 * self.dt;
        // A fleet's contacts (vehicle–vehicle) are summarised like a world's, with or without
        // bodies and obstacles.
        let observed = !setup.world.is_empty() || setup.world.is_fleet();
        if observed {
            self.world_stats.observe(self.t, &self.world);
            for c in self.world.new_contacts() {
                let text = format!(
                    "contact: {} – {} (impulse {:.3} N·s)",
                    crate::world::entity_name(c.a, &setup.world),
                    crate::world::entity_name(c.b, &setup.world),
                    c.impulse_n_s
                );
                for r in recorders.iter_mut() {
                    r.event(self.t, &text)?;
                }
            }
        }
        self.observe_separations();
        self.observe_downwash(setup);
        let mut logged = false;
        let mut releases_done = false;
        for v in 0..self.crafts.len() {
            if self.crafts[v].outcome.is_some() {
                continue;
            }
            let outcome = self.step_vehicle(k, v, setup, recorders, &mut logged)?;
            if !releases_done && outcome.is_none() {
                // After the first flying vehicle's faults, as for the one vehicle always.
                self.apply_releases(setup, recorders)?;
                releases_done = true;
            }
            self.crafts[v].outcome = outcome;
        }
        if logged && setup.world.logs_world() {
            self.log_world(recorders)?;
        }
        if self.crafts.iter().all(|c| c.outcome.is_some()) {
            return Ok(Some(fleet_outcome(&self.crafts)));
        }
        Ok(None)
    }

    /// The tick after the world has stepped (or failed to): a failure ends every vehicle's
    /// flight as diverged; otherwise the joints are watched and the steps counted.
    fn after_physics(
        &mut self,
        stepped: Result<(), PlantError>,
        setup: &FlightSetup,
    ) -> Option<Outcome> {
        if let Err(e) = stepped {
            let reason = match e {
                PlantError::BodyDiverged { index } => format!(
                    "body `{}` became non-finite",
                    setup
                        .world
                        .bodies
                        .get(index)
                        .map_or("?", |b| b.name.as_str())
                ),
                e => e.to_string(),
            };
            let outcome = Outcome::Diverged { t: self.t, reason };
            for c in self.crafts.iter_mut().filter(|c| c.outcome.is_none()) {
                c.outcome = Some(outcome.clone());
            }
            return Some(outcome);
        }
        if self.world.is_articulated(0) {
            self.joints.observe(&self.world);
        }
        for c in &mut self.crafts {
            c.stats.steps += 1;
        }
        None
    }

    /// Vehicle `v`'s part of tick `k`, in the one vehicle's order: truth, checks, faults,
    /// sensors, wind, control, log. `Some` when its flight ends at this tick.
    fn step_vehicle(
        &mut self,
        k: u64,
        v: usize,
        setup: &mut FlightSetup,
        recorders: &mut [&mut dyn Recorder],
        logged: &mut bool,
    ) -> Result<Option<Outcome>, TelemetryError> {
        let truth = self.world.vehicle_truth(v);
        // A crash reports the vertical speed the body hit with: the step that made the contact
        // began with it, and rapier's contact response has already stopped the body in `truth`.
        let vertical_speed_before = self.crafts[v].truth.v_w.z;
        self.crafts[v].truth = truth.clone();
        if let Some(outcome) = self.check(v, &truth, vertical_speed_before, setup) {
            let craft = &mut self.crafts[v];
            if craft.sensed.is_none() {
                // Ended before the first sample (a start outside the envelope or beyond the
                // speed bounds): the last logged row still needs a measurement.
                craft.sensors.push_truth(&truth, craft.motors.speeds());
            }
            *logged |= self.log(k, v, Vector3::zeros(), setup, recorders, true)?;
            return Ok(Some(outcome));
        }
        self.apply_faults(v, setup, recorders)?;
        let t = self.t;
        let craft = &mut self.crafts[v];
        craft.sensors.push_truth(&truth, craft.motors.speeds());
        if !craft.body_sensors.is_empty() {
            craft.body_sensors.push_truth(&self.world);
        }
        if !craft.joint_sensors.is_empty() {
            craft.joint_sensors.push_truth(&self.world, v);
        }
        if self.schedule.sensor_due(k) || craft.sensed.is_none() {
            let mut sensed = craft.sensors.sample(t, &mut craft.rng);
            if !craft.body_sensors.is_empty() {
                craft
                    .body_sensors
                    .sample(t, &mut craft.body_rng, &mut sensed.bodies);
            }
            if !craft.joint_sensors.is_empty() {
                craft
                    .joint_sensors
                    .sample(t, &mut craft.joint_rng, &mut sensed.joints);
            }
            craft.sensed = Some(sensed);
        }
        // The wind does not depend on the controller: sampled first so that a flight ending at
        // the control update logs it too.
        let wind_w = setup.wind.velocity(t, &truth.p_w);
        self.crafts[v].wind_w = wind_w;
        if self.schedule.control_due(k) {
            if let Some(outcome) = self.control(v, setup) {
                *logged |= self.log(k, v, wind_w, setup, recorders, true)?;
                return Ok(Some(outcome));
            }
        }
        if k >= self.n_steps {
            *logged |= self.log(k, v, wind_w, setup, recorders, true)?;
            return Ok(Some(Outcome::Completed));
        }
        *logged |= self.log(k, v, wind_w, setup, recorders, false)?;
        Ok(None)
    }

    /// The closest approach of every pair of vehicles, from the state at `t`.
    fn observe_separations(&mut self) {
        if self.separations.is_empty() {
            return;
        }
        for (v, p) in self.positions.iter_mut().enumerate() {
            *p = self.world.vehicle_position(v);
        }
        for (a, b, min_m, at_s) in &mut self.separations {
            let d = (self.positions[*a] - self.positions[*b]).norm();
            if d < *min_m {
                *min_m = d;
                *at_s = self.t;
            }
        }
    }

    /// With downwash on: each vehicle's rotor gains and body air speed in the other vehicles'
    /// wakes, from the state and rotor speeds at `t` (see [`crate::actuation::Downwash`]).
    fn observe_downwash(&mut self, setup: &FlightSetup) {
        let Some(dw) = &setup.downwash else {
            return;
        };
        for v in 0..self.crafts.len() {
            let plant = setup.plant_airframe(v);
            let craft = &self.crafts[v];
            let thrust_n: f64 = craft
                .motors
                .speeds()
                .iter()
                .zip(&craft.thrust_scale)
                .map(|(w, s)| s * plant.rotor.lift_b * w * w)
                .sum();
            let truth = self.world.vehicle_truth(v);
            self.wake_sources[v] = WakeSource {
                p_w: truth.p_w,
                thrust_n,
                disc_area_m2: self.rotor_discs[v].0 * plant.rotors.len() as f64,
            };
            self.wake_truths[v] = truth;
        }
        let sources = &self.wake_sources;
        for (l, craft) in self.crafts.iter_mut().enumerate() {
            let speed_at = |p: &Vector3<f64>| -> f64 {
                sources
                    .iter()
                    .enumerate()
                    .filter(|(u, _)| *u != l)
                    .map(|(_, s)| dw.wake_speed(s, p))
                    .sum()
            };
            let truth = &self.wake_truths[l];
            let v_h = self.rotor_discs[l].1;
            let plant = setup.plant_airframe(l);
            for (g, r) in craft.downwash_gain.iter_mut().zip(&plant.rotors) {
                *g = dw.gain(speed_at(&(truth.p_w + truth.q_wb * r.p_b)), v_h);
            }
            craft.wake_w = Vector3::new(0.0, 0.0, -speed_at(&truth.p_w));
        }
    }

    /// Divergence, crash and envelope checks on vehicle `v`'s state at `t`; a crash reports
    /// `impact_vz`, the vertical speed at the start of the step that made the contact.
    fn check(
        &mut self,
        v: usize,
        truth: &TruthState,
        impact_vz: f64,
        setup: &FlightSetup,
    ) -> Option<Outcome> {
        let t = self.t;
        if !truth.is_finite() {
            return Some(Outcome::Diverged {
                t,
                reason: "the body's state became non-finite".into(),
            });
        }
        if truth.v_w.norm() > MAX_SPEED_MPS || truth.omega_b.norm() > MAX_BODY_RATE_RAD_S {
            return Some(Outcome::Diverged {
                t,
                reason: format!(
                    "speed {:.3e} m/s or body rate {:.3e} rad/s beyond any flight",
                    truth.v_w.norm(),
                    truth.omega_b.norm()
                ),
            });
        }
        let stats = &mut self.crafts[v].stats;
        if truth.in_contact && stats.first_contact_s.is_none() {
            stats.first_contact_s = Some(t);
        }
        if setup.ground == GroundPolicy::Crash
            && truth.in_contact
            && self.world.vehicle_on_ground(v)
        {
            return Some(Outcome::Crashed {
                t,
                vertical_speed: impact_vz,
                hit: "ground".into(),
                vehicle: false,
            });
        }
        if let Some(hit) = self.crash_contact(v, setup) {
            // `in_contact` covers the ground and obstacles; another vehicle is counted here.
            let stats = &mut self.crafts[v].stats;
            if matches!(hit, Entity::Vehicle(_)) && stats.first_contact_s.is_none() {
                stats.first_contact_s = Some(t);
            }
            return Some(Outcome::Crashed {
                t,
                vertical_speed: impact_vz,
                hit: crate::world::entity_name(hit, &setup.world),
                vehicle: matches!(hit, Entity::Vehicle(_)),
            });
        }
        if truth.p_w.norm() > setup.envelope_radius_m {
            return Some(Outcome::LeftEnvelope {
                t,
                reason: format!(
                    "{:.1} m from the origin (envelope radius {} m)",
                    truth.p_w.norm(),
                    setup.envelope_radius_m
                ),
            });
        }
        None
    }

    /// What vehicle `v` started touching in the last step that ends its flight: a `crash`
    /// obstacle, or another vehicle unless `v`'s contact policy allows it (each side of a
    /// vehicle–vehicle contact decides by its own policy).
    fn crash_contact(&self, v: usize, setup: &FlightSetup) -> Option<Entity> {
        let vehicles_crash = setup.world.vehicle_contact(v) == ContactPolicy::Crash;
        self.world
            .new_contacts()
            .iter()
            .find_map(|c| match c.other(Entity::Vehicle(v)) {
                Some(Entity::Obstacle(i))
                    if self.world.obstacle_policy(i) == ContactPolicy::Crash =>
                {
                    Some(Entity::Obstacle(i))
                }
                Some(Entity::Vehicle(j)) if j != v && vehicles_crash => Some(Entity::Vehicle(j)),
                _ => None,
            })
    }

    /// Timed releases due at `t`: the joint goes, the event is logged.
    fn apply_releases(
        &mut self,
        setup: &FlightSetup,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<(), TelemetryError> {
        let due = self.t + 0.5 * self.dt;
        while let Some(release) = self.pending_releases.pop_if(|r| r.at_s <= due) {
            self.world.release(release.attachment);
            self.world_stats.released(release.attachment, self.t);
            let text = format!(
                "release: {}",
                setup.world.attachments[release.attachment].name
            );
            for r in recorders.iter_mut() {
                r.event(self.t, &text)?;
            }
        }
        Ok(())
    }

    fn apply_faults(
        &mut self,
        v: usize,
        setup: &FlightSetup,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<(), TelemetryError> {
        let due = self.t + 0.5 * self.dt;
        let t = self.t;
        let craft = &mut self.crafts[v];
        while let Some(fault) = craft.pending_faults.pop_if(|f| f.at_s <= due) {
            // Rotors are 1-based and validated; a rotor 0 from a hand-made setup does nothing.
            match &fault.kind {
                FaultKind::RotorThrustLoss { rotor, fraction } => {
                    if let Some(s) = rotor
                        .checked_sub(1)
                        .and_then(|i| craft.thrust_scale.get_mut(i))
                    {
                        *s = 1.0 - fraction;
                    }
                }
                FaultKind::MotorStuck { rotor } => {
                    if let Some(i) = rotor.checked_sub(1) {
                        craft.motors.set_stuck(i)
                    }
                }
                FaultKind::SensorDropout { duration_s } => {
                    craft.sensors.drop_out_until(t + duration_s)
                }
                FaultKind::SensorNan => craft.sensors.corrupt(),
            }
            let text = if setup.world.is_fleet() {
                format!("fault: {}: {}", setup.vehicle_name(v), fault.kind)
            } else {
                format!("fault: {}", fault.kind)
            };
            for r in recorders.iter_mut() {
                r.event(t, &text)?;
            }
            craft.stats.faults.push((t, fault.kind.to_string()));
        }
        Ok(())
    }

    /// One controller update. A non-finite command ends the flight: the mixer would clip a NaN
    /// rotor speed to zero and the vehicle would fall while the run reported `completed`.
    fn control(&mut self, v: usize, setup: &mut FlightSetup) -> Option<Outcome> {
        let t = self.t;
        let parts = setup.parts(v);
        let craft = &mut self.crafts[v];
        let sensed = craft.sensed.as_ref().expect("sampled before control");
        let reference = parts.trajectory.at(t);
        craft.command = parts.controller.update(t, sensed, &reference);
        craft.stats.control_updates += 1;
        craft
            .stats
            .guards
            .accumulate(&craft.command.diagnostics.guards);
        if craft.command.u.iter().any(|u| !u.is_finite()) {
            let cause = if sensed.paper_state().iter().all(|x| x.is_finite()) {
                "from a finite sensed state"
            } else {
                "the sensed state is non-finite"
            };
            return Some(Outcome::Diverged {
                t,
                reason: format!(
                    "non-finite controller command U = {:?} ({cause})",
                    craft.command.u
                ),
            });
        }
        if let Some(speeds) = craft.command.rotor_speeds {
            return craft.command_rotors(t, speeds.as_slice());
        }
        let out = craft.mixer.speeds(&craft.command.u);
        craft.stats.mixer_clipped += out.clipped as u64;
        craft.wanted = out.speeds;
        None
    }

    /// Every vehicle's motors and wrench into the world, for the one rapier step after it. A
    /// vehicle whose flight has ended is no longer commanded: its rotors spin down (wanted speed
    /// 0) and its body keeps its drag; the others fly on.
    fn apply_wrenches(&mut self, setup: &mut FlightSetup) -> Result<(), PlantError> {
        let t = self.t;
        for v in 0..self.crafts.len() {
            let craft = &mut self.crafts[v];
            if craft.outcome.is_some() {
                craft.truth = self.world.vehicle_truth(v);
                craft.wind_w = setup.wind.velocity(t, &craft.truth.p_w);
                for w in craft.wanted.iter_mut() {
                    *w = 0.0;
                }
            }
            let parts = setup.parts(v);
            craft.motors.step(self.dt, &craft.wanted);
            if let (MotorKind::Dc { .. }, Some(limits)) = (parts.motors, &parts.plant.motor) {
                for &u in craft.motors.voltages() {
                    craft.stats.voltage_at_max += (u >= limits.voltage_max) as u64;
                    craft.stats.voltage_at_min += (u <= limits.voltage_min) as u64;
                }
            }
            craft.scale(
                parts.plant,
                parts.ground_effect.as_ref(),
                parts.downwash,
                &self.world,
            );
            // The other vehicles' wake is air moving past the body too (only with downwash
            // on: adding a zero could still flip the sign of a zero drag).
            let air_w = match parts.downwash {
                true => craft.wind_w + craft.wake_w,
                false => craft.wind_w,
            };
            if self.world.is_articulated(v) {
                if v == 0 {
                    for j in &setup.joints {
                        self.world.set_joint_drive(0, j.joint, j.drive_at(t));
                    }
                }
                let parts = setup.parts(v);
                super::articulated::apply_wrench(
                    &mut self.world,
                    v,
                    parts.plant,
                    &craft.truth,
                    &craft.motors,
                    &craft.effective_scale,
                    &air_w,
                )?;
                continue;
            }
            // The wrench of the instant that makes rapier's substeps second order, from the
            // body's state at that instant (see `plant::MidStep`). The rotor speeds are the
            // motor step's end, as they always were (scenarios/README.md says why).
            let speeds = craft.motors.speeds();
            let (force_w, torque_b) = craft.mid_step.wrench(parts.plant, &craft.truth, |state| {
                body_wrench_from(
                    parts.plant,
                    state,
                    speeds,
                    craft.motors.accels(),
                    &craft.effective_scale,
                    &air_w,
                )
            });
            self.world.set_vehicle_wrench(v, &force_w, &torque_b)?;
        }
        Ok(())
    }

    /// Vehicle `v`'s row at tick `k` to every recorder, when due (or `force`d at its end);
    /// whether it was logged.
    fn log(
        &mut self,
        k: u64,
        v: usize,
        wind_w: Vector3<f64>,
        setup: &mut FlightSetup,
        recorders: &mut [&mut dyn Recorder],
        force: bool,
    ) -> Result<bool, TelemetryError> {
        if recorders.is_empty() || !(force || self.schedule.log_due(k)) {
            return Ok(false);
        }
        let t = self.t;
        let parts = setup.parts(v);
        let craft = &mut self.crafts[v];
        craft.scale(
            parts.plant,
            parts.ground_effect.as_ref(),
            parts.downwash,
            &self.world,
        );
        let truth = &craft.truth;
        let wrench = rotor_wrench(
            parts.plant,
            craft.motors.speeds(),
            craft.motors.accels(),
            &craft.effective_scale,
            &truth.omega_b,
        );
        let record = StepRecord {
            t,
            p_w: truth.p_w,
            v_w: truth.v_w,
            q_wb: truth.q_wb,
            euler: truth.euler(),
            omega_b: truth.omega_b,
            sensed: craft
                .sensed
                .clone()
                .unwrap_or_else(|| craft.sensors.sample(t, &mut craft.rng)),
            reference: parts.trajectory.at(t),
            command: craft.command,
            rotor_speeds_wanted: craft.wanted.clone(),
            rotor_speeds: craft.motors.speeds().clone(),
            voltages: craft.motors.voltages().clone(),
            thrusts: wrench.thrusts,
            wind_w,
            in_contact: truth.in_contact,
        };
        for r in recorders.iter_mut() {
            r.record_vehicle(v, &record)?;
        }
        Ok(true)
    }

    /// The world's bodies, attachments and obstacles into the kept buffers, then to every
    /// recorder (contacts become events in `step`, every step, not only logged ones).
    fn log_world(&mut self, recorders: &mut [&mut dyn Recorder]) -> Result<(), TelemetryError> {
        let (bodies, attachments, obstacles) = self.world.counts();
        self.body_buffer.clear();
        self.body_buffer
            .extend((0..bodies).map(|i| self.world.body_state(i)));
        self.body_contact_buffer.clear();
        self.body_contact_buffer
            .extend((0..bodies).map(|i| self.world.body_in_contact(i)));
        self.attachment_buffer.clear();
        self.attachment_buffer
            .extend((0..attachments).map(|i| self.world.attachment_state(i)));
        self.obstacle_buffer.clear();
        self.obstacle_buffer
            .extend((0..obstacles).map(|i| self.world.obstacle_pose(i)));
        self.joint_buffer.clear();
        self.joint_buffer
            .extend((0..self.world.joint_count(0)).map(|j| self.world.joint_state(0, j)));
        self.link_buffer.clear();
        self.link_buffer
            .extend((0..self.world.joint_count(0)).map(|k| self.world.link_pose_b(0, k)));
        let record = crate::telemetry::WorldRecord {
            t: self.t,
            bodies: &self.body_buffer,
            body_contact: &self.body_contact_buffer,
            attachments: &self.attachment_buffer,
            joints: &self.joint_buffer,
            links: &self.link_buffer,
            obstacles: &self.obstacle_buffer,
        };
        for r in recorders.iter_mut() {
            r.record_world(&record)?;
        }
        Ok(())
    }
}

/// The total external wrench on the body besides gravity: rotors (thrust, reaction,
/// gyroscopic) in the body frame, translational drag on the air-relative velocity (8) in world
/// axes, and the aerodynamic friction torque opposing the body rates.
///
/// The friction is applied as `−Kfa ⊙ Ω|Ω|`, a true damping; the paper's `−Kfa·rate²` has one
/// sign whatever the direction of rotation (spec A6), which is unphysical in a plant. The
/// controllers still use the paper's form in their model: a small, deliberate mismatch.
pub fn body_wrench(
    airframe: &AirframeModel,
    truth: &TruthState,
    motors: &MotorBank,
    thrust_scale: &[f64],
    wind_w: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    body_wrench_from(
        airframe,
        truth,
        motors.speeds(),
        motors.accels(),
        thrust_scale,
        wind_w,
    )
}

/// [`body_wrench`] from given rotor speeds and accelerations (rad/s, rad/s²) instead of a
/// motor bank's current ones: the tick evaluates it at the speeds of an instant within the
/// step (`MotorBank::speeds_at`).
pub fn body_wrench_from(
    airframe: &AirframeModel,
    truth: &TruthState,
    speeds: &[f64],
    accels: &[f64],
    thrust_scale: &[f64],
    wind_w: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let rotors = rotor_wrench(airframe, speeds, accels, thrust_scale, &truth.omega_b);
    let v_air_w = truth.v_w - wind_w;
    let drag_w = -airframe.aero.translational_drag.component_mul(&v_air_w);
    let w = truth.omega_b;
    let friction_b = -airframe
        .aero
        .rotational_friction
        .component_mul(&w.component_mul(&w.abs()));
    (
        truth.q_wb * rotors.force_b + drag_w,
        rotors.torque_b + friction_b,
    )
}

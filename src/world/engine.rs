//! [`World`]: the one rapier pipeline of a flight — the vehicle's body, passive bodies, the
//! joints of attachments, obstacles, the ground — stepped once per tick.
//!
//! The vehicle knows only its index here; the world knows the rapier handles. Contacts come
//! from rapier's collision events (enabled on the colliders that should report), joint forces
//! from the impulses rapier writes back after each step.

use super::contact::{ContactCollector, ContactEvent, Entity};
use super::joints::{self, AttachmentJoints};
use super::layout::{Anchor, WorldLayout};
use super::multibody::{self, Articulated, JointDrive, JointState, RotorLoad, SystemState};
use super::multibody_momentum::{MomentumCorrection, StepStart};
use super::shape;
use super::solver_passes;
use super::spec::{ContactPolicy, MotionSpec, ShapeSpec};
use crate::airframe::{AirframeModel, CollisionGeometry};
use crate::plant::convert::{quat_to_na, quat_to_rapier, to_na, to_rapier};
use crate::plant::{InitialState, PlantError, TruthState};
use ::nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

/// How the world is set up.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldParams {
    /// Physics timestep, s (set explicitly: rapier's default is 1/60 s).
    pub dt: f64,
    /// Gravity magnitude along −z (world), m/s².
    pub gravity: f64,
    /// Add a ground plane at z = 0.
    pub ground: bool,
}

/// A flying thing's body in the world: its handle and its colliders, and the links of an
/// articulated airframe.
struct VehicleBody {
    handle: RigidBodyHandle,
    colliders: Vec<ColliderHandle>,
    articulated: Option<Articulated>,
    /// What the last step's momentum projection added (articulated vehicles only).
    correction: Option<MomentumCorrection>,
}

/// A passive body.
struct PassiveBody {
    handle: RigidBodyHandle,
    collider: Option<ColliderHandle>,
}

/// A static or kinematic obstacle.
struct Obstacle {
    handle: RigidBodyHandle,
    collider: ColliderHandle,
    p0_w: Vector3<f64>,
    motion: Option<MotionSpec>,
    policy: ContactPolicy,
}

/// The rapier world of one flight.
pub struct World {
    physics: PhysicsWorld,
    ground: Option<ColliderHandle>,
    vehicles: Vec<VehicleBody>,
    bodies: Vec<PassiveBody>,
    attachments: Vec<AttachmentJoints>,
    obstacles: Vec<Obstacle>,
    /// A fixed body at the origin for attachments to the world.
    world_anchor: Option<RigidBodyHandle>,
    collector: ContactCollector,
    contacts: Vec<ContactEvent>,
    /// Whether any collider reports collision events (a plain step otherwise).
    reports_contacts: bool,
    /// Bodies and chain segments get colliders (there is something for them to touch).
    touchable: bool,
    steps: u64,
    t: f64,
    /// Project the reduced-coordinate integrator's momentum drift out of articulated vehicles
    /// (`multibody_momentum`); on unless turned off to look at rapier's own integration.
    project_momentum: bool,
}

/// The state of a passive body (or a chain segment).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Centre position, world, m.
    pub p_w: Vector3<f64>,
    /// Attitude, body → world.
    pub q_wb: UnitQuaternion<f64>,
    /// Velocity, world, m/s.
    pub v_w: Vector3<f64>,
    /// Angular velocity, world, rad/s.
    pub omega_w: Vector3<f64>,
}

/// What an attachment does at an instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AttachmentState {
    /// Force the link carries at its upper end (last substep's joint impulse / substep dt), N.
    pub tension_n: f64,
    /// Straight distance between the two anchor points, m.
    pub length_m: f64,
    /// Angle of the lower anchor below the upper one, from the downward vertical, rad.
    pub swing_rad: f64,
    /// The link carries force (a rope is taut).
    pub taut: bool,
    /// Released: the link no longer exists.
    pub released: bool,
    /// Upper anchor point, world, m.
    pub from_w: Vector3<f64>,
    /// Lower anchor point, world, m.
    pub to_w: Vector3<f64>,
}

/// The linear impulse joint `j` applied in the last solver substep, N·s. rapier writes a
/// coupled (distance) axis' impulse into that axis' limit (rope, rod) or motor (spring), and a
/// locked axis' into `impulses` (ball joints of a chain, a weld).
fn linear_impulse_n_s(j: &ImpulseJoint) -> f64 {
    let d = &j.data;
    if d.coupled_axes.contains(JointAxesMask::LIN_AXES) {
        let x = JointAxis::LinX as usize;
        (d.limits[x].impulse + d.motors[x].impulse).abs()
    } else {
        let i = &j.impulses;
        (i[0] * i[0] + i[1] * i[1] + i[2] * i[2]).sqrt()
    }
}

/// Tension below which a rope counts as slack, N (rapier's impulses of a slack
/// rope are exactly zero; this only absorbs round-off).
const SLACK_TENSION_N: f64 = 1e-6;

/// A rope whose anchors are this close to its length is taut (straight), m.
const TAUT_GAP_M: f64 = 1e-4;

impl World {
    /// Builds the world: every vehicle (body, mass properties, colliders when there is
    /// something to touch), then the ground, then the layout's bodies, attachments and
    /// obstacles. Insertion order is fixed, so the same scenario gives the same world.
    pub fn new(
        params: &WorldParams,
        vehicles: &[(&AirframeModel, &InitialState)],
        layout: &WorldLayout,
    ) -> World {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -params.gravity);
        physics.integration_parameters.dt = params.dt;
        physics.integration_parameters.num_solver_iterations = layout.solver_iterations.max(1);
        // Colliders only matter to contacts. With nothing to touch they would cost the broad
        // phase, the narrow phase and seven AABB updates a step — about 40 % of rapier's step
        // for the paper airframe (BENCHMARKS.md). They carry no mass (density 0), so the
        // body's dynamics are the same without them.
        let colliders = layout.vehicle_collides(params.ground);
        let touchable = layout.bodies_collide(params.ground);
        let vehicles = vehicles
            .iter()
            .enumerate()
            .map(|(i, (airframe, initial))| {
                add_vehicle(&mut physics, i, airframe, initial, colliders)
            })
            .collect();
        let ground = params.ground.then(|| {
            let g = physics.bodies.insert(RigidBodyBuilder::fixed().build());
            physics.colliders.insert_with_parent(
                ColliderBuilder::cuboid(100.0, 100.0, 0.5)
                    .translation(Vector::new(0.0, 0.0, -0.5))
                    .friction(0.8)
                    .user_data(Entity::Ground.encode()),
                g,
                &mut physics.bodies,
            )
        });
        let mut world = World {
            physics,
            ground,
            vehicles,
            bodies: Vec::new(),
            attachments: Vec::new(),
            obstacles: Vec::new(),
            world_anchor: None,
            collector: ContactCollector::default(),
            contacts: Vec::with_capacity(64),
            reports_contacts: touchable && (!layout.is_empty() || layout.is_fleet()),
            touchable,
            steps: 0,
            t: 0.0,
            project_momentum: true,
        };
        if layout.attachments.iter().any(|a| a.from == Anchor::World) {
            world.world_anchor = Some(world.physics.bodies.insert(RigidBodyBuilder::fixed()));
        }
        for (i, body) in layout.bodies.iter().enumerate() {
            world.add_body(i, body);
        }
        for (i, a) in layout.attachments.iter().enumerate() {
            let from = world.anchor_handle(a.from);
            let to = world.bodies[a.to].handle;
            let joints = joints::build(&mut world.physics, i, a, from, to, touchable);
            world.attachments.push(joints);
        }
        for (i, o) in layout.obstacles.iter().enumerate() {
            world.add_obstacle(i, o);
        }
        if solver_passes::has_nothing_to_constrain(&world.physics) {
            solver_passes::drop_constraint_passes(&mut world.physics.integration_parameters);
        }
        world
    }

    fn anchor_handle(&self, anchor: Anchor) -> RigidBodyHandle {
        match anchor {
            Anchor::Vehicle(v) => self.vehicles[v].handle,
            Anchor::Body(i) => self.bodies[i].handle,
            Anchor::World => self
                .world_anchor
                .expect("built when an attachment needs it"),
        }
    }

    /// Vehicle `v`'s rapier body (tests lock its rotation or read its mass through it).
    pub fn vehicle_body_mut(&mut self, v: usize) -> &mut RigidBody {
        &mut self.physics.bodies[self.vehicles[v].handle]
    }

    /// The lowest point of vehicle `v`'s collision shapes (their bounding boxes), world z, m.
    pub fn vehicle_lowest_z(&self, v: usize) -> Option<f64> {
        self.vehicles[v]
            .colliders
            .iter()
            .map(|c| self.physics.colliders[*c].compute_aabb().mins.z)
            .reduce(f64::min)
    }

    fn add_body(&mut self, index: usize, spec: &super::spec::BodySpec) {
        let mass = shape::mass_properties(&spec.shape, spec.mass_kg, spec.inertia_kgm2);
        let rb = RigidBodyBuilder::dynamic()
            .pose(shape::pose(spec.position, spec.attitude))
            .linvel(to_rapier(&spec.velocity.into()))
            .additional_mass_properties(mass)
            .can_sleep(false);
        let handle = self.physics.bodies.insert(rb.build());
        // Mass properties are the body's own; the collider (density 0) only touches things,
        // and exists only when there is something to touch.
        let collider = self.touchable.then(|| {
            let collider = shape::collider(&spec.shape)
                .density(0.0)
                .collision_groups(shape::body_groups())
                .friction(spec.friction)
                .restitution(spec.restitution)
                .active_events(ActiveEvents::COLLISION_EVENTS)
                .user_data(Entity::Body(index).encode());
            self.physics
                .colliders
                .insert_with_parent(collider, handle, &mut self.physics.bodies)
        });
        self.bodies.push(PassiveBody { handle, collider });
    }

    fn add_obstacle(&mut self, index: usize, spec: &super::spec::ObstacleSpec) {
        let builder = if spec.motion.is_some() {
            RigidBodyBuilder::kinematic_position_based()
        } else {
            RigidBodyBuilder::fixed()
        };
        let handle = self.physics.bodies.insert(
            builder
                .pose(shape::pose(spec.position, spec.attitude))
                .build(),
        );
        let collider = self.physics.colliders.insert_with_parent(
            shape::collider(&spec.shape)
                .friction(spec.friction)
                .restitution(spec.restitution)
                .active_events(ActiveEvents::COLLISION_EVENTS)
                .user_data(Entity::Obstacle(index).encode()),
            handle,
            &mut self.physics.bodies,
        );
        self.obstacles.push(Obstacle {
            handle,
            collider,
            p0_w: spec.position.into(),
            motion: spec.motion,
            policy: spec.contact,
        });
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The physics timestep, s.
    pub fn dt(&self) -> f64 {
        self.physics.integration_parameters.dt
    }

    /// How many substeps rapier takes per physics step (`world.solver_iterations`).
    pub fn substeps(&self) -> usize {
        self.physics.integration_parameters.num_solver_iterations
    }

    /// The rapier world itself (benchmarks time its bare `step()`); changes made through it
    /// bypass the world's checks.
    pub fn physics_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.physics
    }

    /// The rapier world, read-only (tests measure contacts and joints through it).
    pub fn physics(&self) -> &PhysicsWorld {
        &self.physics
    }

    /// Vehicle `v`'s state.
    pub fn vehicle_truth(&self, v: usize) -> TruthState {
        let rb = &self.physics.bodies[self.vehicles[v].handle];
        let q_wb = quat_to_na(rb.rotation());
        // An articulated root's rapier frame sits at its own centre of mass; the vehicle is
        // the body frame's origin (the whole airframe's centre of mass at zero joint
        // positions), a point fixed on the root.
        let (p_w, v_w, omega_w) = match &self.vehicles[v].articulated {
            Some(a) => {
                let o = to_na(rb.position() * to_rapier(&a.x_root_b.translation.vector));
                let (v_com, omega) = a.body_velocity(&self.physics, 0);
                let v_o = v_com + omega.cross(&(o - to_na(rb.center_of_mass())));
                (o, v_o, omega)
            }
            None => (
                to_na(rb.translation()),
                to_na(rb.linvel()),
                to_na(rb.angvel()),
            ),
        };
        TruthState {
            t: self.t,
            p_w,
            v_w,
            q_wb,
            omega_b: q_wb.inverse() * omega_w,
            in_contact: self.vehicle_in_contact(v),
        }
    }

    /// Vehicle `v`'s centre-of-mass position, world, m (what [`World::vehicle_truth`] gives
    /// without the contact query).
    pub fn vehicle_position(&self, v: usize) -> Vector3<f64> {
        to_na(self.physics.bodies[self.vehicles[v].handle].translation())
    }

    /// Whether any collider of vehicle `v` touches the ground or an obstacle.
    pub fn vehicle_in_contact(&self, v: usize) -> bool {
        let ground = self.ground.is_some_and(|g| self.touching(g, v));
        ground || self.obstacles.iter().any(|o| self.touching(o.collider, v))
    }

    fn touching(&self, collider: ColliderHandle, v: usize) -> bool {
        let mine = &self.vehicles[v].colliders;
        self.physics
            .narrow_phase
            .contact_pairs_with(collider)
            .any(|pair| {
                pair.has_any_active_contact()
                    && (mine.contains(&pair.collider1) || mine.contains(&pair.collider2))
            })
    }

    /// Replaces vehicle `v`'s external wrench: rapier keeps user forces between steps, so they
    /// are reset first. `force_w` acts at the centre of mass (world frame); `torque_b` is about
    /// it (body frame, converted here).
    pub fn set_vehicle_wrench(
        &mut self,
        v: usize,
        force_w: &Vector3<f64>,
        torque_b: &Vector3<f64>,
    ) -> Result<(), PlantError> {
        if force_w.iter().any(|x| !x.is_finite()) {
            return Err(PlantError::NonFiniteInput { what: "force" });
        }
        if torque_b.iter().any(|x| !x.is_finite()) {
            return Err(PlantError::NonFiniteInput { what: "torque" });
        }
        if let Some(a) = &self.vehicles[v].articulated {
            // The root's centre of mass is elsewhere: the force acts at the frame's origin.
            for h in &a.bodies {
                let rb = &mut self.physics.bodies[*h];
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
            let rb = &mut self.physics.bodies[self.vehicles[v].handle];
            let torque_w = quat_to_na(rb.rotation()) * torque_b;
            let origin = rb.position() * to_rapier(&a.x_root_b.translation.vector);
            rb.add_force_at_point(to_rapier(force_w), origin, false);
            rb.add_torque(to_rapier(&torque_w), false);
            return Ok(());
        }
        let rb = &mut self.physics.bodies[self.vehicles[v].handle];
        let torque_w = quat_to_na(rb.rotation()) * torque_b;
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(to_rapier(force_w), false);
        rb.add_torque(to_rapier(&torque_w), false);
        Ok(())
    }

    /// Adds each rotor's load to the body that carries it, at its hub and along its thrust
    /// axis as that body is posed now (a rotor on a tilting link turns with it): thrust, the
    /// torque about the axis (drag reaction and spin-up), and the rotor's gyroscopic torque
    /// `−ω_body × h`. For articulated vehicles, after [`World::set_vehicle_wrench`] (which
    /// resets every body's forces and carries the drag and friction).
    pub fn add_rotor_loads(&mut self, v: usize, loads: &[RotorLoad]) -> Result<(), PlantError> {
        let Some(a) = &self.vehicles[v].articulated else {
            return Ok(());
        };
        for (r, load) in loads.iter().enumerate() {
            if ![load.thrust_n, load.axial_torque_nm, load.spin_momentum]
                .iter()
                .all(|x| x.is_finite())
            {
                return Err(PlantError::NonFiniteInput { what: "rotor load" });
            }
            let (p_w, axis_w) = a.rotor_w(&self.physics, r);
            let rb = &mut self.physics.bodies[a.bodies[a.rotors[r].body]];
            let omega_w = to_na(rb.angvel());
            let torque_w =
                axis_w * load.axial_torque_nm - omega_w.cross(&(axis_w * load.spin_momentum));
            rb.add_force_at_point(to_rapier(&(axis_w * load.thrust_n)), to_rapier(&p_w), false);
            rb.add_torque(to_rapier(&torque_w), false);
        }
        Ok(())
    }

    /// Turns the articulated vehicles' momentum projection (`multibody_momentum`) off or on;
    /// off leaves rapier's reduced-coordinate integration as it is (to measure its drift).
    pub fn set_momentum_projection(&mut self, on: bool) {
        self.project_momentum = on;
    }

    /// What the last step's momentum projection added to articulated vehicle `v`: `None` when
    /// it did not run (a rigid airframe, the projection off, a fixed root, or something outside
    /// the vehicle acting on it: a contact, an impulse joint).
    pub fn momentum_correction(&self, v: usize) -> Option<MomentumCorrection> {
        self.vehicles[v].correction
    }

    /// Whether vehicle `v` is articulated (moving links below its body).
    pub fn is_articulated(&self, v: usize) -> bool {
        self.vehicles[v].articulated.is_some()
    }

    /// Number of vehicle `v`'s moving joints (0 for a rigid airframe).
    pub fn joint_count(&self, v: usize) -> usize {
        self.vehicles[v]
            .articulated
            .as_ref()
            .map_or(0, Articulated::joint_count)
    }

    /// Articulated vehicle `v`'s joint `j` (the airframe's `articulation.links[j]`): position,
    /// velocity, effort (panics for a rigid airframe).
    pub fn joint_state(&self, v: usize, j: usize) -> JointState {
        self.articulated(v).joint_state(&self.physics, j)
    }

    /// Articulated vehicle `v`'s moving link `k` (`articulation.links[k]`): its URDF frame in
    /// the vehicle's body frame now (panics for a rigid airframe).
    pub fn link_pose_b(&self, v: usize, k: usize) -> ::nalgebra::Isometry3<f64> {
        let a = self.articulated(v);
        a.body_pose(&self.physics, 0).inverse() * a.body_pose(&self.physics, k + 1)
    }

    /// Sets how vehicle `v`'s joint `j` is driven from now on.
    pub fn set_joint_drive(&mut self, v: usize, j: usize, drive: JointDrive) {
        if let Some(a) = self.vehicles[v].articulated.as_mut() {
            a.set_drive(&mut self.physics, j, drive);
        }
    }

    /// Vehicle `v`'s mass, centre of mass and momenta over all its bodies.
    pub fn vehicle_system(&self, v: usize) -> SystemState {
        match &self.vehicles[v].articulated {
            Some(a) => a.system(&self.physics),
            None => {
                let rb = &self.physics.bodies[self.vehicles[v].handle];
                let q = quat_to_na(rb.rotation()).to_rotation_matrix();
                let i = rb.mass_properties().local_mprops;
                let r_i = q * quat_to_na(&i.principal_inertia_local_frame).to_rotation_matrix();
                let i_w = r_i.matrix()
                    * ::nalgebra::Matrix3::from_diagonal(&to_na(i.principal_inertia()))
                    * r_i.matrix().transpose();
                let m = rb.mass();
                SystemState {
                    mass_kg: m,
                    com_w: to_na(rb.center_of_mass()),
                    v_com_w: to_na(rb.linvel()),
                    momentum_w: to_na(rb.linvel()) * m,
                    angular_momentum_w: i_w * to_na(rb.angvel()),
                    momentum_scale: to_na(rb.linvel()).norm() * m,
                    angular_momentum_scale: (i_w * to_na(rb.angvel())).norm(),
                }
            }
        }
    }

    /// Articulated vehicle `v`'s rotor `r`: hub and thrust axis, world, as its body is posed
    /// now (panics for a rigid airframe: see [`World::is_articulated`]).
    pub fn rotor_pose_w(&self, v: usize, r: usize) -> (Vector3<f64>, Vector3<f64>) {
        self.articulated(v).rotor_w(&self.physics, r)
    }

    /// Articulated vehicle `v`'s body `i` (0 the root's body frame, `k` the moving link
    /// `k − 1`'s URDF frame), world (panics for a rigid airframe).
    pub fn vehicle_body_pose(&self, v: usize, i: usize) -> ::nalgebra::Isometry3<f64> {
        self.articulated(v).body_pose(&self.physics, i)
    }

    /// The total force and the torque about `point_w` that users applied to vehicle `v`'s
    /// bodies for the next step (rotors, drag, drives), world.
    pub fn vehicle_applied_wrench(
        &self,
        v: usize,
        point_w: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let handles = match &self.vehicles[v].articulated {
            Some(a) => a.bodies.clone(),
            None => vec![self.vehicles[v].handle],
        };
        let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
        for h in handles {
            let rb = &self.physics.bodies[h];
            let (fi, ti) = (to_na(rb.user_force()), to_na(rb.user_torque()));
            f += fi;
            t += ti + (to_na(rb.center_of_mass()) - point_w).cross(&fi);
        }
        (f, t)
    }

    fn articulated(&self, v: usize) -> &Articulated {
        self.vehicles[v]
            .articulated
            .as_ref()
            .expect("an articulated vehicle (World::is_articulated)")
    }

    /// Advances the world by one timestep: kinematic obstacles to their pose at the step's end,
    /// one rapier step, the contacts that started in it, then checks on every dynamic body.
    pub fn step(&mut self) -> Result<(), PlantError> {
        self.advance();
        let quarantined = self.physics.quarantine().bodies();
        if self
            .vehicles
            .iter()
            .any(|v| quarantined.contains(&v.handle))
        {
            return Err(PlantError::Quarantined);
        }
        if !self.vehicles.iter().all(|v| self.vehicle_finite(v)) {
            return Err(PlantError::NonFiniteState);
        }
        for (i, b) in self.bodies.iter().enumerate() {
            if quarantined.contains(&b.handle) || !finite(&self.physics.bodies[b.handle]) {
                return Err(PlantError::BodyDiverged { index: i });
            }
        }
        Ok(())
    }

    /// [`World::step`] without its checks: for a world of independent rigid vehicles whose
    /// flights are judged one by one ([`World::vehicle_fault`]), as `sim::fly_batch` does.
    pub fn advance(&mut self) {
        let t_next = (self.steps + 1) as f64 * self.dt();
        for o in &self.obstacles {
            if let Some(motion) = &o.motion {
                let p = self.p_obstacle(o.p0_w, motion, t_next);
                self.physics.bodies[o.handle].set_next_kinematic_translation(to_rapier(&p));
            }
        }
        // Joint efforts act over this step only (rapier keeps user forces between steps).
        for v in &self.vehicles {
            if let Some(a) = &v.articulated {
                a.apply_efforts(&mut self.physics, 1.0);
            }
        }
        let articulated = self.vehicles.iter().any(|v| v.articulated.is_some());
        let starts: Vec<Option<StepStart>> = if self.project_momentum && articulated {
            self.vehicles
                .iter()
                .map(|v| v.articulated.as_ref()?.step_start(&self.physics))
                .collect()
        } else {
            Vec::new()
        };
        self.contacts.clear();
        if self.reports_contacts {
            self.physics.step_with_events(&(), &self.collector);
            self.collect_contacts();
        } else {
            self.physics.step();
        }
        for v in &self.vehicles {
            if let Some(a) = &v.articulated {
                a.apply_efforts(&mut self.physics, -1.0);
            }
        }
        let (dt, substeps) = (self.dt(), self.substeps());
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            let start = starts.get(i).and_then(Option::as_ref);
            v.correction = match (&v.articulated, start) {
                (Some(a), Some(start)) if !a.touched(&self.physics, &v.colliders) => {
                    Some(a.restore_momentum(&mut self.physics, start, dt, substeps))
                }
                _ => None,
            };
        }
        self.t += self.dt();
        self.steps += 1;
    }

    /// What [`World::step`] would report about vehicle `v` after the last step: quarantined by
    /// rapier, or a non-finite state of its body or links.
    pub fn vehicle_fault(&self, v: usize) -> Option<PlantError> {
        let vehicle = &self.vehicles[v];
        if self.physics.quarantine().bodies().contains(&vehicle.handle) {
            Some(PlantError::Quarantined)
        } else if !self.vehicle_finite(vehicle) {
            Some(PlantError::NonFiniteState)
        } else {
            None
        }
    }

    /// Whether a vehicle's body and its links all have a finite state.
    fn vehicle_finite(&self, v: &VehicleBody) -> bool {
        let links = v.articulated.as_ref().map_or(&[][..], |a| &a.bodies[..]);
        std::iter::once(&v.handle)
            .chain(links)
            .all(|h| finite(&self.physics.bodies[*h]))
    }

    /// Takes vehicle `v`'s body out of the simulation (rapier no longer moves it): its flight
    /// has ended while others in the same world fly on.
    pub fn retire_vehicle(&mut self, v: usize) {
        self.physics.bodies[self.vehicles[v].handle].set_enabled(false);
    }

    /// Exchanges the indices of vehicles `a` and `b`: what was vehicle `a` is `b` afterwards.
    /// rapier's bodies do not move; `sim::fly_batch` lends a flight the world with its own
    /// body as vehicle 0.
    pub fn swap_vehicles(&mut self, a: usize, b: usize) {
        self.vehicles.swap(a, b);
    }

    fn p_obstacle(&self, p0: Vector3<f64>, motion: &MotionSpec, t: f64) -> Vector3<f64> {
        p0 + Vector3::from(motion.offset(t))
    }

    fn collect_contacts(&mut self) {
        let t = self.t + self.dt();
        let colliders = &self.physics.colliders;
        let narrow = &self.physics.narrow_phase;
        self.collector.drain(|c1, c2| {
            let (Some(a), Some(b)) = (colliders.get(c1), colliders.get(c2)) else {
                return;
            };
            let impulse = narrow
                .contact_pair(c1, c2)
                .map_or(0.0, |p| p.total_impulse_magnitude());
            self.contacts.push(ContactEvent {
                t,
                a: Entity::decode(a.user_data),
                b: Entity::decode(b.user_data),
                impulse_n_s: impulse,
            });
        });
    }

    /// Contacts that started during the last step (time stamped with the step's end).
    pub fn new_contacts(&self) -> &[ContactEvent] {
        &self.contacts
    }

    /// The obstacle with `index`'s contact policy.
    pub fn obstacle_policy(&self, index: usize) -> ContactPolicy {
        self.obstacles[index].policy
    }

    /// Passive body `i`'s state.
    pub fn body_state(&self, i: usize) -> BodyState {
        state_of(&self.physics.bodies[self.bodies[i].handle])
    }

    /// Obstacle `i`'s current pose (kinematic ones move).
    pub fn obstacle_pose(&self, i: usize) -> (Vector3<f64>, UnitQuaternion<f64>) {
        let rb = &self.physics.bodies[self.obstacles[i].handle];
        (to_na(rb.translation()), quat_to_na(rb.rotation()))
    }

    /// Attachment `i`'s tension, length and swing.
    pub fn attachment_state(&self, i: usize) -> AttachmentState {
        let a = &self.attachments[i];
        let from_w = self.point_w(a.from, a.p_from);
        let to_w = self.point_w(a.to, a.p_to);
        let d = to_w - from_w;
        let length_m = d.norm();
        let swing_rad = if length_m > 1e-9 {
            (-d.z / length_m).clamp(-1.0, 1.0).acos()
        } else {
            0.0
        };
        // rapier's impulses are those of the last solver substep, dt / num_solver_iterations.
        let substep_dt =
            self.dt() / self.physics.integration_parameters.num_solver_iterations as f64;
        let tension_n = a
            .top
            .and_then(|h| self.physics.impulse_joints.get(h))
            .map_or(0.0, |j| linear_impulse_n_s(j) / substep_dt);
        AttachmentState {
            tension_n,
            length_m,
            swing_rad,
            taut: tension_n > SLACK_TENSION_N
                || a.rope_length_m
                    .is_some_and(|l| a.top.is_some() && length_m >= l - TAUT_GAP_M),
            released: a.top.is_none(),
            from_w,
            to_w,
        }
    }

    /// The centres of attachment `i`'s chain segments, world, m (empty for other links).
    pub fn chain_points(&self, i: usize) -> impl Iterator<Item = Vector3<f64>> + '_ {
        self.attachments[i]
            .segments
            .iter()
            .map(|h| to_na(self.physics.bodies[*h].translation()))
    }

    /// The chain's joint gaps: for each ball joint between segments (and at the ends), the
    /// distance between the two points it should hold together, m.
    pub fn joint_gaps(&self, i: usize) -> impl Iterator<Item = f64> + '_ {
        self.attachments[i].all_joints().filter_map(|h| {
            let j = self.physics.impulse_joints.get(h)?;
            let b1 = &self.physics.bodies[j.body1()];
            let b2 = &self.physics.bodies[j.body2()];
            let p1 = b1.position() * j.data.local_anchor1();
            let p2 = b2.position() * j.data.local_anchor2();
            Some(to_na(p1 - p2).norm())
        })
    }

    fn point_w(&self, body: RigidBodyHandle, p_b: Vector) -> Vector3<f64> {
        let rb = &self.physics.bodies[body];
        to_na(rb.position() * p_b)
    }

    /// Removes attachment `i`'s upper joint: the payload (with a chain) falls free.
    pub fn release(&mut self, i: usize) {
        if let Some(h) = self.attachments[i].top.take() {
            self.physics.impulse_joints.remove(h, true);
        }
    }

    /// The shortest distance between vehicle `v`'s colliders and obstacle `o`, m (0 when they
    /// touch or overlap; `None` without vehicle colliders).
    pub fn clearance(&self, v: usize, o: usize) -> Option<f64> {
        let obstacle = &self.physics.colliders[self.obstacles[o].collider];
        self.vehicles[v]
            .colliders
            .iter()
            .filter_map(|c| {
                let c = &self.physics.colliders[*c];
                rapier3d_f64::parry::query::distance(
                    c.position(),
                    c.shape(),
                    obstacle.position(),
                    obstacle.shape(),
                )
                .ok()
                .map(|d| d.distance)
            })
            .reduce(f64::min)
    }

    /// Height of `p` above the nearest surface straight below it, m: its z above the ground
    /// plane, or less when an obstacle's top (a platform) is closer below; 0 inside one. Ground
    /// effect reads it per rotor (one ray cast per obstacle; none without obstacles).
    pub fn height_above_surface(&self, p: &Vector3<f64>) -> f64 {
        let mut height = p.z;
        if self.obstacles.is_empty() || !height.is_finite() {
            return height;
        }
        let ray = rapier3d_f64::parry::query::Ray::new(to_rapier(p), Vector::new(0.0, 0.0, -1.0));
        for o in &self.obstacles {
            let c = &self.physics.colliders[o.collider];
            if let Some(t) = c
                .shape()
                .cast_ray(c.position(), &ray, height.max(0.0), true)
            {
                height = height.min(t);
            }
        }
        height
    }

    /// Smallest distance between the shapes of vehicles `a` and `b` (negative: overlapping),
    /// m; `None` when either has no shapes (a single vehicle without anything to touch).
    pub fn vehicle_gap(&self, a: usize, b: usize) -> Option<f64> {
        let colliders = &self.physics.colliders;
        let (ca, cb) = (&self.vehicles[a].colliders, &self.vehicles[b].colliders);
        ca.iter()
            .flat_map(|c1| cb.iter().map(move |c2| (&colliders[*c1], &colliders[*c2])))
            .filter_map(|(c1, c2)| {
                rapier3d_f64::parry::query::contact(
                    c1.position(),
                    c1.shape(),
                    c2.position(),
                    c2.shape(),
                    f64::MAX,
                )
                .ok()
                .flatten()
                .map(|c| c.dist)
            })
            .reduce(f64::min)
    }

    /// Pairs of entities whose shapes interpenetrate by more than 1 mm now (validation calls
    /// this on the world at t = 0: rapier would separate them with an explosive impulse).
    pub fn initial_overlaps(&self) -> Vec<(Entity, Entity)> {
        let all: Vec<_> = self.physics.colliders.iter().collect();
        let mut found = Vec::new();
        for (i, (_, c1)) in all.iter().enumerate() {
            for (_, c2) in &all[i + 1..] {
                let (e1, e2) = (Entity::decode(c1.user_data), Entity::decode(c2.user_data));
                let same_body = c1.parent().is_some() && c1.parent() == c2.parent();
                if same_body
                    || !c1.collision_groups().test(c2.collision_groups())
                    || matches!(e1, Entity::Chain(_))
                    || matches!(e2, Entity::Chain(_))
                    || found.contains(&(e1, e2))
                {
                    continue;
                }
                let contact = rapier3d_f64::parry::query::contact(
                    c1.position(),
                    c1.shape(),
                    c2.position(),
                    c2.shape(),
                    0.0,
                );
                if let Ok(Some(c)) = contact {
                    if c.dist < -1e-3 {
                        found.push((e1, e2));
                    }
                }
            }
        }
        found
    }

    /// Whether vehicle `v` touches the ground plane.
    pub fn vehicle_on_ground(&self, v: usize) -> bool {
        self.ground.is_some_and(|g| self.touching(g, v))
    }

    /// Whether passive body `i` touches anything.
    pub fn body_in_contact(&self, i: usize) -> bool {
        self.bodies[i].collider.is_some_and(|c| {
            self.physics
                .narrow_phase
                .contact_pairs_with(c)
                .any(|pair| pair.has_any_active_contact())
        })
    }

    /// Number of passive bodies, attachments and obstacles.
    pub fn counts(&self) -> (usize, usize, usize) {
        (
            self.bodies.len(),
            self.attachments.len(),
            self.obstacles.len(),
        )
    }
}

fn finite(rb: &RigidBody) -> bool {
    [rb.translation(), rb.linvel(), rb.angvel()]
        .iter()
        .all(|v| v.is_finite())
        && rb.rotation().is_finite()
}

fn state_of(rb: &RigidBody) -> BodyState {
    BodyState {
        p_w: to_na(rb.translation()),
        q_wb: quat_to_na(rb.rotation()),
        v_w: to_na(rb.linvel()),
        omega_w: to_na(rb.angvel()),
    }
}

/// The vehicle's body with the airframe's mass properties set explicitly (colliders carry no
/// density), gyroscopic forces on, sleeping off, and its colliders when asked for.
fn add_vehicle(
    physics: &mut PhysicsWorld,
    index: usize,
    airframe: &AirframeModel,
    initial: &InitialState,
    with_colliders: bool,
) -> VehicleBody {
    let a = &airframe.articulation;
    // An articulated root carries only its own links; its frame stays the whole airframe's
    // (origin at the merged centre of mass at zero joint positions, base-link axes).
    let (mass_kg, inertia) = if a.is_empty() {
        (airframe.mass_kg, &airframe.inertia_b)
    } else {
        (a.root_mass_kg, &a.root_inertia_b)
    };
    let mass = MassProperties::with_inertia_matrix(
        Vector::ZERO,
        mass_kg,
        multibody::inertia_matrix(inertia),
    );
    let att = initial.attitude;
    let q_wb = UnitQuaternion::from_euler_angles(att[0], att[1], att[2]);
    let omega_w = q_wb * Vector3::from(initial.body_rates);
    let x_w_b = ::nalgebra::Isometry3::from_parts(Vector3::from(initial.position).into(), q_wb);
    // (For a rigid airframe the root's rapier frame is the body frame itself.)
    let x_w_root = x_w_b * multibody::rapier_frame(a, 0);
    // The initial velocity is the body origin's; an articulated root's frame sits at its own
    // centre of mass, which the turning body carries along.
    let v_root = if a.is_empty() {
        Vector3::from(initial.velocity)
    } else {
        multibody::rigid_velocity(&x_w_b, initial, &x_w_root.translation.vector)
    };
    let body = RigidBodyBuilder::dynamic()
        .pose(Pose::from_parts(
            to_rapier(&x_w_root.translation.vector),
            quat_to_rapier(&q_wb),
        ))
        .linvel(to_rapier(&v_root))
        .angvel(to_rapier(&omega_w))
        .additional_mass_properties(mass)
        .gyroscopic_forces_enabled(true)
        .can_sleep(false)
        .build();
    let handle = physics.bodies.insert(body);
    let articulated =
        (!a.is_empty()).then(|| multibody::attach(physics, handle, airframe, &x_w_b, initial));
    let shapes: &[_] = if with_colliders {
        &airframe.collision
    } else {
        &[]
    };
    let colliders = shapes
        .iter()
        .map(|shape| {
            let mut rot = UnitQuaternion::from_euler_angles(shape.rpy.x, shape.rpy.y, shape.rpy.z);
            let builder = match &shape.geometry {
                CollisionGeometry::Box { size } => {
                    ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0)
                }
                CollisionGeometry::Cylinder { radius, length } => {
                    // rapier's cylinder runs along its local y; URDF's along z.
                    rot *= UnitQuaternion::from_axis_angle(
                        &Vector3::x_axis(),
                        std::f64::consts::FRAC_PI_2,
                    );
                    ColliderBuilder::cylinder(length / 2.0, *radius)
                }
                CollisionGeometry::Sphere { radius } => ColliderBuilder::ball(*radius),
                CollisionGeometry::Capsule { radius, length } => {
                    ColliderBuilder::capsule_z(length / 2.0, *radius)
                }
                CollisionGeometry::ConvexHull { vertices, .. } => {
                    let points: Vec<_> = vertices.iter().map(to_rapier).collect();
                    ColliderBuilder::convex_hull(&points)
                        .expect("the loader only keeps hulls with a volume")
                }
            };
            // A shape goes with its link: placed in that body's frame.
            let (parent, p, rot) = match &articulated {
                None => (handle, shape.p_b, rot),
                Some(m) => {
                    let body = a.body_of(&shape.link).unwrap_or(0);
                    let x_b_shape = ::nalgebra::Isometry3::from_parts(shape.p_b.into(), rot);
                    let x = multibody::rapier_frame(a, body).inverse() * x_b_shape;
                    (m.bodies[body], x.translation.vector, x.rotation)
                }
            };
            physics.colliders.insert_with_parent(
                builder
                    .position(Pose::from_parts(to_rapier(&p), quat_to_rapier(&rot)))
                    .density(0.0)
                    .friction(0.8)
                    .collision_groups(shape::vehicle_groups())
                    .active_events(ActiveEvents::COLLISION_EVENTS)
                    .user_data(Entity::Vehicle(index).encode()),
                parent,
                &mut physics.bodies,
            )
        })
        .collect();
    if let Some(m) = &articulated {
        // rapier computes a body's world centre of mass at its first step; before it, a force
        // added at a point (the first tick's rotor loads) would take its lever arm from the
        // origin. Rigid airframes take their forces at the centre of mass and are left as
        // they were.
        for h in &m.bodies {
            physics.bodies[*h].recompute_mass_properties_from_colliders(&physics.colliders);
        }
    }
    VehicleBody {
        handle,
        colliders,
        articulated,
        correction: None,
    }
}

/// The shape of a [`ShapeSpec`] for drawing (rerun) — kept here so shapes have one owner.
pub fn shape_extent(shape: &ShapeSpec) -> Vector3<f64> {
    match *shape {
        ShapeSpec::Box { size_m } => size_m.into(),
        ShapeSpec::Sphere { radius_m } => Vector3::repeat(2.0 * radius_m),
        ShapeSpec::Cylinder { radius_m, length_m } => {
            Vector3::new(2.0 * radius_m, 2.0 * radius_m, length_m)
        }
        ShapeSpec::Capsule { radius_m, length_m } => {
            Vector3::new(2.0 * radius_m, 2.0 * radius_m, length_m + 2.0 * radius_m)
        }
        ShapeSpec::Plane { .. } => Vector3::new(20.0, 20.0, 0.0),
    }
}

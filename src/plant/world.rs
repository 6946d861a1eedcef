//! The rapier world holding the airframe body.

use super::convert::{quat_to_na, quat_to_rapier, to_na, to_rapier};
use super::truth::TruthState;
use crate::airframe::{AirframeModel, CollisionGeometry};
use ::nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};

/// How the world is set up.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantParams {
    /// Physics timestep, s (set explicitly: rapier's default is 1/60 s).
    pub dt: f64,
    /// Gravity magnitude along −z (world), m/s².
    pub gravity: f64,
    /// Add a ground plane at z = 0.
    pub ground: bool,
}

/// Where the body starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialState {
    /// Centre-of-mass position, world, m.
    pub position: [f64; 3],
    /// Velocity, world, m/s.
    pub velocity: [f64; 3],
    /// ZYX Euler angles `[φ, θ, ψ]`, rad.
    pub attitude: [f64; 3],
    /// Body rates `[p, q, r]`, rad/s.
    pub body_rates: [f64; 3],
}

/// The plant stopped being a valid simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// A force or torque handed to the plant was not finite (it would quarantine the body).
    #[error("non-finite {what} applied to the body")]
    NonFiniteInput {
        /// Which input.
        what: &'static str,
    },
    /// The state read back is not finite.
    #[error("the body's state became non-finite")]
    NonFiniteState,
    /// rapier disabled the body because its state went non-finite.
    #[error("rapier quarantined the body (non-finite pose or velocity)")]
    Quarantined,
}

/// One rigid body with the airframe's mass properties, its collision shapes, and maybe a ground.
pub struct Plant {
    world: PhysicsWorld,
    body: RigidBodyHandle,
    ground: Option<ColliderHandle>,
    t: f64,
}

impl Plant {
    /// Builds the world: mass properties set explicitly (colliders carry no density), gyroscopic
    /// forces on, sleeping off, gravity along −z, the timestep set.
    pub fn new(airframe: &AirframeModel, params: &PlantParams, initial: &InitialState) -> Plant {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -params.gravity);
        world.integration_parameters.dt = params.dt;

        let i = &airframe.inertia_b;
        let inertia = Matrix::from_cols_array(&[
            i[(0, 0)],
            i[(1, 0)],
            i[(2, 0)],
            i[(0, 1)],
            i[(1, 1)],
            i[(2, 1)],
            i[(0, 2)],
            i[(1, 2)],
            i[(2, 2)],
        ]);
        let mass = MassProperties::with_inertia_matrix(Vector::ZERO, airframe.mass_kg, inertia);
        let a = initial.attitude;
        let q_wb = UnitQuaternion::from_euler_angles(a[0], a[1], a[2]);
        let omega_w = q_wb * Vector3::from(initial.body_rates);
        let body = RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(
                to_rapier(&initial.position.into()),
                quat_to_rapier(&q_wb),
            ))
            .linvel(to_rapier(&initial.velocity.into()))
            .angvel(to_rapier(&omega_w))
            .additional_mass_properties(mass)
            .gyroscopic_forces_enabled(true)
            .can_sleep(false)
            .build();
        let body = world.bodies.insert(body);
        // Colliders only matter to contacts. With no ground there is nothing to touch, and
        // they would cost the broad phase, the narrow phase and seven AABB updates a step —
        // about 40 % of rapier's step for the paper airframe (BENCHMARKS.md). They carry no
        // mass (density 0), so the body's dynamics are the same without them.
        let colliders: &[_] = if params.ground {
            &airframe.collision
        } else {
            &[]
        };
        for shape in colliders {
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
            };
            world.colliders.insert_with_parent(
                builder
                    .position(Pose::from_parts(
                        to_rapier(&shape.p_b),
                        quat_to_rapier(&rot),
                    ))
                    .density(0.0)
                    .friction(0.8),
                body,
                &mut world.bodies,
            );
        }
        let ground = params.ground.then(|| {
            let g = world.bodies.insert(RigidBodyBuilder::fixed().build());
            world.colliders.insert_with_parent(
                ColliderBuilder::cuboid(100.0, 100.0, 0.5)
                    .translation(Vector::new(0.0, 0.0, -0.5))
                    .friction(0.8),
                g,
                &mut world.bodies,
            )
        });
        Plant {
            world,
            body,
            ground,
            t: 0.0,
        }
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The physics timestep, s.
    pub fn dt(&self) -> f64 {
        self.world.integration_parameters.dt
    }

    /// The rapier world itself. Benchmarks time its bare `step()` against the full tick (so our
    /// cost above the engine is visible); anything changed through it bypasses the plant's
    /// checks on inputs and state.
    pub fn world_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }

    /// Reads the body's state.
    pub fn truth(&self) -> TruthState {
        let rb = &self.world.bodies[self.body];
        let q_wb = quat_to_na(rb.rotation());
        TruthState {
            t: self.t,
            p_w: to_na(rb.translation()),
            v_w: to_na(rb.linvel()),
            q_wb,
            omega_b: q_wb.inverse() * to_na(rb.angvel()),
            in_contact: self.in_contact(),
        }
    }

    /// Whether any body collider touches the ground.
    pub fn in_contact(&self) -> bool {
        let Some(ground) = self.ground else {
            return false;
        };
        self.world
            .narrow_phase
            .contact_pairs_with(ground)
            .any(|pair| pair.has_any_active_contact())
    }

    /// Replaces the external wrench: rapier keeps user forces between steps, so they are reset
    /// first. `force_w` acts at the centre of mass (world frame); `torque_b` is about it (body
    /// frame, converted here).
    pub fn set_wrench(
        &mut self,
        force_w: &Vector3<f64>,
        torque_b: &Vector3<f64>,
    ) -> Result<(), PlantError> {
        if force_w.iter().any(|v| !v.is_finite()) {
            return Err(PlantError::NonFiniteInput { what: "force" });
        }
        if torque_b.iter().any(|v| !v.is_finite()) {
            return Err(PlantError::NonFiniteInput { what: "torque" });
        }
        let rb = &mut self.world.bodies[self.body];
        let torque_w = quat_to_na(rb.rotation()) * torque_b;
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(to_rapier(force_w), false);
        rb.add_torque(to_rapier(&torque_w), false);
        Ok(())
    }

    /// Advances the world by one timestep and checks the result.
    pub fn step(&mut self) -> Result<(), PlantError> {
        self.world.step();
        self.t += self.dt();
        if self.world.quarantine().bodies().contains(&self.body) {
            return Err(PlantError::Quarantined);
        }
        let rb = &self.world.bodies[self.body];
        let finite = [rb.translation(), rb.linvel(), rb.angvel()]
            .iter()
            .all(|v| v.is_finite())
            && rb.rotation().is_finite();
        if !finite {
            return Err(PlantError::NonFiniteState);
        }
        Ok(())
    }
}

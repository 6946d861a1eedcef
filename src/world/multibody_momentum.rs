//! Keeping a free-flying articulated vehicle's momentum and centre of mass where Newton puts
//! them.
//!
//! rapier integrates a multibody in reduced coordinates (joint angles, the root's pose) with
//! semi-implicit Euler. Internal forces — joint motors, springs, limits, damping, the efforts
//! between two links — cannot change the system's total momentum, its angular momentum about
//! its centre of mass, or where that centre of mass goes; the continuous equations keep all
//! three. The discrete ones do not: the link velocities are the Jacobians at the new
//! configuration times the generalized velocities of the old, and the joint motor's velocity
//! change is solved without the Coriolis terms, so a driven arm drifts at first order in dt
//! (2.55e-2 relative over 10 s at 1 kHz, and its centre of mass walked 1.40 cm, with the
//! shipped arm; `tests/articulated_physics.rs`).
//!
//! After each step the drift is projected out (a projection method in the sense of Hairer,
//! Lubich & Wanner, *Geometric Numerical Integration*, IV.4): the totals are advanced from the
//! step's start by the external loads the step applied, and the difference from rapier's
//! result is added to the whole vehicle as one rigid motion — a velocity and an angular
//! velocity about the centre of mass, and a translation. Added through the free root's
//! generalized coordinates, it leaves every joint's angle and rate, and so the arm's own
//! motion, as rapier computed them.
//!
//! The external loads are known only when nothing else touches the vehicle: the step is left
//! as rapier made it when any of its colliders has an active contact or any of its bodies has
//! an impulse joint (a rope, a rod), and when its root is not dynamic.

use super::multibody::{Articulated, SystemState};
use crate::plant::convert::{quat_to_na, to_na};
use ::nalgebra::{Matrix3, Vector3};
use rapier3d_f64::prelude::*;

/// The vehicle where a step starts and the loads the step applies.
pub(crate) struct StepStart {
    system: SystemState,
    /// Each body's centre of mass, world, m.
    coms_w: Vec<Vector3<f64>>,
    /// Each body's external force (at its centre of mass) and torque, world, N and N·m.
    loads_w: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// What a projection changed: the rigid motion added to the vehicle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MomentumCorrection {
    /// Velocity added to every body, m/s.
    pub dv_w: Vector3<f64>,
    /// Angular velocity added about the centre of mass, rad/s.
    pub domega_w: Vector3<f64>,
    /// Translation of every body, m.
    pub dx_w: Vector3<f64>,
}

impl Articulated {
    /// The state and loads a step starts from, when the root is dynamic (else no projection).
    pub(crate) fn step_start(&self, physics: &PhysicsWorld) -> Option<StepStart> {
        if !physics.bodies[self.bodies[0]].is_dynamic() {
            return None;
        }
        Some(StepStart {
            system: self.system(physics),
            coms_w: self.body_coms_w(physics),
            loads_w: self
                .bodies
                .iter()
                .map(|h| &physics.bodies[*h])
                .map(|rb| (to_na(rb.user_force()), to_na(rb.user_torque())))
                .collect(),
        })
    }

    /// Whether anything outside the vehicle acted on it in the last step: an active contact of
    /// one of `colliders`, or an impulse joint on one of its bodies.
    pub(crate) fn touched(&self, physics: &PhysicsWorld, colliders: &[ColliderHandle]) -> bool {
        let contact = colliders.iter().any(|c| {
            physics
                .narrow_phase
                .contact_pairs_with(*c)
                .any(|pair| pair.has_any_active_contact())
        });
        contact
            || self
                .bodies
                .iter()
                .any(|h| physics.impulse_joints.attached_joints(*h).next().is_some())
    }

    /// Projects the last step's drift out of the vehicle's momentum, angular momentum about its
    /// centre of mass and centre-of-mass position (module docs). The targets integrate the
    /// step's constant loads as rapier integrates a rigid body over `substeps` substeps of
    /// `dt / substeps`: velocity `+ dt·a`, position `+ dt·v₀ + dt²·a·(n + 1)/(2n)`; the torque
    /// of each body's force about the centre of mass takes the lever arm at mid-step.
    pub(crate) fn restore_momentum(
        &self,
        physics: &mut PhysicsWorld,
        start: &StepStart,
        dt: f64,
        substeps: usize,
    ) -> MomentumCorrection {
        let end = self.system(physics);
        let m = end.mass_kg;
        let coms_w = self.body_coms_w(physics);
        let c_mid = 0.5 * (start.system.com_w + end.com_w);
        let (mut force, mut torque) = (to_na(physics.gravity) * m, Vector3::zeros());
        for ((f, t), (c0, c1)) in start.loads_w.iter().zip(start.coms_w.iter().zip(&coms_w)) {
            force += f;
            torque += t + (0.5 * (c0 + c1) - c_mid).cross(f);
        }
        let n = substeps.max(1) as f64;
        let p_target = start.system.momentum_w + force * dt;
        let l_target = start.system.angular_momentum_w + torque * dt;
        let c_target = start.system.com_w
            + (start.system.momentum_w + force * (dt * (n + 1.0) / (2.0 * n))) * (dt / m);

        let dv_w = (p_target - end.momentum_w) / m;
        let domega_w = self
            .system_inertia_w(physics, &end.com_w)
            .try_inverse()
            .map_or(Vector3::zeros(), |inv| {
                inv * (l_target - end.angular_momentum_w)
            });
        let dx_w = c_target - end.com_w;

        let Some((mb, _)) = physics.multibody_joints.get_mut(self.joints[0]) else {
            return MomentumCorrection::default();
        };
        // The free root's generalized velocity: its centre of mass's velocity (its rapier frame
        // sits there), then its angular velocity, world.
        let root_lever = coms_w[0] - end.com_w;
        let dv_root = dv_w + domega_w.cross(&root_lever);
        let mut gv = mb.generalized_velocity_mut();
        for k in 0..3 {
            gv[k] += dv_root[k];
            gv[k + 3] += domega_w[k];
        }
        let mut disp = vec![0.0; mb.ndofs()];
        disp[..3].copy_from_slice(dx_w.as_slice());
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&physics.bodies, false);
        mb.update_rigid_bodies(&mut physics.bodies, true);
        MomentumCorrection {
            dv_w,
            domega_w,
            dx_w,
        }
    }

    /// Every body's centre of mass, world, m.
    fn body_coms_w(&self, physics: &PhysicsWorld) -> Vec<Vector3<f64>> {
        (0..self.bodies.len())
            .map(|i| self.com_w(physics, i))
            .collect()
    }

    /// The whole vehicle's inertia about `com_w`, world, kg·m².
    fn system_inertia_w(&self, physics: &PhysicsWorld, com_w: &Vector3<f64>) -> Matrix3<f64> {
        self.bodies
            .iter()
            .zip(&self.mass)
            .enumerate()
            .map(|(i, (h, (_, m, i_body)))| {
                let rb = &physics.bodies[*h];
                let r = quat_to_na(rb.rotation()).to_rotation_matrix();
                let d = self.com_w(physics, i) - com_w;
                r.matrix() * i_body * r.matrix().transpose()
                    + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * *m
            })
            .sum()
    }
}

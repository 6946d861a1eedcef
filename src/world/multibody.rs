//! An articulated vehicle in the world: its moving links as rapier multibody links rooted at
//! the vehicle's body (reduced coordinates: the joints hold exactly, with no drift to correct),
//! where its rotors sit on those links, and what the joints are doing.
//!
//! rapier's multibody joints are exact but report no constraint forces; what an actuator
//! applies is known here from the drive it was given (the commanded torque, or the motor law
//! evaluated at the joint's state, capped at its effort).

use crate::airframe::{AirframeModel, Articulation, JointKind};
use crate::plant::convert::{quat_to_na, quat_to_rapier, to_na, to_rapier};
use crate::plant::InitialState;
use ::nalgebra::{Isometry3, Matrix3, Point3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

/// How a joint is driven at an instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointDrive {
    /// No actuator: the URDF's damping and friction, and a spring when its stiffness is > 0.
    Passive {
        /// Spring stiffness, N·m/rad or N/m (0: none).
        stiffness: f64,
        /// Spring rest position, rad or m.
        rest: f64,
    },
    /// rapier's joint motor towards a position: force = k·(target − q) + c·(v_target − v),
    /// capped at `max_effort`.
    Position {
        /// Target position, rad or m.
        target: f64,
        /// Target velocity (the reference's derivative), rad/s or m/s.
        target_velocity: f64,
        /// Stiffness k, N·m/rad or N/m.
        stiffness: f64,
        /// Damping c, N·m·s/rad or N·s/m.
        damping: f64,
        /// Effort cap, N·m or N.
        max_effort: f64,
    },
    /// rapier's joint motor towards a velocity: force = c·(target − v), capped.
    Velocity {
        /// Target velocity, rad/s or m/s.
        target: f64,
        /// Gain c, N·m·s/rad or N·s/m.
        damping: f64,
        /// Effort cap, N·m or N.
        max_effort: f64,
    },
    /// A torque (revolute) or force (prismatic) applied between the two links.
    Effort {
        /// N·m or N.
        effort: f64,
    },
}

/// One joint's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Position, rad or m (0 at the URDF's zero).
    pub position: f64,
    /// Velocity, rad/s or m/s.
    pub velocity: f64,
    /// What the actuator applies (drive law at this state, capped), N·m or N.
    pub effort: f64,
}

/// What one rotor does to the body that carries it, for [`super::World::add_rotor_loads`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorLoad {
    /// Thrust along the rotor's axis, N.
    pub thrust_n: f64,
    /// Torque about the rotor's axis on the body (drag reaction and spin-up), N·m.
    pub axial_torque_nm: f64,
    /// The rotor's angular momentum along its axis `s·Jr·ω`, kg·m²/s (its gyroscopic torque
    /// on the body is `−ω_body × h`).
    pub spin_momentum: f64,
}

/// Where a rotor sits: on which body of the vehicle, and its hub and thrust axis there.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RotorMount {
    /// 0 the root body, `k` the moving link `k − 1`.
    pub body: usize,
    /// Hub in that body's frame, m.
    pub p_body: Vector3<f64>,
    /// Thrust axis (unit) in that body's frame.
    pub axis_body: Vector3<f64>,
}

/// The rapier side of an articulated vehicle.
pub(crate) struct Articulated {
    /// Every body: the root, then the moving links in the airframe's order.
    pub bodies: Vec<RigidBodyHandle>,
    /// The joint of each moving link (rapier names it by its child body).
    pub(super) joints: Vec<MultibodyJointHandle>,
    kinds: Vec<JointKind>,
    drives: Vec<JointDrive>,
    /// Each body's centre of mass, mass and inertia about it, in its own frame.
    pub(super) mass: Vec<(Vector3<f64>, f64, Matrix3<f64>)>,
    /// Per rotor, in the airframe's order.
    pub rotors: Vec<RotorMount>,
    /// The vehicle's body frame in the root's rapier frame (which sits at the root's own
    /// centre of mass, see [`rapier_frame`]).
    pub x_root_b: Isometry3<f64>,
}

/// The frame rapier gives body `i` of an articulated airframe, in the vehicle body frame: a
/// moving link's own URDF frame, and for the root a frame at the root's own centre of mass
/// (base-link axes). rapier's free multibody root integrates its frame's origin with its
/// centre of mass's velocity, which is only right when the two coincide.
pub(crate) fn rapier_frame(a: &Articulation, i: usize) -> Isometry3<f64> {
    match i {
        0 => Isometry3::translation(a.root_com_b.x, a.root_com_b.y, a.root_com_b.z),
        k => a.links[k - 1].x_b_link,
    }
}

/// The velocity, world, of the point `p_w` fixed on a vehicle that starts as one rigid body at
/// `x_w_b` with `initial`'s velocity (of the body origin) and body rates.
pub(crate) fn rigid_velocity(
    x_w_b: &Isometry3<f64>,
    initial: &InitialState,
    p_w: &Vector3<f64>,
) -> Vector3<f64> {
    let omega_w = x_w_b.rotation * Vector3::from(initial.body_rates);
    Vector3::from(initial.velocity) + omega_w.cross(&(p_w - x_w_b.translation.vector))
}

/// The free axis of a joint in rapier's joint frame (its x axis, turned onto the URDF axis).
fn free_axis(kind: JointKind) -> JointAxis {
    match kind {
        JointKind::Prismatic => JointAxis::LinX,
        _ => JointAxis::AngX,
    }
}

fn pose(x: &Isometry3<f64>) -> Pose {
    Pose::from_parts(
        to_rapier(&x.translation.vector),
        quat_to_rapier(&x.rotation),
    )
}

/// rapier's inertia matrix from nalgebra's.
pub(crate) fn inertia_matrix(i: &Matrix3<f64>) -> Matrix {
    Matrix::from_cols_array(&[
        i[(0, 0)],
        i[(1, 0)],
        i[(2, 0)],
        i[(0, 1)],
        i[(1, 1)],
        i[(2, 1)],
        i[(0, 2)],
        i[(1, 2)],
        i[(2, 2)],
    ])
}

/// Adds the moving links of `airframe` below the root body `root` (placed at `x_w_b`), joins
/// them by multibody joints with the URDF's frames, axes, limits, damping and friction, and
/// places the rotors on their bodies. Contacts between a link and its parent are off; all
/// damping rapier would add by default (0.1 on angular degrees of freedom, the free root's
/// included) is replaced by the URDF's, so a free-floating arm conserves momentum.
pub(crate) fn attach(
    physics: &mut PhysicsWorld,
    root: RigidBodyHandle,
    airframe: &AirframeModel,
    x_w_b: &Isometry3<f64>,
    initial: &InitialState,
) -> Articulated {
    let a: &Articulation = &airframe.articulation;
    let mut bodies = vec![root];
    let mut joints = Vec::with_capacity(a.links.len());
    let mut mass = vec![(Vector3::zeros(), a.root_mass_kg, a.root_inertia_b)];
    let omega_w = x_w_b.rotation * Vector3::from(initial.body_rates);
    for link in &a.links {
        let x_w_link = x_w_b * link.x_b_link;
        let com_w = (x_w_link * Point3::from(link.com_link)).coords;
        let rb = RigidBodyBuilder::dynamic()
            .pose(pose(&x_w_link))
            .linvel(to_rapier(&rigid_velocity(x_w_b, initial, &com_w)))
            .angvel(to_rapier(&omega_w))
            .additional_mass_properties(MassProperties::with_inertia_matrix(
                to_rapier(&link.com_link),
                link.mass_kg,
                inertia_matrix(&link.inertia_link),
            ))
            .can_sleep(false)
            .build();
        let child = physics.bodies.insert(rb);
        let j = &link.joint;
        let x_parent_link = rapier_frame(a, link.parent).inverse() * link.x_b_link;
        let align = UnitQuaternion::rotation_between(&Vector3::x(), &j.axis).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
        });
        let frame1 = x_parent_link * Isometry3::from_parts(Default::default(), align);
        let frame2 = Isometry3::from_parts(Default::default(), align);
        let mask = match j.kind {
            JointKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
            _ => JointAxesMask::LOCKED_REVOLUTE_AXES,
        };
        let axis = free_axis(j.kind);
        let mut data = GenericJointBuilder::new(mask)
            .local_frame1(pose(&frame1))
            .local_frame2(pose(&frame2))
            .contacts_enabled(false)
            .motor_model(axis, MotorModel::ForceBased)
            .build();
        if let Some(l) = j.limits {
            data.set_limits(axis, l);
        }
        let handle = physics
            .multibody_joints
            .insert(bodies[link.parent], child, data, true)
            .expect("the airframe's links form a tree below the root");
        bodies.push(child);
        joints.push(handle);
        mass.push((link.com_link, link.mass_kg, link.inertia_link));
    }
    if let Some(first) = joints.first() {
        let (mb, _) = physics
            .multibody_joints
            .get_mut(*first)
            .expect("just inserted");
        mb.damping_mut().fill(0.0);
        mb.frictions_mut().fill(0.0);
        // The free root's generalized velocity is the multibody's state (the links' rapier
        // velocities are written from it): start it with the vehicle's.
        let root_com_w = x_w_b * Point3::from(a.root_com_b);
        let v0 = rigid_velocity(x_w_b, initial, &root_com_w.coords);
        let mut gv = mb.generalized_velocity_mut();
        for k in 0..3 {
            gv[k] = v0[k];
            gv[k + 3] = omega_w[k];
        }
    }
    for (link, h) in a.links.iter().zip(&joints) {
        let (mb, id) = physics.multibody_joints.get_mut(*h).expect("inserted");
        let dof = mb.link(id).expect("its link").assembly_id();
        mb.damping_mut()[dof] = link.joint.damping;
        mb.frictions_mut()[dof] = link.joint.friction;
    }
    let rotors = airframe
        .rotors
        .iter()
        .map(|r| {
            let body = a.body_of(&r.link).unwrap_or(0);
            let x_body_b = rapier_frame(a, body).inverse();
            RotorMount {
                body,
                p_body: (x_body_b * Point3::from(r.p_b)).coords,
                axis_body: x_body_b.rotation * r.axis_b.into_inner(),
            }
        })
        .collect();
    Articulated {
        bodies,
        kinds: a.links.iter().map(|l| l.joint.kind).collect(),
        drives: vec![
            JointDrive::Passive {
                stiffness: 0.0,
                rest: 0.0
            };
            joints.len()
        ],
        joints,
        mass,
        rotors,
        x_root_b: rapier_frame(a, 0).inverse(),
    }
}

/// The whole vehicle's mass, centre of mass and momenta, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SystemState {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Centre of mass of every body, world, m.
    pub com_w: Vector3<f64>,
    /// Velocity of that centre of mass, world, m/s.
    pub v_com_w: Vector3<f64>,
    /// Linear momentum Σ m·v, world, kg·m/s.
    pub momentum_w: Vector3<f64>,
    /// Angular momentum about the system's centre of mass Σ (I·ω + m·r × v), world, kg·m²/s.
    pub angular_momentum_w: Vector3<f64>,
    /// Σ |m·v| over the bodies: the momentum the bodies carry and exchange, against which a
    /// conserved total's drift is measured, kg·m/s.
    pub momentum_scale: f64,
    /// Σ (|I·ω| + |m·r × v|) over the bodies, likewise, kg·m²/s.
    pub angular_momentum_scale: f64,
}

impl Articulated {
    /// Number of moving joints.
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// Joint `j`'s position and velocity, and the effort its drive applies.
    pub fn joint_state(&self, physics: &PhysicsWorld, j: usize) -> JointState {
        let Some((mb, id)) = physics.multibody_joints.get(self.joints[j]) else {
            return JointState::default();
        };
        let link = mb.link(id).expect("its link");
        let axis = free_axis(self.kinds[j]) as usize;
        let position = link.joint().coords()[axis];
        let velocity = mb.joint_velocity(link)[0];
        let effort = match self.drives[j] {
            JointDrive::Passive { .. } => 0.0,
            JointDrive::Effort { effort } => effort,
            JointDrive::Position {
                target,
                target_velocity,
                stiffness,
                damping,
                max_effort,
            } => (stiffness * (target - position) + damping * (target_velocity - velocity))
                .clamp(-max_effort, max_effort),
            JointDrive::Velocity {
                target,
                damping,
                max_effort,
            } => (damping * (target - velocity)).clamp(-max_effort, max_effort),
        };
        JointState {
            position,
            velocity,
            effort,
        }
    }

    /// Sets joint `j`'s drive: motors and springs go into rapier's joint; an effort is applied
    /// between the two links by [`Articulated::apply_efforts`] every step.
    pub fn set_drive(&mut self, physics: &mut PhysicsWorld, j: usize, drive: JointDrive) {
        self.drives[j] = drive;
        let axis = free_axis(self.kinds[j]);
        let Some((mb, id)) = physics.multibody_joints.get_mut(self.joints[j]) else {
            return;
        };
        let joint = &mut mb.link_mut(id).expect("its link").joint;
        let (target, velocity, k, c, cap, spring) = match drive {
            JointDrive::Passive { stiffness, rest } => (0.0, 0.0, 0.0, 0.0, 0.0, (stiffness, rest)),
            JointDrive::Effort { .. } => (0.0, 0.0, 0.0, 0.0, 0.0, (0.0, 0.0)),
            JointDrive::Position {
                target,
                target_velocity,
                stiffness,
                damping,
                max_effort,
            } => (
                target,
                target_velocity,
                stiffness,
                damping,
                max_effort,
                (0.0, 0.0),
            ),
            JointDrive::Velocity {
                target,
                damping,
                max_effort,
            } => (0.0, target, 0.0, damping, max_effort, (0.0, 0.0)),
        };
        joint.data.set_motor(axis, target, velocity, k, c);
        joint.data.set_motor_max_force(axis, cap);
        joint.set_spring(axis as usize, spring.0, spring.1);
    }

    /// Adds every `Effort` drive as equal and opposite torques (forces) on a joint's two
    /// bodies about (along) its current world axis: internal, so momentum is untouched.
    /// `sign` −1 takes them off again after the step.
    pub fn apply_efforts(&self, physics: &mut PhysicsWorld, sign: f64) {
        for (j, drive) in self.drives.iter().enumerate() {
            let JointDrive::Effort { effort } = *drive else {
                continue;
            };
            let Some((mb, id)) = physics.multibody_joints.get(self.joints[j]) else {
                continue;
            };
            let link = mb.link(id).expect("its link");
            let parent = mb.link(link.parent_id().unwrap_or(0)).expect("its parent");
            let frame1 = parent.local_to_world() * link.joint().data.local_frame1;
            let axis_w = frame1.rotation * Vector::X;
            let (child, parent) = (link.rigid_body_handle(), parent.rigid_body_handle());
            let at = physics.bodies[child].center_of_mass();
            let f = axis_w * (sign * effort);
            if self.kinds[j] == JointKind::Prismatic {
                physics.bodies[child].add_force_at_point(f, at, false);
                physics.bodies[parent].add_force_at_point(-f, at, false);
            } else {
                physics.bodies[child].add_torque(f, false);
                physics.bodies[parent].add_torque(-f, false);
            }
        }
    }

    /// Body `i`'s centre of mass, world, from its pose and its own mass properties (rapier's
    /// `center_of_mass()` is computed at the first step: before it, it reads the origin).
    pub(crate) fn com_w(&self, physics: &PhysicsWorld, i: usize) -> Vector3<f64> {
        (self.rapier_pose(physics, i) * Point3::from(self.mass[i].0)).coords
    }

    /// Body `i`'s rapier frame ([`rapier_frame`]), world.
    fn rapier_pose(&self, physics: &PhysicsWorld, i: usize) -> Isometry3<f64> {
        let rb = &physics.bodies[self.bodies[i]];
        Isometry3::from_parts(to_na(rb.translation()).into(), quat_to_na(rb.rotation()))
    }

    /// The frame of body `i`, world: the vehicle's body frame for the root (0), a moving
    /// link's URDF frame for link `i − 1`.
    pub fn body_pose(&self, physics: &PhysicsWorld, i: usize) -> Isometry3<f64> {
        match i {
            0 => self.rapier_pose(physics, 0) * self.x_root_b,
            _ => self.rapier_pose(physics, i),
        }
    }

    /// Rotor `r`'s hub and thrust axis, world, from its body's pose now.
    pub fn rotor_w(&self, physics: &PhysicsWorld, r: usize) -> (Vector3<f64>, Vector3<f64>) {
        let m = &self.rotors[r];
        let x = self.rapier_pose(physics, m.body);
        (
            (x * Point3::from(m.p_body)).coords,
            x.rotation * m.axis_body,
        )
    }

    /// Body `i`'s centre-of-mass velocity and angular velocity, world, from the multibody's
    /// generalized velocities and its Jacobians at the present configuration. rapier writes
    /// the links' rigid-body velocities before its last substep's position update, so
    /// `RigidBody::linvel` lags by one substep (for a falling arm, g·dt/4).
    pub fn body_velocity(&self, physics: &PhysicsWorld, i: usize) -> (Vector3<f64>, Vector3<f64>) {
        let set = &physics.multibody_joints;
        let Some(link) = set.rigid_body_link(self.bodies[i]) else {
            let rb = &physics.bodies[self.bodies[i]];
            return (to_na(rb.linvel()), to_na(rb.angvel()));
        };
        let mb = set
            .get_multibody(link.multibody)
            .expect("the vehicle's multibody");
        if mb.body_jacobian(link.id).ncols() != mb.ndofs() {
            // Not stepped yet: no Jacobians, and the bodies' velocities are the initial ones.
            let rb = &physics.bodies[self.bodies[i]];
            return (to_na(rb.linvel()), to_na(rb.angvel()));
        }
        let twist = mb.body_jacobian(link.id) * mb.generalized_velocity();
        (
            Vector3::new(twist[0], twist[1], twist[2]),
            Vector3::new(twist[3], twist[4], twist[5]),
        )
    }

    /// Mass, centre of mass and momenta of all the vehicle's bodies.
    pub fn system(&self, physics: &PhysicsWorld) -> SystemState {
        let mut m_total = 0.0;
        let (mut mc, mut p) = (Vector3::zeros(), Vector3::zeros());
        let velocities: Vec<_> = (0..self.bodies.len())
            .map(|i| self.body_velocity(physics, i))
            .collect();
        for (i, ((_, m, _), (v, _))) in self.mass.iter().zip(&velocities).enumerate() {
            m_total += m;
            mc += self.com_w(physics, i) * *m;
            p += v * *m;
        }
        let com_w = mc / m_total;
        let v_com_w = p / m_total;
        let mut l = Vector3::zeros();
        let (mut p_scale, mut l_scale) = (0.0, 0.0);
        for (i, ((h, (_, m, i_body)), (v, omega))) in self
            .bodies
            .iter()
            .zip(&self.mass)
            .zip(&velocities)
            .enumerate()
        {
            let rb = &physics.bodies[*h];
            let r = quat_to_na(rb.rotation()).to_rotation_matrix();
            let i_w = r.matrix() * i_body * r.matrix().transpose();
            let rel = self.com_w(physics, i) - com_w;
            let (spin, orbit) = (i_w * omega, rel.cross(&(v * *m)));
            l += spin + orbit;
            p_scale += m * v.norm();
            l_scale += spin.norm() + orbit.norm();
        }
        SystemState {
            mass_kg: m_total,
            com_w,
            v_com_w,
            momentum_w: p,
            angular_momentum_w: l,
            momentum_scale: p_scale,
            angular_momentum_scale: l_scale,
        }
    }
}

//! rapier's constraint passes, dropped from a world that has nothing to constrain.
//!
//! Each of rapier's substeps integrates the bodies and then runs passes that act only on
//! constraints: warm-starting the last step's impulses, the projected Gauss–Seidel iterations,
//! the position-stabilisation iterations. After the step, its continuous collision detection
//! sweeps fast bodies against the colliders. In a world without a single collider or joint —
//! the paper's flights, the benchmarks, the campaigns — every one of these passes runs over
//! nothing, and still costs its stage set-up and synchronisation: ≈ 2.7 k of rapier's ≈ 20 k
//! instructions a step (BENCHMARKS.md, "2026-12-25: constraint passes").
//!
//! Dropping them changes no bit of the motion (`a_world_without_constraints_moves_the_same_
//! without_its_constraint_passes` below); the substeps themselves (`world.solver_iterations`)
//! stay, because they are the integration. A world with anything to touch or hold keeps
//! rapier's defaults: contacts and joints need every pass.

use rapier3d_f64::prelude::{IntegrationParameters, PhysicsWorld};

/// True when no collider and no joint exists: no contact can arise and nothing is held.
pub(super) fn has_nothing_to_constrain(physics: &PhysicsWorld) -> bool {
    physics.colliders.is_empty()
        && physics.impulse_joints.is_empty()
        && physics.multibody_joints.iter().next().is_none()
}

/// Turns off the passes that only act on constraints and contacts.
pub(super) fn drop_constraint_passes(params: &mut IntegrationParameters) {
    params.warmstart_coefficient = 0.0;
    params.num_internal_pgs_iterations = 0;
    params.num_internal_stabilization_iterations = 0;
    params.max_ccd_substeps = 0;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::airframe::tests::paper_airframe;
    use crate::plant::InitialState;
    use crate::world::{BodySpec, ShapeSpec, World, WorldLayout, WorldParams};
    use ::nalgebra::Vector3;

    const PARAMS: WorldParams = WorldParams {
        dt: 1e-3,
        gravity: 9.81,
        ground: false,
    };

    /// The paper's vehicle, tumbling (rates on all three axes, so the gyroscopic term works),
    /// and a free box beside it: a world with two bodies and nothing between them.
    fn tumbling_world(layout: &WorldLayout) -> World {
        let airframe = paper_airframe();
        let initial = InitialState {
            position: [0.0, 0.0, 5.0],
            velocity: [0.3, -0.2, 1.0],
            attitude: [0.1, -0.2, 0.3],
            body_rates: [2.0, -3.0, 5.0],
        };
        World::new(&PARAMS, &[(&airframe, &initial)], layout)
    }

    fn free_box() -> WorldLayout {
        WorldLayout {
            bodies: vec![BodySpec {
                name: "box".into(),
                shape: ShapeSpec::Box {
                    size_m: [0.2, 0.1, 0.04],
                },
                mass_kg: 0.3,
                inertia_kgm2: None,
                position: [1.0, 0.0, 5.0],
                velocity: [0.0, 0.5, 0.0],
                attitude: [0.0, 0.4, 0.0],
                friction: 0.8,
                restitution: 0.0,
            }],
            ..Default::default()
        }
    }

    /// Flies `world` for 2 s under a varying wrench and returns every step's poses and
    /// velocities, bit for bit.
    fn trajectory(mut world: World) -> Vec<[u64; 26]> {
        (0..2000)
            .map(|k| {
                let t = k as f64 * 1e-3;
                let force_w = Vector3::new(0.2 * t.sin(), -0.1, 4.0 + t.cos());
                let torque_b = Vector3::new(0.01, -0.02 * t, 0.005 * (3.0 * t).cos());
                world.set_vehicle_wrench(0, &force_w, &torque_b).unwrap();
                world.step().unwrap();
                let v = world.vehicle_truth(0);
                let b = world.body_state(0);
                let mut bits = [0u64; 26];
                let values = v.p_w.iter().chain(v.v_w.iter());
                let values = values.chain(v.q_wb.coords.iter()).chain(v.omega_b.iter());
                let values = values.chain(b.p_w.iter()).chain(b.v_w.iter());
                let values = values.chain(b.q_wb.coords.iter()).chain(b.omega_w.iter());
                for (slot, x) in bits.iter_mut().zip(values) {
                    *slot = x.to_bits();
                }
                bits
            })
            .collect()
    }

    #[test]
    fn a_world_without_constraints_moves_the_same_without_its_constraint_passes() {
        let lean = tumbling_world(&free_box());
        let p = &lean.physics().integration_parameters;
        assert_eq!(
            (p.num_internal_pgs_iterations, p.max_ccd_substeps),
            (0, 0),
            "the passes are dropped"
        );
        let mut full = tumbling_world(&free_box());
        full.physics_mut().integration_parameters = IntegrationParameters {
            dt: PARAMS.dt,
            num_solver_iterations: 4,
            ..Default::default()
        };
        let (lean, full) = (trajectory(lean), trajectory(full));
        let moved = f64::from_bits(lean[1999][2]) - f64::from_bits(lean[0][2]);
        assert!(moved.abs() > 0.1, "the vehicle moved {moved} m in z");
        let first_difference = lean.iter().zip(&full).position(|(a, b)| a != b);
        assert_eq!(
            first_difference, None,
            "every step's state is bitwise the same"
        );
    }

    #[test]
    fn a_world_with_anything_to_touch_or_hold_keeps_every_pass() {
        let defaults = IntegrationParameters::default();
        let grounded = World::new(
            &WorldParams {
                ground: true,
                ..PARAMS
            },
            &[],
            &WorldLayout::default(),
        );
        let roped = tumbling_world(&WorldLayout {
            attachments: vec![crate::world::AttachmentLayout {
                name: "rope".into(),
                link: crate::world::Link::Rope { length_m: 1.0 },
                from: crate::world::Anchor::Vehicle(0),
                p_from_b: Vector3::zeros(),
                to: 0,
                p_to_b: Vector3::zeros(),
                in_nominal_model: false,
            }],
            ..free_box()
        });
        for world in [&grounded, &roped] {
            let p = &world.physics().integration_parameters;
            assert_eq!(p.warmstart_coefficient, defaults.warmstart_coefficient);
            assert_eq!(p.num_internal_pgs_iterations, 1);
            assert_eq!(p.num_internal_stabilization_iterations, 1);
            assert_eq!(p.max_ccd_substeps, defaults.max_ccd_substeps);
        }
        assert!(has_nothing_to_constrain(
            tumbling_world(&free_box()).physics()
        ));
    }
}

//! Articulated airframes (URDF joints as rapier multibody links) checked against physics: a
//! free-floating arm driven by its joint motors conserves momentum and keeps its centre of
//! mass; with gravity the centre of mass falls at g; a passive link swings with the compound
//! pendulum's period; a limit holds when hit; a tilted rotor's thrust and torque follow the
//! geometry. Each test prints its numbers.

mod common;

use nalgebra::{Rotation3, Vector3};
use quadlab::airframe::{parse_airframe, AirframeModel};
use quadlab::plant::InitialState;
use quadlab::world::{JointDrive, RotorLoad, World, WorldLayout, WorldParams};
use rapier3d_f64::prelude::RigidBodyType;
use std::f64::consts::TAU;

const DT: f64 = 1e-3;
const G: f64 = 9.81;

/// The shipped arm vehicle.
fn arm_airframe() -> AirframeModel {
    let path = common::root().join("models/quadrotor_arm.urdf");
    quadlab::airframe::load_airframe(&path, None)
        .expect("the arm vehicle loads")
        .model
}

/// The paper airframe with `extra` links and joints inserted (before its `<quadlab>`), and
/// `rewrite` applied to its text.
fn paper_with(extra: &str, rewrite: &dyn Fn(String) -> String) -> AirframeModel {
    let text = rewrite(common::paper_urdf_text()).replace(
        "  <!-- quadlab extension",
        &format!("{extra}\n  <!-- quadlab extension"),
    );
    parse_airframe(&text, &common::paper_model_path(), None)
        .expect("the variant loads")
        .model
}

fn world(airframe: &AirframeModel, gravity: f64) -> World {
    World::new(
        &WorldParams {
            dt: DT,
            gravity,
            ground: false,
        },
        &[(airframe, &InitialState::default())],
        &WorldLayout::default(),
    )
}

/// Position drive with the URDF's effort as its cap.
fn position(target: f64, target_velocity: f64, max_effort: f64) -> JointDrive {
    JointDrive::Position {
        target,
        target_velocity,
        stiffness: 2.0,
        damping: 0.1,
        max_effort,
    }
}

#[test]
fn the_arm_loads_as_a_root_and_two_links_whose_masses_add_up() {
    let a = arm_airframe();
    let art = &a.articulation;
    let names: Vec<&str> = art.links.iter().map(|l| l.joint.name.as_str()).collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    assert_eq!(art.links[1].parent, 1, "the elbow hangs from the upper arm");
    assert!(art.links[1].members.contains(&"gripper".to_string()));
    let total = art.root_mass_kg + art.links.iter().map(|l| l.mass_kg).sum::<f64>();
    println!(
        "root {:.4} kg, links {:?} kg, whole {:.4} kg",
        art.root_mass_kg,
        art.links.iter().map(|l| l.mass_kg).collect::<Vec<_>>(),
        a.mass_kg
    );
    assert!((total - a.mass_kg).abs() < 1e-12);
    assert!((a.mass_kg - 0.636).abs() < 1e-12);
    // The forearm group carries the gripper: its centre of mass lies below the forearm's.
    let fore = &art.links[1];
    let expected_z = (0.04 * -0.06 + 0.05 * -0.12) / 0.09;
    assert!((fore.com_link.z - expected_z).abs() < 1e-12);
    // The world's system centre of mass at t = 0 is the merged one: the body-frame origin.
    let w = world(&a, 0.0);
    let s = w.vehicle_system(0);
    println!("system CoM at t = 0: {:?}", s.com_w);
    assert!(s.com_w.norm() < 1e-12);
    assert!((s.mass_kg - a.mass_kg).abs() < 1e-12);
}

/// The issue's bounds, met by the world's momentum projection (`world/multibody_momentum.rs`):
/// rapier's reduced-coordinate integration alone drifts 2.55e-2 relative in linear and 4.19e-4
/// in angular momentum and walks the centre of mass 1.40 cm over these 10 s at 1 kHz
/// (`the_driven_arms_drift_enters_through_rapiers_joint_motor` measures it with the projection
/// off). The projection adds one rigid motion of the whole vehicle, so the joints' own motion
/// (the amplitudes printed) is rapier's.
#[test]
fn a_free_floating_arm_driven_by_its_motors_conserves_momentum_and_its_centre_of_mass() {
    let a = arm_airframe();
    let mut w = world(&a, 0.0);
    let s0 = w.vehicle_system(0);
    let (mut dp, mut dl, mut dc) = (0.0f64, 0.0f64, 0.0f64);
    let (mut p_scale, mut l_scale) = (0.0f64, 0.0f64);
    let mut max_q = [0.0f64; 2];
    for k in 0..(10.0 / DT) as usize {
        let t = k as f64 * DT;
        // Back and forth: shoulder ±0.8 rad at 0.5 Hz, elbow ±1.2 rad at 0.7 Hz.
        let (w1, w2) = (TAU * 0.5, TAU * 0.7);
        let shoulder = position(-0.8 * (w1 * t).sin(), -0.8 * w1 * (w1 * t).cos(), 1.5);
        let elbow = position(1.2 * (w2 * t).sin(), 1.2 * w2 * (w2 * t).cos(), 0.8);
        w.set_joint_drive(0, 0, shoulder);
        w.set_joint_drive(0, 1, elbow);
        w.step().expect("steps");
        let s = w.vehicle_system(0);
        dp = dp.max((s.momentum_w - s0.momentum_w).norm());
        dl = dl.max((s.angular_momentum_w - s0.angular_momentum_w).norm());
        dc = dc.max((s.com_w - s0.com_w).norm());
        p_scale = p_scale.max(s.momentum_scale);
        l_scale = l_scale.max(s.angular_momentum_scale);
        for (j, m) in max_q.iter_mut().enumerate() {
            *m = m.max(w.joint_state(0, j).position.abs());
        }
    }
    let (rel_p, rel_l) = (dp / p_scale, dl / l_scale);
    println!(
        "10 s driven: joint amplitudes {max_q:.3?} rad; momentum the bodies exchange ≤ \
         {p_scale:.3e} kg·m/s, {l_scale:.3e} kg·m²/s; drift |ΔP| = {dp:.3e} (rel {rel_p:.2e}), \
         |ΔL_com| = {dl:.3e} (rel {rel_l:.2e}); centre of mass moved {dc:.3e} m"
    );
    assert!(max_q[0] > 0.5 && max_q[1] > 0.8, "the arm really moved");
    assert!(
        rel_p <= 1e-6,
        "linear momentum drifted {rel_p:.3e} relative"
    );
    assert!(
        rel_l <= 1e-6,
        "angular momentum drifted {rel_l:.3e} relative"
    );
    assert!(dc <= 1e-6, "centre of mass moved {dc:.3e} m");
}

/// The issue's bound. rapier's integration alone gives 5.9e-5 relative through its joint motor
/// (4.7e-6 with the same law as an effort drive); the momentum projection brings it to
/// round-off (a still arm falls at g exactly either way, see `a_still_arm_falls_at_g`).
#[test]
fn with_gravity_the_centre_of_mass_of_a_moving_arm_falls_at_g() {
    let a = arm_airframe();
    let mut w = world(&a, G);
    let steps = 2000;
    for k in 0..steps {
        let t = k as f64 * DT;
        w.set_joint_drive(
            0,
            0,
            position(-0.6 * (TAU * t).sin(), -0.6 * TAU * (TAU * t).cos(), 1.5),
        );
        w.step().expect("steps");
    }
    let t = steps as f64 * DT;
    let s = w.vehicle_system(0);
    let a_measured = -s.v_com_w.z / t;
    let z_expected = -0.5 * G * t * t;
    let rel_v = (a_measured - G).abs() / G;
    let rel_z = (s.com_w.z - z_expected).abs() / z_expected.abs();
    println!(
        "after {t} s: v_com = {:?} m/s (→ a = {a_measured:.9} m/s², rel {rel_v:.2e}); z_com = \
         {:.9} m vs −½gt² = {z_expected:.9} (rel {rel_z:.2e}); horizontal drift {:.3e} m",
        s.v_com_w,
        s.com_w.z,
        s.com_w.xy().norm()
    );
    assert!(rel_v <= 1e-6, "CoM acceleration off by {rel_v:.3e}");
    assert!(s.v_com_w.xy().norm() <= 1e-6 * G * t);
    // Symplectic Euler puts the position half a step ahead of −½gt²: that is the integrator,
    // not the joints; the velocity above is exact.
    assert!((s.com_w.z - z_expected).abs() <= 0.5 * G * t * DT * 1.01);
}

/// A 0.2 kg link hanging from a fixed base, its centre of mass `d` below the pivot.
fn pendulum_airframe(limits: &str) -> AirframeModel {
    let kind = if limits.is_empty() {
        "continuous"
    } else {
        "revolute"
    };
    paper_with(
        &format!(
            r#"  <link name="bob">
    <inertial><origin xyz="0 0 -0.3"/><mass value="0.2"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="pivot" type="{kind}">
    <parent link="base_link"/><child link="bob"/>
    <origin xyz="0 0 -0.05"/><axis xyz="0 1 0"/>{limits}
  </joint>"#
        ),
        &|s| s,
    )
}

fn fix_root(w: &mut World) {
    w.vehicle_body_mut(0)
        .set_body_type(RigidBodyType::Fixed, true);
}

#[test]
fn a_passive_link_below_a_fixed_base_swings_with_the_compound_pendulum_period() {
    let a = pendulum_airframe("");
    let mut w = world(&a, G);
    fix_root(&mut w);
    let (m, d, i_com) = (0.2, 0.3, 1e-3);
    let i_pivot = i_com + m * d * d;
    let expected = TAU * (i_pivot / (m * G * d)).sqrt();
    // Start it swinging with 0.05 rad of amplitude: a spring pulls it aside, then lets go.
    let theta0 = 0.05;
    w.set_joint_drive(0, 0, position(theta0, 0.0, 10.0));
    for _ in 0..3000 {
        w.step().expect("steps");
    }
    w.set_joint_drive(
        0,
        0,
        JointDrive::Passive {
            stiffness: 0.0,
            rest: 0.0,
        },
    );
    let mut q = Vec::new();
    for _ in 0..20_000 {
        w.step().expect("steps");
        q.push(w.joint_state(0, 0).position);
    }
    let amp = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let crossings: Vec<f64> = q
        .windows(2)
        .enumerate()
        .filter(|(_, x)| x[0] < 0.0 && x[1] >= 0.0)
        .map(|(k, x)| (k as f64 + x[0] / (x[0] - x[1])) * DT)
        .collect();
    let n = crossings.len() - 1;
    let period = (crossings[n] - crossings[0]) / n as f64;
    // Finite amplitude lengthens the period by θ0²/16 (to second order).
    let expected_amp = expected * (1.0 + amp * amp / 16.0);
    let rel = (period - expected_amp).abs() / expected_amp;
    println!(
        "amplitude {amp:.4} rad, {n} periods: T = {period:.6} s vs 2π√(I/(mgd)) = {expected:.6} s \
         (×(1 + θ0²/16) = {expected_amp:.6}); rel {rel:.2e}"
    );
    assert!(rel <= 5e-3, "period off by {:.3} %", 100.0 * rel);
}

#[test]
fn a_limit_hit_at_two_radians_per_second_holds_within_a_milliradian() {
    let a = pendulum_airframe(
        r#"
    <limit lower="-0.5" upper="0.5" effort="5" velocity="2"/>"#,
    );
    let mut w = world(&a, 0.0);
    fix_root(&mut w);
    let upper = 0.5;
    w.set_joint_drive(
        0,
        0,
        JointDrive::Velocity {
            target: 2.0,
            damping: 5.0,
            max_effort: 5.0,
        },
    );
    let (mut hit_speed, mut worst) = (0.0, f64::NEG_INFINITY);
    let mut before = w.joint_state(0, 0);
    for _ in 0..2000 {
        w.step().expect("steps");
        let s = w.joint_state(0, 0);
        if before.position < upper - 0.01 && s.position >= upper - 0.01 {
            hit_speed = s.velocity;
        }
        worst = worst.max(s.position - upper);
        before = s;
    }
    println!(
        "limit {upper} rad hit at {hit_speed:.4} rad/s (motor still pushing 2 rad/s, cap 5 N·m): \
         deepest past the limit {:.3e} rad, final {:.6} rad",
        worst, before.position
    );
    assert!((hit_speed - 2.0).abs() < 0.05, "hit at {hit_speed}");
    assert!(worst <= 1e-3, "limit overshot by {worst:.3e} rad");
}

#[test]
fn a_tilted_rotor_pushes_and_turns_as_its_link_geometry_predicts() {
    // Rotor 1 hangs on a tilt link at (−0.25, 0, 0) turning about body x; its hub 2 cm above.
    // (The link and its joint are a fixture shared with the rerun scene's unit test.)
    let tilt = include_str!("airframes/tilt_rotor_1.xml");
    let a = paper_with(tilt, &|s| {
        s.replace(
            r#"<parent link="base_link"/><child link="rotor_1"/>
    <origin xyz="-0.25 0 0" rpy="0 0 0"/>"#,
            r#"<parent link="tilt_1"/><child link="rotor_1"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>"#,
        )
    });
    assert_eq!(a.articulation.links.len(), 1, "only the tilt joint moves");
    let mut w = world(&a, 0.0);
    fix_root(&mut w);
    let alpha = 0.4;
    w.set_joint_drive(0, 0, position(alpha, 0.0, 1.0));
    for _ in 0..3000 {
        w.step().expect("steps");
    }
    let q = w.joint_state(0, 0).position;
    // The loads: 3 N of thrust and 0.01 N·m about the axis on rotor 1, nothing on the others.
    let loads = [
        RotorLoad {
            thrust_n: 3.0,
            axial_torque_nm: 0.01,
            spin_momentum: 0.0,
        },
        RotorLoad::default(),
        RotorLoad::default(),
        RotorLoad::default(),
    ];
    w.set_vehicle_wrench(0, &Vector3::zeros(), &Vector3::zeros())
        .expect("finite");
    w.add_rotor_loads(0, &loads).expect("finite");
    // Geometry: the hub is 2 cm along the tilted link's z from the pivot; thrust along it.
    let com = a.com_base;
    let r = Rotation3::from_axis_angle(&Vector3::x_axis(), q);
    let pivot = Vector3::new(-0.25, 0.0, 0.0) - com;
    let axis = r * Vector3::z();
    let hub = pivot + r * Vector3::new(0.0, 0.0, 0.02);
    let force = axis * 3.0;
    let torque = hub.cross(&force) + axis * 0.01;
    let (hub_w, axis_w) = w.rotor_pose_w(0, 0);
    let (f_w, t_w) = w.vehicle_applied_wrench(0, &Vector3::zeros());
    let e = [
        (hub_w - hub).norm(),
        (axis_w - axis).norm(),
        (f_w - force).norm(),
        (t_w - torque).norm(),
    ];
    println!(
        "tilt q = {q:.9} rad (asked {alpha}); thrust {f_w:?} N vs {force:?}; torque about the \
         body origin {t_w:?} vs {torque:?}; errors hub/axis/force/torque {e:?}"
    );
    assert!((q - alpha).abs() < 1e-3, "the tilt link reached its angle");
    assert!(e.iter().all(|e| *e <= 1e-9), "{e:?}");
    // A rotor on the root is where it always was.
    let (hub2, axis2) = w.rotor_pose_w(0, 1);
    assert!((hub2 - a.rotors[1].p_b).norm() < 1e-12 && (axis2 - Vector3::z()).norm() < 1e-12);
}

/// Linear-momentum drift, relative to the momentum the bodies exchange, of the arm driven by
/// equal and opposite joint torques (no gravity) for 2 s at step `dt`, as rapier integrates
/// it (the world's momentum projection off).
fn relative_drift(dt: f64) -> (f64, f64) {
    let a = arm_airframe();
    let mut w = World::new(
        &WorldParams {
            dt,
            gravity: 0.0,
            ground: false,
        },
        &[(&a, &InitialState::default())],
        &WorldLayout::default(),
    );
    w.set_momentum_projection(false);
    let s0 = w.vehicle_system(0);
    let (mut dp, mut dl, mut p_scale, mut l_scale) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..(2.0 / dt).round() as usize {
        let t = k as f64 * dt;
        let w1 = TAU * 0.5;
        let shoulder = 0.05 * (w1 * t).sin();
        w.set_joint_drive(0, 0, JointDrive::Effort { effort: shoulder });
        let elbow = -0.03 * (w1 * t).cos();
        w.set_joint_drive(0, 1, JointDrive::Effort { effort: elbow });
        w.step().expect("steps");
        let s = w.vehicle_system(0);
        dp = dp.max((s.momentum_w - s0.momentum_w).norm());
        dl = dl.max((s.angular_momentum_w - s0.angular_momentum_w).norm());
        p_scale = p_scale.max(s.momentum_scale);
        l_scale = l_scale.max(s.angular_momentum_scale);
    }
    (dp / p_scale, dl / l_scale)
}

/// One free-floating 5 s of the arm driven back and forth (the targets of the momentum test
/// above), integrated by rapier alone (the projection off), by rapier's joint motors or by the
/// same PD law as equal and opposite torques:
/// relative linear momentum drift, centre-of-mass walk from rapier's positions alone, and the
/// worst gap between our momentum and the finite difference of rapier's link positions.
fn drive_free_arm(motor: bool) -> (f64, f64, f64) {
    let a = arm_airframe();
    let mut w = world(&a, 0.0);
    w.set_momentum_projection(false);
    let s0 = w.vehicle_system(0);
    let (mut dp, mut p_scale, mut gap) = (0.0f64, 0.0f64, 0.0f64);
    let mut c_prev = s0.com_w;
    for k in 0..(5.0 / DT) as usize {
        let t = k as f64 * DT;
        let (w1, w2) = (TAU * 0.5, TAU * 0.7);
        let targets = [
            (-0.8 * (w1 * t).sin(), -0.8 * w1 * (w1 * t).cos(), 1.5),
            (1.2 * (w2 * t).sin(), 1.2 * w2 * (w2 * t).cos(), 0.8),
        ];
        for (j, (q, v, cap)) in targets.into_iter().enumerate() {
            let drive = if motor {
                position(q, v, cap)
            } else {
                let s = w.joint_state(0, j);
                let effort = 2.0 * (q - s.position) + 0.1 * (v - s.velocity);
                JointDrive::Effort {
                    effort: effort.clamp(-cap, cap),
                }
            };
            w.set_joint_drive(0, j, drive);
        }
        w.step().expect("steps");
        let s = w.vehicle_system(0);
        dp = dp.max((s.momentum_w - s0.momentum_w).norm());
        p_scale = p_scale.max(s.momentum_scale);
        gap = gap.max(((s.com_w - c_prev) * s.mass_kg / DT - s.momentum_w).norm());
        c_prev = s.com_w;
    }
    let dc = (w.vehicle_system(0).com_w - s0.com_w).norm();
    // rapier's own masses (set at its first step) are ours.
    let rapier_mass: f64 = w
        .physics()
        .bodies
        .iter()
        .filter(|(_, b)| b.is_dynamic())
        .map(|(_, b)| b.mass())
        .sum();
    assert!((rapier_mass - a.mass_kg).abs() < 1e-12, "{rapier_mass}");
    (dp / p_scale, dc, gap)
}

/// What the momentum projection corrects, and where it comes from: rapier's joint motor, not
/// our measurement.
#[test]
fn the_driven_arms_drift_enters_through_rapiers_joint_motor() {
    let (p_motor, c_motor, gap_motor) = drive_free_arm(true);
    let (p_effort, c_effort, gap_effort) = drive_free_arm(false);
    println!(
        "5 s free-floating, driven: rapier motors drift {p_motor:.3e} relative, CoM walk \
         {c_motor:.3e} m; the same PD law as torques {p_effort:.3e}, {c_effort:.3e} m \
         ({:.0}× and {:.0}× less); our momentum vs rapier's positions ≤ {gap_motor:.2e} and \
         {gap_effort:.2e} kg·m/s",
        p_motor / p_effort,
        c_motor / c_effort
    );
    // Our bookkeeping follows rapier's own positions to first order in dt (a momentum read
    // at the wrong point or instant would be off by the order of the momentum, 7e-2).
    assert!(gap_motor < 1e-4 && gap_effort < 1e-4);
    assert!(p_motor > 10.0 * p_effort && c_motor > 10.0 * c_effort);
}

/// rapier's multibody alone (the projection off): the drift is the integrator's, shrinking with
/// the step (a modelling error would not). This is what the projection takes out.
#[test]
fn the_momentum_drift_of_a_driven_arm_is_first_order_in_dt() {
    let coarse = relative_drift(1e-3);
    let fine = relative_drift(1e-4);
    let ratio = (coarse.0 / fine.0, coarse.1 / fine.1);
    println!(
        "relative drift over 2 s, linear / angular: dt 1e-3 ({:.3e}, {:.3e}), dt 1e-4 ({:.3e}, {:.3e}); \
         ratio {ratio:.2?}",
        coarse.0, coarse.1, fine.0, fine.1
    );
    assert!(
        ratio.0 > 5.0,
        "linear drift does not shrink with dt: {ratio:?}"
    );
    assert!(
        ratio.1 > 3.0,
        "angular drift does not shrink with dt: {ratio:?}"
    );
}

#[test]
fn a_still_arm_falls_at_g() {
    let a = arm_airframe();
    let mut w = world(&a, G);
    let steps = 2000;
    for _ in 0..steps {
        w.step().expect("steps");
    }
    let t = steps as f64 * DT;
    let s = w.vehicle_system(0);
    let rel = (-s.v_com_w.z / t - G).abs() / G;
    println!(
        "arm at rest, {t} s of free fall: v_com = {:?} m/s, acceleration rel error {rel:.2e}",
        s.v_com_w
    );
    assert!(rel <= 1e-6);
    assert!(s.v_com_w.xy().norm() <= 1e-6 * G * t);
}

/// The projection's targets are rapier's own integration of a rigid motion (velocity + dt·a,
/// position + dt·v₀ + dt²·a·(n + 1)/(2n) over n substeps): where rapier has no drift to take
/// out — an arm at rest in free fall moves as one rigid body — it changes nothing.
#[test]
fn the_momentum_projection_leaves_a_rigidly_falling_arm_alone() {
    let a = arm_airframe();
    let mut w = world(&a, G);
    let (mut dv, mut dw, mut dx) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..2000 {
        w.step().expect("steps");
        let c = w
            .momentum_correction(0)
            .expect("a free vehicle is projected");
        dv = dv.max(c.dv_w.norm());
        dw = dw.max(c.domega_w.norm());
        dx = dx.max(c.dx_w.norm());
    }
    println!("2 s of free fall at rest: corrections ≤ {dv:.2e} m/s, {dw:.2e} rad/s, {dx:.2e} m");
    // 2 s of fall reach 19.6 m/s and 19.6 m: these are the rounding of those numbers.
    assert!(
        dv < 1e-11 && dw < 1e-11 && dx < 1e-11,
        "{dv:e} {dw:e} {dx:e}"
    );
}

/// Started away from the origin, moving and turning (no gravity, nothing driven): the arm's
/// centre of mass coasts in a straight line at its initial velocity from its initial place,
/// and its momenta keep their initial values, from the first step on (rapier computes its
/// bodies' world centres of mass only at the first step, so nothing may read them before).
#[test]
fn a_launched_arm_coasts_from_where_it_starts() {
    let a = arm_airframe();
    let start = InitialState {
        position: [1.0, -2.0, 3.0],
        velocity: [0.5, -0.2, 0.1],
        attitude: [0.1, -0.2, 0.3],
        body_rates: [0.3, 0.1, -0.2],
    };
    let mut w = World::new(
        &WorldParams {
            dt: DT,
            gravity: 0.0,
            ground: false,
        },
        &[(&a, &start)],
        &WorldLayout::default(),
    );
    let v0 = Vector3::from(start.velocity);
    let p0 = v0 * a.mass_kg;
    let c0 = Vector3::from(start.position);
    let s0 = w.vehicle_system(0);
    assert!((s0.com_w - c0).norm() < 1e-12, "{:?}", s0.com_w);
    let (mut worst_c, mut worst_p) = (0.0f64, 0.0f64);
    let mut l_first = None;
    let mut worst_l = 0.0f64;
    for k in 1..=2000 {
        w.step().expect("steps");
        let s = w.vehicle_system(0);
        worst_c = worst_c.max((s.com_w - (c0 + v0 * (k as f64 * DT))).norm());
        worst_p = worst_p.max((s.momentum_w - p0).norm());
        let l1 = *l_first.get_or_insert(s.angular_momentum_w);
        worst_l = worst_l.max((s.angular_momentum_w - l1).norm());
    }
    println!(
        "2 s coasting: CoM off the line by ≤ {worst_c:.2e} m, |ΔP| ≤ {worst_p:.2e} kg·m/s, \
         |ΔL| ≤ {worst_l:.2e} kg·m²/s (L = {:.3e})",
        l_first.unwrap().norm()
    );
    assert!(worst_c < 1e-9 && worst_p < 1e-12 && worst_l < 1e-12);
}

/// The arm driven back and forth as in the momentum test, in free space.
fn drive_arm(w: &mut World, t: f64) {
    let (w1, w2) = (TAU * 0.5, TAU * 0.7);
    let shoulder = position(-0.8 * (w1 * t).sin(), -0.8 * w1 * (w1 * t).cos(), 1.5);
    let elbow = position(1.2 * (w2 * t).sin(), 1.2 * w2 * (w2 * t).cos(), 0.8);
    w.set_joint_drive(0, 0, shoulder);
    w.set_joint_drive(0, 1, elbow);
}

/// External loads change the momenta as Newton says while the arm moves: a constant force on
/// the root (at its centre of mass) gives P = F·t and moves the centre of mass as rapier moves
/// a rigid body under it; a constant torque gives L = τ·t about the centre of mass and leaves P
/// at zero. The projection's targets are built from the loads rapier was handed, so a sign or
/// factor wrong in that bookkeeping shows here.
#[test]
fn external_loads_change_a_driven_arms_momenta_as_newton_says() {
    let a = arm_airframe();
    let (steps, n) = (3000usize, 4.0);
    let force = Vector3::new(0.3, -0.2, 0.5);
    let mut w = world(&a, 0.0);
    let c0 = w.vehicle_system(0).com_w;
    // rapier keeps user forces between steps: added once, they act on every step.
    let f = rapier3d_f64::prelude::Vector::new(force.x, force.y, force.z);
    w.vehicle_body_mut(0).add_force(f, true);
    let (mut worst_p, mut worst_c) = (0.0f64, 0.0f64);
    for k in 0..steps {
        drive_arm(&mut w, k as f64 * DT);
        w.step().expect("steps");
        let s = w.vehicle_system(0);
        let kk = (k + 1) as f64;
        worst_p = worst_p.max((s.momentum_w - force * (kk * DT)).norm());
        // Σ_{j<K} dt·(j·dt·F + dt·F·(n + 1)/(2n)) / m over n substeps a step.
        let c_want = c0
            + force * (DT * DT * (kk * (kk - 1.0) / 2.0 + kk * (n + 1.0) / (2.0 * n))) / s.mass_kg;
        worst_c = worst_c.max((s.com_w - c_want).norm());
    }
    let torque = Vector3::new(-0.02, 0.01, 0.015);
    let mut w = world(&a, 0.0);
    let tq = rapier3d_f64::prelude::Vector::new(torque.x, torque.y, torque.z);
    w.vehicle_body_mut(0).add_torque(tq, true);
    let c0 = w.vehicle_system(0).com_w;
    let (mut worst_l, mut worst_p0, mut worst_c0) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..steps {
        drive_arm(&mut w, k as f64 * DT);
        w.step().expect("steps");
        let s = w.vehicle_system(0);
        worst_l = worst_l.max((s.angular_momentum_w - torque * ((k + 1) as f64 * DT)).norm());
        worst_p0 = worst_p0.max(s.momentum_w.norm());
        worst_c0 = worst_c0.max((s.com_w - c0).norm());
    }
    let (p_end, l_end) = (force.norm() * 3.0, torque.norm() * 3.0);
    println!(
        "3 s driven under a force: |P − F·t| ≤ {worst_p:.2e} kg·m/s (of {p_end:.2}), CoM off \
         {worst_c:.2e} m; under a torque: |L − τ·t| ≤ {worst_l:.2e} kg·m²/s (of {l_end:.3}), \
         |P| ≤ {worst_p0:.2e}, CoM moved {worst_c0:.2e} m"
    );
    assert!(
        worst_p <= 1e-6 * p_end && worst_c <= 1e-6,
        "{worst_p:e} {worst_c:e}"
    );
    assert!(worst_l <= 1e-6 * l_end, "{worst_l:e}");
    assert!(
        worst_p0 <= 1e-12 && worst_c0 <= 1e-9,
        "{worst_p0:e} {worst_c0:e}"
    );
}

/// Contacts and impulse joints hand the step back to rapier: what they push with is not among
/// the loads the projection knows. The arm dropped onto the ground is projected while it falls
/// and not while it touches.
#[test]
fn a_contact_hands_the_step_back_to_rapier() {
    let a = arm_airframe();
    let start = InitialState {
        position: [0.0, 0.0, 0.4],
        ..InitialState::default()
    };
    let mut w = World::new(
        &WorldParams {
            dt: DT,
            gravity: G,
            ground: true,
        },
        &[(&a, &start)],
        &WorldLayout::default(),
    );
    let (mut free, mut touching) = (0usize, 0usize);
    for _ in 0..1500 {
        w.step().expect("steps");
        match (w.vehicle_in_contact(0), w.momentum_correction(0)) {
            (false, Some(_)) => free += 1,
            (true, None) => touching += 1,
            (contact, c) => panic!("in contact {contact}, correction {c:?}"),
        }
    }
    println!("dropped from 0.4 m: {free} steps projected in the air, {touching} left to rapier on the ground");
    assert!(free > 100 && touching > 100, "{free} {touching}");
}

/// What rerun draws each link with: `World::link_pose_b` is the link's URDF frame in the
/// vehicle's body frame. At rest it is the URDF's zero pose; with the arm bent it is the chain
/// of each joint's zero-pose offset from its parent turned by the joint's position about its
/// axis (to 1e-9 m and rad), whatever the root itself does.
#[test]
fn each_link_pose_in_the_body_frame_follows_the_joint_chain() {
    let a = arm_airframe();
    let art = &a.articulation;
    let mut w = world(&a, G);
    for (k, l) in art.links.iter().enumerate() {
        let e = (w.link_pose_b(0, k).inverse() * l.x_b_link).to_homogeneous()
            - nalgebra::Matrix4::identity();
        assert!(e.abs().max() < 1e-9, "{} at rest off by {e:.2e}", l.name);
    }
    w.set_joint_drive(0, 0, position(-0.7, 0.0, 1.5));
    w.set_joint_drive(0, 1, position(0.5, 0.0, 0.8));
    for _ in 0..(1.0 / DT) as usize {
        w.step().expect("steps");
    }
    let mut worst = 0.0f64;
    for (k, l) in art.links.iter().enumerate() {
        let q = w.joint_state(0, k).position;
        let parent_now = match l.parent {
            0 => nalgebra::Isometry3::identity(),
            p => w.link_pose_b(0, p - 1),
        };
        let offset = art.x_b_body(l.parent).inverse() * l.x_b_link;
        let turn = nalgebra::UnitQuaternion::from_axis_angle(&l.joint.axis, q);
        let expected = parent_now * offset * turn;
        let e = (w.link_pose_b(0, k).inverse() * expected).to_homogeneous()
            - nalgebra::Matrix4::identity();
        println!(
            "{} at q = {q:.4} rad: pose off the chain by {:.2e}",
            l.name,
            e.abs().max()
        );
        assert!(q.abs() > 0.3, "{} moved", l.name);
        worst = worst.max(e.abs().max());
    }
    assert!(
        worst < 1e-9,
        "link poses off the joint chain by {worst:.2e}"
    );
}

//! Multi-body worlds checked against closed forms: pendulums on a rope, a rod and a chain; the
//! coupled vehicle–payload pendulum; the rope's length bound and its snap; a chain's stretch
//! under a heavy load; touchdown penetration and rebound. Each test prints its numbers.

mod common;

use nalgebra::Vector3;
use quadlab::plant::InitialState;
use quadlab::world::{
    Anchor, AttachmentLayout, BodySpec, Link, ObstacleSpec, ShapeSpec, World, WorldLayout,
    WorldParams,
};
use std::f64::consts::{PI, TAU};

const G: f64 = 9.81;
const DT: f64 = 1e-3;

fn ball(name: &str, mass_kg: f64, position: [f64; 3]) -> BodySpec {
    BodySpec {
        name: name.into(),
        shape: ShapeSpec::Sphere { radius_m: 0.02 },
        mass_kg,
        inertia_kgm2: None,
        position,
        velocity: [0.0; 3],
        attitude: [0.0; 3],
        friction: 0.8,
        restitution: 0.0,
    }
}

fn attachment(link: Link, from: Anchor, p_from: [f64; 3], to: usize) -> AttachmentLayout {
    AttachmentLayout {
        name: "cable".into(),
        link,
        from,
        p_from_b: p_from.into(),
        to,
        p_to_b: Vector3::zeros(),
        in_nominal_model: false,
    }
}

/// Upward zero crossings of `x(t)` sampled every `DT`, linearly interpolated, s.
fn upward_crossings(x: &[f64]) -> Vec<f64> {
    x.windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
        .map(|(k, w)| (k as f64 + w[0] / (w[0] - w[1])) * DT)
        .collect()
}

/// Period from the crossings and the amplitude of the first and last full swing.
fn period_and_decay(x: &[f64], crossings: &[f64]) -> (f64, f64, f64) {
    let n = crossings.len() - 1;
    let period = (crossings[n] - crossings[0]) / n as f64;
    let peak = |a: f64, b: f64| {
        let (i, j) = ((a / DT) as usize, (b / DT) as usize);
        x[i..j].iter().fold(0.0f64, |m, v| m.max(v.abs()))
    };
    (
        period,
        peak(crossings[0], crossings[1]),
        peak(crossings[n - 1], crossings[n]),
    )
}

/// A 1 kg ball on a 1 m link from a fixed pivot at the origin, released from rest at θ0.
fn pendulum(link: Link, theta0: f64, solver_iterations: usize) -> (f64, f64, f64) {
    let l = link.length_m();
    let layout = WorldLayout {
        bodies: vec![ball("bob", 1.0, [l * theta0.sin(), 0.0, -l * theta0.cos()])],
        attachments: vec![attachment(link, Anchor::World, [0.0; 3], 0)],
        solver_iterations,
        ..Default::default()
    };
    let mut world = World::new(
        &WorldParams {
            dt: DT,
            gravity: G,
            ground: false,
        },
        &[],
        &layout,
    );
    let t0 = TAU * (l / G).sqrt();
    let steps = (22.0 * t0 / DT) as usize;
    let mut x = Vec::with_capacity(steps);
    for _ in 0..steps {
        world.step().expect("steps");
        x.push(world.body_state(0).p_w.x);
    }
    let crossings: Vec<f64> = upward_crossings(&x).into_iter().take(21).collect();
    assert_eq!(crossings.len(), 21, "20 full swings");
    period_and_decay(&x, &crossings)
}

fn check_pendulum(what: &str, link: Link, solver_iterations: usize) {
    let theta0: f64 = 0.05;
    let (period, first, last) = pendulum(link, theta0, solver_iterations);
    let l = link.length_m();
    // The finite-amplitude correction (θ0²/16 = 1.6e-4) is kept so only the simulation's error
    // is compared with the tolerance.
    let expected = TAU * (l / G).sqrt() * (1.0 + theta0 * theta0 / 16.0);
    let period_error = (period - expected).abs() / expected;
    let loss = 1.0 - last / first;
    println!(
        "{what} pendulum (L = {l} m, θ0 = {theta0} rad, dt = 1 ms, {solver_iterations} solver \
         iterations): period {period:.5} s vs {expected:.5} s ({:.3} %), amplitude {first:.5} → \
         {last:.5} m over 20 swings ({:.3} % loss)",
        100.0 * period_error,
        100.0 * loss
    );
    assert!(period_error < 0.005, "{what}: period off by {period_error}");
    assert!(loss < 0.02, "{what}: amplitude loss {loss}");
}

#[test]
fn rope_pendulum_has_the_simple_pendulum_period() {
    check_pendulum("rope", Link::Rope { length_m: 1.0 }, 4);
}

#[test]
fn rod_pendulum_has_the_simple_pendulum_period() {
    check_pendulum("rod", Link::Rod { length_m: 1.0 }, 4);
}

#[test]
fn chain_pendulum_with_a_light_chain_has_the_simple_pendulum_period() {
    // 10 segments, 10 g in all under a 1 kg bob: the rigid-rod correction would be
    // (1/6)(m_c/M) = 0.17 % of the period, inside the 0.5 % asked.
    check_pendulum(
        "chain",
        Link::Chain {
            length_m: 1.0,
            segments: 10,
            mass_per_m_kg: 0.01,
            radius_m: 0.005,
        },
        4,
    );
}

/// The vehicle free to translate, rotation locked, its weight and the payload's balanced by a
/// constant upward force; a 0.25 kg payload on a 1 m rod. ω² = (g/L)(1 + m_p/m_v).
#[test]
fn coupled_pendulum_matches_the_two_body_closed_form() {
    let mut airframe = common::paper_airframe();
    airframe.mass_kg = 1.0;
    let (m_v, m_p, l, theta0): (f64, f64, f64, f64) = (1.0, 0.25, 1.0, 0.05);
    let initial = InitialState {
        position: [0.0, 0.0, 5.0],
        ..Default::default()
    };
    // The payload starts displaced, the vehicle where the pair's centre of mass keeps still.
    let layout = WorldLayout {
        bodies: vec![ball(
            "payload",
            m_p,
            [l * theta0.sin(), 0.0, 5.0 - l * theta0.cos()],
        )],
        attachments: vec![attachment(
            Link::Rod { length_m: l },
            Anchor::Vehicle(0),
            [0.0; 3],
            0,
        )],
        ..Default::default()
    };
    let mut world = World::new(
        &WorldParams {
            dt: DT,
            gravity: G,
            ground: false,
        },
        &[(&airframe, &initial)],
        &layout,
    );
    world.vehicle_body_mut(0).lock_rotations(true, true);
    let lift = Vector3::new(0.0, 0.0, (m_v + m_p) * G);
    let steps = 25_000;
    let mut x = Vec::with_capacity(steps);
    for _ in 0..steps {
        world
            .set_vehicle_wrench(0, &lift, &Vector3::zeros())
            .expect("finite");
        world.step().expect("steps");
        x.push(world.body_state(0).p_w.x - world.vehicle_truth(0).p_w.x);
    }
    let crossings: Vec<f64> = upward_crossings(&x).into_iter().take(11).collect();
    let (period, _, _) = period_and_decay(&x, &crossings);
    let expected = TAU / ((G / l) * (1.0 + m_p / m_v)).sqrt() * (1.0 + theta0 * theta0 / 16.0);
    let fixed_pivot = TAU * (l / G).sqrt();
    let error = (period - expected).abs() / expected;
    println!(
        "coupled pendulum (m_v = {m_v} kg, m_p = {m_p} kg, L = {l} m): period {period:.4} s vs \
         closed form {expected:.4} s ({:.3} %); fixed pivot would be {fixed_pivot:.4} s",
        100.0 * error
    );
    assert!(error < 0.01, "coupled period off by {error}");
}

/// A rope that starts slack: the payload moves away along the cable at 2 m/s, the vehicle at
/// rest, no gravity. When the rope snaps taut the pair's momentum along it is unchanged.
#[test]
fn rope_snap_conserves_the_pair_momentum_along_the_cable() {
    let airframe = common::paper_airframe();
    let m_v = airframe.mass_kg;
    let m_p = 0.2;
    let initial = InitialState {
        position: [0.0, 0.0, 5.0],
        ..Default::default()
    };
    let mut payload = ball("payload", m_p, [0.0, 0.0, 4.5]);
    payload.velocity = [0.0, 0.0, -2.0];
    let layout = WorldLayout {
        bodies: vec![payload],
        attachments: vec![attachment(
            Link::Rope { length_m: 1.0 },
            Anchor::Vehicle(0),
            [0.0; 3],
            0,
        )],
        ..Default::default()
    };
    let mut world = World::new(
        &WorldParams {
            dt: DT,
            gravity: 0.0,
            ground: false,
        },
        &[(&airframe, &initial)],
        &layout,
    );
    let momentum = |w: &World| m_v * w.vehicle_truth(0).v_w.z + m_p * w.body_state(0).v_w.z;
    let before = momentum(&world);
    let mut snap_at = None;
    let mut longest: f64 = 0.0;
    for k in 0..1000 {
        world
            .set_vehicle_wrench(0, &Vector3::zeros(), &Vector3::zeros())
            .unwrap();
        world.step().unwrap();
        let s = world.attachment_state(0);
        longest = longest.max(s.length_m);
        if s.taut && snap_at.is_none() {
            snap_at = Some((k + 1) as f64 * DT);
        }
    }
    let after = momentum(&world);
    let error = (after - before).abs() / before.abs();
    let (v_v, v_p) = (world.vehicle_truth(0).v_w.z, world.body_state(0).v_w.z);
    println!(
        "rope snap: taut at t = {:.3} s (expected 0.250 s); momentum along the cable {before:.5} \
         → {after:.5} kg·m/s ({:.4} %); after: vehicle {v_v:.4} m/s, payload {v_p:.4} m/s \
         (perfectly inelastic: both {:.4}); longest {longest:.5} m",
        snap_at.unwrap_or(f64::NAN),
        100.0 * error,
        before / (m_v + m_p)
    );
    assert!(snap_at.is_some(), "the rope went taut");
    assert!(error < 0.01, "momentum changed by {error}");
    assert!(longest < 1.0 + 1e-3, "rope stretched to {longest} m");
}

/// 10 segments (10 g each) under a 1 kg payload (100 × a segment), hanging at rest from a fixed
/// pivot: after 2 s the chain's joints are apart by less than 1 % of a segment in total.
#[test]
fn heavy_payload_stretches_a_chain_less_than_one_percent_of_a_segment() {
    let segment = 0.1;
    for iterations in [4, 8, 16] {
        let layout = WorldLayout {
            bodies: vec![ball("payload", 1.0, [0.0, 0.0, -1.0])],
            attachments: vec![attachment(
                Link::Chain {
                    length_m: 1.0,
                    segments: 10,
                    mass_per_m_kg: 0.1,
                    radius_m: 0.005,
                },
                Anchor::World,
                [0.0; 3],
                0,
            )],
            solver_iterations: iterations,
            ..Default::default()
        };
        let mut world = World::new(
            &WorldParams {
                dt: DT,
                gravity: G,
                ground: false,
            },
            &[],
            &layout,
        );
        for _ in 0..2000 {
            world.step().unwrap();
        }
        let gaps: f64 = world.joint_gaps(0).sum();
        let drop = -1.0 - world.body_state(0).p_w.z;
        let tension = world.attachment_state(0).tension_n;
        println!(
            "chain, {iterations} solver iterations: joint gaps {:.4} mm in total ({:.3} % of a \
             segment), payload {:.4} mm below 1 m; top tension {tension:.3} N (weight {:.3} N)",
            gaps * 1e3,
            100.0 * gaps / segment,
            drop * 1e3,
            1.1 * G
        );
        if iterations == 4 {
            assert!(
                gaps < 0.01 * segment,
                "stretch {gaps} m at rapier's default iterations"
            );
            assert!(
                (tension - 1.1 * G).abs() < 0.02 * 1.1 * G,
                "tension {tension}"
            );
        }
    }
}

fn touchdown(platform: bool) {
    let airframe = common::paper_airframe();
    let surface = if platform { 0.5 } else { 0.0 };
    let initial = InitialState {
        position: [0.0, 0.0, surface + 0.025 + 0.01],
        velocity: [0.0, 0.0, -1.0],
        ..Default::default()
    };
    let layout = WorldLayout {
        obstacles: if platform {
            vec![ObstacleSpec {
                name: "platform".into(),
                shape: ShapeSpec::Box {
                    size_m: [1.0, 1.0, 0.1],
                },
                position: [0.0, 0.0, surface - 0.05],
                attitude: [0.0; 3],
                contact: quadlab::world::ContactPolicy::Allowed,
                friction: 0.8,
                restitution: 0.0,
                motion: None,
            }]
        } else {
            vec![]
        },
        ..Default::default()
    };
    let mut world = World::new(
        &WorldParams {
            dt: DT,
            gravity: G,
            ground: !platform,
        },
        &[(&airframe, &initial)],
        &layout,
    );
    let mut deepest: f64 = 0.0;
    let mut first_contact = None;
    let mut highest_after: f64 = f64::NEG_INFINITY;
    for k in 0..1000 {
        world
            .set_vehicle_wrench(0, &Vector3::zeros(), &Vector3::zeros())
            .unwrap();
        world.step().unwrap();
        let low = world.vehicle_lowest_z(0).expect("colliders") - surface;
        deepest = deepest.max(-low);
        if first_contact.is_none() && world.vehicle_in_contact(0) {
            first_contact = Some(k);
        }
        if first_contact.is_some_and(|f| k > f + 5) {
            highest_after = highest_after.max(low);
        }
    }
    let what = if platform { "platform" } else { "ground" };
    println!(
        "touchdown at ~1 m/s on the {what}: deepest penetration {:.3} mm, highest rebound \
         afterwards {:.3} mm",
        deepest * 1e3,
        highest_after.max(0.0) * 1e3
    );
    assert!(first_contact.is_some(), "touched down");
    assert!(deepest < 2e-3, "penetration {deepest} m");
    assert!(highest_after < 1e-2, "rebound {highest_after} m");
}

#[test]
fn touchdown_on_the_ground_penetrates_under_2_mm_and_rebounds_under_1_cm() {
    touchdown(false);
}

#[test]
fn touchdown_on_a_platform_penetrates_under_2_mm_and_rebounds_under_1_cm() {
    touchdown(true);
}

#[test]
fn a_hanging_payload_pulls_with_its_weight() {
    let layout = WorldLayout {
        bodies: vec![ball("bob", 0.3, [0.0, 0.0, -0.8])],
        attachments: vec![attachment(
            Link::Rope { length_m: 0.8 },
            Anchor::World,
            [0.0; 3],
            0,
        )],
        ..Default::default()
    };
    let mut world = World::new(
        &WorldParams {
            dt: DT,
            gravity: G,
            ground: false,
        },
        &[],
        &layout,
    );
    for _ in 0..500 {
        world.step().unwrap();
    }
    let s = world.attachment_state(0);
    println!(
        "hanging 0.3 kg: tension {:.4} N (weight {:.4} N), length {:.5} m, swing {:.2e} rad",
        s.tension_n,
        0.3 * G,
        s.length_m,
        s.swing_rad
    );
    assert!((s.tension_n - 0.3 * G).abs() < 1e-3 * 0.3 * G);
    assert!(s.taut && s.swing_rad < 1e-6);
    let _ = PI;
}

/// A 0.2 kg payload on a 1 m rope under the paper airframe (rotation locked, weight balanced),
/// started 0.6 rad out and shaken by a ±3 N horizontal force at 0.7 Hz for 20 s: the anchors
/// are never further apart than L + 1 mm.
#[test]
fn a_rope_never_stretches_beyond_its_length_over_a_20_s_swinging_flight() {
    let airframe = common::paper_airframe();
    let (m_v, m_p, l, theta0) = (airframe.mass_kg, 0.2, 1.0, 0.6_f64);
    let initial = InitialState {
        position: [0.0, 0.0, 5.0],
        ..Default::default()
    };
    let layout = WorldLayout {
        bodies: vec![ball(
            "payload",
            m_p,
            [l * theta0.sin(), 0.0, 5.0 - l * theta0.cos()],
        )],
        attachments: vec![attachment(
            Link::Rope { length_m: l },
            Anchor::Vehicle(0),
            [0.0; 3],
            0,
        )],
        ..Default::default()
    };
    let mut world = World::new(
        &WorldParams {
            dt: DT,
            gravity: G,
            ground: false,
        },
        &[(&airframe, &initial)],
        &layout,
    );
    world.vehicle_body_mut(0).lock_rotations(true, true);
    let (mut longest, mut slack_steps, mut peak_tension) = (0.0f64, 0usize, 0.0f64);
    let steps = 20_000;
    for k in 0..steps {
        let t = k as f64 * DT;
        let push = 3.0 * (TAU * 0.7 * t).sin();
        let force = Vector3::new(push, 0.0, (m_v + m_p) * G);
        world
            .set_vehicle_wrench(0, &force, &Vector3::zeros())
            .expect("finite");
        world.step().expect("steps");
        let s = world.attachment_state(0);
        longest = longest.max(s.length_m);
        slack_steps += usize::from(!s.taut);
        peak_tension = peak_tension.max(s.tension_n);
    }
    println!(
        "rope over a 20 s swinging flight: longest {longest:.6} m (bound {:.3} m), slack in \
         {slack_steps} of {steps} steps, peak tension {peak_tension:.3} N (payload weight {:.3} N)",
        l + 1e-3,
        m_p * G
    );
    assert!(longest <= l + 1e-3, "rope stretched to {longest} m");
}

/// A flight's result carries its world's figures exactly when it has a world: the payload
/// hover reports its rope — hanging still under the hovering vehicle, the rope carries the
/// load's weight (tension ≈ m·g, never slack, swing small) — and the same vehicle alone
/// reports no world at all.
#[test]
fn a_payload_flight_reports_its_rope_and_a_lone_vehicle_no_world() {
    let path = common::root().join("scenarios/payload_hover_fuzzy.toml");
    // The first 2 s, before the gust.
    let sc = quadlab::scenario::load_scenario(&path, &["duration_s=2.0".to_string()]).unwrap();
    let (result, _) = quadlab::runner::fly_in_memory(&sc, sc.file.seed).unwrap();
    let world = result
        .stats
        .world
        .as_ref()
        .expect("a payload flight has world figures");
    let rope = &world.attachments[0];
    let weight_n = 0.1 * G;
    println!(
        "rope {:?}: tension mean {:.4} N, peak {:.4} N (weight {weight_n:.4} N), swing max {:.2e} rad, slack {} s",
        rope.name, rope.tension_mean_n, rope.tension_peak_n, rope.swing_max_rad, rope.slack_time_s
    );
    assert_eq!(rope.name, "cable");
    assert!((rope.tension_mean_n - weight_n).abs() < 0.05 * weight_n);
    assert!(rope.tension_peak_n >= rope.tension_mean_n);
    assert_eq!(rope.slack_time_s, 0.0);
    assert!(rope.swing_max_rad < 0.05);

    let lone = [
        "duration_s=2.0".to_string(),
        "body=[]".to_string(),
        "attachment=[]".to_string(),
    ];
    let sc = quadlab::scenario::load_scenario(&path, &lone).unwrap();
    assert!(
        sc.layout.is_empty(),
        "the overrides leave the vehicle alone"
    );
    let (result, _) = quadlab::runner::fly_in_memory(&sc, sc.file.seed).unwrap();
    assert!(result.stats.world.is_none());
}

/// A `[[release]]` lets go of the rope at its time: from there the payload falls freely
/// (z = z_r + v_r·τ − ½gτ², it has no aerodynamics), the rope reports when it was released,
/// and the vehicle, rid of the weight its controller was fighting, climbs.
#[test]
fn a_released_payload_falls_freely_and_the_vehicle_climbs() {
    let path = common::root().join("scenarios/payload_hover_fuzzy.toml");
    let overrides = [
        "duration_s=1.4".to_string(),
        r#"release=[{ attachment = "cable", at_s = 1.0 }]"#.to_string(),
    ];
    let sc = quadlab::scenario::load_scenario(&path, &overrides).unwrap();
    let mut flight = quadlab::sim::Flight::new(sc.flight(sc.file.seed).unwrap()).unwrap();
    let dt = sc.rates.dt();
    let mut at_release = None;
    let mut worst = 0.0_f64;
    while flight.step(&mut []).unwrap().is_none() {
        // After tick k the world is at (k + 1)·dt; the release acts at tick k = 1000.
        let t = flight.time() + dt;
        let payload = flight.world().body_state(0);
        let vehicle_z = flight.truth().p_w.z;
        match at_release {
            None if t > 1.0 + 0.5 * dt => {
                at_release = Some((t, payload.p_w, payload.v_w, vehicle_z))
            }
            Some((t_r, p_r, v_r, _)) => {
                let tau = t - t_r;
                let free_fall = p_r + v_r * tau + Vector3::new(0.0, 0.0, -0.5 * G * tau * tau);
                worst = worst.max((payload.p_w - free_fall).norm());
            }
            None => {}
        }
    }
    let (t_r, p_r, _, z_vehicle_r) = at_release.expect("the flight passed its release");
    let end_payload = flight.world().body_state(0).p_w;
    let end_vehicle_z = flight.truth().p_w.z;
    println!(
        "released at {t_r:.3} s at z = {:.4} m; 0.4 s later the payload is at z = {:.4} m, \
         {worst:.2e} m from free fall; the vehicle {z_vehicle_r:.4} → {end_vehicle_z:.4} m",
        p_r.z, end_payload.z
    );
    // rapier's substepped symplectic Euler lags the exact fall by g·τ·dt/(2n): g·τ·dt/8 for
    // its n = 4 substeps, at τ = 0.4 s (the same as a rigid body's, articulated_physics.rs).
    let lag = G * 0.4 * dt / 8.0;
    assert!(
        worst < 1.05 * lag,
        "free fall from the release: {worst} m off (lag {lag})"
    );
    assert!(p_r.z - end_payload.z > 0.3, "it fell");
    assert!(
        end_vehicle_z > z_vehicle_r,
        "the vehicle climbs without the load"
    );
    let result = flight.into_result();
    let rope = &result.stats.world.as_ref().unwrap().attachments[0];
    let released = rope.released_at_s.expect("the rope reports its release");
    assert!((released - 1.0).abs() <= dt, "released at {released} s");
}

//! The arm vehicle at 1 kHz (issue 16): `scenarios/arm_reach_fuzzy.toml` cut to 10 s (the
//! fuzzy BSMC hovering while the 2-DOF arm of `models/quadrotor_arm.urdf` reaches out at 2 s and
//! back at 6 s; a rapier multibody of root + 2 links), recording off, beside the same scenario
//! on the paper's rigid airframe (`zeghlache_quadrotor.urdf`, no joints). Whole 10 s flights
//! (real-time factor = 10 s ÷ the time) and single ticks of `Flight::step` (tick cost ratio).

mod common;

use common::in_chunks;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, SamplingMode};
use quadlab::scenario::{load_scenario, Scenario};
use quadlab::sim::{fly, Flight};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

fn arm_scenario(extra: &[&str]) -> Scenario {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut overrides = vec!["duration_s=10.0".to_string()];
    overrides.extend(extra.iter().map(|s| s.to_string()));
    load_scenario(&root.join("scenarios/arm_reach_fuzzy.toml"), &overrides)
        .expect("the arm scenario loads")
}

fn articulated(c: &mut Criterion) {
    let model = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/zeghlache_quadrotor.urdf");
    let rigid_model = format!("airframe.model=\"{}\"", model.display());
    let arm = arm_scenario(&[]);
    let rigid = arm_scenario(&[&rigid_model, "joint=[]"]);
    assert!(!arm
        .flight(1)
        .unwrap()
        .plant_airframe
        .articulation
        .is_empty());
    assert!(rigid
        .flight(1)
        .unwrap()
        .plant_airframe
        .articulation
        .is_empty());

    let mut g = c.benchmark_group("articulated_flight_10s");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(20)
        .measurement_time(Duration::from_secs(15));
    for (name, sc) in [("rigid_record_off", &rigid), ("arm_record_off", &arm)] {
        g.bench_function(name, |b| {
            b.iter_batched(
                || sc.flight(1).expect("builds"),
                |s| black_box(fly(s, &mut []).expect("no recorders")),
                BatchSize::PerIteration,
            )
        });
    }
    g.finish();

    let mut g = c.benchmark_group("articulated_tick");
    // `arm_unprojected`: the same without the world's momentum projection
    // (`world/multibody_momentum.rs`), to price it.
    for (name, sc, projected) in [
        ("rigid", &rigid, true),
        ("arm", &arm, true),
        ("arm_unprojected", &arm, false),
    ] {
        g.bench_function(name, |b| {
            b.iter_custom(|iters| {
                in_chunks(
                    iters,
                    || {
                        let mut f =
                            Flight::new(sc.flight(1).expect("builds")).expect("valid rates");
                        f.world_mut().set_momentum_projection(projected);
                        f
                    },
                    |f| {
                        black_box(f.step(&mut []).expect("no recorders"));
                    },
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, articulated);
criterion_main!(benches);

//! What the benchmarks share: the everything-on scenario, and a way of timing ticks in fresh
//! flights (a flight ends after its duration, and a body with no forces falls for ever).

// Each bench target uses a different subset of these helpers.
#![allow(dead_code)]

pub mod rk4;

/// The allocator the `quadlab` binary runs with (`src/main.rs`), so that what is timed here is
/// what a user's run does.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use quadlab::plant::{Plant, PlantParams};
use quadlab::scenario::{load_scenario, Scenario};
use quadlab::sim::{Flight, FlightSetup, GroundPolicy};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The scenario every benchmark flies: fuzzy BSMC at 1 kHz, noisy delayed sensors, DC motors,
/// Dryden on a mean wind, the paper's helix, 10 s, log rate 100 Hz.
pub const SCENARIO: &str = "scenarios/bench_full_loop.toml";

/// Seed of the benchmarked flight.
pub const SEED: u64 = 1;

/// Ticks timed in one fresh flight before the next is built: within the 10 s flight (10 001
/// ticks), so every timed tick is a flying one.
pub const CHUNK: u64 = 10_000;

/// The bench scenario with `key=value` overrides.
pub fn scenario(overrides: &[&str]) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(SCENARIO);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_scenario(&path, &overrides).expect("the bench scenario loads")
}

/// The bench flight's setup.
pub fn setup(scenario: &Scenario) -> FlightSetup {
    scenario.flight(SEED).expect("the bench scenario builds")
}

/// A plant exactly as the flight builds it (same airframe, colliders, timestep, ground).
pub fn plant(setup: &FlightSetup) -> Plant {
    Plant::new(
        &setup.plant_airframe,
        &PlantParams {
            dt: setup.rates.dt(),
            gravity: setup.gravity,
            ground: setup.ground != GroundPolicy::None,
        },
        &setup.initial,
    )
}

/// A fresh flight of the bench scenario, ready at t = 0.
pub fn flight(scenario: &Scenario) -> Flight {
    Flight::new(setup(scenario)).expect("the bench rates are valid")
}

/// Times `iters` calls of `step`, building a fresh state with `make` (untimed) every [`CHUNK`]
/// calls. For `Bencher::iter_custom`.
pub fn in_chunks<S>(
    iters: u64,
    mut make: impl FnMut() -> S,
    mut step: impl FnMut(&mut S),
) -> Duration {
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let n = left.min(CHUNK);
        let mut state = make();
        let started = Instant::now();
        for _ in 0..n {
            step(&mut state);
        }
        total += started.elapsed();
        left -= n;
    }
    total
}

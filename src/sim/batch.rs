//! Many independent flights in one rapier world, stepped together: the campaign's way to fly.
//!
//! rapier's step has a fixed cost whatever the world holds — its staged island solver sets up
//! and synchronises its stages for the one awake island of every step, ≈ 15 k instructions —
//! and a small one per body (≈ 4 k for a free rigid vehicle). A campaign flies thousands of
//! flights that share nothing; flown alone, each pays the fixed cost every tick. Flown side by
//! side in one world, bodies that cannot touch and are not joined, they pay it once a tick
//! between them.
//!
//! Each flight keeps everything of its own — its sensors and their RNG, its controller, its
//! motors, its wind, its recorder, its clock — and runs the same tick as when flown alone
//! ([`Flight::before_physics`], [`Flight::apply_wrenches`], then after the shared step
//! [`Flight::after_physics`]). For its part of the tick a flight is lent the shared world with
//! its own body as vehicle 0. rapier integrates every free body on its own, so each flight's
//! result is bit for bit the one it has alone (`tests/batch_flights.rs` checks results and
//! logs). A flight that ends is taken out of the world ([`World::retire_vehicle`]); the others
//! fly on.
//!
//! Only flights that could not interact with anything are batched: one vehicle, no ground, no
//! bodies, joints or obstacles, no downwash. The vehicle must be rigid, too: an articulated
//! one's joints would keep rapier's constraint passes on for every flight of the world
//! (`world/solver_passes.rs`). Anything else is flown alone, as [`fly`] flies it.

use super::flight::{abort_recorders, begin_recorders, fly, Flight, FlightResult};
use super::setup::{FlightSetup, GroundPolicy};
use crate::outcome::Outcome;
use crate::plant::PlantError;
use crate::telemetry::{Recorder, TelemetryError};
use crate::world::{World, WorldLayout, WorldParams};

/// Flies every setup, `recorders[i]` recording flight `i` (its `begin` and `finish` called as
/// [`fly`] calls them), and returns each flight's result in order: those that can share a world
/// fly in one, side by side; the rest alone.
///
/// # Panics
/// If `recorders` and `setups` differ in length.
pub fn fly_batch(
    setups: Vec<FlightSetup>,
    recorders: &mut [&mut dyn Recorder],
) -> Vec<Result<FlightResult, TelemetryError>> {
    assert_eq!(setups.len(), recorders.len(), "one recorder per flight");
    let keys: Vec<Option<BatchKey>> = setups.iter().map(BatchKey::of).collect();
    let shared_key = keys.iter().flatten().next().cloned();
    let mut results: Vec<Option<Result<FlightResult, TelemetryError>>> =
        setups.iter().map(|_| None).collect();
    let mut members = Vec::new();
    for ((i, setup), key) in setups.into_iter().enumerate().zip(keys) {
        let recorder = std::slice::from_mut(&mut recorders[i]);
        if key.is_none() || key != shared_key {
            results[i] = Some(fly(setup, recorder));
            continue;
        }
        match Flight::new(setup) {
            Ok(mut flight) => match begin_recorders(&mut flight, recorder) {
                Ok(()) => members.push((i, flight)),
                Err(e) => results[i] = Some(Err(e)),
            },
            Err(e) => results[i] = Some(Err(TelemetryError::Other(e.to_string()))),
        }
    }
    if let Some(key) = shared_key {
        for (i, result) in fly_together(key, members, recorders) {
            results[i] = Some(result);
        }
    }
    results
        .into_iter()
        .map(|r| r.expect("every flight flown"))
        .collect()
}

/// What flights must share to fly in one world, for the flights that can.
#[derive(Clone, Debug, PartialEq)]
struct BatchKey {
    params: WorldParams,
    layout: WorldLayout,
}

impl BatchKey {
    /// `None` for a flight that must fly alone: anything it could touch or be held by, more
    /// vehicles, links, or a wake.
    fn of(setup: &FlightSetup) -> Option<BatchKey> {
        let alone = setup.fleet.is_empty()
            && setup.world.is_empty()
            && !setup.world.is_fleet()
            && setup.ground == GroundPolicy::None
            && setup.plant_airframe.articulation.is_empty()
            && setup.downwash.is_none();
        alone.then(|| BatchKey {
            params: WorldParams {
                dt: setup.rates.dt(),
                gravity: setup.gravity,
                ground: false,
            },
            layout: setup.world.clone(),
        })
    }
}

/// One flight of the shared world: where its result goes, the flight, its body's index in
/// the world, and the wrench it applied this tick (`None` once it has ended).
struct Member {
    index: usize,
    flight: Flight,
    slot: usize,
    applied: Option<Result<(), PlantError>>,
    ended: Option<Result<Outcome, TelemetryError>>,
}

/// Flies `flights` (built, recorders begun) in one world until every one has ended.
fn fly_together(
    key: BatchKey,
    flights: Vec<(usize, Flight)>,
    recorders: &mut [&mut dyn Recorder],
) -> Vec<(usize, Result<FlightResult, TelemetryError>)> {
    let vehicles: Vec<_> = flights
        .iter()
        .map(|(_, f)| (&f.setup().plant_airframe, &f.setup().initial))
        .collect();
    let mut world = Box::new(World::new(&key.params, &vehicles, &key.layout));
    let mut members: Vec<Member> = flights
        .into_iter()
        .enumerate()
        .map(|(slot, (index, flight))| Member {
            index,
            flight,
            slot,
            applied: None,
            ended: None,
        })
        .collect();
    loop {
        let mut flying = false;
        for m in members.iter_mut().filter(|m| m.ended.is_none()) {
            let recorder = std::slice::from_mut(&mut recorders[m.index]);
            let part = lend(&mut world, &mut m.flight, m.slot, |flight| {
                match flight.before_physics(recorder) {
                    Err(e) => Part::Ended(Err(e)),
                    Ok(Some(outcome)) => Part::Ended(Ok(outcome)),
                    Ok(None) => Part::Applied(flight.apply_wrenches()),
                }
            });
            match part {
                Part::Ended(ended) => m.end(&mut world, ended),
                Part::Applied(applied) => {
                    m.applied = Some(applied);
                    flying = true;
                }
            }
        }
        if !flying {
            break;
        }
        world.advance();
        for m in members.iter_mut() {
            let Some(applied) = m.applied.take() else {
                continue;
            };
            let fault = world.vehicle_fault(m.slot);
            let stepped = applied.and_then(|()| fault.map_or(Ok(()), Err));
            let outcome = lend(&mut world, &mut m.flight, m.slot, |flight| {
                flight.after_physics(stepped)
            });
            if let Some(outcome) = outcome {
                m.end(&mut world, Ok(outcome));
            }
        }
    }
    members
        .into_iter()
        .map(|m| {
            let recorder = std::slice::from_mut(&mut recorders[m.index]);
            let result = match m.ended.expect("every member ended") {
                Ok(outcome) => recorder
                    .iter_mut()
                    .try_for_each(|r| r.finish(&outcome))
                    .map(|()| m.flight.into_result()),
                Err(e) => {
                    abort_recorders(recorder, m.flight.time(), &e);
                    Err(e)
                }
            };
            (m.index, result)
        })
        .collect()
}

/// A flight's part of a tick up to the shared step: it ended, or it applied its wrench.
enum Part {
    Ended(Result<Outcome, TelemetryError>),
    Applied(Result<(), PlantError>),
}

impl Member {
    /// The flight has ended: its body leaves the world before anything steps again.
    fn end(&mut self, world: &mut World, ended: Result<Outcome, TelemetryError>) {
        world.retire_vehicle(self.slot);
        self.applied = None;
        self.ended = Some(ended);
    }
}

/// Runs `part` of a flight's tick with the shared `world` as its world and its body (index
/// `slot`) as vehicle 0, then takes the world back.
fn lend<R>(
    world: &mut Box<World>,
    flight: &mut Flight,
    slot: usize,
    part: impl FnOnce(&mut Flight) -> R,
) -> R {
    world.swap_vehicles(0, slot);
    std::mem::swap(world, flight.world_box());
    let r = part(flight);
    std::mem::swap(world, flight.world_box());
    world.swap_vehicles(0, slot);
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(name: &str, overrides: &[&str]) -> FlightSetup {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name);
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        crate::scenario::load_scenario(&path, &overrides)
            .unwrap()
            .flight(1)
            .unwrap()
    }

    #[test]
    fn only_flights_that_cannot_interact_share_a_world() {
        let free = BatchKey::of(&setup("paper_step_fuzzy.toml", &[])).expect("a free flight");
        assert_eq!(free.params.dt, 1e-3);
        assert!(!free.params.ground);
        assert_eq!(
            BatchKey::of(&setup("paper_helix_bsmc.toml", &[])),
            Some(free.clone()),
            "another controller and reference, the same world"
        );
        for (name, why) in [
            ("takeoff_landing_fuzzy.toml", "a ground"),
            ("payload_hover_fuzzy.toml", "a payload on a rope"),
            ("formation_fuzzy.toml", "a fleet"),
            ("arm_reach_fuzzy.toml", "an articulated airframe"),
            ("obstacle_course_fuzzy.toml", "obstacles"),
        ] {
            assert_eq!(BatchKey::of(&setup(name, &[])), None, "{name}: {why}");
        }
        let finer = BatchKey::of(&setup("paper_step_fuzzy.toml", &["physics.rate_hz=2000.0"]));
        assert_ne!(
            finer,
            Some(free.clone()),
            "another physics rate is another world"
        );
        let lighter = BatchKey::of(&setup("paper_step_fuzzy.toml", &["physics.gravity=1.62"]));
        assert_ne!(lighter, Some(free), "so is another gravity");
    }
}

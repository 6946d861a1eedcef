//! Flights flown side by side in one rapier world (`sim::fly_batch`, how campaigns fly) are
//! bit for bit the flights flown alone: results and every logged record, including a flight
//! that ends early (its body leaves the world while the others fly on), one whose sensors turn
//! to NaN, and flights that cannot share a world (a ground, a fleet, an articulated airframe, a
//! payload on a rope), flown alone among them.

mod common;

use quadlab::campaign::load_campaign;
use quadlab::scenario::load_scenario;
use quadlab::sim::{fly, fly_batch, FlightSetup};
use quadlab::telemetry::{MemoryRecorder, Recorder};

/// Six flights of the standard mismatch campaign (2 s each: different airframes, motors,
/// gusts, sensor noise), a 1 s one, a rotor that loses all its thrust at 0.3 s and leaves a
/// 1.5 m envelope, sensors that report NaN from 0.5 s; then a take-off from a ground, a
/// formation, the arm vehicle and a rope payload, which fly alone.
fn setups() -> Vec<FlightSetup> {
    let root = common::root();
    let campaign =
        load_campaign(&root.join("scenarios/campaigns/standard_mismatch_fuzzy_integral.toml"))
            .unwrap()
            .with_overrides(&["duration_s=2.0".to_string()])
            .unwrap();
    let mut setups: Vec<FlightSetup> = (0..6)
        .map(|i| {
            let (scenario, _) = campaign.scenario(i).unwrap();
            scenario.flight(campaign.flight_seed(i)).unwrap()
        })
        .collect();
    let scenario = |name: &str, overrides: &[&str]| {
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        load_scenario(&root.join("scenarios").join(name), &overrides)
            .unwrap()
            .flight(7)
            .unwrap()
    };
    setups.insert(2, scenario("paper_step_fuzzy.toml", &["duration_s=1.0"]));
    setups.insert(
        4,
        scenario(
            "rotor_fault_fuzzy.toml",
            &[
                "duration_s=2.0",
                "physics.envelope_radius_m=1.5",
                "fault=[{ at_s = 0.3, kind = \"rotor_thrust_loss\", rotor = 1, fraction = 1.0 }]",
            ],
        ),
    );
    setups.insert(
        6,
        scenario(
            "paper_step_fuzzy.toml",
            &[
                "duration_s=2.0",
                "fault=[{ at_s = 0.5, kind = \"sensor_nan\" }]",
            ],
        ),
    );
    setups.push(scenario("takeoff_landing_fuzzy.toml", &["duration_s=1.0"]));
    setups.push(scenario("formation_fuzzy.toml", &["duration_s=0.5"]));
    setups.push(scenario("arm_reach_fuzzy.toml", &["duration_s=0.5"]));
    setups.push(scenario("payload_hover_fuzzy.toml", &["duration_s=0.5"]));
    setups
}

/// Each flight's result and log, printed with every digit (`{:?}` of f64 round-trips).
fn flown(result: quadlab::sim::FlightResult, memory: MemoryRecorder) -> String {
    format!("{result:?}\n{:?}", memory.into_log())
}

#[test]
fn flights_flown_side_by_side_are_the_flights_flown_alone() {
    let alone: Vec<String> = setups()
        .into_iter()
        .map(|setup| {
            let mut memory = MemoryRecorder::new();
            let result = fly(setup, &mut [&mut memory]).unwrap();
            flown(result, memory)
        })
        .collect();

    let setups = setups();
    let mut memories: Vec<MemoryRecorder> = setups.iter().map(|_| MemoryRecorder::new()).collect();
    let results = {
        let mut recorders: Vec<&mut dyn Recorder> = memories
            .iter_mut()
            .map(|m| m as &mut dyn Recorder)
            .collect();
        fly_batch(setups, &mut recorders)
    };
    let together: Vec<String> = results
        .into_iter()
        .zip(memories)
        .map(|(r, m)| flown(r.unwrap(), m))
        .collect();

    let ends: Vec<&str> = alone
        .iter()
        .map(|a| {
            a.split_once(" {")
                .map_or("?", |(_, rest)| rest.split(',').next().unwrap())
        })
        .collect();
    println!("outcomes: {ends:?}");
    assert!(alone[2].contains("t_end: 1.0") || alone[2].contains("t_end: 0.999"));
    assert!(
        alone[4].contains("LeftEnvelope"),
        "the rotor-loss flight leaves its envelope early"
    );
    assert!(
        alone[6].contains("Diverged { t: 0.5"),
        "NaN from the sensors ends that flight at the fault"
    );
    assert_eq!(together.len(), alone.len(), "one result per flight");
    for (i, (a, t)) in alone.iter().zip(&together).enumerate() {
        println!("flight {i}: {} characters of result and log", a.len());
        assert!(a == t, "flight {i} differs side by side");
    }
}

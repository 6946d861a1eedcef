//! What `sim::fly` tells its recorders before the first record: each vehicle's name, airframe,
//! wanted path and the fleet's names (`begin_vehicle`), whether there is a ground, and the world
//! once (`begin_world`). The 3D scene and the blueprint are drawn from these, so a wrong
//! announcement is a wrong picture even when every logged number is right. Checked against the
//! flight's own records, not against how the announcement is computed.

use nalgebra::Vector3;
use quadlab::outcome::Outcome;
use quadlab::scenario::load_scenario;
use quadlab::sim::fly;
use quadlab::telemetry::{FlightInfo, Recorder, StepRecord, TelemetryError, WorldRecord};
use quadlab::world::WorldLayout;
use std::path::Path;

/// One `begin_vehicle` call as it arrived.
#[derive(Debug)]
struct Announced {
    vehicle: usize,
    name: String,
    vehicles: Vec<String>,
    ground: bool,
    mass_kg: f64,
    reference_path: Vec<Vector3<f64>>,
    duration_s: f64,
}

/// Keeps every announcement and vehicle 0's records (time, reference position).
#[derive(Default)]
struct Capture {
    announced: Vec<Announced>,
    worlds: usize,
    records: Vec<(f64, Vector3<f64>)>,
    /// The times of the world's records.
    world_records: Vec<f64>,
}

impl Recorder for Capture {
    fn begin(&mut self, _info: &FlightInfo<'_>) -> Result<(), TelemetryError> {
        Ok(())
    }
    fn record(&mut self, r: &StepRecord) -> Result<(), TelemetryError> {
        self.records.push((r.t, r.reference.p_w));
        Ok(())
    }
    fn event(&mut self, _t: f64, _text: &str) -> Result<(), TelemetryError> {
        Ok(())
    }
    fn finish(&mut self, _outcome: &Outcome) -> Result<(), TelemetryError> {
        Ok(())
    }
    fn begin_vehicle(
        &mut self,
        vehicle: usize,
        name: &str,
        info: &FlightInfo<'_>,
    ) -> Result<(), TelemetryError> {
        self.announced.push(Announced {
            vehicle,
            name: name.to_string(),
            vehicles: info.vehicles.to_vec(),
            ground: info.ground,
            mass_kg: info.airframe.mass_kg,
            reference_path: info.reference_path.to_vec(),
            duration_s: info.duration_s,
        });
        Ok(())
    }
    fn begin_world(&mut self, _layout: &WorldLayout) -> Result<(), TelemetryError> {
        self.worlds += 1;
        Ok(())
    }
    fn record_world(&mut self, r: &WorldRecord<'_>) -> Result<(), TelemetryError> {
        self.world_records.push(r.t);
        Ok(())
    }
}

impl Capture {
    /// The times of vehicle 0's records.
    fn record_times(&self) -> Vec<f64> {
        self.records.iter().map(|(t, _)| *t).collect()
    }
}

fn flown(file: &str, overrides: &[&str]) -> Capture {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(file);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let sc = load_scenario(&path, &overrides).expect("scenario loads");
    let mut capture = Capture::default();
    fly(
        sc.flight(sc.file.seed).expect("builds"),
        &mut [&mut capture],
    )
    .expect("flies");
    capture
}

#[test]
fn the_wanted_path_drawn_is_the_reference_the_flight_logged_start_to_end() {
    // The paper's helix for 2 s, logged at 100 Hz: the drawn path must pass through the
    // logged reference at its own sample times, from t = 0 to the last instant, densely
    // enough to look like the helix (at least 20 points a second).
    let c = flown(
        "paper_helix_fuzzy.toml",
        &["duration_s=2.0", "rates.log_hz=100.0"],
    );
    assert_eq!(c.announced.len(), 1);
    let a = &c.announced[0];
    let path = &a.reference_path;
    assert!(path.len() > 40, "{} points over 2 s", path.len());
    let first = c.records.first().expect("records");
    let last = c.records.last().expect("records");
    assert!(
        (path[0] - first.1).norm() < 1e-12,
        "starts at {} not {}",
        path[0],
        first.1
    );
    assert!(
        (last.0 - a.duration_s).abs() < 1e-9,
        "last record at {}",
        last.0
    );
    let end = path[path.len() - 1];
    assert!(
        (end - last.1).norm() < 1e-12,
        "ends at {end} not {}",
        last.1
    );
    // Every drawn point lies on the logged reference at its instant (uniform in time).
    let n = path.len() - 1;
    let mut compared = 0;
    for (k, p) in path.iter().enumerate() {
        let t = a.duration_s * k as f64 / n as f64;
        if let Some((_, logged)) = c.records.iter().find(|(tr, _)| (tr - t).abs() < 1e-9) {
            assert!(
                (p - logged).norm() < 1e-12,
                "point {k} at t = {t}: {p} vs {logged}"
            );
            compared += 1;
        }
    }
    assert!(
        compared >= 20,
        "only {compared} drawn points fall on logged instants"
    );
    // The helix climbs and turns: the drawn path is not a point.
    assert!((end - path[0]).norm() > 0.1);
}

#[test]
fn a_single_vehicle_is_announced_alone_and_the_ground_as_the_scenario_has_it() {
    let air = flown("paper_helix_fuzzy.toml", &["duration_s=0.05"]);
    assert_eq!(air.announced.len(), 1);
    assert_eq!(air.announced[0].vehicle, 0);
    assert!(
        air.announced[0].vehicles.is_empty(),
        "a single vehicle has no fleet list"
    );
    assert!(
        !air.announced[0].ground,
        "the paper helix flies without a ground"
    );
    assert_eq!(
        air.worlds, 0,
        "no bodies, attachments or obstacles: no world"
    );
    let ground = flown("takeoff_landing_fuzzy.toml", &["duration_s=0.05"]);
    assert!(
        ground.announced[0].ground,
        "take-off and landing has its ground"
    );
}

#[test]
fn every_vehicle_of_a_fleet_is_announced_once_with_its_own_airframe_and_the_fleet_names() {
    // Three vehicles carrying one payload: the world (payload, ropes) is announced once.
    let c = flown("cooperative_transport_fuzzy.toml", &["duration_s=0.05"]);
    assert_eq!(c.worlds, 1);
    let names: Vec<&str> = c.announced.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(c.announced.len(), 3, "{names:?}");
    for (v, a) in c.announced.iter().enumerate() {
        assert_eq!(a.vehicle, v);
        assert_eq!(
            a.vehicles, names,
            "vehicle {v} sees the whole fleet's names"
        );
    }
    // The heavy vehicle of the mismatch campaign's fleet: a mass mismatch on one vehicle
    // reaches that vehicle's announced airframe only.
    let c = flown(
        "formation_fuzzy.toml",
        &["duration_s=0.05", "vehicle.2.mismatch.mass=1.5"],
    );
    let masses: Vec<f64> = c.announced.iter().map(|a| a.mass_kg).collect();
    assert_eq!(masses.len(), 4);
    for (v, m) in masses.iter().enumerate() {
        let expected = if v == 2 { 1.5 * masses[0] } else { masses[0] };
        assert!(
            (m - expected).abs() < 1e-12,
            "vehicle {v}: {m} kg, expected {expected}"
        );
    }
    // Each vehicle's own wanted path: the formation's offsets keep them apart.
    let starts: Vec<Vector3<f64>> = c.announced.iter().map(|a| a.reference_path[0]).collect();
    for i in 0..4 {
        for j in i + 1..4 {
            assert!(
                (starts[i] - starts[j]).norm() > 0.5,
                "paths {i} and {j} start together"
            );
        }
    }
}

#[test]
fn the_world_is_recorded_with_the_vehicle_at_the_log_rate_only() {
    // A payload on a rope, 0.5 s at 1 kHz logged at 100 Hz: the world's records (bodies,
    // ropes) come at exactly the vehicle's logged instants, not at every physics step.
    let c = flown(
        "payload_hover_fuzzy.toml",
        &["duration_s=0.5", "rates.log_hz=100.0"],
    );
    assert_eq!(c.worlds, 1);
    let vehicle = c.record_times();
    assert_eq!(vehicle.len(), 51, "0 to 0.5 s at 100 Hz");
    assert_eq!(c.world_records, vehicle);

    // A flight that ends early (here it climbs out of a 2.5 m envelope towards 3 m) logs its
    // last instant for the world too.
    let c = flown(
        "payload_hover_fuzzy.toml",
        &[
            "duration_s=5.0",
            "reference.p_w=[0.0, 0.0, 3.0]",
            "physics.envelope_radius_m=2.5",
        ],
    );
    let vehicle = c.record_times();
    let end = *vehicle.last().unwrap();
    assert!(end < 5.0, "left the envelope at {end} s");
    assert_eq!(c.world_records, vehicle);

    // And one that its controller ends (NaN in the sensors at 0.2 s: diverged at the update).
    let c = flown(
        "payload_hover_fuzzy.toml",
        &[
            "duration_s=1.0",
            r#"fault=[{ at_s = 0.205, kind = "sensor_nan" }]"#,
        ],
    );
    let vehicle = c.record_times();
    let end = *vehicle.last().unwrap();
    assert!((0.2..0.21).contains(&end), "diverged at {end} s");
    assert_eq!(c.world_records, vehicle);
}

//! No viewer at the `connect=` address: the recorder warns, leaves the viewer out, and still
//! writes the requested file. Flying on is the point: a missing viewer never fails a flight.
#![cfg(feature = "rerun")]

#[path = "rerun/synthetic_flight.rs"]
mod synthetic_flight;

use quadlab::outcome::Outcome;
use quadlab::telemetry::{FlightInfo, Recorder, RerunMode, RerunRecorder};
use std::time::Instant;

#[test]
fn absent_viewer_is_left_out_and_the_file_is_still_written() {
    // A port nobody listens on: bind one, then let it go.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("recording.rrd");
    let modes = [
        RerunMode::Connect(Some(format!("127.0.0.1:{port}"))),
        RerunMode::Save(rrd.clone()),
    ];

    let started = Instant::now();
    let mut rec = RerunRecorder::new(&modes).unwrap();
    assert_eq!(rec.live_modes(), [RerunMode::Save(rrd.clone())]);

    let airframe = synthetic_flight::airframe();
    rec.begin(&FlightInfo {
        name: "no viewer",
        airframe: &airframe,
        physics_rate_hz: 1000.0,
        log_rate_hz: 100.0,
        duration_s: 1.0,
        reference_path: &[],
        ground: false,
        vehicles: &[],
        attachments: false,
    })
    .unwrap();
    for t in synthetic_flight::times(100.0, 1.0) {
        rec.record(&synthetic_flight::record(t)).unwrap();
    }
    rec.finish(&Outcome::Completed).unwrap();
    assert!(
        started.elapsed().as_secs_f64() < 10.0,
        "an absent viewer stalled the flight for {:?}",
        started.elapsed()
    );
    let len = std::fs::metadata(&rrd).unwrap().len();
    assert!(len > 1000, "recording is only {len} bytes");
}

#[test]
fn off_and_empty_record_nothing() {
    for modes in [vec![], vec![RerunMode::Off]] {
        let mut rec = RerunRecorder::new(&modes).unwrap();
        assert!(!rec.is_enabled());
        let airframe = synthetic_flight::airframe();
        rec.begin(&FlightInfo {
            name: "off",
            airframe: &airframe,
            physics_rate_hz: 1000.0,
            log_rate_hz: 100.0,
            duration_s: 0.0,
            reference_path: &[],
            ground: true,
            vehicles: &[],
            attachments: false,
        })
        .unwrap();
        rec.record(&synthetic_flight::record(0.0)).unwrap();
        rec.finish(&Outcome::Completed).unwrap();
    }
}

#[test]
fn unwritable_file_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("no/such/dir/recording.rrd");
    match RerunRecorder::new(&[RerunMode::Save(bad.clone())]) {
        Err(e) => assert!(e.to_string().contains("no/such/dir"), "{e}"),
        Ok(_) => panic!("created {bad:?}?"),
    }
}

//! A whole 10 s flight of the bench scenario at 1 kHz, recording off (its real-time factor is
//! 10 s ÷ the time), and the same flight recorded at 100 Hz to CSV and to a saved rerun file.
//!
//! Building the flight's setup (controller, wind, trajectory) is left out of the timing; the
//! recorders' creation, every record, and their `finish` (flushing, the .rrd footer) are in it,
//! since a run pays for all of them. Each recorded flight writes a file that did not exist, the
//! last one removed untimed, as a user's first run does: overwriting the same path made every
//! iteration pay ext4 for truncating the last flight's file (which then writes the new one's
//! data out on close), a cost `quadlab run` only has with `--force`.

mod common;

use common::{scenario, setup};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, SamplingMode};
use quadlab::sim::fly;
use quadlab::telemetry::CsvRecorder;
use std::hint::black_box;
use std::time::Duration;

fn flight(c: &mut Criterion) {
    let sc = scenario(&[]);
    let dir = tempfile::tempdir().expect("a temporary directory");
    let mut g = c.benchmark_group("flight_10s");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(20)
        .measurement_time(Duration::from_secs(15));
    g.bench_function("record_off", |b| {
        b.iter_batched(
            || setup(&sc),
            |s| black_box(fly(s, &mut []).expect("no recorders")),
            BatchSize::PerIteration,
        )
    });
    let csv_path = dir.path().join("timeseries.csv");
    g.bench_function("record_csv_100hz", |b| {
        b.iter_batched(
            || fresh(&csv_path, setup(&sc)),
            |s| {
                let mut csv = CsvRecorder::new(&csv_path);
                black_box(fly(s, &mut [&mut csv]).expect("the CSV is written"))
            },
            BatchSize::PerIteration,
        )
    });
    #[cfg(feature = "rerun")]
    {
        use quadlab::telemetry::{RerunMode, RerunRecorder};
        let rrd = dir.path().join("recording.rrd");
        g.bench_function("record_rerun_save_100hz", |b| {
            b.iter_batched(
                || fresh(&rrd, setup(&sc)),
                |s| {
                    let mut rerun = RerunRecorder::new(&[RerunMode::Save(rrd.clone())])
                        .expect("the .rrd opens");
                    let result = fly(s, &mut [&mut rerun]).expect("the .rrd is written");
                    drop(rerun);
                    black_box(result)
                },
                BatchSize::PerIteration,
            )
        });
    }
    g.finish();
}

/// `setup`, once `path` (the last iteration's file) is gone.
fn fresh<T>(path: &std::path::Path, setup: T) -> T {
    match std::fs::remove_file(path) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => panic!("cannot remove {}: {e}", path.display()),
    }
    setup
}

criterion_group!(benches, flight);
criterion_main!(benches);

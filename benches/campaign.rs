//! A campaign of 200 flights of the bench scenario (10 s each, seeds derived per flight, as a
//! campaign does) through `run_scenario`, on a local rayon pool of 1 and of 2 threads: the same
//! flights, so the ratio of the two times is the parallel speed-up.
//!
//! Each flight writes its `summary.json` into a temporary directory (no CSV, no rerun), as a
//! campaign's flights do; the in-memory log and the metrics are part of every run.

mod common;

use common::{scenario, SEED};
use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use quadlab::rng::derive_seed;
use quadlab::runner::{run_scenario, RunOptions};
use rayon::prelude::*;
use std::time::Duration;

/// Flights in the campaign.
const FLIGHTS: u64 = 200;

fn campaign(c: &mut Criterion) {
    let sc = scenario(&[]);
    let dir = tempfile::tempdir().expect("a temporary directory");
    let mut g = c.benchmark_group("campaign_200");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(60));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    (0..FLIGHTS)
                        .into_par_iter()
                        .map(|i| {
                            let opts = RunOptions {
                                out_dir: dir.path().join(i.to_string()),
                                csv: false,
                                rerun: Vec::new(),
                                progress: false,
                                seed: Some(derive_seed(SEED, i)),
                            };
                            let out = run_scenario(&sc, &opts).expect("the flight runs");
                            out.summary.outcome.is_completed() as u64
                        })
                        .sum::<u64>()
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, campaign);
criterion_main!(benches);

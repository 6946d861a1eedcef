//! A campaign of 200 flights of the bench scenario (10 s each, seeds derived per flight, as a
//! campaign does) through `run_scenario`, on a local rayon pool of 1 and of 2 threads: the same
//! flights, so the ratio of the two times is the parallel speed-up.
//!
//! Each flight writes its `summary.json` into a temporary directory (no CSV, no rerun), as a
//! campaign's flights do; the in-memory log and the metrics are part of every run.
//!
//! Then the campaign's own path on one thread: flights of the standard mismatch campaign each
//! flown alone against eight at a time side by side in one rapier world.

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

    // The campaign's own path, one thread: 40 flights of the standard mismatch campaign, each
    // flown alone (`Campaign::fly`) or eight side by side in one world (`Campaign::fly_batch`,
    // what `quadlab campaign` does); the same records either way.
    let mismatch = quadlab::campaign::load_campaign(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/campaigns/standard_mismatch_fuzzy_integral.toml"),
    )
    .expect("the campaign loads");
    let indices: Vec<u64> = (0..40).collect();
    let mut g = c.benchmark_group("campaign_mismatch_40");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    g.bench_function("alone", |b| {
        b.iter(|| {
            indices
                .iter()
                .map(|&i| mismatch.fly(i).expect("flies").passed as u64)
                .sum::<u64>()
        })
    });
    g.bench_function("side_by_side", |b| {
        b.iter(|| {
            indices
                .chunks(quadlab::campaign::SIDE_BY_SIDE)
                .flat_map(|chunk| mismatch.fly_batch(chunk))
                .map(|r| r.expect("flies").passed as u64)
                .sum::<u64>()
        })
    });
    g.finish();
}

criterion_group!(benches, campaign);
criterion_main!(benches);

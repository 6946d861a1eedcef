//! `quadlab campaign`: the flights of a campaign (or of one shard) on a local thread pool, each
//! appended to `results.jsonl` the moment it lands, then the summary and plots.

use super::error::CampaignError;
use super::load::Campaign;
use super::plots::write_plots;
use super::record::FlightRecord;
use super::results::{read_results, ResultsWriter, RESULTS_FILE};
use super::shard::Shard;
use super::summary::CampaignSummary;
use crate::criteria::Criteria;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Name of the summary file.
pub const SUMMARY_FILE: &str = "summary.json";

/// How to run a campaign.
#[derive(Clone, Debug)]
pub struct CampaignOptions {
    /// Worker threads (0: one per core).
    pub jobs: usize,
    /// Number of flights instead of the file's. Flight `i` is the same flight whatever this is,
    /// so a short campaign is the start of the long one.
    pub flights: Option<u64>,
    /// Output directory.
    pub out_dir: PathBuf,
    /// Continue the results file in `out_dir`, skipping the flights it has.
    pub resume: bool,
    /// Which shard to fly.
    pub shard: Shard,
    /// Draw a progress bar (on an interactive stderr; a line every 10 % otherwise).
    pub progress: bool,
    /// Draw `histograms.png` and `success_by_factor.png` after the flights. Off, the output is
    /// `results.jsonl` and `summary.json` only (`--no-plots`), the cheapest for a big campaign
    /// or a shard whose plots nobody looks at: drawing and encoding them costs about as much as
    /// a few flights, whatever the campaign's size.
    pub plots: bool,
}

/// A finished campaign run.
#[derive(Debug)]
pub struct CampaignRun {
    /// Every record in the results file, sorted by index.
    pub records: Vec<FlightRecord>,
    /// Flights flown by this invocation.
    pub flown: usize,
    /// Flights skipped because the results file had them (`--resume`).
    pub skipped: usize,
    /// Wall-clock time of the flights, s.
    pub wall_time_s: f64,
    /// The summary written to `summary.json`.
    pub summary: CampaignSummary,
}

/// Flights a worker flies side by side in one rapier world (`Campaign::fly_batch`): rapier's
/// step costs ≈ 15 k instructions whatever the world holds plus ≈ 4 k per free vehicle, so 8
/// flights share the fixed part (BENCHMARKS.md, "Campaign flights side by side"). The results
/// are the same for any number; a larger one only delays the first results and the progress,
/// and leaves workers idle when a campaign has few flights.
pub const SIDE_BY_SIDE: usize = 8;

/// Logged records a worker holds in memory at once, at most: flights side by side each keep
/// their whole log until they end (a `StepRecord` is 1584 bytes), so long, finely logged
/// flights fly fewer side by side (≈ 80 MB a worker; a 10 s flight logged at 100 Hz has 1001
/// records, a 60 s one at 1 kHz 60 001 and flies alone).
const SIDE_BY_SIDE_RECORDS: f64 = 50_000.0;

/// How many flights each worker flies side by side: [`SIDE_BY_SIDE`], fewer when the flights'
/// logs are long ([`SIDE_BY_SIDE_RECORDS`], judged on the first flight's scenario) or when
/// there are too few flights to keep every worker busy otherwise.
fn side_by_side(campaign: &Campaign, todo: &[u64], workers: usize) -> usize {
    let records = todo
        .first()
        .and_then(|&i| campaign.scenario(i).ok())
        .map_or(1.0, |(s, _)| s.file.duration_s * s.rates.log_hz + 1.0);
    let by_memory = (SIDE_BY_SIDE_RECORDS / records).floor() as usize;
    SIDE_BY_SIDE
        .min(by_memory)
        .min(todo.len().div_ceil(workers))
        .max(1)
}

/// Runs `campaign` as `opts` say.
pub fn run_campaign(
    campaign: &Campaign,
    opts: &CampaignOptions,
) -> Result<CampaignRun, CampaignError> {
    std::fs::create_dir_all(&opts.out_dir).map_err(|source| CampaignError::Io {
        path: opts.out_dir.clone(),
        source,
    })?;
    let results_path = opts.out_dir.join(RESULTS_FILE);
    let existing = read_results(&results_path)?;
    if !opts.resume && (!existing.records.is_empty() || existing.torn) {
        return Err(CampaignError::Usage(format!(
            "{} already holds results: pass --resume to continue it, or --out for a new directory",
            results_path.display()
        )));
    }
    let mut done = BTreeSet::new();
    for r in &existing.records {
        if r.seed != campaign.flight_seed(r.index) || !opts.shard.contains(r.index) {
            return Err(CampaignError::Usage(format!(
                "{}: flight {} (seed {}) does not belong to shard {} of {}; resume it with the \
                 campaign and --shard it was started with",
                results_path.display(),
                r.index,
                r.seed,
                opts.shard,
                campaign.path.display()
            )));
        }
        done.insert(r.index);
    }
    let flights = opts.flights.unwrap_or(campaign.file.flights);
    let todo: Vec<u64> = (0..flights)
        .filter(|i| opts.shard.contains(*i) && !done.contains(i))
        .collect();
    let writer = ResultsWriter::open(&results_path, existing.complete_len)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()
        .map_err(|e| CampaignError::Usage(format!("--jobs {}: {e}", opts.jobs)))?;
    let progress = Progress::new(opts.progress, todo.len());
    let started = Instant::now();
    let side_by_side = side_by_side(campaign, &todo, pool.current_num_threads());
    pool.install(|| {
        todo.par_chunks(side_by_side)
            .with_max_len(1)
            .try_for_each(|chunk| {
                for record in campaign.fly_batch(chunk) {
                    let record = record?;
                    writer.append(&record)?;
                    progress.tick(record.passed);
                }
                Ok::<(), CampaignError>(())
            })
    })?;
    progress.finish();
    let wall_time_s = started.elapsed().as_secs_f64();
    let mut records = read_results(&results_path)?.records;
    records.sort_by_key(|r| r.index);
    let summary = if opts.plots {
        write_report(&opts.out_dir, &records, Some(&campaign.file.criteria))?
    } else {
        write_summary(&opts.out_dir, &records)?
    };
    Ok(CampaignRun {
        records,
        flown: todo.len(),
        skipped: done.len(),
        wall_time_s,
        summary,
    })
}

/// Writes `summary.json` and the plots of `records` (sorted) into `dir`; the plots draw the
/// `criteria`'s thresholds when given (`merge` has no campaign file, hence none).
pub fn write_report(
    dir: &Path,
    records: &[FlightRecord],
    criteria: Option<&Criteria>,
) -> Result<CampaignSummary, CampaignError> {
    let summary = write_summary(dir, records)?;
    if !records.is_empty() {
        write_plots(dir, records, &summary, criteria)?;
    }
    Ok(summary)
}

/// Writes `summary.json` of `records` (sorted) into `dir`, without the plots.
pub fn write_summary(
    dir: &Path,
    records: &[FlightRecord],
) -> Result<CampaignSummary, CampaignError> {
    let summary = CampaignSummary::new(records);
    let path = dir.join(SUMMARY_FILE);
    let mut text = serde_json::to_string_pretty(&summary).map_err(|e| CampaignError::Run {
        index: 0,
        message: format!("summary: {e}"),
    })?;
    text.push('\n');
    std::fs::write(&path, text).map_err(|source| CampaignError::Io { path, source })?;
    Ok(summary)
}

/// Flights done against flights to do: a bar with an ETA on a terminal, a line per tenth
/// otherwise (logs of a batch job).
struct Progress {
    bar: Option<ProgressBar>,
    lines: bool,
    total: usize,
    done: AtomicUsize,
    passed: AtomicUsize,
}

impl Progress {
    fn new(enabled: bool, total: usize) -> Progress {
        let terminal = std::io::stderr().is_terminal();
        let bar = (enabled && terminal).then(|| {
            let bar = ProgressBar::new(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} flights [{bar:40}] {pos}/{len}, {msg}, elapsed {elapsed}, eta {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        });
        Progress {
            bar,
            lines: enabled && !terminal,
            total,
            done: AtomicUsize::new(0),
            passed: AtomicUsize::new(0),
        }
    }

    /// One more flight landed; `passed` says whether it met the criteria.
    fn tick(&self, passed: bool) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        let p = self
            .passed
            .fetch_add(usize::from(passed), Ordering::Relaxed)
            + usize::from(passed);
        let passing = format!("{p} passed ({:.0} %)", 100.0 * p as f64 / n as f64);
        if let Some(bar) = &self.bar {
            bar.set_message(passing);
            bar.inc(1);
        } else if self.lines
            && self.total > 0
            && (n * 10 / self.total) > ((n - 1) * 10 / self.total)
        {
            eprintln!("flights {n}/{}, {passing}", self.total);
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::load_campaign;

    fn standard(overrides: &[&str]) -> Campaign {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/campaigns/standard_mismatch_fuzzy_integral.toml");
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        load_campaign(&path)
            .unwrap()
            .with_overrides(&overrides)
            .unwrap()
    }

    #[test]
    fn workers_fly_eight_side_by_side_unless_the_logs_are_long_or_the_flights_few() {
        let todo: Vec<u64> = (0..1000).collect();
        let c = standard(&[]);
        assert_eq!(side_by_side(&c, &todo, 2), 8, "10 s at 100 Hz");
        assert_eq!(side_by_side(&c, &todo[..10], 2), 5, "10 flights, 2 workers");
        assert_eq!(side_by_side(&c, &todo[..1], 2), 1);
        let fine = standard(&["duration_s=10.0", "rates.log_hz=1000.0"]);
        assert_eq!(side_by_side(&fine, &todo, 2), 4, "10 001 records a flight");
        let long = standard(&["duration_s=60.0", "rates.log_hz=1000.0"]);
        assert_eq!(side_by_side(&long, &todo, 2), 1, "60 001 records a flight");
    }
}

//! The `quadlab` command line. Exit codes: 0 success, 1 a flight that did not complete (or an
//! output that could not be written), 2 bad input (nothing is written then). A campaign whose
//! flights fail still exits 0: its result is the success rate it prints.

use anyhow::Result;
use clap::{Parser, Subcommand};
use quadlab::actuation::Mixer;
use quadlab::airframe::load_airframe;
use quadlab::campaign::{
    format_campaign_table, load_campaign, merge_results, run_campaign, CampaignError,
    CampaignOptions, Shard,
};
use quadlab::report::{run_paper_with, PaperOptions, ReportError};
use quadlab::runner::{format_summary_table, run_scenario, RunOptions};
use quadlab::scenario::load_scenario;
use quadlab::sim::FlightResult;
use quadlab::telemetry::RerunMode;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// quadlab — fly quadrotor controllers in a rapier3d simulation and measure how well and how
/// robustly they work.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fly one scenario: prints a summary table and writes summary.json, timeseries.csv and
    /// (with rerun saving on) recording.rrd into the run directory.
    Run {
        /// Scenario TOML file (see scenarios/README.md).
        #[arg(
            required_unless_present = "from_campaign",
            conflicts_with = "from_campaign"
        )]
        scenario: Option<PathBuf>,
        /// Fly flight `--index` of this campaign file exactly as the campaign flies it (same
        /// sampled values, same seed), with the full outputs of a run.
        #[arg(long, value_name = "FILE", requires = "index")]
        from_campaign: Option<PathBuf>,
        /// Flight index for `--from-campaign`.
        #[arg(long, requires = "from_campaign")]
        index: Option<u64>,
        /// Run directory (default: runs/<scenario name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scenario value before validation, e.g. `--set controller.kind=bsmc`,
        /// `--set duration_s=5`, `--set wind.0.peak_w=[3,0,0]`. Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Where the rerun recording goes: off, save (recording.rrd in the run directory),
        /// save=PATH, spawn (start a viewer), connect or connect=ADDR. Repeatable (save and
        /// spawn together). Default: the scenario's `outputs.rerun`.
        #[arg(long, value_name = "MODE")]
        rerun: Vec<RerunMode>,
        /// Fly with this seed instead of the scenario's.
        #[arg(long)]
        seed: Option<u64>,
        /// Do not draw a progress bar.
        #[arg(long)]
        no_progress: bool,
    },
    /// Run a Monte Carlo campaign (see scenarios/CAMPAIGNS.md): flights in parallel, each
    /// appended to results.jsonl as it lands; then summary.json, histograms.png and
    /// success_by_factor.png in the output directory.
    Campaign {
        /// Campaign TOML file.
        campaign: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long, default_value_t = 0)]
        jobs: usize,
        /// Number of flights instead of the file's (flight i is the same either way).
        #[arg(long)]
        flights: Option<u64>,
        /// Output directory (default: runs/campaigns/<name>, plus shard-K-of-N when sharded).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue the results file in the output directory, skipping flights it holds.
        #[arg(long)]
        resume: bool,
        /// Fly only shard K of N (1-based): flights i with i mod N = K − 1.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Do not draw a progress bar.
        #[arg(long)]
        no_progress: bool,
    },
    /// Join campaign results files (shards, interrupted runs) into OUT/results.jsonl, sorted
    /// by index, with summary.json and plots.
    Merge {
        /// Output directory.
        out: PathBuf,
        /// results.jsonl files.
        #[arg(required = true)]
        results: Vec<PathBuf>,
    },
    /// Reproduce the paper: STEP and HELIX × BSMC and fuzzy BSMC, plus the ideal-actuator and
    /// gyro-sign side studies; writes report.md, PNG/SVG figures and one directory per run.
    /// Exits 0 whatever the verdicts say (they are measurements) and prints them.
    Paper {
        /// Output directory.
        #[arg(long, default_value = "runs/paper")]
        out: PathBuf,
        /// Directory holding paper_*.toml (default: the scenarios/ of this source tree).
        #[arg(long)]
        scenarios: Option<PathBuf>,
        /// Also copy the README figures and README_SECTION.md into this directory (give it
        /// relative to the README, e.g. scenarios/paper_figures).
        #[arg(long, value_name = "DIR")]
        readme_figures: Option<PathBuf>,
        /// Do not write timeseries.csv for each run.
        #[arg(long)]
        no_csv: bool,
    },
    /// Validate scenario files without flying them (exit 2 on the first bad one). A `.urdf`
    /// file is checked as an airframe on its own: loaded, and its rotors mixed.
    Check {
        /// Scenario TOML files, or URDF airframes (`.urdf`).
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
        /// Sidecar TOML for the URDF files given (rotors and coefficients of a URDF without a
        /// `<quadlab>` element).
        #[arg(long)]
        sidecar: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn bad_input(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(2)
}

/// Exit 2 for a campaign error that is the user's input, 1 for I/O and internal ones.
fn campaign_error(e: CampaignError) -> Result<ExitCode> {
    if e.is_bad_input() {
        Ok(bad_input(e))
    } else {
        Err(e.into())
    }
}

fn is_urdf(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}

/// What `check` does with a scenario's airframe, for a URDF alone: load it and build its mixer.
/// The warnings on success, the message (naming the file) on failure.
fn check_airframe(path: &Path, sidecar: Option<&Path>) -> Result<Vec<String>, String> {
    let loaded = load_airframe(path, sidecar).map_err(|e| e.to_string())?;
    Mixer::new(&loaded.model).map_err(|e| format!("{}: rotor mixing: {e}", path.display()))?;
    Ok(loaded.warnings)
}

fn dispatch(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run {
            scenario,
            from_campaign,
            index,
            out,
            overrides,
            rerun,
            seed,
            no_progress,
        } => {
            let campaign = match &from_campaign {
                Some(path) => match load_campaign(path) {
                    Ok(c) => Some(c),
                    Err(e) => return Ok(bad_input(e)),
                },
                None => None,
            };
            let (scenario, flight) = match (&campaign, scenario, index) {
                (Some(c), _, Some(i)) => {
                    if !overrides.is_empty() || seed.is_some() {
                        return Ok(bad_input(
                            "--from-campaign flies the campaign's flight as it is: no --set or --seed",
                        ));
                    }
                    match c.scenario(i) {
                        Ok((s, params)) => (s, Some((i, params))),
                        Err(e) => return Ok(bad_input(e)),
                    }
                }
                (_, Some(path), _) => match load_scenario(&path, &overrides) {
                    Ok(s) => (s, None),
                    Err(e) => return Ok(bad_input(e)),
                },
                _ => {
                    return Ok(bad_input(
                        "give a scenario file or --from-campaign FILE --index N",
                    ))
                }
            };
            for w in &scenario.warnings {
                eprintln!("warning: {w}");
            }
            let rerun = if rerun.is_empty() {
                vec![scenario.file.outputs.rerun.clone()]
            } else {
                rerun
            };
            let out_dir = out
                .or_else(|| match (&campaign, &flight) {
                    (Some(c), Some((i, _))) => Some(
                        PathBuf::from("runs/campaigns")
                            .join(&c.name)
                            .join(format!("flight-{i}")),
                    ),
                    _ => None,
                })
                .or_else(|| scenario.file.outputs.dir.clone().map(PathBuf::from))
                .unwrap_or_else(|| PathBuf::from("runs").join(&scenario.name));
            let seed = match (&campaign, &flight) {
                (Some(c), Some((i, _))) => Some(c.flight_seed(*i)),
                _ => seed,
            };
            let opts = RunOptions {
                out_dir: out_dir.clone(),
                csv: scenario.file.outputs.csv,
                rerun,
                progress: !no_progress,
                seed,
            };
            let output = run_scenario(&scenario, &opts)?;
            print!("{}", format_summary_table(&output.summary));
            if let (Some(c), Some((i, params))) = (&campaign, flight) {
                let s = &output.summary;
                let result = FlightResult {
                    outcome: s.outcome.clone(),
                    t_end: s.t_end_s,
                    stats: s.stats.clone(),
                };
                let record = c.record(i, params, &result, &s.metrics);
                let path = out_dir.join("campaign_record.json");
                std::fs::write(&path, record.to_line())
                    .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
                println!(
                    "campaign   {} flight {i}: {}",
                    c.name,
                    if record.passed {
                        "passed".to_string()
                    } else {
                        format!("failed ({})", record.reasons.join("; "))
                    }
                );
            }
            println!("outputs    {}", out_dir.display());
            Ok(if output.summary.outcome.is_completed() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Command::Campaign {
            campaign,
            jobs,
            flights,
            out,
            resume,
            shard,
            no_progress,
        } => {
            let shard = match shard.as_deref().map(str::parse::<Shard>).transpose() {
                Ok(s) => s,
                Err(e) => return Ok(bad_input(e)),
            };
            let campaign = match load_campaign(&campaign) {
                Ok(c) => c,
                Err(e) => return Ok(bad_input(e)),
            };
            if flights == Some(0) {
                return Ok(bad_input("--flights must be ≥ 1"));
            }
            let out_dir = out.unwrap_or_else(|| {
                let dir = PathBuf::from("runs/campaigns").join(&campaign.name);
                match shard {
                    Some(s) => dir.join(format!("shard-{}-of-{}", s.k, s.count)),
                    None => dir,
                }
            });
            let opts = CampaignOptions {
                jobs,
                flights,
                out_dir: out_dir.clone(),
                resume,
                shard: shard.unwrap_or(Shard::ALL),
                progress: !no_progress,
            };
            let run = match run_campaign(&campaign, &opts) {
                Ok(r) => r,
                Err(e) => return campaign_error(e),
            };
            println!(
                "campaign   {} ({}), shard {}, {} flights in the results ({} flown now, {} resumed)",
                campaign.name,
                campaign.path.display(),
                opts.shard,
                run.records.len(),
                run.flown,
                run.skipped
            );
            print!("{}", format_campaign_table(&run.summary));
            println!(
                "time       {:.1} s wall for {} flights ({:.3} s per flight, {} jobs)",
                run.wall_time_s,
                run.flown,
                run.wall_time_s / run.flown.max(1) as f64,
                if jobs == 0 {
                    rayon::current_num_threads()
                } else {
                    jobs
                }
            );
            println!("outputs    {}", out_dir.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Merge { out, results } => match merge_results(&out, &results) {
            Ok((records, summary)) => {
                println!(
                    "merged     {} flights from {} files",
                    records.len(),
                    results.len()
                );
                print!("{}", format_campaign_table(&summary));
                println!("outputs    {}", out.display());
                Ok(ExitCode::SUCCESS)
            }
            Err(e) => campaign_error(e),
        },
        Command::Paper {
            out,
            scenarios,
            readme_figures,
            no_csv,
        } => {
            let mut opts = PaperOptions::new(out);
            if let Some(dir) = scenarios {
                opts.scenario_dir = dir;
            }
            opts.csv = !no_csv;
            opts.readme_figures_dir = readme_figures;
            let report = match run_paper_with(&opts) {
                Ok(r) => r,
                Err(ReportError::Scenario(e)) => return Ok(bad_input(e)),
                Err(e) => return Err(e.into()),
            };
            for v in &report.verdicts {
                println!(
                    "{:<6} {:<32} {}",
                    v.manoeuvre,
                    v.claim,
                    if v.holds { "holds" } else { "DOES NOT HOLD" }
                );
                for e in &v.evidence {
                    println!("         {e}");
                }
            }
            println!(
                "{} flights in {:.1} s, report and figures in {:.1} s total",
                report.runs.len(),
                report.flight_wall_time_s,
                report.wall_time_s
            );
            println!("report     {}", report.report_path.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Check { scenarios, sidecar } => {
            for path in &scenarios {
                let checked = if is_urdf(path) {
                    check_airframe(path, sidecar.as_deref())
                } else {
                    load_scenario(path, &[])
                        .map(|s| s.warnings)
                        .map_err(|e| e.to_string())
                };
                match checked {
                    Ok(warnings) => {
                        println!("ok       {}", path.display());
                        for w in &warnings {
                            println!("warning  {}: {w}", path.display());
                        }
                    }
                    Err(e) => return Ok(bad_input(e)),
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

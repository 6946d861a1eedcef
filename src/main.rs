//! The `quadlab` command line. Exit codes: 0 success, 1 a flight that did not complete (or an
//! output that could not be written), 2 bad input (nothing is written then), 3 a flight that
//! completed but failed one of its scenario's `[criteria]`. A campaign whose flights fail still
//! exits 0: its result is the success rate it prints.
//!
//! Everything printed goes through [`say!`], which ignores a closed stdout: `quadlab run … |
//! head -1` ends quietly with the run's own exit code instead of panicking on a broken pipe.

use anyhow::Result;
use clap::{Parser, Subcommand};
use quadlab::actuation::Mixer;
use quadlab::airframe::load_airframe;
use quadlab::campaign::{
    format_campaign_table, format_success_line, load_campaign, merge_results, run_campaign,
    shard_from_env, CampaignError, CampaignOptions, Shard,
};
use quadlab::league::{format_league_markdown, parse_entries, run_league, LeagueOptions};
use quadlab::report::{run_paper_with, PaperOptions, ReportError};
use quadlab::runner::{
    check_overwrite, default_run_dir, format_criteria, format_summary_table, readable,
    run_scenario, RunOptions,
};
use quadlab::scenario::load_scenario;
use quadlab::sim::FlightResult;
use quadlab::telemetry::RerunMode;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// mimalloc instead of the system's: rapier allocates and frees aligned buffers every step and
/// the rerun encoder a chunk's worth of small ones; measured (BENCHMARKS.md) −3.5 % wall on the
/// bench scenario's `quadlab run`, −5 % with a recording. No result depends on it.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// `print!` that ignores a closed stdout (a reader that has gone, as `head -1`): the run's
/// files are written and its exit code stands either way.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}

/// [`say!`] with a newline.
macro_rules! sayln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// Exit code of a completed flight that failed one of its scenario's criteria.
const EXIT_CRITERIA_FAILED: u8 = 3;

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
        /// Log (CSV, rerun, metrics) at this rate instead of the scenario's, Hz: the same as
        /// `--set rates.log_hz=HZ`. 100 makes a 20 s paper run ≈ 10× smaller; chattering at
        /// the physics rate is then no longer visible in the logs or metrics.
        #[arg(long, value_name = "HZ")]
        log_hz: Option<f64>,
        /// Do not write timeseries.csv.
        #[arg(long)]
        no_csv: bool,
        /// Overwrite a run directory that holds the outputs of a different flight (another
        /// scenario file, other overrides or another seed).
        #[arg(long)]
        force: bool,
        /// Directory holding ROS packages, searched for the airframe's `package://` meshes
        /// before the scenario's `airframe.package_path` and `ROS_PACKAGE_PATH`; the same as
        /// `--set airframe.package_path=[DIR, …]` (relative to the current directory). Repeatable.
        #[arg(long, value_name = "DIR")]
        package_path: Vec<PathBuf>,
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
        /// Fly only shard K of N (1-based): flights i with i mod N = K − 1. `auto` reads K and N
        /// from a Slurm job array (SLURM_ARRAY_TASK_ID, _MIN, _MAX) or a Kubernetes Indexed Job
        /// (JOB_COMPLETION_INDEX, with QUADLAB_SHARD_COUNT set to the Job's completions).
        #[arg(long, value_name = "K/N|auto")]
        shard: Option<String>,
        /// Do not draw a progress bar.
        #[arg(long)]
        no_progress: bool,
        /// List the worst flights even when they passed.
        #[arg(long)]
        verbose: bool,
        /// Write results.jsonl and summary.json only, without histograms.png and
        /// success_by_factor.png (a campaign writes no per-flight files either way; reflow one
        /// with `run --from-campaign FILE --index N` for its CSV and recording).
        #[arg(long)]
        no_plots: bool,
    },
    /// Fly the same sampled flights of a campaign (identical seeds and mismatch draws) with
    /// every listed controller, and compare them in one table: success rate with its Wilson
    /// interval, p50/p95 of RMS and final error, chattering, saturation, wall time per flight.
    /// Writes league.md, league.json, league.png and one campaign run per controller.
    League {
        /// Campaign TOML file.
        campaign: PathBuf,
        /// Comma-separated: registered kinds (`fuzzy_bsmc,bsmc,pid,se3`) or TOML files holding
        /// a `[controller]` table (`scenarios/controllers/fuzzy_bsmc_integral.toml`).
        #[arg(long, required = true)]
        controllers: String,
        /// Worker threads (default: one per core).
        #[arg(long, default_value_t = 0)]
        jobs: usize,
        /// Flights per controller instead of the campaign's.
        #[arg(long)]
        flights: Option<u64>,
        /// Output directory (default: runs/league/<campaign name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Join campaign results files (shards, interrupted runs) into OUT/results.jsonl, sorted
    /// by index, with summary.json and plots.
    Merge {
        /// Output directory.
        out: PathBuf,
        /// results.jsonl files.
        #[arg(required = true)]
        results: Vec<PathBuf>,
        /// List the worst flights even when they passed.
        #[arg(long)]
        verbose: bool,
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
    /// Show an airframe as it will fly: merged mass, centre of mass, inertia and principal
    /// axes, rotors relative to the CoM, arm lengths, allocation matrix, hover speed, T/W,
    /// motor model, warnings. FILE is a URDF (with --sidecar) or a scenario (with --set; then
    /// the airframe is shown with the scenario's mismatch applied and the nominal one beside).
    Inspect {
        /// URDF airframe (`.urdf`) or scenario TOML.
        file: PathBuf,
        /// Sidecar TOML for a URDF (rotors and coefficients of a URDF without `<quadlab>`).
        #[arg(long)]
        sidecar: Option<PathBuf>,
        /// Override a scenario value first (as for `run`). Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Directory holding ROS packages, searched for `package://` meshes before
        /// `ROS_PACKAGE_PATH`. Repeatable.
        #[arg(long, value_name = "DIR")]
        package_path: Vec<PathBuf>,
        /// Print JSON (the `airframe` section of summary.json) instead of text.
        #[arg(long)]
        json: bool,
        /// For a URDF: `<collision>` meshes skipped (default) or simulated as convex hulls
        /// (`convex_hull`), as a scenario's `airframe.mesh_collision` says.
        #[arg(long, value_name = "skip|convex_hull", value_parser = parse_mesh_collision)]
        mesh_collision: Option<quadlab::airframe::MeshCollision>,
    },
    /// Validate scenario files without flying them (exit 2 on the first bad one). A `.urdf`
    /// file is checked as an airframe on its own: loaded, and its rotors mixed. A campaign file
    /// (one with a `base` key) is checked as a campaign: its fields and criteria, its base
    /// scenario, every sampled key against the scenario schema, and `--samples` draws.
    Check {
        /// Scenario or campaign TOML files, or URDF airframes (`.urdf`).
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
        /// For campaign files: draw the values of flights 0..N and validate each scenario
        /// without flying it (a dry run of the campaign's sampling).
        #[arg(long, value_name = "N", default_value_t = 1)]
        samples: u64,
        /// Sidecar TOML for the URDF files given (rotors and coefficients of a URDF without a
        /// `<quadlab>` element).
        #[arg(long)]
        sidecar: Option<PathBuf>,
        /// Directory holding ROS packages, searched for the airframe's `package://` meshes
        /// before the scenario's `airframe.package_path` and `ROS_PACKAGE_PATH`; the same as
        /// `--set airframe.package_path=[DIR, …]` (relative to the current directory). Repeatable.
        #[arg(long, value_name = "DIR")]
        package_path: Vec<PathBuf>,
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

/// `--shard K/N`, or `auto`: the shard the cluster scheduler gave this task (said on stderr).
fn parse_shard(arg: &str) -> Result<Shard, CampaignError> {
    if arg.trim() != "auto" {
        return arg.parse();
    }
    let scheduled = shard_from_env(|name| std::env::var(name).ok())?;
    eprintln!(
        "shard      {} from the {} ({})",
        scheduled.shard, scheduled.scheduler, scheduled.source
    );
    Ok(scheduled.shard)
}

/// `--package-path DIR …` as the scenario override it stands for (the scenario layer resolves
/// command-line paths against the current directory).
fn package_path_override(dirs: &[PathBuf]) -> String {
    let list = dirs
        .iter()
        .map(|d| toml::Value::String(d.to_string_lossy().into_owned()))
        .collect();
    format!("airframe.package_path={}", toml::Value::Array(list))
}

fn parse_mesh_collision(arg: &str) -> Result<quadlab::airframe::MeshCollision, String> {
    match arg {
        "skip" => Ok(quadlab::airframe::MeshCollision::Skip),
        "convex_hull" | "convex-hull" => Ok(quadlab::airframe::MeshCollision::ConvexHull),
        other => Err(format!("{other:?}: expected skip or convex_hull")),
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

/// `quadlab inspect`: the airframe of a URDF (standard gravity, motor model not yet chosen) or
/// of a scenario (its gravity, motors and mismatch).
fn inspect(
    file: &Path,
    sidecar: Option<&Path>,
    overrides: &[String],
    package_path: &[PathBuf],
    mesh_collision: Option<quadlab::airframe::MeshCollision>,
    json: bool,
) -> Result<ExitCode> {
    use quadlab::inspect::{render, AirframeReport, AirframeSummary};
    let packages = quadlab::airframe::PackagePath::with_environment(package_path);
    if is_urdf(file) {
        if !overrides.is_empty() {
            return Ok(bad_input(format!(
                "{}: --set applies to a scenario, not to a URDF",
                file.display()
            )));
        }
        let options = quadlab::airframe::LoadOptions {
            package_path: packages,
            mesh_collision: mesh_collision.unwrap_or_default(),
        };
        let loaded = match quadlab::airframe::load_airframe_with(file, sidecar, &options) {
            Ok(l) => l,
            Err(e) => return Ok(bad_input(e)),
        };
        if let Err(e) = Mixer::new(&loaded.model) {
            return Ok(bad_input(format!("{}: rotor mixing: {e}", file.display())));
        }
        let report = AirframeReport::new(&loaded.model, quadlab::STANDARD_GRAVITY, None);
        if json {
            sayln!("{}", serde_json::to_string_pretty(&report)?);
        } else {
            say!("{}", render(&report, &loaded.warnings));
        }
        return Ok(ExitCode::SUCCESS);
    }
    if sidecar.is_some() {
        return Ok(bad_input(format!(
            "{}: --sidecar applies to a URDF; for a scenario use --set airframe.sidecar=PATH",
            file.display()
        )));
    }
    // On a scenario both flags stand for the overrides they name.
    let mut overrides = overrides.to_vec();
    if !package_path.is_empty() {
        overrides.push(package_path_override(package_path));
    }
    if let Some(m) = mesh_collision {
        overrides.push(format!(
            "airframe.mesh_collision={}",
            toml::Value::try_from(m)?
        ));
    }
    let scenario = match load_scenario(file, &overrides) {
        Ok(s) => s,
        Err(e) => return Ok(bad_input(e)),
    };
    let summary = match AirframeSummary::of_scenario(&scenario) {
        Ok(s) => s,
        Err(e) => return Ok(bad_input(format!("{}: mismatch: {e}", file.display()))),
    };
    if json {
        sayln!("{}", serde_json::to_string_pretty(&summary)?);
        return Ok(ExitCode::SUCCESS);
    }
    if summary.mismatch_applied {
        sayln!("as flown by the plant ([mismatch] applied):");
        say!("{}", render(&summary.flown, &scenario.warnings));
        sayln!("\nnominal (the controller's model):");
        say!("{}", render(&summary.nominal, &[]));
    } else {
        say!("{}", render(&summary.flown, &scenario.warnings));
    }
    Ok(ExitCode::SUCCESS)
}

/// A campaign file is a TOML table with a `base` key and no `airframe`: the one key every
/// campaign has and no scenario has. Anything else (including a file that does not parse) is
/// checked as a scenario, whose loader reports what is wrong with it.
fn is_campaign_file(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|text| text.parse::<toml::Table>().ok())
        .is_some_and(|t| t.contains_key("base") && !t.contains_key("airframe"))
}

/// What `check` does with a campaign: load it (its fields, criteria, base scenario with `[set]`
/// and every sampled key, see [`load_campaign`]), then draw flights `0..samples` and validate
/// each one's scenario without flying it. A description of what was checked, or the message.
fn check_campaign(path: &Path, samples: u64) -> Result<(String, Vec<String>), String> {
    let campaign = load_campaign(path).map_err(|e| e.to_string())?;
    let mut redraws = 0;
    for i in 0..samples {
        let (_, params) = campaign.scenario(i).map_err(|e| e.to_string())?;
        redraws += params.redraws;
    }
    let redrawn = if redraws > 0 {
        format!(", {redraws} draws rejected and redrawn")
    } else {
        String::new()
    };
    Ok((
        format!(
            " (campaign: base {}, {} sampled keys; flights 0..{samples} drawn and valid{redrawn}, none flown)",
            campaign.base_path.display(),
            campaign.file.sample.len(),
        ),
        Vec::new(),
    ))
}

fn dispatch(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run {
            scenario,
            from_campaign,
            index,
            out,
            mut overrides,
            rerun,
            seed,
            log_hz,
            no_csv,
            force,
            no_progress,
            package_path,
        } => {
            if !package_path.is_empty() {
                overrides.push(package_path_override(&package_path));
            }
            let campaign = match &from_campaign {
                Some(path) => match load_campaign(path) {
                    Ok(c) => Some(c),
                    Err(e) => return Ok(bad_input(e)),
                },
                None => None,
            };
            if let Some(hz) = log_hz {
                overrides.push(format!("rates.log_hz={hz:?}"));
            }
            let (scenario, flight) = match (&campaign, scenario, index) {
                (Some(c), _, Some(i)) => {
                    if !overrides.is_empty() || seed.is_some() {
                        return Ok(bad_input(
                            "--from-campaign flies the campaign's flight as it is: no --set, --log-hz or --seed",
                        ));
                    }
                    match c.scenario(i) {
                        // A campaign flight is judged by the campaign's criteria (the
                        // `campaign … passed/failed` line), not by its base scenario's.
                        Ok((mut s, params)) => {
                            s.file.criteria = None;
                            (s, Some((i, params)))
                        }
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
                .unwrap_or_else(|| default_run_dir(&scenario, seed));
            let seed = match (&campaign, &flight) {
                (Some(c), Some((i, _))) => Some(c.flight_seed(*i)),
                _ => seed,
            };
            if let Err(e) = check_overwrite(
                &out_dir,
                &scenario,
                seed.unwrap_or(scenario.file.seed),
                force,
            ) {
                return Ok(bad_input(e));
            }
            for w in &scenario.warnings {
                eprintln!("warning: {w}");
            }
            let opts = RunOptions {
                out_dir: out_dir.clone(),
                csv: scenario.file.outputs.csv && !no_csv,
                rerun,
                progress: !no_progress,
                seed,
            };
            let output = run_scenario(&scenario, &opts)?;
            say!("{}", format_summary_table(&output.summary));
            if let (Some(c), Some((i, params))) = (&campaign, flight) {
                let s = &output.summary;
                let result = FlightResult {
                    outcome: s.outcome.clone(),
                    t_end: s.t_end_s,
                    stats: s.stats.clone(),
                    vehicles: Vec::new(),
                    separations: Vec::new(),
                    bodies_final_p_w: Vec::new(),
                };
                let record = c.record(i, params, &result, &s.metrics);
                let path = out_dir.join("campaign_record.json");
                std::fs::write(&path, record.to_line())
                    .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
                sayln!(
                    "campaign   {} flight {i}: {}",
                    c.name,
                    if record.passed {
                        "passed".to_string()
                    } else {
                        format!("failed ({})", record.reasons.join("; "))
                    }
                );
            }
            sayln!("outputs    {}", out_dir.display());
            say!("{}", format_criteria(&output.summary));
            Ok(if !output.summary.outcome.is_completed() {
                ExitCode::from(1)
            } else if output.summary.passed() == Some(false) {
                ExitCode::from(EXIT_CRITERIA_FAILED)
            } else {
                ExitCode::SUCCESS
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
            verbose,
            no_plots,
        } => {
            let shard = match shard.as_deref().map(parse_shard).transpose() {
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
                plots: !no_plots,
            };
            let run = match run_campaign(&campaign, &opts) {
                Ok(r) => r,
                Err(e) => return campaign_error(e),
            };
            let shard_text = if opts.shard == Shard::ALL {
                String::new()
            } else {
                format!(", shard {}", opts.shard)
            };
            sayln!(
                "campaign   {} ({}){shard_text}, {} flights in the results ({} flown now, {} resumed)",
                campaign.name,
                campaign.path.display(),
                run.records.len(),
                run.flown,
                run.skipped
            );
            say!("{}", format_campaign_table(&run.summary, verbose));
            sayln!(
                "time       {} s wall for {} flights ({} s per flight, {} jobs)",
                readable(run.wall_time_s),
                run.flown,
                readable(run.wall_time_s / run.flown.max(1) as f64),
                if jobs == 0 {
                    rayon::current_num_threads()
                } else {
                    jobs
                }
            );
            sayln!("outputs    {}", out_dir.display());
            say!("{}", format_success_line(&run.summary));
            Ok(ExitCode::SUCCESS)
        }
        Command::League {
            campaign,
            controllers,
            jobs,
            flights,
            out,
        } => {
            let campaign = match load_campaign(&campaign) {
                Ok(c) => c,
                Err(e) => return Ok(bad_input(e)),
            };
            if flights == Some(0) {
                return Ok(bad_input("--flights must be ≥ 1"));
            }
            let entries = match parse_entries(&controllers) {
                Ok(e) => e,
                Err(e) => return Ok(bad_input(e)),
            };
            let out_dir = out.unwrap_or_else(|| PathBuf::from("runs/league").join(&campaign.name));
            let opts = LeagueOptions {
                jobs,
                flights,
                out_dir: out_dir.clone(),
            };
            let league = match run_league(&campaign, &entries, &opts) {
                Ok(l) => l,
                Err(e) => return campaign_error(e),
            };
            say!("{}", format_league_markdown(&league));
            sayln!("outputs    {}", out_dir.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Merge {
            out,
            results,
            verbose,
        } => match merge_results(&out, &results) {
            Ok((records, summary)) => {
                sayln!(
                    "merged     {} flights from {} files",
                    records.len(),
                    results.len()
                );
                say!("{}", format_campaign_table(&summary, verbose));
                sayln!("outputs    {}", out.display());
                say!("{}", format_success_line(&summary));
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
                sayln!(
                    "{:<6} {:<32} {}",
                    v.manoeuvre,
                    v.claim,
                    if v.holds { "holds" } else { "DOES NOT HOLD" }
                );
                for e in &v.evidence {
                    sayln!("         {e}");
                }
            }
            sayln!(
                "{} flights in {:.1} s, report and figures in {:.1} s total",
                report.runs.len(),
                report.flight_wall_time_s,
                report.wall_time_s
            );
            sayln!("report     {}", report.report_path.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Inspect {
            file,
            sidecar,
            overrides,
            package_path,
            json,
            mesh_collision,
        } => inspect(
            &file,
            sidecar.as_deref(),
            &overrides,
            &package_path,
            mesh_collision,
            json,
        ),
        Command::Check {
            scenarios,
            sidecar,
            samples,
            package_path,
        } => {
            let overrides: Vec<String> = if package_path.is_empty() {
                Vec::new()
            } else {
                vec![package_path_override(&package_path)]
            };
            for path in &scenarios {
                let checked = if is_urdf(path) {
                    check_airframe(path, sidecar.as_deref()).map(|w| (String::new(), w))
                } else if is_campaign_file(path) {
                    check_campaign(path, samples)
                } else {
                    load_scenario(path, &overrides)
                        .map(|s| (String::new(), s.warnings))
                        .map_err(|e| e.to_string())
                };
                match checked {
                    Ok((what, warnings)) => {
                        sayln!("ok       {}{what}", path.display());
                        for w in &warnings {
                            sayln!("warning  {}: {w}", path.display());
                        }
                    }
                    Err(e) => return Ok(bad_input(e)),
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

//! The `quadlab` command line. Exit codes: 0 success, 1 a flight that did not complete (or an
//! output that could not be written), 2 bad input (nothing is written then).

use anyhow::Result;
use clap::{Parser, Subcommand};
use quadlab::report::{run_paper_with, PaperOptions, ReportError};
use quadlab::runner::{format_summary_table, run_scenario, RunOptions};
use quadlab::scenario::load_scenario;
use quadlab::telemetry::RerunMode;
use std::path::PathBuf;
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
        scenario: PathBuf,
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
    /// Validate scenario files without flying them (exit 2 on the first bad one).
    Check {
        /// Scenario TOML files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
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

fn dispatch(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run {
            scenario,
            out,
            overrides,
            rerun,
            seed,
            no_progress,
        } => {
            let scenario = match load_scenario(&scenario, &overrides) {
                Ok(s) => s,
                Err(e) => return Ok(bad_input(e)),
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
                .or_else(|| scenario.file.outputs.dir.clone().map(PathBuf::from))
                .unwrap_or_else(|| PathBuf::from("runs").join(&scenario.name));
            let opts = RunOptions {
                out_dir: out_dir.clone(),
                csv: scenario.file.outputs.csv,
                rerun,
                progress: !no_progress,
                seed,
            };
            let output = run_scenario(&scenario, &opts)?;
            print!("{}", format_summary_table(&output.summary));
            println!("outputs    {}", out_dir.display());
            Ok(if output.summary.outcome.is_completed() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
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
        Command::Check { scenarios } => {
            for path in &scenarios {
                match load_scenario(path, &[]) {
                    Ok(s) => {
                        println!("ok       {}", path.display());
                        for w in &s.warnings {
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

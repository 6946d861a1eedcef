//! The `quadlab` command line. Exit codes: 0 success, 1 a flight that did not complete (or an
//! output that could not be written), 2 bad input (nothing is written then).

use anyhow::Result;
use clap::{Parser, Subcommand};
use quadlab::actuation::Mixer;
use quadlab::airframe::load_airframe;
use quadlab::runner::{format_summary_table, run_scenario, RunOptions};
use quadlab::scenario::load_scenario;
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

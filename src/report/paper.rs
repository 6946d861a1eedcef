//! `run_paper`: fly the reproduction, measure it, draw it, judge it, write it down.

use super::error::ReportError;
use super::experiments::{fly_runs, paper_runs, FlownRun, Law, Manoeuvre};
use super::figures::{write_figures, FigureFile};
use super::markdown::{readme_section, report_markdown, ReportInputs};
use super::side_studies::GyroComparison;
use super::verdicts::{Thresholds, Verdict, VerdictInputs};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The report's file name inside the output directory.
pub const REPORT_FILE: &str = "report.md";

/// The README section's file name inside the README figures directory.
pub const README_SECTION_FILE: &str = "README_SECTION.md";

/// Figures copied for the README: the main comparison at a glance.
pub const README_FIGURES: [&str; 4] = [
    "step_positions",
    "step_controls",
    "step_chattering_zoom",
    "helix_trajectory",
];

/// How to run the reproduction.
#[derive(Clone, Debug)]
pub struct PaperOptions {
    /// Where everything goes: `report.md`, the figures, one directory per run.
    pub out_dir: PathBuf,
    /// Where `paper_*.toml` are (default: this crate's `scenarios/`).
    pub scenario_dir: PathBuf,
    /// Write `timeseries.csv` for the four main runs (≈ 21 MB each).
    pub csv: bool,
    /// Also copy [`README_FIGURES`] and write [`README_SECTION_FILE`] into this directory; its
    /// path as given is used as the image-link prefix, so give it relative to the README.
    pub readme_figures_dir: Option<PathBuf>,
    /// Thresholds of the verdicts.
    pub thresholds: Thresholds,
}

impl PaperOptions {
    /// Defaults: the crate's `scenarios/`, CSV on, no README figures.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            scenario_dir: Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"),
            csv: true,
            readme_figures_dir: None,
            thresholds: Thresholds::default(),
        }
    }
}

/// What the reproduction found.
pub struct PaperReport {
    /// Every flight, with its log.
    pub runs: Vec<FlownRun>,
    /// Per experiment, the numbers the verdicts use.
    pub verdict_inputs: Vec<VerdictInputs>,
    /// The paper's claims, judged.
    pub verdicts: Vec<Verdict>,
    /// Gyroscopic-sign side study.
    pub gyro: Vec<GyroComparison>,
    /// Figures written (PNG and SVG each).
    pub figures: Vec<FigureFile>,
    /// `report.md`.
    pub report_path: PathBuf,
    /// Wall time of the flights, s.
    pub flight_wall_time_s: f64,
    /// Wall time of everything, s.
    pub wall_time_s: f64,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Runs the paper reproduction with default options into `out_dir`.
pub fn run_paper(out_dir: impl Into<PathBuf>) -> Result<PaperReport, ReportError> {
    run_paper_with(&PaperOptions::new(out_dir))
}

/// Runs the paper reproduction: 12 flights in parallel, the figures, the verdicts,
/// `report.md`. A claim that does not hold is a result, not an error.
pub fn run_paper_with(opts: &PaperOptions) -> Result<PaperReport, ReportError> {
    let started = Instant::now();
    std::fs::create_dir_all(&opts.out_dir).map_err(io(&opts.out_dir))?;
    let runs = fly_runs(&paper_runs(), &opts.scenario_dir, &opts.out_dir, opts.csv)?;
    let flight_wall_time_s = started.elapsed().as_secs_f64();

    let verdict_inputs: Vec<VerdictInputs> = Manoeuvre::ALL
        .iter()
        .filter_map(|m| VerdictInputs::from_runs(&runs, *m))
        .collect();
    let verdicts: Vec<Verdict> = verdict_inputs
        .iter()
        .flat_map(|v| v.verdicts(&opts.thresholds))
        .collect();
    let gyro: Vec<GyroComparison> = Manoeuvre::ALL
        .iter()
        .flat_map(|m| Law::ALL.map(|law| GyroComparison::from_runs(&runs, *m, law)))
        .flatten()
        .collect();
    let figures = write_figures(&runs, &opts.out_dir)?;

    let report_path = opts.out_dir.join(REPORT_FILE);
    let mut report = PaperReport {
        runs,
        verdict_inputs,
        verdicts,
        gyro,
        figures,
        report_path: report_path.clone(),
        flight_wall_time_s,
        wall_time_s: 0.0,
    };
    report.wall_time_s = started.elapsed().as_secs_f64();
    let inputs = ReportInputs {
        runs: &report.runs,
        verdicts: &report.verdicts,
        thresholds: &opts.thresholds,
        gyro: &report.gyro,
        figures: &report.figures,
        wall_time_s: (flight_wall_time_s, report.wall_time_s),
    };
    std::fs::write(&report_path, report_markdown(&inputs)).map_err(io(&report_path))?;
    if let Some(dir) = &opts.readme_figures_dir {
        write_readme_figures(&inputs, &opts.out_dir, dir)?;
    }
    report.wall_time_s = started.elapsed().as_secs_f64();
    Ok(report)
}

/// Copies the README figures into `dir` and writes the README section there.
fn write_readme_figures(
    inputs: &ReportInputs<'_>,
    out_dir: &Path,
    dir: &Path,
) -> Result<(), ReportError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let chosen: Vec<&FigureFile> = README_FIGURES
        .iter()
        .filter_map(|stem| inputs.figures.iter().find(|f| f.stem == *stem))
        .collect();
    for f in &chosen {
        let from = out_dir.join(format!("{}.png", f.stem));
        let to = dir.join(format!("{}.png", f.stem));
        std::fs::copy(&from, &to).map_err(io(&to))?;
    }
    let shown = dir.display().to_string().replace('\\', "/");
    let shown = shown.trim_end_matches('/');
    let prefix = format!("{shown}/");
    let section = dir.join(README_SECTION_FILE);
    std::fs::write(&section, readme_section(inputs, &chosen, &prefix)).map_err(io(&section))
}

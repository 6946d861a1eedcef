//! The paper-reproduction report: `quadlab paper`.
//!
//! Flies the experiments of Zeghlache et al. (2012) as specified in spec §13 — STEP and HELIX,
//! each with BSMC and fuzzy BSMC — plus two side studies (ideal actuators instead of the DC
//! motor ODE; the paper's printed gyroscopic sign instead of the physical one), then draws the
//! paper's figures, measures chattering from every physics step, turns the paper's three claims
//! into verdicts computed from the numbers, and writes `report.md`.
//!
//! One file per concept: [`experiments`](self::RunSpec) (the list of flights, flown in
//! parallel), chattering (the index), side studies, verdicts, figures (plotters, PNG + SVG),
//! markdown, and `paper` (the orchestration, [`run_paper`]).

mod chattering;
mod error;
mod experiments;
pub mod figures;
mod markdown;
mod paper;
mod side_studies;
mod verdicts;

pub use chattering::{
    ChatteringIndex, SignalChattering, CHATTERING_CUTOFF_HZ, CHATTERING_WINDOW_S,
};
pub use error::ReportError;
pub use experiments::{find, fly_runs, paper_runs, FlownRun, Law, Manoeuvre, RunSpec, Variant};
pub use markdown::{readme_section, report_markdown, ReportInputs};
pub use paper::{
    run_paper, run_paper_with, PaperOptions, PaperReport, README_FIGURES, README_SECTION_FILE,
    REPORT_FILE,
};
pub use side_studies::GyroComparison;
pub use verdicts::{sci, Thresholds, Verdict, VerdictInputs};

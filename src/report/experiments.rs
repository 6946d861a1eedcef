//! The list of flights the paper reproduction makes, and flying them in parallel.
//!
//! Four main flights come straight from `scenarios/paper_*.toml` (STEP and HELIX of spec §13.1,
//! each with BSMC and fuzzy BSMC, DC motors in the loop, the physical gyroscopic sign). The two
//! side studies change one thing each through scenario overrides, so they differ from the main
//! flight they are compared with in nothing else: `motors.kind=ideal` (the paper's actuators,
//! spec A9) and `controller.gyro_sign=paper` (the printed sign of (13), spec A1).

use super::chattering::ChatteringIndex;
use super::error::ReportError;
use crate::runner::{run_scenario, RunOptions, RunSummary};
use crate::scenario::load_scenario;
use crate::telemetry::FlightLog;
use rayon::prelude::*;
use serde::Serialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// The paper's two reference experiments (spec §13.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Manoeuvre {
    /// x, y, z = 1 m and ψ = 0.5 rad from rest (Figs. 7–16).
    Step,
    /// x = sin t, y = cos t, z = 0.1 t, ψ = 0.1 t (Figs. 17–26).
    Helix,
}

/// The two controllers the paper compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Law {
    /// Backstepping sliding mode with sign() switching.
    Bsmc,
    /// The same law with the fuzzy hitting control in place of sign().
    FuzzyBsmc,
}

/// What a flight changes from its paper scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Variant {
    /// The scenario as shipped: DC motors (17) in the loop, physical gyroscopic sign.
    Main,
    /// Ideal actuators: each rotor has its wanted speed at once (side study 1).
    IdealMotors,
    /// The controller cancels the gyroscopic torque with the paper's printed sign (side study 2).
    PaperGyro,
}

/// One flight of the reproduction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct RunSpec {
    /// STEP or HELIX.
    pub manoeuvre: Manoeuvre,
    /// BSMC or fuzzy BSMC.
    pub law: Law,
    /// Main flight or a side study.
    pub variant: Variant,
}

impl Manoeuvre {
    /// Both, in report order.
    pub const ALL: [Manoeuvre; 2] = [Manoeuvre::Step, Manoeuvre::Helix];

    /// Lower-case name used in file names (`step`, `helix`).
    pub fn id(self) -> &'static str {
        match self {
            Manoeuvre::Step => "step",
            Manoeuvre::Helix => "helix",
        }
    }

    /// Name as in the spec (`STEP`, `HELIX`).
    pub fn title(self) -> &'static str {
        match self {
            Manoeuvre::Step => "STEP",
            Manoeuvre::Helix => "HELIX",
        }
    }
}

impl Law {
    /// Both, in report order.
    pub const ALL: [Law; 2] = [Law::Bsmc, Law::FuzzyBsmc];

    /// Short name used in file names (`bsmc`, `fuzzy`), as in `scenarios/paper_*.toml`.
    pub fn id(self) -> &'static str {
        match self {
            Law::Bsmc => "bsmc",
            Law::FuzzyBsmc => "fuzzy",
        }
    }

    /// Name for tables and legends.
    pub fn title(self) -> &'static str {
        match self {
            Law::Bsmc => "BSMC",
            Law::FuzzyBsmc => "fuzzy BSMC",
        }
    }
}

impl Variant {
    /// Scenario overrides that make this variant from the main flight.
    pub fn overrides(self) -> &'static [&'static str] {
        match self {
            Variant::Main => &[],
            Variant::IdealMotors => &["motors.kind=ideal"],
            Variant::PaperGyro => &["controller.gyro_sign=paper"],
        }
    }

    /// Suffix of the run id (`""`, `_ideal`, `_paper_gyro`).
    pub fn suffix(self) -> &'static str {
        match self {
            Variant::Main => "",
            Variant::IdealMotors => "_ideal",
            Variant::PaperGyro => "_paper_gyro",
        }
    }

    /// What it is, for tables.
    pub fn title(self) -> &'static str {
        match self {
            Variant::Main => "DC motors, physical gyro sign",
            Variant::IdealMotors => "ideal actuators",
            Variant::PaperGyro => "paper's printed gyro sign",
        }
    }
}

impl RunSpec {
    /// A run.
    pub fn new(manoeuvre: Manoeuvre, law: Law, variant: Variant) -> Self {
        Self {
            manoeuvre,
            law,
            variant,
        }
    }

    /// The shipped scenario file it starts from, e.g. `paper_step_bsmc.toml`.
    pub fn scenario_file(&self) -> String {
        format!("paper_{}_{}.toml", self.manoeuvre.id(), self.law.id())
    }

    /// Unique id, used as its directory name: `step_bsmc`, `helix_fuzzy_ideal`, ...
    pub fn id(&self) -> String {
        format!(
            "{}_{}{}",
            self.manoeuvre.id(),
            self.law.id(),
            self.variant.suffix()
        )
    }
}

impl fmt::Display for RunSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.id())
    }
}

/// Every flight of the reproduction: the four main ones, then both side studies for every
/// manoeuvre and law (12 flights of 20 s; ≈ 0.5 s each in the dev profile).
pub fn paper_runs() -> Vec<RunSpec> {
    let mut runs = Vec::new();
    for variant in [Variant::Main, Variant::IdealMotors, Variant::PaperGyro] {
        for manoeuvre in Manoeuvre::ALL {
            for law in Law::ALL {
                runs.push(RunSpec::new(manoeuvre, law, variant));
            }
        }
    }
    runs
}

/// One finished flight with what the report needs of it.
pub struct FlownRun {
    /// Which flight.
    pub spec: RunSpec,
    /// Its `summary.json` (metrics, outcome, counters).
    pub summary: RunSummary,
    /// Every physics step.
    pub log: FlightLog,
    /// Chattering of U1..U4 and the rotor speeds.
    pub chattering: ChatteringIndex,
    /// Spin sign of each rotor (+1 CCW seen from above), for the gyroscopic study.
    pub spins: Vec<f64>,
    /// Rotor inertia Jr, kg·m².
    pub rotor_inertia: f64,
    /// Arm length l, m (U2 and U3 are torques divided by l).
    pub arm_length: f64,
}

/// Flies `runs` in parallel (rayon, one flight per core), each into `out_dir/<run id>/` with
/// `summary.json` and, with `csv`, `timeseries.csv` for the main flights (21 MB each at 1 kHz;
/// the side-study twins differ in one setting and would triple the disk use); no rerun
/// recording. The result keeps the order of `runs`.
pub fn fly_runs(
    runs: &[RunSpec],
    scenario_dir: &Path,
    out_dir: &Path,
    csv: bool,
) -> Result<Vec<FlownRun>, ReportError> {
    runs.par_iter()
        .map(|spec| {
            let csv = csv && spec.variant == Variant::Main;
            fly_one(*spec, scenario_dir, &out_dir.join(spec.id()), csv)
        })
        .collect()
}

fn fly_one(
    spec: RunSpec,
    scenario_dir: &Path,
    run_dir: &Path,
    csv: bool,
) -> Result<FlownRun, ReportError> {
    let overrides: Vec<String> = spec
        .variant
        .overrides()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let scenario = load_scenario(&scenario_dir.join(spec.scenario_file()), &overrides)?;
    let opts = RunOptions {
        out_dir: PathBuf::from(run_dir),
        csv,
        rerun: Vec::new(),
        progress: false,
        seed: None,
    };
    let output = run_scenario(&scenario, &opts).map_err(|source| ReportError::Run {
        run: spec.id(),
        source,
    })?;
    if !output.summary.outcome.is_completed() {
        return Err(ReportError::NotCompleted {
            run: spec.id(),
            outcome: output.summary.outcome.to_string(),
        });
    }
    let chattering =
        ChatteringIndex::from_log(&output.log).map_err(|source| ReportError::Metrics {
            run: spec.id(),
            source,
        })?;
    Ok(FlownRun {
        spec,
        summary: output.summary,
        log: output.log,
        chattering,
        spins: scenario
            .airframe
            .rotors
            .iter()
            .map(|r| r.spin.sign())
            .collect(),
        rotor_inertia: scenario.airframe.rotor.inertia_jr,
        arm_length: scenario.airframe.arm_length(),
    })
}

/// The runs of one variant, looked up by manoeuvre and law.
pub fn find(
    runs: &[FlownRun],
    manoeuvre: Manoeuvre,
    law: Law,
    variant: Variant,
) -> Option<&FlownRun> {
    runs.iter()
        .find(|r| r.spec == RunSpec::new(manoeuvre, law, variant))
}

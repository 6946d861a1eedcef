//! Running one scenario to a run directory: recorders, metrics, `summary.json`, the summary
//! table. The CLI's `run` and the campaign runner both go through here.

mod fleet;
mod progress;
mod run_dir;
mod summary;

pub use crate::display::readable;
pub use fleet::{format_fleet, FleetSummary, VehicleSummary};
pub use run_dir::{check_overwrite, default_run_dir};
pub use summary::{format_criteria, format_summary_table, MetricWindows, RunSummary};

use crate::metrics::{FlightMetrics, MetricsOptions};
use crate::reference::ReferenceSpec;
use crate::scenario::Scenario;
use crate::sim::{fly, FlightResult};
use crate::telemetry::{
    BodiesCsvRecorder, CsvRecorder, FlightLog, ForVehicle, MemoryRecorder, Recorder, RerunMode,
    TelemetryError, BODIES_FILE,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Run directory: everything is written here and nowhere else.
    pub out_dir: PathBuf,
    /// Write `timeseries.csv`.
    pub csv: bool,
    /// Where the rerun recording goes (empty or `[Off]`: nowhere).
    pub rerun: Vec<RerunMode>,
    /// Draw a progress bar (only when stderr is a terminal).
    pub progress: bool,
    /// Seed to fly with (default: the scenario's).
    pub seed: Option<u64>,
}

/// A run that could not produce its outputs.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A file could not be written. Transparent: the recorder's error says which file and why,
    /// and a second copy of its text in the chain said it twice more.
    #[error(transparent)]
    Telemetry(#[from] TelemetryError),
    /// The run directory could not be created or written.
    #[error("{path}: {source}")]
    Io {
        /// Path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// Something inside quadlab went wrong (a bug).
    #[error("internal error: {0}")]
    Internal(String),
}

/// One finished run: the summary and the in-memory log (for reports and tests).
pub struct RunOutput {
    /// What `summary.json` holds.
    pub summary: RunSummary,
    /// Every logged step.
    pub log: FlightLog,
}

/// How to read the metrics of a scenario: step references get settling and overshoot; others
/// have their RMS window start after 5 s (the helix's initial transient), or at 0 for short
/// flights.
pub fn metrics_options(scenario: &Scenario) -> MetricsOptions {
    vehicle_metrics_options(scenario, 0)
}

/// [`metrics_options`] for vehicle `v` of a fleet (its reference, its airframe's motor).
pub fn vehicle_metrics_options(scenario: &Scenario, v: usize) -> MetricsOptions {
    let vehicle = &scenario.vehicles[v];
    let mut opts = match &vehicle.reference {
        ReferenceSpec::Step(step) => MetricsOptions::step(step.start_time_s),
        _ if scenario.file.duration_s > 10.0 => MetricsOptions::tracking(5.0),
        _ => MetricsOptions::tracking(0.0),
    };
    // Without a DC motor there is no voltage to saturate.
    let (vmin, vmax) = vehicle
        .airframe
        .motor
        .map_or((f64::NEG_INFINITY, f64::INFINITY), |m| {
            (m.voltage_min, m.voltage_max)
        });
    opts.voltage_min = vmin;
    opts.voltage_max = vmax;
    opts
}

/// Flies `scenario` with `seed`, keeping the log in memory only, and measures it: the path of
/// campaign flights, which write no files of their own.
pub fn fly_in_memory(
    scenario: &Scenario,
    seed: u64,
) -> Result<(FlightResult, FlightMetrics), RunError> {
    fly_in_memory_with(scenario, seed, None).map(|(result, metrics, _)| (result, metrics))
}

/// [`fly_in_memory`], flying `controller` instead of the scenario's own when one is given, and
/// returning the log too.
pub fn fly_in_memory_with(
    scenario: &Scenario,
    seed: u64,
    controller: Option<Box<dyn crate::control::Controller>>,
) -> Result<(FlightResult, FlightMetrics, FlightLog), RunError> {
    let mut setup = scenario.flight(seed).map_err(RunError::Internal)?;
    if let Some(c) = controller {
        setup.controller = c;
    }
    let mut memory = MemoryRecorder::new();
    let result = fly(setup, &mut [&mut memory])?;
    let log = memory.into_log();
    let metrics = measure(scenario, &log)?;
    Ok((result, metrics, log))
}

/// The metrics of `scenario`'s flight as `log` holds it.
fn measure(scenario: &Scenario, log: &FlightLog) -> Result<FlightMetrics, RunError> {
    FlightMetrics::from_log(log, &metrics_options(scenario))
        .map_err(|e| RunError::Internal(e.to_string()))
}

/// [`fly_in_memory`] for many flights at once, `flights[i]` a scenario and its seed: those
/// that can share a rapier world fly side by side in one (`sim::fly_batch`; each result is the
/// one it has alone), the rest alone. One result per flight, in order.
pub fn fly_batch_in_memory(
    flights: &[(&Scenario, u64)],
) -> Vec<Result<(FlightResult, FlightMetrics), RunError>> {
    let mut setups = Vec::with_capacity(flights.len());
    let mut unbuilt = Vec::with_capacity(flights.len());
    for (scenario, seed) in flights {
        match scenario.flight(*seed) {
            Ok(setup) => {
                setups.push(setup);
                unbuilt.push(None);
            }
            Err(e) => unbuilt.push(Some(RunError::Internal(e))),
        }
    }
    let mut memories: Vec<MemoryRecorder> = setups.iter().map(|_| MemoryRecorder::new()).collect();
    let mut flown = {
        let mut recorders: Vec<&mut dyn crate::telemetry::Recorder> = memories
            .iter_mut()
            .map(|m| m as &mut dyn crate::telemetry::Recorder)
            .collect();
        crate::sim::fly_batch(setups, &mut recorders)
    }
    .into_iter()
    .zip(memories);
    flights
        .iter()
        .zip(unbuilt)
        .map(|((scenario, _), unbuilt)| {
            if let Some(e) = unbuilt {
                return Err(e);
            }
            let (result, memory) = flown.next().expect("one per built flight");
            let result = result?;
            Ok((result, measure(scenario, &memory.into_log())?))
        })
        .collect()
}

/// A fleet's flight in memory (the campaign path for a fleet): every vehicle logged apart and
/// measured with its own metric options, by index; `controller`, if given, flies vehicle 0.
pub fn fly_fleet_in_memory(
    scenario: &Scenario,
    seed: u64,
    controller: Option<Box<dyn crate::control::Controller>>,
) -> Result<(FlightResult, Vec<FlightMetrics>), RunError> {
    let mut setup = scenario.flight(seed).map_err(RunError::Internal)?;
    if let Some(c) = controller {
        setup.controller = c;
    }
    let mut memories: Vec<ForVehicle<MemoryRecorder>> = (0..scenario.vehicles.len())
        .map(|vehicle| ForVehicle {
            vehicle,
            inner: MemoryRecorder::new(),
        })
        .collect();
    let result = {
        let mut recorders: Vec<&mut dyn crate::telemetry::Recorder> = memories
            .iter_mut()
            .map(|m| m as &mut dyn crate::telemetry::Recorder)
            .collect();
        fly(setup, &mut recorders)?
    };
    let metrics = memories
        .into_iter()
        .enumerate()
        .map(|(v, m)| {
            FlightMetrics::from_log(m.inner.log(), &vehicle_metrics_options(scenario, v))
                .map_err(|e| RunError::Internal(e.to_string()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((result, metrics))
}

/// Flies `scenario` and writes its outputs into `opts.out_dir`.
pub fn run_scenario(scenario: &Scenario, opts: &RunOptions) -> Result<RunOutput, RunError> {
    run_scenario_with(scenario, opts, None)
}

/// [`run_scenario`], flying `controller` instead of the scenario's own when one is given (a
/// controller built outside the registry, e.g. one wrapping a Python callable). The outputs are
/// written whatever the outcome, so a flight a controller ended early leaves its partial log.
pub fn run_scenario_with(
    scenario: &Scenario,
    opts: &RunOptions,
    controller: Option<Box<dyn crate::control::Controller>>,
) -> Result<RunOutput, RunError> {
    std::fs::create_dir_all(&opts.out_dir).map_err(|source| RunError::Io {
        path: opts.out_dir.clone(),
        source,
    })?;
    let seed = opts.seed.unwrap_or(scenario.file.seed);
    let mut setup = scenario.flight(seed).map_err(RunError::Internal)?;
    if let Some(c) = controller {
        setup.controller = c;
    }
    let fleet = scenario.vehicles.len() > 1;
    let mut memory = MemoryRecorder::new();
    // One vehicle keeps today's `timeseries.csv`; a fleet writes `timeseries_<name>.csv` each.
    let mut csv =
        (opts.csv && !fleet).then(|| CsvRecorder::new(opts.out_dir.join("timeseries.csv")));
    let mut fleet_csv: Vec<ForVehicle<CsvRecorder>> = if opts.csv && fleet {
        scenario
            .vehicles
            .iter()
            .enumerate()
            .map(|(vehicle, v)| ForVehicle {
                vehicle,
                inner: CsvRecorder::new(opts.out_dir.join(format!("timeseries_{}.csv", v.name))),
            })
            .collect()
    } else {
        Vec::new()
    };
    let mut fleet_memory: Vec<ForVehicle<MemoryRecorder>> = (1..scenario.vehicles.len())
        .map(|vehicle| ForVehicle {
            vehicle,
            inner: MemoryRecorder::new(),
        })
        .collect();
    let mut progress = progress::ProgressRecorder::new(opts.progress, scenario.file.duration_s);
    #[cfg(feature = "rerun")]
    let mut rerun = rerun_recorder(&opts.rerun, &opts.out_dir)?;
    #[cfg(not(feature = "rerun"))]
    if opts.rerun.iter().any(|m| *m != RerunMode::Off) {
        eprintln!(
            "warning: this quadlab was built without the `rerun` feature; no recording is made"
        );
    }
    let mut bodies_csv = (opts.csv && scenario.layout.logs_world())
        .then(|| BodiesCsvRecorder::new(opts.out_dir.join(BODIES_FILE)));
    let mut recorders: Vec<&mut dyn Recorder> = vec![&mut memory, &mut progress];
    if let Some(c) = csv.as_mut() {
        recorders.push(c);
    }
    for c in fleet_csv.iter_mut() {
        recorders.push(c);
    }
    for m in fleet_memory.iter_mut() {
        recorders.push(m);
    }
    if let Some(c) = bodies_csv.as_mut() {
        recorders.push(c);
    }
    #[cfg(feature = "rerun")]
    if let Some(r) = rerun.as_mut() {
        recorders.push(r);
    }
    let started = Instant::now();
    let result = fly(setup, &mut recorders)?;
    let wall_time_s = started.elapsed().as_secs_f64();
    drop(recorders);
    let log = memory.into_log();
    let metrics = measure(scenario, &log)?;
    let fleet_summary = fleet
        .then(|| {
            let mut all = vec![metrics.clone()];
            for (i, m) in fleet_memory.into_iter().enumerate() {
                let opts = vehicle_metrics_options(scenario, i + 1);
                all.push(
                    FlightMetrics::from_log(&m.inner.into_log(), &opts)
                        .map_err(|e| RunError::Internal(e.to_string()))?,
                );
            }
            Ok::<_, RunError>(FleetSummary::new(scenario, &result, all))
        })
        .transpose()?;
    let judged = match (&fleet_summary, &scenario.file.criteria) {
        (Some(f), Some(c)) => Some(f.judge(c, scenario, &result)),
        _ => None,
    };
    let mut summary = RunSummary::new(scenario, seed, result, metrics, wall_time_s);
    if judged.is_some() {
        summary.criteria = judged;
    }
    summary.fleet = fleet_summary;
    write_summary(&summary, &opts.out_dir.join("summary.json"))?;
    Ok(RunOutput { summary, log })
}

#[cfg(feature = "rerun")]
fn rerun_recorder(
    modes: &[RerunMode],
    dir: &Path,
) -> Result<Option<crate::telemetry::RerunRecorder>, RunError> {
    let modes: Vec<RerunMode> = modes
        .iter()
        .filter(|m| **m != RerunMode::Off)
        .map(|m| m.resolved_in(dir))
        .collect();
    if modes.is_empty() {
        return Ok(None);
    }
    Ok(Some(crate::telemetry::RerunRecorder::new(&modes)?))
}

/// Writes `summary.json` (pretty, with a trailing newline).
pub fn write_summary(summary: &RunSummary, path: &Path) -> Result<(), RunError> {
    let mut text =
        serde_json::to_string_pretty(summary).map_err(|e| RunError::Internal(e.to_string()))?;
    text.push('\n');
    std::fs::write(path, text).map_err(|source| RunError::Io {
        path: path.to_path_buf(),
        source,
    })
}

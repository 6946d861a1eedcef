//! The paper's figures, drawn with plotters as PNG (BitMapBackend) and SVG (SVGBackend).
//!
//! One function per figure kind. Every figure puts the two controllers of one experiment side
//! by side on the same scales. The paper's numbering is kept in [`FigureFile::paper_figures`]
//! (its figures are lost from the text we have; the numbering comes from its captions).

mod grid;
mod style;
mod trajectory;

pub use grid::GridFigure;
pub use style::{min_max_decimate, padded_range, Line};
pub use trajectory::{Point3, TrajectoryFigure};

use super::error::ReportError;
use super::experiments::{find, FlownRun, Law, Manoeuvre, Variant};
use crate::telemetry::StepRecord;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use style::{BSMC, FUZZY, REFERENCE};

/// Samples kept per drawn line: min/max of this many buckets (≥ the panel width in pixels).
const BUCKETS: usize = 1200;

/// Window of the chattering close-ups, s: 40 ms, 20 sign() periods at 1 kHz, late in the flight.
const ZOOM_WINDOW_S: (f64, f64) = (15.0, 15.04);

/// The position-error row starts here, s: after the transients, so its scale shows the
/// centimetres that separate the controllers rather than the initial 1 m error.
const ERROR_PLOT_FROM_S: f64 = 5.0;

/// One written figure.
#[derive(Clone, Debug)]
pub struct FigureFile {
    /// File name without extension; `<stem>.png` and `<stem>.svg` exist in the report directory.
    pub stem: String,
    /// What it shows, for the report.
    pub caption: String,
    /// The paper's figure numbers (BSMC / fuzzy), or "" for a side-study figure.
    pub paper_figures: String,
}

/// A drawable figure of either kind.
enum Figure {
    Grid(GridFigure),
    Trajectory(TrajectoryFigure),
}

impl Figure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        match self {
            Figure::Grid(f) => f.draw(root),
            Figure::Trajectory(f) => f.draw(root),
        }
    }
}

/// Writes `dir/<stem>.png` and `dir/<stem>.svg`.
fn render(figure: &Figure, dir: &Path, stem: &str, size: (u32, u32)) -> Result<(), ReportError> {
    let plot_error = |path: &PathBuf, e: &dyn std::fmt::Display| ReportError::Plot {
        path: path.clone(),
        message: e.to_string(),
    };
    let png = dir.join(format!("{stem}.png"));
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        figure.draw(&root).map_err(|e| plot_error(&png, &e))?;
        root.present().map_err(|e| plot_error(&png, &e))?;
    }
    let svg = dir.join(format!("{stem}.svg"));
    let root = SVGBackend::new(&svg, size).into_drawing_area();
    figure.draw(&root).map_err(|e| plot_error(&svg, &e))?;
    root.present().map_err(|e| plot_error(&svg, &e))?;
    Ok(())
}

fn law_color(law: Law) -> RGBColor {
    match law {
        Law::Bsmc => BSMC,
        Law::FuzzyBsmc => FUZZY,
    }
}

/// A signal of `run` against time, thinned for drawing; non-finite values (a signal defined
/// only on part of the flight) are left out.
fn trace(run: &FlownRun, value: impl Fn(&StepRecord) -> f64) -> Vec<(f64, f64)> {
    let (t, x): (Vec<f64>, Vec<f64>) = run
        .log
        .records
        .iter()
        .map(|r| (r.t, value(r)))
        .filter(|p| p.1.is_finite())
        .unzip();
    min_max_decimate(&t, &x, BUCKETS)
}

/// A signal of `run` within `window` (s), every sample.
fn window_trace(
    run: &FlownRun,
    window: (f64, f64),
    value: impl Fn(&StepRecord) -> f64,
) -> Vec<(f64, f64)> {
    run.log
        .records
        .iter()
        .filter(|r| r.t >= window.0 && r.t <= window.1)
        .map(|r| (r.t, value(r)))
        .collect()
}

fn flown(
    run: &FlownRun,
    value: impl Fn(&StepRecord) -> f64,
    against_reference: bool,
) -> Line<(f64, f64)> {
    let law = run.spec.law.title();
    Line {
        label: if against_reference {
            format!("{law} (flown)")
        } else {
            law.to_string()
        },
        points: trace(run, value),
        color: law_color(run.spec.law),
        dashed: false,
    }
}

fn reference(run: &FlownRun, value: impl Fn(&StepRecord) -> f64) -> Line<(f64, f64)> {
    Line {
        label: "reference".to_string(),
        points: trace(run, value),
        color: REFERENCE,
        dashed: true,
    }
}

/// A signal accessor: what one row of a grid figure plots.
type Signal = fn(&StepRecord) -> f64;

/// A grid with one column per controller; row `k` plots `signals[k]` (flown) and, when
/// given, `references[k]`.
fn law_grid(
    pair: &[&FlownRun; 2],
    title: String,
    rows: &[(&str, Signal, Option<Signal>)],
) -> GridFigure {
    let duration = pair[0].summary.t_end_s.max(pair[1].summary.t_end_s);
    let any_reference = rows.iter().any(|r| r.2.is_some());
    GridFigure {
        title,
        column_titles: pair
            .iter()
            .map(|r| r.spec.law.title().to_string())
            .collect(),
        row_labels: rows.iter().map(|r| r.0.to_string()).collect(),
        x_label: "t [s]".to_string(),
        x_range: 0.0..duration,
        cells: rows
            .iter()
            .map(|(_, signal, reference_signal)| {
                pair.iter()
                    .map(|run| {
                        let mut lines = Vec::new();
                        if let Some(r) = reference_signal {
                            lines.push(reference(run, *r));
                        }
                        lines.push(flown(run, *signal, any_reference));
                        lines
                    })
                    .collect()
            })
            .collect(),
    }
}

fn positions(pair: &[&FlownRun; 2], m: Manoeuvre) -> GridFigure {
    law_grid(
        pair,
        format!("{}: reference and flown position and yaw", m.title()),
        &[
            ("x [m]", |r| r.p_w.x, Some(|r| r.reference.p_w.x)),
            ("y [m]", |r| r.p_w.y, Some(|r| r.reference.p_w.y)),
            ("z [m]", |r| r.p_w.z, Some(|r| r.reference.p_w.z)),
            ("ψ [rad]", |r| r.euler.z, Some(|r| r.reference.yaw)),
            (
                "‖p − p_ref‖ [cm]",
                |r| {
                    if r.t >= ERROR_PLOT_FROM_S {
                        100.0 * (r.p_w - r.reference.p_w).norm()
                    } else {
                        f64::NAN
                    }
                },
                None,
            ),
        ],
    )
}

fn attitude(pair: &[&FlownRun; 2], m: Manoeuvre) -> GridFigure {
    law_grid(
        pair,
        format!("{}: roll and pitch", m.title()),
        &[
            ("roll φ [deg]", |r| r.euler.x.to_degrees(), None),
            ("pitch θ [deg]", |r| r.euler.y.to_degrees(), None),
        ],
    )
}

fn controls(pair: &[&FlownRun; 2], m: Manoeuvre) -> GridFigure {
    law_grid(
        pair,
        format!("{}: control inputs U1..U4", m.title()),
        &[
            ("U1 [N]", |r| r.command.u[0], None),
            ("U2 [N]", |r| r.command.u[1], None),
            ("U3 [N]", |r| r.command.u[2], None),
            ("U4 [N·m]", |r| r.command.u[3], None),
        ],
    )
}

fn rotor(i: usize) -> Signal {
    match i {
        0 => |r| r.rotor_speeds.first().copied().unwrap_or(f64::NAN),
        1 => |r| r.rotor_speeds.get(1).copied().unwrap_or(f64::NAN),
        2 => |r| r.rotor_speeds.get(2).copied().unwrap_or(f64::NAN),
        _ => |r| r.rotor_speeds.get(3).copied().unwrap_or(f64::NAN),
    }
}

fn rotor_speeds(pair: &[&FlownRun; 2], m: Manoeuvre) -> GridFigure {
    law_grid(
        pair,
        format!("{}: rotor speeds (DC motor ODE outputs)", m.title()),
        &[
            ("ω1 [rad/s]", rotor(0), None),
            ("ω2 [rad/s]", rotor(1), None),
            ("ω3 [rad/s]", rotor(2), None),
            ("ω4 [rad/s]", rotor(3), None),
        ],
    )
}

fn path(run: &FlownRun, value: impl Fn(&StepRecord) -> Point3) -> Vec<Point3> {
    // 600 points: the paths are smooth, and plotters' wide polylines sprout spikes at the
    // joints of many sub-pixel segments.
    let stride = (run.log.len() / 600).max(1);
    run.log
        .records
        .iter()
        .step_by(stride)
        .chain(run.log.records.last())
        .map(value)
        .collect()
}

fn trajectory(pair: &[&FlownRun; 2], m: Manoeuvre) -> TrajectoryFigure {
    TrajectoryFigure {
        title: format!(
            "{}: 3D trajectory (dot: flown end point; cross: reference end point)",
            m.title()
        ),
        column_titles: pair
            .iter()
            .map(|r| r.spec.law.title().to_string())
            .collect(),
        paths: pair
            .iter()
            .map(|run| {
                vec![
                    Line {
                        label: "reference".to_string(),
                        points: path(run, |r| {
                            (r.reference.p_w.x, r.reference.p_w.y, r.reference.p_w.z)
                        }),
                        color: REFERENCE,
                        dashed: true,
                    },
                    Line {
                        label: format!("{} (flown)", run.spec.law.title()),
                        points: path(run, |r| (r.p_w.x, r.p_w.y, r.p_w.z)),
                        color: law_color(run.spec.law),
                        dashed: false,
                    },
                ]
            })
            .collect(),
    }
}

/// U1 and ω1 over 40 ms late in the flight: DC motors (left) and ideal actuators (right).
fn chattering_zoom(runs: &[FlownRun], m: Manoeuvre) -> Option<GridFigure> {
    let columns = [Variant::Main, Variant::IdealMotors];
    let rows: [(&str, Signal); 2] = [("U1 [N]", |r| r.command.u[0]), ("ω1 [rad/s]", rotor(0))];
    let mut cells = Vec::new();
    for (_, signal) in rows {
        let mut row = Vec::new();
        for variant in columns {
            let mut lines = Vec::new();
            for law in Law::ALL {
                let run = find(runs, m, law, variant)?;
                lines.push(Line {
                    label: law.title().to_string(),
                    points: window_trace(run, ZOOM_WINDOW_S, signal),
                    color: law_color(law),
                    dashed: false,
                });
            }
            row.push(lines);
        }
        cells.push(row);
    }
    Some(GridFigure {
        title: format!(
            "{}: chattering close-up, t = {}–{} s (every physics step)",
            m.title(),
            ZOOM_WINDOW_S.0,
            ZOOM_WINDOW_S.1
        ),
        column_titles: vec![
            "DC motor ODE in the loop".to_string(),
            "ideal actuators".to_string(),
        ],
        row_labels: rows.iter().map(|r| r.0.to_string()).collect(),
        x_label: "t [s]".to_string(),
        x_range: ZOOM_WINDOW_S.0..ZOOM_WINDOW_S.1,
        cells,
    })
}

/// Roll and pitch with the paper's gyro sign minus with the physical one, both experiments.
fn gyro_difference(runs: &[FlownRun]) -> Option<GridFigure> {
    let rows: [(&str, Signal); 2] = [
        ("Δφ [deg]", |r| r.euler.x.to_degrees()),
        ("Δθ [deg]", |r| r.euler.y.to_degrees()),
    ];
    let mut cells = Vec::new();
    for (_, signal) in rows {
        let mut row = Vec::new();
        for m in Manoeuvre::ALL {
            let mut lines = Vec::new();
            for law in Law::ALL {
                let physical = find(runs, m, law, Variant::Main)?;
                let paper = find(runs, m, law, Variant::PaperGyro)?;
                let t = physical.log.times();
                let diff: Vec<f64> = paper
                    .log
                    .records
                    .iter()
                    .zip(&physical.log.records)
                    .map(|(a, b)| signal(a) - signal(b))
                    .collect();
                lines.push(Line {
                    label: law.title().to_string(),
                    points: min_max_decimate(&t, &diff, BUCKETS),
                    color: law_color(law),
                    dashed: false,
                });
            }
            row.push(lines);
        }
        cells.push(row);
    }
    let duration = runs.iter().map(|r| r.summary.t_end_s).fold(0.0, f64::max);
    Some(GridFigure {
        title: "Gyro sign: attitude with the paper's printed sign minus with the physical sign"
            .to_string(),
        column_titles: Manoeuvre::ALL
            .iter()
            .map(|m| m.title().to_string())
            .collect(),
        row_labels: rows.iter().map(|r| r.0.to_string()).collect(),
        x_label: "t [s]".to_string(),
        x_range: 0.0..duration,
        cells,
    })
}

/// Draws every figure of the report into `dir` (PNG and SVG) and says what each shows.
/// Figures whose runs are missing from `runs` are skipped.
pub fn write_figures(runs: &[FlownRun], dir: &Path) -> Result<Vec<FigureFile>, ReportError> {
    let mut files = Vec::new();
    let mut emit = |figure: Figure, stem: String, size, caption: String, paper: String| {
        render(&figure, dir, &stem, size)?;
        files.push(FigureFile {
            stem,
            caption,
            paper_figures: paper,
        });
        Ok::<(), ReportError>(())
    };
    for m in Manoeuvre::ALL {
        let (Some(b), Some(f)) = (
            find(runs, m, Law::Bsmc, Variant::Main),
            find(runs, m, Law::FuzzyBsmc, Variant::Main),
        ) else {
            continue;
        };
        let pair = [b, f];
        let (p, a, u, w, t) = match m {
            Manoeuvre::Step => ("7 / 12", "8 / 13", "9 / 14", "10 / 16", "11 / 15"),
            Manoeuvre::Helix => ("17 / 22", "18 / 23", "19 / 24", "20 / 25", "21 / 26"),
        };
        let id = m.id();
        let title = m.title();
        let tall = (1200, 980);
        let taller = (1200, 1180);
        let short = (1200, 600);
        emit(
            Figure::Grid(positions(&pair, m)),
            format!("{id}_positions"),
            taller,
            format!(
                "{title}: x, y, z, ψ flown (solid) against the reference (dashed); bottom row: \
                 position error norm from t = {ERROR_PLOT_FROM_S} s, in cm."
            ),
            p.into(),
        )?;
        emit(
            Figure::Grid(attitude(&pair, m)),
            format!("{id}_attitude"),
            short,
            format!("{title}: roll φ and pitch θ, in degrees."),
            a.into(),
        )?;
        emit(
            Figure::Grid(controls(&pair, m)),
            format!("{id}_controls"),
            tall,
            format!("{title}: the commanded U1..U4, logged every physics step."),
            u.into(),
        )?;
        emit(
            Figure::Grid(rotor_speeds(&pair, m)),
            format!("{id}_rotor_speeds"),
            tall,
            format!("{title}: actual rotor speeds ω1..ω4 from the DC motor ODEs."),
            w.into(),
        )?;
        emit(
            Figure::Trajectory(trajectory(&pair, m)),
            format!("{id}_trajectory"),
            (1200, 620),
            format!("{title}: the 3D path flown (solid) and the reference (dashed)."),
            t.into(),
        )?;
        if let Some(zoom) = chattering_zoom(runs, m) {
            emit(
                Figure::Grid(zoom),
                format!("{id}_chattering_zoom"),
                short,
                format!(
                    "{title}: U1 and ω1 over 40 ms at every physics step, DC motors (left) \
                     against ideal actuators (right)."
                ),
                String::new(),
            )?;
        }
    }
    if let Some(gyro) = gyro_difference(runs) {
        emit(
            Figure::Grid(gyro),
            "gyro_sign_difference".to_string(),
            (1200, 600),
            "Roll and pitch flown with the paper's printed gyroscopic sign minus those flown \
             with the physical sign, same scenario otherwise."
                .to_string(),
            String::new(),
        )?;
    }
    Ok(files)
}

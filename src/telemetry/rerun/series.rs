//! The scalar signals of a step: which value, which entity, how it is labelled and drawn.
//!
//! One [`Signal`] per plotted line, its value from the [`StepRecord`]; labels carry the unit,
//! since the viewer shows nothing else about it. The lines of one plot are one [`Series`]: one
//! entity (its path from [`paths`]) with a `Scalars` instance per line, named in the legend
//! by its `SeriesLines`.

use crate::telemetry::{paths, StepRecord};
use ::rerun::Color;

/// One plotted line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Signal {
    /// True position, axis 0..3.
    Position(usize),
    /// Reference position.
    PositionRef(usize),
    /// Sensed position.
    PositionSensed(usize),
    /// True angle `[φ, θ, ψ]` index.
    Angle(usize),
    /// φ_d, θ_d from the controller; ψ from the reference.
    AngleWanted(usize),
    /// Sensed angle.
    AngleSensed(usize),
    /// `U{i+1}`.
    Control(usize),
    /// Rotor speed, rotor index from 0.
    RotorSpeed(usize),
    /// Rotor speed asked by the mixer.
    RotorSpeedWanted(usize),
    /// Motor voltage.
    Voltage(usize),
    /// Sliding surface, index into `ControlDiagnostics::surfaces`.
    Surface(usize),
    /// Wind component.
    Wind(usize),
}

const GREEK: [&str; 3] = ["φ", "θ", "ψ"];
const AXIS_COLORS: [(u8, u8, u8); 3] = [(220, 60, 60), (50, 160, 70), (50, 100, 220)];
const ROTOR_COLORS: [(u8, u8, u8); 8] = [
    (230, 90, 40),
    (40, 150, 200),
    (120, 190, 40),
    (170, 80, 200),
    (220, 180, 30),
    (30, 170, 150),
    (200, 60, 120),
    (110, 110, 110),
];
/// Reference/wanted lines: light grey, readable on the viewer's dark background.
const REF_COLOR: (u8, u8, u8) = (200, 200, 200);
/// Sensed lines: one amber for all, thin, so noise and delay read against the truth.
const SENSED_COLOR: (u8, u8, u8) = (255, 190, 60);

/// One plotted entity: the lines it draws, one `Scalars` instance each, in instance order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Series {
    /// Entity path below the vehicle's plots root ([`paths::PLOTS`] for vehicle 0).
    pub path: String,
    pub signals: Vec<Signal>,
}

impl Series {
    /// Every series of a vehicle with `n_rotors` rotors, in the order of
    /// [`paths::scalar_series`]; the instance order of each is the one its path's doc gives.
    pub fn all(n_rotors: usize) -> Vec<Series> {
        use Signal::*;
        let n = n_rotors;
        let mut v = Vec::new();
        for a in 0..3 {
            let lines = vec![Position(a), PositionRef(a), PositionSensed(a)];
            v.push(Series::new(paths::position(paths::AXES[a]), lines));
        }
        for a in 0..3 {
            let lines = vec![Angle(a), AngleWanted(a), AngleSensed(a)];
            v.push(Series::new(paths::angle(paths::ANGLES[a]), lines));
        }
        v.extend((0..4).map(|i| Series::new(paths::control(i + 1), vec![Control(i)])));
        let rotor_lines = (0..n).map(RotorSpeed).chain((0..n).map(RotorSpeedWanted));
        v.extend([
            Series::new(paths::rotor_speeds(), rotor_lines.collect()),
            Series::new(paths::voltages(), (0..n).map(Voltage).collect()),
            Series::new(paths::attitude_surfaces(), (0..3).map(Surface).collect()),
            Series::new(paths::position_surfaces(), (3..6).map(Surface).collect()),
            Series::new(paths::wind(), (0..3).map(Wind).collect()),
        ]);
        v
    }

    fn new(path: String, signals: Vec<Signal>) -> Series {
        Series { path, signals }
    }
}

impl Signal {
    /// Legend label with unit.
    pub fn label(self) -> String {
        use Signal::*;
        let ax = |a: usize| paths::AXES[a];
        match self {
            Position(a) => format!("{} [m]", ax(a)),
            PositionRef(a) => format!("{}_ref [m]", ax(a)),
            PositionSensed(a) => format!("{} sensed [m]", ax(a)),
            Angle(a) => format!("{} [rad]", GREEK[a]),
            AngleWanted(2) => "ψ_ref [rad]".to_owned(),
            AngleWanted(a) => format!("{}_d [rad]", GREEK[a]),
            AngleSensed(a) => format!("{} sensed [rad]", GREEK[a]),
            Control(3) => "U4 [N·m]".to_owned(),
            Control(i) => format!("U{} [N]", i + 1),
            RotorSpeed(i) => format!("ω{} [rad/s]", i + 1),
            RotorSpeedWanted(i) => format!("ω{} wanted [rad/s]", i + 1),
            Voltage(i) => format!("V{} [V]", i + 1),
            // s = ė + λ·e: an angular rate for the attitude surfaces, a speed for position.
            Surface(i) if i < 3 => format!("s_{} [rad/s]", GREEK[i]),
            Surface(i) => format!("s_{} [m/s]", paths::AXES[i - 3]),
            Wind(a) => format!("wind {} [m/s]", ax(a)),
        }
    }

    /// Line colour and width: the truth bold in its axis colour, the reference light grey,
    /// the sensed value thin amber, so that the three read apart in one plot.
    pub fn style(self) -> (Color, f32) {
        use Signal::*;
        let rgb = |(r, g, b): (u8, u8, u8)| Color::from_rgb(r, g, b);
        let light =
            |(r, g, b): (u8, u8, u8)| Color::from_rgb(r / 2 + 128, g / 2 + 128, b / 2 + 128);
        let rotor = |i: usize| ROTOR_COLORS[i % ROTOR_COLORS.len()];
        match self {
            Position(a) | Angle(a) | Wind(a) => (rgb(AXIS_COLORS[a]), 2.0),
            PositionRef(_) | AngleWanted(_) => (rgb(REF_COLOR), 1.5),
            PositionSensed(_) | AngleSensed(_) => (rgb(SENSED_COLOR), 1.0),
            Control(i) => (rgb(ROTOR_COLORS[i]), 1.5),
            RotorSpeed(i) | Voltage(i) => (rgb(rotor(i)), 1.5),
            RotorSpeedWanted(i) => (light(rotor(i)), 1.0),
            Surface(i) => (rgb(AXIS_COLORS[i % 3]), 1.5),
        }
    }

    /// The value at this step, or `None` if the record lacks it (fewer rotor speeds than the
    /// airframe has rotors: logged as NaN, never as a made-up number).
    pub fn value(self, r: &StepRecord) -> Option<f64> {
        use Signal::*;
        Some(match self {
            Position(a) => r.p_w[a],
            PositionRef(a) => r.reference.p_w[a],
            PositionSensed(a) => r.sensed.p_w[a],
            Angle(a) => r.euler[a],
            AngleWanted(2) => r.reference.yaw,
            AngleWanted(a) => r.command.diagnostics.roll_pitch_desired[a],
            AngleSensed(a) => r.sensed.euler[a],
            Control(i) => r.command.u[i],
            RotorSpeed(i) => *r.rotor_speeds.get(i)?,
            RotorSpeedWanted(i) => *r.rotor_speeds_wanted.get(i)?,
            Voltage(i) => *r.voltages.get(i)?,
            Surface(i) => r.command.diagnostics.surfaces[i],
            Wind(a) => r.wind_w[a],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_follow_the_canonical_path_list_with_every_signal_once() {
        for n in [4, 6, 8] {
            let all = Series::all(n);
            let ours: Vec<&str> = all.iter().map(|s| s.path.as_str()).collect();
            assert_eq!(ours, paths::scalar_series());
            let lines: Vec<Signal> = all.iter().flat_map(|s| s.signals.clone()).collect();
            assert_eq!(lines.len(), 9 + 9 + 4 + 3 * n + 6 + 3);
            for (k, a) in lines.iter().enumerate() {
                assert!(!lines[..k].contains(a), "{a:?} twice");
            }
        }
        // Rotor i's actual speed is instance i - 1 of the rotor-speed series (paths' doc).
        let rotors = &Series::all(6)[10];
        assert_eq!(rotors.path, paths::rotor_speeds());
        assert_eq!(rotors.signals[2], Signal::RotorSpeed(2));
        assert_eq!(rotors.signals[6 + 2], Signal::RotorSpeedWanted(2));
    }

    #[test]
    fn labels_carry_units() {
        for s in Series::all(4).iter().flat_map(|s| s.signals.clone()) {
            let l = s.label();
            assert!(l.ends_with(']'), "{l}");
        }
        assert_eq!(Signal::Position(0).label(), "x [m]");
        assert_eq!(Signal::AngleWanted(2).label(), "ψ_ref [rad]");
        assert_eq!(Signal::Control(3).label(), "U4 [N·m]");
    }
}

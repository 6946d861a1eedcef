//! The scalar signals of a step: which value, which entity, how it is labelled and drawn.
//!
//! One [`Signal`] per plotted line. Its entity path comes from [`paths`], its value from the
//! [`StepRecord`]; labels carry the unit, since the viewer shows nothing else about it.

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

impl Signal {
    /// Every signal of a flight with `n_rotors` rotors, in the order of
    /// [`paths::scalar_series`].
    pub fn all(n_rotors: usize) -> Vec<Signal> {
        use Signal::*;
        let mut v = Vec::new();
        for a in 0..3 {
            v.extend([Position(a), PositionRef(a), PositionSensed(a)]);
        }
        for a in 0..3 {
            v.extend([Angle(a), AngleWanted(a), AngleSensed(a)]);
        }
        v.extend((0..4).map(Control));
        for i in 0..n_rotors {
            v.extend([RotorSpeed(i), RotorSpeedWanted(i), Voltage(i)]);
        }
        v.extend((0..6).map(Surface));
        v.extend((0..3).map(Wind));
        v
    }

    /// Entity path.
    pub fn path(self) -> String {
        use Signal::*;
        match self {
            Position(a) => paths::position(paths::AXES[a]),
            PositionRef(a) => paths::position_ref(paths::AXES[a]),
            PositionSensed(a) => paths::position_sensed(paths::AXES[a]),
            Angle(a) => paths::angle(paths::ANGLES[a]),
            AngleWanted(a) => paths::angle_wanted(paths::ANGLES[a]),
            AngleSensed(a) => paths::angle_sensed(paths::ANGLES[a]),
            Control(i) => paths::control(i + 1),
            RotorSpeed(i) => paths::rotor_speed(i + 1),
            RotorSpeedWanted(i) => paths::rotor_speed_wanted(i + 1),
            Voltage(i) => paths::voltage(i + 1),
            Surface(i) => paths::surface(paths::SURFACES[i]),
            Wind(a) => paths::wind(paths::AXES[a]),
        }
    }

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

    /// The value at this step, or `None` if the record lacks it (fewer rotors than the
    /// airframe: logged as a gap rather than a made-up number).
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
    fn signals_follow_the_canonical_path_list() {
        for n in [4, 6, 8] {
            let ours: Vec<String> = Signal::all(n).into_iter().map(Signal::path).collect();
            assert_eq!(ours, paths::scalar_series(n));
        }
    }

    #[test]
    fn labels_carry_units() {
        for s in Signal::all(4) {
            let l = s.label();
            assert!(l.ends_with(']'), "{l}");
        }
        assert_eq!(Signal::Position(0).label(), "x [m]");
        assert_eq!(Signal::AngleWanted(2).label(), "ψ_ref [rad]");
        assert_eq!(Signal::Control(3).label(), "U4 [N·m]");
    }
}

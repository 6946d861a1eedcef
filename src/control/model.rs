//! The airframe the controller *believes*: nominal physical numbers and the paper's model terms
//! a1..a11, b1..b3 of (33).
//!
//! The plant is built from the true airframe; the controller only ever sees this copy, so a model
//! mismatch is simply a plant built from different numbers.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::ControlError;
use crate::airframe::AirframeModel;
use crate::types::RotorVec;

/// Which sign the controller uses for the rotor gyroscopic terms a3, a6 (spec A1).
///
/// With the paper's spins (rotors 1, 3 clockwise) the rotors' angular momentum is
/// `h = Σ s_i·Jr·ω_i·ẑ = −Jr·Ω̄·ẑ`, and the torque on the body `−Ω × h` gives roll `+Jr·Ω̄·θ̇` and
/// pitch `−Jr·Ω̄·φ̇`. The paper prints the opposite signs in (13)/(33).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GyroSign {
    /// `a3 = +Jr/Ix`, `a6 = −Jr/Iy`: what the rapier plant does with the URDF spins.
    #[default]
    Physical,
    /// `a3 = −Jr/Ix`, `a6 = +Jr/Iy`: as printed in the paper (for side-by-side reproduction).
    Paper,
}

impl GyroSign {
    /// Multiplier of the paper's printed a3, a6: +1 for [`GyroSign::Paper`], −1 for physical.
    fn paper_factor(self) -> f64 {
        match self {
            GyroSign::Paper => 1.0,
            GyroSign::Physical => -1.0,
        }
    }
}

/// Nominal airframe numbers used inside the control laws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NominalModel {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Gravitational acceleration (magnitude, along −z world), m/s².
    pub gravity: f64,
    /// Principal inertia `[Ix, Iy, Iz]`, body axes, kg·m².
    pub inertia: Vector3<f64>,
    /// Arm length `l`: the roll/pitch torques are `l·U2`, `l·U3`, m.
    pub arm_m: f64,
    /// Rotor lift coefficient `b`, N·s²/rad².
    pub lift_b: f64,
    /// Rotor drag coefficient `d`, N·m·s²/rad².
    pub drag_d: f64,
    /// Rotor inertia `Jr`, kg·m².
    pub rotor_inertia_jr: f64,
    /// Translational drag `[Kftx, Kfty, Kftz]`, N·s/m.
    pub kft: Vector3<f64>,
    /// Rotational friction `[Kfax, Kfay, Kfaz]`, N·m·s²/rad².
    pub kfa: Vector3<f64>,
    /// Spin sign `s_i` of each rotor (+1 CCW, −1 CW seen from above), in rotor order. Used for
    /// the rotors' net speed Ω̄.
    pub spin_signs: RotorVec,
}

impl NominalModel {
    /// The nominal model of an airframe: arm = mean rotor distance, inertia = the diagonal of the
    /// body inertia tensor (the paper's model assumes principal axes along the body axes).
    pub fn from_airframe(airframe: &AirframeModel, gravity: f64) -> Self {
        let i = &airframe.inertia_b;
        Self {
            mass_kg: airframe.mass_kg,
            gravity,
            inertia: Vector3::new(i[(0, 0)], i[(1, 1)], i[(2, 2)]),
            arm_m: airframe.arm_length(),
            lift_b: airframe.rotor.lift_b,
            drag_d: airframe.rotor.drag_d,
            rotor_inertia_jr: airframe.rotor.inertia_jr,
            kft: airframe.aero.translational_drag,
            kfa: airframe.aero.rotational_friction,
            spin_signs: airframe.rotors.iter().map(|r| r.spin.sign()).collect(),
        }
    }

    /// Checks that every number can be used in the laws (positive where divided by, finite).
    pub fn validate(&self) -> Result<(), ControlError> {
        let positive = [
            ("mass_kg", self.mass_kg),
            ("gravity", self.gravity),
            ("inertia[0]", self.inertia.x),
            ("inertia[1]", self.inertia.y),
            ("inertia[2]", self.inertia.z),
            ("arm_m", self.arm_m),
            ("lift_b", self.lift_b),
            ("drag_d", self.drag_d),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::model(field, value, "finite and > 0"));
            }
        }
        let non_negative = [
            ("rotor_inertia_jr", self.rotor_inertia_jr),
            ("kft[0]", self.kft.x),
            ("kft[1]", self.kft.y),
            ("kft[2]", self.kft.z),
            ("kfa[0]", self.kfa.x),
            ("kfa[1]", self.kfa.y),
            ("kfa[2]", self.kfa.z),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::model(field, value, "finite and >= 0"));
            }
        }
        for (i, &s) in self.spin_signs.iter().enumerate() {
            if s != 1.0 && s != -1.0 {
                return Err(ControlError::model(
                    format!("spin_signs[{i}]"),
                    s,
                    "+1 or -1",
                ));
            }
        }
        Ok(())
    }

    /// The rotors' net speed of (15), generalised: `Ω̄ = −Σ s_i·ω_i`, so that the rotor angular
    /// momentum is `−Jr·Ω̄·ẑ`. With the paper's spins (1, 3 CW) this is `ω1 − ω2 + ω3 − ω4`.
    /// Rotors beyond the shorter of the two lists are ignored.
    pub fn omega_bar(&self, rotor_speeds: &[f64]) -> f64 {
        -self
            .spin_signs
            .iter()
            .zip(rotor_speeds)
            .map(|(s, w)| s * w)
            .sum::<f64>()
    }

    /// a1 = (Iy − Iz)/Ix.
    pub fn a1(&self) -> f64 {
        (self.inertia.y - self.inertia.z) / self.inertia.x
    }
    /// a2 = −Kfax/Ix.
    pub fn a2(&self) -> f64 {
        -self.kfa.x / self.inertia.x
    }
    /// a3 = ∓Jr/Ix: −Jr/Ix as printed ([`GyroSign::Paper`]), +Jr/Ix physically.
    pub fn a3(&self, gyro: GyroSign) -> f64 {
        -gyro.paper_factor() * self.rotor_inertia_jr / self.inertia.x
    }
    /// a4 = (Iz − Ix)/Iy.
    pub fn a4(&self) -> f64 {
        (self.inertia.z - self.inertia.x) / self.inertia.y
    }
    /// a5 = −Kfay/Iy.
    pub fn a5(&self) -> f64 {
        -self.kfa.y / self.inertia.y
    }
    /// a6 = ±Jr/Iy: +Jr/Iy as printed ([`GyroSign::Paper`]), −Jr/Iy physically.
    pub fn a6(&self, gyro: GyroSign) -> f64 {
        gyro.paper_factor() * self.rotor_inertia_jr / self.inertia.y
    }
    /// a7 = (Ix − Iy)/Iz.
    pub fn a7(&self) -> f64 {
        (self.inertia.x - self.inertia.y) / self.inertia.z
    }
    /// a8 = −Kfaz/Iz (C10).
    pub fn a8(&self) -> f64 {
        -self.kfa.z / self.inertia.z
    }
    /// a9 = −Kftx/m.
    pub fn a9(&self) -> f64 {
        -self.kft.x / self.mass_kg
    }
    /// a10 = −Kfty/m.
    pub fn a10(&self) -> f64 {
        -self.kft.y / self.mass_kg
    }
    /// a11 = −Kftz/m (C11).
    pub fn a11(&self) -> f64 {
        -self.kft.z / self.mass_kg
    }
    /// b1 = l/Ix.
    pub fn b1(&self) -> f64 {
        self.arm_m / self.inertia.x
    }
    /// b2 = l/Iy.
    pub fn b2(&self) -> f64 {
        self.arm_m / self.inertia.y
    }
    /// b3 = 1/Iz.
    pub fn b3(&self) -> f64 {
        1.0 / self.inertia.z
    }

    /// All terms at once, for a law that evaluates them every update.
    pub fn terms(&self, gyro: GyroSign) -> ModelTerms {
        ModelTerms {
            a1: self.a1(),
            a2: self.a2(),
            a3: self.a3(gyro),
            a4: self.a4(),
            a5: self.a5(),
            a6: self.a6(gyro),
            a7: self.a7(),
            a8: self.a8(),
            a9: self.a9(),
            a10: self.a10(),
            a11: self.a11(),
            b1: self.b1(),
            b2: self.b2(),
            b3: self.b3(),
        }
    }
}

/// The coefficients of the state-space model (32), evaluated for one gyroscopic sign.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelTerms {
    /// a1 = (Iy − Iz)/Ix.
    pub a1: f64,
    /// a2 = −Kfax/Ix.
    pub a2: f64,
    /// a3 = ∓Jr/Ix (sign per GyroSign).
    pub a3: f64,
    /// a4 = (Iz − Ix)/Iy.
    pub a4: f64,
    /// a5 = −Kfay/Iy.
    pub a5: f64,
    /// a6 = ±Jr/Iy (sign per GyroSign).
    pub a6: f64,
    /// a7 = (Ix − Iy)/Iz.
    pub a7: f64,
    /// a8 = −Kfaz/Iz.
    pub a8: f64,
    /// a9 = −Kftx/m.
    pub a9: f64,
    /// a10 = −Kfty/m.
    pub a10: f64,
    /// a11 = −Kftz/m.
    pub a11: f64,
    /// b1 = l/Ix.
    pub b1: f64,
    /// b2 = l/Iy.
    pub b2: f64,
    /// b3 = 1/Iz.
    pub b3: f64,
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The paper airframe of spec §12 (test-only: no physical numbers in library code).
    /// The nominal model of the paper's airframe, read from the model file (so these tests
    /// also check that `models/zeghlache_quadrotor.urdf` carries the spec's numbers).
    pub(crate) fn paper_model() -> NominalModel {
        NominalModel::from_airframe(&crate::airframe::tests::paper_airframe(), 9.81)
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn paper_terms_match_spec_numbers() {
        let t = paper_model().terms(GyroSign::Paper);
        // Spec §5 quotes 6 significant digits.
        let expected = [
            (t.a1, -1.00026),
            (t.a2, -0.145436),
            (t.a3, -7.41549e-3),
            (t.a4, 1.00026),
            (t.a5, -0.145436),
            (t.a6, 7.41549e-3),
            (t.a8, -0.0829872),
            (t.a9, -1.14547e-3),
            (t.a10, -1.14547e-3),
            (t.a11, -1.30741e-3),
            (t.b1, 65.3117),
            (t.b2, 65.3117),
            (t.b3, 130.606),
        ];
        for (i, (got, want)) in expected.into_iter().enumerate() {
            assert!(close(got, want, 1e-5), "term {i}: {got} vs {want}");
        }
        assert_eq!(t.a7, 0.0);
    }

    /// The paper's airframe has Ix = Iy, so a7 vanishes there; on a body with three different
    /// moments the model's couplings (32) — ṗ = a1·q·r, q̇ = a4·p·r, ṙ = a7·p·q with b·U the
    /// torques — must be Euler's equations I·ω̇ = τ − ω × I·ω.
    #[test]
    fn the_coupling_terms_are_eulers_equations_for_an_asymmetric_body() {
        let mut m = paper_model();
        m.inertia = Vector3::new(0.011, 0.023, 0.031);
        let t = m.terms(GyroSign::Physical);
        let i = nalgebra::Matrix3::from_diagonal(&m.inertia);
        let omega = Vector3::new(0.7, -1.3, 2.1);
        let euler = i.try_inverse().unwrap() * (-omega.cross(&(i * omega)));
        let model = Vector3::new(
            t.a1 * omega.y * omega.z,
            t.a4 * omega.x * omega.z,
            t.a7 * omega.x * omega.y,
        );
        assert!(
            (model - euler).norm() < 1e-12 * euler.norm(),
            "{model} vs {euler}"
        );
        assert!(t.a7 != 0.0);
    }

    #[test]
    fn physical_gyro_sign_flips_a3_a6() {
        let m = paper_model();
        assert_eq!(m.a3(GyroSign::Physical), -m.a3(GyroSign::Paper));
        assert_eq!(m.a6(GyroSign::Physical), -m.a6(GyroSign::Paper));
        assert!(m.a3(GyroSign::Physical) > 0.0 && m.a6(GyroSign::Physical) < 0.0);
    }

    #[test]
    fn omega_bar_with_paper_spins_is_eq_15() {
        let m = paper_model();
        let w = [200.0, 190.0, 210.0, 170.0];
        assert_eq!(m.omega_bar(&w), w[0] - w[1] + w[2] - w[3]);
    }

    #[test]
    fn validate_names_the_field() {
        let mut m = paper_model();
        assert!(m.validate().is_ok());
        m.inertia.y = 0.0;
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("inertia[1]"), "{e}");
        let mut m = paper_model();
        m.spin_signs[2] = 0.5;
        assert!(m
            .validate()
            .unwrap_err()
            .to_string()
            .contains("spin_signs[2]"));
        // Drag and rotor inertia may be zero (the paper's model has no drag terms it cannot
        // do without) but never negative: a negative drag would push the model along its
        // velocity.
        let mut m = paper_model();
        m.kft.z = 0.0;
        m.rotor_inertia_jr = 0.0;
        assert!(m.validate().is_ok());
        for field in ["kft[2]", "rotor_inertia_jr"] {
            let mut m = paper_model();
            match field {
                "kft[2]" => m.kft.z = -0.01,
                _ => m.rotor_inertia_jr = -1e-6,
            }
            let e = m.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}

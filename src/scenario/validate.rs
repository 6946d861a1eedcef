//! Range checks that serde cannot express, each naming its field.

use super::error::ScenarioError;
use super::load::Scenario;
use super::schema::ScenarioFile;
use crate::actuation::{Mixer, MotorKind};
use crate::airframe::load_airframe;
use crate::control::NominalModel;
use crate::sim::{FaultKind, Rates};
use std::path::Path;

/// Checks `file` (read from `path`) and loads its airframe.
pub fn validate(file: ScenarioFile, path: &Path) -> Result<Scenario, ScenarioError> {
    let invalid = |field: &str, message: String| ScenarioError::Invalid {
        path: path.to_path_buf(),
        field: field.to_string(),
        message,
    };
    let positive = |field: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(invalid(field, format!("{v} must be a finite number > 0")))
        }
    };
    let non_negative = |field: &str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(invalid(field, format!("{v} must be a finite number ≥ 0")))
        }
    };
    positive("duration_s", file.duration_s)?;
    positive("physics.rate_hz", file.physics.rate_hz)?;
    non_negative("physics.gravity", file.physics.gravity)?;
    positive("physics.envelope_radius_m", file.physics.envelope_radius_m)?;
    let physics = file.physics.rate_hz;
    let rates = Rates {
        physics_hz: physics,
        control_hz: file.rates.control_hz.unwrap_or(physics),
        sensor_hz: file.rates.sensor_hz.unwrap_or(physics),
        log_hz: file.rates.log_hz.unwrap_or(physics),
    };
    rates
        .schedule()
        .map_err(|e| invalid("rates", e.to_string()))?;

    let m = &file.mismatch;
    let factors = [
        ("mismatch.mass", m.mass),
        ("mismatch.inertia[0]", m.inertia[0]),
        ("mismatch.inertia[1]", m.inertia[1]),
        ("mismatch.inertia[2]", m.inertia[2]),
        ("mismatch.arm", m.arm),
        ("mismatch.lift_b", m.lift_b),
        ("mismatch.drag_d", m.drag_d),
        ("mismatch.rotor_inertia", m.rotor_inertia),
        ("mismatch.motor_beta0", m.motor_beta0),
        ("mismatch.motor_beta1", m.motor_beta1),
        ("mismatch.motor_beta2", m.motor_beta2),
        ("mismatch.motor_gain", m.motor_gain),
        ("mismatch.translational_drag", m.translational_drag),
        ("mismatch.rotational_friction", m.rotational_friction),
    ];
    for (field, v) in factors {
        positive(field, v)?;
    }
    if let MotorKind::FirstOrder { time_constant_s } = file.motors {
        positive("motors.time_constant_s", time_constant_s)?;
    }
    if let MotorKind::Dc { speed_loop_gain } = file.motors {
        non_negative("motors.speed_loop_gain", speed_loop_gain)?;
    }
    check_sensors(&file, path, physics)?;

    let base = path.parent().unwrap_or(Path::new("."));
    let model_path = base.join(&file.airframe.model);
    if !model_path.exists() {
        return Err(invalid(
            "airframe.model",
            format!("file not found: {}", model_path.display()),
        ));
    }
    let sidecar = file.airframe.sidecar.as_ref().map(|s| base.join(s));
    if let Some(s) = &sidecar {
        if !s.exists() {
            return Err(invalid(
                "airframe.sidecar",
                format!("file not found: {}", s.display()),
            ));
        }
    }
    let loaded = load_airframe(&model_path, sidecar.as_deref()).map_err(|source| {
        ScenarioError::Airframe {
            scenario: path.to_path_buf(),
            source,
        }
    })?;
    let airframe = loaded.model;
    let mut warnings = loaded.warnings;
    Mixer::new(&airframe).map_err(|e| invalid("airframe.model", e.to_string()))?;
    super::mismatch::apply(&airframe, m).map_err(|e| invalid("mismatch", e))?;

    file.controller
        .build(NominalModel::from_airframe(&airframe, file.physics.gravity))
        .map_err(|e| invalid("controller", e.to_string()))?;
    file.reference
        .build()
        .map_err(|e| invalid("reference", e.to_string()))?;
    crate::wind::build_wind(&file.wind, rates.dt(), file.seed)
        .map_err(|e| invalid("wind", e.to_string()))?;
    warnings.extend(crate::wind::wind_warnings(
        &file.wind,
        file.duration_s,
        rates.dt(),
    ));

    let n = airframe.rotors.len();
    for (i, f) in file.fault.iter().enumerate() {
        let field = format!("fault[{i}]");
        non_negative(&format!("{field}.at_s"), f.at_s)?;
        if f.at_s > file.duration_s {
            warnings.push(format!(
                "{field} at {} s comes after the flight ends at {} s",
                f.at_s, file.duration_s
            ));
        }
        match &f.kind {
            FaultKind::RotorThrustLoss { rotor, fraction } => {
                check_rotor(&invalid, &field, *rotor, n)?;
                if !(0.0..=1.0).contains(fraction) {
                    return Err(invalid(
                        &format!("{field}.fraction"),
                        format!("{fraction} must be in [0, 1]"),
                    ));
                }
            }
            FaultKind::MotorStuck { rotor } => check_rotor(&invalid, &field, *rotor, n)?,
            FaultKind::SensorDropout { duration_s } => {
                positive(&format!("{field}.duration_s"), *duration_s)?
            }
            FaultKind::SensorNan => {}
        }
    }
    if let Some(w) = file.initial.rotor_speed {
        non_negative("initial.rotor_speed", w)?;
    }
    let name = file.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into())
    });
    Ok(Scenario {
        path: path.to_path_buf(),
        name,
        file,
        airframe,
        rates,
        warnings,
    })
}

fn check_rotor(
    invalid: &dyn Fn(&str, String) -> ScenarioError,
    field: &str,
    rotor: usize,
    n: usize,
) -> Result<(), ScenarioError> {
    if rotor == 0 || rotor > n {
        return Err(invalid(
            &format!("{field}.rotor"),
            format!("{rotor} is not a rotor of this airframe (1..={n})"),
        ));
    }
    Ok(())
}

fn check_sensors(file: &ScenarioFile, path: &Path, physics_hz: f64) -> Result<(), ScenarioError> {
    let s = &file.sensors;
    let invalid = |field: &str, message: String| ScenarioError::Invalid {
        path: path.to_path_buf(),
        field: format!("sensors.{field}"),
        message,
    };
    for (name, c) in [
        ("position", &s.position),
        ("velocity", &s.velocity),
        ("attitude", &s.attitude),
        ("euler_rates", &s.euler_rates),
    ] {
        for (what, v) in [
            ("noise_std", c.noise_std),
            ("bias_walk_std", c.bias_walk_std),
            ("quantization", c.quantization),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(
                    &format!("{name}.{what}"),
                    format!("{v} must be a finite number ≥ 0"),
                ));
            }
        }
    }
    for (what, v) in [
        ("noise_std", s.rotor_speed.noise_std),
        ("quantization", s.rotor_speed.quantization),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(invalid(
                &format!("rotor_speed.{what}"),
                format!("{v} must be a finite number ≥ 0"),
            ));
        }
    }
    let steps = s.delay_s * physics_hz;
    if !(s.delay_s.is_finite() && s.delay_s >= 0.0) || (steps - steps.round()).abs() > 1e-6 {
        return Err(invalid(
            "delay_s",
            format!(
                "{} s must be ≥ 0 and a whole number of physics steps (1/{physics_hz} s)",
                s.delay_s
            ),
        ));
    }
    Ok(())
}

//! Range checks that serde cannot express, each naming its field.

use super::error::ScenarioError;
use super::fleet::ScenarioVehicle;
use super::load::Scenario;
use super::schema::ScenarioFile;
use crate::actuation::{Mixer, MotorKind};
use crate::airframe::{AirframeCache, LoadOptions, PackagePath};
use crate::control::ControlError;
use crate::control::ControllerContext;
use crate::reference::ReferenceError;
use crate::sim::{FaultKind, RateError, Rates};
use crate::wind::WindError;
use std::path::{Path, PathBuf};

/// Checks `file` (read from `path`) and loads its airframe through `airframes` (a fleet's
/// vehicles of one airframe, or a campaign's flights, load each URDF once).
pub fn validate(
    mut file: ScenarioFile,
    path: &Path,
    airframes: &AirframeCache,
) -> Result<Scenario, ScenarioError> {
    let c = FieldChecks { path };
    c.positive("duration_s", file.duration_s)?;
    c.positive("physics.rate_hz", file.physics.rate_hz)?;
    c.non_negative("physics.gravity", file.physics.gravity)?;
    c.positive("physics.envelope_radius_m", file.physics.envelope_radius_m)?;
    let physics = file.physics.rate_hz;
    let rates = Rates {
        physics_hz: physics,
        control_hz: file.rates.control_hz.unwrap_or(physics),
        sensor_hz: file.rates.sensor_hz.unwrap_or(physics),
        log_hz: file.rates.log_hz.unwrap_or(physics),
    };
    rates.schedule().map_err(|e| match e {
        RateError::NotPositive { name, value } => c.range(
            &rate_field(name),
            &format!("{value} Hz"),
            "must be a finite number > 0",
        ),
        RateError::NotDivisor {
            name,
            value,
            physics,
        } => c.range(
            &rate_field(name),
            &format!("{value} Hz"),
            &format!(
                "must divide the physics rate {physics} Hz (the ratio must be a whole number)"
            ),
        ),
    })?;

    let drafts = super::fleet::drafts(&file, path)?;
    let mut warnings = Vec::new();
    let mut vehicles = Vec::with_capacity(drafts.len());
    for draft in drafts {
        vehicles.push(check_vehicle(
            draft,
            &file,
            &rates,
            path,
            airframes,
            &mut warnings,
        )?);
    }
    if file.vehicle.is_empty() {
        // The one vehicle's motors with the airframe's numbers, as the file is read back.
        file.motors = vehicles[0].motors;
    }
    crate::wind::build_wind(&file.wind, rates.dt(), file.seed).map_err(|e| match e {
        WindError::InvalidField {
            index,
            field,
            value,
            requirement,
        } => c.range(&format!("wind[{index}].{field}"), &value, &requirement),
        e => c.invalid("wind", e.to_string()),
    })?;
    warnings.extend(crate::wind::wind_warnings(
        &file.wind,
        file.duration_s,
        rates.dt(),
    ));
    if let Some(criteria) = &file.criteria {
        criteria.check().map_err(|(key, value, requirement)| {
            c.range(&format!("criteria.{key}"), &value, requirement)
        })?;
    }
    let layout = super::world_layout::resolve(&file, &vehicles, path, &mut warnings)?;
    if let Some(p) = file.criteria.as_ref().and_then(|c| c.payload.as_ref()) {
        if !layout.bodies.iter().any(|b| b.name == p.body) {
            return Err(c.invalid(
                "criteria.payload.body",
                format!("no body is named `{}`", p.body),
            ));
        }
    }
    let airframe = vehicles[0].airframe.clone();
    let joints =
        super::joints::resolve(&file.joint, &airframe, vehicles.len() > 1, path, rates.dt())?;
    let mut layout = layout;
    layout.joints = (vehicles.len() == 1)
        .then(|| airframe.articulation.links.iter())
        .into_iter()
        .flatten()
        .map(|l| l.joint.name.clone())
        .collect();
    layout.sensed_joints = joints
        .iter()
        .filter(|j| j.sensor.is_some())
        .map(|j| j.joint)
        .collect();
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
        vehicles,
        rates,
        layout,
        joints,
        warnings,
        overrides: Vec::new(),
    })
}

/// Checks one vehicle's sections as a single-vehicle file's are checked (errors name the field
/// as the file spells it for that vehicle) and loads its airframe.
fn check_vehicle(
    draft: super::fleet::Draft,
    file: &ScenarioFile,
    rates: &Rates,
    path: &Path,
    airframes: &AirframeCache,
    warnings: &mut Vec<String>,
) -> Result<ScenarioVehicle, ScenarioError> {
    let c = FieldChecks { path };
    let d = &draft;
    let v = &draft.vehicle;
    let m = &v.mismatch;
    let factors = [
        ("mass", m.mass),
        ("inertia[0]", m.inertia[0]),
        ("inertia[1]", m.inertia[1]),
        ("inertia[2]", m.inertia[2]),
        ("arm", m.arm),
        ("lift_b", m.lift_b),
        ("drag_d", m.drag_d),
        ("rotor_inertia", m.rotor_inertia),
        ("motor_beta0", m.motor_beta0),
        ("motor_beta1", m.motor_beta1),
        ("motor_beta2", m.motor_beta2),
        ("motor_gain", m.motor_gain),
        ("translational_drag", m.translational_drag),
        ("rotational_friction", m.rotational_friction),
    ];
    for (field, value) in factors {
        c.positive(&d.field("mismatch", &format!(".{field}")), value)?;
    }
    for (link, &value) in &m.link_mass {
        c.positive(&d.field("mismatch", &format!(".link_mass.{link}")), value)?;
    }
    if let MotorKind::FirstOrder {
        time_constant_s: Some(tau),
    } = v.motors
    {
        c.positive(&d.field("motors", ".time_constant_s"), tau)?;
    }
    if let MotorKind::Dc { speed_loop_gain } = v.motors {
        c.non_negative(&d.field("motors", ".speed_loop_gain"), speed_loop_gain)?;
    }
    check_sensors(&v.sensors, &d.field("sensors", ""), path, rates.physics_hz)?;

    let base = path.parent().unwrap_or(Path::new("."));
    let section = &v.airframe_section;
    let model_path = base.join(&section.model);
    if !model_path.exists() {
        return Err(c.invalid(
            &d.field("airframe", ".model"),
            not_found(&section.model, &model_path),
        ));
    }
    let sidecar = section.sidecar.as_ref().map(|s| base.join(s));
    if let (Some(s), Some(given)) = (&sidecar, &section.sidecar) {
        if !s.exists() {
            return Err(c.invalid(&d.field("airframe", ".sidecar"), not_found(given, s)));
        }
    }
    let package_dirs: Vec<PathBuf> = section.package_path.iter().map(|d| base.join(d)).collect();
    for (given, dir) in section.package_path.iter().zip(&package_dirs) {
        if !dir.is_dir() {
            return Err(c.invalid(
                &d.field("airframe", ".package_path"),
                format!(
                    "\"{given}\" is not a directory (looked at {})",
                    dir.display()
                ),
            ));
        }
    }
    let options = LoadOptions {
        package_path: PackagePath::with_environment(&package_dirs),
        mesh_collision: section.mesh_collision,
    };
    let loaded = airframes
        .load(&model_path, sidecar.as_deref(), &options)
        .map_err(|source| ScenarioError::Airframe {
            scenario: path.to_path_buf(),
            source,
        })?;
    let airframe = loaded.model;
    warnings.extend(loaded.warnings);
    let motor_field = |f: &str, message: String| c.invalid(&d.prefixed("motors", f), message);
    let motors = resolve_motors(v.motors, &airframe, &motor_field)?;
    Mixer::new(&airframe).map_err(|e| c.invalid(&d.field("airframe", ".model"), e.to_string()))?;
    for (link, &factor) in &m.link_mass {
        airframe
            .clone()
            .scale_link_mass(link, factor)
            .map_err(|e| c.invalid(&d.field("mismatch", &format!(".link_mass.{link}")), e))?;
    }
    super::mismatch::apply(&airframe, m).map_err(|e| c.invalid(&d.field("mismatch", ""), e))?;

    let context = ControllerContext::new(&airframe, file.physics.gravity, rates.control_hz);
    v.controller.build(&context).map_err(|e| match e {
        ControlError::InvalidParameter {
            field,
            value,
            requirement,
        } => c.range(
            &d.prefixed("controller", &field),
            &value,
            &format!("must be {requirement}"),
        ),
        ControlError::Params {
            kind,
            field: Some(field),
            message,
        } => c.invalid(
            &d.field("controller", &format!(".{field}")),
            format!("{message} (controller kind \"{kind}\")"),
        ),
        e => c.invalid(&d.field("controller", ""), e.to_string()),
    })?;
    v.reference.build().map_err(|e| match e {
        ReferenceError::InvalidValue {
            field,
            value,
            requirement,
        } => c.range(
            &d.prefixed("reference", &field),
            &value,
            &format!("must be {requirement}"),
        ),
        e => c.invalid(&d.field("reference", ""), e.to_string()),
    })?;

    let n = airframe.rotors.len();
    for (i, f) in v.faults.iter().enumerate() {
        let field = d.field("fault", &format!("[{i}]"));
        c.non_negative(&format!("{field}.at_s"), f.at_s)?;
        if f.at_s > file.duration_s {
            warnings.push(format!(
                "{field} at {} s comes after the flight ends at {} s",
                f.at_s, file.duration_s
            ));
        }
        match &f.kind {
            FaultKind::RotorThrustLoss { rotor, fraction } => {
                check_rotor(&c, &field, *rotor, n)?;
                if !(0.0..=1.0).contains(fraction) {
                    return Err(c.range(
                        &format!("{field}.fraction"),
                        fraction,
                        "must be in [0, 1]",
                    ));
                }
            }
            FaultKind::MotorStuck { rotor } => check_rotor(&c, &field, *rotor, n)?,
            FaultKind::SensorDropout { duration_s } => {
                c.positive(&format!("{field}.duration_s"), *duration_s)?
            }
            FaultKind::SensorNan => {}
        }
    }
    if let Some(w) = v.initial.rotor_speed {
        c.non_negative(&d.field("initial", ".rotor_speed"), w)?;
    }
    let ground_effect = match &file.physics.ground_effect {
        None => None,
        Some(_) if file.physics.ground == crate::sim::GroundPolicy::None => {
            return Err(c.invalid(
                "physics.ground_effect",
                "ground effect needs a ground: set physics.ground = \"allowed\" or \"crash\""
                    .into(),
            ))
        }
        Some(spec) => Some(
            crate::actuation::GroundEffect::new(spec, &airframe)
                .map_err(|e| c.invalid("physics.ground_effect", e))?,
        ),
    };
    if let Some(spec) = &file.physics.downwash {
        let dw =
            crate::actuation::Downwash::new(spec).map_err(|e| c.invalid("physics.downwash", e))?;
        if dw.rotor_radius(&airframe).is_none() {
            return Err(c.invalid(
                "physics.downwash",
                format!(
                    "rotor_radius_m is needed: {} has no collision cylinder on its rotor links",
                    airframe.source.display()
                ),
            ));
        }
    }
    let vehicle = draft.vehicle;
    Ok(ScenarioVehicle {
        motors,
        ground_effect,
        ..vehicle.with_airframe(airframe)
    })
}

/// The scenario's motor model with the airframe's numbers filled in where the scenario leaves
/// them out, or an error saying which numbers the chosen model lacks and where to give them.
fn resolve_motors(
    kind: MotorKind,
    airframe: &crate::airframe::AirframeModel,
    invalid: &dyn Fn(&str, String) -> ScenarioError,
) -> Result<MotorKind, ScenarioError> {
    match kind {
        MotorKind::Dc { .. } if airframe.motor.is_none() => Err(invalid(
            "motors.kind",
            format!(
                "\"dc\" (the default) needs the airframe's DC-motor coefficients, and {} gives none: \
                 set motors.kind = \"first_order\" (with time_constant_s) or \"ideal\", or add \
                 [motor] beta0, beta1, beta2, gain, voltage_min, voltage_max to its sidecar",
                airframe.source.display()
            ),
        )),
        MotorKind::FirstOrder {
            time_constant_s: None,
        } => match airframe.first_order.time_constant_s {
            Some(tau) => Ok(MotorKind::FirstOrder {
                time_constant_s: Some(tau),
            }),
            None => Err(invalid(
                "motors.time_constant_s",
                format!(
                    "missing, and {} gives none: set motors.time_constant_s, or [motor] \
                     time_constant_s in the airframe's sidecar",
                    airframe.source.display()
                ),
            )),
        },
        other => Ok(other),
    }
}

/// The one form of a range error (see [`ScenarioError::OutOfRange`]).
/// The errors of a field check, naming the scenario file `path`.
struct FieldChecks<'a> {
    path: &'a Path,
}

impl FieldChecks<'_> {
    fn invalid(&self, field: &str, message: String) -> ScenarioError {
        ScenarioError::Invalid {
            path: self.path.to_path_buf(),
            field: field.to_string(),
            message,
        }
    }

    fn range(
        &self,
        field: &str,
        value: &dyn std::fmt::Display,
        requirement: &str,
    ) -> ScenarioError {
        out_of_range(self.path, field, value, requirement)
    }

    fn positive(&self, field: &str, v: f64) -> Result<(), ScenarioError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.range(field, &v, "must be a finite number > 0"))
        }
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<(), ScenarioError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.range(field, &v, "must be a finite number ≥ 0"))
        }
    }
}

fn out_of_range(
    path: &Path,
    field: &str,
    value: &dyn std::fmt::Display,
    requirement: &str,
) -> ScenarioError {
    ScenarioError::OutOfRange {
        path: path.to_path_buf(),
        field: field.to_string(),
        value: value.to_string(),
        requirement: requirement.to_string(),
    }
}

/// "file not found" with the path as written and where it was looked for: relative paths are
/// read from the scenario file's directory, which is not always the one the user is in.
fn not_found(given: &str, resolved: &Path) -> String {
    let absolute = std::path::absolute(resolved).unwrap_or_else(|_| resolved.to_path_buf());
    format!(
        "file not found: {given} (looked for {}, relative to the scenario file)",
        absolute.display()
    )
}

/// The scenario key of a rate named by [`Rates::schedule`].
fn rate_field(name: &str) -> String {
    match name {
        "physics_hz" => "physics.rate_hz".into(),
        other => format!("rates.{other}"),
    }
}

fn check_rotor(
    c: &FieldChecks<'_>,
    field: &str,
    rotor: usize,
    n: usize,
) -> Result<(), ScenarioError> {
    if rotor == 0 || rotor > n {
        return Err(c.range(
            &format!("{field}.rotor"),
            &rotor,
            &format!("must be a rotor of this airframe (1..={n})"),
        ));
    }
    Ok(())
}

fn check_sensors(
    s: &crate::sensors::SensorSpec,
    section: &str,
    path: &Path,
    physics_hz: f64,
) -> Result<(), ScenarioError> {
    let range = |field: &str, value: &dyn std::fmt::Display, requirement: String| {
        out_of_range(path, &format!("{section}.{field}"), value, &requirement)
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
                return Err(range(
                    &format!("{name}.{what}"),
                    &v,
                    "must be a finite number ≥ 0".into(),
                ));
            }
        }
    }
    for (what, v) in [
        ("noise_std", s.rotor_speed.noise_std),
        ("quantization", s.rotor_speed.quantization),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(range(
                &format!("rotor_speed.{what}"),
                &v,
                "must be a finite number ≥ 0".into(),
            ));
        }
    }
    let steps = s.delay_s * physics_hz;
    if !(s.delay_s.is_finite() && s.delay_s >= 0.0) || (steps - steps.round()).abs() > 1e-6 {
        return Err(range(
            "delay_s",
            &format!("{} s", s.delay_s),
            format!("must be ≥ 0 and a whole number of physics steps (1/{physics_hz} s)"),
        ));
    }
    Ok(())
}

//! quadlab's additions to URDF: which links are rotors and the propeller, motor and aerodynamic
//! coefficients. They come from a `<quadlab>` element in the URDF or from a sidecar TOML beside a
//! URDF written elsewhere (a ROS description package, say), which is then loaded unedited.

use super::error::AirframeError;
use super::model::Spin;
use serde::Deserialize;
use std::path::Path;

/// One rotor: the link that carries it and its spin seen from above.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorEntry {
    /// URDF link name.
    pub link: String,
    /// `cw` or `ccw` seen from above along the thrust axis.
    pub spin: Spin,
}

/// Propeller coefficients (SI).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PropellerEntry {
    /// `b`, N·s²/rad².
    pub lift: f64,
    /// `d`, N·m·s²/rad².
    pub drag: f64,
    /// `Jr`, kg·m².
    pub inertia: f64,
}

/// DC-motor coefficients of (17).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotorEntry {
    /// β0, rad/s².
    pub beta0: f64,
    /// β1, 1/s.
    pub beta1: f64,
    /// β2, 1/rad.
    pub beta2: f64,
    /// b_m, rad/(s²·V).
    pub gain: f64,
    /// V.
    pub voltage_min: f64,
    /// V.
    pub voltage_max: f64,
}

/// Body aerodynamics.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AeroEntry {
    /// Kft per axis, N·s/m.
    pub translational_drag: [f64; 3],
    /// Kfa per axis, N·m·s²/rad².
    pub rotational_friction: [f64; 3],
}

/// The extension, each part optional so a sidecar can override only what it names.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AirframeExtension {
    /// Rotors in numbering order (`[[rotor]]` in TOML).
    #[serde(default)]
    pub rotor: Vec<RotorEntry>,
    /// Propeller coefficients.
    pub propeller: Option<PropellerEntry>,
    /// Motor coefficients.
    pub motor: Option<MotorEntry>,
    /// Aerodynamic coefficients.
    pub aero: Option<AeroEntry>,
}

impl AirframeExtension {
    /// Parts of `over` replace those of `self` (rotors as a whole list).
    pub fn overridden_by(mut self, over: AirframeExtension) -> AirframeExtension {
        if !over.rotor.is_empty() {
            self.rotor = over.rotor;
        }
        self.propeller = over.propeller.or(self.propeller);
        self.motor = over.motor.or(self.motor);
        self.aero = over.aero.or(self.aero);
        self
    }

    /// Reads a sidecar TOML file.
    pub fn from_sidecar(path: &Path) -> Result<AirframeExtension, AirframeError> {
        let text = std::fs::read_to_string(path).map_err(|source| AirframeError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        toml::from_str(&text).map_err(|e| AirframeError::Sidecar {
            path: path.to_path_buf(),
            message: crate::scenario::describe_toml_error(&text, &e),
        })
    }

    /// Reads the `<quadlab>` element of a parsed URDF document, if there is one.
    pub fn from_urdf_document(
        doc: &roxmltree::Document<'_>,
        path: &Path,
    ) -> Result<AirframeExtension, AirframeError> {
        let mut ext = AirframeExtension::default();
        let Some(node) = doc
            .root_element()
            .children()
            .find(|n| n.has_tag_name("quadlab"))
        else {
            return Ok(ext);
        };
        for child in node.children().filter(|n| n.is_element()) {
            let at = XmlAt {
                doc,
                node: child,
                path,
            };
            match child.tag_name().name() {
                "rotor" => {
                    at.only_attributes(&["link", "spin"])?;
                    let spin = match at.text("spin")? {
                        "cw" => Spin::Cw,
                        "ccw" => Spin::Ccw,
                        other => {
                            return Err(at.error(format!(
                                "spin = \"{other}\" must be \"cw\" or \"ccw\""
                            )))
                        }
                    };
                    ext.rotor.push(RotorEntry {
                        link: at.text("link")?.to_string(),
                        spin,
                    });
                }
                "propeller" => {
                    at.only_attributes(&["lift", "drag", "inertia"])?;
                    ext.propeller = Some(PropellerEntry {
                        lift: at.number("lift")?,
                        drag: at.number("drag")?,
                        inertia: at.number("inertia")?,
                    });
                }
                "motor" => {
                    let names = ["beta0", "beta1", "beta2", "gain", "voltage_min", "voltage_max"];
                    at.only_attributes(&names)?;
                    ext.motor = Some(MotorEntry {
                        beta0: at.number("beta0")?,
                        beta1: at.number("beta1")?,
                        beta2: at.number("beta2")?,
                        gain: at.number("gain")?,
                        voltage_min: at.number("voltage_min")?,
                        voltage_max: at.number("voltage_max")?,
                    });
                }
                "aero" => {
                    at.only_attributes(&["translational_drag", "rotational_friction"])?;
                    ext.aero = Some(AeroEntry {
                        translational_drag: at.triple("translational_drag")?,
                        rotational_friction: at.triple("rotational_friction")?,
                    });
                }
                other => {
                    return Err(at.error(format!(
                        "unknown element <{other}> in <quadlab> (expected rotor, propeller, motor, aero)"
                    )))
                }
            }
        }
        Ok(ext)
    }
}

/// An element being read, for error messages that carry file, line and element.
struct XmlAt<'a, 'input> {
    doc: &'a roxmltree::Document<'input>,
    node: roxmltree::Node<'a, 'input>,
    path: &'a Path,
}

impl XmlAt<'_, '_> {
    fn error(&self, message: String) -> AirframeError {
        let line = self.doc.text_pos_at(self.node.range().start).row;
        AirframeError::invalid(
            self.path,
            Some(line),
            format!("<quadlab>/<{}>", self.node.tag_name().name()),
            message,
        )
    }

    fn only_attributes(&self, allowed: &[&str]) -> Result<(), AirframeError> {
        for a in self.node.attributes() {
            if !allowed.contains(&a.name()) {
                return Err(self.error(format!(
                    "unknown attribute `{}` (expected one of: {})",
                    a.name(),
                    allowed.join(", ")
                )));
            }
        }
        Ok(())
    }

    fn text(&self, name: &str) -> Result<&str, AirframeError> {
        self.node
            .attribute(name)
            .ok_or_else(|| self.error(format!("missing attribute `{name}`")))
    }

    fn number(&self, name: &str) -> Result<f64, AirframeError> {
        let raw = self.text(name)?;
        parse_finite(raw)
            .ok_or_else(|| self.error(format!("{name} = \"{raw}\" is not a finite number")))
    }

    fn triple(&self, name: &str) -> Result<[f64; 3], AirframeError> {
        let raw = self.text(name)?;
        let values: Option<Vec<f64>> = raw.split_whitespace().map(parse_finite).collect();
        match values.as_deref() {
            Some(&[a, b, c]) => Ok([a, b, c]),
            _ => Err(self.error(format!("{name} = \"{raw}\" must be three finite numbers"))),
        }
    }
}

/// Parses a number and accepts it only if finite.
pub(crate) fn parse_finite(raw: &str) -> Option<f64> {
    raw.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

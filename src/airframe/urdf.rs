//! URDF → [`AirframeModel`]: the kinematic tree, mass properties merged over all links, rotor
//! frames, collision primitives, and quadlab's coefficients (from `<quadlab>` or a sidecar).
//!
//! Like Drake's parser, this reads the file and checks what it got; it is not part of the plant.

use super::attributes::check_attributes;
use super::error::AirframeError;
use super::extension::AirframeExtension;
use super::mass::{check_inertia, merge, LinkMass};
use super::model::*;
use super::xml_guard::check_nesting;
use crate::types::MAX_ROTORS;
use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// A loaded airframe and what the loader noticed but accepted.
#[derive(Clone, Debug)]
pub struct LoadedAirframe {
    /// The airframe.
    pub model: AirframeModel,
    /// Things worth telling the user (mesh collisions skipped, unresolvable `package://` URIs).
    pub warnings: Vec<String>,
}

/// The largest URDF file quadlab reads, bytes. A multirotor's URDF is a few kilobytes (meshes
/// live in files of their own); anything this big is not an airframe description, and refusing
/// it up front keeps a stray multi-gigabyte file from being read into memory.
pub const MAX_URDF_BYTES: u64 = 16 * 1024 * 1024;

/// Loads an airframe from a URDF file, with an optional sidecar TOML whose sections override
/// the URDF's `<quadlab>` element (or supply it, for a URDF written elsewhere).
pub fn load_airframe(
    urdf_path: &Path,
    sidecar: Option<&Path>,
) -> Result<LoadedAirframe, AirframeError> {
    let bytes = crate::input::read_limited(urdf_path, MAX_URDF_BYTES).map_err(|e| match e {
        crate::input::ReadLimitedError::Io(source) => AirframeError::Read {
            path: urdf_path.to_path_buf(),
            source,
        },
        crate::input::ReadLimitedError::TooLarge { limit } => AirframeError::invalid(
            urdf_path,
            None,
            "file",
            format!("larger than {limit} bytes: not a URDF airframe"),
        ),
    })?;
    let text = crate::input::utf8_or_line(bytes).map_err(|(line, column, message)| {
        AirframeError::Xml {
            path: urdf_path.to_path_buf(),
            line,
            column,
            message,
        }
    })?;
    parse_airframe(&text, urdf_path, sidecar)
}

/// Parses URDF text; `path` is used for messages and to resolve relative mesh files.
pub fn parse_airframe(
    text: &str,
    path: &Path,
    sidecar: Option<&Path>,
) -> Result<LoadedAirframe, AirframeError> {
    check_nesting(text).map_err(|r| {
        AirframeError::invalid(
            path,
            Some(r.line),
            format!("column {}", r.column),
            format!("{}: refused before parsing", r.message),
        )
    })?;
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        AirframeError::Xml {
            path: path.to_path_buf(),
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })?;
    if !doc.root_element().has_tag_name("robot") {
        return Err(AirframeError::invalid(
            path,
            Some(1),
            format!("<{}>", doc.root_element().tag_name().name()),
            "the root element of a URDF must be <robot>",
        ));
    }
    check_attributes(&doc, path)?;
    let mut ext = AirframeExtension::from_urdf_document(&doc, path)?;
    if let Some(sidecar) = sidecar {
        ext = ext.overridden_by(AirframeExtension::from_sidecar(sidecar)?);
    }
    let robot = urdf_rs::read_from_string(text).map_err(|e| AirframeError::Urdf {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut link_nodes = HashMap::new();
    for node in doc.root_element().children() {
        if let Some(name) = node.attribute("name").filter(|_| node.has_tag_name("link")) {
            link_nodes.entry(name).or_insert(node);
        }
    }
    Builder {
        path,
        doc: &doc,
        link_nodes,
        robot: &robot,
        warnings: Vec::new(),
    }
    .build(ext)
}

struct Builder<'a, 'input> {
    path: &'a Path,
    doc: &'a roxmltree::Document<'input>,
    /// `<link>` elements by name (the first of each name), so that per-link look-ups stay
    /// cheap on a file with very many links.
    link_nodes: HashMap<&'a str, roxmltree::Node<'a, 'input>>,
    robot: &'a urdf_rs::Robot,
    warnings: Vec<String>,
}

impl<'a, 'input> Builder<'a, 'input> {
    fn line_of_link(&self, name: &str) -> Option<u32> {
        self.link_node(name)
            .map(|n| self.doc.text_pos_at(n.range().start).row)
    }

    fn link_node(&self, name: &str) -> Option<roxmltree::Node<'a, 'input>> {
        self.link_nodes.get(name).copied()
    }

    fn invalid(&self, link: &str, element: &str, message: impl Into<String>) -> AirframeError {
        AirframeError::invalid(
            self.path,
            self.line_of_link(link),
            format!("link \"{link}\"{element}"),
            message,
        )
    }

    fn build(mut self, ext: AirframeExtension) -> Result<LoadedAirframe, AirframeError> {
        let poses = self.link_poses()?;
        let root = self.root_link()?;
        let mass = self.merged_mass(&poses, &root)?;
        let rotors = self.rotors(&ext, &poses, &mass.com)?;
        let collision = self.collision_shapes(&poses, &mass.com)?;
        let (rotor, motor, aero) = self.coefficients(&ext)?;
        let model = AirframeModel {
            name: self.robot.name.clone(),
            source: self.path.to_path_buf(),
            mass_kg: mass.mass,
            com_base: mass.com,
            inertia_b: mass.inertia,
            rotors,
            rotor,
            motor,
            aero,
            collision,
        };
        Ok(LoadedAirframe {
            model,
            warnings: self.warnings,
        })
    }

    /// The one link that is nobody's child.
    fn root_link(&self) -> Result<String, AirframeError> {
        let children: HashSet<&str> = self
            .robot
            .joints
            .iter()
            .map(|j| j.child.link.as_str())
            .collect();
        let roots: Vec<&str> = self
            .robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| !children.contains(n))
            .collect();
        match roots.as_slice() {
            [one] => Ok(one.to_string()),
            [] => Err(AirframeError::invalid(
                self.path,
                None,
                "<robot>",
                "no links, or the joints form a cycle: no root link",
            )),
            many => Err(AirframeError::invalid(
                self.path,
                None,
                "<robot>",
                format!(
                    "the links do not form one tree: several roots ({})",
                    many.join(", ")
                ),
            )),
        }
    }

    /// Every link's pose in the root-link frame, walking the joint tree from the root.
    ///
    /// The tree is checked on the way, so that later stages may look up any link's pose: link
    /// names are unique, joints name existing links, no link has two parents, and every link
    /// hangs from the root (a cycle of joints apart from the root would leave links unplaced).
    fn link_poses(&self) -> Result<HashMap<String, Isometry3<f64>>, AirframeError> {
        let mut names = HashSet::new();
        for l in &self.robot.links {
            if !names.insert(l.name.as_str()) {
                return Err(self.invalid(&l.name, "", "two links have this name"));
            }
        }
        let root = self.root_link()?;
        let mut parent_of: HashMap<&str, &str> = HashMap::new();
        let mut joints_from: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        for j in &self.robot.joints {
            for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !names.contains(link.as_str()) {
                    return Err(AirframeError::invalid(
                        self.path,
                        None,
                        format!("joint \"{}\" <{role} link>", j.name),
                        format!("names link \"{link}\", which does not exist"),
                    ));
                }
            }
            if let Some(other) = parent_of.insert(&j.child.link, &j.parent.link) {
                return Err(AirframeError::invalid(
                    self.path,
                    None,
                    format!("joint \"{}\" <child link>", j.name),
                    format!(
                        "link \"{}\" is already the child of link \"{other}\": a URDF is a tree",
                        j.child.link
                    ),
                ));
            }
            joints_from.entry(&j.parent.link).or_default().push(j);
        }
        let mut poses = HashMap::new();
        poses.insert(root.clone(), Isometry3::identity());
        let mut todo = vec![root];
        while let Some(parent) = todo.pop() {
            let x_root_parent = poses[&parent];
            for j in joints_from.get(parent.as_str()).into_iter().flatten() {
                let origin = pose(&j.origin).ok_or_else(|| {
                    AirframeError::invalid(
                        self.path,
                        None,
                        format!("joint \"{}\" <origin>", j.name),
                        "non-finite xyz or rpy",
                    )
                })?;
                poses.insert(j.child.link.clone(), x_root_parent * origin);
                todo.push(j.child.link.clone());
            }
        }
        if let Some(lost) = self
            .robot
            .links
            .iter()
            .find(|l| !poses.contains_key(&l.name))
        {
            return Err(self.invalid(
                &lost.name,
                "",
                "not connected to the root link (its joints form a cycle)",
            ));
        }
        Ok(poses)
    }

    fn merged_mass(
        &self,
        poses: &HashMap<String, Isometry3<f64>>,
        root: &str,
    ) -> Result<LinkMass, AirframeError> {
        let mut parts = Vec::new();
        for link in &self.robot.links {
            let has_inertial = self
                .link_node(&link.name)
                .is_some_and(|n| n.children().any(|c| c.has_tag_name("inertial")));
            if !has_inertial {
                if link.name == root {
                    return Err(self.invalid(
                        &link.name,
                        "",
                        "the base link has no <inertial>: quadlab needs its mass and inertia",
                    ));
                }
                continue; // URDF semantics: a link without <inertial> is massless.
            }
            let inertial = &link.inertial;
            let m = inertial.mass.value;
            if !m.is_finite() {
                return Err(self.invalid(
                    &link.name,
                    " <inertial>/<mass value>",
                    format!("mass = {m} is not a finite number"),
                ));
            }
            if m <= 0.0 {
                return Err(self.invalid(
                    &link.name,
                    " <inertial>/<mass value>",
                    format!("mass = {m} kg must be > 0"),
                ));
            }
            let i = &inertial.inertia;
            let local = Matrix3::new(
                i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
            );
            check_inertia(&local)
                .map_err(|msg| self.invalid(&link.name, " <inertial>/<inertia>", msg))?;
            let origin = pose(&inertial.origin).ok_or_else(|| {
                self.invalid(&link.name, " <inertial>/<origin>", "non-finite xyz or rpy")
            })?;
            let x_root_inertial = poses[&link.name] * origin;
            let r = x_root_inertial.rotation.to_rotation_matrix();
            parts.push(LinkMass {
                mass: m,
                com: x_root_inertial.translation.vector,
                inertia: r.matrix() * local * r.matrix().transpose(),
            });
        }
        let total = merge(&parts);
        if !(total.mass.is_finite() && total.com.iter().all(|v| v.is_finite())) {
            return Err(AirframeError::invalid(
                self.path,
                None,
                "merged mass properties",
                "the total mass or the centre of mass is not finite (values too large?)",
            ));
        }
        check_inertia(&total.inertia).map_err(|msg| {
            AirframeError::invalid(self.path, None, "merged mass properties", msg)
        })?;
        Ok(total)
    }

    fn rotors(
        &mut self,
        ext: &AirframeExtension,
        poses: &HashMap<String, Isometry3<f64>>,
        com: &Vector3<f64>,
    ) -> Result<Vec<RotorGeometry>, AirframeError> {
        let n = ext.rotor.len();
        if n < 3 {
            return Err(AirframeError::invalid(
                self.path,
                None,
                "<quadlab>/<rotor>",
                format!("{n} rotor(s) declared; a multirotor needs at least three (add <rotor link=.. spin=..> elements or a sidecar [[rotor]] list)"),
            ));
        }
        if n > MAX_ROTORS {
            return Err(AirframeError::invalid(
                self.path,
                None,
                "<quadlab>/<rotor>",
                format!("{n} rotors declared; at most {MAX_ROTORS} are supported"),
            ));
        }
        let mut rotors = Vec::with_capacity(n);
        for (k, entry) in ext.rotor.iter().enumerate() {
            let Some(x_root_rotor) = poses.get(&entry.link) else {
                return Err(AirframeError::invalid(
                    self.path,
                    None,
                    format!("rotor {} (link \"{}\")", k + 1, entry.link),
                    "names a link that does not exist in the URDF",
                ));
            };
            // The thrust axis is the axis of the joint that carries the rotor link (a fixed
            // joint or none: the link's own z axis).
            let axis_local = self
                .robot
                .joints
                .iter()
                .find(|j| j.child.link == entry.link && j.joint_type != urdf_rs::JointType::Fixed)
                .map(|j| Vector3::from(j.axis.xyz.0))
                .unwrap_or_else(Vector3::z);
            let axis = x_root_rotor.rotation * axis_local;
            let axis_b = Unit::try_new(axis, 1e-9)
                .filter(|a| a.iter().all(|v| v.is_finite()))
                .ok_or_else(|| {
                    AirframeError::invalid(
                        self.path,
                        None,
                        format!("rotor {} (link \"{}\")", k + 1, entry.link),
                        "its joint axis is zero or non-finite",
                    )
                })?;
            if axis_b.z < 0.5 {
                self.warnings.push(format!(
                    "rotor {} (link \"{}\") thrust axis {:?} tilts more than 60° from body z",
                    k + 1,
                    entry.link,
                    axis_b.as_ref()
                ));
            }
            rotors.push(RotorGeometry {
                link: entry.link.clone(),
                p_b: x_root_rotor.translation.vector - com,
                axis_b,
                spin: entry.spin,
            });
        }
        check_rotor_layout(&rotors).map_err(|msg| {
            AirframeError::invalid(self.path, None, "<quadlab>/<rotor> layout", msg)
        })?;
        Ok(rotors)
    }

    fn collision_shapes(
        &mut self,
        poses: &HashMap<String, Isometry3<f64>>,
        com: &Vector3<f64>,
    ) -> Result<Vec<CollisionShape>, AirframeError> {
        let mut shapes = Vec::new();
        for link in &self.robot.links {
            for (k, c) in link.collision.iter().enumerate() {
                let element = format!(" <collision> #{}", k + 1);
                let origin = pose(&c.origin)
                    .ok_or_else(|| self.invalid(&link.name, &element, "non-finite xyz or rpy"))?;
                let x = poses[&link.name] * origin;
                if !x.translation.vector.iter().all(|v| v.is_finite()) {
                    return Err(self.invalid(
                        &link.name,
                        &element,
                        "its position is not finite (origins too large?)",
                    ));
                }
                let positive = |v: f64, what: &str| {
                    if v.is_finite() && v > 0.0 {
                        Ok(v)
                    } else {
                        Err(self.invalid(
                            &link.name,
                            &element,
                            format!("{what} = {v} must be a finite number > 0"),
                        ))
                    }
                };
                let geometry = match &c.geometry {
                    urdf_rs::Geometry::Box { size } => CollisionGeometry::Box {
                        size: Vector3::new(
                            positive(size[0], "box size x")?,
                            positive(size[1], "box size y")?,
                            positive(size[2], "box size z")?,
                        ),
                    },
                    urdf_rs::Geometry::Cylinder { radius, length } => CollisionGeometry::Cylinder {
                        radius: positive(*radius, "cylinder radius")?,
                        length: positive(*length, "cylinder length")?,
                    },
                    urdf_rs::Geometry::Capsule { radius, length } => CollisionGeometry::Capsule {
                        radius: positive(*radius, "capsule radius")?,
                        length: positive(*length, "capsule length")?,
                    },
                    urdf_rs::Geometry::Sphere { radius } => CollisionGeometry::Sphere {
                        radius: positive(*radius, "sphere radius")?,
                    },
                    urdf_rs::Geometry::Mesh { filename, .. } => {
                        self.check_mesh_file(&link.name, &element, filename)?;
                        self.warnings.push(format!(
                            "link \"{}\"{element}: mesh collision \"{filename}\" is not simulated (only box, cylinder, capsule and sphere are); add a primitive if the vehicle must touch the ground",
                            link.name
                        ));
                        continue;
                    }
                };
                let (roll, pitch, yaw) = x.rotation.euler_angles();
                shapes.push(CollisionShape {
                    link: link.name.clone(),
                    p_b: x.translation.vector - com,
                    rpy: Vector3::new(roll, pitch, yaw),
                    geometry,
                });
            }
            for v in &link.visual {
                if let urdf_rs::Geometry::Mesh { filename, .. } = &v.geometry {
                    self.check_mesh_file(&link.name, " <visual>", filename)?;
                }
            }
        }
        Ok(shapes)
    }

    /// A mesh named by a plain or `file://` path must exist; `package://` URIs cannot be resolved
    /// without a ROS workspace and are noted.
    fn check_mesh_file(
        &mut self,
        link: &str,
        element: &str,
        filename: &str,
    ) -> Result<(), AirframeError> {
        if filename.starts_with("package://") {
            self.warnings.push(format!(
                "link \"{link}\"{element}: mesh \"{filename}\" is a package:// URI, not resolved"
            ));
            return Ok(());
        }
        let plain = filename.strip_prefix("file://").unwrap_or(filename);
        let resolved = self.path.parent().unwrap_or(Path::new(".")).join(plain);
        if !resolved.exists() {
            return Err(self.invalid(
                link,
                element,
                format!(
                    "mesh file \"{filename}\" not found (looked at {})",
                    resolved.display()
                ),
            ));
        }
        Ok(())
    }

    fn coefficients(
        &self,
        ext: &AirframeExtension,
    ) -> Result<(RotorCoefficients, MotorCoefficients, AeroCoefficients), AirframeError> {
        let missing = |what: &str| {
            AirframeError::invalid(self.path, None, format!("<quadlab>/<{what}>"), format!("missing: give <{what} ..> in the URDF's <quadlab> element or [{what}] in a sidecar"))
        };
        let bad = |field: &str, v: f64, rule: &str| {
            AirframeError::invalid(
                self.path,
                None,
                format!("<quadlab>/{field}"),
                format!("{v} must be {rule}"),
            )
        };
        let p = ext.propeller.ok_or_else(|| missing("propeller"))?;
        for (name, v) in [
            ("propeller lift", p.lift),
            ("propeller drag", p.drag),
            ("propeller inertia", p.inertia),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, v, "a finite number > 0"));
            }
        }
        let m = ext.motor.ok_or_else(|| missing("motor"))?;
        for (name, v) in [
            ("motor beta0", m.beta0),
            ("motor beta1", m.beta1),
            ("motor beta2", m.beta2),
            ("motor voltage_min", m.voltage_min),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(name, v, "a finite number ≥ 0"));
            }
        }
        if !(m.gain.is_finite() && m.gain > 0.0) {
            return Err(bad("motor gain", m.gain, "a finite number > 0"));
        }
        if !(m.voltage_max.is_finite() && m.voltage_max > m.voltage_min) {
            return Err(bad(
                "motor voltage_max",
                m.voltage_max,
                "finite and above voltage_min",
            ));
        }
        let a = ext.aero.ok_or_else(|| missing("aero"))?;
        for (name, v) in a
            .translational_drag
            .iter()
            .map(|v| ("aero translational_drag", *v))
            .chain(
                a.rotational_friction
                    .iter()
                    .map(|v| ("aero rotational_friction", *v)),
            )
        {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(name, v, "a finite number ≥ 0"));
            }
        }
        Ok((
            RotorCoefficients {
                lift_b: p.lift,
                drag_d: p.drag,
                inertia_jr: p.inertia,
            },
            MotorCoefficients {
                beta0: m.beta0,
                beta1: m.beta1,
                beta2: m.beta2,
                gain_bm: m.gain,
                voltage_min: m.voltage_min,
                voltage_max: m.voltage_max,
            },
            AeroCoefficients {
                translational_drag: a.translational_drag.into(),
                rotational_friction: a.rotational_friction.into(),
            },
        ))
    }
}

/// The rotors must be able to produce roll and pitch torque: not all on one line through the
/// centre of mass, and not all at the centre.
fn check_rotor_layout(rotors: &[RotorGeometry]) -> Result<(), String> {
    let arms: Vec<Vector3<f64>> = rotors
        .iter()
        .map(|r| Vector3::new(r.p_b.x, r.p_b.y, 0.0))
        .collect();
    // A non-finite position would keep the eigen-solver below from converging.
    if arms.iter().any(|a| !a.iter().all(|v| v.is_finite())) {
        return Err("a rotor position is not finite (origins too large?)".into());
    }
    let longest = arms.iter().map(|a| a.norm()).fold(0.0, f64::max);
    if longest < 1e-6 {
        return Err(
            "every rotor sits at the centre of mass (zero arm): no roll or pitch authority".into(),
        );
    }
    // Second moment of the horizontal rotor positions: rank 2 iff they span the plane.
    let m: Matrix3<f64> = arms.iter().map(|a| a * a.transpose()).sum();
    let eig = nalgebra::SymmetricEigen::new(m).eigenvalues;
    let mut e = [eig[0], eig[1], eig[2]];
    e.sort_by(|a, b| b.total_cmp(a));
    if e[1] < 1e-9 * e[0].max(1e-300) {
        return Err(
            "the rotors lie on one line through the centre of mass: no authority about that line"
                .into(),
        );
    }
    Ok(())
}

/// A URDF `<origin>` as an isometry, `None` if a number is not finite.
fn pose(p: &urdf_rs::Pose) -> Option<Isometry3<f64>> {
    let (xyz, rpy) = (p.xyz.0, p.rpy.0);
    if xyz.iter().chain(rpy.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    Some(Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        // URDF rpy: fixed-axis X, then Y, then Z, i.e. R = Rz(yaw)·Ry(pitch)·Rx(roll).
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
}

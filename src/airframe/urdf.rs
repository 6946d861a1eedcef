//! URDF → [`AirframeModel`]: the kinematic tree, mass properties merged over all links, rotor
//! frames, collision primitives, and quadlab's coefficients (from `<quadlab>` or a sidecar).
//!
//! Like Drake's parser, this reads the file and checks what it got; it is not part of the plant.

use super::articulation::Articulation;
use super::articulation::{articulate, Input};
use super::attributes::{check_attributes, expand_scalar_scales};
use super::collision_mesh::{convex_hull, read_vertices, MeshCollision};
use super::error::AirframeError;
use super::extension::AirframeExtension;
use super::mass::{check_inertia, check_link_inertia, merge, LinkMass};
use super::meshes::{can_show, resolve_mesh, PackagePath};
use super::model::*;
use super::rotors::place_rotors;
use super::tree::{pose, LinkTree};
use super::xml_guard::check_nesting;
use nalgebra::{Matrix3, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// A loaded airframe and what the loader noticed but accepted.
#[derive(Clone, Debug)]
pub struct LoadedAirframe {
    /// The airframe.
    pub model: AirframeModel,
    /// Things worth telling the user (mesh collisions skipped, meshes not found, defaults
    /// taken for numbers the files do not give).
    pub warnings: Vec<String>,
}

/// How to load: where `package://` meshes are looked for, and what a collision mesh becomes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// Directories holding (or being) ROS packages.
    pub package_path: PackagePath,
    /// `<collision>` meshes: left out (default) or simulated as their convex hulls.
    pub mesh_collision: MeshCollision,
}

/// The largest URDF file quadlab reads, bytes. A multirotor's URDF is a few kilobytes (meshes
/// live in files of their own); anything this big is not an airframe description, and refusing
/// it up front keeps a stray multi-gigabyte file from being read into memory.
pub const MAX_URDF_BYTES: u64 = 16 * 1024 * 1024;

/// Loads an airframe from a URDF file, with an optional sidecar TOML whose sections override
/// the URDF's `<quadlab>` element (or supply it, for a URDF written elsewhere).
///
/// `package://` meshes are looked for along `ROS_PACKAGE_PATH`; [`load_airframe_with`] takes
/// more directories.
pub fn load_airframe(
    urdf_path: &Path,
    sidecar: Option<&Path>,
) -> Result<LoadedAirframe, AirframeError> {
    let options = LoadOptions {
        package_path: PackagePath::with_environment(&[]),
        ..LoadOptions::default()
    };
    load_airframe_with(urdf_path, sidecar, &options)
}

/// [`load_airframe`] with explicit options.
pub fn load_airframe_with(
    urdf_path: &Path,
    sidecar: Option<&Path>,
    options: &LoadOptions,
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
    parse_airframe_with(&text, urdf_path, sidecar, options)
}

/// Parses URDF text; `path` is used for messages and to resolve relative mesh files.
pub fn parse_airframe(
    text: &str,
    path: &Path,
    sidecar: Option<&Path>,
) -> Result<LoadedAirframe, AirframeError> {
    parse_airframe_with(text, path, sidecar, &LoadOptions::default())
}

/// [`parse_airframe`] with explicit options.
pub fn parse_airframe_with(
    text: &str,
    path: &Path,
    sidecar: Option<&Path>,
    options: &LoadOptions,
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
    // urdf-rs wants three numbers in `<mesh scale>`; Drake and others accept one (uniform).
    let robot = urdf_rs::read_from_string(&expand_scalar_scales(&doc, text)).map_err(|e| {
        AirframeError::Urdf {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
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
        packages: &options.package_path,
        mesh_collision: options.mesh_collision,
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
    packages: &'a PackagePath,
    mesh_collision: MeshCollision,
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
        let tree = LinkTree::new(self.robot, self.path, &|link, msg| {
            self.invalid(link, "", msg)
        })?;
        let (mass, per_link) = self.merged_mass(&tree, &ext)?;
        let rotors = place_rotors(self.robot, &tree, &ext, self.path, &mass.com)?;
        let articulation = self.articulation(&tree, &ext, &per_link, mass.com)?;
        for (k, r) in rotors.iter().enumerate() {
            if r.axis_b.z < 0.5 {
                self.warnings.push(format!(
                    "rotor {} (link \"{}\") thrust axis {:?} tilts more than 60° from body z",
                    k + 1,
                    r.link,
                    r.axis_b.as_ref()
                ));
            }
        }
        let collision = self.collision_shapes(&tree, &mass.com)?;
        let visuals = self.visual_meshes(&tree, &mass.com);
        let c = super::coefficients::coefficients(&ext, self.path)?;
        self.warnings.extend(c.warnings);
        let model = AirframeModel {
            name: self.robot.name.clone(),
            source: self.path.to_path_buf(),
            mass_kg: mass.mass,
            com_base: mass.com,
            inertia_b: mass.inertia,
            rotors,
            rotor: c.rotor,
            motor: c.motor,
            first_order: c.first_order,
            aero: c.aero,
            collision,
            visuals,
            articulation,
        };
        Ok(LoadedAirframe {
            model,
            warnings: self.warnings,
        })
    }

    /// Total mass, centre of mass and inertia over every link with mass (parallel-axis
    /// theorem), or the sidecar's `[mass_properties]` where it gives them.
    ///
    /// Links without `<inertial>`, and links of zero mass with a zero inertia (PyBullet's and
    /// the ROS parser's "massless link"), add nothing; a root link may be massless if its
    /// children carry the mass (`base_link` → `base_link_inertia`). A point mass (zero inertia,
    /// positive mass) is fine: only the merged inertia must be positive definite.
    ///
    /// Also returns every link with mass on its own (root-link frame), for an articulated
    /// airframe's per-link bodies.
    fn merged_mass(
        &mut self,
        tree: &LinkTree<'_>,
        ext: &AirframeExtension,
    ) -> Result<(LinkMass, Vec<(String, LinkMass)>), AirframeError> {
        let over = ext.mass_properties.unwrap_or_default();
        let hint = " — if these are the numbers published, replace them in the sidecar with \
                    [mass_properties] mass_kg, com_m = [x, y, z], inertia = { ixx, iyy, izz, \
                    ixy, ixz, iyz }";
        let mut parts = Vec::new();
        let mut massive_links = Vec::new();
        let mut per_link = Vec::new();
        for link in &self.robot.links {
            let has_inertial = self
                .link_node(&link.name)
                .is_some_and(|n| n.children().any(|c| c.has_tag_name("inertial")));
            if !has_inertial {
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
            if m < 0.0 {
                return Err(self.invalid(
                    &link.name,
                    " <inertial>/<mass value>",
                    format!("mass = {m} kg must be ≥ 0"),
                ));
            }
            let i = &inertial.inertia;
            let local = Matrix3::new(
                i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
            );
            if m == 0.0 {
                if local.iter().any(|v| *v != 0.0) {
                    self.warnings.push(format!(
                        "link \"{}\" has mass 0 but a non-zero inertia: treated as massless",
                        link.name
                    ));
                }
                continue;
            }
            if over.inertia.is_none() {
                check_link_inertia(&local).map_err(|msg| {
                    self.invalid(&link.name, " <inertial>/<inertia>", format!("{msg}{hint}"))
                })?;
            }
            let origin = pose(&inertial.origin).ok_or_else(|| {
                self.invalid(&link.name, " <inertial>/<origin>", "non-finite xyz or rpy")
            })?;
            let x_root_inertial = tree.links[&link.name].x_root_link * origin;
            let r = x_root_inertial.rotation.to_rotation_matrix();
            massive_links.push(link.name.as_str());
            parts.push(LinkMass {
                mass: m,
                com: x_root_inertial.translation.vector,
                inertia: r.matrix() * local * r.matrix().transpose(),
            });
            per_link.push((link.name.clone(), *parts.last().expect("just pushed")));
        }
        let mut total = if parts.is_empty() {
            LinkMass {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: Matrix3::zeros(),
            }
        } else {
            merge(&parts)
        };
        let (sidecar, _) = ext.locate("mass_properties", "", self.path);
        if let Some(m) = over.mass_kg {
            if !(m.is_finite() && m > 0.0) {
                let (file, key) = ext.locate("mass_properties", "mass_kg", self.path);
                return Err(AirframeError::invalid(
                    &file,
                    None,
                    key,
                    format!("{m} must be a finite number > 0"),
                ));
            }
            total.mass = m;
        }
        if let Some(c) = over.com_m {
            total.com = Vector3::from(c);
        }
        if let Some(i) = over.inertia {
            total.inertia = Matrix3::new(
                i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
            );
        }
        if ext.mass_properties.is_some() {
            self.warnings.push(format!(
                "mass properties from [mass_properties] of {} replace what the URDF's links give",
                sidecar.display()
            ));
        }
        if total.mass <= 0.0 {
            return Err(AirframeError::invalid(
                self.path,
                None,
                "merged mass properties",
                "no link has mass (every <inertial> is absent or of mass 0): give the links' \
                 <inertial>, or [mass_properties] mass_kg and inertia in a sidecar",
            ));
        }
        if !(total.mass.is_finite() && total.com.iter().all(|v| v.is_finite())) {
            return Err(AirframeError::invalid(
                self.path,
                None,
                "merged mass properties",
                "the total mass or the centre of mass is not finite (values too large?)",
            ));
        }
        check_inertia(&total.inertia).map_err(|msg| {
            if over.inertia.is_some() {
                let (file, key) = ext.locate("mass_properties", "inertia", self.path);
                AirframeError::invalid(&file, None, key, msg)
            } else if let [only] = massive_links.as_slice() {
                // One link carries all the mass: its own inertia is the body's.
                self.invalid(only, " <inertial>/<inertia>", format!("{msg}{hint}"))
            } else {
                AirframeError::invalid(
                    self.path,
                    None,
                    "merged mass properties",
                    format!("{msg}{hint}"),
                )
            }
        })?;
        Ok((total, per_link))
    }

    /// The moving joints as a multibody (empty when nothing moves). A sidecar's
    /// `[mass_properties]` replaces the whole body's numbers, which an articulated airframe
    /// cannot split among its links: the two together are refused.
    fn articulation(
        &mut self,
        tree: &LinkTree<'_>,
        ext: &AirframeExtension,
        per_link: &[(String, LinkMass)],
        com: Vector3<f64>,
    ) -> Result<Articulation, AirframeError> {
        let mut joint_lines = HashMap::new();
        for node in self.doc.root_element().children() {
            if let Some(name) = node
                .attribute("name")
                .filter(|_| node.has_tag_name("joint"))
            {
                let line = self.doc.text_pos_at(node.range().start).row;
                let has_limit = node.children().any(|c| c.has_tag_name("limit"));
                joint_lines
                    .entry(name.to_string())
                    .or_insert((line, has_limit));
            }
        }
        let rotor_links: HashSet<String> =
            ext.rotor.iter().filter_map(|r| r.link.clone()).collect();
        let (a, warnings) = articulate(&Input {
            robot: self.robot,
            tree,
            path: self.path,
            joint_lines: &joint_lines,
            rotor_links: &rotor_links,
            masses: per_link,
            com,
        })?;
        self.warnings.extend(warnings);
        if !a.is_empty() && ext.mass_properties.is_some() {
            let (file, key) = ext.locate("mass_properties", "", self.path);
            return Err(AirframeError::invalid(
                &file,
                None,
                key,
                format!(
                    "replaces the whole body's mass, but the airframe is articulated (joint \"{}\" \
                     moves): give each link its <inertial> instead",
                    a.links[0].joint.name
                ),
            ));
        }
        Ok(a)
    }

    fn collision_shapes(
        &mut self,
        tree: &LinkTree<'_>,
        com: &Vector3<f64>,
    ) -> Result<Vec<CollisionShape>, AirframeError> {
        let mut shapes = Vec::new();
        for link in &self.robot.links {
            for (k, c) in link.collision.iter().enumerate() {
                let element = format!(" <collision> #{}", k + 1);
                let origin = pose(&c.origin)
                    .ok_or_else(|| self.invalid(&link.name, &element, "non-finite xyz or rpy"))?;
                let x = tree.links[&link.name].x_root_link * origin;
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
                    urdf_rs::Geometry::Mesh { filename, scale }
                        if self.mesh_collision == MeshCollision::ConvexHull =>
                    {
                        // Simulated, so a mesh that cannot be read is an error.
                        let file =
                            resolve_mesh(filename, self.path, self.packages).map_err(|why| {
                                self.invalid(
                                    &link.name,
                                    &element,
                                    format!("collision mesh \"{filename}\" {why}"),
                                )
                            })?;
                        let scale = scale.as_ref().map(|s| **s).unwrap_or([1.0; 3]);
                        let (vertices, triangles) = read_vertices(&file, scale)
                            .and_then(|points| convex_hull(&points))
                            .map_err(|why| {
                                self.invalid(
                                    &link.name,
                                    &element,
                                    format!("collision mesh \"{}\" {why}", file.display()),
                                )
                            })?;
                        CollisionGeometry::ConvexHull {
                            vertices,
                            triangles,
                        }
                    }
                    urdf_rs::Geometry::Mesh { filename, .. } => {
                        // Not simulated, so a missing file is only worth a note.
                        let found = match resolve_mesh(filename, self.path, self.packages) {
                            Ok(_) => String::new(),
                            Err(why) => format!(" (and the file is {why})"),
                        };
                        self.warnings.push(format!(
                            "link \"{}\"{element}: mesh collision \"{filename}\" is not simulated{found}: set airframe.mesh_collision = \"convex_hull\" to collide with its convex hull, or add a primitive",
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
        }
        Ok(shapes)
    }

    /// Visual meshes with the files they resolve to. Visuals never touch the physics: a mesh
    /// that is missing, or in a format rerun cannot show (COLLADA `.dae`), is a warning, and
    /// the scene draws the primitive stand-ins for it.
    fn visual_meshes(&mut self, tree: &LinkTree<'_>, com: &Vector3<f64>) -> Vec<VisualMesh> {
        let mut meshes = Vec::new();
        for link in &self.robot.links {
            for (k, v) in link.visual.iter().enumerate() {
                let urdf_rs::Geometry::Mesh { filename, scale } = &v.geometry else {
                    continue;
                };
                let element = format!(" <visual> #{}", k + 1);
                let Some(origin) = pose(&v.origin) else {
                    self.warnings.push(format!(
                        "link \"{}\"{element}: non-finite <origin>; mesh not shown",
                        link.name
                    ));
                    continue;
                };
                let file = match resolve_mesh(filename, self.path, self.packages) {
                    Ok(file) => match can_show(&file) {
                        Ok(()) => Some(file),
                        Err(why) => {
                            self.warnings.push(format!(
                                "link \"{}\"{element}: mesh \"{filename}\" ({}) {why}; the scene draws the primitive stand-in",
                                link.name,
                                file.display()
                            ));
                            None
                        }
                    },
                    Err(why) => {
                        self.warnings.push(format!(
                            "link \"{}\"{element}: mesh \"{filename}\" {why}; the scene draws the primitive stand-in",
                            link.name
                        ));
                        None
                    }
                };
                let x = tree.links[&link.name].x_root_link * origin;
                let q = x.rotation.coords;
                meshes.push(VisualMesh {
                    link: link.name.clone(),
                    uri: filename.clone(),
                    file,
                    p_b: x.translation.vector - com,
                    rotation_xyzw: [q.x, q.y, q.z, q.w],
                    scale: scale
                        .as_ref()
                        .map(|s| Vector3::new(s[0], s[1], s[2]))
                        .unwrap_or_else(|| Vector3::repeat(1.0)),
                });
            }
        }
        meshes
    }
}

//! The numbers and joint types of standard URDF elements, checked on roxmltree's document before
//! urdf-rs reads it: urdf-rs' own errors (`invalid float literal`) carry no line or element,
//! these do.

use super::error::AirframeError;
use std::path::Path;

/// Numeric attributes of standard URDF elements: `(element, attributes)`. Each attribute holds
/// one or more numbers separated by whitespace.
const NUMERIC: &[(&str, &[&str])] = &[
    ("origin", &["xyz", "rpy"]),
    ("mass", &["value"]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
    ("axis", &["xyz"]),
    ("box", &["size"]),
    ("cylinder", &["radius", "length"]),
    ("capsule", &["radius", "length"]),
    ("sphere", &["radius"]),
    ("mesh", &["scale"]),
    ("limit", &["lower", "upper", "effort", "velocity"]),
    ("dynamics", &["damping", "friction"]),
    ("color", &["rgba"]),
    ("mimic", &["multiplier", "offset"]),
    ("calibration", &["rising", "falling"]),
    (
        "safety_controller",
        &[
            "soft_lower_limit",
            "soft_upper_limit",
            "k_position",
            "k_velocity",
        ],
    ),
];

/// Joint types URDF (and urdf-rs) knows.
const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// Refuses the first standard attribute that is not a list of numbers, and the first unknown
/// joint type, naming line, element and attribute. Elements inside `<quadlab>` are quadlab's
/// own and checked where they are read.
pub(crate) fn check_attributes(
    doc: &roxmltree::Document<'_>,
    path: &Path,
) -> Result<(), AirframeError> {
    let error = |node: roxmltree::Node<'_, '_>, attribute: &str, message: String| {
        AirframeError::invalid(
            path,
            Some(doc.text_pos_at(node.range().start).row),
            format!("<{} {attribute}>", node.tag_name().name()),
            message,
        )
    };
    for node in doc.descendants().filter(|n| n.is_element()) {
        if node.ancestors().any(|a| a.has_tag_name("quadlab")) {
            continue;
        }
        let tag = node.tag_name().name();
        if tag == "joint" && node.parent().is_some_and(|p| p == doc.root_element()) {
            if let Some(kind) = node.attribute("type") {
                if !JOINT_TYPES.contains(&kind) {
                    return Err(error(
                        node,
                        "type",
                        format!(
                            "\"{kind}\" is not a joint type (one of: {})",
                            JOINT_TYPES.join(", ")
                        ),
                    ));
                }
            }
        }
        let Some((_, names)) = NUMERIC.iter().find(|(t, _)| *t == tag) else {
            continue;
        };
        for name in *names {
            if let Some(raw) = node.attribute(*name) {
                if raw.split_whitespace().any(|v| v.parse::<f64>().is_err()) {
                    return Err(error(
                        node,
                        name,
                        format!("\"{raw}\" is not a number or a list of numbers"),
                    ));
                }
            }
        }
    }
    Ok(())
}

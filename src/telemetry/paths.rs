//! Every entity path quadlab logs, in one place.
//!
//! The rerun recorder, its viewer blueprint and the readback tests all take their paths from
//! here, so a rename cannot leave one of them looking at an entity nobody writes. The module
//! does not depend on the rerun SDK: other sinks and tests may use the same names without the
//! `rerun` feature.
//!
//! Layout: `world/…` holds the 3D scene (the body transform on [`QUAD`], with the airframe
//! geometry and rotor arrows as its children so they move with it); `plots/<group>/<signal>`
//! holds one scalar series per entity, grouped like the figures of Zeghlache et al. (2012);
//! [`EVENTS`] holds the text log. Rotors are numbered from 1 in paths and labels, as in the
//! paper (ω₁ … ω₄), and in the airframe's rotor order.

/// Root of the 3D scene; carries the view coordinates (z up).
pub const WORLD: &str = "world";
/// The vehicle: its `Transform3D` is the true pose (centre of mass position, body → world).
pub const QUAD: &str = "world/quad";
/// The root body's drawn shapes (body frame) are the entities below this.
pub const QUAD_BODY: &str = "world/quad/body";
/// Collision boxes of the airframe, body frame.
pub const QUAD_BOXES: &str = "world/quad/body/boxes";
/// Collision cylinders of the airframe, body frame.
pub const QUAD_CYLINDERS: &str = "world/quad/body/cylinders";
/// Collision spheres of the airframe, body frame.
pub const QUAD_SPHERES: &str = "world/quad/body/spheres";
/// Collision capsules of the airframe, body frame.
pub const QUAD_CAPSULES: &str = "world/quad/body/capsules";
/// Visual meshes of the airframe (rerun `Asset3D`), one entity each below this, body frame.
pub const QUAD_MESHES: &str = "world/quad/body/meshes";

/// Convex hulls of collision meshes (rerun `Mesh3D`), one entity each below this, body frame.
pub const QUAD_HULLS: &str = "world/quad/body/hulls";

/// The `k`-th collision hull (1-based, in the airframe's collision order).
pub fn quad_hull(k: usize) -> String {
    format!("{QUAD_HULLS}/{k}")
}

/// The `k`-th visual mesh (1-based, in the airframe's visual order).
pub fn quad_mesh(k: usize) -> String {
    format!("{QUAD_MESHES}/{k}")
}

/// An articulated airframe's moving links, one entity each below this (`world/quad/links/<link>`),
/// placed by a transform relative to the vehicle's body frame logged every record; each link's
/// shapes hang below it in the link's own URDF frame, as the root's hang below [`QUAD`].
pub const QUAD_LINKS: &str = "world/quad/links";

/// The entity of the moving link `name` (the first URDF link of the group the joint moves).
pub fn quad_link(name: &str) -> String {
    format!("{QUAD_LINKS}/{name}")
}

/// The flown path: its finished part on a few level entities below it ([`trail_level`]),
/// plus [`TRAIL_HEAD`].
pub const TRAIL: &str = "world/trail";
/// The part of the trail flown since the last finished segment; it ends at the vehicle.
pub const TRAIL_HEAD: &str = "world/trail/head";
/// The wanted path over the whole flight, drawn once.
pub const REFERENCE_PATH: &str = "world/reference_path";
/// The wanted position at the current time.
pub const REFERENCE_POINT: &str = "world/reference";
/// The ground plane at z = 0 (only when the flight has one).
pub const GROUND: &str = "world/ground";
/// A 1 m grid on the ground, for a sense of scale and speed.
pub const GROUND_GRID: &str = "world/ground/grid";
/// Wind (air velocity) arrow drawn at the vehicle.
pub const WIND_ARROW: &str = "world/wind";
/// Text log: flight start, injected events, contact changes, the outcome.
pub const EVENTS: &str = "events";

/// Passive bodies: `world/bodies/<name>` carries each body's transform and shape.
pub const BODIES: &str = "world/bodies";
/// Obstacles: `world/obstacles/<name>`.
pub const OBSTACLES: &str = "world/obstacles";
/// Attachments drawn as line strips: `world/attachments/<name>`.
pub const ATTACHMENTS: &str = "world/attachments";
/// Payload swing angles, one series per attachment.
pub const PLOTS_SWING: &str = "plots/swing";
/// Cable tensions, one series per attachment.
pub const PLOTS_TENSION: &str = "plots/tension";

/// An articulated vehicle's joint positions, one series per moving joint.
pub const PLOTS_JOINTS: &str = "plots/joints";

/// Position series of the joint named `name`, rad (m for a prismatic joint).
pub fn joint(name: &str) -> String {
    format!("{PLOTS_JOINTS}/{name}")
}

/// What the encoder on joint `name` reads (`[[joint]] sensor`), rad or m: beside its truth.
pub fn joint_sensed(name: &str) -> String {
    format!("{PLOTS_JOINTS}/{name}/sensed")
}

/// Entity of the body named `name`.
pub fn body(name: &str) -> String {
    format!("{BODIES}/{name}")
}

/// Entity of the obstacle named `name`.
pub fn obstacle(name: &str) -> String {
    format!("{OBSTACLES}/{name}")
}

/// Entity of the attachment named `name`.
pub fn attachment(name: &str) -> String {
    format!("{ATTACHMENTS}/{name}")
}

/// Swing angle series of the attachment named `name`, rad.
pub fn swing(name: &str) -> String {
    format!("{PLOTS_SWING}/{name}")
}

/// Tension series of the attachment named `name`, N.
pub fn tension(name: &str) -> String {
    format!("{PLOTS_TENSION}/{name}")
}

/// Root of all scalar plots.
pub const PLOTS: &str = "plots";
/// Positions x, y, z: true, reference and sensed.
pub const PLOTS_POSITION: &str = "plots/position";
/// Angles φ, θ, ψ: true, wanted and sensed.
pub const PLOTS_ANGLES: &str = "plots/angles";
/// The control inputs U1 … U4.
pub const PLOTS_CONTROL: &str = "plots/control";
/// Rotor speeds, actual and wanted.
pub const PLOTS_ROTOR_SPEED: &str = "plots/rotor_speed";
/// Motor voltages.
pub const PLOTS_VOLTAGE: &str = "plots/voltage";
/// The six sliding surfaces of the backstepping sliding-mode controllers.
pub const PLOTS_SURFACE: &str = "plots/surface";
/// Wind components at the vehicle.
pub const PLOTS_WIND: &str = "plots/wind";

/// The root of vehicle `name`'s entities in a fleet (vehicles 1..N; vehicle 0 keeps [`WORLD`]
/// as its root, so a one-vehicle recording is what it always was): its tree mirrors vehicle 0's
/// with `world` replaced by `world/<name>` (`world/<name>/quad`, `world/<name>/trail`, …).
pub fn vehicle_root(name: &str) -> String {
    format!("{WORLD}/{name}")
}

/// `path`, one of vehicle 0's entities under [`WORLD`], for the vehicle rooted at `root`.
pub fn at(root: &str, path: &str) -> String {
    match path.strip_prefix(WORLD) {
        Some(rest) if root != WORLD => format!("{root}{rest}"),
        _ => path.to_string(),
    }
}

/// The root of vehicle `name`'s plots in a fleet (vehicles 1..N; vehicle 0 keeps [`PLOTS`]):
/// `plots/<name>/position/x`, `plots/<name>/angles/phi`, … mirror vehicle 0's series.
pub fn vehicle_plots(name: &str) -> String {
    format!("{PLOTS}/{name}")
}

/// `path`, one of vehicle 0's series under [`PLOTS`], for the vehicle whose plots are rooted
/// at `root` ([`PLOTS`] itself for vehicle 0, [`vehicle_plots`] for the others).
pub fn plots_at(root: &str, path: &str) -> String {
    match path.strip_prefix(PLOTS) {
        Some(rest) if root != PLOTS => format!("{root}{rest}"),
        _ => path.to_string(),
    }
}

/// The plot groups directly under [`PLOTS`]: no vehicle may be named so, or its series would
/// land in vehicle 0's group of that name.
pub const PLOTS_CHILDREN: [&str; 10] = [
    "position",
    "angles",
    "control",
    "rotor_speed",
    "voltage",
    "surface",
    "wind",
    "swing",
    "tension",
    "joints",
];

/// The names quadlab uses directly under [`WORLD`]: no vehicle may be named so, or its
/// entities would land in another's.
pub const WORLD_CHILDREN: [&str; 9] = [
    "quad",
    "trail",
    "reference_path",
    "reference",
    "ground",
    "wind",
    "bodies",
    "obstacles",
    "attachments",
];

/// Entity of a rotor (1-based), child of [`QUAD`].
pub fn rotor(i: usize) -> String {
    format!("{QUAD}/rotor_{i}")
}

/// Rotor disc (drawn once, coloured by spin direction) of rotor `i` (1-based).
pub fn rotor_disc(i: usize) -> String {
    disc_of(&rotor(i))
}

/// Thrust arrow of rotor `i` (1-based), body frame, along the rotor axis.
pub fn rotor_thrust(i: usize) -> String {
    thrust_of(&rotor(i))
}

/// The disc below a rotor's entity ([`rotor`] or [`link_rotor`]).
pub fn disc_of(rotor_entity: &str) -> String {
    format!("{rotor_entity}/disc")
}

/// The thrust arrow below a rotor's entity ([`rotor`] or [`link_rotor`]).
pub fn thrust_of(rotor_entity: &str) -> String {
    format!("{rotor_entity}/thrust")
}

/// Entity of rotor `i` (1-based) when it rides the moving link `link` (a tilt-rotor): below the
/// link's entity, so the link's transform turns its disc (`…/disc`) and thrust arrow
/// (`…/thrust`) with it.
pub fn link_rotor(link: &str, i: usize) -> String {
    format!("{}/rotor_{i}", quad_link(link))
}

/// Level `j` of the trail's finished part: after `k` finished segments it holds `2^j` of them
/// as one strip when bit `j` of `k` is set, and nothing otherwise; the higher levels hold the
/// older segments. Zero-padded so the viewer lists them in order.
pub fn trail_level(j: usize) -> String {
    format!("{TRAIL}/level_{j:02}")
}

/// Position axis names, in `p_w` order.
pub const AXES: [&str; 3] = ["x", "y", "z"];
/// Angle names, in `euler` order `[φ, θ, ψ]`.
pub const ANGLES: [&str; 3] = ["phi", "theta", "psi"];

// The plotted series. Each is one entity holding several lines as instances of one `Scalars`
// (its `SeriesLines` names them in the legend, in instance order): one entity per plot
// instead of one per line makes a recording a third smaller and cheaper to write, since rerun
// pays mostly per entity and chunk, not per value (BENCHMARKS.md, 2026-12-25).

/// Position along `axis` (`"x"`, `"y"` or `"z"`), m: instances true, reference, sensed (what
/// the controller saw).
pub fn position(axis: &str) -> String {
    format!("{PLOTS_POSITION}/{axis}")
}

/// Angle `name` (`"phi"`, `"theta"` or `"psi"`), rad: instances true, wanted (`φ_d`, `θ_d`
/// from the position loop, `ψ_ref` the reference yaw), sensed.
pub fn angle(name: &str) -> String {
    format!("{PLOTS_ANGLES}/{name}")
}

/// Control input `U{i}` (1-based, 1 … 4): one instance.
pub fn control(i: usize) -> String {
    format!("{PLOTS_CONTROL}/u{i}")
}

/// Rotor speeds, rad/s, all rotors in one entity ([`PLOTS_ROTOR_SPEED`]): instances ω1 … ωn
/// (actual), then ω1 … ωn wanted (what the mixer asked), so rotor `i`'s actual speed is
/// instance `i − 1`.
pub fn rotor_speeds() -> String {
    PLOTS_ROTOR_SPEED.to_string()
}

/// Motor voltages V1 … Vn ([`PLOTS_VOLTAGE`]), instance `i − 1` for motor `i`.
pub fn voltages() -> String {
    PLOTS_VOLTAGE.to_string()
}

/// The attitude sliding surfaces `s_φ, s_θ, s_ψ` (rad/s), in `ControlDiagnostics::surfaces`
/// order.
pub fn attitude_surfaces() -> String {
    format!("{PLOTS_SURFACE}/attitude")
}

/// The position sliding surfaces `s_x, s_y, s_z` (m/s).
pub fn position_surfaces() -> String {
    format!("{PLOTS_SURFACE}/position")
}

/// Wind at the vehicle ([`PLOTS_WIND`]): instances x, y, z, m/s.
pub fn wind() -> String {
    PLOTS_WIND.to_string()
}

/// Every plotted series entity of a vehicle, in a stable order (the same for any number of
/// rotors: the rotor entities hold one instance per rotor). The readback test asserts each
/// of these exists with one row per logged step.
pub fn scalar_series() -> Vec<String> {
    let mut v: Vec<String> = AXES.iter().map(|a| position(a)).collect();
    v.extend(ANGLES.iter().map(|a| angle(a)));
    v.extend((1..=4).map(control));
    v.extend([
        rotor_speeds(),
        voltages(),
        attitude_surfaces(),
        position_surfaces(),
        wind(),
    ]);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_paths_are_unique_and_under_plots() {
        let all = scalar_series();
        let mut sorted = all.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), all.len(), "duplicate entity path");
        assert!(all.iter().all(|p| p.starts_with("plots/")));
        assert_eq!(position("x"), "plots/position/x");
        assert_eq!(angle("psi"), "plots/angles/psi");
        assert_eq!(rotor_speeds(), "plots/rotor_speed");
        assert_eq!(rotor_thrust(1), "world/quad/rotor_1/thrust");
    }

    #[test]
    fn plot_groups_are_reserved_and_a_vehicle_s_series_mirror_vehicle_0_s() {
        let groups = [
            PLOTS_POSITION,
            PLOTS_ANGLES,
            PLOTS_CONTROL,
            PLOTS_ROTOR_SPEED,
            PLOTS_VOLTAGE,
            PLOTS_SURFACE,
            PLOTS_WIND,
            PLOTS_SWING,
            PLOTS_TENSION,
            PLOTS_JOINTS,
        ];
        let children: Vec<&str> = groups
            .iter()
            .map(|g| g.strip_prefix("plots/").unwrap())
            .collect();
        assert_eq!(children, PLOTS_CHILDREN);
        let root = vehicle_plots("wing");
        assert_eq!(plots_at(&root, &position("x")), "plots/wing/position/x");
        assert_eq!(plots_at(PLOTS, &position("x")), position("x"));
        assert_eq!(
            at(&vehicle_root("wing"), TRAIL_HEAD),
            "world/wing/trail/head"
        );
    }

    #[test]
    fn trail_levels_sort_in_order() {
        assert!(trail_level(9) < trail_level(10));
        assert!(trail_level(63).starts_with(TRAIL));
    }
}

//! The viewer layout sent with every recording: the 3D flight beside the plots, grouped like
//! the figures of Zeghlache et al. (2012), one set of plots per vehicle of a fleet.
//!
//! It is built with the Rust SDK's blueprint API and sent through the same stream as the
//! data, as the application's default layout: a saved `.rrd` opens with it
//! (`rerun recording.rrd`), a live viewer uses it unless the user arranged their own, and no
//! separate `.rbl` file has to travel with the recording.

use crate::telemetry::paths;
use ::rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, Tabs, TextLogView, TimePanel,
    TimeSeriesView, Vertical,
};

/// The timeline the viewer opens on.
pub(super) const TIMELINE: &str = "sim_time";

fn entity(p: &str) -> String {
    format!("/{p}")
}

/// A plot of exactly these entities, below `root`.
fn plot(root: &str, name: &str, entities: &[String]) -> ContainerLike {
    TimeSeriesView::new(name)
        .with_origin(entity(root))
        .with_contents(entities.iter().map(|e| entity(e)))
        .into()
}

/// A plot of everything below `group`.
fn group_plot(name: &str, group: &str) -> ContainerLike {
    TimeSeriesView::new(name)
        .with_origin(entity(group))
        .with_contents(["$origin/**"])
        .into()
}

/// One vehicle's tabs of plots (positions, angles, controls, rotor speeds, voltages, sliding
/// surfaces, wind), for the vehicle whose series are rooted at `root` ([`paths::PLOTS`] for
/// vehicle 0, [`paths::vehicle_plots`] for the others).
fn vehicle_tabs(root: &str) -> Vec<ContainerLike> {
    let at = |p: String| paths::plots_at(root, &p);
    let positions: Vec<ContainerLike> = paths::AXES
        .iter()
        .map(|a| plot(root, &format!("{a} vs {a}_ref"), &[at(paths::position(a))]))
        .collect();
    let angles: Vec<ContainerLike> = paths::ANGLES
        .iter()
        .zip(["φ vs φ_d", "θ vs θ_d", "ψ vs ψ_ref"])
        .map(|(a, title)| plot(root, title, &[at(paths::angle(a))]))
        .collect();
    let controls: Vec<ContainerLike> = (1..=4)
        .map(|i| plot(root, &format!("U{i}"), &[at(paths::control(i))]))
        .collect();
    let surfaces = Vertical::new([
        plot(root, "attitude surfaces", &[at(paths::attitude_surfaces())]),
        plot(root, "position surfaces", &[at(paths::position_surfaces())]),
    ])
    .with_name("sliding surfaces");
    let group = |name: &str, g: &str| group_plot(name, &at(g.to_string()));
    vec![
        Vertical::new(positions).with_name("positions").into(),
        Vertical::new(angles).with_name("angles").into(),
        Vertical::new(controls).with_name("controls").into(),
        group("rotor speeds", paths::PLOTS_ROTOR_SPEED),
        group("voltages", paths::PLOTS_VOLTAGE),
        surfaces.into(),
        group("wind", paths::PLOTS_WIND),
    ]
}

/// The layout for a flight of the vehicles named `vehicles` (index order; none or one: a
/// single vehicle), with plots of the world's cables if it has `attachments` and of vehicle
/// 0's joints if it has `joints` (a tab nothing is plotted in is clutter, and six entities of
/// a recording's blueprint).
///
/// One vehicle: its tabs of plots, then swing, tension and joints. A fleet: one tab per
/// vehicle, named after it and holding that vehicle's own tabs (vehicle 0's with its joints),
/// then the world's swing and tension; the 3D view shows every vehicle, since each one's
/// entities are below [`paths::WORLD`].
pub(super) fn layout(vehicles: &[String], attachments: bool, joints: bool) -> Blueprint {
    let joints_tab = || group_plot("joints", paths::PLOTS_JOINTS);
    let mut plots = Vec::new();
    if vehicles.len() <= 1 {
        plots.extend(vehicle_tabs(paths::PLOTS));
    } else {
        for (v, name) in vehicles.iter().enumerate() {
            let root = match v {
                0 => paths::PLOTS.to_string(),
                _ => paths::vehicle_plots(name),
            };
            let mut tabs = vehicle_tabs(&root);
            if v == 0 && joints {
                tabs.push(joints_tab());
            }
            plots.push(Tabs::new(tabs).with_name(name.clone()).into());
        }
    }
    if attachments {
        plots.push(group_plot("swing", paths::PLOTS_SWING));
        plots.push(group_plot("tension", paths::PLOTS_TENSION));
    }
    if vehicles.len() <= 1 && joints {
        plots.push(joints_tab());
    }
    let plots = Tabs::new(plots).with_name("plots");

    let scene = Vertical::new([
        Spatial3DView::new("flight")
            .with_origin(entity(paths::WORLD))
            .with_contents(["$origin/**"])
            .into(),
        TextLogView::new("events")
            .with_origin(entity(paths::EVENTS))
            .into(),
    ])
    .with_row_shares([0.82, 0.18]);

    Blueprint::new(Horizontal::new([scene.into(), plots.into()]).with_column_shares([0.5, 0.5]))
        .with_time_panel(TimePanel::new().with_timeline(TIMELINE))
}

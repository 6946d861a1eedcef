//! The scenario's `[reference]` table: which trajectory, with which numbers.

use serde::{Deserialize, Serialize};

use super::waypoints::{Waypoint, Waypoints};
use super::{Helix, Hover, ReferenceError, Step, Trajectory};

/// A reference trajectory as a scenario describes it, tagged by `kind`.
///
/// ```toml
/// [reference]
/// kind = "step"                 # "hover" | "step" | "helix" | "waypoints"
/// p_w = [1.0, 1.0, 1.0]
/// yaw = 0.5
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ReferenceSpec {
    /// Hold a point.
    Hover(Hover),
    /// A pure step.
    Step(Step),
    /// The helix of spec §13.1 (all fields default to it).
    Helix(Helix),
    /// Minimum-jerk segments between timed waypoints.
    Waypoints {
        /// The waypoints, strictly increasing in time.
        waypoints: Vec<Waypoint>,
    },
}

impl ReferenceSpec {
    /// Validates the configuration and builds the trajectory.
    pub fn build(&self) -> Result<Box<dyn Trajectory>, ReferenceError> {
        Ok(match self {
            ReferenceSpec::Hover(h) => {
                h.validate()?;
                Box::new(*h)
            }
            ReferenceSpec::Step(s) => {
                s.validate()?;
                Box::new(*s)
            }
            ReferenceSpec::Helix(h) => {
                h.validate()?;
                Box::new(*h)
            }
            ReferenceSpec::Waypoints { waypoints } => Box::new(Waypoints::new(waypoints.clone())?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn parse(text: &str) -> Result<ReferenceSpec, toml::de::Error> {
        #[derive(Deserialize)]
        struct Scenario {
            reference: ReferenceSpec,
        }
        toml::from_str::<Scenario>(text).map(|s| s.reference)
    }

    #[test]
    fn every_kind_parses_and_builds() {
        let hover = parse("[reference]\nkind = \"hover\"\np_w = [0.0, 0.0, 2.0]\n").unwrap();
        assert_eq!(
            hover.build().unwrap().at(3.0).p_w,
            Vector3::new(0.0, 0.0, 2.0)
        );

        let step = parse(
            "[reference]\nkind = \"step\"\np_w = [1.0, 1.0, 1.0]\nyaw = 0.5\nstart_time_s = 1.0\n",
        )
        .unwrap();
        let traj = step.build().unwrap();
        assert_eq!(traj.at(0.5).p_w, Vector3::zeros());
        assert_eq!(traj.at(1.0).yaw, 0.5);

        let helix = parse("[reference]\nkind = \"helix\"\n").unwrap();
        assert_eq!(helix, ReferenceSpec::Helix(Helix::default()));
        let helix = parse("[reference]\nkind = \"helix\"\nradius_m = 2.0\n").unwrap();
        assert_eq!(
            helix.build().unwrap().at(0.0).p_w,
            Vector3::new(0.0, 2.0, 0.0)
        );

        let wp = parse(
            r#"
            [reference]
            kind = "waypoints"
            [[reference.waypoints]]
            time_s = 0.0
            p_w = [0.0, 0.0, 1.0]
            [[reference.waypoints]]
            time_s = 4.0
            p_w = [2.0, 0.0, 1.0]
            yaw = 1.0
            "#,
        )
        .unwrap();
        let traj = wp.build().unwrap();
        assert_eq!(traj.at(2.0).p_w, Vector3::new(1.0, 0.0, 1.0));
        assert_eq!(traj.at(9.0).yaw, 1.0);
    }

    #[test]
    fn unknown_fields_and_kinds_are_refused() {
        for text in [
            "[reference]\nkind = \"hover\"\np_w = [0.0, 0.0, 1.0]\nspeed = 1.0\n",
            "[reference]\nkind = \"lissajous\"\n",
            "[reference]\nkind = \"helix\"\nradius = 1.0\n",
            "[reference]\nkind = \"step\"\n",
            "[reference]\nkind = \"waypoints\"\n[[reference.waypoints]]\nt = 0.0\np_w = [0.0, 0.0, 1.0]\n",
        ] {
            assert!(parse(text).is_err(), "accepted:\n{text}");
        }
    }

    #[test]
    fn build_names_the_offending_field() {
        let cases = [
            ("[reference]\nkind = \"hover\"\np_w = [0.0, nan, 1.0]\n", "reference.p_w[1] = NaN must be finite"),
            ("[reference]\nkind = \"step\"\np_w = [0.0, 0.0, 1.0]\nstart_time_s = inf\n", "reference.start_time_s = inf must be finite"),
            ("[reference]\nkind = \"helix\"\nradius_m = -1.0\n", "reference.radius_m = -1 must be >= 0"),
            ("[reference]\nkind = \"waypoints\"\nwaypoints = []\n", "reference.waypoints must hold at least one waypoint"),
            (
                "[reference]\nkind = \"waypoints\"\nwaypoints = [{ time_s = 2.0, p_w = [0.0, 0.0, 1.0] }, { time_s = 1.0, p_w = [0.0, 0.0, 1.0] }]\n",
                "reference.waypoints[1].time_s = 1 must be greater than the previous waypoint's 2",
            ),
        ];
        for (text, want) in cases {
            let got = parse(text).unwrap().build().err().map(|e| e.to_string());
            assert_eq!(got.as_deref(), Some(want), "{text}");
        }
    }

    #[test]
    fn trajectories_are_send_and_sync() {
        fn assert_send_sync<T: Send + Sync + ?Sized>() {}
        assert_send_sync::<dyn Trajectory>();
    }
}

//! The scenario's `[controller]` table: which controller, with which gains.

use serde::{Deserialize, Serialize};

use super::law::BacksteppingSmc;
use super::model::NominalModel;
use super::params::{BsmcParams, FuzzyBsmcParams};
use super::pid::{Pid, PidParams};
use super::{ControlError, Controller};

/// A controller as a scenario describes it, tagged by `kind`.
///
/// ```toml
/// [controller]
/// kind = "fuzzy_bsmc"          # or "bsmc", "pid"
/// reading = "keep_q"           # fuzzy only: "keep_q" | "strict"
/// gyro_sign = "physical"       # bsmc/fuzzy: or "paper"
/// desired_angle_derivatives = { kind = "zero" }   # bsmc/fuzzy
/// guards = { thrust_epsilon_n = 1e-6, tilt_cos_floor = 0.1 }
/// [controller.gains.phi]
/// alpha = 10.0
/// q = 10.0
/// k = 2.0
/// boundary_layer = 0.5
/// r = 0.5
/// ```
/// Everything but `kind` has a default (spec §13.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// Backstepping sliding mode with `sign()` switching.
    Bsmc(BsmcParams),
    /// Backstepping sliding mode with the fuzzy switching term.
    FuzzyBsmc(FuzzyBsmcParams),
    /// Cascaded PID baseline.
    Pid(PidParams),
}

impl ControllerSpec {
    /// Validates the configuration and builds the controller on the nominal airframe.
    pub fn build(&self, model: NominalModel) -> Result<Box<dyn Controller>, ControlError> {
        Ok(match self {
            ControllerSpec::Bsmc(p) => Box::new(BacksteppingSmc::bsmc(model, p)?),
            ControllerSpec::FuzzyBsmc(p) => Box::new(BacksteppingSmc::fuzzy(model, p)?),
            ControllerSpec::Pid(p) => Box::new(Pid::new(model, p)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::model::tests::paper_model;
    use crate::control::{DesiredAngleDerivatives, FuzzyReading, GyroSign};

    fn parse(text: &str) -> Result<ControllerSpec, toml::de::Error> {
        #[derive(Deserialize)]
        struct Scenario {
            controller: ControllerSpec,
        }
        toml::from_str::<Scenario>(text).map(|s| s.controller)
    }

    #[test]
    fn minimal_tables_take_the_defaults() {
        for (kind, name) in [
            ("bsmc", "bsmc"),
            ("fuzzy_bsmc", "fuzzy_bsmc"),
            ("pid", "pid"),
        ] {
            let spec = parse(&format!("[controller]\nkind = \"{kind}\"\n")).unwrap();
            assert_eq!(spec.build(paper_model()).unwrap().name(), name);
        }
        let spec = parse("[controller]\nkind = \"bsmc\"\n").unwrap();
        assert_eq!(spec, ControllerSpec::Bsmc(BsmcParams::default()));
    }

    #[test]
    fn full_fuzzy_table_parses() {
        let spec = parse(
            r#"
            [controller]
            kind = "fuzzy_bsmc"
            reading = "strict"
            gyro_sign = "paper"
            desired_angle_derivatives = { kind = "filtered", natural_frequency_rad_s = 50.0, damping = 0.7 }
            guards = { thrust_epsilon_n = 1e-5, tilt_cos_floor = 0.2 }
            [controller.gains.phi]
            alpha = 8.0
            q = 9.0
            k = 1.5
            boundary_layer = 0.4
            r = 1.0
            "#,
        )
        .unwrap();
        let ControllerSpec::FuzzyBsmc(p) = &spec else {
            panic!("wrong kind: {spec:?}")
        };
        assert_eq!(p.reading, FuzzyReading::Strict);
        assert_eq!(p.gyro_sign, GyroSign::Paper);
        assert_eq!(
            p.desired_angle_derivatives,
            DesiredAngleDerivatives::Filtered {
                natural_frequency_rad_s: 50.0,
                damping: 0.7
            }
        );
        assert_eq!(p.guards.tilt_cos_floor, 0.2);
        assert_eq!((p.gains.phi.alpha, p.gains.phi.r), (8.0, 1.0));
        assert_eq!(p.gains.x, FuzzyBsmcParams::default().gains.x);
        assert!(spec.build(paper_model()).is_ok());
    }

    #[test]
    fn unknown_fields_and_kinds_are_refused() {
        for text in [
            "[controller]\nkind = \"bsmc\"\ngain = 1.0\n",
            "[controller]\nkind = \"lqr\"\n",
            "[controller]\nkind = \"bsmc\"\n[controller.gains.phi]\nalpha = 1.0\nq = 1.0\nk = 1.0\nr = 0.5\n",
            "[controller]\nkind = \"bsmc\"\n[controller.gains.roll]\nalpha = 1.0\nq = 1.0\nk = 1.0\n",
            "[controller]\nkind = \"fuzzy_bsmc\"\ngyro = \"paper\"\n",
            "[controller]\nkind = \"pid\"\n[controller.guards]\neps = 1.0\n",
            // A partial channel table is ambiguous (channel defaults differ): refused.
            "[controller]\nkind = \"bsmc\"\n[controller.gains.z]\nalpha = 1.0\n",
            "[controller]\nkind = \"fuzzy_bsmc\"\n[controller.integral.z]\nlambda = 1.0\n",
            "[controller]\nkind = \"bsmc\"\n[controller.integral.x]\nlambda = 1.0\nlimit = 1.0\nki = 1.0\n",
            "[controller]\nkind = \"pid\"\n[controller.integral.x]\nlambda = 1.0\nlimit = 1.0\n",
        ] {
            assert!(parse(text).is_err(), "accepted:\n{text}");
        }
    }

    #[test]
    fn build_names_the_offending_field() {
        let cases = [
            ("fuzzy_bsmc", "[controller.gains.phi]\nalpha = 10.0\nq = 10.0\nk = 2.0\nboundary_layer = 0.5\nr = 1.5\n",
             "controller.gains.phi.r = 1.5 must be in (0, 1]"),
            ("fuzzy_bsmc", "[controller.gains.z]\nalpha = 3.0\nq = 3.0\nk = 1.0\nboundary_layer = 0.5\nr = 0.0\n",
             "controller.gains.z.r = 0 must be in (0, 1]"),
            ("fuzzy_bsmc", "[controller.gains.x]\nalpha = 1.5\nq = 1.5\nk = 0.5\nboundary_layer = 0.0\nr = 0.5\n",
             "controller.gains.x.boundary_layer = 0 must be finite and > 0"),
            ("fuzzy_bsmc", "[controller.gains.y]\nalpha = 1.5\nq = 1.5\nk = -0.5\nboundary_layer = 0.5\nr = 0.5\n",
             "controller.gains.y.k = -0.5 must be finite and >= 0"),
            ("fuzzy_bsmc", "[controller.gains.psi]\nalpha = 0.0\nq = 1.5\nk = 0.5\nboundary_layer = 0.5\nr = 0.5\n",
             "controller.gains.psi.alpha = 0 must be finite and > 0"),
            ("bsmc", "[controller.gains.theta]\nalpha = 1.0\nq = -2.0\nk = 0.5\n",
             "controller.gains.theta.q = -2 must be finite and > 0"),
            ("bsmc", "[controller.gains.theta]\nalpha = inf\nq = 2.0\nk = 0.5\n",
             "controller.gains.theta.alpha = inf must be finite and > 0"),
            ("bsmc", "desired_angle_derivatives = { kind = \"filtered\", natural_frequency_rad_s = 50.0, damping = 0.0 }\n",
             "controller.desired_angle_derivatives.damping = 0 must be finite and > 0"),
            ("bsmc", "[controller.guards]\ntilt_cos_floor = 0.0\n",
             "controller.guards.tilt_cos_floor = 0 must be in (0, 1]"),
            ("fuzzy_bsmc", "[controller.integral.z]\nlambda = 2.0\nlimit = 0.0\n",
             "controller.integral.z.limit = 0 must be finite and > 0"),
            ("bsmc", "[controller.integral.phi]\nlambda = -1.0\nlimit = 1.0\n",
             "controller.integral.phi.lambda = -1 must be finite and >= 0"),
            ("bsmc", "[controller.integral.y]\nlambda = 0.0\nlimit = nan\n",
             "controller.integral.y.limit = NaN must be finite and >= 0"),
        ];
        for (kind, body, want) in cases {
            let spec = parse(&format!("[controller]\nkind = \"{kind}\"\n{body}")).unwrap();
            let got = spec.build(paper_model()).err().map(|e| e.to_string());
            assert_eq!(got.as_deref(), Some(want));
        }
        let nan = ControllerSpec::FuzzyBsmc(FuzzyBsmcParams {
            gains: {
                let mut g = FuzzyBsmcParams::default().gains;
                g.theta.r = f64::NAN;
                g
            },
            ..FuzzyBsmcParams::default()
        });
        let e = nan.build(paper_model()).err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("controller.gains.theta.r = NaN must be in (0, 1]")
        );
    }

    #[test]
    fn integral_table_parses_and_defaults_to_none() {
        let spec = parse(
            "[controller]\nkind = \"fuzzy_bsmc\"\n[controller.integral.z]\nlambda = 2.25\nlimit = 1.5\n",
        )
        .unwrap();
        let ControllerSpec::FuzzyBsmc(p) = &spec else {
            panic!("wrong kind: {spec:?}")
        };
        assert_eq!((p.integral.z.lambda, p.integral.z.limit), (2.25, 1.5));
        assert_eq!(p.integral.x, Default::default());
        assert!(spec.build(paper_model()).is_ok());
        let plain = parse("[controller]\nkind = \"bsmc\"\n").unwrap();
        let ControllerSpec::Bsmc(p) = plain else {
            panic!("wrong kind")
        };
        assert!(p.integral.map(|g| g.lambda).iter().all(|l| *l == 0.0));
    }

    #[test]
    fn bad_nominal_model_is_refused() {
        let mut m = paper_model();
        m.mass_kg = -1.0;
        let e = ControllerSpec::Pid(PidParams::default()).build(m).err();
        assert_eq!(
            e.map(|e| e.to_string()).as_deref(),
            Some("nominal model: mass_kg = -1 must be finite and > 0")
        );
    }
}

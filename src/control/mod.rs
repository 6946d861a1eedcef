//! Controllers: they read [`SensedState`] and [`Reference`] and return a [`Command`].
//!
//! This module depends on [`crate::types`] and the nominal airframe only — never on `plant`,
//! `sensors` or `sim` — so a controller cannot see the simulator's truth.
//!
//! * [`BacksteppingSmc`]: the backstepping sliding-mode law (38) of Zeghlache et al. (2012), with
//!   a sign reaching law ([`BacksteppingSmc::bsmc`]) or the five-rule fuzzy one
//!   ([`BacksteppingSmc::fuzzy`]); the law is written once, the reaching law is a parameter.
//! * [`Pid`]: a cascaded position/attitude PID baseline sharing the thrust/attitude split.
//! * [`ControllerSpec`]: the serde shape of a scenario's `[controller]` table.

mod desired;
mod error;
mod fuzzy;
mod law;
mod model;
mod params;
mod pid;
mod reaching;
mod spec;
mod thrust;

#[cfg(test)]
mod flight_tests;
#[cfg(test)]
mod testkit;

pub use desired::{
    desired_roll_pitch, AngleDerivatives, DesiredAngleDerivatives, DesiredRollPitch,
};
pub use error::ControlError;
pub use fuzzy::{sig, FuzzySwitching};
pub use law::BacksteppingSmc;
pub use model::{GyroSign, ModelTerms, NominalModel};
pub use params::{
    BsmcGains, BsmcParams, FuzzyBsmcGains, FuzzyBsmcParams, FuzzyChannelGains, FuzzyReading,
    GuardParams, IntegralGains, IntegralParams, PerChannel, SmcChannelGains,
};
pub use pid::{Pid, PidAxisGains, PidGains, PidParams};
pub use reaching::{sign, ReachingLaw};
pub use spec::ControllerSpec;
pub use thrust::{thrust_and_attitude, ThrustAttitude};

use crate::types::{Command, Reference, SensedState};

/// A flight controller. Campaigns fly on rayon threads, hence `Send`.
///
/// The only state a controller is ever given is a [`SensedState`]; nothing in `control/` uses
/// `plant`, `sensors` or `sim`, so truth is out of reach by the module graph. The type system
/// enforces it at every call site: this compiles,
///
/// ```
/// use quadlab::control::Controller;
/// use quadlab::types::{Reference, SensedState};
/// fn fly(c: &mut dyn Controller, measured: &SensedState) {
///     c.update(0.0, measured, &Reference::default());
/// }
/// ```
///
/// and the same call with the simulator's truth does not:
///
/// ```compile_fail,E0308
/// use quadlab::control::Controller;
/// use quadlab::plant::TruthState;
/// use quadlab::types::Reference;
/// fn fly(c: &mut dyn Controller, truth: &TruthState) {
///     c.update(0.0, truth, &Reference::default());
/// }
/// ```
pub trait Controller: Send {
    /// One control update at time `t` (s) from the measured state and the wanted trajectory.
    /// Controllers with memory (integrators, filters) take their step length from successive `t`.
    fn update(&mut self, t: f64, sensed: &SensedState, reference: &Reference) -> Command;
    /// Forgets all internal state, as before the first update.
    fn reset(&mut self);
    /// Short identifier, the scenario's `kind` (`"bsmc"`, `"fuzzy_bsmc"`, `"pid"`).
    fn name(&self) -> &'static str;
}

/// Wraps an angle to (−π, π], rad.
pub(crate) fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = a - TAU * ((a + PI) / TAU).floor();
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        for (a, want) in [
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (2.0 * PI + 0.5, 0.5),
            (-2.0 * PI - 0.5, -0.5),
        ] {
            assert!(
                (wrap_angle(a) - want).abs() < 1e-12,
                "{a}: {}",
                wrap_angle(a)
            );
        }
    }

    #[test]
    fn controllers_are_send() {
        fn assert_send<T: Send>() {}
        assert_send::<Box<dyn Controller>>();
        assert_send::<BacksteppingSmc>();
        assert_send::<Pid>();
    }
}

//! The outer-loop split shared by every controller: a wanted world acceleration becomes the total
//! thrust U1 and a desired roll/pitch, through the U1, Ux, Uy lines of (38) and (47)/(48').

use nalgebra::Vector3;

use super::desired::{desired_roll_pitch, DesiredRollPitch};
use super::model::NominalModel;
use super::params::GuardParams;
use crate::types::GuardCounts;

/// U1 and the attitude that points it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrustAttitude {
    /// Total thrust U1, N.
    pub u1: f64,
    /// Virtual input Ux of (34): the x-component of the thrust direction.
    pub ux: f64,
    /// Virtual input Uy of (34).
    pub uy: f64,
    /// Desired roll/pitch from (47)/(48').
    pub desired: DesiredRollPitch,
    /// Guards hit on the way.
    pub guards: GuardCounts,
}

/// Splits a wanted acceleration into thrust and attitude, cancelling the model's drag.
///
/// `v_w` are the bracketed terms of (38) without the drift: for the BSMC
/// `ν(s) + ẍd + α(ẋd − ẋ)` per axis, for a PID the commanded acceleration. Then
/// `U1 = m(v_z − a11 ż + g)/(cφ cθ)`, `Ux = m(v_x − a9 ẋ)/U1`, `Uy = m(v_y − a10 ẏ)/U1`, and the
/// desired angles follow at the measured yaw. Guards: `cφ cθ` is floored (tilts near 90°), and
/// `|U1| < ε` gives `Ux = Uy = 0` (no direction can be asked of zero thrust).
pub fn thrust_and_attitude(
    model: &NominalModel,
    guards: &GuardParams,
    x: &[f64; 12],
    v_w: Vector3<f64>,
) -> ThrustAttitude {
    let mut hits = GuardCounts::default();
    let mut tilt = x[0].cos() * x[2].cos();
    if tilt < guards.tilt_cos_floor {
        tilt = guards.tilt_cos_floor;
        hits.tilt_denominator += 1;
    }
    let m = model.mass_kg;
    let u1 = m / tilt * (v_w.z - model.a11() * x[11] + model.gravity);
    let (ux, uy) = if u1.abs() < guards.thrust_epsilon_n {
        hits.thrust_near_zero += 1;
        (0.0, 0.0)
    } else {
        (
            m / u1 * (v_w.x - model.a9() * x[7]),
            m / u1 * (v_w.y - model.a10() * x[9]),
        )
    };
    let desired = desired_roll_pitch(ux, uy, x[4]);
    hits.arcsin_clipped += desired.clipped;
    ThrustAttitude {
        u1,
        ux,
        uy,
        desired,
        guards: hits,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::model::tests::paper_model;

    #[test]
    fn hover_needs_weight_and_no_tilt() {
        let m = paper_model();
        let out = thrust_and_attitude(&m, &GuardParams::default(), &[0.0; 12], Vector3::zeros());
        assert!((out.u1 - m.mass_kg * m.gravity).abs() < 1e-12);
        assert_eq!((out.desired.roll, out.desired.pitch), (0.0, 0.0));
        assert_eq!(out.guards.total(), 0);
    }

    #[test]
    fn free_fall_request_trips_the_thrust_guard() {
        let m = paper_model();
        let v = Vector3::new(1.0, 0.0, -m.gravity);
        let out = thrust_and_attitude(&m, &GuardParams::default(), &[0.0; 12], v);
        assert_eq!(out.u1, 0.0);
        assert_eq!((out.ux, out.uy), (0.0, 0.0));
        assert_eq!(out.guards.thrust_near_zero, 1);
    }

    #[test]
    fn upside_down_trips_the_tilt_guard() {
        let m = paper_model();
        let mut x = [0.0; 12];
        x[0] = 3.0;
        let out = thrust_and_attitude(&m, &GuardParams::default(), &x, Vector3::zeros());
        assert_eq!(out.guards.tilt_denominator, 1);
        assert!((out.u1 - m.mass_kg * m.gravity / 0.1).abs() < 1e-9);
    }

    /// A lateral acceleration no tilt can give (10 g sideways at hover thrust) is clipped to
    /// the largest tilt, towards the demand, and counted once; a feasible one is not.
    #[test]
    fn an_impossible_lateral_demand_is_clipped_and_counted() {
        let m = paper_model();
        let guards = GuardParams::default();
        let out = thrust_and_attitude(
            &m,
            &guards,
            &[0.0; 12],
            Vector3::new(0.0, 10.0 * m.gravity, 0.0),
        );
        assert_eq!(out.guards.arcsin_clipped, 1);
        assert_eq!(out.guards.total(), 1);
        assert!(
            out.desired.roll < -1.0,
            "rolls towards +y: {}",
            out.desired.roll
        );
        let out = thrust_and_attitude(&m, &guards, &[0.0; 12], Vector3::new(0.0, 0.5, 0.0));
        assert_eq!(out.guards.total(), 0);
    }
}

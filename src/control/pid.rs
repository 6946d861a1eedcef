//! A cascaded PID baseline: position PID → wanted acceleration → thrust and desired roll/pitch
//! (the same split as the BSMC), then attitude PID → U2, U3, U4 scaled by the nominal inertia.
//!
//! It cancels no model terms beyond gravity, tilt and the (tiny) translational drag, so it shows
//! what the model-based laws buy.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::error::check;
use super::model::NominalModel;
use super::params::channel::{PHI, PSI, THETA, X, Y, Z};
use super::params::{GuardParams, PerChannel};
use super::thrust::thrust_and_attitude;
use super::{wrap_angle, ControlError, Controller};
use crate::types::{Command, ControlDiagnostics, Reference, SensedState};

/// PID gains of one axis. Output units are an acceleration (m/s² or rad/s²).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidAxisGains {
    /// Proportional gain, 1/s².
    pub kp: f64,
    /// Integral gain, 1/s³ (0 disables the integrator).
    pub ki: f64,
    /// Derivative gain (on the rate error), 1/s.
    pub kd: f64,
    /// Anti-windup clamp: the integral term `ki·∫e` is held within ±this, output units.
    pub integral_limit: f64,
    /// Anti-windup rate limit: the integrator integrates the error clipped to ±this (error
    /// units, m or rad), so a large step winds it up no faster than a small error would. Without
    /// it a 1 m step charges the integrator for seconds and the unwinding overshoots.
    pub integrand_limit: f64,
}

impl PidAxisGains {
    /// A PD pair critically damped at `bandwidth_rad_s` (kp = ω², kd = 2ω) plus an integrator
    /// `ki = integral_ratio·ω³`.
    fn critically_damped(
        bandwidth_rad_s: f64,
        integral_ratio: f64,
        integral_limit: f64,
        integrand_limit: f64,
    ) -> Self {
        let w = bandwidth_rad_s;
        Self {
            kp: w * w,
            ki: integral_ratio * w * w * w,
            kd: 2.0 * w,
            integral_limit,
            integrand_limit,
        }
    }
}

/// PID gains of the six axes (roll, pitch, yaw are the inner loop).
pub type PidGains = PerChannel<PidAxisGains>;

impl Default for PidGains {
    /// Position: critically damped at 2 rad/s (x, y) and 3 rad/s (z), each with a slow,
    /// rate-limited integrator; attitude: PD critically damped at 14 rad/s (7× the x/y
    /// bandwidth, so the quasi-static attitude assumption holds), yaw at 4 rad/s.
    fn default() -> Self {
        let xy = PidAxisGains::critically_damped(2.0, 0.2, 1.0, 0.02);
        let z = PidAxisGains::critically_damped(3.0, 0.2, 2.0, 0.02);
        let att = PidAxisGains::critically_damped(14.0, 0.0, 0.0, 0.0);
        let yaw = PidAxisGains::critically_damped(4.0, 0.0, 0.0, 0.0);
        Self {
            phi: att,
            theta: att,
            psi: yaw,
            x: xy,
            y: xy,
            z,
        }
    }
}

impl PidGains {
    /// Checks every axis; `path` is where the gains sit in the scenario.
    pub fn validate(&self, path: &str) -> Result<(), ControlError> {
        for (name, g) in self.named() {
            check::non_negative(&format!("{path}.{name}.kp"), g.kp)?;
            check::non_negative(&format!("{path}.{name}.ki"), g.ki)?;
            check::non_negative(&format!("{path}.{name}.kd"), g.kd)?;
            check::non_negative(&format!("{path}.{name}.integral_limit"), g.integral_limit)?;
            check::non_negative(&format!("{path}.{name}.integrand_limit"), g.integrand_limit)?;
        }
        Ok(())
    }
}

/// Configuration of the PID baseline (`kind = "pid"`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PidParams {
    /// Per-axis gains.
    pub gains: PidGains,
    /// Numerical guards of the thrust/attitude split.
    pub guards: GuardParams,
}

/// The cascaded PID controller.
#[derive(Clone, Debug)]
pub struct Pid {
    model: NominalModel,
    gains: [PidAxisGains; 6],
    guards: GuardParams,
    /// `∫e dt` per axis φ, θ, ψ, x, y, z, clamped so that |ki·∫e| ≤ integral_limit.
    integral: [f64; 6],
    last_t: Option<f64>,
}

impl Pid {
    /// A PID on the nominal model.
    pub fn new(model: NominalModel, params: &PidParams) -> Result<Self, ControlError> {
        model.validate()?;
        params.gains.validate("controller.gains")?;
        params.guards.validate("controller.guards")?;
        Ok(Self {
            model,
            gains: params.gains.map(|g| *g),
            guards: params.guards,
            integral: [0.0; 6],
            last_t: None,
        })
    }

    /// The integrator states `∫e dt`, φ, θ, ψ, x, y, z.
    pub fn integrals(&self) -> [f64; 6] {
        self.integral
    }

    /// One axis: integrates the clipped error (backward Euler, clamped) and returns
    /// `accel_d + kp·e + kd·ė + ki·∫e`.
    fn axis(&mut self, c: usize, dt: f64, error: f64, rate_error: f64, accel_d: f64) -> f64 {
        let g = self.gains[c];
        if g.ki > 0.0 {
            let bound = g.integral_limit / g.ki;
            let e = error.clamp(-g.integrand_limit, g.integrand_limit);
            self.integral[c] = (self.integral[c] + e * dt).clamp(-bound, bound);
        }
        accel_d + g.kp * error + g.kd * rate_error + g.ki * self.integral[c]
    }
}

impl Controller for Pid {
    fn update(&mut self, t: f64, sensed: &SensedState, r: &Reference) -> Command {
        let dt = self.last_t.map_or(0.0, |last| (t - last).max(0.0));
        self.last_t = Some(t);
        let x = sensed.paper_state();

        let mut wanted = Vector3::zeros();
        for (i, c) in [X, Y, Z].into_iter().enumerate() {
            let (p, v) = (x[6 + 2 * i], x[7 + 2 * i]);
            wanted[i] = self.axis(c, dt, r.p_w[i] - p, r.v_w[i] - v, r.a_w[i]);
        }
        let split = thrust_and_attitude(&self.model, &self.guards, &x, wanted);
        let (phi_d, theta_d) = (split.desired.roll, split.desired.pitch);

        let roll_acc = self.axis(PHI, dt, phi_d - x[0], -x[1], 0.0);
        let pitch_acc = self.axis(THETA, dt, theta_d - x[2], -x[3], 0.0);
        let yaw_err = wrap_angle(r.yaw - x[4]);
        let yaw_acc = self.axis(PSI, dt, yaw_err, r.yaw_rate - x[5], r.yaw_accel);
        let m = &self.model;

        Command {
            u: [
                split.u1,
                roll_acc / m.b1(),
                pitch_acc / m.b2(),
                yaw_acc / m.b3(),
            ],
            rotor_speeds: None,
            diagnostics: ControlDiagnostics {
                surfaces: [0.0; 6],
                roll_pitch_desired: [phi_d, theta_d],
                guards: split.guards,
            },
        }
    }

    fn reset(&mut self) {
        self.integral = [0.0; 6];
        self.last_t = None;
    }

    fn name(&self) -> &'static str {
        "pid"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::model::tests::paper_model;
    use crate::types::rotor_zeros;

    /// Each default loop on its double integrator, s² + kd·s + kp, has a double root: the
    /// damping ratio kd / (2√kp) is 1, as `critically_damped` promises, on every axis.
    #[test]
    fn the_default_loops_are_critically_damped() {
        let g = PidGains::default();
        for (axis, k) in [
            ("x", g.x),
            ("y", g.y),
            ("z", g.z),
            ("φ", g.phi),
            ("θ", g.theta),
            ("ψ", g.psi),
        ] {
            let zeta = k.kd / (2.0 * k.kp.sqrt());
            assert!((zeta - 1.0).abs() < 1e-12, "{axis}: ζ = {zeta}");
        }
    }

    fn rest_state() -> SensedState {
        SensedState {
            t: 0.0,
            euler: Vector3::zeros(),
            euler_rates: Vector3::zeros(),
            p_w: Vector3::zeros(),
            v_w: Vector3::zeros(),
            rotor_speeds: rotor_zeros(4),
            bodies: Default::default(),
            joints: Default::default(),
        }
    }

    #[test]
    fn integrator_is_clamped_and_reset() {
        let mut params = PidParams::default();
        params.gains.x = PidAxisGains {
            kp: 0.0,
            ki: 2.0,
            kd: 0.0,
            integral_limit: 0.3,
            integrand_limit: 20.0,
        };
        let mut pid = Pid::new(paper_model(), &params).unwrap();
        let r = Reference {
            p_w: Vector3::new(10.0, 0.0, 0.0),
            ..Reference::default()
        };
        let s = rest_state();
        for k in 0..1000 {
            pid.update(k as f64 * 0.01, &s, &r);
        }
        // 10 m error for 10 s would integrate to 100 m·s; the clamp holds ki·∫e at 0.3 m/s².
        assert!((pid.integrals()[X] - 0.3 / 2.0).abs() < 1e-15);
        // After the flip the integral leaves the clamp at once (no stored windup to unwind):
        // one 10 ms step of −10 m error.
        let r_neg = Reference {
            p_w: Vector3::new(-10.0, 0.0, 0.0),
            ..Reference::default()
        };
        pid.update(10.0, &s, &r_neg);
        assert!((pid.integrals()[X] - (0.15 - 0.1)).abs() < 1e-12);
        pid.reset();
        assert_eq!(pid.integrals(), [0.0; 6]);
        // The integrand limit: a 10 m error integrates as if it were 0.5 m.
        params.gains.x.integrand_limit = 0.5;
        let mut pid = Pid::new(paper_model(), &params).unwrap();
        pid.update(0.0, &s, &r);
        pid.update(0.1, &s, &r);
        assert!((pid.integrals()[X] - 0.05).abs() < 1e-15);
        pid.reset();
        assert_eq!(pid.integrals(), [0.0; 6]);
    }

    #[test]
    fn hover_at_the_reference_is_weight_and_nothing_else() {
        let model = paper_model();
        let weight = model.mass_kg * model.gravity;
        let mut pid = Pid::new(model, &PidParams::default()).unwrap();
        let cmd = pid.update(0.0, &rest_state(), &Reference::default());
        assert!((cmd.u[0] - weight).abs() < 1e-12);
        assert_eq!(&cmd.u[1..], &[0.0, 0.0, 0.0]);
    }

    /// The inner loop asks for the PD law's angular acceleration and commands the torque that
    /// gives it to the nominal body (Ix·φ̈ = l·U2, Iy·θ̈ = l·U3, Iz·ψ̈ = U4): at rest with an
    /// attitude error, b·U = kp·e on each axis.
    #[test]
    fn an_attitude_error_commands_the_torque_of_the_pd_law() {
        let model = paper_model();
        let g = PidParams::default().gains;
        let mut pid = Pid::new(model.clone(), &PidParams::default()).unwrap();
        let mut s = rest_state();
        s.euler = Vector3::new(-0.1, 0.05, -0.2);
        let cmd = pid.update(0.0, &s, &Reference::default());
        let accel = [
            cmd.u[1] * model.b1(),
            cmd.u[2] * model.b2(),
            cmd.u[3] * model.b3(),
        ];
        let pd = [g.phi.kp * 0.1, g.theta.kp * -0.05, g.psi.kp * 0.2];
        for (axis, (a, want)) in accel.iter().zip(pd).enumerate() {
            assert!(
                (a - want).abs() < 1e-9 * want.abs(),
                "axis {axis}: {a} vs {want}"
            );
        }
    }

    #[test]
    fn bad_gain_is_named() {
        let mut params = PidParams::default();
        params.gains.psi.kd = -1.0;
        let e = Pid::new(paper_model(), &params).unwrap_err().to_string();
        assert_eq!(e, "controller.gains.psi.kd = -1 must be finite and >= 0");
    }
}

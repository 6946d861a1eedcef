//! The backstepping sliding-mode law (35)–(38), written once and parameterised by the reaching
//! law: sign switching (BSMC) or the five-rule fuzzy term (fuzzy BSMC).

use nalgebra::Vector3;

use super::desired::{AngleDerivatives, DerivativeFilter, DesiredAngleDerivatives};
use super::fuzzy::FuzzySwitching;
use super::model::{GyroSign, ModelTerms, NominalModel};
use super::params::channel::{PHI, PSI, THETA, X, Y, Z};
use super::params::{BsmcParams, FuzzyBsmcParams, FuzzyReading, GuardParams};
use super::reaching::ReachingLaw;
use super::thrust::thrust_and_attitude;
use super::{wrap_angle, ControlError, Controller};
use crate::types::{Command, ControlDiagnostics, Reference, SensedState};

/// Backstepping sliding-mode controller of Zeghlache et al. (2012), eq. (38) with the spec's
/// corrections. Build it with [`BacksteppingSmc::bsmc`] or [`BacksteppingSmc::fuzzy`].
#[derive(Clone, Debug)]
pub struct BacksteppingSmc {
    name: &'static str,
    model: NominalModel,
    terms: ModelTerms,
    /// α per channel, φ, θ, ψ, x, y, z.
    alpha: [f64; 6],
    reaching: [ReachingLaw; 6],
    guards: GuardParams,
    /// Differentiators of φd, θd when [`DesiredAngleDerivatives::Filtered`] is chosen.
    filters: Option<[DerivativeFilter; 2]>,
    last_t: Option<f64>,
}

/// Everything one evaluation of the law produced (the command and what the tests check).
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(test), allow(dead_code))] // ux_uy and the derivatives are read by the tests
pub(crate) struct LawOutput {
    pub(crate) command: Command,
    /// Virtual inputs Ux, Uy of (38).
    pub(crate) ux_uy: [f64; 2],
    /// φ̇d, φ̈d and θ̇d, θ̈d used in U2, U3.
    pub(crate) desired_derivatives: [AngleDerivatives; 2],
}

impl BacksteppingSmc {
    /// The sign-switching BSMC: `ν(s) = −k·sign(s) − q·s` in every channel.
    pub fn bsmc(model: NominalModel, params: &BsmcParams) -> Result<Self, ControlError> {
        params.gains.validate("controller.gains")?;
        let reaching = params.gains.map(|g| ReachingLaw::Sign { k: g.k, q: g.q });
        let alpha = params.gains.map(|g| g.alpha);
        let options = (
            params.gyro_sign,
            params.desired_angle_derivatives,
            params.guards,
        );
        Self::build("bsmc", model, alpha, reaching, options)
    }

    /// The fuzzy BSMC: `ν(s) = u_f(s) − q·s` (keep-q) or `u_f(s)` (strict), `u_f` the five-rule
    /// inference of §9.
    pub fn fuzzy(model: NominalModel, params: &FuzzyBsmcParams) -> Result<Self, ControlError> {
        params.gains.validate("controller.gains")?;
        let reaching = params.gains.map(|g| ReachingLaw::Fuzzy {
            switching: FuzzySwitching {
                gain_k: g.k,
                boundary_layer: g.boundary_layer,
                r: g.r,
            },
            q: match params.reading {
                FuzzyReading::KeepQ => g.q,
                FuzzyReading::Strict => 0.0,
            },
        });
        let alpha = params.gains.map(|g| g.alpha);
        let options = (
            params.gyro_sign,
            params.desired_angle_derivatives,
            params.guards,
        );
        Self::build("fuzzy_bsmc", model, alpha, reaching, options)
    }

    fn build(
        name: &'static str,
        model: NominalModel,
        alpha: [f64; 6],
        reaching: [ReachingLaw; 6],
        (gyro_sign, derivatives, guards): (GyroSign, DesiredAngleDerivatives, GuardParams),
    ) -> Result<Self, ControlError> {
        model.validate()?;
        derivatives.validate("controller.desired_angle_derivatives")?;
        guards.validate("controller.guards")?;
        let filters = match derivatives {
            DesiredAngleDerivatives::Zero => None,
            DesiredAngleDerivatives::Filtered {
                natural_frequency_rad_s: w,
                damping: z,
            } => Some([DerivativeFilter::new(w, z), DerivativeFilter::new(w, z)]),
        };
        Ok(Self {
            name,
            terms: model.terms(gyro_sign),
            model,
            alpha,
            reaching,
            guards,
            filters,
            last_t: None,
        })
    }

    /// One channel of (35)–(38): surface `s = ẋ − ẋd − α(xd − x)` (37) and the model-free part of
    /// its law, `v = ν(s) + ẍd + α(ẋd − ẋ)`. The caller subtracts the model drift and scales by
    /// the input gain; then `ṡ = ν(s)` holds exactly on the nominal model.
    fn channel(&self, c: usize, error: f64, rate: f64, rate_d: f64, accel_d: f64) -> (f64, f64) {
        let s = rate - rate_d - self.alpha[c] * error;
        let v = self.reaching[c].nu(s) + accel_d + self.alpha[c] * (rate_d - rate);
        (s, v)
    }

    /// The law on the paper's state vector `x` (31) and the rotors' net speed Ω̄ (15).
    pub(crate) fn evaluate(
        &mut self,
        t: f64,
        x: &[f64; 12],
        omega_bar: f64,
        r: &Reference,
    ) -> LawOutput {
        let dt = self.last_t.map_or(0.0, |last| t - last);
        self.last_t = Some(t);
        let a = self.terms;

        // Position channels → wanted acceleration → U1, Ux, Uy, φd, θd (steps 1–3 of §11).
        let (s_x, v_x) = self.channel(X, r.p_w.x - x[6], x[7], r.v_w.x, r.a_w.x);
        let (s_y, v_y) = self.channel(Y, r.p_w.y - x[8], x[9], r.v_w.y, r.a_w.y);
        let (s_z, v_z) = self.channel(Z, r.p_w.z - x[10], x[11], r.v_w.z, r.a_w.z);
        let split = thrust_and_attitude(&self.model, &self.guards, x, Vector3::new(v_x, v_y, v_z));
        let (phi_d, theta_d) = (split.desired.roll, split.desired.pitch);

        let [d_phi, d_theta] = match &mut self.filters {
            None => [AngleDerivatives::default(); 2],
            Some([f_phi, f_theta]) => [f_phi.update(dt, phi_d), f_theta.update(dt, theta_d)],
        };

        // Attitude channels (step 4).
        let (s_phi, v_phi) = self.channel(PHI, phi_d - x[0], x[1], d_phi.rate, d_phi.accel);
        let u2 = (v_phi - a.a1 * x[3] * x[5] - a.a2 * x[1] * x[1] - a.a3 * x[3] * omega_bar) / a.b1;
        let (s_theta, v_theta) =
            self.channel(THETA, theta_d - x[2], x[3], d_theta.rate, d_theta.accel);
        let u3 =
            (v_theta - a.a4 * x[1] * x[5] - a.a5 * x[3] * x[3] - a.a6 * x[1] * omega_bar) / a.b2;
        // The yaw error is wrapped so a yaw ramp or a sensor's ±π wrap does not spin the vehicle
        // the long way round; its derivative is unchanged, so ṡ = ν still holds.
        let yaw_err = wrap_angle(r.yaw - x[4]);
        let (s_psi, v_psi) = self.channel(PSI, yaw_err, x[5], r.yaw_rate, r.yaw_accel);
        let u4 = (v_psi - a.a7 * x[1] * x[3] - a.a8 * x[5] * x[5]) / a.b3;

        LawOutput {
            command: Command {
                u: [split.u1, u2, u3, u4],
                diagnostics: ControlDiagnostics {
                    surfaces: [s_phi, s_theta, s_psi, s_x, s_y, s_z],
                    roll_pitch_desired: [phi_d, theta_d],
                    guards: split.guards,
                },
            },
            ux_uy: [split.ux, split.uy],
            desired_derivatives: [d_phi, d_theta],
        }
    }
}

impl Controller for BacksteppingSmc {
    fn update(&mut self, t: f64, sensed: &SensedState, reference: &Reference) -> Command {
        let omega_bar = self.model.omega_bar(&sensed.rotor_speeds);
        self.evaluate(t, &sensed.paper_state(), omega_bar, reference)
            .command
    }

    fn reset(&mut self) {
        self.last_t = None;
        if let Some(filters) = &mut self.filters {
            filters.iter_mut().for_each(DerivativeFilter::reset);
        }
    }

    fn name(&self) -> &'static str {
        self.name
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::fuzzy::sig;
    use crate::control::model::tests::paper_model;
    use crate::control::params::{BsmcGains, FuzzyBsmcGains};
    use crate::control::reaching::sign;
    use crate::control::testkit::{paper_model_rhs, sensed_from};

    /// Deterministic, well-spread test states (angles within ±0.6 rad, rates within ±2 rad/s).
    fn states() -> Vec<[f64; 12]> {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..40)
            .map(|_| {
                let mut x = [0.0; 12];
                for (i, v) in x.iter_mut().enumerate() {
                    let scale = match i {
                        0 | 2 | 4 => 0.6,
                        1 | 3 | 5 => 2.0,
                        _ if i % 2 == 0 => 2.0,
                        _ => 1.0,
                    };
                    *v = scale * next();
                }
                x
            })
            .collect()
    }

    fn reference() -> Reference {
        Reference {
            p_w: Vector3::new(0.7, -0.4, 1.3),
            v_w: Vector3::new(0.3, 0.2, -0.1),
            a_w: Vector3::new(-0.5, 0.4, 0.2),
            yaw: 0.4,
            yaw_rate: 0.1,
            yaw_accel: -0.05,
        }
    }

    /// What each channel's ν must be, computed from the gains (fuzzy via the closed form (30)).
    enum Expected {
        Sign(BsmcGains),
        Fuzzy(FuzzyBsmcGains, FuzzyReading),
    }

    impl Expected {
        fn nu(&self, c: usize, s: f64) -> f64 {
            match self {
                Expected::Sign(g) => {
                    let g = g.map(|g| *g)[c];
                    -g.k * sign(s) - g.q * s
                }
                Expected::Fuzzy(g, reading) => {
                    let g = g.map(|g| *g)[c];
                    let q = if *reading == FuzzyReading::Strict {
                        0.0
                    } else {
                        g.q
                    };
                    -g.k * sig(s / g.boundary_layer, g.r) - q * s
                }
            }
        }
        fn alpha(&self, c: usize) -> f64 {
            match self {
                Expected::Sign(g) => g.map(|g| g.alpha)[c],
                Expected::Fuzzy(g, _) => g.map(|g| g.alpha)[c],
            }
        }
    }

    /// ṡ = ν(s) on the nominal model: the key property of (38). The surface derivatives come from
    /// the independent right-hand side of (13); x and y use the virtual inputs Ux, Uy (what the
    /// law promises once the attitude follows φd, θd).
    fn check_cancellation(mut law: BacksteppingSmc, expected: Expected, gyro: GyroSign) {
        let m = paper_model();
        let r = reference();
        let omega_bar = 37.0;
        for (n, x) in states().iter().enumerate() {
            // Earlier updates on nearby states so a filtered differentiator holds a non-trivial
            // state; the one checked is the last, on `x` itself.
            let t0 = 0.01 * n as f64;
            for k in 0..3 {
                let mut x_earlier = *x;
                x_earlier[0] -= 0.01 * (3 - k) as f64;
                x_earlier[7] -= 0.05 * (3 - k) as f64;
                law.evaluate(t0 + 1e-3 * k as f64, &x_earlier, omega_bar, &r);
            }
            let out = law.evaluate(t0 + 3e-3, x, omega_bar, &r);
            let u = out.command.u;
            let [s_phi, s_theta, s_psi, s_x, s_y, s_z] = out.command.diagnostics.surfaces;
            let [phi_d, theta_d] = out.command.diagnostics.roll_pitch_desired;
            let [dphi, dtheta] = out.desired_derivatives;
            let [ux, uy] = out.ux_uy;
            let xd = paper_model_rhs(&m, gyro, x, u, omega_bar);
            // Recompute the surfaces from their definition (37).
            let a = |c| expected.alpha(c);
            let surf = [
                x[1] - dphi.rate - a(PHI) * (phi_d - x[0]),
                x[3] - dtheta.rate - a(THETA) * (theta_d - x[2]),
                x[5] - r.yaw_rate - a(PSI) * (r.yaw - x[4]),
                x[7] - r.v_w.x - a(X) * (r.p_w.x - x[6]),
                x[9] - r.v_w.y - a(Y) * (r.p_w.y - x[8]),
                x[11] - r.v_w.z - a(Z) * (r.p_w.z - x[10]),
            ];
            let got = [s_phi, s_theta, s_psi, s_x, s_y, s_z];
            for c in 0..6 {
                assert!((surf[c] - got[c]).abs() < 1e-12, "state {n} channel {c}");
            }
            let ddx_virtual = -m.kft.x / m.mass_kg * x[7] + ux * u[0] / m.mass_kg;
            let ddy_virtual = -m.kft.y / m.mass_kg * x[9] + uy * u[0] / m.mass_kg;
            let s_dot = [
                xd[1] - dphi.accel - a(PHI) * (dphi.rate - x[1]),
                xd[3] - dtheta.accel - a(THETA) * (dtheta.rate - x[3]),
                xd[5] - r.yaw_accel - a(PSI) * (r.yaw_rate - x[5]),
                ddx_virtual - r.a_w.x - a(X) * (r.v_w.x - x[7]),
                ddy_virtual - r.a_w.y - a(Y) * (r.v_w.y - x[9]),
                xd[11] - r.a_w.z - a(Z) * (r.v_w.z - x[11]),
            ];
            for c in 0..6 {
                let want = expected.nu(c, got[c]);
                assert!(
                    (s_dot[c] - want).abs() < 1e-9,
                    "state {n} channel {c}: ṡ = {} but ν(s) = {want}",
                    s_dot[c]
                );
            }
        }
    }

    const FILTERED: DesiredAngleDerivatives = DesiredAngleDerivatives::Filtered {
        natural_frequency_rad_s: 50.0,
        damping: 0.7,
    };

    #[test]
    fn sign_law_cancels_the_model() {
        for gyro in [GyroSign::Physical, GyroSign::Paper] {
            for derivatives in [DesiredAngleDerivatives::Zero, FILTERED] {
                let params = BsmcParams {
                    gyro_sign: gyro,
                    desired_angle_derivatives: derivatives,
                    ..BsmcParams::default()
                };
                let law = BacksteppingSmc::bsmc(paper_model(), &params).unwrap();
                check_cancellation(law, Expected::Sign(params.gains), gyro);
            }
        }
    }

    #[test]
    fn fuzzy_law_cancels_the_model() {
        for gyro in [GyroSign::Physical, GyroSign::Paper] {
            for reading in [FuzzyReading::KeepQ, FuzzyReading::Strict] {
                for derivatives in [DesiredAngleDerivatives::Zero, FILTERED] {
                    let mut params = FuzzyBsmcParams {
                        reading,
                        gyro_sign: gyro,
                        desired_angle_derivatives: derivatives,
                        ..FuzzyBsmcParams::default()
                    };
                    params.gains.phi.r = 0.2;
                    params.gains.z.r = 1.0;
                    let law = BacksteppingSmc::fuzzy(paper_model(), &params).unwrap();
                    check_cancellation(law, Expected::Fuzzy(params.gains, reading), gyro);
                }
            }
        }
    }

    #[test]
    fn wrong_gyro_sign_breaks_the_cancellation() {
        // The test above would pass vacuously if the gyro terms were absent; here they matter.
        let m = paper_model();
        let mut law = BacksteppingSmc::bsmc(m.clone(), &BsmcParams::default()).unwrap();
        let mut x = [0.0; 12];
        x[1] = 1.5; // φ̇
        x[3] = -1.0; // θ̇
        let out = law.evaluate(0.0, &x, 150.0, &Reference::default());
        let xd = paper_model_rhs(&m, GyroSign::Paper, &x, out.command.u, 150.0);
        let s = out.command.diagnostics.surfaces[PHI];
        let s_dot = xd[1] - 10.0 * (0.0 - x[1]);
        let nu = -2.0 * sign(s) - 10.0 * s;
        assert!((s_dot - nu).abs() > 1.0, "ṡ={s_dot} ν={nu}");
    }

    #[test]
    fn reset_clears_the_filters() {
        let params = FuzzyBsmcParams {
            desired_angle_derivatives: FILTERED,
            ..FuzzyBsmcParams::default()
        };
        let mut law = BacksteppingSmc::fuzzy(paper_model(), &params).unwrap();
        let r = Reference {
            p_w: Vector3::new(1.0, 1.0, 1.0),
            ..Reference::default()
        };
        let x0 = [0.0; 12];
        let first = law.evaluate(0.0, &x0, 0.0, &r);
        let mut x1 = x0;
        x1[7] = 0.5;
        let later = law.evaluate(0.01, &x1, 0.0, &r);
        assert_ne!(later.desired_derivatives, first.desired_derivatives);
        law.reset();
        let after = law.evaluate(0.02, &x1, 0.0, &r);
        assert_eq!(after.desired_derivatives, [AngleDerivatives::default(); 2]);
        // And a controller fed the same inputs after reset reproduces its first output.
        let mut fresh = BacksteppingSmc::fuzzy(paper_model(), &params).unwrap();
        let s = sensed_from(0.0, &x1, &[]);
        let a = fresh.update(0.0, &s, &r);
        law.reset();
        assert_eq!(law.update(0.0, &s, &r), a);
    }

    #[test]
    fn omega_bar_comes_from_sensed_rotor_speeds() {
        let m = paper_model();
        let mut law = BacksteppingSmc::bsmc(m.clone(), &BsmcParams::default()).unwrap();
        let mut x = [0.0; 12];
        x[3] = 0.8; // θ̇: the roll gyro term a3·θ̇·Ω̄ is non-zero
        let w = [210.0, 190.0, 205.0, 185.0];
        let via_trait = law.update(0.0, &sensed_from(0.0, &x, &w), &Reference::default());
        law.reset();
        let direct = law.evaluate(0.0, &x, w[0] - w[1] + w[2] - w[3], &Reference::default());
        assert_eq!(via_trait, direct.command);
    }
}

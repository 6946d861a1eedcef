//! The backstepping sliding-mode law (35)–(38), written once and parameterised by the reaching
//! law: sign switching (BSMC) or the five-rule fuzzy term (fuzzy BSMC).

use nalgebra::Vector3;

use super::desired::{AngleDerivatives, DerivativeFilter, DesiredAngleDerivatives};
use super::fuzzy::FuzzySwitching;
use super::model::{GyroSign, ModelTerms, NominalModel};
use super::params::channel::{PHI, PSI, THETA, X, Y, Z};
use super::params::{
    BsmcParams, FuzzyBsmcParams, FuzzyReading, GuardParams, IntegralGains, IntegralParams,
};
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
    /// Integrals of the errors for the integral sliding surface, φ, θ, ψ, x, y, z.
    integrals: [ErrorIntegral; 6],
    last_t: Option<f64>,
}

/// The clamped integral `∫z dt` of one channel's error `z = x_d − x` (the law's sign), for the
/// integral sliding surface `s = ė + α·e + λ·∫e`, e = −z.
///
/// Rectangle rule on the current error, `dt` from successive update times (a first update or a
/// non-positive `dt` integrates nothing). Anti-windup clamps `|λ·∫z|` to `limit`; while the
/// integral is held at the clamp by an error pushing it further out its derivative is 0, not z,
/// and the law uses that derivative, so `ṡ = ν(s)` holds in both regimes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct ErrorIntegral {
    gains: IntegralGains,
    /// `∫z dt`.
    value: f64,
}

impl ErrorIntegral {
    fn active(&self) -> bool {
        self.gains.lambda > 0.0
    }

    /// Advances by `dt` with error `z`; returns `(λ·∫z, λ·d(∫z)/dt)`, the surface's integral
    /// term and its derivative.
    fn advance(&mut self, dt: f64, z: f64) -> (f64, f64) {
        let IntegralGains { lambda, limit } = self.gains;
        if dt > 0.0 {
            self.value += z * dt;
        }
        let bound = limit / lambda;
        let held = self.value.abs() >= bound;
        if held {
            self.value = bound.copysign(self.value);
        }
        let rate = if held && z * self.value > 0.0 { 0.0 } else { z };
        (lambda * self.value, lambda * rate)
    }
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
    /// Integral terms `λ·∫z` of the surfaces (0 where λ = 0), φ, θ, ψ, x, y, z.
    pub(crate) integral_terms: [f64; 6],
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
            params.integral,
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
            params.integral,
        );
        Self::build("fuzzy_bsmc", model, alpha, reaching, options)
    }

    fn build(
        name: &'static str,
        model: NominalModel,
        alpha: [f64; 6],
        reaching: [ReachingLaw; 6],
        (gyro_sign, derivatives, guards, integral): (
            GyroSign,
            DesiredAngleDerivatives,
            GuardParams,
            IntegralParams,
        ),
    ) -> Result<Self, ControlError> {
        model.validate()?;
        derivatives.validate("controller.desired_angle_derivatives")?;
        guards.validate("controller.guards")?;
        integral.validate("controller.integral")?;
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
            integrals: integral.map(|&gains| ErrorIntegral { gains, value: 0.0 }),
            last_t: None,
        })
    }

    /// One channel of (35)–(38): surface `s = ẋ − ẋd − α(xd − x)` (37) and the model-free part of
    /// its law, `v = ν(s) + ẍd + α(ẋd − ẋ)`. The caller subtracts the model drift and scales by
    /// the input gain; then `ṡ = ν(s)` holds exactly on the nominal model.
    ///
    /// With integral action (λ > 0) the surface is `s = ẋ − ẋd − α·z − λ·∫z`, z = xd − x, i.e.
    /// `ė + α·e + λ·∫e` for e = x − xd. Its derivative gains `−λ·z`, so the law gains `+λ·z` in
    /// the bracket of (38) (`+λ_φ·z1` for U2, and alike for U3, U4, U1, Ux, Uy), and `ṡ = ν(s)`
    /// still holds exactly. The surface's integral term is returned third.
    fn channel(
        &mut self,
        c: usize,
        dt: f64,
        error: f64,
        rate: f64,
        rate_d: f64,
        accel_d: f64,
    ) -> (f64, f64, f64) {
        let mut s = rate - rate_d - self.alpha[c] * error;
        let (term, term_rate) = if self.integrals[c].active() {
            let (term, term_rate) = self.integrals[c].advance(dt, error);
            s -= term;
            (term, term_rate)
        } else {
            (0.0, 0.0)
        };
        let mut v = self.reaching[c].nu(s) + accel_d + self.alpha[c] * (rate_d - rate);
        if self.integrals[c].active() {
            v += term_rate;
        }
        (s, v, term)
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
        let (s_x, v_x, i_x) = self.channel(X, dt, r.p_w.x - x[6], x[7], r.v_w.x, r.a_w.x);
        let (s_y, v_y, i_y) = self.channel(Y, dt, r.p_w.y - x[8], x[9], r.v_w.y, r.a_w.y);
        let (s_z, v_z, i_z) = self.channel(Z, dt, r.p_w.z - x[10], x[11], r.v_w.z, r.a_w.z);
        let split = thrust_and_attitude(&self.model, &self.guards, x, Vector3::new(v_x, v_y, v_z));
        let (phi_d, theta_d) = (split.desired.roll, split.desired.pitch);

        let [d_phi, d_theta] = match &mut self.filters {
            None => [AngleDerivatives::default(); 2],
            Some([f_phi, f_theta]) => [f_phi.update(dt, phi_d), f_theta.update(dt, theta_d)],
        };

        // Attitude channels (step 4).
        let (s_phi, v_phi, i_phi) =
            self.channel(PHI, dt, phi_d - x[0], x[1], d_phi.rate, d_phi.accel);
        let u2 = (v_phi - a.a1 * x[3] * x[5] - a.a2 * x[1] * x[1] - a.a3 * x[3] * omega_bar) / a.b1;
        let (s_theta, v_theta, i_theta) =
            self.channel(THETA, dt, theta_d - x[2], x[3], d_theta.rate, d_theta.accel);
        let u3 =
            (v_theta - a.a4 * x[1] * x[5] - a.a5 * x[3] * x[3] - a.a6 * x[1] * omega_bar) / a.b2;
        // The yaw error is wrapped so a yaw ramp or a sensor's ±π wrap does not spin the vehicle
        // the long way round; its derivative is unchanged, so ṡ = ν still holds.
        let yaw_err = wrap_angle(r.yaw - x[4]);
        let (s_psi, v_psi, i_psi) = self.channel(PSI, dt, yaw_err, x[5], r.yaw_rate, r.yaw_accel);
        let u4 = (v_psi - a.a7 * x[1] * x[3] - a.a8 * x[5] * x[5]) / a.b3;

        LawOutput {
            command: Command {
                u: [split.u1, u2, u3, u4],
                rotor_speeds: None,
                diagnostics: ControlDiagnostics {
                    surfaces: [s_phi, s_theta, s_psi, s_x, s_y, s_z],
                    roll_pitch_desired: [phi_d, theta_d],
                    guards: split.guards,
                },
            },
            ux_uy: [split.ux, split.uy],
            desired_derivatives: [d_phi, d_theta],
            integral_terms: [i_phi, i_theta, i_psi, i_x, i_y, i_z],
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
        for integral in &mut self.integrals {
            integral.value = 0.0;
        }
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

    /// The test's own account of the integral sliding surface: `∫z dt` per channel, from the
    /// errors each evaluation saw, clamped to `|λ·∫z| ≤ limit`. Written independently of
    /// [`ErrorIntegral`] (state before the update, not after).
    struct IntegralModel {
        gains: [IntegralGains; 6],
        value: [f64; 6],
        last_t: Option<f64>,
        /// `d(∫z)/dt` at the last evaluation: z, or 0 while held at the clamp by z.
        rate: [f64; 6],
    }

    impl IntegralModel {
        fn new(integral: &IntegralParams) -> Self {
            Self {
                gains: integral.map(|g| *g),
                value: [0.0; 6],
                last_t: None,
                rate: [0.0; 6],
            }
        }

        /// The errors z = xd − x of an evaluation at `t` on state `x` that gave `out`.
        fn record(&mut self, t: f64, x: &[f64; 12], r: &Reference, out: &LawOutput) {
            let [phi_d, theta_d] = out.command.diagnostics.roll_pitch_desired;
            let z = [
                phi_d - x[0],
                theta_d - x[2],
                wrap_angle(r.yaw - x[4]),
                r.p_w.x - x[6],
                r.p_w.y - x[8],
                r.p_w.z - x[10],
            ];
            let dt = self.last_t.map_or(0.0, |last| t - last);
            self.last_t = Some(t);
            for (c, &z) in z.iter().enumerate() {
                let IntegralGains { lambda, limit } = self.gains[c];
                if lambda == 0.0 {
                    continue;
                }
                let unclamped = self.value[c] + z * dt;
                let bound = limit / lambda;
                let held = unclamped.abs() >= bound && z * unclamped > 0.0;
                self.value[c] = unclamped.clamp(-bound, bound);
                self.rate[c] = if held { 0.0 } else { z };
            }
        }

        fn term(&self, c: usize) -> f64 {
            self.gains[c].lambda * self.value[c]
        }

        fn term_rate(&self, c: usize) -> f64 {
            self.gains[c].lambda * self.rate[c]
        }
    }

    /// ṡ = ν(s) on the nominal model: the key property of (38). The surface derivatives come from
    /// the independent right-hand side of (13); x and y use the virtual inputs Ux, Uy (what the
    /// law promises once the attitude follows φd, θd). With integral action the surface has the
    /// extra state `λ·∫z`, whose derivative `λ·z` (0 at the clamp) enters ṡ analytically.
    fn check_cancellation(
        mut law: BacksteppingSmc,
        m: &NominalModel,
        expected: Expected,
        gyro: GyroSign,
        integral: &IntegralParams,
    ) {
        let r = reference();
        let omega_bar = 37.0;
        let mut model = IntegralModel::new(integral);
        for (n, x) in states().iter().enumerate() {
            // Earlier updates on nearby states so a filtered differentiator and the integrals
            // hold a non-trivial state; the one checked is the last, on `x` itself.
            let t0 = 0.01 * n as f64;
            for k in 0..3 {
                let mut x_earlier = *x;
                x_earlier[0] -= 0.01 * (3 - k) as f64;
                x_earlier[7] -= 0.05 * (3 - k) as f64;
                let t = t0 + 1e-3 * k as f64;
                let out = law.evaluate(t, &x_earlier, omega_bar, &r);
                model.record(t, &x_earlier, &r, &out);
            }
            let out = law.evaluate(t0 + 3e-3, x, omega_bar, &r);
            model.record(t0 + 3e-3, x, &r, &out);
            let u = out.command.u;
            let [s_phi, s_theta, s_psi, s_x, s_y, s_z] = out.command.diagnostics.surfaces;
            let [phi_d, theta_d] = out.command.diagnostics.roll_pitch_desired;
            let [dphi, dtheta] = out.desired_derivatives;
            let [ux, uy] = out.ux_uy;
            let xd = paper_model_rhs(m, gyro, x, u, omega_bar);
            // Recompute the surfaces from their definition (37), plus the integral term.
            let a = |c| expected.alpha(c);
            let i = |c| model.term(c);
            let surf = [
                x[1] - dphi.rate - a(PHI) * (phi_d - x[0]) - i(PHI),
                x[3] - dtheta.rate - a(THETA) * (theta_d - x[2]) - i(THETA),
                x[5] - r.yaw_rate - a(PSI) * (r.yaw - x[4]) - i(PSI),
                x[7] - r.v_w.x - a(X) * (r.p_w.x - x[6]) - i(X),
                x[9] - r.v_w.y - a(Y) * (r.p_w.y - x[8]) - i(Y),
                x[11] - r.v_w.z - a(Z) * (r.p_w.z - x[10]) - i(Z),
            ];
            let got = [s_phi, s_theta, s_psi, s_x, s_y, s_z];
            for c in 0..6 {
                assert!((surf[c] - got[c]).abs() < 1e-12, "state {n} channel {c}");
                assert!(
                    (out.integral_terms[c] - i(c)).abs() < 1e-12,
                    "state {n} channel {c}"
                );
            }
            let ddx_virtual = -m.kft.x / m.mass_kg * x[7] + ux * u[0] / m.mass_kg;
            let ddy_virtual = -m.kft.y / m.mass_kg * x[9] + uy * u[0] / m.mass_kg;
            let di = |c| model.term_rate(c);
            let s_dot = [
                xd[1] - dphi.accel - a(PHI) * (dphi.rate - x[1]) - di(PHI),
                xd[3] - dtheta.accel - a(THETA) * (dtheta.rate - x[3]) - di(THETA),
                xd[5] - r.yaw_accel - a(PSI) * (r.yaw_rate - x[5]) - di(PSI),
                ddx_virtual - r.a_w.x - a(X) * (r.v_w.x - x[7]) - di(X),
                ddy_virtual - r.a_w.y - a(Y) * (r.v_w.y - x[9]) - di(Y),
                xd[11] - r.a_w.z - a(Z) * (r.v_w.z - x[11]) - di(Z),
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

    /// No integral (the paper's law); integral action everywhere with limits never reached; and
    /// limits small enough that most channels sit at the clamp (the held regime of the
    /// anti-windup), with different gains per channel so a swapped index shows.
    fn integral_cases() -> [IntegralParams; 3] {
        let with = |limit: f64| {
            let mut p = IntegralParams::default();
            for (k, g) in [
                &mut p.phi,
                &mut p.theta,
                &mut p.psi,
                &mut p.x,
                &mut p.y,
                &mut p.z,
            ]
            .into_iter()
            .enumerate()
            {
                *g = IntegralGains {
                    lambda: 3.0 + 7.0 * k as f64,
                    limit,
                };
            }
            p
        };
        [IntegralParams::default(), with(1e6), with(0.02)]
    }

    #[test]
    fn integral_cases_reach_both_regimes() {
        // The clamped case must actually hold channels at the clamp, the other must not.
        let run = |integral: IntegralParams| {
            let params = BsmcParams {
                integral,
                ..BsmcParams::default()
            };
            let mut law = BacksteppingSmc::bsmc(paper_model(), &params).unwrap();
            let mut at_limit = 0;
            for (n, x) in states().iter().enumerate() {
                let out = law.evaluate(0.01 * n as f64, x, 37.0, &reference());
                at_limit += out
                    .integral_terms
                    .iter()
                    .filter(|t| t.abs() >= 0.02 * (1.0 - 1e-12))
                    .count();
            }
            at_limit
        };
        let [_, wide, tight] = integral_cases();
        assert!(run(tight) > 100, "{}", run(tight));
        let wide_terms_nonzero = {
            let mut law = BacksteppingSmc::bsmc(
                paper_model(),
                &BsmcParams {
                    integral: wide,
                    ..BsmcParams::default()
                },
            )
            .unwrap();
            law.evaluate(0.0, &states()[0], 37.0, &reference());
            let out = law.evaluate(0.01, &states()[1], 37.0, &reference());
            out.integral_terms.iter().all(|t| *t != 0.0)
        };
        assert!(wide_terms_nonzero);
    }

    #[test]
    fn sign_law_cancels_the_model() {
        for gyro in [GyroSign::Physical, GyroSign::Paper] {
            for derivatives in [DesiredAngleDerivatives::Zero, FILTERED] {
                let params = BsmcParams {
                    gyro_sign: gyro,
                    desired_angle_derivatives: derivatives,
                    ..BsmcParams::default()
                };
                for integral in integral_cases() {
                    let params = BsmcParams { integral, ..params };
                    let law = BacksteppingSmc::bsmc(paper_model(), &params).unwrap();
                    let expected = Expected::Sign(params.gains);
                    check_cancellation(law, &paper_model(), expected, gyro, &integral);
                }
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
                    for integral in integral_cases() {
                        let params = FuzzyBsmcParams { integral, ..params };
                        let law = BacksteppingSmc::fuzzy(paper_model(), &params).unwrap();
                        let expected = Expected::Fuzzy(params.gains, reading);
                        check_cancellation(law, &paper_model(), expected, gyro, &integral);
                    }
                }
            }
        }
    }

    /// The paper's airframe has Ix = Iy, so a7 = (Ix − Iy)/Iz is 0 and the yaw law's coupling
    /// term a7·φ̇·θ̇ vanishes on it whatever its sign: the cancellation again on a body with
    /// Ix = 1.5·Iy (a7 = 0.27).
    #[test]
    fn the_law_cancels_an_asymmetric_bodys_coupling() {
        let mut m = paper_model();
        m.inertia.x *= 1.5;
        assert!(m.a7() > 0.2, "a7 = {}", m.a7());
        for gyro in [GyroSign::Physical, GyroSign::Paper] {
            let params = BsmcParams {
                gyro_sign: gyro,
                ..BsmcParams::default()
            };
            for integral in integral_cases() {
                let params = BsmcParams { integral, ..params };
                let law = BacksteppingSmc::bsmc(m.clone(), &params).unwrap();
                check_cancellation(law, &m, Expected::Sign(params.gains), gyro, &integral);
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
    fn reset_clears_the_integrals() {
        let integral = IntegralParams {
            z: IntegralGains {
                lambda: 2.0,
                limit: 10.0,
            },
            ..IntegralParams::default()
        };
        let params = FuzzyBsmcParams {
            integral,
            ..FuzzyBsmcParams::default()
        };
        let mut law = BacksteppingSmc::fuzzy(paper_model(), &params).unwrap();
        let r = Reference {
            p_w: Vector3::new(0.0, 0.0, 1.0),
            ..Reference::default()
        };
        let x = [0.0; 12];
        let first = law.evaluate(0.0, &x, 0.0, &r);
        let later = law.evaluate(0.5, &x, 0.0, &r);
        // One 0.5 s rectangle of z = 1 m: λ·∫z = 1 m/s, and U1 changes with it.
        assert!((later.integral_terms[Z] - 1.0).abs() < 1e-12);
        assert_ne!(later.command.u[0], first.command.u[0]);
        law.reset();
        let after = law.evaluate(1.0, &x, 0.0, &r);
        assert_eq!(after.integral_terms, [0.0; 6]);
        assert_eq!(after.command, first.command);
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

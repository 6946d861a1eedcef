//! The Dryden shaping filters as unit-variance processes, with an exact discretisation.
//!
//! # Why not "white noise of variance 1/dt through a ZOH-discretised filter"
//!
//! Continuous white noise `ξ` of unit intensity (`E[ξ(t)ξ(t')] = δ(t − t')`) has infinite
//! variance; its integral over a step `dt` has variance `dt`. The usual shortcut holds one sample
//! of variance `1/dt` constant over the step and pushes it through the ZOH-discretised filter.
//! That gets the variance right only as `dt → 0`: noise held over a step is not white, so at a
//! coarse step the output variance and correlation drift with `dt`.
//!
//! Here the filters are sampled *exactly*. For `ẋ = A x + B ξ`, the state one step later is
//! `x_{k+1} = Φ x_k + w_k` with `Φ = e^{A dt}` and `w_k` Gaussian with covariance
//! `Q = ∫₀^dt e^{As} B Bᵀ e^{Aᵀs} ds`, independent between steps. The sampled sequence then has
//! exactly the autocorrelation of the continuous process at the sample instants, whatever `dt`.
//! For a stable filter in its stationary regime (state covariance `P`), `Q = P − Φ P Φᵀ`.
//!
//! # Normalised time
//!
//! Each filter is written for correlation time `T = 1` and unit output variance, and stepped by
//! `τ = dt / T`. In these coordinates the stationary state covariance does not depend on `T`
//! (time-scaling `x(t) = z(t/T)` scales `A` by `1/T` and `B` by `1/√T`, leaving `P` unchanged),
//! so `T` may change from step to step — the Dryden length scales follow the altitude — and
//! the state stays stationary. The caller multiplies the output by σ.

use rand::Rng;
use rand_distr::StandardNormal;

/// `H(s) = √(2T) / (1 + T s)` on unit white noise: the longitudinal Dryden form, a first-order
/// Gauss–Markov process with autocorrelation `R(τ) = e^{−|τ|/T}`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FirstOrder {
    x: f64,
}

impl FirstOrder {
    /// A state drawn from the stationary distribution N(0, 1), so there is no start-up transient.
    pub(crate) fn stationary(rng: &mut impl Rng) -> Self {
        Self {
            x: rng.sample(StandardNormal),
        }
    }

    /// Unit-variance output.
    pub(crate) fn output(&self) -> f64 {
        self.x
    }

    /// Advances by `tau = dt / T` (≥ 0): `x ← a x + √(1 − a²) n`, `a = e^{−τ}`.
    pub(crate) fn step(&mut self, tau: f64, rng: &mut impl Rng) {
        let (phi, q) = first_order_transition(tau);
        let n: f64 = rng.sample(StandardNormal);
        self.x = phi * self.x + q.sqrt() * n;
    }
}

/// `(Φ, Q)` of [`FirstOrder`] over `τ`: `Φ = e^{−τ}`, `Q = 1 − e^{−2τ}` (written with `expm1` so
/// a tiny `τ` keeps its precision).
pub(crate) fn first_order_transition(tau: f64) -> (f64, f64) {
    ((-tau).exp(), -(-2.0 * tau).exp_m1())
}

/// `H(s) = √T (1 + √3 T s) / (1 + T s)²` on unit white noise: the lateral and vertical Dryden
/// form, with autocorrelation `R(τ) = (1 − |τ|/(2T)) e^{−|τ|/T}`.
///
/// State: the controllable canonical form `ż₁ = z₂/T`, `ż₂ = (−z₁ − 2 z₂)/T + (2/√T) ξ`, output
/// `y = (z₁ + √3 z₂)/2`, scaled so that the stationary state covariance is the identity.
/// With `T = 1`, `A = −I + N`, `N = [[1, 1], [−1, −1]]`, `N² = 0`, hence
/// `Φ(τ) = e^{−τ} (I + N τ)` in closed form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SecondOrder {
    z: [f64; 2],
}

impl SecondOrder {
    /// A state drawn from the stationary distribution N(0, I).
    pub(crate) fn stationary(rng: &mut impl Rng) -> Self {
        Self {
            z: [rng.sample(StandardNormal), rng.sample(StandardNormal)],
        }
    }

    /// Unit-variance output `(z₁ + √3 z₂)/2`.
    pub(crate) fn output(&self) -> f64 {
        0.5 * (self.z[0] + 3f64.sqrt() * self.z[1])
    }

    /// Advances by `tau = dt / T` (≥ 0) with the exact `Φ` and a Cholesky factor of `Q`.
    pub(crate) fn step(&mut self, tau: f64, rng: &mut impl Rng) {
        let (phi, q) = second_order_transition(tau);
        let l11 = q[0][0].sqrt();
        let l21 = if l11 > 0.0 { q[0][1] / l11 } else { 0.0 };
        let l22 = (q[1][1] - l21 * l21).max(0.0).sqrt();
        let (n1, n2): (f64, f64) = (rng.sample(StandardNormal), rng.sample(StandardNormal));
        let [z1, z2] = self.z;
        self.z = [
            phi[0][0] * z1 + phi[0][1] * z2 + l11 * n1,
            phi[1][0] * z1 + phi[1][1] * z2 + l21 * n1 + l22 * n2,
        ];
    }
}

/// `(Φ, Q)` of [`SecondOrder`] over `τ`, with `Q = I − Φ Φᵀ` worked out by hand (`x = 2τ`):
///
/// ```text
/// Q₁₁ = 1 − e^{−x}(1 + x + x²/2)     (the regularised incomplete gamma P(3, x))
/// Q₁₂ = (x²/2) e^{−x}
/// Q₂₂ = 1 − e^{−x}(1 − x + x²/2)
/// ```
///
/// `Q₁₁ ~ x³/6` for a small step: the closed form would cancel catastrophically (at
/// `τ = 10⁻⁶`, a 1 ms step on a 1000 s time scale, it returns noise), so below `x = 1` it is
/// summed as the positive series `e^{−x} Σ_{k≥3} x^k/k!`.
pub(crate) fn second_order_transition(tau: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
    let e = (-tau).exp();
    let phi = [[e * (1.0 + tau), e * tau], [-e * tau, e * (1.0 - tau)]];
    let x = 2.0 * tau;
    let ex = (-x).exp();
    let q11 = if x < 1.0 {
        let (mut term, mut sum) = (x * x * x / 6.0, 0.0);
        let mut k = 3.0;
        while term > sum * 1e-17 && k < 60.0 {
            sum += term;
            k += 1.0;
            term *= x / k;
        }
        ex * sum
    } else {
        1.0 - ex * (1.0 + x + 0.5 * x * x)
    };
    let q12 = 0.5 * x * x * ex;
    let q22 = -(-x).exp_m1() + ex * (x - 0.5 * x * x);
    (phi, [[q11, q12], [q12, q22]])
}

#[cfg(test)]
// Index loops read like the matrix algebra they check.
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    type M2 = [[f64; 2]; 2];

    fn mul(a: &M2, b: &M2) -> M2 {
        let mut c = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
            }
        }
        c
    }

    fn transpose(a: &M2) -> M2 {
        [[a[0][0], a[1][0]], [a[0][1], a[1][1]]]
    }

    /// Exactness means the semigroup property: two half steps are one full step, both in the
    /// transition and in the accumulated noise `Q(τ) = Φ(τ/2) Q(τ/2) Φ(τ/2)ᵀ + Q(τ/2)`. The
    /// "variance 1/dt held over the step" scheme fails this at coarse steps.
    #[test]
    fn discretisation_is_exact_across_step_sizes() {
        for tau in [1e-7, 1e-3, 0.3, 0.9, 1.7, 5.0] {
            let (p1, q1) = first_order_transition(tau);
            let (ph, qh) = first_order_transition(tau / 2.0);
            assert!((ph * ph - p1).abs() < 1e-14);
            assert!((ph * qh * ph + qh - q1).abs() < 1e-14 * q1.max(1e-300) + 1e-300);

            let (p1, q1) = second_order_transition(tau);
            let (ph, qh) = second_order_transition(tau / 2.0);
            let pp = mul(&ph, &ph);
            let qq = mul(&mul(&ph, &qh), &transpose(&ph));
            for i in 0..2 {
                for j in 0..2 {
                    assert!((pp[i][j] - p1[i][j]).abs() < 1e-14, "Φ τ={tau}");
                    let want = q1[i][j];
                    let got = qq[i][j] + qh[i][j];
                    assert!(
                        (got - want).abs() <= 1e-12 * want.abs() + 1e-300,
                        "Q[{i}][{j}] τ={tau}: {got:e} vs {want:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn noise_covariance_keeps_identity_stationary() {
        // Q = I − Φ Φᵀ, checked against the series/closed-form switch on both sides of x = 1.
        for tau in [1e-6, 0.1, 0.49, 0.51, 2.0] {
            let (phi, q) = second_order_transition(tau);
            let ppt = mul(&phi, &transpose(&phi));
            for i in 0..2 {
                for j in 0..2 {
                    let want = f64::from(u8::from(i == j)) - ppt[i][j];
                    let tol = 1e-15 + 1e-9 * want.abs();
                    assert!(
                        (q[i][j] - want).abs() < tol.max(1e-15),
                        "τ={tau} [{i}][{j}]"
                    );
                }
            }
            // Q must be a covariance (positive semi-definite), even for the smallest step.
            assert!(
                q[0][0] > 0.0 && q[0][0] * q[1][1] - q[0][1] * q[0][1] > 0.0,
                "τ={tau}"
            );
        }
    }

    /// A step of zero length is the identity (Φ(0) = I, Q(0) = 0), whatever noise is drawn:
    /// the Cholesky factor of a zero covariance is zero, not 0/0.
    #[test]
    fn a_zero_step_leaves_the_filters_where_they_are() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut first = FirstOrder::stationary(&mut rng);
        let mut second = SecondOrder::stationary(&mut rng);
        let (f0, s0) = (first, second);
        for _ in 0..10 {
            first.step(0.0, &mut rng);
            second.step(0.0, &mut rng);
        }
        assert_eq!(first, f0);
        assert_eq!(second, s0);
    }

    #[test]
    fn output_autocorrelation_matches_dryden_lateral_form() {
        // R(τ) = C Φ(τ) Cᵀ with P = I; analytic (1 − τ/2) e^{−τ}.
        let c = [0.5, 0.5 * 3f64.sqrt()];
        for tau in [0.0, 0.5, 1.0, 2.0, 3.5] {
            let (phi, _) = second_order_transition(tau);
            let r = (0..2)
                .map(|i| c[i] * (phi[i][0] * c[0] + phi[i][1] * c[1]))
                .sum::<f64>();
            assert!(
                (r - (1.0 - tau / 2.0) * (-tau).exp()).abs() < 1e-14,
                "τ={tau}"
            );
        }
    }
}

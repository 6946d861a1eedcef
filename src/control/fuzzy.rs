//! The fuzzy hitting control of §9: five rules over the normalised surface `z = s/Φ`.
//!
//! The switching term `−k·sign(s)` of sliding-mode control is replaced by a fuzzy inference whose
//! output is smooth inside the boundary layer `|s| < Φ` and equal to `∓K` outside it. The inference
//! is implemented as inference (memberships, rules, weighted-average defuzzification) so that its
//! agreement with the paper's closed form (29)/(30) is a test, not an assumption.

/// Index of each linguistic term, in both the input and the output term sets.
const NB: usize = 0;
const NM: usize = 1;
const ZE: usize = 2;
const PM: usize = 3;
const PB: usize = 4;

/// The rule base R1..R5, anti-monotone: input term `i` fires output term `RULES[i]`.
const RULES: [usize; 5] = [PB, PM, ZE, NM, NB];

/// Output singletons `C_f` in units of `K`, indexed by output term.
const SINGLETONS: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];

/// A five-rule fuzzy switching term: `u_f(s)` ≈ `−K·sig(s/Φ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzySwitching {
    /// Output amplitude `K` (≥ 0), in the channel's acceleration units.
    pub gain_k: f64,
    /// Boundary-layer width `Φ` (> 0), in the surface's units.
    pub boundary_layer: f64,
    /// Shape parameter `r ∈ (0, 1]`: the medium sets peak at `z = ±r/2`.
    pub r: f64,
}

impl FuzzySwitching {
    /// Membership grades `[NB, NM, ZE, PM, PB]` of the normalised surface `z = s/Φ`.
    ///
    /// Triangular partition of §9: shoulders NB, PB saturate at `|z| ≥ 1`, NM/PM peak at `∓r/2`
    /// with feet at `∓1` and 0, ZE peaks at 0 with feet at `±r/2`. Exactly two neighbouring sets
    /// are active at any `z` and the grades sum to 1.
    pub fn memberships(&self, z: f64) -> [f64; 5] {
        let h = self.r / 2.0;
        [
            ((-h - z) / (1.0 - h)).clamp(0.0, 1.0),
            triangle(z, -1.0, -h, 0.0),
            triangle(z, -h, 0.0, h),
            triangle(z, 0.0, h, 1.0),
            ((z - h) / (1.0 - h)).clamp(0.0, 1.0),
        ]
    }

    /// The inferred switching term `u_f` for surface value `s`: fire the five rules, then
    /// defuzzify by the weighted average (28) of the output singletons `±K, ±K/2, 0`.
    pub fn output(&self, s: f64) -> f64 {
        let mu = self.memberships(s / self.boundary_layer);
        let (mut num, mut den) = (0.0, 0.0);
        for (input_term, &grade) in mu.iter().enumerate() {
            num += grade * SINGLETONS[RULES[input_term]] * self.gain_k;
            den += grade;
        }
        num / den
    }
}

/// A triangle membership with feet `a`, `c` and peak `b` (`a < b < c`).
fn triangle(z: f64, a: f64, b: f64, c: f64) -> f64 {
    ((z - a) / (b - a)).min((c - z) / (c - b)).max(0.0)
}

/// The paper's closed form (30) of the fuzzy output: `u_f = −K·sig(s/Φ)`.
///
/// Piecewise linear and odd: `z/r` in the centre `|z| < r/2`, shoulders of slope `1/(2 − r)` up to
/// `|z| = 1`, then ±1. With `r = 1` it is the saturation `sat(z)`. Valid for `r ∈ (0, 1]`.
pub fn sig(z: f64, r: f64) -> f64 {
    let h = r / 2.0;
    if z < -1.0 {
        -1.0
    } else if z < -h {
        (z + r - 1.0) / (2.0 - r)
    } else if z < h {
        z / r
    } else if z < 1.0 {
        (z + 1.0 - r) / (2.0 - r)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RS: [f64; 5] = [0.1, 0.25, 0.5, 0.75, 1.0];

    /// A fine grid over [−3, 3] plus every breakpoint (±1, ±r/2, 0) and points just beside them.
    fn grid(r: f64) -> Vec<f64> {
        let mut z: Vec<f64> = (0..=6000).map(|i| -3.0 + i as f64 * 1e-3).collect();
        for b in [-1.0, -r / 2.0, 0.0, r / 2.0, 1.0] {
            z.extend([b, b - 1e-12, b + 1e-12, b - 1e-6, b + 1e-6]);
        }
        z
    }

    #[test]
    fn inference_equals_closed_form() {
        for r in RS {
            for k in [0.5, 2.0] {
                for phi in [0.5, 2.0] {
                    let f = FuzzySwitching {
                        gain_k: k,
                        boundary_layer: phi,
                        r,
                    };
                    for z in grid(r) {
                        let s = z * phi;
                        let got = f.output(s);
                        let want = -k * sig(s / phi, r);
                        assert!(
                            (got - want).abs() <= 1e-12,
                            "r={r} K={k} Φ={phi} z={z}: {got} vs {want}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn memberships_form_a_partition_of_unity_with_two_active_sets() {
        for r in RS {
            let f = FuzzySwitching {
                gain_k: 1.0,
                boundary_layer: 1.0,
                r,
            };
            for z in grid(r) {
                let mu = f.memberships(z);
                let sum: f64 = mu.iter().sum();
                assert!((sum - 1.0).abs() < 1e-12, "r={r} z={z}: Σμ={sum}");
                let active: Vec<usize> = (0..5).filter(|&i| mu[i] > 0.0).collect();
                assert!(
                    !active.is_empty() && active.len() <= 2,
                    "r={r} z={z}: {mu:?}"
                );
                if active.len() == 2 {
                    assert_eq!(active[1], active[0] + 1, "non-neighbours at z={z}");
                }
            }
        }
    }

    #[test]
    fn r_one_is_saturation() {
        for z in grid(1.0) {
            assert!((sig(z, 1.0) - z.clamp(-1.0, 1.0)).abs() <= 1e-15, "z={z}");
        }
    }

    #[test]
    fn sig_is_odd_and_continuous() {
        for r in RS {
            for z in grid(r) {
                assert!((sig(-z, r) + sig(z, r)).abs() <= 1e-15, "odd r={r} z={z}");
            }
            // Continuity: at each breakpoint both one-sided limits agree (slope ≤ 1/r bounds the
            // jump over 2ε), and the breakpoint values are those of §9.
            let eps = 1e-9;
            for b in [-1.0, -r / 2.0, 0.0, r / 2.0, 1.0] {
                let jump = (sig(b + eps, r) - sig(b - eps, r)).abs();
                assert!(jump <= 2.0 * eps / r + 1e-15, "r={r} b={b}: jump {jump}");
            }
            assert!((sig(1.0, r) - 1.0).abs() < 1e-15);
            assert!((sig(r / 2.0, r) - 0.5).abs() < 1e-15);
            assert!((sig(-r / 2.0, r) + 0.5).abs() < 1e-15);
            assert_eq!(sig(0.0, r), 0.0);
        }
    }

    #[test]
    fn outside_the_layer_the_output_is_minus_k_sign() {
        let f = FuzzySwitching {
            gain_k: 2.0,
            boundary_layer: 0.5,
            r: 0.5,
        };
        assert_eq!(f.output(0.6), -2.0);
        assert_eq!(f.output(-10.0), 2.0);
        assert_eq!(f.output(0.0), 0.0);
    }
}

//! Reaching laws `ṡ = ν(s)`: what the backstepping law makes each sliding surface obey.
//!
//! The equivalent control of (38) is the same for SMC and fuzzy SMC; only `ν` differs, so it is
//! the one thing [`super::BacksteppingSmc`] is parameterised by.

use super::fuzzy::FuzzySwitching;

/// `sign(s)` with `sign(0) = 0` (the MATLAB convention of spec §11); NaN stays NaN so a broken
/// state is not hidden.
pub fn sign(s: f64) -> f64 {
    if s > 0.0 {
        1.0
    } else if s < 0.0 {
        -1.0
    } else {
        s * 0.0 // 0 for ±0, NaN for NaN
    }
}

/// One channel's reaching law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReachingLaw {
    /// Sliding mode (24): `ν(s) = −k·sign(s) − q·s`.
    Sign {
        /// Switching amplitude `k`, channel acceleration units.
        k: f64,
        /// Linear reaching rate `q`, 1/s.
        q: f64,
    },
    /// Fuzzy (49): `ν(s) = u_f(s) − q·s` with `u_f` the five-rule inference (`q = 0` in the
    /// strict reading).
    Fuzzy {
        /// The fuzzy switching term.
        switching: FuzzySwitching,
        /// Linear reaching rate `q`, 1/s (0 for the strict reading).
        q: f64,
    },
}

impl ReachingLaw {
    /// `ν(s)`: the surface derivative the law imposes.
    pub fn nu(&self, s: f64) -> f64 {
        match *self {
            ReachingLaw::Sign { k, q } => -k * sign(s) - q * s,
            ReachingLaw::Fuzzy { switching, q } => switching.output(s) - q * s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_of_zero_is_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(1e-300), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
        assert!(sign(f64::NAN).is_nan());
    }

    #[test]
    fn sign_law_at_zero_has_no_switching() {
        let law = ReachingLaw::Sign { k: 2.0, q: 10.0 };
        assert_eq!(law.nu(0.0), 0.0);
        assert_eq!(law.nu(0.1), -2.0 - 1.0);
        assert_eq!(law.nu(-0.1), 2.0 + 1.0);
    }

    #[test]
    fn fuzzy_law_equals_sign_law_outside_the_layer() {
        let sign_law = ReachingLaw::Sign { k: 2.0, q: 10.0 };
        let fuzzy = ReachingLaw::Fuzzy {
            switching: FuzzySwitching {
                gain_k: 2.0,
                boundary_layer: 0.5,
                r: 0.5,
            },
            q: 10.0,
        };
        for s in [-3.0, -0.51, 0.5, 0.7, 4.0] {
            assert_eq!(sign_law.nu(s), fuzzy.nu(s), "s={s}");
        }
    }
}

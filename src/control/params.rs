//! Gains and options of the backstepping sliding-mode laws, as the scenario TOML writes them.
//!
//! Defaults are the tuning of spec §13.2 (the paper prints none). They are controller
//! configuration, not physical numbers.

use serde::{Deserialize, Serialize};

use super::desired::DesiredAngleDerivatives;
use super::error::check;
use super::model::GyroSign;
use super::ControlError;

/// One value per control channel, in the paper's order φ, θ, ψ, x, y, z.
///
/// In TOML each channel is a table (`[controller.gains.phi]`); a channel left out takes its
/// default, a channel given must give all its fields (channel defaults differ, so a partial table
/// would be ambiguous).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PerChannel<T> {
    /// Roll φ.
    pub phi: T,
    /// Pitch θ.
    pub theta: T,
    /// Yaw ψ.
    pub psi: T,
    /// Position x (world).
    pub x: T,
    /// Position y (world).
    pub y: T,
    /// Altitude z (world, up).
    pub z: T,
}

/// Channel indices into `[φ, θ, ψ, x, y, z]` arrays.
pub(crate) mod channel {
    pub(crate) const PHI: usize = 0;
    pub(crate) const THETA: usize = 1;
    pub(crate) const PSI: usize = 2;
    pub(crate) const X: usize = 3;
    pub(crate) const Y: usize = 4;
    pub(crate) const Z: usize = 5;
}

impl<T> PerChannel<T> {
    /// The channels with their TOML names, in the order φ, θ, ψ, x, y, z.
    pub fn named(&self) -> [(&'static str, &T); 6] {
        [
            ("phi", &self.phi),
            ("theta", &self.theta),
            ("psi", &self.psi),
            ("x", &self.x),
            ("y", &self.y),
            ("z", &self.z),
        ]
    }

    /// Applies `f` to every channel, in the order φ, θ, ψ, x, y, z.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> [U; 6] {
        [
            f(&self.phi),
            f(&self.theta),
            f(&self.psi),
            f(&self.x),
            f(&self.y),
            f(&self.z),
        ]
    }
}

/// Sliding-mode gains of one channel (spec §6–§7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmcChannelGains {
    /// Backstepping gain α (> 0): on the surface the error decays as e^(−αt), 1/s.
    pub alpha: f64,
    /// Linear reaching rate q (> 0), 1/s.
    pub q: f64,
    /// Switching amplitude k (≥ 0; 0 leaves pure backstepping), channel acceleration units.
    pub k: f64,
}

/// Fuzzy sliding-mode gains of one channel (spec §9–§10).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyChannelGains {
    /// Backstepping gain α (> 0), 1/s.
    pub alpha: f64,
    /// Linear reaching rate q (> 0; unused by the strict reading), 1/s.
    pub q: f64,
    /// Fuzzy output amplitude K (≥ 0), channel acceleration units.
    pub k: f64,
    /// Boundary-layer width Φ (> 0), surface units (rad/s or m/s).
    pub boundary_layer: f64,
    /// Membership shape r ∈ (0, 1]; 1 gives the saturation function.
    pub r: f64,
}

/// Gains of the six channels of the sign-switching law.
pub type BsmcGains = PerChannel<SmcChannelGains>;
/// Gains of the six channels of the fuzzy law.
pub type FuzzyBsmcGains = PerChannel<FuzzyChannelGains>;

/// Spec §13.2: `(α, q, k)` per channel, the same for SMC and FSMC.
const TABLE_13_2: [(f64, f64, f64); 6] = [
    (10.0, 10.0, 2.0),
    (10.0, 10.0, 2.0),
    (2.0, 2.0, 0.5),
    (1.5, 1.5, 0.5),
    (1.5, 1.5, 0.5),
    (3.0, 3.0, 1.0),
];
/// Spec §13.2: Φ and r are 0.5 in every channel.
const DEFAULT_BOUNDARY_LAYER: f64 = 0.5;
const DEFAULT_R: f64 = 0.5;

impl<T> PerChannel<T> {
    fn from_array([phi, theta, psi, x, y, z]: [T; 6]) -> Self {
        Self {
            phi,
            theta,
            psi,
            x,
            y,
            z,
        }
    }
}

impl Default for BsmcGains {
    fn default() -> Self {
        Self::from_array(TABLE_13_2.map(|(alpha, q, k)| SmcChannelGains { alpha, q, k }))
    }
}

impl Default for FuzzyBsmcGains {
    fn default() -> Self {
        Self::from_array(TABLE_13_2.map(|(alpha, q, k)| FuzzyChannelGains {
            alpha,
            q,
            k,
            boundary_layer: DEFAULT_BOUNDARY_LAYER,
            r: DEFAULT_R,
        }))
    }
}

impl BsmcGains {
    /// Checks every channel; `path` is where the gains sit in the scenario.
    pub fn validate(&self, path: &str) -> Result<(), ControlError> {
        for (name, g) in self.named() {
            check::positive(&format!("{path}.{name}.alpha"), g.alpha)?;
            check::positive(&format!("{path}.{name}.q"), g.q)?;
            check::non_negative(&format!("{path}.{name}.k"), g.k)?;
        }
        Ok(())
    }
}

impl FuzzyBsmcGains {
    /// Checks every channel; `path` is where the gains sit in the scenario.
    pub fn validate(&self, path: &str) -> Result<(), ControlError> {
        for (name, g) in self.named() {
            check::positive(&format!("{path}.{name}.alpha"), g.alpha)?;
            check::positive(&format!("{path}.{name}.q"), g.q)?;
            check::non_negative(&format!("{path}.{name}.k"), g.k)?;
            check::positive(&format!("{path}.{name}.boundary_layer"), g.boundary_layer)?;
            check::unit_interval_open_closed(&format!("{path}.{name}.r"), g.r)?;
        }
        Ok(())
    }
}

/// Integral action of one channel: the surface becomes `s = ė + α·e + λ·∫e` (e = x − x_d).
///
/// Not in the paper. The paper's law has no integral action, so a constant disturbance `d` (a
/// missing 0.2 g of thrust, a CoM-offset torque) is met by a steady surface `s*` with
/// `ν(s*) = −d` and a steady error `s*/α`. With the integral, the steady state needs `e = 0` and
/// `λ·∫e = s*`: the integral term takes over the offset.
///
/// Linear design: with the reaching law's linear part `ṡ = −q·s` the error obeys the third
/// order `(p + q)(p² + α·p + λ)`. `λ = α²/4` gives a double root at `−α/2` (critically damped,
/// the fastest choice without oscillation of that factor); smaller λ splits it into a fast root
/// near `−α` and a slow one near `−λ/α`, which then sets how long a disturbance takes to be
/// integrated away.
///
/// The price is step overshoot: the integrator starts at 0 and, with no disturbance, ends at
/// 0, so `∫e` over a step from rest nets to zero and the error must cross zero. On the paper
/// STEP with λ = α²/4 in x, y the fuzzy BSMC overshoots ≈ 25 % and settles in ≈ 8.6 s (3.5 s
/// without); a smaller λ trades overshoot for an even slower tail, so no λ gives both back.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegralGains {
    /// Integral gain λ (≥ 0; 0 is the paper's law), 1/s².
    pub lambda: f64,
    /// Anti-windup clamp on `|λ·∫e|` (> 0 when λ > 0), surface units (rad/s or m/s). In steady
    /// state the integral term equals `s*`, so it compensates a constant disturbance up to
    /// `|ν(limit)|` (channel acceleration units).
    pub limit: f64,
}

/// Integral gains of the six channels; every channel defaults to `λ = 0` (the paper's law).
pub type IntegralParams = PerChannel<IntegralGains>;

impl Default for IntegralParams {
    fn default() -> Self {
        Self::from_array([IntegralGains::default(); 6])
    }
}

impl IntegralParams {
    /// Checks every channel; `path` is where the table sits in the scenario.
    pub fn validate(&self, path: &str) -> Result<(), ControlError> {
        for (name, g) in self.named() {
            check::non_negative(&format!("{path}.{name}.lambda"), g.lambda)?;
            let limit = format!("{path}.{name}.limit");
            if g.lambda > 0.0 {
                // A zero limit would silently disable the integral the gain asks for.
                check::positive(&limit, g.limit)?;
            } else {
                check::non_negative(&limit, g.limit)?;
            }
        }
        Ok(())
    }
}

/// What the fuzzy term replaces (spec §10, A5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FuzzyReading {
    /// `ν(s) = −K·sig(s/Φ) − q·s`: only `−k·sign(s)` is replaced (default). With K = k it is
    /// exactly the SMC reaching law outside the boundary layer.
    #[default]
    KeepQ,
    /// `ν(s) = −K·sig(s/Φ)`: the whole switching part `−k·sign(s) − q·s` is replaced.
    Strict,
}

/// Numerical guards of the thrust/attitude split (not in the paper; spec §7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GuardParams {
    /// Below this |U1| the virtual inputs are set to `Ux = Uy = 0` instead of dividing by U1, N.
    pub thrust_epsilon_n: f64,
    /// Floor on `cos φ · cos θ` in the U1 denominator, in (0, 1].
    pub tilt_cos_floor: f64,
}

impl Default for GuardParams {
    fn default() -> Self {
        Self {
            thrust_epsilon_n: 1e-6,
            // cos φ cos θ = 0.1: tilts beyond ≈ 84° are treated as 84°.
            tilt_cos_floor: 0.1,
        }
    }
}

impl GuardParams {
    /// Checks the guard thresholds; `path` is where they sit in the scenario.
    pub fn validate(&self, path: &str) -> Result<(), ControlError> {
        check::non_negative(&format!("{path}.thrust_epsilon_n"), self.thrust_epsilon_n)?;
        check::unit_interval_open_closed(&format!("{path}.tilt_cos_floor"), self.tilt_cos_floor)
    }
}

/// Configuration of the sign-switching BSMC (`kind = "bsmc"`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BsmcParams {
    /// Per-channel gains.
    pub gains: BsmcGains,
    /// Sign of the gyroscopic terms a3, a6 in the cancellation.
    pub gyro_sign: GyroSign,
    /// Source of `φ̇d, φ̈d, θ̇d, θ̈d`.
    pub desired_angle_derivatives: DesiredAngleDerivatives,
    /// Numerical guards.
    pub guards: GuardParams,
    /// Integral sliding surface, per channel (default: none, the paper's law).
    pub integral: IntegralParams,
}

/// Configuration of the fuzzy BSMC (`kind = "fuzzy_bsmc"`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyBsmcParams {
    /// Per-channel gains.
    pub gains: FuzzyBsmcGains,
    /// What the fuzzy term replaces.
    pub reading: FuzzyReading,
    /// Sign of the gyroscopic terms a3, a6 in the cancellation.
    pub gyro_sign: GyroSign,
    /// Source of `φ̇d, φ̈d, θ̇d, θ̈d` (the spec suggests the filter for the fuzzy law only).
    pub desired_angle_derivatives: DesiredAngleDerivatives,
    /// Numerical guards.
    pub guards: GuardParams,
    /// Integral sliding surface, per channel (default: none, the paper's law).
    pub integral: IntegralParams,
}

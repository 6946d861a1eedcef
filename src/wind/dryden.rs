//! Dryden turbulence, MIL-F-8785C low-altitude form (below 1000 ft).
//!
//! The standard defines the turbulence as a *spatial* random field frozen in the air mass
//! (Taylor's hypothesis) and moving past the vehicle at airspeed `V`; a spatial length scale `L`
//! becomes the time scale `T = L / V`. The velocity spectra are the Dryden forms
//!
//! ```text
//! H_u(s) = σ_u √(2 L_u / (π V)) / (1 + (L_u/V) s)
//! H_v(s) = σ_v √(L_v / (π V)) (1 + √3 (L_v/V) s) / (1 + (L_v/V) s)²      (w likewise)
//! ```
//!
//! driven by white noise of unit spectral density in the standard's convention (variance =
//! ∫₀^∞ Φ(ω) dω), i.e. of intensity π. They are implemented as unit-variance processes in
//! normalised time (see `shaping.rs` for the exact discretisation) scaled by σ, which is the
//! same transfer function: `H_u(s)·√π = σ_u √(2T) / (1 + T s)`.
//!
//! Low-altitude intensities and scales, `h` in feet, `W₂₀` the mean wind speed at 20 ft:
//! `σ_w = 0.1 W₂₀`, `σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4`, `L_w = h`,
//! `L_u = L_v = h / (0.177 + 0.000823 h)^1.2`.

use super::shaping::{FirstOrder, SecondOrder};
use super::WindField;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Metres per foot: the standard's formulas are in feet.
const M_PER_FT: f64 = 0.3048;

/// Lowest altitude the scales are evaluated at, m. `L_w = h` vanishes at the ground, which would
/// make the vertical component white; below 1 m (and for a non-finite position) the 1 m values
/// are used.
pub const DRYDEN_MIN_ALTITUDE_M: f64 = 1.0;

/// Highest altitude of the low-altitude form (1000 ft), m; higher altitudes use its values.
/// At 1000 ft the form meets the medium/high-altitude one (`L = 1000 ft`, isotropic σ).
pub const DRYDEN_MAX_ALTITUDE_M: f64 = 1000.0 * M_PER_FT;

/// Floor of the default Taylor airspeed, m/s. A vehicle hovering in calm air has no airspeed,
/// and `T = L / V` would grow without bound; below 1 m/s the frozen-turbulence picture has no
/// meaning anyway.
pub const DRYDEN_MIN_AIRSPEED_MPS: f64 = 1.0;

/// Turbulence intensities and length scales along `[u, v, w]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrydenIntensities {
    /// Standard deviations `[σ_u, σ_v, σ_w]`, m/s.
    pub sigma_mps: [f64; 3],
    /// Length scales `[L_u, L_v, L_w]`, m.
    pub length_m: [f64; 3],
}

/// MIL-F-8785C low-altitude intensities and scales for wind speed `w20_mps` at 20 ft (6.1 m) and
/// altitude `h_m` (clamped between [`DRYDEN_MIN_ALTITUDE_M`] and [`DRYDEN_MAX_ALTITUDE_M`]).
pub fn mil_f_8785c_low_altitude(w20_mps: f64, h_m: f64) -> DrydenIntensities {
    let h_m = if h_m.is_finite() {
        h_m.clamp(DRYDEN_MIN_ALTITUDE_M, DRYDEN_MAX_ALTITUDE_M)
    } else {
        DRYDEN_MIN_ALTITUDE_M
    };
    let h_ft = h_m / M_PER_FT;
    let base = 0.177 + 0.000823 * h_ft;
    let sigma_w = 0.1 * w20_mps;
    let sigma_uv = sigma_w / base.powf(0.4);
    let l_uv = h_m / base.powf(1.2);
    DrydenIntensities {
        sigma_mps: [sigma_uv, sigma_uv, sigma_w],
        length_m: [l_uv, l_uv, h_m],
    }
}

/// What a Dryden term is configured with (the `kind = "dryden"` table of a scenario).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrydenParameters {
    /// Mean wind speed at 20 ft (6.1 m), m/s: sets σ_w = 0.1·W₂₀ and the default airspeed.
    /// The term produces the *turbulence only* (zero mean); add the mean wind with a `constant`
    /// term blowing along `direction_rad`.
    pub w20_mps: f64,
    /// Direction the mean wind blows *towards*, counter-clockwise from +x (east) about +z, rad.
    /// The longitudinal component u lies along it, v is horizontal to its left, w is up.
    #[serde(default)]
    pub direction_rad: f64,
    /// Airspeed `V` of Taylor's conversion `T = L / V`, m/s. Default: `max(w20_mps, 1 m/s)`,
    /// the speed at which a hovering vehicle sees the frozen field go by.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airspeed_mps: Option<f64>,
    /// Overrides `[σ_u, σ_v, σ_w]`, m/s (then independent of altitude and of `w20_mps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_uvw_mps: Option<[f64; 3]>,
    /// Overrides `[L_u, L_v, L_w]`, m (then independent of altitude).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_uvw_m: Option<[f64; 3]>,
}

impl DrydenParameters {
    /// Airspeed used for Taylor's hypothesis, m/s.
    pub fn airspeed(&self) -> f64 {
        self.airspeed_mps
            .unwrap_or(self.w20_mps.max(DRYDEN_MIN_AIRSPEED_MPS))
    }

    /// σ's and L's at altitude `h_m`: the standard's values, with the overrides applied.
    pub fn intensities(&self, h_m: f64) -> DrydenIntensities {
        let mut out = mil_f_8785c_low_altitude(self.w20_mps, h_m);
        if let Some(sigma) = self.sigma_uvw_mps {
            out.sigma_mps = sigma;
        }
        if let Some(length) = self.length_uvw_m {
            out.length_m = length;
        }
        out
    }
}

/// Dryden turbulence: three independent shaping filters (u first order, v and w second order)
/// driven by a `ChaCha8Rng` of its own, rotated from the mean-wind axes into the world frame.
///
/// The altitude is the vehicle's `p_w.z` (ground at z = 0), read at every call, so σ and L follow
/// a climbing vehicle. The first call draws the filter states from their stationary
/// distribution: the turbulence is fully developed at t = 0, with no start-up ramp.
#[derive(Clone, Debug)]
pub struct Dryden {
    params: DrydenParameters,
    seed: u64,
    airspeed_mps: f64,
    /// Unit vectors of u and v in the world frame.
    axes_w: [Vector3<f64>; 2],
    rng: ChaCha8Rng,
    state: Option<FilterState>,
}

#[derive(Clone, Copy, Debug)]
struct FilterState {
    t: f64,
    u: FirstOrder,
    v: SecondOrder,
    w: SecondOrder,
}

impl Dryden {
    /// A turbulence term with its own RNG seeded from `seed`. `params` are expected valid (as
    /// checked by [`build_wind`](super::build_wind)).
    pub fn new(params: DrydenParameters, seed: u64) -> Self {
        let (s, c) = params.direction_rad.sin_cos();
        Self {
            params,
            seed,
            airspeed_mps: params.airspeed(),
            axes_w: [Vector3::new(c, s, 0.0), Vector3::new(-s, c, 0.0)],
            rng: ChaCha8Rng::seed_from_u64(seed),
            state: None,
        }
    }

    /// The configuration.
    pub fn parameters(&self) -> &DrydenParameters {
        &self.params
    }
}

impl WindField for Dryden {
    fn velocity(&mut self, t: f64, p_w: &Vector3<f64>) -> Vector3<f64> {
        let DrydenIntensities {
            sigma_mps: sigma,
            length_m: length,
        } = self.params.intensities(p_w.z);
        let rng = &mut self.rng;
        let state = self.state.get_or_insert_with(|| FilterState {
            t,
            u: FirstOrder::stationary(rng),
            v: SecondOrder::stationary(rng),
            w: SecondOrder::stationary(rng),
        });
        let dt = t - state.t;
        if dt > 0.0 {
            let v = self.airspeed_mps;
            state.u.step(dt * v / length[0], rng);
            state.v.step(dt * v / length[1], rng);
            state.w.step(dt * v / length[2], rng);
            state.t = t;
        }
        self.axes_w[0] * (sigma[0] * state.u.output())
            + self.axes_w[1] * (sigma[1] * state.v.output())
            + Vector3::z() * (sigma[2] * state.w.output())
    }

    fn reset(&mut self) {
        self.rng = ChaCha8Rng::seed_from_u64(self.seed);
        self.state = None;
    }
}

#[cfg(test)]
#[path = "dryden_tests.rs"]
mod tests;

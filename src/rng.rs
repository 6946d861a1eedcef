//! Randomness: one seeded generator per flight, passed explicitly; no global state.

use rand_chacha::ChaCha8Rng;

/// The generator every stochastic part of a flight draws from (sensors), or owns a derived
/// stream of (wind terms). ChaCha8 is portable and fast, so a seed means the same bytes on any
/// machine.
pub type FlightRng = ChaCha8Rng;

/// A generator for `seed`.
pub fn flight_rng(seed: u64) -> FlightRng {
    rand::SeedableRng::seed_from_u64(seed)
}

/// The splitmix64 finaliser: a bijection of `u64` that spreads every input bit over every output
/// bit (Steele, Lea & Flood 2014; the `SplittableRandom` mixer of Java).
fn splitmix64_mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A seed for sub-stream `stream` of a flight seeded with `seed`: `mix(mix(seed + γ) ⊕ stream)`
/// with the splitmix64 mixer and golden-ratio increment γ.
///
/// Why hash twice: a single `mix(seed + stream·γ)` (the k-th splitmix64 output) makes
/// `(seed, stream + 1)` and `(seed + γ, stream)` collide, a structured overlap that campaigns,
/// whose seeds are themselves derived, could hit. Mixing the seed first and then the stream
/// leaves no such pattern. Deterministic and platform-independent; reuse it wherever one seed
/// must fan out into independent streams (wind terms by index, campaign runs by number, ...).
pub fn derive_seed(seed: u64, stream: u64) -> u64 {
    const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;
    splitmix64_mix(splitmix64_mix(seed.wrapping_add(GAMMA)) ^ stream)
}

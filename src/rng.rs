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

/// A well-mixed sub-seed for stream `stream` of `seed` (splitmix64 of both): used for campaign
/// flights (stream = flight index) and for per-term wind generators, so streams never overlap by
/// accident and any one of them can be regenerated alone.
pub fn derive_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

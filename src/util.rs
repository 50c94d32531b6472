//! Small shared helpers: seeded random numbers and stable hashing.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The one random number generator of catcher: seeded, portable, identical on every
/// platform and thread count.
pub type Rng = ChaCha8Rng;

/// A generator from a seed and a stream number, so that parallel workers each get their
/// own reproducible stream (`stream` is e.g. a case or seed index).
pub fn rng(seed: u64, stream: u64) -> Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// 64-bit FNV-1a hash of bytes: stable across runs, platforms and Rust versions
/// (unlike `std`'s `DefaultHasher`), used for cache keys.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng as _;

    #[test]
    fn fnv_known_values() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
    }

    #[test]
    fn streams_differ_and_repeat() {
        let a: f64 = rng(1, 0).random();
        let b: f64 = rng(1, 1).random();
        let a2: f64 = rng(1, 0).random();
        assert_ne!(a, b);
        assert_eq!(a, a2);
    }
}

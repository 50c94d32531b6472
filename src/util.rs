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

/// Complementary error function, about 1e-14 relative accuracy everywhere (Taylor series of
/// erf for |x| < 2, Laplace's continued fraction beyond), smooth, so finite differences of it
/// are meaningful. Shared by EGO's expected improvement and the normal distributions of
/// `uncertainty`.
pub fn erfc(x: f64) -> f64 {
    // Taylor series of erf for |x| < 2, Laplace continued fraction beyond: about 1e-14
    // relative accuracy everywhere (smooth, so finite differences of it are meaningful).
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 2.0 {
        let x2 = x * x;
        let mut term = x;
        let mut sum = x;
        let mut n = 0.0;
        while term.abs() > 1e-17 * sum.abs() {
            n += 1.0;
            term *= -x2 / n;
            sum += term / (2.0 * n + 1.0);
        }
        1.0 - sum * std::f64::consts::FRAC_2_SQRT_PI
    } else {
        // erfc(x) = exp(-x^2) / sqrt(pi) / (x + (1/2) / (x + 1 / (x + (3/2) / (x + ...)))).
        let mut f = x;
        for k in (1..=60).rev() {
            f = x + (k as f64 / 2.0) / f;
        }
        (-x * x).exp() / (std::f64::consts::PI.sqrt() * f)
    }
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

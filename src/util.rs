//! Small shared helpers: seeded random numbers, normal deviates, stable hashing, the
//! complementary error function and relative paths.

use rand::{Rng as _, SeedableRng};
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

/// A standard normal deviate by the Box-Muller transform (Box & Muller 1958), cosine branch
/// only (G. E. P. Box, M. E. Muller (1958), A note on the generation of random normal
/// deviates, Ann. Math. Stat. 29, 610-611): `sqrt(-2 ln u1) cos(2 pi u2)` with `u1 = max(U1, 1e-300)`, `u2 = U2` the next two
/// uniforms of `rng`. Used by EGO's and ParEGO's infill candidates and the stochastic RBF
/// method.
///
/// Not `rand_distr`'s `StandardNormal` (a ziggurat) on purpose: it draws a different number
/// of uniforms and maps them differently, so switching would move every seeded result of
/// catcher (optimiser runs, benchmark tables, the committed reports). The sine branch is not
/// cached either, for the same reason: each call takes exactly two uniforms, as the copies
/// this function replaces did.
pub fn normal(rng: &mut Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    box_muller(u1, u2)
}

/// As [`normal`] but with `u1 = 1 - U1` (in `(0, 1]`, so no floor is needed): the form
/// CMA-ES has always drawn. A different sequence from [`normal`] for the same stream, kept
/// so that CMA-ES runs, the calibrations and the robust designs built on it do not move.
pub fn normal_complement(rng: &mut Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random();
    box_muller(u1, u2)
}

/// `sqrt(-2 ln u1) cos(2 pi u2)` for `u1` in `(0, 1]`, `u2` in `[0, 1)`.
fn box_muller(u1: f64, u2: f64) -> f64 {
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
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

/// The path of `target` seen from the folder `from`, both absolute (or both relative to the
/// same folder): `..` for each of `from`'s components below their common prefix, then the rest
/// of `target`.
pub fn relative_to(target: &std::path::Path, from: &std::path::Path) -> std::path::PathBuf {
    let tc: Vec<_> = target.components().collect();
    let fc: Vec<_> = from.components().collect();
    let common = tc.iter().zip(&fc).take_while(|(a, b)| a == b).count();
    let mut out = std::path::PathBuf::new();
    for _ in common..fc.len() {
        out.push("..");
    }
    for c in &tc[common..] {
        out.push(c);
    }
    out
}

/// `path` with `x/..` pairs and `.` removed, without touching the file system
/// (`studies/../objectives/a.toml` -> `objectives/a.toml`); a leading `..` stays.
pub fn lexical_clean(path: &std::path::Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir) => {}
                _ => out.push(c),
            },
            _ => out.push(c),
        }
    }
    if out.is_empty() {
        return std::path::PathBuf::from(".");
    }
    out.iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lexical_clean_drops_dot_dot_pairs_only() {
        use std::path::Path;
        for (a, b) in [
            ("studies/../objectives/a.toml", "objectives/a.toml"),
            ("objectives/../studies/x.toml", "studies/x.toml"),
            ("./a/./b/../c", "a/c"),
            ("../a/b", "../a/b"),
            ("a/../../b", "../b"),
            ("/a/../../b", "/b"),
            ("a/..", "."),
        ] {
            assert_eq!(lexical_clean(Path::new(a)), Path::new(b), "{a}");
        }
    }

    #[test]
    fn fnv_known_values() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
    }

    #[test]
    fn normal_deviates_are_the_box_muller_cosines_of_the_stream() {
        // Each deviate takes exactly two uniforms of the stream, in order.
        let (mut a, mut b, mut u) = (rng(3, 9), rng(3, 9), rng(3, 9));
        for _ in 0..100 {
            let (u1, u2): (f64, f64) = (u.random(), u.random());
            let r = (-2.0 * u1.max(1e-300).ln()).sqrt();
            let c = (std::f64::consts::TAU * u2).cos();
            assert_eq!(normal(&mut a), r * c);
            let r1 = (-2.0 * (1.0 - u1).ln()).sqrt();
            assert_eq!(normal_complement(&mut b), r1 * c);
        }
        // Moments of a standard normal (4 standard errors).
        let n = 200_000;
        let mut r = rng(11, 0);
        let xs: Vec<f64> = (0..n).map(|_| normal(&mut r)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 4.0 / (n as f64).sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 4.0 * (2.0 / n as f64).sqrt(), "variance {var}");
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

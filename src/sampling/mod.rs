//! Point sets in the unit cube, below every module that samples a design space: the random
//! Latin hypercube ([`latin_hypercube`], for the optimisers' initial designs, the surrogates'
//! multi-start designs, parameter studies and sampled objectives) and the Sobol sequence
//! ([`sobol`]).
//!
//! Points are in `[0, 1]^d`; map them to a problem's bounds with [`to_bounds`] and back with
//! [`to_unit`].

pub mod sobol;

use rand::seq::SliceRandom;
use rand::Rng as _;

use crate::util::Rng;

/// `n` points of a random Latin hypercube in `[0, 1]^d`: each variable's range is cut into
/// `n` equal strata and each stratum holds exactly one point, at a random place in it
/// (McKay, Beckman and Conover 1979).
pub fn latin_hypercube(n: usize, d: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
    let mut pts = vec![vec![0.0; d]; n];
    let mut perm: Vec<usize> = (0..n).collect();
    for j in 0..d {
        perm.shuffle(rng);
        for (i, p) in pts.iter_mut().enumerate() {
            p[j] = (perm[i] as f64 + rng.random::<f64>()) / n as f64;
        }
    }
    pts
}

/// Map a point of the unit cube to the box `bounds`.
pub fn to_bounds(u: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    u.iter().zip(bounds).map(|(u, (lo, hi))| lo + u * (hi - lo)).collect()
}

/// Map a point of the box `bounds` to the unit cube.
pub fn to_unit(x: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    x.iter().zip(bounds).map(|(x, (lo, hi))| (x - lo) / (hi - lo)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_point_per_stratum() {
        let mut rng = crate::util::rng(7, 0);
        let n = 10;
        let pts = latin_hypercube(n, 3, &mut rng);
        for j in 0..3 {
            let mut strata: Vec<usize> = pts.iter().map(|p| (p[j] * n as f64) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
    }

    #[test]
    fn seeded_reproducible() {
        let a = latin_hypercube(5, 2, &mut crate::util::rng(3, 0));
        let b = latin_hypercube(5, 2, &mut crate::util::rng(3, 0));
        assert_eq!(a, b);
    }
}

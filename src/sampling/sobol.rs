//! The Sobol low-discrepancy sequence in base 2, with the direction numbers of Joe and Kuo.
//!
//! Dimension 1 is the van der Corput sequence; dimensions 2 to [`SOBOL_MAX_DIM`] use the
//! primitive polynomials and initial direction numbers `m_i` of the file
//! `new-joe-kuo-6.21201` (the first rows of that table, typed in below). Points are
//! generated in Gray-code order (Antonov and Saleev), so point `n` differs from point `n-1`
//! by one XOR per dimension; point 0 is the origin. The values agree with Joe and Kuo's own
//! `sobol.cc` and with scipy's unscrambled `qmc.Sobol`.
//!
//! # References
//! * I. M. Sobol', On the distribution of points in a cube and the approximate evaluation
//!   of integrals, USSR Comput. Math. Math. Phys. 7 (1967) 86-112.
//! * S. Joe and F. Y. Kuo, Remark on Algorithm 659: Implementing Sobol's quasirandom
//!   sequence generator, ACM Trans. Math. Softw. 29 (2003) 49-57.
//! * S. Joe and F. Y. Kuo, Constructing Sobol sequences with better two-dimensional
//!   projections, SIAM J. Sci. Comput. 30 (2008) 2635-2654; direction numbers
//!   `new-joe-kuo-6.21201` from <https://web.maths.unsw.edu.au/~fkuo/sobol/>.

/// Highest dimension supported (van der Corput + the first 15 rows of Joe and Kuo's table).
pub const SOBOL_MAX_DIM: usize = 16;

/// Joe and Kuo's rows for dimensions 2..=16: (degree s, polynomial coefficients a, m_1..m_s).
const JOE_KUO: [(u32, u32, &[u32]); SOBOL_MAX_DIM - 1] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
    (5, 11, &[1, 1, 5, 1, 1]),
    (5, 13, &[1, 1, 1, 3, 11]),
    (5, 14, &[1, 3, 5, 5, 31]),
    (6, 1, &[1, 3, 3, 9, 7, 49]),
    (6, 13, &[1, 1, 1, 15, 21, 21]),
    (6, 16, &[1, 3, 1, 13, 27, 49]),
];

/// Bits per coordinate: points are multiples of 2^-32.
const BITS: usize = 32;

/// A Sobol sequence generator in `dim` dimensions.
#[derive(Debug, Clone)]
pub struct Sobol {
    /// Direction numbers V_1..V_32 per dimension, left-aligned in a u32.
    directions: Vec<[u32; BITS]>,
    /// The current point, as integers.
    x: Vec<u32>,
    /// Index of the next point.
    next: u64,
}

impl Sobol {
    /// A generator for `dim` dimensions (1 to [`SOBOL_MAX_DIM`]).
    pub fn new(dim: usize) -> Result<Sobol, String> {
        if dim == 0 || dim > SOBOL_MAX_DIM {
            return Err(format!(
                "Sobol sequence in {dim} dimensions: supported are 1 to {SOBOL_MAX_DIM}"
            ));
        }
        let mut directions = Vec::with_capacity(dim);
        let mut v = [0u32; BITS];
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = 1u32 << (BITS - 1 - i);
        }
        directions.push(v);
        for &(s, a, m) in JOE_KUO.iter().take(dim - 1) {
            let s = s as usize;
            let mut v = [0u32; BITS];
            for i in 0..s.min(BITS) {
                v[i] = m[i] << (BITS - 1 - i);
            }
            for i in s..BITS {
                // V_i = V_{i-s} ^ (V_{i-s} >> s) ^ sum_k a_k V_{i-k}.
                let mut x = v[i - s] ^ (v[i - s] >> s);
                for k in 1..s {
                    if (a >> (s - 1 - k)) & 1 == 1 {
                        x ^= v[i - k];
                    }
                }
                v[i] = x;
            }
            directions.push(v);
        }
        Ok(Sobol { directions, x: vec![0; dim], next: 0 })
    }

    /// The next point of the sequence, in `[0, 1)^dim`.
    pub fn next_point(&mut self) -> Vec<f64> {
        if self.next > 0 {
            // Gray code: flip the direction of the lowest zero bit of n - 1.
            let c = (!(self.next - 1)).trailing_zeros() as usize;
            let c = c.min(BITS - 1);
            for (x, v) in self.x.iter_mut().zip(&self.directions) {
                *x ^= v[c];
            }
        }
        self.next += 1;
        self.x.iter().map(|&x| f64::from(x) / 4_294_967_296.0).collect()
    }
}

/// The first `n` points (from the origin) of the `dim`-dimensional Sobol sequence.
pub fn sobol_points(n: usize, dim: usize) -> Result<Vec<Vec<f64>>, String> {
    let mut s = Sobol::new(dim)?;
    Ok((0..n).map(|_| s.next_point()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_points_match_joe_kuo() {
        // Joe and Kuo's sobol.cc (and scipy's unscrambled Sobol) for D = 3.
        let expect = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.5],
            [0.75, 0.25, 0.25],
            [0.25, 0.75, 0.75],
            [0.375, 0.375, 0.625],
            [0.875, 0.875, 0.125],
            [0.625, 0.125, 0.875],
            [0.125, 0.625, 0.375],
        ];
        let p = sobol_points(8, 3).unwrap();
        for (got, want) in p.iter().zip(expect) {
            assert_eq!(got.as_slice(), want.as_slice());
        }
    }

    #[test]
    fn each_dimension_is_a_net() {
        // The first 2^k points put exactly one point in each interval of length 2^-k,
        // in every dimension (each one-dimensional projection is a (0, k, 1)-net).
        let k = 6;
        let p = sobol_points(1 << k, SOBOL_MAX_DIM).unwrap();
        for j in 0..SOBOL_MAX_DIM {
            let mut cells: Vec<usize> = p.iter().map(|x| (x[j] * 64.0) as usize).collect();
            cells.sort();
            assert_eq!(cells, (0..64).collect::<Vec<_>>(), "dimension {}", j + 1);
        }
    }

    #[test]
    fn dimension_limits() {
        assert!(Sobol::new(0).is_err());
        assert!(Sobol::new(SOBOL_MAX_DIM + 1).is_err());
        assert!(Sobol::new(SOBOL_MAX_DIM).is_ok());
    }
}

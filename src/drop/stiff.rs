//! The stiff part of the drop's equations, linearised for the IMEX integrator
//! ([`super::integrator::Method::Ark4`]).
//!
//! The fast modes of the model are those of the light races (paper Fig. 2-3): the support
//! dampers on the outer races (`-C_s / M_o`, near -1.4e5 1/s), the inner race on the face
//! contact (`sqrt(K_c / M_i)`, near 1.6e5 rad/s), the inner races on the bearing springs
//! and the Hertz contact (near 8e4 rad/s) and, in whirl, the regularised sliding friction
//! (`mu_d F_n / v_s` on the inner race's tangential velocity and spin). The rotor is two
//! orders of magnitude heavier: its own modes stay below 5e4 rad/s. So the stiff part is the
//! Jacobian of the race accelerations with respect to the race states with the rotor
//! frozen (`Model::race_jacobian`): three small blocks, one per CB laterally (inner and
//! outer race x, y and the inner race spin) and the bottom CB axially.
//!
//! Each block is second-order: positions `p` (P of them) whose derivatives are the first P
//! velocities `v` (V >= P), and `v' = A p + B v`. The solve of `(I - g J) (dp, dv) = (rp, rv)`
//! eliminates the positions: `(I - g B - g^2 A P) dv = rv + g A rp`, `dp = rp + g P dv`, a
//! V x V system factorised once per step (LU with partial pivoting).

/// One second-order block of the stiff Jacobian: `p' = v[..P]`, `v' = A p + B v`.
#[derive(Debug, Clone, Copy)]
pub struct LinearBlock<const P: usize, const V: usize> {
    /// State indices of the positions.
    pub pos: [usize; P],
    /// State indices of the velocities (the first P are the positions' derivatives).
    pub vel: [usize; V],
    /// d(v')/dp.
    pub a: [[f64; P]; V],
    /// d(v')/dv.
    pub b: [[f64; V]; V],
    g: f64,
    lu: [[f64; V]; V],
    piv: [usize; V],
}

// The LU and the solves index rows and columns as the textbook algorithm does.
#[allow(clippy::needless_range_loop)]
impl<const P: usize, const V: usize> LinearBlock<P, V> {
    /// A block on the given states with zero entries.
    pub fn new(pos: [usize; P], vel: [usize; V]) -> Self {
        LinearBlock {
            pos,
            vel,
            a: [[0.0; P]; V],
            b: [[0.0; V]; V],
            g: 0.0,
            lu: [[0.0; V]; V],
            piv: [0; V],
        }
    }

    /// Zero the entries (before a new linearisation).
    pub fn clear(&mut self) {
        self.a = [[0.0; P]; V];
        self.b = [[0.0; V]; V];
    }

    /// Factorise `I - g B - g^2 A P`.
    pub fn factor(&mut self, g: f64) {
        self.g = g;
        let m = &mut self.lu;
        for i in 0..V {
            for j in 0..V {
                let ap = if j < P { self.a[i][j] } else { 0.0 };
                m[i][j] = if i == j { 1.0 } else { 0.0 } - g * self.b[i][j] - g * g * ap;
            }
        }
        for k in 0..V {
            let mut p = k;
            for i in k + 1..V {
                if m[i][k].abs() > m[p][k].abs() {
                    p = i;
                }
            }
            self.piv[k] = p;
            if p != k {
                m.swap(p, k);
            }
            let d = m[k][k];
            for i in k + 1..V {
                let l = m[i][k] / d;
                m[i][k] = l;
                for j in k + 1..V {
                    m[i][j] -= l * m[k][j];
                }
            }
        }
    }

    /// Solve `(I - g J) x = r` for this block's components of `r`, in place.
    pub fn solve(&self, r: &mut [f64]) {
        let g = self.g;
        let mut rp = [0.0; P];
        for (k, &i) in self.pos.iter().enumerate() {
            rp[k] = r[i];
        }
        let mut x = [0.0; V];
        for (k, &i) in self.vel.iter().enumerate() {
            let mut acc = r[i];
            for j in 0..P {
                acc += g * self.a[k][j] * rp[j];
            }
            x[k] = acc;
        }
        let m = &self.lu;
        for k in 0..V {
            x.swap(k, self.piv[k]);
            for i in k + 1..V {
                x[i] -= m[i][k] * x[k];
            }
        }
        for k in (0..V).rev() {
            let mut acc = x[k];
            for j in k + 1..V {
                acc -= m[k][j] * x[j];
            }
            x[k] = acc / m[k][k];
        }
        for (k, &i) in self.vel.iter().enumerate() {
            r[i] = x[k];
        }
        for (k, &i) in self.pos.iter().enumerate() {
            r[i] = rp[k] + g * x[k];
        }
    }
}

/// The race blocks of the stiff Jacobian: top and bottom CB laterally (inner race x, y,
/// outer race x, y; velocities of those and the inner race spin), bottom CB axially (inner
/// and outer race z).
#[derive(Debug, Clone, Copy)]
pub struct RaceJacobian {
    /// Top CB, lateral, with the inner race spin.
    pub top: LinearBlock<4, 5>,
    /// Bottom CB, lateral, with the inner race spin.
    pub bottom: LinearBlock<4, 5>,
    /// Bottom CB, axial.
    pub axial: LinearBlock<2, 2>,
}

impl Default for RaceJacobian {
    fn default() -> Self {
        use super::state::*;
        RaceJacobian {
            top: LinearBlock::new([XI1, YI1, XO1, YO1], [v(XI1), v(YI1), v(XO1), v(YO1), v(SI1)]),
            bottom: LinearBlock::new(
                [XI2, YI2, XO2, YO2],
                [v(XI2), v(YI2), v(XO2), v(YO2), v(SI2)],
            ),
            axial: LinearBlock::new([ZI2, ZO2], [v(ZI2), v(ZO2)]),
        }
    }
}

impl RaceJacobian {
    /// Factorise `I - g J` of every block.
    pub fn factor(&mut self, g: f64) {
        self.top.factor(g);
        self.bottom.factor(g);
        self.axial.factor(g);
    }

    /// Solve `(I - g J) x = r` in place (components outside the blocks: `x = r`).
    pub fn solve(&self, r: &mut [f64]) {
        self.top.solve(r);
        self.bottom.solve(r);
        self.axial.solve(r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block solve against a dense solve of the full (I - g J) on a random-ish block.
    #[test]
    fn block_solve_matches_the_full_system() {
        let mut blk = LinearBlock::<2, 3>::new([0, 2], [1, 3, 4]);
        blk.a = [[-3.0, 0.5], [0.2, -7.0], [1.0, -0.3]];
        blk.b = [[-0.4, 0.1, 0.0], [0.3, -2.0, 0.2], [0.05, -0.1, -5.0]];
        let g = 0.37;
        blk.factor(g);
        // Full J on 5 states: rows of positions 0, 2 are velocities 1, 3.
        let mut j = [[0.0; 5]; 5];
        j[0][1] = 1.0;
        j[2][3] = 1.0;
        for (k, &row) in blk.vel.iter().enumerate() {
            for (c, &col) in blk.pos.iter().enumerate() {
                j[row][col] = blk.a[k][c];
            }
            for (c, &col) in blk.vel.iter().enumerate() {
                j[row][col] = blk.b[k][c];
            }
        }
        let r = [0.3, -1.2, 2.0, 0.7, -0.5];
        let mut x = r;
        blk.solve(&mut x);
        for i in 0..5 {
            let mut lhs = x[i];
            for c in 0..5 {
                lhs -= g * j[i][c] * x[c];
            }
            assert!((lhs - r[i]).abs() < 1e-13, "row {i}: {lhs} vs {}", r[i]);
        }
    }
}

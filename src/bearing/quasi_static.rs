//! The quasi-static model of one angular-contact row with ball centrifugal force
//! (paper section 3, Eqs. 19-25; Jones' formulation as de Mul, Vree & Maas, ASME J. Tribol.
//! 111, 1989, paper ref. \[15\]).
//!
//! # Geometry and sign conventions
//! The outer race is fixed. The inner race is a rigid body with the 5 displacements
//! `X = {x, y, z, theta_x, theta_y}` of its reference point (the bearing centre, in the ball
//! pitch plane), in the frame of the reference machine: a point at axial position `z_p` moves
//! radially by `x + z_p theta_y, y - z_p theta_x`. Ball `j` sits at azimuth
//! `phi_j = 2 pi j / Z` in its own r-z plane. Every position in that plane is measured from the
//! (fixed) outer groove curvature centre `O`. Unloaded, the inner groove curvature centre is
//! at `I_0 = A (cos alpha_0, sin alpha_0)` from `O`, with `A = r_i + r_o - D = B D`. In this
//! orientation the row carries an axial load that pushes the inner race towards **+z**; a
//! positive `F_z` is a compressive preload. (The mirrored row of a back-to-back pair is the
//! same model seen with z reversed.)
//!
//! The inner groove centre of ball j moves by `{u_r, u_z} = T_j X` (Eq. 19, its first two rows):
//! `T_j = [[cos phi, sin phi, 0, -z_p sin phi, z_p cos phi], [0, 0, 1, r_p sin phi, -r_p cos phi]]`
//! with `(r_p, z_p)` the position of the inner groove centre. The reference point of the
//! race cross-section is that groove centre, so the contact force, normal to the groove,
//! passes through it: the cross-section moment of Eq. 19 is zero and the third row of `T`
//! drops out.
//!
//! # Ball equilibrium (Eq. 21)
//! With the ball centre `B`, the approaches are `delta_i = |I - B| - (r_i - D/2)` and
//! `delta_o = |B - O| - (r_o - D/2)`, the contact normals `n_i = (I - B)/|I - B|`,
//! `n_o = (B - O)/|B - O|` (contact angles `alpha = atan2(n_z, n_r)`), the loads
//! `Q = K delta^1.5` ([`super::hertz`], constants at the free contact angle). The forces on the
//! ball are `Q_i n_i` from the inner race, `-Q_o n_o` from the outer race and the
//! centrifugal force `F_c` outwards, so equilibrium is exactly Eq. 21:
//! `Q_i cos a_i - Q_o cos a_o + F_c = 0`, `Q_i sin a_i - Q_o sin a_o = 0`.
//! Ball gyroscopic moments and friction are neglected. The centrifugal force is
//! `F_c = m omega_c^2 d_m/2` with the cage speed `omega_c = omega_i (1 - gamma)/2`,
//! `gamma = D cos(alpha_0)/d_m` (inner race rotating, outer fixed): the orbit radius is the
//! pitch radius `d_m/2` (the ball centre moves off it by a few micrometres, a 1e-4 effect
//! that would only couple `F_c` to the ball position).
//!
//! # Inner race equilibrium (Eq. 20) and stiffness (Eq. 24)
//! The load applied to the inner race that holds it at `X` is
//! `F(X) = sum_j T_j^T Q_i n_i` (Eq. 20 with the paper's `{Q}` = minus this contact force).
//! Each ball is solved by Newton-Raphson (Eq. 23) with its analytic 2x2 Jacobian, so that
//! `F(X)` is the load-deflection relation with all balls in equilibrium. Its derivative, the
//! 5x5 stiffness matrix of Eq. 24, is assembled analytically with the ball degrees of freedom
//! statically condensed: with `G = dQn/d(relative position)` of each contact,
//! `k_ball = G_i - G_i (G_i + G_o)^-1 G_i`, `K = sum_j T_j^T k_ball T_j`. The stiffness here is
//! `dF/dX` (positive definite), the negative of the paper's sign convention for `{Q}`.
//!
//! Two solves are offered: **displacement control** ([`RowModel::evaluate`]: `X` given,
//! `F` and `K` returned) and **load control** ([`RowModel::solve`]: `F` given, Newton on
//! `X` with `K` and a backtracking line search). [`RowModel::solve_axial`] is the load-
//! controlled solve for pure axial load, where all balls are alike (exact symmetry): one ball
//! and one unknown `z`.
//!
//! # References
//! * Harris & Kotzalas, *Rolling Bearing Analysis*, 5th ed., ch. 7-8 (closed form for axial
//!   load, used as a check).
//! * Jones, ASME J. Basic Eng. 82 (1960) 309-320.
//! * de Mul, Vree & Maas, ASME J. Tribol. 111 (1989) 142-148.

use super::hertz::{series_stiffness, HertzContact, Race};
use super::{BallBearing, BearingError};
use nalgebra::{Matrix2, Matrix5, Vector2, Vector5};
use std::f64::consts::PI;

const BALL_MAX_ITER: usize = 60;
const RACE_MAX_ITER: usize = 100;

/// The converged state of one ball.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallState {
    /// Ball centre in its r-z plane, measured from the outer groove curvature centre, m.
    pub centre_m: [f64; 2],
    /// Inner contact angle alpha_i, rad (direction from ball centre to inner groove centre).
    pub contact_angle_inner_rad: f64,
    /// Outer contact angle alpha_o, rad (direction from outer groove centre to ball centre).
    pub contact_angle_outer_rad: f64,
    /// Inner contact load Q_i, N.
    pub load_inner_n: f64,
    /// Outer contact load Q_o, N.
    pub load_outer_n: f64,
    /// Whether the ball touches both races (false: it is loose, or held by F_c alone).
    pub loaded: bool,
}

/// A ball's contacts: a [`BallState`] with the directions of the contact normals (any
/// positive length) in place of the angles. The angles cost two `atan2` and are only wanted
/// of a converged solve, so the Newton iterations carry these and [`Self::state`] makes the
/// angles at the end.
#[derive(Debug, Clone, Copy, Default)]
struct BallContacts {
    centre: Vector2<f64>,
    normal_inner: Vector2<f64>,
    normal_outer: Vector2<f64>,
    load_inner_n: f64,
    load_outer_n: f64,
    loaded: bool,
}

impl From<&BallState> for BallContacts {
    /// The warm start of a ball (its centre and whether it is loaded: all the ball solve
    /// reads of it).
    fn from(b: &BallState) -> Self {
        BallContacts {
            centre: Vector2::new(b.centre_m[0], b.centre_m[1]),
            load_inner_n: b.load_inner_n,
            load_outer_n: b.load_outer_n,
            loaded: b.loaded,
            ..Default::default()
        }
    }
}

impl BallContacts {
    /// The ball's state (contact angles `atan2(n_z, n_r)`).
    fn state(&self) -> BallState {
        let (ni, no) = (self.normal_inner, self.normal_outer);
        BallState {
            centre_m: [self.centre.x, self.centre.y],
            contact_angle_inner_rad: ni.y.atan2(ni.x),
            contact_angle_outer_rad: no.y.atan2(no.x),
            load_inner_n: self.load_inner_n,
            load_outer_n: self.load_outer_n,
            loaded: self.loaded,
        }
    }
}

/// A ball after its equilibrium solve: the state plus what the race assembly needs.
#[derive(Debug, Clone, Copy)]
struct BallEval {
    state: BallContacts,
    /// Force carried by the inner race contact, Q_i n_i (r, z), N.
    force: Vector2<f64>,
    /// Condensed 2x2 stiffness of the ball on the inner race, N/m.
    stiffness: Matrix2<f64>,
}

/// One row of the bearing, with everything precomputed that does not depend on load or speed.
#[derive(Debug, Clone)]
pub struct RowModel {
    /// Balls in the row Z.
    pub ball_count: usize,
    /// Ball/inner race Hertz contact at the free contact angle.
    pub inner: HertzContact,
    /// Ball/outer race Hertz contact at the free contact angle.
    pub outer: HertzContact,
    cos_phi: Vec<f64>,
    sin_phi: Vec<f64>,
    /// r_i - D/2.
    c_i: f64,
    /// r_o - D/2.
    c_o: f64,
    /// Unloaded inner groove centre relative to the outer groove centre.
    i0: Vector2<f64>,
    /// Inner groove centre (r_p, z_p) relative to the bearing reference point.
    r_p: f64,
    z_p: f64,
    alpha0: f64,
    /// m d_m/2 ((1 - gamma)/2)^2: F_c = this times omega_i^2.
    centrifugal_coeff: f64,
    /// Fraction of the total approach taken by the outer contact when loads are equal.
    outer_share: f64,
    pitch_radius: f64,
}

impl RowModel {
    /// Builds the row model of bearing `b` (validates `b`).
    pub fn new(b: &BallBearing) -> Result<Self, BearingError> {
        b.validate()?;
        let alpha0 = b.free_contact_angle_rad;
        let inner = HertzContact::for_race(b, Race::Inner, alpha0)?;
        let outer = HertzContact::for_race(b, Race::Outer, alpha0)?;
        let z = b.ball_count;
        let (sin_phi, cos_phi): (Vec<f64>, Vec<f64>) =
            (0..z).map(|j| (2.0 * PI * j as f64 / z as f64).sin_cos()).unzip();
        let r = 0.5 * b.ball_diameter_m;
        let c_i = b.inner_groove_radius_m - r;
        let c_o = b.outer_groove_radius_m - r;
        let a = c_i + c_o;
        let pitch_radius = 0.5 * b.pitch_diameter_m;
        let (s0, c0) = alpha0.sin_cos();
        // Equal loads: K_i d_i^1.5 = K_o d_o^1.5 => d_o/(d_i + d_o) = 1/(1 + (K_o/K_i)^(2/3)).
        let outer_share = 1.0 / (1.0 + (outer.stiffness / inner.stiffness).powf(2.0 / 3.0));
        let half_cage = 0.5 * (1.0 - b.gamma());
        Ok(Self {
            ball_count: z,
            inner,
            outer,
            cos_phi,
            sin_phi,
            c_i,
            c_o,
            i0: Vector2::new(a * c0, a * s0),
            r_p: pitch_radius + c_i * c0,
            z_p: c_i * s0,
            alpha0,
            centrifugal_coeff: b.ball_mass_kg() * pitch_radius * half_cage * half_cage,
            outer_share,
            pitch_radius,
        })
    }

    /// Ball centrifugal force F_c = m omega_c^2 d_m/2 at inner race speed `speed_rad_s`, N.
    pub fn centrifugal_force(&self, speed_rad_s: f64) -> f64 {
        self.centrifugal_coeff * speed_rad_s * speed_rad_s
    }

    /// Distance between the groove centres when unloaded, A = B D, m.
    pub fn groove_centre_distance(&self) -> f64 {
        self.c_i + self.c_o
    }

    /// Harris' closed form for pure axial load at zero speed (Harris & Kotzalas, ch. 7):
    /// `F_a = Z K_n (B D)^1.5 sin(alpha) (cos(alpha_0)/cos(alpha) - 1)^1.5`, solved for the
    /// mounted contact angle alpha. Returns `(alpha, axial deflection, ball load)`:
    /// `delta_a = B D (cos(alpha_0) tan(alpha) - sin(alpha_0))`, `Q = F_a / (Z sin(alpha))`.
    pub fn harris_axial(&self, axial_load_n: f64) -> Result<(f64, f64, f64), BearingError> {
        if !(axial_load_n.is_finite() && axial_load_n > 0.0) {
            return Err(BearingError::InvalidInput(format!(
                "axial load must be positive and finite, got {axial_load_n} N"
            )));
        }
        let kn = series_stiffness(self.inner.stiffness, self.outer.stiffness);
        let bd = self.groove_centre_distance();
        let c0 = self.alpha0.cos();
        let zf = self.ball_count as f64;
        let g =
            |al: f64| zf * kn * bd.powf(1.5) * al.sin() * (c0 / al.cos() - 1.0).max(0.0).powf(1.5);
        let (mut lo, mut hi) = (self.alpha0, 0.5 * PI - 1e-9);
        if g(hi) < axial_load_n {
            return Err(BearingError::InvalidInput(format!(
                "axial load {axial_load_n} N is beyond what the row can carry"
            )));
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < axial_load_n {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-16 {
                break;
            }
        }
        let al = 0.5 * (lo + hi);
        Ok((al, bd * (c0 * al.tan() - self.alpha0.sin()), axial_load_n / (zf * al.sin())))
    }

    /// Forces on the ball, residual of Eq. 21, and contact Jacobians at ball centre `bc`.
    /// The ball's state comes as a [`BallContacts`]: its contact angles (two `atan2`) are
    /// only needed once the ball has converged. Always inlined: out of line its five
    /// returned vectors and matrices go through memory (+8 % instructions of a node solve).
    #[inline(always)]
    fn ball_residual(
        &self,
        ic: Vector2<f64>,
        bc: Vector2<f64>,
        fc: f64,
    ) -> (Vector2<f64>, Vector2<f64>, Matrix2<f64>, Matrix2<f64>, BallContacts) {
        let di = ic - bc;
        let li = di.norm();
        let ni = di / li;
        let dlt_i = li - self.c_i;
        let lo = bc.norm();
        let no = bc / lo;
        let dlt_o = lo - self.c_o;
        let (qi, gi) = contact(self.inner.stiffness, dlt_i, li, ni);
        let (qo, go) = contact(self.outer.stiffness, dlt_o, lo, no);
        let fi = ni * qi;
        let res = fi - no * qo + Vector2::new(fc, 0.0);
        let st = BallContacts {
            centre: bc,
            normal_inner: ni,
            normal_outer: no,
            load_inner_n: qi,
            load_outer_n: qo,
            loaded: qi > 0.0 && qo > 0.0,
        };
        (res, fi, gi, go, st)
    }

    /// Solves Eq. 21 for one ball whose inner groove centre is at `ic` (relative to the outer
    /// groove centre), by Newton-Raphson (Eq. 23) with backtracking, from `warm` if that
    /// state touches both races, else from the straight-line guess.
    fn solve_ball(
        &self,
        ic: Vector2<f64>,
        fc: f64,
        warm: &BallContacts,
    ) -> Result<BallEval, (f64, usize)> {
        let dist = ic.norm();
        let a = self.groove_centre_distance();
        let no_load = |bc: Vector2<f64>, qo: f64| {
            let ni = (ic - bc) / (ic - bc).norm();
            BallEval {
                state: BallContacts {
                    centre: bc,
                    normal_inner: ni,
                    // Held out by F_c alone: contact angle 0 (atan2(0, 1) = 0).
                    normal_outer: if qo > 0.0 { Vector2::new(1.0, 0.0) } else { bc },
                    load_inner_n: 0.0,
                    load_outer_n: qo,
                    loaded: false,
                },
                force: Vector2::zeros(),
                stiffness: Matrix2::zeros(),
            }
        };
        // Loose balls: no contact with the inner race, so no force on it and no stiffness.
        if fc <= 0.0 {
            if dist <= a {
                return Ok(no_load(ic * (self.c_o / dist.max(1e-300)), 0.0));
            }
        } else {
            let bc = Vector2::new(self.c_o + (fc / self.outer.stiffness).powf(2.0 / 3.0), 0.0);
            if (ic - bc).norm() <= self.c_i {
                return Ok(no_load(bc, fc));
            }
        }
        let straight = || {
            let n = ic / dist;
            n * (self.c_o + self.outer_share * (dist - a).max(0.0))
        };
        let mut bc = if warm.loaded { warm.centre } else { straight() };
        let mut restarted = !warm.loaded;
        let mut last_res = f64::INFINITY;
        for it in 0..BALL_MAX_ITER {
            let (res, fi, gi, go, st) = self.ball_residual(ic, bc, fc);
            let rn = res.norm();
            let scale = st.load_inner_n + st.load_outer_n + fc;
            last_res = rn;
            let amat = gi + go;
            let inv = amat.try_inverse();
            if rn <= 1e-12 * scale && st.loaded {
                if let Some(inv) = inv {
                    return Ok(BallEval { state: st, force: fi, stiffness: gi - gi * inv * gi });
                }
            }
            let Some(inv) = inv.filter(|_| amat.determinant() > 0.0) else {
                if restarted {
                    return Err((rn, it));
                }
                restarted = true;
                bc = straight();
                continue;
            };
            let step = inv * res;
            let merit = rn * rn;
            let mut lam = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                let trial = bc + step * lam;
                let (r2, ..) = self.ball_residual(ic, trial, fc);
                if r2.norm_squared() <= (1.0 - 1e-4 * lam) * merit {
                    bc = trial;
                    accepted = true;
                    break;
                }
                lam *= 0.5;
            }
            if !accepted {
                // Converged to round-off: no step improves the residual.
                if rn <= 1e-8 * scale && st.loaded {
                    return Ok(BallEval { state: st, force: fi, stiffness: gi - gi * inv * gi });
                }
                if restarted {
                    return Err((rn, it));
                }
                restarted = true;
                bc = straight();
            }
        }
        Err((last_res, BALL_MAX_ITER))
    }

    /// The inner groove centre of ball `j` at race displacement `x`, relative to `O` (Eq. 19).
    #[inline]
    fn inner_centre(&self, j: usize, x: &Vector5<f64>) -> Vector2<f64> {
        let (c, s) = (self.cos_phi[j], self.sin_phi[j]);
        let ur = c * x[0] + s * x[1] - self.z_p * s * x[3] + self.z_p * c * x[4];
        let uz = x[2] + self.r_p * s * x[3] - self.r_p * c * x[4];
        self.i0 + Vector2::new(ur, uz)
    }

    /// Displacement control: the load `F(X)` that holds the inner race at displacement `x`
    /// (`{x, y, z, theta_x, theta_y}`, m and rad) at inner race speed `speed_rad_s`, with every
    /// ball in equilibrium (Eq. 21), and the stiffness `dF/dX` (Eq. 24, balls condensed).
    /// `balls` (length Z) holds the warm start and receives the ball states.
    pub fn evaluate(
        &self,
        x: &Vector5<f64>,
        speed_rad_s: f64,
        balls: &mut [BallState],
    ) -> Result<(Vector5<f64>, Matrix5<f64>), BearingError> {
        if balls.len() != self.ball_count {
            return Err(BearingError::InvalidInput(format!(
                "{} ball states given for {} balls",
                balls.len(),
                self.ball_count
            )));
        }
        let mut contacts: Vec<BallContacts> = balls.iter().map(BallContacts::from).collect();
        let out = self.evaluate_contacts(x, speed_rad_s, &mut contacts)?;
        for (b, c) in balls.iter_mut().zip(&contacts) {
            *b = c.state();
        }
        Ok(out)
    }

    /// [`Self::evaluate`] on the balls' contacts (no contact angles: the Newton iterations).
    fn evaluate_contacts(
        &self,
        x: &Vector5<f64>,
        speed_rad_s: f64,
        balls: &mut [BallContacts],
    ) -> Result<(Vector5<f64>, Matrix5<f64>), BearingError> {
        if !(x.iter().all(|v| v.is_finite()) && speed_rad_s.is_finite()) {
            return Err(BearingError::InvalidInput(format!(
                "non-finite displacement {x:?} or speed {speed_rad_s}"
            )));
        }
        let fc = self.centrifugal_force(speed_rad_s);
        let mut f = Vector5::zeros();
        let mut k = Matrix5::zeros();
        for (j, ball) in balls.iter_mut().enumerate() {
            let ic = self.inner_centre(j, x);
            let ev = self.solve_ball(ic, fc, ball).map_err(|(residual_n, iterations)| {
                BearingError::BallNoConvergence { ball: j, speed_rad_s, residual_n, iterations }
            })?;
            *ball = ev.state;
            if !ev.state.loaded {
                continue;
            }
            let (c, s) = (self.cos_phi[j], self.sin_phi[j]);
            let t1 = Vector5::new(c, s, 0.0, -self.z_p * s, self.z_p * c);
            let t2 = Vector5::new(0.0, 0.0, 1.0, self.r_p * s, -self.r_p * c);
            f += t1 * ev.force.x + t2 * ev.force.y;
            let kb = ev.stiffness;
            k += t1 * (t1 * kb[(0, 0)] + t2 * kb[(0, 1)]).transpose()
                + t2 * (t1 * kb[(1, 0)] + t2 * kb[(1, 1)]).transpose();
        }
        Ok((f, k))
    }

    fn scaled_norm(&self, r: &Vector5<f64>) -> f64 {
        let s = 1.0 / self.pitch_radius;
        (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + (r[3] * s).powi(2) + (r[4] * s).powi(2)).sqrt()
    }

    /// Load control: the inner race displacement under the load
    /// `load = {F_x, F_y, F_z, M_x, M_y}` (N, N m; `F_z > 0` pushes the race into the row) at
    /// inner race speed `speed_rad_s`, by Newton-Raphson on Eq. 20 with the analytic
    /// stiffness and a backtracking line search. Starts from `guess` (a neighbouring
    /// solution: warm start) or else from Harris' zero-speed axial solution for `F_z`. Should
    /// that fail, it follows the load from pure axial load to the asked one in adaptive steps
    /// (continuation), each solved by Newton from the previous; an error means no step size
    /// down to 1/1000 of the path worked (typically a load the row cannot carry).
    pub fn solve(
        &self,
        load: [f64; 5],
        speed_rad_s: f64,
        guess: Option<&RowSolution>,
    ) -> Result<RowSolution, BearingError> {
        if !(load.iter().all(|v| v.is_finite()) && speed_rad_s.is_finite()) {
            return Err(BearingError::InvalidInput(format!(
                "non-finite load {load:?} or speed {speed_rad_s}"
            )));
        }
        if load[2] <= 0.0 {
            return Err(BearingError::InvalidInput(format!(
                "an angular-contact row needs an axial load F_z > 0 (preload), got {} N",
                load[2]
            )));
        }
        let harris_start = || -> Result<_, BearingError> {
            let (_, dz, _) = self.harris_axial(load[2])?;
            Ok((
                Vector5::new(0.0, 0.0, dz, 0.0, 0.0),
                vec![BallContacts::default(); self.ball_count],
            ))
        };
        let (x, balls) = match guess {
            Some(g) if g.balls.len() == self.ball_count => {
                (Vector5::from(g.displacement), g.balls.iter().map(BallContacts::from).collect())
            }
            _ => harris_start()?,
        };
        let direct = match self.newton(load, speed_rad_s, x, balls) {
            Err(BearingError::InvalidInput(m)) => return Err(BearingError::InvalidInput(m)),
            other => other,
        };
        let Err(first_error) = direct else { return direct };
        // Continuation: from the pure axial load (all balls alike, an easy solve) to the
        // asked load along load(s) = {s F_x, s F_y, F_z, s M_x, s M_y}, with adaptive steps.
        let axial = [0.0, 0.0, load[2], 0.0, 0.0];
        let (x0, b0) = harris_start()?;
        let mut cur = self.newton(axial, speed_rad_s, x0, b0)?;
        let (mut s, mut ds, mut iterations) = (0.0_f64, 0.25_f64, cur.iterations);
        while s < 1.0 {
            let next = (s + ds).min(1.0);
            let step_load =
                [next * load[0], next * load[1], load[2], next * load[3], next * load[4]];
            let start = (
                Vector5::from(cur.displacement),
                cur.balls.iter().map(BallContacts::from).collect(),
            );
            match self.newton(step_load, speed_rad_s, start.0, start.1) {
                Ok(sol) => {
                    iterations += sol.iterations;
                    cur = sol;
                    s = next;
                    ds *= 2.0;
                }
                Err(_) if ds > 1e-3 => ds *= 0.25,
                Err(_) => return Err(first_error),
            }
        }
        cur.iterations = iterations;
        Ok(cur)
    }

    /// Newton-Raphson on Eq. 20 from `x` with ball warm starts `balls`.
    fn newton(
        &self,
        load: [f64; 5],
        speed_rad_s: f64,
        mut x: Vector5<f64>,
        mut balls: Vec<BallContacts>,
    ) -> Result<RowSolution, BearingError> {
        let target = Vector5::from(load);
        let tol = 1e-11 * self.scaled_norm(&target).max(1.0);
        let fail = |residual: f64, iterations: usize| BearingError::NoConvergence {
            load,
            speed_rad_s,
            residual,
            iterations,
        };
        let (mut f, mut k) = self.evaluate_contacts(&x, speed_rad_s, &mut balls)?;
        let mut trial_balls = balls.clone();
        for it in 0..RACE_MAX_ITER {
            let r = target - f;
            let rn = self.scaled_norm(&r);
            if rn <= tol {
                return Ok(self.solution(speed_rad_s, x, f, k, balls, it));
            }
            let step = match k.lu().solve(&r) {
                Some(s) if s.iter().all(|v| v.is_finite()) => s,
                _ => {
                    let reg = 1e-9 * k.trace().abs().max(1.0) / 5.0;
                    (k + Matrix5::identity() * reg).lu().solve(&r).ok_or_else(|| fail(rn, it))?
                }
            };
            let mut lam = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                let xt = x + step * lam;
                trial_balls.copy_from_slice(&balls);
                if let Ok((ft, kt)) = self.evaluate_contacts(&xt, speed_rad_s, &mut trial_balls) {
                    let rt = self.scaled_norm(&(target - ft));
                    if rt <= (1.0 - 1e-4 * lam) * rn {
                        x = xt;
                        f = ft;
                        k = kt;
                        std::mem::swap(&mut balls, &mut trial_balls);
                        accepted = true;
                        break;
                    }
                }
                lam *= 0.5;
            }
            if !accepted {
                if rn <= 1e3 * tol {
                    return Ok(self.solution(speed_rad_s, x, f, k, balls, it));
                }
                return Err(fail(rn, it));
            }
        }
        Err(fail(self.scaled_norm(&(target - f)), RACE_MAX_ITER))
    }

    fn solution(
        &self,
        speed_rad_s: f64,
        x: Vector5<f64>,
        f: Vector5<f64>,
        k: Matrix5<f64>,
        balls: Vec<BallContacts>,
        iterations: usize,
    ) -> RowSolution {
        let balls: Vec<BallState> = balls.iter().map(BallContacts::state).collect();
        let qi = balls.iter().map(|b| b.load_inner_n).fold(0.0, f64::max);
        let qo = balls.iter().map(|b| b.load_outer_n).fold(0.0, f64::max);
        RowSolution {
            speed_rad_s,
            displacement: x.into(),
            load: f.into(),
            stiffness: k,
            max_ball_load_n: qi.max(qo),
            max_pressure_inner_pa: self.inner.max_pressure(qi),
            max_pressure_outer_pa: self.outer.max_pressure(qo),
            balls,
            iterations,
        }
    }

    /// Load control under pure axial load `axial_load_n` (> 0), where every ball is alike
    /// (exact symmetry for Z >= 3): Newton on the axial displacement z alone, one ball solved.
    /// The stiffness follows from the sums over equally spaced azimuths,
    /// `K_xx = (Z/2) k_rr`, `K_zz = Z k_zz` of the condensed ball stiffness. `guess` warm
    /// starts from a neighbouring solution (e.g. the previous speed).
    pub fn solve_axial(
        &self,
        axial_load_n: f64,
        speed_rad_s: f64,
        guess: Option<&AxialSolution>,
    ) -> Result<AxialSolution, BearingError> {
        if !speed_rad_s.is_finite() || !axial_load_n.is_finite() || axial_load_n <= 0.0 {
            return Err(BearingError::InvalidInput(format!(
                "pure axial solve needs a finite speed and a positive axial load, got \
                 {speed_rad_s} rad/s and {axial_load_n} N"
            )));
        }
        let (mut z, ball) = match guess {
            Some(g) => (g.axial_displacement_m, BallContacts::from(&g.ball)),
            None => (self.harris_axial(axial_load_n)?.1, BallContacts::default()),
        };
        let fc = self.centrifugal_force(speed_rad_s);
        let zf = self.ball_count as f64;
        let eval = |z: f64, warm: &BallContacts| {
            self.solve_ball(self.i0 + Vector2::new(0.0, z), fc, warm).map_err(|(r, i)| {
                BearingError::BallNoConvergence {
                    ball: 0,
                    speed_rad_s,
                    residual_n: r,
                    iterations: i,
                }
            })
        };
        let load = [0.0, 0.0, axial_load_n, 0.0, 0.0];
        let tol = 1e-12 * axial_load_n.max(1.0);
        let mut ev = eval(z, &ball)?;
        for it in 0..RACE_MAX_ITER {
            let r = axial_load_n - zf * ev.force.y;
            if r.abs() <= tol {
                let kb = ev.stiffness;
                return Ok(AxialSolution {
                    speed_rad_s,
                    axial_displacement_m: z,
                    ball: ev.state.state(),
                    row_radial_stiffness_n_per_m: 0.5 * zf * kb[(0, 0)],
                    row_axial_stiffness_n_per_m: zf * kb[(1, 1)],
                    max_pressure_inner_pa: self.inner.max_pressure(ev.state.load_inner_n),
                    max_pressure_outer_pa: self.outer.max_pressure(ev.state.load_outer_n),
                    iterations: it,
                });
            }
            let kzz = zf * ev.stiffness[(1, 1)];
            let step = if kzz > 0.0 { r / kzz } else { self.c_i * 0.01 };
            let mut lam = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                if let Ok(et) = eval(z + lam * step, &ev.state) {
                    if (axial_load_n - zf * et.force.y).abs() <= (1.0 - 1e-4 * lam) * r.abs() {
                        z += lam * step;
                        ev = et;
                        accepted = true;
                        break;
                    }
                }
                lam *= 0.5;
            }
            if !accepted {
                return Err(BearingError::NoConvergence {
                    load,
                    speed_rad_s,
                    residual: r.abs(),
                    iterations: it,
                });
            }
        }
        Err(BearingError::NoConvergence {
            load,
            speed_rad_s,
            residual: (axial_load_n - zf * ev.force.y).abs(),
            iterations: RACE_MAX_ITER,
        })
    }
}

/// Load and Jacobian `G = d(Q n)/d(d)` of one contact with centre distance `l`, normal `n`
/// and approach `delta`: `G = K [1.5 delta^0.5 n n^T + delta^1.5 / l (I - n n^T)]`.
#[inline]
fn contact(kc: f64, delta: f64, l: f64, n: Vector2<f64>) -> (f64, Matrix2<f64>) {
    if delta <= 0.0 {
        return (0.0, Matrix2::zeros());
    }
    let sq = delta.sqrt();
    let q = kc * delta * sq;
    let nn = n * n.transpose();
    let g = nn * (1.5 * kc * sq) + (Matrix2::identity() - nn) * (q / l);
    (q, g)
}

/// A converged load-controlled solve of one row.
#[derive(Debug, Clone)]
pub struct RowSolution {
    /// Inner race speed, rad/s.
    pub speed_rad_s: f64,
    /// Inner race displacement {x, y, z, theta_x, theta_y}, m and rad.
    pub displacement: [f64; 5],
    /// Load {F_x, F_y, F_z, M_x, M_y} in equilibrium with the balls at that displacement.
    pub load: [f64; 5],
    /// Every ball's state, ball j at azimuth 2 pi j / Z.
    pub balls: Vec<BallState>,
    /// 5x5 stiffness dF/dX (Eq. 24, balls re-equilibrated), N/m, N/rad, N m/m, N m/rad.
    pub stiffness: Matrix5<f64>,
    /// Largest contact load on any ball (inner or outer), N.
    pub max_ball_load_n: f64,
    /// Largest Hertz pressure at the inner contacts, Pa.
    pub max_pressure_inner_pa: f64,
    /// Largest Hertz pressure at the outer contacts, Pa.
    pub max_pressure_outer_pa: f64,
    /// Newton iterations taken on the race equilibrium.
    pub iterations: usize,
}

impl RowSolution {
    /// Radial stiffness K(1,1) = dF_x/dx, other displacements held (Eq. 25), N/m.
    pub fn radial_stiffness(&self) -> f64 {
        self.stiffness[(0, 0)]
    }

    /// Axial stiffness K(3,3) = dF_z/dz, other displacements held (Eq. 25), N/m.
    pub fn axial_stiffness(&self) -> f64 {
        self.stiffness[(2, 2)]
    }

    /// `(alpha_i, alpha_o)` of the ball with the largest inner load, rad: under pure axial
    /// load all balls share them (the mounted contact angles).
    pub fn contact_angles(&self) -> (f64, f64) {
        let b = self
            .balls
            .iter()
            .max_by(|a, b| a.load_inner_n.total_cmp(&b.load_inner_n))
            .copied()
            .unwrap_or_default();
        (b.contact_angle_inner_rad, b.contact_angle_outer_rad)
    }
}

/// A converged pure-axial solve of one row ([`RowModel::solve_axial`]).
#[derive(Debug, Clone, Copy)]
pub struct AxialSolution {
    /// Inner race speed, rad/s.
    pub speed_rad_s: f64,
    /// Axial displacement of the inner race, m.
    pub axial_displacement_m: f64,
    /// The state shared by every ball.
    pub ball: BallState,
    /// Radial stiffness of the row K(1,1), N/m.
    pub row_radial_stiffness_n_per_m: f64,
    /// Axial stiffness of the row K(3,3), N/m.
    pub row_axial_stiffness_n_per_m: f64,
    /// Hertz pressure at the inner contacts, Pa.
    pub max_pressure_inner_pa: f64,
    /// Hertz pressure at the outer contacts, Pa.
    pub max_pressure_outer_pa: f64,
    /// Newton iterations taken on z.
    pub iterations: usize,
}

/// Stiffness of a catcher bearing: `rows` identical rows back to back, each carrying the
/// preload, returned as `(radial, axial)` sums of the row stiffnesses, N/m.
///
/// Why sums: the rows sit side by side between the same shaft and housing, so under a radial
/// displacement both deflect alike and their forces add; under an axial displacement of the
/// inner race one row is loaded further and the mirrored one unloaded, and as long as both
/// keep contact (the preload exceeds half the external axial load) their axial stiffnesses
/// also act in parallel. Under pure preload the mirrored row has the same stiffness as the
/// modelled one, so the sum is `rows` times it.
pub fn cb_stiffness(rows: usize, row_radial: f64, row_axial: f64) -> (f64, f64) {
    (rows as f64 * row_radial, rows as f64 * row_axial)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> RowModel {
        RowModel::new(&BallBearing::reference()).unwrap()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn zero_speed_axial_matches_harris_closed_form() {
        let m = model();
        for fa in [88.964, 222.41, 355.86] {
            let (al, da, q) = m.harris_axial(fa).unwrap();
            let s = m.solve([0.0, 0.0, fa, 0.0, 0.0], 0.0, None).unwrap();
            let (ai, ao) = s.contact_angles();
            assert!(rel(ai, al) < 1e-6, "alpha_i {ai} vs Harris {al}");
            assert!(rel(ao, al) < 1e-6, "alpha_o {ao} vs Harris {al}");
            assert!(rel(s.displacement[2], da) < 1e-6, "z {} vs {da}", s.displacement[2]);
            assert!(rel(s.max_ball_load_n, q) < 1e-6, "Q {} vs {q}", s.max_ball_load_n);
            assert!(al > m.alpha0);
        }
    }

    #[test]
    fn symmetric_axial_solve_equals_general_solver() {
        let m = model();
        for w in [0.0, 4188.8] {
            let g = m.solve([0.0, 0.0, 88.964, 0.0, 0.0], w, None).unwrap();
            let s = m.solve_axial(88.964, w, None).unwrap();
            assert!(rel(s.axial_displacement_m, g.displacement[2]) < 1e-9);
            assert!(rel(s.row_radial_stiffness_n_per_m, g.radial_stiffness()) < 1e-8);
            assert!(rel(s.row_axial_stiffness_n_per_m, g.axial_stiffness()) < 1e-8);
            assert!(rel(s.ball.contact_angle_outer_rad, g.contact_angles().1) < 1e-8);
            // The general solve keeps the race centred under pure axial load.
            assert!(g.displacement[0].abs() < 1e-12 && g.displacement[3].abs() < 1e-9);
        }
    }

    fn fd_check(load: [f64; 5], w: f64) {
        let m = model();
        let s = m.solve(load, w, None).unwrap();
        let x0 = Vector5::from(s.displacement);
        let hs = [1e-8, 1e-8, 1e-8, 1e-6, 1e-6];
        for (i, h) in hs.iter().enumerate() {
            let mut xp = x0;
            xp[i] += h;
            let mut xm = x0;
            xm[i] -= h;
            let mut bp = s.balls.clone();
            let mut bm = s.balls.clone();
            let fp = m.evaluate(&xp, w, &mut bp).unwrap().0;
            let fm = m.evaluate(&xm, w, &mut bm).unwrap().0;
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            let an = s.stiffness[(i, i)];
            assert!(rel(fd, an) < 1e-5, "dof {i} at {w} rad/s: analytic {an}, FD {fd}");
            // Off-diagonal consistency of the whole column, relative to the diagonal.
            for r in 0..5 {
                let fdr = (fp[r] - fm[r]) / (2.0 * h);
                let scale = (s.stiffness[(r, r)] * an).sqrt();
                assert!((fdr - s.stiffness[(r, i)]).abs() < 1e-5 * scale, "K({r},{i})");
            }
        }
        // Eq. 24 is symmetric (a potential exists).
        assert!((s.stiffness - s.stiffness.transpose()).norm() < 1e-9 * s.stiffness.norm());
    }

    #[test]
    fn analytic_stiffness_equals_finite_differences_at_rest() {
        fd_check([60.0, 25.0, 88.964, 0.3, -0.2], 0.0);
    }

    #[test]
    fn analytic_stiffness_equals_finite_differences_at_40000_rpm() {
        fd_check([60.0, 25.0, 88.964, 0.3, -0.2], 40_000.0 * PI / 30.0);
    }

    #[test]
    fn speed_raises_inner_and_lowers_outer_contact_angle_and_softens() {
        let m = model();
        let s0 = m.solve_axial(88.964, 0.0, None).unwrap();
        let s1 = m.solve_axial(88.964, 40_000.0 * PI / 30.0, None).unwrap();
        assert!(s1.ball.contact_angle_inner_rad > s0.ball.contact_angle_inner_rad + 1e-3);
        assert!(s1.ball.contact_angle_outer_rad < s0.ball.contact_angle_outer_rad - 1e-3);
        assert!(s1.row_radial_stiffness_n_per_m < s0.row_radial_stiffness_n_per_m);
        assert!(s1.row_axial_stiffness_n_per_m < s0.row_axial_stiffness_n_per_m);
        assert!(s1.ball.load_outer_n > s1.ball.load_inner_n);
    }

    #[test]
    fn radial_load_from_preload_to_a_few_hundred_newtons_converges() {
        let m = model();
        for w in [0.0, 4188.8] {
            for fr in [0.0, 50.0, 150.0, 300.0, 500.0] {
                let s = m.solve([fr, 0.0, 88.964, 0.0, 0.0], w, None).unwrap();
                assert!((s.load[0] - fr).abs() < 1e-6);
                assert!(s.displacement[0] >= 0.0);
                assert!(s.max_ball_load_n > 0.0 && s.max_pressure_inner_pa > 1e8);
            }
        }
    }

    #[test]
    fn cold_starts_converge_over_preload_speed_and_radial_load() {
        let m = model();
        for fa in [5.0, 88.964, 355.86, 1000.0] {
            for rpm in [0.0, 40_000.0, 100_000.0] {
                let w = rpm * PI / 30.0;
                for fr in [0.0, 10.0, 300.0, 2000.0] {
                    let load = [fr, 0.3 * fr, fa, 0.0, 0.0];
                    let s = m.solve(load, w, None).unwrap_or_else(|e| panic!("{e}"));
                    for (a, b) in s.load.iter().zip(load) {
                        assert!((a - b).abs() < 1e-8 * (1.0 + fa + fr), "{load:?}: {:?}", s.load);
                    }
                }
            }
        }
        // A moment the row can carry, with a radial load: solved, equilibrium holds.
        let s = m.solve([100.0, 0.0, 222.41, 0.3, -0.2], 3000.0, None).unwrap();
        assert!((s.load[3] - 0.3).abs() < 1e-9 && (s.load[4] + 0.2).abs() < 1e-9);
        let s = m.solve([0.0, 0.0, 222.41, 0.3, 0.0], 3000.0, None).unwrap();
        assert!(s.displacement[3] > 0.0 && s.displacement[4].abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_an_error() {
        let m = model();
        assert!(m.solve([0.0, 0.0, -5.0, 0.0, 0.0], 0.0, None).is_err());
        assert!(m.solve([f64::NAN, 0.0, 5.0, 0.0, 0.0], 0.0, None).is_err());
        assert!(m.solve_axial(88.0, f64::INFINITY, None).is_err());
        let g = m.solve_axial(88.0, 0.0, None).unwrap();
        assert!(m.solve_axial(-1.0, 0.0, Some(&g)).is_err());
        let mut b = BallBearing::reference();
        b.inner_groove_radius_m = 1e-3;
        assert!(RowModel::new(&b).is_err());
    }
}

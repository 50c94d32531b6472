//! Ball loads and Hertz contact stress of a catcher bearing under one load case, and a lazily
//! filled table of a row's worst ball load and contact stress for the drop simulator.
//!
//! # One load case on a CB
//! A CB is `rows` identical rows mounted back to back (DB). The drop model treats the rows as
//! parallel springs ([`super::quasi_static::cb_stiffness`]), and [`split_rows`] shares a load
//! the same way:
//! * the radial load `F_r` between inner and outer race is shared equally, `F_r / rows` each;
//! * every row carries the preload `P`; an external axial load `F_a` (the face force of the
//!   bottom CB) changes each row's axial load by `F_a / rows` (equal axial stiffnesses in
//!   parallel): the rows it pushes further into contact (`ceil(rows/2)` of them) carry
//!   `P + F_a/rows`, the mirrored ones `P - F_a/rows`. Once the mirrored rows unload
//!   (`F_a > rows P`), the loaded rows carry the whole `F_a` between them. A single row
//!   carries `P + F_a`.
//!
//! Every row's ball loads and contact angles come from the quasi-static model
//! ([`super::quasi_static::RowModel::solve`], Eqs. 19-25), at the inner race speed. The
//! contact stress of each ball is the maximum Hertz pressure `p_max = 3 Q / (2 pi a b)` of its
//! inner and outer contacts, with the exact-elliptic-integral constants
//! ([`super::hertz::HertzContact::for_race`]) at that ball's own contact angles (the load
//! model itself uses the constants at the free contact angle: the difference in `p_max` is
//! well below 1 %). A mirrored row whose axial load would fall below
//! [`MIN_ROW_AXIAL_SHARE`] of the preload is solved at that floor (the quasi-static model
//! needs an axial load; such a row carries little and never sets the maximum).
//!
//! # The table ([`StressTable`])
//! The drop needs a row's worst contact load and stresses at every output sample (25 000 per
//! simulated second): far too many full solves. [`StressTable`] solves the row at grid nodes
//! when first needed (warm-started from a solved neighbour) and interpolates trilinearly:
//! * radial load on `F_r = P sinh(i h_r)` (fine near zero, where the preload dominates,
//!   coarse at large loads, where the ball loads grow linearly);
//! * axial load on `F_a = P 2^(k/6)` (every node a 12 % step; `k = 0` is the preload itself,
//!   so a row under the preload alone never interpolates along this axis);
//! * speed on equal steps of `omega^2` (the centrifugal force goes as `omega^2`).
//!
//! The ball loads are interpolated as they are, the pressures as `p^3` (proportional to the
//! load for a fixed contact), which makes the interpolation exact where the load is linear.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use serde::Serialize;

use super::hertz::{HertzContact, Race};
use super::quasi_static::{RowModel, RowSolution};
use super::{BallBearing, BearingError};

/// A mirrored row's axial load is never taken below this share of the preload.
pub const MIN_ROW_AXIAL_SHARE: f64 = 1.0 / 16.0;

/// One ball of a row under a load case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallStress {
    /// Azimuth of the ball from the radial load's direction, degrees.
    pub azimuth_deg: f64,
    /// Inner contact load Q_i, N.
    pub inner_load_n: f64,
    /// Outer contact load Q_o, N.
    pub outer_load_n: f64,
    /// Inner contact angle, degrees.
    pub inner_contact_angle_deg: f64,
    /// Outer contact angle, degrees.
    pub outer_contact_angle_deg: f64,
    /// Maximum Hertz pressure at the inner contact, Pa.
    pub inner_max_stress_pa: f64,
    /// Maximum Hertz pressure at the outer contact, Pa.
    pub outer_max_stress_pa: f64,
    /// Inner contact ellipse semi-axes (transverse a, rolling b), m.
    pub inner_semi_axes_m: [f64; 2],
    /// Outer contact ellipse semi-axes (transverse a, rolling b), m.
    pub outer_semi_axes_m: [f64; 2],
}

/// One row of a CB under a load case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowStress {
    /// Radial load the row carries, N.
    pub radial_load_n: f64,
    /// Axial load the row carries (preload included), N.
    pub axial_load_n: f64,
    /// Every ball, ball j at azimuth 360 j / Z degrees.
    pub balls: Vec<BallStress>,
    /// Largest contact load on any ball of the row, N.
    pub max_ball_load_n: f64,
    /// Largest inner contact pressure of the row, Pa.
    pub max_contact_stress_inner_pa: f64,
    /// Largest outer contact pressure of the row, Pa.
    pub max_contact_stress_outer_pa: f64,
}

/// A whole CB under one load case (`catcher bearing --load`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CbStress {
    /// Inner race speed, rpm.
    pub speed_rpm: f64,
    /// Every row.
    pub rows: Vec<RowStress>,
    /// Largest contact load on any ball, N.
    pub max_ball_load_n: f64,
    /// Largest inner contact pressure, Pa.
    pub max_contact_stress_inner_pa: f64,
    /// Largest outer contact pressure, Pa.
    pub max_contact_stress_outer_pa: f64,
}

/// The `(radial, axial)` load of each row of a CB with `rows` rows and preload `preload_n`
/// under a radial load `radial_n` and an external axial load `axial_external_n` (>= 0) on
/// the whole CB (module docs). Mirrored rows come last.
pub fn split_rows(
    rows: usize,
    preload_n: f64,
    radial_n: f64,
    axial_external_n: f64,
) -> Vec<(f64, f64)> {
    let n = rows.max(1);
    let loaded = n.div_ceil(2);
    let (fr, up, down) = row_pair(rows, preload_n, radial_n, axial_external_n);
    (0..n).map(|r| (fr, if r < loaded { up } else { down })).collect()
}

/// [`split_rows`] without the list: `(radial per row, axial of a loaded row, axial of a
/// mirrored row)` (the two axial loads are equal for a single row).
#[inline]
pub fn row_pair(
    rows: usize,
    preload_n: f64,
    radial_n: f64,
    axial_external_n: f64,
) -> (f64, f64, f64) {
    let n = rows.max(1);
    let fr = radial_n / n as f64;
    let fa = axial_external_n.max(0.0);
    if n == 1 {
        return (fr, preload_n + fa, preload_n + fa);
    }
    let share = fa / n as f64;
    let up = (preload_n + share).max(fa / n.div_ceil(2) as f64);
    let down = (preload_n - share).max(MIN_ROW_AXIAL_SHARE * preload_n);
    (fr, up, down)
}

/// Maximum Hertz pressure of a ball/`race` contact under load `q` at contact angle `alpha`,
/// with the exact constants at that angle; `(p_max, (a, b))`.
fn contact_stress(
    b: &BallBearing,
    race: Race,
    alpha: f64,
    q: f64,
) -> Result<(f64, (f64, f64)), BearingError> {
    if q <= 0.0 {
        return Ok((0.0, (0.0, 0.0)));
    }
    let c = HertzContact::for_race(b, race, alpha)?;
    Ok((c.max_pressure(q), c.semi_axes(q)))
}

/// Every ball of a solved row, with its contact stresses.
pub fn row_stress(b: &BallBearing, s: &RowSolution) -> Result<RowStress, BearingError> {
    let z = s.balls.len();
    let mut balls = Vec::with_capacity(z);
    for (j, st) in s.balls.iter().enumerate() {
        let (pi, ai) = contact_stress(b, Race::Inner, st.contact_angle_inner_rad, st.load_inner_n)?;
        let (po, ao) = contact_stress(b, Race::Outer, st.contact_angle_outer_rad, st.load_outer_n)?;
        balls.push(BallStress {
            azimuth_deg: 360.0 * j as f64 / z as f64,
            inner_load_n: st.load_inner_n,
            outer_load_n: st.load_outer_n,
            inner_contact_angle_deg: st.contact_angle_inner_rad.to_degrees(),
            outer_contact_angle_deg: st.contact_angle_outer_rad.to_degrees(),
            inner_max_stress_pa: pi,
            outer_max_stress_pa: po,
            inner_semi_axes_m: [ai.0, ai.1],
            outer_semi_axes_m: [ao.0, ao.1],
        });
    }
    let max = |f: fn(&BallStress) -> f64| balls.iter().map(f).fold(0.0, f64::max);
    Ok(RowStress {
        radial_load_n: s.load[0],
        axial_load_n: s.load[2],
        max_ball_load_n: max(|x| x.inner_load_n.max(x.outer_load_n)),
        max_contact_stress_inner_pa: max(|x| x.inner_max_stress_pa),
        max_contact_stress_outer_pa: max(|x| x.outer_max_stress_pa),
        balls,
    })
}

/// One load case on a whole CB: radial load `radial_n` (>= 0) and external axial load
/// `axial_external_n` (>= 0, on top of the preload) at inner race speed `speed_rad_s`,
/// split between the rows as the drop model splits it ([`split_rows`]).
pub fn cb_stress(
    b: &BallBearing,
    radial_n: f64,
    axial_external_n: f64,
    speed_rad_s: f64,
) -> Result<CbStress, BearingError> {
    for (what, v) in [("radial load", radial_n), ("axial load", axial_external_n)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(BearingError::InvalidInput(format!(
                "{what} must be a finite number >= 0 N, got {v}"
            )));
        }
    }
    if !speed_rad_s.is_finite() {
        return Err(BearingError::InvalidInput(format!("speed must be finite, got {speed_rad_s}")));
    }
    let model = RowModel::new(b)?;
    let mut rows = Vec::new();
    for (fr, fa) in split_rows(b.rows, b.preload_n, radial_n, axial_external_n) {
        let s = model.solve([fr, 0.0, fa, 0.0, 0.0], speed_rad_s.abs(), None)?;
        rows.push(row_stress(b, &s)?);
    }
    let max = |f: fn(&RowStress) -> f64| rows.iter().map(f).fold(0.0, f64::max);
    Ok(CbStress {
        speed_rpm: speed_rad_s * 30.0 / std::f64::consts::PI,
        max_ball_load_n: max(|r| r.max_ball_load_n),
        max_contact_stress_inner_pa: max(|r| r.max_contact_stress_inner_pa),
        max_contact_stress_outer_pa: max(|r| r.max_contact_stress_outer_pa),
        rows,
    })
}

/// A row's worst ball load and contact stresses at one load and speed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct RowPeak {
    /// Largest contact load on any ball (inner or outer), N.
    pub max_ball_load_n: f64,
    /// Largest inner contact pressure, Pa.
    pub inner_stress_pa: f64,
    /// Largest outer contact pressure, Pa.
    pub outer_stress_pa: f64,
}

impl RowPeak {
    /// The larger of the inner and outer contact stress, Pa.
    pub fn max_stress_pa(&self) -> f64 {
        self.inner_stress_pa.max(self.outer_stress_pa)
    }
}

/// Node values: ball load, p_inner^3, p_outer^3.
type NodeValue = [f64; 3];

/// The hasher of the table's maps, whose keys are a few small grid indices made by the run
/// itself (so no need for the standard library's flood-resistant SipHash, which was a fifth
/// of a 1 s drop's life model): each integer is folded in by a rotate, xor and multiply by a
/// 64-bit odd constant (the scheme of Firefox's and rustc's "FxHash").
#[derive(Debug, Clone, Copy, Default)]
struct GridHasher(u64);

impl GridHasher {
    #[inline]
    fn add(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

impl Hasher for GridHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.add(u64::from(*b));
        }
    }

    #[inline]
    fn write_u8(&mut self, x: u8) {
        self.add(u64::from(x));
    }

    #[inline]
    fn write_i32(&mut self, x: i32) {
        self.add(u64::from(x as u32));
    }

    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
}

/// A map keyed by grid indices.
type GridMap<K, V> = HashMap<K, V, BuildHasherDefault<GridHasher>>;

/// A node's grid indices (radial, axial, speed^2).
type NodeKey = (i32, i32, i32);

/// A cell's key: its low corner's node and whether it is flat in the axial direction.
type CellKey = (i32, i32, i32, bool);

/// Grid step of the radial axis in `asinh(F_r / P)`.
const RADIAL_STEP: f64 = 0.25;
/// Axial nodes per doubling of the axial load.
const AXIAL_PER_OCTAVE: f64 = 3.0;
/// Speed nodes (in omega^2) from 0 to the reference speed.
const SPEED_STEPS: f64 = 4.0;

/// A row's worst ball load and contact stresses over (radial load, axial load, speed), solved
/// at grid nodes on first use and interpolated (module docs). Not thread-safe by design: one
/// table per run.
#[derive(Debug)]
pub struct StressTable {
    bearing: BallBearing,
    model: RowModel,
    preload_n: f64,
    speed_sq_step: f64,
    nodes: GridMap<NodeKey, NodeValue>,
    /// The last solved node's solution, the warm start of the next.
    warm: GridMap<NodeKey, RowSolution>,
    /// Every cell built whose lower axial bound is its node (all but a rounding case): a
    /// cell that drops out of [`Self::recent`] comes back by one lookup, not eight.
    cells: GridMap<CellKey, Cell>,
    failures: usize,
    solve_seconds: f64,
    /// The corner values of the last few cells used (consecutive samples mostly stay in a
    /// cell: no hashing then), replaced round robin.
    recent: [Cell; RECENT_CELLS],
    next_recent: usize,
}

/// One grid cell: its bounds (radial, axial, speed^2 in steps: low and high of each) and
/// its eight corner values (bit 0 radial, bit 1 axial, bit 2 speed).
#[derive(Debug, Clone, Copy)]
struct Cell {
    bounds: [f64; 6],
    corners: [NodeValue; 8],
}

/// Cells remembered by [`StressTable::at`] (a run looks up about four streams at once).
const RECENT_CELLS: usize = 8;

impl StressTable {
    /// The table of bearing `b` (its preload sets the load scales) for speeds whose nodes
    /// are spaced by `(reference_speed_rad_s^2) / 8` in `omega^2` (the grid extends beyond it).
    pub fn new(b: &BallBearing, reference_speed_rad_s: f64) -> Result<Self, BearingError> {
        let model = RowModel::new(b)?;
        let w = reference_speed_rad_s.abs().max(100.0);
        Ok(Self {
            bearing: b.clone(),
            model,
            preload_n: b.preload_n,
            speed_sq_step: w * w / SPEED_STEPS,
            nodes: GridMap::default(),
            warm: GridMap::default(),
            cells: GridMap::default(),
            failures: 0,
            solve_seconds: 0.0,
            recent: [Cell { bounds: [f64::NAN; 6], corners: [[0.0; 3]; 8] }; RECENT_CELLS],
            next_recent: 0,
        })
    }

    /// Nodes solved so far.
    pub fn solved_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Wall time spent solving nodes, s.
    pub fn solve_seconds(&self) -> f64 {
        self.solve_seconds
    }

    /// Nodes whose quasi-static solve failed (their values are NaN).
    pub fn failed_nodes(&self) -> usize {
        self.failures
    }

    fn radial_at(&self, i: i32) -> f64 {
        self.preload_n * (i as f64 * RADIAL_STEP).sinh()
    }

    fn axial_at(&self, k: i32) -> f64 {
        self.preload_n * (k as f64 / AXIAL_PER_OCTAVE).exp2()
    }

    fn speed_at(&self, l: i32) -> f64 {
        (l as f64 * self.speed_sq_step).sqrt()
    }

    /// Solve a node (warm-started from a solved neighbour), or NaN if the row cannot.
    fn node(&mut self, key: NodeKey) -> NodeValue {
        if let Some(v) = self.nodes.get(&key) {
            return *v;
        }
        let clock = std::time::Instant::now();
        let (i, k, l) = key;
        let load = [self.radial_at(i), 0.0, self.axial_at(k), 0.0, 0.0];
        let w = self.speed_at(l);
        let guess = [(i - 1, k, l), (i + 1, k, l), (i, k, l - 1), (i, k, l + 1), (i, k - 1, l)]
            .iter()
            .find_map(|n| self.warm.get(n))
            .cloned();
        let solved = self
            .model
            .solve(load, w, guess.as_ref())
            .or_else(|_| self.model.solve(load, w, None))
            .and_then(|s| {
                let peak = peak_of(&self.bearing, &self.model, &s)?;
                Ok((s, peak))
            });
        let v = match solved {
            Ok((s, p)) => {
                self.warm.insert(key, s);
                [p.max_ball_load_n, p.inner_stress_pa.powi(3), p.outer_stress_pa.powi(3)]
            }
            Err(_) => {
                self.failures += 1;
                [f64::NAN; 3]
            }
        };
        self.nodes.insert(key, v);
        self.solve_seconds += clock.elapsed().as_secs_f64();
        v
    }

    /// The cell that holds `(fr, fa, s)` (radial and axial load, N, speed^2 in steps), from
    /// [`Self::cells`] or built from its nodes (solving those not solved yet).
    fn cell_at(&mut self, fr: f64, fa: f64, s: f64) -> Cell {
        let p = self.preload_n;
        let i = ((fr / p).asinh() / RADIAL_STEP).floor() as i32;
        let kv = (fa / p).log2() * AXIAL_PER_OCTAVE;
        // Snap to a node within rounding (the preload itself is node 0).
        let k = if (kv - kv.round()).abs() < 1e-9 { kv.round() as i32 } else { kv.floor() as i32 };
        let l = s.floor() as i32;
        let (a0, mut a1) = (self.axial_at(k), self.axial_at(k + 1));
        // On an axial node (a row under the preload alone, the common case), a cell flat in
        // the axial direction: half the nodes.
        let flat = fa == a0;
        if flat {
            a1 = a0;
        }
        // Below its axial node by rounding, the cell starts at `fa` itself: such a cell
        // depends on the point and is not kept.
        let key = (i, k, l, flat);
        let canonical = a0 <= fa;
        if canonical {
            if let Some(c) = self.cells.get(&key) {
                return *c;
            }
        }
        let mut corners = [[0.0; 3]; 8];
        for n in 0..8 {
            let (di, dk, dl) = ((n & 1) as i32, ((n >> 1) & 1) as i32, (n >> 2) as i32);
            corners[n] =
                if flat && dk == 1 { corners[n - 2] } else { self.node((i + di, k + dk, l + dl)) };
        }
        let (r0, r1) = (self.radial_at(i), self.radial_at(i + 1));
        let c = Cell { bounds: [r0, r1, a0.min(fa), a1, l as f64, l as f64 + 1.0], corners };
        if canonical {
            self.cells.insert(key, c);
        }
        c
    }

    /// The row's worst ball load and stresses at radial load `radial_n`, axial load
    /// `axial_n` (the row's own, preload included) and inner race speed `speed_rad_s`.
    pub fn at(&mut self, radial_n: f64, axial_n: f64, speed_rad_s: f64) -> RowPeak {
        let p = self.preload_n;
        let fr = radial_n.abs();
        let fa = axial_n.max(MIN_ROW_AXIAL_SHARE * p);
        if !(fr.is_finite() && fa.is_finite() && speed_rad_s.is_finite()) {
            return RowPeak {
                max_ball_load_n: f64::NAN,
                inner_stress_pa: f64::NAN,
                outer_stress_pa: f64::NAN,
            };
        }
        let s = speed_rad_s * speed_rad_s / self.speed_sq_step;
        // A recent cell that holds the point: no transcendental functions, no hashing.
        let hit = self.recent.iter().position(|c| {
            c.bounds[0] <= fr
                && fr < c.bounds[1]
                && c.bounds[2] <= fa
                && (fa < c.bounds[3] || fa == c.bounds[2])
                && c.bounds[4] <= s
                && s < c.bounds[5]
        });
        let slot = match hit {
            Some(j) => j,
            None => {
                let c = self.cell_at(fr, fa, s);
                let j = self.next_recent;
                self.recent[j] = c;
                self.next_recent = (j + 1) % RECENT_CELLS;
                j
            }
        };
        let cell = &self.recent[slot];
        let b = &cell.bounds;
        let tr = ((fr - b[0]) / (b[1] - b[0])).clamp(0.0, 1.0);
        let ta = if b[3] > b[2] { ((fa - b[2]) / (b[3] - b[2])).clamp(0.0, 1.0) } else { 0.0 };
        let ts = (s - b[4]).clamp(0.0, 1.0);
        let mut acc = [0.0; 3];
        for (n, c) in cell.corners.iter().enumerate() {
            let w = if n & 1 == 1 { tr } else { 1.0 - tr }
                * if (n >> 1) & 1 == 1 { ta } else { 1.0 - ta }
                * if n >> 2 == 1 { ts } else { 1.0 - ts };
            if w != 0.0 {
                for (a, x) in acc.iter_mut().zip(c) {
                    *a += w * x;
                }
            }
        }
        RowPeak {
            max_ball_load_n: acc[0],
            inner_stress_pa: acc[1].max(0.0).cbrt(),
            outer_stress_pa: acc[2].max(0.0).cbrt(),
        }
    }
}

/// A solved row's worst ball load and stresses: exact Hertz constants at the angles of the
/// ball with the largest inner (resp. outer) load.
fn peak_of(b: &BallBearing, _m: &RowModel, s: &RowSolution) -> Result<RowPeak, BearingError> {
    let by = |f: fn(&super::BallState) -> f64| {
        s.balls.iter().copied().max_by(|x, y| f(x).total_cmp(&f(y))).unwrap_or_default()
    };
    let bi = by(|x| x.load_inner_n);
    let bo = by(|x| x.load_outer_n);
    let (pi, _) = contact_stress(b, Race::Inner, bi.contact_angle_inner_rad, bi.load_inner_n)?;
    let (po, _) = contact_stress(b, Race::Outer, bo.contact_angle_outer_rad, bo.load_outer_n)?;
    Ok(RowPeak {
        max_ball_load_n: bi.load_inner_n.max(bo.load_outer_n),
        inner_stress_pa: pi,
        outer_stress_pa: po,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::hertz::effective_modulus;
    use std::f64::consts::PI;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn pure_axial_load_every_ball_carries_fa_over_z_sin_alpha() {
        let b = BallBearing::reference();
        let c = cb_stress(&b, 0.0, 100.0, 0.0).unwrap();
        assert_eq!(c.rows.len(), 2);
        // Loaded row P + F/2, mirrored row P - F/2, as the drop model shares it.
        assert!((c.rows[0].axial_load_n - (b.preload_n + 50.0)).abs() < 1e-6);
        assert!((c.rows[1].axial_load_n - (b.preload_n - 50.0)).abs() < 1e-6);
        for r in &c.rows {
            let z = r.balls.len() as f64;
            for ball in &r.balls {
                let q = r.axial_load_n / (z * ball.inner_contact_angle_deg.to_radians().sin());
                assert!(rel(ball.inner_load_n, q) < 1e-6, "{} vs {q}", ball.inner_load_n);
                assert!(rel(ball.outer_load_n, ball.inner_load_n) < 1e-9);
            }
        }
    }

    #[test]
    fn pure_radial_load_at_rest_follows_stribeck() {
        // Stribeck: Q_max = 4.37 F_r / (Z cos alpha) with zero clearance; with the preload of
        // an angular-contact pair the load zone covers the whole row and the factor falls
        // towards the rigid-ring value 2 (all balls loaded, cos distribution: Z/2 cos^2 sum).
        // Here: a heavy radial load on a lightly preloaded row, where the clearance-free
        // Stribeck limit applies; the factor must lie between 4 and 5 (Harris & Kotzalas ch. 7:
        // 4.37 for zero clearance, about 5 with clearance).
        let mut b = BallBearing::reference();
        b.rows = 1;
        b.preload_n = 5.0;
        let fr = 2000.0;
        let c = cb_stress(&b, fr, 0.0, 0.0).unwrap();
        let r = &c.rows[0];
        let top = r.balls.iter().max_by(|x, y| x.inner_load_n.total_cmp(&y.inner_load_n)).unwrap();
        let alpha = top.inner_contact_angle_deg.to_radians();
        let factor = top.inner_load_n * r.balls.len() as f64 * alpha.cos() / fr;
        assert!((4.0..5.0).contains(&factor), "Stribeck factor {factor}");
        assert!(top.azimuth_deg == 0.0, "the most loaded ball sits under the load");
        // Only the balls on the loaded side carry load (load zone about 180 degrees).
        let loaded = r.balls.iter().filter(|x| x.inner_load_n > 1e-3 * top.inner_load_n).count();
        assert!(loaded <= r.balls.len() / 2 + 3, "{loaded} balls loaded");
    }

    #[test]
    fn hertz_pressure_matches_a_textbook_example() {
        // Boresi & Schmidt, Advanced Mechanics of Materials (6th ed.), ch. 17 worked example
        // "contact stresses in a steel ball bearing" (reproduced by amesweb.info): E = 210 GPa,
        // nu = 0.29 for ball and race, ball radius 4.90 mm, inner groove radius 5 mm (concave,
        // transverse), inner race radius 25 mm (convex, rolling direction), load on the most
        // loaded ball P = 5 P0 / n = 1500 N. Answer: p_max = 2193.6 MPa, a = 2.101 mm,
        // b = 0.156 mm.
        let rx = 1.0 / (1.0 / 4.90e-3 + 1.0 / 25e-3);
        let ry = 1.0 / (1.0 / 4.90e-3 - 1.0 / 5e-3);
        let steel = crate::bearing::Material {
            density_kg_per_m3: 7800.0,
            youngs_modulus_pa: 210e9,
            poisson_ratio: 0.29,
        };
        let c = HertzContact::exact(rx, ry, effective_modulus(&steel, &steel)).unwrap();
        let q = 1500.0;
        let (a, b) = c.semi_axes(q);
        let p = c.max_pressure(q);
        assert!(rel(p, 2193.6e6) < 0.01, "p_max {p:e} vs the textbook's 2193.6 MPa");
        assert!(rel(a, 2.101e-3) < 0.01, "a {a:e} vs 2.101 mm");
        assert!(rel(b, 0.156e-3) < 0.01, "b {b:e} vs 0.156 mm");
        assert!(rel(p, 1.5 * q / (PI * a * b)) < 1e-12, "p_max = 3Q/(2 pi a b)");
        // The same through the row code: a ball's stress is the Hertz pressure of its load.
        let bb = BallBearing::reference();
        let s =
            RowModel::new(&bb).unwrap().solve([200.0, 0.0, 88.964, 0.0, 0.0], 0.0, None).unwrap();
        let r = row_stress(&bb, &s).unwrap();
        for ball in r.balls.iter().filter(|x| x.inner_load_n > 0.0) {
            let [a, b] = ball.inner_semi_axes_m;
            assert!(rel(ball.inner_max_stress_pa, 1.5 * ball.inner_load_n / (PI * a * b)) < 1e-12);
        }
    }

    #[test]
    fn table_interpolates_the_direct_solve_within_a_percent() {
        let b = BallBearing::reference();
        let w_ref = 48_000.0 * PI / 30.0;
        let mut t = StressTable::new(&b, w_ref).unwrap();
        let m = RowModel::new(&b).unwrap();
        for (fr, fa, rpm) in [
            (0.0, b.preload_n, 0.0),
            (37.0, b.preload_n, 13_000.0),
            (410.0, b.preload_n, 31_000.0),
            (1300.0, 140.0, 41_000.0),
            (2500.0, 900.0, 5_000.0),
            (150.0, 10.0, 22_000.0),
        ] {
            let w = rpm * PI / 30.0;
            let got = t.at(fr, fa, w);
            let s = m.solve([fr, 0.0, fa, 0.0, 0.0], w, None).unwrap();
            let want = peak_of(&b, &m, &s).unwrap();
            assert!(rel(got.max_ball_load_n, want.max_ball_load_n) < 0.01, "{fr} {fa} {rpm}");
            assert!(rel(got.inner_stress_pa, want.inner_stress_pa) < 0.005, "{fr} {fa} {rpm}");
            assert!(rel(got.outer_stress_pa, want.outer_stress_pa) < 0.005, "{fr} {fa} {rpm}");
        }
        assert_eq!(t.failed_nodes(), 0);
        // At a node the table is the direct solve.
        let at_node = t.at(0.0, b.preload_n, 0.0);
        let d = b.mounted(0.0).unwrap();
        assert!(rel(at_node.inner_stress_pa, d.max_pressure_inner_pa) < 0.01);
    }

    #[test]
    fn a_cell_that_left_the_recent_ring_comes_back_with_the_same_bits_and_no_solve() {
        let b = BallBearing::reference();
        let mut t = StressTable::new(&b, 30_000.0 * PI / 30.0).unwrap();
        let w = 1000.0;
        let first = t.at(55.0, b.preload_n, w);
        // More distinct cells than the ring holds (one radial cell each): the first one is
        // evicted (the ring is replaced round robin, hits do not refresh it).
        let p = b.preload_n;
        for j in 3..3 + 2 * RECENT_CELLS {
            t.at(p * ((j as f64 + 0.5) * RADIAL_STEP).sinh(), p, w);
        }
        let solved = t.solved_nodes();
        let again = t.at(55.0, b.preload_n, w);
        assert_eq!(again, first);
        assert_eq!(t.solved_nodes(), solved, "the cell's nodes were solved again");
        // The map's cells are the ring's: an off-node axial load too.
        let off = t.at(400.0, 1.3 * b.preload_n, w);
        for j in 1..=2 * RECENT_CELLS {
            t.at(400.0, 1.3 * b.preload_n, ((j as f64 + 0.5) * t.speed_sq_step).sqrt());
        }
        assert_eq!(t.at(400.0, 1.3 * b.preload_n, w), off);
    }

    #[test]
    fn rows_share_loads_as_the_drop_model_does() {
        assert_eq!(split_rows(2, 100.0, 50.0, 0.0), vec![(25.0, 100.0), (25.0, 100.0)]);
        assert_eq!(split_rows(2, 100.0, 0.0, 60.0), vec![(0.0, 130.0), (0.0, 70.0)]);
        // Past lift-off the loaded row carries the whole axial load.
        assert_eq!(split_rows(2, 100.0, 0.0, 500.0), vec![(0.0, 500.0), (0.0, 6.25)]);
        assert_eq!(split_rows(1, 100.0, 10.0, 60.0), vec![(10.0, 160.0)]);
        assert!(cb_stress(&BallBearing::reference(), -1.0, 0.0, 0.0).is_err());
    }
}

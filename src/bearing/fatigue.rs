//! Fatigue damage of a stress history: rainflow counting (ASTM E1049-85), a stress-life
//! curve and Miner's rule.
//!
//! # Rainflow counting
//! [`Rainflow`] is the three-point rainflow method of ASTM E1049-85 (reapproved 2017),
//! section 5.4.4, run online: the history is reduced to its reversals (peaks and valleys) as
//! it arrives, and each new reversal is tested against the two before it. With `X` the range
//! of the newest pair and `Y` the range before it: while `X >= Y`, `Y` is counted, as half a
//! cycle (and its first point dropped) if it contains the history's first point, else as one
//! cycle (both points dropped). What is left at the end (the residue) counts as half cycles.
//!
//! # Stress-life curve and Miner's rule
//! [`StressLife`] is a Basquin curve in the stress range of a cycle,
//! `N(S) = N_ref (S_ref / S)^m`, with no damage below the fatigue limit `S_u`. Each
//! rainflow cycle of range `S` and count `n` (1 or 1/2) adds `n / N(S)` (Palmgren-Miner).
//! The range is the right measure for a contact stress: an over-rolling takes a point of the
//! race from 0 to `p_max` and back, a cycle of range `p_max`, which is how rolling contact
//! fatigue tests state their stress.
//!
//! Default constants (machine keys under `catcher_bearing.fatigue`):
//! * `stress_life_exponent` m = 9: Lundberg-Palmgren for point contact (life ~ Q^-3 and
//!   p_max ~ Q^(1/3), so life ~ p_max^-9; Harris & Kotzalas, *Rolling Bearing Analysis*,
//!   5th ed., vol. 2, ch. 8; the basis of ISO 281). Parker & Zaretsky (NASA TN D-6745, 1972)
//!   measured about 12 for vacuum-degassed AISI 52100 in the five-ball tester.
//! * `reference_stress_pa` = 5.5e9 Pa with `reference_cycles` = 1e7: the order of the L10
//!   lives of AISI 52100 balls in rolling contact fatigue tests at 5.5 GPa maximum Hertz
//!   stress (the NASA five-ball tests run 4.5-6.0 GPa for lives of 1e7-1e8 stress cycles).
//! * `fatigue_limit_pa` = 1.5e9 Pa: the contact stress of ISO 281:2007's fatigue load limit
//!   (Ioannides & Harris, ASME J. Tribol. 107, 1985).
//!
//! **The constants dominate the answer**: with m = 9 a 10 % change of `reference_stress_pa`
//! moves the damage by a factor 2.4, and rolling contact fatigue scatters by a factor 10 in
//! life at one stress. `drops_to_failure` is an order of magnitude at best; the ranking of
//! designs by it (same constants for all) is the robust part.

use serde::{Deserialize, Serialize};

/// One rainflow cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cycle {
    /// Range (peak minus valley), in the history's unit.
    pub range: f64,
    /// Mean of peak and valley.
    pub mean: f64,
    /// 1 for a full cycle, 0.5 for a half cycle.
    pub count: f64,
}

/// Online three-point rainflow counter (ASTM E1049-85, 5.4.4; module docs).
///
/// `Default` is [`Rainflow::new`]: the history's starting point is kept, so the first
/// reversal pair counts as a half cycle (a derived `Default` once left `start_kept` false and
/// counted it as a full one).
#[derive(Debug, Clone)]
pub struct Rainflow {
    /// Reversals not yet counted; `stack[0]` is the starting point while `start_kept`.
    stack: Vec<f64>,
    start_kept: bool,
    /// The last value seen and whether it is a candidate reversal.
    last: Option<f64>,
    /// Direction of the current run: +1 rising, -1 falling, 0 unknown.
    dir: i8,
    cycles: Vec<Cycle>,
}

impl Default for Rainflow {
    fn default() -> Self {
        Self::new()
    }
}

impl Rainflow {
    /// An empty counter.
    pub fn new() -> Self {
        Self { stack: Vec::new(), start_kept: true, last: None, dir: 0, cycles: Vec::new() }
    }

    /// Feeds the next value of the history (NaN values are skipped).
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        let Some(last) = self.last else {
            self.last = Some(x);
            self.stack.push(x);
            return;
        };
        if x == last {
            return;
        }
        let d = if x > last { 1 } else { -1 };
        if self.dir != 0 && d != self.dir {
            // `last` was a reversal.
            self.reversal(last);
        }
        self.dir = d;
        self.last = Some(x);
    }

    fn reversal(&mut self, r: f64) {
        self.stack.push(r);
        loop {
            let n = self.stack.len();
            if n < 3 {
                return;
            }
            let x = (self.stack[n - 1] - self.stack[n - 2]).abs();
            let y = (self.stack[n - 2] - self.stack[n - 3]).abs();
            if x < y {
                return;
            }
            let (a, b) = (self.stack[n - 3], self.stack[n - 2]);
            let cyc = |count| Cycle { range: y, mean: 0.5 * (a + b), count };
            if n == 3 && self.start_kept {
                self.cycles.push(cyc(0.5));
                self.stack.remove(0);
                // The new first point is the start of the remaining history.
            } else {
                self.cycles.push(cyc(1.0));
                self.stack.drain(n - 3..n - 1);
            }
        }
    }

    /// The cycles counted so far (without the residue).
    pub fn cycles(&self) -> &[Cycle] {
        &self.cycles
    }

    /// Ends the history: the last value is a reversal, and the residue counts as half
    /// cycles. Returns every cycle.
    pub fn finish(mut self) -> Vec<Cycle> {
        // After a first move the last value is never on the stack (a reversal is pushed only
        // once the history has moved away from it).
        if let (Some(last), true) = (self.last, self.dir != 0) {
            self.reversal(last);
        }
        for w in self.stack.windows(2) {
            let (a, b) = (w[0], w[1]);
            if a != b {
                self.cycles.push(Cycle { range: (a - b).abs(), mean: 0.5 * (a + b), count: 0.5 });
            }
        }
        self.cycles
    }
}

/// Rainflow cycles of a whole history.
pub fn rainflow(history: &[f64]) -> Vec<Cycle> {
    let mut r = Rainflow::new();
    for &x in history {
        r.push(x);
    }
    r.finish()
}

/// A Basquin stress-life curve in the stress range with a fatigue limit (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StressLife {
    /// Exponent m of `N = N_ref (S_ref / S)^m`.
    pub exponent: f64,
    /// Reference stress range S_ref, Pa.
    pub reference_stress_pa: f64,
    /// Cycles to failure N_ref at S_ref.
    pub reference_cycles: f64,
    /// Cycles of a smaller range do no damage, Pa.
    pub fatigue_limit_pa: f64,
}

impl Default for StressLife {
    fn default() -> Self {
        Self {
            exponent: 9.0,
            reference_stress_pa: 5.5e9,
            reference_cycles: 1e7,
            fatigue_limit_pa: 1.5e9,
        }
    }
}

impl StressLife {
    /// Cycles to failure at stress range `s` (infinite below the fatigue limit).
    pub fn cycles_to_failure(&self, s: f64) -> f64 {
        if !(s >= self.fatigue_limit_pa && s > 0.0) {
            return f64::INFINITY;
        }
        self.reference_cycles * (self.reference_stress_pa / s).powf(self.exponent)
    }

    /// Miner's damage of a set of cycles whose ranges are in Pa: `sum n_i / N(S_i)`.
    pub fn damage(&self, cycles: &[Cycle]) -> f64 {
        cycles.iter().map(|c| c.count / self.cycles_to_failure(c.range)).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cycle table as (range, total count), sorted by range.
    fn table(c: &[Cycle]) -> Vec<(f64, f64)> {
        let mut t: Vec<(f64, f64)> = Vec::new();
        for x in c {
            match t.iter_mut().find(|(r, _)| (*r - x.range).abs() < 1e-12) {
                Some(e) => e.1 += x.count,
                None => t.push((x.range, x.count)),
            }
        }
        t.sort_by(|a, b| a.0.total_cmp(&b.0));
        t
    }

    #[test]
    fn astm_e1049_example_gives_the_standards_cycle_table() {
        // ASTM E1049-85, Fig. 6 (rainflow counting) and its table: loads A..I.
        let h = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        let want = vec![(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)];
        assert_eq!(table(&rainflow(&h)), want);
        // The same history sampled finely (points between the reversals) counts the same.
        let mut fine = Vec::new();
        for w in h.windows(2) {
            for j in 0..10 {
                fine.push(w[0] + (w[1] - w[0]) * j as f64 / 10.0);
            }
        }
        fine.push(*h.last().unwrap());
        assert_eq!(table(&rainflow(&fine)), want);
    }

    #[test]
    fn miner_damage_adds_linearly_over_repeated_histories() {
        let sl = StressLife::default();
        // A history in Pa that starts and ends at its largest value: repeating it repeats
        // its cycles exactly.
        let one = [4.0e9, 1.2e9, 3.1e9, 2.0e9, 3.6e9, 1.0e9, 4.0e9];
        let d1 = sl.damage(&rainflow(&one));
        assert!(d1 > 0.0);
        let mut three = one.to_vec();
        for _ in 0..2 {
            three.extend_from_slice(&one[1..]);
        }
        let d3 = sl.damage(&rainflow(&three));
        assert!((d3 / d1 - 3.0).abs() < 1e-12, "{d3} vs 3 x {d1}");
        // Miner over two cycle sets is the sum.
        let (a, b) = (rainflow(&one), rainflow(&[1.0e9, 3.5e9, 1.5e9]));
        let both: Vec<Cycle> = a.iter().chain(b.iter()).copied().collect();
        assert!((sl.damage(&both) - sl.damage(&a) - sl.damage(&b)).abs() < 1e-15);
        // Basquin: a cycle at the reference range costs 1/N_ref; below the limit, nothing.
        let c = |range| Cycle { range, mean: 0.0, count: 1.0 };
        assert!((sl.damage(&[c(5.5e9)]) * 1e7 - 1.0).abs() < 1e-12);
        assert!((sl.damage(&[c(2.75e9)]) / sl.damage(&[c(5.5e9)]) - 0.5f64.powi(9)).abs() < 1e-15);
        assert_eq!(sl.damage(&[c(1.4e9)]), 0.0);
    }

    #[test]
    fn a_default_counter_keeps_the_start_as_new_does() {
        // The first reversal pair of a history is a half cycle (ASTM E1049-85, 5.4.4); the
        // life model builds its counters by `Default`, which must mean the same.
        let h = [0.0, 4.0, 1.0, 3.0];
        let mut d = Rainflow::default();
        for &x in &h {
            d.push(x);
        }
        let got = table(&d.finish());
        assert_eq!(got, table(&rainflow(&h)));
        assert_eq!(got, vec![(2.0, 0.5), (3.0, 0.5), (4.0, 0.5)]);
    }

    #[test]
    fn flat_and_monotone_histories() {
        assert!(rainflow(&[]).is_empty());
        assert!(rainflow(&[2.0, 2.0, 2.0]).is_empty());
        assert_eq!(table(&rainflow(&[0.0, 1.0, 2.0, 3.0])), vec![(3.0, 0.5)]);
    }
}

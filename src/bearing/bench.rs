//! Timings of the bearing model for `catcher bench`: the default `catcher bearing` table and
//! one simulator stiffness table build, each the median of repeated runs.

use super::stiffness_table::StiffnessTable;
use super::table::{bearing_table, DEFAULT_PRELOADS_N, DEFAULT_SPEEDS_RPM};
use super::BallBearing;
use std::time::Instant;

/// Repeats per timing (the median is reported).
pub const REPEATS: usize = 11;

/// Measured timings, seconds (medians of [`REPEATS`] runs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchFigures {
    /// The whole default table (3 preloads x 9 speeds) with the general solver; target < 20 ms.
    pub table_s: f64,
    /// One stiffness table build at the preload, 0 to 1.1 x 40 000 rpm; target < 5 ms.
    pub stiffness_table_s: f64,
    /// Repeats behind each median.
    pub repeats: usize,
}

fn median_time(mut f: impl FnMut() -> bool) -> f64 {
    let mut t: Vec<f64> = (0..REPEATS)
        .map(|_| {
            let t0 = Instant::now();
            let ok = f();
            let dt = t0.elapsed().as_secs_f64();
            if ok {
                dt
            } else {
                f64::NAN
            }
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[REPEATS / 2]
}

/// Times the reference CB's default table and stiffness table (a failed solve shows as NaN).
pub fn bench() -> BenchFigures {
    bench_bearing(&BallBearing::reference())
}

/// As [`fn@bench`] for bearing `b`.
pub fn bench_bearing(b: &BallBearing) -> BenchFigures {
    let table_s = median_time(|| {
        std::hint::black_box(bearing_table(b, &DEFAULT_SPEEDS_RPM, &DEFAULT_PRELOADS_N)).is_ok()
    });
    let w_max = 1.1 * 40_000.0 * std::f64::consts::PI / 30.0;
    let stiffness_table_s =
        median_time(|| std::hint::black_box(StiffnessTable::build(b, w_max)).is_ok());
    BenchFigures { table_s, stiffness_table_s, repeats: REPEATS }
}

#[cfg(test)]
mod tests {
    #[test]
    fn bench_runs_and_reports_finite_times() {
        let f = super::bench();
        assert!(f.table_s.is_finite() && f.table_s > 0.0);
        assert!(f.stiffness_table_s.is_finite() && f.stiffness_table_s > 0.0);
        eprintln!("bearing bench: {f:?}");
    }
}

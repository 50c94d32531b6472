//! Surrogate models of expensive black-box functions: [`kriging`] (Gaussian-process
//! regression with a constant or linear trend), [`rbf`] (cubic and thin-plate spline radial
//! basis functions with a linear tail) and [`quadratic`] (least-squares quadratic response
//! surfaces and their trust-region step, solved as a QP with clarabel).
//!
//! All models are fitted on `&[Vec<f64>]` points with `&[f64]` values and predict at one
//! point at a time; they are used by the surrogate-based optimisers in
//! [`crate::optim::ego`], [`crate::optim::rbf_opt`] and [`crate::optim::trust_region`].

pub mod kriging;
pub mod quadratic;
pub mod rbf;

/// Why a surrogate could not be fitted or used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SurrogateError {
    /// The training data are unusable (empty, ragged, non-finite, too few points).
    #[error("bad training data: {0}")]
    BadData(String),
    /// A linear system was singular even after regularisation.
    #[error("singular system: {0}")]
    Singular(String),
    /// The QP solver did not return a solution.
    #[error("QP solver failed: {0}")]
    Solver(String),
}

/// Check that `xs` and `ys` form a usable training set and return the dimension.
pub(crate) fn check_data(
    xs: &[Vec<f64>],
    ys: &[f64],
    min_points: usize,
) -> Result<usize, SurrogateError> {
    if xs.len() != ys.len() {
        return Err(SurrogateError::BadData(format!(
            "{} points but {} values",
            xs.len(),
            ys.len()
        )));
    }
    if xs.len() < min_points {
        return Err(SurrogateError::BadData(format!(
            "{} points, need at least {min_points}",
            xs.len()
        )));
    }
    let d = xs[0].len();
    if d == 0 {
        return Err(SurrogateError::BadData("zero-dimensional points".into()));
    }
    if xs.iter().any(|x| x.len() != d || x.iter().any(|v| !v.is_finite())) {
        return Err(SurrogateError::BadData("ragged or non-finite points".into()));
    }
    if ys.iter().any(|v| !v.is_finite()) {
        return Err(SurrogateError::BadData("non-finite values".into()));
    }
    Ok(d)
}

/// Per-variable lower bound and scale mapping the data's bounding box to `[0, 1]`
/// (a degenerate variable gets scale 1).
pub(crate) fn data_box(xs: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let d = xs[0].len();
    let mut lo = vec![f64::INFINITY; d];
    let mut hi = vec![f64::NEG_INFINITY; d];
    for x in xs {
        for j in 0..d {
            lo[j] = lo[j].min(x[j]);
            hi[j] = hi[j].max(x[j]);
        }
    }
    let scale = lo.iter().zip(&hi).map(|(l, h)| if h - l > 1e-300 { h - l } else { 1.0 }).collect();
    (lo, scale)
}

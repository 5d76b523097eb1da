//! Controllability and observability ranks by the orthogonal staircase.

use super::*;

/// The staircase's singular-value threshold is this many times
/// [`eigen::rank_tolerance`] of (A, B): each of up to n steps rotates A once more, and a
/// subspace that is invariant in exact arithmetic is so only to a few ε ‖A‖ cond(T) after
/// the model's own evaluation (B B⁺ = I to 1e−16, similarity transforms), so coupling
/// blocks that are zero in exact arithmetic come out at up to ~100 ε ‖A‖. The quad
/// models' smallest accepted singular values are above 1e−5 ‖A‖, far from the
/// resulting ~1e−11 ‖A‖.
pub const STAIRCASE_TOL_FACTOR: f64 = 1e3;

/// A rank from the orthogonal staircase, with the singular values of every step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankReport {
    /// Dimension of the controllable (observable) subspace.
    pub rank: usize,
    /// State dimension.
    pub states: usize,
    /// Singular-value threshold.
    pub tolerance: f64,
    /// Singular values of each staircase step's coupling block.
    pub steps: Vec<Vec<f64>>,
}

impl RankReport {
    /// The smallest singular value accepted as non-zero.
    pub fn smallest_accepted(&self) -> Option<f64> {
        self.steps
            .iter()
            .flatten()
            .copied()
            .filter(|s| *s > self.tolerance)
            .min_by(f64::total_cmp)
    }
}

/// The controllable-subspace dimension of (A, B) by the orthogonal staircase: at each
/// step an SVD of the current coupling block splits the remaining states into the
/// part it reaches (rank r) and the rest; the block coupling the rest to the newly
/// reached part is the next step's input.
pub fn controllability(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<RankReport> {
    let n = a.nrows();
    let scale = a.norm().max(b.norm());
    let tol = STAIRCASE_TOL_FACTOR
        * eigen::rank_tolerance(n, n + b.ncols(), scale.max(f64::MIN_POSITIVE));
    let mut a = a.clone();
    let mut block = b.clone();
    let mut start = 0;
    let mut steps = Vec::new();
    while start < n {
        let (u, s) = eigen::svd_left(&block)?;
        let r = eigen::rank(&s, tol);
        steps.push(s);
        if r == 0 {
            break;
        }
        // Rotate the remaining states by U (A ← Qᵀ A Q with Q = diag(I, U)).
        let rest = n - start;
        let rows = u.transpose() * a.view((start, 0), (rest, n));
        a.view_mut((start, 0), (rest, n)).copy_from(&rows);
        let cols = a.view((0, start), (n, rest)) * &u;
        a.view_mut((0, start), (n, rest)).copy_from(&cols);
        start += r;
        if start == n {
            break;
        }
        block = a.view((start, start - r), (n - start, r)).into_owned();
    }
    Ok(RankReport {
        rank: start,
        states: n,
        tolerance: tol,
        steps,
    })
}

/// The observable-subspace dimension of (A, C): the controllability of (Aᵀ, Cᵀ).
pub fn observability(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<RankReport> {
    controllability(&a.transpose(), &c.transpose())
}

//! The two exact solvers of the attainable moment set, both for the small, fixed
//! sizes of a multirotor (at most [`super::MAX_ROTORS`] rotors):
//!
//! - [`knapsack`]: max c·w over the slice {w ∈ [lo, hi]ⁿ : t·w = T} (one equality), the
//!   continuous knapsack, solved by sorting c_i / t_i;
//! - [`basic_solutions`]: every basic solution of {w ∈ [lo, hi]ⁿ : A w = b} for k ≤ 4
//!   independent equalities, by enumeration. A vertex of that polytope has n active
//!   constraints that are linearly independent: the k equalities and n − k bounds, so it
//!   is found by choosing the k free ("basic") rotors, putting every other rotor at one
//!   of its bounds, and solving the k × k system. A linear objective over a non-empty
//!   bounded polytope is largest at a vertex, so [`maximise`] over these is exact; the
//!   polytope is empty exactly when none is feasible, which [`feasible`] decides.
//!
//! For n = 8 and k = 3 that is C(8, 3) · 2⁵ = 1792 solves of a 3 × 3 system: the
//! enumeration is exact and costs well under a millisecond, where a simplex code would
//! bring pivoting rules and their degenerate cycling for nothing.

use nalgebra::{DMatrix, DVector};
use std::ops::ControlFlow;

/// A basis whose row-scaled k × k matrix has |det| below this fraction of the product
/// of its row norms (Hadamard's bound) is treated as singular. An exactly singular basis
/// of a regular layout comes out at round-off, ≈ 1e−16; a genuine basis of any layout
/// the frame module accepts is far above 1e−6 (its rows are thrust, roll, pitch and yaw
/// rows with O(1) angles between them). Above this threshold the solve amplifies
/// round-off by at most ≈ 1e6 ε ≈ 2e−10, below [`FEASIBLE`].
const BASIS: f64 = 1e-6;

/// A basic solution is feasible when every Ω² is within this fraction of the larger
/// bound outside [lo, hi]: above the ≈ 2e−10 round-off of a solve (see the basis threshold), and
/// far below any physical meaning (1e−9 of Ω²_max is a speed error of 5e−10 of Ω_max).
pub const FEASIBLE: f64 = 1e-9;

/// The w maximising value·w on {w ∈ [lo, hi]ⁿ : weight·w = total} (weights > 0, the
/// slice non-empty): every rotor starts at `lo`, and the remaining budget
/// total − lo Σ weight goes to the rotors in decreasing order of value_i / weight_i,
/// each up to `hi`. Optimal by the exchange argument: moving thrust from a rotor of
/// larger ratio to one of smaller ratio never raises the objective.
pub fn knapsack(value: &[f64], weight: &[f64], total: f64, lo: f64, hi: f64) -> Vec<f64> {
    let n = value.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| (value[j] / weight[j]).total_cmp(&(value[i] / weight[i])));
    let mut w = vec![lo; n];
    let mut budget = total - lo * weight.iter().sum::<f64>();
    for i in order {
        if budget <= 0.0 {
            break;
        }
        let add = (budget / weight[i]).min(hi - lo);
        w[i] = lo + add;
        budget -= add * weight[i];
    }
    w
}

/// The k-element subsets of 0..n, in increasing bit order.
fn subsets(n: usize, k: usize) -> impl Iterator<Item = Vec<usize>> {
    (0u32..(1 << n))
        .filter(move |m| m.count_ones() as usize == k)
        .map(move |m| (0..n).filter(|i| m >> i & 1 == 1).collect())
}

/// Calls `visit` with every feasible basic solution of {w ∈ [lo, hi]ⁿ : A w = b}
/// (rows of `a`, entries of `b`), stopping when it breaks.
pub fn basic_solutions(
    a: &[Vec<f64>],
    b: &[f64],
    lo: f64,
    hi: f64,
    visit: &mut dyn FnMut(&[f64]) -> ControlFlow<()>,
) {
    let k = a.len();
    let n = a.first().map_or(0, Vec::len);
    // Rows scaled to unit norm, so that the singularity test and the feasibility
    // tolerance do not depend on units.
    let rows: Vec<(Vec<f64>, f64)> = a
        .iter()
        .zip(b)
        .map(|(r, &rhs)| {
            let s = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            (r.iter().map(|v| v / s).collect(), rhs / s)
        })
        .collect();
    let tol = FEASIBLE * hi.abs().max(lo.abs());
    for basis in subsets(n, k) {
        let m = DMatrix::from_fn(k, k, |r, c| rows[r].0[basis[c]]);
        let hadamard: f64 = m.row_iter().map(|r| r.norm()).product();
        let lu = m.lu();
        let det = lu.determinant().abs();
        if det.is_nan() || det <= BASIS * hadamard {
            continue;
        }
        let others: Vec<usize> = (0..n).filter(|i| !basis.contains(i)).collect();
        for mask in 0u32..(1 << others.len()) {
            let mut w = vec![lo; n];
            for (j, &i) in others.iter().enumerate() {
                if mask >> j & 1 == 1 {
                    w[i] = hi;
                }
            }
            let rhs = DVector::from_fn(k, |r, _| {
                rows[r].1 - others.iter().map(|&i| rows[r].0[i] * w[i]).sum::<f64>()
            });
            let Some(x) = lu.solve(&rhs) else { continue };
            if x.iter().any(|v| !(*v >= lo - tol && *v <= hi + tol)) {
                continue;
            }
            for (c, &i) in basis.iter().enumerate() {
                w[i] = x[c];
            }
            if visit(&w).is_break() {
                return;
            }
        }
    }
}

/// max objective·w over {w ∈ [lo, hi]ⁿ : A w = b}, with its maximiser; `None` when the
/// set is empty.
pub fn maximise(
    objective: &[f64],
    a: &[Vec<f64>],
    b: &[f64],
    lo: f64,
    hi: f64,
) -> Option<(f64, Vec<f64>)> {
    let mut best: Option<(f64, Vec<f64>)> = None;
    basic_solutions(a, b, lo, hi, &mut |w| {
        let v: f64 = objective.iter().zip(w).map(|(c, x)| c * x).sum();
        if best.as_ref().is_none_or(|(bv, _)| v > *bv) {
            best = Some((v, w.to_vec()));
        }
        ControlFlow::Continue(())
    });
    best
}

/// True when {w ∈ [lo, hi]ⁿ : A w = b} is non-empty.
pub fn feasible(a: &[Vec<f64>], b: &[f64], lo: f64, hi: f64) -> bool {
    let mut found = false;
    basic_solutions(a, b, lo, hi, &mut |_| {
        found = true;
        ControlFlow::Break(())
    });
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knapsack_fills_by_ratio() {
        // Budget 2.5 over [0, 1]: the two best get 1, the third 0.5.
        let w = knapsack(&[3.0, 1.0, 2.0, -1.0], &[1.0; 4], 2.5, 0.0, 1.0);
        assert_eq!(w, vec![1.0, 0.5, 1.0, 0.0]);
        // A budget below n·lo... is not asked for; at exactly n·lo everything stays low.
        assert_eq!(
            knapsack(&[1.0, 2.0], &[1.0; 2], 0.0, 0.0, 1.0),
            vec![0.0, 0.0]
        );
    }

    #[test]
    fn enumeration_finds_the_lp_optimum_and_emptiness() {
        // max w0 − w1 on w ∈ [0, 1]³, w0 + w1 + w2 = 1.5: w = (1, 0, 0.5), value 1.
        let a = vec![vec![1.0, 1.0, 1.0]];
        let (v, w) = maximise(&[1.0, -1.0, 0.0], &a, &[1.5], 0.0, 1.0).unwrap();
        assert!(
            (v - 1.0).abs() < 1e-12 && (w[2] - 0.5).abs() < 1e-12,
            "{v} {w:?}"
        );
        assert!(feasible(&a, &[3.0], 0.0, 1.0));
        assert!(!feasible(&a, &[3.5], 0.0, 1.0));
        assert!(maximise(&[1.0, 0.0, 0.0], &a, &[-0.1], 0.0, 1.0).is_none());
    }
}

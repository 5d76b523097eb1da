//! quadspec's dense linear algebra (`quadspec::eigen`, on nalgebra) checked against
//! faer's solvers, an implementation that shares no code with it.
//!
//! Two backward-stable solvers cannot be asked to agree bit for bit, only within what
//! their backward errors allow. Each solver returns the exact answer for a matrix
//! A + E with
//!
//! $$ \lVert E \rVert_F \le c \, n \, \varepsilon \, \lVert A \rVert_F , $$
//!
//! c a modest constant ([`BACKWARD_ERROR_ULPS`]; Golub & Van Loan, *Matrix
//! Computations*, section 7.5.6 for the QR iteration, 8.6 for the SVD). What that moves:
//!
//! - **A simple eigenvalue** λ_k moves by at most ‖E‖₂ / s_k to first order
//!   (Wilkinson), with s_k = |y_kᵀ x_k| for the unit right and left eigenvectors
//!   ([`eigenvalue_conditions`]). Two solvers may then differ by the sum of their two
//!   moves.
//! - **Every eigenvalue of a diagonalisable A = X Λ X⁻¹** lies within κ₂(X) ‖E‖₂ of
//!   an exact one (Bauer–Fike), with no first-order proviso.
//! - **A singular value** moves by at most ‖E‖₂ (Weyl).
//!
//! A Jordan block is none of these: its eigenvalues split by about ‖E‖^{1/k}. The
//! model's only defective eigenvalue is 0, the integrator chains, and the crate
//! treats every |λ| below `quadspec::linearise::ZERO_POLE` as that zero, so the
//! checks here count those and compare the rest.

use faer::Mat;
use nalgebra::{Complex, DMatrix};

/// c in ‖E‖_F ≤ c n ε ‖A‖_F, the backward error allowed to each solver. The
/// Hessenberg–QR and bidiagonal–QR analyses give a low-degree polynomial in n times ε;
/// for the n ≤ 30 here that is a few n ε, and 16 leaves room for both solvers'
/// constants without hiding an error of a single digit.
pub const BACKWARD_ERROR_ULPS: f64 = 16.0;

/// The backward error allowed to one solver on an `n` × `n` (or max(m, n)) matrix of
/// Frobenius norm `norm`.
pub fn backward_error(n: usize, norm: f64) -> f64 {
    BACKWARD_ERROR_ULPS * n.max(1) as f64 * f64::EPSILON * norm
}

fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// faer's eigenvalues and right eigenvectors (unit 2-norm columns) of a real square
/// matrix.
pub fn faer_eigen(a: &DMatrix<f64>) -> (Vec<Complex<f64>>, DMatrix<Complex<f64>>) {
    let n = a.nrows();
    let evd = to_faer(a)
        .eigen()
        .expect("faer's eigen-decomposition converges on a finite matrix");
    let s = evd.S();
    let u = evd.U();
    let values = (0..n).map(|k| Complex::new(s[k].re, s[k].im)).collect();
    let mut vectors = DMatrix::from_fn(n, n, |i, j| Complex::new(u[(i, j)].re, u[(i, j)].im));
    for mut col in vectors.column_iter_mut() {
        let norm = col.norm();
        if norm > 0.0 {
            col /= Complex::new(norm, 0.0);
        }
    }
    (values, vectors)
}

/// faer's singular values, largest first.
pub fn faer_singular_values(m: &DMatrix<f64>) -> Vec<f64> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Vec::new();
    }
    let mut s = to_faer(m)
        .singular_values()
        .expect("faer's SVD converges on a finite matrix");
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// faer's full left singular factor U (rows × rows) and the min(rows, cols) singular
/// values, largest first: the reference for `quadspec::eigen::svd_left`.
pub fn faer_svd_left(m: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let (r, c) = m.shape();
    if r == 0 || c == 0 {
        return (DMatrix::identity(r, r), Vec::new());
    }
    let svd = to_faer(m)
        .svd()
        .expect("faer's SVD converges on a finite matrix");
    let u = svd.U();
    let s = svd.S().column_vector();
    (
        DMatrix::from_fn(r, r, |i, j| u[(i, j)]),
        (0..r.min(c)).map(|k| s[k]).collect(),
    )
}

/// The orthogonal staircase on (A, B) with faer's SVD, written apart from
/// `quadspec::linearise::controllability` (the same algorithm, none of its code):
/// the rank reached with singular values above `tol`, and each step's singular values.
pub fn faer_staircase(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> (usize, Vec<Vec<f64>>) {
    let n = a.nrows();
    let mut a = a.clone();
    let mut block = b.clone();
    let (mut reached, mut steps) = (0, Vec::new());
    while reached < n {
        let (u, s) = faer_svd_left(&block);
        let r = s.iter().filter(|x| **x > tol).count();
        steps.push(s);
        if r == 0 {
            break;
        }
        // Q = diag(I_reached, U); A ← Qᵀ A Q.
        let mut q = DMatrix::identity(n, n);
        q.view_mut((reached, reached), (n - reached, n - reached))
            .copy_from(&u);
        a = q.transpose() * a * &q;
        reached += r;
        if reached == n {
            break;
        }
        block = a
            .view((reached, reached - r), (n - reached, r))
            .into_owned();
    }
    (reached, steps)
}

/// Pairs of the two lists by nearest distance, closest pairs first (a greedy matching:
/// enough where the clusters are smaller than the gaps between them). Returns
/// (index in `a`, index in `b`, distance).
pub fn nearest_pairs(a: &[Complex<f64>], b: &[Complex<f64>]) -> Vec<(usize, usize, f64)> {
    let mut all: Vec<(usize, usize, f64)> = a
        .iter()
        .enumerate()
        .flat_map(|(i, x)| {
            b.iter()
                .enumerate()
                .map(move |(j, y)| (i, j, (x - y).norm()))
        })
        .collect();
    all.sort_by(|p, q| p.2.total_cmp(&q.2));
    let (mut used_a, mut used_b) = (vec![false; a.len()], vec![false; b.len()]);
    let mut pairs = Vec::with_capacity(a.len().min(b.len()));
    for (i, j, d) in all {
        if !used_a[i] && !used_b[j] {
            used_a[i] = true;
            used_b[j] = true;
            pairs.push((i, j, d));
        }
    }
    pairs
}

/// Each eigenvalue of `a` (faer's) with its Wilkinson condition 1 / s_k,
/// s_k = |zᵀ x_k|: x_k faer's unit right eigenvector of A, z the unit right
/// eigenvector of Aᵀ for the same λ (so zᵀ A = λ zᵀ, the left eigenvector). Infinite
/// where s_k is 0 (a defective λ).
pub fn eigenvalue_conditions(a: &DMatrix<f64>) -> Vec<(Complex<f64>, f64)> {
    let (values, right) = faer_eigen(a);
    let (left_values, left) = faer_eigen(&a.transpose());
    let mut out = vec![(Complex::new(0.0, 0.0), f64::INFINITY); values.len()];
    for (k, j, _) in nearest_pairs(&values, &left_values) {
        let s = (left.column(j).transpose() * right.column(k))[(0, 0)].norm();
        out[k] = (values[k], if s > 0.0 { 1.0 / s } else { f64::INFINITY });
    }
    out
}

/// One pair out of tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct Mismatch {
    /// The value checked.
    pub ours: Complex<f64>,
    /// The nearest reference value left for it.
    pub reference: Complex<f64>,
    /// |ours − reference|.
    pub distance: f64,
    /// The distance allowed.
    pub tolerance: f64,
}

/// Matches `ours` to `reference` (each reference value with its own tolerance) and
/// returns the pairs further apart than the reference's tolerance, and an error if
/// the two lists differ in length.
pub fn spectra_mismatches(
    ours: &[Complex<f64>],
    reference: &[(Complex<f64>, f64)],
) -> Result<Vec<Mismatch>, String> {
    if ours.len() != reference.len() {
        return Err(format!(
            "{} values against {} reference values",
            ours.len(),
            reference.len()
        ));
    }
    let values: Vec<Complex<f64>> = reference.iter().map(|r| r.0).collect();
    Ok(nearest_pairs(ours, &values)
        .into_iter()
        .filter(|&(_, j, d)| d.is_nan() || d > reference[j].1)
        .map(|(i, j, d)| Mismatch {
            ours: ours[i],
            reference: values[j],
            distance: d,
            tolerance: reference[j].1,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_pairs_takes_the_closest_first() {
        let c = |re: f64| Complex::new(re, 0.0);
        // 1.0 is nearest to 1.1, so 0.0 gets 2.0 even though 1.1 is nearer to it.
        let p = nearest_pairs(&[c(1.0), c(0.0)], &[c(2.0), c(1.1)]);
        assert_eq!(
            p.iter().map(|x| (x.0, x.1)).collect::<Vec<_>>(),
            [(0, 1), (1, 0)]
        );
    }

    #[test]
    fn a_shifted_value_is_a_mismatch_and_a_length_difference_an_error() {
        let c = |re: f64| Complex::new(re, 0.0);
        let reference = [(c(1.0), 1e-9), (c(-2.0), 1e-9)];
        assert!(
            spectra_mismatches(&[c(-2.0), c(1.0)], &reference)
                .unwrap()
                .is_empty()
        );
        let m = spectra_mismatches(&[c(-2.0), c(1.0 + 1e-8)], &reference).unwrap();
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].reference, c(1.0));
        assert!(spectra_mismatches(&[c(1.0)], &reference).is_err());
        // A NaN is never within tolerance.
        assert_eq!(
            spectra_mismatches(&[c(f64::NAN), c(1.0)], &reference)
                .unwrap()
                .len(),
            1
        );
    }

    #[test]
    fn a_jordan_block_has_an_infinite_or_huge_condition() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        assert!(eigenvalue_conditions(&a).iter().all(|(_, k)| *k > 1e7));
        let d = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]);
        assert!(
            eigenvalue_conditions(&d)
                .iter()
                .all(|(_, k)| (*k - 1.0).abs() < 1e-12)
        );
    }
}

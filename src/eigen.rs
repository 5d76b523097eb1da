//! Dense eigen-decomposition and singular values of small matrices: faer's solvers
//! behind a thin typed wrapper, so that the rest of the crate sees nalgebra types and
//! this crate's errors only.
//!
//! - [`eigen`]: the eigenvalues λ_k (complex) and unit eigenvectors v_k of a real
//!   square matrix A, with the relative residual ‖A v_k − λ_k v_k‖ / ‖A‖_F of each
//!   pair, so that a caller can check the decomposition instead of trusting it.
//! - [`singular_values`] and [`svd_left`]: σ_1 ≥ … ≥ σ_min(m, n) ≥ 0 of a real
//!   matrix (and its full left factor U), and [`rank`] from them with the tolerance
//!   of [`rank_tolerance`] (LAPACK's and NumPy's convention: max(m, n) · ε · σ_1).
//!
//! # How
//!
//! **Eigenvalues and eigenvectors** come from faer's real-input eigen-decomposition:
//! Hessenberg reduction, Francis' implicit double-shift QR to the real Schur form
//! A = Q T Qᵀ, and eigenvectors by back-substitution in T. The QR iteration is
//! backward stable: the computed λ are the exact eigenvalues of A + E with
//! ‖E‖ a modest multiple of n ε ‖A‖ (Golub & Van Loan, *Matrix Computations*,
//! section 7.5.6). A defective λ (a Jordan block, as the integrator chains of a hover
//! model are) has one eigenvector, and what the back-substitution returns for the
//! others of its block is reported with its residual, which is the honest measure.
//!
//! **Singular values and the left factor** come from faer's SVD (bidiagonalisation,
//! then a divide-and-conquer or QR iteration on the bidiagonal), also backward
//! stable: each σ_k is within ‖E‖₂ of the exact one (Weyl).
//!
//! Non-finite entries are refused first with [`Error::InvalidValue`] (faer would
//! otherwise return NaN or not converge); a decomposition faer reports as not
//! converged is an [`Error::Numerical`]. The eigenvalues and singular values are
//! checked against nalgebra's Schur form and SVD, an implementation that shares no
//! code with faer, by the property suite `properties/agreement.rs`.

use crate::error::{Error, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// The eigen-decomposition of a real square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen {
    /// λ_k, in faer's order (that of the real Schur form's diagonal).
    pub values: Vec<Complex<f64>>,
    /// Column k is v_k, scaled to unit 2-norm.
    pub vectors: DMatrix<Complex<f64>>,
    /// ‖A v_k − λ_k v_k‖ / ‖A‖_F per pair (0 for the zero matrix).
    pub residuals: Vec<f64>,
}

fn check_finite(what: &str, m: &DMatrix<f64>) -> Result<()> {
    match m.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(Error::invalid(
            format!("{what}[{}, {}]", k % m.nrows(), k / m.nrows()),
            m[k],
            "matrix entries must be finite",
        )),
        None => Ok(()),
    }
}

fn numerical(routine: &'static str, reason: String) -> Error {
    Error::Numerical { routine, reason }
}

fn to_faer(m: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Eigenvalues and unit eigenvectors of the square matrix `a` (faer's real-input
/// solver, see the module docs), with the residual of each pair.
///
/// ```
/// use nalgebra::DMatrix;
/// // The generator of a rotation at 3 rad/s: λ = ±3 i.
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, -3.0, 3.0, 0.0]);
/// let e = quadspec::eigen::eigen(&a)?;
/// assert!(e.values.iter().all(|z| z.re.abs() < 1e-14 && (z.im.abs() - 3.0).abs() < 1e-14));
/// assert!(e.residuals.iter().all(|r| *r < 1e-14));
/// # Ok::<(), quadspec::Error>(())
/// ```
pub fn eigen(a: &DMatrix<f64>) -> Result<Eigen> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(Error::invalid(
            "matrix",
            format!("{}×{}", n, a.ncols()),
            "eigenvalues need a square matrix",
        ));
    }
    check_finite("A", a)?;
    if n == 0 {
        return Ok(Eigen {
            values: Vec::new(),
            vectors: DMatrix::zeros(0, 0),
            residuals: Vec::new(),
        });
    }
    let evd = to_faer(a)
        .eigen()
        .map_err(|e| numerical("eigen-decomposition", format!("faer: {e:?}")))?;
    let (s, u) = (evd.S(), evd.U());
    let values: Vec<Complex<f64>> = (0..n).map(|k| Complex::new(s[k].re, s[k].im)).collect();
    if values
        .iter()
        .any(|z| !z.re.is_finite() || !z.im.is_finite())
    {
        return Err(numerical(
            "eigen-decomposition",
            "non-finite eigenvalue".into(),
        ));
    }
    let mut vectors = DMatrix::from_fn(n, n, |i, j| Complex::new(u[(i, j)].re, u[(i, j)].im));
    let ac = a.map(|v| Complex::new(v, 0.0));
    let scale = a.norm();
    let mut residuals = Vec::with_capacity(n);
    for (k, lambda) in values.iter().enumerate() {
        let norm = vectors.column(k).norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(numerical(
                "eigen-decomposition",
                format!(
                    "eigenvector {k} (λ = {} {:+} i) has norm {norm}",
                    lambda.re, lambda.im
                ),
            ));
        }
        vectors.column_mut(k).unscale_mut(norm);
        let v: DVector<Complex<f64>> = vectors.column(k).into_owned();
        let r = (&ac * &v - &v * *lambda).norm();
        residuals.push(if scale > 0.0 { r / scale } else { r });
    }
    Ok(Eigen {
        values,
        vectors,
        residuals,
    })
}

/// The singular values of `m`, largest first (faer's SVD).
///
/// ```
/// use nalgebra::DMatrix;
/// let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]); // rank 1
/// let s = quadspec::eigen::singular_values(&m)?;
/// let tol = quadspec::eigen::rank_tolerance(2, 2, s[0]);
/// assert_eq!(quadspec::eigen::rank(&s, tol), 1);
/// assert!((s[0] - 5.0).abs() < 1e-14);
/// # Ok::<(), quadspec::Error>(())
/// ```
pub fn singular_values(m: &DMatrix<f64>) -> Result<Vec<f64>> {
    check_finite("M", m)?;
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(Vec::new());
    }
    let mut s = to_faer(m)
        .singular_values()
        .map_err(|e| numerical("singular value decomposition", format!("faer: {e:?}")))?;
    s.sort_by(|a, b| b.total_cmp(a));
    Ok(s)
}

/// The full SVD's left side for `m` (rows × cols): U (rows × rows, orthogonal) and the
/// min(rows, cols) singular values, largest first, column k of U belonging to σ_k
/// (faer's SVD, whose order is non-increasing; checked here).
pub fn svd_left(m: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>)> {
    check_finite("M", m)?;
    let (r, c) = m.shape();
    if r == 0 || c == 0 {
        return Ok((DMatrix::identity(r, r), Vec::new()));
    }
    let svd = to_faer(m)
        .svd()
        .map_err(|e| numerical("singular value decomposition", format!("faer: {e:?}")))?;
    let u = svd.U();
    let s = svd.S().column_vector();
    let sv: Vec<f64> = (0..r.min(c)).map(|k| s[k]).collect();
    if sv.windows(2).any(|w| w[0] < w[1]) {
        return Err(numerical(
            "singular value decomposition",
            "singular values not in non-increasing order".into(),
        ));
    }
    Ok((DMatrix::from_fn(r, r, |i, j| u[(i, j)]), sv))
}

/// The rank tolerance for an `rows` × `cols` matrix with largest singular value
/// `sigma_max`: max(rows, cols) · ε · σ_1 (LAPACK/NumPy's `matrix_rank` default).
pub fn rank_tolerance(rows: usize, cols: usize, sigma_max: f64) -> f64 {
    rows.max(cols) as f64 * f64::EPSILON * sigma_max
}

/// The number of singular values above `tol`.
pub fn rank(singular_values: &[f64], tol: f64) -> usize {
    singular_values.iter().filter(|s| **s > tol).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_generator_has_imaginary_pair() {
        // [[0, −w], [w, 0]] has eigenvalues ±i w.
        let w = 3.0;
        let a = DMatrix::from_row_slice(2, 2, &[0.0, -w, w, 0.0]);
        let e = eigen(&a).unwrap();
        let mut im: Vec<f64> = e.values.iter().map(|z| z.im).collect();
        im.sort_by(f64::total_cmp);
        assert!((im[0] + w).abs() < 1e-14 && (im[1] - w).abs() < 1e-14);
        assert!(e.values.iter().all(|z| z.re.abs() < 1e-14));
        assert!(e.residuals.iter().all(|r| *r < 1e-14));
    }

    #[test]
    fn singular_values_of_diagonal_and_rank() {
        let m = DMatrix::from_row_slice(3, 2, &[2.0, 0.0, 0.0, -5.0, 0.0, 0.0]);
        let s = singular_values(&m).unwrap();
        assert_eq!(s.len(), 2);
        assert!((s[0] - 5.0).abs() < 1e-14 && (s[1] - 2.0).abs() < 1e-14);
        let z = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        let s = singular_values(&z).unwrap();
        assert_eq!(rank(&s, rank_tolerance(2, 2, s[0])), 1);
        let (u, sv) = svd_left(&m).unwrap();
        let only = singular_values(&m).unwrap();
        assert!(sv.iter().zip(&only).all(|(a, b)| (a - b).abs() < 1e-14));
        let ortho = (u.transpose() * &u - DMatrix::identity(3, 3)).amax();
        assert!(ortho < 1e-14 && u.nrows() == 3);
        // column 0 of U is ±e_2 (σ = 5 comes from row 1)
        assert!((u[(1, 0)].abs() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn a_jordan_block_returns_its_one_eigenvector() {
        // The nilpotent shift (ones above the diagonal), as a hover model's
        // integrator chains are: λ = 0 six times and e_0 the only eigenvector.
        let n = 6;
        let a = DMatrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        let e = eigen(&a).unwrap();
        assert!(e.values.iter().all(|z| z.norm() == 0.0), "{:?}", e.values);
        for k in 0..n {
            assert!(
                (e.vectors[(0, k)].norm() - 1.0).abs() < 1e-12,
                "{}",
                e.vectors
            );
            assert!(e.residuals[k] < 1e-12, "{:?}", e.residuals);
        }
    }

    #[test]
    fn a_cyclic_permutation_has_the_roots_of_unity() {
        // A classic matrix for shifted QR: its eigenvalues are the n-th roots of unity,
        // and the ones vector is an eigenvector (λ = 1), so a start vector of ones
        // would be orthogonal to all the others.
        let n = 5;
        let a = DMatrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
        let e = eigen(&a).unwrap();
        for z in &e.values {
            // |λ| = 1 and λ^n = 1, to the backward error n ε ‖A‖ times a few.
            assert!((z.norm() - 1.0).abs() < 1e-13, "{z}");
            assert!(
                (z.powu(n as u32) - Complex::new(1.0, 0.0)).norm() < 1e-12,
                "{z}"
            );
        }
        assert!(e.residuals.iter().all(|r| *r < 1e-13), "{:?}", e.residuals);
        let mut args: Vec<f64> = e.values.iter().map(|z| z.arg()).collect();
        args.sort_by(f64::total_cmp);
        assert!(
            args.windows(2).all(|w| w[1] - w[0] > 1.0),
            "distinct roots: {args:?}"
        );
    }

    #[test]
    fn a_tall_matrix_gets_a_square_orthogonal_u() {
        let m = DMatrix::from_row_slice(4, 2, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        let (u, s) = svd_left(&m).unwrap();
        assert_eq!((u.nrows(), u.ncols(), s.len()), (4, 4, 2));
        assert!((u.transpose() * &u - DMatrix::identity(4, 4)).amax() < 1e-14);
        // Uᵀ M has rows σ_k vᵀ_k: row norms σ_1, σ_2, then zeros.
        let ut_m = u.transpose() * &m;
        for k in 0..4 {
            let want = s.get(k).copied().unwrap_or(0.0);
            assert!((ut_m.row(k).norm() - want).abs() < 1e-13 * s[0], "row {k}");
        }
        assert!(s[0] > s[1] && s[1] > 0.0);
    }

    /// Row k of Uᵀ M has norm σ_k (0 past min(rows, cols)), and U is orthogonal.
    fn assert_left_factor(m: &DMatrix<f64>) {
        let (u, s) = svd_left(m).unwrap();
        let r = m.nrows();
        assert!((u.transpose() * &u - DMatrix::identity(r, r)).amax() < 1e-14);
        let rows = u.transpose() * m;
        // Backward error of a few n ε ‖M‖ per row.
        let tol = 1e-14 * m.norm().max(1.0);
        for k in 0..r {
            let want = s.get(k).copied().unwrap_or(0.0);
            assert!(
                (rows.row(k).norm() - want).abs() < tol,
                "row {k}: {rows} σ {s:?}"
            );
        }
        assert!(s.windows(2).all(|w| w[0] >= w[1]), "{s:?}");
        let only = singular_values(m).unwrap();
        assert!(
            s.iter().zip(&only).all(|(a, b)| (a - b).abs() < tol),
            "{s:?} {only:?}"
        );
    }

    #[test]
    fn rank_deficient_matrices_get_their_left_singular_vectors() {
        // Rank 2 of 4 rows and 5 columns, and a single column: shapes where a
        // bidiagonal QR's left vectors can miss their singular values.
        let p = DMatrix::from_row_slice(4, 2, &[1.0, -2.0, 0.5, 3.0, -1.5, 0.25, 2.0, 1.0]);
        let q =
            DMatrix::from_row_slice(2, 5, &[1.0, 0.0, -3.0, 2.0, 0.5, -1.0, 4.0, 0.0, 1.0, 2.0]);
        let m = &p * &q;
        assert_left_factor(&m);
        assert_eq!(rank(&singular_values(&m).unwrap(), 1e-10), 2);
        assert_left_factor(&m.transpose());
        assert_left_factor(&DMatrix::from_column_slice(3, 1, &[9.6, -3.8, 4.3]));
        assert_left_factor(&DMatrix::from_row_slice(1, 3, &[9.6, -3.8, 4.3]));
        // A zero row and a zero matrix: nothing to rotate.
        assert_left_factor(&DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 2.0]));
        assert_left_factor(&DMatrix::zeros(3, 2));
    }

    #[test]
    fn non_finite_is_bad_input() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
        let e = eigen(&a).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("A[0, 1]"), "{e}");
        assert!(eigen(&DMatrix::zeros(2, 3)).is_err());
    }
}

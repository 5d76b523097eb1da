//! Dense eigen-decomposition and singular values of small matrices, on nalgebra, behind
//! a few functions that check what they return.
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
//! **Eigenvalues** come from the real Schur form A = Q T Qᵀ (Hessenberg reduction,
//! then Francis' implicit double-shift QR; `nalgebra::linalg::Schur`). T is
//! quasi-triangular: a 1×1 block is a real eigenvalue, exactly real, and a 2×2 block a
//! complex pair, exactly conjugate. Both solvers are backward stable: the computed λ
//! are the exact eigenvalues of A + E with ‖E‖ a modest multiple of n ε ‖A‖.
//!
//! **Eigenvectors** come from inverse iteration: for each λ, solve
//! (A − σ I) w = v with σ = λ + δ, then v ← w / ‖w‖. Writing v in the eigenbasis,
//! v = Σ c_j x_j, one step gives Σ c_j x_j / (λ_j − σ): the wanted component grows by
//! 1/δ against 1/|λ_j − σ| for the others, so with δ at round-off scale one step
//! leaves v along x_k to working precision and a second removes what the first
//! solve's own rounding added ([`INVERSE_ITERATION_STEPS`]). δ =
//! [`SHIFT_OFFSET_ULPS`] · ε · ‖A‖_F moves σ off λ by about what rounding already
//! has, so that A − σ I is not exactly singular for the LU; a solve that still meets
//! a zero pivot is tried again with δ a thousand times larger
//! ([`SHIFT_RETRIES`]). The start vector has distinct, irregular entries, so that no
//! symmetry of A makes it orthogonal to the vector sought. A defective λ (a Jordan
//! block, as the integrator chains of a hover model are) has one eigenvector, and
//! every λ of the block returns it, with the small residual that a defective pair
//! allows.
//!
//! **Singular values and left singular vectors** come from one-sided Jacobi (Hestenes'
//! method) on the rows of M: plane rotations from the left, accumulated into an
//! orthogonal U, until the rows of Uᵀ M are mutually orthogonal; their norms are the
//! singular values. It returns the full square U for a matrix of any shape, needs no
//! bidiagonal form, and is at least as accurate as the QR route (Demmel & Veselić,
//! 1992), which matters where the staircase splits a rank-deficient block into the
//! part a singular value reaches and the rest. nalgebra's own SVD is not used: on
//! rank-deficient matrices its left vectors can miss their singular values (a row of
//! Uᵀ M 13 % of σ_1 away from σ_k, found by comparing with faer).
//!
//! Both iterations are capped ([`schur_iteration_cap`], [`JACOBI_MAX_SWEEPS`], at
//! LAPACK's limits), and a run past the cap is an [`Error::Numerical`] rather than a
//! loop without end. Non-finite entries are refused first with
//! [`Error::InvalidValue`]: neither iteration converges on them.
//!
//! An independent check: the workspace crate in `tests/oracle` compares every
//! function here with faer's solvers on the model's own state matrices and on
//! random ones.

use crate::error::{Error, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// Steps of inverse iteration per eigenvalue. One step leaves v along the
/// eigenvector to working precision when the shift is at round-off distance from λ
/// (see the module docs); the second removes the rounding of the first solve.
pub const INVERSE_ITERATION_STEPS: usize = 2;

/// The shift's offset from λ, in units of ε ‖A‖_F: a few dozen ulps, the size of the
/// backward error the Schur iteration already leaves in λ, so moving σ by it costs
/// no accuracy and keeps the LU off an exact zero pivot.
pub const SHIFT_OFFSET_ULPS: f64 = 64.0;

/// Times the offset is multiplied by 1000 when the LU still meets a zero pivot,
/// before the eigenvector is given up as a numerical failure.
pub const SHIFT_RETRIES: usize = 3;

/// The Schur iteration's deflation threshold: a subdiagonal entry of T below ε times
/// its neighbours on the diagonal is set to zero (the standard criterion; LAPACK's
/// `dlahqr` uses the same).
const SCHUR_EPS: f64 = f64::EPSILON;

/// Rotate two rows in one-sided Jacobi when |x · y| exceeds this times ‖x‖ ‖y‖ per
/// entry of the rows: the rounding of a dot product of c entries is about c ε ‖x‖ ‖y‖,
/// so below it x · y is noise and the pair is orthogonal to working precision.
const JACOBI_TOL_PER_ENTRY: f64 = f64::EPSILON;

/// One-sided Jacobi's cap on sweeps (LAPACK's `dgesvj` allows 30): convergence is
/// quadratic once the rows are nearly orthogonal, and matrices of this crate's size
/// take 5 to 10.
pub const JACOBI_MAX_SWEEPS: usize = 30;

/// The Schur iteration's cap for an n × n matrix: LAPACK's `dlahqr` allows
/// 30 · max(10, n) QR sweeps; Francis' iteration takes two to four per eigenvalue.
pub fn schur_iteration_cap(n: usize) -> usize {
    30 * n.max(10)
}

/// The eigen-decomposition of a real square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen {
    /// λ_k, in the order of the Schur form's diagonal.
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

/// The start vector of inverse iteration: entries 1 + frac(k φ) for the golden ratio
/// φ, all distinct and in [1, 2), scaled to unit norm. No entry is zero and no two
/// are equal, so no symmetry of A makes it orthogonal to an eigenvector.
fn start_vector(n: usize) -> DVector<Complex<f64>> {
    const PHI: f64 = 0.618_033_988_749_894_9;
    let v = DVector::from_fn(n, |k, _| {
        let x = k as f64 * PHI;
        Complex::new(1.0 + (x - x.floor()), 0.0)
    });
    let norm = v.norm();
    v / Complex::new(norm, 0.0)
}

/// The unit eigenvector of `ac` (A as complex) for the eigenvalue `lambda`, by inverse
/// iteration with the shift λ + δ, δ = [`SHIFT_OFFSET_ULPS`] · ε · `scale`.
fn eigenvector(
    ac: &DMatrix<Complex<f64>>,
    lambda: Complex<f64>,
    scale: f64,
) -> Result<DVector<Complex<f64>>> {
    let n = ac.nrows();
    let mut offset = SHIFT_OFFSET_ULPS * f64::EPSILON * scale.max(f64::MIN_POSITIVE);
    for _ in 0..=SHIFT_RETRIES {
        let shift = lambda + Complex::new(offset, 0.0);
        let lu = (ac - DMatrix::<Complex<f64>>::identity(n, n) * shift).lu();
        let mut v = start_vector(n);
        let mut solved = true;
        for _ in 0..INVERSE_ITERATION_STEPS {
            match lu.solve(&v).map(|w| (w.norm(), w)) {
                Some((norm, w)) if norm.is_finite() && norm > 0.0 => {
                    v = w / Complex::new(norm, 0.0);
                }
                _ => {
                    solved = false;
                    break;
                }
            }
        }
        if solved {
            return Ok(v);
        }
        offset *= 1e3;
    }
    Err(numerical(
        "eigen-decomposition",
        format!(
            "inverse iteration for λ = {} {:+} i met a singular A − σI at every shift tried",
            lambda.re, lambda.im
        ),
    ))
}

/// Eigenvalues and unit eigenvectors of the square matrix `a` (the real Schur form
/// and inverse iteration, see the module docs), with the residual of each pair.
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
    let cap = schur_iteration_cap(n);
    let schur = nalgebra::linalg::Schur::try_new(a.clone(), SCHUR_EPS, cap).ok_or_else(|| {
        numerical(
            "eigen-decomposition",
            format!("the Schur iteration did not converge in {cap} sweeps"),
        )
    })?;
    let values: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    if values
        .iter()
        .any(|z| !z.re.is_finite() || !z.im.is_finite())
    {
        return Err(numerical(
            "eigen-decomposition",
            "non-finite eigenvalue".into(),
        ));
    }
    let ac = a.map(|v| Complex::new(v, 0.0));
    let scale = a.norm();
    let mut vectors = DMatrix::zeros(n, n);
    let mut residuals = Vec::with_capacity(n);
    for (k, lambda) in values.iter().enumerate() {
        let v = eigenvector(&ac, *lambda, scale)?;
        let r = (&ac * &v - &v * *lambda).norm();
        residuals.push(if scale > 0.0 { r / scale } else { r });
        vectors.set_column(k, &v);
    }
    Ok(Eigen {
        values,
        vectors,
        residuals,
    })
}

/// One-sided Jacobi on the rows of `m` (r × c): plane rotations of row pairs until
/// every pair is orthogonal (a row at round-off size counting as zero), accumulated
/// into U (r × r, orthogonal), so that the rows of W = Uᵀ M are mutually orthogonal;
/// then sorted by row norm, largest first. Row k
/// of W is σ_k v_kᵀ: its norm is the k-th singular value (0 past min(r, c)), and column
/// k of U the left singular vector.
///
/// The rotation of rows x, y with a = ‖x‖², b = ‖y‖², g = x · y: x ← c x − s y,
/// y ← s x + c y makes them orthogonal when t = s / c solves t² + 2ζ t − 1 = 0,
/// ζ = (b − a) / (2g); the smaller root t = sign ζ / (|ζ| + √(1 + ζ²)) turns by at most
/// 45°, the choice that converges (Golub & Van Loan, section 8.6.3).
fn jacobi_rows(m: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>)> {
    let (r, c) = m.shape();
    let mut w = m.clone();
    // Uᵀ: each rotation G of W's rows (W ← G W) is also G Uᵀ.
    let mut ut = DMatrix::<f64>::identity(r, r);
    let tol = JACOBI_TOL_PER_ENTRY * c.max(1) as f64;
    // A row of norm below tol ‖M‖_F is zero to working precision: each rotation
    // against a large row writes rounding of that size into it, so it cannot be made
    // orthogonal to it, and it is left as it is (its norm, the singular value, is
    // round-off either way).
    let floor = (tol * m.norm()).powi(2);
    let rotate = |x: &mut DMatrix<f64>, i: usize, j: usize, cs: f64, sn: f64| {
        for k in 0..x.ncols() {
            let (xi, xj) = (x[(i, k)], x[(j, k)]);
            x[(i, k)] = cs * xi - sn * xj;
            x[(j, k)] = sn * xi + cs * xj;
        }
    };
    let mut converged = false;
    for _ in 0..JACOBI_MAX_SWEEPS {
        let mut rotated = false;
        for i in 0..r {
            for j in i + 1..r {
                let a = w.row(i).norm_squared();
                let b = w.row(j).norm_squared();
                let g = w.row(i).dot(&w.row(j));
                if a.min(b) <= floor || g.abs() <= tol * (a * b).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (b - a) / (2.0 * g);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let cs = 1.0 / (1.0 + t * t).sqrt();
                let sn = cs * t;
                rotate(&mut w, i, j, cs, sn);
                rotate(&mut ut, i, j, cs, sn);
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(numerical(
            "singular value decomposition",
            format!("one-sided Jacobi did not converge in {JACOBI_MAX_SWEEPS} sweeps"),
        ));
    }
    let norms: Vec<f64> = (0..r).map(|k| w.row(k).norm()).collect();
    let mut order: Vec<usize> = (0..r).collect();
    order.sort_by(|&p, &q| norms[q].total_cmp(&norms[p]));
    let sorted_u = DMatrix::from_fn(r, r, |i, k| ut[(order[k], i)]);
    Ok((sorted_u, order.iter().map(|&k| norms[k]).collect()))
}

/// The singular values of `m`, largest first (one-sided Jacobi on the shorter side's
/// vectors, see [`svd_left`]).
pub fn singular_values(m: &DMatrix<f64>) -> Result<Vec<f64>> {
    check_finite("M", m)?;
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(Vec::new());
    }
    let (_, s) = if m.nrows() <= m.ncols() {
        jacobi_rows(m)?
    } else {
        jacobi_rows(&m.transpose())?
    };
    Ok(s)
}

/// The full SVD's left side for `m` (rows × cols): U (rows × rows, orthogonal) and the
/// min(rows, cols) singular values, largest first, column k of U belonging to σ_k
/// (one-sided Jacobi on the rows, module docs).
pub fn svd_left(m: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>)> {
    check_finite("M", m)?;
    let (r, c) = m.shape();
    if r == 0 || c == 0 {
        return Ok((DMatrix::identity(r, r), Vec::new()));
    }
    let (u, mut s) = jacobi_rows(m)?;
    s.truncate(r.min(c));
    Ok((u, s))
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
    fn the_start_vector_has_distinct_nonzero_entries_and_unit_norm() {
        let v = start_vector(12);
        assert!((v.norm() - 1.0).abs() < 1e-15);
        let mut re: Vec<f64> = v.iter().map(|z| z.re).collect();
        assert!(re.iter().all(|x| *x > 0.0) && v.iter().all(|z| z.im == 0.0));
        re.sort_by(f64::total_cmp);
        assert!(re.windows(2).all(|w| w[1] > w[0]), "{re:?}");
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

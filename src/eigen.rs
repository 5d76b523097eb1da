//! Dense eigen-decomposition and singular values of small matrices, with faer behind
//! two functions so that the rest of the crate sees nalgebra types only.
//!
//! - [`eigen`]: the eigenvalues λ_k (complex) and unit eigenvectors v_k of a real
//!   square matrix A, with the relative residual ‖A v_k − λ_k v_k‖ / ‖A‖_F of each
//!   pair, so that a caller can check the decomposition instead of trusting it.
//! - [`singular_values`]: σ_1 ≥ … ≥ σ_min(m, n) ≥ 0 of a real matrix, and [`rank`]
//!   from them with the tolerance of [`rank_tolerance`] (LAPACK's and NumPy's
//!   convention: max(m, n) · ε · σ_1).
//!
//! Both reject non-finite entries with [`Error::InvalidValue`] (faer would otherwise
//! return NaN or not converge) and report a non-converged decomposition as
//! [`Error::Numerical`].

use crate::error::{Error, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// The eigen-decomposition of a real square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen {
    /// λ_k, in faer's order.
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

fn to_faer(m: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Eigenvalues and unit eigenvectors of the square matrix `a` (faer's real-input
/// Schur-based solver), with the residual of each pair.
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
    let evd = to_faer(a).eigen().map_err(|e| Error::Numerical {
        routine: "eigen-decomposition",
        reason: format!("{e:?}"),
    })?;
    let s = evd.S();
    let u = evd.U();
    let values: Vec<Complex<f64>> = (0..n)
        .map(|k| {
            let z = s[k];
            Complex::new(z.re, z.im)
        })
        .collect();
    let mut vectors = DMatrix::from_fn(n, n, |i, j| {
        let z = u[(i, j)];
        Complex::new(z.re, z.im)
    });
    let ac = a.map(|v| Complex::new(v, 0.0));
    let scale = a.norm();
    let mut residuals = Vec::with_capacity(n);
    for (k, lambda) in values.iter().enumerate() {
        let norm = vectors.column(k).norm();
        if norm > 0.0 {
            let mut col = vectors.column_mut(k);
            col /= Complex::new(norm, 0.0);
        }
        let v: DVector<Complex<f64>> = vectors.column(k).into_owned();
        let r = (&ac * &v - &v * *lambda).norm();
        residuals.push(if scale > 0.0 { r / scale } else { r });
    }
    if values
        .iter()
        .any(|z| !z.re.is_finite() || !z.im.is_finite())
    {
        return Err(Error::Numerical {
            routine: "eigen-decomposition",
            reason: "non-finite eigenvalue".into(),
        });
    }
    Ok(Eigen {
        values,
        vectors,
        residuals,
    })
}

/// The singular values of `m`, largest first (faer's SVD).
pub fn singular_values(m: &DMatrix<f64>) -> Result<Vec<f64>> {
    check_finite("M", m)?;
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(Vec::new());
    }
    let mut s = to_faer(m).singular_values().map_err(|e| Error::Numerical {
        routine: "singular value decomposition",
        reason: format!("{e:?}"),
    })?;
    s.sort_by(|a, b| b.total_cmp(a));
    Ok(s)
}

/// The full SVD of `m`: the left singular vectors U (rows × rows, orthogonal) and the
/// singular values, largest first (faer's order, which is non-increasing).
pub fn svd_left(m: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>)> {
    check_finite("M", m)?;
    let (r, c) = m.shape();
    if r == 0 || c == 0 {
        return Ok((DMatrix::identity(r, r), Vec::new()));
    }
    let svd = to_faer(m).svd().map_err(|e| Error::Numerical {
        routine: "singular value decomposition",
        reason: format!("{e:?}"),
    })?;
    let u = svd.U();
    let s = svd.S().column_vector();
    let sv: Vec<f64> = (0..r.min(c)).map(|k| s[k]).collect();
    if sv.windows(2).any(|w| w[0] < w[1]) {
        return Err(Error::Numerical {
            routine: "singular value decomposition",
            reason: "singular values not in non-increasing order".into(),
        });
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
    fn non_finite_is_bad_input() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
        let e = eigen(&a).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("A[0, 1]"), "{e}");
        assert!(eigen(&DMatrix::zeros(2, 3)).is_err());
    }
}

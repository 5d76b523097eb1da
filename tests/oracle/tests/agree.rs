//! quadspec's eigenvalues and singular values against faer's, on the model's own state
//! matrices and on random ones, within the bounds derived in the crate's docs.

use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;
use quadspec::dynamics::Model;
use quadspec::eigen;
use quadspec::frame::Frame;
use quadspec::linearise::{self, LinSpec, TrimKind, ZERO_POLE};
use quadspec_oracle::{
    backward_error, eigenvalue_conditions, faer_eigen, faer_singular_values, faer_staircase,
    spectra_mismatches,
};

/// The linearisations the audit and the CLI compute: every frame and model, at hover
/// and in forward flight (3 m/s, and 5 m/s at 30°), open and closed loop.
fn model_linearisations() -> Vec<(String, linearise::Linearisation)> {
    let trims = [
        TrimKind::Hover,
        TrimKind::Forward {
            speed: 3.0,
            heading: 0.0,
        },
        TrimKind::Forward {
            speed: 5.0,
            heading: 30f64.to_radians(),
        },
    ];
    let mut out = Vec::new();
    for frame in Frame::ALL {
        for model in Model::ALL {
            for trim in trims {
                for closed_loop in [false, true] {
                    let mut spec = LinSpec::new(frame, model);
                    spec.trim = trim;
                    spec.closed_loop = closed_loop;
                    let name = format!("{frame:?} {model:?} {trim} closed_loop={closed_loop}");
                    let lin = linearise::linearise(&spec).unwrap_or_else(|e| panic!("{name}: {e}"));
                    out.push((name, lin));
                }
            }
        }
    }
    out
}

/// faer's eigenvalues of `a` with |λ| ≥ `ZERO_POLE`, each with the sum of the two
/// solvers' first-order moves, 2 ‖E‖ / s_k (crate docs), as its tolerance.
fn nonzero_reference(a: &DMatrix<f64>) -> Vec<(Complex<f64>, f64)> {
    let e = backward_error(a.nrows(), a.norm());
    eigenvalue_conditions(a)
        .into_iter()
        .filter(|(z, _)| z.norm() >= ZERO_POLE)
        .map(|(z, cond)| (z, 2.0 * e * cond))
        .collect()
}

/// The eigenvalues in `ours` (the crate's) with |λ| ≥ `ZERO_POLE`.
fn nonzero_ours(ours: &eigen::Eigen) -> Vec<Complex<f64>> {
    ours.values
        .iter()
        .copied()
        .filter(|z| z.norm() >= ZERO_POLE)
        .collect()
}

/// The checks on one state matrix: the same number of poles under `ZERO_POLE` in
/// both solvers, and every other eigenvalue within its [`nonzero_reference`] tolerance.
fn check_eigenvalues(name: &str, a: &DMatrix<f64>) {
    let ours = eigen::eigen(a).unwrap_or_else(|e| panic!("{name}: {e}"));
    let reference = nonzero_reference(a);
    let nonzero = nonzero_ours(&ours);
    let bad = spectra_mismatches(&nonzero, &reference).unwrap_or_else(|m| {
        panic!(
            "{name}: poles with |λ| ≥ ZERO_POLE: {m}; ours {:?}",
            ours.values
        )
    });
    assert!(bad.is_empty(), "{name}: {bad:#?}");
}

/// Weyl: each singular value within 2 ‖E‖₂ of faer's.
fn check_singular_values(name: &str, m: &DMatrix<f64>) {
    let ours = eigen::singular_values(m).unwrap_or_else(|e| panic!("{name}: {e}"));
    let theirs = faer_singular_values(m);
    let tol = 2.0 * backward_error(m.nrows().max(m.ncols()), m.norm());
    assert_eq!(ours.len(), theirs.len(), "{name}");
    for (k, (s, t)) in ours.iter().zip(&theirs).enumerate() {
        assert!(
            (s - t).abs() <= tol,
            "{name}: σ_{k} {s} against faer's {t} (tol {tol:e})"
        );
    }
    // The full left factor: orthogonal, and Uᵀ M has row k of norm σ_k.
    let (u, sv) = eigen::svd_left(m).unwrap_or_else(|e| panic!("{name}: {e}"));
    let r = m.nrows();
    let ortho = (u.transpose() * &u - DMatrix::identity(r, r)).amax();
    assert!(
        ortho <= backward_error(r, 1.0),
        "{name}: UᵀU − I = {ortho:e}"
    );
    let rows = u.transpose() * m;
    for k in 0..r {
        let want = sv.get(k).copied().unwrap_or(0.0);
        let got = rows.row(k).norm();
        assert!(
            (got - want).abs() <= tol,
            "{name}: ‖(UᵀM)_{k}‖ = {got}, σ = {want}"
        );
    }
}

#[test]
fn the_models_poles_agree_with_faers() {
    let lins = model_linearisations();
    assert!(lins.len() >= 2 * 2 * 3 * 2, "the quad frames at least");
    for (name, lin) in &lins {
        check_eigenvalues(name, &lin.a);
    }
}

#[test]
fn the_models_input_and_output_matrices_have_faers_singular_values() {
    for (name, lin) in &model_linearisations() {
        check_singular_values(&format!("{name} B"), &lin.b);
        check_singular_values(&format!("{name} C"), &lin.c);
        let ab = &lin.a * &lin.b;
        let mut block = DMatrix::zeros(lin.a.nrows(), 2 * lin.b.ncols());
        block.columns_mut(0, lin.b.ncols()).copy_from(&lin.b);
        block
            .columns_mut(lin.b.ncols(), lin.b.ncols())
            .copy_from(&ab);
        check_singular_values(&format!("{name} [B AB]"), &block);
    }
}

/// The crate's staircase ranks (controllability of (A, B), observability of (A, C))
/// against the same staircase on faer's SVD, at the crate's own threshold. Each step's
/// singular values do not depend on the bases chosen inside degenerate singular
/// subspaces (the next block changes by orthogonal factors only), so the two runs
/// agree step by step to within that threshold, the size the crate allows a block
/// that is zero in exact arithmetic (`STAIRCASE_TOL_FACTOR`).
#[test]
fn the_models_ranks_agree_with_a_staircase_on_faers_svd() {
    for (name, lin) in &model_linearisations() {
        let pairs = [
            (
                "controllability",
                linearise::controllability(&lin.a, &lin.b),
                lin.a.clone(),
                lin.b.clone(),
            ),
            (
                "observability",
                linearise::observability(&lin.a, &lin.c),
                lin.a.transpose(),
                lin.c.transpose(),
            ),
        ];
        for (what, report, a, b) in pairs {
            let report = report.unwrap_or_else(|e| panic!("{name} {what}: {e}"));
            let (rank, steps) = faer_staircase(&a, &b, report.tolerance);
            assert_eq!(
                report.rank, rank,
                "{name} {what}: {:?} against faer's {steps:?}",
                report.steps
            );
            assert_eq!(report.steps.len(), steps.len(), "{name} {what}");
            for (ours, theirs) in report.steps.iter().zip(&steps) {
                assert_eq!(ours.len(), theirs.len(), "{name} {what}");
                for (s, t) in ours.iter().zip(theirs) {
                    assert!(
                        (s - t).abs() <= report.tolerance,
                        "{name} {what}: step σ {s:e} against faer's {t:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_wrong_pole_is_caught() {
    // The check above must be able to fail: one pole of the plus frame's hover model
    // moved by a millionth of its size is out of tolerance.
    let lin = linearise::linearise(&LinSpec::new(Frame::Plus, Model::Paper)).unwrap();
    let reference = nonzero_reference(&lin.a);
    let mut ours = nonzero_ours(&eigen::eigen(&lin.a).unwrap());
    assert!(!ours.is_empty());
    assert!(spectra_mismatches(&ours, &reference).unwrap().is_empty());
    ours[0] *= 1.0 + 1e-6;
    assert_eq!(spectra_mismatches(&ours, &reference).unwrap().len(), 1);
}

/// A diagonalisable matrix X D X⁻¹ of known conditioning: D block diagonal (real
/// eigenvalues and 2×2 blocks [[a, b], [−b, a]] for a ± b i), X = I + R/2 with
/// ‖R‖₂ ≤ ‖R‖_F ≤ 1, so κ₂(X) ≤ 1.5 / 0.5 = 3.
fn diagonalisable() -> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>)> {
    (1usize..=12).prop_flat_map(|n| {
        (
            prop::collection::vec(-1.0f64..1.0, n * n),
            prop::collection::vec((-5.0f64..5.0, 0.1f64..5.0, any::<bool>()), n),
        )
            .prop_map(move |(r, blocks)| {
                let scale = 1.0 / n as f64; // entries ≤ 1/n, so ‖R‖_F ≤ 1
                let x = DMatrix::from_fn(n, n, |i, j| {
                    f64::from(u8::from(i == j)) + 0.5 * scale * r[i * n + j]
                });
                let mut d = DMatrix::zeros(n, n);
                let mut k = 0;
                for (re, im, pair) in blocks {
                    if k == n {
                        break;
                    }
                    if pair && k + 1 < n {
                        d[(k, k)] = re;
                        d[(k + 1, k + 1)] = re;
                        d[(k, k + 1)] = im;
                        d[(k + 1, k)] = -im;
                        k += 2;
                    } else {
                        d[(k, k)] = re;
                        k += 1;
                    }
                }
                let xinv = x
                    .clone()
                    .try_inverse()
                    .expect("‖R/2‖₂ < 1: X is invertible");
                (&x * d * xinv, x)
            })
    })
}

/// Any real matrix up to 8 × 8, entries of either sign up to 10.
fn any_matrix() -> impl Strategy<Value = DMatrix<f64>> {
    (1usize..=8, 1usize..=8).prop_flat_map(|(r, c)| {
        prop::collection::vec(-10.0f64..10.0, r * c)
            .prop_map(move |v| DMatrix::from_row_slice(r, c, &v))
    })
}

/// A matrix of rank k < min(rows, cols): P Q with P rows × k and Q k × cols, so
/// min(rows, cols) − k singular values are zero in exact arithmetic and come out at
/// round-off, where a left singular vector is easiest to get wrong.
fn rank_deficient() -> impl Strategy<Value = DMatrix<f64>> {
    (2usize..=9, 2usize..=9)
        .prop_flat_map(|(r, c)| (Just(r), Just(c), 1..r.min(c)))
        .prop_flat_map(|(r, c, k)| {
            (
                prop::collection::vec(-3.0f64..3.0, r * k),
                prop::collection::vec(-3.0f64..3.0, k * c),
            )
                .prop_map(move |(p, q)| {
                    DMatrix::from_row_slice(r, k, &p) * DMatrix::from_row_slice(k, c, &q)
                })
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Bauer–Fike on both solvers: each eigenvalue of the computed A lies within
    /// κ₂ ‖E‖ of an exact one, so ours and faer's within 2 κ₂ ‖E‖ of each other. κ₂ is
    /// that of A's eigenvector matrix, within a factor 2 of κ₂(X) ≤ 3 while the rounding
    /// of X D X⁻¹ (a few ε ‖A‖) is far below the gaps of D.
    #[test]
    fn eigenvalues_agree_with_faers_on_diagonalisable_matrices((a, x) in diagonalisable()) {
        let sv = faer_singular_values(&x);
        let kappa = 2.0 * sv[0] / sv[sv.len() - 1];
        prop_assert!(kappa <= 6.0 + 1e-12);
        let n = a.nrows();
        let tol = 2.0 * kappa * backward_error(n, a.norm());
        let ours = eigen::eigen(&a).unwrap();
        let (theirs, _) = faer_eigen(&a);
        let reference: Vec<(Complex<f64>, f64)> = theirs.iter().map(|z| (*z, tol)).collect();
        let bad = spectra_mismatches(&ours.values, &reference).unwrap();
        prop_assert!(bad.is_empty(), "{bad:#?}");
        // Every pair also checks itself: the residual of a backward-stable pair is a few
        // n ε relative to ‖A‖, times the eigenvector's conditioning.
        for r in &ours.residuals {
            prop_assert!(*r <= kappa * backward_error(n, 1.0), "residual {r:e}");
        }
    }

    /// Weyl on both SVDs, and the full left factor's orthogonality.
    #[test]
    fn singular_values_agree_with_faers(m in any_matrix()) {
        check_singular_values("random", &m);
    }

    /// The same on rank-deficient matrices: the zero singular values within round-off
    /// of faer's, and their rows of Uᵀ M as small.
    #[test]
    fn singular_values_agree_with_faers_where_the_rank_is_deficient(m in rank_deficient()) {
        check_singular_values("rank-deficient", &m);
    }
}

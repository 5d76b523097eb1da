//! Two independent linear-algebra libraries agree: the crate's eigenvalues, singular
//! values and staircase ranks (faer, through `quadspec::eigen`) against nalgebra's real
//! Schur form, its SVD and a staircase on its column-pivoted QR, code that shares
//! nothing with faer. On every state matrix the linearisation builds and on random ones.
//!
//! Only what both define uniquely is compared: eigenvalues, singular values, ranks and
//! residuals, never an individual eigen- or singular vector (a basis inside a
//! degenerate subspace is arbitrary).
//!
//! Two backward-stable solvers cannot be asked to agree bit for bit, only within what
//! their backward errors allow. Each returns the exact answer for a matrix A + E with
//!
//! $$ \lVert E \rVert_F \le c \, n \, \varepsilon \, \lVert A \rVert_F , $$
//!
//! c a modest constant ([`BACKWARD_ERROR_ULPS`]; Golub & Van Loan, *Matrix
//! Computations*, section 7.5.6 for the QR iteration, 8.6 for the SVD). What that moves:
//!
//! - **A simple eigenvalue** λ_k moves by at most ‖E‖₂ / s_k to first order
//!   (Wilkinson), with s_k = |y_kᵀ x_k| for the unit right and left eigenvectors
//!   ([`eigenvalue_conditions`]). Two solvers may then differ by the sum of their moves.
//! - **A defective eigenvalue** of algebraic multiplicity m (a Jordan block: the hover
//!   model's integrator chains at λ = 0) splits by up to about (‖E‖ ‖A‖^{m−1})^{1/m},
//!   the ε^{1/m} sensitivity ([`defective_bound`]; the largest Jordan block is at most
//!   m long, and (‖E‖/‖A‖)^{1/k} grows as k does, so m gives the wider bound).
//! - **Every eigenvalue of a diagonalisable A = X Λ X⁻¹** lies within κ₂(X) ‖E‖₂ of
//!   an exact one (Bauer–Fike), with no first-order proviso.
//! - **A singular value** moves by at most ‖E‖₂ (Weyl).

use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;
use quadspec::dynamics::Model;
use quadspec::eigen;
use quadspec::frame::Frame;
use quadspec::linearise::{self, LinSpec, TrimKind, ZERO_POLE};

/// c in ‖E‖_F ≤ c n ε ‖A‖_F, the backward error allowed to each solver. The
/// Hessenberg–QR and bidiagonal–QR analyses give a low-degree polynomial in n times ε;
/// for the n ≤ 30 here that is a few n ε, and 16 leaves room for both solvers'
/// constants without hiding an error of a single digit.
const BACKWARD_ERROR_ULPS: f64 = 16.0;

/// The backward error allowed to one solver on an `n` × `n` (or max(m, n)) matrix of
/// Frobenius norm `norm`.
fn backward_error(n: usize, norm: f64) -> f64 {
    BACKWARD_ERROR_ULPS * n.max(1) as f64 * f64::EPSILON * norm
}

/// The distance from a defective eigenvalue of algebraic multiplicity `m` within which
/// both solvers' members of its cluster lie: (2 ‖E‖ ‖A‖^{m−1})^{1/m} for the two
/// solvers' backward errors together, written as ‖A‖ (2 ‖E‖ / ‖A‖)^{1/m}.
fn defective_bound(a: &DMatrix<f64>, m: usize) -> f64 {
    let norm = a.norm();
    norm * (2.0 * backward_error(a.nrows(), 1.0)).powf(1.0 / m.max(1) as f64)
}

/// nalgebra's eigenvalues: the real Schur form at deflation threshold ε with LAPACK
/// dlahqr's cap of 30 · max(10, n) sweeps.
fn nalgebra_eigenvalues(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let cap = 30 * a.nrows().max(10);
    nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, cap)
        .expect("nalgebra's Schur iteration converges on a finite matrix")
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect()
}

/// nalgebra's singular values (bidiagonal QR at threshold ε), largest first.
fn nalgebra_singular_values(m: &DMatrix<f64>) -> Vec<f64> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Vec::new();
    }
    let mut s: Vec<f64> = nalgebra::linalg::SVD::try_new(m.clone(), false, false, f64::EPSILON, 0)
        .expect("nalgebra's SVD converges on a finite matrix")
        .singular_values
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// The orthogonal staircase on (A, B) with nalgebra's column-pivoted QR as the
/// rank-revealing step, written apart from `quadspec::linearise::controllability`
/// (another factorisation, none of its code): a block's rank is the number of |R_ii|
/// above `tol`, and Qᵀ (all of it, rows × rows) rotates A. Returns the rank reached.
fn qr_staircase(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> usize {
    let n = a.nrows();
    let mut a = a.clone();
    let mut block = b.clone();
    let mut reached = 0;
    while reached < n {
        let qr = block.clone().col_piv_qr();
        let r = qr.r();
        let rank = (0..r.nrows().min(r.ncols()))
            .filter(|&k| r[(k, k)].abs() > tol)
            .count();
        if rank == 0 {
            break;
        }
        // Qᵀ of the block, as the product of its Householder reflections.
        let mut qt = DMatrix::identity(n - reached, n - reached);
        qr.q_tr_mul(&mut qt);
        let mut t = DMatrix::identity(n, n);
        t.view_mut((reached, reached), (n - reached, n - reached))
            .copy_from(&qt);
        a = &t * a * t.transpose();
        reached += rank;
        if reached == n {
            break;
        }
        block = a
            .view((reached, reached - rank), (n - reached, rank))
            .into_owned();
    }
    reached
}

/// Pairs of the two lists by nearest distance, closest pairs first (a greedy matching:
/// enough where the clusters are smaller than the gaps between them). Returns
/// (index in `a`, index in `b`, distance).
fn nearest_pairs(a: &[Complex<f64>], b: &[Complex<f64>]) -> Vec<(usize, usize, f64)> {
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

/// Each eigenvalue of `a` (the crate's) with its Wilkinson condition 1 / s_k,
/// s_k = |zᵀ x_k|: x_k the unit right eigenvector of A, z the unit right eigenvector of
/// Aᵀ for the same λ (so zᵀ A = λ zᵀ, the left eigenvector). Infinite where s_k is 0
/// (a defective λ).
fn eigenvalue_conditions(a: &DMatrix<f64>) -> Vec<(Complex<f64>, f64)> {
    let right = eigen::eigen(a).expect("finite matrix");
    let left = eigen::eigen(&a.transpose()).expect("finite matrix");
    let mut out = vec![(Complex::new(0.0, 0.0), f64::INFINITY); right.values.len()];
    for (k, j, _) in nearest_pairs(&right.values, &left.values) {
        let s = (left.vectors.column(j).transpose() * right.vectors.column(k))[(0, 0)].norm();
        out[k] = (
            right.values[k],
            if s > 0.0 { 1.0 / s } else { f64::INFINITY },
        );
    }
    out
}

/// One pair out of tolerance.
#[derive(Debug, Clone, PartialEq)]
struct Mismatch {
    ours: Complex<f64>,
    reference: Complex<f64>,
    distance: f64,
    tolerance: f64,
}

/// Matches `values` to `reference` (each reference value with its own tolerance) and
/// returns the pairs further apart than the reference's tolerance, and an error if the
/// two lists differ in length.
fn spectra_mismatches(
    values: &[Complex<f64>],
    reference: &[(Complex<f64>, f64)],
) -> Result<Vec<Mismatch>, String> {
    if values.len() != reference.len() {
        return Err(format!(
            "{} values against {} reference values",
            values.len(),
            reference.len()
        ));
    }
    let refs: Vec<Complex<f64>> = reference.iter().map(|r| r.0).collect();
    Ok(nearest_pairs(values, &refs)
        .into_iter()
        .filter(|&(_, j, d)| d.is_nan() || d > reference[j].1)
        .map(|(i, j, d)| Mismatch {
            ours: values[i],
            reference: refs[j],
            distance: d,
            tolerance: reference[j].1,
        })
        .collect())
}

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

/// The eigenvalues with |λ| ≥ `ZERO_POLE` of a list.
fn nonzero(values: &[Complex<f64>]) -> Vec<Complex<f64>> {
    values
        .iter()
        .copied()
        .filter(|z| z.norm() >= ZERO_POLE)
        .collect()
}

/// The crate's eigenvalues of `a` with |λ| ≥ `ZERO_POLE`, each with the sum of the two
/// solvers' first-order moves, 2 ‖E‖ / s_k (module docs), as its tolerance.
fn nonzero_reference(a: &DMatrix<f64>) -> Vec<(Complex<f64>, f64)> {
    let e = backward_error(a.nrows(), a.norm());
    eigenvalue_conditions(a)
        .into_iter()
        .filter(|(z, _)| z.norm() >= ZERO_POLE)
        .map(|(z, cond)| (z, 2.0 * e * cond))
        .collect()
}

/// The checks on one state matrix: the same number of eigenvalues under `ZERO_POLE`
/// (the crate's zero poles, a defective cluster) from both libraries, each within the
/// cluster's ε^{1/m} bound; every other eigenvalue of nalgebra's within its Wilkinson
/// tolerance of the crate's.
fn check_eigenvalues(name: &str, a: &DMatrix<f64>) {
    let ours = eigen::eigen(a).unwrap_or_else(|e| panic!("{name}: {e}"));
    let theirs = nalgebra_eigenvalues(a);
    let zeros = |v: &[Complex<f64>]| -> Vec<f64> {
        v.iter()
            .map(|z| z.norm())
            .filter(|r| *r < ZERO_POLE)
            .collect()
    };
    let (zo, zt) = (zeros(&ours.values), zeros(&theirs));
    assert_eq!(
        zo.len(),
        zt.len(),
        "{name}: zero poles {zo:?} against {zt:?}"
    );
    let bound = defective_bound(a, zo.len());
    assert!(
        zo.iter().chain(&zt).all(|r| *r <= bound),
        "{name}: zero cluster {zo:?} / {zt:?} beyond {bound:e}"
    );
    let bad = spectra_mismatches(&nonzero(&theirs), &nonzero_reference(a))
        .unwrap_or_else(|m| panic!("{name}: {m}; ours {:?}", ours.values));
    assert!(bad.is_empty(), "{name}: {bad:#?}");
}

/// Weyl: each singular value within 2 ‖E‖₂ of nalgebra's; the full left factor
/// orthogonal, and row k of Uᵀ M of norm σ_k (a residual that needs no reference).
fn check_singular_values(name: &str, m: &DMatrix<f64>) {
    let ours = eigen::singular_values(m).unwrap_or_else(|e| panic!("{name}: {e}"));
    let theirs = nalgebra_singular_values(m);
    let tol = 2.0 * backward_error(m.nrows().max(m.ncols()), m.norm());
    assert_eq!(ours.len(), theirs.len(), "{name}");
    for (k, (s, t)) in ours.iter().zip(&theirs).enumerate() {
        assert!(
            (s - t).abs() <= tol,
            "{name}: σ_{k} {s} against nalgebra's {t} (tol {tol:e})"
        );
    }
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
fn the_models_poles_agree_with_nalgebras() {
    let lins = model_linearisations();
    assert!(lins.len() >= 2 * 2 * 3 * 2, "the quad frames at least");
    for (name, lin) in &lins {
        check_eigenvalues(name, &lin.a);
    }
}

#[test]
fn the_models_eigenpairs_have_small_residuals() {
    // ‖A v − λ v‖ / ‖A‖_F of a backward-stable pair is a few n ε times the
    // eigenvector's conditioning; a defective pair's residual is larger, of the size
    // of the cluster's split (ε^{1/m} ‖A‖ for m zeros), which bounds every pair here.
    for (name, lin) in &model_linearisations() {
        let e = eigen::eigen(&lin.a).unwrap();
        let m = e.values.iter().filter(|z| z.norm() < ZERO_POLE).count();
        let bound = defective_bound(&lin.a, m) / lin.a.norm();
        for (z, r) in e.values.iter().zip(&e.residuals) {
            assert!(
                r.is_finite() && *r <= bound,
                "{name}: λ = {z}, residual {r:e}"
            );
        }
    }
}

#[test]
fn the_models_input_and_output_matrices_have_nalgebras_singular_values() {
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
/// against a staircase on nalgebra's column-pivoted QR at the crate's own threshold.
/// A pivoted R's diagonal brackets the singular values (|R_kk| ≥ σ_k up to a modest
/// factor and σ_{k+1} ≤ |R_{k+1,k+1}| times one), so where the model's blocks have
/// the wide gap around the threshold that a well-posed rank needs, the two agree.
#[test]
fn the_models_ranks_agree_with_a_staircase_on_nalgebras_qr() {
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
            let rank = qr_staircase(&a, &b, report.tolerance);
            assert_eq!(report.rank, rank, "{name} {what}: {:?}", report.steps);
        }
    }
}

#[test]
fn a_wrong_pole_is_caught() {
    // The check above must be able to fail: one pole of the plus frame's hover model
    // moved by a millionth of its size is out of tolerance.
    let lin = linearise::linearise(&LinSpec::new(Frame::Plus, Model::Paper)).unwrap();
    let reference = nonzero_reference(&lin.a);
    let mut theirs = nonzero(&nalgebra_eigenvalues(&lin.a));
    assert!(!theirs.is_empty());
    assert!(spectra_mismatches(&theirs, &reference).unwrap().is_empty());
    theirs[0] *= 1.0 + 1e-6;
    assert_eq!(spectra_mismatches(&theirs, &reference).unwrap().len(), 1);
}

#[test]
fn a_wrong_rank_is_caught() {
    // The QR staircase must be able to disagree: a double integrator driven at its
    // top is controllable (rank 2), driven at its bottom state only is not (rank 1).
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let top = DMatrix::from_column_slice(2, 1, &[0.0, 1.0]);
    let bottom = DMatrix::from_column_slice(2, 1, &[1.0, 0.0]);
    assert_eq!(qr_staircase(&a, &top, 1e-12), 2);
    assert_eq!(qr_staircase(&a, &bottom, 1e-12), 1);
    assert_eq!(linearise::controllability(&a, &top).unwrap().rank, 2);
    assert_eq!(linearise::controllability(&a, &bottom).unwrap().rank, 1);
}

#[test]
fn the_matching_helpers_behave() {
    let c = |re: f64| Complex::new(re, 0.0);
    // 1.0 is nearest to 1.1, so 0.0 gets 2.0 even though 1.1 is nearer to it.
    let p = nearest_pairs(&[c(1.0), c(0.0)], &[c(2.0), c(1.1)]);
    assert_eq!(
        p.iter().map(|x| (x.0, x.1)).collect::<Vec<_>>(),
        [(0, 1), (1, 0)]
    );
    let reference = [(c(1.0), 1e-9), (c(-2.0), 1e-9)];
    assert!(
        spectra_mismatches(&[c(-2.0), c(1.0)], &reference)
            .unwrap()
            .is_empty()
    );
    assert_eq!(
        spectra_mismatches(&[c(-2.0), c(1.0 + 1e-8)], &reference)
            .unwrap()
            .len(),
        1
    );
    assert!(spectra_mismatches(&[c(1.0)], &reference).is_err());
    // A NaN is never within tolerance.
    assert_eq!(
        spectra_mismatches(&[c(f64::NAN), c(1.0)], &reference)
            .unwrap()
            .len(),
        1
    );
    // A Jordan block has an infinite or huge condition, a diagonal matrix 1.
    let j = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    assert!(eigenvalue_conditions(&j).iter().all(|(_, k)| *k > 1e7));
    let d = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]);
    assert!(
        eigenvalue_conditions(&d)
            .iter()
            .all(|(_, k)| (*k - 1.0).abs() < 1e-12)
    );
}

#[test]
fn a_perturbed_jordan_block_splits_within_the_defective_bound() {
    // J_3(0) + δ e_3 e_1ᵀ has eigenvalues the cube roots of δ: the ε^{1/m} law the
    // zero-cluster check relies on, and the bound holds for δ at the backward-error
    // size while a split ten times the bound would not.
    let n = 3;
    let mut a = DMatrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
    let delta = backward_error(n, a.norm());
    a[(n - 1, 0)] = delta;
    let want = delta.cbrt();
    for z in nalgebra_eigenvalues(&a)
        .iter()
        .chain(&eigen::eigen(&a).unwrap().values)
    {
        assert!(
            (z.norm() - want).abs() < 1e-3 * want,
            "{z} against {want:e}"
        );
        assert!(z.norm() <= defective_bound(&a, n));
        assert!(10.0 * z.norm() > defective_bound(&a, n));
    }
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
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    /// Bauer–Fike on both solvers: each eigenvalue of the computed A lies within
    /// κ₂ ‖E‖ of an exact one, so the crate's and nalgebra's within 2 κ₂ ‖E‖ of each
    /// other. κ₂ is that of A's eigenvector matrix, within a factor 2 of κ₂(X) ≤ 3
    /// while the rounding of X D X⁻¹ (a few ε ‖A‖) is far below the gaps of D.
    #[test]
    fn eigenvalues_agree_with_nalgebras_on_diagonalisable_matrices((a, x) in diagonalisable()) {
        let sv = nalgebra_singular_values(&x);
        let kappa = 2.0 * sv[0] / sv[sv.len() - 1];
        prop_assert!(kappa <= 6.0 + 1e-12);
        let n = a.nrows();
        let tol = 2.0 * kappa * backward_error(n, a.norm());
        let ours = eigen::eigen(&a).unwrap();
        let reference: Vec<(Complex<f64>, f64)> =
            nalgebra_eigenvalues(&a).iter().map(|z| (*z, tol)).collect();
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
    fn singular_values_agree_with_nalgebras(m in any_matrix()) {
        check_singular_values("random", &m);
    }

    /// The same on rank-deficient matrices: the zero singular values within round-off
    /// of nalgebra's, and their rows of Uᵀ M as small.
    #[test]
    fn singular_values_agree_with_nalgebras_where_the_rank_is_deficient(m in rank_deficient()) {
        check_singular_values("rank-deficient", &m);
    }
}

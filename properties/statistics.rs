//! Suite: the statistics of the Monte Carlo study. The Wilson interval of a proportion
//! estimated from n draws covers the true probability at its nominal rate, and the
//! draws of a stream depend only on (seed, index).

use proptest::prelude::*;
use quadspec::stats::{Stream, Z_95, spearman, wilson};

/// Repetitions per case of the coverage test.
const REPETITIONS: u64 = 2000;

/// The coverage of the 95 % Wilson interval for (p, n) from a synthetic claim: "holds"
/// when a uniform draw falls below p. Over 2000 repetitions the empirical coverage has
/// a standard error of √(0.95 · 0.05 / 2000) ≈ 0.49 %; the Wilson interval's own
/// coverage oscillates with n and p, by at most about 2 % around 95 % for n ≥ 50 and
/// 0.1 ≤ p ≤ 0.9 (Brown, Cai & DasGupta 2001, Fig. 5). So the coverage must lie in
/// 95 % − 2 % − 3 · 0.49 % = 91.5 % to 95 % + 2 % + 1.5 % = 98.5 %.
fn coverage(p: f64, n: usize, seed: u64) -> f64 {
    let mut covered = 0u64;
    for rep in 0..REPETITIONS {
        let mut s = Stream::new(seed, rep);
        let k = (0..n).filter(|_| s.uniform() < p).count();
        let w = wilson(k, n, Z_95).expect("n > 0");
        if w.lo <= p && p <= w.hi {
            covered += 1;
        }
    }
    covered as f64 / REPETITIONS as f64
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    #[test]
    fn wilson_intervals_cover_a_known_probability_at_the_stated_rate(
        p in 0.1f64..0.9,
        n in 50usize..400,
        seed in any::<u64>(),
    ) {
        let c = coverage(p, n, seed);
        prop_assert!((0.915..=0.985).contains(&c), "coverage {c} for p = {p}, n = {n}");
    }

    #[test]
    fn a_stream_gives_the_same_numbers_whatever_else_is_drawn(seed in any::<u64>(), index in any::<u64>()) {
        let alone: Vec<u64> = { let mut s = Stream::new(seed, index); (0..8).map(|_| s.next_u64()).collect() };
        // Drawing from other streams in between does not change this one.
        let mut s = Stream::new(seed, index);
        let mut mixed = Vec::new();
        for k in 0..8 {
            let _ = Stream::new(seed, index.wrapping_add(k + 1)).next_u64();
            mixed.push(s.next_u64());
        }
        prop_assert_eq!(alone, mixed);
    }
}

/// Must-fail: a Wald interval p̂ ± z √(p̂(1−p̂)/n) at small n and p near the edge
/// undercovers badly, and the coverage test would catch such an estimator.
#[test]
fn the_coverage_test_rejects_the_wald_interval_where_it_fails() {
    let (p, n) = (0.05, 30);
    let mut covered = 0u64;
    for rep in 0..REPETITIONS {
        let mut s = Stream::new(11, rep);
        let k = (0..n).filter(|_| s.uniform() < p).count();
        let ph = k as f64 / n as f64;
        let half = Z_95 * (ph * (1.0 - ph) / n as f64).sqrt();
        if ph - half <= p && p <= ph + half {
            covered += 1;
        }
    }
    let c = covered as f64 / REPETITIONS as f64;
    assert!(c < 0.915, "Wald coverage {c} would pass");
    assert!(coverage(p, n, 11) > 0.915, "Wilson does cover here");
}

#[test]
fn rank_correlation_finds_a_monotone_dependence_in_noise() {
    let mut s = Stream::new(3, 0);
    let x: Vec<f64> = (0..2000).map(|_| s.uniform()).collect();
    let y: Vec<f64> = x.iter().map(|v| v.exp() + 0.2 * s.uniform()).collect();
    let z: Vec<f64> = (0..2000).map(|_| s.uniform()).collect();
    assert!(spearman(&x, &y) > 0.9);
    // Independent: |ρ| below 4 standard errors (1/√(n−1) ≈ 0.022).
    assert!(spearman(&x, &z).abs() < 0.09);
}

/// The textbook form (centre ± half) of the Wilson bounds, the reference of the
/// agreement check below.
fn wilson_textbook(k: usize, n: usize) -> (f64, f64) {
    let (nf, z2) = (n as f64, Z_95 * Z_95);
    let p = k as f64 / nf;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = Z_95 * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / denom;
    (centre - half, centre + half)
}

/// For every k ≤ n and several n (small, a study's N, large): the interval lies in
/// [0, 1] and contains its estimate k/n; it is exactly 0 below at k = 0 and exactly 1
/// above at k = n, and neither elsewhere; k and n − k give mirrored intervals; and it
/// agrees with the textbook form. Tolerance of the agreement: the textbook lower bound
/// loses up to centre·ε/lo relative by cancellation, so the two are compared to
/// 8 ε · max(1, centre), absolute (the bounds are O(1)), plus the residue it leaves at
/// k = 0 (≈ 2e-19 at n = 1000).
#[test]
fn wilson_intervals_contain_their_estimate_and_end_exactly_at_0_and_1() {
    let tol = 8.0 * f64::EPSILON;
    for n in [1usize, 2, 3, 7, 10, 50, 333, 1000, 4096, 100_000] {
        for k in 0..=n {
            let w = wilson(k, n, Z_95).expect("0 ≤ k ≤ n, n > 0");
            let p = k as f64 / n as f64;
            assert_eq!(w.estimate, p);
            assert!(
                0.0 <= w.lo && w.lo <= p && p <= w.hi && w.hi <= 1.0,
                "{k}/{n}: {w:?}"
            );
            assert_eq!(w.lo == 0.0, k == 0, "{k}/{n}: lo {}", w.lo);
            assert_eq!(w.hi == 1.0, k == n, "{k}/{n}: hi {}", w.hi);
            if 0 < k && k < n {
                assert!(w.lo < p && p < w.hi, "{k}/{n} strictly inside: {w:?}");
            }
            let m = wilson(n - k, n, Z_95).expect("mirror");
            assert!((w.lo - (1.0 - m.hi)).abs() <= tol && (w.hi - (1.0 - m.lo)).abs() <= tol);
            let (lo, hi) = wilson_textbook(k, n);
            assert!(
                (w.lo - lo).abs() <= tol && (w.hi - hi).abs() <= tol,
                "{k}/{n}: {w:?} vs ({lo}, {hi})"
            );
        }
    }
}

/// Must-fail: the textbook form the interval replaced misses both exact ends at a
/// study's N (the residue the check above would catch).
#[test]
fn the_textbook_form_misses_the_exact_ends() {
    let (lo0, _) = wilson_textbook(0, 1000);
    let (_, hi1) = wilson_textbook(1000, 1000);
    assert!(
        lo0 != 0.0 || hi1 != 1.0,
        "textbook form exact here: {lo0}, {hi1}"
    );
}

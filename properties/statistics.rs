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

//! The statistics of the draws: fractions with their intervals as N grows, the
//! influential factors, the quantiles of a deciding number, and the explanation of a
//! fraction that contradicts its nominal verdict.

use serde::Serialize;

use crate::stats::{Proportion, Z_95, pearson, ranks, spearman, wilson};

use super::draws::{Distribution, Drawn, Uncertainty};
use crate::audit::claims::Verdict;
use crate::audit::setup::NamedConfig;

/// The fraction of draws for which a claim holds, with its interval, at one N.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Convergence {
    /// Draws used.
    pub draws: usize,
    /// Holds.
    pub holds: Proportion,
    /// Holds at least in part.
    pub at_least_in_part: Proportion,
}

/// A factor's influence on a deciding number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Influence {
    /// The factor.
    pub parameter: Drawn,
    /// Spearman's rank correlation with the deciding number.
    pub spearman: f64,
}

/// The fraction of draws that keep the nominal verdict in one bin of the factors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bin {
    /// The factor's range in the bin (first factor; a tercile's lowest and highest
    /// drawn factor).
    pub range: [f64; 2],
    /// The second factor's range (two-way bins only).
    pub second_range: Option<[f64; 2]>,
    /// Draws in the bin keeping the nominal verdict, with the Wilson interval (`None`
    /// for an empty bin).
    pub agreement: Option<Proportion>,
}

/// Why a fraction contradicts the nominal verdict, in computed numbers (see the module
/// docs, "Fractions that contradict the nominal verdict").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Explanation {
    /// The verdict on Tables 1–3.
    pub nominal: Verdict,
    /// Draws keeping it, with the Wilson interval.
    pub agreement: Proportion,
    /// The factor whose terciles move the agreement most.
    pub most_influential: Drawn,
    /// The agreement in its terciles (lowest factors first).
    pub terciles: Vec<Bin>,
    /// The pair of factors with the largest |interaction statistic|.
    pub pair: [Drawn; 2],
    /// The interaction statistic of the pair: Pearson's correlation of the agreement
    /// indicator with the product of the pair's centred ranks.
    pub interaction: f64,
    /// Its standard error without interaction, 1/√n.
    pub interaction_se: f64,
    /// The agreement in the 3 × 3 tercile cells of the pair, row-major (first factor's
    /// tercile, then the second's).
    pub cells: Vec<Bin>,
}

/// A claim under one configuration, over the draws.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimUncertainty {
    /// The claim.
    pub claim: &'static str,
    /// The configuration.
    pub configuration: NamedConfig,
    /// The deciding number's key (the claim's headline).
    pub deciding: &'static str,
    /// What it is, in words.
    pub deciding_label: String,
    /// Its unit.
    pub unit: crate::audit::claims::Unit,
    /// At N/4, N/2 and N draws.
    pub convergence: Vec<Convergence>,
    /// The two factors with the largest |ρ|.
    pub influential: Vec<Influence>,
    /// The deciding number per draw (for the histogram).
    #[serde(skip)]
    pub values: Vec<f64>,
    /// The verdict per draw.
    #[serde(skip)]
    pub verdicts: Vec<Verdict>,
    /// Its 5 %, 50 % and 95 % quantiles.
    pub quantiles: [f64; 3],
    /// Present when some draw's verdict differs from the nominal one (so that an
    /// interval excludes it): the conditional fractions that say where.
    pub explanation: Option<Explanation>,
}

/// The fractions at N/4, N/2 and N of `verdicts`.
pub fn convergence(verdicts: &[Verdict]) -> Vec<Convergence> {
    let n = verdicts.len();
    [n / 4, n / 2, n]
        .into_iter()
        .filter(|&k| k > 0)
        .filter_map(|k| {
            let v = &verdicts[..k];
            let holds = v.iter().filter(|x| **x == Verdict::Holds).count();
            let part = v
                .iter()
                .filter(|x| matches!(x, Verdict::Holds | Verdict::HoldsInPart))
                .count();
            Some(Convergence {
                draws: k,
                holds: wilson(holds, k, Z_95)?,
                at_least_in_part: wilson(part, k, Z_95)?,
            })
        })
        .collect()
}

/// The factors that are drawn (not fixed) under `u`.
pub(super) fn varied(u: &Uncertainty) -> Vec<Drawn> {
    Drawn::ALL
        .into_iter()
        .filter(|d| u.of(*d) != Distribution::Fixed)
        .collect()
}

/// The two varied factors with the largest |Spearman ρ| against `values` (finite pairs
/// only); `factors[k]` is draw k's.
pub fn influential(varied: &[Drawn], factors: &[[f64; 9]], values: &[f64]) -> Vec<Influence> {
    let mut out: Vec<Influence> = varied
        .iter()
        .map(|&d| {
            let (x, y): (Vec<f64>, Vec<f64>) = factors
                .iter()
                .zip(values)
                .filter(|(_, v)| v.is_finite())
                .map(|(f, v)| (f[d.index()], *v))
                .unzip();
            Influence {
                parameter: d,
                spearman: spearman(&x, &y),
            }
        })
        .collect();
    out.sort_by(|a, b| b.spearman.abs().total_cmp(&a.spearman.abs()));
    out.truncate(2);
    out
}

/// The tercile (0, 1, 2) of each value by rank: the lowest third of the ranks, the
/// middle and the highest (ties split by draw order, so the bins stay equal in size).
pub fn terciles(x: &[f64]) -> Vec<usize> {
    let n = x.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut out = vec![0; n];
    for (rank, &i) in order.iter().enumerate() {
        out[i] = (3 * rank / n.max(1)).min(2);
    }
    out
}

/// The agreement of the draws `member` admits, with the ranges of their factors `x`
/// (and `y`).
fn bin_of(agree: &[bool], x: &[f64], y: Option<&[f64]>, member: impl Fn(usize) -> bool) -> Bin {
    let idx: Vec<usize> = (0..agree.len()).filter(|&k| member(k)).collect();
    let range_of = |v: &[f64]| {
        idx.iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |r, &k| {
                [r[0].min(v[k]), r[1].max(v[k])]
            })
    };
    Bin {
        range: range_of(x),
        second_range: y.map(range_of),
        agreement: wilson(idx.iter().filter(|&&k| agree[k]).count(), idx.len(), Z_95),
    }
}

/// The interaction statistic of factors `a` and `b` on the indicator `y` (module docs).
pub fn interaction(y: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let c = (y.len() as f64 + 1.0) / 2.0;
    let product: Vec<f64> = ranks(a)
        .iter()
        .zip(ranks(b))
        .map(|(ra, rb)| (ra - c) * (rb - c))
        .collect();
    pearson(y, &product)
}

/// The explanation of `verdicts` against `nominal` over draws of `factors` (`None`
/// when every draw keeps the nominal verdict, or fewer than two factors vary).
pub fn explain(
    nominal: Verdict,
    verdicts: &[Verdict],
    factors: &[[f64; 9]],
    varied: &[Drawn],
) -> Option<Explanation> {
    let n = verdicts.len();
    let agree: Vec<bool> = verdicts.iter().map(|v| *v == nominal).collect();
    let kept = agree.iter().filter(|a| **a).count();
    if kept == n || varied.len() < 2 {
        return None;
    }
    let column = |d: Drawn| -> Vec<f64> { factors.iter().map(|f| f[d.index()]).collect() };
    let tercile_bins = |d: Drawn| -> Vec<Bin> {
        let x = column(d);
        let t = terciles(&x);
        (0..3)
            .map(|b| bin_of(&agree, &x, None, |k| t[k] == b))
            .collect()
    };
    let spread = |bins: &[Bin]| {
        let e: Vec<f64> = bins
            .iter()
            .filter_map(|b| b.agreement.map(|p| p.estimate))
            .collect();
        e.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - e.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let (most_influential, terciles_of_most) = varied
        .iter()
        .map(|&d| (d, tercile_bins(d)))
        .max_by(|a, b| spread(&a.1).total_cmp(&spread(&b.1)))?;
    let y: Vec<f64> = agree.iter().map(|&a| f64::from(u8::from(a))).collect();
    let mut best: Option<([Drawn; 2], f64)> = None;
    for (i, &a) in varied.iter().enumerate() {
        for &b in &varied[i + 1..] {
            let s = interaction(&y, &column(a), &column(b));
            if best.is_none_or(|(_, t)| s.abs() > t.abs()) {
                best = Some(([a, b], s));
            }
        }
    }
    let (pair, stat) = best?;
    let (xa, xb) = (column(pair[0]), column(pair[1]));
    let (ta, tb) = (terciles(&xa), terciles(&xb));
    let cells = (0..9)
        .map(|c| bin_of(&agree, &xa, Some(&xb), |k| ta[k] == c / 3 && tb[k] == c % 3))
        .collect();
    Some(Explanation {
        nominal,
        agreement: wilson(kept, n, Z_95)?,
        most_influential,
        terciles: terciles_of_most,
        pair,
        interaction: stat,
        interaction_se: 1.0 / (n as f64).sqrt(),
        cells,
    })
}

/// The probabilities of the quantiles reported for a deciding number.
pub const QUANTILES: [f64; 3] = [0.05, 0.5, 0.95];

/// The confidence of the reported intervals (the Wilson interval of [`crate::stats::Z_95`]).
pub const CONFIDENCE: f64 = 0.95;

/// The [`QUANTILES`] of the finite values (NaN when there are none).
pub fn quantiles(values: &[f64]) -> [f64; 3] {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return [f64::NAN; 3];
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    QUANTILES.map(q)
}

#[cfg(test)]
mod tests {
    use super::super::draws::draw;
    use super::*;
    use crate::stats::Stream;

    #[test]
    fn convergence_reports_quarter_half_and_all_draws() {
        let v: Vec<Verdict> = (0..100)
            .map(|k| {
                if k % 4 == 0 {
                    Verdict::Holds
                } else {
                    Verdict::DoesNotHold
                }
            })
            .collect();
        let c = convergence(&v);
        assert_eq!(c.iter().map(|x| x.draws).collect::<Vec<_>>(), [25, 50, 100]);
        assert_eq!(c[2].holds.k, 25);
        assert!(c[2].holds.lo < 0.25 && 0.25 < c[2].holds.hi);
        assert_eq!(quantiles(&[3.0, 1.0, 2.0, f64::NAN]), [1.0, 2.0, 3.0]);
    }

    /// Synthetic verdicts with a known cause: the claim keeps its nominal verdict
    /// unless J_r's factor is high; and, separately, unless K_f's and K_h's factors are
    /// both high (an interaction, no main effect alone strong enough to explain it).
    #[test]
    fn explanations_find_the_factor_and_the_pair_that_decide_the_verdict() {
        let u = Uncertainty::paper();
        let varied = varied(&u);
        let factors: Vec<[f64; 9]> = (0..1200)
            .map(|k| draw(&u, 5, k).expect("draw").factors)
            .collect();
        let f = |x: &[f64; 9], d: Drawn| x[d.index()];
        // Main effect: fails in the top third of J_r's range [1/2, 2] (log-uniform).
        let main: Vec<Verdict> = factors
            .iter()
            .map(|x| {
                if f(x, Drawn::Jr) > 2f64.powf(1.0 / 3.0) {
                    Verdict::DoesNotHold
                } else {
                    Verdict::Holds
                }
            })
            .collect();
        let e = explain(Verdict::Holds, &main, &factors, &varied).expect("contradicted");
        assert_eq!(e.most_influential, Drawn::Jr);
        let kept: Vec<f64> = e
            .terciles
            .iter()
            .map(|b| b.agreement.expect("bin").estimate)
            .collect();
        // Rank terciles and the threshold differ by the sampling error of the count above
        // it (±√(1200 · 2/9) ≈ 16 draws of 400): a few percent of a bin.
        assert!(kept[0] == 1.0 && kept[1] > 0.9 && kept[2] < 0.1, "{kept:?}");
        // Interaction: fails only where both K_f and K_h are above 1.
        let both: Vec<Verdict> = factors
            .iter()
            .map(|x| {
                if f(x, Drawn::Kf) > 1.0 && f(x, Drawn::Kh) > 1.0 {
                    Verdict::HoldsInPart
                } else {
                    Verdict::DoesNotHold
                }
            })
            .collect();
        let e = explain(Verdict::DoesNotHold, &both, &factors, &varied).expect("contradicted");
        assert_eq!(e.pair, [Drawn::Kf, Drawn::Kh]);
        assert!(e.interaction.abs() > 5.0 * e.interaction_se, "{e:?}");
        // The cell of both highest terciles keeps the nominal verdict least.
        let worst = e.cells[8].agreement.expect("cell").estimate;
        assert!(
            e.cells
                .iter()
                .all(|c| c.agreement.expect("cell").estimate >= worst)
        );
        // Nothing to explain when every draw agrees.
        assert_eq!(
            explain(
                Verdict::Holds,
                &vec![Verdict::Holds; 1200],
                &factors,
                &varied
            ),
            None
        );
    }

    /// The statistic's null: an additive dependence on two independent factors
    /// gives a value within 4 standard errors of zero; a product dependence does not.
    #[test]
    fn the_interaction_statistic_ignores_additive_dependence() {
        let mut s = Stream::new(9, 0);
        let n = 4000;
        let a: Vec<f64> = (0..n).map(|_| s.uniform()).collect();
        let b: Vec<f64> = (0..n).map(|_| s.uniform()).collect();
        let noise: Vec<f64> = (0..n).map(|_| s.uniform()).collect();
        let additive: Vec<f64> = (0..n)
            .map(|k| f64::from(u8::from(0.5 * a[k] + 0.5 * b[k] > noise[k])))
            .collect();
        let se = 1.0 / (n as f64).sqrt();
        assert!(interaction(&additive, &a, &b).abs() < 4.0 * se);
        let product: Vec<f64> = (0..n)
            .map(|k| f64::from(u8::from((a[k] - 0.5) * (b[k] - 0.5) > 0.0)))
            .collect();
        assert!(interaction(&product, &a, &b) > 20.0 * se);
    }

    #[test]
    fn terciles_split_into_equal_thirds_by_rank() {
        let x = [5.0, 1.0, 3.0, 2.0, 6.0, 4.0];
        assert_eq!(terciles(&x), [2, 0, 1, 0, 2, 1]);
    }
}

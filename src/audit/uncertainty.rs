//! Verdicts under uncertainty: every claim re-decided over random draws of the paper's
//! parameters, per named configuration.
//!
//! # One airframe, one error per parameter
//! Every verdict of the audit rests on one parameter set, Tables 1–3 to four digits.
//! The paper measured K_d in a flow simulator, estimated K_f and K_h on a test rig and
//! took the inertias from a CAD model. Tables 1–2 describe one airframe turned by 45°:
//! the two frames share m, L, K_f, K_h, J_r, I_z and K_dz, and their I_x = I_y and
//! K_dx = K_dy (each frame is 4-fold symmetric) differ by the turn. A draw is therefore
//! one relative error factor per parameter ([`Drawn`]), applied to both frames' table
//! values: the frames keep the tables' differences and share the error of the one
//! airframe behind them. The default distributions ([`Uncertainty::paper`]):
//!
//! | factor of | distribution | why |
//! |---|---|---|
//! | m, L, K_f, K_h, I_x = I_y, I_z, K_dx = K_dy, K_dz | log-uniform within ±10 % | measured or estimated quantities: a tenth is the spread of a careful rig measurement or CAD estimate of a small vehicle; log-uniform, because the value is positive and its error multiplicative |
//! | I_x = I_y and I_z together | redrawn until both frames are physical bodies | the frames are nearly flat (I_z is 98 % of I_x + I_y), so a larger I_z factor than I_x's often breaks I_z ≤ I_x + I_y; such a pair is drawn again (from the same stream, so still reproducible) |
//! | J_r | log-uniform within a factor [`DEFAULT_JR_FACTOR`] of the configuration's own J_r | each configuration's J_r is its own reading (Table 1's value, or a propeller's estimated as a thin rod, which a motor bell could double); the study asks whether the verdicts survive that reading's uncertainty, not a sweep over every rotor |
//! | the PID gains (Table 3) | fixed | they are the controller under test, not a measurement |
//! | g, τ_m, the motor limits | fixed | assumptions of the configuration, not measurements |
//!
//! A TOML `[uncertainty]` table overrides any of them with the keys of [`Drawn::key`]:
//! `mass = { relative = 0.05 }`, `jr = { factor = 3 }`, `drag_xy = "fixed"`.
//!
//! # Paired draws
//! Draw k's factors multiply both frames' table values, so every shared parameter is
//! the same number in both frames, bit for bit. A draw's numbers come from
//! [`Stream::new`]`(seed, k)`: they depend on the seed and the draw's index only, not
//! on the thread count, nor on which draws fly beside it: the study is [`fly`] (the
//! per-draw outcomes of any set of indices) then [`aggregate`] (the statistics of all
//! of them in index order), which is what lets shards of it fly apart and merge into
//! the same report ([`super::shard`]).
//!
//! # What is reported
//! Per claim and configuration: the fraction of draws in which the claim holds (and
//! holds at least in part), each with its 95 % Wilson interval, at N/4, N/2 and N draws
//! (so a reader sees it settle); the two factors with the largest Spearman rank
//! correlation with the claim's deciding number; and that number's distribution.
//!
//! # Fractions that contradict the nominal verdict
//! With the Wilson interval exact at its ends ([`crate::stats::wilson`]), a fraction's
//! interval excludes the nominal verdict exactly when some draw's verdict differs from
//! it. Every such case is explained by numbers ([`Explanation`]): the fraction of draws
//! that keep the nominal verdict, conditioned on the terciles of the factor that moves
//! it most, and on the 3 × 3 cells of the pair of factors with the largest interaction.
//! The interaction statistic is the correlation of the agreement indicator y with the
//! product of the two factors' centred ranks, (R_i − c)(R_j − c), c = (n + 1)/2. For
//! independently drawn factors its expectation is zero for every additive dependence
//! P(y | x) = g(x_i) + h(x_j) (E[g(x_i)(R_i − c)(R_j − c)] = E[g(x_i)(R_i − c)] E[R_j − c]
//! = 0, and likewise for h): only a dependence on the two together moves it, and its
//! standard error without interaction is about 1/√n. (The inertia factors are not
//! quite independent, since the physical-body redraw couples them; their pair is
//! reported with that caveat.)

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::params::{Params, ParamsSpec};
use crate::stats::{Proportion, Stream, Z_95, pearson, ranks, spearman, wilson};

use super::claims::Verdict;
use super::setup::NamedConfig;

/// A parameter of Tables 1–2 the Monte Carlo study draws one relative error factor for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Drawn {
    /// m.
    Mass,
    /// L.
    ArmLength,
    /// K_f.
    Kf,
    /// K_h.
    Kh,
    /// J_r (of the configuration).
    Jr,
    /// I_x and I_y (one factor: the frames are 4-fold symmetric).
    InertiaXy,
    /// I_z.
    InertiaZ,
    /// K_dx and K_dy (one factor, as for the inertias).
    DragXy,
    /// K_dz.
    DragZ,
}

impl Drawn {
    /// Every drawn factor, in drawing order (the order of [`Draw::factors`]).
    pub const ALL: [Drawn; 9] = [
        Drawn::Mass,
        Drawn::ArmLength,
        Drawn::Kf,
        Drawn::Kh,
        Drawn::Jr,
        Drawn::InertiaXy,
        Drawn::InertiaZ,
        Drawn::DragXy,
        Drawn::DragZ,
    ];

    /// The `[uncertainty]` key.
    pub fn key(self) -> &'static str {
        match self {
            Drawn::Mass => "mass",
            Drawn::ArmLength => "arm_length",
            Drawn::Kf => "kf",
            Drawn::Kh => "kh",
            Drawn::Jr => "jr",
            Drawn::InertiaXy => "inertia_xy",
            Drawn::InertiaZ => "inertia_z",
            Drawn::DragXy => "drag_xy",
            Drawn::DragZ => "drag_z",
        }
    }

    /// The parameter's symbol ("I_x = I_y", "K_dz", "m").
    pub fn symbol(self) -> &'static str {
        match self {
            Drawn::Mass => "m",
            Drawn::ArmLength => "L",
            Drawn::Kf => "K_f",
            Drawn::Kh => "K_h",
            Drawn::Jr => "J_r",
            Drawn::InertiaXy => "I_x = I_y",
            Drawn::InertiaZ => "I_z",
            Drawn::DragXy => "K_dx = K_dy",
            Drawn::DragZ => "K_dz",
        }
    }

    /// Position in [`Drawn::ALL`].
    fn index(self) -> usize {
        Drawn::ALL.iter().position(|d| *d == self).unwrap_or(0)
    }

    /// Multiplies this parameter's table values in `spec` by `f` (J_r is the
    /// configuration's: see [`Draw::jr_factor`]).
    fn scale(self, spec: &mut ParamsSpec, f: f64) {
        match self {
            Drawn::Mass => spec.mass *= f,
            Drawn::ArmLength => spec.arm_length *= f,
            Drawn::Kf => spec.kf *= f,
            Drawn::Kh => spec.kh *= f,
            Drawn::Jr => {}
            Drawn::InertiaXy => {
                spec.inertia[0] *= f;
                spec.inertia[1] *= f;
            }
            Drawn::InertiaZ => spec.inertia[2] *= f,
            Drawn::DragXy => {
                spec.drag[0] *= f;
                spec.drag[1] *= f;
            }
            Drawn::DragZ => spec.drag[2] *= f,
        }
    }
}

/// How one factor is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// 1: the table value.
    Fixed,
    /// Log-uniform over [1 − f, 1 + f].
    Relative(f64),
    /// Log-uniform over [1/f, f] (f > 1).
    Factor(f64),
}

impl Distribution {
    /// Checks the distribution for parameter `key`.
    fn validate(&self, key: &str) -> Result<()> {
        match *self {
            Distribution::Fixed => Ok(()),
            Distribution::Relative(f) if f.is_finite() && f > 0.0 && f < 1.0 => Ok(()),
            Distribution::Relative(f) => Err(Error::invalid(
                format!("uncertainty.{key}.relative"),
                f,
                "must be a fraction strictly between 0 and 1",
            )),
            Distribution::Factor(f) if f.is_finite() && f > 1.0 => Ok(()),
            Distribution::Factor(f) => Err(Error::invalid(
                format!("uncertainty.{key}.factor"),
                f,
                "must be a finite number greater than 1 (the factor is drawn in [1/f, f])",
            )),
        }
    }

    /// The interval [lo, hi] of the factor.
    pub fn bounds(&self) -> [f64; 2] {
        match *self {
            Distribution::Fixed => [1.0, 1.0],
            Distribution::Relative(f) => [1.0 - f, 1.0 + f],
            Distribution::Factor(f) => [1.0 / f, f],
        }
    }

    /// A factor drawn from `s` (1 without drawing when fixed).
    fn draw(&self, s: &mut Stream) -> f64 {
        match *self {
            Distribution::Fixed => 1.0,
            _ => {
                let [lo, hi] = self.bounds();
                s.log_uniform(lo, hi)
            }
        }
    }
}

/// The distributions of every drawn factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Uncertainty {
    /// Per parameter, in [`Drawn::ALL`] order.
    pub distributions: Vec<(Drawn, Distribution)>,
}

/// The default spread of the measured and estimated parameters (±10 %).
pub const DEFAULT_RELATIVE: f64 = 0.1;

/// The default factor of J_r about each configuration's own value: from half to twice
/// it (a propeller's thin-rod estimate without or with a motor bell of the same order).
pub const DEFAULT_JR_FACTOR: f64 = 2.0;

impl Uncertainty {
    /// The defaults of the module table.
    pub fn paper() -> Self {
        Uncertainty {
            distributions: Drawn::ALL
                .iter()
                .map(|&d| {
                    (
                        d,
                        match d {
                            Drawn::Jr => Distribution::Factor(DEFAULT_JR_FACTOR),
                            _ => Distribution::Relative(DEFAULT_RELATIVE),
                        },
                    )
                })
                .collect(),
        }
    }

    /// The distribution of `d`.
    pub fn of(&self, d: Drawn) -> Distribution {
        self.distributions
            .iter()
            .find(|(x, _)| *x == d)
            .map_or(Distribution::Fixed, |(_, dist)| *dist)
    }

    /// Checks every distribution.
    pub fn validate(&self) -> Result<()> {
        for (d, dist) in &self.distributions {
            dist.validate(d.key())?;
        }
        Ok(())
    }

    /// `self` with the `[uncertainty]` table of a TOML text applied; `origin` names the
    /// text in errors.
    pub fn with_toml(&self, text: &str, origin: &str) -> Result<Self> {
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct File {
            #[serde(default)]
            uncertainty: std::collections::BTreeMap<String, Spec>,
        }
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Spec {
            Word(String),
            Table(Table),
        }
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Table {
            relative: Option<f64>,
            factor: Option<f64>,
        }
        let file: File = crate::config::parse_toml(text, origin)?;
        let mut out = self.clone();
        for (key, spec) in file.uncertainty {
            let d = Drawn::ALL
                .into_iter()
                .find(|d| d.key() == key)
                .ok_or_else(|| Error::UnknownName {
                    kind: "uncertain parameter",
                    value: key.clone(),
                    expected: Drawn::ALL.map(Drawn::key).join(", "),
                })?;
            let dist = match spec {
                Spec::Word(w) if w == "fixed" => Distribution::Fixed,
                Spec::Word(w) => {
                    return Err(Error::invalid(
                        format!("uncertainty.{key}"),
                        w,
                        "must be \"fixed\" or a table with `relative` or `factor`",
                    ));
                }
                Spec::Table(Table {
                    relative: Some(f),
                    factor: None,
                }) => Distribution::Relative(f),
                Spec::Table(Table {
                    relative: None,
                    factor: Some(f),
                }) => Distribution::Factor(f),
                Spec::Table(_) => {
                    return Err(Error::invalid(
                        format!("uncertainty.{key}"),
                        "{…}",
                        "needs exactly one of `relative` (a fraction f: [1 − f, 1 + f]) and `factor` (f > 1: [1/f, f])",
                    ));
                }
            };
            dist.validate(&key)?;
            match out.distributions.iter_mut().find(|(x, _)| *x == d) {
                Some(slot) => slot.1 = dist,
                None => out.distributions.push((d, dist)),
            }
        }
        Ok(out)
    }
}

/// Inertia factor pairs to try before giving up on a physical body.
pub const MAX_INERTIA_TRIES: usize = 1000;

/// The triangle inequalities of a rigid body's principal inertias.
fn physical(i: &[f64; 3]) -> bool {
    i[0] <= i[1] + i[2] && i[1] <= i[0] + i[2] && i[2] <= i[0] + i[1]
}

/// One draw: a factor per parameter and the two frames' parameters they make.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The draw's index.
    pub index: u64,
    /// The factors, in [`Drawn::ALL`] order.
    pub factors: [f64; 9],
    /// The plus frame's parameters (Tables 1–2 times the factors; J_r as in Table 1:
    /// the configuration's J_r times [`Draw::jr_factor`] is what flies).
    pub plus: Params,
    /// The cross frame's.
    pub cross: Params,
}

impl Draw {
    /// The factor of `d`.
    pub fn factor(&self, d: Drawn) -> f64 {
        self.factors[d.index()]
    }

    /// The factor on the configuration's own J_r.
    pub fn jr_factor(&self) -> f64 {
        self.factor(Drawn::Jr)
    }
}

/// Draw `index` under `seed`: one factor per parameter, in [`Drawn::ALL`] order, the
/// inertia pair redrawn until both frames are physical bodies.
pub fn draw(u: &Uncertainty, seed: u64, index: u64) -> Result<Draw> {
    let mut s = Stream::new(seed, index);
    let (plus0, cross0) = (Params::paper_plus().spec(), Params::paper_cross().spec());
    let mut factors = [1.0; 9];
    let mut k = 0;
    while k < Drawn::ALL.len() {
        let d = Drawn::ALL[k];
        if d == Drawn::InertiaXy {
            let (dxy, dz) = (u.of(Drawn::InertiaXy), u.of(Drawn::InertiaZ));
            let mut tries = 0;
            loop {
                let (fxy, fz) = (dxy.draw(&mut s), dz.draw(&mut s));
                let ok = [plus0, cross0].iter().all(|t| {
                    physical(&[t.inertia[0] * fxy, t.inertia[1] * fxy, t.inertia[2] * fz])
                });
                if ok {
                    factors[k] = fxy;
                    factors[k + 1] = fz;
                    break;
                }
                tries += 1;
                if tries >= MAX_INERTIA_TRIES {
                    return Err(Error::invalid(
                        "uncertainty.inertia_z",
                        format!("{dz:?} with inertia_xy {dxy:?}"),
                        format!(
                            "no physical inertia (I_z ≤ I_x + I_y in both frames) in {MAX_INERTIA_TRIES} draws: narrow the distributions"
                        ),
                    ));
                }
            }
            k += 2;
        } else {
            factors[k] = u.of(d).draw(&mut s);
            k += 1;
        }
    }
    let make = |mut spec: ParamsSpec| -> Result<Params> {
        for (d, f) in Drawn::ALL.iter().zip(factors) {
            d.scale(&mut spec, f);
        }
        Params::new(spec)
    };
    Ok(Draw {
        index,
        factors,
        plus: make(plus0)?,
        cross: make(cross0)?,
    })
}

/// The names of the drawn factors, in the order of [`Draw::factors`].
pub fn columns() -> Vec<String> {
    Drawn::ALL.iter().map(|d| d.symbol().to_string()).collect()
}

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
    pub unit: super::claims::Unit,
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
fn varied(u: &Uncertainty) -> Vec<Drawn> {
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

/// How many draws to make, and from which seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McConfig {
    /// Draws per configuration.
    pub draws: usize,
    /// The seed of every draw's stream.
    pub seed: u64,
    /// The distributions.
    pub uncertainty: Uncertainty,
    /// The RK4 step of the study's runs, s ([`STUDY_DT`] by default, the audit's own;
    /// another is checked by [`super::accuracy`]).
    pub dt: f64,
}

/// The study's default RK4 step, s: the audit's own ([`crate::run::DEFAULT_DT`]), so
/// that every draw is flown as the nominal runs are. A larger step is no cheaper
/// route to the same fractions here: the accuracy check ([`super::accuracy`]; its
/// convergence table is in the docs) finds deciding numbers of both configurations
/// that move by more than a tenth of their threshold at 2 ms already (the
/// paper-faithful runs' settling times and cross-axis angles, the physical runs'
/// largest change of Ω_r through the motor limits). `--study-dt` flies another step,
/// and `quadspec accuracy --study-dt` checks it first.
pub const STUDY_DT: f64 = crate::run::DEFAULT_DT;

/// The seed of the default study (fixed, so that reruns give the same report).
pub const DEFAULT_SEED: u64 = 20_240_601;

/// Draws per chunk: planned, flown and evaluated together, then dropped (memory stays
/// bounded whatever N is).
const CHUNK: usize = 256;

/// The named configurations the study draws for (the as-printed equations do not fly:
/// every draw would diverge like the nominal runs, so it is left out and the report
/// says so).
pub const CONFIGURATIONS: [NamedConfig; 2] = [NamedConfig::PaperFaithful, NamedConfig::Physical];

/// The study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UncertaintyReport {
    /// Draws per configuration.
    pub draws: usize,
    /// The seed.
    pub seed: u64,
    /// The confidence of the intervals, % ([`CONFIDENCE`]).
    pub confidence_pct: f64,
    /// The probabilities of the reported quantiles, % ([`QUANTILES`]).
    pub quantile_pcts: [f64; 3],
    /// The distributions.
    pub distributions: Uncertainty,
    /// The drawn factors, in the order of [`Draw::factors`].
    pub columns: Vec<Drawn>,
    /// The configurations drawn for.
    pub configurations: Vec<NamedConfig>,
    /// Per claim and configuration.
    pub claims: Vec<ClaimUncertainty>,
    /// Every draw's factors, in draw order (for the explanations).
    #[serde(skip)]
    pub factors: Vec<[f64; 9]>,
    /// Simulations run.
    pub runs: usize,
}

impl UncertaintyReport {
    /// Explains every fraction that contradicts its nominal verdict; `nominal(claim,
    /// configuration)` is the verdict on Tables 1–3.
    pub fn explain(&mut self, nominal: &dyn Fn(&str, NamedConfig) -> Option<Verdict>) {
        let varied = varied(&self.distributions);
        for c in &mut self.claims {
            c.explanation = nominal(c.claim, c.configuration)
                .and_then(|v| explain(v, &c.verdicts, &self.factors, &varied));
        }
    }

    /// The study of `claim` under `configuration`.
    pub fn of(&self, claim: &str, configuration: NamedConfig) -> Option<&ClaimUncertainty> {
        self.claims
            .iter()
            .find(|c| c.claim == claim && c.configuration == configuration)
    }
}

/// The label and unit of a claim's deciding number under one configuration, from the
/// lowest-indexed draw that has the number.
#[derive(Debug, Clone, PartialEq)]
pub struct DecidingLabel {
    /// The draw it was read from.
    pub index: u64,
    /// The number's label.
    pub label: String,
    /// Its unit.
    pub unit: super::claims::Unit,
}

/// What one draw decided: its factors, and per configuration of [`CONFIGURATIONS`] and
/// claim of the registry (configuration-major) the verdict and the deciding number
/// (NaN when the outcome has none).
#[derive(Debug, Clone, PartialEq)]
pub struct DrawOutcome {
    /// The draw's index.
    pub index: u64,
    /// Its factors, in [`Drawn::ALL`] order.
    pub factors: [f64; 9],
    /// The verdicts, `configuration * claims + claim`.
    pub verdicts: Vec<Verdict>,
    /// The deciding numbers, in the order of `verdicts`.
    pub numbers: Vec<f64>,
}

/// Some of a study's draws, flown: everything [`aggregate`] needs from them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Flown {
    /// The draws, in increasing index.
    pub draws: Vec<DrawOutcome>,
    /// Per configuration and claim (as [`DrawOutcome::verdicts`]), the label of the
    /// deciding number from the lowest-indexed of these draws that has it.
    pub labels: Vec<Option<DecidingLabel>>,
    /// Simulations run.
    pub runs: usize,
}

impl Flown {
    /// The union of `parts`, whose draws are disjoint: draws sorted by index, each
    /// label from the lowest-indexed draw, the runs summed.
    pub fn union(parts: Vec<Flown>) -> Flown {
        let mut out = Flown::default();
        for p in parts {
            out.runs += p.runs;
            out.draws.extend(p.draws);
            if out.labels.len() < p.labels.len() {
                out.labels.resize(p.labels.len(), None);
            }
            for (slot, l) in out.labels.iter_mut().zip(p.labels) {
                if let Some(l) = l
                    && slot.as_ref().is_none_or(|s| l.index < s.index)
                {
                    *slot = Some(l);
                }
            }
        }
        out.draws.sort_by_key(|d| d.index);
        out
    }
}

/// Runs the study: every claim under every configuration of [`CONFIGURATIONS`] on
/// `mc.draws` paired draws; `progress(done, total)` after each chunk of runs.
pub fn run(
    cfg: &super::AuditConfig,
    mc: &McConfig,
    needs: &[super::runs::RunRequest],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<UncertaintyReport> {
    let indices: Vec<u64> = (0..mc.draws as u64).collect();
    Ok(aggregate(mc, fly(cfg, mc, needs, &indices, progress)?))
}

/// Flies the draws `indices` (increasing) of the study: what every claim decides under
/// every configuration of [`CONFIGURATIONS`]. A draw's outcome depends on the seed and
/// its index only, not on which other draws fly with it.
pub fn fly(
    cfg: &super::AuditConfig,
    mc: &McConfig,
    needs: &[super::runs::RunRequest],
    indices: &[u64],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Flown> {
    let slots = CONFIGURATIONS.len() * super::claims::registry().len();
    let mut out = Flown {
        draws: Vec::with_capacity(indices.len()),
        labels: vec![None; slots],
        runs: 0,
    };
    out.runs = visit(cfg, mc, needs, indices, progress, &mut |d, _, outcomes| {
        let mut o = DrawOutcome {
            index: d.index,
            factors: d.factors,
            verdicts: Vec::with_capacity(slots),
            numbers: Vec::with_capacity(slots),
        };
        for (slot, (c, outcome)) in out.labels.iter_mut().zip(outcomes) {
            let n = outcome.number(c.headline());
            if slot.is_none() {
                *slot = n.map(|n| DecidingLabel {
                    index: d.index,
                    label: n.label.clone(),
                    unit: n.unit,
                });
            }
            o.verdicts.push(outcome.verdict);
            o.numbers.push(n.map_or(f64::NAN, |n| n.value));
        }
        out.draws.push(o);
    })?;
    Ok(out)
}

/// A claim and what it decided.
pub(crate) type ClaimOutcome = (&'static dyn super::claims::Claim, super::claims::Outcome);

/// Flies the draws `indices` at the study's step [`McConfig::dt`] and hands every draw
/// with its facts and its outcomes (configuration-major, claims in registry order) to `each`, in
/// increasing index; returns the number of runs flown.
pub(crate) fn visit(
    cfg: &super::AuditConfig,
    mc: &McConfig,
    needs: &[super::runs::RunRequest],
    indices: &[u64],
    progress: &(dyn Fn(usize, usize) + Sync),
    each: &mut dyn FnMut(&Draw, &super::facts::Facts, Vec<ClaimOutcome>),
) -> Result<usize> {
    use super::claims::registry;
    use super::facts::Facts;
    use super::runs::RunPlan;
    use super::setup::Vehicle;
    use rayon::prelude::*;

    mc.uncertainty.validate()?;
    crate::error::ensure_positive("study dt", mc.dt)?;
    let cfg = &super::AuditConfig {
        dt: mc.dt,
        ..cfg.clone()
    };
    let claims = registry();
    let setups: Vec<_> = CONFIGURATIONS.iter().map(|n| n.setup()).collect();
    let total = indices.len() * setups.len() * needs.len();
    let mut runs = 0;
    for chunk in indices.chunks(CHUNK) {
        let draws: Vec<Draw> = chunk
            .iter()
            .map(|&k| draw(&mc.uncertainty, mc.seed, k))
            .collect::<Result<_>>()?;
        let vehicles: Vec<Vehicle> = draws
            .iter()
            .map(|d| Vehicle {
                tag: d.index + 1,
                plus: d.plus,
                cross: d.cross,
                jr_factor: d.jr_factor(),
            })
            .collect();
        let mut plan = RunPlan::default();
        for s in &setups {
            for v in &vehicles {
                plan.add_vehicle(s, v, needs, false);
            }
        }
        let planned = plan.len();
        let offset = runs;
        let store = plan.run(cfg, &|done, _| progress(offset + done, total))?;
        runs += planned;
        // Facts and claims per draw on all threads; handed on in draw order.
        let decided = vehicles
            .par_iter()
            .map(|v| {
                let f = Facts::for_vehicle(v, cfg.speed, cfg.duration)?;
                let mut outcomes = Vec::with_capacity(setups.len() * claims.len());
                for s in &setups {
                    let r = store.of_vehicle(s, v.tag);
                    for c in claims {
                        outcomes.push((c, c.evaluate(&r, &f)?));
                    }
                }
                Ok((f, outcomes))
            })
            .collect::<Result<Vec<_>>>()?;
        for (d, (f, outcomes)) in draws.iter().zip(decided) {
            each(d, &f, outcomes);
        }
    }
    Ok(runs)
}

/// The study of the draws `flown` (every index of `mc.draws`, in order): per claim
/// and configuration the fractions, influences and quantiles. A claim's deciding label
/// is that of the first configuration whose draws have the number.
pub fn aggregate(mc: &McConfig, flown: Flown) -> UncertaintyReport {
    let claims = super::claims::registry();
    let varied = varied(&mc.uncertainty);
    let factors: Vec<[f64; 9]> = flown.draws.iter().map(|d| d.factors).collect();
    let mut out = Vec::new();
    for (ci, c) in claims.iter().enumerate() {
        let label = (0..CONFIGURATIONS.len())
            .find_map(|si| flown.labels.get(si * claims.len() + ci).cloned().flatten());
        for (si, n) in CONFIGURATIONS.iter().enumerate() {
            let slot = si * claims.len() + ci;
            let values: Vec<f64> = flown.draws.iter().map(|d| d.numbers[slot]).collect();
            let verdicts: Vec<Verdict> = flown.draws.iter().map(|d| d.verdicts[slot]).collect();
            out.push(ClaimUncertainty {
                claim: c.id(),
                configuration: *n,
                deciding: c.headline(),
                deciding_label: label.as_ref().map_or(String::new(), |l| l.label.clone()),
                unit: label.as_ref().map_or(super::claims::Unit::One, |l| l.unit),
                convergence: convergence(&verdicts),
                influential: influential(&varied, &factors, &values),
                quantiles: quantiles(&values),
                values,
                verdicts,
                explanation: None,
            });
        }
    }
    UncertaintyReport {
        draws: mc.draws,
        seed: mc.seed,
        confidence_pct: 100.0 * CONFIDENCE,
        quantile_pcts: QUANTILES.map(|q| 100.0 * q),
        distributions: mc.uncertainty.clone(),
        columns: Drawn::ALL.to_vec(),
        configurations: CONFIGURATIONS.to_vec(),
        claims: out,
        factors,
        runs: flown.runs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_depend_only_on_seed_and_index_and_stay_in_their_ranges() {
        let u = Uncertainty::paper();
        let a = draw(&u, 7, 42).expect("draw");
        assert_eq!(a, draw(&u, 7, 42).expect("draw"));
        assert_ne!(draw(&u, 7, 43).expect("draw"), a);
        for d in Drawn::ALL {
            let [lo, hi] = u.of(d).bounds();
            assert!((lo..=hi).contains(&a.factor(d)), "{d:?}: {}", a.factor(d));
        }
        assert_eq!(columns().len(), Drawn::ALL.len());
    }

    /// Both frames are one airframe: every parameter Tables 1–2 give both frames is
    /// the same number in both, bit for bit, and each frame's own entries are its
    /// table value times the same factor (so the tables' differences are kept).
    #[test]
    fn paired_draws_share_the_shared_parameters_bit_for_bit() {
        let u = Uncertainty::paper();
        let (tp, tc) = (Params::paper_plus(), Params::paper_cross());
        for k in 0..200 {
            let d = draw(&u, 11, k).expect("draw");
            let (p, c) = (&d.plus, &d.cross);
            for (a, b) in [
                (p.mass, c.mass),
                (p.arm_length, c.arm_length),
                (p.kf, c.kf),
                (p.kh, c.kh),
                (p.jr, c.jr),
                (p.inertia[2], c.inertia[2]),
                (p.drag[2], c.drag[2]),
            ] {
                assert_eq!(a.to_bits(), b.to_bits(), "draw {k}");
            }
            let fxy = d.factor(Drawn::InertiaXy);
            let fd = d.factor(Drawn::DragXy);
            for i in 0..2 {
                assert_eq!(p.inertia[i].to_bits(), (tp.inertia[i] * fxy).to_bits());
                assert_eq!(c.inertia[i].to_bits(), (tc.inertia[i] * fxy).to_bits());
                assert_eq!(p.drag[i].to_bits(), (tp.drag[i] * fd).to_bits());
                assert_eq!(c.drag[i].to_bits(), (tc.drag[i] * fd).to_bits());
            }
            assert!(physical(&p.inertia) && physical(&c.inertia), "draw {k}");
        }
    }

    #[test]
    fn the_toml_table_overrides_and_rejects_what_it_cannot_use() {
        let u = Uncertainty::paper()
            .with_toml(
                "[uncertainty]\nmass = { relative = 0.05 }\njr = { factor = 3 }\ndrag_xy = \"fixed\"\n",
                "t",
            )
            .expect("valid");
        assert_eq!(u.of(Drawn::Mass), Distribution::Relative(0.05));
        assert_eq!(u.of(Drawn::Jr), Distribution::Factor(3.0));
        assert_eq!(u.of(Drawn::DragXy), Distribution::Fixed);
        let d = draw(&u, 1, 0).expect("draw");
        assert_eq!(d.plus.drag[0], Params::paper_plus().drag[0]);
        for bad in [
            "[uncertainty]\nmass = { relative = 1.5 }\n",
            "[uncertainty]\nmas = \"fixed\"\n",
            "[uncertainty]\njr = { factor = 0.5 }\n",
            "[uncertainty]\njr = { range = [1e-5, 1e-3] }\n",
            "[uncertainty]\nkf = { relative = 0.1, factor = 2.0 }\n",
            "[uncertainty]\nkh = \"wide\"\n",
        ] {
            assert!(Uncertainty::paper().with_toml(bad, "t").is_err(), "{bad}");
        }
    }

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

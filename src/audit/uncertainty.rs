//! Verdicts under uncertainty: every claim re-decided over random draws of the paper's
//! parameters, per named configuration.
//!
//! # Distributions, stated once
//! Every verdict of the audit rests on one parameter set, Tables 1–3 to four digits.
//! The paper measured K_d in a flow simulator, estimated K_f and K_h on a test rig, took
//! the inertias from a CAD model, and its J_r is tens of times a propeller's. The
//! default distributions ([`Uncertainty::paper`]):
//!
//! | parameter | distribution | why |
//! |---|---|---|
//! | m, L, K_f, K_h, K_dx, K_dy, K_dz | log-uniform within ±10 % of the table value | measured or estimated quantities: a tenth is the spread of a careful rig measurement or CAD estimate of a small vehicle; log-uniform, because the value is positive and its error multiplicative |
//! | I_x, I_y, I_z | the same, truncated to physical bodies | Table 2's frames are nearly flat (I_z is 98 % of I_x + I_y), so independent draws often break I_z ≤ I_x + I_y; such a triple is drawn again (from the same stream, so still reproducible) |
//! | J_r | log-uniform over [1e-5, 1e-2] kg·m² | from a propeller alone (a 10-inch propeller is about 8e-5) to beyond Table 1's 4.5e-3: the paper gives no derivation of its value |
//! | the PID gains | fixed | they are the controller under test, not an uncertainty |
//! | g, τ_m, the motor limits | fixed | assumptions of the configuration, not measurements |
//!
//! A TOML `[uncertainty]` table overrides any of them with the keys of `[params]`:
//! `mass = { relative = 0.05 }`, `jr = { range = [1e-5, 1e-3] }`, `kd = "fixed"`.
//!
//! # Paired draws
//! Draw k fixes one value of every shared parameter (m, L, K_f, K_h, J_r) for both
//! frames, and one value of each frame's own Table 1/2 entries (inertia, drag) for each
//! frame; the plus and the cross frame of draw k therefore differ only where the paper
//! gives them different values. A draw's numbers come from [`Stream::new`]`(seed, k)`:
//! they depend on the seed and the draw's index only, not on the thread count.
//!
//! # What is reported
//! Per claim and configuration: the fraction of draws in which the claim holds (and
//! holds at least in part), each with its 95 % Wilson interval, at N/4, N/2 and N draws
//! (so a reader sees it settle); the two parameters with the largest Spearman rank
//! correlation with the claim's deciding number; and that number's distribution.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::params::Params;
use crate::stats::{Proportion, Stream, Z_95, spearman, wilson};

/// A parameter the Monte Carlo study draws, by its `[params]` key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Drawn {
    /// m, shared.
    Mass,
    /// L, shared.
    ArmLength,
    /// K_f, shared.
    Kf,
    /// K_h, shared.
    Kh,
    /// J_r, shared.
    Jr,
    /// (I_x, I_y, I_z), per frame.
    Inertia,
    /// (K_dx, K_dy, K_dz), per frame.
    Drag,
}

impl Drawn {
    /// Every drawn parameter, in drawing order.
    pub const ALL: [Drawn; 7] = [
        Drawn::Mass,
        Drawn::ArmLength,
        Drawn::Kf,
        Drawn::Kh,
        Drawn::Jr,
        Drawn::Inertia,
        Drawn::Drag,
    ];

    /// The `[params]` key.
    pub fn key(self) -> &'static str {
        match self {
            Drawn::Mass => "mass",
            Drawn::ArmLength => "arm_length",
            Drawn::Kf => "kf",
            Drawn::Kh => "kh",
            Drawn::Jr => "jr",
            Drawn::Inertia => "inertia",
            Drawn::Drag => "drag",
        }
    }

    /// Components: 1 for a scalar, 3 for a vector.
    pub fn components(self) -> usize {
        match self {
            Drawn::Inertia | Drawn::Drag => 3,
            _ => 1,
        }
    }

    /// True when each frame draws its own value (its Table 1/2 entries differ).
    pub fn per_frame(self) -> bool {
        matches!(self, Drawn::Inertia | Drawn::Drag)
    }

    /// The name of component `k` for the influence table ("I_x", "K_dz", "m").
    pub fn component_name(self, k: usize) -> &'static str {
        match self {
            Drawn::Mass => "m",
            Drawn::ArmLength => "L",
            Drawn::Kf => "K_f",
            Drawn::Kh => "K_h",
            Drawn::Jr => "J_r",
            Drawn::Inertia => ["I_x", "I_y", "I_z"][k.min(2)],
            Drawn::Drag => ["K_dx", "K_dy", "K_dz"][k.min(2)],
        }
    }
}

/// How one parameter is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// The table value.
    Fixed,
    /// Log-uniform within ± this fraction of the table value: [v (1 − f), v (1 + f)].
    Relative(f64),
    /// Log-uniform over an absolute range [lo, hi].
    Range(f64, f64),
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
            Distribution::Range(lo, hi)
                if lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi =>
            {
                Ok(())
            }
            Distribution::Range(lo, hi) => Err(Error::invalid(
                format!("uncertainty.{key}.range"),
                format!("[{lo}, {hi}]"),
                "must be two positive finite numbers, the first not above the second",
            )),
        }
    }

    /// A draw for the table value `v`.
    fn draw(&self, v: f64, s: &mut Stream) -> f64 {
        match *self {
            Distribution::Fixed => v,
            Distribution::Relative(f) => s.log_uniform(v * (1.0 - f), v * (1.0 + f)),
            Distribution::Range(lo, hi) => s.log_uniform(lo, hi),
        }
    }
}

/// The distributions of every drawn parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Uncertainty {
    /// Per parameter, in [`Drawn::ALL`] order.
    pub distributions: Vec<(Drawn, Distribution)>,
}

/// The default spread of the measured and estimated parameters (±10 %).
pub const DEFAULT_RELATIVE: f64 = 0.1;

/// The default range of J_r, kg·m².
pub const DEFAULT_JR_RANGE: [f64; 2] = [1e-5, 1e-2];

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
                            Drawn::Jr => {
                                Distribution::Range(DEFAULT_JR_RANGE[0], DEFAULT_JR_RANGE[1])
                            }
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
            range: Option<[f64; 2]>,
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
                        "must be \"fixed\" or a table with `relative` or `range`",
                    ));
                }
                Spec::Table(Table {
                    relative: Some(f),
                    range: None,
                }) => Distribution::Relative(f),
                Spec::Table(Table {
                    relative: None,
                    range: Some([lo, hi]),
                }) => Distribution::Range(lo, hi),
                Spec::Table(_) => {
                    return Err(Error::invalid(
                        format!("uncertainty.{key}"),
                        "{…}",
                        "needs exactly one of `relative` (a fraction) and `range` ([lo, hi])",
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

/// Inertia draws to try before giving up on a physical body.
pub const MAX_INERTIA_TRIES: usize = 1000;

/// The triangle inequalities of a rigid body's principal inertias.
fn physical(i: &[f64; 3]) -> bool {
    i[0] <= i[1] + i[2] && i[1] <= i[0] + i[2] && i[2] <= i[0] + i[1]
}

/// One draw: the plus and the cross frame's parameters, and the drawn values in the
/// order of [`columns`].
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The draw's index.
    pub index: u64,
    /// The plus frame's parameters.
    pub plus: Params,
    /// The cross frame's.
    pub cross: Params,
    /// The drawn values, one per column of [`columns`].
    pub values: Vec<f64>,
}

/// The names of the drawn values, in the order of [`Draw::values`]: shared parameters
/// once, per-frame ones once per frame ("plus I_x", …).
pub fn columns() -> Vec<String> {
    let mut out = Vec::new();
    for d in Drawn::ALL {
        if d.per_frame() {
            for frame in ["plus", "cross"] {
                for k in 0..d.components() {
                    out.push(format!("{frame} {}", d.component_name(k)));
                }
            }
        } else {
            out.push(d.component_name(0).to_string());
        }
    }
    out
}

/// Draw `index` under `seed`: shared parameters once for both frames, per-frame ones
/// for each frame, in the fixed order of [`columns`].
pub fn draw(u: &Uncertainty, seed: u64, index: u64) -> Result<Draw> {
    let mut s = Stream::new(seed, index);
    let (mut p, mut c) = (Params::paper_plus().spec(), Params::paper_cross().spec());
    let mut values = Vec::new();
    for d in Drawn::ALL {
        let dist = u.of(d);
        match d {
            Drawn::Mass | Drawn::ArmLength | Drawn::Kf | Drawn::Kh | Drawn::Jr => {
                let slot_p: &mut f64 = match d {
                    Drawn::Mass => &mut p.mass,
                    Drawn::ArmLength => &mut p.arm_length,
                    Drawn::Kf => &mut p.kf,
                    Drawn::Kh => &mut p.kh,
                    _ => &mut p.jr,
                };
                let v = dist.draw(*slot_p, &mut s);
                *slot_p = v;
                match d {
                    Drawn::Mass => c.mass = v,
                    Drawn::ArmLength => c.arm_length = v,
                    Drawn::Kf => c.kf = v,
                    Drawn::Kh => c.kh = v,
                    _ => c.jr = v,
                }
                values.push(v);
            }
            Drawn::Drag => {
                for spec in [&mut p, &mut c] {
                    for x in spec.drag.iter_mut() {
                        *x = dist.draw(*x, &mut s);
                        values.push(*x);
                    }
                }
            }
            Drawn::Inertia => {
                for spec in [&mut p, &mut c] {
                    let table = spec.inertia;
                    let mut tries = 0;
                    spec.inertia = loop {
                        let i = table.map(|x| dist.draw(x, &mut s));
                        if physical(&i) {
                            break i;
                        }
                        tries += 1;
                        if tries >= MAX_INERTIA_TRIES {
                            return Err(Error::invalid(
                                "uncertainty.inertia",
                                format!("{table:?}"),
                                format!(
                                    "no physical inertia (I_z ≤ I_x + I_y and its permutations) in {MAX_INERTIA_TRIES} draws: narrow the distribution"
                                ),
                            ));
                        }
                    };
                    values.extend(spec.inertia);
                }
            }
        }
    }
    Ok(Draw {
        index,
        plus: Params::new(p)?,
        cross: Params::new(c)?,
        values,
    })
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

/// A parameter's influence on a deciding number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Influence {
    /// The parameter (a column of [`columns`]).
    pub parameter: String,
    /// Spearman's rank correlation with the deciding number.
    pub spearman: f64,
}

/// A claim under one configuration, over the draws.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimUncertainty {
    /// The claim.
    pub claim: &'static str,
    /// The configuration.
    pub configuration: &'static str,
    /// The deciding number's key (the claim's headline).
    pub deciding: &'static str,
    /// What it is, in words.
    pub deciding_label: String,
    /// Its unit.
    pub unit: super::claims::Unit,
    /// At N/4, N/2 and N draws.
    pub convergence: Vec<Convergence>,
    /// The two parameters with the largest |ρ|.
    pub influential: Vec<Influence>,
    /// The deciding number per draw (for the histogram).
    #[serde(skip)]
    pub values: Vec<f64>,
    /// Its 5 %, 50 % and 95 % quantiles.
    pub quantiles: [f64; 3],
}

/// The fractions at N/4, N/2 and N of `verdicts` (1 holds, 0.5 in part, 0 not).
pub fn convergence(verdicts: &[super::claims::Verdict]) -> Vec<Convergence> {
    use super::claims::Verdict;
    let n = verdicts.len();
    [n / 4, n / 2, n]
        .into_iter()
        .filter(|&k| k > 0)
        .filter_map(|k| {
            let v = &verdicts[..k];
            let holds = v.iter().filter(|x| **x == Verdict::Holds).count();
            let part = v.iter().filter(|x| **x != Verdict::DoesNotHold).count();
            Some(Convergence {
                draws: k,
                holds: wilson(holds, k, Z_95)?,
                at_least_in_part: wilson(part, k, Z_95)?,
            })
        })
        .collect()
}

/// The two columns with the largest |Spearman ρ| against `values` (finite pairs only).
pub fn influential(columns: &[String], draws: &[Vec<f64>], values: &[f64]) -> Vec<Influence> {
    let mut out: Vec<Influence> = columns
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let (x, y): (Vec<f64>, Vec<f64>) = draws
                .iter()
                .zip(values)
                .filter(|(_, v)| v.is_finite())
                .map(|(d, v)| (d[j], *v))
                .unzip();
            Influence {
                parameter: name.clone(),
                spearman: spearman(&x, &y),
            }
        })
        .collect();
    out.sort_by(|a, b| b.spearman.abs().total_cmp(&a.spearman.abs()));
    out.truncate(2);
    out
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
    use super::*;

    #[test]
    fn draws_are_paired_and_depend_only_on_seed_and_index() {
        let u = Uncertainty::paper();
        let a = draw(&u, 7, 42).expect("draw");
        let b = draw(&u, 7, 42).expect("draw");
        assert_eq!(a, b);
        // Shared parameters are the same in both frames; the frames' own entries differ.
        assert_eq!(a.plus.mass, a.cross.mass);
        assert_eq!(a.plus.jr, a.cross.jr);
        assert_eq!(a.plus.kf, a.cross.kf);
        assert_ne!(a.plus.inertia, a.cross.inertia);
        assert_eq!(a.values.len(), columns().len());
        // Within the stated ranges.
        let p = Params::paper_plus();
        assert!((a.plus.mass / p.mass - 1.0).abs() <= DEFAULT_RELATIVE);
        assert!((DEFAULT_JR_RANGE[0]..=DEFAULT_JR_RANGE[1]).contains(&a.plus.jr));
        assert_ne!(draw(&u, 7, 43).expect("draw"), a);
    }

    #[test]
    fn the_toml_table_overrides_and_rejects_what_it_cannot_use() {
        let u = Uncertainty::paper()
            .with_toml("[uncertainty]\nmass = { relative = 0.05 }\njr = { range = [1e-4, 1e-3] }\ndrag = \"fixed\"\n", "t")
            .expect("valid");
        assert_eq!(u.of(Drawn::Mass), Distribution::Relative(0.05));
        assert_eq!(u.of(Drawn::Jr), Distribution::Range(1e-4, 1e-3));
        assert_eq!(u.of(Drawn::Drag), Distribution::Fixed);
        let d = draw(&u, 1, 0).expect("draw");
        assert_eq!(d.plus.drag, Params::paper_plus().drag);
        for bad in [
            "[uncertainty]\nmass = { relative = 1.5 }\n",
            "[uncertainty]\nmas = \"fixed\"\n",
            "[uncertainty]\njr = { range = [1e-3, 1e-4] }\n",
            "[uncertainty]\nkf = { relative = 0.1, range = [1.0, 2.0] }\n",
            "[uncertainty]\nkh = \"wide\"\n",
        ] {
            assert!(Uncertainty::paper().with_toml(bad, "t").is_err(), "{bad}");
        }
    }

    #[test]
    fn convergence_reports_quarter_half_and_all_draws() {
        use crate::audit::claims::Verdict;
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
}

/// The seed of the default study (fixed, so that reruns give the same report).
pub const DEFAULT_SEED: u64 = 20_240_601;

/// Draws per chunk: planned, flown and evaluated together, then dropped (memory stays
/// bounded whatever N is).
const CHUNK: usize = 256;

/// The named configurations the study draws for (the as-printed equations do not fly:
/// every draw would diverge like the nominal runs, so it is left out and the report
/// says so).
pub const CONFIGURATIONS: [super::setup::NamedConfig; 2] = [
    super::setup::NamedConfig::PaperFaithful,
    super::setup::NamedConfig::Physical,
];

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
    /// The drawn values' names.
    pub columns: Vec<String>,
    /// The configurations drawn for.
    pub configurations: Vec<&'static str>,
    /// Per claim and configuration.
    pub claims: Vec<ClaimUncertainty>,
    /// Simulations run.
    pub runs: usize,
}

/// Runs the study: every claim under every configuration of [`CONFIGURATIONS`] on
/// `mc.draws` paired draws; `progress(done, total)` after each chunk of runs.
pub fn run(
    cfg: &super::AuditConfig,
    mc: &McConfig,
    needs: &[super::runs::RunRequest],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<UncertaintyReport> {
    use super::claims::{Verdict, registry};
    use super::facts::Facts;
    use super::runs::RunPlan;
    use super::setup::Vehicle;
    use rayon::prelude::*;

    mc.uncertainty.validate()?;
    let claims = registry();
    let setups: Vec<_> = CONFIGURATIONS.iter().map(|n| n.setup()).collect();
    // Per configuration and claim: the verdicts and the deciding numbers, in draw order.
    let mut verdicts =
        vec![vec![Vec::<Verdict>::with_capacity(mc.draws); claims.len()]; setups.len()];
    let mut numbers = vec![vec![Vec::<f64>::with_capacity(mc.draws); claims.len()]; setups.len()];
    let mut drawn: Vec<Vec<f64>> = Vec::with_capacity(mc.draws);
    let mut labels: Vec<Option<(String, super::claims::Unit)>> = vec![None; claims.len()];
    let mut runs = 0;
    let total = mc.draws * setups.len() * needs.len();
    for start in (0..mc.draws).step_by(CHUNK) {
        let end = (start + CHUNK).min(mc.draws);
        let draws: Vec<Draw> = (start..end)
            .map(|k| draw(&mc.uncertainty, mc.seed, k as u64))
            .collect::<Result<_>>()?;
        let vehicles: Vec<Vehicle> = draws
            .iter()
            .map(|d| Vehicle {
                tag: d.index + 1,
                plus: d.plus,
                cross: d.cross,
                jr_from_setup: false,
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
        let facts: Vec<Facts> = vehicles
            .par_iter()
            .map(|v| Facts::for_vehicle(v, cfg.speed, cfg.duration))
            .collect::<Result<_>>()?;
        for (si, s) in setups.iter().enumerate() {
            for (v, f) in vehicles.iter().zip(&facts) {
                let r = store.of_vehicle(s, v.tag);
                for (ci, c) in claims.iter().enumerate() {
                    let o = c.evaluate(&r, f)?;
                    verdicts[si][ci].push(o.verdict);
                    let n = o.number(c.headline());
                    if labels[ci].is_none() {
                        labels[ci] = n.map(|n| (n.label.clone(), n.unit));
                    }
                    numbers[si][ci].push(n.map_or(f64::NAN, |n| n.value));
                }
            }
        }
        drawn.extend(draws.into_iter().map(|d| d.values));
    }
    let cols = columns();
    let mut out = Vec::new();
    for (ci, c) in claims.iter().enumerate() {
        for (si, n) in CONFIGURATIONS.iter().enumerate() {
            let values = std::mem::take(&mut numbers[si][ci]);
            out.push(ClaimUncertainty {
                claim: c.id(),
                configuration: n.name(),
                deciding: c.headline(),
                deciding_label: labels[ci].as_ref().map_or(String::new(), |l| l.0.clone()),
                unit: labels[ci]
                    .as_ref()
                    .map_or(super::claims::Unit::One, |l| l.1),
                convergence: convergence(&verdicts[si][ci]),
                influential: influential(&cols, &drawn, &values),
                quantiles: quantiles(&values),
                values,
            });
        }
    }
    Ok(UncertaintyReport {
        draws: mc.draws,
        seed: mc.seed,
        confidence_pct: 100.0 * CONFIDENCE,
        quantile_pcts: QUANTILES.map(|q| 100.0 * q),
        distributions: mc.uncertainty.clone(),
        columns: cols,
        configurations: CONFIGURATIONS.iter().map(|n| n.name()).collect(),
        claims: out,
        runs,
    })
}

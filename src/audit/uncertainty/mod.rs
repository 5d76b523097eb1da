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
//! [`crate::stats::Stream::new`]`(seed, k)`: they depend on the seed and the draw's index only, not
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

use serde::Serialize;

use crate::error::Result;

use super::claims::Verdict;
use super::setup::NamedConfig;

mod draws;
mod statistics;

pub use draws::*;
use statistics::varied;
pub use statistics::*;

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

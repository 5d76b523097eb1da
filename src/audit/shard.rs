//! The Monte Carlo study in shards: the draws split over processes or machines, each
//! share written as a file, and the files merged into the report a single process
//! would have written, byte for byte.
//!
//! # Why the split is exact
//! Draw k's factors come from its own random stream ([`crate::stats::Stream::new`]`(seed,
//! k)`), and its runs fly independently of the draws beside them, so a draw's verdicts
//! and deciding numbers are the same whichever process flies it. The study's statistics
//! ([`uncertainty::aggregate`]) are a function of the per-draw outcomes in index order.
//! A shard therefore stores each of its draws' factors, verdicts and deciding numbers
//! (the numbers exactly: shortest round-trip decimals), and the merge sorts the union by
//! index and aggregates it as the single process does.
//!
//! # Which draws a shard flies
//! Shard K of M flies the draws k with k mod M = K − 1 (interleaved, not contiguous
//! blocks). Every shard is then a systematic sample of the whole index range: its
//! draws are spread over the study like the study's own, so the shares cost the same
//! to within one draw even if the cost of a draw drifted with its index, and any
//! finished shard is already a smaller study of the same seed to look at. The shares'
//! sizes differ by at most one; a draw's owner is read off its index (k mod M + 1),
//! which is what lets the merge name the missing shard.
//!
//! # The file
//! JSON lines (`shard-K-of-M.jsonl`): a header line ([`Header`]: the format and its
//! version, the crate version, seed, N, M, K, the hash of the whole audit
//! configuration, what rebuilds that configuration, the runs flown, the deciding
//! numbers' labels), then one line per draw ([`Line`]: index, factors, verdict codes
//! ([`VERDICTS`]), deciding numbers; a missing number is `null`, an infinite one
//! `"inf"` or `"-inf"`).
//!
//! # What the merge checks
//! Every file has the format, the crate version of the merging quadspec, and the first
//! file's seed, N, M and configuration hash ("foreign" otherwise); every share K in 1..=M
//! appears exactly once ("doubled", "missing"), and holds exactly the draws of its
//! share, in increasing order ("incomplete", "malformed"). Together these give every
//! draw index of 0..N exactly once. Only then is anything flown or written.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, ShardFault};
use crate::run::Engine;

use super::AuditConfig;
use super::claims::{NotEvaluable, Unit, Verdict};
use super::uncertainty::{self, DecidingLabel, DrawOutcome, Flown, Uncertainty};

/// The header's format name.
pub const FORMAT: &str = "quadspec-monte-carlo-shard";

/// The version of the file layout.
pub const FORMAT_VERSION: u32 = 1;

/// Every verdict, in code order: a draw's verdict is stored as its position here.
pub const VERDICTS: [Verdict; 6] = [
    Verdict::Holds,
    Verdict::HoldsInPart,
    Verdict::DoesNotHold,
    Verdict::NotEvaluable(NotEvaluable::Diverged),
    Verdict::NotEvaluable(NotEvaluable::Censored),
    Verdict::NotEvaluable(NotEvaluable::NotPhysical),
];

/// The code of `v` (its position in [`VERDICTS`]); the `match` is exhaustive so that a
/// new verdict does not compile until it has a code.
fn verdict_code(v: Verdict) -> u8 {
    match v {
        Verdict::Holds => 0,
        Verdict::HoldsInPart => 1,
        Verdict::DoesNotHold => 2,
        Verdict::NotEvaluable(NotEvaluable::Diverged) => 3,
        Verdict::NotEvaluable(NotEvaluable::Censored) => 4,
        Verdict::NotEvaluable(NotEvaluable::NotPhysical) => 5,
    }
}

/// Every unit a deciding number can have (to read a label's unit back).
const UNITS: [Unit; 16] = [
    Unit::Deg,
    Unit::RadPerS,
    Unit::S,
    Unit::J,
    Unit::W,
    Unit::Nm,
    Unit::Pct,
    Unit::PerS,
    Unit::RadPerSNm,
    Unit::MomentRatio,
    Unit::One,
    Unit::KgPerM,
    Unit::Count,
    Unit::N,
    Unit::MPerS,
    Unit::KgM2,
];

/// The unit's name as the report writes it (its serde name).
fn unit_name(u: Unit) -> Result<String> {
    match serde_json::to_value(u) {
        Ok(serde_json::Value::String(s)) => Ok(s),
        other => Err(super::internal(format!(
            "unit {u:?} serialised as {other:?}"
        ))),
    }
}

/// Shard K of M.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShardId {
    /// K, from 1.
    pub shard: usize,
    /// M.
    pub shards: usize,
}

impl std::str::FromStr for ShardId {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let bad = || {
            Error::invalid(
                "shard",
                s,
                "must be K/M with whole numbers 1 ≤ K ≤ M (shard K of M, e.g. 2/8)",
            )
        };
        let (k, m) = s.trim().split_once('/').ok_or_else(bad)?;
        let (shard, shards) = (
            k.trim().parse::<usize>().map_err(|_| bad())?,
            m.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if shard == 0 || shard > shards {
            return Err(bad());
        }
        Ok(ShardId { shard, shards })
    }
}

impl std::fmt::Display for ShardId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.shard, self.shards)
    }
}

impl ShardId {
    /// The draw indices of this share of `draws`: K − 1, K − 1 + M, ... (module docs).
    pub fn indices(self, draws: usize) -> Vec<u64> {
        (self.shard - 1..draws)
            .step_by(self.shards)
            .map(|k| k as u64)
            .collect()
    }

    /// The share that owns draw `index` among `shards`.
    pub fn owner(index: u64, shards: usize) -> usize {
        (index % shards as u64) as usize + 1
    }

    /// The file name of this shard.
    pub fn file_name(self) -> String {
        self.file_name_with("shard-")
    }

    /// The file name of this shard, beginning with `prefix`.
    pub fn file_name_with(self, prefix: &str) -> String {
        format!("{prefix}{}-of-{}.jsonl", self.shard, self.shards)
    }

    /// Checks that every share of `draws` has a draw.
    pub fn validate(self, draws: usize) -> Result<()> {
        if draws == 0 {
            return Err(Error::invalid(
                "draws",
                0,
                "a sharded study needs at least one draw (--draws N with N > 0)",
            ));
        }
        if self.shards > draws {
            return Err(Error::invalid(
                "shard",
                self,
                format!("M must not exceed the draws ({draws}), so that every shard has one"),
            ));
        }
        Ok(())
    }
}

/// The audit configurations a shard can name: the two the command line builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Base {
    /// [`AuditConfig::paper`].
    Paper,
    /// [`AuditConfig::quick`].
    Quick,
}

/// What rebuilds a shard's audit configuration: the base, and what the command line
/// sets on it (the draws and the seed are the header's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudySpec {
    /// The base configuration.
    pub base: Base,
    /// The engine (by its name).
    #[serde(deserialize_with = "engine_by_name")]
    pub engine: Engine,
    /// The distributions.
    pub uncertainty: Uncertainty,
}

impl StudySpec {
    /// The spec of `cfg`, which must be a base configuration with only the study and
    /// the engine changed (what the command line and the Python bindings build).
    pub fn of(cfg: &AuditConfig) -> Result<Self> {
        let base = if cfg.name == AuditConfig::quick().name {
            Base::Quick
        } else {
            Base::Paper
        };
        let spec = StudySpec {
            base,
            engine: cfg.engine,
            uncertainty: cfg.mc.uncertainty.clone(),
        };
        if spec.config(cfg.mc.draws, cfg.mc.seed)? != *cfg {
            return Err(Error::invalid(
                "audit configuration",
                &cfg.name,
                "a sharded study's configuration must be the paper's or the quick one with only the draws, seed, distributions and engine changed",
            ));
        }
        Ok(spec)
    }

    /// The configuration with `draws` draws from `seed`.
    pub fn config(&self, draws: usize, seed: u64) -> Result<AuditConfig> {
        let mut cfg = match self.base {
            Base::Paper => AuditConfig::paper(),
            Base::Quick => AuditConfig::quick(),
        };
        cfg.mc.draws = draws;
        cfg.mc.seed = seed;
        cfg.mc.uncertainty = self.uncertainty.clone();
        cfg.mc.uncertainty.validate()?;
        cfg.engine = self.engine;
        Ok(cfg)
    }
}

/// An [`Engine`] read from its name.
fn engine_by_name<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Engine, D::Error> {
    let name = String::deserialize(d)?;
    name.parse().map_err(serde::de::Error::custom)
}

/// The hash of an audit configuration: 64-bit FNV-1a of its compact JSON, in hex. It
/// tells apart shards of different configurations, not adversarial ones.
pub fn config_hash(cfg: &AuditConfig) -> Result<String> {
    let text =
        serde_json::to_string(cfg).map_err(|e| super::internal(format!("config JSON: {e}")))?;
    Ok(fnv1a64(&text))
}

/// 64-bit FNV-1a of `text`, in hex after `fnv1a64:`.
pub fn fnv1a64(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// A deciding number's label in the header.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LabelRecord {
    /// The draw it was read from.
    pub index: u64,
    /// The label.
    pub label: String,
    /// The unit's name.
    pub unit: String,
}

/// A shard file's first line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// [`FORMAT`].
    pub format: String,
    /// [`FORMAT_VERSION`].
    pub format_version: u32,
    /// The version of the quadspec that flew it.
    pub crate_version: String,
    /// The seed.
    pub seed: u64,
    /// N, the study's draws.
    pub draws: usize,
    /// K.
    pub shard: usize,
    /// M.
    pub shards: usize,
    /// [`config_hash`] of the audit configuration.
    pub config_hash: String,
    /// What rebuilds it.
    pub study: StudySpec,
    /// Draws in this file.
    pub count: usize,
    /// Simulations flown.
    pub runs: usize,
    /// Per configuration and claim, the deciding number's label from this shard's
    /// lowest-indexed draw that has it.
    pub labels: Vec<Option<LabelRecord>>,
}

/// A deciding number, exactly: finite as a number, NaN (no number) as `null`, an
/// infinity as `"inf"` or `"-inf"`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact(pub f64);

impl Serialize for Exact {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self.0 {
            x if x.is_finite() => s.serialize_f64(x),
            x if x.is_nan() => s.serialize_none(),
            x if x > 0.0 => s.serialize_str("inf"),
            _ => s.serialize_str("-inf"),
        }
    }
}

impl<'de> Deserialize<'de> for Exact {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Repr {
            Number(f64),
            Word(String),
        }
        match Option::<Repr>::deserialize(d)? {
            None => Ok(Exact(f64::NAN)),
            Some(Repr::Number(x)) => Ok(Exact(x)),
            Some(Repr::Word(w)) if w == "inf" => Ok(Exact(f64::INFINITY)),
            Some(Repr::Word(w)) if w == "-inf" => Ok(Exact(f64::NEG_INFINITY)),
            Some(Repr::Word(w)) => Err(serde::de::Error::custom(format!(
                "`{w}` is not a number, null, \"inf\" or \"-inf\""
            ))),
        }
    }
}

/// One draw's line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Line {
    /// The draw's index.
    pub k: u64,
    /// Its factors, in the order of [`uncertainty::Drawn::ALL`].
    pub f: [f64; 9],
    /// The verdict codes ([`VERDICTS`]), configuration-major as
    /// [`DrawOutcome::verdicts`].
    pub v: Vec<u8>,
    /// The deciding numbers, in the same order.
    pub x: Vec<Exact>,
}

/// A shard read back: its header and what it flew.
#[derive(Debug, Clone, PartialEq)]
pub struct Shard {
    /// Where it came from (in errors).
    pub path: String,
    /// The header.
    pub header: Header,
    /// The draws.
    pub flown: Flown,
}

/// Flies shard `id` of the study of `cfg` and returns the shard file's text;
/// `progress(done, total)` after each chunk of runs.
pub fn fly(
    cfg: &AuditConfig,
    id: ShardId,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<String> {
    cfg.validate()?;
    id.validate(cfg.mc.draws)?;
    let study = StudySpec::of(cfg)?;
    let flown = uncertainty::fly(
        cfg,
        &cfg.mc,
        &super::needs(),
        &id.indices(cfg.mc.draws),
        progress,
    )?;
    let labels = flown
        .labels
        .iter()
        .map(|l| {
            l.as_ref()
                .map(|l| {
                    Ok(LabelRecord {
                        index: l.index,
                        label: l.label.clone(),
                        unit: unit_name(l.unit)?,
                    })
                })
                .transpose()
        })
        .collect::<Result<_>>()?;
    let header = Header {
        format: FORMAT.into(),
        format_version: FORMAT_VERSION,
        crate_version: env!("CARGO_PKG_VERSION").into(),
        seed: cfg.mc.seed,
        draws: cfg.mc.draws,
        shard: id.shard,
        shards: id.shards,
        config_hash: config_hash(cfg)?,
        study,
        count: flown.draws.len(),
        runs: flown.runs,
        labels,
    };
    let mut out = json_line(&header)?;
    for d in &flown.draws {
        out.push_str(&json_line(&Line {
            k: d.index,
            f: d.factors,
            v: d.verdicts.iter().map(|v| verdict_code(*v)).collect(),
            x: d.numbers.iter().map(|x| Exact(*x)).collect(),
        })?);
    }
    Ok(out)
}

/// `v` as one compact JSON line.
pub(crate) fn json_line<T: Serialize>(v: &T) -> Result<String> {
    let mut s =
        serde_json::to_string(v).map_err(|e| super::internal(format!("a shard line: {e}")))?;
    s.push('\n');
    Ok(s)
}

/// Reads a shard file's text; `path` names it in errors.
pub fn read(path: &str, text: &str) -> Result<Shard> {
    let malformed = |line: usize, message: String| {
        Error::Shard(ShardFault::Malformed {
            path: path.into(),
            line,
            message,
        })
    };
    let mut lines = text.lines();
    let first = lines
        .next()
        .ok_or_else(|| malformed(1, "the file is empty".into()))?;
    // The format first, so that another file reads as "not a shard", not as a field
    // missing from one.
    let probe: serde_json::Value = serde_json::from_str(first)
        .map_err(|e| malformed(1, format!("the header is not JSON: {e}")))?;
    if probe.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
        return Err(malformed(
            1,
            format!("the header's format is not `{FORMAT}`"),
        ));
    }
    if probe
        .get("format_version")
        .and_then(serde_json::Value::as_u64)
        != Some(u64::from(FORMAT_VERSION))
    {
        return Err(malformed(
            1,
            format!(
                "format version {}, this quadspec reads {FORMAT_VERSION}",
                probe["format_version"]
            ),
        ));
    }
    let header: Header =
        serde_json::from_value(probe).map_err(|e| malformed(1, format!("the header: {e}")))?;
    if header.shards == 0 || header.shard == 0 || header.shard > header.shards {
        return Err(malformed(
            1,
            format!(
                "shard {}/{} is not K/M with 1 ≤ K ≤ M",
                header.shard, header.shards
            ),
        ));
    }
    let id = ShardId {
        shard: header.shard,
        shards: header.shards,
    };
    let slots = slots();
    if header.labels.len() != slots {
        return Err(malformed(
            1,
            format!(
                "{} labels, not one per configuration and claim ({slots})",
                header.labels.len()
            ),
        ));
    }
    let labels = header
        .labels
        .iter()
        .map(|l| {
            l.as_ref()
                .map(|l| {
                    let unit = UNITS
                        .into_iter()
                        .find(|u| unit_name(*u).is_ok_and(|n| n == l.unit))
                        .ok_or_else(|| malformed(1, format!("unknown unit `{}`", l.unit)))?;
                    Ok(DecidingLabel {
                        index: l.index,
                        label: l.label.clone(),
                        unit,
                    })
                })
                .transpose()
        })
        .collect::<Result<_>>()?;
    let mut draws = Vec::with_capacity(header.count);
    let mut expected = id.indices(header.draws).into_iter();
    for (n, text) in lines.enumerate() {
        let line = n + 2;
        let l: Line = serde_json::from_str(text)
            .map_err(|e| malformed(line, format!("a draw's line: {e}")))?;
        match expected.next() {
            Some(k) if k == l.k => {}
            Some(k) => {
                return Err(malformed(
                    line,
                    format!(
                        "draw {} where shard {id} of {} draws has draw {k}",
                        l.k, header.draws
                    ),
                ));
            }
            None => {
                return Err(malformed(
                    line,
                    format!(
                        "draw {} beyond the share of shard {id} of {} draws",
                        l.k, header.draws
                    ),
                ));
            }
        }
        if l.v.len() != slots || l.x.len() != slots {
            return Err(malformed(
                line,
                format!(
                    "{} verdicts and {} numbers, not {slots} of each",
                    l.v.len(),
                    l.x.len()
                ),
            ));
        }
        let verdicts =
            l.v.iter()
                .map(|c| {
                    VERDICTS
                        .get(usize::from(*c))
                        .copied()
                        .ok_or_else(|| malformed(line, format!("verdict code {c}")))
                })
                .collect::<Result<_>>()?;
        draws.push(DrawOutcome {
            index: l.k,
            factors: l.f,
            verdicts,
            numbers: l.x.iter().map(|x| x.0).collect(),
        });
    }
    let share = id.indices(header.draws).len();
    if draws.len() != share || header.count != share {
        return Err(Error::Shard(ShardFault::Incomplete {
            path: path.into(),
            shard: id.shard,
            shards: id.shards,
            found: draws.len(),
            expected: share,
        }));
    }
    Ok(Shard {
        path: path.into(),
        flown: Flown {
            draws,
            labels,
            runs: header.runs,
        },
        header,
    })
}

/// Configurations times claims: the verdicts of one draw.
fn slots() -> usize {
    uncertainty::CONFIGURATIONS.len() * super::claims::registry().len()
}

/// What the merge checks of a shard's header, whatever the study it belongs to (the
/// Monte Carlo study's draws here, a parameter sweep's points in [`crate::sweep`]).
#[derive(Debug, Clone, Copy)]
pub struct Share<'a> {
    /// The file (in errors).
    pub path: &'a str,
    /// The version of the quadspec that flew it.
    pub crate_version: &'a str,
    /// The seed, if the study has one.
    pub seed: Option<u64>,
    /// N, the study's items (draws or points).
    pub count: usize,
    /// K of M.
    pub id: ShardId,
    /// The hash of what the study flies.
    pub hash: &'a str,
}

/// What a study calls its N and its hash, in the merge's errors.
#[derive(Debug, Clone, Copy)]
pub struct ShareNames {
    /// N: "draw count N", "point count N".
    pub count: &'static str,
    /// The hash: "configuration hash", "sweep hash".
    pub hash: &'static str,
}

/// Checks that `shares` make one study: the crate version of this quadspec, the first
/// share's seed, N, M and hash in every share (N and the hash called `names` in
/// errors), every K of 1..=M exactly once; the K missing are turned into the error by
/// `missing`.
pub fn check_shares(
    shares: &[Share<'_>],
    names: ShareNames,
    missing: impl FnOnce(Vec<usize>) -> ShardFault,
) -> Result<()> {
    let first = shares.first().ok_or(Error::Shard(ShardFault::NoShards))?;
    let version = env!("CARGO_PKG_VERSION");
    let seed = |s: Option<u64>| s.map_or("none".to_string(), |s| s.to_string());
    let mut owners: Vec<Option<String>> = vec![None; first.id.shards];
    for s in shares {
        let foreign = |field: &'static str, found: String, expected: String, reference: String| {
            Error::Shard(ShardFault::Foreign {
                path: s.path.into(),
                field,
                found,
                expected,
                reference,
            })
        };
        if s.crate_version != version {
            return Err(foreign(
                "quadspec version",
                s.crate_version.into(),
                version.into(),
                "this quadspec".into(),
            ));
        }
        let reference = format!("`{}`", first.path);
        for (field, found, expected) in [
            ("seed", seed(s.seed), seed(first.seed)),
            (names.count, s.count.to_string(), first.count.to_string()),
            (
                "shard count M",
                s.id.shards.to_string(),
                first.id.shards.to_string(),
            ),
            (names.hash, s.hash.into(), first.hash.into()),
        ] {
            if found != expected {
                return Err(foreign(field, found, expected, reference));
            }
        }
        let slot = &mut owners[s.id.shard - 1];
        if let Some(other) = slot {
            return Err(Error::Shard(ShardFault::Doubled {
                shard: s.id.shard,
                shards: s.id.shards,
                first: other.clone(),
                second: s.path.into(),
            }));
        }
        *slot = Some(s.path.into());
    }
    let absent: Vec<usize> = (1..=first.id.shards)
        .filter(|k| owners[k - 1].is_none())
        .collect();
    if absent.is_empty() {
        Ok(())
    } else {
        Err(Error::Shard(missing(absent)))
    }
}

/// Checks that `shards` make one study (module docs, "What the merge checks") and
/// returns its configuration and every draw, in index order.
pub fn assemble(shards: Vec<Shard>) -> Result<(AuditConfig, Flown)> {
    let first = shards
        .first()
        .ok_or(Error::Shard(ShardFault::NoShards))?
        .clone();
    let h0 = &first.header;
    let shares: Vec<Share<'_>> = shards
        .iter()
        .map(|s| Share {
            path: &s.path,
            crate_version: &s.header.crate_version,
            seed: Some(s.header.seed),
            count: s.header.draws,
            id: ShardId {
                shard: s.header.shard,
                shards: s.header.shards,
            },
            hash: &s.header.config_hash,
        })
        .collect();
    let names = ShareNames {
        count: "draw count N",
        hash: "configuration hash",
    };
    check_shares(&shares, names, |missing| ShardFault::Missing {
        missing,
        shards: h0.shards,
        draws: h0.draws,
        seed: h0.seed,
    })?;
    let cfg = h0.study.config(h0.draws, h0.seed)?;
    let hash = config_hash(&cfg)?;
    if hash != h0.config_hash {
        return Err(Error::Shard(ShardFault::Foreign {
            path: first.path.clone(),
            field: "configuration hash",
            found: h0.config_hash.clone(),
            expected: hash,
            reference: "the configuration its header describes, as this quadspec builds it".into(),
        }));
    }
    let flown = Flown::union(shards.into_iter().map(|s| s.flown).collect());
    Ok((cfg, flown))
}

/// The audit of the study the `shards` make: the nominal audit flown here, the Monte
/// Carlo study read from the shards; errors before anything is flown when they do not
/// make one study.
pub fn merge(
    shards: Vec<Shard>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<super::AuditReport> {
    let (cfg, flown) = assemble(shards)?;
    let study = uncertainty::aggregate(&cfg.mc, flown);
    super::run_audit_with(&cfg, progress, &|_| Ok(study.clone()))
}

/// The shard files of `paths`: a file as it is, a folder's `shard-*-of-*.jsonl` in name
/// order.
pub fn read_paths(paths: &[String]) -> Result<Vec<Shard>> {
    shard_files(paths, "shard-")?
        .into_iter()
        .map(|f| {
            let text = crate::config::read_text(&f, crate::error::FileKind::Shard)?;
            read(&f, &text)
        })
        .collect()
}

/// The files of `paths`: a file as it is, a folder's `{prefix}*-of-*.jsonl` in name
/// order (a folder without one is an error).
pub fn shard_files(paths: &[String], prefix: &'static str) -> Result<Vec<String>> {
    let mut out = Vec::new();
    for p in paths {
        let path = std::path::Path::new(p);
        if !path.is_dir() {
            out.push(p.clone());
            continue;
        }
        let entries = std::fs::read_dir(path).map_err(|e| Error::Unreadable {
            kind: crate::error::FileKind::Shard,
            path: p.clone(),
            message: e.to_string(),
        })?;
        let mut names: Vec<String> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with(prefix) && n.contains("-of-") && n.ends_with(".jsonl"))
            .collect();
        names.sort();
        if names.is_empty() {
            return Err(Error::Shard(ShardFault::EmptyFolder {
                path: p.clone(),
                pattern: prefix,
            }));
        }
        out.extend(
            names
                .into_iter()
                .map(|n| path.join(n).display().to_string()),
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_ids_parse_and_interleave_the_draws() {
        let id: ShardId = "2/3".parse().expect("valid");
        assert_eq!(
            id,
            ShardId {
                shard: 2,
                shards: 3
            }
        );
        assert_eq!(id.indices(8), [1, 4, 7]);
        assert_eq!(id.file_name(), "shard-2-of-3.jsonl");
        // Every index of 0..N in exactly one share, each owned by its share.
        let n = 11;
        let mut all: Vec<u64> = (1..=4)
            .flat_map(|k| {
                let id = ShardId {
                    shard: k,
                    shards: 4,
                };
                let ix = id.indices(n);
                assert!(ix.iter().all(|&i| ShardId::owner(i, 4) == k));
                ix
            })
            .collect();
        all.sort_unstable();
        assert_eq!(all, (0..n as u64).collect::<Vec<_>>());
        for bad in ["0/2", "3/2", "1", "a/b", "1/0", "-1/2", ""] {
            assert!(bad.parse::<ShardId>().is_err(), "{bad}");
        }
        assert!(id.validate(0).is_err());
        assert!(
            ShardId {
                shard: 1,
                shards: 5
            }
            .validate(4)
            .is_err()
        );
        assert!(id.validate(3).is_ok());
    }

    #[test]
    fn verdict_codes_are_positions_in_the_table() {
        for (k, v) in VERDICTS.iter().enumerate() {
            assert_eq!(usize::from(verdict_code(*v)), k);
        }
    }

    #[test]
    fn every_unit_has_a_distinct_name() {
        let names: Vec<String> = UNITS.iter().map(|u| unit_name(*u).expect("name")).collect();
        for (i, a) in names.iter().enumerate() {
            assert!(!names[i + 1..].contains(a), "{a} twice");
        }
    }

    /// A deciding number comes back as the same f64, bit for bit (finite, signed zero,
    /// subnormal, extreme), and the non-finite ones as what they were.
    #[test]
    fn exact_numbers_round_trip_bit_for_bit() {
        let mut s = crate::stats::Stream::new(3, 0);
        let mut values = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE / 3.0,
            f64::MAX,
            -f64::MAX,
            0.1 + 0.2,
            1e-300,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        values.extend((0..2000).map(|_| s.log_uniform(1e-12, 1e12) * (s.uniform() - 0.5)));
        let text = serde_json::to_string(&values.iter().map(|x| Exact(*x)).collect::<Vec<_>>())
            .expect("json");
        let back: Vec<Exact> = serde_json::from_str(&text).expect("read");
        for (a, b) in values.iter().zip(&back) {
            assert_eq!(a.to_bits(), b.0.to_bits(), "{a:e}");
        }
        let nan: Exact = serde_json::from_str("null").expect("null");
        assert!(nan.0.is_nan());
        assert_eq!(
            serde_json::to_string(&Exact(f64::NAN)).expect("json"),
            "null"
        );
        assert!(serde_json::from_str::<Exact>("\"nan\"").is_err());
    }

    #[test]
    fn a_file_that_is_not_a_shard_is_malformed_at_its_line() {
        let fault = |text: &str| match read("f.jsonl", text) {
            Err(Error::Shard(f)) => f,
            other => panic!("{other:?}"),
        };
        assert!(matches!(fault(""), ShardFault::Malformed { line: 1, .. }));
        assert!(matches!(
            fault("# a csv\n1,2\n"),
            ShardFault::Malformed { line: 1, .. }
        ));
        assert!(matches!(
            fault("{\"format\": \"something-else\"}\n"),
            ShardFault::Malformed { line: 1, .. }
        ));
    }

    #[test]
    fn a_configuration_the_command_line_cannot_build_is_not_sharded() {
        let mut cfg = AuditConfig::quick();
        cfg.jr_sweep.push(1.0);
        assert!(StudySpec::of(&cfg).is_err());
        let cfg = AuditConfig::quick();
        let spec = StudySpec::of(&cfg).expect("quick");
        assert_eq!(spec.base, Base::Quick);
        assert_eq!(spec.config(cfg.mc.draws, cfg.mc.seed).expect("config"), cfg);
        assert_ne!(
            config_hash(&cfg).expect("hash"),
            config_hash(&AuditConfig::paper()).expect("hash")
        );
    }
}

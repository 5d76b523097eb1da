//! Parameter sweeps: many closed-loop runs over a grid or a random design of the
//! settings `quadspec simulate --config` reads, each run's kept metrics written as a
//! row of CSV and JSON ([`output`]), sharded and merged like the Monte Carlo study.
//!
//! # The sweep file
//! ```toml
//! metrics = ["max_abs_roll_deg", "max_cross_axis_deg", "settled"]
//! configuration = "paper-faithful" # optional: as `simulate --configuration`
//! engine = "kernel"                # optional: kernel (default) or readable
//!
//! [base]                           # any setting of `simulate --config`
//! scenario = "roll45"
//! duration = 2.0
//!
//! [design]
//! kind = "grid"                    # or "random", with `seed` and `points`
//!
//! [[axis]]
//! key = "frame"
//! values = ["plus", "cross"]
//!
//! [[axis]]
//! key = "params.jr"                # a dotted key of the settings
//! values = [0.001, 0.0045]         # random design: `values` (one drawn), or
//!                                  # `min`, `max` and `log = true` for log-uniform
//! ```
//!
//! A point's settings are the base with each axis's key set to the point's value, laid
//! over the named configuration when one is given (as `simulate --configuration X
//! --config FILE`), so that every point is a run `quadspec simulate` flies with the
//! same settings, and its row holds the same numbers as `simulate --json` prints.
//!
//! # The points
//! A grid's points are the Cartesian product of its axes' values, in row-major order:
//! the last axis varies fastest. Point k of axes with n₁, …, n_A values takes value
//! index ⌊k / (n_{a+1} ⋯ n_A)⌋ mod n_a on axis a.
//!
//! A random design's point k draws from its own stream, [`Stream::new`]`(seed, k)`, one
//! uniform u ∈ [0, 1) per axis in the file's order: the value of index ⌊u n⌋ of a list,
//! min + u (max − min) of a range, or exp(ln min + u (ln max − ln min)) of a log range.
//! Point k's values therefore depend only on the seed, k and the axes, which is what
//! lets any process fly any point.
//!
//! # What is checked before anything flies
//! The file's keys and types (with line and column), the design (a grid's axes list
//! values; a random design has a seed, at least one point and finite ranges), every
//! axis key (a setting of `simulate --config`, tried on the base), and then every point
//! of the share flown: its settings resolved as `simulate` resolves them, so that a
//! value out of range is an error naming the point, not a failed row. A point whose
//! run diverges or whose integrator fails is a row with the failure and no metrics.

pub mod metric;
pub mod output;

use rayon::prelude::*;
use serde::Deserialize;

use crate::audit::setup::NamedConfig;
use crate::audit::shard::ShardId;
use crate::config::Settings;
use crate::error::{Error, ErrorKind, FileKind, Result};
use crate::run::Engine;
use crate::scenario::SimConfig;
use crate::stats::Stream;

pub use metric::{Metric, Value};

/// The sweep file as written (its keys checked, its meaning not yet).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    metrics: Vec<String>,
    configuration: Option<String>,
    engine: Option<String>,
    #[serde(default)]
    base: Settings,
    design: DesignTable,
    #[serde(default)]
    axis: Vec<AxisTable>,
}

/// The base table as written, to set the axes' keys in.
#[derive(Debug, Deserialize)]
struct RawBase {
    #[serde(default)]
    base: toml::Table,
}

/// The `[design]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignTable {
    kind: String,
    seed: Option<u64>,
    points: Option<usize>,
}

/// An `[[axis]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisTable {
    key: String,
    values: Option<Vec<toml::Value>>,
    min: Option<f64>,
    max: Option<f64>,
    log: Option<bool>,
}

/// How the points are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design {
    /// The Cartesian product of the axes' values.
    Grid,
    /// `points` points drawn from `seed`.
    Random {
        /// The seed.
        seed: u64,
        /// How many points.
        points: usize,
    },
}

/// The values an axis takes.
#[derive(Debug, Clone, PartialEq)]
pub enum Levels {
    /// These values (a grid's; one drawn per point in a random design).
    List(Vec<toml::Value>),
    /// A range of numbers (random designs only).
    Range {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
        /// Log-uniform instead of uniform.
        log: bool,
    },
}

/// One axis: a setting's dotted key and its levels.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The dotted key, e.g. `params.jr`.
    pub key: String,
    /// Its values.
    pub levels: Levels,
}

/// A sweep read and checked.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Where it came from (in errors and messages).
    pub origin: String,
    /// The file's text (carried by the shards, so that the merge needs no file).
    pub text: String,
    /// The design.
    pub design: Design,
    /// The axes, in the file's order.
    pub axes: Vec<Axis>,
    /// The metrics kept, in the file's order.
    pub metrics: Vec<Metric>,
    /// The named configuration under the base, if any.
    pub named: Option<NamedConfig>,
    /// The engine.
    pub engine: Engine,
    base: toml::Table,
}

/// One flown point.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The point's index.
    pub point: u64,
    /// The engine that flew it, if it flew to the end.
    pub engine: Option<Engine>,
    /// Why the run failed (a divergence, an integrator failure), if it did.
    pub failure: Option<String>,
    /// The kept metrics, in the sweep's order (absent for a failed run).
    pub values: Vec<Value>,
}

/// A bad sweep file: `field` named, `rule` what it must be.
fn bad(field: &str, value: impl std::fmt::Display, rule: impl Into<String>) -> Error {
    Error::invalid(field, value, rule)
}

impl Sweep {
    /// Reads and checks the sweep file at `path`.
    pub fn from_file(path: &str) -> Result<Sweep> {
        let text = crate::config::read_text(path, FileKind::Config)?;
        Sweep::from_toml_str(&text, path)
    }

    /// Parses and checks a sweep file's text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Sweep> {
        let file: File = crate::config::parse_toml(text, origin)?;
        let RawBase { base } = crate::config::parse_toml(text, origin)?;
        let metrics = file
            .metrics
            .iter()
            .map(|m| m.parse::<Metric>())
            .collect::<Result<Vec<_>>>()?;
        if metrics.is_empty() {
            return Err(bad(
                "metrics",
                "[]",
                format!(
                    "name at least one metric to keep: {}",
                    Metric::ALL.map(Metric::name).join(", ")
                ),
            ));
        }
        file.base
            .reject_keys_of_other_commands(crate::config::Command::Simulate)?;
        let design = design(&file.design)?;
        let axes = file
            .axis
            .iter()
            .map(|a| axis(a, design))
            .collect::<Result<Vec<_>>>()?;
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.key == a.key) {
                return Err(bad("[[axis]] key", &a.key, "each key may be swept once"));
            }
        }
        let sweep = Sweep {
            origin: origin.into(),
            text: text.into(),
            design,
            axes,
            metrics,
            named: file.configuration.as_deref().map(str::parse).transpose()?,
            engine: file
                .engine
                .as_deref()
                .map_or(Ok(Engine::Kernel), str::parse)?,
            base,
        };
        sweep.points()?;
        sweep.check_keys()?;
        Ok(sweep)
    }

    /// Every axis key is a setting: its first value set on the base reads as settings.
    fn check_keys(&self) -> Result<()> {
        for a in &self.axes {
            let value = match &a.levels {
                Levels::List(v) => v[0].clone(),
                Levels::Range { min, .. } => toml::Value::Float(*min),
            };
            let mut table = self.base.clone();
            set(&mut table, &a.key, value)?;
            settings_of(table).map_err(|message| {
                bad(
                    "[[axis]] key",
                    &a.key,
                    format!("must be a setting of `quadspec simulate --config` (docs/configuration.md): {message}"),
                )
            })?;
        }
        Ok(())
    }

    /// N, the number of points.
    pub fn points(&self) -> Result<usize> {
        match self.design {
            Design::Random { points, .. } => Ok(points),
            Design::Grid => self.axes.iter().try_fold(1usize, |n, a| match &a.levels {
                Levels::List(v) => n.checked_mul(v.len()).ok_or_else(|| {
                    bad(
                        "[[axis]]",
                        &a.key,
                        "the grid has more points than this machine can count",
                    )
                }),
                Levels::Range { .. } => Err(Error::internal("a grid axis with a range")),
            }),
        }
    }

    /// The hash of the sweep file's text (shards of different files are foreign).
    pub fn hash(&self) -> String {
        crate::audit::shard::fnv1a64(&self.text)
    }

    /// Point `k`'s value on every axis (module docs, "The points").
    pub fn values(&self, k: u64) -> Vec<toml::Value> {
        match self.design {
            Design::Grid => {
                let mut rest = k;
                let mut out: Vec<toml::Value> = self
                    .axes
                    .iter()
                    .rev()
                    .map(|a| match &a.levels {
                        Levels::List(v) => {
                            let n = v.len() as u64;
                            let i = rest % n;
                            rest /= n;
                            v[i as usize].clone()
                        }
                        Levels::Range { min, .. } => toml::Value::Float(*min),
                    })
                    .collect();
                out.reverse();
                out
            }
            Design::Random { seed, .. } => {
                let mut s = Stream::new(seed, k);
                self.axes
                    .iter()
                    .map(|a| {
                        let u = s.uniform();
                        match &a.levels {
                            Levels::List(v) => {
                                v[((u * v.len() as f64) as usize).min(v.len() - 1)].clone()
                            }
                            Levels::Range {
                                min,
                                max,
                                log: false,
                            } => toml::Value::Float(min + u * (max - min)),
                            Levels::Range {
                                min,
                                max,
                                log: true,
                            } => toml::Value::Float(
                                (min.ln() + u * (max.ln() - min.ln()))
                                    .exp()
                                    .clamp(*min, *max),
                            ),
                        }
                    })
                    .collect()
            }
        }
    }

    /// Point `k`'s settings, as `simulate --configuration X --config FILE` would have
    /// them.
    pub fn settings(&self, k: u64) -> Result<Settings> {
        let mut table = self.base.clone();
        for (a, v) in self.axes.iter().zip(self.values(k)) {
            set(&mut table, &a.key, v)?;
        }
        let layered = settings_of(table).map_err(|message| self.at(k, bad("point", k, message)))?;
        Ok(match self.named {
            Some(n) => n.settings().overridden_by(&layered),
            None => layered,
        })
    }

    /// Point `k`'s run, resolved and checked; an error names the point.
    pub fn config(&self, k: u64) -> Result<SimConfig> {
        self.settings(k)?.resolve().map_err(|e| self.at(k, e))
    }

    /// `e` as the error of point `k`.
    fn at(&self, k: u64, e: Error) -> Error {
        if matches!(e, Error::SweepPoint { .. }) {
            return e;
        }
        let values = self
            .axes
            .iter()
            .zip(self.values(k))
            .map(|(a, v)| format!("{} = {v}", a.key))
            .collect::<Vec<_>>()
            .join(", ");
        Error::SweepPoint {
            point: k,
            values,
            source: Box::new(e),
        }
    }

    /// The points of shard `id` (every shard must have one).
    pub fn share(&self, id: ShardId) -> Result<Vec<u64>> {
        let n = self.points()?;
        if id.shards > n {
            return Err(bad(
                "shard",
                id,
                format!("M must not exceed the sweep's points ({n}), so that every shard has one"),
            ));
        }
        Ok(id.indices(n))
    }

    /// Flies the points `indices` (every one resolved first, so that bad input stops
    /// the sweep before anything flies); `progress(steps)` after each point with its
    /// vehicle-steps. The rows come back in the order of `indices`.
    pub fn fly(&self, indices: &[u64], progress: &(dyn Fn(u64) + Sync)) -> Result<Vec<Row>> {
        indices
            .par_iter()
            .try_for_each(|&k| self.config(k).map(|_| ()))?;
        indices
            .par_iter()
            .map(|&k| {
                let row = self.fly_point(k);
                if let Ok((_, steps)) = &row {
                    progress(*steps);
                }
                row.map(|(r, _)| r)
            })
            .collect()
    }

    /// The vehicle-steps of point `k` (for the progress rate).
    pub fn steps(cfg: &SimConfig) -> u64 {
        (cfg.duration / cfg.dt).round() as u64
    }

    /// Point `k` flown: its row and its vehicle-steps.
    fn fly_point(&self, k: u64) -> Result<(Row, u64)> {
        let cfg = self.config(k)?;
        let run = if self.named.is_some_and(NamedConfig::printed) {
            crate::audit::printed::simulate_any(&cfg, None)
        } else {
            crate::kernel::simulate_any(&cfg, self.engine, None)
        };
        let row = match run {
            Ok(s) => Row {
                point: k,
                engine: Some(s.engine),
                failure: None,
                values: self.metrics.iter().map(|m| m.of(&s)).collect(),
            },
            Err(e) if e.kind() == ErrorKind::RunFailed => Row {
                point: k,
                engine: None,
                failure: Some(e.to_string()),
                values: vec![Value::Absent; self.metrics.len()],
            },
            Err(e) => return Err(self.at(k, e)),
        };
        Ok((row, Sweep::steps(&cfg)))
    }
}

/// The settings a table reads as, or the deserializer's message.
fn settings_of(table: toml::Table) -> std::result::Result<Settings, String> {
    toml::Value::Table(table)
        .try_into::<Settings>()
        .map_err(|e| e.message().trim().to_string())
}

/// Sets the dotted `key` in `table` to `value`, making the tables on the way.
fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<()> {
    let (path, last) = match key.rsplit_once('.') {
        Some((path, last)) => (path.split('.').collect::<Vec<_>>(), last),
        None => (Vec::new(), key),
    };
    let mut t = table;
    for part in path {
        t = match t
            .entry(part)
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        {
            toml::Value::Table(inner) => inner,
            _ => {
                return Err(bad(
                    "[[axis]] key",
                    key,
                    format!("`{part}` is a value in [base], not a table"),
                ));
            }
        };
    }
    t.insert(last.into(), value);
    Ok(())
}

/// The `[design]` table, checked.
fn design(d: &DesignTable) -> Result<Design> {
    match (d.kind.trim(), d.seed, d.points) {
        ("grid", None, None) => Ok(Design::Grid),
        ("grid", _, _) => Err(bad(
            "design",
            "grid",
            "a grid's points are its axes' product: `seed` and `points` belong to kind = \"random\"",
        )),
        ("random", Some(_), Some(0)) => Err(bad(
            "design.points",
            0,
            "a random design needs at least one point",
        )),
        ("random", Some(seed), Some(points)) => Ok(Design::Random { seed, points }),
        ("random", _, _) => Err(bad(
            "design",
            "random",
            "a random design needs `seed` (a whole number) and `points` (how many)",
        )),
        (other, _, _) => Err(Error::UnknownName {
            kind: "design kind",
            value: other.into(),
            expected: "grid, random".into(),
        }),
    }
}

/// An `[[axis]]` table, checked for `design`.
fn axis(a: &AxisTable, design: Design) -> Result<Axis> {
    let key = a.key.trim();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(bad(
            "[[axis]] key",
            &a.key,
            "must be a setting's dotted key, e.g. `speed` or `params.jr`",
        ));
    }
    let levels = match (&a.values, a.min, a.max, a.log) {
        (Some(v), None, None, None) => {
            if v.is_empty() {
                return Err(bad(
                    &format!("[[axis]] {key}"),
                    "[]",
                    "an empty list of values leaves the sweep without points: give at least one",
                ));
            }
            if let Some(x) = v.iter().find(|x| {
                !matches!(
                    x,
                    toml::Value::String(_)
                        | toml::Value::Integer(_)
                        | toml::Value::Float(_)
                        | toml::Value::Boolean(_)
                )
            }) {
                return Err(bad(
                    &format!("[[axis]] {key}"),
                    x,
                    "each value must be a number, a string or a boolean",
                ));
            }
            Levels::List(v.clone())
        }
        (None, Some(min), Some(max), log) => {
            let log = log.unwrap_or(false);
            if design == Design::Grid {
                return Err(bad(
                    &format!("[[axis]] {key}"),
                    format!("min = {min}, max = {max}"),
                    "a grid axis lists its `values`; ranges belong to kind = \"random\"",
                ));
            }
            if !(min.is_finite() && max.is_finite() && min <= max && (!log || min > 0.0)) {
                return Err(bad(
                    &format!("[[axis]] {key}"),
                    format!("min = {min}, max = {max}"),
                    if log {
                        "a log range needs finite 0 < min ≤ max"
                    } else {
                        "a range needs finite min ≤ max"
                    },
                ));
            }
            Levels::Range { min, max, log }
        }
        _ => {
            return Err(bad(
                &format!("[[axis]] {key}"),
                "",
                "give either `values = [...]` or `min` and `max` (with `log = true` for log-uniform)",
            ));
        }
    };
    Ok(Axis {
        key: key.into(),
        levels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(design: &str, axes: &str) -> Sweep {
        Sweep::from_toml_str(
            &format!(
                "metrics = [\"energy_j\"]\n[base]\nduration = 0.1\n[design]\n{design}\n{axes}"
            ),
            "<t>",
        )
        .expect("sweep")
    }

    const AXES: &str = "[[axis]]\nkey = \"frame\"\nvalues = [\"plus\", \"cross\"]\n\
                        [[axis]]\nkey = \"params.jr\"\nvalues = [1e-3, 2e-3, 3e-3]\n\
                        [[axis]]\nkey = \"speed\"\nvalues = [1.0, 2.0]\n";

    /// A grid's points are the Cartesian product of its axes in row-major order: the
    /// last axis fastest.
    #[test]
    fn a_grids_points_are_the_cartesian_product_last_axis_fastest() {
        let g = sweep("kind = \"grid\"", AXES);
        assert_eq!(g.points().expect("N"), 12);
        let mut k = 0;
        for frame in ["plus", "cross"] {
            for jr in [1e-3, 2e-3, 3e-3] {
                for speed in [1.0, 2.0] {
                    let expected = vec![
                        toml::Value::String(frame.into()),
                        toml::Value::Float(jr),
                        toml::Value::Float(speed),
                    ];
                    assert_eq!(g.values(k), expected, "point {k}");
                    let cfg = g.config(k).expect("point");
                    assert_eq!(
                        (cfg.frame_name(), cfg.params.jr, cfg.speed),
                        (frame, jr, speed)
                    );
                    k += 1;
                }
            }
        }
    }

    /// A random design's point k depends only on (seed, k): the same in another
    /// parse and in a design of more points, another for another seed, and inside
    /// its ranges and lists.
    #[test]
    fn a_random_design_is_reproducible_from_its_seed() {
        let axes = "[[axis]]\nkey = \"frame\"\nvalues = [\"plus\", \"cross\"]\n\
                    [[axis]]\nkey = \"params.jr\"\nmin = 1e-4\nmax = 1e-2\nlog = true\n\
                    [[axis]]\nkey = \"speed\"\nmin = 1.0\nmax = 9.0\n";
        let a = sweep("kind = \"random\"\nseed = 5\npoints = 20", axes);
        let b = sweep("kind = \"random\"\nseed = 5\npoints = 200", axes);
        let c = sweep("kind = \"random\"\nseed = 6\npoints = 20", axes);
        let mut frames = std::collections::BTreeSet::new();
        for k in 0..20 {
            let v = a.values(k);
            assert_eq!(v, b.values(k));
            assert_ne!(v, c.values(k));
            frames.insert(v[0].as_str().expect("frame").to_string());
            let jr = v[1].as_float().expect("jr");
            let speed = v[2].as_float().expect("speed");
            assert!((1e-4..=1e-2).contains(&jr) && (1.0..9.0).contains(&speed));
        }
        assert_eq!(frames.len(), 2);
    }
}

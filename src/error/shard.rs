//! Why shards of a study cannot be merged ([`crate::audit::shard`], [`crate::sweep`]),
//! behind [`super::Error::Shard`].

/// Why a set of shards of the Monte Carlo study cannot be merged
/// ([`crate::audit::shard`]). Paths are as given on the command line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShardFault {
    /// Nothing to merge.
    #[error("no shard files given: pass the folders `quadspec audit --shard K/M --out DIR` wrote")]
    NoShards,
    /// A folder without shard files.
    #[error("`{path}` holds no shard files ({pattern}K-of-M.jsonl)")]
    EmptyFolder {
        /// The folder.
        path: String,
        /// How the shard files' names begin.
        pattern: &'static str,
    },
    /// A file that is not a shard of this format.
    #[error("`{path}`, line {line}: not a quadspec shard: {message}")]
    Malformed {
        /// The file.
        path: String,
        /// Line, from 1.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// A shard file with fewer draws than its share (a run that did not finish).
    #[error(
        "`{path}` is shard {shard}/{shards} with {found} draws, not the {expected} of its share: the run did not finish; fly it again"
    )]
    Incomplete {
        /// The file.
        path: String,
        /// K.
        shard: usize,
        /// M.
        shards: usize,
        /// Draws in the file.
        found: usize,
        /// Draws of its share.
        expected: usize,
    },
    /// A shard of another study (another seed, draw count, shard count,
    /// configuration or quadspec version).
    #[error("`{path}` is a foreign shard: its {field} is {found}, but {expected} in {reference}")]
    Foreign {
        /// The file.
        path: String,
        /// What differs ("seed", "draw count", ...).
        field: &'static str,
        /// Its value there.
        found: String,
        /// The value it should have.
        expected: String,
        /// Where that value comes from (the first shard's path, or this quadspec).
        reference: String,
    },
    /// One share given twice.
    #[error("shard {shard}/{shards} is doubled: `{first}` and `{second}` (pass each share once)")]
    Doubled {
        /// K.
        shard: usize,
        /// M.
        shards: usize,
        /// The first file holding it.
        first: String,
        /// The second.
        second: String,
    },
    /// Shares not given.
    #[error(
        "missing shard{} {} of {shards} (draws {draws}, seed {seed}): fly {} with the other shards' flags",
        if .missing.len() == 1 { "" } else { "s" },
        list(.missing),
        .missing.iter().map(|k| format!("`quadspec audit --shard {k}/{shards}`")).collect::<Vec<_>>().join(", ")
    )]
    Missing {
        /// The missing K, increasing.
        missing: Vec<usize>,
        /// M.
        shards: usize,
        /// N.
        draws: usize,
        /// The seed.
        seed: u64,
    },
    /// Shares of a parameter sweep not given.
    #[error(
        "missing shard{} {} of {shards} of the sweep of {points} points in `{sweep}`: fly {} with the other shards' flags",
        if .missing.len() == 1 { "" } else { "s" },
        list(.missing),
        .missing.iter().map(|k| format!("`quadspec sweep --config {sweep} --shard {k}/{shards}`")).collect::<Vec<_>>().join(", ")
    )]
    MissingPoints {
        /// The missing K, increasing.
        missing: Vec<usize>,
        /// M.
        shards: usize,
        /// N, the sweep's points.
        points: usize,
        /// The sweep file the shards were flown from.
        sweep: String,
    },
}

/// `1, 2 and 4`.
fn list(v: &[usize]) -> String {
    match v {
        [] => String::new(),
        [one] => one.to_string(),
        [init @ .., last] => format!(
            "{} and {last}",
            init.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

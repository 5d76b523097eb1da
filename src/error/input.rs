//! What is wrong at one place of an input CSV ([`crate::replay`]), behind
//! [`super::Error::Input`].

/// What is wrong at one place of an input CSV.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputFault {
    /// Nothing but blanks.
    #[error("the file is empty: expected a header line naming `t_s` and {expected}")]
    Empty {
        /// The value columns expected, comma-separated.
        expected: String,
    },
    /// A header field without a name.
    #[error("empty column name")]
    EmptyColumnName,
    /// A column named twice.
    #[error("column `{name}` appears twice")]
    DuplicateColumn {
        /// Its name.
        name: String,
    },
    /// No time column.
    #[error("missing time column `t_s` (the header has: {header})")]
    MissingTime {
        /// The header's columns, comma-separated.
        header: String,
    },
    /// A value column the input kind needs is missing.
    #[error("missing column `{name}` for input kind {kind} (the header has: {header})")]
    MissingColumn {
        /// The missing column.
        name: String,
        /// The input kind.
        kind: &'static str,
        /// The header's columns, comma-separated.
        header: String,
    },
    /// A blank line before the last data row.
    #[error("empty line among the data rows")]
    EmptyLine,
    /// A row with a different number of fields than the header.
    #[error("{found} fields, the header has {expected}")]
    FieldCount {
        /// Fields in the row.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A cell that does not parse as a number.
    #[error("`{column}`: `{text}` is not a number")]
    NotANumber {
        /// The column's name.
        column: String,
        /// The cell as written.
        text: String,
    },
    /// A cell that parses to NaN or an infinity.
    #[error("`{column}`: `{text}` is not a finite number")]
    NotFinite {
        /// The column's name.
        column: String,
        /// The cell as written.
        text: String,
    },
    /// The first row is after t = 0, so the input is undefined at the start.
    #[error(
        "`{column}`: the first row is at {time} s; it must be at or before 0 s so that the input is defined from the start (shift the times)"
    )]
    LateStart {
        /// The time column's name.
        column: String,
        /// The first row's time, s.
        time: f64,
    },
    /// A time not after the previous row's.
    #[error(
        "`{column}`: time {time} s is not after the previous row's {previous} s (times must increase strictly)"
    )]
    NotIncreasing {
        /// The time column's name.
        column: String,
        /// This row's time, s.
        time: f64,
        /// The previous row's time, s.
        previous: f64,
    },
    /// A header without data rows.
    #[error("no data rows after the header")]
    NoRows,
}

//! The crate's one error type.
//!
//! Every failure a user can cause (a bad parameter, an unknown name, a malformed file,
//! a step size that does not fit the duration) is a variant with structured fields that
//! name the offending field, the value and the rule it breaks, so that the CLI can print
//! it on one line and a caller can match on it. Failures inside a valid run (the state
//! became non-finite, an adaptive integrator could not meet its tolerance) are separate
//! variants, so that the CLI can tell "fix your input" (exit 2) from "the run failed"
//! (exit 1): see [`Error::is_bad_input`].

use std::fmt;

/// The result type of every fallible function in the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// What went wrong, with the fields a person needs to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A numeric input breaks a rule (finite, positive, ordered, ...).
    #[error("invalid `{field}` = {value}: {rule}")]
    InvalidValue {
        /// The field, as named in the TOML file or the CLI flag.
        field: String,
        /// The value as given.
        value: String,
        /// The rule it breaks, phrased as what is required.
        rule: String,
    },
    /// A name that is not one of the known choices.
    #[error("unknown {kind} `{value}`: expected one of {expected}")]
    UnknownName {
        /// What kind of name (frame, scenario, integrator, ...).
        kind: &'static str,
        /// The name as given.
        value: String,
        /// The accepted names, comma-separated.
        expected: String,
    },
    /// A rotor geometry that cannot be flown (rank-deficient, degenerate, ...).
    #[error("frame `{frame}`: {reason}")]
    Geometry {
        /// Frame name.
        frame: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A configuration file that cannot be read or parsed.
    #[error("config `{path}`: {message}")]
    Config {
        /// The file.
        path: String,
        /// What is wrong, with line and column where the parser gives them.
        message: String,
    },
    /// Writing an output file failed.
    #[error("cannot write `{path}`: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The state left the finite numbers or a stated envelope during a run.
    #[error("run diverged at t = {time:.6} s: {component} = {}", sig(.value))]
    Diverged {
        /// Simulation time of the first bad state, in seconds.
        time: f64,
        /// The state component, e.g. `body_rates.p`.
        component: String,
        /// Its value.
        value: f64,
    },
    /// An integrator could not make progress (adaptive step below its floor).
    #[error("integrator {integrator} failed at t = {time:.6} s: {reason}")]
    Integration {
        /// The integrator's name.
        integrator: &'static str,
        /// Simulation time in seconds.
        time: f64,
        /// Why.
        reason: String,
    },
    /// A numerical routine (eigen-decomposition, SVD) did not converge.
    #[error("{routine} failed: {reason}")]
    Numerical {
        /// The routine, e.g. `eigen-decomposition`.
        routine: &'static str,
        /// Why.
        reason: String,
    },
}

impl Error {
    /// True for errors the user fixes by changing the input (CLI exit status 2);
    /// false for failures inside a valid run (exit status 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(
            self,
            Error::Diverged { .. }
                | Error::Integration { .. }
                | Error::Io { .. }
                | Error::Numerical { .. }
        )
    }

    /// Shorthand for [`Error::InvalidValue`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        Error::InvalidValue {
            field: field.into(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }
}

/// `value` to seven significant digits (a diverged state's value: the digits beyond
/// do not help a reader and would make messages depend on the last bit).
pub fn sig(value: &f64) -> String {
    let a = value.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
        format!("{value:.6e}")
    } else if a.is_finite() {
        let digits = if a == 0.0 {
            0
        } else {
            (6 - a.log10().floor() as i32).max(0) as usize
        };
        format!("{value:.digits$}")
    } else {
        format!("{value}")
    }
}

/// A number as a message shows it: plain decimal between 10⁻⁴ and 10⁷, scientific
/// (shortest round-trip digits) outside, so that 1e308 is not printed as 309 digits.
pub fn num(value: f64) -> String {
    let a = value.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// Checks that `value` is finite.
pub fn ensure_finite(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(field, num(value), "must be a finite number"))
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn ensure_positive(field: &str, value: f64) -> Result<f64> {
    ensure_finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(field, num(value), "must be greater than 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub fn ensure_non_negative(field: &str, value: f64) -> Result<f64> {
    ensure_finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(field, num(value), "must be 0 or greater"))
    }
}

/// Implements `Display` (the CLI name) and `FromStr` (case-insensitive, with an
/// [`Error::UnknownName`] listing the choices) for an enum with `ALL` and `name()`.
macro_rules! name_enum {
    ($t:ty, $kind:literal) => {
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(
                &self,
                serializer: S,
            ) -> std::result::Result<S::Ok, S::Error> {
                serializer.serialize_str(self.name())
            }
        }
        impl std::str::FromStr for $t {
            type Err = $crate::error::Error;
            fn from_str(s: &str) -> $crate::error::Result<Self> {
                <$t>::ALL
                    .into_iter()
                    .find(|x| x.name().eq_ignore_ascii_case(s.trim()))
                    .ok_or_else(|| $crate::error::Error::UnknownName {
                        kind: $kind,
                        value: s.to_string(),
                        expected: <$t>::ALL.map(|x| x.name()).join(", "),
                    })
            }
        }
    };
}
pub(crate) use name_enum;

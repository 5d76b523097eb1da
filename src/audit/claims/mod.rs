//! The paper's claims, one file each behind the [`Claim`] trait.
//!
//! A claim carries the paper's own words ([`Claim::quotes`], checked against the
//! paper's text by a test), the reading the audit takes where the words are ambiguous
//! ([`Claim::reading`]), the operational test with its thresholds ([`Claim::test`]),
//! the runs it needs ([`Claim::needs`]) and its evaluation on the runs of one setup
//! ([`Claim::evaluate`]): a [`Verdict`], the deciding numbers with their units, and a
//! sentence naming the mechanism, every number in it one of the deciding numbers.
//!
//! Inside each file the decision is a pure function of a small evidence record, so
//! that a unit test can hand-build evidence that flips the verdict each way.
//!
//! Adding a claim: one new file with a unit struct implementing [`Claim`], and one line
//! in [`registry`].

use crate::error::Result;
use crate::paper::Quote;
use serde::Serialize;

use super::facts::Facts;
use super::runs::{RunRequest, SetupRuns};

mod c01_yaw_coupling;
mod c02_instability;
mod c03_same_energy;
mod c04_hover_power;
mod c05_drag;
mod c06_same_pid;
mod c07_more_stable;
mod c08_tracking;
mod c09_drag_instability;
mod c10_zero_residual;
mod c11_popularity;

/// Every claim, in report order.
pub fn registry() -> [&'static dyn Claim; 11] {
    [
        &c01_yaw_coupling::YawCoupling,
        &c02_instability::Instability,
        &c03_same_energy::SameEnergy,
        &c04_hover_power::HoverPower,
        &c05_drag::Drag,
        &c06_same_pid::SamePid,
        &c07_more_stable::MoreStable,
        &c08_tracking::Tracking,
        &c09_drag_instability::DragInstability,
        &c10_zero_residual::ZeroResidual,
        &c11_popularity::Popularity,
    ]
}

/// A claim of the paper, checked by simulation.
pub trait Claim: Sync {
    /// "C1", "C2", …
    fn id(&self) -> &'static str;
    /// The claim in a few words, for tables.
    fn title(&self) -> &'static str;
    /// The paper's sentences the claim comes from, verbatim.
    fn quotes(&self) -> &'static [Quote];
    /// How the audit reads the words where they are ambiguous.
    fn reading(&self) -> &'static str;
    /// The operational test, with its thresholds.
    fn test(&self) -> String;
    /// The runs it needs under every setup.
    fn needs(&self) -> Vec<RunRequest>;
    /// The key of the number that sums the claim up (the factorial's headline).
    fn headline(&self) -> &'static str;
    /// The verdict on the runs of one setup.
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome>;
}

/// A claim's verdict under one setup.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every part of the claim holds.
    Holds,
    /// Some part holds and some does not (the outcome says which).
    HoldsInPart,
    /// The claim does not hold.
    DoesNotHold,
}

impl Verdict {
    /// The words of the verdict.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::HoldsInPart => "holds in part",
            Verdict::DoesNotHold => "does not hold",
        }
    }

    /// `Holds` when all parts hold, `HoldsInPart` when some do, else `DoesNotHold`.
    pub fn of_parts(all: bool, some: bool) -> Verdict {
        if all {
            Verdict::Holds
        } else if some {
            Verdict::HoldsInPart
        } else {
            Verdict::DoesNotHold
        }
    }
}

/// The unit of a deciding number (also its printed precision).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Unit {
    /// Degrees.
    #[serde(rename = "deg")]
    Deg,
    /// Radians per second.
    #[serde(rename = "rad/s")]
    RadPerS,
    /// Seconds.
    #[serde(rename = "s")]
    S,
    /// Joules.
    #[serde(rename = "J")]
    J,
    /// Watts.
    #[serde(rename = "W")]
    W,
    /// Newton metres.
    #[serde(rename = "N·m")]
    Nm,
    /// Per cent.
    #[serde(rename = "%")]
    Pct,
    /// Per second (a pole).
    #[serde(rename = "1/s")]
    PerS,
    /// Rad/s per N·m (a sensitivity of Ω_r).
    #[serde(rename = "rad/(s·N·m)")]
    RadPerSNm,
    /// N·m per N·m of command (a ratio of moments).
    #[serde(rename = "N·m/N·m")]
    MomentRatio,
    /// A pure number.
    #[serde(rename = "1")]
    One,
    /// kg/m (Table 1's drag constants).
    #[serde(rename = "kg/m")]
    KgPerM,
    /// A count.
    #[serde(rename = "count")]
    Count,
    /// Newtons.
    #[serde(rename = "N")]
    N,
    /// Metres per second.
    #[serde(rename = "m/s")]
    MPerS,
    /// kg·m² (Table 2's inertias).
    #[serde(rename = "kg·m²")]
    KgM2,
}

impl Unit {
    /// The unit as an axis label writes it ("deg", "rad/s"; "" for a pure number).
    pub fn axis(self) -> &'static str {
        self.symbol().trim()
    }

    /// The symbol printed after the value ("" for a pure number).
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Deg => "°",
            Unit::RadPerS => " rad/s",
            Unit::S => " s",
            Unit::J => " J",
            Unit::W => " W",
            Unit::Nm => " N·m",
            Unit::Pct => " %",
            Unit::PerS => " 1/s",
            Unit::RadPerSNm => " rad/(s·N·m)",
            Unit::MomentRatio => "",
            Unit::One => "",
            Unit::KgPerM => " kg/m",
            Unit::KgM2 => " kg·m²",
            Unit::MPerS => " m/s",
            Unit::N => " N",
            Unit::Count => "",
        }
    }

    /// Decimals printed.
    fn decimals(self) -> usize {
        match self {
            Unit::Deg | Unit::RadPerS | Unit::S | Unit::PerS | Unit::Nm => 3,
            Unit::J | Unit::W | Unit::Pct | Unit::RadPerSNm | Unit::MPerS => 2,
            Unit::N => 3,
            Unit::Count => 0,
            Unit::MomentRatio | Unit::One | Unit::KgPerM => 4,
            Unit::KgM2 => 5,
        }
    }
}

/// `value` with its unit at the unit's precision; a value that rounds to zero prints
/// without a sign, and one too small for the precision prints in scientific notation.
pub fn fmt_value(value: f64, unit: Unit) -> String {
    let d = unit.decimals();
    let s = if value != 0.0 && value.abs() < 0.5 * 10f64.powi(-(d as i32)) && value.is_finite() {
        format!("{value:.2e}")
    } else {
        format!("{value:.d$}")
    };
    let s = match s.strip_prefix('-') {
        Some(rest)
            if !rest
                .chars()
                .any(|c| c.is_ascii_digit() && c != '0' && c != '.') =>
        {
            rest.to_string()
        }
        _ => s,
    };
    format!("{s}{}", unit.symbol())
}

/// A named deciding number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Number {
    /// A stable key, snake_case ("plus_roll45_max_abs_yaw_deg").
    pub key: String,
    /// What it is, in words.
    pub label: String,
    /// The value.
    pub value: f64,
    /// Its unit.
    pub unit: Unit,
}

impl Number {
    /// The value with its unit, as printed in the report.
    pub fn show(&self) -> String {
        fmt_value(self.value, self.unit)
    }
}

/// Builds the deciding numbers of an outcome and the sentences that cite them.
#[derive(Debug, Clone, Default)]
pub struct Numbers(Vec<Number>);

impl Numbers {
    /// No numbers yet.
    pub fn new() -> Self {
        Numbers(Vec::new())
    }

    /// Adds a number and returns it printed, for the mechanism sentence.
    pub fn add(
        &mut self,
        key: impl Into<String>,
        label: impl Into<String>,
        value: f64,
        unit: Unit,
    ) -> String {
        let n = Number {
            key: key.into(),
            label: label.into(),
            value,
            unit,
        };
        let shown = n.show();
        self.0.push(n);
        shown
    }

    /// The numbers.
    pub fn into_vec(self) -> Vec<Number> {
        self.0
    }
}

/// A claim's verdict under one setup, with what decided it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// The verdict.
    pub verdict: Verdict,
    /// The deciding numbers.
    pub numbers: Vec<Number>,
    /// The mechanism, in one or two sentences; every number in it is one of
    /// `numbers`, printed at its unit's precision.
    pub mechanism: String,
    /// The runs of the claim that diverged ("plus roll45 at t = 3.338 s: …"); their
    /// numbers cover the time before.
    pub diverged: Vec<String>,
}

impl Outcome {
    /// The number with key `key`.
    pub fn number(&self, key: &str) -> Option<&Number> {
        self.numbers.iter().find(|n| n.key == key)
    }
}

/// A list in words: "a", "a and b", "a, b and c"; "none" when empty.
pub(crate) fn words(items: &[&str]) -> String {
    match items {
        [] => "none".into(),
        [a] => (*a).into(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_print_at_their_units_precision_without_negative_zero() {
        assert_eq!(fmt_value(-0.0001, Unit::Deg), "-1.00e-4°");
        assert_eq!(fmt_value(-0.0, Unit::Deg), "0.000°");
        assert_eq!(fmt_value(-0.00004, Unit::W), "-4.00e-5 W");
        assert_eq!(fmt_value(337.4567, Unit::W), "337.46 W");
        assert_eq!(fmt_value(0.0, Unit::One), "0.0000");
        assert_eq!(fmt_value(12.5, Unit::Pct), "12.50 %");
    }

    #[test]
    fn every_claim_has_an_id_quotes_a_reading_and_needs() {
        let ids: Vec<&str> = registry().iter().map(|c| c.id()).collect();
        assert_eq!(
            ids,
            [
                "C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8", "C9", "C10", "C11"
            ]
        );
        for c in registry() {
            assert!(!c.quotes().is_empty(), "{}", c.id());
            assert!(!c.reading().is_empty() && !c.test().is_empty() && !c.title().is_empty());
            assert!(!c.needs().is_empty(), "{}", c.id());
        }
    }

    #[test]
    fn lists_read_as_words() {
        assert_eq!(words(&[]), "none");
        assert_eq!(words(&["roll45"]), "roll45");
        assert_eq!(words(&["a", "b", "c"]), "a, b and c");
    }
}

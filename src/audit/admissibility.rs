//! Whether the runs a verdict rests on describe a vehicle one could fly: no rotor
//! spinning backwards, no rotor beyond the motor limit's speed, no divergence (and not
//! Eq 9's dimensionally wrong yaw term). Checked over the runs of a named
//! configuration, of one claim under it, and of every combination of the factorial,
//! with the numbers: the peak rotor speed over the hover speed, the time a rotor spins
//! backwards, the first divergence.

use serde::Serialize;

use super::runs::{RunRequest, SetupRuns};
use super::thresholds::ADMISSIBLE_THRUST_TO_WEIGHT;
use crate::error::Result;

/// Why runs are not a vehicle one could fly.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum Inadmissible {
    /// A rotor is asked to spin backwards (the ideal reversible rotors of limits off).
    RotorReversal {
        /// The run where it happens longest (frame and scenario).
        run: String,
        /// The longest time a rotor spins backwards in one run, s.
        reversed_time_s: f64,
    },
    /// A rotor runs faster than the motor limit's speed.
    RotorOverspeed {
        /// The largest rotor speed over the runs, rad/s.
        max_rad_s: f64,
        /// The bound, rad/s.
        bound_rad_s: f64,
    },
    /// A run diverged.
    Diverged {
        /// The run that diverged first (frame and scenario).
        run: String,
        /// When, s.
        time_s: f64,
    },
    /// Eq 9's yaw term adds an angular momentum to a moment balance.
    DimensionallyWrongTerm,
}

impl Inadmissible {
    /// The reason in a few words.
    pub fn short(&self) -> &'static str {
        match self {
            Inadmissible::RotorReversal { .. } => "rotor reversal",
            Inadmissible::RotorOverspeed { .. } => "rotor overspeed",
            Inadmissible::Diverged { .. } => "divergence",
            Inadmissible::DimensionallyWrongTerm => "c9 (E3)",
        }
    }
}

/// The admissibility of a set of runs, with its numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Admissibility {
    /// True when no reason applies.
    pub admissible: bool,
    /// Runs checked.
    pub runs: usize,
    /// The largest rotor speed over the runs, over the hover rotor speed.
    pub peak_rotor_speed_over_hover: f64,
    /// The motor limit's speed over the hover rotor speed (√ of the thrust-to-weight
    /// ratio).
    pub bound_over_hover: f64,
    /// Runs with a rotor spinning backwards.
    pub reversed_runs: usize,
    /// The longest time a rotor spins backwards in one run, s.
    pub max_reversed_time_s: f64,
    /// Runs with a rotor beyond the bound.
    pub overspeed_runs: usize,
    /// Runs that diverged.
    pub diverged_runs: usize,
    /// The reasons.
    pub reasons: Vec<Inadmissible>,
}

impl Admissibility {
    /// The reasons in a few words, comma-separated ("" when admissible).
    pub fn short(&self) -> String {
        self.reasons
            .iter()
            .map(Inadmissible::short)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The motor limit's rotor speed over the hover speed.
pub fn bound_over_hover() -> f64 {
    ADMISSIBLE_THRUST_TO_WEIGHT.sqrt()
}

/// The admissibility of the runs `reqs` of `runs` (each once), with the hover rotor
/// speed `omega_h`, rad/s.
pub fn check(runs: &SetupRuns<'_>, reqs: &[RunRequest], omega_h: f64) -> Result<Admissibility> {
    let bound = bound_over_hover() * omega_h;
    let mut seen: Vec<RunRequest> = Vec::new();
    let mut a = Admissibility {
        admissible: true,
        runs: 0,
        peak_rotor_speed_over_hover: 0.0,
        bound_over_hover: bound_over_hover(),
        reversed_runs: 0,
        max_reversed_time_s: 0.0,
        overspeed_runs: 0,
        diverged_runs: 0,
        reasons: Vec::new(),
    };
    let mut fastest = 0.0f64;
    let mut longest_reversal: Option<(String, f64)> = None;
    let mut first_divergence: Option<(String, f64)> = None;
    for req in reqs {
        if seen.contains(req) {
            continue;
        }
        seen.push(*req);
        let r = runs.get(*req)?;
        a.runs += 1;
        let name = format!(
            "{} {}{}",
            r.frame.name(),
            r.scenario.name(),
            req.counterfactual.suffix()
        );
        fastest = fastest.max(r.max_rotor_speed);
        // The limits clamp Ω² at Ω_max² exactly; round-off above it is no overspeed.
        if r.max_rotor_speed > bound * (1.0 + 1e-9) {
            a.overspeed_runs += 1;
        }
        if r.rotor_reversed {
            a.reversed_runs += 1;
            if longest_reversal
                .as_ref()
                .is_none_or(|(_, t)| r.reversed_time_s > *t)
            {
                longest_reversal = Some((name.clone(), r.reversed_time_s));
            }
        }
        if let Some(d) = &r.diverged {
            a.diverged_runs += 1;
            if first_divergence.as_ref().is_none_or(|(_, t)| d.time_s < *t) {
                first_divergence = Some((name, d.time_s));
            }
        }
    }
    a.peak_rotor_speed_over_hover = fastest / omega_h;
    if let Some((run, reversed_time_s)) = longest_reversal {
        a.max_reversed_time_s = reversed_time_s;
        a.reasons.push(Inadmissible::RotorReversal {
            run,
            reversed_time_s,
        });
    }
    if a.overspeed_runs > 0 {
        a.reasons.push(Inadmissible::RotorOverspeed {
            max_rad_s: fastest,
            bound_rad_s: bound,
        });
    }
    if let Some((run, time_s)) = first_divergence {
        a.reasons.push(Inadmissible::Diverged { run, time_s });
    }
    if runs.setup().c9 {
        a.reasons.push(Inadmissible::DimensionallyWrongTerm);
    }
    a.admissible = a.reasons.is_empty();
    Ok(a)
}

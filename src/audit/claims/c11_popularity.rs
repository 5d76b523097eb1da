//! C11: the drag and its energy cost are "the reason behind the cross quadcopter's
//! supremacy and popularity".

use super::{Claim, Numbers, Outcome, Unit, Verdict};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::ENERGY_EQUAL_RELATIVE;
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;

/// C11.
pub struct Popularity;

const QUOTES: &[Quote] = &[
    Quote {
        text: "However, the plus quadcopter is exposed to a greater drag force than the cross quadcopter, which requires more energy to overcome it. This is the reason behind the cross quadcopter's supremacy and popularity over the plus one and the latter's demise from interest.",
        section: "5. Conclusion",
        line: 431,
    },
    Quote {
        text: "why the cross-type quadcopter has become the most popular and widely produced.",
        section: "1. Introduction",
        line: 26,
    },
];

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// The plus frame's extra energy from its larger drag, largest over the level
    /// flights, as a fraction.
    energy_penalty: f64,
    /// The cross frame's roll authority over the plus frame's, same motors, minus one.
    authority_advantage: f64,
}

fn decide(e: &Evidence) -> Verdict {
    let exists = e.energy_penalty > ENERGY_EQUAL_RELATIVE;
    Verdict::of_parts(exists && e.energy_penalty >= e.authority_advantage, exists)
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let pen = n.add(
        "plus_drag_energy_penalty_pct",
        "plus: extra energy from its larger drag (largest level flight)",
        100.0 * e.energy_penalty,
        Unit::Pct,
    );
    let adv = n.add(
        "cross_roll_authority_advantage_pct",
        "cross: roll and pitch authority above the plus frame's, same motors",
        100.0 * e.authority_advantage,
        Unit::Pct,
    );
    let tol = n.add(
        "energy_equal_tolerance_pct",
        "energies equal within",
        100.0 * ENERGY_EQUAL_RELATIVE,
        Unit::Pct,
    );
    let m = format!(
        "The reason the paper names costs the plus frame {pen} more energy in level flight (Table 1's drag constants; equal within {tol}). With the same motors the cross frame has {adv} more roll and pitch moment, because each tilt axis uses all four rotors at a lever arm of L/√2 instead of two at L: the mixer gives this advantage to every cross frame, whatever its drag. (An unobstructed forward view, the other usual reason, is outside the model.)"
    );
    Outcome {
        verdict: decide(e),
        numbers: n.into_vec(),
        mechanism: m,
        diverged: Vec::new(),
    }
}

impl Claim for Popularity {
    fn id(&self) -> &'static str {
        "C11"
    }
    fn title(&self) -> &'static str {
        "drag and energy explain the cross frame's popularity"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "\"This\" refers to the sentence before: the plus frame's larger drag and the energy it costs. The usual explanation is control authority: with the same motors the cross frame has √2 times the roll and pitch moment. Popularity cannot be simulated; the audit compares the sizes of the two effects, each as the cross frame's relative advantage."
    }
    fn test(&self) -> String {
        format!(
            "the plus frame's extra level-flight energy from its larger drag (C5's number) against the cross frame's extra roll authority at the motor limits (from the mixers). Holds when the energy penalty is real (above {:.0} %) and at least as large as the authority advantage; in part when it is real but smaller; does not hold when it is not real.",
            100.0 * ENERGY_EQUAL_RELATIVE
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        super::c05_drag::needs()
    }
    fn headline(&self) -> &'static str {
        "plus_drag_energy_penalty_pct"
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let c5 = super::c05_drag::gather(runs, facts)?;
        let [a, b] = c5.extra();
        Ok(outcome(&Evidence {
            energy_penalty: a.max(b),
            authority_advantage: facts.mixer(Frame::Cross).roll_authority_nm
                / facts.mixer(Frame::Plus).roll_authority_nm
                - 1.0,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_only_if_the_named_reason_is_real_and_the_larger() {
        let e = |p: f64| Evidence {
            energy_penalty: p,
            authority_advantage: 0.414,
        };
        assert_eq!(decide(&e(0.5)), Verdict::Holds);
        assert_eq!(decide(&e(0.05)), Verdict::HoldsInPart);
        assert_eq!(decide(&e(0.001)), Verdict::DoesNotHold);
    }
}

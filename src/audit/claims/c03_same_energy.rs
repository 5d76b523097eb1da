//! C3: both frames consume the same energy, in every kind of movement ("as a
//! theoretical ideal").

use super::{
    BarChart, Claim, ClaimFigure, Description, Numbers, Outcome, Threshold, Unit, Verdict, words,
};
use crate::audit::facts::Facts;
use crate::audit::runs::{Counterfactual, RunRequest, SetupRuns};
use crate::audit::thresholds::ENERGY_EQUAL_RELATIVE;
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;
use crate::scenario::ScenarioKind;

/// C3.
pub struct SameEnergy;

const QUOTES: &[Quote] = &[
    crate::paper::quotes::claims::SAME_ENERGY,
    crate::paper::quotes::citations::POWER_SAME,
    crate::paper::quotes::claims::SAME_ENERGY_EVERY_MOVEMENT,
];

/// The relative difference |a − b| / min(a, b) of two energies (0 for two zeros).
pub(crate) fn relative_difference(a: f64, b: f64) -> f64 {
    let small = a.abs().min(b.abs());
    if a == b {
        0.0
    } else if small > 0.0 {
        (a - b).abs() / small
    } else {
        f64::INFINITY
    }
}

/// Per scenario of [`ScenarioKind::ALL`]: the plus frame's energy with the cross
/// frame's drag constants, the plus frame's with its own, and the cross frame's, J.
#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    equal_drag_plus_j: Vec<f64>,
    plus_j: Vec<f64>,
    cross_j: Vec<f64>,
}

fn equal(e: &Evidence, k: usize) -> bool {
    relative_difference(e.equal_drag_plus_j[k], e.cross_j[k]) <= ENERGY_EQUAL_RELATIVE
}

fn decide(e: &Evidence) -> Verdict {
    let n = e.cross_j.len();
    Verdict::of_parts((0..n).all(|k| equal(e, k)), (0..n).any(|k| equal(e, k)))
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let tol = n.add(
        "energy_equal_tolerance_pct",
        "energies equal within",
        100.0 * ENERGY_EQUAL_RELATIVE,
        Unit::Pct,
    );
    let mut worst = (0usize, -1.0f64);
    let mut worst_table = (0usize, -1.0f64);
    for (k, s) in ScenarioKind::ALL.iter().enumerate() {
        let rel = relative_difference(e.equal_drag_plus_j[k], e.cross_j[k]);
        let rel_table = relative_difference(e.plus_j[k], e.cross_j[k]);
        if rel > worst.1 {
            worst = (k, rel);
        }
        if rel_table > worst_table.1 {
            worst_table = (k, rel_table);
        }
        let s = s.name();
        n.add(
            format!("{s}_energy_difference_equal_drag_pct"),
            format!("|E_plus − E_cross| / E in {s}, equal drag constants"),
            100.0 * rel,
            Unit::Pct,
        );
        n.add(
            format!("{s}_energy_difference_table_drag_pct"),
            format!("|E_plus − E_cross| / E in {s}, Table 1's drag constants"),
            100.0 * rel_table,
            Unit::Pct,
        );
        n.add(
            format!("plus_{s}_energy_j"),
            format!("plus: energy in {s}"),
            e.plus_j[k],
            Unit::J,
        );
        n.add(
            format!("cross_{s}_energy_j"),
            format!("cross: energy in {s}"),
            e.cross_j[k],
            Unit::J,
        );
    }
    let worst_number = n.number(
        "max_energy_difference_equal_drag_pct",
        "largest |E_plus − E_cross| / E over the scenarios, equal drag constants",
        100.0 * worst.1,
        Unit::Pct,
    );
    let shown = |v: f64| super::fmt_value(100.0 * v, Unit::Pct);
    let same: Vec<&str> = ScenarioKind::ALL
        .iter()
        .enumerate()
        .filter(|(k, _)| equal(e, *k))
        .map(|(_, s)| s.name())
        .collect();
    let differ: Vec<&str> = ScenarioKind::ALL
        .iter()
        .enumerate()
        .filter(|(k, _)| !equal(e, *k))
        .map(|(_, s)| s.name())
        .collect();
    let m = format!(
        "With the same drag constants the two frames' energies differ by at most {} ({}); with Table 1's drag constants by up to {} ({}). The frames share m, K_f, K_h and the hover trim, and both mixers spend the same power to second order in a moment command, so only the small inertia differences of Table 2 and the drag separate them. Same energy within {tol}: {}; different: {}.",
        shown(worst.1),
        ScenarioKind::ALL[worst.0].name(),
        shown(worst_table.1),
        ScenarioKind::ALL[worst_table.0].name(),
        words(&same),
        words(&differ)
    );
    let summary = format!(
        "With equal drag constants the frames' energies differ by at most {} over the {} manoeuvres ({}), and by up to {} with Table 1's drag constants.",
        worst_number.show(),
        ScenarioKind::ALL.len(),
        ScenarioKind::ALL[worst.0].name(),
        shown(worst_table.1)
    );
    let verdict = decide(e);
    let mut o = Outcome::new(verdict, n, m, summary);
    o.charted = (0..ScenarioKind::ALL.len())
        .map(|k| 100.0 * relative_difference(e.equal_drag_plus_j[k], e.cross_j[k]))
        .collect();
    o.descriptions.push(Description {
        quote: crate::paper::quotes::claims::SAME_ENERGY,
        check: "C3's energy test holds in every scenario",
        reproduced: verdict == Verdict::Holds,
        evidence: worst_number,
    });
    o
}

fn gather(runs: &SetupRuns<'_>) -> Result<Evidence> {
    let mut e = Evidence {
        equal_drag_plus_j: Vec::new(),
        plus_j: Vec::new(),
        cross_j: Vec::new(),
    };
    for s in ScenarioKind::ALL {
        let [p, c] = runs.pair(s)?;
        let eq = runs.get(RunRequest {
            frame: Frame::Plus,
            scenario: s,
            counterfactual: Counterfactual::EqualDrag,
        })?;
        e.equal_drag_plus_j.push(eq.energy_j);
        e.plus_j.push(p.energy_j);
        e.cross_j.push(c.energy_j);
    }
    Ok(e)
}

impl Claim for SameEnergy {
    fn id(&self) -> &'static str {
        "C3"
    }
    fn title(&self) -> &'static str {
        "both frames use the same energy in every movement"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "\"As a theoretical ideal\" sets drag aside: the conclusion's next sentence adds the plus frame's larger drag and its energy cost (C5). The audit reads C3 as: in every manoeuvre, the two frames draw the same energy when they have the same drag constants; the difference with Table 1's own drag constants is reported beside it."
    }
    fn test(&self) -> String {
        format!(
            "every scenario (hover, roll45, pitch45, yaw45, diag45, forward, forward-diag): |E_plus − E_cross| / E at most {:.0} % with the plus frame given the cross frame's drag constants.",
            100.0 * ENERGY_EQUAL_RELATIVE
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        ScenarioKind::ALL
            .iter()
            .flat_map(|&s| {
                let mut v = RunRequest::both(s).to_vec();
                v.push(RunRequest {
                    frame: Frame::Plus,
                    scenario: s,
                    counterfactual: Counterfactual::EqualDrag,
                });
                v
            })
            .collect()
    }
    fn threshold(&self, _o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // Two energies are the same within ENERGY_EQUAL_RELATIVE, in per cent.
        Some(Threshold::at(100.0 * ENERGY_EQUAL_RELATIVE))
    }
    fn headline(&self) -> &'static str {
        "max_energy_difference_equal_drag_pct"
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, _facts: &Facts) -> Result<Outcome> {
        Ok(outcome(&gather(runs)?))
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::Bars(BarChart {
            stem: "energy",
            title: "Energy difference of the frames per manoeuvre, equal drag constants",
            caption: "|E_plus − E_cross| / E per scenario with the plus frame given the cross frame's drag constants, per configuration.",
            axis: ("|E_plus − E_cross| / E", "%"),
            categories: ScenarioKind::ALL
                .iter()
                .map(|s| s.name().to_string())
                .collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evidence(pairs: &[(f64, f64)]) -> Evidence {
        Evidence {
            equal_drag_plus_j: pairs.iter().map(|p| p.0).collect(),
            plus_j: pairs.iter().map(|p| p.0).collect(),
            cross_j: pairs.iter().map(|p| p.1).collect(),
        }
    }

    #[test]
    fn holds_when_every_manoeuvre_costs_the_same_within_the_tolerance() {
        assert_eq!(
            decide(&evidence(&[(100.0, 100.5), (50.0, 50.0)])),
            Verdict::Holds
        );
        assert_eq!(
            decide(&evidence(&[(100.0, 100.5), (50.0, 60.0)])),
            Verdict::HoldsInPart
        );
        assert_eq!(
            decide(&evidence(&[(100.0, 110.0), (50.0, 60.0)])),
            Verdict::DoesNotHold
        );
    }

    #[test]
    fn relative_difference_is_symmetric_and_zero_for_equal_values() {
        assert_eq!(relative_difference(2.0, 2.0), 0.0);
        assert_eq!(relative_difference(0.0, 0.0), 0.0);
        assert_eq!(relative_difference(1.0, 2.0), relative_difference(2.0, 1.0));
        assert_eq!(relative_difference(0.0, 1.0), f64::INFINITY);
    }
}

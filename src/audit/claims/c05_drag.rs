//! C5: vertical drag equal; horizontal drag larger for the plus frame, which then needs
//! more energy to overcome it.

use super::{Claim, ClaimFigure, Numbers, Outcome, Threshold, Unit, Verdict};
use crate::audit::facts::Facts;
use crate::audit::runs::{Counterfactual, RunRequest, SetupRuns};
use crate::audit::thresholds::ENERGY_EQUAL_RELATIVE;
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;
use crate::scenario::ScenarioKind;

/// C5.
pub struct Drag;

const QUOTES: &[Quote] = &[
    crate::paper::quotes::claims::DRAG_EQUAL_AND_GREATER,
    crate::paper::quotes::claims::DRAG_COSTS_ENERGY,
];

/// The level-flight scenarios of the energy part.
pub(crate) const FLIGHTS: [ScenarioKind; 2] = [ScenarioKind::Forward, ScenarioKind::ForwardDiag];

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Evidence {
    drag_plus: [f64; 3],
    drag_cross: [f64; 3],
    /// The plus frame's energy in forward and forward-diag, J.
    plus_j: [f64; 2],
    /// The same runs with the cross frame's drag constants, J.
    plus_equal_drag_j: [f64; 2],
}

impl Evidence {
    /// The plus frame's extra energy from its larger drag, as a fraction of the
    /// equal-drag run's, per flight.
    pub(crate) fn extra(&self) -> [f64; 2] {
        [0, 1].map(|k| (self.plus_j[k] - self.plus_equal_drag_j[k]) / self.plus_equal_drag_j[k])
    }
}

fn parts(e: &Evidence) -> (bool, bool, [bool; 2]) {
    let vertical = e.drag_plus[2] == e.drag_cross[2];
    let horizontal = e.drag_plus[0] > e.drag_cross[0] && e.drag_plus[1] > e.drag_cross[1];
    (
        vertical,
        horizontal,
        e.extra().map(|x| x > ENERGY_EQUAL_RELATIVE),
    )
}

fn decide(e: &Evidence) -> Verdict {
    let (v, h, energy) = parts(e);
    Verdict::of_parts(
        v && h && energy[0] && energy[1],
        v || h || energy[0] || energy[1],
    )
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let kzp = n.add(
        "plus_kdz",
        "plus: K_dz (Table 1)",
        e.drag_plus[2],
        Unit::KgPerM,
    );
    let kzc = n.add(
        "cross_kdz",
        "cross: K_dz (Table 1)",
        e.drag_cross[2],
        Unit::KgPerM,
    );
    let kxp = n.add(
        "plus_kdx",
        "plus: K_dx = K_dy (Table 1)",
        e.drag_plus[0],
        Unit::KgPerM,
    );
    let kxc = n.add(
        "cross_kdx",
        "cross: K_dx = K_dy (Table 1)",
        e.drag_cross[0],
        Unit::KgPerM,
    );
    let extra = e.extra();
    let mut shown = Vec::new();
    for (k, s) in FLIGHTS.iter().enumerate() {
        let s = s.name();
        n.add(
            format!("plus_{s}_energy_j"),
            format!("plus: energy in {s}"),
            e.plus_j[k],
            Unit::J,
        );
        n.add(
            format!("plus_{s}_equal_drag_energy_j"),
            format!("plus: energy in {s} with the cross frame's drag constants"),
            e.plus_equal_drag_j[k],
            Unit::J,
        );
        shown.push(n.add(
            format!("plus_{s}_drag_extra_energy_pct"),
            format!("plus: extra energy from its larger drag in {s}"),
            100.0 * extra[k],
            Unit::Pct,
        ));
    }
    let tol = n.add(
        "energy_equal_tolerance_pct",
        "energies equal within",
        100.0 * ENERGY_EQUAL_RELATIVE,
        Unit::Pct,
    );
    let m = format!(
        "The drag constants are Table 1's inputs, not results: K_dz is {kzp} (plus) and {kzc} (cross), K_dx = K_dy is {kxp} and {kxc}. In level flight the collective must balance the drag as well as the weight, so the larger drag costs energy: the plus frame needs {} more in forward flight and {} more along the diagonal than with the cross frame's constants (equal within {tol}).",
        shown[0], shown[1]
    );
    let summary = format!(
        "Table 1 gives the plus frame the larger drag constants (K_dx = K_dy {kxp} against {kxc}, K_dz {kzp} against {kzc}); in forward flight they cost it {} more energy than the cross frame's constants would.",
        shown[0]
    );
    Outcome::new(decide(e), n, m, summary)
}

/// The evidence of C5 (shared with C11).
pub(crate) fn gather(runs: &SetupRuns<'_>, facts: &Facts) -> Result<Evidence> {
    let mut e = Evidence {
        drag_plus: facts.drag_plus,
        drag_cross: facts.drag_cross,
        plus_j: [0.0; 2],
        plus_equal_drag_j: [0.0; 2],
    };
    for (k, s) in FLIGHTS.into_iter().enumerate() {
        e.plus_j[k] = runs.plain(Frame::Plus, s)?.energy_j;
        e.plus_equal_drag_j[k] = runs
            .get(RunRequest {
                frame: Frame::Plus,
                scenario: s,
                counterfactual: Counterfactual::EqualDrag,
            })?
            .energy_j;
    }
    Ok(e)
}

/// The runs of C5 (shared with C11).
pub(crate) fn needs() -> Vec<RunRequest> {
    FLIGHTS
        .iter()
        .flat_map(|&s| {
            [
                RunRequest::plain(Frame::Plus, s),
                RunRequest {
                    frame: Frame::Plus,
                    scenario: s,
                    counterfactual: Counterfactual::EqualDrag,
                },
            ]
        })
        .collect()
}

impl Claim for Drag {
    fn id(&self) -> &'static str {
        "C5"
    }
    fn title(&self) -> &'static str {
        "vertical drag equal, horizontal larger for plus, which costs it energy"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "Three parts: the vertical drag is equal, the horizontal drag is larger for the plus frame, and the larger drag costs the plus frame more energy in translation. The first two are Table 1's inputs (the paper obtained K_d from a flow simulation, which the model cannot repeat); the third is a consequence the model computes."
    }
    fn test(&self) -> String {
        format!(
            "Table 1: K_dz equal and K_dx, K_dy larger for plus; forward and forward-diag at the audit's speed: the plus frame's energy exceeds that of the same run with the cross frame's drag constants by more than {:.0} % (the energy tolerance of C3).",
            100.0 * ENERGY_EQUAL_RELATIVE
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        needs()
    }
    fn threshold(&self, _o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // Extra energy counts above ENERGY_EQUAL_RELATIVE, in per cent.
        Some(Threshold::at(100.0 * ENERGY_EQUAL_RELATIVE))
    }
    fn headline(&self) -> &'static str {
        "plus_forward_drag_extra_energy_pct"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::ForwardPower
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        Ok(outcome(&gather(runs, facts)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evidence(kz: [f64; 2], kx: [f64; 2], extra: f64) -> Evidence {
        Evidence {
            drag_plus: [kx[0], kx[0], kz[0]],
            drag_cross: [kx[1], kx[1], kz[1]],
            plus_j: [100.0 * (1.0 + extra); 2],
            plus_equal_drag_j: [100.0; 2],
        }
    }

    #[test]
    fn holds_when_the_inputs_say_so_and_the_extra_drag_costs_energy() {
        assert_eq!(
            decide(&evidence([0.4, 0.4], [0.15, 0.1], 0.05)),
            Verdict::Holds
        );
        assert_eq!(
            decide(&evidence([0.4, 0.4], [0.15, 0.1], 0.001)),
            Verdict::HoldsInPart
        );
        assert_eq!(
            decide(&evidence([0.5, 0.4], [0.1, 0.15], 0.0)),
            Verdict::DoesNotHold
        );
    }
}

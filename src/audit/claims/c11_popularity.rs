//! C11: the drag and its energy cost are "the reason behind the cross quadcopter's
//! supremacy and popularity".

use super::{
    BarChart, Claim, ClaimFigure, Decided, NotEvaluable, Numbers, Outcome, Threshold, Unit, Verdict,
};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::ENERGY_EQUAL_RELATIVE;
use crate::error::Result;
use crate::paper::Quote;

/// C11.
pub struct Popularity;

const QUOTES: &[Quote] = &[
    crate::paper::quotes::claims::DRAG_COSTS_ENERGY,
    crate::paper::quotes::claims::POPULARITY_REASON,
    crate::paper::quotes::claims::POPULARITY_QUESTION,
];

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// The plus frame's extra energy from its larger drag, per level flight of
    /// [`super::c05_drag::FLIGHTS`], as a fraction of the equal-drag run's.
    energy_penalty: [f64; 2],
    /// The plus and the cross frame's attainable moment sets at hover: volume
    /// (N³·m³) and the radius of the largest moment ball inside (N·m). Context, not a
    /// premise: energy and authority stay separate quantities.
    authority: [[f64; 2]; 2],
}

/// The claim's physical premise, "the plus quadcopter is exposed to a greater drag
/// force …, which requires more energy to overcome it": a real energy penalty in every
/// level flight (a flight without one refutes "requires"). Further physical premises a reader may attach to the claim join here
/// as parts of their own, each decided from its own evidence.
fn physical_premise(e: &Evidence) -> Decided {
    Decided::all(
        e.energy_penalty
            .map(|x| Decided::from(x > ENERGY_EQUAL_RELATIVE)),
    )
}

/// "This is the reason behind the cross quadcopter's supremacy and popularity": a
/// statement about a market, which no simulation decides.
const POPULARITY: Decided = Decided::Open(NotEvaluable::NotPhysical);

fn decide(e: &Evidence) -> Verdict {
    let premise = physical_premise(e);
    let claim = premise.and(POPULARITY);
    Verdict::of_decided(claim, claim)
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let mut shown = Vec::new();
    for (k, s) in super::c05_drag::FLIGHTS.iter().enumerate() {
        let s = s.name();
        shown.push(n.add(
            format!("plus_{s}_drag_energy_penalty_pct"),
            format!("plus: extra energy from its larger drag in {s}"),
            100.0 * e.energy_penalty[k],
            Unit::Pct,
        ));
    }
    n.add(
        "plus_drag_energy_penalty_pct",
        "plus: extra energy from its larger drag (largest level flight)",
        100.0 * e.energy_penalty[0].max(e.energy_penalty[1]),
        Unit::Pct,
    );
    let tol = n.add(
        "energy_equal_tolerance_pct",
        "energies equal within",
        100.0 * ENERGY_EQUAL_RELATIVE,
        Unit::Pct,
    );
    let premise = match physical_premise(e) {
        Decided::Yes => "holds",
        Decided::No => "does not hold",
        Decided::Open(_) => "is open",
    };
    let m = format!(
        "Only the claim's physical premise is decided: the plus frame's larger drag (Table 1's constants) costs it {} more energy in forward flight and {} more along the diagonal than the same runs with the cross frame's constants (equal within {tol}), so the premise {premise}. That this is the reason for the cross frame's popularity is a statement about what builders chose, not about the physics, and no run can decide it.",
        shown[0], shown[1]
    );
    let [pa, ca] = e.authority;
    let vp = n.add(
        "plus_moment_set_volume",
        "plus: volume of the attainable moment set at hover (N³·m³)",
        pa[0],
        Unit::One,
    );
    let vc = n.add(
        "cross_moment_set_volume",
        "cross: volume of the attainable moment set at hover (N³·m³)",
        ca[0],
        Unit::One,
    );
    let rp = n.add(
        "plus_isotropic_moment_nm",
        "plus: radius of the largest moment ball in the set at hover",
        pa[1],
        Unit::Nm,
    );
    let rc = n.add(
        "cross_isotropic_moment_nm",
        "cross: radius of the largest moment ball in the set at hover",
        ca[1],
        Unit::Nm,
    );
    // The same size to the hull's round-off (a relative 1e-9 of the larger value).
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    let m = format!(
        "{m} Energy and authority stay apart: at hover the attainable moment sets have volumes {vp} (plus) and {vc} (cross) N³·m³ and isotropic radii {rp} and {rc}{}",
        if same(pa[0], ca[0]) && same(pa[1], ca[1]) {
            ": the same size."
        } else {
            "."
        }
    );
    let summary = format!(
        "Only the physical premise is decided, and it {premise}: the plus frame's larger drag costs it {} more energy in forward flight; why builders prefer the cross frame no run can decide.",
        shown[0]
    );
    let mut o = Outcome::new(decide(e), n, m, summary);
    o.charted = e.energy_penalty.iter().map(|x| 100.0 * x).collect();
    o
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
        "\"This\" refers to the sentence before: the plus frame's larger drag and the energy it costs. The claim has a physical premise (the larger drag costs the plus frame energy) and a conclusion about popularity. The audit decides the premise only; the conclusion is not a physical statement. The claim does not hold when its premise fails, and is not evaluable when the premise holds."
    }
    fn test(&self) -> String {
        format!(
            "forward and forward-diag: the plus frame's energy against the same run with the cross frame's drag constants (C5's runs). The premise holds when the extra energy exceeds {:.0} % in both flights; the claim then is not evaluable (its conclusion is not physical), and does not hold when the premise fails.",
            100.0 * ENERGY_EQUAL_RELATIVE
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        super::c05_drag::needs()
    }
    fn threshold(&self, _o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // The extra energy counts above ENERGY_EQUAL_RELATIVE, in per cent.
        Some(Threshold::at(100.0 * ENERGY_EQUAL_RELATIVE))
    }
    fn headline(&self) -> &'static str {
        "plus_drag_energy_penalty_pct"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::Bars(BarChart {
            stem: "drag-penalty",
            title: "The plus frame's extra level-flight energy from its larger drag",
            caption: "The energy of level flight with the plus frame's own drag constants over the same run with the cross frame's, minus one, per configuration: the claim's physical premise.",
            axis: ("extra energy of plus", "%"),
            categories: super::c05_drag::FLIGHTS
                .iter()
                .map(|s| s.name().to_string())
                .collect(),
        })
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let c5 = super::c05_drag::gather(runs, facts)?;
        let [p, c] = &facts.authority;
        Ok(outcome(&Evidence {
            energy_penalty: c5.extra(),
            authority: [
                [p.volume_n3m3, p.isotropic_radius_nm],
                [c.volume_n3m3, c.isotropic_radius_nm],
            ],
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decides_only_the_physical_premise() {
        let e = |a: f64, b: f64| Evidence {
            energy_penalty: [a, b],
            authority: [[1.0, 1.0]; 2],
        };
        // The premise holds: the rest is not physical.
        assert_eq!(
            decide(&e(0.1, 0.07)),
            Verdict::NotEvaluable(NotEvaluable::NotPhysical)
        );
        // The premise fails in one flight: "requires more energy" is not so.
        assert_eq!(decide(&e(0.1, 0.001)), Verdict::DoesNotHold);
        // No energy penalty anywhere: the reason it names is not there.
        assert_eq!(decide(&e(0.001, 0.0)), Verdict::DoesNotHold);
        let o = outcome(&e(0.1, 0.07));
        assert!(o.mechanism.contains("10.00 %") && o.mechanism.contains("premise holds"));
    }
}

//! C9: the plus frame's larger effective area "caused confusion and instability" (the
//! conclusion's "aerobic swing").

use super::{BarChart, Claim, ClaimFigure, Numbers, Outcome, Threshold, Unit, Verdict};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::VISIBLE_ANGLE_DEG;
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;

/// C9.
pub struct DragInstability;

const QUOTES: &[Quote] = &[
    crate::paper::quotes::claims::DRAG_INSTABILITY,
    crate::paper::quotes::claims::AEROBIC_SWING,
];

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// The slowest translational pole of the plus and the cross frame, 1/s.
    slowest_pole: [f64; 2],
    /// The speed of the trim the poles are taken at, m/s.
    speed_m_s: f64,
    /// Largest attitude excursion from the trim in forward and forward-diag, plus and
    /// cross, degrees.
    excursion_deg: [f64; 2],
}

fn parts(e: &Evidence) -> [bool; 2] {
    // Less damped: the slowest pole closer to zero (or unstable).
    let less_damped = e.slowest_pole[0] > e.slowest_pole[1];
    let swings = e.excursion_deg[0] - e.excursion_deg[1] >= VISIBLE_ANGLE_DEG;
    [less_damped, swings]
}

fn decide(e: &Evidence) -> Verdict {
    let [a, b] = parts(e);
    Verdict::of_parts(a && b, a || b)
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let pp = n.add(
        "plus_slowest_translational_pole",
        "plus: slowest translational pole (1/m) ∂F_drag/∂v",
        e.slowest_pole[0],
        Unit::PerS,
    );
    let pc = n.add(
        "cross_slowest_translational_pole",
        "cross: slowest translational pole (1/m) ∂F_drag/∂v",
        e.slowest_pole[1],
        Unit::PerS,
    );
    let v = n.add(
        "damping_trim_speed",
        "speed of the level-flight trim of the poles",
        e.speed_m_s,
        Unit::MPerS,
    );
    let xp = n.add(
        "plus_level_flight_max_excursion_deg",
        "plus: largest attitude excursion from the trim in level flight",
        e.excursion_deg[0],
        Unit::Deg,
    );
    let xc = n.add(
        "cross_level_flight_max_excursion_deg",
        "cross: largest attitude excursion from the trim in level flight",
        e.excursion_deg[1],
        Unit::Deg,
    );
    let vis = n.add(
        "visible_angle_deg",
        "smallest visible angle",
        VISIBLE_ANGLE_DEG,
        Unit::Deg,
    );
    let [less, swings] = parts(e);
    let m = format!(
        "Drag opposes the velocity, so a larger K_d damps the translational motion more: at {v} the slowest translational pole is {pp} for the plus frame and {pc} for the cross frame ({}). In level flight the attitude stays within {xp} (plus) and {xc} (cross) of its trim ({} against the visible {vis}).",
        if less {
            "the plus frame is the less damped"
        } else {
            "the plus frame is the more damped"
        },
        if swings {
            "the plus frame swings visibly more"
        } else {
            "no visible swing"
        }
    );
    let summary = format!(
        "The plus frame's larger drag damps it {}: at {v} its slowest translational pole is {pp} against the cross frame's {pc}, and level flight stays within {xp} (plus) and {xc} (cross) of its trim.",
        if less { "less" } else { "more" }
    );
    let mut o = Outcome::new(decide(e), n, m, summary);
    o.charted = e.slowest_pole.to_vec();
    o
}

impl Claim for DragInstability {
    fn id(&self) -> &'static str {
        "C9"
    }
    fn title(&self) -> &'static str {
        "the plus frame's larger drag makes it unstable (\"aerobic swing\")"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "The plus frame's larger drag constant (Table 1) is said to destabilise it (\"confusion and instability\", \"aerobic swing\"). The audit reads the claim as: the plus frame's translational motion is less damped than the cross frame's (its slowest translational pole closer to zero, or unstable), or its attitude swings visibly more in level flight."
    }
    fn test(&self) -> String {
        format!(
            "the eigenvalues of (1/m) ∂F_drag/∂v at the level-flight trim under the setup's drag law, plus against cross; and the largest attitude excursion from the trim in forward and forward-diag, plus against cross (visible at {VISIBLE_ANGLE_DEG:.2}°). Holds when both show the plus frame worse; in part when one does."
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        super::c05_drag::FLIGHTS
            .iter()
            .flat_map(|&s| RunRequest::both(s))
            .collect()
    }
    fn threshold(&self, o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // The plus frame is less damped when its slowest pole lies above the cross
        // frame's.
        o.number("cross_slowest_translational_pole")
            .map(|c| Threshold::at(c.value))
    }
    fn headline(&self) -> &'static str {
        "plus_slowest_translational_pole"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::Bars(BarChart {
            stem: "damping",
            title: "Slowest translational pole of each frame",
            caption: "The slowest eigenvalue of (1/m) ∂F_drag/∂v at the level-flight trim, per configuration; further below zero is more damped.",
            axis: ("slowest translational pole", "1/s"),
            categories: vec!["plus".into(), "cross".into()],
        })
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let model = runs.setup().model;
        let pole = |f: Frame| -> Result<(f64, f64)> {
            let d = facts.damping(model, f).ok_or_else(|| {
                crate::audit::internal("no translational damping for the setup's model")
            })?;
            Ok((d.slowest(), d.speed_m_s))
        };
        let (pp, v) = pole(Frame::Plus)?;
        let (pc, _) = pole(Frame::Cross)?;
        let mut excursion = [0.0f64; 2];
        for s in super::c05_drag::FLIGHTS {
            let [p, c] = runs.pair(s)?;
            excursion[0] = excursion[0].max(p.max_cross_axis_deg);
            excursion[1] = excursion[1].max(c.max_cross_axis_deg);
        }
        Ok(outcome(&Evidence {
            slowest_pole: [pp, pc],
            speed_m_s: v,
            excursion_deg: excursion,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evidence(poles: [f64; 2], excursion: [f64; 2]) -> Evidence {
        Evidence {
            slowest_pole: poles,
            speed_m_s: 5.0,
            excursion_deg: excursion,
        }
    }

    #[test]
    fn more_drag_means_more_damping_not_instability() {
        // The plus frame more damped and no swing: no.
        assert_eq!(
            decide(&evidence([-0.17, -0.12], [0.0, 0.0])),
            Verdict::DoesNotHold
        );
        // A hypothetical plus frame with less damping and a visible swing: holds.
        assert_eq!(
            decide(&evidence([-0.05, -0.12], [2.0, 0.0])),
            Verdict::Holds
        );
        assert_eq!(
            decide(&evidence([-0.05, -0.12], [0.0, 0.0])),
            Verdict::HoldsInPart
        );
    }
}

//! C2: the plus frame shows a cross-axis transient ("instability") in roll and pitch,
//! caused by Ω_r, which is small in the cross frame.

use super::{Claim, ClaimFigure, Description, Numbers, Outcome, Threshold, Unit, Verdict, words};
use crate::audit::facts::Facts;
use crate::audit::runs::{Counterfactual, RunRequest, SetupRuns};
use crate::audit::thresholds::{CAUSE_FRACTION, OMEGA_R_SMALL_RATIO, VISIBLE_FRACTION};
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;
use crate::scenario::ScenarioKind;

/// C2.
pub struct Instability;

const QUOTES: &[Quote] = &[
    crate::paper::quotes::claims::PLUS_INSTABILITY,
    crate::paper::quotes::claims::MINOR_UNSTABLE_SIGNAL,
    crate::paper::quotes::claims::CROSS_AXIS_TRANSIENT,
    crate::paper::quotes::citations::OMEGA_R_COMPARISON,
];

const MANOEUVRES: [ScenarioKind; 2] = [ScenarioKind::Roll45, ScenarioKind::Pitch45];

/// What decides C2, per manoeuvre (roll45, pitch45).
#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    step_deg: f64,
    /// Largest cross-axis angle, plus frame, degrees.
    plus_cross_deg: [f64; 2],
    /// The same with J_r = 0 (Ω_r decoupled).
    plus_decoupled_deg: [f64; 2],
    /// The cross frame's.
    cross_cross_deg: [f64; 2],
    /// Largest change of Ω_r from its trim value, plus frame, rad/s.
    plus_omega_r: [f64; 2],
    /// The cross frame's.
    cross_omega_r: [f64; 2],
    /// The plus frame's cross-axis angle at the end of the run, degrees.
    plus_final_deg: [f64; 2],
    /// The plus frame's largest |θ| in roll45 and |φ| in pitch45 (the other tilt),
    /// and its largest |ψ| in each, degrees.
    plus_other_tilt_deg: [f64; 2],
    plus_yaw_deg: [f64; 2],
}

/// Per manoeuvre: (visible, caused by Ω_r, cross calm, Ω_r small in cross).
fn parts(e: &Evidence, k: usize) -> [bool; 4] {
    let visible = VISIBLE_FRACTION * e.step_deg;
    let shows = e.plus_cross_deg[k] >= visible;
    let caused =
        e.plus_cross_deg[k] - e.plus_decoupled_deg[k] >= CAUSE_FRACTION * e.plus_cross_deg[k];
    let calm = e.cross_cross_deg[k] < visible;
    let small = e.cross_omega_r[k] <= OMEGA_R_SMALL_RATIO * e.plus_omega_r[k];
    [shows, caused, calm, small]
}

fn decide(e: &Evidence) -> Verdict {
    let full = |k: usize| parts(e, k).iter().all(|&b| b);
    let core = |k: usize| {
        let p = parts(e, k);
        p[0] && p[1]
    };
    Verdict::of_parts(full(0) && full(1), core(0) || core(1))
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    n.add(
        "plus_max_cross_axis_deg",
        "plus: largest cross-axis angle in roll45 and pitch45",
        e.plus_cross_deg[0].max(e.plus_cross_deg[1]),
        Unit::Deg,
    );
    let vis = n.add(
        "visible_angle_deg",
        "smallest visible angle",
        VISIBLE_FRACTION * e.step_deg,
        Unit::Deg,
    );
    let mut cells = Vec::new();
    let mut other_tilt = Vec::new();
    let mut omega_r = Vec::new();
    let mut tilt_numbers = Vec::new();
    let mut omega_numbers = Vec::new();
    for (k, s) in MANOEUVRES.iter().enumerate() {
        let s = s.name();
        other_tilt.push(e.plus_other_tilt_deg[k] >= VISIBLE_FRACTION * e.step_deg);
        omega_r.push(e.plus_omega_r[k] > e.cross_omega_r[k]);
        cells.push([
            n.add(
                format!("plus_{s}_max_cross_axis_deg"),
                format!("plus: largest cross-axis angle in {s}"),
                e.plus_cross_deg[k],
                Unit::Deg,
            ),
            n.add(
                format!("plus_{s}_decoupled_max_cross_axis_deg"),
                format!("plus: the same with J_r = 0 in {s}"),
                e.plus_decoupled_deg[k],
                Unit::Deg,
            ),
            n.add(
                format!("cross_{s}_max_cross_axis_deg"),
                format!("cross: largest cross-axis angle in {s}"),
                e.cross_cross_deg[k],
                Unit::Deg,
            ),
            {
                let x = n.number(
                    format!("plus_{s}_max_omega_r_change"),
                    format!("plus: largest |Ω_r − Ω_r,trim| in {s}"),
                    e.plus_omega_r[k],
                    Unit::RadPerS,
                );
                let shown = x.show();
                omega_numbers.push(x);
                shown
            },
            n.add(
                format!("cross_{s}_max_omega_r_change"),
                format!("cross: largest |Ω_r − Ω_r,trim| in {s}"),
                e.cross_omega_r[k],
                Unit::RadPerS,
            ),
            n.add(
                format!("plus_{s}_final_cross_axis_deg"),
                format!("plus: cross-axis angle at the end of {s}"),
                e.plus_final_deg[k],
                Unit::Deg,
            ),
            {
                let x = n.number(
                    format!("plus_{s}_max_other_tilt_deg"),
                    format!("plus: largest |{}| in {s}", if k == 0 { "θ" } else { "φ" }),
                    e.plus_other_tilt_deg[k],
                    Unit::Deg,
                );
                let shown = x.show();
                tilt_numbers.push(x);
                shown
            },
            n.add(
                format!("plus_{s}_max_abs_yaw_deg"),
                format!("plus: largest |ψ| in {s}"),
                e.plus_yaw_deg[k],
                Unit::Deg,
            ),
        ]);
    }
    let [r, p] = [&cells[0], &cells[1]];
    let mut m = format!(
        "In roll45 the plus frame's largest cross-axis angle is {} ({} with J_r = 0, Ω_r decoupled; of it, pitch up to {} and yaw up to {}), in pitch45 {} ({}; roll up to {}, yaw up to {}); the cross frame's are {} and {}, and a plot shows {vis}. ",
        r[0], r[1], r[6], r[7], p[0], p[1], p[6], p[7], r[2], p[2]
    );
    m += &format!(
        "Ω_r moves by up to {} and {} in the plus frame and {} and {} in the cross frame{}. ",
        r[3],
        p[3],
        r[4],
        p[4],
        if (0..2).all(|k| e.cross_omega_r[k] <= OMEGA_R_SMALL_RATIO * e.plus_omega_r[k]) {
            ", whose rotor pairs change speed together under a pure roll or pitch command"
        } else {
            ""
        }
    );
    let decays = (0..2).all(|k| e.plus_final_deg[k] <= 0.5 * e.plus_cross_deg[k]);
    m += &format!(
        "At the end of the runs the plus frame's cross-axis angle is {} and {}{} ",
        r[5],
        p[5],
        if decays {
            ", at most half its peak: the transient decays."
        } else {
            ", more than half its peak in at least one run."
        }
    );
    let names = [
        "visible",
        "caused by Ω_r",
        "absent in the cross frame",
        "with a small cross-frame Ω_r",
    ];
    let held: Vec<Vec<&str>> = (0..2)
        .map(|k| {
            let pk = parts(e, k);
            names
                .iter()
                .zip(pk)
                .filter(|(_, b)| *b)
                .map(|(s, _)| *s)
                .collect()
        })
        .collect();
    m += &format!(
        "The plus frame's transient is: in roll45 {}; in pitch45 {}.",
        words(&held[0]),
        words(&held[1])
    );
    let caused = |k: usize| parts(e, k)[1];
    let summary = format!(
        "In the roll step the plus frame swings {} about the axes it was not commanded on, {} with J_r = 0, so Ω_r {} it; the cross frame swings {}.",
        r[0],
        r[1],
        if caused(0) {
            "causes most of"
        } else {
            "does not cause"
        },
        r[2]
    );
    let mut o = Outcome::new(decide(e), n, m, summary);
    // The roll step's numbers are the evidence (the loop above adds one per manoeuvre).
    if let Some(evidence) = tilt_numbers.into_iter().next() {
        o.descriptions.push(Description {
            quote: crate::paper::quotes::claims::CROSS_AXIS_TRANSIENT,
            check: "the plus frame's pitch is visible in roll45 and its roll in pitch45",
            reproduced: other_tilt.iter().all(|&b| b),
            evidence,
        });
    }
    if let Some(evidence) = omega_numbers.into_iter().next() {
        o.descriptions.push(Description {
            quote: crate::paper::quotes::citations::OMEGA_R_COMPARISON,
            check: "the plus frame's Ω_r moves more than the cross frame's in roll45 and pitch45",
            reproduced: omega_r.iter().all(|&b| b),
            evidence,
        });
    }
    o
}

fn gather(runs: &SetupRuns<'_>) -> Result<Evidence> {
    let mut e = Evidence {
        step_deg: 0.0,
        plus_cross_deg: [0.0; 2],
        plus_decoupled_deg: [0.0; 2],
        cross_cross_deg: [0.0; 2],
        plus_omega_r: [0.0; 2],
        cross_omega_r: [0.0; 2],
        plus_final_deg: [0.0; 2],
        plus_other_tilt_deg: [0.0; 2],
        plus_yaw_deg: [0.0; 2],
    };
    for (k, s) in MANOEUVRES.into_iter().enumerate() {
        let [p, c] = runs.pair(s)?;
        let d = runs.get(RunRequest {
            frame: Frame::Plus,
            scenario: s,
            counterfactual: Counterfactual::NoRotorInertia,
        })?;
        e.step_deg = e.step_deg.max(p.step_deg);
        e.plus_cross_deg[k] = p.max_cross_axis_deg;
        e.plus_decoupled_deg[k] = d.max_cross_axis_deg;
        e.cross_cross_deg[k] = c.max_cross_axis_deg;
        e.plus_omega_r[k] = p.max_omega_r_change;
        e.cross_omega_r[k] = c.max_omega_r_change;
        e.plus_final_deg[k] = p.final_cross_axis_deg;
        e.plus_other_tilt_deg[k] = p.max_abs_euler_deg[1 - k];
        e.plus_yaw_deg[k] = p.max_abs_euler_deg[2];
    }
    Ok(e)
}

impl Claim for Instability {
    fn id(&self) -> &'static str {
        "C2"
    }
    fn title(&self) -> &'static str {
        "plus shows a cross-axis transient caused by Ω_r; small Ω_r in cross"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "The abstract's \"considerable instability\" and the results' \"a minor unstable signal … pitch transient\" describe the same figures. The audit reads both as a visible transient about the other tilt axis during a roll or pitch step (the figures show no divergence), caused by Ω_r, while Ω_r stays small in the cross frame. Whether the transient decays is reported beside the verdict."
    }
    fn test(&self) -> String {
        format!(
            "roll45 and pitch45: the plus frame's largest cross-axis angle (the swing of the attitude error about axes orthogonal to the command) at least the visible angle ({:.0} % of the step); at least {:.0} % of it gone when Ω_r is decoupled (J_r = 0); the cross frame's below the visible angle; the cross frame's change of Ω_r at most {OMEGA_R_SMALL_RATIO} of the plus frame's. Holds when all four hold in both steps; in part when the plus frame shows an Ω_r-caused transient in at least one.",
            100.0 * VISIBLE_FRACTION,
            100.0 * CAUSE_FRACTION
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        MANOEUVRES
            .iter()
            .flat_map(|&s| {
                let mut v = RunRequest::both(s).to_vec();
                v.push(RunRequest {
                    frame: Frame::Plus,
                    scenario: s,
                    counterfactual: Counterfactual::NoRotorInertia,
                });
                v
            })
            .collect()
    }
    fn threshold(&self, o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // The plus frame's cross-axis angle "shows" from the visible angle on.
        o.number("visible_angle_deg")
            .map(|v| Threshold::at(v.value))
    }
    fn headline(&self) -> &'static str {
        "plus_max_cross_axis_deg"
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, _facts: &Facts) -> Result<Outcome> {
        Ok(outcome(&gather(runs)?))
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::RotorInertiaTransient
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evidence(plus: f64, decoupled: f64, cross: f64, cross_wr: f64) -> Evidence {
        Evidence {
            step_deg: 45.0,
            plus_cross_deg: [plus; 2],
            plus_decoupled_deg: [decoupled; 2],
            cross_cross_deg: [cross; 2],
            plus_omega_r: [100.0; 2],
            cross_omega_r: [cross_wr; 2],
            plus_final_deg: [0.0; 2],
            plus_other_tilt_deg: [0.0; 2],
            plus_yaw_deg: [0.0; 2],
        }
    }

    #[test]
    fn holds_for_a_visible_omega_r_caused_transient_absent_in_cross() {
        assert_eq!(decide(&evidence(3.0, 0.1, 0.0, 0.0)), Verdict::Holds);
        // Caused by Ω_r but the cross frame shows it too: in part.
        assert_eq!(decide(&evidence(3.0, 0.1, 3.0, 0.0)), Verdict::HoldsInPart);
        // Not caused by Ω_r (it stays with J_r = 0), or not visible: no.
        assert_eq!(decide(&evidence(3.0, 2.9, 0.0, 0.0)), Verdict::DoesNotHold);
        assert_eq!(decide(&evidence(0.1, 0.0, 0.0, 0.0)), Verdict::DoesNotHold);
    }
}

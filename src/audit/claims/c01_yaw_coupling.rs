//! C1: the plus frame turns roll and pitch commands into yaw; the cross frame does not.

use super::{Claim, ClaimFigure, Description, Numbers, Outcome, Threshold, Unit, Verdict, words};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::VISIBLE_FRACTION;
use crate::error::Result;
use crate::paper::Quote;
use crate::scenario::ScenarioKind;

/// C1.
pub struct YawCoupling;

const QUOTES: &[Quote] = &[crate::paper::quotes::claims::YAW_COUPLING];

const MANOEUVRES: [ScenarioKind; 2] = [ScenarioKind::Roll45, ScenarioKind::Pitch45];

/// What decides C1.
#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// The step, degrees.
    step_deg: f64,
    /// Largest |ψ| of the plus frame in roll45 and pitch45, degrees.
    plus_yaw_deg: [f64; 2],
    /// The cross frame's.
    cross_yaw_deg: [f64; 2],
    /// Largest |yaw moment| the plus frame's rotors deliver in those runs, N·m.
    plus_yaw_moment_nm: f64,
    /// The cross frame's.
    cross_yaw_moment_nm: f64,
    /// Time the plus frame's motors are saturated, largest of the two runs, s.
    plus_saturated_s: f64,
    /// The mixers' largest yaw moment per N·m of roll or pitch command.
    mixer_yaw: f64,
    /// Eq 9's yaw term is on.
    c9: bool,
}

fn decide(e: &Evidence) -> Verdict {
    let visible = VISIBLE_FRACTION * e.step_deg;
    let shows = |k: usize| e.plus_yaw_deg[k] >= visible && e.cross_yaw_deg[k] < visible;
    Verdict::of_parts(shows(0) && shows(1), shows(0) || shows(1))
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let plus_max = n.number(
        "plus_max_abs_yaw_deg",
        "plus: largest |ψ| in roll45 and pitch45",
        e.plus_yaw_deg[0].max(e.plus_yaw_deg[1]),
        Unit::Deg,
    );
    let cross_max = n.add(
        "cross_max_abs_yaw_deg",
        "cross: largest |ψ| in roll45 and pitch45",
        e.cross_yaw_deg[0].max(e.cross_yaw_deg[1]),
        Unit::Deg,
    );
    let vis = n.add(
        "visible_angle_deg",
        "smallest visible angle",
        VISIBLE_FRACTION * e.step_deg,
        Unit::Deg,
    );
    let mut yaw = Vec::new();
    for (k, s) in MANOEUVRES.iter().enumerate() {
        for (frame, v) in [("plus", e.plus_yaw_deg[k]), ("cross", e.cross_yaw_deg[k])] {
            yaw.push(n.add(
                format!("{frame}_{}_max_abs_yaw_deg", s.name()),
                format!("{frame}: largest |ψ| in {}", s.name()),
                v,
                Unit::Deg,
            ));
        }
    }
    let pm = n.add(
        "plus_max_abs_yaw_moment_nm",
        "plus: largest delivered |yaw moment| in roll45/pitch45",
        e.plus_yaw_moment_nm,
        Unit::Nm,
    );
    let cm = n.add(
        "cross_max_abs_yaw_moment_nm",
        "cross: largest delivered |yaw moment| in roll45/pitch45",
        e.cross_yaw_moment_nm,
        Unit::Nm,
    );
    let sat = n.add(
        "plus_saturated_time_s",
        "plus: time with a motor limit active (roll45/pitch45, larger)",
        e.plus_saturated_s,
        Unit::S,
    );
    let mix = n.add(
        "mixer_yaw_per_tilt_command",
        "mixer: yaw moment per N·m of roll or pitch command (both frames, largest)",
        e.mixer_yaw,
        Unit::MomentRatio,
    );
    let verdict = decide(e);
    let visible = VISIBLE_FRACTION * e.step_deg;
    let plus_yaws: Vec<&str> = MANOEUVRES
        .iter()
        .enumerate()
        .filter(|(k, _)| e.plus_yaw_deg[*k] >= visible)
        .map(|(_, s)| s.name())
        .collect();
    let cross_yaws: Vec<&str> = MANOEUVRES
        .iter()
        .enumerate()
        .filter(|(k, _)| e.cross_yaw_deg[*k] >= visible)
        .map(|(_, s)| s.name())
        .collect();
    let mut m = format!(
        "The mixers turn no roll or pitch command into a yaw moment ({mix} N·m per N·m in both frames: the yaw row of B is orthogonal to the roll and pitch columns of B⁺). "
    );
    m += &format!(
        "The plus frame yaws by {} (roll45) and {} (pitch45), the cross frame by {} and {}; a plot shows {vis}. ",
        yaw[0], yaw[2], yaw[1], yaw[3]
    );
    m += &format!(
        "The rotors deliver a yaw moment of up to {pm} in the plus frame and {cm} in the cross frame, with a motor limit active for up to {sat} in the plus frame; the moment budget splits that yaw into its causes. "
    );
    if e.c9 {
        m += "Eq 9's term (c9, dimensionally a momentum) turns the plus frame's change of Ω_r into a yaw acceleration. ";
    }
    m += &format!(
        "Visible yaw: plus in {}, cross in {}.",
        words(&plus_yaws),
        words(&cross_yaws)
    );
    let summary = format!(
        "Neither mixer turns a roll or pitch command into yaw ({mix} N·m per N·m), yet in the 45° roll and pitch steps the plus frame yaws by up to {} and the cross frame by up to {cross_max}, against a visible {vis}.",
        plus_max.show()
    );
    let mut o = Outcome::new(verdict, n, m, summary);
    o.descriptions.push(Description {
        quote: crate::paper::quotes::claims::YAW_COUPLING,
        check: "the plus frame's yaw is visible in roll45 or pitch45",
        reproduced: plus_max.value >= visible,
        evidence: plus_max,
    });
    o
}

fn gather(runs: &SetupRuns<'_>, facts: &Facts) -> Result<Evidence> {
    let mut e = Evidence {
        step_deg: 0.0,
        plus_yaw_deg: [0.0; 2],
        cross_yaw_deg: [0.0; 2],
        plus_yaw_moment_nm: 0.0,
        cross_yaw_moment_nm: 0.0,
        plus_saturated_s: 0.0,
        mixer_yaw: facts
            .mixers
            .iter()
            .map(|m| m.yaw_per_roll.abs().max(m.yaw_per_pitch.abs()))
            .fold(0.0, f64::max),
        c9: runs.setup().c9,
    };
    for (k, s) in MANOEUVRES.into_iter().enumerate() {
        let [p, c] = runs.pair(s)?;
        e.step_deg = e.step_deg.max(p.step_deg);
        e.plus_yaw_deg[k] = p.max_abs_yaw_deg;
        e.cross_yaw_deg[k] = c.max_abs_yaw_deg;
        e.plus_yaw_moment_nm = e.plus_yaw_moment_nm.max(p.max_abs_yaw_moment_nm);
        e.cross_yaw_moment_nm = e.cross_yaw_moment_nm.max(c.max_abs_yaw_moment_nm);
        e.plus_saturated_s = e.plus_saturated_s.max(p.saturated_time_s);
    }
    Ok(e)
}

impl Claim for YawCoupling {
    fn id(&self) -> &'static str {
        "C1"
    }
    fn title(&self) -> &'static str {
        "plus couples roll and pitch into yaw; cross decouples"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "A yaw moment made from a roll or pitch command shows as a yaw excursion in the paper's roll and pitch steps (its Figs 11–12 and 14–15 plot yaw beside roll and pitch). The claim holds when the plus frame's yaw is visible in both steps and the cross frame's in neither."
    }
    fn test(&self) -> String {
        format!(
            "roll45 and pitch45, both frames: the largest |ψ| against the visible angle ({:.0} % of the step); the yaw moment the rotors deliver and the time the motors are saturated explain it.",
            100.0 * VISIBLE_FRACTION
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        MANOEUVRES
            .iter()
            .flat_map(|&s| RunRequest::both(s))
            .collect()
    }
    fn threshold(&self, o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // The plus frame's yaw is "shown" from the visible angle on.
        o.number("visible_angle_deg")
            .map(|v| Threshold::at(v.value))
    }
    fn headline(&self) -> &'static str {
        "plus_max_abs_yaw_deg"
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        Ok(outcome(&gather(runs, facts)?))
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::YawInTiltSteps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evidence(plus: [f64; 2], cross: [f64; 2]) -> Evidence {
        Evidence {
            step_deg: 45.0,
            plus_yaw_deg: plus,
            cross_yaw_deg: cross,
            plus_yaw_moment_nm: 0.0,
            cross_yaw_moment_nm: 0.0,
            plus_saturated_s: 0.0,
            mixer_yaw: 0.0,
            c9: false,
        }
    }

    #[test]
    fn holds_when_only_the_plus_frame_yaws_visibly_in_both_steps() {
        assert_eq!(decide(&evidence([2.0, 3.0], [0.0, 0.1])), Verdict::Holds);
        assert_eq!(
            decide(&evidence([2.0, 0.1], [0.0, 0.1])),
            Verdict::HoldsInPart
        );
        // No visible plus yaw, or the cross frame yaws as well.
        assert_eq!(
            decide(&evidence([0.1, 0.2], [0.0, 0.0])),
            Verdict::DoesNotHold
        );
        assert_eq!(
            decide(&evidence([2.0, 3.0], [2.0, 3.0])),
            Verdict::DoesNotHold
        );
    }

    #[test]
    fn the_mechanism_cites_its_numbers() {
        let o = outcome(&evidence([2.0, 3.0], [0.0, 0.1]));
        assert!(
            o.mechanism.contains("2.000°") && o.mechanism.contains("3.000°"),
            "{}",
            o.mechanism
        );
        assert!(o.number("plus_roll45_max_abs_yaw_deg").is_some());
    }
}

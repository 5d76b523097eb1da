//! C7: the cross frame is more stable in manoeuvres, "due to the absence of residual
//! rotational velocity".

use super::{BarChart, Claim, ClaimFigure, Numbers, Outcome, Threshold, Unit, Verdict, words};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::{OMEGA_R_AT_TRIM_OF_HOVER, VISIBLE_FRACTION};
use crate::error::Result;
use crate::paper::Quote;
use crate::scenario::ScenarioKind;

/// C7.
pub struct MoreStable;

const QUOTES: &[Quote] = &[
    crate::paper::quotes::claims::MORE_STABLE,
    crate::paper::quotes::CONCLUSION_OMEGA_R_ABSENT,
];

/// Every attitude manoeuvre: the pure tilts, the diagonal tilt and the yaw step.
const MANOEUVRES: [ScenarioKind; 4] = [
    ScenarioKind::Roll45,
    ScenarioKind::Pitch45,
    ScenarioKind::Diag45,
    ScenarioKind::Yaw45,
];

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    step_deg: f64,
    omega_h: f64,
    /// Per manoeuvre: the plus and the cross frame's largest cross-axis angle, degrees.
    cross_axis_deg: Vec<[f64; 2]>,
    /// Per manoeuvre: the plus and the cross frame's largest change of Ω_r, rad/s.
    omega_r_change: Vec<[f64; 2]>,
    /// Under motor limits: the plus and the cross frame's largest pure moment along
    /// the roll axis and along the roll-pitch diagonal at hover (the attainable moment
    /// sets), N·m.
    authority: Option<[[f64; 2]; 2]>,
}

/// Per manoeuvre: +1 when the cross frame is visibly calmer, −1 when the plus frame
/// is, 0 when they are alike.
fn ranking(e: &Evidence, k: usize) -> i8 {
    let visible = VISIBLE_FRACTION * e.step_deg;
    let margin = e.cross_axis_deg[k][0] - e.cross_axis_deg[k][1];
    if margin >= visible {
        1
    } else if margin <= -visible {
        -1
    } else {
        0
    }
}

fn cross_omega_r_at_trim(e: &Evidence, k: usize) -> bool {
    e.omega_r_change[k][1] <= OMEGA_R_AT_TRIM_OF_HOVER * e.omega_h
}

fn decide(e: &Evidence) -> Verdict {
    let n = e.cross_axis_deg.len();
    let better = (0..n).any(|k| ranking(e, k) == 1);
    let worse = (0..n).any(|k| ranking(e, k) == -1);
    let because = (0..n)
        .filter(|&k| ranking(e, k) == 1)
        .all(|k| cross_omega_r_at_trim(e, k));
    Verdict::of_parts(better && !worse && because, better && !worse)
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let vis = n.add(
        "visible_angle_deg",
        "smallest visible angle",
        VISIBLE_FRACTION * e.step_deg,
        Unit::Deg,
    );
    let mut margins = Vec::new();
    for (k, s) in MANOEUVRES.iter().enumerate() {
        let s = s.name();
        n.add(
            format!("plus_{s}_max_cross_axis_deg"),
            format!("plus: largest cross-axis angle in {s}"),
            e.cross_axis_deg[k][0],
            Unit::Deg,
        );
        n.add(
            format!("cross_{s}_max_cross_axis_deg"),
            format!("cross: largest cross-axis angle in {s}"),
            e.cross_axis_deg[k][1],
            Unit::Deg,
        );
        margins.push(n.add(
            format!("{s}_cross_axis_margin_deg"),
            format!("plus − cross largest cross-axis angle in {s}"),
            e.cross_axis_deg[k][0] - e.cross_axis_deg[k][1],
            Unit::Deg,
        ));
        n.add(
            format!("plus_{s}_max_omega_r_change"),
            format!("plus: largest |Ω_r − Ω_r,trim| in {s}"),
            e.omega_r_change[k][0],
            Unit::RadPerS,
        );
        n.add(
            format!("cross_{s}_max_omega_r_change"),
            format!("cross: largest |Ω_r − Ω_r,trim| in {s}"),
            e.omega_r_change[k][1],
            Unit::RadPerS,
        );
    }
    let all: Vec<f64> = e.cross_axis_deg.iter().map(|c| c[0] - c[1]).collect();
    n.add(
        "min_cross_axis_margin_deg",
        "smallest plus − cross largest cross-axis angle over the manoeuvres",
        all.iter().copied().fold(f64::INFINITY, f64::min),
        Unit::Deg,
    );
    n.add(
        "max_cross_axis_margin_deg",
        "largest plus − cross largest cross-axis angle over the manoeuvres",
        all.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        Unit::Deg,
    );
    let pick = |want: i8| -> Vec<&str> {
        MANOEUVRES
            .iter()
            .enumerate()
            .filter(|(k, _)| ranking(e, *k) == want)
            .map(|(_, s)| s.name())
            .collect()
    };
    let with_wr: Vec<&str> = MANOEUVRES
        .iter()
        .enumerate()
        .filter(|(k, _)| !cross_omega_r_at_trim(e, *k))
        .map(|(_, s)| s.name())
        .collect();
    let diag = MANOEUVRES
        .iter()
        .position(|s| *s == ScenarioKind::Diag45)
        .unwrap_or(0);
    let diag_wr = super::fmt_value(e.omega_r_change[diag][1], Unit::RadPerS);
    let diag_plus_wr = super::fmt_value(e.omega_r_change[diag][0], Unit::RadPerS);
    let m = format!(
        "Plus minus cross, largest cross-axis angle: {} (roll45), {} (pitch45), {} (diag45), {} (yaw45); a plot shows {vis}. The cross frame is the plus frame turned by 45°, so which one keeps Ω_r at trim depends on the command's direction relative to the rotors: in diag45 the cross frame's Ω_r moves by {diag_wr} and the plus frame's by {diag_plus_wr}, and in yaw45 Ω_r is both frames' yaw actuator. Cross calmer in {}; plus calmer in {}; alike in {}. The cross frame's Ω_r leaves its trim value in {}.",
        margins[0],
        margins[1],
        margins[2],
        margins[3],
        words(&pick(1)),
        words(&pick(-1)),
        words(&pick(0)),
        words(&with_wr)
    );
    let mut m = m;
    if let Some([roll, diag]) = e.authority {
        let r = n.add(
            "roll_pure_moment_cross_over_plus",
            "cross over plus: largest pure roll moment at hover",
            roll[1] / roll[0],
            Unit::One,
        );
        let d = n.add(
            "diagonal_pure_moment_cross_over_plus",
            "cross over plus: largest pure moment along the roll-pitch diagonal at hover",
            diag[1] / diag[0],
            Unit::One,
        );
        // The frame with the larger pure moment along a direction is the calmer one in
        // the step along it: roll45 along roll, diag45 along the diagonal.
        let stronger = |ratio: f64| {
            if ratio > 1.0 {
                1
            } else if ratio < 1.0 {
                -1
            } else {
                0
            }
        };
        let at = |s: ScenarioKind| MANOEUVRES.iter().position(|x| *x == s);
        let agrees = [
            (ScenarioKind::Roll45, roll[1] / roll[0]),
            (ScenarioKind::Diag45, diag[1] / diag[0]),
        ]
        .iter()
        .all(|&(s, ratio)| at(s).is_some_and(|k| ranking(e, k) == stronger(ratio)));
        m += &format!(
            " Within the motor limits the cross frame's largest pure moment at hover is {r} × the plus frame's along roll and {d} × along the diagonal: {}.",
            if agrees {
                "in roll45 and diag45 the calmer frame is the one with the larger moment along the step"
            } else {
                "the calmer frame in roll45 and diag45 is not always the one with the larger moment along the step"
            }
        );
    }
    let summary = format!(
        "Plus minus cross, the largest cross-axis angle is {} in roll45 and {} in diag45: the cross frame is calmer in {}, the plus frame in {}.",
        margins[0],
        margins[2],
        words(&pick(1)),
        words(&pick(-1))
    );
    let mut o = Outcome::new(decide(e), n, m, summary);
    o.charted = all;
    o
}

impl Claim for MoreStable {
    fn id(&self) -> &'static str {
        "C7"
    }
    fn title(&self) -> &'static str {
        "cross more stable in manoeuvres, due to the absence of Ω_r"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "\"More stable in maneuvering\" is read as smaller excursions about the axes that were not commanded, in every attitude manoeuvre, measured without Euler angles so that every command axis counts alike; \"due to the absence of residual rotational velocity\" as: where the cross frame is calmer, its Ω_r stays at its trim value. A ranking that reverses with the command axis means the claim does not hold: the difference then belongs to the command's direction relative to the rotors, not to the frame."
    }
    fn test(&self) -> String {
        format!(
            "roll45, pitch45, diag45 and yaw45, both frames: one frame is calmer when its largest cross-axis angle is smaller by at least the visible angle ({:.0} % of the step). Holds when the cross frame is calmer somewhere, the plus frame nowhere, and the cross frame's Ω_r stays at trim (within {OMEGA_R_AT_TRIM_OF_HOVER} Ω_h) wherever it is calmer; in part without that last condition.",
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
        // A frame is calmer when its margin leaves ±(the visible angle).
        o.number("visible_angle_deg")
            .map(|v| Threshold::band(0.0, v.value))
    }
    fn headline(&self) -> &'static str {
        "min_cross_axis_margin_deg"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::Bars(BarChart {
            stem: "margins",
            title: "Plus minus cross: largest cross-axis angle per manoeuvre",
            caption: "Above zero the cross frame is the calmer, below zero the plus frame.",
            axis: ("plus − cross cross-axis angle", "deg"),
            categories: MANOEUVRES.iter().map(|s| s.name().to_string()).collect(),
        })
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let mut e = Evidence {
            step_deg: 0.0,
            omega_h: facts.omega_h,
            cross_axis_deg: Vec::new(),
            omega_r_change: Vec::new(),
            authority: runs.setup().limits.then(|| {
                let [p, c] = &facts.authority;
                [
                    [p.pure_roll_nm, c.pure_roll_nm],
                    [p.pure_diagonal_nm, c.pure_diagonal_nm],
                ]
            }),
        };
        for s in MANOEUVRES {
            let [p, c] = runs.pair(s)?;
            e.step_deg = e.step_deg.max(p.step_deg);
            e.cross_axis_deg
                .push([p.max_cross_axis_deg, c.max_cross_axis_deg]);
            e.omega_r_change
                .push([p.max_omega_r_change, c.max_omega_r_change]);
        }
        Ok(outcome(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evidence(cross_axis: [[f64; 2]; 4], cross_wr: f64) -> Evidence {
        Evidence {
            step_deg: 45.0,
            omega_h: 400.0,
            cross_axis_deg: cross_axis.to_vec(),
            omega_r_change: vec![[10.0, cross_wr]; 4],
            authority: None,
        }
    }

    #[test]
    fn a_ranking_that_reverses_with_the_command_axis_does_not_hold() {
        let calm = [[3.0, 0.0], [3.0, 0.0], [0.1, 0.1], [0.1, 0.1]];
        assert_eq!(decide(&evidence(calm, 0.0)), Verdict::Holds);
        // Calmer, but the cross frame has Ω_r there too: not "due to its absence".
        assert_eq!(decide(&evidence(calm, 5.0)), Verdict::HoldsInPart);
        let reversed = [[3.0, 0.0], [3.0, 0.0], [0.0, 3.0], [0.1, 0.1]];
        assert_eq!(decide(&evidence(reversed, 0.0)), Verdict::DoesNotHold);
        assert_eq!(
            decide(&evidence([[0.1, 0.1]; 4], 0.0)),
            Verdict::DoesNotHold
        );
    }

    /// Under motor limits the mechanism sets the ranking beside the attainable moment
    /// sets, and says whether the calmer frame is the stronger one along each step.
    #[test]
    fn the_authority_sentence_follows_the_ranking() {
        let reversed = [[3.0, 0.0], [3.0, 0.0], [0.0, 3.0], [0.1, 0.1]];
        let mut e = evidence(reversed, 0.0);
        assert!(!outcome(&e).mechanism.contains("pure moment"));
        e.authority = Some([[1.0, 1.5], [1.5, 1.0]]);
        let o = outcome(&e);
        assert!(
            o.mechanism.contains("1.5000 × the plus frame's along roll"),
            "{}",
            o.mechanism
        );
        assert!(
            o.mechanism
                .contains("the calmer frame is the one with the larger moment")
        );
        assert!(o.number("roll_pure_moment_cross_over_plus").is_some());
        // The cross frame calmer along the diagonal, where the plus frame is stronger.
        let mut e = evidence([[3.0, 0.0], [3.0, 0.0], [3.0, 0.0], [0.1, 0.1]], 0.0);
        e.authority = Some([[1.0, 1.5], [1.5, 1.0]]);
        assert!(outcome(&e).mechanism.contains("is not always the one"));
    }
}

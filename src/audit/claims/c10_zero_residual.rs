//! C10: "the most stable quadcopter has to have zero or very small residual speed".

use super::{Claim, Numbers, Outcome, Unit, Verdict, words};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::{OMEGA_R_SMALL_OF_HOVER, VISIBLE_FRACTION};
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;
use crate::scenario::ScenarioKind;

/// C10.
pub struct ZeroResidual;

const QUOTES: &[Quote] = &[Quote {
    text: "$\\Omega_r$  is the problem in the plus quadcopters when they pitch or roll because it is known that the most stable quadcopter has to have zero or very small residual speed.",
    section: "2.3 Rotational motions",
    line: 109,
}];

/// The paper's three manoeuvres.
const STEPS: [ScenarioKind; 3] = ScenarioKind::STEPS;

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    step_deg: f64,
    omega_h: f64,
    /// Per step and frame: (largest change of Ω_r in rad/s, largest cross-axis angle
    /// in degrees).
    runs: Vec<[(f64, f64); 2]>,
    /// ∂Ω_r/∂u4 at hover, rad/s per N·m (both frames alike).
    omega_r_per_yaw: f64,
}

/// +1: a large Ω_r with a visible cross-axis excursion (for the claim); −1: a large
/// Ω_r without one (against); 0: Ω_r small (no evidence).
fn evidence_of(e: &Evidence, wr: f64, cross: f64) -> i8 {
    if wr < OMEGA_R_SMALL_OF_HOVER * e.omega_h {
        0
    } else if cross >= VISIBLE_FRACTION * e.step_deg {
        1
    } else {
        -1
    }
}

fn decide(e: &Evidence) -> Verdict {
    let all: Vec<i8> = e
        .runs
        .iter()
        .flatten()
        .map(|&(wr, c)| evidence_of(e, wr, c))
        .collect();
    let (for_, against) = (all.contains(&1), all.contains(&-1));
    Verdict::of_parts(for_ && !against, for_)
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let small = n.add(
        "omega_r_small_rad_s",
        "Ω_r counts as very small below",
        OMEGA_R_SMALL_OF_HOVER * e.omega_h,
        Unit::RadPerS,
    );
    let vis = n.add(
        "visible_angle_deg",
        "smallest visible angle",
        VISIBLE_FRACTION * e.step_deg,
        Unit::Deg,
    );
    let sens = n.add(
        "omega_r_per_yaw_moment",
        "∂Ω_r/∂u4 at hover (both frames)",
        e.omega_r_per_yaw,
        Unit::RadPerSNm,
    );
    let mut against = Vec::new();
    let mut for_ = Vec::new();
    let mut labels = Vec::new();
    for s in STEPS {
        for f in Frame::QUADS {
            labels.push(format!("{} {}", f.name(), s.name()));
        }
    }
    let mut yaw = Vec::new();
    for (k, s) in STEPS.iter().enumerate() {
        for (j, f) in Frame::QUADS.iter().enumerate() {
            let (wr, c) = e.runs[k][j];
            let key = format!("{}_{}", f.name(), s.name());
            let a = n.add(
                format!("{key}_max_omega_r_change"),
                format!("{}: largest |Ω_r − Ω_r,trim| in {}", f.name(), s.name()),
                wr,
                Unit::RadPerS,
            );
            let b = n.add(
                format!("{key}_max_cross_axis_deg"),
                format!("{}: largest cross-axis angle in {}", f.name(), s.name()),
                c,
                Unit::Deg,
            );
            if *s == ScenarioKind::Yaw45 {
                yaw.push((a, b));
            }
            match evidence_of(e, wr, c) {
                1 => for_.push(labels[2 * k + j].as_str()),
                -1 => against.push(labels[2 * k + j].as_str()),
                _ => {}
            }
        }
    }
    let m = format!(
        "Ω_r is also how a quadrotor yaws: at hover ∂Ω_r/∂u4 = {sens} in both frames, so no yaw command leaves it at zero. In yaw45 Ω_r moves by {} (plus) and {} (cross) while the cross-axis angle stays at {} and {}: the gyroscopic moment −ω × J_r Ω_r e_z vanishes for a rotation about z, so it is Ω_r together with a roll or pitch rate, not Ω_r itself, that couples the axes. Runs with Ω_r above {small} and a visible ({vis}) cross-axis excursion: {}; without one: {}.",
        yaw.first().map(|y| y.0.as_str()).unwrap_or(""),
        yaw.get(1).map(|y| y.0.as_str()).unwrap_or(""),
        yaw.first().map(|y| y.1.as_str()).unwrap_or(""),
        yaw.get(1).map(|y| y.1.as_str()).unwrap_or(""),
        words(&for_),
        words(&against)
    );
    Outcome {
        verdict: decide(e),
        numbers: n.into_vec(),
        mechanism: m,
        diverged: Vec::new(),
    }
}

impl Claim for ZeroResidual {
    fn id(&self) -> &'static str {
        "C10"
    }
    fn title(&self) -> &'static str {
        "a stable quadcopter needs zero or very small Ω_r"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "Stability is said to need Ω_r at or near zero: a large Ω_r should come with an unstable (cross-axis) response. The audit tests the implication on every run of the paper's three manoeuvres: a run whose Ω_r is large and whose cross-axis angle stays invisible is a counterexample. The yaw step is the sharpest test, since Ω_r is the yaw actuator."
    }
    fn test(&self) -> String {
        format!(
            "roll45, pitch45, yaw45, both frames: every run with Ω_r moving by at least {:.0} % of the hover rotor speed is evidence for the claim when its cross-axis angle is visible ({:.0} % of the step), against it otherwise. Holds with evidence for and none against; in part with both; does not hold without evidence for.",
            100.0 * OMEGA_R_SMALL_OF_HOVER,
            100.0 * VISIBLE_FRACTION
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        STEPS.iter().flat_map(|&s| RunRequest::both(s)).collect()
    }
    fn headline(&self) -> &'static str {
        "plus_yaw45_max_omega_r_change"
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let mut e = Evidence {
            step_deg: 0.0,
            omega_h: facts.omega_h,
            runs: Vec::new(),
            omega_r_per_yaw: facts.mixer(Frame::Plus).omega_r_per_yaw_moment,
        };
        for s in STEPS {
            let [p, c] = runs.pair(s)?;
            e.step_deg = e.step_deg.max(p.step_deg);
            e.runs.push([
                (p.max_omega_r_change, p.max_cross_axis_deg),
                (c.max_omega_r_change, c.max_cross_axis_deg),
            ]);
        }
        Ok(outcome(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evidence(runs: Vec<[(f64, f64); 2]>) -> Evidence {
        Evidence {
            step_deg: 45.0,
            omega_h: 400.0,
            runs,
            omega_r_per_yaw: -900.0,
        }
    }

    #[test]
    fn a_large_omega_r_without_a_cross_axis_excursion_refutes_it() {
        // Every large Ω_r comes with a visible excursion: holds.
        assert_eq!(
            decide(&evidence(vec![[(100.0, 3.0), (0.0, 0.0)]; 3])),
            Verdict::Holds
        );
        // One counterexample beside supporting runs: in part.
        let mut mixed = vec![[(100.0, 3.0), (0.0, 0.0)]; 3];
        mixed[2] = [(100.0, 0.1), (100.0, 0.1)];
        assert_eq!(decide(&evidence(mixed)), Verdict::HoldsInPart);
        assert_eq!(
            decide(&evidence(vec![[(100.0, 0.1), (0.0, 0.0)]; 3])),
            Verdict::DoesNotHold
        );
    }
}

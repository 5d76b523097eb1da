//! C10: "the most stable quadcopter has to have zero or very small residual speed".

use super::{Claim, ClaimFigure, Numbers, Outcome, Threshold, Unit, Verdict, words};
use crate::audit::facts::Facts;
use crate::audit::runs::{Counterfactual, RunRequest, SetupRuns};
use crate::audit::thresholds::{CAUSE_FRACTION, OMEGA_R_SMALL_OF_HOVER, VISIBLE_FRACTION};
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;
use crate::scenario::ScenarioKind;

/// C10.
pub struct ZeroResidual;

const QUOTES: &[Quote] = &[crate::paper::quotes::claims::ZERO_RESIDUAL];

/// The paper's three manoeuvres.
const STEPS: [ScenarioKind; 3] = ScenarioKind::STEPS;

/// One run as C10 reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    /// Largest change of Ω_r from its trim value, rad/s.
    omega_r_change: f64,
    /// Largest cross-axis angle, degrees.
    cross_axis_deg: f64,
    /// The same run's with J_r = 0 (Ω_r decoupled), degrees.
    decoupled_deg: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    step_deg: f64,
    omega_h: f64,
    /// Per step and frame.
    runs: Vec<[Run; 2]>,
    /// ∂Ω_r/∂u4 at hover, rad/s per N·m (both frames alike).
    omega_r_per_yaw: f64,
}

/// What one run says about the claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Bearing {
    /// A large Ω_r with a visible cross-axis excursion that Ω_r causes (at least
    /// [`CAUSE_FRACTION`] of it gone with J_r = 0, the test of C2).
    For,
    /// A large Ω_r without a visible excursion.
    Against,
    /// A visible excursion that stays when Ω_r is decoupled: not Ω_r's doing.
    NotCausedByOmegaR,
    /// Ω_r small: no evidence.
    None,
}

fn bearing(e: &Evidence, r: &Run) -> Bearing {
    if r.omega_r_change < OMEGA_R_SMALL_OF_HOVER * e.omega_h {
        Bearing::None
    } else if r.cross_axis_deg < VISIBLE_FRACTION * e.step_deg {
        Bearing::Against
    } else if r.cross_axis_deg - r.decoupled_deg >= CAUSE_FRACTION * r.cross_axis_deg {
        Bearing::For
    } else {
        Bearing::NotCausedByOmegaR
    }
}

fn decide(e: &Evidence) -> Verdict {
    let all: Vec<Bearing> = e.runs.iter().flatten().map(|r| bearing(e, r)).collect();
    let (for_, against) = (all.contains(&Bearing::For), all.contains(&Bearing::Against));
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
    let cause = n.add(
        "cause_pct",
        "caused by Ω_r: at least this share of the angle gone with J_r = 0",
        100.0 * CAUSE_FRACTION,
        Unit::Pct,
    );
    let sens = n.add(
        "omega_r_per_yaw_moment",
        "∂Ω_r/∂u4 at hover (both frames)",
        e.omega_r_per_yaw,
        Unit::RadPerSNm,
    );
    let mut against = Vec::new();
    let mut for_ = Vec::new();
    let mut other = Vec::new();
    let mut labels = Vec::new();
    for s in STEPS {
        for f in Frame::QUADS {
            labels.push(format!("{} {}", f.name(), s.name()));
        }
    }
    let mut yaw = Vec::new();
    for (k, s) in STEPS.iter().enumerate() {
        for (j, f) in Frame::QUADS.iter().enumerate() {
            let r = e.runs[k][j];
            let key = format!("{}_{}", f.name(), s.name());
            let a = n.add(
                format!("{key}_max_omega_r_change"),
                format!("{}: largest |Ω_r − Ω_r,trim| in {}", f.name(), s.name()),
                r.omega_r_change,
                Unit::RadPerS,
            );
            let b = n.add(
                format!("{key}_max_cross_axis_deg"),
                format!("{}: largest cross-axis angle in {}", f.name(), s.name()),
                r.cross_axis_deg,
                Unit::Deg,
            );
            let d = n.add(
                format!("{key}_decoupled_max_cross_axis_deg"),
                format!("{}: the same with J_r = 0 in {}", f.name(), s.name()),
                r.decoupled_deg,
                Unit::Deg,
            );
            if *s == ScenarioKind::Yaw45 {
                yaw.push((a, b.clone()));
            }
            let label = labels[2 * k + j].as_str();
            match bearing(e, &r) {
                Bearing::For => for_.push(label),
                Bearing::Against => against.push(label),
                Bearing::NotCausedByOmegaR => {
                    other.push(format!("{label} ({b}, {d} with J_r = 0)"))
                }
                Bearing::None => {}
            }
        }
    }
    // The yaw step's Ω_r and cross-axis angle, plus then cross.
    let at = |k: usize, f: fn(&(String, String)) -> &str| yaw.get(k).map_or("", f);
    let (wp, wc) = (at(0, |y| y.0.as_str()), at(1, |y| y.0.as_str()));
    let (xp, xc) = (at(0, |y| y.1.as_str()), at(1, |y| y.1.as_str()));
    let m = format!(
        "Ω_r is also how a quadrotor yaws: at hover ∂Ω_r/∂u4 = {sens} in both frames, so no yaw command leaves it at zero. In yaw45 Ω_r moves by {wp} (plus) and {wc} (cross) while the cross-axis angle stays at {xp} and {xc}: the gyroscopic moment −ω × J_r Ω_r e_z vanishes for a rotation about z, so it is Ω_r together with a roll or pitch rate, not Ω_r itself, that couples the axes. Runs with Ω_r above {small} and a visible ({vis}) cross-axis excursion that Ω_r causes (at least {cause} of it gone with J_r = 0): {}; without a visible one: {}; with a visible one that stays without Ω_r, so no evidence either way: {}.",
        words(&for_),
        words(&against),
        words(&other.iter().map(String::as_str).collect::<Vec<_>>())
    );
    let summary = format!(
        "In the yaw step Ω_r moves by {wp} (plus) and {wc} (cross) while the cross-axis angle stays at {xp} and {xc}; runs in which Ω_r causes a visible excursion: {}.",
        words(&for_)
    );
    Outcome::new(decide(e), n, m, summary)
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
        "Stability is said to need Ω_r at or near zero: a large Ω_r should come with an unstable (cross-axis) response. The audit tests the implication on every run of the paper's three manoeuvres: a run whose Ω_r is large and whose cross-axis angle stays invisible is a counterexample; a run whose excursion is visible supports the claim only where Ω_r causes it, by the test of C2 (the excursion mostly gone when Ω_r is decoupled, J_r = 0). The yaw step is the sharpest test, since Ω_r is the yaw actuator."
    }
    fn test(&self) -> String {
        format!(
            "roll45, pitch45, yaw45, both frames: every run with Ω_r moving by at least {:.0} % of the hover rotor speed is evidence for the claim when its cross-axis angle is visible ({:.0} % of the step) and at least {:.0} % of it goes with J_r = 0; against it when the angle is not visible; neither when a visible angle stays without Ω_r. Holds with evidence for and none against; in part with both; does not hold without evidence for.",
            100.0 * OMEGA_R_SMALL_OF_HOVER,
            100.0 * VISIBLE_FRACTION,
            100.0 * CAUSE_FRACTION
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        STEPS
            .iter()
            .flat_map(|&s| {
                let mut v = RunRequest::both(s).to_vec();
                v.extend(RunRequest::both(s).map(|r| RunRequest {
                    counterfactual: Counterfactual::NoRotorInertia,
                    ..r
                }));
                v
            })
            .collect()
    }
    fn threshold(&self, _o: &Outcome, facts: &Facts) -> Option<Threshold> {
        // Ω_r bears on the claim from a fraction of the hover rotor speed on.
        Some(Threshold::at(OMEGA_R_SMALL_OF_HOVER * facts.omega_h))
    }
    fn headline(&self) -> &'static str {
        "plus_yaw45_max_omega_r_change"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::YawStep
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let mut e = Evidence {
            step_deg: 0.0,
            omega_h: facts.omega_h,
            runs: Vec::new(),
            omega_r_per_yaw: facts.mixer(Frame::Plus).omega_r_per_yaw_moment,
        };
        for s in STEPS {
            let mut pair = Vec::new();
            for frame in Frame::QUADS {
                let r = runs.plain(frame, s)?;
                let d = runs.get(RunRequest {
                    frame,
                    scenario: s,
                    counterfactual: Counterfactual::NoRotorInertia,
                })?;
                e.step_deg = e.step_deg.max(r.step_deg);
                pair.push(Run {
                    omega_r_change: r.max_omega_r_change,
                    cross_axis_deg: r.max_cross_axis_deg,
                    decoupled_deg: d.max_cross_axis_deg,
                });
            }
            e.runs.push([pair[0], pair[1]]);
        }
        Ok(outcome(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(omega_r_change: f64, cross_axis_deg: f64, decoupled_deg: f64) -> Run {
        Run {
            omega_r_change,
            cross_axis_deg,
            decoupled_deg,
        }
    }

    fn evidence(runs: Vec<[Run; 2]>) -> Evidence {
        Evidence {
            step_deg: 45.0,
            omega_h: 400.0,
            runs,
            omega_r_per_yaw: -900.0,
        }
    }

    #[test]
    fn a_large_omega_r_without_a_cross_axis_excursion_refutes_it() {
        let quiet = run(0.0, 0.0, 0.0);
        // Every large Ω_r comes with a visible excursion that Ω_r causes: holds.
        assert_eq!(
            decide(&evidence(vec![[run(100.0, 3.0, 0.1), quiet]; 3])),
            Verdict::Holds
        );
        // One counterexample beside supporting runs: in part.
        let mut mixed = vec![[run(100.0, 3.0, 0.1), quiet]; 3];
        mixed[2] = [run(100.0, 0.1, 0.1), run(100.0, 0.1, 0.1)];
        assert_eq!(decide(&evidence(mixed)), Verdict::HoldsInPart);
        assert_eq!(
            decide(&evidence(vec![[run(100.0, 0.1, 0.1), quiet]; 3])),
            Verdict::DoesNotHold
        );
    }

    /// An excursion that stays with J_r = 0 (5.80° of 5.81°) is not Ω_r's: it is no
    /// evidence for the claim, and the verdict rests on the other runs.
    #[test]
    fn an_excursion_that_stays_without_omega_r_is_no_evidence() {
        let quiet = run(0.0, 0.0, 0.0);
        let not_caused = run(100.0, 5.81, 5.80);
        assert_eq!(
            decide(&evidence(vec![[not_caused, quiet]; 3])),
            Verdict::DoesNotHold
        );
        let mut mixed = vec![[not_caused, quiet]; 3];
        mixed[1] = [run(100.0, 3.0, 0.1), quiet];
        assert_eq!(decide(&evidence(mixed.clone())), Verdict::Holds);
        let o = outcome(&evidence(mixed));
        assert!(o.mechanism.contains("5.800°"), "{}", o.mechanism);
    }
}

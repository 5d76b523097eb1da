//! C8: the tuned PID gives "output signals that were identical to the input signals".

use super::{
    Claim, ClaimFigure, Decided, Description, NotEvaluable, Numbers, Outcome, Threshold, Unit,
    Verdict, words,
};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::TRACKING_FRACTION;
use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;
use crate::response::{SETTLING_BAND, StepMetrics};
use crate::scenario::ScenarioKind;

/// C8.
pub struct Tracking;

const QUOTES: &[Quote] = &[crate::paper::quotes::claims::TRACKING];

/// The paper's three manoeuvres (Figs 11–16).
const STEPS: [ScenarioKind; 3] = ScenarioKind::STEPS;

/// One run as C8 reads it: the commanded axis and the others.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    /// The commanded axis's metrics, `None` when the run diverged.
    metrics: Option<StepMetrics>,
    /// The largest cross-axis angle (the uncommanded axes), degrees.
    cross_axis_deg: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// The step, degrees.
    step_deg: f64,
    /// Per step and frame (plus, cross).
    runs: Vec<[Run; 2]>,
}

/// The limit on the uncommanded axes, degrees: the visible fraction of the step.
fn cross_limit(e: &Evidence) -> f64 {
    TRACKING_FRACTION * e.step_deg
}

/// A run tracks when the commanded axis settles within the run with overshoot and
/// final error within the limit, and the uncommanded axes stay within it.
fn tracks(e: &Evidence, r: &Run) -> Decided {
    let limit = 100.0 * TRACKING_FRACTION;
    let Some(m) = r.metrics else {
        return Decided::Open(NotEvaluable::Diverged);
    };
    Decided::all([
        // Settled by the end: a settling censored beyond the end fails it.
        Decided::censored(m.settling().within(m.end_s)),
        Decided::from(m.overshoot_pct <= limit && m.final_error_pct <= limit),
        Decided::from(r.cross_axis_deg <= cross_limit(e)),
    ])
}

fn decide(e: &Evidence) -> Verdict {
    let all: Vec<Decided> = e.runs.iter().flatten().map(|r| tracks(e, r)).collect();
    Verdict::of_decided(
        Decided::all(all.iter().copied()),
        Decided::any(all.iter().copied()),
    )
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let lim = n.add(
        "tracking_limit_pct",
        "overshoot and final error at most",
        100.0 * TRACKING_FRACTION,
        Unit::Pct,
    );
    let cl = n.add(
        "cross_axis_limit_deg",
        "uncommanded axes within",
        cross_limit(e),
        Unit::Deg,
    );
    let mut worst_final = 0.0f64;
    let mut worst_over = 0.0f64;
    let mut slowest = 0.0f64;
    let mut settled_runs = 0usize;
    let mut worst_cross = 0.0f64;
    let mut unsettled = Vec::new();
    let mut good = Vec::new();
    let mut bad = Vec::new();
    let names: Vec<String> = STEPS
        .iter()
        .flat_map(|s| Frame::QUADS.map(|f| format!("{} {}", f.name(), s.name())))
        .collect();
    for (k, s) in STEPS.iter().enumerate() {
        for (j, f) in Frame::QUADS.iter().enumerate() {
            let label = &names[2 * k + j];
            let run = &e.runs[k][j];
            if tracks(e, run).is_yes() {
                good.push(label.as_str());
            } else {
                bad.push(label.as_str());
            }
            let key = format!("{}_{}", f.name(), s.name());
            n.add(
                format!("{key}_max_cross_axis_deg"),
                format!("{}: largest cross-axis angle in {}", f.name(), s.name()),
                run.cross_axis_deg,
                Unit::Deg,
            );
            worst_cross = worst_cross.max(run.cross_axis_deg);
            let Some(m) = run.metrics else { continue };
            if let Some(r) = m.rise_time_s {
                n.add(
                    format!("{key}_rise_time_s"),
                    format!("{}: rise time in {}", f.name(), s.name()),
                    r,
                    Unit::S,
                );
            }
            n.add(
                format!("{key}_overshoot_pct"),
                format!("{}: overshoot in {}", f.name(), s.name()),
                m.overshoot_pct,
                Unit::Pct,
            );
            match m.settling() {
                crate::response::Event::Measured(t) => {
                    n.add(
                        format!("{key}_settling_time_s"),
                        format!("{}: settling time in {}", f.name(), s.name()),
                        t,
                        Unit::S,
                    );
                    slowest = slowest.max(t);
                    settled_runs += 1;
                }
                crate::response::Event::Censored { beyond } => {
                    n.add(
                        format!("{key}_settling_beyond_s"),
                        format!("{}: not settled in {}, settling beyond", f.name(), s.name()),
                        beyond,
                        Unit::S,
                    );
                    unsettled.push(label.as_str());
                }
            }
            n.add(
                format!("{key}_final_error_pct"),
                format!("{}: final error in {}", f.name(), s.name()),
                m.final_error_pct,
                Unit::Pct,
            );
            worst_final = worst_final.max(m.final_error_pct);
            worst_over = worst_over.max(m.overshoot_pct);
        }
    }
    let final_error = n.number(
        "worst_final_error_pct",
        "largest final error",
        worst_final,
        Unit::Pct,
    );
    let wf = final_error.show();
    let wo = n.add(
        "worst_overshoot_pct",
        "largest overshoot",
        worst_over,
        Unit::Pct,
    );
    let band = n.add(
        "settling_band_pct",
        "settling band (±)",
        100.0 * SETTLING_BAND,
        Unit::Pct,
    );
    let ws = if settled_runs > 0 {
        let ws = n.add(
            "slowest_settling_time_s",
            "longest measured settling time",
            slowest,
            Unit::S,
        );
        format!("the longest measured settling time into the ±{band} band {ws}")
    } else {
        format!("no step settles into the ±{band} band within the run")
    };
    let wc = n.add(
        "worst_cross_axis_deg",
        "largest cross-axis angle (uncommanded axes)",
        worst_cross,
        Unit::Deg,
    );
    let m = format!(
        "Over roll45, pitch45 and yaw45 in both frames the largest overshoot is {wo}, the largest final error {wf}, {ws}{}, and the uncommanded axes swing by up to {wc} (\"identical\" read as overshoot and final error at most {lim}, settled, and every other axis within {cl}). Tracks: {}; does not: {}.",
        if unsettled.is_empty() {
            String::new()
        } else {
            format!(" ({} not settled by the end of the run)", words(&unsettled))
        },
        words(&good),
        words(&bad)
    );
    let summary = format!(
        "Of the {} steps of both frames, {} track (overshoot and final error at most {lim}, settled, other axes within {cl}); the largest final error is {wf} and the uncommanded axes swing by up to {wc}.",
        good.len() + bad.len(),
        good.len()
    );
    let verdict = decide(e);
    let mut o = Outcome::new(verdict, n, m, summary);
    o.descriptions.push(Description {
        quote: crate::paper::quotes::claims::TRACKING,
        check: "C8's tracking test holds: every step settled, overshoot and final error within 1 %",
        reproduced: verdict == Verdict::Holds,
        evidence: final_error,
    });
    o
}

impl Claim for Tracking {
    fn id(&self) -> &'static str {
        "C8"
    }
    fn title(&self) -> &'static str {
        "the tuned PID makes the outputs identical to the inputs"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "\"Identical to the input signals\" is read as: each attitude step of the paper (roll45, pitch45, yaw45) is followed with no visible error on any axis, in both frames: the commanded axis settled in the ±2 % band within the run, with overshoot and final error within the plot resolution, and the axes that were not commanded (whose input is zero) within the plot resolution of the step."
    }
    fn test(&self) -> String {
        format!(
            "roll45, pitch45, yaw45, both frames: the commanded axis settled (±{:.0} % band) by the end of the run, overshoot and final error at most {:.0} % of the step; the largest cross-axis angle (the swing about the uncommanded axes) at most {:.0} % of the step. A run that diverged leaves its part open.",
            100.0 * SETTLING_BAND,
            100.0 * TRACKING_FRACTION,
            100.0 * TRACKING_FRACTION
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        STEPS.iter().flat_map(|&s| RunRequest::both(s)).collect()
    }
    fn threshold(&self, _o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // A final error tracks "identically" up to TRACKING_FRACTION, in per cent.
        Some(Threshold::at(100.0 * TRACKING_FRACTION))
    }
    fn headline(&self) -> &'static str {
        "worst_final_error_pct"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::Attitude(ScenarioKind::Roll45)
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, _facts: &Facts) -> Result<Outcome> {
        let mut e = Evidence {
            step_deg: 0.0,
            runs: Vec::new(),
        };
        for s in STEPS {
            let pair = runs.pair(s)?;
            e.step_deg = e.step_deg.max(pair[0].step_deg);
            e.runs.push(pair.map(|r| Run {
                metrics: r.response,
                cross_axis_deg: r.max_cross_axis_deg,
            }));
        }
        Ok(outcome(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(final_error: f64, cross_axis_deg: f64) -> Run {
        Run {
            metrics: Some(StepMetrics {
                rise_time_s: Some(0.03),
                overshoot_pct: 0.0,
                settling_time_s: if final_error < 2.0 { 0.1 } else { 10.0 },
                settled: final_error < 2.0,
                final_error_pct: final_error,
                rise_from_s: Some(0.0),
                end_s: 10.0,
            }),
            cross_axis_deg,
        }
    }

    fn evidence(runs: Vec<[Run; 2]>) -> Evidence {
        Evidence {
            step_deg: 45.0,
            runs,
        }
    }

    #[test]
    fn holds_only_when_every_step_is_followed_within_the_resolution() {
        assert_eq!(
            decide(&evidence(vec![[run(0.1, 0.0), run(0.2, 0.1)]; 3])),
            Verdict::Holds
        );
        // Not settled by the end (censored beyond it): fails "settled within the run".
        assert_eq!(
            decide(&evidence(vec![[run(0.1, 0.0), run(20.0, 0.0)]; 3])),
            Verdict::HoldsInPart
        );
        assert_eq!(
            decide(&evidence(vec![[run(30.0, 0.0), run(30.0, 0.0)]; 3])),
            Verdict::DoesNotHold
        );
    }

    /// The commanded axis followed perfectly while another axis swings by 18.7° does
    /// not track: the uncommanded axes' input is zero.
    #[test]
    fn a_swing_about_an_uncommanded_axis_is_a_tracking_error() {
        let mut runs = vec![[run(0.1, 0.0), run(0.1, 0.0)]; 3];
        runs[0][0] = run(0.1, 18.7);
        assert_eq!(decide(&evidence(runs.clone())), Verdict::HoldsInPart);
        let o = outcome(&evidence(runs));
        assert!(o.mechanism.contains("18.700°"), "{}", o.mechanism);
        assert_eq!(
            decide(&evidence(vec![[run(0.1, 5.0), run(0.1, 5.0)]; 3])),
            Verdict::DoesNotHold
        );
    }

    #[test]
    fn a_diverged_run_leaves_the_verdict_open_unless_others_decide_it() {
        let gone = Run {
            metrics: None,
            cross_axis_deg: 0.0,
        };
        assert_eq!(
            decide(&evidence(vec![[run(0.1, 0.0), gone]; 3])),
            Verdict::NotEvaluable(NotEvaluable::Diverged)
        );
        assert_eq!(
            decide(&evidence(vec![
                [run(30.0, 0.0), gone],
                [run(0.1, 0.0), run(0.1, 0.0)],
                [run(0.1, 0.0), run(0.1, 0.0)]
            ])),
            Verdict::HoldsInPart
        );
    }
}

//! C8: the tuned PID gives "output signals that were identical to the input signals".

use super::{Claim, Numbers, Outcome, Unit, Verdict, words};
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

const QUOTES: &[Quote] = &[Quote {
    text: "A series of simulations was carried out until the best feasible combination of parameters was discovered to produce output signals that were identical to the input signals.",
    section: "PID Control system",
    line: 314,
}];

/// The paper's three manoeuvres (Figs 11–16).
const STEPS: [ScenarioKind; 3] = ScenarioKind::STEPS;

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// Per step and frame (plus, cross): the metrics, `None` when the run diverged.
    metrics: Vec<[Option<StepMetrics>; 2]>,
}

fn tracks(m: &Option<StepMetrics>) -> bool {
    let limit = 100.0 * TRACKING_FRACTION;
    m.is_some_and(|m| m.settled && m.overshoot_pct <= limit && m.final_error_pct <= limit)
}

fn decide(e: &Evidence) -> Verdict {
    let all: Vec<bool> = e.metrics.iter().flatten().map(tracks).collect();
    Verdict::of_parts(all.iter().all(|&b| b), all.iter().any(|&b| b))
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let lim = n.add(
        "tracking_limit_pct",
        "overshoot and final error at most",
        100.0 * TRACKING_FRACTION,
        Unit::Pct,
    );
    let mut worst_final = 0.0f64;
    let mut worst_over = 0.0f64;
    let mut slowest = 0.0f64;
    let mut good = Vec::new();
    let mut bad = Vec::new();
    let names: Vec<String> = STEPS
        .iter()
        .flat_map(|s| Frame::QUADS.map(|f| format!("{} {}", f.name(), s.name())))
        .collect();
    for (k, s) in STEPS.iter().enumerate() {
        for (j, f) in Frame::QUADS.iter().enumerate() {
            let label = &names[2 * k + j];
            if tracks(&e.metrics[k][j]) {
                good.push(label.as_str());
            } else {
                bad.push(label.as_str());
            }
            let Some(m) = e.metrics[k][j] else { continue };
            let key = format!("{}_{}", f.name(), s.name());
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
            n.add(
                format!("{key}_settling_time_s"),
                format!("{}: settling time in {}", f.name(), s.name()),
                m.settling_time_s,
                Unit::S,
            );
            n.add(
                format!("{key}_final_error_pct"),
                format!("{}: final error in {}", f.name(), s.name()),
                m.final_error_pct,
                Unit::Pct,
            );
            worst_final = worst_final.max(m.final_error_pct);
            worst_over = worst_over.max(m.overshoot_pct);
            slowest = slowest.max(m.settling_time_s);
        }
    }
    let wf = n.add(
        "worst_final_error_pct",
        "largest final error",
        worst_final,
        Unit::Pct,
    );
    let wo = n.add(
        "worst_overshoot_pct",
        "largest overshoot",
        worst_over,
        Unit::Pct,
    );
    let ws = n.add(
        "slowest_settling_time_s",
        "longest settling time",
        slowest,
        Unit::S,
    );
    let band = n.add(
        "settling_band_pct",
        "settling band (±)",
        100.0 * SETTLING_BAND,
        Unit::Pct,
    );
    let m = format!(
        "Over roll45, pitch45 and yaw45 in both frames the largest overshoot is {wo}, the largest final error {wf} and the longest settling time into the ±{band} band {ws} (\"identical\" read as overshoot and final error at most {lim}, settled). Tracks: {}; does not: {}.",
        words(&good),
        words(&bad)
    );
    Outcome {
        verdict: decide(e),
        numbers: n.into_vec(),
        mechanism: m,
        diverged: Vec::new(),
    }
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
        "\"Identical to the input signals\" is read as: each attitude step of the paper (roll45, pitch45, yaw45) is followed with no visible error, in both frames: settled in the ±2 % band within the run, with overshoot and final error within the plot resolution."
    }
    fn test(&self) -> String {
        format!(
            "roll45, pitch45, yaw45, both frames: settled (±{:.0} % band) by the end of the run, overshoot and final error at most {:.0} % of the step.",
            100.0 * SETTLING_BAND,
            100.0 * TRACKING_FRACTION
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        STEPS.iter().flat_map(|&s| RunRequest::both(s)).collect()
    }
    fn headline(&self) -> &'static str {
        "worst_final_error_pct"
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, _facts: &Facts) -> Result<Outcome> {
        let mut metrics = Vec::new();
        for s in STEPS {
            let [p, c] = runs.pair(s)?;
            metrics.push([p.response, c.response]);
        }
        Ok(outcome(&Evidence { metrics }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(final_error: f64) -> Option<StepMetrics> {
        Some(StepMetrics {
            rise_time_s: Some(0.03),
            overshoot_pct: 0.0,
            settling_time_s: 0.1,
            settled: final_error < 2.0,
            final_error_pct: final_error,
        })
    }

    #[test]
    fn holds_only_when_every_step_is_followed_within_the_resolution() {
        assert_eq!(
            decide(&Evidence {
                metrics: vec![[m(0.1), m(0.2)]; 3]
            }),
            Verdict::Holds
        );
        assert_eq!(
            decide(&Evidence {
                metrics: vec![[m(0.1), m(20.0)]; 3]
            }),
            Verdict::HoldsInPart
        );
        assert_eq!(
            decide(&Evidence {
                metrics: vec![[m(30.0), None]; 3]
            }),
            Verdict::DoesNotHold
        );
    }
}

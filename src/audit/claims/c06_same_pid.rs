//! C6: the same PID serves both frames, since only the mixer differs.

use super::{Claim, Numbers, Outcome, Unit, Verdict, words};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::RESPONSE_ALIKE_FRACTION;
use crate::error::Result;
use crate::paper::Quote;
use crate::response::StepMetrics;
use crate::scenario::ScenarioKind;

/// C6.
pub struct SamePid;

const QUOTES: &[Quote] = &[
    Quote {
        text: "In the Simulink software, the same continuous-time PID controller was used for each quadcopter configuration, the reason is that there is no difference in the dynamic models and equations of motion, but only the difference between them lies in the mix of speeds logarithms (23",
        section: "PID Control system",
        line: 314,
    },
    Quote {
        text: "and 30), which can be found from the PID outputs so that PID will be the same in both configurations.",
        section: "PID Control system",
        line: 318,
    },
];

/// The attitude steps compared.
pub(crate) const STEPS: [ScenarioKind; 4] = [
    ScenarioKind::Roll45,
    ScenarioKind::Pitch45,
    ScenarioKind::Yaw45,
    ScenarioKind::Diag45,
];

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// Run duration, s.
    duration_s: f64,
    /// Per step of [`STEPS`]: the plus and the cross frame's metrics (`None` when the
    /// run diverged).
    metrics: Vec<[Option<StepMetrics>; 2]>,
    /// Parameters that differ between the frames, as (name, plus, cross, unit).
    differing: Vec<(&'static str, f64, f64, Unit)>,
}

/// The largest difference of two responses, as (rise, settling, overshoot, final
/// error): seconds and percentage points. A rise that only one of them makes counts as
/// the whole duration.
fn differences(a: &StepMetrics, b: &StepMetrics, duration: f64) -> [f64; 4] {
    let rise = match (a.rise_time_s, b.rise_time_s) {
        (Some(x), Some(y)) => (x - y).abs(),
        (None, None) => 0.0,
        _ => duration,
    };
    [
        rise,
        (a.settling_time_s - b.settling_time_s).abs(),
        (a.overshoot_pct - b.overshoot_pct).abs(),
        (a.final_error_pct - b.final_error_pct).abs(),
    ]
}

fn alike(e: &Evidence, k: usize) -> bool {
    match &e.metrics[k] {
        [Some(a), Some(b)] => {
            let d = differences(a, b, e.duration_s);
            let t = RESPONSE_ALIKE_FRACTION * e.duration_s;
            let pp = 100.0 * RESPONSE_ALIKE_FRACTION;
            d[0] <= t && d[1] <= t && d[2] <= pp && d[3] <= pp
        }
        _ => false,
    }
}

fn decide(e: &Evidence) -> Verdict {
    let n = e.metrics.len();
    Verdict::of_parts((0..n).all(|k| alike(e, k)), (0..n).any(|k| alike(e, k)))
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let t = n.add(
        "alike_time_s",
        "times alike within",
        RESPONSE_ALIKE_FRACTION * e.duration_s,
        Unit::S,
    );
    let pp = n.add(
        "alike_pct",
        "overshoot and final error alike within (percentage points)",
        100.0 * RESPONSE_ALIKE_FRACTION,
        Unit::Pct,
    );
    let score = |d: &[f64; 4]| {
        let (t, pp) = (
            RESPONSE_ALIKE_FRACTION * e.duration_s,
            100.0 * RESPONSE_ALIKE_FRACTION,
        );
        (d[0] / t).max(d[1] / t).max(d[2] / pp).max(d[3] / pp)
    };
    let mut worst: Option<(usize, [f64; 4])> = None;
    for (k, s) in STEPS.iter().enumerate() {
        if let [Some(a), Some(b)] = &e.metrics[k] {
            let d = differences(a, b, e.duration_s);
            let s = s.name();
            n.add(
                format!("{s}_rise_time_difference_s"),
                format!("|Δ rise time| in {s}"),
                d[0],
                Unit::S,
            );
            n.add(
                format!("{s}_settling_time_difference_s"),
                format!("|Δ settling time| in {s}"),
                d[1],
                Unit::S,
            );
            n.add(
                format!("{s}_overshoot_difference_pct"),
                format!("|Δ overshoot| in {s} (percentage points)"),
                d[2],
                Unit::Pct,
            );
            n.add(
                format!("{s}_final_error_difference_pct"),
                format!("|Δ final error| in {s} (percentage points)"),
                d[3],
                Unit::Pct,
            );
            if worst.is_none_or(|(_, w)| score(&d) > score(&w)) {
                worst = Some((k, d));
            }
        }
    }
    n.add(
        "max_settling_time_difference_s",
        "largest |Δ settling time| over the steps",
        worst.map_or(0.0, |(_, d)| d[1]),
        Unit::S,
    );
    let mut premise = Vec::new();
    for &(name, p, c, unit) in &e.differing {
        let p = n.add(
            format!("plus_{}", name.to_lowercase()),
            format!("plus: {name}"),
            p,
            unit,
        );
        let c = n.add(
            format!("cross_{}", name.to_lowercase()),
            format!("cross: {name}"),
            c,
            unit,
        );
        premise.push(format!("{name} {p} against {c}"));
    }
    let same: Vec<&str> = STEPS
        .iter()
        .enumerate()
        .filter(|(k, _)| alike(e, *k))
        .map(|(_, s)| s.name())
        .collect();
    let differ: Vec<&str> = STEPS
        .iter()
        .enumerate()
        .filter(|(k, _)| !alike(e, *k))
        .map(|(_, s)| s.name())
        .collect();
    let mut m = format!(
        "The premise \"no difference in the dynamic models\" does not hold for the paper's own parameters: the frames differ in {} (plus against cross). ",
        premise.join(", ")
    );
    if let Some((k, d)) = worst {
        m += &format!(
            "The largest difference of the responses is in {}: rise time {}, settling time {}, overshoot {} and final error {} apart (alike within {t} and {pp}). ",
            STEPS[k].name(),
            super::fmt_value(d[0], Unit::S),
            super::fmt_value(d[1], Unit::S),
            super::fmt_value(d[2], Unit::Pct),
            super::fmt_value(d[3], Unit::Pct)
        );
    }
    m += &format!(
        "Alike in {}; different in {}.",
        words(&same),
        words(&differ)
    );
    Outcome {
        verdict: decide(e),
        numbers: n.into_vec(),
        mechanism: m,
        diverged: Vec::new(),
    }
}

impl Claim for SamePid {
    fn id(&self) -> &'static str {
        "C6"
    }
    fn title(&self) -> &'static str {
        "the same PID serves both frames; only the mixer differs"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "The same gains serve both frames because the frames differ only in the mixer. The audit reads \"serve\" as: the two frames respond alike to the same step (rise time, overshoot, settling time and final error within the plot resolution), in every attitude manoeuvre; and checks the premise against the parameters the paper gives each frame."
    }
    fn test(&self) -> String {
        format!(
            "roll45, pitch45, yaw45, diag45: the plus and cross frames' commanded-axis rise and settling times within {:.0} % of the run's duration, overshoot and final error within {:.0} percentage point(s).",
            100.0 * RESPONSE_ALIKE_FRACTION,
            100.0 * RESPONSE_ALIKE_FRACTION
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        STEPS.iter().flat_map(|&s| RunRequest::both(s)).collect()
    }
    fn headline(&self) -> &'static str {
        "max_settling_time_difference_s"
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let mut metrics = Vec::new();
        for s in STEPS {
            let [p, c] = runs.pair(s)?;
            metrics.push([p.response, c.response]);
        }
        let mut differing = Vec::new();
        for (k, name) in ["I_x", "I_y", "I_z"].into_iter().enumerate() {
            if facts.inertia_plus[k] != facts.inertia_cross[k] {
                differing.push((
                    name,
                    facts.inertia_plus[k],
                    facts.inertia_cross[k],
                    Unit::KgM2,
                ));
            }
        }
        for (k, name) in ["K_dx", "K_dy", "K_dz"].into_iter().enumerate() {
            if facts.drag_plus[k] != facts.drag_cross[k] {
                differing.push((name, facts.drag_plus[k], facts.drag_cross[k], Unit::KgPerM));
            }
        }
        Ok(outcome(&Evidence {
            duration_s: facts.duration_s,
            metrics,
            differing,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rise: f64, overshoot: f64) -> Option<StepMetrics> {
        Some(StepMetrics {
            rise_time_s: Some(rise),
            overshoot_pct: overshoot,
            settling_time_s: 2.0 * rise,
            settled: true,
            final_error_pct: 0.1,
        })
    }

    fn evidence(pairs: Vec<[Option<StepMetrics>; 2]>) -> Evidence {
        Evidence {
            duration_s: 10.0,
            metrics: pairs,
            differing: vec![],
        }
    }

    #[test]
    fn holds_when_every_step_response_is_alike() {
        assert_eq!(
            decide(&evidence(vec![[m(1.0, 5.0), m(1.02, 5.5)]; 4])),
            Verdict::Holds
        );
        let mut mixed = vec![[m(1.0, 5.0), m(1.02, 5.5)]; 4];
        mixed[2] = [m(1.0, 5.0), m(2.0, 5.0)];
        assert_eq!(decide(&evidence(mixed)), Verdict::HoldsInPart);
        assert_eq!(
            decide(&evidence(vec![[m(1.0, 5.0), m(1.0, 9.0)]; 4])),
            Verdict::DoesNotHold
        );
        assert_eq!(
            decide(&evidence(vec![[m(1.0, 5.0), None]; 4])),
            Verdict::DoesNotHold
        );
    }
}

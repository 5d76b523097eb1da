//! C6: the same PID serves both frames, since only the mixer differs.

use super::{
    Claim, ClaimFigure, Decided, NotEvaluable, Numbers, Outcome, Threshold, Unit, Verdict, words,
};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::RESPONSE_ALIKE_FRACTION;
use crate::error::Result;
use crate::paper::Quote;
use crate::response::{Event, StepMetrics};
use crate::scenario::ScenarioKind;

/// C6.
pub struct SamePid;

const QUOTES: &[Quote] = &[
    crate::paper::quotes::claims::SAME_PID,
    crate::paper::quotes::claims::SAME_PID_END,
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

/// The differences of two responses that both measured, as (rise, settling,
/// overshoot, final error): seconds and percentage points; `None` for a time that
/// either response did not reach within the run.
fn differences(a: &StepMetrics, b: &StepMetrics) -> [Option<f64>; 4] {
    let both = |x: Event, y: Event| Some((x.measured()? - y.measured()?).abs());
    [
        both(a.rise(), b.rise()),
        both(a.settling(), b.settling()),
        Some((a.overshoot_pct - b.overshoot_pct).abs()),
        Some((a.final_error_pct - b.final_error_pct).abs()),
    ]
}

/// Whether the two frames respond alike in step `k`: every metric within its
/// tolerance, a censored time compared by its bound ([`Event::alike`]: two censored
/// times are never alike).
fn alike(e: &Evidence, k: usize) -> Decided {
    match &e.metrics[k] {
        [Some(a), Some(b)] => {
            let t = RESPONSE_ALIKE_FRACTION * e.duration_s;
            let pp = 100.0 * RESPONSE_ALIKE_FRACTION;
            Decided::all([
                Decided::censored(a.rise().alike(b.rise(), t)),
                Decided::censored(a.settling().alike(b.settling(), t)),
                Decided::from((a.overshoot_pct - b.overshoot_pct).abs() <= pp),
                Decided::from((a.final_error_pct - b.final_error_pct).abs() <= pp),
            ])
        }
        _ => Decided::Open(NotEvaluable::Diverged),
    }
}

fn decide(e: &Evidence) -> Verdict {
    let n = e.metrics.len();
    Verdict::of_decided(
        Decided::all((0..n).map(|k| alike(e, k))),
        Decided::any((0..n).map(|k| alike(e, k))),
    )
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
    let score = |d: &[Option<f64>; 4]| {
        let (t, pp) = (
            RESPONSE_ALIKE_FRACTION * e.duration_s,
            100.0 * RESPONSE_ALIKE_FRACTION,
        );
        let r = |x: Option<f64>, s: f64| x.map_or(0.0, |x| x / s);
        r(d[0], t).max(r(d[1], t)).max(r(d[2], pp)).max(r(d[3], pp))
    };
    let mut worst: Option<(usize, [Option<f64>; 4])> = None;
    let mut censored = Vec::new();
    let mut bound = 0.0f64;
    for (k, s) in STEPS.iter().enumerate() {
        if let [Some(a), Some(b)] = &e.metrics[k] {
            let d = differences(a, b);
            let s = s.name();
            let parts = [
                ("rise_time", "rise time", Unit::S, ""),
                ("settling_time", "settling time", Unit::S, ""),
                ("overshoot", "overshoot", Unit::Pct, " (percentage points)"),
                (
                    "final_error",
                    "final error",
                    Unit::Pct,
                    " (percentage points)",
                ),
            ];
            for (x, (key, label, unit, pp)) in d.iter().zip(parts) {
                if let Some(x) = x {
                    let suffix = if unit == Unit::S { "s" } else { "pct" };
                    n.add(
                        format!("{s}_{key}_difference_{suffix}"),
                        format!("|Δ {label}| in {s}{pp}"),
                        *x,
                        unit,
                    );
                }
            }
            for (m, frame) in [(a, "plus"), (b, "cross")] {
                if let Event::Censored { beyond } = m.settling() {
                    bound = bound.max(beyond);
                    censored.push(format!("{frame} {s}"));
                    n.add(
                        format!("{frame}_{s}_settling_beyond_s"),
                        format!("{frame}: settling time in {s} censored, beyond"),
                        beyond,
                        Unit::S,
                    );
                }
            }
            if worst.is_none_or(|(_, w)| score(&d) > score(&w)) {
                worst = Some((k, d));
            }
        }
    }
    if let Some(d) = worst.and_then(|(_, d)| d[1]) {
        n.add(
            "max_settling_time_difference_s",
            "largest |Δ settling time| over the steps (both settled)",
            d,
            Unit::S,
        );
    }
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
    let pick = |want: fn(Decided) -> bool| -> Vec<&str> {
        STEPS
            .iter()
            .enumerate()
            .filter(|(k, _)| want(alike(e, *k)))
            .map(|(_, s)| s.name())
            .collect()
    };
    let same = pick(|d| d == Decided::Yes);
    let differ = pick(|d| d == Decided::No);
    let open = pick(|d| matches!(d, Decided::Open(_)));
    let mut m = format!(
        "The premise \"no difference in the dynamic models\" does not hold for the paper's own parameters: the frames differ in {} (plus against cross). ",
        premise.join(", ")
    );
    let shown = |x: Option<f64>, unit: Unit| {
        x.map_or("not comparable (censored)".to_string(), |x| {
            format!("{} apart", super::fmt_value(x, unit))
        })
    };
    if let Some((k, d)) = worst {
        m += &format!(
            "The largest difference of the responses is in {}: rise time {}, settling time {}, overshoot {} and final error {} (alike within {t} and {pp}). ",
            STEPS[k].name(),
            shown(d[0], Unit::S),
            shown(d[1], Unit::S),
            shown(d[2], Unit::Pct),
            shown(d[3], Unit::Pct)
        );
    }
    if !censored.is_empty() {
        let c: Vec<&str> = censored.iter().map(String::as_str).collect();
        m += &format!(
            "The responses of {} do not settle within the run (their settling times lie beyond {}): two censored settling times are not alike, and a censored one is compared with a measured one only where its bound already decides. ",
            words(&c),
            super::fmt_value(bound, Unit::S)
        );
    }
    m += &format!(
        "Alike in {}; different in {}; undecided in {}.",
        words(&same),
        words(&differ),
        words(&open)
    );
    let summary = format!(
        "The frames' models differ in {} (plus against cross); their step responses are alike in {}, different in {} and undecided in {}.",
        premise.join(", "),
        words(&same),
        words(&differ),
        words(&open)
    );
    Outcome::new(decide(e), n, m, summary)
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
    fn threshold(&self, _o: &Outcome, facts: &Facts) -> Option<Threshold> {
        // Settling times are alike within a fraction of the runs' duration.
        Some(Threshold::at(RESPONSE_ALIKE_FRACTION * facts.duration_s))
    }
    fn headline(&self) -> &'static str {
        "max_settling_time_difference_s"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::Attitude(ScenarioKind::Pitch45)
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
            rise_from_s: Some(0.0),
            end_s: 10.0,
        })
    }

    /// A response still outside the band at the end of a 10-s run.
    fn unsettled(rise: f64) -> Option<StepMetrics> {
        Some(StepMetrics {
            settling_time_s: 10.0,
            settled: false,
            ..m(rise, 0.0).expect("some")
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
            Verdict::NotEvaluable(NotEvaluable::Diverged)
        );
    }

    /// Two responses that never settle are not alike by their equal "settling times":
    /// the verdict is open; a measured settling far before the other's bound decides.
    #[test]
    fn censored_settling_times_are_never_alike() {
        let e = evidence(vec![[unsettled(5.7), unsettled(5.8)]; 4]);
        assert_eq!(decide(&e), Verdict::NotEvaluable(NotEvaluable::Censored));
        let o = outcome(&e);
        assert!(o.number("max_settling_time_difference_s").is_none());
        assert!(o.number("plus_roll45_settling_beyond_s").is_some());
        // Settled at 2 s against not settled by 10 s: they differ, whatever comes after.
        let e = evidence(vec![[m(1.0, 0.0), unsettled(1.0)]; 4]);
        assert_eq!(decide(&e), Verdict::DoesNotHold);
        // One step decided alike, the others open: at least in part, maybe wholly.
        let mut open = vec![[unsettled(5.7), unsettled(5.8)]; 4];
        open[0] = [m(1.0, 5.0), m(1.0, 5.0)];
        assert_eq!(
            decide(&evidence(open.clone())),
            Verdict::NotEvaluable(NotEvaluable::Censored)
        );
        // One alike, one different: in part, whatever the open ones.
        open[1] = [m(1.0, 5.0), m(1.0, 9.0)];
        assert_eq!(decide(&evidence(open)), Verdict::HoldsInPart);
    }
}

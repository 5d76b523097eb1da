//! The report's figures: for every claim the picture of its deciding number, plus and
//! cross in the same panel with one colour each (the plot library's roles), the
//! set-point drawn, the transient beside the whole run.

use crate::error::Result;
use crate::frame::Frame;
use crate::plot::{
    Axis, Bar, BarSeries, Bars, Chart, Dash, Figure, Lines, Mark, Panel, Role, Series, StepMarks,
    TimeView, render_svg,
};
use crate::response::SETTLING_BAND;
use crate::scenario::ScenarioKind;

use super::budget::{BudgetReport, Budgeted};
use super::claims::{BarChart, ClaimFigure};
use super::report::{AuditReport, ClaimReport, ReportFigure};
use super::runs::{Counterfactual, RunMetrics, RunRequest, RunStore, TRANSIENT_S, Trace};
use super::setup::NamedConfig;
use crate::budget::Part;

fn role(frame: Frame) -> Role {
    match frame {
        Frame::Plus => Role::Plus,
        Frame::Cross => Role::Cross,
        _ => Role::Other(0),
    }
}

pub(super) fn config_role(n: NamedConfig) -> Role {
    match n {
        NamedConfig::PaperFaithful => Role::Other(0),
        NamedConfig::Physical => Role::Other(1),
        NamedConfig::AsPrinted => Role::Other(2),
    }
}

const SPLIT: TimeView = TimeView::Split { first: TRANSIENT_S };

fn time() -> Axis {
    Axis::linear("time t", "s")
}

fn points(tr: &Trace, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    (0..tr.t.len()).map(|i| (tr.t[i], f(i))).collect()
}

fn fig(
    id: &str,
    claim: Option<&'static str>,
    title: String,
    subtitle: String,
    caption: String,
    chart: Chart,
) -> Result<ReportFigure> {
    let figure = Figure {
        file_name: format!("{id}.svg"),
        title,
        subtitle,
        caption,
        chart,
    };
    Ok(ReportFigure {
        id: id.to_string(),
        claim,
        svg: render_svg(&figure)?,
        figure,
    })
}

/// The commanded-axis and cross-axis angles of both frames in one manoeuvre.
fn attitude(
    store: &RunStore,
    n: NamedConfig,
    s: ScenarioKind,
    claim: Option<&'static str>,
) -> Result<ReportFigure> {
    let runs = store.of(&n.setup());
    let [p, c] = runs.pair(s)?;
    let step = p.step_deg;
    let t_end = p.trace.t.last().copied().unwrap_or(0.0);
    let mut cmd = Vec::new();
    let mut marks = Vec::new();
    let mut cross = Vec::new();
    for r in [p, c] {
        let pts = points(&r.trace, |i| r.trace.commanded_deg[i]);
        if let Some(m) = StepMarks::measure(
            r.frame.name(),
            role(r.frame),
            &pts,
            0.0,
            0.0,
            step,
            SETTLING_BAND,
        ) {
            marks.push(Mark::Step(m));
        }
        cmd.push(Series::new(
            format!("{} frame", r.frame.name()),
            role(r.frame),
            Dash::Solid,
            pts,
        ));
        cross.push(Series::new(
            format!("{} frame", r.frame.name()),
            role(r.frame),
            Dash::Solid,
            points(&r.trace, |i| r.trace.cross_axis_deg[i]),
        ));
    }
    cmd.push(Series::new(
        "set-point",
        Role::SetPoint,
        Dash::Dashed,
        vec![(0.0, step), (t_end, step)],
    ));
    let mut top = Panel::new(Axis::linear("commanded-axis angle", "deg"), cmd);
    top.marks = marks;
    let id = format!("{}-{}", s.name(), n.name());
    fig(
        &id,
        claim,
        format!(
            "{}: both frames' response, {} configuration",
            s.name(),
            n.name()
        ),
        n.setup().label(),
        format!(
            "The {} step under the {} configuration: top, the angle turned about the commanded axis against the set-point, with each frame's rise interval, overshoot and ±2 % band; bottom, the cross-axis angle (the rotation about the other axes). The first {} s beside the whole run.",
            s.name(),
            n.name(),
            TRANSIENT_S
        ),
        Chart::Lines(Lines {
            x: time(),
            view: SPLIT,
            panels: vec![
                top,
                Panel::new(Axis::linear("cross-axis angle", "deg"), cross),
            ],
        }),
    )
}

/// Yaw angle in roll45 and pitch45, both frames (C1).
fn yaw(store: &RunStore, n: NamedConfig, claim: &'static str) -> Result<ReportFigure> {
    let runs = store.of(&n.setup());
    let mut panels = Vec::new();
    for s in [ScenarioKind::Roll45, ScenarioKind::Pitch45] {
        let series = runs
            .pair(s)?
            .iter()
            .map(|r| {
                Series::new(
                    format!("{} frame", r.frame.name()),
                    role(r.frame),
                    Dash::Solid,
                    points(&r.trace, |i| r.trace.euler_deg[i][2]),
                )
            })
            .collect();
        panels.push(Panel::new(
            Axis::linear(format!("yaw ψ in {}", s.name()), "deg"),
            series,
        ));
    }
    fig(
        &format!("{}-yaw-{}", claim.to_lowercase(), n.name()),
        Some(claim),
        format!(
            "Yaw during the roll and pitch steps, {} configuration",
            n.name()
        ),
        n.setup().label(),
        "The yaw angle ψ of both frames while they roll (top) and pitch (bottom) by 45°.".into(),
        Chart::Lines(Lines {
            x: time(),
            view: SPLIT,
            panels,
        }),
    )
}

/// The plus frame's cross-axis angle in roll45 with and without Ω_r, against the
/// cross frame's, and |Ω_r − trim| on a log axis (C2).
fn instability(store: &RunStore, n: NamedConfig, claim: &'static str) -> Result<ReportFigure> {
    let runs = store.of(&n.setup());
    let [p, c] = runs.pair(ScenarioKind::Roll45)?;
    let d = runs.get(RunRequest {
        frame: Frame::Plus,
        scenario: ScenarioKind::Roll45,
        counterfactual: Counterfactual::NoRotorInertia,
    })?;
    let cross_axis = |r: &RunMetrics, label: &str, dash: Dash| {
        Series::new(
            label,
            role(r.frame),
            dash,
            points(&r.trace, |i| r.trace.cross_axis_deg[i]),
        )
    };
    let change = |r: &RunMetrics| {
        let w0 = r.omega_r_trim;
        Series::new(
            format!("{} frame", r.frame.name()),
            role(r.frame),
            Dash::Solid,
            points(&r.trace, |i| (r.trace.omega_r[i] - w0).abs()),
        )
    };
    fig(
        &format!("{}-roll45-{}", claim.to_lowercase(), n.name()),
        Some(claim),
        format!("roll45: the cross-axis transient and Ω_r, {} configuration", n.name()),
        n.setup().label(),
        "Top, the cross-axis angle of the plus frame (solid), of the plus frame with J_r = 0 so that Ω_r is decoupled (dashed) and of the cross frame; bottom, how far Ω_r moves from its trim value (log axis; the cross frame's stays at round-off).".into(),
        Chart::Lines(Lines {
            x: time(),
            view: SPLIT,
            panels: vec![
                Panel::new(
                    Axis::linear("cross-axis angle", "deg"),
                    vec![
                        cross_axis(p, "plus frame", Dash::Solid),
                        cross_axis(d, "plus frame, J_r = 0", Dash::Dashed),
                        cross_axis(c, "cross frame", Dash::Solid),
                    ],
                ),
                Panel::new(Axis::log("|Ω_r − Ω_r,trim|", "rad/s"), vec![change(p), change(c)]),
            ],
        }),
    )
}

/// A grouped bar chart of one number per category and configuration.
pub(super) fn bars(
    id: &str,
    claim: &'static str,
    title: &str,
    caption: &str,
    y: Axis,
    categories: Vec<String>,
    series: Vec<(String, Role, Vec<f64>)>,
) -> Result<ReportFigure> {
    fig(
        id,
        Some(claim),
        title.into(),
        String::new(),
        caption.into(),
        Chart::Bars(Bars {
            categories,
            y,
            series: series
                .into_iter()
                .map(|(label, role, v)| BarSeries {
                    label,
                    role,
                    bars: v
                        .into_iter()
                        .map(|value| Bar {
                            value,
                            interval: None,
                        })
                        .collect(),
                })
                .collect(),
            intervals: String::new(),
            values: true,
        }),
    )
}

/// Power over time in forward flight: plus, plus with the cross frame's drag, cross (C5).
fn drag_power(store: &RunStore, n: NamedConfig, claim: &'static str) -> Result<ReportFigure> {
    let runs = store.of(&n.setup());
    let [p, c] = runs.pair(ScenarioKind::Forward)?;
    let eq = runs.get(RunRequest {
        frame: Frame::Plus,
        scenario: ScenarioKind::Forward,
        counterfactual: Counterfactual::EqualDrag,
    })?;
    let power = |r: &RunMetrics, label: &str, dash: Dash| {
        Series::new(
            label,
            role(r.frame),
            dash,
            points(&r.trace, |i| r.trace.power[i]),
        )
    };
    fig(
        &format!("{}-forward-power-{}", claim.to_lowercase(), n.name()),
        Some(claim),
        format!("Level flight along x: shaft power, {} configuration", n.name()),
        n.setup().label(),
        "The shaft power of level flight for the plus frame with its own drag constants (solid) and with the cross frame's (dashed), and of the cross frame.".into(),
        Chart::Lines(Lines {
            x: time(),
            view: TimeView::Full,
            panels: vec![Panel::new(
                Axis::linear("shaft power P", "W"),
                vec![power(p, "plus frame", Dash::Solid), power(eq, "plus frame, cross drag", Dash::Dashed), power(c, "cross frame", Dash::Solid)],
            )],
        }),
    )
}

/// Ω_r and the cross-axis angle in the yaw step (C10).
fn yaw_step(store: &RunStore, n: NamedConfig, claim: &'static str) -> Result<ReportFigure> {
    let runs = store.of(&n.setup());
    let pair = runs.pair(ScenarioKind::Yaw45)?;
    let wr = pair
        .iter()
        .map(|r| {
            Series::new(
                format!("{} frame", r.frame.name()),
                role(r.frame),
                Dash::Solid,
                points(&r.trace, |i| r.trace.omega_r[i]),
            )
        })
        .collect();
    let cross = pair
        .iter()
        .map(|r| {
            Series::new(
                format!("{} frame", r.frame.name()),
                role(r.frame),
                Dash::Solid,
                points(&r.trace, |i| r.trace.cross_axis_deg[i]),
            )
        })
        .collect();
    fig(
        &format!("{}-yaw45-{}", claim.to_lowercase(), n.name()),
        Some(claim),
        format!("yaw45: a large Ω_r and no cross-axis transient, {} configuration", n.name()),
        n.setup().label(),
        "In the yaw step Ω_r (top) is the yaw actuator of both frames and moves far from zero, while the cross-axis angle (bottom) stays small.".into(),
        Chart::Lines(Lines {
            x: time(),
            view: SPLIT,
            panels: vec![
                Panel::new(Axis::linear("residual rotor speed Ω_r", "rad/s"), wr),
                Panel::new(Axis::linear("cross-axis angle", "deg"), cross),
            ],
        }),
    )
}

/// The Monte Carlo figures: the fraction of draws in which each claim holds, with its
/// Wilson interval, per configuration; and the distribution of each claim's deciding
/// number, one series per configuration.
fn uncertainty_figures(u: &super::uncertainty::UncertaintyReport) -> Result<Vec<ReportFigure>> {
    use crate::plot::{HistSeries, Histogram};
    let ids: Vec<&str> = {
        let mut v: Vec<&str> = u.claims.iter().map(|c| c.claim).collect();
        v.dedup();
        v
    };
    let series = NamedConfig::ALL
        .iter()
        .filter(|n| u.configurations.contains(n))
        .map(|n| BarSeries {
            label: n.name().into(),
            role: config_role(*n),
            bars: ids
                .iter()
                .map(|id| {
                    u.claims
                        .iter()
                        .find(|c| c.claim == *id && c.configuration == *n)
                        .and_then(|c| c.convergence.last())
                        .map_or(
                            Bar {
                                value: f64::NAN,
                                interval: None,
                            },
                            |x| Bar {
                                value: 100.0 * x.holds.estimate,
                                interval: Some((100.0 * x.holds.lo, 100.0 * x.holds.hi)),
                            },
                        )
                })
                .collect(),
        })
        .collect();
    let mut out = vec![fig(
        "mc-fractions",
        None,
        format!("Fraction of {} draws in which each claim holds", u.draws),
        String::new(),
        "The share of random draws of the paper's parameters under which each claim holds, per configuration, with the 95 % Wilson interval as a whisker.".into(),
        Chart::Bars(Bars {
            categories: ids.iter().map(|s| s.to_string()).collect(),
            y: Axis::linear("draws in which the claim holds", "%").with_range(0.0, 100.0),
            series,
            intervals: "95 % Wilson interval".into(),
            values: false,
        }),
    )?];
    for id in &ids {
        let hist: Vec<HistSeries> = NamedConfig::ALL
            .iter()
            .filter_map(|n| {
                let c = u
                    .claims
                    .iter()
                    .find(|c| c.claim == *id && c.configuration == *n)?;
                Some(HistSeries {
                    label: n.name().into(),
                    role: config_role(*n),
                    values: c.values.clone(),
                })
            })
            .collect();
        let Some(first) = u.claims.iter().find(|c| c.claim == *id) else {
            continue;
        };
        let deciding = first.deciding;
        out.push(fig(
            &format!("mc-{}", id.to_lowercase()),
            None,
            format!("{id}: the deciding number over the draws"),
            String::new(),
            format!("The distribution of {id}'s deciding number ({deciding}) over the draws, per configuration."),
            Chart::Histogram(Histogram {
                x: Axis::linear(first.deciding_label.clone(), first.unit.axis()),
                bins: 30,
                series: hist,
            }),
        )?);
    }
    Ok(out)
}

/// The attainable moment sets of plus and cross at hover within the motor limits: the
/// largest roll-pitch moment against direction, and the yaw left against tilt demand.
fn authority_figures() -> Result<Vec<ReportFigure>> {
    use crate::authority::{AttainableSet, figures as af};
    let plus = AttainableSet::paper_preset(Frame::Plus, None, None)?;
    let cross = AttainableSet::paper_preset(Frame::Cross, None, None)?;
    let sets = [(&plus, Role::Plus), (&cross, Role::Cross)];
    let subtitle = "the paper's parameters, hover thrust, thrust-to-weight 2";
    let mut out = Vec::new();
    for (id, figure) in [
        (
            "authority-polar",
            af::directions(&sets, "authority-polar.svg", subtitle)?,
        ),
        (
            "authority-yaw",
            af::yaw_against_tilt(&sets, "authority-yaw.svg", subtitle)?,
        ),
    ] {
        out.push(ReportFigure {
            id: id.to_string(),
            claim: None,
            svg: render_svg(&figure)?,
            figure,
        });
    }
    Ok(out)
}

/// A claim's bar chart: its charted values under every named configuration.
fn claim_bars(c: &ClaimReport, spec: &BarChart) -> Result<ReportFigure> {
    let series = c
        .verdicts
        .iter()
        .filter_map(|v| {
            let n = NamedConfig::ALL
                .into_iter()
                .find(|n| n.name() == v.configuration)?;
            Some((n.name().to_string(), config_role(n), v.charted.clone()))
        })
        .collect();
    bars(
        &format!("{}-{}", c.id.to_lowercase(), spec.stem),
        c.id,
        spec.title,
        spec.caption,
        Axis::linear(spec.axis.0, spec.axis.1),
        spec.categories.clone(),
        series,
    )
}

/// A claim's figure under one named configuration (a bar chart spans them all and is
/// drawn once, by [`claim_bars`]).
fn claim_figure(store: &RunStore, c: &ClaimReport, n: NamedConfig) -> Result<Option<ReportFigure>> {
    let id = c.id;
    Ok(Some(match c.figure {
        ClaimFigure::Attitude(s) => attitude(store, n, s, Some(id))?,
        ClaimFigure::YawInTiltSteps => yaw(store, n, id)?,
        ClaimFigure::RotorInertiaTransient => instability(store, n, id)?,
        ClaimFigure::ForwardPower => drag_power(store, n, id)?,
        ClaimFigure::YawStep => yaw_step(store, n, id)?,
        ClaimFigure::Bars(_) => return Ok(None),
    }))
}

/// Every figure of the report: each claim's, under every named configuration where it
/// is a time series, the manoeuvres no claim shows, the Monte Carlo figures and the
/// J_r sweeps.
pub fn figures(store: &RunStore, r: &AuditReport) -> Result<Vec<ReportFigure>> {
    let mut out = Vec::new();
    for c in &r.claims {
        if let ClaimFigure::Bars(spec) = &c.figure {
            out.push(claim_bars(c, spec)?);
        }
        for n in NamedConfig::ALL {
            out.extend(claim_figure(store, c, n)?);
        }
    }
    let shown: Vec<ScenarioKind> = r
        .claims
        .iter()
        .filter_map(|c| match c.figure {
            ClaimFigure::Attitude(s) => Some(s),
            _ => None,
        })
        .collect();
    for s in [
        ScenarioKind::Roll45,
        ScenarioKind::Pitch45,
        ScenarioKind::Yaw45,
        ScenarioKind::Diag45,
    ] {
        if shown.contains(&s) {
            continue;
        }
        for n in NamedConfig::ALL {
            out.push(attitude(store, n, s, None)?);
        }
    }
    out.extend(authority_figures()?);
    if let Some(u) = &r.uncertainty {
        out.extend(uncertainty_figures(u)?);
    }
    for s in &r.sweeps {
        if s.parameter != super::sweeps::Swept::Jr {
            continue;
        }
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|p| (p.value, p.plus_roll45_cross_axis_deg))
            .collect();
        out.push(fig(
            &format!("sweep-jr-{}", s.base.name()),
            None,
            format!("The plus frame's roll45 cross-axis angle against J_r, from {}", s.base.name()),
            String::new(),
            "How the plus frame's cross-axis transient in roll45 scales with the rotor inertia J_r (log axes); Table 1's J_r and a propeller's are among the points.".into(),
            Chart::Lines(Lines {
                x: Axis::log("rotor inertia J_r", "kg·m²"),
                view: TimeView::Full,
                panels: vec![Panel::new(
                    Axis::log("plus roll45 cross-axis angle", "deg"),
                    vec![Series::new("plus frame", Role::Plus, Dash::Solid, pts)],
                )],
            }),
        )?);
    }
    Ok(out)
}

/// The row labels of a budget's chart and table: every part, then the kinematic
/// difference.
fn budget_categories() -> Vec<String> {
    let mut c: Vec<String> = Part::ALL.iter().map(|p| p.label().to_string()).collect();
    c.push("kinematic difference".into());
    c
}

/// A claim's bars: per configuration, each part's angle about the excursion's axis and
/// the kinematic difference.
fn bars_of(r: &BudgetReport, claim: Budgeted) -> Vec<(String, Role, Vec<f64>)> {
    r.budgets
        .iter()
        .filter(|b| b.claim == claim)
        .filter_map(|b| {
            let own = b.own_axis()?;
            let mut v: Vec<f64> = Part::ALL.iter().map(|&p| own.of(p)).collect();
            v.push(b.kinematic_difference_deg);
            Some((
                b.configuration.name().to_string(),
                config_role(b.configuration),
                v,
            ))
        })
        .collect()
}

/// The figure id of a claim's budget.
pub fn budget_figure_id(claim: Budgeted) -> String {
    format!("budget-chart-{}", claim.id().to_lowercase())
}

/// One bar chart per budgeted claim.
pub fn budget_figures(r: &BudgetReport) -> Result<Vec<ReportFigure>> {
    Budgeted::ALL
        .iter()
        .filter(|c| r.budgets.iter().any(|b| b.claim == **c))
        .map(|&c| {
            let t = c.target();
            let series = bars_of(r, c);
            // Parts push both ways: the axis spans both signs (a linear bar axis
            // without a range starts at 0 and would hide the negative bars).
            let (lo, hi) = series
                .iter()
                .flat_map(|(_, _, v)| v.iter().copied().filter(|x| x.is_finite()))
                .fold((0.0f64, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
            let pad = 0.08 * (hi - lo).max(f64::MIN_POSITIVE);
            let axis = Axis::linear(format!("contribution to {}", t.angle.symbol()), "deg")
                .with_range(lo - pad, hi + pad);
            let mut f = bars(
                &budget_figure_id(c),
                c.id(),
                &format!(
                    "{}: the {} frame's {} in {}, by cause",
                    c.id(),
                    t.frame.name(),
                    t.angle.symbol(),
                    t.scenario.name()
                ),
                &format!(
                    "Each part of the moment about body axis {}, integrated twice to the {} excursion's peak, in degrees, per configuration.",
                    t.angle.rate(),
                    t.angle.symbol()
                ),
                axis,
                budget_categories(),
                series,
            )?;
            f.claim = None;
            Ok(f)
        })
        .collect()
}

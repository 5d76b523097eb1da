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

use super::report::AuditReport;
use super::runs::{Counterfactual, RunMetrics, RunRequest, RunStore, TRANSIENT_S, Trace};
use super::setup::NamedConfig;

/// A figure of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFigure {
    /// Anchor id.
    pub id: String,
    /// The claim it belongs to, if any.
    pub claim: Option<&'static str>,
    /// The figure.
    pub figure: Figure,
    /// Its SVG.
    pub svg: String,
}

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
fn yaw(store: &RunStore, n: NamedConfig) -> Result<ReportFigure> {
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
        &format!("c1-yaw-{}", n.name()),
        Some("C1"),
        format!("Yaw during the roll and pitch steps, {} configuration", n.name()),
        n.setup().label(),
        "C1's deciding number: the yaw angle ψ of both frames while they roll (top) and pitch (bottom) by 45°.".into(),
        Chart::Lines(Lines {
            x: time(),
            view: SPLIT,
            panels,
        }),
    )
}

/// The plus frame's cross-axis angle in roll45 with and without Ω_r, against the
/// cross frame's, and |Ω_r − trim| on a log axis (C2).
fn instability(store: &RunStore, n: NamedConfig) -> Result<ReportFigure> {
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
        &format!("c2-roll45-{}", n.name()),
        Some("C2"),
        format!("roll45: the cross-axis transient and Ω_r, {} configuration", n.name()),
        n.setup().label(),
        "C2's deciding numbers: top, the cross-axis angle of the plus frame (solid), of the plus frame with J_r = 0 so that Ω_r is decoupled (dashed) and of the cross frame; bottom, how far Ω_r moves from its trim value (log axis; the cross frame's stays at round-off).".into(),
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

/// `key` of claim `id` under every named configuration, for bar charts.
fn per_config(r: &AuditReport, id: &str, keys: &[String]) -> Vec<(String, Role, Vec<f64>)> {
    NamedConfig::ALL
        .iter()
        .map(|n| {
            let v = r.claim(id).and_then(|c| c.under(*n));
            let values = keys
                .iter()
                .map(|k| {
                    v.and_then(|v| v.numbers.iter().find(|x| &x.key == k))
                        .map_or(f64::NAN, |x| x.value)
                })
                .collect();
            (n.name().to_string(), config_role(*n), values)
        })
        .collect()
}

/// Power over time in forward flight: plus, plus with the cross frame's drag, cross (C5).
fn drag_power(store: &RunStore, n: NamedConfig) -> Result<ReportFigure> {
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
        &format!("c5-forward-power-{}", n.name()),
        Some("C5"),
        format!("Level flight along x: shaft power, {} configuration", n.name()),
        n.setup().label(),
        "C5's deciding numbers: the shaft power of level flight for the plus frame with its own drag constants (solid) and with the cross frame's (dashed), and of the cross frame.".into(),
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
fn yaw_step(store: &RunStore, n: NamedConfig) -> Result<ReportFigure> {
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
        &format!("c10-yaw45-{}", n.name()),
        Some("C10"),
        format!("yaw45: a large Ω_r and no cross-axis transient, {} configuration", n.name()),
        n.setup().label(),
        "C10's deciding numbers: in the yaw step Ω_r (top) is the yaw actuator of both frames and moves far from zero, while the cross-axis angle (bottom) stays small.".into(),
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

/// Every figure of the report.
pub fn figures(store: &RunStore, r: &AuditReport) -> Result<Vec<ReportFigure>> {
    let mut out = Vec::new();
    for n in NamedConfig::ALL {
        for (s, claim) in [
            (ScenarioKind::Roll45, Some("C8")),
            (ScenarioKind::Pitch45, Some("C6")),
            (ScenarioKind::Yaw45, None),
            (ScenarioKind::Diag45, Some("C7")),
        ] {
            out.push(attitude(store, n, s, claim)?);
        }
        out.push(yaw(store, n)?);
        out.push(instability(store, n)?);
        out.push(drag_power(store, n)?);
        out.push(yaw_step(store, n)?);
    }
    let scenarios: Vec<String> = ScenarioKind::ALL
        .iter()
        .map(|s| s.name().to_string())
        .collect();
    out.push(bars(
        "c3-energy",
        "C3",
        "Energy difference of the frames per manoeuvre, equal drag constants",
        "C3's deciding numbers: |E_plus − E_cross| / E per scenario with the plus frame given the cross frame's drag constants, per configuration.",
        Axis::linear("|E_plus − E_cross| / E", "%"),
        scenarios.clone(),
        per_config(r, "C3", &ScenarioKind::ALL.iter().map(|s| format!("{}_energy_difference_equal_drag_pct", s.name())).collect::<Vec<_>>()),
    )?);
    out.push(bars(
        "c4-hover-power",
        "C4",
        "Hover power of both frames against the paper's 180 W",
        "C4's deciding numbers: the mean shaft power of the simulated hover, plus and cross, per configuration, and the paper's value.",
        Axis::linear("shaft power", "W"),
        vec!["plus".into(), "cross".into(), "paper (Fig. 17)".into()],
        per_config(r, "C4", &["plus_hover_mean_power_w".into(), "cross_hover_mean_power_w".into(), "paper_hover_power_w".into()]),
    )?);
    let manoeuvres = ["roll45", "pitch45", "diag45", "yaw45"];
    out.push(bars(
        "c7-margins",
        "C7",
        "Plus minus cross: largest cross-axis angle per manoeuvre",
        "C7's deciding numbers: above zero the cross frame is the calmer, below zero the plus frame; the ranking reverses with the command axis.",
        Axis::linear("plus − cross cross-axis angle", "deg"),
        manoeuvres.iter().map(|s| s.to_string()).collect(),
        per_config(r, "C7", &manoeuvres.iter().map(|s| format!("{s}_cross_axis_margin_deg")).collect::<Vec<_>>()),
    )?);
    out.push(bars(
        "c9-damping",
        "C9",
        "Slowest translational pole of each frame",
        "C9's deciding numbers: the slowest eigenvalue of (1/m) ∂F_drag/∂v at the level-flight trim; further below zero is more damped.",
        Axis::linear("slowest translational pole", "1/s"),
        vec!["plus".into(), "cross".into()],
        per_config(r, "C9", &["plus_slowest_translational_pole".into(), "cross_slowest_translational_pole".into()]),
    )?);
    out.push(bars(
        "c11-reasons",
        "C11",
        "The paper's reason against the usual one",
        "C11's deciding numbers: the plus frame's extra level-flight energy from its larger drag, against the cross frame's extra roll and pitch authority with the same motors.",
        Axis::linear("advantage of the cross frame", "%"),
        vec!["drag energy penalty of plus".into(), "roll authority of cross".into()],
        per_config(r, "C11", &["plus_drag_energy_penalty_pct".into(), "cross_roll_authority_advantage_pct".into()]),
    )?);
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
            Some("C2"),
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

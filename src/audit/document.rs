//! The audit report as a [`Document`]: the summary in words, the named
//! configurations, one section per claim (the paper's words, the reading, the verdict
//! per configuration with its mechanism, the numbers and the flips folded away), the
//! step-response metrics, how well each configuration reproduces the paper's
//! descriptions, the sensitivity (factorial and sweeps), hover power, linearisation,
//! misprints, units and the figures. Every number in the prose is a field of
//! `audit.json`.

use crate::document::{
    Block, Document, Figure as DocFigure, Section, Span, Table, Target, Text, Tone,
};
use crate::error::Result;
use crate::paper::Quote;

use super::claims::{Unit, Verdict, fmt_value};
use super::report::*;
use super::setup::NamedConfig;

fn tone(v: Verdict) -> Tone {
    match v {
        Verdict::Holds => Tone::Good,
        Verdict::HoldsInPart => Tone::Mixed,
        Verdict::DoesNotHold => Tone::Bad,
        Verdict::NotEvaluable(_) => Tone::Neutral,
    }
}

fn badge(v: Verdict) -> Span {
    Span::Badge {
        tone: tone(v),
        text: v.text().into(),
    }
}

fn para(s: impl Into<String>) -> Block {
    Block::Paragraph(Text::plain(s))
}

fn cite(q: &Quote) -> String {
    format!("{}, line {}", q.section, q.line)
}

fn quote(q: &Quote) -> Block {
    Block::Quote {
        text: q.display(),
        cite: cite(q),
    }
}

fn section(id: impl Into<String>, title: impl Into<String>, blocks: Vec<Block>) -> Block {
    Block::Section(Section {
        id: id.into(),
        title: title.into(),
        blocks,
    })
}

fn table(
    id: Option<&str>,
    caption: Option<String>,
    header: &[&str],
    rows: Vec<Vec<Text>>,
) -> Block {
    Block::Table(Table {
        id: id.map(str::to_string),
        caption,
        header: header.iter().map(|s| s.to_string()).collect(),
        rows,
    })
}

fn link(text: impl Into<String>, anchor: impl Into<String>) -> Span {
    Span::Link {
        text: text.into(),
        target: Target::Anchor(anchor.into()),
    }
}

fn opt(v: Option<f64>, unit: Unit) -> String {
    v.map_or("–".into(), |x| fmt_value(x, unit))
}

/// The admissibility of runs in words, with its numbers.
fn admissibility_words(a: &Admissibility) -> String {
    if a.admissible {
        return format!(
            "admissible: {} runs, peak rotor speed {} × hover (motor limit {} ×), no rotor reversing, no divergence",
            a.runs,
            fmt_value(a.peak_rotor_speed_over_hover, Unit::One),
            fmt_value(a.bound_over_hover, Unit::One)
        );
    }
    let mut parts = Vec::new();
    if a.reversed_runs > 0 {
        parts.push(format!(
            "a rotor spins backwards in {} of {} runs, for up to {}",
            a.reversed_runs,
            a.runs,
            fmt_value(a.max_reversed_time_s, Unit::S)
        ));
    }
    if a.overspeed_runs > 0 {
        parts.push(format!(
            "{} runs exceed the motor limit's speed, with a peak of {} × hover (limit {} ×)",
            a.overspeed_runs,
            fmt_value(a.peak_rotor_speed_over_hover, Unit::One),
            fmt_value(a.bound_over_hover, Unit::One)
        ));
    }
    if a.diverged_runs > 0 {
        parts.push(format!("{} runs diverge", a.diverged_runs));
    }
    if a.reasons
        .iter()
        .any(|r| matches!(r, Inadmissible::DimensionallyWrongTerm))
    {
        parts.push("Eq 9's dimensionally wrong yaw term is on".into());
    }
    format!("inadmissible: {}", parts.join("; "))
}

/// A verdict with its admissibility mark, as a table cell's text.
fn verdict_words(v: &VerdictReport) -> String {
    if v.admissibility.admissible {
        v.verdict.text().into()
    } else {
        format!("{}{}", v.verdict.text(), inadmissible_mark(v))
    }
}

/// What a summary cell adds to an inadmissible verdict: the reasons and the verdicts
/// of the admissible single changes.
fn inadmissible_mark(v: &VerdictReport) -> String {
    let alternatives = if v.admissible_alternatives.is_empty() {
        "none admissible".to_string()
    } else {
        v.admissible_alternatives
            .iter()
            .map(|f| format!("{}: {}", f.value, f.verdict.text()))
            .collect::<Vec<_>>()
            .join("; ")
    };
    format!(
        " (inadmissible: {}; single changes: {alternatives})",
        v.admissibility.short()
    )
}

/// The verdicts of the admissible single changes, in words.
fn alternatives_words(v: &VerdictReport) -> String {
    if v.admissibility.admissible {
        return String::new();
    }
    if v.admissible_alternatives.is_empty() {
        return "No single change of a choice makes the claim's runs admissible.".into();
    }
    format!(
        "Admissible single changes: {}.",
        v.admissible_alternatives
            .iter()
            .map(|f| format!("{} → {}", f.value, f.verdict.text()))
            .collect::<Vec<_>>()
            .join("; ")
    )
}

/// The number `key` of claim `id` under `named`, printed; an internal error if absent.
fn number(r: &AuditReport, id: &str, named: NamedConfig, key: &str) -> Result<String> {
    r.claim(id)
        .and_then(|c| c.under(named))
        .and_then(|v| v.numbers.iter().find(|n| n.key == key))
        .map(|n| n.show())
        .ok_or_else(|| super::internal(format!("{id} has no number {key} under {}", named.name())))
}

/// The value of number `key` of claim `id` under `named`; an internal error if absent.
fn value(r: &AuditReport, id: &str, named: NamedConfig, key: &str) -> Result<f64> {
    r.claim(id)
        .and_then(|c| c.under(named))
        .and_then(|v| v.numbers.iter().find(|n| n.key == key))
        .map(|n| n.value)
        .ok_or_else(|| super::internal(format!("{id} has no number {key} under {}", named.name())))
}

/// The opening: what holds and what does not, and why, in five sentences.
fn summary_words(r: &AuditReport) -> Result<Vec<Block>> {
    let pf = NamedConfig::PaperFaithful;
    let ph = NamedConfig::Physical;
    let count = |n: NamedConfig, v: Verdict| {
        r.claims
            .iter()
            .filter(|c| c.under(n).is_some_and(|x| x.verdict == v))
            .count()
    };
    let tally = |n: NamedConfig| {
        let (h, p, d) = (
            count(n, Verdict::Holds),
            count(n, Verdict::HoldsInPart),
            count(n, Verdict::DoesNotHold),
        );
        let open = r
            .claims
            .iter()
            .filter(|c| c.under(n).is_some_and(|x| !x.verdict.is_decided()))
            .count();
        let s = |k: usize| if k == 1 { "s" } else { "" };
        format!(
            "{h} hold{}, {p} hold{} in part, {d} do{} not and {open} {} not evaluable",
            s(h),
            s(p),
            if d == 1 { "es" } else { "" },
            if open == 1 { "is" } else { "are" }
        )
    };
    let s1 = format!(
        "Of the paper's {} checkable claims, {} under the paper-faithful configuration (the paper's model and Simulink's PID) and {} under the physical one (a real vehicle with the same controller).",
        r.claims.len(),
        tally(pf),
        tally(ph)
    );
    let s2 = format!(
        "The mixers turn no roll or pitch command into yaw in either frame ({} N·m per N·m); in roll45 the plus frame's largest cross-axis angle is {} paper-faithful and {} with J_r = 0 (Ω_r decoupled), and {} in the physical configuration with a propeller's J_r.",
        number(r, "C1", pf, "mixer_yaw_per_tilt_command")?,
        number(r, "C2", pf, "plus_roll45_max_cross_axis_deg")?,
        number(r, "C2", pf, "plus_roll45_decoupled_max_cross_axis_deg")?,
        number(r, "C2", ph, "plus_roll45_max_cross_axis_deg")?
    );
    let roll = value(r, "C7", pf, "roll45_cross_axis_margin_deg")?;
    let diag = value(r, "C7", pf, "diag45_cross_axis_margin_deg")?;
    let s3 = format!(
        "Plus minus cross, the largest cross-axis angle is {} in roll45 and {} in diag45 (paper-faithful){}",
        number(r, "C7", pf, "roll45_cross_axis_margin_deg")?,
        number(r, "C7", pf, "diag45_cross_axis_margin_deg")?,
        if roll > 0.0 && diag < 0.0 {
            ": which frame is calmer depends on the command's direction relative to the rotors, not on the frame."
        } else {
            "."
        }
    );
    let (p, c) = (
        value(r, "C4", pf, "plus_hover_mean_power_w")?,
        value(r, "C4", pf, "cross_hover_mean_power_w")?,
    );
    let s4 = format!(
        "At hover the frames draw {} and {} against the paper's {}, and with equal drag constants their energies differ by at most {} over every manoeuvre.",
        fmt_value(p, Unit::W),
        fmt_value(c, Unit::W),
        number(r, "C4", pf, "paper_hover_power_w")?,
        number(r, "C3", pf, "max_energy_difference_equal_drag_pct")?
    );
    let (pp, pc) = (
        value(r, "C9", pf, "plus_slowest_translational_pole")?,
        value(r, "C9", pf, "cross_slowest_translational_pole")?,
    );
    let s5 = format!(
        "The plus frame's larger drag is Table 1's input, not a result; it costs {} more energy in forward flight, and its slowest translational pole is {} against the cross frame's {}{}",
        number(r, "C5", pf, "plus_forward_drag_extra_energy_pct")?,
        fmt_value(pp, Unit::PerS),
        fmt_value(pc, Unit::PerS),
        if pp < pc {
            ": the drag damps the plus frame more, it does not destabilise it."
        } else {
            "."
        }
    );
    Ok(vec![
        para(s1),
        para(admissibility_summary(r)),
        para(s2),
        para(s3),
        para(s4),
        para(s5),
    ])
}

/// One sentence per named configuration on whether its runs could be flown, and what
/// that means for its verdicts.
fn admissibility_summary(r: &AuditReport) -> String {
    let mut out = Vec::new();
    for c in &r.configurations {
        let marked = r
            .claims
            .iter()
            .filter(|cl| {
                cl.verdicts
                    .iter()
                    .any(|v| v.configuration == c.name && !v.admissibility.admissible)
            })
            .count();
        out.push(if c.admissibility.admissible {
            format!("The {} configuration's runs are {}.", c.name, admissibility_words(&c.admissibility))
        } else {
            format!(
                "The {} configuration's runs are {}: {} of its verdicts rest on such runs, marked so and shown beside the verdicts of the admissible single changes of the configuration.",
                c.name,
                admissibility_words(&c.admissibility),
                marked
            )
        });
    }
    out.join(" ")
}

/// The summary table: claim × named configuration.
pub fn summary_table(r: &AuditReport) -> Block {
    let mut header = vec!["claim", "the paper says"];
    let names: Vec<&str> = NamedConfig::ALL.iter().map(|n| n.name()).collect();
    header.extend(names.iter());
    let rows = r
        .claims
        .iter()
        .map(|c| {
            let mut row = vec![Text(vec![link(c.id, c.id)]), Text::plain(c.title)];
            for n in NamedConfig::ALL {
                row.push(match c.under(n) {
                    Some(v) if v.admissibility.admissible => Text(vec![badge(v.verdict)]),
                    Some(v) => Text(vec![badge(v.verdict), Span::Plain(inadmissible_mark(v))]),
                    None => Text::plain("–"),
                });
            }
            row
        })
        .collect();
    table(Some("summary-table"), None, &header, rows)
}

/// Marker lines around the summary table in the README.
pub const README_START: &str = "<!-- audit-summary:start -->";
/// See [`README_START`].
pub const README_END: &str = "<!-- audit-summary:end -->";

/// The summary table as plain GitHub markdown (the README's copy and its snapshot):
/// claim, the claim in a few words, and the verdict under every named configuration.
pub fn summary_markdown(r: &AuditReport) -> String {
    let mut out = String::from("| claim | the paper says | ");
    out += &NamedConfig::ALL.map(|n| n.name()).join(" | ");
    out += " |\n|---|---|";
    out += &"---|".repeat(NamedConfig::ALL.len());
    out.push('\n');
    for c in &r.claims {
        let cells: Vec<String> = NamedConfig::ALL
            .iter()
            .map(|n| c.under(*n).map_or("–".into(), verdict_words))
            .collect();
        out += &format!(
            "| {} | {} | {} |\n",
            c.id,
            c.title.replace('|', "\\|"),
            cells.join(" | ")
        );
    }
    out
}

fn configurations(r: &AuditReport) -> Block {
    let mut blocks = vec![para(
        "Each verdict is decided under named configurations, each choice with its evidence. The single changes of a configuration's choices that flip a verdict are listed with the verdict; the factorial of the modelling choices is kept as sensitivity.",
    )];
    for c in &r.configurations {
        let rows = c
            .choices
            .iter()
            .map(|ch| {
                vec![
                    Text::plain(ch.choice.name()),
                    Text::plain(ch.value.clone()),
                    Text::plain(ch.evidence.clone()),
                ]
            })
            .collect();
        blocks.push(section(
            c.name,
            format!("{}: {}", c.name, c.description),
            vec![
                table(None, None, &["choice", "value", "evidence"], rows),
                para(format!(
                    "Its runs are {}.",
                    admissibility_words(&c.admissibility)
                )),
            ],
        ));
    }
    blocks.push(misprints_needed(r));
    section("configurations", "Named configurations", blocks)
}

/// Whether the paper's plus-versus-cross differences need its misprints.
fn misprints_needed(r: &AuditReport) -> Block {
    let a = &r.as_printed;
    let rotor = |frame: crate::frame::Frame| {
        a.hover_rotor_squared
            .iter()
            .find(|(f, _)| *f == frame)
            .map(|(_, w)| *w)
            .unwrap_or([f64::NAN; 4])
    };
    let thrust = |frame: crate::frame::Frame| {
        a.hover_thrust_n
            .iter()
            .find(|(f, _)| *f == frame)
            .map_or(f64::NAN, |(_, t)| *t)
    };
    let plus = rotor(crate::frame::Frame::Plus);
    let stopped: Vec<String> = (0..4)
        .filter(|&i| plus[i] <= 0.0)
        .map(|i| format!("rotor {}", i + 1))
        .collect();
    let mut s = format!(
        "Do the plus-versus-cross differences need the misprints? At hover the printed plus mixer (Eq 30) asks for Ω² = {} rad²/s² on rotors 1 to 4{}, and the printed wrench rows then deliver a collective of {} against the weight's {}; the printed cross mixer and wrench rows deliver {}. ",
        plus.iter()
            .map(|w| format!("{w:.1}"))
            .collect::<Vec<_>>()
            .join(", "),
        if stopped.is_empty() {
            String::new()
        } else {
            format!(" ({} without collective thrust)", stopped.join(", "))
        },
        fmt_value(thrust(crate::frame::Frame::Plus), Unit::N),
        fmt_value(a.weight_n, Unit::N),
        fmt_value(thrust(crate::frame::Frame::Cross), Unit::N)
    );
    s += &format!(
        "Flown, {} of the as-printed configuration's {} runs diverge{}",
        a.diverged,
        a.runs,
        match a.earliest_divergence_s {
            Some(t) => format!(", the first after {}", fmt_value(t, Unit::S)),
            None => String::new(),
        }
    );
    s += if a.diverged > 0 {
        ": the printed equations do not describe a vehicle that flies, so the differences the paper reports for its figures cannot come from them; under the paper-faithful configuration (the corrected equations) the claims' numbers are in the sections below."
    } else {
        "; the claims' sections compare its verdicts with the corrected equations'."
    };
    para(s)
}

fn claim_section(r: &AuditReport, c: &ClaimReport) -> Block {
    let mut blocks: Vec<Block> = c.quotes.iter().map(quote).collect();
    blocks.push(Block::Paragraph(
        Text(vec![Span::Strong("Reading.".into())]).push(Span::Plain(format!(" {}", c.reading))),
    ));
    blocks.push(Block::Paragraph(
        Text(vec![Span::Strong("Test.".into())]).push(Span::Plain(format!(" {}", c.test))),
    ));
    let rows = c
        .verdicts
        .iter()
        .map(|v| {
            vec![
                Text::plain(v.configuration),
                Text(vec![badge(v.verdict)]),
                Text::plain(format!(
                    "{} {}",
                    admissibility_words(&v.admissibility),
                    alternatives_words(v)
                )),
                Text::plain(v.mechanism.clone()),
            ]
        })
        .collect();
    blocks.push(table(
        None,
        None,
        &["configuration", "verdict", "runs", "mechanism"],
        rows,
    ));
    for f in r.figures.iter().filter(|f| f.claim == Some(c.id)) {
        blocks.push(Block::Figure(doc_figure(f)));
    }
    let mut details = Vec::new();
    for v in &c.verdicts {
        let rows = v
            .numbers
            .iter()
            .map(|n| {
                vec![
                    Text::plain(n.label.clone()),
                    Text(vec![Span::Code(n.show())]),
                    Text::plain(n.key.clone()),
                ]
            })
            .collect();
        details.push(table(
            None,
            Some(format!("Deciding numbers, {}", v.configuration)),
            &["number", "value", "key in audit.json"],
            rows,
        ));
        details.push(para(if v.flips.is_empty() {
            format!(
                "{}: no single change of a choice flips the verdict.",
                v.configuration
            )
        } else {
            format!(
                "{}: single changes that flip the verdict: {}.",
                v.configuration,
                v.flips
                    .iter()
                    .map(|f| format!("{} → {}", f.value, f.verdict.text()))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        }));
    }
    let f = &c.factorial;
    let mut fact = format!(
        "Over the factorial: {} of {} combinations are admissible; of those, the claim holds in {}, holds in part in {}, does not hold in {} and is not evaluable in {}.",
        f.admissible, f.combinations, f.holds, f.holds_in_part, f.does_not_hold, f.not_evaluable
    );
    if let Some(h) = &f.headline {
        fact += &format!(
            " {} ranges from {} to {} (largest in combination #{}).",
            h.number.label,
            fmt_value(h.min, h.number.unit),
            h.number.show(),
            h.combination
        );
    }
    details.push(para(fact));
    blocks.push(Block::Details {
        summary: "Deciding numbers, flips and the factorial".into(),
        blocks: details,
    });
    section(c.id, format!("{}: {}", c.id, c.title), blocks)
}

fn step_metrics(r: &AuditReport) -> Block {
    let rows = r
        .step_metrics
        .iter()
        .map(|m| {
            vec![
                Text::plain(m.configuration),
                Text::plain(m.frame.name()),
                Text::plain(m.scenario.name()),
                Text::plain(opt(m.rise_time_s, Unit::S)),
                Text::plain(opt(m.overshoot_pct, Unit::Pct)),
                Text::plain(format!(
                    "{}{}",
                    opt(m.settling_time_s, Unit::S),
                    if m.settled { "" } else { " (not settled)" }
                )),
                Text::plain(opt(m.final_error_pct, Unit::Pct)),
                Text::plain(fmt_value(m.max_cross_axis_deg, Unit::Deg)),
                Text::plain(fmt_value(m.max_abs_omega_r, Unit::RadPerS)),
                Text::plain(fmt_value(m.max_rotor_speed_rad_s, Unit::RadPerS)),
                Text::plain(fmt_value(m.saturated_time_s, Unit::S)),
            ]
        })
        .collect();
    section(
        "step-metrics",
        "Step-response metrics",
        vec![
            para(format!(
                "Of the commanded axis (the twist of the attitude about the commanded rotation's axis): rise time from {} to {} of the step, overshoot, settling time (the last time outside ±{} of the step), final error; and the largest cross-axis angle, |Ω_r| and rotor speed, and the time spent saturated.",
                fmt_value(r.thresholds.rise_from_pct, Unit::Pct),
                fmt_value(r.thresholds.rise_to_pct, Unit::Pct),
                fmt_value(r.thresholds.settling_band_pct, Unit::Pct)
            )),
            table(
                Some("step-metrics-table"),
                None,
                &[
                    "configuration",
                    "frame",
                    "manoeuvre",
                    "rise",
                    "overshoot",
                    "settling",
                    "final error",
                    "cross-axis",
                    "max |Ω_r|",
                    "max rotor speed",
                    "saturated",
                ],
                rows,
            ),
        ],
    )
}

fn reproduction(r: &AuditReport) -> Block {
    let mut header = vec!["the paper's description", "check"];
    header.extend(NamedConfig::ALL.iter().map(|n| n.name()));
    let rows = r
        .reproduction
        .iter()
        .map(|row| {
            let mut cells = vec![
                Text::plain(format!(
                    "\"{}\" ({})",
                    row.quote.display(),
                    cite(&row.quote)
                )),
                Text::plain(row.check),
            ];
            for n in NamedConfig::ALL {
                cells.push(
                    match row.cells.iter().find(|c| c.configuration == n.name()) {
                        Some(c) => Text(vec![
                            Span::Badge {
                                tone: if c.reproduced { Tone::Good } else { Tone::Bad },
                                text: if c.reproduced {
                                    "reproduced".into()
                                } else {
                                    "not reproduced".into()
                                },
                            },
                            Span::Plain(format!(" ({})", c.evidence.show())),
                        ]),
                        None => Text::plain("–"),
                    },
                );
            }
            cells
        })
        .collect();
    let scores = r
        .reproduction_scores
        .iter()
        .map(|s| {
            format!(
                "{} reproduces {} of {}",
                s.configuration, s.reproduced, s.of
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    section(
        "reproduction",
        "Which configuration reproduces the paper's own descriptions",
        vec![
            para(
                "The paper describes what its simulations showed. A configuration that reproduces those descriptions is the more plausible reading of what was run.",
            ),
            table(Some("reproduction-table"), None, &header, rows),
            para(format!("{scores}.")),
        ],
    )
}

fn sensitivity(r: &AuditReport) -> Block {
    let claim_ids: Vec<&str> = r.claims.iter().map(|c| c.id).collect();
    let mut header: Vec<&str> = vec!["#"];
    let choice_names: Vec<&str> = r
        .factorial
        .first()
        .map(|row| row.choices.iter().map(|c| c.choice.name()).collect())
        .unwrap_or_default();
    header.extend(choice_names.iter());
    header.push("admissible");
    header.extend(claim_ids.iter());
    let rows = r
        .factorial
        .iter()
        .map(|row| {
            let mut cells = vec![Text::plain(row.index.to_string())];
            cells.extend(row.choices.iter().map(|c| Text::plain(c.value.clone())));
            cells.push(Text::plain(if row.admissible {
                "yes".to_string()
            } else {
                row.inadmissible
                    .iter()
                    .map(Inadmissible::short)
                    .collect::<Vec<_>>()
                    .join(", ")
            }));
            cells.extend(row.verdicts.iter().map(|(_, v)| Text(vec![badge(*v)])));
            cells
        })
        .collect();
    let mut blocks = vec![
        para(format!(
            "The factorial varies the six modelling choices around the paper-faithful configuration. A combination is admissible when no rotor reverses its spin, no rotor exceeds the motor limit's speed (thrust-to-weight {}), no run diverges and Eq 9's dimensionally wrong yaw term is off; the headline numbers of the claims come from admissible combinations only.",
            r.thresholds.thrust_to_weight
        )),
        Block::Details {
            summary: format!("Every combination ({})", r.factorial.len()),
            blocks: vec![table(Some("factorial-table"), None, &header, rows)],
        },
    ];
    for s in &r.sweeps {
        let mut head = vec![s.parameter.label()];
        head.extend(claim_ids.iter());
        head.extend([
            "plus roll45 cross-axis",
            "plus − cross roll45 cross-axis",
            "plus − cross roll45 |ψ|",
            "plus roll45 Ω_r change",
        ]);
        let rows = s
            .points
            .iter()
            .map(|p| {
                let mut cells = vec![Text::plain(format!("{:.3e}", p.value))];
                cells.extend(p.verdicts.iter().map(|(_, v)| Text(vec![badge(*v)])));
                cells.extend([
                    Text::plain(fmt_value(p.plus_roll45_cross_axis_deg, Unit::Deg)),
                    Text::plain(fmt_value(p.roll45_cross_axis_difference_deg, Unit::Deg)),
                    Text::plain(fmt_value(p.roll45_yaw_difference_deg, Unit::Deg)),
                    Text::plain(fmt_value(p.plus_roll45_omega_r_change, Unit::RadPerS)),
                ]);
                cells
            })
            .collect();
        let changes = if s.changes.is_empty() {
            "No verdict changes over this sweep.".to_string()
        } else {
            format!(
                "Verdict changes: {}.",
                s.changes
                    .iter()
                    .map(|c| format!(
                        "{} {} at {:.3e} → {} at {:.3e}",
                        c.claim,
                        c.from.1.text(),
                        c.from.0,
                        c.to.1.text(),
                        c.to.0
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        };
        let id = format!(
            "sweep-{}-{}",
            s.base.name(),
            match s.parameter {
                super::sweeps::Swept::Jr => "jr",
                super::sweeps::Swept::FilterN => "n",
                super::sweeps::Swept::MotorLag => "tau-m",
            }
        );
        blocks.push(section(
            id,
            format!("{} from {}", s.parameter.label(), s.base.name()),
            vec![
                para(changes),
                Block::Details {
                    summary: format!("{} points", s.points.len()),
                    blocks: vec![table(None, None, &head, rows)],
                },
            ],
        ));
    }
    section("sensitivity", "Sensitivity", blocks)
}

fn uncertainty(r: &AuditReport) -> Option<Block> {
    use super::uncertainty::Distribution;
    let u = r.uncertainty.as_ref()?;
    let pct = |x: f64| fmt_value(100.0 * x, Unit::Pct);
    let interval = |p: &crate::stats::Proportion| {
        format!("{} [{}, {}]", pct(p.estimate), pct(p.lo), pct(p.hi))
    };
    let rows = u
        .claims
        .iter()
        .filter_map(|c| {
            let last = c.convergence.last()?;
            let infl = c
                .influential
                .iter()
                .map(|i| {
                    format!(
                        "{} (ρ = {})",
                        i.parameter.symbol(),
                        fmt_value(i.spearman, Unit::One)
                    )
                })
                .collect::<Vec<_>>()
                .join(", ");
            Some(vec![
                Text(vec![link(c.claim, c.claim)]),
                Text::plain(c.configuration.name()),
                Text::plain(interval(&last.holds)),
                Text::plain(interval(&last.at_least_in_part)),
                Text::plain(infl),
                Text::plain(format!(
                    "{}: {} / {} / {}",
                    c.deciding,
                    fmt_value(c.quantiles[0], Unit::One),
                    fmt_value(c.quantiles[1], Unit::One),
                    fmt_value(c.quantiles[2], Unit::One)
                )),
            ])
        })
        .collect();
    let kept = |b: &super::uncertainty::Bin| b.agreement.map_or("–".into(), |p| pct(p.estimate));
    let range = |x: [f64; 2]| {
        format!(
            "{}–{}",
            fmt_value(x[0], Unit::One),
            fmt_value(x[1], Unit::One)
        )
    };
    let explained = u
        .claims
        .iter()
        .filter_map(|c| {
            let e = c.explanation.as_ref()?;
            let terciles = e
                .terciles
                .iter()
                .map(|b| format!("{}: {}", range(b.range), kept(b)))
                .collect::<Vec<_>>()
                .join("; ");
            let cells = e
                .cells
                .chunks(3)
                .map(|row| row.iter().map(kept).collect::<Vec<_>>().join(" / "))
                .collect::<Vec<_>>()
                .join(" | ");
            Some(vec![
                Text(vec![link(c.claim, c.claim)]),
                Text::plain(c.configuration.name()),
                Text(vec![badge(e.nominal)]),
                Text::plain(interval(&e.agreement)),
                Text::plain(format!("{} ({terciles})", e.most_influential.symbol())),
                Text::plain(format!(
                    "{} × {}: {} (standard error {})",
                    e.pair[0].symbol(),
                    e.pair[1].symbol(),
                    fmt_value(e.interaction, Unit::One),
                    fmt_value(e.interaction_se, Unit::One)
                )),
                Text::plain(cells),
            ])
        })
        .collect::<Vec<_>>();
    let conv = u
        .claims
        .iter()
        .map(|c| {
            let mut row = vec![Text::plain(c.claim), Text::plain(c.configuration.name())];
            row.extend(
                c.convergence
                    .iter()
                    .map(|x| Text::plain(format!("{}: {}", x.draws, interval(&x.holds)))),
            );
            row
        })
        .collect();
    let dists = u
        .distributions
        .distributions
        .iter()
        .map(|(d, dist)| {
            let [lo, hi] = dist.bounds();
            vec![
                Text::plain(format!("{} ({})", d.symbol(), d.key())),
                Text::plain(match dist {
                    Distribution::Fixed => "fixed".to_string(),
                    Distribution::Relative(f) => format!(
                        "log-uniform within ±{} ([{}, {}])",
                        pct(*f),
                        fmt_value(lo, Unit::One),
                        fmt_value(hi, Unit::One)
                    ),
                    Distribution::Factor(f) => format!(
                        "log-uniform within a factor {} ([{}, {}]) of the configuration's own value",
                        fmt_value(*f, Unit::One),
                        fmt_value(lo, Unit::One),
                        fmt_value(hi, Unit::One)
                    ),
                }),
            ]
        })
        .collect();
    let mut blocks = vec![
        para(format!(
            "Every claim decided again on {} paired draws of the paper's parameters per configuration (seed {}; configurations: {}; the as-printed equations are left out: they do not fly). A draw is one relative error factor per parameter of Tables 1–2, applied to both frames' table values (I_x and I_y share one factor, as do K_dx and K_dy: each frame is symmetric under a quarter turn), so that the two frames stay one airframe turned by an eighth of a turn; J_r's factor multiplies each configuration's own J_r. Holds: the fraction of draws in which the claim holds, with its {} % Wilson interval; most influential: the two factors with the largest Spearman rank correlation with the claim's deciding number; its {} %, {} % and {} % quantiles.",
            u.draws,
            u.seed,
            u.configurations
                .iter()
                .map(|n| n.name())
                .collect::<Vec<_>>()
                .join(", "),
            u.confidence_pct,
            u.quantile_pcts[0],
            u.quantile_pcts[1],
            u.quantile_pcts[2]
        )),
        table(
            Some("uncertainty-table"),
            None,
            &[
                "claim",
                "configuration",
                "holds (95 % interval)",
                "holds at least in part",
                "most influential",
                "deciding number (5 % / 50 % / 95 %)",
            ],
            rows,
        ),
    ];
    if !explained.is_empty() {
        blocks.push(para(
            "Where some draw's verdict differs from the nominal one (so that an interval above excludes it), the fraction of draws keeping the nominal verdict is given conditioned on the terciles of the factor that moves it most (factor range: fraction kept), and on the nine cells of the two terciles of the pair with the largest interaction (rows: the first factor's terciles, lowest first; columns: the second's). The interaction statistic is the correlation of the kept indicator with the product of the two factors' centred ranks: zero in expectation when the two act additively, with the standard error beside it.",
        ));
        blocks.push(table(
            Some("uncertainty-explained"),
            None,
            &[
                "claim",
                "configuration",
                "nominal",
                "draws keeping it",
                "by terciles of",
                "largest interaction",
                "kept per cell",
            ],
            explained,
        ));
    }
    for f in r.figures.iter().filter(|f| f.id.starts_with("mc-")) {
        blocks.push(Block::Figure(doc_figure(f)));
    }
    blocks.push(Block::Details {
        summary: "Distributions and convergence (the fraction at N/4, N/2 and N draws)".into(),
        blocks: vec![
            table(None, None, &["factor", "distribution"], dists),
            table(
                None,
                None,
                &["claim", "configuration", "N/4", "N/2", "N"],
                conv,
            ),
        ],
    });
    Some(section("uncertainty", "Verdicts under uncertainty", blocks))
}

fn hover(r: &AuditReport) -> Block {
    let h = &r.hover_power;
    let rows = h
        .frames
        .iter()
        .map(|f| {
            vec![
                Text::plain(f.frame.name()),
                Text::plain(fmt_value(f.omega_h, Unit::RadPerS)),
                Text::plain(fmt_value(f.power_w, Unit::W)),
                Text::plain(fmt_value(h.paper_w, Unit::W)),
            ]
        })
        .collect();
    let fixes = h
        .fixes
        .iter()
        .map(|f| {
            vec![
                Text::plain(f.parameter.clone()),
                Text::plain(format!("{:.5e} {}", f.table_value, f.unit)),
                Text::plain(format!("{:.5e} {}", f.needed_value, f.unit)),
                Text::plain(fmt_value(
                    100.0 * (f.needed_value - f.table_value) / f.table_value,
                    Unit::Pct,
                )),
                Text::plain(fmt_value(f.check_w, Unit::W)),
            ]
        })
        .collect();
    section(
        "hover-power",
        "Hover power (Eq 47, Fig. 17)",
        vec![
            table(
                None,
                None,
                &["frame", "Ω_h", "P_h = Σ K_h Ω_h³", "paper"],
                rows,
            ),
            para(
                "Single parameter changes that would give the paper's value (the hover power is proportional to K_h and to the three-halves power of m / K_f), each checked by recomputing the hover through the mixer and the plant:",
            ),
            table(
                None,
                None,
                &["parameter", "Table 1", "needed", "change", "recomputed P_h"],
                fixes,
            ),
            para(r.hover_power_evidence.summary.clone()),
            para(format!(
                "Momentum theory: four rotors of diameter {} m need at least {} to hover; Table 1's power implies a figure of merit of {} (with the paper's power: {}). The largest propeller that fits the frame ({} m) gives {}.",
                fmt_value(h.diameter_m, Unit::One),
                fmt_value(h.ideal_w, Unit::W),
                fmt_value(h.figure_of_merit, Unit::One),
                fmt_value(h.figure_of_merit_paper_power, Unit::One),
                fmt_value(h.max_diameter_m, Unit::One),
                fmt_value(h.figure_of_merit_max_diameter, Unit::One)
            )),
        ],
    )
}

fn complex(re: f64, im: f64) -> String {
    if im == 0.0 {
        fmt_value(re, Unit::One)
    } else {
        format!(
            "{} {} {}i",
            fmt_value(re, Unit::One),
            if im < 0.0 { "−" } else { "+" },
            fmt_value(im.abs(), Unit::One)
        )
    }
}

fn linearisation(r: &AuditReport) -> Block {
    let l = &r.linearisation;
    let mut blocks = vec![para(format!(
        "Closed-loop poles at hover (Table 3's PID, derivative on measurement), paired by continuation in the parameters from the plus frame's to the cross frame's. The largest difference between paired poles is {} 1/s: the frames differ in the linearisation only through Table 1's drag and Table 2's inertias, since with wrench inputs the mixer drops out.",
        fmt_value(l.largest_pole_difference, Unit::One)
    ))];
    for m in &l.models {
        let rows = m
            .pairs
            .iter()
            .enumerate()
            .map(|(k, p)| {
                vec![
                    Text::plain((k + 1).to_string()),
                    Text::plain(complex(p.plus[0], p.plus[1])),
                    Text::plain(complex(p.cross[0], p.cross[1])),
                    Text::plain(complex(p.cross[0] - p.plus[0], p.cross[1] - p.plus[1])),
                ]
            })
            .collect();
        blocks.push(table(
            None,
            Some(format!("{} model", m.model.name())),
            &["#", "plus λ (1/s)", "cross λ (1/s)", "Δλ = cross − plus"],
            rows,
        ));
    }
    let rows = l
        .omega_r_sensitivity
        .iter()
        .map(|s| {
            vec![
                Text::plain(s.frame.name()),
                Text::plain(fmt_value(s.per_moment[0], Unit::One)),
                Text::plain(fmt_value(s.per_moment[1], Unit::One)),
                Text::plain(fmt_value(s.per_moment[2], Unit::One)),
            ]
        })
        .collect();
    blocks.push(table(
        None,
        Some("First-order sensitivity of Ω_r at hover, rad/s per N·m".into()),
        &[
            "frame",
            "∂Ω_r/∂u2 (roll)",
            "∂Ω_r/∂u3 (pitch)",
            "∂Ω_r/∂u4 (yaw)",
        ],
        rows,
    ));
    section("linearisation", "Linearisation at hover", blocks)
}

fn class_tone(c: crate::misprints::Class) -> Tone {
    use crate::misprints::Class;
    match c {
        Class::Misprint => Tone::Bad,
        Class::ExtractionArtefact | Class::AmbiguousNotation => Tone::Mixed,
        Class::ParameterPlausibility | Class::Omission | Class::ClaimWording => Tone::Mixed,
        Class::Consistent => Tone::Good,
    }
}

fn misprints(r: &AuditReport) -> Block {
    let mut blocks = vec![para(format!(
        "{}. A misprint is an equation wrong under every convention the paper could have meant (the convention search above decides the convention-dependent ones); an extraction artefact is a shape that a lost symbol or row break of the text explains; a parameter-plausibility finding is about a value, not an equation; ambiguous notation admits a consistent reading; an omission is something introduced and never modelled; a claim-wording entry is about the paper's words on a result, not an equation; a consistent entry is a control check. Merged entries keep their old ids as aliases.",
        r.misprint_classes.line()
    ))];
    for m in &r.misprints {
        let mut items = vec![
            Text::plain(format!("printed: {}", m.printed)),
            Text::plain(format!("consistent: {}", m.consistent)),
            Text::plain(format!("check: {} = {:.6e}", m.check, m.value)),
            Text::plain(m.detail.clone()),
            Text::plain(format!("why {}: {}", m.class.name(), m.class_reason)),
        ];
        if !m.aliases.is_empty() {
            items.push(Text::plain(format!(
                "also known as {}",
                m.aliases.join(", ")
            )));
        }
        let mut section_blocks: Vec<Block> = m.quotes.iter().map(quote).collect();
        section_blocks.insert(
            0,
            Block::Paragraph(Text(vec![Span::Badge {
                tone: class_tone(m.class),
                text: m.class.name().into(),
            }])),
        );
        section_blocks.push(Block::List(items));
        blocks.push(section(
            m.id.clone(),
            format!("{}: {}", m.id, m.equation),
            section_blocks,
        ));
        for alias in &m.aliases {
            blocks.push(section(
                alias.clone(),
                format!("{alias}: merged into {}", m.id),
                vec![Block::Paragraph(Text(vec![
                    Span::Plain(format!("{alias} is now part of ")),
                    link(m.id.clone(), m.id.clone()),
                    Span::Plain(".".into()),
                ]))],
            ));
        }
    }
    section("misprints", "Misprints", blocks)
}

fn conventions(r: &AuditReport) -> Block {
    let c = &r.conventions;
    let mut blocks = vec![para(
        "Are the misprints really misprints, or another convention? Every labelling the paper could have meant is enumerated: the rotor numberings, the spin of each rotor, the body y axis (left or right), the body z axis (up or down) and the sign of the hub torque. For each printed equation that fixes a convention, the labellings under which it is consistent with the physics are counted; an evaluable equation consistent under none is a misprint under every convention.",
    )];
    for f in &c.frames {
        let rows = f
            .equations
            .iter()
            .map(|e| {
                vec![
                    Text::plain(e.label),
                    Text::plain(format!("{} of {}", e.consistent, e.total)),
                    Text(vec![if e.proven_misprint {
                        Span::Badge {
                            tone: Tone::Bad,
                            text: "misprint under every convention".into(),
                        }
                    } else if !e.evaluable {
                        Span::Badge {
                            tone: Tone::Neutral,
                            text: "not evaluable".into(),
                        }
                    } else {
                        Span::Badge {
                            tone: Tone::Good,
                            text: "consistent under some".into(),
                        }
                    }]),
                    Text::plain(if e.crate_convention { "yes" } else { "no" }),
                    Text::plain(e.summary.clone()),
                ]
            })
            .collect();
        let pairs = f
            .disjoint_pairs
            .iter()
            .map(|p| format!("{} and {}", p.a, p.b))
            .collect::<Vec<_>>()
            .join("; ");
        blocks.push(section(
            format!("conventions-{}", f.frame),
            format!("{} frame", f.frame),
            vec![
                table(
                    None,
                    None,
                    &["equation", "consistent labellings", "verdict", "under the crate's convention", "what it says"],
                    rows,
                ),
                para(format!(
                    "Never consistent together ({} pairs): {}. The most equations one labelling satisfies is {} of {}, reached by {} labellings; the crate's convention satisfies {} ({}among the best).",
                    f.disjoint_pairs.len(),
                    if pairs.is_empty() { "none".into() } else { pairs },
                    f.best_satisfied,
                    f.evaluable,
                    f.best.len(),
                    f.crate_convention.satisfied,
                    if f.crate_among_best { "" } else { "not " }
                )),
            ],
        ));
    }
    section(
        "conventions",
        "The paper's conventions, checked exhaustively",
        blocks,
    )
}

fn units(r: &AuditReport) -> Block {
    let rows = r
        .units
        .iter()
        .map(|u| {
            let mm = if u.mismatches.is_empty() {
                "none".to_string()
            } else {
                u.mismatches
                    .iter()
                    .map(|(t, d)| format!("{t} [{d}]"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            vec![
                Text::plain(u.equation.clone()),
                Text::plain(u.lhs.clone()),
                Text::plain(mm),
            ]
        })
        .collect();
    section(
        "units",
        "Dimensional analysis",
        vec![
            para("Units of every term as printed, with Table 1's units (angles dimensionless)."),
            table(
                None,
                None,
                &["equation", "left side", "mismatched terms"],
                rows,
            ),
        ],
    )
}

pub(super) fn doc_figure(f: &super::figures::ReportFigure) -> DocFigure {
    DocFigure {
        id: f.id.clone(),
        file: f.figure.file_name.clone(),
        svg: f.svg.clone(),
        caption: f.figure.caption.clone(),
    }
}

/// Where a figure is shown: in its claim's section, in the uncertainty section, or in
/// the gallery.
fn shown_elsewhere(f: &super::figures::ReportFigure) -> Option<String> {
    match f.claim {
        Some(c) => Some(c.to_string()),
        None if f.id.starts_with("mc-") => Some("uncertainty".to_string()),
        None if f.id.starts_with("budget-") => Some("moment-budgets".to_string()),
        None => None,
    }
}

/// The figures: those shown in a claim's or the uncertainty section are linked here, the
/// others shown here.
fn gallery(r: &AuditReport) -> Block {
    let mut blocks = vec![Block::List(
        r.figures
            .iter()
            .filter_map(|f| {
                shown_elsewhere(f).map(|home| {
                    Text(vec![
                        link(format!("{home}: {}", f.figure.title), f.id.clone()),
                        Span::Plain(format!(" ({})", f.figure.file_name)),
                    ])
                })
            })
            .collect(),
    )];
    blocks.extend(
        r.figures
            .iter()
            .filter(|f| shown_elsewhere(f).is_none())
            .map(|f| Block::Figure(doc_figure(f))),
    );
    section("figures", "Figures", blocks)
}

/// The whole report.
pub fn build(r: &AuditReport) -> Result<Document> {
    let c = &r.config;
    let mut blocks = vec![Block::Paragraph(Text(vec![
        Span::Plain("Generated by ".into()),
        Span::Code("quadspec audit".into()),
        Span::Plain(format!(
            " ({} configuration: every scenario {} at dt = {} with RK4; {} simulations). Every number below was computed by this run; ",
            c.name,
            fmt_value(c.duration, Unit::S),
            fmt_value(c.dt, Unit::S),
            r.runs
        )),
        Span::Code("audit.json".into()),
        Span::Plain(" holds them all. Equation, table and figure numbers are the paper's.".into()),
    ]))];
    let mut summary = summary_words(r)?;
    summary.push(summary_table(r));
    blocks.push(section("summary", "Summary", summary));
    blocks.push(configurations(r));
    blocks.push(section(
        "claims",
        "Claims",
        r.claims.iter().map(|c| claim_section(r, c)).collect(),
    ));
    blocks.push(step_metrics(r));
    blocks.push(reproduction(r));
    blocks.push(super::budget::section(&r.moment_budgets, &r.figures));
    blocks.extend(uncertainty(r));
    blocks.push(sensitivity(r));
    blocks.push(hover(r));
    blocks.push(linearisation(r));
    blocks.push(conventions(r));
    blocks.push(misprints(r));
    blocks.push(units(r));
    blocks.push(gallery(r));
    Ok(Document {
        title: "Audit of Ali & Jaber: plus versus cross quadcopters".into(),
        blocks,
    })
}

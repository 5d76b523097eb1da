//! The second page's evidence about the paper itself: hover power, linearisation,
//! misprints, conventions and units.

use super::super::*;

pub(super) fn hover(r: &AuditReport) -> Block {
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

pub(super) fn complex(re: f64, im: f64) -> String {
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

pub(super) fn linearisation(r: &AuditReport) -> Block {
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

pub(in crate::audit::document) fn class_tone(c: crate::misprints::Class) -> Tone {
    use crate::misprints::Class;
    match c {
        Class::Misprint => Tone::Bad,
        Class::ExtractionArtefact | Class::AmbiguousNotation => Tone::Mixed,
        Class::ParameterPlausibility | Class::Omission | Class::ClaimWording => Tone::Mixed,
        Class::Consistent => Tone::Good,
    }
}

pub(super) fn misprints(r: &AuditReport) -> Block {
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

pub(super) fn conventions(r: &AuditReport) -> Block {
    let c = &r.conventions;
    let mut blocks = vec![para(
        "Are the misprints really misprints, or another convention? Every labelling the paper could have meant is enumerated: the rotor numberings, the spin of each rotor, the body y axis (left or right), the body z axis (up or down) and the sign of the hub torque; half of them give right-handed body axes. For each printed equation that fixes a convention, the labellings under which it is consistent with the physics are counted, the right- and left-handed apart; an evaluable equation consistent under none is a misprint under every convention. One equation can contain a misprint and still fix a convention: the table gives, by one rule for every equation, the labellings under which it holds exactly as printed, and those under which its sign structure holds (a mixer in any of its readings, up to a positive gain per command).",
    )];
    for f in &c.frames {
        let rows = f
            .equations
            .iter()
            .map(|e| {
                vec![
                    Text::plain(e.label),
                    Text::plain(format!(
                        "{} of {}: {} right-handed, {} left-handed",
                        e.consistent,
                        e.total,
                        e.consistent_handed.right_handed,
                        e.consistent_handed.left_handed
                    )),
                    Text::plain(
                        e.as_printed
                            .map_or("not evaluable".into(), |n| n.to_string()),
                    ),
                    Text::plain(e.sign_structure.text()),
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
                    &[
                        "equation",
                        "consistent labellings",
                        "exactly as printed",
                        "sign structure",
                        "verdict",
                        "under the crate's convention",
                        "what it says",
                    ],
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

pub(super) fn units(r: &AuditReport) -> Block {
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

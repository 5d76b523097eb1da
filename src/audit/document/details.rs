//! The second page: everything behind the first page's verdicts.

use super::*;
use crate::audit::budget::{BudgetReport, Budgeted, ClaimBudget};
use crate::budget::Part;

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
    section("configurations-full", "Named configurations", blocks)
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
                crate::audit::sweeps::Swept::Jr => "jr",
                crate::audit::sweeps::Swept::FilterN => "n",
                crate::audit::sweeps::Swept::MotorLag => "tau-m",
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
    use crate::audit::uncertainty::Distribution;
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
                Text(vec![link_to(c.claim, MAIN, c.claim)]),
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
    let kept =
        |b: &crate::audit::uncertainty::Bin| b.agreement.map_or("–".into(), |p| pct(p.estimate));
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
                Text(vec![link_to(c.claim, MAIN, c.claim)]),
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

pub(super) fn class_tone(c: crate::misprints::Class) -> Tone {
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

fn gallery(r: &AuditReport) -> Block {
    section(
        "figures",
        "Figures",
        r.figures
            .iter()
            .filter(|f| !f.id.starts_with("budget-chart-") && !f.id.starts_with("mc-"))
            .map(|f| Block::Figure(doc_figure(f)))
            .collect(),
    )
}

/// Every claim's deciding numbers under every named configuration, with its mechanism
/// and the full admissibility of its runs.
fn numbers(r: &AuditReport) -> Block {
    let mut blocks = vec![para(
        "Per claim and named configuration: the verdict, the mechanism, the admissibility of the claim's runs and every deciding number with its key in audit.json.",
    )];
    for c in &r.claims {
        let mut sub = vec![Block::Paragraph(Text(vec![
            Span::Plain("The claim's words, reading and test: ".into()),
            link_to(c.id, MAIN, c.id),
            Span::Plain(".".into()),
        ]))];
        for v in &c.verdicts {
            sub.push(Block::Paragraph(
                Text(vec![
                    Span::Strong(format!("{}: ", v.configuration)),
                    badge(v.verdict),
                ])
                .push(Span::Plain(format!(
                    ". {} Its runs are {}. {}",
                    v.mechanism,
                    admissibility_words(&v.admissibility),
                    alternatives_words(v)
                ))),
            ));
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
            sub.push(table(
                None,
                Some(format!("Deciding numbers, {}", v.configuration)),
                &["number", "value", "key in audit.json"],
                rows,
            ));
        }
        sub.extend(crate::audit::conditions::block(&r.condition_sweeps, c.id));
        blocks.push(section(
            super::claims::numbers_anchor(c.id),
            format!("{}: {}", c.id, c.title),
            sub,
        ));
    }
    section("numbers", "Deciding numbers", blocks)
}

/// The second page.
pub(super) fn page(r: &AuditReport) -> Result<Document> {
    let mut blocks = vec![Block::Paragraph(Text(vec![
        Span::Plain("The second page of the audit: everything behind ".into()),
        link_to("the first page", MAIN, "summary"),
        Span::Plain("'s verdicts. Every number was computed by the same run; ".into()),
        Span::Code("audit.json".into()),
        Span::Plain(" holds them all.".into()),
    ]))];
    blocks.push(numbers(r));
    blocks.push(configurations(r));
    blocks.push(step_metrics(r));
    blocks.push(reproduction(r));
    blocks.push(budget_section(&r.moment_budgets, &r.figures));
    blocks.push(condition_sweeps(r));
    blocks.extend(uncertainty(r));
    blocks.push(sensitivity(r));
    blocks.push(hover(r));
    blocks.push(linearisation(r));
    blocks.push(conventions(r));
    blocks.push(misprints(r));
    blocks.push(units(r));
    blocks.push(gallery(r));
    Ok(Document {
        title: "Audit of Ali & Jaber: the details".into(),
        blocks,
    })
}

/// The condition sweeps: what they are, what they cost, and each claim's grid linked.
fn condition_sweeps(r: &AuditReport) -> Block {
    let s = &r.condition_sweeps;
    let grids = s
        .grids
        .iter()
        .map(|g| {
            Text(
                [
                    vec![Span::Plain(format!(
                        "{} ({} values from {} to {}, nominal {}, flips located by bisection to {}): ",
                        g.condition.name(),
                        g.values.len(),
                        g.condition.show(g.values.first().copied().unwrap_or(g.nominal)),
                        g.condition.show(g.values.last().copied().unwrap_or(g.nominal)),
                        g.condition.show(g.nominal),
                        g.condition.show(g.tolerance)
                    ))],
                    g.claims
                        .iter()
                        .enumerate()
                        .flat_map(|(k, id)| {
                            let mut v = Vec::new();
                            if k > 0 {
                                v.push(Span::Plain(", ".into()));
                            }
                            v.push(link(*id, format!("{id}-conditions")));
                            v
                        })
                        .collect(),
                ]
                .concat(),
            )
        })
        .collect();
    section(
        "condition-sweeps",
        "The verdicts over the forward speed and the step size",
        vec![
            para(format!(
                "The paper states neither the forward flight's speed nor the size of its attitude steps; the claims that depend on them are decided again on a grid of each, under every named configuration, and where a verdict differs between neighbours the flip is located by bisection. {} runs for the grids and {} for the bisections ({} rounds).",
                s.grid_runs, s.bisection_runs, s.bisection_rounds
            )),
            Block::List(grids),
        ],
    )
}

/// The report's section: per claim, the budget table (parts as rows, configurations
/// as columns), the sentence per configuration and the chart.
fn budget_section(r: &BudgetReport, figures: &[ReportFigure]) -> Block {
    let deg = |x: f64| fmt_value(x, Unit::Deg);
    let mut blocks = vec![Block::Paragraph(Text::plain(format!(
        "For the nominal run each mechanism is argued on, the moment about every body axis is split into the controller's command as the mixer received it, what the motor limits clipped of it, what the motor lag changed of what the rotors deliver, the rotor reaction J_r Ω̇_r, the gyroscopic moment J_r Ω_r ω, the inertial coupling −ω × (J ω) and Eq 9's c9 term; each part is integrated twice up to the excursion's peak, so that the parts add to ∫ω dt about that axis (the closure says how nearly). A part is dominant at {} or more of Σ|parts|; each dominant part is paired with the run that removes it, since under feedback a budget attributes and the counterfactual shows cause.",
        fmt_value(r.dominant_share_pct, Unit::Pct)
    )))];
    for c in Budgeted::ALL {
        let mine: Vec<&ClaimBudget> = r.budgets.iter().filter(|b| b.claim == c).collect();
        if mine.is_empty() {
            continue;
        }
        let mut header = vec!["part".to_string()];
        header.extend(mine.iter().map(|b| b.configuration.name().to_string()));
        let mut rows: Vec<Vec<Text>> = Part::ALL
            .iter()
            .map(|&p| {
                let mut row = vec![Text::plain(p.label())];
                row.extend(
                    mine.iter()
                        .map(|b| Text::plain(b.own_axis().map_or("–".into(), |a| deg(a.of(p))))),
                );
                row
            })
            .collect();
        let lines: [(&str, Vec<Option<f64>>); 5] = [
            (
                "sum of the parts",
                mine.iter()
                    .map(|b| b.own_axis().map(|a| a.sum_deg))
                    .collect(),
            ),
            (
                "∫ω dt",
                mine.iter()
                    .map(|b| b.own_axis().map(|a| a.rate_integral_deg))
                    .collect(),
            ),
            (
                "closure",
                mine.iter()
                    .map(|b| b.own_axis().map(|a| a.closure_deg))
                    .collect(),
            ),
            (
                "kinematic difference",
                mine.iter()
                    .map(|b| Some(b.kinematic_difference_deg))
                    .collect(),
            ),
            (
                "excursion at its peak",
                mine.iter().map(|b| Some(b.excursion_deg)).collect(),
            ),
        ];
        for (label, values) in lines {
            let mut row = vec![Text::plain(label)];
            row.extend(
                values
                    .into_iter()
                    .map(|v| Text::plain(v.map_or("–".into(), deg))),
            );
            rows.push(row);
        }
        let mut sub = vec![Block::Table(Table {
            id: None,
            caption: None,
            header,
            rows,
        })];
        sub.extend(mine.iter().map(|b| {
            Block::Paragraph(Text::plain(format!(
                "{}: {}",
                b.configuration.name(),
                b.mechanism
            )))
        }));
        sub.extend(r.not_budgeted.iter().filter(|n| n.claim == c).map(|n| {
            Block::Paragraph(Text::plain(format!(
                "{}: not budgeted, the run diverged at t = {} ({} = {:e}).",
                n.configuration.name(),
                fmt_value(n.diverged_at_s, Unit::S),
                n.component,
                n.value
            )))
        }));
        if let Some(f) = figures
            .iter()
            .find(|f| f.id == crate::audit::figures::budget_figure_id(c))
        {
            sub.push(Block::Figure(f.to_doc()));
        }
        let t = c.target();
        blocks.push(Block::Section(Section {
            id: format!("budget-{}", c.id().to_lowercase()),
            title: format!(
                "{}: {} in the {} frame's {}",
                c.id(),
                t.angle.symbol(),
                t.frame.name(),
                t.scenario.name()
            ),
            blocks: sub,
        }));
    }
    Block::Section(Section {
        id: "moment-budgets".into(),
        title: "Moment budgets".into(),
        blocks,
    })
}

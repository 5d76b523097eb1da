//! The second page's Monte Carlo study: fractions, intervals, influences, explanations.

use super::super::*;

pub(super) fn uncertainty(r: &AuditReport) -> Option<Block> {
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

//! A small document with every kind of block, nesting, links and text that needs
//! escaping: the example of the docs, and the input of the renderers' tests and
//! snapshot.

use super::{Block, Document, Figure, Section, Span, Table, Target, Text, Tone};

/// The sample document.
///
/// ```
/// let doc = quadspec::document::sample::sample();
/// assert!(doc.check_anchors().is_ok());
/// assert!(doc.to_html().contains(r#"<section id="C2">"#));
/// assert!(doc.to_markdown().contains(r#"### <a id="C2"></a>C2: the plus frame couples"#));
/// ```
pub fn sample() -> Document {
    let svg = r##"<svg width="120" height="60" viewBox="0 0 120 60" xmlns="http://www.w3.org/2000/svg"><rect width="120" height="60" fill="#0072b2"/><text x="10" y="35">Ω_r &lt; 1</text></svg>"##;
    Document {
        title: "Audit <sample> & checks".into(),
        blocks: vec![
            Block::Paragraph(
                Text::plain("Result: C2 ")
                    .push(Span::Badge {
                        tone: Tone::Bad,
                        text: "does not hold".into(),
                    })
                    .push(Span::Plain(", C5 ".into()))
                    .push(Span::Badge {
                        tone: Tone::Good,
                        text: "holds".into(),
                    })
                    .push(Span::Plain("; see ".into()))
                    .push(Span::Link {
                        text: "the figure".into(),
                        target: Target::Anchor("fig-roll".into()),
                    })
                    .push(Span::Plain(".".into())),
            ),
            Block::Section(Section {
                id: "claims".into(),
                title: "Claims".into(),
                blocks: vec![Block::Section(Section {
                    id: "C2".into(),
                    title: "C2: the plus frame couples".into(),
                    blocks: vec![
                        Block::Quote {
                            text: "the plus quadcopter is exposed to a greater drag force".into(),
                            cite: "Section 5, line 12".into(),
                        },
                        Block::Paragraph(
                            Text::plain("Largest ")
                                .push(Span::Code("|Ω_r|".into()))
                                .push(Span::Plain(" is ".into()))
                                .push(Span::Strong("230.441 rad/s".into()))
                                .push(Span::Plain(
                                    " with *gains* from [Table 3] and 2 < 3 | 4.".into(),
                                )),
                        ),
                        Block::Table(Table {
                            id: Some("t-verdicts".into()),
                            caption: Some("Verdict per configuration".into()),
                            header: vec![
                                "configuration".into(),
                                "verdict".into(),
                                "|Ω_r| (rad/s)".into(),
                            ],
                            rows: vec![
                                vec![
                                    Text::plain("paper model"),
                                    Text(vec![Span::Badge {
                                        tone: Tone::Mixed,
                                        text: "partly".into(),
                                    }]),
                                    Text::plain("1.727"),
                                ],
                                vec![
                                    Text::plain("derivative on error"),
                                    Text(vec![Span::Badge {
                                        tone: Tone::Neutral,
                                        text: "n/a".into(),
                                    }]),
                                    Text::plain("230.441"),
                                ],
                            ],
                        }),
                        Block::Details {
                            summary: "Every combination".into(),
                            blocks: vec![
                                Block::List(vec![
                                    Text::plain("c9 on"),
                                    Text::plain("J_r = 0").push(Span::Link {
                                        text: " (E13)".into(),
                                        target: Target::Anchor("E13".into()),
                                    }),
                                ]),
                                Block::Code("ψ = q sφ/cθ\n`raw`".into()),
                            ],
                        },
                        Block::Figure(Figure {
                            id: "fig-roll".into(),
                            file: "roll45_plus.svg".into(),
                            title: "Roll of both frames".into(),
                            svg: svg.into(),
                            caption: "Roll of both frames [deg].".into(),
                        }),
                    ],
                })],
            }),
            Block::Section(Section {
                id: "E13".into(),
                title: "E13: Eq 20".into(),
                blocks: vec![Block::Paragraph(Text::plain("# not a heading"))],
            }),
        ],
    }
}

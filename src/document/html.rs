//! The report as one self-contained HTML page: inline CSS, inline SVG figures, no
//! script, no font or file from the network (the page opens offline, from any folder).
//!
//! - Every section, figure and table is an element with its anchor as `id`, so that
//!   `index.html#C2` lands on it; each heading carries a `#` link to itself, and the
//!   page opens with one line of links to the top-level sections.
//! - Badges are coloured and also readable without colour: a symbol before the words
//!   (✓ ◐ ✗ ○), dark text on a light tint (contrast above 7:1).
//! - Tables sit in a container that scrolls sideways when they are wider than the
//!   page; prose cells wrap, numeric columns (every body cell a number) are right
//!   aligned in tabular figures.
//! - Folded content is a `<details>` element (Chromium opens it when a link targets
//!   an element inside).
//! - A figure inlines its SVG, scaled to the column; a figure without SVG falls back to
//!   an `<img>` of `figures/<file>`.

use super::{Block, Document, Figure, Section, Span, Table, Target, Text};
use maud::{DOCTYPE, Markup, PreEscaped, html};

/// The page's style sheet.
const CSS: &str = r#"
:root { --ink: #1b1f24; --muted: #57606a; --line: #d8dee4; --head: #f3f5f7; --link: #0b57b0; }
* { box-sizing: border-box; }
html { scroll-padding-top: 0.75rem; }
body { margin: 0; color: var(--ink); background: #fff;
  font: 16px/1.55 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; }
main { max-width: 64rem; margin: 0 auto; padding: 1.5rem 1.5rem 4rem; }
h1 { font-size: 1.9rem; line-height: 1.25; margin: 0.5rem 0 1rem; }
h2 { font-size: 1.45rem; margin: 2.4rem 0 0.8rem; padding-bottom: 0.3rem; border-bottom: 1px solid var(--line); }
h3 { font-size: 1.2rem; margin: 1.8rem 0 0.6rem; }
h4, h5 { font-size: 1.05rem; margin: 1.4rem 0 0.5rem; }
a { color: var(--link); }
a.self { color: var(--muted); text-decoration: none; margin-left: 0.4rem; font-weight: normal; opacity: 0.5; }
a.self:hover, a.self:focus { opacity: 1; }
p, ul { margin: 0.6rem 0; }
code { font-family: ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 0.9em;
  background: var(--head); padding: 0.05em 0.3em; border-radius: 3px; }
pre { background: var(--head); padding: 0.8rem 1rem; overflow-x: auto; border-radius: 4px; line-height: 1.4; }
pre code { background: none; padding: 0; }
nav.toc { background: var(--head); border: 1px solid var(--line); border-radius: 6px; padding: 0.6rem 1rem; margin: 1rem 0 1.5rem; }
nav.toc > strong { display: block; margin-bottom: 0.2rem; }
nav.toc ol { display: flex; flex-wrap: wrap; gap: 0.2rem 1rem; margin: 0; padding: 0; list-style: none; }
blockquote { margin: 1rem 0; padding: 0.5rem 1rem; border-left: 4px solid #8c959f; background: #f6f8fa; }
blockquote p { margin: 0.2rem 0; }
blockquote footer { color: var(--muted); font-size: 0.92em; }
.table-wrap { overflow-x: auto; margin: 0.8rem 0 1.2rem; border: 1px solid var(--line); border-radius: 6px; }
table { border-collapse: collapse; font-size: 0.92rem; line-height: 1.4; width: 100%; }
caption { caption-side: top; text-align: left; font-weight: 600; padding: 0.5rem 0.7rem; }
th, td { padding: 0.4rem 0.7rem; border-top: 1px solid var(--line); vertical-align: top; text-align: left; }
th { background: var(--head); font-weight: 600; }
td { min-width: 6ch; overflow-wrap: break-word; }
td.num, th.num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; overflow-wrap: normal; }
.badge { display: inline-block; white-space: nowrap; padding: 0 0.45em; border: 1px solid; border-radius: 0.7em;
  font-weight: 600; font-size: 0.92em; line-height: 1.5; }
.badge .sym { font-weight: 700; }
.badge.good { color: #0a5a1e; background: #e2f4e7; border-color: #7cc493; }
.badge.mixed { color: #5f4300; background: #fff1c7; border-color: #e0b341; }
.badge.bad { color: #8a1010; background: #fde3e3; border-color: #e59393; }
.badge.neutral { color: #353b43; background: #eceff3; border-color: #b3bac3; }
figure { margin: 1.2rem 0; }
figure.plot { border: 1px solid var(--line); border-radius: 6px; padding: 0.6rem; }
figure.plot .svg svg { display: block; width: 100%; height: auto; }
figure.plot img { display: block; max-width: 100%; height: auto; }
figcaption { color: var(--muted); font-size: 0.93rem; margin-top: 0.4rem; }
details { border: 1px solid var(--line); border-radius: 6px; margin: 0.8rem 0; padding: 0 0.9rem; }
details > summary { cursor: pointer; font-weight: 600; padding: 0.5rem 0; }
details[open] > summary { border-bottom: 1px solid var(--line); margin-bottom: 0.4rem; }
"#;

/// Heading of a section at `depth` (1 = top level, an `<h2>`; the title is the `<h1>`).
fn heading(depth: usize, s: &Section) -> Markup {
    let inner = html! {
        (s.title)
        a.self href={ "#" (s.id) } aria-label={ "link to " (s.title) } { "#" }
    };
    match depth {
        1 => html! { h2 { (inner) } },
        2 => html! { h3 { (inner) } },
        3 => html! { h4 { (inner) } },
        _ => html! { h5 { (inner) } },
    }
}

fn inline(t: &Text) -> Markup {
    html! {
        @for span in &t.0 {
            @match span {
                Span::Plain(s) => (s),
                Span::Strong(s) => strong { (s) },
                Span::Emph(s) => em { (s) },
                Span::Code(s) => code { (s) },
                Span::Link { text, target: Target::Anchor(id) } => a href={ "#" (id) } { (text) },
                Span::Link { text, target: Target::Url(u) } => a href=(u) { (text) },
                Span::Link { text, target: Target::Page { page, anchor } } => a href={ (page.html) "#" (anchor) } { (text) },
                Span::Badge { tone, text } => span class={ "badge " (tone.class()) } {
                    span.sym aria-hidden="true" { (tone.symbol()) } " " (text)
                },
            }
        }
    }
}

/// Whether every body cell of column `j` reads as a number (a sign, digits, a point,
/// an exponent, a trailing unit-free percent).
fn numeric_column(t: &Table, j: usize) -> bool {
    let is_number = |s: &str| {
        let s = s
            .trim()
            .trim_end_matches('%')
            .trim()
            .replace('\u{2212}', "-");
        !s.is_empty() && s.parse::<f64>().is_ok()
    };
    !t.rows.is_empty()
        && t.rows.iter().all(|r| {
            r.get(j).is_some_and(|c| {
                let text: String =
                    c.0.iter()
                        .map(|s| match s {
                            Span::Plain(x) | Span::Strong(x) | Span::Emph(x) | Span::Code(x) => {
                                x.as_str()
                            }
                            _ => "",
                        })
                        .collect();
                is_number(&text)
            })
        })
}

fn table(t: &Table) -> Markup {
    let numeric: Vec<bool> = (0..t.header.len()).map(|j| numeric_column(t, j)).collect();
    let class = |j: usize| numeric.get(j).copied().unwrap_or(false).then_some("num");
    html! {
        div.table-wrap {
            table id=[t.id.as_deref()] {
                @if let Some(c) = &t.caption { caption { (c) } }
                thead { tr { @for (j, h) in t.header.iter().enumerate() { th scope="col" class=[class(j)] { (h) } } } }
                tbody {
                    @for row in &t.rows {
                        tr { @for (j, c) in row.iter().enumerate() { td class=[class(j)] { (inline(c)) } } }
                    }
                }
            }
        }
    }
}

/// The SVG document as an inline element: without an XML declaration or doctype.
fn inline_svg(svg: &str) -> &str {
    svg.find("<svg").map_or("", |i| &svg[i..])
}

fn figure(f: &Figure) -> Markup {
    let svg = inline_svg(&f.svg);
    html! {
        figure.plot id=(f.id) {
            @if svg.is_empty() {
                img src={ "figures/" (f.file) } alt=(f.caption);
            } @else {
                div.svg role="img" aria-label=(f.caption) { (PreEscaped(svg)) }
            }
            figcaption { (f.caption) }
        }
    }
}

fn blocks(bs: &[Block], depth: usize) -> Markup {
    html! {
        @for b in bs {
            @match b {
                Block::Section(s) => section id=(s.id) {
                    (heading(depth, s))
                    (blocks(&s.blocks, depth + 1))
                },
                Block::Paragraph(t) => p { (inline(t)) },
                Block::Quote { text, cite } => blockquote {
                    @for line in text.lines() { p { (line) } }
                    footer { "— " cite { (cite) } }
                },
                Block::List(items) => ul { @for i in items { li { (inline(i)) } } },
                Block::Table(t) => (table(t)),
                Block::Figure(f) => (figure(f)),
                Block::Details { summary, blocks: inner } => details {
                    summary { (summary) }
                    (blocks(inner, depth))
                },
                Block::Code(s) => pre { code { (s) } },
            }
        }
    }
}

fn sections(bs: &[Block]) -> impl Iterator<Item = &Section> {
    bs.iter().filter_map(|b| match b {
        Block::Section(s) => Some(s),
        _ => None,
    })
}

/// The contents: one line of links to the top-level sections (the summary table links
/// every claim), so that the page opens with its result.
fn contents(doc: &Document) -> Markup {
    html! {
        @if sections(&doc.blocks).next().is_some() {
            nav.toc aria-label="Contents" {
                strong { "Contents" }
                ol {
                    @for s in sections(&doc.blocks) {
                        li { a href={ "#" (s.id) } { (s.title) } }
                    }
                }
            }
        }
    }
}

/// The document as one HTML page.
pub fn render(doc: &Document) -> String {
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                title { (doc.title) }
                // No favicon request.
                link rel="icon" href="data:,";
                style { (PreEscaped(CSS)) }
            }
            body {
                main {
                    h1 { (doc.title) }
                    (contents(doc))
                    (blocks(&doc.blocks, 1))
                }
            }
        }
    }
    .into_string()
}

#[cfg(test)]
mod tests {
    use super::super::sample::sample;
    use super::super::{AnchorError, Block, Document, Figure, Section, Text};

    #[test]
    fn text_is_escaped_and_svg_is_inlined() {
        let html = sample().to_html();
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("<title>Audit &lt;sample&gt; &amp; checks</title>"));
        assert!(html.contains("2 &lt; 3 | 4."), "plain text escaped");
        // The SVG is inlined verbatim, inside the figure, without an <img>.
        assert!(html.contains(r#"<figure class="plot" id="fig-roll"><div class="svg" role="img" aria-label="Roll of both frames [deg]."><svg width="120""#));
        assert!(html.contains("Ω_r &lt; 1</text></svg>"));
        assert!(!html.contains("<img"));
        assert!(!html.contains("<script"), "no script");
        assert!(
            !html.contains("http://")
                || html.matches("http://").count()
                    == html.matches("http://www.w3.org/2000/svg").count(),
            "no request off the page"
        );
    }

    #[test]
    fn every_section_figure_and_table_is_an_anchor() {
        let html = sample().to_html();
        for id in ["claims", "C2", "E13", "fig-roll", "t-verdicts"] {
            assert_eq!(html.matches(&format!("id=\"{id}\"")).count(), 1, "{id}");
        }
        assert!(html.contains(r##"<a href="#fig-roll">the figure</a>"##));
        // Contents: one line of the top-level sections only.
        assert!(
            html.contains(r##"<li><a href="#claims">Claims</a></li>"##),
            "{html}"
        );
        assert!(!html.contains(r##"<li><a href="#C2">"##), "{html}");
    }

    #[test]
    fn nesting_gives_heading_levels_and_details() {
        let html = sample().to_html();
        assert!(
            html.contains(r##"<section id="claims"><h2>Claims<a class="self" href="#claims""##)
        );
        assert!(html.contains(r##"<section id="C2"><h3>C2: the plus frame couples"##));
        assert!(html.contains("<details><summary>Every combination</summary><ul><li>c9 on</li>"));
        assert!(html.contains("<pre><code>ψ = q sφ/cθ\n`raw`</code></pre>"));
        assert!(html.contains(r#"<blockquote><p>the plus quadcopter is exposed to a greater drag force</p><footer>— <cite>Section 5, line 12</cite></footer></blockquote>"#));
    }

    #[test]
    fn badges_carry_symbol_words_and_tone() {
        let html = sample().to_html();
        assert!(html.contains(r#"<span class="badge bad"><span class="sym" aria-hidden="true">✗</span> does not hold</span>"#));
        assert!(html.contains(
            r#"<span class="badge good"><span class="sym" aria-hidden="true">✓</span> holds</span>"#
        ));
    }

    #[test]
    fn numeric_columns_are_right_aligned() {
        let html = sample().to_html();
        assert!(html.contains(r#"<th scope="col" class="num">|Ω_r| (rad/s)</th>"#));
        assert!(html.contains(r#"<td class="num">230.441</td>"#));
        assert!(html.contains(r#"<th scope="col">verdict</th>"#));
    }

    #[test]
    fn a_figure_without_svg_links_its_file() {
        let doc = Document {
            title: "t".into(),
            blocks: vec![Block::Figure(Figure {
                id: "f".into(),
                file: "a b.svg".into(),
                title: "t".into(),
                svg: String::new(),
                caption: "c".into(),
            })],
        };
        assert!(
            doc.to_html()
                .contains(r#"<img src="figures/a b.svg" alt="c">"#)
        );
    }

    #[test]
    fn anchors_are_checked() {
        assert_eq!(sample().check_anchors(), Ok(()));
        let section = |id: &str, blocks: Vec<Block>| {
            Block::Section(Section {
                id: id.into(),
                title: id.into(),
                blocks,
            })
        };
        let doc = |blocks| Document {
            title: "t".into(),
            blocks,
        };
        assert_eq!(
            doc(vec![section("a", vec![section("a", vec![])])]).check_anchors(),
            Err(AnchorError::Duplicate("a".into()))
        );
        assert_eq!(
            doc(vec![section("a b", vec![])]).check_anchors(),
            Err(AnchorError::Invalid("a b".into()))
        );
        let link = Block::Paragraph(Text::plain("x").push(super::super::Span::Link {
            text: "y".into(),
            target: super::super::Target::Anchor("nowhere".into()),
        }));
        assert_eq!(
            doc(vec![link]).check_anchors(),
            Err(AnchorError::Dangling("nowhere".into()))
        );
    }
}

//! GitHub-flavoured markdown rendering of a [`Document`].
//!
//! - A section is a heading (`##` for the top level, one `#` more per level, at most
//!   six) carrying an explicit anchor, `## <a id="C2"></a>C2: …`, so that
//!   `audit.md#C2` lands on it whatever the heading's words.
//! - A figure is an image link to `figures/<file>` (its title the alternative text)
//!   with its caption in italics under
//!   it; a table gets its caption in bold above it; both carry their anchor.
//! - A quotation is a blockquote ending with "— cite".
//! - Folded details are a bold summary line followed by the content.
//! - A badge is its symbol and words in bold (`**✓ holds**`), readable without colour.
//!
//! Text is escaped so that it shows as written: markdown's punctuation (`\` `` ` ``
//! `*` `[` `]` `<` `~`, `_` at a word's edge, `|` in table cells, a `#` `>` `-` `+`
//! or `1.` that would start a line's block) gets a backslash. Intraword underscores
//! such as `Ω_r` stay as they are (GitHub does not read them as emphasis).

use super::{Block, Document, Figure, Section, Span, Table, Target, Text, Tone};
use std::fmt::Write;

impl Tone {
    /// The symbol shown before a badge's words (the same in markdown and HTML).
    pub fn symbol(self) -> &'static str {
        match self {
            Tone::Good => "✓",
            Tone::Mixed => "◐",
            Tone::Bad => "✗",
            Tone::Neutral => "○",
        }
    }

    /// The CSS class of the tone.
    pub fn class(self) -> &'static str {
        match self {
            Tone::Good => "good",
            Tone::Mixed => "mixed",
            Tone::Bad => "bad",
            Tone::Neutral => "neutral",
        }
    }
}

/// `s` escaped for markdown inline text (see the module docs).
pub fn escape(s: &str) -> String {
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len() + 8);
    for (i, &c) in chars.iter().enumerate() {
        let word = |j: Option<&char>| j.is_some_and(|c| c.is_alphanumeric());
        let edge_underscore = c == '_'
            && !(word(i.checked_sub(1).and_then(|j| chars.get(j))) && word(chars.get(i + 1)));
        if matches!(c, '\\' | '`' | '*' | '[' | ']' | '<' | '~') || edge_underscore {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// Escapes what would start a block at the beginning of a line.
fn escape_line_start(s: &str) -> String {
    s.lines()
        .map(|line| {
            let trimmed = line.trim_start();
            let lead = &line[..line.len() - trimmed.len()];
            let digits = trimmed.bytes().take_while(u8::is_ascii_digit).count();
            let starts_block = trimmed.starts_with(['#', '>', '='])
                || ((trimmed.starts_with("- ") || trimmed.starts_with("+ ")) || trimmed == "-")
                || (digits > 0 && trimmed[digits..].starts_with(". "));
            if starts_block {
                let at = if digits > 0 { digits } else { 0 };
                format!("{lead}{}\\{}", &trimmed[..at], &trimmed[at..])
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// A code span holding `s` verbatim: a backtick fence longer than any run inside.
fn code_span(s: &str) -> String {
    let longest = s.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest + 1);
    let pad = if s.starts_with('`') || s.ends_with('`') {
        " "
    } else {
        ""
    };
    format!("{fence}{pad}{s}{pad}{fence}")
}

fn url(u: &str) -> String {
    if u.contains([' ', '(', ')', '<', '>']) {
        format!("<{}>", u.replace('<', "%3C").replace('>', "%3E"))
    } else {
        u.to_string()
    }
}

/// One run of styled text as markdown.
pub fn inline(t: &Text) -> String {
    let mut out = String::new();
    for span in &t.0 {
        match span {
            Span::Plain(s) => out.push_str(&escape(s)),
            Span::Strong(s) => {
                let _ = write!(out, "**{}**", escape(s));
            }
            Span::Emph(s) => {
                let _ = write!(out, "*{}*", escape(s));
            }
            Span::Code(s) => out.push_str(&code_span(s)),
            Span::Link { text, target } => {
                let to = match target {
                    Target::Anchor(id) => format!("#{id}"),
                    Target::Url(u) => url(u),
                    Target::Page { page, anchor } => format!("{}#{anchor}", page.markdown),
                };
                let _ = write!(out, "[{}]({to})", escape(text));
            }
            Span::Badge { tone, text } => {
                let _ = write!(out, "**{} {}**", tone.symbol(), escape(text));
            }
        }
    }
    out
}

fn cell(t: &Text) -> String {
    inline(t).replace('|', "\\|").replace('\n', " ")
}

fn table(md: &mut String, t: &Table) {
    if let Some(id) = &t.id {
        let _ = writeln!(md, "<a id=\"{id}\"></a>\n");
    }
    if let Some(c) = &t.caption {
        let _ = writeln!(md, "**{}**\n", escape(c));
    }
    let head: Vec<String> = t
        .header
        .iter()
        .map(|h| cell(&Text::plain(h.as_str())))
        .collect();
    let _ = writeln!(md, "| {} |", head.join(" | "));
    let _ = writeln!(md, "|{}", "---|".repeat(t.header.len().max(1)));
    for row in &t.rows {
        let cells: Vec<String> = row.iter().map(cell).collect();
        let _ = writeln!(md, "| {} |", cells.join(" | "));
    }
    md.push('\n');
}

fn figure(md: &mut String, f: &Figure) {
    let alt = escape(&f.title.replace('\n', " "));
    let _ = writeln!(
        md,
        "<a id=\"{}\"></a>\n\n![{}]({})\n\n*{}*\n",
        f.id,
        alt,
        url(&format!("figures/{}", f.file)),
        escape(&f.caption)
    );
}

fn section(md: &mut String, s: &Section, depth: usize) {
    let hashes = "#".repeat((depth + 1).min(6));
    let _ = writeln!(md, "{hashes} <a id=\"{}\"></a>{}\n", s.id, escape(&s.title));
    blocks(md, &s.blocks, depth + 1);
}

fn blocks(md: &mut String, bs: &[Block], depth: usize) {
    for b in bs {
        match b {
            Block::Section(s) => section(md, s, depth),
            Block::Paragraph(t) => {
                let _ = writeln!(md, "{}\n", escape_line_start(&inline(t)));
            }
            Block::Quote { text, cite } => {
                for line in escape(text).lines() {
                    let _ = writeln!(md, "> {line}");
                }
                let _ = writeln!(md, ">\n> — {}\n", escape(cite));
            }
            Block::List(items) => {
                for item in items {
                    let _ = writeln!(md, "- {}", inline(item).replace('\n', " "));
                }
                md.push('\n');
            }
            Block::Table(t) => table(md, t),
            Block::Figure(f) => figure(md, f),
            Block::Details {
                summary,
                blocks: inner,
            } => {
                let _ = writeln!(md, "**{}**\n", escape(summary));
                blocks(md, inner, depth);
            }
            Block::Code(s) => {
                let longest = s.split(|c| c != '`').map(str::len).max().unwrap_or(0);
                let fence = "`".repeat(longest.max(2) + 1);
                let _ = writeln!(md, "{fence}\n{}\n{fence}\n", s.trim_end_matches('\n'));
            }
        }
    }
}

/// The document as GitHub markdown.
pub fn render(doc: &Document) -> String {
    let mut md = format!("# {}\n\n", escape(&doc.title));
    blocks(&mut md, &doc.blocks, 1);
    while md.ends_with("\n\n") {
        md.pop();
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_keeps_words_and_intraword_underscores() {
        assert_eq!(escape("Ω_r and J_r"), "Ω_r and J_r");
        assert_eq!(
            escape("_lead_ *star* [x] <b> a\\b ~s~ `c`"),
            "\\_lead\\_ \\*star\\* \\[x\\] \\<b> a\\\\b \\~s\\~ \\`c\\`"
        );
        assert_eq!(
            escape_line_start("# not a heading\n1. not a list\n- no"),
            "\\# not a heading\n1\\. not a list\n\\- no"
        );
        assert_eq!(escape_line_start("x - y"), "x - y");
    }

    #[test]
    fn code_spans_hold_backticks() {
        assert_eq!(code_span("a`b"), "``a`b``");
        assert_eq!(code_span("`x`"), "`` `x` ``");
        assert_eq!(code_span("plain"), "`plain`");
    }

    #[test]
    fn table_cells_escape_pipes_and_newlines() {
        let t = Table {
            id: Some("t1".into()),
            caption: Some("a | b".into()),
            header: vec!["x|y".into()],
            rows: vec![vec![Text::plain("1 | 2\n3")]],
        };
        let mut md = String::new();
        table(&mut md, &t);
        assert_eq!(
            md,
            "<a id=\"t1\"></a>\n\n**a | b**\n\n| x\\|y |\n|---|\n| 1 \\| 2 3 |\n\n"
        );
    }
}

#[cfg(test)]
mod document_tests {
    use super::super::sample::sample;

    #[test]
    fn sections_carry_explicit_anchors_at_their_depth() {
        let md = sample().to_markdown();
        assert!(md.starts_with("# Audit \\<sample> & checks\n\n"));
        assert!(md.contains("\n## <a id=\"claims\"></a>Claims\n"));
        assert!(md.contains("\n### <a id=\"C2\"></a>C2: the plus frame couples\n"));
        assert!(md.contains("\n## <a id=\"E13\"></a>E13: Eq 20\n\n\\# not a heading"));
    }

    #[test]
    fn figures_quotes_details_and_badges() {
        let md = sample().to_markdown();
        assert!(md.contains("<a id=\"fig-roll\"></a>\n\n![Roll of both frames](figures/roll45_plus.svg)\n\n*Roll of both frames \\[deg\\].*"));
        assert!(md.contains(
            "> the plus quadcopter is exposed to a greater drag force\n>\n> — Section 5, line 12\n"
        ));
        assert!(md.contains("**Every combination**\n\n- c9 on\n- J_r = 0[ (E13)](#E13)\n"));
        assert!(md.contains("**✗ does not hold**") && md.contains("| **◐ partly** |"));
        assert!(md.contains("```\nψ = q sφ/cθ\n`raw`\n```"));
    }
}

//! A [`Document`] read back from the markdown of a report: a bridge for a report
//! still written as markdown, so that it gets its HTML page too.
//!
//! It reads what the report writes, not markdown in general: a `# ` title; `## ` and
//! `### ` headings (the anchor is the heading's leading id when it starts with one,
//! "C2: …" → `C2`, else a slug of its words); paragraphs; `- ` lists; `|` tables
//! (the second row is the separator); and inline `**strong**`, `` `code` `` and
//! `[text](target)` links. A `## Figures` section of the markdown is replaced by the
//! `figures` themselves.

use super::{Block, Document, Figure, Section, Span, Table, Target, Text};

/// The anchor of a heading: its leading id ("C2: …", "E13 (…)") when it has one,
/// else its words in lower case joined by `-`.
fn anchor(title: &str) -> String {
    let lead: String = title
        .chars()
        .take_while(char::is_ascii_alphanumeric)
        .collect();
    let rest = &title[lead.len()..];
    let is_id = lead.len() >= 2
        && lead.chars().next().is_some_and(|c| c.is_ascii_uppercase())
        && lead.chars().skip(1).all(|c| c.is_ascii_digit())
        && (rest.is_empty() || rest.starts_with([':', ' ']));
    if is_id {
        return lead;
    }
    let slug: Vec<String> = title
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect();
    let slug = slug.join("-");
    let ascii: String = slug
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '-')
        .collect();
    if ascii.is_empty() {
        "section".to_string()
    } else {
        ascii
    }
}

/// Inline markdown: `**strong**`, `` `code` ``, `[text](target)`, backslash escapes.
fn inline(s: &str) -> Text {
    let mut spans: Vec<Span> = Vec::new();
    let mut plain = String::new();
    let flush = |plain: &mut String, spans: &mut Vec<Span>| {
        if !plain.is_empty() {
            spans.push(Span::Plain(std::mem::take(plain)));
        }
    };
    let mut rest = s;
    while let Some(c) = rest.chars().next() {
        if c == '\\' && rest.len() > 1 {
            let next = rest[1..].chars().next().unwrap_or('\\');
            plain.push(next);
            rest = &rest[1 + next.len_utf8()..];
        } else if let Some(body) = rest.strip_prefix("**")
            && let Some(end) = body.find("**")
        {
            flush(&mut plain, &mut spans);
            spans.push(Span::Strong(body[..end].to_string()));
            rest = &body[end + 2..];
        } else if let Some(body) = rest.strip_prefix('`')
            && let Some(end) = body.find('`')
        {
            flush(&mut plain, &mut spans);
            spans.push(Span::Code(body[..end].to_string()));
            rest = &body[end + 1..];
        } else if let Some(body) = rest.strip_prefix('[')
            && let Some(mid) = body.find("](")
            && let Some(end) = body[mid + 2..].find(')')
        {
            flush(&mut plain, &mut spans);
            let target = &body[mid + 2..mid + 2 + end];
            spans.push(Span::Link {
                text: body[..mid].to_string(),
                target: match target.strip_prefix('#') {
                    Some(id) => Target::Anchor(id.to_string()),
                    None => Target::Url(target.to_string()),
                },
            });
            rest = &body[mid + 2 + end + 1..];
        } else {
            plain.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    flush(&mut plain, &mut spans);
    Text(spans)
}

/// The cells of a table row, split at unescaped `|`.
fn cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let mut out = Vec::new();
    let mut cell = String::new();
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cell.push('|');
                chars.next();
            }
            '|' => out.push(std::mem::take(&mut cell).trim().to_string()),
            _ => cell.push(c),
        }
    }
    out.push(cell.trim().to_string());
    out
}

/// The blocks of one run of lines without headings.
fn body(lines: &[&str]) -> Vec<Block> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        if line.trim().is_empty() {
            i += 1;
            continue;
        }
        let run_end = |pred: &dyn Fn(&str) -> bool| {
            let mut j = i;
            while j < lines.len() && pred(lines[j]) {
                j += 1;
            }
            j
        };
        if line.starts_with('|') {
            let j = run_end(&|l| l.starts_with('|'));
            let header = cells(lines[i]);
            let rows = lines[(i + 2).min(j)..j]
                .iter()
                .map(|l| cells(l).iter().map(|c| inline(c)).collect())
                .collect();
            out.push(Block::Table(Table {
                id: None,
                caption: None,
                header,
                rows,
            }));
            i = j;
        } else if line.starts_with("- ") {
            let j = run_end(&|l| l.starts_with("- "));
            out.push(Block::List(
                lines[i..j].iter().map(|l| inline(&l[2..])).collect(),
            ));
            i = j;
        } else {
            let j =
                run_end(&|l| !l.trim().is_empty() && !l.starts_with('|') && !l.starts_with("- "));
            out.push(Block::Paragraph(inline(&lines[i..j].join(" "))));
            i = j;
        }
    }
    out
}

/// Reads `md` (see the module docs); `figures` go in a last section, "Figures".
pub fn parse(md: &str, figures: Vec<Figure>) -> Document {
    let mut title = String::new();
    let mut top: Vec<Block> = Vec::new();
    // (heading level, section) of the open sections, outermost first.
    let mut open: Vec<(usize, Section)> = Vec::new();
    let mut pending: Vec<&str> = Vec::new();
    let mut used: Vec<String> = Vec::new();
    let close = |open: &mut Vec<(usize, Section)>, top: &mut Vec<Block>| {
        if let Some((_, s)) = open.pop() {
            match open.last_mut() {
                Some((_, parent)) => parent.blocks.push(Block::Section(s)),
                None => top.push(Block::Section(s)),
            }
        }
    };
    let mut skipping = false;
    for line in md.lines().chain(std::iter::once("## ")) {
        let level = line.bytes().take_while(|&b| b == b'#').count();
        let heading = (1..=3).contains(&level) && line[level..].starts_with(' ');
        if !heading {
            if !skipping {
                pending.push(line);
            }
            continue;
        }
        let blocks = body(&pending);
        pending.clear();
        match open.last_mut() {
            Some((_, s)) => s.blocks.extend(blocks),
            None => top.extend(blocks),
        }
        let text = line[level..].trim();
        if level == 1 {
            title = text.to_string();
            continue;
        }
        while open.last().is_some_and(|(l, _)| *l >= level) {
            close(&mut open, &mut top);
        }
        skipping = level == 2 && text == "Figures";
        if text.is_empty() || skipping {
            continue;
        }
        let mut id = anchor(text);
        let base = id.clone();
        let mut n = 2;
        while used.contains(&id) {
            id = format!("{base}-{n}");
            n += 1;
        }
        used.push(id.clone());
        open.push((
            level,
            Section {
                id,
                title: text.to_string(),
                blocks: Vec::new(),
            },
        ));
    }
    while !open.is_empty() {
        close(&mut open, &mut top);
    }
    if !figures.is_empty() {
        top.push(Block::Section(Section {
            id: "figures".into(),
            title: "Figures".into(),
            blocks: figures.into_iter().map(Block::Figure).collect(),
        }));
    }
    Document { title, blocks: top }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headings_become_nested_sections_with_ids() {
        let md = "# Audit\n\nIntro **bold** and `code`.\n\n## Claims\n\n### C2: plus couples\n\ntext [see](#C1)\n\n| a | b |\n|---|---|\n| 1 \\| 2 | x |\n\n## Figures\n\n- [f](figures/f.svg): ignored\n";
        let d = parse(md, Vec::new());
        assert_eq!(d.title, "Audit");
        assert_eq!(
            d.blocks[0],
            Block::Paragraph(Text(vec![
                Span::Plain("Intro ".into()),
                Span::Strong("bold".into()),
                Span::Plain(" and ".into()),
                Span::Code("code".into()),
                Span::Plain(".".into()),
            ]))
        );
        let Block::Section(claims) = &d.blocks[1] else {
            panic!("{:?}", d.blocks[1]);
        };
        assert_eq!(claims.id, "claims");
        let Block::Section(c2) = &claims.blocks[0] else {
            panic!("{:?}", claims.blocks);
        };
        assert_eq!((c2.id.as_str(), c2.blocks.len()), ("C2", 2));
        let Block::Table(t) = &c2.blocks[1] else {
            panic!("{:?}", c2.blocks);
        };
        assert_eq!(t.rows[0][0], Text::plain("1 | 2"));
        // The markdown's figure list is dropped (no figures given: no section).
        assert_eq!(d.blocks.len(), 2);
    }

    #[test]
    fn anchors_from_ids_or_words() {
        assert_eq!(anchor("C2: the plus frame"), "C2");
        assert_eq!(anchor("E13 (Eq 20)"), "E13");
        assert_eq!(
            anchor("Hover power (C4, Eq 47, Fig. 17)"),
            "hover-power-c4-eq-47-fig-17"
        );
        assert_eq!(anchor("Linearisation at hover"), "linearisation-at-hover");
        assert_eq!(anchor("Ωr"), "r");
    }
}

//! The audit report as two [`Document`]s. The first page (`index.html`, `audit.md`)
//! answers on its first screen: the verdict table with one plain sentence per claim,
//! then one section per claim (the paper's words, the reading and the test, one table
//! with the configurations as columns, the moment budget and one figure, the rest
//! folded). The second page (`details.html`, `details.md`) holds everything behind
//! it: every deciding number, the named configurations' choices, the step metrics,
//! the moment budgets, the Monte Carlo study, the sensitivity, hover power,
//! linearisation, conventions, misprints, units and every figure. Every number in the
//! prose of either page is a field of `audit.json`; every link between them resolves
//! ([`crate::document::check_pages`]).

use crate::document::{
    Block, Document, Figure as DocFigure, Page, Section, Span, Table, Target, Text, Tone,
};
use crate::error::Result;
use crate::paper::Quote;

use super::claims::{Unit, Verdict, fmt_value};
use super::report::*;
use super::setup::NamedConfig;

mod claims;
mod details;

pub use claims::{README_END, README_START, summary_markdown, summary_table};

/// The first page: `audit.md` and `index.html`.
pub const MAIN: Page = Page {
    markdown: "audit.md",
    html: "index.html",
};

/// The second page: `details.md` and `details.html`.
pub const DETAILS: Page = Page {
    markdown: "details.md",
    html: "details.html",
};

fn badge(v: Verdict) -> Span {
    Span::Badge {
        tone: v.tone(),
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

/// A link to `anchor` on another page.
fn link_to(text: impl Into<String>, page: Page, anchor: impl Into<String>) -> Span {
    Span::Link {
        text: text.into(),
        target: Target::Page {
            page,
            anchor: anchor.into(),
        },
    }
}

fn doc_figure(f: &ReportFigure) -> DocFigure {
    f.to_doc()
}

/// The first page of the report.
pub fn build(r: &AuditReport) -> Result<Document> {
    claims::page(r)
}

/// The second page of the report.
pub fn build_details(r: &AuditReport) -> Result<Document> {
    details::page(r)
}

//! A report as typed data: nested sections with anchors, paragraphs of styled text,
//! quotations with their source, tables, figures and folded-away details.
//!
//! The audit builds one [`Document`]; the markdown report and the HTML page are two
//! renderings of it, so they cannot say different things. Anchors ([`Section::id`],
//! [`Figure::id`], [`Table::id`]) are the link targets of both renderings
//! (`index.html#C2`, `audit.md#c2`), and [`Target::Anchor`] links to them.

use serde::Serialize;

pub mod html;
pub mod markdown;
pub mod sample;

pub use markdown::escape as escape_markdown;

impl Document {
    /// The document as GitHub markdown (the module docs of [`markdown`] say how each
    /// block is written).
    pub fn to_markdown(&self) -> String {
        markdown::render(self)
    }

    /// The document as one self-contained HTML page (see [`html`]).
    pub fn to_html(&self) -> String {
        html::render(self)
    }

    /// Checks the anchors: every id is made of letters, digits, `-` and `_`, no id is
    /// used twice, and every [`Target::Anchor`] names one.
    pub fn check_anchors(&self) -> Result<(), AnchorError> {
        let mut ids: Vec<&str> = Vec::new();
        let mut links: Vec<&str> = Vec::new();
        collect(&self.blocks, &mut ids, &mut links);
        for (i, id) in ids.iter().enumerate() {
            let legal = |c: char| c.is_ascii_alphanumeric() || c == '-' || c == '_';
            if id.is_empty() || !id.chars().all(legal) {
                return Err(AnchorError::Invalid(id.to_string()));
            }
            if ids[..i].contains(id) {
                return Err(AnchorError::Duplicate(id.to_string()));
            }
        }
        match links.into_iter().find(|l| !ids.contains(l)) {
            Some(l) => Err(AnchorError::Dangling(l.to_string())),
            None => Ok(()),
        }
    }
}

/// What is wrong with a document's anchors.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AnchorError {
    /// An id with a character other than ASCII letters, digits, `-` and `_`, or empty.
    #[error("anchor id {0:?} may hold only ASCII letters, digits, '-' and '_'")]
    Invalid(String),
    /// Two elements with one id.
    #[error("anchor id {0:?} is used twice")]
    Duplicate(String),
    /// A link to an id that no element has.
    #[error("a link goes to #{0}, which no section, figure or table has")]
    Dangling(String),
}

fn collect<'a>(blocks: &'a [Block], ids: &mut Vec<&'a str>, links: &mut Vec<&'a str>) {
    let spans = |t: &'a Text, links: &mut Vec<&'a str>| {
        for s in &t.0 {
            if let Span::Link {
                target: Target::Anchor(a),
                ..
            } = s
            {
                links.push(a);
            }
        }
    };
    for b in blocks {
        match b {
            Block::Section(s) => {
                ids.push(&s.id);
                collect(&s.blocks, ids, links);
            }
            Block::Paragraph(t) => spans(t, links),
            Block::List(items) => items.iter().for_each(|t| spans(t, links)),
            Block::Table(t) => {
                ids.extend(t.id.as_deref());
                t.rows.iter().flatten().for_each(|c| spans(c, links));
            }
            Block::Figure(f) => ids.push(&f.id),
            Block::Details { blocks, .. } => collect(blocks, ids, links),
            Block::Quote { .. } | Block::Code(_) => {}
        }
    }
}

/// A whole report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Document {
    /// The title (the page's `<title>` and first heading).
    pub title: String,
    /// The content, in reading order.
    pub blocks: Vec<Block>,
}

/// One unit of content.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Block {
    /// A section: a heading with an anchor, and its content. Nesting gives the level.
    Section(Section),
    /// A paragraph.
    Paragraph(Text),
    /// A quotation of the paper, with where it is ("Abstract, line 3").
    Quote {
        /// The quoted words, verbatim.
        text: String,
        /// Where they are.
        cite: String,
    },
    /// A bulleted list, one item each.
    List(Vec<Text>),
    /// A table.
    Table(Table),
    /// A figure.
    Figure(Figure),
    /// Content folded away behind a one-line summary (HTML `<details>`; in markdown a
    /// bold line followed by the content).
    Details {
        /// The line shown while folded.
        summary: String,
        /// The folded content.
        blocks: Vec<Block>,
    },
    /// Preformatted text, shown as is.
    Code(String),
}

/// A section of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    /// Anchor id, unique in the document ("C2", "E13", "misprints"): letters, digits,
    /// `-` and `_` only.
    pub id: String,
    /// The heading.
    pub title: String,
    /// The content.
    pub blocks: Vec<Block>,
}

/// A run of styled text.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Text(pub Vec<Span>);

impl Text {
    /// Plain text.
    pub fn plain(s: impl Into<String>) -> Text {
        Text(vec![Span::Plain(s.into())])
    }

    /// Appends a span.
    pub fn push(mut self, span: Span) -> Text {
        self.0.push(span);
        self
    }
}

impl From<&str> for Text {
    fn from(s: &str) -> Text {
        Text::plain(s)
    }
}

impl From<String> for Text {
    fn from(s: String) -> Text {
        Text::plain(s)
    }
}

/// A piece of text with one style.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Span {
    /// Ordinary text.
    Plain(String),
    /// Strong emphasis.
    Strong(String),
    /// Emphasis.
    Emph(String),
    /// Code or a literal value.
    Code(String),
    /// A link.
    Link {
        /// The link text.
        text: String,
        /// Where it goes.
        target: Target,
    },
    /// A verdict-like label that is coloured in HTML and also readable without colour
    /// (a symbol before the words, in both renderings).
    Badge {
        /// Good, mixed, bad or neutral.
        tone: Tone,
        /// The words ("holds", "does not hold").
        text: String,
    },
}

/// Where a link goes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Target {
    /// An anchor of this document ([`Section::id`], [`Figure::id`], [`Table::id`]).
    Anchor(String),
    /// A relative or absolute URL.
    Url(String),
    /// An anchor of another page of the same report.
    Page {
        /// The page.
        page: Page,
        /// The anchor there.
        anchor: String,
    },
}

/// A page of a report of several pages: its file name in each rendering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Page {
    /// The markdown file ("details.md").
    pub markdown: &'static str,
    /// The HTML file ("details.html").
    pub html: &'static str,
}

/// Checks the links between the pages of one report: every [`Target::Page`] of every
/// page names a page of the set and an anchor that page has.
pub fn check_pages(pages: &[(Page, &Document)]) -> Result<(), AnchorError> {
    for (_, doc) in pages {
        let mut out = Vec::new();
        page_links(&doc.blocks, &mut out);
        for (page, anchor) in out {
            let Some((_, there)) = pages.iter().find(|(p, _)| *p == page) else {
                return Err(AnchorError::Dangling(format!("{}#{anchor}", page.html)));
            };
            let mut there_ids = Vec::new();
            collect(&there.blocks, &mut there_ids, &mut Vec::new());
            if !there_ids.contains(&anchor.as_str()) {
                return Err(AnchorError::Dangling(format!("{}#{anchor}", page.html)));
            }
        }
    }
    Ok(())
}

fn page_links(blocks: &[Block], out: &mut Vec<(Page, String)>) {
    let spans = |t: &Text, out: &mut Vec<(Page, String)>| {
        for s in &t.0 {
            if let Span::Link {
                target: Target::Page { page, anchor },
                ..
            } = s
            {
                out.push((*page, anchor.clone()));
            }
        }
    };
    for b in blocks {
        match b {
            Block::Section(s) => page_links(&s.blocks, out),
            Block::Paragraph(t) => spans(t, out),
            Block::List(items) => items.iter().for_each(|t| spans(t, out)),
            Block::Table(t) => t.rows.iter().flatten().for_each(|c| spans(c, out)),
            Block::Details { blocks, .. } => page_links(blocks, out),
            Block::Figure(_) | Block::Quote { .. } | Block::Code(_) => {}
        }
    }
}

/// The tone of a [`Span::Badge`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Tone {
    /// A claim that holds, a check that passes.
    Good,
    /// Holds in part, or under conditions.
    Mixed,
    /// Does not hold, fails.
    Bad,
    /// Neither (not applicable, informational).
    Neutral,
}

/// A table: a header row and rows of cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Anchor id, if the table is linked to.
    pub id: Option<String>,
    /// The caption, above the table.
    pub caption: Option<String>,
    /// Column headings.
    pub header: Vec<String>,
    /// The rows; each has one cell per column.
    pub rows: Vec<Vec<Text>>,
}

/// A figure: an SVG image with its caption.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// Anchor id, unique in the document.
    pub id: String,
    /// The file name under the report's `figures/` folder (the markdown links it).
    pub file: String,
    /// The title, a few words (the markdown image's alternative text).
    pub title: String,
    /// The SVG document (the HTML page inlines it).
    #[serde(skip)]
    pub svg: String,
    /// The caption: what the figure shows, in a sentence.
    pub caption: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Page = Page {
        markdown: "a.md",
        html: "a.html",
    };
    const B: Page = Page {
        markdown: "b.md",
        html: "b.html",
    };

    fn doc(id: &str, to: Page, anchor: &str) -> Document {
        Document {
            title: "t".into(),
            blocks: vec![Block::Section(Section {
                id: id.into(),
                title: "s".into(),
                blocks: vec![Block::Paragraph(Text(vec![Span::Link {
                    text: "there".into(),
                    target: Target::Page {
                        page: to,
                        anchor: anchor.into(),
                    },
                }]))],
            })],
        }
    }

    #[test]
    fn links_between_pages_resolve_or_are_named() {
        let (a, b) = (doc("x", B, "y"), doc("y", A, "x"));
        assert_eq!(check_pages(&[(A, &a), (B, &b)]), Ok(()));
        // An anchor the other page lacks, and a page outside the set.
        let lost = doc("x", B, "z");
        assert_eq!(
            check_pages(&[(A, &lost), (B, &b)]),
            Err(AnchorError::Dangling("b.html#z".into()))
        );
        assert_eq!(
            check_pages(&[(A, &a)]),
            Err(AnchorError::Dangling("b.html#y".into()))
        );
    }

    #[test]
    fn a_page_link_renders_as_the_other_pages_file() {
        let a = doc("x", B, "y");
        assert!(a.to_markdown().contains("](b.md#y)"), "{}", a.to_markdown());
        assert!(a.to_html().contains("href=\"b.html#y\""));
    }
}

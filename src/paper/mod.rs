//! What the paper prints, as data, each item once: its words ([`quotes`], with section
//! and line), its printed equations ([`printed`], as terms with units and, where they can
//! be evaluated, as functions, typos included) and its tables ([`tables`], Tables 1–3 as
//! printed); and the check that each quote really is in the paper.
//!
//! Every check of the crate that reads the paper (the misprint list, the convention
//! search, the unit check, the as-printed configuration, the claims) reads these; none
//! types a passage, an equation or a table value of its own.
//!
//! The audit quotes the paper (K.K. Ali, A.A. Jaber, "Comparing Dynamic Model and
//! Flight Control of Plus and Cross Quadcopter Configurations", FME Transactions)
//! verbatim: claims, figure captions, printed equations. The quotes live in the crate
//! (so `quadspec audit` runs on a bare clone), and [`check_quote`] compares each one
//! with the paper's text wherever that text is found ([`locate`]): the plain-text
//! extraction of the paper that sits beside the repository (`../shared/paper/…` from
//! the crate root) or the file named by [`PAPER_ENV`]. A quote matches when it is a
//! substring of the text after whitespace normalisation ([`normalise`]: every run of
//! whitespace becomes one space), and its stated line is the line of the text where the
//! match begins.
//!
//! The extraction keeps the paper's LaTeX for symbols (`$\Omega_r$`); quotes keep it
//! too, verbatim, and [`plain`] turns the common symbols into Unicode for display.

pub mod printed;
pub mod quotes;
pub mod rendering;
pub mod tables;

use std::path::{Path, PathBuf};

/// Environment variable naming the paper's text file (overrides the default place).
pub const PAPER_ENV: &str = "QUADSPEC_PAPER";

/// Environment variable that turns "paper text not found" from a skip into a failure
/// (CI sets it, so that the quote checks can only pass by checking).
pub const PAPER_REQUIRED_ENV: &str = "QUADSPEC_REQUIRE_PAPER";

/// The default place of the paper's text, relative to the crate root.
pub const PAPER_RELATIVE_PATH: &str = "../shared/paper/000_6292615a2f6c9dfb.txt";

/// A verbatim passage of the paper and where it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Quote {
    /// The passage exactly as the text has it (whitespace may differ).
    pub text: &'static str,
    /// The section it is in, as the paper heads it ("Abstract", "4. Results", ...).
    pub section: &'static str,
    /// The 1-based line of the paper's text file where the passage begins.
    pub line: u32,
}

impl Quote {
    /// The passage with its LaTeX symbols in Unicode, for display ([`plain`]).
    pub fn display(&self) -> String {
        plain(self.text)
    }
}

/// Every run of whitespace replaced by one space, and the ends trimmed.
pub fn normalise(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Where the paper's text is: [`PAPER_ENV`] when set, else [`PAPER_RELATIVE_PATH`]
/// from `crate_root`, if that file exists.
pub fn locate(crate_root: &Path) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(PAPER_ENV) {
        let p = PathBuf::from(p);
        return p.is_file().then_some(p);
    }
    let p = crate_root.join(PAPER_RELATIVE_PATH);
    p.is_file().then_some(p)
}

/// The paper's text, read and indexed, with the file it came from; `None` when
/// [`locate`] finds no file. An unreadable file is an error.
pub fn load(crate_root: &Path) -> std::io::Result<Option<(PathBuf, PaperText)>> {
    match locate(crate_root) {
        None => Ok(None),
        Some(path) => {
            let text = std::fs::read_to_string(&path)?;
            Ok(Some((path, PaperText::new(&text))))
        }
    }
}

/// Why a quote does not check out.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum QuoteMismatch {
    /// The passage is not in the text, even after whitespace normalisation.
    #[error("not found in the paper's text: \"{quote}\"")]
    NotFound {
        /// The quote, normalised.
        quote: String,
    },
    /// The passage is in the text but begins on another line.
    #[error("\"{quote}\" begins on line {found}, not on line {stated}")]
    WrongLine {
        /// The quote, normalised (first 60 characters).
        quote: String,
        /// The line the quote states.
        stated: u32,
        /// The first line where it is found.
        found: u32,
    },
}

/// The paper's text, indexed for [`check_quote`].
#[derive(Debug, Clone)]
pub struct PaperText {
    /// The normalised text.
    normalised: String,
    /// For each byte offset in `normalised` where a source line begins, that line
    /// (1-based), in increasing order.
    line_starts: Vec<(usize, u32)>,
}

impl PaperText {
    /// Indexes `text` (the file's contents).
    pub fn new(text: &str) -> Self {
        let mut normalised = String::with_capacity(text.len());
        let mut line_starts = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let words: Vec<&str> = line.split_whitespace().collect();
            if words.is_empty() {
                continue;
            }
            if !normalised.is_empty() {
                normalised.push(' ');
            }
            line_starts.push((normalised.len(), i as u32 + 1));
            normalised.push_str(&words.join(" "));
        }
        PaperText {
            normalised,
            line_starts,
        }
    }

    /// The 1-based line at byte offset `at` of the normalised text.
    fn line_at(&self, at: usize) -> u32 {
        let k = self.line_starts.partition_point(|&(start, _)| start <= at);
        self.line_starts[k.saturating_sub(1)].1
    }

    /// Every line on which `passage` (normalised) begins, in order.
    pub fn find_lines(&self, passage: &str) -> Vec<u32> {
        let q = normalise(passage);
        if q.is_empty() {
            return Vec::new();
        }
        self.normalised
            .match_indices(q.as_str())
            .map(|(at, _)| self.line_at(at))
            .collect()
    }
}

/// Checks that `quote` is in `paper` and begins on its stated line.
pub fn check_quote(paper: &PaperText, quote: &Quote) -> Result<(), QuoteMismatch> {
    let lines = paper.find_lines(quote.text);
    let short: String = normalise(quote.text).chars().take(60).collect();
    match lines.first() {
        None => Err(QuoteMismatch::NotFound {
            quote: normalise(quote.text),
        }),
        Some(_) if lines.contains(&quote.line) => Ok(()),
        Some(&found) => Err(QuoteMismatch::WrongLine {
            quote: short,
            stated: quote.line,
            found,
        }),
    }
}

/// `text` with the LaTeX symbols the extraction uses turned into Unicode
/// (`$\Omega_r$` → `Ω_r`, `$45^{\circ}$` → `45°`, `$K_d \dot{r}^2$` → `K_d ṙ²`), for
/// display. Unknown macros are kept as they are.
pub fn plain(text: &str) -> String {
    const SYMBOLS: [(&str, &str); 20] = [
        ("\\Omega_r", "Ω_r"),
        ("\\Omega_1", "Ω1"),
        ("\\Omega_2", "Ω2"),
        ("\\Omega_3", "Ω3"),
        ("\\Omega_4", "Ω4"),
        ("\\Omega_c", "Ω_c"),
        ("\\Omega", "Ω"),
        ("\\dot{r}", "ṙ"),
        ("\\phi", "φ"),
        ("\\Phi", "Φ"),
        ("\\theta", "θ"),
        ("\\Theta", "Θ"),
        ("\\psi", "ψ"),
        ("\\Psi", "Ψ"),
        ("\\varphi", "φ"),
        ("^{\\circ}", "°"),
        ("^2", "²"),
        ("\\text{m}", "m"),
        ("\\sqrt{2}", "√2"),
        ("\\times", "×"),
    ];
    let mut out = text.to_string();
    for (from, to) in SYMBOLS {
        out = out.replace(from, to);
    }
    // `$…$` delimiters and the spaces the extraction puts inside them.
    let mut res = String::with_capacity(out.len());
    let mut in_math = false;
    for part in out.split('$') {
        if in_math {
            res.push_str(part.trim());
        } else {
            res.push_str(part);
        }
        in_math = !in_math;
    }
    res.replace("  ", " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "first line here\n\n  second   line,\nwith a break\nlast";

    #[test]
    fn normalise_collapses_whitespace() {
        assert_eq!(normalise("  a \n\t b  c "), "a b c");
    }

    #[test]
    fn a_quote_across_a_line_break_is_found_on_its_first_line() {
        let p = PaperText::new(TEXT);
        let q = Quote {
            text: "second line, with a",
            section: "s",
            line: 3,
        };
        assert_eq!(check_quote(&p, &q), Ok(()));
        assert_eq!(p.find_lines("line"), vec![1, 3]);
    }

    #[test]
    fn a_wrong_line_or_a_missing_passage_is_reported() {
        let p = PaperText::new(TEXT);
        let wrong = Quote {
            text: "with a break",
            section: "s",
            line: 1,
        };
        assert_eq!(
            check_quote(&p, &wrong),
            Err(QuoteMismatch::WrongLine {
                quote: "with a break".into(),
                stated: 1,
                found: 4
            })
        );
        let missing = Quote {
            text: "not there",
            section: "s",
            line: 1,
        };
        assert!(matches!(
            check_quote(&p, &missing),
            Err(QuoteMismatch::NotFound { .. })
        ));
    }

    #[test]
    fn plain_turns_latex_symbols_into_unicode() {
        assert_eq!(
            plain("the residual speed $(\\Omega_r)$ at $45^{\\circ}$"),
            "the residual speed (Ω_r) at 45°"
        );
        assert_eq!(plain("$F_d = K_d \\dot{r}^2$"), "F_d = K_d ṙ²");
    }
}

//! Every passage the crate takes from the paper is in the paper, on the line it states.
//!
//! The paper's text sits beside the repository, not in it (`../shared/paper/…` from the
//! crate root, or the file named by `QUADSPEC_PAPER`). Where it is not found the test
//! says so in one line and checks nothing; with `QUADSPEC_REQUIRE_PAPER` set (CI sets
//! it) a missing text is a failure, so the check cannot pass without checking.

use quadspec::paper::{self, check_quote};
use std::path::Path;

#[test]
fn every_quote_is_in_the_paper_on_its_line() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let Some((path, text)) = paper::load(root).expect("the paper's text file is readable") else {
        assert!(
            std::env::var_os(paper::PAPER_REQUIRED_ENV).is_none(),
            "{} is set but the paper's text is not at {} and {} is unset",
            paper::PAPER_REQUIRED_ENV,
            root.join(paper::PAPER_RELATIVE_PATH).display(),
            paper::PAPER_ENV
        );
        println!(
            "skipped: the paper's text is not at {} (set {} to check the quotes)",
            paper::PAPER_RELATIVE_PATH,
            paper::PAPER_ENV
        );
        return;
    };
    let quotes = quadspec::audit::quotes();
    assert!(quotes.len() >= 20, "{} quotes", quotes.len());
    let bad: Vec<String> = quotes
        .iter()
        .filter_map(|q| check_quote(&text, q).err().map(|e| e.to_string()))
        .collect();
    assert!(
        bad.is_empty(),
        "{} quotes do not match {}:\n{}",
        bad.len(),
        path.display(),
        bad.join("\n")
    );
}

/// Each passage of the paper module is defined once: no two quotes have the same text,
/// and none is contained in another (a passage quoted within a longer one is the same
/// passage twice: the longer quote serves both).
#[test]
fn no_passage_is_defined_twice() {
    let all = paper::quotes::all();
    let norm: Vec<String> = all.iter().map(|q| paper::normalise(q.text)).collect();
    let mut twice = Vec::new();
    for (i, a) in norm.iter().enumerate() {
        for (j, b) in norm.iter().enumerate() {
            if i != j && (a == b && i < j || a != b && b.contains(a.as_str())) {
                twice.push(format!("{a:?} (line {}) in {b:?}", all[i].line));
            }
        }
    }
    assert!(twice.is_empty(), "defined twice:\n{}", twice.join("\n"));
}

/// What the paper prints lives in `src/paper/` only: outside it (tests aside) no source
/// file builds a quote from a literal, types a printed equation's LaTeX in a string or
/// defines a function of a printed equation.
#[test]
fn no_passage_or_printed_equation_is_typed_outside_the_paper_module() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    let mut dirs = vec![root.clone()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).expect("src is readable") {
            let p = e.expect("a directory entry").path();
            if p.is_dir() {
                if p != root.join("paper") {
                    dirs.push(p);
                }
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    assert!(files.len() > 50, "{} source files", files.len());
    let markers = ["\\tag{", "\\begin{bmatrix}", "\\frac{"];
    let mut found = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("readable");
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        let lines: Vec<&str> = code.lines().collect();
        for (n, line) in lines.iter().enumerate() {
            let next = lines.get(n + 1).map_or("", |l| l.trim_start());
            let quote_literal = line.trim_end().ends_with("Quote {")
                && !line.contains("Block::")
                && next.starts_with("text:");
            // The paper's LaTeX in a string; the crate's own derivations in doc
            // comments may use the same macros.
            let latex =
                !line.trim_start().starts_with("//") && markers.iter().any(|m| line.contains(m));
            let printed_fn =
                line.trim_start().starts_with("pub fn eq") && line.contains("_printed");
            if quote_literal || latex || printed_fn {
                found.push(format!("{}:{}: {}", f.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "typed outside src/paper/:\n{}",
        found.join("\n")
    );
}

/// Every passage the audit quotes (claims, descriptions of results, evidence) is one of
/// the paper module's: no part of the crate defines a passage of its own.
#[test]
fn every_quote_of_the_audit_is_defined_in_the_paper_module() {
    let defined = paper::quotes::all();
    let stray: Vec<&str> = quadspec::audit::quotes()
        .into_iter()
        .filter(|q| !defined.contains(q))
        .map(|q| q.text)
        .collect();
    assert!(stray.is_empty(), "quotes outside paper::quotes: {stray:?}");
}

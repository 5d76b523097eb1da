//! Every passage the crate takes from the paper is in the paper, on the line it states.
//!
//! The paper's text sits beside the repository, not in it (`../shared/paper/…` from the
//! crate root, or the file named by `QUADSPEC_PAPER`). Where it is not found the test
//! says so in one line and checks nothing; with `QUADSPEC_REQUIRE_PAPER` set (CI sets
//! it) a missing text is a failure, so the check cannot pass without checking.

use quadspec::paper::{self, check_quote};
use std::path::{Path, PathBuf};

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

/// Every Rust source file under `src/` outside `src/paper/`.
fn sources_outside_the_paper_module() -> Vec<PathBuf> {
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
    files
}

/// What the paper prints lives in `src/paper/` only: outside it (tests aside) no source
/// file builds a quote from a literal, types a printed equation's LaTeX in a string or
/// defines a function of a printed equation.
#[test]
fn no_passage_or_printed_equation_is_typed_outside_the_paper_module() {
    let files = sources_outside_the_paper_module();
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

/// The string literals of `code` (line, value with the escapes `\"`, `\\`, `\n` and
/// line continuations undone), skipping comments and char literals; raw strings
/// (`r"…"`, `r#"…"#`) are read as they stand.
fn string_literals(code: &str) -> Vec<(usize, String)> {
    let c: Vec<char> = code.chars().collect();
    let (mut i, mut line, mut out) = (0, 1, Vec::new());
    while i < c.len() {
        match c[i] {
            '\n' => line += 1,
            '/' if c.get(i + 1) == Some(&'/') => {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
                continue;
            }
            '\'' if c.get(i + 2) == Some(&'\'') => i += 2,
            '\'' if c.get(i + 1) == Some(&'\\') => {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
            }
            'r' if matches!(c.get(i + 1), Some('"' | '#'))
                && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_')) =>
            {
                let hashes = c[i + 1..].iter().take_while(|&&x| x == '#').count();
                if c.get(i + 1 + hashes) == Some(&'"') {
                    let close: String = std::iter::once('"')
                        .chain(std::iter::repeat_n('#', hashes))
                        .collect();
                    let start = i + 2 + hashes;
                    let rest: String = c[start..].iter().collect();
                    let len = rest.find(&close).unwrap_or(rest.len());
                    let value: String = rest.chars().take(len).collect();
                    let n = value.chars().count();
                    out.push((line, value.clone()));
                    line += value.matches('\n').count();
                    i = start + n + close.chars().count();
                    continue;
                }
            }
            '"' => {
                let (start_line, mut value) = (line, String::new());
                i += 1;
                while i < c.len() && c[i] != '"' {
                    if c[i] == '\\' && i + 1 < c.len() {
                        i += 1;
                        match c[i] {
                            'n' => value.push('\n'),
                            '\n' => {
                                line += 1;
                                while c.get(i + 1).is_some_and(|x| x.is_whitespace()) {
                                    i += 1;
                                    if c[i] == '\n' {
                                        line += 1;
                                    }
                                }
                            }
                            x => value.push(x),
                        }
                    } else {
                        if c[i] == '\n' {
                            line += 1;
                        }
                        value.push(c[i]);
                    }
                    i += 1;
                }
                out.push((start_line, value));
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// The fixed pieces of a literal read as a format string: the text between its
/// placeholders (`{}`, `{name}`, `{:.3}`, `{0:?}`), with `{{` and `}}` as braces.
fn fixed_pieces(literal: &str) -> Vec<String> {
    let c: Vec<char> = literal.chars().collect();
    let (mut pieces, mut cur, mut i) = (Vec::new(), String::new(), 0);
    let placeholder = |x: char| x.is_alphanumeric() || "_:.?#<>^+-$".contains(x);
    while i < c.len() {
        match (c[i], c.get(i + 1)) {
            ('{', Some('{')) | ('}', Some('}')) => {
                cur.push(c[i]);
                i += 2;
                continue;
            }
            ('{', _) => {
                let end = c[i + 1..].iter().position(|&x| !placeholder(x));
                if let Some(k) = end.filter(|&k| c[i + 1 + k] == '}') {
                    pieces.push(std::mem::take(&mut cur));
                    i += k + 2;
                    continue;
                }
                cur.push('{');
            }
            (x, _) => cur.push(x),
        }
        i += 1;
    }
    pieces.push(cur);
    pieces.retain(|p| !p.is_empty());
    pieces
}

/// The shortest run of fixed text (characters) that counts as typing a rendering:
/// long enough that a few words or a unit ("rad/s²", "the y row") do not, short enough
/// that a printed row ("y row: (Sφ Sψ − Cφ Sθ Cψ) u1") or a table value rebuilt by a
/// format string ("J_r = {} kg·m²") does.
const MIN_TYPED_CHARS: usize = 12;

/// Whether `literal` types (part of) `rendering`: it contains the whole rendering, or
/// its fixed pieces, at least [`MIN_TYPED_CHARS`] of them, occur in the rendering in
/// their order (a format string that would rebuild it).
fn types_rendering(literal: &str, rendering: &str) -> bool {
    if literal.contains(rendering) {
        return true;
    }
    let pieces = fixed_pieces(literal);
    let fixed: usize = pieces.iter().map(|p| p.chars().count()).sum();
    if fixed < MIN_TYPED_CHARS {
        return false;
    }
    let mut at = 0;
    for p in &pieces {
        match rendering[at..].find(p.as_str()) {
            Some(k) => at += k + p.len(),
            None => return false,
        }
    }
    true
}

/// The literals of `code` (up to its first `#[cfg(test)]`) that type one of
/// `renderings`, as "line: literal".
fn typed_renderings(code: &str, renderings: &[String]) -> Vec<String> {
    let code = code.split("#[cfg(test)]").next().unwrap_or("");
    string_literals(code)
        .into_iter()
        .filter(|(_, lit)| renderings.iter().any(|r| types_rendering(lit, r)))
        .map(|(line, lit)| format!("{line}: {lit:?}"))
        .collect()
}

/// The paper's printed forms as the misprint list shows them are defined once, in
/// `src/paper/` ([`paper::printed::renderings`]): no source file outside it (tests
/// aside) has a string literal that contains one, or a format string that would
/// rebuild one.
#[test]
fn no_printed_rendering_is_typed_outside_the_paper_module() {
    let renderings: Vec<String> = paper::printed::renderings()
        .iter()
        .map(|r| r.text().to_string())
        .collect();
    assert!(renderings.len() >= 40, "{} renderings", renderings.len());
    let mut found = Vec::new();
    for f in sources_outside_the_paper_module() {
        let text = std::fs::read_to_string(&f).expect("readable");
        for hit in typed_renderings(&text, &renderings) {
            found.push(format!("{}:{hit}", f.display()));
        }
    }
    assert!(
        found.is_empty(),
        "printed renderings typed outside src/paper/:\n{}",
        found.join("\n")
    );
}

/// The scan above finds what it looks for (its must-fail cases): a rendering typed
/// whole, inside a longer literal, or rebuilt by a format string, and not a literal that
/// shares only a few words with one, nor one in test code or a comment.
#[test]
fn the_rendering_scan_finds_a_typed_rendering() {
    let r = paper::printed::EQ43_Y_ROW_RENDERING.text().to_string();
    let j = paper::tables::jr_rendering().text().to_string();
    let all = [r.clone(), j.clone()];
    let whole = format!("fn f() -> &'static str {{\n    \"{r}\"\n}}\n");
    assert_eq!(typed_renderings(&whole, &all), [format!("2: {r:?}")]);
    let inside = format!("let t = [\"printed: {r} (Eq 43)\", \"x\"];");
    assert_eq!(typed_renderings(&inside, &all).len(), 1);
    let rebuilt = "let t = format!(\"J_r = {} kg·m²\", jr);";
    assert!(types_rendering("J_r = {} kg·m²", &j));
    assert_eq!(typed_renderings(rebuilt, &all).len(), 1);
    let escaped = "let c = '\"'; let t = \"y row: (Sφ Sψ \\\n    − Cφ Sθ Cψ) u1\";";
    assert_eq!(typed_renderings(escaped, &all).len(), 1, "{escaped}");
    for clean in [
        "let t = \"y row\";",
        "let t = \"the y row of the thrust direction\";",
        "// \"y row: (Sφ Sψ − Cφ Sθ Cψ) u1\"",
        "#[cfg(test)]\nmod tests { const T: &str = \"y row: (Sφ Sψ − Cφ Sθ Cψ) u1\"; }",
        "let t = format!(\"J_r = {} kg·m² is {:.0} % of I_x\", a, b);",
    ] {
        assert!(typed_renderings(clean, &all).is_empty(), "{clean}");
    }
    assert_eq!(fixed_pieces("a {x:.3} b {{c}} {}"), ["a ", " b {c} "]);
}

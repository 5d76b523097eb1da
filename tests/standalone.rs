//! The repository stands alone: no comment, doc or help text points at a document that
//! is not in it (the first-draft specification, an issue tracker's numbers).

use std::path::{Path, PathBuf};

/// Phrases that point outside the repository.
const FORBIDDEN: [&str; 4] = ["spec §", "spec's", "reference-model", "§"];

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else if p
            .extension()
            .is_some_and(|x| x == "rs" || x == "md" || x == "toml" || x == "py" || x == "pyi")
        {
            out.push(p);
        }
    }
}

/// `issue` followed by a number ("issue 4", "issue #12").
fn issue_reference(line: &str) -> bool {
    let lower = line.to_lowercase();
    lower.match_indices("issue").any(|(i, _)| {
        let rest = lower[i + 5..].trim_start_matches([' ', '#']);
        rest.chars().next().is_some_and(|c| c.is_ascii_digit())
    })
}

#[test]
fn no_reference_to_documents_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = vec![root.join("README.md")];
    for d in ["src", "docs", "python"] {
        files(&root.join(d), &mut all);
    }
    let mut bad = Vec::new();
    for f in &all {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        for (n, line) in text.lines().enumerate() {
            if FORBIDDEN.iter().any(|p| line.contains(p)) || issue_reference(line) {
                bad.push(format!(
                    "{}:{}: {}",
                    f.strip_prefix(root).unwrap_or(f).display(),
                    n + 1,
                    line.trim()
                ));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "references outside the repository:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_check_finds_what_it_looks_for() {
    assert!(issue_reference("see issue 4 for the details"));
    assert!(issue_reference("(Issue #12)"));
    assert!(!issue_reference("the issue is the drag"));
    assert!(
        FORBIDDEN
            .iter()
            .any(|p| "the rotor table of spec §2".contains(p))
    );
}

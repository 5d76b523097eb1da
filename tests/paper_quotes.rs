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

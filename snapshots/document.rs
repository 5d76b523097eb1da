//! The markdown rendering of the sample document (every kind of block, nesting,
//! escaping).

use quadspec::document::sample::sample;

#[test]
fn document_markdown() {
    crate::settings().bind(|| insta::assert_snapshot!("document_markdown", sample().to_markdown()));
}

//! The audit's summary table, from the full configuration (the one the README states
//! and `cargo run --release -- audit` runs), and the README's copy of it.
//!
//! The full audit runs once for both tests; its report is byte-identical to the
//! release build's. A change of any verdict shows up as a snapshot diff, and the README
//! test fails until the README's table is updated to match.

use crate::settings;
use quadspec::audit::{
    AuditConfig, AuditReport, README_END, README_START, run_audit, summary_markdown,
};
use std::sync::OnceLock;

fn full() -> &'static AuditReport {
    static REPORT: OnceLock<AuditReport> = OnceLock::new();
    REPORT.get_or_init(|| {
        // The summary is the nominal verdicts: the Monte Carlo study is not in it.
        let mut cfg = AuditConfig::paper();
        cfg.mc.draws = 0;
        run_audit(&cfg, &|_, _| {}).expect("full audit runs")
    })
}

#[test]
fn audit_summary() {
    settings().bind(|| insta::assert_snapshot!("audit_summary", summary_markdown(full())));
}

/// The README's summary table (between the marker comments) is the one a fresh full
/// run produces.
#[test]
fn readme_summary_matches_a_fresh_run() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md readable");
    let start = readme
        .find(README_START)
        .expect("README has the start marker");
    let end = readme.find(README_END).expect("README has the end marker");
    let block = readme[start + README_START.len()..end].trim();
    let fresh = summary_markdown(full());
    assert!(
        block == fresh.trim(),
        "README's audit summary differs from a fresh run; replace the block between the markers with:\n{fresh}"
    );
}

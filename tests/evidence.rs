//! The evidence of the audit through the public API: every quote the convention search
//! and the misprint checks take from the paper is in the paper's text, and the typed
//! evidence serialises with the fields the report reads.

use quadspec::misprints::{self, PaperInputs};
use quadspec::paper::{self, Quote, check_quote};
use std::path::Path;

/// Every quote the evidence carries: the modules' lists and the records' own.
fn all_quotes() -> Vec<Quote> {
    let e = misprints::evidence(&PaperInputs::paper().expect("inputs")).expect("evidence");
    let mut out = paper::quotes::all();
    out.extend(e.misprints.iter().flat_map(|m| m.quotes.iter().copied()));
    out.extend(e.residual_speed_wording.quotes.iter().copied());
    out.extend(e.figures.citations.iter().map(|c| c.citation.quote));
    out.extend(e.axis_names.namings.iter().map(|n| n.quote));
    out.sort_by_key(|q| (q.line, q.text));
    out.dedup();
    out
}

/// The checks hold no passage of their own: every quote the evidence carries is one of
/// the paper module's.
#[test]
fn every_quote_of_the_evidence_is_defined_in_the_paper_module() {
    let defined = paper::quotes::all();
    let stray: Vec<&str> = all_quotes()
        .into_iter()
        .filter(|q| !defined.contains(q))
        .map(|q| q.text)
        .collect();
    assert!(stray.is_empty(), "quotes outside paper::quotes: {stray:?}");
}

#[test]
fn every_quote_of_the_evidence_is_in_the_paper() {
    let loaded = paper::load(Path::new(env!("CARGO_MANIFEST_DIR"))).expect("paper readable");
    let Some((path, text)) = loaded else {
        assert!(
            std::env::var_os(paper::PAPER_REQUIRED_ENV).is_none(),
            "{} is set but the paper's text is not found (set {} to its path)",
            paper::PAPER_REQUIRED_ENV,
            paper::PAPER_ENV
        );
        println!("paper text not found: the evidence quotes are not checked");
        return;
    };
    let quotes = all_quotes();
    let bad: Vec<String> = quotes
        .iter()
        .filter_map(|q| check_quote(&text, q).err().map(|e| e.to_string()))
        .collect();
    assert!(
        bad.is_empty(),
        "{} of {} quotes do not match {}:\n{}",
        bad.len(),
        quotes.len(),
        path.display(),
        bad.join("\n")
    );
    assert!(quotes.len() > 50);
}

#[test]
fn the_evidence_serialises_for_the_report() {
    let e = misprints::evidence(&PaperInputs::paper().expect("inputs")).expect("evidence");
    let json = serde_json::to_value(&e).expect("serialise");
    for key in [
        "misprints",
        "classes",
        "conventions",
        "hover_power",
        "drag",
        "inertia",
        "figures",
        "axis_names",
        "residual_speed_wording",
    ] {
        assert!(!json[key].is_null(), "{key}");
    }
    let eq = &json["conventions"]["frames"][1]["equations"];
    let eq19 = eq
        .as_array()
        .and_then(|a| a.iter().find(|e| e["label"] == "Eq 19"))
        .expect("Eq 19 checked");
    assert_eq!(eq19["total"], 3072);
    assert_eq!(eq19["proven_misprint"], false);
    assert!(
        json["misprints"]
            .as_array()
            .is_some_and(|m| m.iter().all(|r| r["class"].is_string()))
    );
    // The old entry point still gives the same records.
    assert_eq!(
        misprints::audit_misprints(&PaperInputs::paper().expect("inputs")),
        e.misprints
    );
}

use super::*;
use std::collections::BTreeSet;
use std::sync::OnceLock;

fn paper() -> &'static Evidence {
    static E: OnceLock<Evidence> = OnceLock::new();
    E.get_or_init(|| evidence(&PaperInputs::paper().expect("paper inputs")).expect("evidence"))
}

fn get(id: &str) -> &'static Misprint {
    paper()
        .misprints
        .iter()
        .find(|m| m.id == id || m.aliases.iter().any(|a| a == id))
        .unwrap_or_else(|| panic!("no record {id}"))
}

#[test]
fn the_table_keeps_every_old_id_once() {
    let ids: Vec<&str> = CHECKS.iter().map(|c| c.id).collect();
    let unique: BTreeSet<&str> = ids.iter().copied().collect();
    assert_eq!(unique.len(), ids.len(), "duplicate ids");
    let aliases: BTreeSet<&str> = CHECKS
        .iter()
        .flat_map(|c| c.aliases.iter().copied())
        .collect();
    assert!(unique.is_disjoint(&aliases));
    for k in 1..=45 {
        let old = format!("E{k}");
        assert!(
            unique.contains(old.as_str()) || aliases.contains(old.as_str()),
            "{old} lost"
        );
    }
    assert_eq!(get("E20").id, "E8");
    assert_eq!(get("E25").id, "E12");
    assert_eq!(get("E26").id, "E12");
    assert_eq!(get("E33").id, "E23");
    let recs = &paper().misprints;
    assert_eq!(recs.len(), CHECKS.len());
    for (spec, m) in CHECKS.iter().zip(recs) {
        assert_eq!(
            (spec.id, spec.equation),
            (m.id.as_str(), m.equation.as_str())
        );
        assert!(m.value.is_finite(), "{} value {}", m.id, m.value);
        assert!(
            !m.detail.is_empty() && !m.class_reason.is_empty(),
            "{}",
            m.id
        );
        assert!(m.summary.starts_with(&format!("{} ({})", m.id, m.equation)));
    }
}

/// The classes and verdicts the computation gives today, with the reason each class
/// follows from (see the module docs).
#[test]
fn classes_and_verdicts() {
    use Class as C;
    use Verdict as V;
    let expected: [(&str, C, V); 41] = [
        ("E1", C::Misprint, V::Misprint),
        ("E2", C::Misprint, V::Misprint),
        ("E3", C::Misprint, V::Misprint),
        ("E4", C::Misprint, V::Misprint),
        ("E5", C::Misprint, V::Misprint),
        ("E6", C::ExtractionArtefact, V::CannotEvaluateAsPrinted),
        ("E7", C::Misprint, V::Misprint),
        ("E8", C::Misprint, V::Misprint),
        ("E9", C::Misprint, V::Misprint),
        ("E10", C::Misprint, V::Misprint),
        ("E11", C::ExtractionArtefact, V::CannotEvaluateAsPrinted),
        ("E12", C::Misprint, V::Misprint),
        ("E13", C::Misprint, V::Misprint),
        ("E14", C::ParameterPlausibility, V::Misprint),
        ("E15", C::ParameterPlausibility, V::Misprint),
        ("E16", C::Misprint, V::Misprint),
        ("E17", C::Misprint, V::Misprint),
        ("E18", C::Misprint, V::Misprint),
        ("E19", C::Consistent, V::Consistent),
        ("E21", C::Misprint, V::Misprint),
        ("E22", C::Misprint, V::Misprint),
        ("E23", C::ParameterPlausibility, V::Misprint),
        ("E24", C::Consistent, V::Consistent),
        ("E27", C::Consistent, V::Consistent),
        ("E28", C::Consistent, V::Consistent),
        ("E29", C::AmbiguousNotation, V::Misprint),
        ("E30", C::Consistent, V::Consistent),
        ("E31", C::Consistent, V::Consistent),
        ("E32", C::AmbiguousNotation, V::Consistent),
        ("E34", C::Misprint, V::Misprint),
        ("E35", C::ParameterPlausibility, V::Misprint),
        ("E36", C::ParameterPlausibility, V::Misprint),
        ("E37", C::Misprint, V::Misprint),
        ("E38", C::Misprint, V::Misprint),
        ("E39", C::Misprint, V::Misprint),
        ("E40", C::Omission, V::Misprint),
        ("E41", C::ClaimWording, V::Misprint),
        ("E42", C::Misprint, V::Misprint),
        ("E43", C::Misprint, V::Misprint),
        ("E44", C::Misprint, V::Misprint),
        ("E45", C::Misprint, V::Misprint),
    ];
    assert_eq!(paper().misprints.len(), expected.len());
    for (id, class, verdict) in expected {
        let m = get(id);
        assert_eq!((m.class, m.verdict), (class, verdict), "{id}: {}", m.detail);
    }
    let c = &paper().classes;
    assert_eq!(c.total, 41);
    let counts: Vec<usize> = Class::ALL.iter().map(|&k| c.of(k)).collect();
    assert_eq!(counts, [24, 2, 5, 2, 1, 1, 6]);
    assert_eq!(
        c.line(),
        "41 entries: 24 misprint, 2 extraction-artefact, 5 parameter-plausibility, 2 ambiguous-notation, 1 omission, 1 claim-wording, 6 consistent"
    );
}

/// No two entries rest on the same printed entry and the same check: their places in
/// the paper, their checks and (where they quote) their passages all differ.
#[test]
fn no_two_entries_rest_on_the_same_evidence() {
    let recs = &paper().misprints;
    for (i, a) in recs.iter().enumerate() {
        for b in &recs[i + 1..] {
            assert_ne!(a.equation, b.equation, "{} and {}", a.id, b.id);
            assert_ne!(a.check, b.check, "{} and {}", a.id, b.id);
            if !a.quotes.is_empty() {
                assert_ne!(a.quotes, b.quotes, "{} and {}", a.id, b.id);
            }
        }
    }
}

/// The checks that moved apart rest on different numbers: Eq 13's third row and
/// Eq 14's (3,2) entry; Eqs 40–41's coefficients and the arm factor's units; Table 1
/// against 180 W and K_h against K_f.
#[test]
fn split_entries_have_their_own_numbers() {
    assert_ne!(get("E2").value, get("E16").value);
    assert!(get("E2").value > 1e-2 && get("E16").value > 1e-2);
    assert_eq!(get("E34").value, 6.0);
    assert!(get("E12").value > 1e-2);
    assert!(!get("E14").class_reason.contains("single out"));
    assert!(get("E23").detail.contains("figure of merit"));
}

/// The new text entries on their own evidence: two angle symbols named differently,
/// a left-handed Earth frame against a right-handed body frame, six wrong equation
/// references, and Eq 31 the drag law.
#[test]
fn the_text_entries_count_what_they_say() {
    assert_eq!(get("E42").value, 2.0);
    assert_eq!(get("E43").value, -1.0);
    assert_eq!(get("E44").value, 6.0);
    assert_eq!(get("E45").value, 1.0);
    assert!(
        get("E44").detail.contains("Equation 7"),
        "{}",
        get("E44").detail
    );
}

#[test]
fn a_verdict_driven_check_never_leaves_its_result_open() {
    for (spec, m) in CHECKS.iter().zip(&paper().misprints) {
        if spec.class == ClassRule::FromVerdict {
            assert_ne!(m.verdict, Verdict::CannotEvaluateAsPrinted, "{}", m.id);
        }
    }
}

#[test]
fn residual_type_values_are_far_from_the_tolerance() {
    for id in ["E1", "E2", "E13", "E16", "E12"] {
        let m = get(id);
        if m.verdict == Verdict::Misprint && m.id != "E13" {
            assert!(m.value > 1e-2, "{id}");
        }
    }
    for id in ["E24", "E31"] {
        assert!(get(id).value < 1e-12, "{id}");
    }
    assert_eq!(get("E3").value, 1.0);
    assert_eq!(get("E10").value, 2.0);
    assert_eq!(get("E6").value, 5.0);
    let p = PaperInputs::paper().unwrap();
    assert!(
        (get("E14").value
            - (crate::closed_form::hover_power_of(p.weight(), 4, p.kf, p.kh) - 180.0))
            .abs()
            < 1e-9
    );
    assert!((get("E23").value - p.kh / p.kf).abs() < 1e-15);
}

#[test]
fn convention_classes_come_from_the_search() {
    let s = &paper().conventions;
    let cross = s.frame(Frame::Cross).unwrap();
    use crate::conventions::EquationId::*;
    assert_eq!(cross.joint(Eq18, Eq19), Some(0));
    assert_eq!(get("E4").value, 0.0);
    assert_eq!(get("E5").value as usize, cross.joint(Eq21, Eq22).unwrap());
    assert!(get("E4").class_reason.contains("none of the 3072"));
}

#[test]
fn a_failed_search_is_reported_not_panicked() {
    let mut bad = PaperInputs::paper().unwrap();
    bad.arm_length = -1.0;
    assert!(evidence(&bad).is_err());
    let recs = audit_misprints(&bad);
    let e4 = recs.iter().find(|m| m.id == "E4").unwrap();
    assert_eq!(e4.verdict, Verdict::CannotEvaluateAsPrinted);
    assert!(e4.detail.contains("could not run"), "{}", e4.detail);
}

#[test]
fn records_serialize_with_class_and_aliases() {
    let json = serde_json::to_value(paper()).expect("serialize");
    let m = &json["misprints"];
    assert_eq!(m[0]["id"], "E1");
    assert_eq!(m[0]["class"], "misprint");
    assert_eq!(m[0]["verdict"], "misprint");
    let e8 = m
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "E8")
        .unwrap();
    assert_eq!(e8["aliases"], serde_json::json!(["E20"]));
    assert_eq!(
        json["classes"]["per_class"][1]["class"],
        "extraction-artefact"
    );
    assert_eq!(json["hover_power"]["likely_error"], "kh");
    assert!(
        json["conventions"]["frames"]
            .as_array()
            .is_some_and(|f| f.len() == 2)
    );
    let s = serde_json::to_string(&Verdict::CannotEvaluateAsPrinted).unwrap();
    assert_eq!(s, "\"cannot_evaluate_as_printed\"");
}

#[test]
fn quoted_numbers_are_the_ones_used() {
    use quotes_for_test::*;
    let p = PaperInputs::paper().unwrap();
    let has = |q: &Quote, x: f64| q.text.contains(&format!("{x}"));
    assert!(has(&EFFECTIVE_AREAS, EFFECTIVE_AREA_CROSS_M2));
    assert!(has(&EFFECTIVE_AREAS, EFFECTIVE_AREA_PLUS_M2));
    for x in p.inertia_plus {
        assert!(has(&TABLE2_PLUS, x), "{x}");
    }
    for x in p.inertia_cross {
        assert!(has(&TABLE2_CROSS, x), "{x}");
    }
    assert!(
        TABLE1_KD_PLUS
            .text
            .contains(&format!("{:.4}", Frame::Plus.paper_params().drag[0]))
    );
    assert!(
        TABLE1_KD_CROSS
            .text
            .contains(&format!("{:.4}", Frame::Cross.paper_params().drag[0]))
    );
    assert!(TABLE1_KH.text.contains("1.3858") && (p.kh - 1.3858e-6).abs() < 1e-18);
    assert!(TABLE1_KF.text.contains("1.3328") && (p.kf - 1.3328e-5).abs() < 1e-18);
    assert!(has(&TABLE1_JR, p.jr));
    assert!(
        HOVER_180_W
            .text
            .contains(&format!("{PAPER_HOVER_POWER_W} Watts"))
    );
}

/// The quote constants, for the test above.
mod quotes_for_test {
    pub use crate::paper::quotes::*;
}

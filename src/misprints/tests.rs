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

/// The pairs of records that rest on the same evidence: the same place in the paper,
/// the same printed rendering, the same check, or (where they quote) the same passages.
/// Merged ids are aliases of one record, so they never pair.
fn shared_evidence(recs: &[Misprint]) -> Vec<String> {
    let mut out = Vec::new();
    for (i, a) in recs.iter().enumerate() {
        for b in &recs[i + 1..] {
            let same = [
                ("equation", a.equation == b.equation),
                ("printed", a.printed == b.printed),
                ("check", a.check == b.check),
                ("quotes", !a.quotes.is_empty() && a.quotes == b.quotes),
            ];
            for (what, _) in same.iter().filter(|(_, s)| *s) {
                out.push(format!("{} and {}: same {what}", a.id, b.id));
            }
        }
    }
    out
}

/// No two entries rest on the same printed entry and the same check: their places in
/// the paper, their printed renderings, their checks and (where they quote) their
/// passages all differ. Must-fail: a copy of a record under another id is found.
#[test]
fn no_two_entries_rest_on_the_same_evidence() {
    let recs = &paper().misprints;
    assert_eq!(shared_evidence(recs), Vec::<String>::new());
    let mut doubled = recs.clone();
    let mut copy = get("E2").clone();
    copy.id = "E99".into();
    doubled.push(copy);
    let found = shared_evidence(&doubled);
    assert!(
        found.contains(&"E2 and E99: same printed".to_string())
            && found.contains(&"E2 and E99: same check".to_string()),
        "{found:?}"
    );
}

/// Every record shows a printed form defined in `src/paper/`, and every rendering there
/// is shown by a record (as its printed form, or as the consistent form it is checked
/// against): none is defined twice, none is left over.
#[test]
fn every_printed_form_is_a_rendering_of_the_paper_module() {
    let renderings: Vec<String> = crate::paper::printed::renderings()
        .iter()
        .map(|r| r.text().to_string())
        .collect();
    let unique: BTreeSet<&String> = renderings.iter().collect();
    assert_eq!(unique.len(), renderings.len(), "a rendering defined twice");
    let recs = &paper().misprints;
    for m in recs {
        assert!(renderings.contains(&m.printed), "{}: {:?}", m.id, m.printed);
    }
    for r in &renderings {
        assert!(
            recs.iter().any(|m| &m.printed == r || &m.consistent == r),
            "unused rendering {r:?}"
        );
    }
}

/// Every record's class follows from its own evidence, computed here again from the
/// typed results it rests on, not from the table of expected classes above: a match
/// over every class, so a new class cannot be added without its test.
#[test]
fn every_class_rests_on_its_own_evidence() {
    use crate::conventions::{EquationId, Origin};
    use crate::paper::{printed, tables};
    let ev = paper();
    let table_quotes: Vec<Quote> = tables::all().iter().map(|p| p.quote).collect();
    let units = printed::printed_equation_units();
    let unit_terms = |id: &str| -> Vec<String> {
        units
            .iter()
            .find(|c| c.id == id)
            .map(|c| c.rhs_terms.iter().map(|(t, _)| t.clone()).collect())
            .unwrap_or_default()
    };
    for m in &ev.misprints {
        let id = m.id.as_str();
        match m.class {
            // Wrong under every convention: the check's own verdict says so.
            Class::Misprint => assert_eq!(m.verdict, Verdict::Misprint, "{id}"),
            // A control: its check passes.
            Class::Consistent => assert_eq!(m.verdict, Verdict::Consistent, "{id}"),
            // A value, not an equation: the record quotes a printed value of the tables.
            Class::ParameterPlausibility => assert!(
                m.quotes.iter().any(|q| table_quotes.contains(q)),
                "{id} quotes no table value"
            ),
            // Not evaluable as printed, and evaluable once an artefact is undone.
            Class::ExtractionArtefact => {
                assert_eq!(m.verdict, Verdict::CannotEvaluateAsPrinted, "{id}");
                let undone = match id {
                    "E6" => ev
                        .conventions
                        .frame(Frame::Cross)
                        .and_then(|f| f.equation(EquationId::Eq23))
                        .is_some_and(|e| {
                            e.readings.iter().any(|r| {
                                matches!(r.origin, Origin::Artefact(_)) && r.shape_problem.is_none()
                            })
                        }),
                    // Eq 38: ψ̈ repeated; with the repeat dropped the acceleration has a
                    // row per axis.
                    "E11" => {
                        let a = printed::EQ38_PRINTED_ACCELERATION;
                        let distinct: BTreeSet<&str> = a.iter().copied().collect();
                        a.len() == 4 && distinct.len() == 3
                    }
                    other => panic!("no artefact evidence for {other}"),
                };
                assert!(
                    undone,
                    "{id}: no evaluable reading with the artefact undone"
                );
            }
            // More than one reading, evaluated: the rotor-order sentence's layout
            // readings, and K_d ṙ² as a magnitude (dissipating) or a component square
            // (not).
            Class::AmbiguousNotation => {
                let readings = match id {
                    "E29" => ev
                        .conventions
                        .frame(Frame::Plus)
                        .and_then(|f| f.equation(crate::conventions::EquationId::OrderSentence))
                        .map_or(0, |e| e.readings.len()),
                    "E32" => {
                        let v = Vector3::from(TEST_VELOCITY);
                        let magnitude = (-v * v.norm()).dot(&v);
                        let literal = (-eq36_printed_drag(1.0, &v)).dot(&v);
                        usize::from(magnitude <= 0.0) + usize::from(literal > 0.0)
                    }
                    other => panic!("no readings for {other}"),
                };
                assert!(readings >= 2, "{id}: {readings} readings");
            }
            // Introduced and never modelled: Eq 4 has M_d, its substitution Eq 38 and
            // Eqs 39–41 have no term for it.
            Class::Omission => {
                assert!(
                    !substituted_terms_missing(&evidence::EQ4_TERMS, &evidence::EQ38_TERMS)
                        .is_empty(),
                    "{id}"
                );
                assert!(unit_terms("Eq 4").iter().any(|t| t == "M_d"), "{id}");
                for eq in ["Eq 38", "Eq 39", "Eq 40", "Eq 41"] {
                    assert!(!unit_terms(eq).iter().any(|t| t.contains("M_d")), "{eq}");
                }
            }
            // The paper's words about its own result: the record quotes a claim the
            // audit tests, and the model's Ω_r disagrees with one of its words (the
            // cross frame's is not small in yaw).
            Class::ClaimWording => {
                assert!(
                    m.quotes
                        .contains(&crate::paper::quotes::claims::PLUS_INSTABILITY)
                );
                let w = &ev.residual_speed_wording;
                assert!(w.cross_largest > CONSISTENCY_TOLERANCE, "{id}");
                assert!(w.cross_largest >= w.plus_tilt_largest, "{id}");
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

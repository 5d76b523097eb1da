use super::*;
use std::sync::OnceLock;

fn paper() -> &'static ConventionSearch {
    static S: OnceLock<ConventionSearch> = OnceLock::new();
    S.get_or_init(|| search(&Constants::paper()).expect("the paper's constants are valid"))
}

fn count(frame: Frame, id: EquationId) -> usize {
    paper()
        .frame(frame)
        .and_then(|f| f.equation(id))
        .map(|e| e.consistent)
        .expect("checked")
}

fn disjoint(frame: Frame, a: EquationId, b: EquationId) -> bool {
    paper().frame(frame).and_then(|f| f.joint(a, b)) == Some(0)
}

/// Counts derived by hand from the symmetries of the labelling space.
#[test]
fn counts_match_their_hand_derivations() {
    use EquationId::*;
    for frame in Frame::QUADS {
        // Ω_r fixes z_s s_i for every rotor: numbering, y and hub free, and for each z
        // one spin assignment: 24 × 2 × 2 × 2.
        assert_eq!(count(frame, Eq10), 24 * 2 * 2 * 2);
        // The spins fixed, everything else free: 24 × 4 × 2.
        assert_eq!(count(frame, SpinSentence), 24 * 4 * 2);
    }
    // Full B: the roll and pitch rows fix each rotor's place up to the mirror (2), the
    // yaw row fixes the spins for each of the 4 (z, hub) choices: 2 × 4.
    for (frame, id) in [
        (Frame::Cross, Eq21),
        (Frame::Cross, Eq22),
        (Frame::Plus, Eq27),
        (Frame::Plus, Eq29),
    ] {
        assert_eq!(count(frame, id), 8, "{}", id.label());
    }
    // Cross roll row alone: rotors 1, 2 on the right (2 orders), 3, 4 on the left (2),
    // spins and conventions free: 4 × 16 × 8.
    assert_eq!(count(Frame::Cross, Eq18), 4 * 16 * 8);
    // Plus roll row: rotor 2 right, 4 left, 1 and 3 front and back in either order.
    assert_eq!(count(Frame::Plus, Eq24), 2 * 16 * 8);
    // Yaw row: spins fixed by (z, hub), numbering free: 24 × 2 (y) × 4.
    assert_eq!(count(Frame::Plus, Eq26), 24 * 2 * 4);
    assert_eq!(count(Frame::Cross, Eq20), 24 * 2 * 4);
    // Plus roll recipe: 1 right, 3 left, s1 = s3 (no yaw): 2 numberings × 2 × 4 × 8.
    assert_eq!(count(Frame::Plus, RollRecipe), 2 * 2 * 4 * 8);
}

#[test]
fn proven_misprints_and_contradictions() {
    use EquationId::*;
    let s = paper();
    assert_eq!(s.proven_misprints(), vec![("plus", "Eq 30")]);
    for (frame, a, b) in [
        (Frame::Cross, Eq18, Eq19),
        (Frame::Cross, Eq21, Eq22),
        (Frame::Cross, Eq22, Eq23),
        (Frame::Plus, Eq25, Eq29),
        (Frame::Plus, Eq27, Eq29),
        (Frame::Plus, Eq24, RollRecipe),
    ] {
        assert!(disjoint(frame, a, b), "{} / {}", a.label(), b.label());
    }
    for (frame, a, b) in [
        (Frame::Cross, Eq19, Eq22),
        (Frame::Cross, Eq21, Eq23),
        (Frame::Cross, Eq21, RollRecipe),
        (Frame::Plus, Eq24, Eq29),
    ] {
        assert!(!disjoint(frame, a, b), "{} / {}", a.label(), b.label());
    }
}

#[test]
fn artefact_readings_and_repairs() {
    let s = paper();
    let cross = s.frame(Frame::Cross).unwrap();
    let eq23 = cross.equation(EquationId::Eq23).unwrap();
    let good: Vec<&str> = eq23
        .readings
        .iter()
        .filter(|r| r.consistent > 0)
        .map(|r| r.name.as_str())
        .collect();
    assert_eq!(
        good,
        ["row 1 completed as (1/K_f, −√2/(L K_f), −√2/(L K_f), 1/K_H), printed row 4 dropped"]
    );
    assert_eq!(eq23.set(), cross.equation(EquationId::Eq21).unwrap().set());
    assert!(eq23.readings[0].shape_problem.is_some());
    let plus = s.frame(Frame::Plus).unwrap();
    let eq30 = plus.equation(EquationId::Eq30).unwrap();
    assert!(eq30.proven_misprint && eq30.evaluable);
    let repair = eq30.readings.last().unwrap();
    assert!(!repair.origin.counts());
    assert_eq!((repair.consistent, repair.up_to_column_gains), (0, Some(8)));
}

#[test]
fn the_crate_conventions_are_among_the_best() {
    for f in &paper().frames {
        assert!(f.crate_among_best, "{}", f.frame);
        assert_eq!(f.crate_convention.satisfied, f.best_satisfied);
        // The best labellings are the crate's and its mirror image.
        assert_eq!(f.best.len(), 2, "{}", f.frame);
    }
    let cross = paper().frame(Frame::Cross).unwrap();
    assert_eq!(cross.crate_convention.violated, ["Eq 19", "Eq 22"]);
}

#[test]
fn a_hand_made_contradiction_is_found() {
    use Component::{Pitch, Roll};
    let c = Constants::paper();
    let row = |component, coefficients| Statement::Rows {
        rows: vec![PrintedRow {
            component,
            coefficients,
        }],
    };
    // The same pattern cannot be both the roll and the pitch row.
    let a = consistent_set(Frame::Cross, &row(Roll, [-1, -1, 1, 1]), &c).unwrap();
    let b = consistent_set(Frame::Cross, &row(Pitch, [-1, -1, 1, 1]), &c).unwrap();
    assert!(!a.is_empty() && !b.is_empty());
    assert!(a.intersection(&b).is_empty());
    // A roll row whose coefficients do not sum to zero is never consistent.
    assert!(
        consistent_set(Frame::Plus, &row(Roll, [1, 0, 0, 1]), &c)
            .unwrap()
            .is_empty()
    );
    assert!(consistent_set(Frame::HexaPlus, &row(Roll, [1, 0, 0, 1]), &c).is_err());
}

#[test]
fn results_serialize() {
    let json = serde_json::to_value(paper()).unwrap();
    let f = &json["frames"][0];
    assert_eq!(f["frame"], "plus");
    assert_eq!(f["labellings"], 3072);
    assert_eq!(f["equations"][0]["id"], "Eq10");
    assert_eq!(f["equations"][0]["label"], "Eq 10");
    assert_eq!(
        f["equations"][0]["readings"][0]["origin"]["kind"],
        "as-printed"
    );
    assert_eq!(
        f["crate_convention"]["labelling"]["y_axis"],
        serde_json::json!("left")
    );
}

#[test]
fn summary_lines_carry_the_numbers() {
    let lines = paper().summary_lines();
    assert_eq!(lines.len(), 2);
    assert!(
        lines[0].starts_with("plus: at most 7 of 12"),
        "{}",
        lines[0]
    );
    assert!(lines[0].contains("consistent under no labelling: Eq 30"));
    assert!(lines[1].contains("Eq 18 / Eq 19"), "{}", lines[1]);
}

/// The reading rule, alike for both printed mixers: neither can be evaluated as
/// printed; Eq 23 holds exactly under 8 labellings once its artefacts are undone,
/// Eq 30 under none (an entry no labelling explains), and the sign structures of both
/// hold under 8, half of them right-handed; the same four repairs are tried on both.
#[test]
fn the_reading_rule_treats_both_mixers_alike() {
    let s = paper();
    let eq23 = s
        .frame(Frame::Cross)
        .and_then(|f| f.equation(EquationId::Eq23))
        .unwrap();
    let eq30 = s
        .frame(Frame::Plus)
        .and_then(|f| f.equation(EquationId::Eq30))
        .unwrap();
    assert_eq!((eq23.as_printed, eq30.as_printed), (None, None));
    assert_eq!((eq23.consistent, eq30.consistent), (8, 0));
    let counts = |e: &EquationResult| {
        let h = e.sign_structure;
        (h.total, h.right_handed, h.left_handed)
    };
    assert_eq!(counts(eq23), (8, 4, 4));
    assert_eq!(counts(eq30), (8, 4, 4));
    let places = |e: &EquationResult| e.repairs.iter().map(|r| r.places).collect::<Vec<_>>();
    assert_eq!(places(eq23), [1, 1, 0, 0]);
    assert_eq!(places(eq30), [1, 0, 1, 1]);
    let names = |e: &EquationResult| e.repairs.iter().map(|r| r.repair).collect::<Vec<_>>();
    assert_eq!(names(eq23), names(eq30));
}

/// The contradicting pairs come from the same rule, Eq 30 included: its sign
/// structure holds with Eq 29's rows and, like them, contradicts Eq 25's and Eq 27's.
#[test]
fn contradicting_pairs_include_the_plus_mixer() {
    let plus = paper().frame(Frame::Plus).unwrap();
    let pairs: Vec<String> = plus
        .disjoint_pairs
        .iter()
        .map(|p| format!("{} / {}", p.a, p.b))
        .collect();
    assert!(pairs.contains(&"Eq 25 / Eq 29".to_string()), "{pairs:?}");
    for pair in ["Eq 25 / Eq 30", "Eq 27 / Eq 30", "Eq 27 / Eq 29"] {
        assert!(pairs.contains(&pair.to_string()), "{pair}: {pairs:?}");
    }
    assert!(!pairs.contains(&"Eq 29 / Eq 30".to_string()), "{pairs:?}");
    for e in &plus.equations {
        let h = e.sign_structure;
        assert_eq!(h.right_handed + h.left_handed, h.total, "{}", e.label);
        assert!(e.sign_set().len() >= e.set().len(), "{}", e.label);
    }
}

/// The handed counts split each count without loss.
#[test]
fn consistent_counts_split_into_right_and_left_handed() {
    for f in &paper().frames {
        for e in &f.equations {
            let h = e.consistent_handed;
            assert_eq!(h.total, e.consistent, "{}", e.label);
            assert_eq!(h.right_handed + h.left_handed, h.total, "{}", e.label);
            let s = e.sign_structure;
            assert_eq!(s.right_handed + s.left_handed, s.total, "{}", e.label);
        }
    }
}

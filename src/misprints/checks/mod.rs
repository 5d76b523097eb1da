//! The table of checks and the check functions, by subject.

mod kinematics;
mod mixers;
mod parameters;
mod rotation;
mod text;
mod translation;

use super::evidence::{DRAG_AIR_DENSITY, paper_drag_cases};
use super::{CheckSpec, Class, ClassRule, Context, DragCoefficients, Finding, drag_coefficients};

const fn row(
    id: &'static str,
    aliases: &'static [&'static str],
    equation: &'static str,
    class: ClassRule,
    run: fn(&Context) -> Finding,
) -> CheckSpec {
    CheckSpec {
        id,
        aliases,
        equation,
        class,
        run,
    }
}

use ClassRule::{Fixed, FromVerdict};
const ARTEFACT: ClassRule = Fixed(Class::ExtractionArtefact);
const PARAMETER: ClassRule = Fixed(Class::ParameterPlausibility);
const NOTATION: ClassRule = Fixed(Class::AmbiguousNotation);
const OMISSION: ClassRule = Fixed(Class::Omission);
const CLAIM_WORDING: ClassRule = Fixed(Class::ClaimWording);

/// Every check: id, merged ids, equation, class rule, function.
pub(super) const TABLE: &[CheckSpec] = &[
    row(
        "E1",
        &[],
        "Eq 3",
        FromVerdict,
        kinematics::eq3_orthogonality,
    ),
    row("E2", &[], "Eq 13 (row 3)", FromVerdict, kinematics::eq13_t),
    row("E3", &[], "Eq 9", FromVerdict, rotation::eq9_units),
    row("E4", &[], "Eq 19", FromVerdict, mixers::eq19_against_eq18),
    row("E5", &[], "Eq 22", FromVerdict, mixers::eq22_against_eq21),
    row("E6", &[], "Eq 23", ARTEFACT, mixers::eq23_shape),
    row("E7", &[], "Eq 29", FromVerdict, mixers::eq29_against_eq27),
    row("E8", &["E20"], "Eq 30", FromVerdict, mixers::eq30_inverse),
    row(
        "E9",
        &[],
        "Results text (plus roll)",
        FromVerdict,
        mixers::plus_roll_recipe,
    ),
    row(
        "E10",
        &[],
        "Eq 42 (K_d ṙ with Table 1's unit)",
        FromVerdict,
        translation::drag_units,
    ),
    row("E11", &[], "Eq 38 (shape)", ARTEFACT, rotation::eq38_shape),
    row(
        "E12",
        &["E25", "E26"],
        "Eqs 40–41 (coefficients)",
        FromVerdict,
        rotation::eqs39_41,
    ),
    row("E13", &[], "Eq 43", FromVerdict, translation::eq43_y_row),
    row(
        "E14",
        &[],
        "Fig. 17 / Table 1 / Eq 47",
        PARAMETER,
        parameters::hover_power_gap,
    ),
    row(
        "E15",
        &[],
        "Table 1 (J_r)",
        PARAMETER,
        parameters::rotor_inertia,
    ),
    row(
        "E16",
        &[],
        "Eq 14 (entry 3,2)",
        FromVerdict,
        kinematics::eq14_tinv,
    ),
    row(
        "E17",
        &[],
        "Eq 12",
        FromVerdict,
        kinematics::eq12_dropped_term,
    ),
    row(
        "E18",
        &[],
        "Eqs 2–3 (labels), Eq 35",
        FromVerdict,
        kinematics::rotation_labels,
    ),
    row(
        "E19",
        &[],
        "Eq 23 (artefact reading)",
        FromVerdict,
        mixers::eq23_artefact_reading,
    ),
    row("E21", &[], "Eq 45", FromVerdict, translation::eq45),
    row("E22", &[], "Eq 46", FromVerdict, translation::eq46),
    row(
        "E23",
        &["E33"],
        "Table 1 (K_h against K_f)",
        PARAMETER,
        parameters::kh_over_kf,
    ),
    row(
        "E24",
        &[],
        "Eq 39 (without l)",
        FromVerdict,
        rotation::eq39_without_l,
    ),
    row(
        "E27",
        &[],
        "Eqs 18, 20, 21",
        FromVerdict,
        mixers::cross_moment_rows,
    ),
    row(
        "E28",
        &[],
        "Eqs 24–27",
        FromVerdict,
        mixers::plus_moment_rows,
    ),
    row(
        "E29",
        &[],
        "Section 2.1 (rotor order)",
        NOTATION,
        mixers::order_sentence,
    ),
    row(
        "E30",
        &[],
        "Results text (cross roll)",
        FromVerdict,
        mixers::cross_roll_recipe,
    ),
    row(
        "E31",
        &[],
        "Eq 43 (x, z rows), Eq 44",
        FromVerdict,
        translation::eq43_x_z,
    ),
    row(
        "E32",
        &[],
        "Eqs 35–36",
        NOTATION,
        translation::drag_square_notation,
    ),
    row(
        "E34",
        &[],
        "Eqs 38–41 (input terms)",
        FromVerdict,
        rotation::eq38_right_side,
    ),
    row(
        "E35",
        &[],
        "Eq 37 / Table 1 (K_d)",
        PARAMETER,
        parameters::drag_coefficient,
    ),
    row("E36", &[], "Table 2", PARAMETER, parameters::inertia_turn),
    row(
        "E37",
        &[],
        "Results text (figure references)",
        FromVerdict,
        text::figure_references,
    ),
    row("E38", &[], "Eq 19 (text)", FromVerdict, text::axis_names),
    row("E39", &[], "Eq 4 (J W)", FromVerdict, rotation::eq4_w_dot),
    row(
        "E40",
        &[],
        "Eq 4 / Eq 38 (M_d)",
        OMISSION,
        rotation::drag_moment_dropped,
    ),
    row(
        "E41",
        &[],
        "Abstract / Conclusion (Ω_r)",
        CLAIM_WORDING,
        text::residual_speed_words,
    ),
    row(
        "E42",
        &[],
        "Eq 3 legend / Nomenclature",
        FromVerdict,
        text::angle_names,
    ),
    row(
        "E43",
        &[],
        "Section 2.1 (Earth frame)",
        FromVerdict,
        text::earth_frame_handedness,
    ),
    row(
        "E44",
        &[],
        "Equation references",
        FromVerdict,
        text::equation_references,
    ),
    row(
        "E45",
        &[],
        "Eq 31 (heading)",
        FromVerdict,
        text::eq31_heading,
    ),
];

/// Eq 37 with Table 1's K_d and the Results text's areas.
pub(super) fn paper_drag() -> DragCoefficients {
    drag_coefficients(DRAG_AIR_DENSITY, &paper_drag_cases())
}

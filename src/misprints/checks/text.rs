//! The text: figure and equation references, axis and angle names, the Earth frame's
//! handedness, Eq 31's heading, and the words for the residual speed.

use crate::frame::Frame;
use crate::misprints::{
    CONSISTENCY_TOLERANCE, Context, Finding, Motion, axis_names as check_axes, check_citations,
    misprint_if, paper_axis_namings, paper_captions, residual_speed_wording, results_citations,
};
use crate::paper::Quote;
use crate::paper::printed::{
    BODY_AXES, EARTH_AXES, EQ3_LEGEND_NAMES, EQUATION_REFERENCES, EquationKind, EquationReference,
    NEWTON_TERM, NOMENCLATURE_NAMES, NOMENCLATURE_RENDERING, PITCH_AXIS_RENDERING, equation_kind,
    handedness, printed_equation_units,
};
use crate::paper::printed::{
    EQ3_LEGEND_RENDERING, EQ19_AXIS_RENDERING, EQ31_HEADING_RENDERING, EQUATION_NUMBERS_RENDERING,
    FIGURE_NUMBERS_RENDERING, FRAME_AXES_RENDERING, RESIDUAL_SPEED_WORDS_RENDERING,
};
use crate::paper::quotes::{self, text};

/// E37: the Results text's citations that point at the wrong figure.
pub(super) fn figure_references(_: &Context) -> Finding {
    let captions = paper_captions();
    let r = check_citations(&captions, &results_citations());
    let caption = |n: u8| {
        captions
            .iter()
            .find(|c| c.figure == n)
            .map_or("no caption".to_string(), |c| c.quote.display())
    };
    let wrong: Vec<String> = r
        .citations
        .iter()
        .filter(|c| !c.right)
        .map(|c| {
            let figs: Vec<String> = c
                .wrong_figures
                .iter()
                .map(|&n| format!("'{}'", caption(n)))
                .collect();
            let unmet = if c.unmet.is_empty() {
                String::new()
            } else {
                let needs: Vec<String> = c.unmet.iter().map(|n| n.describe()).collect();
                format!("; none of them shows {}", needs.join(" or "))
            };
            format!(
                "\"{}\" cites figures {:?}: {}{unmet}",
                c.citation.quote.display(),
                c.citation.cited,
                if figs.is_empty() {
                    "each fits".to_string()
                } else {
                    format!("wrong: {}", figs.join(", "))
                }
            )
        })
        .collect();
    let mut quotes: Vec<Quote> = r
        .citations
        .iter()
        .filter(|c| !c.right)
        .map(|c| c.citation.quote)
        .collect();
    quotes.extend(captions.iter().map(|c| c.quote));
    Finding::new(
        &FIGURE_NUMBERS_RENDERING,
        [
                        "each cited figure shows what its sentence says (by its caption)",
            "citations of the Results text that point at a wrong figure",
        ],
        r.wrong as f64,
        misprint_if(r.wrong > 0),
        format!(
            "{} of {} citations point at a wrong figure: {}.",
            r.wrong,
            r.citations.len(),
            wrong.join(" ")
        ),
        format!(
            "{} of the {} figure references of the Results text point at figures whose captions show something else",
            r.wrong,
            r.citations.len()
        ),
    )
    .quoting(&quotes)
}

/// E38: the text above Eq 19 names the X axis for the pitching moment.
pub(super) fn axis_names(_: &Context) -> Finding {
    let a = check_axes(&paper_axis_namings());
    let wrong: Vec<String> = a
        .wrong
        .iter()
        .map(|n| {
            format!(
                "\"{}\" ({}: {:?} about {:?}, which is the axis of {:?})",
                n.quote.display(),
                n.frame,
                n.motion,
                n.named,
                [Motion::Roll, Motion::Pitch, Motion::Yaw]
                    .into_iter()
                    .find(|m| m.axis() == n.named)
                    .unwrap_or(n.motion)
            )
        })
        .collect();
    let mut quotes: Vec<Quote> = a.wrong.iter().map(|n| n.quote).collect();
    quotes.push(a.axes);
    Finding::new(
        &EQ19_AXIS_RENDERING,
        [
                        PITCH_AXIS_RENDERING.text(),
            "sentences naming an axis that is not their moment's",
        ],
        a.wrong.len() as f64,
        misprint_if(!a.wrong.is_empty()),
        format!(
            "{} of {} namings are wrong: {}. The cross section names X for both roll and pitch.",
            a.wrong.len(),
            a.namings.len(),
            wrong.join("; ")
        ),
        format!(
            "{} sentence names the roll axis for the pitching moment, against the paper's own axes and its plus section",
            a.wrong.len()
        ),
    )
    .quoting(&quotes)
}

/// E41: the abstract calls the cross frame's Ω_r small, the conclusion absent.
pub(super) fn residual_speed_words(ctx: &Context) -> Finding {
    let w = residual_speed_wording(ctx.inputs);
    let of = |frame: Frame, motion: Motion| {
        w.cases
            .iter()
            .find(|c| c.frame == frame && c.motion == motion)
            .map_or(f64::NAN, |c| c.omega_r)
    };
    let cross_tilt = of(Frame::Cross, Motion::Roll)
        .abs()
        .max(of(Frame::Cross, Motion::Pitch).abs());
    Finding::new(
        &RESIDUAL_SPEED_WORDS_RENDERING,
        [
                        "the cross frame's Ω_r is exactly 0 for a pure roll or pitch command and as large as the plus frame's for a yaw command",
            "the cross frame's largest |Ω_r| over the first command of the 45° steps, rad/s",
        ],
        w.cross_largest,
        misprint_if(w.cross_largest > CONSISTENCY_TOLERANCE),
        format!(
            "At the first instant of the 45° steps (hover collective plus K_p × 45°): cross Ω_r = {:.2e} (roll), {:.2e} (pitch), {:.2} rad/s (yaw); plus Ω_r = {:.3} (roll), {:.3} (pitch), {:.2} rad/s (yaw). 'Absent' holds for the cross frame's pure roll and pitch only; in yaw both frames make the same Ω_r, {:.0} times the plus frame's in its tilt steps.",
            of(Frame::Cross, Motion::Roll),
            of(Frame::Cross, Motion::Pitch),
            of(Frame::Cross, Motion::Yaw),
            of(Frame::Plus, Motion::Roll),
            of(Frame::Plus, Motion::Pitch),
            of(Frame::Plus, Motion::Yaw),
            w.cross_largest / w.plus_tilt_largest
        ),
        format!(
            "the paper calls the cross frame's Ω_r both 'small' and 'absent'; it is {cross_tilt:.1e} rad/s in a pure roll or pitch step and {:.1} rad/s in the yaw step",
            w.cross_largest
        ),
    )
    .quoting(&w.quotes)
}

/// E42: Eq 3's legend names Φ and Θ the other way round from the Nomenclature.
pub(super) fn angle_names(_: &Context) -> Finding {
    let (legend, nomenclature) = (EQ3_LEGEND_NAMES, NOMENCLATURE_NAMES);
    const SYMBOLS: [&str; 3] = ["Φ", "Θ", "Ψ"];
    let differ: Vec<String> = (0..3)
        .filter(|&k| legend[k] != nomenclature[k])
        .map(|k| {
            format!(
                "{} is {:?} in the legend, {:?} in the Nomenclature",
                SYMBOLS[k], legend[k], nomenclature[k]
            )
        })
        .collect();
    Finding::new(
        &EQ3_LEGEND_RENDERING,
        [
                        NOMENCLATURE_RENDERING.text(),
            "angle symbols the legend and the Nomenclature name differently",
        ],
        differ.len() as f64,
        misprint_if(!differ.is_empty()),
        format!(
            "{} of the 3 symbols are named differently: {}.",
            differ.len(),
            differ.join("; ")
        ),
        format!(
            "Eq 3's legend swaps roll and pitch against the Nomenclature ({} symbols): one of the two is wrong",
            differ.len()
        ),
    )
    .quoting(&[
        text::EQ3_LEGEND,
        text::NOMENCLATURE_ROLL,
        text::NOMENCLATURE_PITCH,
        text::NOMENCLATURE_YAW,
    ])
}

/// E43: the Earth frame "north, east, and upward" is left-handed, while the body frame
/// that starts on it is right-handed.
pub(super) fn earth_frame_handedness(_: &Context) -> Finding {
    let earth = handedness(&EARTH_AXES);
    let body = handedness(&BODY_AXES);
    Finding::new(
        &FRAME_AXES_RENDERING,
        [
                        "a right-handed Earth frame (north, west, up; east, north, up; or north, east, down) that a rotation takes to the body frame",
            "(i × j) · k of the Earth frame times (x × y) · z of the body frame",
        ],
        earth * body,
        misprint_if(earth * body < 0.0),
        format!(
            "(north × east) · up = {earth} (left-handed), (nose × left) · top = {body} (right-handed). The text aligns the vehicle frame with the Earth frame and starts the body frame on the vehicle frame; no rotation takes a triad to one of the other handedness."
        ),
        format!(
            "the Earth frame as named is left-handed ({earth}) and the body frame right-handed ({body}), yet the one is said to start on the other"
        ),
    )
    .quoting(&[text::EARTH_AXES, text::FRAMES_ALIGNED, quotes::BODY_AXES])
}

/// E44: the text's references to numbered equations that point at the wrong equation.
pub(super) fn equation_references(_: &Context) -> Finding {
    let wrong: Vec<&EquationReference> = EQUATION_REFERENCES
        .iter()
        .filter(|r| equation_kind(r.cited) != r.needs)
        .collect();
    let fitting = |kind: EquationKind| -> Vec<String> {
        (1..=47u8)
            .filter(|&n| equation_kind(n) == kind)
            .map(|n| n.to_string())
            .collect()
    };
    let listed: Vec<String> = wrong
        .iter()
        .map(|r| {
            format!(
                "\"{}\" cites Eq {} ({:?}) where the sentence needs {:?} (Eqs {})",
                r.quote.display(),
                r.cited,
                equation_kind(r.cited),
                r.needs,
                fitting(r.needs).join(", ")
            )
        })
        .collect();
    let mut quotes: Vec<Quote> = Vec::new();
    for r in &wrong {
        if !quotes.contains(&r.quote) {
            quotes.push(r.quote);
        }
    }
    Finding::new(
        &EQUATION_NUMBERS_RENDERING,
        [
            "each cited equation is of the kind its sentence speaks of",
            "references to a numbered equation of another kind than the sentence needs",
        ],
        wrong.len() as f64,
        misprint_if(!wrong.is_empty()),
        format!(
            "{} of {} references point at an equation of another kind: {}.",
            wrong.len(),
            EQUATION_REFERENCES.len(),
            listed.join("; ")
        ),
        format!(
            "{} of the text's {} equation references point at the wrong equation",
            wrong.len(),
            EQUATION_REFERENCES.len()
        ),
    )
    .quoting(&quotes)
}

/// E45: Eq 31, printed under "Newton's second law", is the drag law of Eq 36.
pub(super) fn eq31_heading(_: &Context) -> Finding {
    let table = printed_equation_units();
    let find = |id: &str| table.iter().find(|c| c.id == id);
    let (same, newton) = match (find("Eq 31"), find("Eq 36")) {
        (Some(a), Some(b)) => (
            a.lhs == b.lhs && a.rhs_terms == b.rhs_terms,
            a.rhs_terms
                .iter()
                .any(|(t, d)| t == NEWTON_TERM.0 && *d == NEWTON_TERM.1),
        ),
        _ => (false, false),
    };
    let wrong = same && !newton;
    Finding::new(
        &EQ31_HEADING_RENDERING,
        [
                        "F = m r̈, whose F and r̈ the legend below Eq 31 describes",
            "Eq 31 has the terms of Eq 36 and no m r̈ term",
        ],
        f64::from(u8::from(wrong)),
        misprint_if(wrong),
        format!(
            "Eq 31's terms are Eq 36's ({same}) and it has no term {} [{}] ({newton}): the drag law stands where the text announces Newton's second law, whose F and r̈ its legend then describes.",
            NEWTON_TERM.0, NEWTON_TERM.1
        ),
        "Eq 31 repeats the drag law of Eq 36 under the heading of Newton's second law, F = m r̈, which is never printed".into(),
    )
    .quoting(&[text::NEWTON, text::EQ31, text::EQ31_LEGEND, text::EQ36])
}

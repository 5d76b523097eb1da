//! The text: figure references, axis names, and the words for the residual speed.

use crate::frame::Frame;
use crate::misprints::{
    CONSISTENCY_TOLERANCE, Context, Finding, Motion, axis_names as check_axes, check_citations,
    misprint_if, paper_axis_namings, paper_captions, residual_speed_wording, results_citations,
};
use crate::paper::Quote;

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
        [
            "figure numbers cited in the Results text",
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
        [
            "the pitching moment M_θ about the X-axis (above Eq 19)",
            "pitch is about Y (the paper's axes: X out of the nose, Y out of the left side; its plus section: 'the pitching moment about Y-axis')",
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
        [
            "Ω_r 'small in the cross quadcopter' (abstract); 'the absence of residual rotational velocity' (conclusion)",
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

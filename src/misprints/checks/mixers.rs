//! Checks of the convention-fixing equations, decided by the convention search: an
//! equation is a misprint under every convention when no labelling satisfies it, or
//! none satisfies it together with the equation it contradicts.

use crate::conventions::{
    EquationId, FrameSearch, LABELLINGS, LabelledFrame, Labelling, Origin, Statement,
};
use crate::frame::Frame;
use crate::misprints::{Context, Finding, Rendering, Verdict, misprint_if};
use crate::paper::Quote;
use crate::paper::printed::{
    CROSS_ROLL_RECIPE_RENDERING, EQ18_20_21_RENDERING, EQ19_RENDERING, EQ21_PITCH_ROW_RENDERING,
    EQ21_ROLL_PITCH_RENDERING, EQ21_ROLL_ROW_RENDERING, EQ22_ROLL_PITCH_RENDERING,
    EQ23_ARTEFACT_READING_RENDERING, EQ23_RENDERING, EQ24_27_RENDERING, EQ24_ROLL_RENDERING,
    EQ25_27_PITCH_RENDERING, EQ29_PITCH_RENDERING, EQ30_RENDERING, PLUS_ROLL_RECIPE_RENDERING,
    ROTOR_ORDER_RENDERING,
};
use EquationId::*;
use nalgebra::Matrix4;

/// Read access to one frame's search.
struct View<'a> {
    f: &'a FrameSearch,
    lf: Option<LabelledFrame>,
}

impl View<'_> {
    fn n(&self, id: EquationId) -> usize {
        self.f.equation(id).map_or(0, |e| e.consistent)
    }

    fn both(&self, a: EquationId, b: EquationId) -> usize {
        self.f.joint(a, b).unwrap_or(0)
    }

    fn crate_ok(&self, id: EquationId) -> bool {
        self.f.equation(id).is_some_and(|e| e.crate_convention)
    }

    fn quote(&self, id: EquationId) -> Vec<Quote> {
        self.f.equation(id).map(|e| e.quote).into_iter().collect()
    }

    /// A labelling under which `id` holds, in words: the first with a full-rank B, else
    /// the first.
    fn example(&self, id: EquationId) -> String {
        let (Some(e), Some(lf)) = (self.f.equation(id), &self.lf) else {
            return "none".into();
        };
        let all: Vec<Labelling> = e
            .set()
            .indices()
            .filter_map(Labelling::from_index)
            .collect();
        let full_rank = all.iter().find(|l| lf.derive(l).is_ok_and(|d| d.full_rank));
        full_rank
            .or(all.first())
            .map_or("none".into(), |l| lf.view(l).summary)
    }
}

/// Runs `f` on the search of `frame`, or reports why the search is missing.
fn with_frame(
    ctx: &Context,
    frame: Frame,
    printed: &Rendering,
    texts: [&str; 2],
    f: impl FnOnce(&View) -> Finding,
) -> Finding {
    let found = match &ctx.conventions {
        Ok(s) => s
            .frame(frame)
            .ok_or_else(|| format!("no search of {frame}")),
        Err(e) => Err(e.to_string()),
    };
    match found {
        Ok(fs) => {
            let i = ctx.inputs;
            let lf = LabelledFrame::new(frame, i.arm_length, i.kf, i.kh).ok();
            f(&View { f: fs, lf })
        }
        Err(why) => Finding::new(
            printed,
            texts,
            0.0,
            Verdict::CannotEvaluateAsPrinted,
            format!("the convention search could not run: {why}"),
            "not decided: the convention search could not run".into(),
        ),
    }
}

/// The search of `frame`, if it ran.
fn frame_search<'a>(ctx: &'a Context, frame: Frame) -> Option<&'a FrameSearch> {
    ctx.conventions.as_ref().ok()?.frame(frame)
}

fn misprint_if_zero(n: usize) -> Verdict {
    misprint_if(n == 0)
}

fn consistent_if(ok: bool) -> Verdict {
    misprint_if(!ok)
}

/// A pair of equations that must hold together: misprint when no labelling does.
fn pair(
    ctx: &Context,
    frame: Frame,
    a: EquationId,
    b: EquationId,
    printed: &Rendering,
    texts: [&str; 2],
) -> Finding {
    with_frame(ctx, frame, printed, texts, |v| {
        let both = v.both(a, b);
        let detail = format!(
            "{} alone holds under {} of {LABELLINGS} labellings of the {frame} frame (e.g. {}), {} under {} (the crate's convention: {}), together under {both}.",
            b.label(),
            v.n(b),
            v.example(b),
            a.label(),
            v.n(a),
            v.crate_ok(a),
        );
        let reason = if both == 0 {
            format!(
                "{} and {} hold together under none of the {LABELLINGS} labellings: one of them is wrong under every convention",
                a.label(),
                b.label()
            )
        } else {
            format!(
                "{} and {} hold together under {both} labellings",
                a.label(),
                b.label()
            )
        };
        let mut quotes = v.quote(a);
        quotes.extend(v.quote(b));
        Finding::new(
            printed,
            texts,
            both as f64,
            misprint_if_zero(both),
            detail,
            reason,
        )
        .quoting(&quotes)
    })
}

/// E4: Eq 19 prints the cross pitch row equal to Eq 18's roll row.
pub(super) fn eq19_against_eq18(ctx: &Context) -> Finding {
    let printed = &EQ19_RENDERING;
    let texts = [
        EQ21_PITCH_ROW_RENDERING.text(),
        "labellings of the cross frame under which Eqs 18 and 19 both hold",
    ];
    let mut f = pair(ctx, Frame::Cross, Eq18, Eq19, printed, texts);
    if let Some(fs) = frame_search(ctx, Frame::Cross) {
        f.detail.push_str(&format!(
            " Eq 19 also contradicts Eq 21 ({} common labellings) and agrees with Eq 22's u3 ({}). The extraction prints Eq 19 exactly as Eq 18, the doubled '=' included, so a repetition by the extraction cannot be excluded; Eq 21's row 2 is the consistent pitch row. The sentence above Eq 19 names Eq 18's axis too, a separate printed slip checked on its own (E38).",
            fs.joint(Eq19, Eq21).unwrap_or(0),
            fs.joint(Eq19, Eq22).unwrap_or(0)
        ));
    }
    f
}

/// E5: Eq 22 swaps the roll and pitch rows of Eq 21.
pub(super) fn eq22_against_eq21(ctx: &Context) -> Finding {
    let printed = &EQ22_ROLL_PITCH_RENDERING;
    let texts = [
        EQ21_ROLL_PITCH_RENDERING.text(),
        "labellings of the cross frame under which Eqs 21 and 22 both hold",
    ];
    let mut f = pair(ctx, Frame::Cross, Eq21, Eq22, printed, texts);
    if let Some(fs) = frame_search(ctx, Frame::Cross) {
        f.detail.push_str(&format!(
            " Eq 23, printed as Eq 22's mixer, contradicts it too (common labellings under its artefact reading: {}) while it inverts Eq 21 ({}): Eq 22's u2 and u3 are swapped.",
            fs.joint(Eq22, Eq23).unwrap_or(0),
            fs.joint(Eq21, Eq23).unwrap_or(0)
        ));
    }
    f
}

/// E7: Eq 29's pitch row has the opposite sign of Eq 25 (and Eq 27).
pub(super) fn eq29_against_eq27(ctx: &Context) -> Finding {
    let printed = &EQ29_PITCH_RENDERING;
    let texts = [
        EQ25_27_PITCH_RENDERING.text(),
        "labellings of the plus frame under which Eqs 27 and 29 both hold",
    ];
    let mut f = pair(ctx, Frame::Plus, Eq27, Eq29, printed, texts);
    if let Some(fs) = frame_search(ctx, Frame::Plus) {
        f.detail.push_str(&format!(
            " Eq 29 agrees with Eq 24's roll row ({} common labellings) and contradicts Eq 25's pitch row ({}): its u3 is Eq 25's with the sign flipped.",
            fs.joint(Eq24, Eq29).unwrap_or(0),
            fs.joint(Eq25, Eq29).unwrap_or(0)
        ));
    }
    f
}

/// E9: the Results text rolls the plus frame with motors 3 and 1; Eq 24 with 4 and 2.
pub(super) fn plus_roll_recipe(ctx: &Context) -> Finding {
    let printed = &PLUS_ROLL_RECIPE_RENDERING;
    let texts = [
        EQ24_ROLL_RENDERING.text(),
        "labellings of the plus frame under which the recipe and Eq 24 both hold",
    ];
    pair(ctx, Frame::Plus, Eq24, RollRecipe, printed, texts)
}

/// E30: the cross roll recipe against Eq 21 (a control: they agree).
pub(super) fn cross_roll_recipe(ctx: &Context) -> Finding {
    let printed = &CROSS_ROLL_RECIPE_RENDERING;
    let texts = [
        EQ21_ROLL_ROW_RENDERING.text(),
        "labellings of the cross frame under which the recipe and Eq 21 both hold",
    ];
    pair(ctx, Frame::Cross, Eq21, RollRecipe, printed, texts)
}

/// The rows of a consistent moment equation hold under the crate's convention.
fn moment_rows(
    ctx: &Context,
    frame: Frame,
    ids: &[EquationId],
    printed: &Rendering,
    texts: [&str; 2],
) -> Finding {
    with_frame(ctx, frame, printed, texts, |v| {
        let all = ids.iter().all(|&id| v.crate_ok(id));
        let joint = ids
            .iter()
            .filter_map(|&id| v.f.equation(id).map(|e| e.set().clone()))
            .reduce(|a, b| a.intersection(&b))
            .map_or(0, |s| s.len());
        let names: Vec<&str> = ids.iter().map(|id| id.label()).collect();
        let detail = format!(
            "{} hold together under {joint} of {LABELLINGS} labellings of the {frame} frame, the crate's convention {}among them; they are the reference the other {frame} equations are checked against.",
            names.join(", "),
            if all { "" } else { "not " }
        );
        let reason = format!(
            "{} hold under the crate's convention ({joint} labellings in all)",
            names.join(", ")
        );
        let quotes: Vec<Quote> = ids.iter().flat_map(|&id| v.quote(id)).collect();
        Finding::new(
            printed,
            texts,
            joint as f64,
            consistent_if(all),
            detail,
            reason,
        )
        .quoting(&quotes)
    })
}

/// E27: Eqs 18, 20, 21 (control).
pub(super) fn cross_moment_rows(ctx: &Context) -> Finding {
    moment_rows(
        ctx,
        Frame::Cross,
        &[Eq18, Eq20, Eq21],
        &EQ18_20_21_RENDERING,
        [
            "rows 2–4 of B_cross",
            "labellings under which Eqs 18, 20 and 21 hold, the crate's among them",
        ],
    )
}

/// E28: Eqs 24–27 (control).
pub(super) fn plus_moment_rows(ctx: &Context) -> Finding {
    moment_rows(
        ctx,
        Frame::Plus,
        &[Eq24, Eq25, Eq26, Eq27],
        &EQ24_27_RENDERING,
        [
            "rows 2–4 of B_plus",
            "labellings under which Eqs 24–27 hold, the crate's among them",
        ],
    )
}

/// The readings of an equation with their counts, for a detail.
fn readings_text(v: &View, id: EquationId) -> String {
    v.f.equation(id)
        .map(|e| {
            e.readings
                .iter()
                .map(|r| {
                    let gains = r
                        .up_to_column_gains
                        .map(|g| format!(", up to column gains {g}"))
                        .unwrap_or_default();
                    match &r.shape_problem {
                        Some(p) => format!("{}: cannot be evaluated ({p})", r.name),
                        None => format!("{}: {}{gains}", r.name, r.consistent),
                    }
                })
                .collect::<Vec<_>>()
                .join("; ")
        })
        .unwrap_or_default()
}

/// E6: Eq 23's five-row shape.
pub(super) fn eq23_shape(ctx: &Context) -> Finding {
    let printed = &EQ23_RENDERING;
    let texts = [
        "(Ω1², ..., Ω4²) = B_cross⁻¹ (u1, ..., u4), a 4×4 matrix",
        "shape of the printed mixer, and the convention search over its artefact readings",
    ];
    let rows = crate::paper::printed::EQ23_PRINTED.len();
    with_frame(ctx, Frame::Cross, printed, texts, |v| {
        let artefacts = v.f.equation(Eq23).map_or(0, |e| {
            e.readings
                .iter()
                .filter(|r| matches!(r.origin, Origin::Artefact(_)))
                .count()
        });
        let good: Vec<String> =
            v.f.equation(Eq23)
                .map(|e| {
                    e.readings
                        .iter()
                        .filter(|r| r.consistent > 0)
                        .map(|r| format!("'{}' ({} labellings)", r.name, r.consistent))
                        .collect()
                })
                .unwrap_or_default();
        let detail = format!(
            "The printed mixer has {rows} rows for 4 rotors (row lengths {:?}), so B·M cannot be formed. Labellings per reading: {}.",
            crate::paper::printed::EQ23_PRINTED_ROW_LENGTHS,
            readings_text(v, Eq23)
        );
        let sign =
            v.f.equation(Eq23)
                .map_or_else(String::new, |e| e.sign_structure.text());
        let reason = format!(
            "five rows, the first with three entries: a lost entry and a repeated row (printed rows 4 and 5 differ only in the last sign) explain the shape; its sign structure holds under {sign} labellings; of its {artefacts} artefact readings, {} {} the exact inverse of a labelled B",
            good.len(),
            if good.is_empty() {
                "is".to_string()
            } else {
                format!("is ({})", good.join(", "))
            }
        );
        Finding::new(
            printed,
            texts,
            rows as f64,
            Verdict::CannotEvaluateAsPrinted,
            detail,
            reason,
        )
        .quoting(&v.quote(Eq23))
    })
}

/// E19: Eq 23's artefact reading is the inverse of the crate's cross B (control).
pub(super) fn eq23_artefact_reading(ctx: &Context) -> Finding {
    let printed = &EQ23_ARTEFACT_READING_RENDERING;
    let texts = [
        "B_cross⁻¹",
        "labellings under which the artefact reading is the exact inverse of the labelled B",
    ];
    with_frame(ctx, Frame::Cross, printed, texts, |v| {
        let best = v.f.equation(Eq23).and_then(|e| {
            e.readings
                .iter()
                .filter(|r| matches!(r.origin, Origin::Artefact(_)))
                .max_by_key(|r| r.consistent)
        });
        let (n, crate_ok, name) = best.map_or((0, false, String::new()), |r| {
            (r.consistent, r.crate_convention, r.name.clone())
        });
        let detail = format!(
            "Reading '{name}': the exact inverse D⁻¹ B M D = I under {n} labellings, the crate's convention {}among them; the same labellings as Eq 21 ({} in common), none of Eq 22's ({}).",
            if crate_ok { "" } else { "not " },
            v.both(Eq21, Eq23),
            v.both(Eq22, Eq23)
        );
        let reason = format!(
            "with the artefacts undone Eq 23 is B_cross⁻¹ under the crate's convention ({n} labellings)"
        );
        Finding::new(
            printed,
            texts,
            n as f64,
            consistent_if(crate_ok),
            detail,
            reason,
        )
    })
}

/// The product of Eq 29's printed rows and an Eq 30 reading, in the paper's units.
fn eq29_times(v: &View, reading: &Statement) -> Option<Matrix4<f64>> {
    let rows = match &v.f.equation(Eq29)?.readings.first()?.statement {
        Statement::Rows { rows } => rows.clone(),
        _ => return None,
    };
    let b = Matrix4::from_fn(|k, i| f64::from(rows[k].coefficients[i]));
    match reading {
        Statement::Mixer { rows, .. } if rows.len() == 4 => {
            let m = Matrix4::from_fn(|i, j| rows[i][j].unwrap_or(f64::NAN));
            Some(b * m)
        }
        _ => None,
    }
}

/// E8 (and E20): Eq 30 is not the inverse of any labelled plus B.
pub(super) fn eq30_inverse(ctx: &Context) -> Finding {
    let printed = &EQ30_RENDERING;
    let texts = [
        "(Ω1², ..., Ω4²) = B⁻¹ u, B⁻¹ = [[1/(4K_f), 0, −1/(2L K_f), 1/(4K_h)], [1/(4K_f), −1/(2L K_f), 0, −1/(4K_h)], [1/(4K_f), 0, 1/(2L K_f), 1/(4K_h)], [1/(4K_f), 1/(2L K_f), 0, −1/(4K_h)]]",
        "labellings of the plus frame under which some reading of Eq 30 is the exact inverse of B",
    ];
    with_frame(ctx, Frame::Plus, printed, texts, |v| {
        let n = v.n(Eq30);
        let against_29: Vec<String> = v
            .f
            .equation(Eq30)
            .map(|e| {
                e.readings
                    .iter()
                    .filter_map(|r| {
                        let p = eq29_times(v, &r.statement)?;
                        Some(format!(
                            "'{}': B₂₉ M diagonal ({:.3}, {:.3}, {:.3}, {:.3}), largest |B₂₉ M − I| {:.3}",
                            r.name,
                            p[(0, 0)],
                            p[(1, 1)],
                            p[(2, 2)],
                            p[(3, 3)],
                            (p - Matrix4::identity()).amax()
                        ))
                    })
                    .collect()
            })
            .unwrap_or_default();
        let detail = format!(
            "Labellings per reading: {}. Against the paper's own Eq 29 matrix (scaled by K_f, L K_f, K_h): {}. The left side lists 3 entries for 4 rows, row 2 lacks 1/k_f, row 4 ends in −k_H, and the moment columns carry 1/(4 L k_f) where the inverse needs 1/(2 L k_f).",
            readings_text(v, Eq30),
            against_29.join("; ")
        );
        let sign =
            v.f.equation(Eq30)
                .map_or_else(String::new, |e| e.sign_structure.text());
        let reason = format!(
            "no reading of Eq 30 (as printed, its artefacts undone, or repaired) is the inverse of B under any of the {LABELLINGS} labellings ({n}): an entry no labelling explains is wrong; its sign structure holds under {sign} labellings"
        );
        Finding::new(
            printed,
            texts,
            n as f64,
            misprint_if_zero(n),
            detail,
            reason,
        )
        .quoting(&v.quote(Eq30))
    })
}

/// E29: Section 2.1's rotor-order sentence, read as a layout.
pub(super) fn order_sentence(ctx: &Context) -> Finding {
    let printed = &ROTOR_ORDER_RENDERING;
    let texts = [
        "a sentence with five items for four actuators: no layout can be read from it with certainty",
        "full-rank labellings under which a layout reading of the sentence and the spin sentence both hold",
    ];
    with_frame(ctx, Frame::Plus, printed, texts, |v| {
        let order = v.f.equation(OrderSentence).map(|e| e.set().clone());
        let spins = v.f.equation(SpinSentence).map(|e| e.set().clone());
        let both = match (order, spins) {
            (Some(a), Some(b)) => a.intersection(&b),
            _ => crate::conventions::LabellingSet::empty(),
        };
        let full_rank = both
            .indices()
            .filter_map(Labelling::from_index)
            .filter(|l| {
                v.lf.as_ref()
                    .and_then(|lf| lf.derive(l).ok())
                    .is_some_and(|d| d.full_rank)
            })
            .count();
        let detail = format!(
            "Readings (labellings of the plus frame): {}. With the spins of the same paragraph (rotors 1 and 3 clockwise, 2 and 4 counter-clockwise) both readings put equal spins on neighbouring rotors: {} labellings, {full_rank} of them with a full-rank B (the yaw moment is then a combination of the roll and pitch moments). Eqs 24–25 need rotor 1 and 3 front and back, 2 and 4 right and left.",
            readings_text(v, OrderSentence),
            both.len()
        );
        let reason = format!(
            "the sentence lists five items for four actuators and speaks of movement, not places; read as a layout either way, it leaves {full_rank} controllable frames with the paper's spins"
        );
        Finding::new(
            printed,
            texts,
            full_rank as f64,
            misprint_if_zero(full_rank),
            detail,
            reason,
        )
        .quoting(&[v.quote(OrderSentence), v.quote(SpinSentence)].concat())
    })
}

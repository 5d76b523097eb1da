//! The angular balance (Eqs 4, 9, 38–41): units, the shape of Eq 38, the printed
//! angular accelerations against the rigid body.

use crate::misprints::evidence::{EQ4_TERMS, EQ38_TERMS, substituted_terms_missing};
use crate::misprints::{
    Context, EQ38_PRINTED_ACCELERATION, EQ38_PRINTED_RHS, Finding, TEST_ROTOR_FACTORS, Verdict,
    eq9_printed_gyro, eq39_41_printed_without_l, fmt_vec, gyroscopic_moment, misprint_if,
    residual_verdict, rigid_body_angular_acceleration,
};
use crate::paper::printed::{
    EQ4_RENDERING, EQ9_RENDERING, EQ38_41_INPUTS_RENDERING, EQ38_RENDERING,
    EQ39_WITHOUT_L_RENDERING, EQ40_41_WITHOUT_L_RENDERING, eq4_38_drag_moment_rendering,
};
use crate::paper::quotes;
use crate::units::{self, Dim};
use nalgebra::Vector3;

fn unit_check(id: &str) -> Option<units::UnitCheck> {
    crate::paper::printed::printed_equation_units()
        .into_iter()
        .find(|c| c.id == id)
}

/// The largest exponent distance of the terms of `id` from its left side, and the terms
/// with their units in words.
fn unit_distance(id: &str) -> (u32, String) {
    match unit_check(id) {
        Some(c) => {
            let dist = c
                .mismatches()
                .iter()
                .map(|(_, d)| d.exponent_distance(c.lhs))
                .max()
                .unwrap_or(0);
            let terms: Vec<String> = c
                .rhs_terms
                .iter()
                .map(|(t, d)| format!("{t} [{d}]"))
                .collect();
            (
                dist,
                format!("left side [{}], terms {}", c.lhs, terms.join(", ")),
            )
        }
        None => (0, format!("{id}: no unit check")),
    }
}

/// E3: Eq 9's M_G = (0, 0, J_r Ω_r) is an angular momentum, not a moment.
pub(super) fn eq9_units(ctx: &Context) -> Finding {
    let st = &ctx.state;
    let jr = ctx.inputs.jr;
    let (dist, units) = unit_distance("Eq 9");
    Finding::new(
        &EQ9_RENDERING,
        [
            "M_G = ω × (J_r Ω_r e_z) = J_r Ω_r (q, −p, 0); the yaw reaction is J_r Ω̇_r",
            "unit exponent distance between J_r Ω_r and a moment",
        ],
        f64::from(dist),
        misprint_if(dist > 0),
        format!(
            "{units} (exponent distance {dist}). At the test state (Ω_r = {:.2} rad/s, ω = {}) the printed M_G = {} N·m·s while ω × (J_r Ω_r e_z) = {} N·m. A lost dot (J_r Ω̇_r) would make it the rotors' reaction torque about z, which needs a motor lag.",
            st.omega_r,
            fmt_vec(&st.rates),
            fmt_vec(&eq9_printed_gyro(jr, st.omega_r)),
            fmt_vec(&gyroscopic_moment(jr, st.omega_r, &st.rates))
        ),
        format!(
            "J_r Ω_r has the unit of an angular momentum where Eq 4 adds moments (exponent distance {dist}): wrong under every convention"
        ),
    )
}

/// E11: Eq 38's shape, a four-row angular acceleration and a stray term.
pub(super) fn eq38_shape(_: &Context) -> Finding {
    let rows = EQ38_PRINTED_ACCELERATION.len();
    let rate = units::RAD_PER_S;
    let stray: Dim = rate;
    let lost_cross: Dim = rate * units::KG_M2 * rate;
    Finding::new(
        &EQ38_RENDERING,
        [
                        "J ω̇ + ω × Jω + ω × (J_r Ω_r e_z) = (u2, u3, u4)",
            "rows of the printed angular acceleration, and the units of the stray term read with a lost ×",
        ],
        rows as f64,
        Verdict::CannotEvaluateAsPrinted,
        format!(
            "The 3×3 inertia multiplies a {rows}-row vector ({}), so the product is undefined. The stray '+ [p q r]' has the unit {stray}; read as '[p q r] × (0, 0, J_r Ω)' it is the rotors' gyroscopic moment, unit {lost_cross} (a moment: {}).",
            EQ38_PRINTED_ACCELERATION.join(", "),
            lost_cross == units::N_M
        ),
        "ψ̈ printed twice (a repeated row) and '+ [p q r] + (0, 0, J_r Ω)' where a lost × makes '[p q r] × (0, 0, J_r Ω)', the gyroscopic moment: with both undone every left-side term is a moment".into(),
    )
    .quoting(&[quotes::EQ38_ACCELERATION, quotes::EQ38_TAIL])
}

/// E34: the arm factor l on moments that are moments already, in Eq 38's right side
/// (l u2, l u3, and u1 where u4 belongs) and in Eqs 39–41's (l/I) u terms.
pub(super) fn eq38_right_side(_: &Context) -> Finding {
    let wrong_terms = |id: &str, keep: &dyn Fn(&str) -> bool| -> Vec<(String, Dim)> {
        unit_check(id)
            .map(|c| {
                c.mismatches()
                    .into_iter()
                    .filter(|(t, _)| keep(t))
                    .collect()
            })
            .unwrap_or_default()
    };
    let mut bad: Vec<(String, String, Dim)> =
        wrong_terms("Eq 38", &|t| EQ38_PRINTED_RHS.contains(&t))
            .into_iter()
            .map(|(t, d)| ("Eq 38".to_string(), t, d))
            .collect();
    for id in ["Eq 39", "Eq 40", "Eq 41"] {
        bad.extend(
            wrong_terms(id, &|t| t.starts_with("(l/"))
                .into_iter()
                .map(|(t, d)| (id.to_string(), t, d)),
        );
    }
    let shown: Vec<String> = bad
        .iter()
        .map(|(e, t, d)| format!("{e}: {t} [{d}]"))
        .collect();
    Finding::new(
        &EQ38_41_INPUTS_RENDERING,
        [
                        "(u2, u3, u4) and u_k/I: u2..u4 are moments already (Eqs 22, 29)",
            "terms of Eq 38's right side and of Eqs 39–41's input terms whose unit is wrong",
        ],
        bad.len() as f64,
        misprint_if(!bad.is_empty()),
        format!(
            "{} terms have the wrong unit: {}. The factor l counts the arm a second time in both equations, and Eq 38's third row has u1, the thrust, where the yaw moment u4 belongs.",
            bad.len(),
            shown.join(", ")
        ),
        format!(
            "{} input terms of Eqs 38–41 have the wrong unit (the arm counted twice, u1 for u4): wrong under every convention",
            bad.len()
        ),
    )
    .quoting(&[quotes::EQ38_TAIL])
}

/// One frame's angular accelerations at the test state, rad/s².
struct Accelerations {
    frame: &'static str,
    without_l: Vector3<f64>,
    rigid_body: Vector3<f64>,
}

/// Per frame: the printed (φ̈, θ̈, ψ̈) without l, and the rigid body's.
fn accelerations(ctx: &Context) -> Vec<Accelerations> {
    let i = ctx.inputs;
    let st = &ctx.state;
    let w = st.rotor_speeds.component_mul(&st.rotor_speeds);
    [
        ("plus", i.b_plus, i.inertia_plus),
        ("cross", i.b_cross, i.inertia_cross),
    ]
    .iter()
    .map(|(frame, b, inertia)| {
        let u = b * w;
        let m = Vector3::new(u[1], u[2], u[3]);
        Accelerations {
            frame,
            without_l: eq39_41_printed_without_l(&st.rates, st.omega_r, &m, *inertia, i.jr),
            rigid_body: rigid_body_angular_acceleration(&st.rates, st.omega_r, &m, *inertia, i.jr),
        }
    })
    .collect()
}

/// The printed inertia coefficients of Eqs 40 and 41 against the rigid body's, each
/// compared up to its sign: (printed, consistent, smallest |printed ∓ consistent|).
fn coefficient_gaps(inertia: [f64; 3]) -> [(f64, f64, f64); 2] {
    let [ix, iy, iz] = inertia;
    let gap = |p: f64, c: f64| (p, c, (p - c).abs().min((p + c).abs()));
    [
        gap((iy - ix) / iz, (iz - ix) / iy),
        gap((iy - iz) / ix, (ix - iy) / iz),
    ]
}

/// E12 (with E25, E26): the inertia coefficients of Eqs 40–41 against the rigid body,
/// with the arm factor l (E34's) dropped so that only the coefficients are checked.
pub(super) fn eqs39_41(ctx: &Context) -> Finding {
    let acc = accelerations(ctx);
    let mut no_l = [0.0_f64; 3];
    for a in &acc {
        for (k, slot) in no_l.iter_mut().enumerate() {
            *slot = slot.max((a.without_l[k] - a.rigid_body[k]).abs());
        }
    }
    let e = no_l[1].max(no_l[2]);
    let gaps = coefficient_gaps(ctx.inputs.inertia_plus);
    let parts: Vec<String> = acc
        .iter()
        .map(|a| {
            format!(
                "{}: printed without l {} vs rigid body {} rad/s²",
                a.frame,
                fmt_vec(&a.without_l),
                fmt_vec(&a.rigid_body)
            )
        })
        .collect();
    Finding::new(
        &EQ40_41_WITHOUT_L_RENDERING,
        [
            "q̇ = [p r (I_z − I_x) + J_r p Ω_r + u3]/I_y; ṙ = [p q (I_x − I_y) + u4]/I_z",
            "max difference of θ̈ and ψ̈ at the test state with l dropped (both frames), rad/s²",
        ],
        e,
        residual_verdict(e),
        format!(
            "At ω = {} rad/s, rotor speeds {:?} × Ω_h (Ω_r = {:.2} rad/s): {}. With l dropped the differences are {:.1e}, {:.3e}, {:.3e} rad/s² for Eqs 39, 40, 41: Eq 40 prints (I_y − I_x)/I_z = {:.5} for (I_z − I_x)/I_y = {:.5} and (J_r/I_x) θ̇ for (J_r/I_y) φ̇; Eq 41 prints (I_y − I_z)/I_x = {:.5} for (I_x − I_y)/I_z = {:.5} (plus frame).",
            fmt_vec(&ctx.state.rates),
            TEST_ROTOR_FACTORS,
            ctx.state.omega_r,
            parts.join("; "),
            no_l[0],
            no_l[1],
            no_l[2],
            gaps[0].0,
            gaps[0].1,
            gaps[1].0,
            gaps[1].1
        ),
        format!(
            "Eqs 40–41 divide by the wrong inertia: their coefficients differ from the rigid body's by {:.3} and {:.3} even up to sign, so no sign convention repairs them (the factor l is E34's)",
            gaps[0].2, gaps[1].2
        ),
    )
}

/// E24: Eq 39 with l dropped (control).
pub(super) fn eq39_without_l(ctx: &Context) -> Finding {
    let v = accelerations(ctx)
        .iter()
        .map(|a| (a.without_l[0] - a.rigid_body[0]).abs())
        .fold(0.0, f64::max);
    Finding::new(
        &EQ39_WITHOUT_L_RENDERING,
        [
            "ṗ = [q r (I_y − I_z) − J_r q Ω_r + u2]/I_x",
            "max difference at the test state with the factor l removed (both frames), rad/s²",
        ],
        v,
        residual_verdict(v),
        format!(
            "With u2 as a moment (l dropped), Eq 39 equals the rigid body's roll equation to {v:.1e} rad/s² at the test state: only the factor l is wrong in Eq 39."
        ),
        format!("Eq 39 without l is the rigid body's roll equation (difference {v:.1e} rad/s²)"),
    )
}

/// E39: Eq 4 prints J W for J Ẇ.
pub(super) fn eq4_w_dot(_: &Context) -> Finding {
    let (dist, units) = unit_distance("Eq 4");
    Finding::new(
        &EQ4_RENDERING,
        [
                        "J Ẇ + W × J W + M_G = M_B − M_d",
            "unit exponent distance of the term J W from a moment",
        ],
        f64::from(dist),
        misprint_if(dist > 0),
        format!(
            "{units}: J W is an angular momentum among moments (exponent distance {dist}). The legend defines Ẇ, the angular acceleration, which Eq 4 never uses: its dot was lost (by the authors or by the extraction)."
        ),
        format!(
            "J W has the unit of an angular momentum where every other term is a moment (distance {dist}): wrong under every convention"
        ),
    )
    .quoting(&[quotes::EQ4, quotes::EQ4_LEGEND_W_DOT])
}

/// E40: the drag moment M_d of Eq 4 is dropped when Eq 4 is substituted (Eq 38).
pub(super) fn drag_moment_dropped(_: &Context) -> Finding {
    let missing = substituted_terms_missing(&EQ4_TERMS, &EQ38_TERMS);
    Finding::new(
        &eq4_38_drag_moment_rendering(),
        [
                        "either M_d modelled (a rotational drag constant, a damping term in Eqs 39–41) or Eq 4 without it",
            "kinds of Eq 4's terms missing from its substitution, Eq 38",
        ],
        missing.len() as f64,
        misprint_if(!missing.is_empty()),
        format!(
            "Eq 4's terms {EQ4_TERMS:?} against Eq 38's {EQ38_TERMS:?}: missing {missing:?}. Table 1 has no rotational drag constant and Eqs 39–41 no damping term, so the drag moment the legend introduces is never modelled."
        ),
        format!(
            "Eq 38 claims to substitute every term of Eq 4 and has {} of them missing (the drag moment)",
            missing.len()
        ),
    )
    .quoting(&[quotes::EQ4, quotes::EQ4_LEGEND_DRAG_MOMENT, quotes::EQ38_INTRO])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sign_free_gap_vanishes_for_the_rigid_body_coefficients() {
        // Must-pass twin: coefficients equal up to sign give a zero gap.
        let [ix, iy, iz] = [0.011, 0.012, 0.021];
        let g = coefficient_gaps([ix, iy, iz]);
        assert!(g[0].2 > 0.5 && g[1].2 > 0.5);
        let gap = |p: f64, c: f64| (p - c).abs().min((p + c).abs());
        assert_eq!(gap((iz - ix) / iy, -(iz - ix) / iy), 0.0);
    }

    #[test]
    fn a_substitution_with_every_term_passes() {
        assert!(substituted_terms_missing(&EQ4_TERMS, &EQ4_TERMS).is_empty());
        assert_eq!(substituted_terms_missing(&EQ4_TERMS, &EQ38_TERMS).len(), 1);
    }
}

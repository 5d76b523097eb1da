//! Rotations and Euler rates (Eqs 2–3, 12–14): convention-free checks (orthogonality,
//! a matrix against its printed inverse, a dropped term).

use crate::misprints::{
    CONSISTENCY_TOLERANCE, Context, Finding, TEST_ANGLES_DEG, eq2_reconstructed_world_to_body,
    eq3_printed, eq13_printed_t, eq14_printed_tinv, euler_rate_matrix, euler_rate_matrix_inv,
    euler_rate_matrix_inv_derivative, fmt_vec, max_over_angles, orthogonality_residual,
    residual_verdict, rotation_body_to_world,
};
use crate::paper::printed::{
    EQ2_3_LABELS_RENDERING, EQ3_RENDERING, EQ12_RENDERING, EQ13_ROW3_RENDERING, EQ14_ROW3_RENDERING,
};
use nalgebra::Matrix3;

/// The six namings of Eq 3's symbols (φ, θ, ψ) as (roll, pitch, yaw) indices: entry k
/// is the angle symbol k stands for (0 roll, 1 pitch, 2 yaw).
const NAMINGS: [[usize; 3]; 6] = [
    [0, 1, 2],
    [0, 2, 1],
    [1, 0, 2],
    [1, 2, 0],
    [2, 0, 1],
    [2, 1, 0],
];

/// The entries (row, column, 1-based) where Eq 3 read under `naming` differs from
/// R = Rz(yaw) Ry(pitch) Rx(roll) at some test attitude.
pub(super) fn eq3_wrong_entries(naming: [usize; 3]) -> Vec<(usize, usize)> {
    let mut wrong = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            let off = max_over_angles(|roll, pitch, yaw| {
                let a = [roll, pitch, yaw];
                let printed = eq3_printed(a[naming[0]], a[naming[1]], a[naming[2]]);
                (printed[(i, j)] - rotation_body_to_world(roll, pitch, yaw)[(i, j)]).abs()
            });
            if off > CONSISTENCY_TOLERANCE {
                wrong.push((i + 1, j + 1));
            }
        }
    }
    wrong
}

fn naming_text(naming: [usize; 3]) -> String {
    const ANGLE: [&str; 3] = ["roll", "pitch", "yaw"];
    format!(
        "φ {}, θ {}, ψ {}",
        ANGLE[naming[0]], ANGLE[naming[1]], ANGLE[naming[2]]
    )
}

/// E1: Eq 3 is not orthogonal; no convention (Euler sequence, angle signs, transposition,
/// which symbol names which angle) makes a non-orthogonal matrix a rotation. Which of its
/// entries are wrong depends on the naming: each is listed.
pub(super) fn eq3_orthogonality(_: &Context) -> Finding {
    let printed = max_over_angles(|f, t, p| orthogonality_residual(&eq3_printed(f, t, p)));
    let consistent =
        max_over_angles(|f, t, p| orthogonality_residual(&rotation_body_to_world(f, t, p)));
    let per_naming: Vec<(String, Vec<(usize, usize)>)> = NAMINGS
        .iter()
        .map(|&n| (naming_text(n), eq3_wrong_entries(n)))
        .collect();
    let fewest = per_naming.iter().map(|(_, w)| w.len()).min().unwrap_or(0);
    let listed: Vec<String> = per_naming
        .iter()
        .map(|(name, w)| {
            let e: Vec<String> = w.iter().map(|(i, j)| format!("({i},{j})")).collect();
            format!("{name}: {} wrong, {}", w.len(), e.join(" "))
        })
        .collect();
    Finding::new(
        &EQ3_RENDERING,
        [
            "R = Rz(ψ) Ry(θ) Rx(φ) = [[cψ cθ, cψ sθ sφ − sψ cφ, cψ sθ cφ + sψ sφ], [sψ cθ, sψ sθ sφ + cψ cφ, sψ sθ cφ − cψ sφ], [−sθ, cθ sφ, cθ cφ]]",
            "orthogonality residual max|RᵀR − I| over the test angles",
        ],
        printed,
        residual_verdict(printed),
        format!(
            "The printed matrix has max|RᵀR − I| = {printed:.4} over {} test attitudes (consistent R: {consistent:.1e}), whatever the symbols name. Which entries differ from Rz(yaw) Ry(pitch) Rx(roll) depends on the naming of φ, θ, ψ: {}.",
            TEST_ANGLES_DEG.len(),
            listed.join("; ")
        ),
        format!(
            "not orthogonal (residual {printed:.3}): no Euler sequence, sign convention or naming of the angles makes it a rotation; under every naming at least {fewest} of its 9 entries are wrong (which ones depends on the naming)"
        ),
    )
}

/// The largest difference of row 3 of `printed` from row 3 of `consistent` over the
/// test angles (φ, θ).
fn third_row_gap(
    printed: impl Fn(f64, f64) -> Matrix3<f64>,
    consistent: impl Fn(f64, f64) -> Matrix3<f64>,
) -> f64 {
    max_over_angles(|f, t, _| (printed(f, t).row(2) - consistent(f, t).row(2)).amax())
}

/// E2: Eq 13's third row against the one its first two rows fix.
pub(super) fn eq13_t(_: &Context) -> Finding {
    let rows12 = max_over_angles(|f, t, _| {
        (eq13_printed_t(f, t).rows(0, 2) - euler_rate_matrix(f, t).rows(0, 2)).amax()
    });
    let row3 = third_row_gap(eq13_printed_t, euler_rate_matrix);
    let pair = max_over_angles(|f, t, _| {
        (eq13_printed_t(f, t) * eq14_printed_tinv(f, t) - Matrix3::identity()).amax()
    });
    Finding::new(
        &EQ13_ROW3_RENDERING,
        [
            "T row 3 = (0, sφ/cθ, cφ/cθ), fixed by rows 1–2, (1, sφ tθ, cφ tθ) and (0, cφ, −sφ)",
            "max|row 3 of the printed T − row 3 of the Z-Y-X T| over the test angles",
        ],
        row3,
        residual_verdict(row3),
        format!(
            "Rows 1–2 of the printed T are the Z-Y-X ones (difference {rows12:.1e}), which fix row 3; the printed row 3 differs from it by up to {row3:.4} (it is Eq 14's row 3 again). With Eq 14 the two printed matrices are not inverses either: max|T T⁻¹ − I| = {pair:.4}."
        ),
        format!(
            "Eq 13's first two rows fix the Z-Y-X sequence and its signs, and its third row then breaks it (gap {row3:.3}), whatever the convention"
        ),
    )
}

/// E16: Eq 14's (3,2) entry against the one its first two rows fix.
pub(super) fn eq14_tinv(_: &Context) -> Finding {
    let rows12 = max_over_angles(|f, t, _| {
        (eq14_printed_tinv(f, t).rows(0, 2) - euler_rate_matrix_inv(f, t).rows(0, 2)).amax()
    });
    let row3 = third_row_gap(eq14_printed_tinv, euler_rate_matrix_inv);
    let other = max_over_angles(|f, t, _| {
        let d = eq14_printed_tinv(f, t) - euler_rate_matrix_inv(f, t);
        d[(2, 0)].abs().max(d[(2, 2)].abs())
    });
    Finding::new(
        &EQ14_ROW3_RENDERING,
        [
            "T⁻¹ row 3 = (0, −sφ, cφ cθ), fixed by rows 1–2, (1, 0, −sθ) and (0, cφ, sφ cθ)",
            "max|row 3 of the printed T⁻¹ − row 3 of the Z-Y-X T⁻¹| over the test angles",
        ],
        row3,
        residual_verdict(row3),
        format!(
            "Rows 1–2 of the printed T⁻¹ are the Z-Y-X ones (difference {rows12:.1e}); in row 3 the entries (3,1) and (3,3) agree ({other:.1e}) and (3,2) has the wrong sign: a gap of up to {row3:.4}."
        ),
        format!(
            "Eq 14's first two rows fix the Z-Y-X sequence, and its (3,2) entry then has the wrong sign (gap {row3:.3}), whatever the convention"
        ),
    )
}

/// E17: Eq 12 drops dT⁻¹/dt η̇.
pub(super) fn eq12_dropped_term(ctx: &Context) -> Finding {
    let (phi0, theta0, _) = ctx.state.angles;
    let eta_dot = euler_rate_matrix(phi0, theta0) * ctx.state.rates;
    let missing = euler_rate_matrix_inv_derivative(phi0, theta0, eta_dot[0], eta_dot[1]) * eta_dot;
    let v = missing.amax();
    Finding::new(
        &EQ12_RENDERING,
        [
            &format!("{} + (dT⁻¹/dt) (φ̇, θ̇, ψ̇)", EQ12_RENDERING.text()),
            "max-abs of the dropped term (dT⁻¹/dt) η̇ at the test state, rad/s²",
        ],
        v,
        residual_verdict(v),
        format!(
            "At (φ,θ,ψ) = {:?}° and ω = {} rad/s the dropped term is {} rad/s² (exact only when the Euler rates or the angles vanish).",
            TEST_ANGLES_DEG[0],
            fmt_vec(&ctx.state.rates),
            fmt_vec(&missing)
        ),
        format!(
            "the derivative of ω = T⁻¹ η̇ has a second term, {v:.3} rad/s² at the test state, under any Euler convention"
        ),
    )
}

/// E18: Eq 3 carries Eq 2's label but is its transpose.
pub(super) fn rotation_labels(_: &Context) -> Finding {
    let v = max_over_angles(|f, t, p| {
        (eq3_printed(f, t, p).column(2) - eq2_reconstructed_world_to_body(f, t, p).column(2)).amax()
    });
    let b2v = max_over_angles(|f, t, p| {
        (eq3_printed(f, t, p).column(2) - rotation_body_to_world(f, t, p).column(2)).amax()
    });
    let eq2_vs_rt = max_over_angles(|f, t, p| {
        (eq2_reconstructed_world_to_body(f, t, p) - rotation_body_to_world(f, t, p).transpose())
            .amax()
    });
    Finding::new(
        &EQ2_3_LABELS_RENDERING,
        [
            "Eq 3's entries (third row and column) are those of R_b^v (body → vehicle), which Eq 42 uses",
            "max difference of Eq 3's third column from that of Eq 2's R_v^b",
        ],
        v,
        residual_verdict(v),
        format!(
            "Eq 3's third column differs from Eq 2's (reconstructed, = Rᵀ to {eq2_vs_rt:.1e}) by up to {v:.4} but equals the body → vehicle R e_z to {b2v:.1e}; so Eq 3 is R_b^v mislabelled R_v^b, and Eq 35's R_v^b should be R_b^v as in Eq 42."
        ),
        format!(
            "Eqs 2 and 3 carry the same label for transposed matrices (third columns {v:.3} apart): whichever way the label is read, one of them is mislabelled"
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::misprints::Verdict;

    /// Under the crate's naming (φ roll, θ pitch, ψ yaw) the first two columns' top
    /// entries are wrong; under the paper's use of φ for yaw (M_φ of Eqs 20 and 26,
    /// with ψ roll) the first column is right and five others are wrong.
    #[test]
    fn eq3_wrong_entries_depend_on_the_naming() {
        assert_eq!(
            eq3_wrong_entries([0, 1, 2]),
            [(1, 1), (1, 2), (2, 1), (2, 2)]
        );
        assert_eq!(
            eq3_wrong_entries([2, 1, 0]),
            [(1, 2), (2, 2), (2, 3), (3, 2), (3, 3)]
        );
        // Every naming leaves at least four entries wrong.
        assert!(NAMINGS.iter().all(|&n| eq3_wrong_entries(n).len() >= 4));
    }

    /// The third-row checks pass on the consistent matrices (the must-pass twins of
    /// E2 and E16) and fail on the printed ones.
    #[test]
    fn the_third_row_gaps_vanish_for_the_consistent_matrices() {
        assert_eq!(third_row_gap(euler_rate_matrix, euler_rate_matrix), 0.0);
        assert!(third_row_gap(eq13_printed_t, euler_rate_matrix) > 1e-2);
        assert!(third_row_gap(eq14_printed_tinv, euler_rate_matrix_inv) > 1e-2);
    }

    #[test]
    fn an_orthogonal_pair_passes_the_inverse_check() {
        // The must-pass twin of E2: the consistent T and T⁻¹ are inverses.
        let v = max_over_angles(|f, t, _| {
            (euler_rate_matrix(f, t) * euler_rate_matrix_inv(f, t) - Matrix3::identity()).amax()
        });
        assert_eq!(residual_verdict(v), Verdict::Consistent);
    }
}

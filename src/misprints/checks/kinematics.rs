//! Rotations and Euler rates (Eqs 2–3, 12–14): convention-free checks (orthogonality,
//! a matrix against its printed inverse, a dropped term).

use crate::misprints::{
    CONSISTENCY_TOLERANCE, Context, Finding, TEST_ANGLES_DEG, eq2_reconstructed_world_to_body,
    eq3_printed, eq13_printed_t, eq14_printed_tinv, euler_rate_matrix, euler_rate_matrix_inv,
    euler_rate_matrix_inv_derivative, fmt_vec, max_over_angles, orthogonality_residual,
    residual_verdict, rotation_body_to_world,
};
use nalgebra::Matrix3;

/// E1: Eq 3 is not orthogonal; no convention (Euler sequence, angle signs, transposition,
/// which symbol names which angle) makes a non-orthogonal matrix a rotation.
pub(super) fn eq3_orthogonality(ctx: &Context) -> Finding {
    let (phi0, theta0, psi0) = ctx.state.angles;
    let printed = max_over_angles(|f, t, p| orthogonality_residual(&eq3_printed(f, t, p)));
    let consistent =
        max_over_angles(|f, t, p| orthogonality_residual(&rotation_body_to_world(f, t, p)));
    let d = eq3_printed(phi0, theta0, psi0) - rotation_body_to_world(phi0, theta0, psi0);
    let entries: Vec<String> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .filter(|&(i, j)| d[(i, j)].abs() > CONSISTENCY_TOLERANCE)
        .map(|(i, j)| format!("({},{})", i + 1, j + 1))
        .collect();
    Finding::new(
        [
            "R = [[cθ cφ, sφ cψ − cφ sψ, cφ sθ cψ + sφ sψ], [cθ sφ, sφ sθ + cφ sψ, cφ sθ sψ − sφ cψ], [−sθ, sφ cθ, cφ cθ]]",
            "R = Rz(ψ) Ry(θ) Rx(φ) = [[cψ cθ, cψ sθ sφ − sψ cφ, cψ sθ cφ + sψ sφ], [sψ cθ, sψ sθ sφ + cψ cφ, sψ sθ cφ − cψ sφ], [−sθ, cθ sφ, cθ cφ]]",
            "orthogonality residual max|RᵀR − I| over the test angles",
        ],
        printed,
        residual_verdict(printed),
        format!(
            "The printed matrix has max|RᵀR − I| = {printed:.4} over {} test attitudes (consistent R: {consistent:.1e}); at (φ,θ,ψ) = {:?}° it differs from R in entries {}.",
            TEST_ANGLES_DEG.len(),
            TEST_ANGLES_DEG[0],
            entries.join(", ")
        ),
        format!(
            "not orthogonal (residual {printed:.3}): no Euler sequence, sign convention or renaming of the angles makes it a rotation"
        ),
    )
}

/// E2: Eq 13's T against Eq 14's T⁻¹ (printed as each other's inverse).
pub(super) fn eq13_t(_: &Context) -> Finding {
    let pair = max_over_angles(|f, t, _| {
        (eq13_printed_t(f, t) * eq14_printed_tinv(f, t) - Matrix3::identity()).amax()
    });
    let with_consistent = max_over_angles(|f, t, _| {
        (eq13_printed_t(f, t) * euler_rate_matrix_inv(f, t) - Matrix3::identity()).amax()
    });
    let consistent = max_over_angles(|f, t, _| {
        (euler_rate_matrix(f, t) * euler_rate_matrix_inv(f, t) - Matrix3::identity()).amax()
    });
    Finding::new(
        [
            "T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ, cφ cθ]] (Eq 13) with T⁻¹ of Eq 14",
            "T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]]",
            "max|T_13 · T⁻¹_14 − I| over the test angles (both as printed)",
        ],
        pair,
        residual_verdict(pair),
        format!(
            "The printed T and T⁻¹ are not inverses: max|T T⁻¹ − I| = {pair:.4}; the printed T with the consistent T⁻¹ gives {with_consistent:.4} (both consistent: {consistent:.1e}). Their first two rows are the Z-Y-X ones, which fix the third."
        ),
        format!(
            "Eqs 13 and 14 are printed as each other's inverse and are not (residual {pair:.3}), whatever the convention"
        ),
    )
}

/// E16: Eq 14's T⁻¹ against the consistent T.
pub(super) fn eq14_tinv(_: &Context) -> Finding {
    let v = max_over_angles(|f, t, _| {
        (euler_rate_matrix(f, t) * eq14_printed_tinv(f, t) - Matrix3::identity()).amax()
    });
    Finding::new(
        [
            "T⁻¹ = [[1, 0, −sθ], [0, cφ, sφ cθ], [0, sφ, cφ cθ]]",
            "T⁻¹ = [[1, 0, −sθ], [0, cφ, sφ cθ], [0, −sφ, cφ cθ]]",
            "max|T · T⁻¹_printed − I| over the test angles",
        ],
        v,
        residual_verdict(v),
        format!(
            "With the consistent T, the printed T⁻¹ gives max|T T⁻¹ − I| = {v:.4}: the (3,2) entry has the wrong sign."
        ),
        format!(
            "its first two rows fix the Z-Y-X sequence and its signs, and its third row then breaks it (residual {v:.3})"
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
        [
            "(ṗ, q̇, ṙ) = T⁻¹ (φ̈, θ̈, ψ̈)",
            "(ṗ, q̇, ṙ) = T⁻¹ (φ̈, θ̈, ψ̈) + (dT⁻¹/dt) (φ̇, θ̇, ψ̇)",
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
        [
            "Eq 3 labelled R_v^b (vehicle → body, Eq 2); Eq 35 rotates the thrust with R_v^b",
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

    #[test]
    fn an_orthogonal_pair_passes_the_inverse_check() {
        // The must-pass twin of E2: the consistent T and T⁻¹ are inverses.
        let v = max_over_angles(|f, t, _| {
            (euler_rate_matrix(f, t) * euler_rate_matrix_inv(f, t) - Matrix3::identity()).amax()
        });
        assert_eq!(residual_verdict(v), Verdict::Consistent);
    }
}

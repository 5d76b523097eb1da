//! Translation (Eqs 35–36, 42–46): the drag law's units and sign, and the thrust
//! direction's rows under every sign convention of the angles and the world y axis.

use crate::misprints::{
    Context, Finding, TEST_ANGLES_DEG, TEST_VELOCITY, eq36_printed_drag,
    eq43_printed_thrust_direction, eq44_printed, eq45_printed, eq46_printed, fmt_vec,
    max_over_angles, misprint_if, residual_verdict, thrust_direction,
};
use crate::paper::printed::{
    EQ35_36_DRAG_RENDERING, EQ36_42_DRAG_UNITS_RENDERING, EQ43_X_Z_EQ44_RENDERING,
    EQ43_Y_ROW_RENDERING, EQ45_RENDERING, EQ46_RENDERING,
};
use crate::units;
use nalgebra::Vector3;

/// A sign convention of the translational rows: each Euler angle measured one way or
/// the other, and the world y axis east or west (the paper's "north, east, up" is
/// left-handed).
#[derive(Debug, Clone, Copy, PartialEq)]
struct SignConvention {
    angles: [f64; 3],
    world_y: f64,
}

/// The 16 sign conventions; the first is the crate's.
fn sign_conventions() -> Vec<SignConvention> {
    (0..16)
        .map(|k| {
            let s = |bit: usize| if k & (1 << bit) == 0 { 1.0 } else { -1.0 };
            SignConvention {
                angles: [s(0), s(1), s(2)],
                world_y: s(3),
            }
        })
        .collect()
}

/// R e_z under convention `c`.
fn thrust_under(c: &SignConvention, phi: f64, theta: f64, psi: f64) -> Vector3<f64> {
    let mut d = thrust_direction(c.angles[0] * phi, c.angles[1] * theta, c.angles[2] * psi);
    d[1] *= c.world_y;
    d
}

/// Bit k set when the printed `row` equals component `axis` of the thrust direction
/// under convention k at every test attitude.
fn conventions_where(axis: usize, row: impl Fn(f64, f64, f64) -> f64) -> u16 {
    sign_conventions()
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            max_over_angles(|f, t, p| (row(f, t, p) - thrust_under(c, f, t, p)[axis]).abs())
                <= crate::misprints::CONSISTENCY_TOLERANCE
        })
        .fold(0u16, |m, (k, _)| m | (1 << k))
}

fn eq44_row(f: f64, t: f64, p: f64) -> f64 {
    eq44_printed((f, t, p), 1.0, 1.0, 0.0, 0.0)
}

fn eq45_row(f: f64, t: f64, p: f64) -> f64 {
    eq45_printed((f, t, p), 1.0, 1.0, 0.0, 0.0)
}

/// E10: Table 1's K_d in kg/m in Eq 42's linear law.
pub(super) fn drag_units(_: &Context) -> Finding {
    let found = crate::paper::printed::printed_equation_units()
        .into_iter()
        .find(|c| c.id == "Eq 42")
        .and_then(|c| c.term("K_d ṙ").map(|d| (d, c.lhs)));
    let (dist, detail) = match found {
        Some((d, lhs)) => (
            d.exponent_distance(lhs),
            format!(
                "With Table 1's K_d in {}, Eq 42's K_d ṙ has unit {d} while m r̈ has {lhs}; Eq 36's K_d ṙ² has the unit of a force",
                units::KG_PER_M
            ),
        ),
        None => (0, "unit check missing".to_string()),
    };
    Finding::new(
        &EQ36_42_DRAG_UNITS_RENDERING,
        [
            "one drag law: quadratic F_d = −K_d |ṙ| ṙ with K_d in kg/m, or linear −K_d ṙ with K_d in kg/s",
            "unit exponent distance between K_d ṙ (kg/m) and a force",
        ],
        f64::from(dist),
        misprint_if(dist > 0),
        format!("{detail} (exponent distance {dist})."),
        format!(
            "Eqs 36 and 42 use one K_d in a quadratic and a linear law; with Table 1's unit the linear one is not a force (distance {dist})"
        ),
    )
}

/// E13: Eq 43's y row matches no sign convention.
pub(super) fn eq43_y_row(_: &Context) -> Finding {
    let y43 = |f, t, p| eq43_printed_thrust_direction(f, t, p)[1];
    let mask = conventions_where(1, y43);
    let e = max_over_angles(|f, t, p| (y43(f, t, p) - thrust_direction(f, t, p)[1]).abs());
    Finding::new(
        &EQ43_Y_ROW_RENDERING,
        [
            "y row: (Cφ Sθ Sψ − Sφ Cψ) u1",
            "sign conventions (angles' signs, world y) under which the printed y row is (R e_z)_y, of 16",
        ],
        f64::from(mask.count_ones()),
        misprint_if(mask == 0),
        format!(
            "The printed y component differs from (R e_z)_y by up to {e:.4} (per unit u1) over {} test attitudes, and matches it under {} of the 16 sign conventions: it has the x row's products Sφ Sψ and Cφ Sθ Cψ, which no sign change turns into the y row's.",
            TEST_ANGLES_DEG.len(),
            mask.count_ones()
        ),
        format!(
            "the printed y row is the y component of the thrust direction under none of the 16 sign conventions of the angles and the world y axis ({} found)",
            mask.count_ones()
        ),
    )
}

/// E21: Eq 45 holds only under sign conventions where Eq 44 does not.
pub(super) fn eq45(_: &Context) -> Finding {
    let m45 = conventions_where(1, eq45_row);
    let m44 = conventions_where(0, eq44_row);
    let both = (m45 & m44).count_ones();
    let e = max_over_angles(|f, t, p| (eq45_row(f, t, p) - thrust_direction(f, t, p)[1]).abs());
    Finding::new(
        &EQ45_RENDERING,
        [
            "ÿ = (u1/m)(Cφ Sθ Sψ − Sφ Cψ) − (K_dy/m) ẏ",
            "sign conventions under which Eqs 44 and 45 both hold, of 16",
        ],
        f64::from(both),
        misprint_if(both == 0),
        format!(
            "In the crate's convention the sign of Sφ Cψ is wrong (difference up to {e:.4}). Eq 45 alone holds under {} of the 16 sign conventions (roll measured the other way), Eq 44 under {}, both under {both}.",
            m45.count_ones(),
            m44.count_ones()
        ),
        format!(
            "Eqs 44 and 45 hold together under none of the 16 sign conventions ({both} found): one of them is wrong under every convention"
        ),
    )
}

/// E22: Eq 46 is a copy of Eq 45; the z equation is missing.
pub(super) fn eq46(ctx: &Context) -> Finding {
    let (m, g) = (ctx.inputs.mass, ctx.inputs.gravity);
    let u1 = m * g;
    let e = max_over_angles(|f, t, p| {
        let z_dd = u1 / m * thrust_direction(f, t, p)[2] - g;
        (eq46_printed((f, t, p), u1, m, 0.0, 0.0) - z_dd).abs()
    });
    let dup = max_over_angles(|f, t, p| {
        (eq46_printed((f, t, p), u1, m, 0.0, 0.0) - eq45_printed((f, t, p), u1, m, 0.0, 0.0)).abs()
    });
    Finding::new(
        &EQ46_RENDERING,
        [
            "z̈ = (u1/m) Cφ Cθ − g − (K_dz/m) ż",
            "max|Eq 46 − z̈| at u1 = m g, zero velocity, over the test angles, m/s²",
        ],
        e,
        residual_verdict(e),
        format!(
            "Eq 46 equals Eq 45 (difference {dup:.1e}), so the z equation is missing; at u1 = m g it differs from the consistent z̈ by up to {e:.3} m/s². The extraction may have repeated Eq 45, but the paper has no z equation either way."
        ),
        format!(
            "the vertical equation is missing (Eq 46 repeats Eq 45 and misses z̈ by {e:.2} m/s²)"
        ),
    )
}

/// E31: Eq 43's x and z rows and Eq 44 (control).
pub(super) fn eq43_x_z(_: &Context) -> Finding {
    let e = max_over_angles(|f, t, p| {
        let printed = eq43_printed_thrust_direction(f, t, p);
        let c = thrust_direction(f, t, p);
        (printed[0] - c[0])
            .abs()
            .max((printed[2] - c[2]).abs())
            .max((eq44_row(f, t, p) - c[0]).abs())
    });
    Finding::new(
        &EQ43_X_Z_EQ44_RENDERING,
        [
            "x and z components of R e_z",
            "max|printed − R e_z| of the x and z rows over the test angles",
        ],
        e,
        residual_verdict(e),
        format!("The x and z rows of Eq 43 and Eq 44 agree with R e_z (difference {e:.1e})."),
        format!("the x and z rows are those of R e_z in the crate's convention ({e:.1e})"),
    )
}

/// E32: F_d = K_d ṙ², the magnitude shorthand.
pub(super) fn drag_square_notation(_: &Context) -> Finding {
    let v = Vector3::from(TEST_VELOCITY);
    let speed_form = -v * v.norm();
    let component_form = v.map(|x| -x.abs() * x);
    let literal = -eq36_printed_drag(1.0, &v);
    let p = speed_form.dot(&v);
    Finding::new(
        &EQ35_36_DRAG_RENDERING,
        [
            "F_d = K_d |ṙ| ṙ (speed times velocity, the usual reading of K_d ṙ² for a vector), so that drag never does positive work",
            "drag power −F_d · ṙ per unit K_d at the test velocity, magnitude reading, W per kg/m",
        ],
        p,
        misprint_if(p.is_nan() || p > 0.0),
        format!(
            "At ṙ = {} m/s: the magnitude reading −|ṙ| ṙ gives {} and power {p:.1}; per component, −|ṙ_i| ṙ_i gives {} and {:.1}; squaring each component (−K_d ṙ_i²) would give {} and {:.1}, feeding energy in on the negative axes.",
            fmt_vec(&v),
            fmt_vec(&speed_form),
            fmt_vec(&component_form),
            component_form.dot(&v),
            fmt_vec(&literal),
            literal.dot(&v)
        ),
        format!(
            "K_d ṙ² is the ordinary shorthand for K_d |ṙ| ṙ, which dissipates (power {p:.1} per unit K_d); only a component-wise square would not"
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_consistent_rows_hold_under_the_crate_convention() {
        let x = conventions_where(0, |f, t, p| thrust_direction(f, t, p)[0]);
        let y = conventions_where(1, |f, t, p| thrust_direction(f, t, p)[1]);
        assert!(x & 1 == 1 && y & 1 == 1);
        // Eq 44's x row holds under the crate's convention.
        assert!(conventions_where(0, eq44_row) & 1 == 1);
        // A made-up row holds under none.
        assert_eq!(conventions_where(1, |f, _, _| f.sin()), 0);
    }

    #[test]
    fn eq45_is_the_y_row_with_roll_measured_the_other_way() {
        let flipped = SignConvention {
            angles: [-1.0, 1.0, 1.0],
            world_y: 1.0,
        };
        let e = max_over_angles(|f, t, p| {
            (eq45_row(f, t, p) - thrust_under(&flipped, f, t, p)[1]).abs()
        });
        assert!(e < 1e-12);
    }
}

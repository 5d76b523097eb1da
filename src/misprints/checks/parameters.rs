//! Values, not equations: Table 1 (J_r, K_h/K_f, K_d), Table 2, and the 180 W.

use super::paper_drag;
use crate::frame::Frame;
use crate::misprints::{
    AIR_DENSITY, BLUFF_BODY_CD_RANGE, BLUFF_BODY_CD_SOURCE, CP_RANGE, CT_RANGE, Context,
    FIGURE_OF_MERIT_RANGE, Finding, JR_IMPLAUSIBLE_RATIO, PAPER_HOVER_POWER_W,
    POWER_RELATIVE_TOLERANCE, PROP_DIAMETER_M, PROP_MASS_KG, inertia_invariance, misprint_if,
    thin_rod_inertia,
};
use crate::paper::quotes;
use crate::paper::tables;

/// E14: the hover power of Table 1's values against the paper's 180 W.
pub(super) fn hover_power_gap(ctx: &Context) -> Finding {
    let h = &ctx.hover;
    let gap = h.power_table_w - PAPER_HOVER_POWER_W;
    Finding::new(
        &tables::hover_power_rendering(),
        [
            "P_h = 4 K_h Ω_h³ = 4 K_h (m g/4 K_f)^{3/2}",
            &format!("P_h(Table 1) − {PAPER_HOVER_POWER_W} W"),
        ],
        gap,
        misprint_if((gap / PAPER_HOVER_POWER_W).abs() > POWER_RELATIVE_TOLERANCE),
        format!(
            "Ω_h = {:.2} rad/s ({:.1} rev/s) gives P_h = {:.1} W with Table 1's values, {gap:.1} W ({:.0} %) above the paper's {PAPER_HOVER_POWER_W} W; K_h = {:.4e} N·m·s² alone, or K_f = {:.4e} N·s² alone, would give {PAPER_HOVER_POWER_W} W.",
            h.omega_h_rad_s,
            h.n_rev_s,
            h.power_table_w,
            100.0 * gap / PAPER_HOVER_POWER_W,
            h.kh_for_paper_power,
            h.kf_for_paper_power
        ),
        format!(
            "Table 1's K_h, K_f and m and the {PAPER_HOVER_POWER_W} W disagree by {:.0} %: one of the printed values is wrong (which one, E23 weighs)",
            100.0 * gap / PAPER_HOVER_POWER_W
        ),
    )
    .quoting(&[quotes::HOVER_180_W, quotes::TABLE1_KH, quotes::TABLE1_KF, quotes::EQ47])
}

/// E15: J_r against a propeller's inertia.
pub(super) fn rotor_inertia(ctx: &Context) -> Finding {
    let i = ctx.inputs;
    let estimate = thin_rod_inertia(PROP_MASS_KG, PROP_DIAMETER_M);
    let ratio = i.jr / estimate;
    Finding::new(
        &tables::jr_rendering(),
        [
            "a propeller-and-rotor inertia of order 1e-5 to 1e-4 kg·m²",
            "J_r / (1/12) m d² of a thin-rod propeller estimate",
        ],
        ratio,
        misprint_if(ratio > JR_IMPLAUSIBLE_RATIO),
        format!(
            "J_r = {} kg·m² is {:.0} % of I_x (plus) and {:.0} % (cross), and {ratio:.0} times the estimate {estimate:.2e} kg·m² of a {:.3} m, {} kg propeller taken as a thin rod (an estimate).",
            i.jr,
            100.0 * i.jr / i.inertia_plus[0],
            100.0 * i.jr / i.inertia_cross[0],
            PROP_DIAMETER_M,
            PROP_MASS_KG
        ),
        format!("J_r is {ratio:.0} times a propeller's inertia and {:.0} % of the vehicle's I_x", 100.0 * i.jr / i.inertia_plus[0]),
    )
    .quoting(&[quotes::TABLE1_JR])
}

/// E23 (with E33): Table 1's K_h against its K_f, by the propeller coefficients: the
/// ratio K_h/K_f = C_P D/(2π C_T) and the hover figure of merit they imply.
pub(super) fn kh_over_kf(ctx: &Context) -> Finding {
    let h = &ctx.hover;
    let [lo, hi] = h.kh_over_kf_typical_m;
    let fm = h.figure_of_merit_table;
    let ct_typical = (CT_RANGE[0]..=CT_RANGE[1]).contains(&h.ct);
    let cp_typical = (CP_RANGE[0]..=CP_RANGE[1]).contains(&h.cp);
    Finding::new(
        &tables::kh_over_kf_rendering(),
        [
            &format!(
                "K_h/K_f = C_P D/(2π C_T), about 0.01–0.03 m for 8–12-inch propellers; a hover figure of merit of {}–{}",
                FIGURE_OF_MERIT_RANGE[0], FIGURE_OF_MERIT_RANGE[1]
            ),
            "K_h/K_f in metres against the typical range",
        ],
        h.kh_over_kf_m,
        misprint_if(!(lo..=hi).contains(&h.kh_over_kf_m)),
        format!(
            "K_h/K_f = {:.4} m, {:.1} times the upper end of the range {lo:.4}–{hi:.4} m from C_T ∈ {CT_RANGE:?}, C_P ∈ {CP_RANGE:?} at D = {:.3} m (an assumption): C_T = {:.3} is {}, C_P = {:.3} is {}. Independently of D: the ratio would be typical only for D = {:.2}–{:.2} m, while the frame allows {:.3} m. The same pair implies a hover figure of merit of {fm:.3} (ideal {:.1} W against P_h = {:.1} W at ρ = {AIR_DENSITY} kg/m³; typical {:.2}–{:.2}).",
            h.kh_over_kf_m,
            h.kh_over_kf_m / hi,
            h.diameter_m,
            h.ct,
            if ct_typical { "typical" } else { "outside the range" },
            h.cp,
            if cp_typical { "typical" } else { "outside the range" },
            h.diameter_for_typical_ratio_m[0],
            h.diameter_for_typical_ratio_m[1],
            h.max_diameter_m,
            h.ideal_power_w,
            h.power_table_w,
            FIGURE_OF_MERIT_RANGE[0],
            FIGURE_OF_MERIT_RANGE[1]
        ),
        format!(
            "K_h/K_f = {:.3} m would need a {:.2} m propeller or more to be typical, larger than the frame allows ({:.2} m); with K_f's C_T {} the coefficients single out {}",
            h.kh_over_kf_m,
            h.diameter_for_typical_ratio_m[0],
            h.max_diameter_m,
            if ct_typical { "typical" } else { "atypical too" },
            h.likely_error.name()
        ),
    )
    .quoting(&[quotes::TABLE1_KH, quotes::TABLE1_KF])
}

/// E35: Eq 37 with Table 1's K_d and the text's areas gives impossible drag
/// coefficients.
pub(super) fn drag_coefficient(_: &Context) -> Finding {
    let d = paper_drag();
    let smallest = d.frames.iter().map(|f| f.cd).fold(f64::INFINITY, f64::min);
    let parts: Vec<String> = d
        .frames
        .iter()
        .map(|f| {
            format!(
                "{}: K_d = {} kg/m, A = {} m², C_D = {:.2} ({:.1} times the top of the range)",
                f.frame, f.kd, f.area_m2, f.cd, f.times_bluff_body_max
            )
        })
        .collect();
    let kdz = Frame::Plus.paper_params().drag[2];
    let area_z = 2.0 * kdz / (d.air_density * BLUFF_BODY_CD_RANGE[1]);
    Finding::new(
        &tables::drag_constant_rendering(),
        [
            &format!(
                "a bluff body's C_D between {} (sphere) and {:.1} (flat plate broadside)",
                BLUFF_BODY_CD_RANGE[0], BLUFF_BODY_CD_RANGE[1]
            ),
            "the smaller implied C_D = 2 K_d/(ρ A) of the two frames",
        ],
        smallest,
        misprint_if(!d.all_inside),
        format!(
            "At ρ = {} kg/m³: {}. Range {:?} ({BLUFF_BODY_CD_SOURCE}). The vertical K_dz = {kdz} kg/m would need an area of at least {area_z:.3} m² at C_D = {}.",
            d.air_density,
            parts.join("; "),
            d.bluff_body_range,
            BLUFF_BODY_CD_RANGE[1]
        ),
        format!(
            "the implied drag coefficients ({smallest:.1} and up) are about nine times the largest of any bluff body: Table 1's K_d and the text's areas cannot both be right"
        ),
    )
    .quoting(&[
        quotes::EQ37,
        quotes::EFFECTIVE_AREAS,
        quotes::TABLE1_KD_PLUS,
        quotes::TABLE1_KD_CROSS,
    ])
}

/// E36: Table 2 against the same frame turned by 45°.
pub(super) fn inertia_turn(ctx: &Context) -> Finding {
    let i = ctx.inputs;
    let v = inertia_invariance(i.inertia_plus, i.inertia_cross);
    Finding::new(
        &tables::inertia_rendering(),
        [
            "a turn about z keeps I_x + I_y and I_z; a frame with 4-fold symmetry has I_x = I_y",
            "plus minus cross I_x + I_y, kg·m²",
        ],
        v.planar_sum_difference,
        misprint_if(!v.invariant),
        format!(
            "I_x + I_y is {:.5} (plus) and {:.5} (cross): {:.2e} kg·m² apart ({:.2} %), against {:.0e} that rounding to the printed digits explains; I_z differs by {:.1e}. I_x − I_y is {:.1e} (plus) and {:.1e} (cross), beyond rounding ({:.0e}) in both: neither table row has the 4-fold symmetry of the frame.",
            v.planar_sum_plus,
            v.planar_sum_cross,
            v.planar_sum_difference,
            100.0 * v.planar_sum_relative,
            v.rounding_bound,
            v.iz_difference,
            v.asymmetry[0],
            v.asymmetry[1],
            v.rounding_bound / 2.0
        ),
        format!(
            "the paper's 'same frame' turned by 45° must keep I_x + I_y; Table 2's sums differ by {:.1e} kg·m², {:.1} times what rounding explains",
            v.planar_sum_difference.abs(),
            v.planar_sum_difference.abs() / v.rounding_bound
        ),
    )
    .quoting(&[
        quotes::TABLE2_PLUS,
        quotes::TABLE2_CROSS,
        quotes::CONCLUSION_SAME_FRAME,
        quotes::CONCLUSION_45_DEGREES,
    ])
}

//! C4: which Table 1 parameter the hover power points at, and whether 180 W is
//! plausible as shaft power.
//!
//! Eq 47 at the hover trim gives P_h = 4 K_h Ω_h³ with Ω_h = √(m g/(4 K_f)): with Table
//! 1's values about 337 W, not the paper's 180 W. Either value could be wrong; the
//! propeller coefficients tell which one is out of family.
//!
//! With n = Ω/(2π) the rotor speed in rev/s (Ω in rad/s) and D the propeller diameter,
//! the usual static coefficients are
//! - C_T = T/(ρ n² D⁴); with T = K_f Ω² = K_f (2π n)²: C_T = 4π² K_f/(ρ D⁴);
//! - C_P = P/(ρ n³ D⁵); with P = K_h Ω³ (hub torque times speed, Eq 47):
//!   C_P = 8π³ K_h/(ρ D⁵);
//! - so K_h/K_f = C_P D/(2π C_T), a length that does not depend on the speed.
//!
//! The paper gives no diameter: [`PROP_DIAMETER_M`] (10 inch) is an assumption, and the
//! conclusions are also stated in forms that do not need it (the diameter K_h/K_f would
//! need, the figure of merit for every diameter Table 1's K_f allows).
//!
//! Momentum theory gives the ideal hover power of four rotors carrying m g,
//! P_ideal = 4 T^{3/2}/√(2 ρ A) with T = m g/4 and A = π D²/4; the figure of merit is
//! P_ideal/P_shaft, 0.5–0.75 for small propellers ([`FIGURE_OF_MERIT_RANGE`]).

use super::{
    AIR_DENSITY, CP_RANGE, CT_RANGE, FIGURE_OF_MERIT_RANGE, PAPER_HOVER_POWER_W, PROP_DIAMETER_M,
    PaperInputs, ideal_hover_power,
};
use crate::closed_form::{hover_power_of, hover_speed_of};
use serde::Serialize;
use std::f64::consts::PI;

/// Which Table 1 parameter the coefficients single out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LikelyError {
    /// C_T is typical and C_P is not: K_h is out of family.
    Kh,
    /// C_P is typical and C_T is not: K_f is out of family.
    Kf,
    /// Both or neither are typical.
    Undecided,
}

impl LikelyError {
    /// The parameter's name ("K_h", "K_f", "undecided").
    pub fn name(self) -> &'static str {
        match self {
            LikelyError::Kh => "K_h",
            LikelyError::Kf => "K_f",
            LikelyError::Undecided => "undecided",
        }
    }
}

/// Everything computed about the hover power (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverPowerEvidence {
    /// Propeller diameter assumed, m ([`PROP_DIAMETER_M`]).
    pub diameter_m: f64,
    /// Largest diameter the frame allows before adjacent discs touch, √2 L, m.
    pub max_diameter_m: f64,
    /// Air density, kg/m³.
    pub air_density: f64,
    /// Hover rotor speed Ω_h, rad/s.
    pub omega_h_rad_s: f64,
    /// The same in rev/s, n = Ω_h/(2π).
    pub n_rev_s: f64,
    /// The same in rpm.
    pub rpm: f64,
    /// C_T = 4π² K_f/(ρ D⁴) with Table 1's K_f.
    pub ct: f64,
    /// Typical C_T ([`CT_RANGE`]).
    pub ct_range: [f64; 2],
    /// C_P = 8π³ K_h/(ρ D⁵) with Table 1's K_h.
    pub cp: f64,
    /// Typical C_P ([`CP_RANGE`]).
    pub cp_range: [f64; 2],
    /// C_P over the top of its typical range.
    pub cp_over_typical_max: f64,
    /// K_h/K_f of Table 1, m.
    pub kh_over_kf_m: f64,
    /// Typical K_h/K_f at the assumed diameter, C_P D/(2π C_T) over the ranges, m.
    pub kh_over_kf_typical_m: [f64; 2],
    /// The diameter that would make Table 1's K_h/K_f typical, 2π (K_h/K_f) C_T/C_P
    /// over the ranges, m (independent of the assumed diameter).
    pub diameter_for_typical_ratio_m: [f64; 2],
    /// The smallest diameter with a typical C_T for Table 1's K_f,
    /// (4π² K_f/(ρ C_T,max))^{1/4}, m.
    pub min_diameter_for_kf_m: f64,
    /// The likely error.
    pub likely_error: LikelyError,
    /// Hover shaft power with Table 1's values, 4 K_h Ω_h³, W.
    pub power_table_w: f64,
    /// The paper's hover power, W.
    pub power_paper_w: f64,
    /// Ideal (momentum-theory) hover power at the assumed diameter, W.
    pub ideal_power_w: f64,
    /// Figure of merit of Table 1's power at the assumed diameter.
    pub figure_of_merit_table: f64,
    /// Figure of merit of 180 W at the assumed diameter.
    pub figure_of_merit_paper: f64,
    /// The largest figure of merit 180 W can have with Table 1's K_f: at the smallest
    /// diameter with a typical C_T.
    pub figure_of_merit_paper_best: f64,
    /// Typical figure of merit ([`FIGURE_OF_MERIT_RANGE`]).
    pub figure_of_merit_range: [f64; 2],
    /// Whether 180 W is plausible as shaft power (the best figure of merit reaches the
    /// typical range).
    pub paper_power_plausible: bool,
    /// Shaft power at a typical figure of merit, P_ideal/FM over the range, W.
    pub power_at_typical_fm_w: [f64; 2],
    /// Hover power with Table 1's K_f and a typical K_h/K_f: m g Ω_h (K_h/K_f), W.
    pub power_with_typical_ratio_w: [f64; 2],
    /// K_h that gives 180 W with Table 1's K_f and m, N·m·s².
    pub kh_for_paper_power: f64,
    /// Its C_P.
    pub cp_for_paper_power: f64,
    /// K_f that gives 180 W with Table 1's K_h and m, N·s².
    pub kf_for_paper_power: f64,
    /// Its C_T.
    pub ct_for_paper_power: f64,
    /// The conclusion in one line, with the numbers.
    pub summary: String,
}

fn inside(x: f64, r: [f64; 2]) -> bool {
    (r[0]..=r[1]).contains(&x)
}

/// The hover-power evidence for `inputs` with the named assumptions of this module.
pub fn hover_power_evidence(inputs: &PaperInputs) -> HoverPowerEvidence {
    let (kf, kh, rho, d) = (inputs.kf, inputs.kh, AIR_DENSITY, PROP_DIAMETER_M);
    let weight = inputs.mass * inputs.gravity;
    let omega_h = hover_speed_of(weight, 4, kf);
    let n = omega_h / (2.0 * PI);
    let ct_of = |kf: f64, d: f64| 4.0 * PI * PI * kf / (rho * d.powi(4));
    let cp_of = |kh: f64, d: f64| 8.0 * PI.powi(3) * kh / (rho * d.powi(5));
    let (ct, cp) = (ct_of(kf, d), cp_of(kh, d));
    let ratio = kh / kf;
    let typical_ratio = [
        CP_RANGE[0] * d / (2.0 * PI * CT_RANGE[1]),
        CP_RANGE[1] * d / (2.0 * PI * CT_RANGE[0]),
    ];
    let d_for_ratio = [
        2.0 * PI * ratio * CT_RANGE[0] / CP_RANGE[1],
        2.0 * PI * ratio * CT_RANGE[1] / CP_RANGE[0],
    ];
    let d_min = (4.0 * PI * PI * kf / (rho * CT_RANGE[1])).powf(0.25);
    let likely_error = match (inside(ct, CT_RANGE), inside(cp, CP_RANGE)) {
        (true, false) => LikelyError::Kh,
        (false, true) => LikelyError::Kf,
        _ => LikelyError::Undecided,
    };
    let p_table = hover_power_of(weight, 4, kf, kh);
    let paper = PAPER_HOVER_POWER_W;
    let ideal = ideal_hover_power(weight, 4.0, d, rho);
    let ideal_best = ideal_hover_power(weight, 4.0, d_min, rho);
    let fm_best = ideal_best / paper;
    let kh_paper = kh * paper / p_table;
    let kf_paper = kf * (p_table / paper).powf(2.0 / 3.0);
    let typical = |inside: bool| if inside { "typical" } else { "outside" };
    let verdict = match likely_error {
        LikelyError::Kh => "K_h is the likely error".to_string(),
        LikelyError::Kf => "K_f is the likely error".to_string(),
        LikelyError::Undecided => "neither K_h nor K_f stands out".to_string(),
    };
    let plausible = if fm_best >= FIGURE_OF_MERIT_RANGE[0] {
        format!("{PAPER_HOVER_POWER_W} W is plausible as shaft power")
    } else {
        format!("{PAPER_HOVER_POWER_W} W is not plausible as shaft power either")
    };
    let summary = format!(
        "C_T = {ct:.3} is {} ({:.2}–{:.2}) and C_P = {cp:.3} is {:.1} times the typical top ({:.3}) at D = {d:.3} m, and K_h/K_f = {ratio:.4} m would need D = {:.2}–{:.2} m (the frame allows {:.3} m): {verdict}. {plausible}: its figure of merit is {:.3} at D = {d:.3} m and at most {fm_best:.3} at any diameter where Table 1's K_f has a typical C_T (typical {:.2}–{:.2}); a typical propeller would hover on {:.0}–{:.0} W.",
        typical(inside(ct, CT_RANGE)),
        CT_RANGE[0],
        CT_RANGE[1],
        cp / CP_RANGE[1],
        CP_RANGE[1],
        d_for_ratio[0],
        d_for_ratio[1],
        std::f64::consts::SQRT_2 * inputs.arm_length,
        ideal / paper,
        FIGURE_OF_MERIT_RANGE[0],
        FIGURE_OF_MERIT_RANGE[1],
        weight * omega_h * typical_ratio[0],
        weight * omega_h * typical_ratio[1],
    );
    HoverPowerEvidence {
        diameter_m: d,
        max_diameter_m: std::f64::consts::SQRT_2 * inputs.arm_length,
        air_density: rho,
        omega_h_rad_s: omega_h,
        n_rev_s: n,
        rpm: 60.0 * n,
        ct,
        ct_range: CT_RANGE,
        cp,
        cp_range: CP_RANGE,
        cp_over_typical_max: cp / CP_RANGE[1],
        kh_over_kf_m: ratio,
        kh_over_kf_typical_m: typical_ratio,
        diameter_for_typical_ratio_m: d_for_ratio,
        min_diameter_for_kf_m: d_min,
        likely_error,
        power_table_w: p_table,
        power_paper_w: paper,
        ideal_power_w: ideal,
        figure_of_merit_table: ideal / p_table,
        figure_of_merit_paper: ideal / paper,
        figure_of_merit_paper_best: fm_best,
        figure_of_merit_range: FIGURE_OF_MERIT_RANGE,
        paper_power_plausible: fm_best >= FIGURE_OF_MERIT_RANGE[0],
        power_at_typical_fm_w: [
            ideal / FIGURE_OF_MERIT_RANGE[1],
            ideal / FIGURE_OF_MERIT_RANGE[0],
        ],
        power_with_typical_ratio_w: [
            weight * omega_h * typical_ratio[0],
            weight * omega_h * typical_ratio[1],
        ],
        kh_for_paper_power: kh_paper,
        cp_for_paper_power: cp_of(kh_paper, d),
        kf_for_paper_power: kf_paper,
        ct_for_paper_power: ct_of(kf_paper, d),
        summary,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(kf: f64, kh: f64) -> PaperInputs {
        let mut p = PaperInputs::paper().unwrap();
        p.kf = kf;
        p.kh = kh;
        p
    }

    #[test]
    fn coefficients_follow_from_their_definitions() {
        let p = PaperInputs::paper().unwrap();
        let h = hover_power_evidence(&p);
        // T = C_T ρ n² D⁴ and P = C_P ρ n³ D⁵ at the hover speed.
        let (n, d, rho) = (h.n_rev_s, h.diameter_m, h.air_density);
        let thrust = p.kf * h.omega_h_rad_s.powi(2);
        assert!((h.ct * rho * n * n * d.powi(4) - thrust).abs() < 1e-12 * thrust);
        let power = p.kh * h.omega_h_rad_s.powi(3);
        assert!((h.cp * rho * n.powi(3) * d.powi(5) - power).abs() < 1e-9 * power);
        assert!((4.0 * power - h.power_table_w).abs() < 1e-9);
        assert!((h.rpm - 60.0 * h.omega_h_rad_s / (2.0 * PI)).abs() < 1e-9);
        // K_h/K_f = C_P D/(2π C_T) with the computed coefficients.
        assert!((h.cp * d / (2.0 * PI * h.ct) - h.kh_over_kf_m).abs() < 1e-12);
        // The fixes give 180 W.
        assert!((hover_power_of(p.weight(), 4, p.kf, h.kh_for_paper_power) - 180.0).abs() < 1e-9);
        assert!((hover_power_of(p.weight(), 4, h.kf_for_paper_power, p.kh) - 180.0).abs() < 1e-9);
    }

    #[test]
    fn the_paper_points_at_kh_and_180_w_is_implausible() {
        let h = hover_power_evidence(&PaperInputs::paper().unwrap());
        assert_eq!(h.likely_error, LikelyError::Kh);
        assert!(!h.paper_power_plausible);
        assert!(h.figure_of_merit_paper_best < FIGURE_OF_MERIT_RANGE[0]);
        assert!(h.diameter_for_typical_ratio_m[0] > h.max_diameter_m);
    }

    /// Hand-built propellers: typical coefficients give no culprit; a bad K_f is found.
    #[test]
    fn the_verdict_follows_the_coefficients() {
        let d = PROP_DIAMETER_M;
        let kf = 0.11 * AIR_DENSITY * d.powi(4) / (4.0 * PI * PI);
        let kh = 0.045 * AIR_DENSITY * d.powi(5) / (8.0 * PI.powi(3));
        let good = hover_power_evidence(&inputs(kf, kh));
        assert_eq!(good.likely_error, LikelyError::Undecided);
        assert!((good.ct - 0.11).abs() < 1e-12 && (good.cp - 0.045).abs() < 1e-12);
        assert!(inside(good.figure_of_merit_table, [0.4, 0.9]));
        let bad_kf = hover_power_evidence(&inputs(3.0 * kf, kh));
        assert_eq!(bad_kf.likely_error, LikelyError::Kf);
        let bad_kh = hover_power_evidence(&inputs(kf, 5.0 * kh));
        assert_eq!(bad_kh.likely_error, LikelyError::Kh);
    }
}

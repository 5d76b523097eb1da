//! Tables 1–3 as printed, and the few values the text prints outside them, each once.
//!
//! Every entry keeps the digits the paper prints ([`Printed`]: mantissa, power of ten,
//! unit as printed) and the passage it comes from; its SI value is derived from them
//! ([`Printed::si`]). [`crate::params`] reads its paper values from here and states its
//! own conversions (30 Cm → 0.30 m).

use super::Quote;
use super::quotes;
use super::rendering::Rendering;

/// One printed number: `mantissa × 10^exponent` in `unit` (as printed), from `quote`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Printed {
    /// The digits as printed ("1.3858", "0.841").
    pub mantissa: &'static str,
    /// The printed power of ten (0 when none is printed).
    pub exponent: i32,
    /// The number, `mantissa × 10^exponent`.
    pub value: f64,
    /// The unit as printed ("N.m.s2", "Cm"); empty when none is printed.
    pub unit: &'static str,
    /// The factor from the printed unit to SI (0.01 for Cm, 1 otherwise).
    pub to_si: f64,
    /// The passage the number is printed in.
    pub quote: Quote,
}

impl Printed {
    /// The value in SI units.
    pub const fn si(&self) -> f64 {
        self.value * self.to_si
    }
}

const fn printed(
    mantissa: &'static str,
    exponent: i32,
    value: f64,
    unit: &'static str,
    quote: Quote,
) -> Printed {
    Printed {
        mantissa,
        exponent,
        value,
        unit,
        to_si: 1.0,
        quote,
    }
}

/// Table 1: m, "0.841 Kg".
pub const MASS: Printed = printed("0.841", 0, 0.841, "Kg", quotes::TABLE1_MASS);
/// Table 1: L, "30 Cm" (the arm length, centre to rotor axis).
pub const ARM_LENGTH: Printed = Printed {
    to_si: 0.01,
    ..printed("30", 0, 30.0, "Cm", quotes::TABLE1_L)
};
/// Table 1: K_H, "1.3858*10^-6 N.m.s^2".
pub const KH: Printed = printed("1.3858", -6, 1.3858e-6, "N.m.s2", quotes::TABLE1_KH);
/// Table 1: K_f, "1.3328*10^-5 N.s^2".
pub const KF: Printed = printed("1.3328", -5, 1.3328e-5, "N.s2", quotes::TABLE1_KF);
/// Table 1: J_r, "0.0045 kg.m^2".
pub const JR: Printed = printed("0.0045", 0, 0.0045, "kg.m2", quotes::TABLE1_JR);
/// Table 1: the cross frame's K_dx = K_dy, "0.1040 kg/m".
pub const KD_XY_CROSS: Printed = printed("0.1040", 0, 0.1040, "kg/m", quotes::TABLE1_KD_CROSS);
/// Table 1: the plus frame's K_dx = K_dy, "0.1465 kg/m".
pub const KD_XY_PLUS: Printed = printed("0.1465", 0, 0.1465, "kg/m", quotes::TABLE1_KD_PLUS);
/// Table 1: K_dz of both frames, "0.4044 kg/m".
pub const KD_Z: Printed = printed("0.4044", 0, 0.4044, "kg/m", quotes::TABLE1_KDZ);

/// Table 2: (I_x, I_y, I_z) of the cross frame, kg·m² (the table prints no unit; the
/// text calls them mass moments of inertia, from SolidWorks).
pub const INERTIA_CROSS: [Printed; 3] = [
    printed("0.01121", 0, 0.01121, "", quotes::TABLE2_CROSS),
    printed("0.01114", 0, 0.01114, "", quotes::TABLE2_CROSS),
    printed("0.02179", 0, 0.02179, "", quotes::TABLE2_CROSS),
];
/// Table 2: (I_x, I_y, I_z) of the plus frame, kg·m².
pub const INERTIA_PLUS: [Printed; 3] = [
    printed("0.01105", 0, 0.01105, "", quotes::TABLE2_PLUS),
    printed("0.01111", 0, 0.01111, "", quotes::TABLE2_PLUS),
    printed("0.02179", 0, 0.02179, "", quotes::TABLE2_PLUS),
];

/// Table 3: (K_P, K_I, K_D) of the roll PID (no unit printed).
pub const GAINS_ROLL: [Printed; 3] = [
    printed("0.2082", 0, 0.2082, "", quotes::TABLE3_ROLL),
    printed("0.01214", 0, 0.01214, "", quotes::TABLE3_ROLL),
    printed("0.7931", 0, 0.7931, "", quotes::TABLE3_ROLL),
];
/// Table 3: (K_P, K_I, K_D) of the pitch PID.
pub const GAINS_PITCH: [Printed; 3] = [
    printed("0.2082", 0, 0.2082, "", quotes::TABLE3_PITCH),
    printed("0.01214", 0, 0.01214, "", quotes::TABLE3_PITCH),
    printed("0.7931", 0, 0.7931, "", quotes::TABLE3_PITCH),
];
/// Table 3: (K_P, K_I, K_D) of the yaw PID.
pub const GAINS_YAW: [Printed; 3] = [
    printed("0.0507", 0, 0.0507, "", quotes::TABLE3_YAW),
    printed("0.00296", 0, 0.00296, "", quotes::TABLE3_YAW),
    printed("0.1933", 0, 0.1933, "", quotes::TABLE3_YAW),
];

/// The Results text: the hover power of both frames, "180 Watts" (Fig. 17).
pub const HOVER_POWER: Printed = printed("180", 0, 180.0, "Watts", quotes::HOVER_180_W);
/// The Results text: the cross frame's effective area in x or y travel, "0.0091 m^2".
pub const EFFECTIVE_AREA_CROSS: Printed =
    printed("0.0091", 0, 0.0091, "m2", quotes::EFFECTIVE_AREAS);
/// The Results text: the plus frame's effective area in x or y travel, "0.01356 m^2".
pub const EFFECTIVE_AREA_PLUS: Printed =
    printed("0.01356", 0, 0.01356, "m2", quotes::EFFECTIVE_AREAS);

/// The 180 W of the Results text: the misprint list's rendering.
pub fn hover_power_rendering() -> Rendering {
    Rendering::computed(format!(
        "hover power of the collective = {} W",
        HOVER_POWER.value
    ))
}

/// Table 1's J_r: the misprint list's rendering.
pub fn jr_rendering() -> Rendering {
    Rendering::computed(format!("J_r = {} kg·m²", JR.value))
}

/// Table 1's K_h over its K_f: the misprint list's rendering.
pub fn kh_over_kf_rendering() -> Rendering {
    Rendering::computed(format!("K_h/K_f = {:e}/{:e} m", KH.value, KF.value))
}

/// Eq 37 with Table 1's K_d and the Results text's areas: the misprint list's
/// rendering.
pub fn drag_constant_rendering() -> Rendering {
    Rendering::computed(format!(
        "K_d = ½ ρ C_D A (Eq 37), K_d = {} / {} kg/m (Table 1), A = {} / {} m² (Results)",
        KD_XY_PLUS.mantissa,
        KD_XY_CROSS.mantissa,
        EFFECTIVE_AREA_PLUS.mantissa,
        EFFECTIVE_AREA_CROSS.mantissa
    ))
}

/// Table 2: the misprint list's rendering.
pub fn inertia_rendering() -> Rendering {
    Rendering::computed(format!(
        "plus {:?}, cross {:?} kg·m² (Table 2)",
        INERTIA_PLUS.map(|p| p.value),
        INERTIA_CROSS.map(|p| p.value)
    ))
}

/// The renderings of this module's values.
pub fn renderings() -> Vec<Rendering> {
    vec![
        hover_power_rendering(),
        jr_rendering(),
        kh_over_kf_rendering(),
        drag_constant_rendering(),
        inertia_rendering(),
    ]
}

/// Every printed value of this module.
pub fn all() -> Vec<Printed> {
    let mut out = vec![
        MASS,
        ARM_LENGTH,
        KH,
        KF,
        JR,
        KD_XY_CROSS,
        KD_XY_PLUS,
        KD_Z,
        HOVER_POWER,
        EFFECTIVE_AREA_CROSS,
        EFFECTIVE_AREA_PLUS,
    ];
    for t in [
        INERTIA_CROSS,
        INERTIA_PLUS,
        GAINS_ROLL,
        GAINS_PITCH,
        GAINS_YAW,
    ] {
        out.extend(t);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each value is its printed digits: the mantissa and the power of ten as printed
    /// in the quoted passage (which the quote test finds in the paper), and the value
    /// equal to them to the last bit of the decimal conversion.
    #[test]
    fn every_value_is_its_printed_digits_in_its_passage() {
        for p in all() {
            assert!(
                p.quote.text.contains(p.mantissa),
                "{} not in {:?}",
                p.mantissa,
                p.quote.text
            );
            if p.exponent != 0 {
                assert!(
                    p.quote.text.contains(&p.exponent.to_string()),
                    "{} in {:?}",
                    p.exponent,
                    p.quote.text
                );
            }
            let digits: f64 = p.mantissa.parse().expect("a number");
            let from_digits: f64 = format!("{digits}e{}", p.exponent).parse().expect("f64");
            assert_eq!(p.value, from_digits, "{}", p.mantissa);
            let unit_words = p.unit.replace('2', "");
            assert!(
                p.quote.text.contains(&unit_words) || p.quote.text.contains(p.unit),
                "{} in {:?}",
                p.unit,
                p.quote.text
            );
        }
    }

    #[test]
    fn the_arm_length_is_thirty_centimetres() {
        assert_eq!(ARM_LENGTH.si(), 30.0 * 0.01);
        assert_eq!(KF.si(), KF.value);
    }
}

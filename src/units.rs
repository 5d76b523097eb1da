//! Symbolic unit (dimension) checking of the paper's equations.
//!
//! A [`Dim`] is a product of powers of the three SI base dimensions that the
//! paper needs: mass (kg), length (m) and time (s). There are no numeric
//! quantities here: the point is to check, symbol by symbol, whether the terms
//! of an equation *as printed* in Ali & Jaber, "Comparing Dynamic Model and
//! Flight Control of Plus and Cross Quadcopter Configurations", have the same
//! unit as its left-hand side.
//!
//! # Conventions
//! - **Angles are dimensionless** (radian = 1), so an angular speed in rad/s has
//!   the dimension s⁻¹ ([`RAD_PER_S`] equals [`PER_S`]) and trigonometric
//!   factors such as `cos φ` are [`DIMENSIONLESS`].
//! - The units of the paper's constants are taken from its Table 1 exactly as
//!   printed: K_f in N·s², K_h (K_H) in N·m·s², J_r in kg·m², K_d in kg/m,
//!   L in m, m in kg; the inertias of Table 2 in kg·m².
//! - The control inputs are typed as the paper defines them in Eqs 22 and 29:
//!   u1 is a force (N), u2, u3, u4 are moments (N·m).
//!
//! The table of checks is the paper's, [`crate::paper::printed::printed_equation_units`];
//! each [`UnitCheck`] lists the printed terms of one equation with their dimensions, and
//! [`UnitCheck::mismatches`] returns those that differ from the left-hand side.

use serde::Serialize;
use std::fmt;
use std::ops::{Div, Mul};

/// A physical dimension kg^mass · m^length · s^time.
///
/// Angles are dimensionless by convention (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct Dim {
    /// Exponent of the kilogram.
    pub mass: i8,
    /// Exponent of the metre.
    pub length: i8,
    /// Exponent of the second.
    pub time: i8,
}

impl Dim {
    /// The dimension kg^mass · m^length · s^time.
    pub const fn new(mass: i8, length: i8, time: i8) -> Self {
        Self { mass, length, time }
    }

    /// Product of two dimensions (exponents add); usable in constants.
    pub const fn times(self, other: Dim) -> Dim {
        Dim::new(
            self.mass + other.mass,
            self.length + other.length,
            self.time + other.time,
        )
    }

    /// Quotient of two dimensions (exponents subtract); usable in constants.
    pub const fn per(self, other: Dim) -> Dim {
        Dim::new(
            self.mass - other.mass,
            self.length - other.length,
            self.time - other.time,
        )
    }

    /// Integer power (exponents multiply); usable in constants.
    pub const fn pow(self, n: i8) -> Dim {
        Dim::new(self.mass * n, self.length * n, self.time * n)
    }

    /// The reciprocal dimension, `self.pow(-1)`.
    pub const fn recip(self) -> Dim {
        self.pow(-1)
    }

    /// Whether all exponents are zero.
    pub const fn is_dimensionless(self) -> bool {
        self.mass == 0 && self.length == 0 && self.time == 0
    }

    /// Sum of the absolute differences of the exponents: 0 when the dimensions
    /// agree, and for instance 1 between N·m·s and N·m.
    pub fn exponent_distance(self, other: Dim) -> u32 {
        let d = |a: i8, b: i8| (i32::from(a) - i32::from(b)).unsigned_abs();
        d(self.mass, other.mass) + d(self.length, other.length) + d(self.time, other.time)
    }
}

impl Mul for Dim {
    type Output = Dim;
    fn mul(self, rhs: Dim) -> Dim {
        self.times(rhs)
    }
}

impl Div for Dim {
    type Output = Dim;
    fn div(self, rhs: Dim) -> Dim {
        self.per(rhs)
    }
}

fn superscript(n: i8) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::new();
    if n < 0 {
        out.push('⁻');
    }
    for c in i32::from(n).unsigned_abs().to_string().chars() {
        if let Some(d) = c.to_digit(10) {
            out.push(DIGITS[d as usize]);
        }
    }
    out
}

impl fmt::Display for Dim {
    /// Base-unit form, e.g. `kg·m²·s⁻¹`; `1` for a dimensionless quantity.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_dimensionless() {
            return f.write_str("1");
        }
        let parts: Vec<String> = [("kg", self.mass), ("m", self.length), ("s", self.time)]
            .iter()
            .filter(|(_, e)| *e != 0)
            .map(|(sym, e)| {
                if *e == 1 {
                    (*sym).to_string()
                } else {
                    format!("{sym}{}", superscript(*e))
                }
            })
            .collect();
        f.write_str(&parts.join("·"))
    }
}

/// Dimensionless (also: radian, trigonometric functions, C_D, √2, ½).
pub const DIMENSIONLESS: Dim = Dim::new(0, 0, 0);
/// Radian: dimensionless by convention.
pub const RAD: Dim = DIMENSIONLESS;
/// Kilogram.
pub const KG: Dim = Dim::new(1, 0, 0);
/// Metre.
pub const M: Dim = Dim::new(0, 1, 0);
/// Second.
pub const S: Dim = Dim::new(0, 0, 1);
/// Per second (s⁻¹), e.g. a frequency.
pub const PER_S: Dim = S.recip();
/// Radian per second: s⁻¹, angles being dimensionless.
pub const RAD_PER_S: Dim = RAD.per(S);
/// Radian per second squared: s⁻².
pub const RAD_PER_S2: Dim = RAD.per(S.pow(2));
/// Square metre.
pub const M2: Dim = M.pow(2);
/// Metre per second.
pub const M_PER_S: Dim = M.per(S);
/// Metre per second squared.
pub const M_PER_S2: Dim = M.per(S.pow(2));
/// Newton, kg·m·s⁻².
pub const N: Dim = KG.times(M_PER_S2);
/// Newton metre (moment), kg·m²·s⁻².
pub const N_M: Dim = N.times(M);
/// Joule (energy), kg·m²·s⁻²: the same dimension as [`N_M`].
pub const JOULE: Dim = N.times(M);
/// Watt, kg·m²·s⁻³.
pub const W: Dim = JOULE.per(S);
/// Newton metre second (angular momentum), kg·m²·s⁻¹.
pub const N_M_S: Dim = N_M.times(S);
/// Newton second squared: Table 1's unit of K_f.
pub const N_S2: Dim = N.times(S.pow(2));
/// Newton metre second squared: Table 1's unit of K_h.
pub const N_M_S2: Dim = N_M.times(S.pow(2));
/// Kilogram square metre: moment of inertia (J_r, I_x, I_y, I_z).
pub const KG_M2: Dim = KG.times(M2);
/// Kilogram per metre: Table 1's unit of K_d (quadratic drag law).
pub const KG_PER_M: Dim = KG.per(M);
/// Kilogram per second: the unit a linear drag coefficient needs.
pub const KG_PER_S: Dim = KG.per(S);
/// Kilogram per cubic metre: air density ρ.
pub const KG_PER_M3: Dim = KG.per(M.pow(3));

/// The unit check of one printed equation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnitCheck {
    /// Equation number in the paper, e.g. `"Eq 9"`.
    pub id: String,
    /// What the equation is and how its left-hand side is typed.
    pub description: String,
    /// Dimension of the left-hand side.
    pub lhs: Dim,
    /// Each additive right-hand term as printed, with its dimension.
    pub rhs_terms: Vec<(String, Dim)>,
}

impl UnitCheck {
    /// The terms whose dimension differs from the left-hand side.
    pub fn mismatches(&self) -> Vec<(String, Dim)> {
        self.rhs_terms
            .iter()
            .filter(|(_, d)| *d != self.lhs)
            .cloned()
            .collect()
    }

    /// Whether every term has the dimension of the left-hand side.
    pub fn consistent(&self) -> bool {
        self.rhs_terms.iter().all(|(_, d)| *d == self.lhs)
    }

    /// The dimension of the printed term `term`, if the check lists it.
    pub fn term(&self, term: &str) -> Option<Dim> {
        self.rhs_terms
            .iter()
            .find(|(t, _)| t == term)
            .map(|(_, d)| *d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_uses_superscripts_and_middle_dots() {
        assert_eq!(N_M_S.to_string(), "kg·m²·s⁻¹");
        assert_eq!(N.to_string(), "kg·m·s⁻²");
        assert_eq!(W.to_string(), "kg·m²·s⁻³");
        assert_eq!(DIMENSIONLESS.to_string(), "1");
        assert_eq!(KG_PER_M.to_string(), "kg·m⁻¹");
        assert_eq!(Dim::new(0, -12, 0).to_string(), "m⁻¹²");
        assert_eq!(PER_S.to_string(), "s⁻¹");
    }

    #[test]
    fn algebra() {
        assert_eq!(N * M, N_M);
        assert_eq!(N_M / S, W);
        assert_eq!(KG * M_PER_S2, N);
        assert_eq!(M.pow(3).recip(), Dim::new(0, -3, 0));
        assert_eq!(RAD_PER_S, PER_S);
        assert_eq!(N_M_S.exponent_distance(N_M), 1);
        assert_eq!(N.exponent_distance(N), 0);
        assert!((N / N).is_dimensionless());
    }
}

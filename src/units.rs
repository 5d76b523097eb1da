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
//! [`printed_equation_units`] is the table of checks; each [`UnitCheck`] lists
//! the printed terms of one equation with their dimensions, and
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

fn check(id: &str, description: &str, lhs: Dim, terms: &[(&str, Dim)]) -> UnitCheck {
    UnitCheck {
        id: id.to_string(),
        description: description.to_string(),
        lhs,
        rhs_terms: terms.iter().map(|(t, d)| ((*t).to_string(), *d)).collect(),
    }
}

/// Unit checks of the paper's equations as printed, with Table 1's units.
///
/// Symbols: K_f [`N_S2`], K_h [`N_M_S2`], J_r and I_x, I_y, I_z [`KG_M2`],
/// K_d [`KG_PER_M`], L (l) [`M`], m [`KG`], g [`M_PER_S2`], ρ [`KG_PER_M3`],
/// A [`M2`], angular speeds Ω_i, Ω_r, p, q, r, φ̇, θ̇, ψ̇ [`RAD_PER_S`], u1 [`N`],
/// u2..u4 [`N_M`] (Eqs 22 and 29 define them as moments).
pub fn printed_equation_units() -> Vec<UnitCheck> {
    let kf = N_S2;
    let kh = N_M_S2;
    let jr = KG_M2;
    let inertia = KG_M2;
    let kd = KG_PER_M;
    let l = M;
    let mass = KG;
    let g = M_PER_S2;
    let omega = RAD_PER_S;
    let rate = RAD_PER_S;
    let accel = M_PER_S2;
    let speed = M_PER_S;
    let u1 = N;
    let u_moment = N_M;
    vec![
        check(
            "Eq 4",
            "Angular balance J W + W × J W + M_G = M_B − M_d, a moment balance (N·m)",
            N_M,
            &[
                ("J W", inertia * rate),
                ("W × J W", rate * inertia * rate),
                ("M_G", N_M),
                ("M_B", N_M),
                ("M_d", N_M),
            ],
        ),
        check(
            "Eq 9",
            "Gyroscopic moment M_G = (0, 0, J_r Ω_r), a moment (N·m) in Eq 4",
            N_M,
            &[("J_r Ω_r", jr * omega)],
        ),
        check("Eq 15", "Weight F_g = m g (N)", N, &[("m g", mass * g)]),
        check(
            "Eq 16",
            "Rotor thrust F_i = K_f Ω_i² (N)",
            N,
            &[("K_f Ω_i²", kf * omega.pow(2))],
        ),
        check(
            "Eq 17",
            "Hub torque M_i = K_h Ω_i² (N·m)",
            N_M,
            &[("K_h Ω_i²", kh * omega.pow(2))],
        ),
        check(
            "Eq 18",
            "Cross roll moment M_φ = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2 (N·m)",
            N_M,
            &[("Ω_i² L K_f / √2", omega.pow(2) * l * kf)],
        ),
        check(
            "Eq 20",
            "Yaw moment M_ψ = K_H (Ω1² − Ω2² + Ω3² − Ω4²) (N·m)",
            N_M,
            &[("K_H Ω_i²", kh * omega.pow(2))],
        ),
        check(
            "Eq 22 u1",
            "Collective thrust u1 = (Σ Ω_i²) K_f (N)",
            u1,
            &[("Ω_i² K_f", omega.pow(2) * kf)],
        ),
        check(
            "Eq 22 u2",
            "Roll input u2 = (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2, a moment (N·m)",
            u_moment,
            &[("Ω_i² L K_f / √2", omega.pow(2) * l * kf)],
        ),
        check(
            "Eq 23",
            "Cross mixer Ω_i² = ¼ (u1/K_f ± √2 u2/(L K_f) ± √2 u3/(L K_f) ± u4/K_H) (s⁻²)",
            omega.pow(2),
            &[
                ("u1 / K_f", u1 / kf),
                ("√2 u2 / (L K_f)", u_moment / (l * kf)),
                ("√2 u3 / (L K_f)", u_moment / (l * kf)),
                ("u4 / K_H", u_moment / kh),
            ],
        ),
        check(
            "Eq 30 row 4",
            "Plus mixer, printed row 4: Ω4² = ¼ (u1/k_f + u2/(L k_f) − k_H u4) (s⁻²)",
            omega.pow(2),
            &[
                ("u1 / k_f", u1 / kf),
                ("u2 / (L k_f)", u_moment / (l * kf)),
                ("k_H u4", kh * u_moment),
            ],
        ),
        check(
            "Eq 35",
            "Translation m r̈ = (0, 0, −m g) + R (0, 0, F_th) − F_d (N)",
            mass * accel,
            &[("m g", mass * g), ("R F_th", DIMENSIONLESS * N), ("F_d", N)],
        ),
        check(
            "Eq 36",
            "Quadratic drag F_d = K_d ṙ² with Table 1's K_d in kg/m (N)",
            N,
            &[("K_d ṙ²", kd * speed.pow(2))],
        ),
        check(
            "Eq 37",
            "Drag constant K_d = ½ ρ C_D A, Table 1's unit kg/m",
            kd,
            &[("½ ρ C_D A", DIMENSIONLESS * KG_PER_M3 * DIMENSIONLESS * M2)],
        ),
        check(
            "Eq 38",
            "Angular balance J ω̇ + ω × J ω + [p q r] + (0, 0, J_r Ω) = (l u2, l u3, u1) (N·m)",
            inertia * RAD_PER_S2,
            &[
                ("ω × J ω", rate * inertia * rate),
                ("[p q r]", rate),
                ("J_r Ω", jr * omega),
                ("l u2", l * u_moment),
                ("l u3", l * u_moment),
                ("u1", u1),
            ],
        ),
        check(
            "Eq 39",
            "Roll acceleration φ̈ (s⁻²)",
            RAD_PER_S2,
            &[
                ("ψ̇ θ̇ (I_y − I_z)/I_x", rate * rate * inertia / inertia),
                ("(J_r/I_x) θ̇ Ω_r", jr / inertia * rate * omega),
                ("(l/I_x) u2", l / inertia * u_moment),
            ],
        ),
        check(
            "Eq 40",
            "Pitch acceleration θ̈ (s⁻²)",
            RAD_PER_S2,
            &[
                ("ψ̇ φ̇ (I_y − I_x)/I_z", rate * rate * inertia / inertia),
                ("(J_r/I_x) θ̇ Ω_r", jr / inertia * rate * omega),
                ("(l/I_y) u3", l / inertia * u_moment),
            ],
        ),
        check(
            "Eq 41",
            "Yaw acceleration ψ̈ (s⁻²)",
            RAD_PER_S2,
            &[
                ("φ̇ θ̇ (I_y − I_z)/I_x", rate * rate * inertia / inertia),
                ("(l/I_z) u4", l / inertia * u_moment),
            ],
        ),
        check(
            "Eq 42",
            "Translation m r̈ = (0, 0, −m g) + R_b^v (0, 0, u1) − K_d ṙ with Table 1's K_d in kg/m (N)",
            mass * accel,
            &[
                ("m g", mass * g),
                ("R_b^v u1", DIMENSIONLESS * u1),
                ("K_d ṙ", kd * speed),
            ],
        ),
        check(
            "Eq 43",
            "Translation, expanded: m r̈ = (0, 0, −m g) + (trig) u1 − K_d ṙ (N)",
            mass * accel,
            &[
                ("m g", mass * g),
                ("(Sφ Sψ + Cφ Sθ Cψ) u1", DIMENSIONLESS * u1),
                ("K_d ẋ", kd * speed),
            ],
        ),
        check(
            "Eq 44",
            "ẍ = (u1/m)(Sφ Sψ + Cφ Sθ Cψ) − (K_dx/m) ẋ (m·s⁻²)",
            accel,
            &[
                ("(u1/m)(Sφ Sψ + Cφ Sθ Cψ)", u1 / mass),
                ("(K_dx/m) ẋ", kd / mass * speed),
            ],
        ),
        check(
            "Eq 45",
            "ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ (m·s⁻²)",
            accel,
            &[
                ("(u1/m)(Cφ Sψ Sθ + Sφ Cψ)", u1 / mass),
                ("(K_dy/m) ẏ", kd / mass * speed),
            ],
        ),
        check(
            "Eq 47",
            "Motor power P = M_i Ω_i (W)",
            W,
            &[("M_i Ω_i", N_M * omega)],
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn find(id: &str) -> UnitCheck {
        printed_equation_units()
            .into_iter()
            .find(|c| c.id == id)
            .unwrap_or_else(|| panic!("no unit check {id}"))
    }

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

    #[test]
    fn ids_are_unique() {
        let table = printed_equation_units();
        let mut ids: Vec<&str> = table.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), table.len());
    }

    #[test]
    fn eq9_is_angular_momentum_not_moment() {
        let c = find("Eq 9");
        assert!(!c.consistent());
        let mm = c.mismatches();
        assert_eq!(mm.len(), 1);
        assert_eq!(mm[0].1, N_M_S);
        assert_eq!(c.lhs, N_M);
    }

    #[test]
    fn eq4_has_an_angular_momentum_among_moments() {
        let c = find("Eq 4");
        let mm = c.mismatches();
        assert_eq!(mm.len(), 1);
        assert_eq!((mm[0].0.as_str(), mm[0].1), ("J W", N_M_S));
        assert_eq!(c.term("W × J W"), Some(N_M));
    }

    #[test]
    fn eq47_power_is_watts() {
        let c = find("Eq 47");
        assert!(c.consistent());
        assert_eq!(c.lhs, W);
        assert!(c.mismatches().is_empty());
    }

    #[test]
    fn constants_and_drag_law() {
        assert!(find("Eq 15").consistent());
        assert!(find("Eq 16").consistent());
        assert!(find("Eq 17").consistent());
        assert!(find("Eq 18").consistent());
        assert!(find("Eq 20").consistent());
        assert!(find("Eq 36").consistent());
        assert!(find("Eq 37").consistent());
        assert!(find("Eq 23").consistent());
        assert!(find("Eq 35").consistent());
    }

    #[test]
    fn euler_equations_double_count_the_arm() {
        for id in ["Eq 39", "Eq 40", "Eq 41"] {
            let c = find(id);
            let mm = c.mismatches();
            assert_eq!(mm.len(), 1, "{id}: {mm:?}");
            assert!(mm[0].0.starts_with("(l/"));
            assert_eq!(mm[0].1, M_PER_S2, "{id}");
        }
        let c39 = find("Eq 39");
        assert_eq!(c39.term("(J_r/I_x) θ̇ Ω_r"), Some(RAD_PER_S2));
        assert_eq!(c39.term("ψ̇ θ̇ (I_y − I_z)/I_x"), Some(RAD_PER_S2));
    }

    #[test]
    fn linear_drag_with_table1_unit_mismatches() {
        for id in ["Eq 42", "Eq 43"] {
            let c = find(id);
            assert_eq!(c.lhs, N);
            let mm = c.mismatches();
            assert_eq!(mm.len(), 1, "{id}");
            assert_eq!(mm[0].1, KG_PER_S);
        }
        for id in ["Eq 44", "Eq 45"] {
            let c = find(id);
            let mm = c.mismatches();
            assert_eq!(mm.len(), 1, "{id}");
            assert_eq!(mm[0].1, PER_S);
        }
    }

    #[test]
    fn eq38_and_eq30_row4() {
        let c = find("Eq 38");
        let names: Vec<String> = c.mismatches().into_iter().map(|(t, _)| t).collect();
        assert_eq!(names, ["[p q r]", "J_r Ω", "l u2", "l u3", "u1"]);
        let c = find("Eq 30 row 4");
        let mm = c.mismatches();
        assert_eq!(mm.len(), 1);
        assert_eq!(mm[0].0, "k_H u4");
    }
}

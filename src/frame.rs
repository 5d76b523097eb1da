//! Frame geometry: where the rotors are, which way they spin, and the effectiveness
//! matrix derived from that.
//!
//! # Conventions
//! Body frame B: x out of the nose, y to the left, z up. A rotor sits at (x_i, y_i) in
//! B, pushes F_i = K_f Ω_i² along +z_B (Eq 16) and puts the hub torque K_h Ω_i² (Eq 17)
//! on the body about z_B, opposite to its spin: +z for a clockwise rotor (seen from
//! above), −z for a counter-clockwise one. With s_i = −1 for clockwise and +1 for
//! counter-clockwise (the sign of the rotor's spin vector along +z_B):
//!
//! - u1 = Σ F_i (collective thrust, N)
//! - u2 = Σ y_i F_i (roll moment, N·m: positive lowers the right side)
//! - u3 = −Σ x_i F_i (pitch moment, N·m: positive lowers the nose)
//! - u4 = −Σ s_i K_h Ω_i² (yaw moment, N·m: positive turns the nose left)
//!
//! so the wrench is u = B w with w = (Ω_1², …, Ω_n²) and column i of B equal to
//! (K_f, y_i K_f, −x_i K_f, −s_i K_h). The residual rotor speed (Eq 10) is
//! Ω_r = Σ s_i Ω_i (clockwise rotors count negative).
//!
//! # Presets
//! Rotor 1 is the front rotor (plus forms) or the front-right one (X forms); numbering
//! runs clockwise seen from above; spins alternate starting clockwise. For the quads
//! this is the table of the reference model (derived from Eqs 21 and 24–27):
//!
//! | rotor | plus | cross | spin |
//! |---|---|---|---|
//! | 1 | (+L, 0) | (+L/√2, −L/√2) | clockwise |
//! | 2 | (0, −L) | (−L/√2, −L/√2) | counter-clockwise |
//! | 3 | (−L, 0) | (−L/√2, +L/√2) | clockwise |
//! | 4 | (0, +L) | (+L/√2, +L/√2) | counter-clockwise |
//!
//! The cross frame is the plus frame yawed by 45°.

use crate::error::{Error, LayoutFault, Result};
use crate::params::{Params, ParamsSpec};
use nalgebra::{SMatrix, SVector};

/// Two rotors closer than this fraction of the frame's reach (its largest arm) are at
/// one place, and a rotor that close to the centre is at the centre: 0.1 % of a 0.3 m
/// arm is 0.3 mm, far below any airframe's tolerance, and far above round-off.
pub const COINCIDENCE: f64 = 1e-3;

/// |cos| or |sin| of a whole number of quarter-turns below this is an exact zero: the
/// round-off of `cos(π/2)` is 6.1e−17, and no other angle of a regular layout of 4, 6 or
/// 8 rotors comes within 0.38 of zero.
pub const QUARTER_TURN_ZERO: f64 = 1e-15;

/// Spin direction of a rotor, seen from above.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spin {
    /// Clockwise seen from above: spin vector along −z_B, hub torque on the body +z.
    Clockwise,
    /// Counter-clockwise seen from above: spin vector along +z_B, hub torque −z.
    CounterClockwise,
}

impl Spin {
    /// s_i: the sign of the spin vector along +z_B (−1 clockwise, +1 counter-clockwise).
    pub fn sign(self) -> f64 {
        match self {
            Spin::Clockwise => -1.0,
            Spin::CounterClockwise => 1.0,
        }
    }
}

/// One rotor: its hub position in the body x–y plane (m) and its spin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotor {
    /// x_i, m (positive forward).
    pub x: f64,
    /// y_i, m (positive left).
    pub y: f64,
    /// Spin direction.
    pub spin: Spin,
}

/// A validated layout of `R` rotors.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry<const R: usize> {
    name: String,
    rotors: [Rotor; R],
}

impl<const R: usize> Geometry<R> {
    /// Validates a layout: finite positions, no rotor at the centre, no two rotors at
    /// the same place (each within [`COINCIDENCE`] of the largest arm). Rank (controllability of
    /// all four wrench components) is checked by the mixer.
    pub fn new(name: impl Into<String>, rotors: [Rotor; R]) -> Result<Self> {
        let name = name.into();
        let bad = |fault: LayoutFault| Error::Layout {
            frame: name.clone(),
            fault,
        };
        if R == 0 {
            return Err(bad(LayoutFault::NoRotors));
        }
        for (i, r) in rotors.iter().enumerate() {
            if !r.x.is_finite() || !r.y.is_finite() {
                return Err(bad(LayoutFault::NonFinitePosition {
                    rotor: i + 1,
                    x: r.x,
                    y: r.y,
                }));
            }
        }
        let reach = rotors.iter().map(|r| r.x.hypot(r.y)).fold(0.0, f64::max);
        let tol = COINCIDENCE * reach;
        for (i, r) in rotors.iter().enumerate() {
            if r.x.hypot(r.y) <= tol {
                return Err(bad(LayoutFault::AtCentre {
                    rotor: i + 1,
                    x: r.x,
                    y: r.y,
                }));
            }
            for (j, o) in rotors.iter().enumerate().skip(i + 1) {
                if (r.x - o.x).hypot(r.y - o.y) <= tol {
                    return Err(bad(LayoutFault::Coincident {
                        first: i + 1,
                        second: j + 1,
                        x: r.x,
                        y: r.y,
                    }));
                }
            }
        }
        Ok(Geometry { name, rotors })
    }

    /// A regular layout of `R` rotors on a circle of radius `arm_length`: rotor 1 at
    /// the front (`x_form = false`) or half a spacing to the right of it (`x_form =
    /// true`), numbered clockwise from above, spins alternating from clockwise.
    pub fn regular(name: impl Into<String>, arm_length: f64, x_form: bool) -> Result<Self> {
        let n = R as f64;
        let step = std::f64::consts::TAU / n;
        let offset = if x_form { step / 2.0 } else { 0.0 };
        let rotors = std::array::from_fn(|k| {
            // Clockwise from above = decreasing angle from +x towards −y.
            let angle = -(k as f64) * step - offset;
            // cos and sin of whole quarter-turns are exact zeros, not round-off.
            let snap = |v: f64| if v.abs() < QUARTER_TURN_ZERO { 0.0 } else { v };
            Rotor {
                x: arm_length * snap(angle.cos()),
                y: arm_length * snap(angle.sin()),
                spin: if k % 2 == 0 {
                    Spin::Clockwise
                } else {
                    Spin::CounterClockwise
                },
            }
        });
        Geometry::new(name, rotors)
    }

    /// The frame's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The rotors, in order.
    pub fn rotors(&self) -> &[Rotor; R] {
        &self.rotors
    }

    /// s_i per rotor (−1 clockwise, +1 counter-clockwise).
    pub fn spin_signs(&self) -> SVector<f64, R> {
        SVector::from_fn(|i, _| self.rotors[i].spin.sign())
    }

    /// The effectiveness matrix B: (u1, u2, u3, u4) = B (Ω_1², …, Ω_R²). Column i is
    /// (K_f, y_i K_f, −x_i K_f, −s_i K_h); see the module docs.
    pub fn effectiveness(&self, kf: f64, kh: f64) -> SMatrix<f64, 4, R> {
        SMatrix::from_fn(|row, i| {
            let r = &self.rotors[i];
            match row {
                0 => kf,
                1 => r.y * kf,
                2 => -r.x * kf,
                _ => -r.spin.sign() * kh,
            }
        })
    }

    /// Ω_r = Σ s_i Ω_i (Eq 10): the net rotor spin about +z_B, rad/s.
    pub fn omega_r(&self, speeds: &SVector<f64, R>) -> f64 {
        self.spin_signs().dot(speeds)
    }
}

/// The preset frames. [`Frame::QUADS`] are the paper's two.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Frame {
    /// Quad, rotors on the body axes (the paper's plus configuration).
    Plus,
    /// Quad, rotors on the diagonals (the paper's cross configuration).
    Cross,
    /// Hexa, rotor 1 at the front.
    HexaPlus,
    /// Hexa, rotors 1 and 6 either side of the nose.
    HexaX,
    /// Octo, rotor 1 at the front.
    OctaPlus,
    /// Octo, rotors 1 and 8 either side of the nose.
    OctaX,
}

impl Frame {
    /// Every preset.
    pub const ALL: [Frame; 6] = [
        Frame::Plus,
        Frame::Cross,
        Frame::HexaPlus,
        Frame::HexaX,
        Frame::OctaPlus,
        Frame::OctaX,
    ];

    /// The paper's two quads.
    pub const QUADS: [Frame; 2] = [Frame::Plus, Frame::Cross];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Frame::Plus => "plus",
            Frame::Cross => "cross",
            Frame::HexaPlus => "hexa-plus",
            Frame::HexaX => "hexa-x",
            Frame::OctaPlus => "octa-plus",
            Frame::OctaX => "octa-x",
        }
    }

    /// Number of rotors.
    pub fn rotor_count(self) -> usize {
        match self {
            Frame::Plus | Frame::Cross => 4,
            Frame::HexaPlus | Frame::HexaX => 6,
            Frame::OctaPlus | Frame::OctaX => 8,
        }
    }

    /// True for the X forms (rotors straddle the nose).
    pub fn is_x_form(self) -> bool {
        matches!(self, Frame::Cross | Frame::HexaX | Frame::OctaX)
    }

    /// The preset's geometry with arm length `arm_length`; `R` must equal
    /// [`Frame::rotor_count`].
    pub fn geometry<const R: usize>(self, arm_length: f64) -> Result<Geometry<R>> {
        if R != self.rotor_count() {
            return Err(Error::internal(format!(
                "frame `{}` has {} rotors, asked for its geometry with {R}",
                self.name(),
                self.rotor_count()
            )));
        }
        crate::error::ensure_positive("arm_length", arm_length)?;
        Geometry::regular(self.name(), arm_length, self.is_x_form())
    }

    /// The paper's parameters for this frame: Table 2's inertia and Table 1's drag of
    /// the plus frame for plus forms, of the cross frame for X forms (the hexa and octo
    /// presets have no data in the paper; they borrow the quad values of their form).
    pub fn paper_params(self) -> Params {
        if self.is_x_form() {
            Params::paper_cross()
        } else {
            Params::paper_plus()
        }
    }

    /// The paper's raw values for this frame.
    pub fn paper_spec(self) -> ParamsSpec {
        self.paper_params().spec()
    }

    /// The accepted names, comma-separated.
    pub fn names() -> String {
        Frame::ALL.map(Frame::name).join(", ")
    }
}

crate::error::name_enum!(Frame, "frame");

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Matrix4;

    #[test]
    fn quad_b_matrices_equal_the_spec() {
        let p = Params::paper_plus();
        let (l, kf, kh) = (p.arm_length, p.kf, p.kh);
        let plus = Frame::Plus.geometry::<4>(l).unwrap().effectiveness(kf, kh);
        #[rustfmt::skip]
        let want_plus = Matrix4::new(
            kf, kf, kf, kf,
            0.0, -l * kf, 0.0, l * kf,
            -l * kf, 0.0, l * kf, 0.0,
            kh, -kh, kh, -kh,
        );
        assert_relative_eq!(plus, want_plus, epsilon = 1e-18);
        let a = l * kf / 2f64.sqrt();
        let cross = Frame::Cross.geometry::<4>(l).unwrap().effectiveness(kf, kh);
        #[rustfmt::skip]
        let want_cross = Matrix4::new(
            kf, kf, kf, kf,
            -a, -a, a, a,
            -a, a, a, -a,
            kh, -kh, kh, -kh,
        );
        assert_relative_eq!(cross, want_cross, epsilon = 1e-18);
    }

    #[test]
    fn omega_r_counts_clockwise_negative() {
        let g = Frame::Plus.geometry::<4>(0.3).unwrap();
        let w = SVector::<f64, 4>::new(1.0, 2.0, 3.0, 4.0);
        assert_eq!(g.omega_r(&w), -1.0 + 2.0 - 3.0 + 4.0);
    }

    #[test]
    fn wrong_rotor_count_is_an_error() {
        assert!(Frame::Plus.geometry::<6>(0.3).is_err());
    }

    #[test]
    fn degenerate_layouts_are_rejected() {
        let r = |x, y, spin| Rotor { x, y, spin };
        let cw = Spin::Clockwise;
        let ccw = Spin::CounterClockwise;
        let centre = Geometry::new(
            "t",
            [
                r(0.0, 0.0, cw),
                r(0.0, -1.0, ccw),
                r(-1.0, 0.0, cw),
                r(0.0, 1.0, ccw),
            ],
        );
        assert!(centre.unwrap_err().to_string().contains("centre"));
        let same = Geometry::new(
            "t",
            [
                r(1.0, 0.0, cw),
                r(1.0, 0.0, ccw),
                r(-1.0, 0.0, cw),
                r(0.0, 1.0, ccw),
            ],
        );
        assert!(same.unwrap_err().to_string().contains("coincide"));
    }

    #[test]
    fn spin_signs() {
        assert_eq!(Spin::Clockwise.sign(), -1.0);
        assert_eq!(Spin::CounterClockwise.sign(), 1.0);
        let g = Frame::HexaPlus.geometry::<6>(0.3).unwrap();
        let want = SVector::<f64, 6>::from_fn(|i, _| if i % 2 == 0 { -1.0 } else { 1.0 });
        assert_eq!(g.spin_signs(), want);
    }

    #[test]
    fn regular_layouts_follow_the_numbering() {
        let l = 0.25;
        // Quarter-turns are exact zeros, not round-off.
        let plus = Frame::Plus.geometry::<4>(l).unwrap();
        let xy: Vec<(f64, f64)> = plus.rotors().iter().map(|r| (r.x, r.y)).collect();
        assert_eq!(xy, vec![(l, 0.0), (0.0, -l), (-l, 0.0), (0.0, l)]);
        assert_eq!(plus.name(), "plus");
        // Every preset: rotor k at angle −k·2π/n (− half a spacing for X forms).
        for frame in Frame::ALL {
            let n = frame.rotor_count();
            let check = |rotors: &[Rotor]| {
                assert_eq!(rotors.len(), n);
                let step = std::f64::consts::TAU / n as f64;
                let offset = if frame.is_x_form() { step / 2.0 } else { 0.0 };
                for (k, r) in rotors.iter().enumerate() {
                    let a = -(k as f64) * step - offset;
                    assert!((r.x - l * a.cos()).abs() < 1e-15, "{frame} rotor {k}");
                    assert!((r.y - l * a.sin()).abs() < 1e-15, "{frame} rotor {k}");
                    let spin = if k % 2 == 0 {
                        Spin::Clockwise
                    } else {
                        Spin::CounterClockwise
                    };
                    assert_eq!(r.spin, spin, "{frame} rotor {k}");
                }
            };
            match n {
                4 => check(frame.geometry::<4>(l).unwrap().rotors()),
                6 => check(frame.geometry::<6>(l).unwrap().rotors()),
                _ => check(frame.geometry::<8>(l).unwrap().rotors()),
            }
        }
    }

    #[test]
    fn preset_properties() {
        let counts = [4, 4, 6, 6, 8, 8];
        let x_forms = [false, true, false, true, false, true];
        for (i, f) in Frame::ALL.into_iter().enumerate() {
            assert_eq!(f.rotor_count(), counts[i], "{f}");
            assert_eq!(f.is_x_form(), x_forms[i], "{f}");
            assert_eq!(f.name().parse::<Frame>().unwrap(), f);
            let want = if x_forms[i] {
                ParamsSpec::PAPER_CROSS
            } else {
                ParamsSpec::PAPER_PLUS
            };
            assert_eq!(f.paper_spec(), want, "{f}");
            assert_eq!(f.paper_params().spec(), want, "{f}");
        }
        assert_eq!(
            Frame::names(),
            "plus, cross, hexa-plus, hexa-x, octa-plus, octa-x"
        );
        assert_eq!(Frame::HexaX.to_string(), "hexa-x");
        assert!(Frame::Plus.geometry::<4>(0.0).is_err());
        assert!(Frame::OctaX.geometry::<8>(0.3).is_ok());
    }

    #[test]
    fn effectiveness_of_an_irregular_layout() {
        let r = |x, y, spin| Rotor { x, y, spin };
        let g = Geometry::new(
            "irregular",
            [
                r(0.4, 0.1, Spin::Clockwise),
                r(-0.2, -0.3, Spin::CounterClockwise),
                r(-0.1, 0.25, Spin::Clockwise),
                r(0.05, 0.35, Spin::CounterClockwise),
            ],
        )
        .unwrap();
        let (kf, kh) = (2.0, 0.5);
        let b = g.effectiveness(kf, kh);
        for (i, rot) in g.rotors().iter().enumerate() {
            let col = [kf, rot.y * kf, -rot.x * kf, -rot.spin.sign() * kh];
            for (row, want) in col.iter().enumerate() {
                assert_eq!(b[(row, i)], *want, "row {row} rotor {i}");
            }
        }
        let w = SVector::<f64, 4>::new(1.0, 10.0, 100.0, 1000.0);
        assert_eq!(g.omega_r(&w), -1.0 + 10.0 - 100.0 + 1000.0);
    }
}

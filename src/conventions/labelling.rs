//! Labellings: every way of numbering, spinning and orienting a quad, and the physics
//! each one implies (its effectiveness matrix and its residual-speed coefficients).

use crate::error::Result;
use crate::frame::{Frame, Geometry, Rotor, Spin};
use nalgebra::Matrix4;
use serde::Serialize;

/// Rotor numberings of a quad: 4!.
pub const NUMBERINGS: usize = 24;
/// Spin assignments: each of the four rotors clockwise or counter-clockwise, 2⁴.
pub const SPIN_ASSIGNMENTS: usize = 16;
/// Body-axis conventions: y left or right times z up or down (x is forward in all).
pub const AXIS_CONVENTIONS: usize = 4;
/// Signs of the hub torque: against the rotor's spin (the physics) or along it.
pub const HUB_SIGNS: usize = 2;
/// Labellings per frame: 24 × 16 × 4 × 2 = 3072.
pub const LABELLINGS: usize = NUMBERINGS * SPIN_ASSIGNMENTS * AXIS_CONVENTIONS * HUB_SIGNS;

/// Where the body y axis points (x points out of the nose in every convention).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum YAxis {
    /// Out of the left side (the paper's text and the crate).
    Left,
    /// Out of the right side (the aerospace x-forward, y-right, z-down habit).
    Right,
}

/// Where the body z axis points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ZAxis {
    /// Up, out of the top (the paper's text and the crate).
    Up,
    /// Down.
    Down,
}

/// The sign given to the hub torque (Eq 17) on the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HubTorque {
    /// Against the rotor's spin: the reaction of the air's drag on the blades (physics,
    /// and the paper's words below Eq 17).
    OpposesSpin,
    /// Along the rotor's spin (a sign slip some models make).
    AlongSpin,
}

impl YAxis {
    /// +1 for left, −1 for right: the factor on the pitch moment about e_y.
    pub fn sign(self) -> f64 {
        match self {
            YAxis::Left => 1.0,
            YAxis::Right => -1.0,
        }
    }
}

impl ZAxis {
    /// +1 for up, −1 for down: the factor on every component along e_z.
    pub fn sign(self) -> f64 {
        match self {
            ZAxis::Up => 1.0,
            ZAxis::Down => -1.0,
        }
    }
}

impl HubTorque {
    /// +1 when the hub torque opposes the spin, −1 when it follows it.
    pub fn sign(self) -> f64 {
        match self {
            HubTorque::OpposesSpin => 1.0,
            HubTorque::AlongSpin => -1.0,
        }
    }
}

/// One labelling of a quad: which place each rotor number takes, which way each spins
/// (seen from above), and the body-axis and hub-torque conventions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Labelling {
    /// `seats[i]`: rotor i + 1 of the labelling sits where the crate's rotor
    /// `seats[i] + 1` of the same frame sits (a permutation of 0..4).
    pub seats: [usize; 4],
    /// Spin of rotor i + 1, seen from above.
    pub spins: [Spin; 4],
    /// Body y axis.
    pub y: YAxis,
    /// Body z axis.
    pub z: ZAxis,
    /// Hub-torque sign.
    pub hub: HubTorque,
}

/// The `k`-th permutation of 0..4 in lexicographic order (`k` < 24).
fn permutation(mut k: usize) -> [usize; 4] {
    let mut pool = vec![0, 1, 2, 3];
    let mut out = [0; 4];
    let factorials = [6, 2, 1, 1];
    for (slot, f) in out.iter_mut().zip(factorials) {
        *slot = pool.remove(k / f);
        k %= f;
    }
    out
}

/// The lexicographic rank of a permutation of 0..4.
fn permutation_rank(p: &[usize; 4]) -> usize {
    let factorials = [6, 2, 1, 1];
    (0..4)
        .map(|i| p[i + 1..].iter().filter(|&&q| q < p[i]).count() * factorials[i])
        .sum()
}

impl Labelling {
    /// The crate's own convention: rotor k in the crate's place k, spins clockwise,
    /// counter-clockwise, clockwise, counter-clockwise, y left, z up, hub torque against
    /// the spin.
    pub const CRATE: Labelling = Labelling {
        seats: [0, 1, 2, 3],
        spins: [
            Spin::Clockwise,
            Spin::CounterClockwise,
            Spin::Clockwise,
            Spin::CounterClockwise,
        ],
        y: YAxis::Left,
        z: ZAxis::Up,
        hub: HubTorque::OpposesSpin,
    };

    /// The labelling of index `index` (0 ≤ index < [`LABELLINGS`]); `None` beyond.
    ///
    /// Index = (((numbering · 16 + spins) · 2 + y) · 2 + z) · 2 + hub, the numbering
    /// in lexicographic order and bit k of `spins` set when rotor k + 1 turns
    /// counter-clockwise.
    pub fn from_index(index: usize) -> Option<Labelling> {
        if index >= LABELLINGS {
            return None;
        }
        let hub = if index % 2 == 0 {
            HubTorque::OpposesSpin
        } else {
            HubTorque::AlongSpin
        };
        let z = if (index / 2) % 2 == 0 {
            ZAxis::Up
        } else {
            ZAxis::Down
        };
        let y = if (index / 4) % 2 == 0 {
            YAxis::Left
        } else {
            YAxis::Right
        };
        let mask = (index / 8) % SPIN_ASSIGNMENTS;
        let spins = std::array::from_fn(|k| {
            if mask & (1 << k) == 0 {
                Spin::Clockwise
            } else {
                Spin::CounterClockwise
            }
        });
        Some(Labelling {
            seats: permutation(index / (8 * SPIN_ASSIGNMENTS)),
            spins,
            y,
            z,
            hub,
        })
    }

    /// This labelling's index (the inverse of [`Labelling::from_index`]).
    pub fn index(&self) -> usize {
        let mask: usize = (0..4)
            .filter(|&k| self.spins[k] == Spin::CounterClockwise)
            .map(|k| 1 << k)
            .sum();
        let y = usize::from(self.y == YAxis::Right);
        let z = usize::from(self.z == ZAxis::Down);
        let hub = usize::from(self.hub == HubTorque::AlongSpin);
        (((permutation_rank(&self.seats) * SPIN_ASSIGNMENTS + mask) * 2 + y) * 2 + z) * 2 + hub
    }

    /// Whether the body axes (x forward, y, z) are right-handed: y left with z up, or y
    /// right with z down.
    pub fn right_handed(&self) -> bool {
        (self.y == YAxis::Left) == (self.z == ZAxis::Up)
    }

    /// Every labelling, in index order.
    pub fn all() -> impl Iterator<Item = Labelling> {
        (0..LABELLINGS).filter_map(Labelling::from_index)
    }
}

/// Name of a place in the body x–y plane: "front", "back-left", ... (x forward, y left).
pub fn place_name(x: f64, y: f64, tolerance: f64) -> String {
    let fore = if x > tolerance {
        Some("front")
    } else if x < -tolerance {
        Some("back")
    } else {
        None
    };
    let side = if y > tolerance {
        Some("left")
    } else if y < -tolerance {
        Some("right")
    } else {
        None
    };
    match (fore, side) {
        (Some(f), Some(s)) => format!("{f}-{s}"),
        (Some(f), None) => f.to_string(),
        (None, Some(s)) => s.to_string(),
        (None, None) => "centre".to_string(),
    }
}

/// One rotor of a labelling, for display and JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RotorView {
    /// The rotor's number in the labelling, 1..4.
    pub rotor: usize,
    /// Its place ("front", "back-left", ...).
    pub place: String,
    /// Its spin seen from above ("clockwise" or "counter-clockwise").
    pub spin: &'static str,
}

/// A labelling in words, for display and JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LabellingView {
    /// Index of the labelling (see [`Labelling::from_index`]).
    pub index: usize,
    /// The four rotors.
    pub rotors: Vec<RotorView>,
    /// Body y axis.
    pub y_axis: YAxis,
    /// Body z axis.
    pub z_axis: ZAxis,
    /// Hub-torque sign.
    pub hub_torque: HubTorque,
    /// One line: "1 front cw, 2 right ccw, 3 back cw, 4 left ccw; y left, z up, hub
    /// torque against the spin".
    pub summary: String,
}

pub use crate::paper::printed::RowUnits;

/// What a labelling implies, in the paper's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derived {
    /// D⁻¹ B: the effectiveness matrix with row k divided by [`RowUnits::of_row`], so
    /// that u_k / unit_k = Σ_i b[(k, i)] Ω_i². For the quads every entry is 0 or ±1.
    pub b: Matrix4<f64>,
    /// Coefficient of Ω_i in the residual speed: the component of rotor i's spin
    /// direction along +z_B (±1).
    pub omega_r: [f64; 4],
    /// Spins seen from above.
    pub spins: [Spin; 4],
    /// Place of each rotor in arm lengths (x forward, y left, whatever the axes).
    pub places: [[f64; 2]; 4],
    /// Whether B has full rank (thrust, roll, pitch and yaw independently commandable).
    pub full_rank: bool,
}

/// |det(D⁻¹ B)| below which B counts as singular. The scaled entries are 0 or ±1 for
/// the quads, so the determinant is an integer (0, ±4, ±8, ±16) up to round-off.
pub const SINGULAR_DETERMINANT: f64 = 0.5;

/// A quad frame ready to be labelled: the crate's places and the paper's units.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledFrame {
    frame: Frame,
    places: [Rotor; 4],
    arm: f64,
    units: RowUnits,
}

impl LabelledFrame {
    /// The frame (one of [`Frame::QUADS`]) with arm length `arm` and the rotor constants
    /// `kf`, `kh`. A frame that is not a quad, or a non-positive arm, is an error.
    pub fn new(frame: Frame, arm: f64, kf: f64, kh: f64) -> Result<Self> {
        let geometry = frame.geometry::<4>(arm)?;
        let places = *geometry.rotors();
        let offset = places.iter().map(|r| r.y.abs()).fold(0.0, f64::max);
        Ok(LabelledFrame {
            frame,
            places,
            arm,
            units: RowUnits {
                kf,
                lever: offset * kf,
                kh,
            },
        })
    }

    /// The frame.
    pub fn frame(&self) -> Frame {
        self.frame
    }

    /// The paper's row units.
    pub fn units(&self) -> RowUnits {
        self.units
    }

    /// The physics of labelling `l`: B from the labelled geometry with the crate's
    /// [`Geometry::effectiveness`] (x forward, y left, z up, hub torque against the
    /// spin), then the pitch row times the y sign, the yaw row times the z and hub
    /// signs, and each row in the paper's unit.
    pub fn derive(&self, l: &Labelling) -> Result<Derived> {
        let rotors: [Rotor; 4] = std::array::from_fn(|i| Rotor {
            spin: l.spins[i],
            ..self.places[l.seats[i]]
        });
        let geometry = Geometry::new(self.frame.name(), rotors)?;
        let mut b = geometry.effectiveness(self.units.kf, self.units.kh);
        for i in 0..4 {
            b[(2, i)] *= l.y.sign();
            b[(3, i)] *= l.z.sign() * l.hub.sign();
        }
        for k in 0..4 {
            let unit = self.units.of_row(k);
            for i in 0..4 {
                b[(k, i)] /= unit;
            }
        }
        let signs = geometry.spin_signs();
        Ok(Derived {
            b,
            omega_r: std::array::from_fn(|i| l.z.sign() * signs[i]),
            spins: l.spins,
            places: std::array::from_fn(|i| [rotors[i].x / self.arm, rotors[i].y / self.arm]),
            full_rank: b.determinant().abs() > SINGULAR_DETERMINANT,
        })
    }

    /// The mirror image of `l` across the body y–z plane: every rotor moved to the place
    /// with the opposite x, and y pointing the other way. Every printed equation reads
    /// the same under `l` and its mirror except those that name places ("front").
    pub fn mirrored(&self, l: &Labelling) -> Labelling {
        let tol = 1e-9 * self.arm;
        let seats = l.seats.map(|s| {
            let p = self.places[s];
            self.places
                .iter()
                .position(|q| (q.x + p.x).abs() <= tol && (q.y - p.y).abs() <= tol)
                .unwrap_or(s)
        });
        Labelling {
            seats,
            y: match l.y {
                YAxis::Left => YAxis::Right,
                YAxis::Right => YAxis::Left,
            },
            ..*l
        }
    }

    /// Labelling `l` in words.
    pub fn view(&self, l: &Labelling) -> LabellingView {
        let tol = 1e-9 * self.arm;
        let spin_name = |s: Spin| match s {
            Spin::Clockwise => "clockwise",
            Spin::CounterClockwise => "counter-clockwise",
        };
        let rotors: Vec<RotorView> = (0..4)
            .map(|i| {
                let p = self.places[l.seats[i]];
                RotorView {
                    rotor: i + 1,
                    place: place_name(p.x, p.y, tol),
                    spin: spin_name(l.spins[i]),
                }
            })
            .collect();
        let short: Vec<String> = rotors
            .iter()
            .map(|r| {
                let s = if r.spin == "clockwise" { "cw" } else { "ccw" };
                format!("{} {} {s}", r.rotor, r.place)
            })
            .collect();
        let summary = format!(
            "{}; y {}, z {}, hub torque {} the spin",
            short.join(", "),
            match l.y {
                YAxis::Left => "left",
                YAxis::Right => "right",
            },
            match l.z {
                ZAxis::Up => "up",
                ZAxis::Down => "down",
            },
            match l.hub {
                HubTorque::OpposesSpin => "against",
                HubTorque::AlongSpin => "along",
            }
        );
        LabellingView {
            index: l.index(),
            rotors,
            y_axis: l.y,
            z_axis: l.z,
            hub_torque: l.hub,
            summary,
        }
    }
}

/// A set of labellings of one frame (a bit per index).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LabellingSet {
    bits: Vec<u64>,
}

impl LabellingSet {
    /// The empty set.
    pub fn empty() -> Self {
        LabellingSet {
            bits: vec![0; LABELLINGS.div_ceil(64)],
        }
    }

    /// Adds labelling index `i` (ignored beyond [`LABELLINGS`]).
    pub fn insert(&mut self, i: usize) {
        if i < LABELLINGS {
            self.bits[i / 64] |= 1 << (i % 64);
        }
    }

    /// Whether index `i` is in the set.
    pub fn contains(&self, i: usize) -> bool {
        i < LABELLINGS && self.bits[i / 64] & (1 << (i % 64)) != 0
    }

    /// Number of labellings in the set.
    pub fn len(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.bits.iter().all(|&w| w == 0)
    }

    /// The labellings in both sets.
    pub fn intersection(&self, other: &LabellingSet) -> LabellingSet {
        LabellingSet {
            bits: self
                .bits
                .iter()
                .zip(&other.bits)
                .map(|(a, b)| a & b)
                .collect(),
        }
    }

    /// The labellings in either set.
    pub fn union(&self, other: &LabellingSet) -> LabellingSet {
        LabellingSet {
            bits: self
                .bits
                .iter()
                .zip(&other.bits)
                .map(|(a, b)| a | b)
                .collect(),
        }
    }

    /// The indices in the set, increasing.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        (0..LABELLINGS).filter(|&i| self.contains(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_round_trip_and_cover_every_labelling_once() {
        let all: Vec<Labelling> = Labelling::all().collect();
        assert_eq!(all.len(), LABELLINGS);
        for (i, l) in all.iter().enumerate() {
            assert_eq!(l.index(), i);
            let mut s = l.seats;
            s.sort_unstable();
            assert_eq!(s, [0, 1, 2, 3], "{l:?}");
        }
        assert!(Labelling::from_index(LABELLINGS).is_none());
        for i in 1..all.len() {
            assert_ne!(all[i - 1], all[i]);
        }
        assert_eq!(permutation(0), [0, 1, 2, 3]);
        assert_eq!(permutation(23), [3, 2, 1, 0]);
    }

    #[test]
    fn the_crate_labelling_derives_the_crate_b() {
        let p = crate::params::Params::paper_plus();
        for frame in Frame::QUADS {
            let lf = LabelledFrame::new(frame, p.arm_length, p.kf, p.kh).unwrap();
            let d = lf.derive(&Labelling::CRATE).unwrap();
            let b = frame
                .geometry::<4>(p.arm_length)
                .unwrap()
                .effectiveness(p.kf, p.kh);
            for k in 0..4 {
                for i in 0..4 {
                    let want = b[(k, i)] / lf.units().of_row(k);
                    assert!((d.b[(k, i)] - want).abs() < 1e-12, "{frame} ({k},{i})");
                    assert!((d.b[(k, i)].abs() - d.b[(k, i)].abs().round()).abs() < 1e-12);
                }
            }
            assert_eq!(d.omega_r, [-1.0, 1.0, -1.0, 1.0]);
            assert!(d.full_rank);
            assert_eq!(Labelling::CRATE.index(), 10 * 8);
        }
    }

    #[test]
    fn conventions_flip_the_pitch_and_yaw_rows() {
        let lf = LabelledFrame::new(Frame::Plus, 0.3, 1e-5, 1e-6).unwrap();
        let base = lf.derive(&Labelling::CRATE).unwrap();
        let right = lf
            .derive(&Labelling {
                y: YAxis::Right,
                ..Labelling::CRATE
            })
            .unwrap();
        let down = lf
            .derive(&Labelling {
                z: ZAxis::Down,
                ..Labelling::CRATE
            })
            .unwrap();
        let along = lf
            .derive(&Labelling {
                hub: HubTorque::AlongSpin,
                ..Labelling::CRATE
            })
            .unwrap();
        for i in 0..4 {
            assert_eq!(right.b[(2, i)], -base.b[(2, i)]);
            assert_eq!(right.b[(1, i)], base.b[(1, i)]);
            assert_eq!(down.b[(3, i)], -base.b[(3, i)]);
            assert_eq!(down.omega_r[i], -base.omega_r[i]);
            assert_eq!(along.b[(3, i)], -base.b[(3, i)]);
            assert_eq!(along.omega_r[i], base.omega_r[i]);
        }
    }

    #[test]
    fn mirror_keeps_b_and_moves_front_to_back() {
        let lf = LabelledFrame::new(Frame::Cross, 0.3, 1e-5, 1e-6).unwrap();
        for l in Labelling::all().step_by(37) {
            let m = lf.mirrored(&l);
            assert_ne!(m, l);
            assert_eq!(lf.mirrored(&m), l);
            let (a, b) = (lf.derive(&l).unwrap(), lf.derive(&m).unwrap());
            assert!((a.b - b.b).amax() < 1e-12);
            assert_eq!(a.omega_r, b.omega_r);
            for i in 0..4 {
                assert!((a.places[i][0] + b.places[i][0]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn place_names_and_views() {
        assert_eq!(place_name(1.0, 0.0, 1e-9), "front");
        assert_eq!(place_name(-1.0, -1.0, 1e-9), "back-right");
        assert_eq!(place_name(0.0, 1.0, 1e-9), "left");
        assert_eq!(place_name(0.0, 0.0, 1e-9), "centre");
        let lf = LabelledFrame::new(Frame::Plus, 0.3, 1e-5, 1e-6).unwrap();
        assert_eq!(
            lf.view(&Labelling::CRATE).summary,
            "1 front cw, 2 right ccw, 3 back cw, 4 left ccw; y left, z up, hub torque against the spin"
        );
    }

    #[test]
    fn sets() {
        let mut a = LabellingSet::empty();
        let mut b = LabellingSet::empty();
        assert!(a.is_empty());
        a.insert(3);
        a.insert(3071);
        a.insert(LABELLINGS);
        b.insert(3);
        b.insert(64);
        assert_eq!(a.len(), 2);
        assert!(a.contains(3071) && !a.contains(64));
        assert_eq!(a.intersection(&b).indices().collect::<Vec<_>>(), vec![3]);
        assert_eq!(a.union(&b).len(), 3);
    }
}

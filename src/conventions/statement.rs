//! What a printed equation states, typed, and when a labelling makes it true.

use super::labelling::Derived;
use crate::frame::Spin;
use nalgebra::Matrix4;
use serde::Serialize;

/// Largest difference, in the paper's units, that still counts as equal. The compared
/// entries are small integers or quarters (0, ±¼, ±½, ±1) computed from sines and
/// cosines of multiples of 45°, so a mismatch is at least ¼ and round-off at most a few
/// 1e-16: any threshold in between decides the same way.
pub const ROUND_OFF: f64 = 1e-9;

/// A component of the wrench u = (u1, u2, u3, u4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Component {
    /// u1, collective thrust (unit K_f).
    Thrust,
    /// u2, roll moment about e_x (unit ℓ).
    Roll,
    /// u3, pitch moment about e_y (unit ℓ).
    Pitch,
    /// u4, yaw moment about e_z (unit K_h).
    Yaw,
}

impl Component {
    /// Row of B: 0 thrust, 1 roll, 2 pitch, 3 yaw.
    pub fn row(self) -> usize {
        match self {
            Component::Thrust => 0,
            Component::Roll => 1,
            Component::Pitch => 2,
            Component::Yaw => 3,
        }
    }
}

/// The sense a recipe asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sense {
    /// Positive about its axis by the right-hand rule (for roll: the right side down).
    Positive,
    /// Either sense ("or vice versa").
    Either,
}

/// A place named by the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// On +x (the nose).
    Front,
    /// On −x.
    Back,
    /// On the left side.
    Left,
    /// On the right side.
    Right,
}

impl Direction {
    /// Unit vector (x forward, y left).
    pub fn unit(self) -> [f64; 2] {
        match self {
            Direction::Front => [1.0, 0.0],
            Direction::Back => [-1.0, 0.0],
            Direction::Left => [0.0, 1.0],
            Direction::Right => [0.0, -1.0],
        }
    }
}

/// One printed row: component = Σ coefficients_i Ω_i², in the paper's unit of the
/// component (K_f, ℓ or K_h).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct PrintedRow {
    /// The component the row defines.
    pub component: Component,
    /// Coefficients of Ω1² .. Ω4².
    pub coefficients: [i8; 4],
}

/// What a printed equation states, in a form a labelling can be checked against.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Statement {
    /// Rows of u = B w.
    Rows {
        /// The printed rows.
        rows: Vec<PrintedRow>,
    },
    /// A mixer w = M u: Ω_i² for the rotors on the left side from (u1, .., u4).
    Mixer {
        /// The rotor numbers (1-based) the left side lists, in order.
        lhs: Vec<u8>,
        /// The printed rows of M times D (column j times the paper's unit of u_j), the
        /// factor ¼ included; `None` where the printed row has no entry.
        rows: Vec<[Option<f64>; 4]>,
    },
    /// Ω_r = Σ c_i Ω_i.
    ResidualSpeed {
        /// c_1 .. c_4.
        coefficients: [i8; 4],
    },
    /// Raising the `raise` rotors and lowering the `lower` ones by the same amount in
    /// Ω² gives a pure moment `component` of sense `sense`.
    Recipe {
        /// Rotors sped up (1-based).
        raise: Vec<u8>,
        /// Rotors slowed down (1-based).
        lower: Vec<u8>,
        /// The moment produced.
        component: Component,
        /// Its sense.
        sense: Sense,
    },
    /// The spin of each rotor, seen from above.
    Spins {
        /// Rotors 1..4.
        #[serde(serialize_with = "spin_names")]
        spins: [Spin; 4],
    },
    /// The place of each rotor.
    Places {
        /// Rotors 1..4.
        places: [Direction; 4],
    },
}

fn spin_names<S: serde::Serializer>(spins: &[Spin; 4], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(4))?;
    for spin in spins {
        seq.serialize_element(match spin {
            Spin::Clockwise => "clockwise",
            Spin::CounterClockwise => "counter-clockwise",
        })?;
    }
    seq.end()
}

/// Whether a labelling makes a statement true.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Holds {
    /// The statement holds as printed ("=" means equal).
    pub strictly: bool,
    /// For a mixer: B M is diagonal with positive entries (every command reaches its
    /// own component only, with some positive gain); `None` for other statements.
    pub up_to_column_gains: Option<bool>,
}

fn rotor_set(labels: &[u8]) -> Option<[f64; 4]> {
    let mut w = [0.0; 4];
    for &k in labels {
        let slot = w.get_mut(usize::from(k).checked_sub(1)?)?;
        *slot = 1.0;
    }
    Some(w)
}

impl Statement {
    /// Why the statement cannot be evaluated as it stands (a shape no labelling can
    /// fix), or `None` when it can.
    pub fn shape_problem(&self) -> Option<String> {
        match self {
            Statement::Mixer { lhs, rows } => {
                if lhs.as_slice() != [1, 2, 3, 4] {
                    let names: Vec<String> = lhs.iter().map(|k| format!("Ω{k}²")).collect();
                    return Some(format!(
                        "the left side lists {} ({} entries) for 4 rotors",
                        names.join(", "),
                        lhs.len()
                    ));
                }
                if rows.len() != 4 {
                    return Some(format!("the matrix has {} rows for 4 rotors", rows.len()));
                }
                let missing = rows.iter().flatten().filter(|e| e.is_none()).count();
                (missing > 0).then(|| format!("{missing} entry missing"))
            }
            Statement::Recipe { raise, lower, .. } => {
                let (r, l) = (rotor_set(raise), rotor_set(lower));
                match (r, l) {
                    (Some(r), Some(l)) if r.iter().zip(&l).all(|(a, b)| a * b == 0.0) => None,
                    _ => Some("the recipe names a rotor twice or a rotor outside 1..4".into()),
                }
            }
            _ => None,
        }
    }

    /// What "consistent" means for this kind of statement.
    pub fn criterion(&self) -> &'static str {
        match self {
            Statement::Rows { .. } => {
                "every printed row equals that row of D⁻¹B derived from the labelled geometry (same coefficients in the paper's units K_f, ℓ, K_h)"
            }
            Statement::Mixer { .. } => {
                "the printed matrix is the inverse of the labelled B: D⁻¹ B M D = I (also reported: B M diagonal with positive entries, i.e. right up to a gain per command)"
            }
            Statement::ResidualSpeed { .. } => {
                "each coefficient equals the component of that rotor's spin direction along +z_B"
            }
            Statement::Recipe { .. } => {
                "the speed changes give a moment about the named axis only (no thrust, no other moment), of the named sense"
            }
            Statement::Spins { .. } => "each rotor spins as stated, seen from above",
            Statement::Places { .. } => "each rotor sits at the stated place",
        }
    }

    /// Whether the labelling with physics `d` makes the statement true; `None` when the
    /// statement cannot be evaluated ([`Statement::shape_problem`]).
    pub fn holds(&self, d: &Derived) -> Option<Holds> {
        if self.shape_problem().is_some() {
            return None;
        }
        let plain = |strictly| {
            Some(Holds {
                strictly,
                up_to_column_gains: None,
            })
        };
        match self {
            Statement::Rows { rows } => plain(rows.iter().all(|r| {
                (0..4).all(|i| {
                    (d.b[(r.component.row(), i)] - f64::from(r.coefficients[i])).abs() <= ROUND_OFF
                })
            })),
            Statement::Mixer { rows, .. } => {
                let m = Matrix4::from_fn(|i, j| rows[i][j].unwrap_or(f64::NAN));
                let p = d.b * m;
                let off = (0..4)
                    .flat_map(|i| (0..4).map(move |j| (i, j)))
                    .filter(|(i, j)| i != j)
                    .all(|(i, j)| p[(i, j)].abs() <= ROUND_OFF);
                let strictly = (p - Matrix4::identity()).amax() <= ROUND_OFF;
                let gains = off && (0..4).all(|k| p[(k, k)] > ROUND_OFF);
                Some(Holds {
                    strictly,
                    up_to_column_gains: Some(gains),
                })
            }
            Statement::ResidualSpeed { coefficients } => plain(
                (0..4).all(|i| (d.omega_r[i] - f64::from(coefficients[i])).abs() <= ROUND_OFF),
            ),
            Statement::Recipe {
                raise,
                lower,
                component,
                sense,
            } => {
                let (r, l) = (rotor_set(raise)?, rotor_set(lower)?);
                let dw = nalgebra::Vector4::from_fn(|i, _| r[i] - l[i]);
                let du = d.b * dw;
                let k = component.row();
                let pure = (0..4).all(|j| j == k || du[j].abs() <= ROUND_OFF);
                let sensed = match sense {
                    Sense::Positive => du[k] > ROUND_OFF,
                    Sense::Either => du[k].abs() > ROUND_OFF,
                };
                plain(pure && sensed)
            }
            Statement::Spins { spins } => plain(*spins == d.spins),
            Statement::Places { places } => plain((0..4).all(|i| {
                let u = places[i].unit();
                (d.places[i][0] - u[0]).abs() <= ROUND_OFF
                    && (d.places[i][1] - u[1]).abs() <= ROUND_OFF
            })),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conventions::labelling::{LabelledFrame, Labelling};
    use crate::frame::Frame;

    fn crate_plus() -> Derived {
        LabelledFrame::new(Frame::Plus, 0.3, 1e-5, 1e-6)
            .unwrap()
            .derive(&Labelling::CRATE)
            .unwrap()
    }

    #[test]
    fn shapes() {
        let mixer = |lhs: Vec<u8>, n: usize| Statement::Mixer {
            lhs,
            rows: vec![[Some(0.25); 4]; n],
        };
        assert!(mixer(vec![1, 2, 3, 4], 4).shape_problem().is_none());
        assert!(
            mixer(vec![1, 2, 4], 4)
                .shape_problem()
                .unwrap()
                .contains("3 entries")
        );
        assert!(
            mixer(vec![1, 2, 3, 4], 5)
                .shape_problem()
                .unwrap()
                .contains("5 rows")
        );
        let holed = Statement::Mixer {
            lhs: vec![1, 2, 3, 4],
            rows: vec![[Some(1.0), None, Some(1.0), Some(1.0)]; 4],
        };
        assert!(holed.shape_problem().unwrap().contains("4 entry missing"));
        assert!(holed.holds(&crate_plus()).is_none());
        let twice = Statement::Recipe {
            raise: vec![1],
            lower: vec![1],
            component: Component::Roll,
            sense: Sense::Either,
        };
        assert!(twice.shape_problem().is_some());
        let outside = Statement::Recipe {
            raise: vec![5],
            lower: vec![1],
            component: Component::Roll,
            sense: Sense::Either,
        };
        assert!(outside.holds(&crate_plus()).is_none());
    }

    #[test]
    fn recipes_need_a_pure_moment_of_the_right_sense() {
        let d = crate_plus();
        // Crate plus: rotor 4 left, rotor 2 right: raising 4 and lowering 2 rolls right.
        let roll = |raise, lower, sense| Statement::Recipe {
            raise: vec![raise],
            lower: vec![lower],
            component: Component::Roll,
            sense,
        };
        assert!(roll(4, 2, Sense::Positive).holds(&d).unwrap().strictly);
        assert!(!roll(2, 4, Sense::Positive).holds(&d).unwrap().strictly);
        assert!(roll(2, 4, Sense::Either).holds(&d).unwrap().strictly);
        // Rotors 3 and 1 make a pitch moment, not a roll.
        assert!(!roll(3, 1, Sense::Either).holds(&d).unwrap().strictly);
    }

    #[test]
    fn mixer_gains() {
        let d = crate_plus();
        let inv = d.b.try_inverse().unwrap();
        let rows = |m: Matrix4<f64>| -> Vec<[Option<f64>; 4]> {
            (0..4)
                .map(|i| std::array::from_fn(|j| Some(m[(i, j)])))
                .collect()
        };
        let exact = Statement::Mixer {
            lhs: vec![1, 2, 3, 4],
            rows: rows(inv),
        };
        let h = exact.holds(&d).unwrap();
        assert!(h.strictly && h.up_to_column_gains == Some(true));
        let halved = Statement::Mixer {
            lhs: vec![1, 2, 3, 4],
            rows: rows(inv * Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 0.5, 0.5, 1.0))),
        };
        let h = halved.holds(&d).unwrap();
        assert!(!h.strictly && h.up_to_column_gains == Some(true));
        let negated = Statement::Mixer {
            lhs: vec![1, 2, 3, 4],
            rows: rows(-inv),
        };
        assert_eq!(negated.holds(&d).unwrap().up_to_column_gains, Some(false));
    }
}

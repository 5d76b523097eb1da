//! The paper's convention-fixing equations and sentences, as data: the quote, and one
//! or more readings, each a [`Statement`].
//!
//! Where a printed equation has a shape nothing can evaluate (Eq 23's five rows, Eq 30's
//! three-entry left side), its as-printed reading is kept (it reports the shape) and the
//! nearest readings that a lost symbol or a row break explains are added as
//! [`Origin::Artefact`]. A reading that changes what is printed is an
//! [`Origin::Repair`]: reported, never counted for the equation.

use super::statement::{Component, Direction, PrintedRow, Sense, Statement};
use crate::frame::{Frame, Spin};
use crate::paper::Quote;
use crate::paper::printed::{
    EQ10_COEFFICIENTS, EQ18_ROW, EQ19_ROW, EQ20_ROW, EQ21_ROWS, EQ22_ROWS, EQ23_COMPLETIONS,
    EQ23_PRINTED, EQ24_ROW, EQ25_ROW, EQ26_ROW, EQ27_ROWS, EQ29_ROWS, EQ30_PRINTED,
    EQ30_PRINTED_LHS, Entry, RowUnits,
};
use crate::paper::quotes::conventions as quotes;
use Entry::{InvKf as F, InvKh as H, InvLever as A};
use serde::Serialize;

/// The printed equations and sentences the search checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum EquationId {
    /// Ω_r = −Ω1 + Ω2 − Ω3 + Ω4.
    Eq10,
    /// Cross roll moment.
    Eq18,
    /// Cross pitch moment.
    Eq19,
    /// Cross yaw moment.
    Eq20,
    /// Cross M_B.
    Eq21,
    /// Cross inputs u1..u4.
    Eq22,
    /// Cross mixer.
    Eq23,
    /// Plus roll moment.
    Eq24,
    /// Plus pitch moment.
    Eq25,
    /// Plus yaw moment.
    Eq26,
    /// Plus M_B.
    Eq27,
    /// Plus inputs u1..u4 (the u-lines, labelled 28, and the matrix, 29, agree).
    Eq29,
    /// Plus mixer.
    Eq30,
    /// Results text: which motors roll the frame right.
    RollRecipe,
    /// Results text: pitching, "the same concept".
    PitchRecipe,
    /// Results text: which motors yaw the frame.
    YawRecipe,
    /// Section 2.1: which rotors spin which way.
    SpinSentence,
    /// Section 2.1: "the actuators from 1 to 4 are forward, backward, left and right".
    OrderSentence,
}

impl EquationId {
    /// How the report names it.
    pub fn label(self) -> &'static str {
        match self {
            EquationId::Eq10 => "Eq 10",
            EquationId::Eq18 => "Eq 18",
            EquationId::Eq19 => "Eq 19",
            EquationId::Eq20 => "Eq 20",
            EquationId::Eq21 => "Eq 21",
            EquationId::Eq22 => "Eq 22",
            EquationId::Eq23 => "Eq 23",
            EquationId::Eq24 => "Eq 24",
            EquationId::Eq25 => "Eq 25",
            EquationId::Eq26 => "Eq 26",
            EquationId::Eq27 => "Eq 27",
            EquationId::Eq29 => "Eq 29",
            EquationId::Eq30 => "Eq 30",
            EquationId::RollRecipe => "Results: roll recipe",
            EquationId::PitchRecipe => "Results: pitch recipe",
            EquationId::YawRecipe => "Results: yaw recipe",
            EquationId::SpinSentence => "Section 2.1: spins",
            EquationId::OrderSentence => "Section 2.1: rotor order",
        }
    }
}

/// Where a reading comes from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind", content = "explanation")]
pub enum Origin {
    /// The equation exactly as printed.
    AsPrinted,
    /// The printed shape with a lost symbol or a row break undone (the explanation
    /// says which).
    Artefact(String),
    /// A sentence that needs reading: how it is read.
    Interpretation(String),
    /// A correction of what is printed (not counted for the equation).
    Repair(String),
}

impl Origin {
    /// Whether the reading counts for its equation (every origin but a repair).
    pub fn counts(&self) -> bool {
        !matches!(self, Origin::Repair(_))
    }
}

/// One way of reading a printed equation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reading {
    /// Short name ("as printed", "row 4 dropped, lost entry −√2/(L K_f)", ...).
    pub name: String,
    /// Where it comes from.
    pub origin: Origin,
    /// What it states.
    pub statement: Statement,
}

/// A convention-fixing equation or sentence of the paper, for one frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrintedEquation {
    /// Which one.
    pub id: EquationId,
    /// The frame it is about.
    #[serde(serialize_with = "frame_name")]
    pub frame: Frame,
    /// The paper's text.
    pub quote: Quote,
    /// Its readings (at least one).
    pub readings: Vec<Reading>,
}

impl PrintedEquation {
    /// For a printed mixer: its entries as printed and the number of rotors on its left
    /// side; `None` for the other equations.
    pub fn mixer_entries(&self) -> Option<(&'static [[Entry; 4]], usize)> {
        match self.id {
            EquationId::Eq23 => Some((&EQ23_PRINTED, 4)),
            EquationId::Eq30 => Some((&EQ30_PRINTED, EQ30_PRINTED_LHS.len())),
            _ => None,
        }
    }
}

fn frame_name<S: serde::Serializer>(f: &Frame, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(f.name())
}

/// M D with the factor ¼: row i, column j is ¼ × entry × (the unit of u_j).
pub fn scaled_mixer(rows: &[[Entry; 4]], u: &RowUnits) -> Vec<[Option<f64>; 4]> {
    rows.iter()
        .map(|r| std::array::from_fn(|j| r[j].value(u).map(|v| 0.25 * v * u.of_row(j))))
        .collect()
}

fn rows(list: &[(Component, [i8; 4])]) -> Statement {
    Statement::Rows {
        rows: list
            .iter()
            .map(|&(component, coefficients)| PrintedRow {
                component,
                coefficients,
            })
            .collect(),
    }
}

fn as_printed(statement: Statement) -> Vec<Reading> {
    vec![Reading {
        name: "as printed".into(),
        origin: Origin::AsPrinted,
        statement,
    }]
}

fn entry_text(e: Entry) -> &'static str {
    match e {
        A(1) => "+√2/(L K_f)",
        _ => "−√2/(L K_f)",
    }
}

fn eq23_readings(u: &RowUnits) -> Vec<Reading> {
    let full = [1, 2, 3, 4];
    let mut out = vec![Reading {
        name: "as printed".into(),
        origin: Origin::AsPrinted,
        statement: Statement::Mixer {
            lhs: full.to_vec(),
            rows: scaled_mixer(&EQ23_PRINTED, u),
        },
    }];
    let keep = |drop: usize, first: [Entry; 4]| -> Vec<[Entry; 4]> {
        let mut m = EQ23_PRINTED;
        m[0] = first;
        (0..5).filter(|&k| k != drop).map(|k| m[k]).collect()
    };
    out.push(Reading {
        name: "printed row 1 dropped".into(),
        origin: Origin::Artefact(
            "five rows for four rotors: one row is spurious; here the incomplete first row".into(),
        ),
        statement: Statement::Mixer {
            lhs: full.to_vec(),
            rows: scaled_mixer(&keep(0, EQ23_PRINTED[0]), u),
        },
    });
    for (a, b) in EQ23_COMPLETIONS {
        for drop in 1..5 {
            let first = [F(1), a, b, H(1)];
            out.push(Reading {
                name: format!(
                    "row 1 completed as (1/K_f, {}, {}, 1/K_H), printed row {} dropped",
                    entry_text(a),
                    entry_text(b),
                    drop + 1
                ),
                origin: Origin::Artefact(
                    "row 1 lost one of its moment entries and one of the five rows is spurious (rows 4 and 5 differ only in the sign of the last entry)".into(),
                ),
                statement: Statement::Mixer {
                    lhs: full.to_vec(),
                    rows: scaled_mixer(&keep(drop, first), u),
                },
            });
        }
    }
    out
}

fn eq30_readings(u: &RowUnits) -> Vec<Reading> {
    let full = vec![1, 2, 3, 4];
    let mut lost_fraction = EQ30_PRINTED;
    lost_fraction[3][3] = H(-1);
    let mut repaired = lost_fraction;
    repaired[1][0] = F(1);
    vec![
        Reading {
            name: "as printed".into(),
            origin: Origin::AsPrinted,
            statement: Statement::Mixer {
                lhs: EQ30_PRINTED_LHS.to_vec(),
                rows: scaled_mixer(&EQ30_PRINTED, u),
            },
        },
        Reading {
            name: "Ω3² restored on the left side".into(),
            origin: Origin::Artefact("the left side lost Ω3² (three entries for four rows)".into()),
            statement: Statement::Mixer {
                lhs: full.clone(),
                rows: scaled_mixer(&EQ30_PRINTED, u),
            },
        },
        Reading {
            name: "Ω3² restored, row 4's −k_H read as −1/k_H".into(),
            origin: Origin::Artefact(
                "the left side lost Ω3², and row 4's last entry lost its fraction (−k_H has the unit of K_h, the column needs 1/K_h)".into(),
            ),
            statement: Statement::Mixer {
                lhs: full.clone(),
                rows: scaled_mixer(&lost_fraction, u),
            },
        },
        Reading {
            name: "as the previous, and row 2's first entry 0 replaced by 1/k_f".into(),
            origin: Origin::Repair(
                "not an artefact: the printed 0 is replaced so that every rotor gets u1/(4 K_f); shows what remains wrong".into(),
            ),
            statement: Statement::Mixer {
                lhs: full,
                rows: scaled_mixer(&repaired, u),
            },
        },
    ]
}

fn common(frame: Frame) -> Vec<PrintedEquation> {
    let cw = Spin::Clockwise;
    let ccw = Spin::CounterClockwise;
    vec![
        PrintedEquation {
            id: EquationId::Eq10,
            frame,
            quote: quotes::EQ10,
            readings: as_printed(Statement::ResidualSpeed {
                coefficients: EQ10_COEFFICIENTS,
            }),
        },
        PrintedEquation {
            id: EquationId::SpinSentence,
            frame,
            quote: quotes::SPIN_SENTENCE,
            readings: vec![Reading {
                name: "seen from above".into(),
                origin: Origin::Interpretation(
                    "the sentence does not say from where the spins are seen; read from above, the side the paper's z axis points to".into(),
                ),
                statement: Statement::Spins {
                    spins: [cw, ccw, cw, ccw],
                },
            }],
        },
    ]
}

fn cross(u: &RowUnits) -> Vec<PrintedEquation> {
    use Component::{Pitch, Roll, Thrust, Yaw};
    let frame = Frame::Cross;
    const WRENCH: [Component; 4] = [Thrust, Roll, Pitch, Yaw];
    let moments = |r: &[[i8; 4]; 3]| rows(&[(Roll, r[0]), (Pitch, r[1]), (Yaw, r[2])]);
    let wrench = |r: &[[i8; 4]; 4]| rows(&std::array::from_fn::<_, 4, _>(|k| (WRENCH[k], r[k])));
    vec![
        PrintedEquation {
            id: EquationId::Eq18,
            frame,
            quote: quotes::EQ18,
            readings: as_printed(rows(&[(Roll, EQ18_ROW)])),
        },
        PrintedEquation {
            id: EquationId::Eq19,
            frame,
            quote: quotes::EQ19,
            readings: as_printed(rows(&[(Pitch, EQ19_ROW)])),
        },
        PrintedEquation {
            id: EquationId::Eq20,
            frame,
            quote: quotes::EQ20,
            readings: as_printed(rows(&[(Yaw, EQ20_ROW)])),
        },
        PrintedEquation {
            id: EquationId::Eq21,
            frame,
            quote: quotes::EQ21,
            readings: as_printed(moments(&EQ21_ROWS)),
        },
        PrintedEquation {
            id: EquationId::Eq22,
            frame,
            quote: quotes::EQ22,
            readings: as_printed(wrench(&EQ22_ROWS)),
        },
        PrintedEquation {
            id: EquationId::Eq23,
            frame,
            quote: quotes::EQ23,
            readings: eq23_readings(u),
        },
        PrintedEquation {
            id: EquationId::RollRecipe,
            frame,
            quote: quotes::CROSS_ROLL_RECIPE,
            readings: as_printed(Statement::Recipe {
                raise: vec![3, 4],
                lower: vec![1, 2],
                component: Roll,
                sense: Sense::Positive,
            }),
        },
        PrintedEquation {
            id: EquationId::PitchRecipe,
            frame,
            quote: quotes::CROSS_PITCH_RECIPE,
            readings: vec![Reading {
                name: "motors 2 and 3 against 1 and 4".into(),
                origin: Origin::Interpretation(
                    "no motors are named: read as the other split of the rotors into neighbouring pairs than the roll recipe's, {2, 3} against {1, 4}, in either direction (forward or backward)".into(),
                ),
                statement: Statement::Recipe {
                    raise: vec![2, 3],
                    lower: vec![1, 4],
                    component: Pitch,
                    sense: Sense::Either,
                },
            }],
        },
        PrintedEquation {
            id: EquationId::YawRecipe,
            frame,
            quote: quotes::CROSS_YAW_RECIPE,
            readings: vec![Reading {
                name: "motors 4 and 2 against 1 and 3".into(),
                origin: Origin::Interpretation(
                    "the plus frame's recipe: raise motors 4 and 2, lower 1 and 3, or vice versa".into(),
                ),
                statement: yaw_recipe(),
            }],
        },
    ]
}

fn yaw_recipe() -> Statement {
    Statement::Recipe {
        raise: vec![2, 4],
        lower: vec![1, 3],
        component: Component::Yaw,
        sense: Sense::Either,
    }
}

fn plus(u: &RowUnits) -> Vec<PrintedEquation> {
    use Component::{Pitch, Roll, Thrust, Yaw};
    let frame = Frame::Plus;
    const WRENCH: [Component; 4] = [Thrust, Roll, Pitch, Yaw];
    let moments = |r: &[[i8; 4]; 3]| rows(&[(Roll, r[0]), (Pitch, r[1]), (Yaw, r[2])]);
    let wrench = |r: &[[i8; 4]; 4]| rows(&std::array::from_fn::<_, 4, _>(|k| (WRENCH[k], r[k])));
    let movement = |name: &str, explanation: &str, places| Reading {
        name: name.into(),
        origin: Origin::Interpretation(explanation.into()),
        statement: Statement::Places { places },
    };
    use Direction::{Back, Front, Left, Right};
    vec![
        PrintedEquation {
            id: EquationId::Eq24,
            frame,
            quote: quotes::EQ24,
            readings: as_printed(rows(&[(Roll, EQ24_ROW)])),
        },
        PrintedEquation {
            id: EquationId::Eq25,
            frame,
            quote: quotes::EQ25,
            readings: as_printed(rows(&[(Pitch, EQ25_ROW)])),
        },
        PrintedEquation {
            id: EquationId::Eq26,
            frame,
            quote: quotes::EQ26,
            readings: as_printed(rows(&[(Yaw, EQ26_ROW)])),
        },
        PrintedEquation {
            id: EquationId::Eq27,
            frame,
            quote: quotes::EQ27,
            readings: as_printed(moments(&EQ27_ROWS)),
        },
        PrintedEquation {
            id: EquationId::Eq29,
            frame,
            quote: quotes::EQ29,
            readings: as_printed(wrench(&EQ29_ROWS)),
        },
        PrintedEquation {
            id: EquationId::Eq30,
            frame,
            quote: quotes::EQ30,
            readings: eq30_readings(u),
        },
        PrintedEquation {
            id: EquationId::RollRecipe,
            frame,
            quote: quotes::PLUS_ROLL_RECIPE,
            readings: as_printed(Statement::Recipe {
                raise: vec![3],
                lower: vec![1],
                component: Roll,
                sense: Sense::Positive,
            }),
        },
        PrintedEquation {
            id: EquationId::PitchRecipe,
            frame,
            quote: quotes::PLUS_PITCH_RECIPE,
            readings: vec![Reading {
                name: "motor 2 against motor 4".into(),
                origin: Origin::Interpretation(
                    "no motors are named: read as the other opposite pair than the roll recipe's, motor 2 against motor 4, in either direction (forward or backward)".into(),
                ),
                statement: Statement::Recipe {
                    raise: vec![2],
                    lower: vec![4],
                    component: Pitch,
                    sense: Sense::Either,
                },
            }],
        },
        PrintedEquation {
            id: EquationId::YawRecipe,
            frame,
            quote: quotes::PLUS_YAW_RECIPE,
            readings: as_printed(yaw_recipe()),
        },
        PrintedEquation {
            id: EquationId::OrderSentence,
            frame,
            quote: quotes::ORDER_SENTENCE,
            readings: vec![
                movement(
                    "places: 1 front, 2 back, 3 left, 4 right",
                    "the list has five items for four actuators and speaks of movement; read as the places of actuators 1 to 4, the fifth item ('and level') dropped",
                    [Front, Back, Left, Right],
                ),
                movement(
                    "movements: raising actuator 1, 2, 3, 4 alone moves the vehicle forward, backward, left, right",
                    "read as the linear movement each actuator produces when sped up alone: the vehicle tilts away from the raised rotor and moves away from it, so 1 back, 2 front, 3 right, 4 left; 'and level' is all four together",
                    [Back, Front, Right, Left],
                ),
            ],
        },
    ]
}

/// The convention-fixing equations of `frame` (one of [`Frame::QUADS`]; the others
/// have none), with the mixers' entries in the paper's units `units` of that frame.
pub fn printed_equations(frame: Frame, units: &RowUnits) -> Vec<PrintedEquation> {
    let mut out = common(frame);
    out.extend(match frame {
        Frame::Plus => plus(units),
        Frame::Cross => cross(units),
        _ => Vec::new(),
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::printed::EQ23_PRINTED_ROW_LENGTHS;
    use Entry::Missing;

    /// Signs and rotor numbers of the Ω terms in `text`, grouped by parentheses:
    /// "(\Omega_4^2 - \Omega_2^2)" gives [0, −1, 0, 1].
    fn omega_groups(text: &str) -> Vec<[i8; 4]> {
        let mut out = Vec::new();
        for segment in text.split(['(', ')']) {
            let mut c = [0i8; 4];
            let mut found = false;
            let mut rest = segment;
            while let Some(at) = rest.find(r"\Omega_") {
                let before = rest[..at].trim_end();
                let sign = if before.ends_with('-') { -1 } else { 1 };
                let after = rest[at + 7..].trim_start_matches('{');
                if let Some(d) = after.chars().next().and_then(|ch| ch.to_digit(10)) {
                    c[d as usize - 1] = sign;
                    found = true;
                }
                rest = &rest[at + 7..];
            }
            if found {
                out.push(c);
            }
        }
        out
    }

    /// The entries of the first `\frac{1}{4} \begin{bmatrix} .. \end{bmatrix}` of
    /// `text`, row by row.
    fn mixer_entries(text: &str) -> Vec<Vec<Entry>> {
        let start = text
            .find(r"\frac{1}{4} \begin{bmatrix}")
            .expect("a ¼ matrix")
            + 27;
        let end = start + text[start..].find(r"\end{bmatrix}").expect("its end");
        text[start..end]
            .split(r"\\")
            .map(|row| {
                row.split('&')
                    .map(|e| {
                        let e = e.trim();
                        let s = if e.starts_with('-') { -1 } else { 1 };
                        if e == "0" {
                            Entry::Zero
                        } else if e.contains("sqrt") || e.contains("Lk_{f}") {
                            Entry::InvLever(s)
                        } else if e.contains("K_{f}") || e.contains("k_{f}") {
                            Entry::InvKf(s)
                        } else if e.contains(r"\frac") {
                            Entry::InvKh(s)
                        } else {
                            Entry::Kh(s)
                        }
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn printed_rows_are_the_quoted_ones() {
        let u = RowUnits {
            kf: 1.0,
            lever: 1.0,
            kh: 1.0,
        };
        let mut checked = 0;
        for frame in Frame::QUADS {
            for e in printed_equations(frame, &u) {
                let groups = omega_groups(e.quote.text);
                for r in &e.readings {
                    let want: Vec<[i8; 4]> = match &r.statement {
                        Statement::Rows { rows } => rows.iter().map(|r| r.coefficients).collect(),
                        Statement::ResidualSpeed { coefficients } => vec![*coefficients],
                        _ => continue,
                    };
                    assert_eq!(groups, want, "{} ({frame})", e.id.label());
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 2 + 5 + 5);
    }

    #[test]
    fn printed_mixers_are_the_quoted_ones() {
        let u = RowUnits {
            kf: 1.0,
            lever: 1.0,
            kh: 1.0,
        };
        let find = |frame, id| {
            printed_equations(frame, &u)
                .into_iter()
                .find(|e| e.id == id)
                .expect("present")
        };
        let e23 = find(Frame::Cross, EquationId::Eq23);
        let parsed = mixer_entries(e23.quote.text);
        let lengths: Vec<usize> = parsed.iter().map(Vec::len).collect();
        assert_eq!(lengths, EQ23_PRINTED_ROW_LENGTHS);
        for (row, printed) in parsed.iter().zip(EQ23_PRINTED) {
            let kept: Vec<Entry> = printed.into_iter().filter(|e| *e != Missing).collect();
            assert_eq!(*row, kept);
        }
        let e30 = find(Frame::Plus, EquationId::Eq30);
        let parsed = mixer_entries(e30.quote.text);
        assert_eq!(parsed, EQ30_PRINTED.map(|r| r.to_vec()).to_vec());
        let lhs = omega_groups(&e30.quote.text[..e30.quote.text.find('=').unwrap()]);
        let listed: Vec<u8> = (1..=4u8)
            .filter(|&k| lhs[0][usize::from(k) - 1] != 0)
            .collect();
        assert_eq!(listed, EQ30_PRINTED_LHS);
    }

    #[test]
    fn recipes_name_the_quoted_motors() {
        let u = RowUnits {
            kf: 1.0,
            lever: 1.0,
            kh: 1.0,
        };
        for frame in Frame::QUADS {
            for e in printed_equations(frame, &u) {
                for r in &e.readings {
                    if let (Origin::AsPrinted, Statement::Recipe { raise, lower, .. }) =
                        (&r.origin, &r.statement)
                    {
                        for k in raise.iter().chain(lower) {
                            assert!(e.quote.text.contains(&format!("#{k}")), "{frame} {k}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn eq23_readings_cover_every_completion_and_dropped_row() {
        let u = RowUnits {
            kf: 2.0,
            lever: 3.0,
            kh: 5.0,
        };
        let r = eq23_readings(&u);
        assert_eq!(r.len(), 2 + 3 * 4);
        assert!(r[0].statement.shape_problem().unwrap().contains("5 rows"));
        for reading in &r[1..] {
            assert!(
                reading.statement.shape_problem().is_none(),
                "{}",
                reading.name
            );
        }
        // Scaled entries are ±¼ whatever the units.
        if let Statement::Mixer { rows, .. } = &r[2].statement {
            for row in rows {
                for e in row {
                    assert!((e.unwrap().abs() - 0.25).abs() < 1e-15);
                }
            }
        }
    }
}

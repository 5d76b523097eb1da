//! A model check of the paper's conventions: for every labelling the paper could have
//! meant, which of its convention-fixing equations hold.
//!
//! A printed mixer row that disagrees with the crate's B may be a misprint, or the
//! crate's conventions may not be the paper's. This module settles which, exhaustively.
//!
//! # Labellings
//! For each quad ([`Frame::Plus`], [`Frame::Cross`]) a [`Labelling`] chooses
//! - which of the four places each rotor number takes (4! = 24 numberings),
//! - which way each rotor spins, seen from above (2⁴ = 16),
//! - the body axes: x out of the nose always, y left or right, z up or down (4),
//! - the sign of the hub torque on the body: against the rotor's spin (physics) or
//!   along it (2),
//!
//! [`LABELLINGS`] = 3072 per frame. A moment about a body axis is positive by the
//! right-hand rule about that axis whatever the handedness of the set, so that positive
//! roll lowers the right side in every convention, y right reverses the sign of pitch
//! and z down those of yaw and of the spin components along z_B.
//!
//! # The physics of a labelling
//! B is derived from the labelled geometry by the crate's
//! [`crate::frame::Geometry::effectiveness`]: rotor i at (x_i, y_i) (x forward, y left)
//! gives column (K_f, y_i K_f, −y_s x_i K_f, −z_s h_s s_i K_h), with y_s, z_s the axis
//! signs, h_s the hub sign and s_i the spin sign about up (−1 clockwise seen from
//! above). The residual speed's coefficient of Ω_i is z_s s_i, the spin direction along
//! +z_B. Every row is compared in the paper's own unit (the scaling the paper prints):
//! K_f for thrust, ℓ for roll and pitch (L K_f for the plus frame, L K_f/√2 for the
//! cross), K_h for yaw ([`RowUnits`]); for the quads every entry of D⁻¹B is then 0 or ±1.
//!
//! # What "consistent" means
//! - mixer rows and M_B (Eqs 18–22, 24–27, 29): each printed row equals that row of
//!   D⁻¹B;
//! - a mixer (Eqs 23, 30): D⁻¹ B M D = I, the printed matrix is B's inverse; also
//!   counted: B M diagonal and positive (right up to a gain per command);
//! - Ω_r (Eq 10): each coefficient is the spin direction of its rotor along +z_B;
//! - a recipe ("raise 3 and 4, lower 1 and 2 to roll right"): the speed changes give a
//!   moment about the named axis only, of the named sense;
//! - the spin sentence: the spins seen from above; the rotor-order sentence (two
//!   readings): the places.
//!
//! A statement that has no labelling is a misprint proven under every convention; two
//! statements with disjoint sets cannot both hold under any one convention. The printed
//! shapes nothing can evaluate (Eq 23's five rows, Eq 30's three-entry left side) get
//! the nearest readings that a lost symbol or a row break explains
//! ([`Origin::Artefact`]); an equation holds under a labelling when any of its
//! readings does (repairs aside, [`Origin::Repair`]).
//!
//! # Symmetries
//! Mirroring a labelling across the body y–z plane (front and back rotors swap places,
//! y points the other way: [`LabelledFrame::mirrored`]) changes no row of B, no Ω_r
//! coefficient and no spin: only a statement that names places tells the two apart.
//! Reversing every spin together with z keeps B and Ω_r; reversing z together with the
//! hub sign keeps B. Every count the search reports is therefore even.

mod labelling;
mod printed;
mod statement;

pub use labelling::{
    AXIS_CONVENTIONS, Derived, HUB_SIGNS, HubTorque, LABELLINGS, LabelledFrame, Labelling,
    LabellingSet, LabellingView, NUMBERINGS, RotorView, RowUnits, SINGULAR_DETERMINANT,
    SPIN_ASSIGNMENTS, YAxis, ZAxis, place_name,
};
pub use printed::{EquationId, Origin, PrintedEquation, Reading, printed_equations, scaled_mixer};

use crate::paper::printed::Entry;
pub use statement::{Component, Direction, Holds, PrintedRow, ROUND_OFF, Sense, Statement};

use crate::error::Result;
use crate::frame::Frame;
use crate::paper::Quote;
use crate::params::Params;
use serde::Serialize;

/// The constants the search needs (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constants {
    /// Arm length L, m.
    pub arm_length: f64,
    /// K_f, N·s².
    pub kf: f64,
    /// K_h, N·m·s².
    pub kh: f64,
}

impl Constants {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        Constants {
            arm_length: p.arm_length,
            kf: p.kf,
            kh: p.kh,
        }
    }

    /// The paper's Table 1.
    pub fn paper() -> Self {
        Constants::from_params(&Params::paper_plus())
    }

    fn frame(&self, frame: Frame) -> Result<LabelledFrame> {
        LabelledFrame::new(frame, self.arm_length, self.kf, self.kh)
    }
}

/// The physics of every labelling of a frame, in index order.
fn derive_all(lf: &LabelledFrame) -> Result<Vec<Derived>> {
    Labelling::all().map(|l| lf.derive(&l)).collect()
}

/// The labellings of `frame` under which `statement` holds (strictly).
pub fn consistent_set(frame: Frame, statement: &Statement, c: &Constants) -> Result<LabellingSet> {
    let derived = derive_all(&c.frame(frame)?)?;
    Ok(set_of(&derived, |d| {
        statement.holds(d).is_some_and(|h| h.strictly)
    }))
}

fn set_of(derived: &[Derived], f: impl Fn(&Derived) -> bool) -> LabellingSet {
    let mut s = LabellingSet::empty();
    for (i, d) in derived.iter().enumerate() {
        if f(d) {
            s.insert(i);
        }
    }
    s
}

/// One reading of an equation, checked against every labelling.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReadingResult {
    /// The reading's name.
    pub name: String,
    /// Where it comes from.
    pub origin: Origin,
    /// What it states.
    pub statement: Statement,
    /// What "consistent" means for it.
    pub criterion: &'static str,
    /// Why it cannot be evaluated, when it cannot.
    pub shape_problem: Option<String>,
    /// Labellings under which it holds.
    pub consistent: usize,
    /// How many of those have a full-rank B.
    pub full_rank: usize,
    /// For a mixer: labellings under which it is right up to a gain per command.
    pub up_to_column_gains: Option<usize>,
    /// Whether it holds under the crate's convention ([`Labelling::CRATE`]).
    pub crate_convention: bool,
    #[serde(skip)]
    set: LabellingSet,
}

/// One equation (or sentence) checked against every labelling of its frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EquationResult {
    /// Which one.
    pub id: EquationId,
    /// Its name in the report ("Eq 19").
    pub label: &'static str,
    /// The paper's text.
    pub quote: Quote,
    /// Its readings.
    pub readings: Vec<ReadingResult>,
    /// Whether some counted reading can be evaluated.
    pub evaluable: bool,
    /// Labellings under which some counted reading holds.
    pub consistent: usize,
    /// The same, the right- and left-handed labellings apart.
    pub consistent_handed: HandedCount,
    /// Labellings enumerated ([`LABELLINGS`]).
    pub total: usize,
    /// Consistent under no labelling (and evaluable): a misprint under every convention.
    pub proven_misprint: bool,
    /// Whether it holds under the crate's convention.
    pub crate_convention: bool,
    /// (a) Labellings under which it holds exactly as printed; `None` when the printed
    /// shape cannot be evaluated.
    pub as_printed: Option<usize>,
    /// (b) Labellings under which its sign structure holds: a row or sentence exactly,
    /// a mixer in any reading (repairs included) up to a positive gain per command.
    pub sign_structure: HandedCount,
    /// For a mixer: the repairs of the reading rule, each tried on it.
    pub repairs: Vec<RepairTried>,
    /// One line for a person.
    pub summary: String,
    #[serde(skip)]
    set: LabellingSet,
    #[serde(skip)]
    sign_set: LabellingSet,
}

/// A count of labellings, with the right- and left-handed ones apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct HandedCount {
    /// All of them.
    pub total: usize,
    /// Those with right-handed body axes.
    pub right_handed: usize,
    /// Those with left-handed body axes.
    pub left_handed: usize,
}

impl HandedCount {
    fn of(set: &LabellingSet) -> Self {
        let right = set
            .indices()
            .filter_map(Labelling::from_index)
            .filter(Labelling::right_handed)
            .count();
        HandedCount {
            total: set.len(),
            right_handed: right,
            left_handed: set.len() - right,
        }
    }

    /// "8 (4 right-handed, 4 left-handed)".
    pub fn text(&self) -> String {
        format!(
            "{} ({} right-handed, {} left-handed)",
            self.total, self.right_handed, self.left_handed
        )
    }
}

/// One repair of the reading rule for printed mixers, tried on one mixer.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RepairTried {
    /// The repair.
    pub repair: &'static str,
    /// How many places of the printed mixer it applies to (0: not applicable).
    pub places: usize,
}

/// The repairs every printed mixer is tried with, and where each applies: a lost entry
/// restored, a spurious row dropped, a ±k_H read as ±1/k_H, a zero collective entry
/// read as 1/K_f.
pub fn repairs_of(rows: &[[Entry; 4]], lhs_rotors: usize) -> Vec<RepairTried> {
    let count = |f: &dyn Fn(usize, &Entry) -> bool| {
        rows.iter()
            .flat_map(|r| r.iter().enumerate())
            .filter(|(j, e)| f(*j, e))
            .count()
    };
    vec![
        RepairTried {
            repair: "a lost entry restored (matrix or left side)",
            places: count(&|_, e| *e == Entry::Missing) + 4usize.saturating_sub(lhs_rotors),
        },
        RepairTried {
            repair: "a spurious row dropped",
            places: rows.len().saturating_sub(4),
        },
        RepairTried {
            repair: "±k_H read as ±1/k_H (a lost fraction)",
            places: count(&|_, e| matches!(e, Entry::Kh(_))),
        },
        RepairTried {
            repair: "a zero collective entry read as 1/K_f",
            places: count(&|j, e| j == 0 && *e == Entry::Zero),
        },
    ]
}

impl EquationResult {
    /// The labellings under which it holds.
    pub fn set(&self) -> &LabellingSet {
        &self.set
    }

    /// The labellings under which its sign structure holds.
    pub fn sign_set(&self) -> &LabellingSet {
        &self.sign_set
    }
}

/// Two equations of one frame that hold under no common labelling.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DisjointPair {
    /// The first.
    pub a: &'static str,
    /// The second.
    pub b: &'static str,
    /// Labellings of the first's sign structure.
    pub a_consistent: usize,
    /// Labellings of the second's sign structure.
    pub b_consistent: usize,
}

/// A labelling and the equations it satisfies and violates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scored {
    /// The labelling.
    pub labelling: LabellingView,
    /// Number of evaluable equations it satisfies.
    pub satisfied: usize,
    /// The evaluable equations it violates.
    pub violated: Vec<&'static str>,
}

/// The search over one frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameSearch {
    /// The frame's name.
    pub frame: &'static str,
    /// Labellings enumerated.
    pub labellings: usize,
    /// Per equation.
    pub equations: Vec<EquationResult>,
    /// (c) Every pair of equations whose sign structures hold under no common labelling
    /// (each under some).
    pub disjoint_pairs: Vec<DisjointPair>,
    /// The largest number of evaluable equations one labelling satisfies.
    pub best_satisfied: usize,
    /// Evaluable equations.
    pub evaluable: usize,
    /// The labellings that reach `best_satisfied`.
    pub best: Vec<Scored>,
    /// The crate's convention.
    pub crate_convention: Scored,
    /// Whether the crate's convention is among the best.
    pub crate_among_best: bool,
}

impl FrameSearch {
    /// The result for equation `id`.
    pub fn equation(&self, id: EquationId) -> Option<&EquationResult> {
        self.equations.iter().find(|e| e.id == id)
    }

    /// Labellings under which both `a` and `b` hold; `None` if either is not checked.
    pub fn joint(&self, a: EquationId, b: EquationId) -> Option<usize> {
        Some(
            self.equation(a)?
                .set
                .intersection(&self.equation(b)?.set)
                .len(),
        )
    }
}

/// The search over both quads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConventionSearch {
    /// Labellings per frame ([`LABELLINGS`]).
    pub labellings_per_frame: usize,
    /// Plus, then cross.
    pub frames: Vec<FrameSearch>,
}

impl ConventionSearch {
    /// The search of `frame`.
    pub fn frame(&self, frame: Frame) -> Option<&FrameSearch> {
        self.frames.iter().find(|f| f.frame == frame.name())
    }

    /// One line per frame: the best labellings, the crate's convention, the proven
    /// misprints and the contradictory pairs.
    pub fn summary_lines(&self) -> Vec<String> {
        self.frames
            .iter()
            .map(|f| {
                let proven: Vec<&str> = f
                    .equations
                    .iter()
                    .filter(|e| e.proven_misprint)
                    .map(|e| e.label)
                    .collect();
                let pairs: Vec<String> = f
                    .disjoint_pairs
                    .iter()
                    .map(|p| format!("{} / {}", p.a, p.b))
                    .collect();
                format!(
                    "{}: at most {} of {} evaluable equations hold under one labelling ({} labellings reach it; the crate's convention {}, violating {}); consistent under no labelling: {}; never together: {}",
                    f.frame,
                    f.best_satisfied,
                    f.evaluable,
                    f.best.len(),
                    if f.crate_among_best {
                        "is one of them"
                    } else {
                        "is not"
                    },
                    f.crate_convention.violated.join(", "),
                    if proven.is_empty() {
                        "none".to_string()
                    } else {
                        proven.join(", ")
                    },
                    pairs.join("; ")
                )
            })
            .collect()
    }

    /// The equations proven misprints (no labelling), as (frame, label).
    pub fn proven_misprints(&self) -> Vec<(&'static str, &'static str)> {
        self.frames
            .iter()
            .flat_map(|f| {
                f.equations
                    .iter()
                    .filter(|e| e.proven_misprint)
                    .map(|e| (f.frame, e.label))
            })
            .collect()
    }
}

/// Labellings listed at most in [`FrameSearch::best`] (the count is always given).
pub const MAX_LISTED: usize = 32;

fn check_reading(r: &Reading, derived: &[Derived]) -> ReadingResult {
    let holds: Vec<Option<Holds>> = derived.iter().map(|d| r.statement.holds(d)).collect();
    let strict = |i: usize| holds[i].is_some_and(|h| h.strictly);
    let mut set = LabellingSet::empty();
    for i in (0..derived.len()).filter(|&i| strict(i)) {
        set.insert(i);
    }
    let up_to_column_gains = match r.statement {
        Statement::Mixer { .. } => Some(
            holds
                .iter()
                .filter(|h| h.is_some_and(|h| h.up_to_column_gains == Some(true)))
                .count(),
        ),
        _ => None,
    };
    ReadingResult {
        name: r.name.clone(),
        origin: r.origin.clone(),
        statement: r.statement.clone(),
        criterion: r.statement.criterion(),
        shape_problem: r.statement.shape_problem(),
        consistent: set.len(),
        full_rank: set.indices().filter(|&i| derived[i].full_rank).count(),
        up_to_column_gains,
        crate_convention: set.contains(Labelling::CRATE.index()),
        set,
    }
}

fn check_equation(e: &PrintedEquation, derived: &[Derived]) -> EquationResult {
    let readings: Vec<ReadingResult> = e
        .readings
        .iter()
        .map(|r| check_reading(r, derived))
        .collect();
    let counted = || readings.iter().filter(|r| r.origin.counts());
    let set = counted().fold(LabellingSet::empty(), |acc, r| acc.union(&r.set));
    let evaluable = counted().any(|r| r.shape_problem.is_none());
    let crate_convention = set.contains(Labelling::CRATE.index());
    let as_printed = readings
        .iter()
        .find(|r| r.origin == Origin::AsPrinted && r.shape_problem.is_none())
        .map(|r| r.consistent);
    let sign_set = e
        .readings
        .iter()
        .filter(|r| matches!(r.statement, Statement::Mixer { .. }))
        .fold(set.clone(), |acc, r| {
            let mut gains = LabellingSet::empty();
            for (i, d) in derived.iter().enumerate() {
                if r.statement
                    .holds(d)
                    .is_some_and(|h| h.up_to_column_gains == Some(true))
                {
                    gains.insert(i);
                }
            }
            acc.union(&gains)
        });
    let sign_structure = HandedCount::of(&sign_set);
    let repairs = match e.readings.first().map(|r| &r.statement) {
        Some(Statement::Mixer { .. }) => e
            .mixer_entries()
            .map_or_else(Vec::new, |(rows, lhs)| repairs_of(rows, lhs)),
        _ => Vec::new(),
    };
    let printed = match as_printed {
        Some(n) => format!("as printed {n}"),
        None => "as printed not evaluable".to_string(),
    };
    let sign = format!("sign structure {}", sign_structure.text());
    let summary = if !evaluable {
        format!("{}: cannot be evaluated in any reading", e.id.label())
    } else if set.is_empty() {
        format!(
            "{} ({}): {printed}; consistent under none of the {LABELLINGS} labellings in any reading, so an entry no labelling explains is a misprint; {sign}",
            e.id.label(),
            e.frame.name()
        )
    } else {
        format!(
            "{} ({}): {printed}; consistent under {} of {LABELLINGS} labellings{}; {sign}",
            e.id.label(),
            e.frame.name(),
            set.len(),
            if crate_convention {
                ", the crate's among them"
            } else {
                ", not the crate's"
            }
        )
    };
    EquationResult {
        id: e.id,
        label: e.id.label(),
        quote: e.quote,
        evaluable,
        consistent: set.len(),
        consistent_handed: HandedCount::of(&set),
        total: LABELLINGS,
        proven_misprint: evaluable && set.is_empty(),
        crate_convention,
        as_printed,
        sign_structure,
        repairs,
        summary,
        readings,
        set,
        sign_set,
    }
}

fn score(lf: &LabelledFrame, equations: &[EquationResult], index: usize) -> Option<Scored> {
    let l = Labelling::from_index(index)?;
    let evaluable = || equations.iter().filter(|e| e.evaluable);
    Some(Scored {
        labelling: lf.view(&l),
        satisfied: evaluable().filter(|e| e.set.contains(index)).count(),
        violated: evaluable()
            .filter(|e| !e.set.contains(index))
            .map(|e| e.label)
            .collect(),
    })
}

/// Checks `equations` (about `frame`) against every labelling of `frame`.
pub fn search_frame(
    frame: Frame,
    equations: &[PrintedEquation],
    c: &Constants,
) -> Result<FrameSearch> {
    let lf = c.frame(frame)?;
    let derived = derive_all(&lf)?;
    let results: Vec<EquationResult> = equations
        .iter()
        .map(|e| check_equation(e, &derived))
        .collect();
    let mut disjoint_pairs = Vec::new();
    for (i, a) in results.iter().enumerate() {
        for b in &results[i + 1..] {
            let (sa, sb) = (&a.sign_set, &b.sign_set);
            if !sa.is_empty() && !sb.is_empty() && sa.intersection(sb).is_empty() {
                disjoint_pairs.push(DisjointPair {
                    a: a.label,
                    b: b.label,
                    a_consistent: sa.len(),
                    b_consistent: sb.len(),
                });
            }
        }
    }
    let counts: Vec<usize> = (0..LABELLINGS)
        .map(|i| {
            results
                .iter()
                .filter(|e| e.evaluable && e.set.contains(i))
                .count()
        })
        .collect();
    let best_satisfied = counts.iter().copied().max().unwrap_or(0);
    let best_indices: Vec<usize> = (0..LABELLINGS)
        .filter(|&i| counts[i] == best_satisfied)
        .collect();
    let best = best_indices
        .iter()
        .take(MAX_LISTED)
        .filter_map(|&i| score(&lf, &results, i))
        .collect();
    let crate_index = Labelling::CRATE.index();
    let crate_convention = score(&lf, &results, crate_index).unwrap_or_else(|| Scored {
        labelling: lf.view(&Labelling::CRATE),
        satisfied: 0,
        violated: Vec::new(),
    });
    Ok(FrameSearch {
        frame: frame.name(),
        labellings: LABELLINGS,
        evaluable: results.iter().filter(|e| e.evaluable).count(),
        disjoint_pairs,
        best_satisfied,
        best,
        crate_among_best: best_indices.contains(&crate_index),
        crate_convention,
        equations: results,
    })
}

/// The search of the paper's equations over both quads.
pub fn search(c: &Constants) -> Result<ConventionSearch> {
    let frames = Frame::QUADS
        .into_iter()
        .map(|frame| {
            let units = c.frame(frame)?.units();
            search_frame(frame, &printed_equations(frame, &units), c)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(ConventionSearch {
        labellings_per_frame: LABELLINGS,
        frames,
    })
}

#[cfg(test)]
mod tests;

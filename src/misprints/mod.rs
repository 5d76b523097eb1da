//! The paper's misprints: a table of computed checks, each entry classed.
//!
//! Paper: K.K. Ali, A.A. Jaber, "Comparing Dynamic Model and Flight Control of Plus and
//! Cross Quadcopter Configurations" (FME Transactions); "Eq N" is its equation number.
//! [`CHECKS`] is the table: one row per check (id, the ids it absorbed as aliases, the
//! equation, the class rule, the function). [`audit_misprints`] runs it and returns one
//! [`Misprint`] record per row; [`evidence()`] adds the typed results the records rest on
//! (the convention search, the hover power, the drag coefficients, Table 2's
//! invariance, the figure references). Adding a check is one function and one row.
//! What the paper prints, a check shows by a [`Rendering`] of [`crate::paper`] (made
//! only there, beside the equation or table value it renders); the check's own texts
//! are the consistent form and the name of what it computes.
//!
//! # Classes
//! Every record has a [`Class`]:
//! - `misprint`: wrong under every convention. For the convention-fixing equations
//!   (mixer rows, mixers, Ω_r, the rotor recipes) this is decided by
//!   [`crate::conventions`]: no labelling satisfies the equation, or none satisfies it
//!   together with the equation it contradicts (a disjoint pair: one of the two is
//!   wrong whatever the convention). For the others, by a convention-free test (units,
//!   orthogonality, a matrix and its printed inverse, a sign convention search).
//! - `extraction-artefact`: a shape that cannot be evaluated and that a lost symbol or
//!   a row break of the text extraction explains (the explanation is in the record).
//! - `parameter-plausibility`: a value, not an equation (Table 1 and 2, the 180 W).
//! - `ambiguous-notation`: a notation or sentence with more than one reading; the
//!   record evaluates them.
//! - `omission`: something the paper introduces and never uses or models (a term of
//!   an equation dropped when it is substituted); not a misprint of what is printed.
//! - `claim-wording`: the paper's words about its own result disagree with each other
//!   or with what the model computes for them; it concerns a claim, not an equation.
//! - `consistent`: a control check that passes.
//!
//! # What each check computes
//! The `check` and `detail` fields of each record say it with the numbers; the
//! functions are in `checks/` by subject (kinematics, rotation, mixers, translation,
//! parameters, text). Test states: [`TEST_ANGLES_DEG`], [`TEST_BODY_RATES`],
//! [`TEST_ROTOR_FACTORS`], [`TEST_VELOCITY`].
//!
//! The text's slips are checks too: the angle names of Eq 3's legend against the
//! Nomenclature, the handedness of the Earth frame, the equation cross-references, and
//! Eq 31 printed under "Newton's second law".

mod checks;
mod evidence;
mod hover;

pub use crate::paper::printed::*;
pub use evidence::{
    AxisNames, AxisNaming, BodyAxis, Caption, Citation, CitationCheck, DragCoefficients,
    FigureReferences, ImpliedDrag, InertiaInvariance, Motion, Need, ResidualSpeedCase,
    ResidualSpeedWording, Shows, TermKind, axis_names, check_citations, drag_coefficients,
    inertia_invariance, paper_axis_namings, paper_captions, residual_speed_wording,
    results_citations, substituted_terms_missing,
};
pub use hover::{HoverPowerEvidence, LikelyError, hover_power_evidence};

use crate::conventions::{Constants, ConventionSearch};
use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::paper::Quote;
use crate::params::Params;
use nalgebra::{Matrix4, Vector3, Vector4};
use serde::Serialize;

/// Test attitudes (φ, θ, ψ) in degrees: non-trivial, away from θ = ±90°.
pub const TEST_ANGLES_DEG: [[f64; 3]; 4] = [
    [20.0, -35.0, 50.0],
    [-40.0, 15.0, -120.0],
    [55.0, 40.0, 10.0],
    [-15.0, -60.0, 170.0],
];

/// Body rates (p, q, r) in rad/s of the test state.
pub const TEST_BODY_RATES: [f64; 3] = [0.7, -1.1, 0.9];

/// Rotor speeds of the test state as multiples of the hover speed
/// Ω_h = √(m g / 4 K_f).
pub const TEST_ROTOR_FACTORS: [f64; 4] = [1.06, 0.95, 1.03, 0.92];

/// World velocity (m/s) of the drag-sign test (components of both signs).
pub const TEST_VELOCITY: [f64; 3] = [-3.0, 2.0, -1.0];

/// Residual at or below which a check counts as consistent (residuals are
/// dimensionless or scaled to order one).
pub const CONSISTENCY_TOLERANCE: f64 = 1e-9;

/// The paper's claim (results, Fig. 17): hover power of both frames, W.
pub const PAPER_HOVER_POWER_W: f64 = crate::paper::tables::HOVER_POWER.si();

/// Relative difference above which a power claim counts as contradicted.
pub const POWER_RELATIVE_TOLERANCE: f64 = 0.05;

/// Assumption: propeller diameter, a 10-inch propeller (10 × 0.0254 m). The paper gives
/// none; the frame allows up to √2 L = 0.42 m before adjacent discs touch.
pub const PROP_DIAMETER_M: f64 = 10.0 * 0.0254;

/// Estimate: propeller mass, 15 g (a typical 10-inch plastic propeller).
pub const PROP_MASS_KG: f64 = 0.015;

/// J_r above this multiple of the propeller estimate counts as implausible.
pub const JR_IMPLAUSIBLE_RATIO: f64 = 10.0;

/// Static thrust coefficient C_T = T/(ρ n² D⁴) (n in rev/s) of typical 8–12-inch
/// multirotor propellers, low and high (static tests of the UIUC propeller database,
/// Brandt and Selig).
pub const CT_RANGE: [f64; 2] = [0.09, 0.13];

/// Static power coefficient C_P = P/(ρ n³ D⁵) of the same propellers.
pub const CP_RANGE: [f64; 2] = [0.035, 0.06];

/// Sea-level air density, kg/m³ (ISA).
pub const AIR_DENSITY: f64 = 1.225;

/// Hover figure of merit of small propellers, low and high (momentum-theory ideal
/// power over shaft power; small rotors reach 0.5–0.75, full-scale ones about 0.8).
pub const FIGURE_OF_MERIT_RANGE: [f64; 2] = [0.5, 0.75];

/// Drag coefficient of bluff bodies, low and high: a sphere below the drag crisis
/// (0.47) to a long flat plate broadside to the flow (2.0) ([`BLUFF_BODY_CD_SOURCE`]).
pub const BLUFF_BODY_CD_RANGE: [f64; 2] = [0.47, 2.0];

/// Where [`BLUFF_BODY_CD_RANGE`] comes from.
pub const BLUFF_BODY_CD_SOURCE: &str = "S. F. Hoerner, Fluid-Dynamic Drag (1965), ch. 3: sphere (subcritical) 0.47, cube 1.05, disc 1.17, long flat plate broadside about 2.0";

/// The Results text's effective area of the cross frame in x or y travel, m².
pub const EFFECTIVE_AREA_CROSS_M2: f64 = crate::paper::tables::EFFECTIVE_AREA_CROSS.si();

/// The Results text's effective area of the plus frame in x or y travel, m².
pub const EFFECTIVE_AREA_PLUS_M2: f64 = crate::paper::tables::EFFECTIVE_AREA_PLUS.si();

/// Half the last printed digit of Table 2 (five decimals): each inertia is known to
/// ±0.5e-5 kg·m².
pub const TABLE2_ROUNDING: f64 = 0.5e-5;

/// How a printed equation compares with its consistent form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The printed form passes the check.
    Consistent,
    /// The printed form fails the check.
    Misprint,
    /// The printed form cannot even be evaluated (wrong shape).
    CannotEvaluateAsPrinted,
}

/// What kind of finding a record is (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Class {
    /// Wrong under every convention.
    Misprint,
    /// A shape a lost symbol or a row break explains.
    ExtractionArtefact,
    /// A value, not an equation.
    ParameterPlausibility,
    /// A notation or sentence with more than one reading.
    AmbiguousNotation,
    /// Something introduced and never used or modelled.
    Omission,
    /// The paper's words about a result disagree with each other or with the model.
    ClaimWording,
    /// A control check that passes.
    Consistent,
}

impl Class {
    /// Every class, in report order.
    pub const ALL: [Class; 7] = [
        Class::Misprint,
        Class::ExtractionArtefact,
        Class::ParameterPlausibility,
        Class::AmbiguousNotation,
        Class::Omission,
        Class::ClaimWording,
        Class::Consistent,
    ];

    /// The class's name in the report and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Class::Misprint => "misprint",
            Class::ExtractionArtefact => "extraction-artefact",
            Class::ParameterPlausibility => "parameter-plausibility",
            Class::AmbiguousNotation => "ambiguous-notation",
            Class::Omission => "omission",
            Class::ClaimWording => "claim-wording",
            Class::Consistent => "consistent",
        }
    }
}

/// How a row of [`CHECKS`] gets its class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClassRule {
    /// From the check's verdict: `misprint` when it fails (the check is built so that
    /// failing means wrong under every convention), `consistent` when it passes.
    FromVerdict,
    /// Always this class (the record's verdict says how the check came out).
    Fixed(Class),
}

/// One computed check of the paper.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Misprint {
    /// "E1", "E2", ...
    pub id: String,
    /// Ids of the entries merged into this one (their links stay valid).
    pub aliases: Vec<String>,
    /// Where in the paper, e.g. "Eq 3".
    pub equation: String,
    /// What kind of finding it is.
    pub class: Class,
    /// Why that class, with the numbers.
    pub class_reason: String,
    /// What the paper prints, short: the text of a [`Rendering`] of `src/paper/`.
    pub printed: String,
    /// The consistent form.
    pub consistent: String,
    /// Name of the computed check.
    pub check: String,
    /// The computed number the verdict rests on (finite).
    pub value: f64,
    /// How the check came out.
    pub verdict: Verdict,
    /// One or two sentences with the numbers.
    pub detail: String,
    /// The paper's words the check rests on.
    pub quotes: Vec<Quote>,
    /// One line for a person: "E4 (Eq 19), misprint: ...".
    pub summary: String,
}

/// What a check function returns; [`audit_misprints`] adds the id, aliases, equation
/// and class from the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// What the paper prints, short: the text of a [`Rendering`] of `src/paper/`.
    pub printed: String,
    /// The consistent form.
    pub consistent: String,
    /// Name of the computed check.
    pub check: String,
    /// The computed number.
    pub value: f64,
    /// How the check came out.
    pub verdict: Verdict,
    /// The numbers in words.
    pub detail: String,
    /// Why the record has its class.
    pub reason: String,
    /// The paper's words.
    pub quotes: Vec<Quote>,
}

impl Finding {
    /// A finding from the paper's printed form (a [`Rendering`] of `src/paper/`, never
    /// typed by the check), its texts `[consistent, check]`, value, verdict, detail and
    /// class reason, with no quotes.
    pub fn new(
        printed: &Rendering,
        texts: [&str; 2],
        value: f64,
        verdict: Verdict,
        detail: String,
        reason: String,
    ) -> Self {
        let [consistent, check] = texts;
        Finding {
            printed: printed.text().into(),
            consistent: consistent.into(),
            check: check.into(),
            value,
            verdict,
            detail,
            reason,
            quotes: Vec::new(),
        }
    }

    /// The same finding with the paper's words attached.
    pub fn quoting(mut self, quotes: &[Quote]) -> Self {
        self.quotes.extend_from_slice(quotes);
        self
    }
}

/// One row of the table of checks.
#[derive(Debug, Clone, Copy)]
pub struct CheckSpec {
    /// The record's id.
    pub id: &'static str,
    /// Ids merged into it.
    pub aliases: &'static [&'static str],
    /// Where in the paper.
    pub equation: &'static str,
    /// How its class is decided.
    pub class: ClassRule,
    /// The check.
    pub run: fn(&Context) -> Finding,
}

/// The inputs of the audit, given explicitly (SI units).
///
/// `b_plus` and `b_cross` are the consistent effectiveness matrices, wrench
/// (u1, u2, u3, u4) = B (Ω1², Ω2², Ω3², Ω4²).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperInputs {
    /// Mass m, kg.
    pub mass: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
    /// Arm length L, m.
    pub arm_length: f64,
    /// Thrust constant K_f, N·s².
    pub kf: f64,
    /// Hub-torque constant K_h, N·m·s².
    pub kh: f64,
    /// Rotor inertia J_r, kg·m².
    pub jr: f64,
    /// (I_x, I_y, I_z) of the plus frame, kg·m².
    pub inertia_plus: [f64; 3],
    /// (I_x, I_y, I_z) of the cross frame, kg·m².
    pub inertia_cross: [f64; 3],
    /// Consistent effectiveness matrix of the plus frame.
    pub b_plus: Matrix4<f64>,
    /// Consistent effectiveness matrix of the cross frame.
    pub b_cross: Matrix4<f64>,
}

impl PaperInputs {
    /// The paper's values: Tables 1–2 ([`Params::paper_plus`], [`Params::paper_cross`])
    /// and B from the crate's geometries.
    pub fn paper() -> Result<PaperInputs> {
        let (p, c) = (Params::paper_plus(), Params::paper_cross());
        let b = |frame: Frame, q: &Params| -> Result<Matrix4<f64>> {
            Ok(frame.geometry::<4>(q.arm_length)?.effectiveness(q.kf, q.kh))
        };
        Ok(PaperInputs {
            mass: p.mass,
            gravity: p.gravity,
            arm_length: p.arm_length,
            kf: p.kf,
            kh: p.kh,
            jr: p.jr,
            inertia_plus: p.inertia,
            inertia_cross: c.inertia,
            b_plus: b(Frame::Plus, &p)?,
            b_cross: b(Frame::Cross, &c)?,
        })
    }

    /// The weight m g, N.
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }

    fn constants(&self) -> Constants {
        Constants {
            arm_length: self.arm_length,
            kf: self.kf,
            kh: self.kh,
        }
    }
}

/// The fixed test state: attitude, body rates, rotor speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestState {
    /// (φ, θ, ψ), rad: the first of [`TEST_ANGLES_DEG`].
    pub angles: (f64, f64, f64),
    /// (p, q, r), rad/s.
    pub rates: Vector3<f64>,
    /// Ω_i, rad/s.
    pub rotor_speeds: Vector4<f64>,
    /// Ω_r of those speeds (Eq 10), rad/s.
    pub omega_r: f64,
}

/// What every check may read: the inputs, the convention search, the hover-power
/// evidence, the test state.
#[derive(Debug, Clone)]
pub struct Context<'a> {
    /// The inputs.
    pub inputs: &'a PaperInputs,
    /// The convention search over both quads, or why it could not run.
    pub conventions: std::result::Result<ConventionSearch, Error>,
    /// Which parameter the hover power points at.
    pub hover: HoverPowerEvidence,
    /// The test state.
    pub state: TestState,
}

impl<'a> Context<'a> {
    /// Computes everything the checks share.
    pub fn new(inputs: &'a PaperInputs) -> Self {
        let omega_h = crate::closed_form::hover_speed_of(inputs.weight(), 4, inputs.kf);
        let rotor_speeds = Vector4::from(TEST_ROTOR_FACTORS) * omega_h;
        let a = TEST_ANGLES_DEG[0];
        Context {
            inputs,
            conventions: crate::conventions::search(&inputs.constants()),
            hover: hover_power_evidence(inputs),
            state: TestState {
                angles: (a[0].to_radians(), a[1].to_radians(), a[2].to_radians()),
                rates: Vector3::from(TEST_BODY_RATES),
                omega_r: residual_rotor_speed(&rotor_speeds),
                rotor_speeds,
            },
        }
    }
}

/// The table of checks, in record order.
pub const CHECKS: &[CheckSpec] = checks::TABLE;

fn assemble(spec: &CheckSpec, f: Finding) -> Misprint {
    let class = match spec.class {
        ClassRule::Fixed(c) => c,
        ClassRule::FromVerdict => match f.verdict {
            Verdict::Consistent => Class::Consistent,
            Verdict::Misprint | Verdict::CannotEvaluateAsPrinted => Class::Misprint,
        },
    };
    let summary = format!(
        "{} ({}), {}: {}",
        spec.id,
        spec.equation,
        class.name(),
        f.reason
    );
    Misprint {
        id: spec.id.into(),
        aliases: spec.aliases.iter().map(|a| a.to_string()).collect(),
        equation: spec.equation.into(),
        class,
        class_reason: f.reason,
        printed: f.printed,
        consistent: f.consistent,
        check: f.check,
        value: f.value,
        verdict: f.verdict,
        detail: f.detail,
        quotes: f.quotes,
        summary,
    }
}

/// Runs every check of [`CHECKS`] on the context.
pub fn run_checks(ctx: &Context) -> Vec<Misprint> {
    CHECKS.iter().map(|s| assemble(s, (s.run)(ctx))).collect()
}

/// Evaluates every check from `inputs` and returns one record per row of [`CHECKS`].
pub fn audit_misprints(inputs: &PaperInputs) -> Vec<Misprint> {
    run_checks(&Context::new(inputs))
}

/// Entries of one class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassCount {
    /// The class.
    pub class: Class,
    /// Number of entries.
    pub entries: usize,
    /// Their ids.
    pub ids: Vec<String>,
}

/// Entries per class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassCounts {
    /// All entries.
    pub total: usize,
    /// Per class, in [`Class::ALL`] order (every class listed, zero or not).
    pub per_class: Vec<ClassCount>,
}

impl ClassCounts {
    /// The count of `class`.
    pub fn of(&self, class: Class) -> usize {
        self.per_class
            .iter()
            .find(|c| c.class == class)
            .map_or(0, |c| c.entries)
    }

    /// "22 misprints, 2 extraction artefacts, ..." for a summary line.
    pub fn line(&self) -> String {
        let parts: Vec<String> = self
            .per_class
            .iter()
            .map(|c| format!("{} {}", c.entries, c.class.name()))
            .collect();
        format!("{} entries: {}", self.total, parts.join(", "))
    }
}

/// Counts `records` per class.
pub fn class_counts(records: &[Misprint]) -> ClassCounts {
    ClassCounts {
        total: records.len(),
        per_class: Class::ALL
            .iter()
            .map(|&class| {
                let ids: Vec<String> = records
                    .iter()
                    .filter(|m| m.class == class)
                    .map(|m| m.id.clone())
                    .collect();
                ClassCount {
                    class,
                    entries: ids.len(),
                    ids,
                }
            })
            .collect(),
    }
}

/// Everything this module computes, typed, for the report and `audit.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evidence {
    /// The classed records.
    pub misprints: Vec<Misprint>,
    /// Their counts per class.
    pub classes: ClassCounts,
    /// The convention search.
    pub conventions: ConventionSearch,
    /// C4: which parameter the hover power points at.
    pub hover_power: HoverPowerEvidence,
    /// Eq 37 with the Results text's areas.
    pub drag: DragCoefficients,
    /// Table 2 against a 45° turn.
    pub inertia: InertiaInvariance,
    /// The Results text's figure references.
    pub figures: FigureReferences,
    /// The axes the text names for each moment.
    pub axis_names: AxisNames,
    /// Ω_r "small" and "absent".
    pub residual_speed_wording: ResidualSpeedWording,
}

/// Every check and the typed results behind them.
pub fn evidence(inputs: &PaperInputs) -> Result<Evidence> {
    let ctx = Context::new(inputs);
    let misprints = run_checks(&ctx);
    let conventions = ctx.conventions.clone()?;
    Ok(Evidence {
        classes: class_counts(&misprints),
        misprints,
        conventions,
        hover_power: ctx.hover.clone(),
        drag: checks::paper_drag(),
        inertia: inertia_invariance(inputs.inertia_plus, inputs.inertia_cross),
        figures: check_citations(&paper_captions(), &results_citations()),
        axis_names: axis_names(&paper_axis_namings()),
        residual_speed_wording: residual_speed_wording(inputs),
    })
}

// ---------------------------------------------------------------------------
// Helpers shared by the checks
// ---------------------------------------------------------------------------

/// The test attitudes in radians.
pub(crate) fn test_angles() -> impl Iterator<Item = (f64, f64, f64)> {
    TEST_ANGLES_DEG
        .iter()
        .map(|a| (a[0].to_radians(), a[1].to_radians(), a[2].to_radians()))
}

/// The largest `f` over the test attitudes.
pub(crate) fn max_over_angles(f: impl Fn(f64, f64, f64) -> f64) -> f64 {
    test_angles().fold(0.0, |acc, (a, b, c)| acc.max(f(a, b, c)))
}

/// Consistent when `value` is finite and at most [`CONSISTENCY_TOLERANCE`].
pub(crate) fn residual_verdict(value: f64) -> Verdict {
    if value.is_finite() && value <= CONSISTENCY_TOLERANCE {
        Verdict::Consistent
    } else {
        Verdict::Misprint
    }
}

/// Misprint when `bad`, else consistent.
pub(crate) fn misprint_if(bad: bool) -> Verdict {
    if bad {
        Verdict::Misprint
    } else {
        Verdict::Consistent
    }
}

/// "(0.1234, −0.5000, 1.0000)".
pub(crate) fn fmt_vec(v: &Vector3<f64>) -> String {
    format!("({:.4}, {:.4}, {:.4})", v[0], v[1], v[2])
}

#[cfg(test)]
mod tests;

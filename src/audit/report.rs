//! What the audit found, as data: the JSON of `audit.json`, and the input of the
//! markdown and HTML renderings.

use serde::Serialize;

use super::AuditConfig;
use super::claims::{Number, Verdict};
use super::facts::Facts;
use super::hover::HoverPower;
use super::linearisation::LinearisationSection;
use super::runs::RunMetrics;
use super::setup::{Choice, NamedConfig, Setup};
use super::sweeps::SweepReport;
use crate::frame::Frame;
use crate::misprints::Misprint;
use crate::paper::Quote;
use crate::plot::Figure;
use crate::scenario::ScenarioKind;

/// One choice of a named configuration, with its evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChoiceReport {
    /// The choice.
    pub choice: Choice,
    /// Its value, in words.
    pub value: String,
    /// Why.
    pub evidence: &'static str,
}

/// A named configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConfigurationReport {
    /// Its name ("paper-faithful").
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// The setup.
    pub setup: Setup,
    /// Every choice with its evidence.
    pub choices: Vec<ChoiceReport>,
}

/// A single change of a configuration's choices that flips a verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Flip {
    /// The choice changed.
    pub choice: Choice,
    /// Its new value, in words.
    pub value: String,
    /// The verdict then.
    pub verdict: Verdict,
}

/// A claim's verdict under one named configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerdictReport {
    /// The configuration's name.
    pub configuration: &'static str,
    /// The verdict.
    pub verdict: Verdict,
    /// The mechanism, with the numbers behind it.
    pub mechanism: String,
    /// The deciding numbers.
    pub numbers: Vec<Number>,
    /// The single changes of the configuration's choices that flip the verdict.
    pub flips: Vec<Flip>,
}

/// The claim's headline number at its extreme over the admissible combinations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Headline {
    /// The number (at the extreme).
    pub number: Number,
    /// The combination (1-based, as in the factorial table).
    pub combination: usize,
    /// The smallest value over the admissible combinations.
    pub min: f64,
}

/// A claim over the factorial (sensitivity, not verdict).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FactorialSummary {
    /// Combinations in all.
    pub combinations: usize,
    /// Admissible combinations.
    pub admissible: usize,
    /// Of the admissible: holds.
    pub holds: usize,
    /// Of the admissible: holds in part.
    pub holds_in_part: usize,
    /// Of the admissible: does not hold.
    pub does_not_hold: usize,
    /// The headline number's largest value over the admissible combinations.
    pub headline: Option<Headline>,
}

/// A claim's report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimReport {
    /// "C1".
    pub id: &'static str,
    /// The claim in a few words.
    pub title: &'static str,
    /// The paper's first sentence of the claim, with where it is.
    pub quote: Quote,
    /// Every sentence the claim comes from.
    pub quotes: Vec<Quote>,
    /// The reading the audit takes.
    pub reading: &'static str,
    /// The operational test.
    pub test: String,
    /// One verdict per named configuration.
    pub verdicts: Vec<VerdictReport>,
    /// Over the factorial.
    pub factorial: FactorialSummary,
}

/// Why a combination of the factorial is not a vehicle one could fly.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum Inadmissible {
    /// A rotor is asked to spin backwards (the ideal reversible rotors of limits off).
    RotorReversal {
        /// The run where it happens first (frame and scenario).
        run: String,
    },
    /// A rotor runs faster than the motor limit's speed.
    RotorOverspeed {
        /// The largest rotor speed over the runs, rad/s.
        max_rad_s: f64,
        /// The bound, rad/s.
        bound_rad_s: f64,
    },
    /// Eq 9's yaw term adds an angular momentum to a moment balance.
    DimensionallyWrongTerm,
}

/// One choice's value in a factorial row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChoiceValue {
    /// The choice.
    pub choice: Choice,
    /// Its value, short.
    pub value: String,
}

/// One combination of the factorial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FactorialRow {
    /// 1-based.
    pub index: usize,
    /// The choices.
    pub choices: Vec<ChoiceValue>,
    /// True when no reason below applies.
    pub admissible: bool,
    /// Why not.
    pub inadmissible: Vec<Inadmissible>,
    /// The verdicts, as (claim, verdict).
    pub verdicts: Vec<(&'static str, Verdict)>,
}

/// Step-response metrics of one run of a named configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepMetricsRow {
    /// The configuration.
    pub configuration: &'static str,
    /// The frame.
    pub frame: Frame,
    /// The manoeuvre.
    pub scenario: ScenarioKind,
    /// Rise time 10 % → 90 % of the step, s (`null`: never reached).
    pub rise_time_s: Option<f64>,
    /// Overshoot, % of the step.
    pub overshoot_pct: Option<f64>,
    /// The last time outside the ±2 % band, s.
    pub settling_time_s: Option<f64>,
    /// Inside the band at the end.
    pub settled: bool,
    /// Error at the end, % of the step.
    pub final_error_pct: Option<f64>,
    /// Largest cross-axis angle, degrees.
    pub max_cross_axis_deg: f64,
    /// Largest |Ω_r|, rad/s.
    pub max_abs_omega_r: f64,
    /// Largest |Ω_r − Ω_r,trim|, rad/s.
    pub max_omega_r_change: f64,
    /// Largest rotor speed, rad/s.
    pub max_rotor_speed_rad_s: f64,
    /// Time with a motor limit active, s.
    pub saturated_time_s: f64,
    /// Where the run diverged, if it did.
    pub diverged: Option<String>,
}

impl StepMetricsRow {
    /// The row of `run` under `configuration`.
    pub fn of(configuration: &'static str, run: &RunMetrics) -> Self {
        let r = run.response;
        StepMetricsRow {
            configuration,
            frame: run.frame,
            scenario: run.scenario,
            rise_time_s: r.and_then(|m| m.rise_time_s),
            overshoot_pct: r.map(|m| m.overshoot_pct),
            settling_time_s: r.map(|m| m.settling_time_s),
            settled: r.is_some_and(|m| m.settled),
            final_error_pct: r.map(|m| m.final_error_pct),
            max_cross_axis_deg: run.max_cross_axis_deg,
            max_abs_omega_r: run.max_abs_omega_r,
            max_omega_r_change: run.max_omega_r_change,
            max_rotor_speed_rad_s: run.max_rotor_speed,
            saturated_time_s: run.saturated_time_s,
            diverged: run.diverged.as_ref().map(|d| {
                format!("t = {:.3} s, {} = {:e}", d.time_s, d.component, d.value)
            }),
        }
    }
}

/// Whether a configuration reproduces one of the paper's descriptions of its results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReproductionCell {
    /// The configuration.
    pub configuration: &'static str,
    /// Reproduced.
    pub reproduced: bool,
    /// The number that decides it.
    pub evidence: Number,
}

/// One of the paper's descriptions of what its simulations showed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReproductionRow {
    /// The paper's words.
    pub quote: Quote,
    /// What the audit checks.
    pub check: &'static str,
    /// Per configuration.
    pub cells: Vec<ReproductionCell>,
}

/// How many of the paper's descriptions a configuration reproduces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReproductionScore {
    /// The configuration.
    pub configuration: &'static str,
    /// Descriptions reproduced.
    pub reproduced: usize,
    /// Descriptions checked.
    pub of: usize,
}

/// A unit check of a printed equation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnitReport {
    /// The equation.
    pub equation: String,
    /// What it is.
    pub description: String,
    /// The unit of the left side.
    pub lhs: String,
    /// Terms whose unit differs, with their unit.
    pub mismatches: Vec<(String, String)>,
    /// True when every term matches.
    pub consistent: bool,
}

/// Everything the audit found.
#[derive(Debug, Clone, Serialize)]
pub struct AuditReport {
    /// What was run.
    pub config: AuditConfig,
    /// The named configurations.
    pub configurations: Vec<ConfigurationReport>,
    /// The claims.
    pub claims: Vec<ClaimReport>,
    /// Step-response metrics per configuration × frame × manoeuvre.
    pub step_metrics: Vec<StepMetricsRow>,
    /// The paper's descriptions of its results against each configuration.
    pub reproduction: Vec<ReproductionRow>,
    /// Per configuration, how many descriptions it reproduces.
    pub reproduction_scores: Vec<ReproductionScore>,
    /// The factorial of the modelling choices (sensitivity).
    pub factorial: Vec<FactorialRow>,
    /// The sweeps.
    pub sweeps: Vec<SweepReport>,
    /// The static facts (mixers, damping).
    pub facts: Facts,
    /// Hover power.
    pub hover_power: HoverPower,
    /// The misprint checks.
    pub misprints: Vec<Misprint>,
    /// The unit checks of the printed equations.
    pub units: Vec<UnitReport>,
    /// The linearisation at hover.
    pub linearisation: LinearisationSection,
    /// Simulations run.
    pub runs: usize,
    /// Figures (rendered by the writer).
    #[serde(skip)]
    pub figures: Vec<Figure>,
}

impl AuditReport {
    /// The claim with id `id`.
    pub fn claim(&self, id: &str) -> Option<&ClaimReport> {
        self.claims.iter().find(|c| c.id == id)
    }
}

impl ClaimReport {
    /// The verdict under configuration `named`.
    pub fn under(&self, named: NamedConfig) -> Option<&VerdictReport> {
        self.verdicts.iter().find(|v| v.configuration == named.name())
    }
}

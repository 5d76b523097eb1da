//! The moment budgets of the claims that argue a mechanism (C1, C2, C7, C8, C10): for
//! the nominal run each claim's mechanism is about, the moment about every body axis
//! split into its parts ([`crate::budget`]), each part integrated twice into the angle
//! it contributes up to the peak of the excursion, the kinematic difference between
//! ∫ω dt and the Euler angle as a line of its own, and each dominant part paired with
//! the counterfactual run that removes it.
//!
//! Under feedback a budget attributes: a part the controller answers shows up with the
//! controller's answer beside it. The counterfactual (limits off for the clip, τ_m = 0
//! for the lag, J_r = 0 for the rotor terms) shows cause: the excursion without the
//! part. The command and the inertial coupling have no counterfactual run: no run of
//! the same vehicle removes the controller or the rigid body's own coupling.

use rayon::prelude::*;
use serde::Serialize;

use crate::budget::{AxisAngles, BudgetRecorder, BudgetSample, Part, axis_angles, euler_change};
use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::scenario::{ScenarioKind, SimConfig, build, simulate};

use super::AuditConfig;
use super::claims::{Unit, fmt_value};
use super::runs::Counterfactual;
use super::setup::{NamedConfig, Setup, Vehicle};

/// A claim whose mechanism is budgeted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Budgeted {
    /// The plus frame's yaw in a roll step.
    C1,
    /// The plus frame's pitch in a roll step.
    C2,
    /// The cross frame's yaw in a diagonal step (the frame the claim calls calmer, in
    /// the step that is its counterpart of the plus frame's roll step).
    C7,
    /// The plus frame's roll in a pitch step (an uncommanded axis of a tracked step).
    C8,
    /// The plus frame's yaw in a roll step (the excursion the claim counts as
    /// evidence of Ω_r).
    C10,
}

/// An Euler angle and the body axis it turns about at zero tilt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Angle {
    /// φ, about body x (p).
    Roll,
    /// θ, about body y (q).
    Pitch,
    /// ψ, about body z (r).
    Yaw,
}

impl Angle {
    /// All three, in state order.
    pub const ALL: [Angle; 3] = [Angle::Roll, Angle::Pitch, Angle::Yaw];

    /// 0, 1, 2.
    pub fn index(self) -> usize {
        match self {
            Angle::Roll => 0,
            Angle::Pitch => 1,
            Angle::Yaw => 2,
        }
    }

    /// φ, θ, ψ.
    pub fn symbol(self) -> &'static str {
        ["φ", "θ", "ψ"][self.index()]
    }

    /// p, q, r.
    pub fn rate(self) -> &'static str {
        ["p", "q", "r"][self.index()]
    }
}

/// The run a claim's budget is taken on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Target {
    /// The frame.
    pub frame: Frame,
    /// The manoeuvre.
    pub scenario: ScenarioKind,
    /// The excursion's angle.
    pub angle: Angle,
}

impl Budgeted {
    /// Every budgeted claim, in report order.
    pub const ALL: [Budgeted; 5] = [
        Budgeted::C1,
        Budgeted::C2,
        Budgeted::C7,
        Budgeted::C8,
        Budgeted::C10,
    ];

    /// The claim's id.
    pub fn id(self) -> &'static str {
        match self {
            Budgeted::C1 => "C1",
            Budgeted::C2 => "C2",
            Budgeted::C7 => "C7",
            Budgeted::C8 => "C8",
            Budgeted::C10 => "C10",
        }
    }

    /// The excursion its mechanism is about.
    pub fn target(self) -> Target {
        let (frame, scenario, angle) = match self {
            Budgeted::C1 => (Frame::Plus, ScenarioKind::Roll45, Angle::Yaw),
            Budgeted::C2 => (Frame::Plus, ScenarioKind::Roll45, Angle::Pitch),
            Budgeted::C7 => (Frame::Cross, ScenarioKind::Diag45, Angle::Yaw),
            Budgeted::C8 => (Frame::Plus, ScenarioKind::Pitch45, Angle::Roll),
            Budgeted::C10 => (Frame::Plus, ScenarioKind::Roll45, Angle::Yaw),
        };
        Target {
            frame,
            scenario,
            angle,
        }
    }
}

/// The configurations budgeted: the two whose equations are a moment balance (the
/// as-printed rows divide by other axes' inertias, so their terms are not moments
/// about one axis each).
pub const CONFIGURATIONS: [NamedConfig; 2] = [NamedConfig::PaperFaithful, NamedConfig::Physical];

/// A part is dominant when its angle is at least this fraction of the budget's gross
/// size Σ|a_j| about the excursion's axis: a fifth, so that at most five parts
/// qualify and a part the others nearly cancel still does when it is large.
pub const DOMINANT_SHARE: f64 = 0.2;

/// A budget whose gross size Σ|parts| is below this, degrees, has no excursion to
/// explain: far below the paper's plot resolution (tenths of a degree) and far above
/// the round-off a decoupled axis shows (about 1e-14°).
pub const NEGLIGIBLE_DEG: f64 = 1e-9;

/// A run that removes a part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Removal {
    /// Motor limits off: nothing is clipped.
    LimitsOff,
    /// τ_m = 0 (and so no reaction torque): no motor lag.
    NoMotorLag,
    /// J_r = 0: no gyroscopic, reaction or c9 term.
    NoRotorInertia,
}

impl Removal {
    /// In words.
    pub fn label(self) -> &'static str {
        match self {
            Removal::LimitsOff => "limits off",
            Removal::NoMotorLag => "τ_m = 0",
            Removal::NoRotorInertia => "J_r = 0",
        }
    }

    /// The run that removes `part` from `setup`, if the setup has it.
    pub fn of(part: Part, setup: &Setup) -> Option<Removal> {
        match part {
            Part::Clip if setup.limits => Some(Removal::LimitsOff),
            Part::Lag if setup.tau_m > 0.0 => Some(Removal::NoMotorLag),
            Part::Reaction | Part::Gyroscopic | Part::C9 if setup.jr > 0.0 => {
                Some(Removal::NoRotorInertia)
            }
            _ => None,
        }
    }

    /// The simulation of `target` under `setup` without the part.
    fn sim_config(self, setup: &Setup, target: &Target, cfg: &AuditConfig) -> Result<SimConfig> {
        let mut s = *setup;
        let mut cf = Counterfactual::None;
        match self {
            Removal::LimitsOff => s.limits = false,
            Removal::NoMotorLag => {
                s.tau_m = 0.0;
                s.reaction = false;
            }
            Removal::NoRotorInertia => cf = Counterfactual::NoRotorInertia,
        }
        s.sim_config(target.frame, target.scenario, cf, &Vehicle::paper(), cfg)
    }
}

/// One part's angle about one axis, degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PartLine {
    /// The part.
    pub part: Part,
    /// Its angle, degrees.
    pub angle_deg: f64,
    /// The quadrature's error estimate, degrees.
    pub quadrature_error_deg: f64,
}

/// The budget about one body axis, degrees.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisBudget {
    /// The axis (by the Euler angle that turns about it at zero tilt).
    pub axis: Angle,
    /// The parts.
    pub parts: Vec<PartLine>,
    /// Their sum.
    pub sum_deg: f64,
    /// ω(0) T.
    pub initial_rate_deg: f64,
    /// ∫ω dt on the recorded rates.
    pub rate_integral_deg: f64,
    /// sum + ω(0) T − ∫ω dt.
    pub closure_deg: f64,
    /// Σ|parts|, the budget's gross size.
    pub gross_deg: f64,
}

impl AxisBudget {
    fn new(axis: Angle, a: &AxisAngles) -> Self {
        let deg = f64::to_degrees;
        AxisBudget {
            axis,
            parts: a
                .parts
                .iter()
                .map(|p| PartLine {
                    part: p.part,
                    angle_deg: deg(p.angle),
                    quadrature_error_deg: deg(p.quadrature_error),
                })
                .collect(),
            sum_deg: deg(a.sum),
            initial_rate_deg: deg(a.initial_rate),
            rate_integral_deg: deg(a.rate_integral),
            closure_deg: deg(a.closure),
            gross_deg: deg(a.parts.iter().map(|p| p.angle.abs()).sum()),
        }
    }

    /// The angle of `part`, degrees.
    pub fn of(&self, part: Part) -> f64 {
        self.parts
            .iter()
            .find(|l| l.part == part)
            .map_or(0.0, |l| l.angle_deg)
    }
}

/// The excursion with a part removed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CounterfactualRun {
    /// What was removed.
    pub removal: Removal,
    /// The largest |change of the angle| over that run, degrees.
    pub excursion_deg: f64,
}

/// A dominant part of a budget.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dominant {
    /// The part.
    pub part: Part,
    /// Its angle about the excursion's axis, degrees.
    pub angle_deg: f64,
    /// Its share of the budget's gross size, %.
    pub share_pct: f64,
    /// The run without it, where one exists.
    pub counterfactual: Option<CounterfactualRun>,
}

/// A claim's budget under one configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimBudget {
    /// The claim.
    pub claim: Budgeted,
    /// The configuration.
    pub configuration: NamedConfig,
    /// The frame's name.
    pub frame: &'static str,
    /// The manoeuvre's name.
    pub scenario: &'static str,
    /// The excursion's angle.
    pub angle: Angle,
    /// The time of the excursion's peak (largest |change of the angle|), s.
    pub peak_time_s: f64,
    /// The change of the angle at the peak, degrees.
    pub excursion_deg: f64,
    /// The budget about each body axis up to the peak.
    pub axes: Vec<AxisBudget>,
    /// The excursion minus ∫ω dt about its axis (η̇ ≠ ω at a tilt), degrees.
    pub kinematic_difference_deg: f64,
    /// The dominant parts about the excursion's axis, largest first.
    pub dominant: Vec<Dominant>,
    /// The budget in one sentence, every number one of the fields above.
    pub mechanism: String,
}

impl ClaimBudget {
    /// The budget about the excursion's own axis.
    pub fn own_axis(&self) -> Option<&AxisBudget> {
        self.axes.iter().find(|a| a.axis == self.angle)
    }
}

/// A budget that could not be taken, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotBudgeted {
    /// The claim.
    pub claim: Budgeted,
    /// The configuration.
    pub configuration: NamedConfig,
    /// Why: the run diverged at this time, s, ...
    pub diverged_at_s: f64,
    /// ... in this state component ...
    pub component: String,
    /// ... which reached this value.
    pub value: f64,
}

/// Every budget of the audit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BudgetReport {
    /// The share that makes a part dominant, % ([`DOMINANT_SHARE`]).
    pub dominant_share_pct: f64,
    /// The budgets, claim by claim, configuration by configuration.
    pub budgets: Vec<ClaimBudget>,
    /// Those that could not be taken.
    pub not_budgeted: Vec<NotBudgeted>,
}

/// Every sample of `cfg`'s run, budgeted.
fn fly(cfg: &SimConfig) -> Result<Vec<BudgetSample>> {
    let (sys, _) = build::<4>(cfg)?;
    let mut rec = BudgetRecorder::new(sys.plant(), sys.mixer());
    simulate::<4>(cfg, &mut rec)?;
    Ok(rec.samples)
}

/// The sample index and value of the largest |change| of angle `k`.
fn peak(samples: &[BudgetSample], k: usize) -> (usize, f64) {
    euler_change(samples, k)
        .into_iter()
        .enumerate()
        .fold(
            (0, 0.0),
            |best, (i, v)| if v.abs() > best.1.abs() { (i, v) } else { best },
        )
}

/// The budget of `claim` under `config` from its samples (the counterfactual runs
/// still to be paired).
fn budget_of(claim: Budgeted, config: NamedConfig, samples: &[BudgetSample]) -> ClaimBudget {
    let target = claim.target();
    let k = target.angle.index();
    let (end, excursion) = peak(samples, k);
    let axes: Vec<AxisBudget> = Angle::ALL
        .iter()
        .map(|&a| AxisBudget::new(a, &axis_angles(samples, a.index(), end)))
        .collect();
    let own = &axes[k];
    let gross = own.gross_deg;
    let mut dominant: Vec<Dominant> = own
        .parts
        .iter()
        .filter(|l| gross > NEGLIGIBLE_DEG && l.angle_deg.abs() >= DOMINANT_SHARE * gross)
        .map(|l| Dominant {
            part: l.part,
            angle_deg: l.angle_deg,
            share_pct: 100.0 * l.angle_deg.abs() / gross,
            counterfactual: None,
        })
        .collect();
    dominant.sort_by(|a, b| b.angle_deg.abs().total_cmp(&a.angle_deg.abs()));
    let excursion_deg = excursion.to_degrees();
    let kinematic_difference_deg = excursion_deg - (own.rate_integral_deg - own.initial_rate_deg);
    ClaimBudget {
        claim,
        configuration: config,
        frame: target.frame.name(),
        scenario: target.scenario.name(),
        angle: target.angle,
        peak_time_s: samples.get(end).map_or(0.0, |s| s.t),
        excursion_deg,
        axes,
        kinematic_difference_deg,
        dominant,
        mechanism: String::new(),
    }
}

/// The sentence of a budget, from its fields.
fn mechanism(b: &ClaimBudget) -> String {
    let deg = |x: f64| fmt_value(x, Unit::Deg);
    let Some(own) = b.own_axis() else {
        return String::new();
    };
    if own.gross_deg <= NEGLIGIBLE_DEG {
        return format!(
            "The {} frame's {} does not move beyond round-off in {} (largest change {}, Σ|parts| {}): there is no excursion to budget.",
            b.frame,
            b.angle.symbol(),
            b.scenario,
            deg(b.excursion_deg),
            deg(own.gross_deg)
        );
    }
    let parts = b
        .dominant
        .iter()
        .map(|d| {
            let cf = match &d.counterfactual {
                Some(c) => format!(
                    "; with {} the excursion is {}",
                    c.removal.label(),
                    deg(c.excursion_deg)
                ),
                None => "; no run removes it".into(),
            };
            format!(
                "{} {} ({} of Σ|parts| = {}{cf})",
                d.part.label(),
                deg(d.angle_deg),
                fmt_value(d.share_pct, Unit::Pct),
                deg(own.gross_deg)
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    format!(
        "The {} frame's {} excursion in {} peaks at {} at t = {}; up to then the parts about body axis {} add to {} (∫{} dt {}, closure {}), the dominant ones {parts}; the kinematic difference (the Euler angle against ∫{} dt) is {}.",
        b.frame,
        b.angle.symbol(),
        b.scenario,
        deg(b.excursion_deg),
        fmt_value(b.peak_time_s, Unit::S),
        b.angle.rate(),
        deg(own.sum_deg),
        b.angle.rate(),
        deg(own.rate_integral_deg),
        deg(own.closure_deg),
        b.angle.rate(),
        deg(b.kinematic_difference_deg)
    )
}

/// Every budget: the nominal runs of every [`Budgeted`] claim under every
/// [`CONFIGURATIONS`] entry, then the counterfactual run of each dominant part.
pub fn budgets(cfg: &AuditConfig) -> Result<BudgetReport> {
    let jobs: Vec<(Budgeted, NamedConfig)> = Budgeted::ALL
        .iter()
        .flat_map(|&c| CONFIGURATIONS.iter().map(move |&n| (c, n)))
        .collect();
    let flown: Vec<std::result::Result<ClaimBudget, NotBudgeted>> = jobs
        .par_iter()
        .map(|&(claim, config)| {
            let t = claim.target();
            let sim = config.setup().sim_config(
                t.frame,
                t.scenario,
                Counterfactual::None,
                &Vehicle::paper(),
                cfg,
            )?;
            Ok(match fly(&sim) {
                Ok(samples) => Ok(budget_of(claim, config, &samples)),
                Err(Error::Diverged {
                    time,
                    component,
                    value,
                }) => Err(NotBudgeted {
                    claim,
                    configuration: config,
                    diverged_at_s: time,
                    component,
                    value,
                }),
                Err(e) => return Err(e),
            })
        })
        .collect::<Result<_>>()?;
    let mut budgets = Vec::new();
    let mut not_budgeted = Vec::new();
    for f in flown {
        match f {
            Ok(b) => budgets.push(b),
            Err(n) => not_budgeted.push(n),
        }
    }
    // The counterfactual runs, each (budget, removal) once.
    let mut removals: Vec<(usize, Removal)> = Vec::new();
    for (i, b) in budgets.iter().enumerate() {
        for d in &b.dominant {
            if let Some(r) = Removal::of(d.part, &b.configuration.setup())
                && !removals.contains(&(i, r))
            {
                removals.push((i, r));
            }
        }
    }
    let excursions: Vec<Option<f64>> = removals
        .par_iter()
        .map(|&(i, r)| {
            let b = &budgets[i];
            let target = b.claim.target();
            let sim = r.sim_config(&b.configuration.setup(), &target, cfg)?;
            Ok(match fly(&sim) {
                Ok(s) => Some(peak(&s, target.angle.index()).1.abs().to_degrees()),
                Err(Error::Diverged { .. }) => None,
                Err(e) => return Err(e),
            })
        })
        .collect::<Result<_>>()?;
    for ((i, r), e) in removals.iter().zip(excursions) {
        let setup = budgets[*i].configuration.setup();
        for d in &mut budgets[*i].dominant {
            if Removal::of(d.part, &setup) == Some(*r) {
                d.counterfactual = e.map(|excursion_deg| CounterfactualRun {
                    removal: *r,
                    excursion_deg,
                });
            }
        }
    }
    for b in &mut budgets {
        b.mechanism = mechanism(b);
    }
    Ok(BudgetReport {
        dominant_share_pct: 100.0 * DOMINANT_SHARE,
        budgets,
        not_budgeted,
    })
}

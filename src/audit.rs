//! The audit of the paper: its claims C1–C7 (spec §8) decided by simulation, its hover
//! power, a sensitivity sweep, and the misprint and unit checks of
//! [`crate::misprints`] and [`crate::units`], gathered into one [`AuditReport`].
//!
//! # Modelling choices ("variants")
//! Every claim is decided for both frames and for every combination ([`Variant`]) of
//! the six choices the claims can depend on:
//!
//! | choice | values |
//! |---|---|
//! | model | paper (Euler angles, η̇ = ω, linear world drag) / reference (quaternion, quadratic body drag) |
//! | PID derivative | on measurement (−K_d ω) / on error, filtered, N = [`crate::controller::DEFAULT_FILTER_N`] (Simulink's default) |
//! | motor limits | on (Ω² ∈ [0, Ω_max²], thrust-to-weight 2) / off (ideal reversible rotors) |
//! | Eq 9 yaw term c9 | off / on (−J_r Ω_r in ṙ, as printed) |
//! | gyroscopic term | on / off |
//! | J_r | Table 1's value / a propeller estimate ([`propeller_jr`]) |
//!
//! That is 2⁶ = 64 combinations. The baseline ([`Variant::baseline`]) is the paper
//! model's defaults: derivative on measurement, limits on, c9 off, gyroscopic on,
//! Table 1's J_r. Each claim gets a verdict per combination (holds / holds only under
//! stated conditions / does not hold, [`ClaimVerdict`]) with its deciding numbers, and
//! an overall verdict with the conditions under which it holds, found from the 64
//! verdicts ([`conditions`]).
//!
//! # What a run measures
//! Each run is a named scenario of [`crate::scenario`] (45° steps from hover, hover,
//! level flight). For a step with set-point direction d (a unit vector of (φ, θ, ψ)),
//! the **cross-axis angle** is ‖η − (η·d) d‖, the part of the attitude that the command
//! did not ask for (for a roll step √(θ² + ψ²)); its largest value over the run is the
//! "largest cross-axis angle". The run also records the largest |Ω_r|, the energy, the
//! saturated fraction and the commanded-axis angle η·d.
//!
//! # Thresholds (named constants, not results)
//! A cross-axis excursion is "considerable" at [`CROSS_AXIS_THRESHOLD_DEG`]; Ω_r is
//! "absent" below [`OMEGA_R_ABSENT_FRACTION`] of the hover speed; energies are "the
//! same" within [`ENERGY_EQUAL_RELATIVE`]; a frame "tracks" the step when its final
//! commanded angle is within [`TRACKING_TOLERANCE_FRACTION`] of the step. Every
//! deciding number is in the report, so a reader can apply another threshold.
//!
//! # Determinism
//! The runs are independent and run in parallel with rayon; results are collected in
//! the order of the job list, so the report does not depend on the thread count.

use crate::closed_loop::Outputs;
use crate::controller::DerivativeMode;
use crate::dynamics::{Model, State};
use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::misprints::{self, Misprint, PaperInputs};
use crate::mixer::Mixer;
use crate::params::Params;
use crate::plot::{
    Axis, Chart, Dash, Figure, Lines, Mark, Panel, Role, Series, StepMarks, TimeView,
};
use crate::scenario::{DEFAULT_SPEED, Observer, ScenarioKind, SimConfig, simulate};
use crate::units;
use nalgebra::{Vector3, Vector4};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A cross-axis angle at or above this is "considerable" (C1, C2, C7), degrees: the
/// paper shows its responses on 45°-step plots, where less than 1° is not visible.
pub const CROSS_AXIS_THRESHOLD_DEG: f64 = 1.0;

/// |Ω_r| below this fraction of the hover speed Ω_h counts as absent (C7): round-off
/// of an exact zero (the cross frame's Ω_r for pure roll is zero to ~1e-13 rad/s).
pub const OMEGA_R_ABSENT_FRACTION: f64 = 1e-9;

/// C2's "Ω_r is small in the cross frame": the cross frame's largest |Ω_r| at most
/// this fraction of the plus frame's in the same manoeuvre.
pub const OMEGA_R_SMALL_FRACTION: f64 = 0.1;

/// C2's "caused by Ω_r": at least this fraction of the plus frame's cross-axis angle
/// disappears when Ω_r is decoupled from the dynamics (J_r = 0).
pub const CAUSE_FRACTION: f64 = 0.5;

/// Two energies are "the same" (C3) within this relative difference: about the
/// smallest difference one can read off an energy plot like the paper's.
pub const ENERGY_EQUAL_RELATIVE: f64 = 0.01;

/// C5's "needs more energy": an energy difference above this relative size is real,
/// not round-off of the integrator.
pub const ENERGY_ROUND_OFF_RELATIVE: f64 = 1e-9;

/// C6: a frame tracks a step when its final commanded-axis angle is within this
/// fraction of the step.
pub const TRACKING_TOLERANCE_FRACTION: f64 = 0.1;

/// Samples kept per run for the figures (the traces are decimated to about this).
pub const TRACE_POINTS: usize = 1000;

/// The 45° step scenarios of the claims (the paper's three plus the diagonal).
pub const STEP_SCENARIOS: [ScenarioKind; 4] = [
    ScenarioKind::Roll45,
    ScenarioKind::Pitch45,
    ScenarioKind::Yaw45,
    ScenarioKind::Diag45,
];

/// The scenarios of C2's counterfactual (J_r = 0).
const COUNTERFACTUAL_SCENARIOS: [ScenarioKind; 2] = [ScenarioKind::Roll45, ScenarioKind::Pitch45];

/// A propeller-and-rotor inertia estimate: a thin rod of the mass and diameter of a
/// 10-inch propeller, (1/12) m d² ([`misprints::PROP_MASS_KG`],
/// [`misprints::PROP_DIAMETER_M`]), kg·m². The motor bell adds the same order again;
/// the sensitivity sweep covers four decades around it.
pub fn propeller_jr() -> f64 {
    misprints::thin_rod_inertia(misprints::PROP_MASS_KG, misprints::PROP_DIAMETER_M)
}

// ---------------------------------------------------------------------------
// Configuration
// ---------------------------------------------------------------------------

/// How much to run: scenario length and step, and the sweep grids.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AuditConfig {
    /// Duration of every scenario, s.
    pub duration: f64,
    /// Integration step, s (RK4).
    pub dt: f64,
    /// Speed of the level-flight scenarios, m/s.
    pub speed: f64,
    /// J_r values of the sweep, kg·m².
    pub jr_sweep: Vec<f64>,
    /// Derivative-filter N values of the sweep, 1/s.
    pub n_sweep: Vec<f64>,
    /// Name of this configuration ("paper" or "quick").
    pub name: String,
}

/// 10^(k / per_decade) for k from lo·per_decade to hi·per_decade.
fn log_grid(lo_exp: i32, hi_exp: i32, per_decade: i32) -> Vec<f64> {
    (lo_exp * per_decade..=hi_exp * per_decade)
        .map(|k| 10f64.powf(f64::from(k) / f64::from(per_decade)))
        .collect()
}

/// The 1-2-5 series from 10^lo to 10^hi.
fn one_two_five(lo_exp: i32, hi_exp: i32) -> Vec<f64> {
    let mut out = Vec::new();
    for e in lo_exp..hi_exp {
        for m in [1.0, 2.0, 5.0] {
            out.push(m * 10f64.powi(e));
        }
    }
    out.push(10f64.powi(hi_exp));
    out
}

impl AuditConfig {
    /// The audit as the README states it: the scenario defaults of
    /// [`SimConfig::new`] (10 s at 1 ms, RK4), J_r from 1e-6 to 1e-2 kg·m² at two
    /// points per decade plus Table 1's value and [`propeller_jr`], and N over the
    /// 1-2-5 series from 10 to 1000 1/s.
    pub fn paper() -> Self {
        let defaults = SimConfig::new(Frame::Plus, Model::Paper, ScenarioKind::Hover);
        let mut jr = log_grid(-6, -2, 2);
        jr.push(Params::paper_plus().jr);
        jr.push(propeller_jr());
        jr.sort_by(f64::total_cmp);
        AuditConfig {
            duration: defaults.duration,
            dt: defaults.dt,
            speed: DEFAULT_SPEED,
            jr_sweep: jr,
            n_sweep: one_two_five(1, 3),
            name: "paper".into(),
        }
    }

    /// A short audit for tests: 2 s scenarios at 2 ms and three points per sweep.
    /// Its verdicts are those of 2-s runs, not the paper's 10 s.
    pub fn quick() -> Self {
        let full = AuditConfig::paper();
        AuditConfig {
            duration: full.duration / 5.0,
            dt: full.dt * 2.0,
            speed: full.speed,
            jr_sweep: log_grid(-5, -3, 1),
            n_sweep: log_grid(1, 3, 1),
            name: "quick".into(),
        }
    }

    fn validate(&self) -> Result<()> {
        crate::error::ensure_positive("audit duration", self.duration)?;
        crate::error::ensure_positive("audit dt", self.dt)?;
        for &j in &self.jr_sweep {
            crate::error::ensure_positive("audit jr_sweep value", j)?;
        }
        for &n in &self.n_sweep {
            crate::error::ensure_positive("audit n_sweep value", n)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------
// Variants
// ---------------------------------------------------------------------------

/// One combination of the modelling choices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// Paper or reference model.
    pub model: Model,
    /// PID derivative on measurement or on error.
    pub derivative: DerivativeMode,
    /// Filter N of derivative on error, 1/s.
    pub filter_n: f64,
    /// Motor limits on.
    pub limits: bool,
    /// Eq 9's yaw term on.
    pub c9: bool,
    /// Gyroscopic term on.
    pub gyroscopic: bool,
    /// Rotor inertia, kg·m².
    pub jr: f64,
}

/// The six choices by name, in the order of [`Variant::settings`].
pub const CHOICES: [&str; 6] = ["model", "derivative", "limits", "c9", "gyroscopic", "Jr"];

fn on_off(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

impl Variant {
    /// The paper model's defaults: derivative on measurement, limits on, c9 off,
    /// gyroscopic on, Table 1's J_r.
    pub fn baseline() -> Variant {
        let c = SimConfig::new(Frame::Plus, Model::Paper, ScenarioKind::Hover);
        Variant {
            model: Model::Paper,
            derivative: c.controller.derivative,
            filter_n: c.controller.filter_n,
            limits: c.model.limits,
            c9: c.model.c9,
            gyroscopic: c.model.gyroscopic,
            jr: c.params.jr,
        }
    }

    /// The 64 combinations, baseline first; the last choice (J_r) varies fastest.
    pub fn factorial() -> Vec<Variant> {
        let b = Variant::baseline();
        let mut out = Vec::with_capacity(64);
        for model in [Model::Paper, Model::Reference] {
            for derivative in [DerivativeMode::Measurement, DerivativeMode::Error] {
                for limits in [b.limits, !b.limits] {
                    for c9 in [b.c9, !b.c9] {
                        for gyroscopic in [b.gyroscopic, !b.gyroscopic] {
                            for jr in [b.jr, propeller_jr()] {
                                out.push(Variant {
                                    model,
                                    derivative,
                                    filter_n: b.filter_n,
                                    limits,
                                    c9,
                                    gyroscopic,
                                    jr,
                                });
                            }
                        }
                    }
                }
            }
        }
        out
    }

    /// The baseline with choice `i` (index into [`CHOICES`]) flipped.
    pub fn toggled(i: usize) -> Variant {
        let mut v = Variant::baseline();
        match i {
            0 => v.model = Model::Reference,
            1 => v.derivative = DerivativeMode::Error,
            2 => v.limits = !v.limits,
            3 => v.c9 = !v.c9,
            4 => v.gyroscopic = !v.gyroscopic,
            _ => v.jr = propeller_jr(),
        }
        v
    }

    fn jr_name(&self) -> String {
        let paper = Params::paper_plus().jr;
        if self.jr == paper {
            format!("Table 1 ({paper:.2e})")
        } else if self.jr == propeller_jr() {
            format!("propeller estimate ({:.2e})", self.jr)
        } else {
            format!("{:.2e}", self.jr)
        }
    }

    /// Each choice's value by name, in the order of [`CHOICES`].
    pub fn settings(&self) -> [String; 6] {
        [
            self.model.name().to_string(),
            match self.derivative {
                DerivativeMode::Measurement => "measurement".to_string(),
                DerivativeMode::Error => format!("error (N = {})", self.filter_n),
            },
            on_off(self.limits).to_string(),
            on_off(self.c9).to_string(),
            on_off(self.gyroscopic).to_string(),
            self.jr_name(),
        ]
    }

    /// "paper model, derivative on measurement, limits on, c9 off, gyroscopic on,
    /// J_r Table 1 (4.50e-3 kg·m²)".
    pub fn label(&self) -> String {
        let s = self.settings();
        format!(
            "{} model, derivative on {}, limits {}, c9 {}, gyroscopic {}, Jr {} kg·m²",
            s[0], s[1], s[2], s[3], s[4], s[5]
        )
    }

    /// The simulation of `scenario` for `frame` under this variant.
    pub fn sim_config(
        &self,
        frame: Frame,
        scenario: ScenarioKind,
        cfg: &AuditConfig,
    ) -> Result<SimConfig> {
        let mut c = SimConfig::new(frame, self.model, scenario);
        c.model.limits = self.limits;
        c.model.c9 = self.c9;
        c.model.gyroscopic = self.gyroscopic;
        c.controller.derivative = self.derivative;
        c.controller.filter_n = self.filter_n;
        c.params = c.params.with(|s| s.jr = self.jr)?;
        c.duration = cfg.duration;
        c.dt = cfg.dt;
        c.speed = cfg.speed;
        Ok(c)
    }
}

// ---------------------------------------------------------------------------
// Runs
// ---------------------------------------------------------------------------

/// A decimated time series of one run, for the figures.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// Time, s.
    pub t: Vec<f64>,
    /// (φ, θ, ψ), degrees.
    pub euler_deg: Vec<[f64; 3]>,
    /// Ω_r, rad/s.
    pub omega_r: Vec<f64>,
    /// Shaft power, W.
    pub power: Vec<f64>,
}

/// What one run measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Frame name.
    pub frame: String,
    /// Scenario name.
    pub scenario: String,
    /// J_r of the run, kg·m².
    pub jr: f64,
    /// The error message when the run diverged (its other numbers are then zero).
    pub diverged: Option<String>,
    /// Step size |set-point|, degrees (zero for hover and level flight).
    pub step_deg: f64,
    /// Largest cross-axis angle ‖η − (η·d) d‖ (for hover and level flight ‖η − η_ref‖), degrees.
    pub max_cross_axis_deg: f64,
    /// Largest commanded-axis angle η·d, degrees.
    pub max_commanded_deg: f64,
    /// Commanded-axis angle at the end, degrees.
    pub final_commanded_deg: f64,
    /// Largest |ψ|, degrees.
    pub max_abs_yaw_deg: f64,
    /// Largest |Ω_r|, rad/s.
    pub max_abs_omega_r: f64,
    /// Energy at the end, J.
    pub energy_j: f64,
    /// Mean power, W.
    pub mean_power_w: f64,
    /// Fraction of samples with a motor limit active.
    pub saturated_fraction: f64,
    /// Decimated trace (not serialised).
    #[serde(skip)]
    pub trace: Trace,
}

impl RunMetrics {
    fn ok(&self) -> bool {
        self.diverged.is_none()
    }
}

/// Observer folding a run into [`RunMetrics`] and a decimated [`Trace`].
struct Probe {
    direction: Vector3<f64>,
    reference: Vector3<f64>,
    max_cross: f64,
    max_cmd: f64,
    last_cmd: f64,
    stride: usize,
    seen: usize,
    keep_trace: bool,
    trace: Trace,
}

impl Observer<4> for Probe {
    fn observe(&mut self, t: f64, _x: &State<4>, out: &Outputs<4>) -> Result<()> {
        let e = out.euler;
        let (along, cross) = if self.direction.norm() > 0.0 {
            let along = e.dot(&self.direction);
            (along, (e - self.direction * along).norm())
        } else {
            (0.0, (e - self.reference).norm())
        };
        self.max_cross = self.max_cross.max(cross.to_degrees());
        self.max_cmd = self.max_cmd.max(along.to_degrees());
        self.last_cmd = along.to_degrees();
        if self.keep_trace && self.seen % self.stride == 0 {
            self.trace.t.push(t);
            self.trace.euler_deg.push(e.map(f64::to_degrees).into());
            self.trace.omega_r.push(out.omega_r);
            self.trace.power.push(out.power);
        }
        self.seen += 1;
        Ok(())
    }
}

/// One simulation to do.
#[derive(Debug, Clone, Copy)]
struct Job {
    variant: Variant,
    frame: Frame,
    scenario: ScenarioKind,
    trace: bool,
}

fn run_job(job: &Job, cfg: &AuditConfig) -> Result<RunMetrics> {
    let sim = job.variant.sim_config(job.frame, job.scenario, cfg)?;
    let (n, _) = sim.steps()?;
    let setpoint = job.scenario.step_setpoint();
    let reference = match job.scenario.flight_direction() {
        // Level flight: the reference attitude is the trim, found by the run itself;
        // measure the excursion from the initial attitude instead (set below).
        Some(_) => Vector3::zeros(),
        None => setpoint,
    };
    let mut probe = Probe {
        direction: if setpoint.norm() > 0.0 {
            setpoint.normalize()
        } else {
            Vector3::zeros()
        },
        reference,
        max_cross: 0.0,
        max_cmd: 0.0,
        last_cmd: 0.0,
        stride: ((n as usize) / TRACE_POINTS).max(1),
        seen: 0,
        keep_trace: job.trace,
        trace: Trace::default(),
    };
    if job.scenario.flight_direction().is_some() {
        let (sys, x0) = crate::scenario::build::<4>(&sim)?;
        probe.reference = sys.plant().euler(&x0);
    }
    let base = RunMetrics {
        frame: job.frame.name().into(),
        scenario: job.scenario.name().into(),
        jr: job.variant.jr,
        diverged: None,
        step_deg: setpoint.norm().to_degrees(),
        max_cross_axis_deg: 0.0,
        max_commanded_deg: 0.0,
        final_commanded_deg: 0.0,
        max_abs_yaw_deg: 0.0,
        max_abs_omega_r: 0.0,
        energy_j: 0.0,
        mean_power_w: 0.0,
        saturated_fraction: 0.0,
        trace: Trace::default(),
    };
    match simulate::<4>(&sim, &mut probe) {
        Ok(s) => Ok(RunMetrics {
            max_cross_axis_deg: probe.max_cross,
            max_commanded_deg: probe.max_cmd,
            final_commanded_deg: probe.last_cmd,
            max_abs_yaw_deg: s.max_abs_yaw_deg,
            max_abs_omega_r: s.max_abs_omega_r,
            energy_j: s.energy_j,
            mean_power_w: s.mean_power_w,
            saturated_fraction: s.saturated_fraction,
            trace: probe.trace,
            ..base
        }),
        Err(e @ Error::Diverged { .. }) => Ok(RunMetrics {
            diverged: Some(e.to_string()),
            trace: probe.trace,
            ..base
        }),
        Err(e) => Err(e),
    }
}

/// The job list without duplicates: a job asked for twice (a sweep point that is
/// also a combination, or a J_r = 0 counterfactual shared by variants that differ
/// only in J_r-borne terms) runs once.
#[derive(Debug, Default)]
struct JobList {
    jobs: Vec<Job>,
    index: std::collections::HashMap<[u64; 9], usize>,
}

impl JobList {
    /// Adds `job` (or finds its twin) and returns its index.
    fn add(&mut self, mut job: Job) -> usize {
        let v = &mut job.variant;
        if v.jr == 0.0 {
            // With J_r = 0 the c9 and gyroscopic terms are identically zero.
            v.c9 = false;
            v.gyroscopic = true;
        }
        if v.derivative == DerivativeMode::Measurement {
            // N only filters the derivative on error.
            v.filter_n = Variant::baseline().filter_n;
        }
        let key = [
            u64::from(v.model == Model::Reference),
            u64::from(v.derivative == DerivativeMode::Error),
            v.filter_n.to_bits(),
            u64::from(v.limits),
            u64::from(v.c9),
            u64::from(v.gyroscopic),
            v.jr.to_bits(),
            job.frame as u64,
            job.scenario as u64,
        ];
        if let Some(&i) = self.index.get(&key) {
            self.jobs[i].trace |= job.trace;
            return i;
        }
        self.jobs.push(job);
        self.index.insert(key, self.jobs.len() - 1);
        self.jobs.len() - 1
    }
}

/// The runs of one variant.
#[derive(Debug, Clone)]
pub struct VariantRuns {
    /// The variant.
    pub variant: Variant,
    /// Its runs.
    pub runs: Vec<RunMetrics>,
}

impl VariantRuns {
    /// The run of `frame` and `scenario` (with J_r = 0 when `decoupled`).
    fn get(&self, frame: Frame, scenario: ScenarioKind, decoupled: bool) -> Option<&RunMetrics> {
        self.runs.iter().find(|r| {
            r.frame == frame.name() && r.scenario == scenario.name() && (r.jr == 0.0) == decoupled
        })
    }

    fn run(&self, frame: Frame, scenario: ScenarioKind, decoupled: bool) -> Result<&RunMetrics> {
        self.get(frame, scenario, decoupled)
            .ok_or_else(|| Error::Config {
                path: "audit".into(),
                message: format!(
                    "internal: no {} {} run{} in this variant",
                    frame.name(),
                    scenario.name(),
                    if decoupled { " with J_r = 0" } else { "" }
                ),
            })
    }
}

/// The jobs of one variant: every scenario of `scenarios` for both frames, and the
/// J_r = 0 counterfactual of C2.
fn variant_jobs(v: &Variant, scenarios: &[ScenarioKind], trace: bool) -> Vec<Job> {
    let mut jobs = Vec::new();
    for &frame in &Frame::QUADS {
        for &scenario in scenarios {
            jobs.push(Job {
                variant: *v,
                frame,
                scenario,
                trace,
            });
        }
        for &scenario in &COUNTERFACTUAL_SCENARIOS {
            jobs.push(Job {
                variant: Variant { jr: 0.0, ..*v },
                frame,
                scenario,
                trace: false,
            });
        }
    }
    jobs
}

// ---------------------------------------------------------------------------
// Claims
// ---------------------------------------------------------------------------

/// A claim's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimVerdict {
    /// The claim holds.
    Holds,
    /// The claim holds only under the conditions stated with it.
    HoldsOnlyUnderStatedConditions,
    /// The claim does not hold.
    DoesNotHold,
}

impl ClaimVerdict {
    /// Text for tables.
    pub fn text(self) -> &'static str {
        match self {
            ClaimVerdict::Holds => "holds",
            ClaimVerdict::HoldsOnlyUnderStatedConditions => "holds only under stated conditions",
            ClaimVerdict::DoesNotHold => "does not hold",
        }
    }

    /// Short text for wide tables.
    pub fn short(self) -> &'static str {
        match self {
            ClaimVerdict::Holds => "holds",
            ClaimVerdict::HoldsOnlyUnderStatedConditions => "partly",
            ClaimVerdict::DoesNotHold => "no",
        }
    }
}

/// The claims of spec §8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClaimId {
    /// Plus makes a yaw moment for roll/pitch commands; cross decouples.
    C1,
    /// Plus shows considerable cross-axis instability caused by Ω_r, small in cross.
    C2,
    /// Both frames use the same energy in every manoeuvre.
    C3,
    /// Both take the paper's hover power (Fig. 17) at hover.
    C4,
    /// Vertical drag equal; horizontal drag larger for plus, which needs more energy.
    C5,
    /// The same PID serves both frames.
    C6,
    /// Cross more stable in manoeuvres due to the absence of Ω_r.
    C7,
}

impl ClaimId {
    /// Every claim.
    pub const ALL: [ClaimId; 7] = [
        ClaimId::C1,
        ClaimId::C2,
        ClaimId::C3,
        ClaimId::C4,
        ClaimId::C5,
        ClaimId::C6,
        ClaimId::C7,
    ];

    /// The claims that depend on J_r and the controller (the sweep's).
    pub const SWEPT: [ClaimId; 4] = [ClaimId::C1, ClaimId::C2, ClaimId::C6, ClaimId::C7];

    /// "C1".."C7".
    pub fn name(self) -> &'static str {
        match self {
            ClaimId::C1 => "C1",
            ClaimId::C2 => "C2",
            ClaimId::C3 => "C3",
            ClaimId::C4 => "C4",
            ClaimId::C5 => "C5",
            ClaimId::C6 => "C6",
            ClaimId::C7 => "C7",
        }
    }

    /// The claim as the paper states it (spec §8).
    pub fn statement(self) -> String {
        String::from(match self {
            ClaimId::C1 => {
                "The plus frame makes a yaw moment when given a roll or pitch command; the cross frame decouples roll and pitch from yaw."
            }
            ClaimId::C2 => {
                "The plus frame shows considerable cross-axis instability when rolling or pitching, caused by Ω_r, which is small in the cross frame."
            }
            ClaimId::C3 => "Both frames consume the same energy, in every manoeuvre.",
            ClaimId::C4 => {
                return format!(
                    "At hover both frames take {} W.",
                    misprints::PAPER_HOVER_POWER_W
                );
            }
            ClaimId::C5 => {
                "Vertical drag is equal; horizontal drag is larger for the plus frame, which then needs more energy in translation."
            }
            ClaimId::C6 => "The same PID serves both frames, since only the mixer differs.",
            ClaimId::C7 => {
                "The cross frame is more stable in manoeuvres \"due to the absence of residual rotational velocity\"."
            }
        })
    }

    /// How the audit tests it.
    pub fn test(self) -> String {
        match self {
            ClaimId::C1 => format!(
                "roll45 and pitch45, both frames: the largest yaw angle |ψ|; the plus frame must reach {CROSS_AXIS_THRESHOLD_DEG}° in both manoeuvres and the cross frame stay below it. The mixer's static yaw moment per unit roll/pitch command is computed as well."
            ),
            ClaimId::C2 => format!(
                "roll45 and pitch45, both frames: the largest cross-axis angle (plus must reach {CROSS_AXIS_THRESHOLD_DEG}°, cross stay below it), the largest |Ω_r| (cross at most {OMEGA_R_SMALL_FRACTION} × plus), and the same runs with J_r = 0 (Ω_r decoupled): at least {CAUSE_FRACTION} of the plus frame's cross-axis angle must vanish."
            ),
            ClaimId::C3 => format!(
                "every scenario (hover, roll45, pitch45, yaw45, diag45, forward, forward-diag), both frames: |E_plus − E_cross| / E_cross at most {ENERGY_EQUAL_RELATIVE}."
            ),
            ClaimId::C4 => format!(
                "hover, both frames: the mean shaft power within {} of the paper's {} W.",
                misprints::POWER_RELATIVE_TOLERANCE,
                misprints::PAPER_HOVER_POWER_W
            ),
            ClaimId::C5 => format!(
                "Table 1's drag constants (K_dz equal, K_dx and K_dy larger for plus) and the energy of level flight along body x and along the diagonal: plus above cross by more than {ENERGY_ROUND_OFF_RELATIVE} (relative)."
            ),
            ClaimId::C6 => format!(
                "every 45° step, both frames, Table 3's gains for both: no divergence, final commanded angle within {TRACKING_TOLERANCE_FRACTION} of the step, and the two frames' responses alike: largest and final commanded angles and largest cross-axis angles within {CROSS_AXIS_THRESHOLD_DEG}° of each other."
            ),
            ClaimId::C7 => format!(
                "roll45, pitch45, diag45 and yaw45, both frames: the cross frame is more stable when its largest cross-axis angle is at least {CROSS_AXIS_THRESHOLD_DEG}° below the plus frame's, and Ω_r is absent when |Ω_r| stays below {OMEGA_R_ABSENT_FRACTION} Ω_h. Holds when the cross frame is more stable somewhere, never less stable, and has no Ω_r in any manoeuvre."
            ),
        }
    }
}

/// A named number with its unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Number {
    /// What it is.
    pub name: String,
    /// Its value.
    pub value: f64,
    /// Its unit ("1" for a pure number).
    pub unit: String,
}

fn num(name: impl Into<String>, value: f64, unit: &str) -> Number {
    Number {
        name: name.into(),
        value,
        unit: unit.into(),
    }
}

/// A claim's verdict under one variant, with the deciding numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimOutcome {
    /// The verdict.
    pub verdict: ClaimVerdict,
    /// The deciding numbers; the first is the headline.
    pub numbers: Vec<Number>,
    /// Which parts held and which did not.
    pub note: String,
}

/// What the claim checks need beyond the runs.
#[derive(Debug, Clone)]
struct Context {
    omega_h: f64,
    plus: Params,
    cross: Params,
}

fn verdict_of(all: bool, any: bool) -> ClaimVerdict {
    if all {
        ClaimVerdict::Holds
    } else if any {
        ClaimVerdict::HoldsOnlyUnderStatedConditions
    } else {
        ClaimVerdict::DoesNotHold
    }
}

fn diverged_outcome(runs: &[&RunMetrics]) -> Option<ClaimOutcome> {
    let bad: Vec<String> = runs
        .iter()
        .filter(|r| !r.ok())
        .map(|r| {
            format!(
                "{} {}: {}",
                r.frame,
                r.scenario,
                r.diverged.clone().unwrap_or_default()
            )
        })
        .collect();
    if bad.is_empty() {
        None
    } else {
        Some(ClaimOutcome {
            verdict: ClaimVerdict::DoesNotHold,
            numbers: vec![num("diverged runs", bad.len() as f64, "1")],
            note: format!("diverged: {}", bad.join("; ")),
        })
    }
}

fn yaw_of(r: &RunMetrics) -> f64 {
    r.max_abs_yaw_deg
}

fn evaluate(claim: ClaimId, vr: &VariantRuns, ctx: &Context) -> Result<ClaimOutcome> {
    use ScenarioKind::*;
    let (p, x) = (Frame::Plus, Frame::Cross);
    let thr = CROSS_AXIS_THRESHOLD_DEG;
    Ok(match claim {
        ClaimId::C1 => {
            let runs = [
                vr.run(p, Roll45, false)?,
                vr.run(p, Pitch45, false)?,
                vr.run(x, Roll45, false)?,
                vr.run(x, Pitch45, false)?,
            ];
            if let Some(o) = diverged_outcome(&runs) {
                return Ok(o);
            }
            let yaw: Vec<f64> = runs.iter().map(|r| yaw_of(r)).collect();
            let plus_ok = [yaw[0] >= thr, yaw[1] >= thr];
            let cross_ok = [yaw[2] < thr, yaw[3] < thr];
            let all = plus_ok.iter().chain(&cross_ok).all(|&b| b);
            let any_plus = plus_ok.iter().any(|&b| b);
            ClaimOutcome {
                verdict: verdict_of(all, any_plus && cross_ok.iter().any(|&b| b)),
                numbers: vec![
                    num(
                        "plus: largest |ψ| in roll45/pitch45",
                        yaw[0].max(yaw[1]),
                        "deg",
                    ),
                    num(
                        "cross: largest |ψ| in roll45/pitch45",
                        yaw[2].max(yaw[3]),
                        "deg",
                    ),
                    num(
                        "plus: largest |Ω_r| in roll45/pitch45",
                        runs[0].max_abs_omega_r.max(runs[1].max_abs_omega_r),
                        "rad/s",
                    ),
                    num(
                        "largest saturated fraction",
                        runs.iter()
                            .fold(0.0_f64, |m, r| m.max(r.saturated_fraction)),
                        "1",
                    ),
                ],
                note: format!(
                    "plus yaw {:.3}° (roll45), {:.3}° (pitch45); cross yaw {:.3}°, {:.3}°",
                    yaw[0], yaw[1], yaw[2], yaw[3]
                ),
            }
        }
        ClaimId::C2 => {
            let runs = [
                vr.run(p, Roll45, false)?,
                vr.run(p, Pitch45, false)?,
                vr.run(x, Roll45, false)?,
                vr.run(x, Pitch45, false)?,
            ];
            let cf = [vr.run(p, Roll45, true)?, vr.run(p, Pitch45, true)?];
            if let Some(o) = diverged_outcome(&[runs[0], runs[1], runs[2], runs[3], cf[0], cf[1]]) {
                return Ok(o);
            }
            let plus_cross = runs[0].max_cross_axis_deg.max(runs[1].max_cross_axis_deg);
            let cross_cross = runs[2].max_cross_axis_deg.max(runs[3].max_cross_axis_deg);
            let plus_wr = runs[0].max_abs_omega_r.max(runs[1].max_abs_omega_r);
            let cross_wr = runs[2].max_abs_omega_r.max(runs[3].max_abs_omega_r);
            let cf_cross = cf[0].max_cross_axis_deg.max(cf[1].max_cross_axis_deg);
            let caused = if plus_cross > 0.0 {
                1.0 - cf_cross / plus_cross
            } else {
                0.0
            };
            let considerable = plus_cross >= thr;
            let cross_calm = cross_cross < thr;
            let small_wr = cross_wr <= OMEGA_R_SMALL_FRACTION * plus_wr;
            let by_wr = caused >= CAUSE_FRACTION;
            ClaimOutcome {
                verdict: verdict_of(
                    considerable && cross_calm && small_wr && by_wr,
                    considerable && (cross_calm || by_wr),
                ),
                numbers: vec![
                    num("plus: largest cross-axis angle", plus_cross, "deg"),
                    num("cross: largest cross-axis angle", cross_cross, "deg"),
                    num("plus: largest |Ω_r|", plus_wr, "rad/s"),
                    num("cross: largest |Ω_r|", cross_wr, "rad/s"),
                    num("plus: cross-axis angle with J_r = 0", cf_cross, "deg"),
                    num(
                        "largest saturated fraction",
                        runs.iter()
                            .fold(0.0_f64, |m, r| m.max(r.saturated_fraction)),
                        "1",
                    ),
                ],
                note: format!(
                    "considerable in plus: {}; calm in cross: {}; Ω_r small in cross: {}; caused by Ω_r ({:.0} % vanishes with J_r = 0): {}",
                    yes(considerable),
                    yes(cross_calm),
                    yes(small_wr),
                    100.0 * caused,
                    yes(by_wr)
                ),
            }
        }
        ClaimId::C3 => {
            let mut rel_max = 0.0_f64;
            let mut worst = String::new();
            let mut worst_dj = 0.0;
            let mut equal = Vec::new();
            let mut unequal = Vec::new();
            for s in ScenarioKind::ALL {
                let (a, b) = (vr.run(p, s, false)?, vr.run(x, s, false)?);
                if let Some(o) = diverged_outcome(&[a, b]) {
                    return Ok(o);
                }
                let dj = a.energy_j - b.energy_j;
                let rel = dj.abs() / b.energy_j.abs().max(f64::MIN_POSITIVE);
                if rel >= rel_max {
                    rel_max = rel;
                    worst = s.name().into();
                    worst_dj = dj;
                }
                if rel <= ENERGY_EQUAL_RELATIVE {
                    equal.push(s.name());
                } else {
                    unequal.push(s.name());
                }
            }
            let roll = vr.run(p, Roll45, false)?;
            ClaimOutcome {
                verdict: verdict_of(unequal.is_empty(), !equal.is_empty()),
                numbers: vec![
                    num(
                        format!("largest |E_plus − E_cross| / E_cross ({worst})"),
                        rel_max,
                        "1",
                    ),
                    num(format!("E_plus − E_cross ({worst})"), worst_dj, "J"),
                    num("plus: energy in roll45", roll.energy_j, "J"),
                ],
                note: if unequal.is_empty() {
                    format!("equal within {ENERGY_EQUAL_RELATIVE} in every scenario")
                } else {
                    format!(
                        "equal in {}; different in {}",
                        equal.join(", "),
                        unequal.join(", ")
                    )
                },
            }
        }
        ClaimId::C4 => {
            let (a, b) = (vr.run(p, Hover, false)?, vr.run(x, Hover, false)?);
            if let Some(o) = diverged_outcome(&[a, b]) {
                return Ok(o);
            }
            let paper = misprints::PAPER_HOVER_POWER_W;
            let close = |w: f64| ((w - paper) / paper).abs() <= misprints::POWER_RELATIVE_TOLERANCE;
            ClaimOutcome {
                verdict: verdict_of(close(a.mean_power_w) && close(b.mean_power_w), false),
                numbers: vec![
                    num("plus: mean hover power", a.mean_power_w, "W"),
                    num("cross: mean hover power", b.mean_power_w, "W"),
                    num("paper (Fig. 17)", paper, "W"),
                ],
                note: format!(
                    "hover power {:.1} W (plus), {:.1} W (cross) against the paper's {paper} W",
                    a.mean_power_w, b.mean_power_w
                ),
            }
        }
        ClaimId::C5 => {
            let (dp, dc) = (ctx.plus.drag, ctx.cross.drag);
            let vertical_equal = dp[2] == dc[2];
            let horizontal_larger = dp[0] > dc[0] && dp[1] > dc[1];
            let mut more = Vec::new();
            let mut numbers = vec![
                num("K_dx plus / K_dx cross", dp[0] / dc[0], "1"),
                num("K_dz plus − K_dz cross", dp[2] - dc[2], "kg/m"),
            ];
            for s in [Forward, ForwardDiag] {
                let (a, b) = (vr.run(p, s, false)?, vr.run(x, s, false)?);
                if let Some(o) = diverged_outcome(&[a, b]) {
                    return Ok(o);
                }
                let dj = a.energy_j - b.energy_j;
                more.push(dj > ENERGY_ROUND_OFF_RELATIVE * b.energy_j);
                numbers.push(num(format!("E_plus − E_cross ({})", s.name()), dj, "J"));
                numbers.push(num(
                    format!("(E_plus − E_cross) / E_cross ({})", s.name()),
                    dj / b.energy_j,
                    "1",
                ));
            }
            let all = vertical_equal && horizontal_larger && more.iter().all(|&b| b);
            ClaimOutcome {
                verdict: verdict_of(all, vertical_equal && horizontal_larger),
                numbers,
                note: format!(
                    "K_dz equal: {}; K_dx, K_dy larger for plus: {} (Table 1 inputs); plus needs more energy along x: {}, along the diagonal: {}",
                    yes(vertical_equal),
                    yes(horizontal_larger),
                    yes(more[0]),
                    yes(more[1])
                ),
            }
        }
        ClaimId::C6 => {
            let mut runs = Vec::new();
            for s in STEP_SCENARIOS {
                runs.push((s, vr.run(p, s, false)?, vr.run(x, s, false)?));
            }
            let flat: Vec<&RunMetrics> = runs.iter().flat_map(|(_, a, b)| [*a, *b]).collect();
            if let Some(o) = diverged_outcome(&flat) {
                return Ok(o);
            }
            let mut worst_track = 0.0_f64;
            let mut worst_diff = 0.0_f64;
            let mut untracked = Vec::new();
            let mut different = Vec::new();
            for (s, a, b) in &runs {
                for r in [a, b] {
                    let err = (r.final_commanded_deg - r.step_deg).abs() / r.step_deg;
                    worst_track = worst_track.max(err);
                    if err > TRACKING_TOLERANCE_FRACTION {
                        untracked.push(format!("{} {}", r.frame, s.name()));
                    }
                }
                let diff = (a.max_commanded_deg - b.max_commanded_deg)
                    .abs()
                    .max((a.final_commanded_deg - b.final_commanded_deg).abs())
                    .max((a.max_cross_axis_deg - b.max_cross_axis_deg).abs());
                worst_diff = worst_diff.max(diff);
                if diff >= thr {
                    different.push(s.name().to_string());
                }
            }
            ClaimOutcome {
                verdict: verdict_of(
                    untracked.is_empty() && different.is_empty(),
                    untracked.is_empty(),
                ),
                numbers: vec![
                    num(
                        "largest plus-minus-cross response difference",
                        worst_diff,
                        "deg",
                    ),
                    num("largest final tracking error / step", worst_track, "1"),
                    num(
                        "largest saturated fraction",
                        flat.iter()
                            .fold(0.0_f64, |m, r| m.max(r.saturated_fraction)),
                        "1",
                    ),
                ],
                note: format!(
                    "tracks in every step: {}{}; responses alike: {}{}",
                    yes(untracked.is_empty()),
                    if untracked.is_empty() {
                        String::new()
                    } else {
                        format!(" (not: {})", untracked.join(", "))
                    },
                    yes(different.is_empty()),
                    if different.is_empty() {
                        String::new()
                    } else {
                        format!(" (differ in {})", different.join(", "))
                    }
                ),
            }
        }
        ClaimId::C7 => {
            let mut better = Vec::new();
            let mut worse = Vec::new();
            let mut omega_r_present = Vec::new();
            let mut best_margin = f64::NEG_INFINITY;
            let mut worst_margin = f64::INFINITY;
            let mut cross_wr_max = 0.0_f64;
            let absent = OMEGA_R_ABSENT_FRACTION * ctx.omega_h;
            for s in [Roll45, Pitch45, Diag45, Yaw45] {
                let (a, b) = (vr.run(p, s, false)?, vr.run(x, s, false)?);
                if let Some(o) = diverged_outcome(&[a, b]) {
                    return Ok(o);
                }
                let margin = a.max_cross_axis_deg - b.max_cross_axis_deg;
                best_margin = best_margin.max(margin);
                worst_margin = worst_margin.min(margin);
                if margin >= thr {
                    better.push(s.name());
                } else if margin <= -thr {
                    worse.push(s.name());
                }
                cross_wr_max = cross_wr_max.max(b.max_abs_omega_r);
                if b.max_abs_omega_r > absent {
                    omega_r_present.push(s.name());
                }
            }
            ClaimOutcome {
                verdict: verdict_of(
                    !better.is_empty() && worse.is_empty() && omega_r_present.is_empty(),
                    !better.is_empty(),
                ),
                numbers: vec![
                    num(
                        "largest (plus − cross) cross-axis angle",
                        best_margin,
                        "deg",
                    ),
                    num(
                        "smallest (plus − cross) cross-axis angle",
                        worst_margin,
                        "deg",
                    ),
                    num(
                        "cross: largest |Ω_r| over the manoeuvres",
                        cross_wr_max,
                        "rad/s",
                    ),
                ],
                note: format!(
                    "cross more stable in: {}; less stable in: {}; cross has Ω_r in: {}",
                    list_or_none(&better),
                    list_or_none(&worse),
                    list_or_none(&omega_r_present)
                ),
            }
        }
    })
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

fn list_or_none(v: &[&str]) -> String {
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

/// The smallest description of the combinations `set` (indices into `settings`) as
/// an "or" of "and"s of choice values: every conjunction of choice values whose
/// matching combinations all lie in `set` is a candidate; a greedy cover picks the
/// candidate covering most uncovered combinations (ties: fewer literals, then the
/// enumeration order), so the result is deterministic and exact (it matches `set`
/// and nothing else).
/// A conjunction of choice values: (index into [`CHOICES`], value).
type Term = Vec<(usize, String)>;

fn cover(settings: &[[String; 6]], set: &[usize]) -> Vec<Term> {
    let n = settings.len();
    let inside: Vec<bool> = (0..n).map(|i| set.contains(&i)).collect();
    let mut values: Vec<Vec<String>> = vec![Vec::new(); CHOICES.len()];
    for s in settings {
        for (c, v) in s.iter().enumerate() {
            if !values[c].contains(v) {
                values[c].push(v.clone());
            }
        }
    }
    // Every conjunction: per choice, no literal or one of its values.
    let mut candidates: Vec<(Term, Vec<usize>)> = Vec::new();
    let mut term: Vec<Option<usize>> = vec![None; CHOICES.len()];
    loop {
        let lits: Term = term
            .iter()
            .enumerate()
            .filter_map(|(c, v)| v.map(|k| (c, values[c][k].clone())))
            .collect();
        let matched: Vec<usize> = (0..n)
            .filter(|&i| lits.iter().all(|(c, v)| &settings[i][*c] == v))
            .collect();
        if !matched.is_empty() && matched.iter().all(|&i| inside[i]) {
            candidates.push((lits, matched));
        }
        // Next assignment (odometer).
        let mut c = 0;
        loop {
            if c == term.len() {
                break;
            }
            term[c] = match term[c] {
                None if !values[c].is_empty() => Some(0),
                Some(k) if k + 1 < values[c].len() => Some(k + 1),
                _ => None,
            };
            if term[c].is_some() {
                break;
            }
            c += 1;
        }
        if c == term.len() {
            break;
        }
    }
    let mut uncovered: Vec<bool> = inside.clone();
    let mut out = Vec::new();
    while uncovered.iter().any(|&u| u) {
        let best = candidates
            .iter()
            .map(|(lits, m)| {
                (
                    m.iter().filter(|&&i| uncovered[i]).count(),
                    lits.len(),
                    lits,
                    m,
                )
            })
            .filter(|(gain, ..)| *gain > 0)
            .fold(
                None::<(usize, usize, &Term, &Vec<usize>)>,
                |acc, x| match acc {
                    Some(a) if a.0 > x.0 || (a.0 == x.0 && a.1 <= x.1) => Some(a),
                    _ => Some(x),
                },
            );
        let Some((_, _, lits, m)) = best else { break };
        for &i in m {
            uncovered[i] = false;
        }
        out.push(lits.clone());
    }
    out
}

/// The conditions under which a claim holds, from its verdicts over the factorial:
/// the overall verdict and the exact set of combinations where it holds (or, when it
/// never holds fully, holds in part), as an "or" of "and"s of choice values.
pub fn conditions(variants: &[Variant], outcomes: &[ClaimVerdict]) -> (ClaimVerdict, String) {
    let n = outcomes.len();
    let holds: Vec<usize> = (0..n)
        .filter(|&i| outcomes[i] == ClaimVerdict::Holds)
        .collect();
    let partly: Vec<usize> = (0..n)
        .filter(|&i| outcomes[i] == ClaimVerdict::HoldsOnlyUnderStatedConditions)
        .collect();
    if holds.len() == n {
        return (
            ClaimVerdict::Holds,
            format!("holds in all {n} combinations"),
        );
    }
    if holds.is_empty() && partly.is_empty() {
        return (
            ClaimVerdict::DoesNotHold,
            format!("does not hold in any of the {n} combinations"),
        );
    }
    let set = if holds.is_empty() { &partly } else { &holds };
    let settings: Vec<[String; 6]> = variants.iter().map(Variant::settings).collect();
    let terms = cover(&settings, set);
    let described: Vec<String> = terms
        .iter()
        .map(|t| {
            let lits: Vec<String> = t
                .iter()
                .map(|&(c, ref v)| format!("{} = {v}", CHOICES[c]))
                .collect();
            if terms.len() > 1 && lits.len() > 1 {
                format!("({})", lits.join(" and "))
            } else {
                lits.join(" and ")
            }
        })
        .collect();
    let text = if holds.is_empty() {
        format!(
            "holds in part in {} of {n} combinations (fully in none), exactly when {}",
            partly.len(),
            described.join(" or ")
        )
    } else {
        format!(
            "holds fully in {} of {n} combinations{}, exactly when {}",
            holds.len(),
            if partly.is_empty() {
                String::new()
            } else {
                format!(" (in part in {} more)", partly.len())
            },
            described.join(" or ")
        )
    };
    (ClaimVerdict::HoldsOnlyUnderStatedConditions, text)
}

/// A claim's report: overall verdict and the evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimReport {
    /// "C1".."C7".
    pub id: String,
    /// The claim as the paper states it.
    pub statement: String,
    /// How the audit tests it.
    pub test: String,
    /// Verdict over every combination.
    pub verdict: ClaimVerdict,
    /// The conditions under which it holds.
    pub conditions: String,
    /// The outcome under the baseline.
    pub baseline: ClaimOutcome,
    /// The outcome with one choice flipped from the baseline, by choice name.
    pub one_at_a_time: Vec<(String, ClaimOutcome)>,
    /// The outcome under every combination, in the order of [`AuditReport::variants`].
    pub combinations: Vec<ClaimOutcome>,
    /// What the paper says against what the model shows, and why.
    pub discussion: String,
}

// ---------------------------------------------------------------------------
// Hover power
// ---------------------------------------------------------------------------

/// Hover power of one frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverFrame {
    /// Frame name.
    pub frame: String,
    /// Hover rotor speed from the mixer, rad/s.
    pub omega_h: f64,
    /// Σ K_h Ω_h³ at the mixer's hover, W.
    pub power_w: f64,
    /// Mean power of the simulated 10-s hover (baseline), W.
    pub simulated_w: f64,
}

/// One single-parameter change that gives the paper's hover power.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerFix {
    /// Parameter name.
    pub parameter: String,
    /// Table 1's value.
    pub table_value: f64,
    /// The value that gives the paper's hover power.
    pub needed_value: f64,
    /// Unit.
    pub unit: String,
    /// Hover power recomputed with the changed parameter (mixer and plant), W.
    pub check_w: f64,
}

/// Hover power section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverPower {
    /// Both frames.
    pub frames: Vec<HoverFrame>,
    /// The paper's value (Fig. 17), W.
    pub paper_w: f64,
    /// K_h, K_f or m alone changed to give the paper's value.
    pub fixes: Vec<PowerFix>,
    /// Rotor diameter of the momentum-theory check, m ([`misprints::PROP_DIAMETER_M`]).
    pub diameter_m: f64,
    /// Ideal hover power at that diameter, W.
    pub ideal_w: f64,
    /// Figure of merit P_ideal / P_h.
    pub figure_of_merit: f64,
    /// Largest diameter that fits the frame (adjacent rotors √2 L apart), m.
    pub max_diameter_m: f64,
    /// Figure of merit at that diameter.
    pub figure_of_merit_max_diameter: f64,
    /// Figure of merit implied with the paper's hover power at the stated diameter.
    pub figure_of_merit_paper_power: f64,
}

fn hover_power_of(frame: Frame, params: &Params) -> Result<(f64, f64)> {
    let g = frame.geometry::<4>(params.arm_length)?;
    let mixer = Mixer::new(&g, params)?;
    let speeds = mixer.hover().map(crate::mixer::signed_sqrt);
    let plant = crate::dynamics::Plant::new(*params, &g, crate::dynamics::ModelOptions::PAPER);
    Ok((speeds[0], plant.power(&speeds)))
}

fn hover_power(simulated: [f64; 2]) -> Result<HoverPower> {
    let paper = misprints::PAPER_HOVER_POWER_W;
    let mut frames = Vec::new();
    for (i, frame) in Frame::QUADS.into_iter().enumerate() {
        let (omega_h, power_w) = hover_power_of(frame, &frame.paper_params())?;
        frames.push(HoverFrame {
            frame: frame.name().into(),
            omega_h,
            power_w,
            simulated_w: simulated[i],
        });
    }
    let base = Params::paper_plus();
    let p0 = frames[0].power_w;
    // P_h = 4 K_h (m g / 4 K_f)^{3/2} (Eq 47 at the hover trim): P ∝ K_h K_f^{-3/2} m^{3/2}.
    let kh = base.kh * paper / p0;
    let kf = base.kf * (p0 / paper).powf(2.0 / 3.0);
    let mass = base.mass * (paper / p0).powf(2.0 / 3.0);
    let mut fixes = Vec::new();
    for (name, table, needed, unit, params) in [
        ("K_h", base.kh, kh, "N·m·s²", base.with(|s| s.kh = kh)?),
        ("K_f", base.kf, kf, "N·s²", base.with(|s| s.kf = kf)?),
        ("m", base.mass, mass, "kg", base.with(|s| s.mass = mass)?),
    ] {
        let (_, check_w) = hover_power_of(Frame::Plus, &params)?;
        fixes.push(PowerFix {
            parameter: name.into(),
            table_value: table,
            needed_value: needed,
            unit: unit.into(),
            check_w,
        });
    }
    let weight = base.weight();
    let d = misprints::PROP_DIAMETER_M;
    let ideal = misprints::ideal_hover_power(weight, 4.0, d, misprints::AIR_DENSITY);
    let d_max = std::f64::consts::SQRT_2 * base.arm_length;
    let ideal_max = misprints::ideal_hover_power(weight, 4.0, d_max, misprints::AIR_DENSITY);
    Ok(HoverPower {
        frames,
        paper_w: paper,
        fixes,
        diameter_m: d,
        ideal_w: ideal,
        figure_of_merit: ideal / p0,
        max_diameter_m: d_max,
        figure_of_merit_max_diameter: ideal_max / p0,
        figure_of_merit_paper_power: ideal / paper,
    })
}

// ---------------------------------------------------------------------------
// Sensitivity
// ---------------------------------------------------------------------------

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The swept parameter's value.
    pub value: f64,
    /// Verdict per claim of [`ClaimId::SWEPT`], in that order.
    pub verdicts: Vec<ClaimVerdict>,
    /// Plus frame: largest cross-axis angle over roll45/pitch45, degrees.
    pub plus_cross_axis_deg: f64,
    /// Plus frame: largest |ψ| over roll45/pitch45, degrees.
    pub plus_yaw_deg: f64,
    /// Plus frame: largest |Ω_r| over roll45/pitch45, rad/s.
    pub plus_omega_r: f64,
}

/// One sweep: a parameter varied with the other choices fixed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSeries {
    /// The fixed choices.
    pub fixed: String,
    /// The swept parameter with its unit.
    pub parameter: String,
    /// The points in increasing order.
    pub points: Vec<SweepPoint>,
    /// Where a verdict changes between neighbouring points.
    pub changes: Vec<String>,
}

fn sweep_series_variants(cfg: &AuditConfig) -> Vec<(String, String, Vec<Variant>)> {
    let b = Variant::baseline();
    let mut out = Vec::new();
    for derivative in [DerivativeMode::Measurement, DerivativeMode::Error] {
        for c9 in [false, true] {
            for limits in [true, false] {
                let v = Variant {
                    derivative,
                    c9,
                    limits,
                    ..b
                };
                let s = v.settings();
                out.push((
                    format!(
                        "{} model, derivative on {}, limits {}, c9 {}, gyroscopic {}",
                        s[0], s[1], s[2], s[3], s[4]
                    ),
                    "J_r (kg·m²)".to_string(),
                    cfg.jr_sweep.iter().map(|&jr| Variant { jr, ..v }).collect(),
                ));
            }
        }
    }
    for c9 in [false, true] {
        for limits in [true, false] {
            let v = Variant {
                derivative: DerivativeMode::Error,
                c9,
                limits,
                ..b
            };
            let s = v.settings();
            out.push((
                format!(
                    "{} model, derivative on error, limits {}, c9 {}, gyroscopic {}, Jr {} kg·m²",
                    s[0], s[2], s[3], s[4], s[5]
                ),
                "derivative filter N (1/s)".to_string(),
                cfg.n_sweep
                    .iter()
                    .map(|&filter_n| Variant { filter_n, ..v })
                    .collect(),
            ));
        }
    }
    out
}

// ---------------------------------------------------------------------------
// The report
// ---------------------------------------------------------------------------

/// One row of the summary table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryRow {
    /// Claim id.
    pub id: String,
    /// Overall verdict.
    pub verdict: ClaimVerdict,
    /// Headline number at the baseline, formatted.
    pub deciding: String,
    /// The headline number's largest value over the combinations, formatted, with
    /// the combination's number (1-based, as in the combination table).
    pub extreme: String,
    /// Conditions.
    pub conditions: String,
}

/// A unit check of a printed equation, for the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnitReport {
    /// Equation.
    pub equation: String,
    /// What it is.
    pub description: String,
    /// Unit of the left side.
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
    /// The summary table.
    pub summary: Vec<SummaryRow>,
    /// The combinations, by their settings in the order of [`CHOICES`].
    pub variants: Vec<[String; 6]>,
    /// The claims.
    pub claims: Vec<ClaimReport>,
    /// The hover power.
    pub hover_power: HoverPower,
    /// The sensitivity sweeps.
    pub sensitivity: Vec<SweepSeries>,
    /// The misprint checks E1..En.
    pub misprints: Vec<Misprint>,
    /// The unit checks.
    pub units: Vec<UnitReport>,
    /// The mixer's yaw moment per unit roll and pitch command, both frames (c9 aside,
    /// the only source of a yaw moment from a tilt command).
    pub mixer_yaw_per_tilt: Vec<Number>,
    /// The parameters that differ between the two frames' Table 1–2 sets.
    pub frame_parameter_differences: Vec<String>,
    /// Number of simulations run.
    pub runs: usize,
    /// The linearisation at hover: pole tables of both frames, ranks, Ω_r sensitivity.
    pub linearisation: LinearisationSection,
    /// The figures (not serialised; rendered by [`write_outputs`]).
    #[serde(skip)]
    pub figures: Vec<Figure>,
}

/// The inputs of the misprint checks, from the crate's parameters and geometries (not
/// typed-in matrices).
pub fn paper_inputs() -> Result<PaperInputs> {
    let (p, c) = (Params::paper_plus(), Params::paper_cross());
    let bp = Frame::Plus
        .geometry::<4>(p.arm_length)?
        .effectiveness(p.kf, p.kh);
    let bc = Frame::Cross
        .geometry::<4>(c.arm_length)?
        .effectiveness(c.kf, c.kh);
    Ok(PaperInputs {
        mass: p.mass,
        gravity: p.gravity,
        arm_length: p.arm_length,
        kf: p.kf,
        kh: p.kh,
        jr: p.jr,
        inertia_plus: p.inertia,
        inertia_cross: c.inertia,
        b_plus: bp,
        b_cross: bc,
    })
}

fn unit_reports() -> Vec<UnitReport> {
    units::printed_equation_units()
        .into_iter()
        .map(|c| UnitReport {
            equation: c.id.clone(),
            description: c.description.clone(),
            lhs: c.lhs.to_string(),
            mismatches: c
                .mismatches()
                .into_iter()
                .map(|(t, d)| (t, d.to_string()))
                .collect(),
            consistent: c.consistent(),
        })
        .collect()
}

fn mixer_yaw_per_tilt() -> Result<Vec<Number>> {
    let mut out = Vec::new();
    for frame in Frame::QUADS {
        let params = frame.paper_params();
        let g = frame.geometry::<4>(params.arm_length)?;
        let mixer = Mixer::new(&g, &params)?;
        let hover = Vector4::new(params.weight(), 0.0, 0.0, 0.0);
        for (axis, u) in [("roll", Vector4::y()), ("pitch", Vector4::z())] {
            let w = mixer.mix(&(hover + u), false).applied;
            let yaw = mixer.wrench(&w)[3];
            out.push(num(
                format!("{}: yaw moment per N·m of {axis} command", frame.name()),
                yaw,
                "1",
            ));
        }
    }
    Ok(out)
}

fn frame_parameter_differences() -> Vec<String> {
    let (p, c) = (Params::paper_plus(), Params::paper_cross());
    let mut out = Vec::new();
    for (name, a, b) in [
        ("Ix", p.inertia[0], c.inertia[0]),
        ("Iy", p.inertia[1], c.inertia[1]),
        ("Iz", p.inertia[2], c.inertia[2]),
        ("Kdx", p.drag[0], c.drag[0]),
        ("Kdy", p.drag[1], c.drag[1]),
        ("Kdz", p.drag[2], c.drag[2]),
        ("m", p.mass, c.mass),
        ("L", p.arm_length, c.arm_length),
        ("Kf", p.kf, c.kf),
        ("Kh", p.kh, c.kh),
        ("Jr", p.jr, c.jr),
    ] {
        if a != b {
            out.push(format!(
                "{name}: plus {a} against cross {b} ({:+.1} %)",
                100.0 * (a - b) / b
            ));
        }
    }
    out
}

/// Runs the whole audit. `progress(done, total)` is called after each simulation
/// (from any thread).
pub fn run_audit(
    cfg: &AuditConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<AuditReport> {
    cfg.validate()?;
    let variants = Variant::factorial();
    let series = sweep_series_variants(cfg);

    // Every job, in a fixed order: the factorial (with traces), then the sweeps.
    let mut list = JobList::default();
    let mut spans = Vec::new();
    for v in &variants {
        let idx: Vec<usize> = variant_jobs(v, &ScenarioKind::ALL, true)
            .into_iter()
            .map(|j| list.add(j))
            .collect();
        spans.push(idx);
    }
    let mut sweep_spans = Vec::new();
    for (_, _, vs) in &series {
        let mut s = Vec::new();
        for v in vs {
            let idx: Vec<usize> = variant_jobs(v, &STEP_SCENARIOS, false)
                .into_iter()
                .map(|j| list.add(j))
                .collect();
            s.push(idx);
        }
        sweep_spans.push(s);
    }
    let jobs = list.jobs;
    let total = jobs.len();
    let done = AtomicUsize::new(0);
    let results: Vec<Result<RunMetrics>> = jobs
        .par_iter()
        .map(|job| {
            let r = run_job(job, cfg);
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            progress(k, total);
            r
        })
        .collect();
    let mut metrics = Vec::with_capacity(total);
    for r in results {
        metrics.push(r?);
    }
    let take = |idx: &Vec<usize>, v: Variant| VariantRuns {
        variant: v,
        runs: idx.iter().map(|&i| metrics[i].clone()).collect(),
    };
    let factorial: Vec<VariantRuns> = variants
        .iter()
        .zip(&spans)
        .map(|(v, r)| take(r, *v))
        .collect();

    let plus = Params::paper_plus();
    let ctx = Context {
        omega_h: misprints::hover_rotor_speed(plus.mass, plus.gravity, plus.kf),
        plus,
        cross: Params::paper_cross(),
    };

    // Claims.
    let mut claims = Vec::new();
    for claim in ClaimId::ALL {
        let combos: Vec<ClaimOutcome> = factorial
            .iter()
            .map(|vr| evaluate(claim, vr, &ctx))
            .collect::<Result<_>>()?;
        let verdicts: Vec<ClaimVerdict> = combos.iter().map(|o| o.verdict).collect();
        let (verdict, conditions) = conditions(&variants, &verdicts);
        let mut one = Vec::new();
        for (i, choice) in CHOICES.iter().enumerate() {
            let t = Variant::toggled(i);
            if let Some(k) = variants.iter().position(|v| *v == t) {
                one.push((format!("{choice} → {}", t.settings()[i]), combos[k].clone()));
            }
        }
        claims.push(ClaimReport {
            id: claim.name().into(),
            statement: claim.statement(),
            test: claim.test(),
            verdict,
            conditions,
            baseline: combos[0].clone(),
            one_at_a_time: one,
            combinations: combos,
            discussion: String::new(),
        });
    }

    // Sensitivity.
    let mut sensitivity = Vec::new();
    for ((fixed, parameter, vs), spans) in series.iter().zip(&sweep_spans) {
        let mut points = Vec::new();
        for (v, span) in vs.iter().zip(spans) {
            let vr = take(span, *v);
            let verdicts = ClaimId::SWEPT
                .iter()
                .map(|&c| evaluate(c, &vr, &ctx).map(|o| o.verdict))
                .collect::<Result<Vec<_>>>()?;
            let pr = [
                vr.run(Frame::Plus, ScenarioKind::Roll45, false)?,
                vr.run(Frame::Plus, ScenarioKind::Pitch45, false)?,
            ];
            points.push(SweepPoint {
                value: if parameter.starts_with("J_r") {
                    v.jr
                } else {
                    v.filter_n
                },
                verdicts,
                plus_cross_axis_deg: pr[0].max_cross_axis_deg.max(pr[1].max_cross_axis_deg),
                plus_yaw_deg: yaw_of(pr[0]).max(yaw_of(pr[1])),
                plus_omega_r: pr[0].max_abs_omega_r.max(pr[1].max_abs_omega_r),
            });
        }
        let mut changes = Vec::new();
        for w in points.windows(2) {
            for (k, c) in ClaimId::SWEPT.iter().enumerate() {
                if w[0].verdicts[k] != w[1].verdicts[k] {
                    changes.push(format!(
                        "{}: {} at {:.3e} → {} at {:.3e}",
                        c.name(),
                        w[0].verdicts[k].text(),
                        w[0].value,
                        w[1].verdicts[k].text(),
                        w[1].value
                    ));
                }
            }
        }
        sensitivity.push(SweepSeries {
            fixed: fixed.clone(),
            parameter: parameter.clone(),
            points,
            changes,
        });
    }

    let hover_sim = [
        factorial[0]
            .run(Frame::Plus, ScenarioKind::Hover, false)?
            .mean_power_w,
        factorial[0]
            .run(Frame::Cross, ScenarioKind::Hover, false)?
            .mean_power_w,
    ];
    let hover_power = hover_power(hover_sim)?;
    let mixer_yaw = mixer_yaw_per_tilt()?;
    let mut report = AuditReport {
        config: cfg.clone(),
        summary: Vec::new(),
        variants: variants.iter().map(Variant::settings).collect(),
        claims,
        hover_power,
        sensitivity,
        misprints: misprints::audit_misprints(&paper_inputs()?),
        units: unit_reports(),
        mixer_yaw_per_tilt: mixer_yaw,
        frame_parameter_differences: frame_parameter_differences(),
        runs: total,
        linearisation: linearisation_section()?,
        figures: Vec::new(),
    };
    for i in 0..report.claims.len() {
        report.claims[i].discussion = discussion(&report, i);
    }
    report.summary = report
        .claims
        .iter()
        .map(|c| SummaryRow {
            id: c.id.clone(),
            verdict: c.verdict,
            deciding: headline(&c.baseline),
            extreme: extreme(&c.combinations),
            conditions: c.conditions.clone(),
        })
        .collect();
    report.figures = figures(&factorial, &report);
    Ok(report)
}

/// The largest first number over the combinations, formatted, with its combination.
fn extreme(combos: &[ClaimOutcome]) -> String {
    let mut best: Option<(usize, &Number)> = None;
    for (k, o) in combos.iter().enumerate() {
        if let Some(n) = o.numbers.first()
            && best.is_none_or(|(_, b)| n.value > b.value)
        {
            best = Some((k, n));
        }
    }
    match best {
        Some((k, n)) => format!("{} (#{})", fmt_value(n.value, &n.unit), k + 1),
        None => "none".into(),
    }
}

/// The headline numbers of an outcome (the first two), formatted.
fn headline(o: &ClaimOutcome) -> String {
    o.numbers
        .iter()
        .take(2)
        .map(|n| format!("{} {}", n.name, fmt_value(n.value, &n.unit)))
        .collect::<Vec<_>>()
        .join("; ")
}

/// A value with its unit at a fixed precision chosen by the unit (a value that rounds
/// to zero prints without a sign).
pub fn fmt_value(v: f64, unit: &str) -> String {
    let s = match unit {
        "deg" => format!("{v:.3}°"),
        "rad/s" => format!("{v:.3} rad/s"),
        "J" => format!("{v:.2} J"),
        "W" => format!("{v:.1} W"),
        "1" => {
            if v != 0.0 && v.abs() < 1e-3 {
                format!("{v:.3e}")
            } else {
                format!("{v:.4}")
            }
        }
        other => format!("{v:.4} {other}"),
    };
    match s.strip_prefix('-') {
        Some(rest) if !rest.chars().any(|c| c.is_ascii_digit() && c != '0') => rest.to_string(),
        _ => s,
    }
}

/// The linearisation at hover (issue 4), for the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearisationSection {
    /// The section as markdown: pole tables of both frames side by side and the Ω_r
    /// sensitivity.
    pub markdown: String,
    /// ∂Ω_r/∂(u2, u3, u4) at hover per frame, rad/s per N·m.
    pub omega_r_sensitivity: Vec<Number>,
    /// Controllability and observability ranks of the closed loop per frame.
    pub ranks: Vec<Number>,
    /// Largest |Δλ| between the frames' paired closed-loop poles, 1/s.
    pub largest_pole_difference: f64,
}

/// The hover pole tables of both frames side by side (paper model, closed loop with
/// Table 3's PID, derivative on measurement) and the first-order sensitivity of Ω_r to
/// the roll, pitch and yaw commands in each frame, from [`crate::linearise`].
fn linearisation_section() -> Result<LinearisationSection> {
    use crate::linearise::{compare_frames, omega_r_sensitivity};
    let mut md = String::new();
    let mut ranks = Vec::new();
    let mut largest: f64 = 0.0;
    for model in Model::ALL {
        let cmp = compare_frames(model, true)?;
        for &(i, j) in &cmp.pairs {
            let (a, b) = (&cmp.plus.poles[i], &cmp.cross.poles[j]);
            largest = largest.max((b.real - a.real).hypot(b.imag - a.imag));
        }
        let _ = writeln!(
            md,
            "Closed-loop poles at hover, {} model (Table 3's PID, derivative on measurement); Δλ = cross − plus, poles paired by continuation in the parameters:\n\n{}",
            model.name(),
            cmp.render_markdown()
        );
        for (name, t) in [("plus", &cmp.plus), ("cross", &cmp.cross)] {
            ranks.push(num(
                format!(
                    "{name} {} closed loop: controllable rank (of {})",
                    model.name(),
                    t.controllability.states
                ),
                t.controllability.rank as f64,
                "1",
            ));
            ranks.push(num(
                format!(
                    "{name} {} closed loop: observable rank (of {})",
                    model.name(),
                    t.observability.states
                ),
                t.observability.rank as f64,
                "1",
            ));
        }
    }
    let mut sens = Vec::new();
    let _ = writeln!(
        md,
        "First-order sensitivity of Ω_r to the moment commands at hover (rad/s per N·m):\n\n| frame | ∂Ω_r/∂u2 (roll) | ∂Ω_r/∂u3 (pitch) | ∂Ω_r/∂u4 (yaw) |\n|---|---|---|---|"
    );
    for frame in Frame::QUADS {
        let d = omega_r_sensitivity(frame)?;
        let clean = |v: f64| if v.abs() < 1e-9 { 0.0 } else { v };
        let _ = writeln!(
            md,
            "| {frame} | {:.6} | {:.6} | {:.6} |",
            clean(d[0]),
            clean(d[1]),
            clean(d[2])
        );
        for (axis, v) in ["roll", "pitch", "yaw"].iter().zip(d) {
            sens.push(num(
                format!("{frame}: ∂Ω_r/∂u ({axis})"),
                clean(v),
                "rad/(s·N·m)",
            ));
        }
    }
    let _ = writeln!(
        md,
        "\nThe linearisation is blind to Ω_r for roll and pitch commands in both frames (the plus frame's Ω_r change is second order in the command: rotors 2 and 4 speed up and slow down by the same Ω² step, so their speeds change by equal and opposite amounts only to first order); the yaw command moves Ω_r at first order in both frames alike. The largest pole difference between the frames is {largest:.6} 1/s: it comes from Table 1's larger plus-frame drag and Table 2's slightly different inertias, not from the mixer."
    );
    let _ = writeln!(
        md,
        "\nRanks from the staircase decomposition (set-points in, position and attitude out):\n"
    );
    for r in &ranks {
        let _ = writeln!(md, "- {}: {}", r.name, r.value);
    }
    Ok(LinearisationSection {
        markdown: md,
        omega_r_sensitivity: sens,
        ranks,
        largest_pole_difference: largest,
    })
}

/// The paper's statement against the model's numbers, per claim.
fn discussion(r: &AuditReport, i: usize) -> String {
    let c = &r.claims[i];
    let b = &c.baseline;
    let first = |o: &ClaimOutcome, k: usize| o.numbers.get(k).map(|n| n.value).unwrap_or(0.0);
    let toggled = |name: &str| {
        c.one_at_a_time
            .iter()
            .find(|(k, _)| k.starts_with(name))
            .map(|(_, o)| o.clone())
    };
    let yaw_static = r
        .mixer_yaw_per_tilt
        .iter()
        .fold(0.0_f64, |m, n| m.max(n.value.abs()));
    match c.id.as_str() {
        "C1" => {
            let c9 = toggled("c9").map(|o| first(&o, 0)).unwrap_or(0.0);
            let err = toggled("derivative").map(|o| first(&o, 0)).unwrap_or(0.0);
            // The largest yaw where the derivative is on error and c9 is on (paper
            // model), and where the reference model runs without limits.
            let pick = |want: &dyn Fn(&[String; 6]) -> bool| {
                r.variants
                    .iter()
                    .zip(&c.combinations)
                    .filter(|(s, _)| want(s))
                    .map(|(_, o)| first(o, 0))
                    .fold(0.0_f64, f64::max)
            };
            let paper_err_c9 =
                pick(&|s| s[0] == Model::Paper.name() && s[1].starts_with("error") && s[3] == "on");
            let ref_unlimited = pick(&|s| {
                s[0] == Model::Reference.name() && s[1].starts_with("error") && s[2] == "off"
            });
            let c1_extra = format!(
                " Together (paper model, derivative on error, c9 on) the plus frame yaws by up to {paper_err_c9:.3}°. In the reference model with limits off, the unclipped kick tilts the plus frame far about the other axis and its yaw reaches {ref_unlimited:.3}° also without c9: the exact attitude kinematics ψ̇ = (q sφ + r cφ)/cθ turn a pitch rate at a large roll angle into heading, which the paper model's η̇ = ω cannot show."
            );
            format!(
                "The mixer's yaw moment per N·m of roll or pitch command is at most {yaw_static:.3e} in both frames (the yaw row of B is orthogonal to the roll and pitch columns of B⁻¹), so a yaw moment can only come from the dynamics. With the paper model's defaults the plus frame's largest yaw in roll45/pitch45 is {:.4}° (cross {:.4}°). Eq 9's yaw term as printed (c9 on, J_r Ω_r, dimensionally a momentum: E3) gives {c9:.4}°; the derivative kick alone gives {err:.4}°. The plus frame's Ω_r changes under a roll command (rotors 2 and 4 run at different speeds: Ω_r is second order in the command, and large when the kick saturates the motors), the cross frame's stays at its trim value; so the plus-versus-cross difference exists only through Ω_r and a term that turns it into a yaw moment.{c1_extra}",
                first(b, 0),
                first(b, 1)
            )
        }
        "C2" => format!(
            "Baseline: plus cross-axis {:.4}°, cross {:.4}°, |Ω_r| {:.3} rad/s (plus) against {:.3e} rad/s (cross); with J_r = 0 the plus frame's cross-axis angle is {:.4}°. The gyroscopic coupling J_r Ω_r (q, −p, 0) is real physics, but it needs a large Ω_r, which with the paper's gains only the derivative-on-error kick produces (the motors saturate; Ω_r then jumps by hundreds of rad/s), and a J_r as large as Table 1's (E15). In the cross frame Ω_r stays exactly zero for pure roll or pitch; for the diagonal step the roles swap (see C7).",
            first(b, 0),
            first(b, 1),
            first(b, 2),
            first(b, 3),
            first(b, 4)
        ),
        "C3" => format!(
            "At the baseline the largest relative energy difference is {} ({}). The frames share m, K_f, K_h and the hover trim, so attitude manoeuvres cost the same up to the small inertia differences; translation differs through Table 1's drag constants, which also makes C3 and C5 pull against each other (C5 says plus needs more energy in translation).",
            fmt_value(first(b, 0), "1"),
            b.numbers
                .first()
                .map(|n| n.name.clone())
                .unwrap_or_default()
        ),
        "C4" => format!(
            "Table 1's values give {:.1} W for both frames (analytically 4 K_h Ω_h³ with Ω_h = {:.2} rad/s), {:.0} % above the paper's {} W; the single changes that would give the paper's value are listed under hover power. The motor limits, the controller and the model do not enter a trimmed hover.",
            r.hover_power.frames[0].power_w,
            r.hover_power.frames[0].omega_h,
            100.0 * (r.hover_power.frames[0].power_w - r.hover_power.paper_w)
                / r.hover_power.paper_w,
            r.hover_power.paper_w
        ),
        "C5" => format!(
            "The drag constants are inputs of Table 1 (the paper gives no derivation), so 'horizontal drag is larger for plus' holds by construction: {}. The energy consequence is small: {}. Note that the same airframe yawed by 45° would have the same drag along the same world direction; the paper attributes a difference to the frame that it put into the inputs.",
            r.frame_parameter_differences.join("; "),
            b.numbers
                .iter()
                .skip(2)
                .map(|n| format!("{} {}", n.name, fmt_value(n.value, &n.unit)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        "C6" => format!(
            "The same Table 3 gains drive both frames. Only the mixer differs in the control path, but not only the mixer differs in the plant: {}. Baseline: largest response difference {:.4}°, largest final tracking error {:.3} of the step (the paper's gains are slow: the roll/pitch loop has a closed-loop pole near −K_p/K_d).",
            r.frame_parameter_differences.join("; "),
            first(b, 0),
            first(b, 1)
        ),
        "C7" => format!(
            "Ω_r is not a property of the frame but of the command direction relative to the rotors: the cross frame is the plus frame yawed by 45°, so the cross frame's Ω_r is zero for pure roll and pitch and nonzero for the diagonal step, and the plus frame's the other way round; in a yaw step Ω_r is the yaw actuator of both frames. Baseline: (plus − cross) cross-axis angle from {:.4}° to {:.4}°, cross |Ω_r| up to {:.3} rad/s.",
            first(b, 1),
            first(b, 0),
            first(b, 2)
        ),
        _ => String::new(),
    }
}

// ---------------------------------------------------------------------------
// Figures
// ---------------------------------------------------------------------------

fn series(tr: &Trace, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    (0..tr.t.len()).map(|i| (tr.t[i], f(i))).collect()
}

/// The colour role of a frame: the plus and cross frames keep theirs in every figure.
fn role(frame: Frame) -> Role {
    match frame {
        Frame::Plus => Role::Plus,
        Frame::Cross => Role::Cross,
        _ => Role::Other(0),
    }
}

/// The first quarter second beside the whole run: the transient lives there.
const TRANSIENT: TimeView = TimeView::Split { first: 0.25 };

fn time_axis() -> Axis {
    Axis::linear("time t", "s")
}

const ANGLES: [(&str, &str); 3] = [("roll", "φ"), ("pitch", "θ"), ("yaw", "ψ")];

fn attitude_figure(
    r: &RunMetrics,
    frame: Frame,
    scenario: ScenarioKind,
    v: &Variant,
    file: String,
) -> Figure {
    let sp = scenario.step_setpoint().map(f64::to_degrees);
    let tr = &r.trace;
    let t_end = tr.t.last().copied().unwrap_or(0.0);
    let panels = ANGLES
        .iter()
        .enumerate()
        .map(|(k, (name, sym))| {
            let points = series(tr, |i| tr.euler_deg[i][k]);
            let marks = StepMarks::measure(
                format!("{} {name}", r.frame),
                role(frame),
                &points,
                0.0,
                0.0,
                sp[k],
                0.02,
            )
            .map(Mark::Step)
            .into_iter()
            .collect();
            Panel {
                y: Axis::linear(format!("{name} {sym}"), "deg"),
                series: vec![
                    Series::new(
                        format!("{} {name} {sym}", r.frame),
                        role(frame),
                        Dash::Solid,
                        points,
                    ),
                    Series::new(
                        "set-point",
                        Role::SetPoint,
                        Dash::Dashed,
                        vec![(0.0, sp[k]), (t_end, sp[k])],
                    ),
                ],
                marks,
            }
        })
        .collect();
    Figure {
        file_name: file,
        title: format!(
            "{} frame, {}: roll, pitch and yaw against the set-point ({} model)",
            r.frame,
            scenario.name(),
            v.model.name()
        ),
        subtitle: v.label(),
        caption: format!(
            "The {} frame's Euler angles in the {} manoeuvre against the set-point (dashed), the first quarter second beside the whole run; the commanded axis carries its rise interval (10→90 %), overshoot level and ±2 % settling band.",
            r.frame,
            scenario.name()
        ),
        chart: Chart::Lines(Lines {
            x: time_axis(),
            view: TRANSIENT,
            panels,
        }),
    }
}

fn frames_figure(
    runs: [&RunMetrics; 2],
    scenario: ScenarioKind,
    v: &Variant,
    what: &str,
    file: String,
) -> Figure {
    let frames = [(Frame::Plus, runs[0]), (Frame::Cross, runs[1])];
    let lines = |pick: &dyn Fn(&Trace, usize) -> f64| -> Vec<Series> {
        frames
            .iter()
            .map(|(f, r)| {
                Series::new(
                    format!("{} frame", r.frame),
                    role(*f),
                    Dash::Solid,
                    series(&r.trace, |i| pick(&r.trace, i)),
                )
            })
            .collect()
    };
    let (quantity, panels) = if what == "omega_r" {
        (
            "residual rotor speed Ω_r",
            vec![
                Panel::new(Axis::linear("Ω_r", "rad/s"), lines(&|t, i| t.omega_r[i])),
                Panel::new(
                    Axis::log("|Ω_r|", "rad/s"),
                    lines(&|t, i| t.omega_r[i].abs()),
                ),
            ],
        )
    } else {
        (
            "shaft power",
            vec![Panel::new(
                Axis::linear("shaft power P", "W"),
                lines(&|t, i| t.power[i]),
            )],
        )
    };
    Figure {
        file_name: file,
        title: format!(
            "plus and cross frames, {}: {quantity} against time ({} model)",
            scenario.name(),
            v.model.name()
        ),
        subtitle: v.label(),
        caption: format!(
            "The {quantity} of the plus (blue) and cross (vermilion) frames in the {} manoeuvre, the first quarter second beside the whole run{}.",
            scenario.name(),
            if what == "omega_r" {
                "; below, |Ω_r| on a log axis"
            } else {
                ""
            }
        ),
        chart: Chart::Lines(Lines {
            x: time_axis(),
            view: TRANSIENT,
            panels,
        }),
    }
}

fn variant_figure(vr: &VariantRuns, changed: &[String], file: String) -> Option<Figure> {
    let attitude_claims = ["C1", "C2", "C6", "C7"];
    if !changed
        .iter()
        .any(|c| attitude_claims.iter().any(|a| c.starts_with(a)))
    {
        // Only energy claims changed: the power of the scenario that decides C3.
        let s = ScenarioKind::ForwardDiag;
        let (a, b) = (
            vr.get(Frame::Plus, s, false)?,
            vr.get(Frame::Cross, s, false)?,
        );
        let mut f = frames_figure([a, b], s, &vr.variant, "power", file);
        f.title = format!("{} (changes {})", f.title, changed.join(", "));
        return Some(f);
    }
    let p = vr.get(Frame::Plus, ScenarioKind::Roll45, false)?;
    let x = vr.get(Frame::Cross, ScenarioKind::Roll45, false)?;
    let mut angle_lines = Vec::new();
    for (frame, r) in [(Frame::Plus, p), (Frame::Cross, x)] {
        for (a, (name, sym)) in ANGLES.iter().enumerate().skip(1) {
            angle_lines.push(Series::new(
                format!("{} {name} {sym}", r.frame),
                role(frame),
                if a == 1 { Dash::Solid } else { Dash::Dashed },
                series(&r.trace, |i| r.trace.euler_deg[i][a]),
            ));
        }
    }
    let omega: Vec<Series> = [(Frame::Plus, p), (Frame::Cross, x)]
        .iter()
        .map(|(frame, r)| {
            Series::new(
                format!("{} Ω_r", r.frame),
                role(*frame),
                Dash::Solid,
                series(&r.trace, |i| r.trace.omega_r[i]),
            )
        })
        .collect();
    Some(Figure {
        file_name: file,
        title: format!(
            "roll45, plus and cross frames: cross-axis angles and Ω_r ({} model; changes {})",
            vr.variant.model.name(),
            changed.join(", ")
        ),
        subtitle: vr.variant.label(),
        caption: format!(
            "Pitch (solid) and yaw (dashed) of both frames in the roll45 manoeuvre, and their residual rotor speed, with {} (changes {}).",
            vr.variant.label(),
            changed.join(", ")
        ),
        chart: Chart::Lines(Lines {
            x: time_axis(),
            view: TRANSIENT,
            panels: vec![
                Panel::new(Axis::linear("cross-axis angle", "deg"), angle_lines),
                Panel::new(Axis::linear("residual rotor speed Ω_r", "rad/s"), omega),
            ],
        }),
    })
}

fn figures(factorial: &[VariantRuns], report: &AuditReport) -> Vec<Figure> {
    let mut out = Vec::new();
    let base = &factorial[0];
    let v = &base.variant;
    for scenario in ScenarioKind::STEPS {
        for frame in Frame::QUADS {
            if let Some(r) = base.get(frame, scenario, false) {
                out.push(attitude_figure(
                    r,
                    frame,
                    scenario,
                    v,
                    format!("{}_{}.svg", scenario.name(), frame.name()),
                ));
            }
        }
    }
    for scenario in [
        ScenarioKind::Hover,
        ScenarioKind::Roll45,
        ScenarioKind::Pitch45,
        ScenarioKind::Yaw45,
    ] {
        if let (Some(a), Some(b)) = (
            base.get(Frame::Plus, scenario, false),
            base.get(Frame::Cross, scenario, false),
        ) {
            if scenario != ScenarioKind::Hover {
                out.push(frames_figure(
                    [a, b],
                    scenario,
                    v,
                    "omega_r",
                    format!("omega_r_{}.svg", scenario.name()),
                ));
            }
            out.push(frames_figure(
                [a, b],
                scenario,
                v,
                "power",
                format!("power_{}.svg", scenario.name()),
            ));
        }
    }
    // One figure per one-at-a-time variant that changes a verdict.
    for (i, choice) in CHOICES.iter().enumerate() {
        let t = Variant::toggled(i);
        let Some(k) = factorial.iter().position(|vr| vr.variant == t) else {
            continue;
        };
        let changed: Vec<String> = report
            .claims
            .iter()
            .filter(|c| c.combinations[k].verdict != c.baseline.verdict)
            .map(|c| {
                format!(
                    "{}: {} → {}",
                    c.id,
                    c.baseline.verdict.short(),
                    c.combinations[k].verdict.short()
                )
            })
            .collect();
        if !changed.is_empty()
            && let Some(f) = variant_figure(
                &factorial[k],
                &changed,
                format!("variant_{}.svg", choice.to_ascii_lowercase()),
            )
        {
            out.push(f);
        }
    }
    out
}

// ---------------------------------------------------------------------------
// Rendering
// ---------------------------------------------------------------------------

/// Marker lines around the summary table in the README.
pub const README_START: &str = "<!-- audit-summary:start -->";
/// See [`README_START`].
pub const README_END: &str = "<!-- audit-summary:end -->";

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The summary table (claim, verdict, deciding numbers at the baseline, conditions),
/// fixed precision: the README's table and the snapshot.
pub fn summary_table(r: &AuditReport) -> String {
    let mut t = String::from(
        "| claim | verdict | deciding numbers (paper model defaults) | headline number, largest over the combinations | where it holds (64 combinations) |\n|---|---|---|---|---|\n",
    );
    for row in &r.summary {
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} | {} |",
            row.id,
            row.verdict.text(),
            cell(&row.deciding),
            cell(&row.extreme),
            cell(&row.conditions)
        );
    }
    t
}

fn outcome_cells(o: &ClaimOutcome) -> String {
    format!(
        "{} | {} | {}",
        o.verdict.text(),
        cell(
            &o.numbers
                .iter()
                .map(|n| format!("{} {}", n.name, fmt_value(n.value, &n.unit)))
                .collect::<Vec<_>>()
                .join("; ")
        ),
        cell(&o.note)
    )
}

/// The whole report as Markdown.
pub fn render_markdown(r: &AuditReport) -> String {
    let mut md = String::new();
    let c = &r.config;
    let _ = writeln!(
        md,
        "# Audit of Ali & Jaber, plus versus cross quadcopters\n"
    );
    let _ = writeln!(
        md,
        "Generated by `quadspec audit` ({} configuration: every scenario {} s at dt = {} s with RK4, {} simulations). Every number below was computed by this run. Model, conventions and parameters: the reference model (spec) and the module docs of `quadspec::dynamics`, `quadspec::frame` and `quadspec::params`; the paper's equation numbers are cited as Eq N.\n",
        c.name, c.duration, c.dt, r.runs
    );
    let _ = writeln!(md, "## Summary\n");
    md.push_str(&summary_table(r));
    let _ = writeln!(
        md,
        "\nVerdicts over the 64 combinations of the modelling choices ({}); the deciding numbers are those of the paper model's defaults ({}). Thresholds: cross-axis {CROSS_AXIS_THRESHOLD_DEG}°, energy equality {ENERGY_EQUAL_RELATIVE} (relative), power {} (relative), tracking {TRACKING_TOLERANCE_FRACTION} of the step.\n",
        CHOICES.join(", "),
        Variant::baseline().label(),
        misprints::POWER_RELATIVE_TOLERANCE
    );
    let _ = writeln!(
        md,
        "Realistic rotor inertia: J_r = {:.3e} kg·m², a thin rod (1/12) m d² of a {} kg, {:.3} m propeller (estimates, `misprints::PROP_MASS_KG` and `misprints::PROP_DIAMETER_M`), against Table 1's {:.2e} kg·m² ({:.0} times larger, and {:.0} % of I_x). A motor bell adds the same order again; the sensitivity sweep covers J_r from {:.0e} to {:.0e} kg·m². The reference model's rotor reaction torque J_r Ω̇_r needs a motor lag; with the paper's instantaneous motors (τ_m = 0) it is zero in every run here.\n",
        propeller_jr(),
        misprints::PROP_MASS_KG,
        misprints::PROP_DIAMETER_M,
        Params::paper_plus().jr,
        Params::paper_plus().jr / propeller_jr(),
        100.0 * Params::paper_plus().jr / Params::paper_plus().inertia[0],
        c.jr_sweep.first().copied().unwrap_or(0.0),
        c.jr_sweep.last().copied().unwrap_or(0.0)
    );
    let mis = r
        .misprints
        .iter()
        .filter(|m| m.verdict != misprints::Verdict::Consistent)
        .count();
    let _ = writeln!(
        md,
        "Misprints: {mis} of {} printed-equation checks fail (section 'Misprints'); units: {} of {} equations mix units.\n",
        r.misprints.len(),
        r.units.iter().filter(|u| !u.consistent).count(),
        r.units.len()
    );

    // Claims.
    let _ = writeln!(md, "## Claims\n");
    for cl in &r.claims {
        let _ = writeln!(md, "### {}: {}\n", cl.id, cl.statement);
        let _ = writeln!(
            md,
            "**Verdict: {}.** {}\n",
            cl.verdict.text(),
            cl.conditions
        );
        let _ = writeln!(md, "Test: {}\n", cl.test);
        let _ = writeln!(md, "{}\n", cl.discussion);
        let _ = writeln!(
            md,
            "| variant | verdict | numbers | note |\n|---|---|---|---|"
        );
        let _ = writeln!(md, "| baseline | {} |", outcome_cells(&cl.baseline));
        for (name, o) in &cl.one_at_a_time {
            let _ = writeln!(md, "| {} | {} |", cell(name), outcome_cells(o));
        }
        md.push('\n');
    }

    // Combination table.
    let _ = writeln!(md, "## Every combination\n");
    let _ = writeln!(
        md,
        "Verdicts per combination (holds / partly = holds only under stated conditions / no), with the plus frame's largest cross-axis angle and |Ω_r| in roll45/pitch45 (C2's numbers) and the saturated fraction.\n"
    );
    let mut head = String::from("| # |");
    for ch in CHOICES {
        let _ = write!(head, " {ch} |");
    }
    for cl in &r.claims {
        let _ = write!(head, " {} |", cl.id);
    }
    head.push_str(" plus cross-axis (deg) | plus max abs Ω_r (rad/s) | saturated |\n|");
    for _ in 0..(1 + CHOICES.len() + r.claims.len() + 3) {
        head.push_str("---|");
    }
    let _ = writeln!(md, "{head}");
    for (k, s) in r.variants.iter().enumerate() {
        let mut row = format!("| {} |", k + 1);
        for v in s {
            let _ = write!(row, " {} |", cell(v));
        }
        for cl in &r.claims {
            let _ = write!(row, " {} |", cl.combinations[k].verdict.short());
        }
        let c2 = r.claims.iter().find(|c| c.id == "C2");
        let n = |i: usize| {
            c2.and_then(|c| c.combinations[k].numbers.get(i).map(|n| n.value))
                .unwrap_or(0.0)
        };
        let _ = writeln!(row, " {:.3} | {:.3} | {:.4} |", n(0), n(2), n(5));
        md.push_str(&row);
    }
    md.push('\n');

    // Hover power.
    let h = &r.hover_power;
    let _ = writeln!(md, "## Hover power (C4, Eq 47, Fig. 17)\n");
    let _ = writeln!(
        md,
        "| frame | Ω_h (rad/s) | P_h = Σ K_h Ω_h³ (W) | simulated hover, mean (W) | paper (W) |\n|---|---|---|---|---|"
    );
    for f in &h.frames {
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:.2} | {:.2} | {} |",
            f.frame, f.omega_h, f.power_w, f.simulated_w, h.paper_w
        );
    }
    let _ = writeln!(
        md,
        "\nSingle parameter changes that give {} W (P_h ∝ K_h K_f^(−3/2) m^(3/2)), each checked by recomputing the hover through the mixer and the plant:\n\n| parameter | Table 1 | needed | change | recomputed P_h (W) |\n|---|---|---|---|---|",
        h.paper_w
    );
    for f in &h.fixes {
        let _ = writeln!(
            md,
            "| {} | {:.5e} {} | {:.5e} {} | {:+.1} % | {:.3} |",
            f.parameter,
            f.table_value,
            f.unit,
            f.needed_value,
            f.unit,
            100.0 * (f.needed_value - f.table_value) / f.table_value,
            f.check_w
        );
    }
    let _ = writeln!(
        md,
        "\nMomentum theory: four rotors of diameter {:.4} m (an estimate: a typical propeller for this size of vehicle) at ρ = {} kg/m³ need at least {:.2} W ideal power to hover; Table 1 implies a figure of merit {:.3} (typical small propellers: {}–{}). With the paper's {} W the figure of merit would be {:.3}. The largest propeller that fits the frame (adjacent rotors √2 L = {:.4} m apart) gives {:.3} with Table 1's power.\n",
        h.diameter_m,
        misprints::AIR_DENSITY,
        h.ideal_w,
        h.figure_of_merit,
        misprints::FIGURE_OF_MERIT_RANGE[0],
        misprints::FIGURE_OF_MERIT_RANGE[1],
        h.paper_w,
        h.figure_of_merit_paper_power,
        h.max_diameter_m,
        h.figure_of_merit_max_diameter
    );

    // Sensitivity.
    let _ = writeln!(md, "## Sensitivity\n");
    let _ = writeln!(
        md,
        "Verdicts of {} as J_r (Table 1: {:.2e} kg·m²; propeller estimate {:.2e} kg·m²) and the derivative filter N vary, the other choices fixed. 'plus' columns: the plus frame's largest cross-axis angle, |ψ| and |Ω_r| over roll45/pitch45.\n",
        ClaimId::SWEPT.map(ClaimId::name).join(", "),
        Params::paper_plus().jr,
        propeller_jr()
    );
    for s in &r.sensitivity {
        let _ = writeln!(md, "### {} — {}\n", s.parameter, s.fixed);
        let mut head = format!("| {} |", s.parameter);
        for c in ClaimId::SWEPT {
            let _ = write!(head, " {} |", c.name());
        }
        let _ = writeln!(
            md,
            "{head} plus cross-axis (deg) | plus max abs ψ (deg) | plus max abs Ω_r (rad/s) |\n|---|---|---|---|---|---|---|---|"
        );
        for p in &s.points {
            let mut row = format!("| {:.3e} |", p.value);
            for v in &p.verdicts {
                let _ = write!(row, " {} |", v.short());
            }
            let _ = writeln!(
                md,
                "{row} {:.3} | {:.3} | {:.3} |",
                p.plus_cross_axis_deg, p.plus_yaw_deg, p.plus_omega_r
            );
        }
        if s.changes.is_empty() {
            let _ = writeln!(md, "\nNo verdict changes over this sweep.\n");
        } else {
            let _ = writeln!(md, "\nVerdict changes: {}.\n", s.changes.join("; "));
        }
    }

    // Linearisation.
    let _ = writeln!(
        md,
        "## Linearisation at hover\n\n{}\n",
        r.linearisation.markdown
    );

    // Misprints.
    let _ = writeln!(md, "## Misprints\n");
    let _ = writeln!(
        md,
        "| id | where | check | value | verdict |\n|---|---|---|---|---|"
    );
    for m in &r.misprints {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.6e} | {} |",
            m.id,
            cell(&m.equation),
            cell(&m.check),
            m.value,
            match m.verdict {
                misprints::Verdict::Consistent => "consistent",
                misprints::Verdict::Misprint => "misprint",
                misprints::Verdict::CannotEvaluateAsPrinted => "cannot be evaluated as printed",
            }
        );
    }
    md.push('\n');
    for m in &r.misprints {
        let _ = writeln!(
            md,
            "- **{} ({})**: printed {}; consistent {}. {}",
            m.id, m.equation, m.printed, m.consistent, m.detail
        );
    }
    md.push('\n');

    // Units.
    let _ = writeln!(md, "## Dimensional analysis\n");
    let _ = writeln!(
        md,
        "Units of every term as printed, with Table 1's units (angles dimensionless).\n\n| equation | left side | mismatched terms |\n|---|---|---|"
    );
    for u in &r.units {
        let mm = if u.mismatches.is_empty() {
            "none".to_string()
        } else {
            u.mismatches
                .iter()
                .map(|(t, d)| format!("{t} [{d}]"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(md, "| {} | {} | {} |", cell(&u.equation), u.lhs, cell(&mm));
    }
    md.push('\n');

    // Figures.
    let _ = writeln!(md, "## Figures\n");
    for f in &r.figures {
        let _ = writeln!(
            md,
            "- [{}](figures/{}): {}",
            f.file_name, f.file_name, f.title
        );
    }
    md
}

/// The report as pretty JSON.
pub fn render_json(r: &AuditReport) -> Result<String> {
    serde_json::to_string_pretty(r).map_err(|e| Error::Io {
        path: "audit.json".into(),
        message: e.to_string(),
    })
}

/// Writes `out/audit.md`, `out/audit.json`, `out/figures/*.svg` and `out/index.html`;
/// returns the paths.
pub fn write_outputs(r: &AuditReport, out: &std::path::Path) -> Result<Vec<std::path::PathBuf>> {
    let io = |path: &std::path::Path, e: std::io::Error| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let figs = out.join("figures");
    std::fs::create_dir_all(&figs).map_err(|e| io(&figs, e))?;
    let mut written = Vec::new();
    let md = out.join("audit.md");
    let markdown = render_markdown(r);
    std::fs::write(&md, &markdown).map_err(|e| io(&md, e))?;
    written.push(md);
    let json = out.join("audit.json");
    std::fs::write(&json, render_json(r)?).map_err(|e| io(&json, e))?;
    written.push(json);
    let mut inline = Vec::new();
    for f in &r.figures {
        let fig = f.to_document(f.file_name.trim_end_matches(".svg"))?;
        let path = figs.join(&f.file_name);
        std::fs::write(&path, &fig.svg).map_err(|e| io(&path, e))?;
        written.push(path);
        inline.push(fig);
    }
    // The page: the markdown's sections with the figures inlined.
    let html = out.join("index.html");
    let page = crate::document::Document::from_markdown(&markdown, inline).to_html();
    std::fs::write(&html, page).map_err(|e| io(&html, e))?;
    written.push(html);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factorial_has_every_combination_once_and_baseline_first() {
        let v = Variant::factorial();
        assert_eq!(v.len(), 64);
        assert_eq!(v[0], Variant::baseline());
        for i in 0..v.len() {
            for j in 0..i {
                assert_ne!(v[i].settings(), v[j].settings());
            }
        }
        for i in 0..CHOICES.len() {
            assert!(v.contains(&Variant::toggled(i)));
        }
    }

    proptest::proptest! {
        /// The "or of ands" describes exactly the given combinations: every
        /// combination a term matches is in the set, and every one in the set is
        /// matched by some term (any subset of the factorial is describable, at
        /// worst by full conjunctions).
        #[test]
        fn cover_is_exact(mask in proptest::collection::vec(proptest::bool::ANY, 64)) {
            let settings: Vec<[String; 6]> = Variant::factorial().iter().map(Variant::settings).collect();
            let set: Vec<usize> = (0..64).filter(|&i| mask[i]).collect();
            let terms = cover(&settings, &set);
            let matches = |i: usize, t: &Term| t.iter().all(|(c, v)| &settings[i][*c] == v);
            for (i, &inside) in mask.iter().enumerate() {
                let covered = terms.iter().any(|t| matches(i, t));
                proptest::prop_assert_eq!(covered, inside, "combination {}", i);
            }
        }
    }

    #[test]
    fn values_print_at_fixed_precision_without_negative_zero() {
        assert_eq!(fmt_value(-0.0001, "deg"), "0.000°");
        assert_eq!(fmt_value(-0.2, "deg"), "-0.200°");
        assert_eq!(fmt_value(0.0, "kg/m"), "0.0000 kg/m");
        assert_eq!(fmt_value(2e-5, "1"), "2.000e-5");
    }

    #[test]
    fn grids_span_the_stated_ranges() {
        let jr = AuditConfig::paper().jr_sweep;
        assert!(
            jr[0] <= 1e-6 * (1.0 + 1e-12) && *jr.last().unwrap_or(&0.0) >= 1e-2 * (1.0 - 1e-12)
        );
        assert!(jr.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(
            one_two_five(1, 3),
            vec![10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0]
        );
    }

    #[test]
    fn conditions_name_the_shared_choice() {
        let v = Variant::factorial();
        // Holds exactly when the derivative is on error.
        let verdicts: Vec<ClaimVerdict> = v
            .iter()
            .map(|x| {
                if x.derivative == DerivativeMode::Error {
                    ClaimVerdict::Holds
                } else {
                    ClaimVerdict::DoesNotHold
                }
            })
            .collect();
        let (verdict, text) = conditions(&v, &verdicts);
        assert_eq!(verdict, ClaimVerdict::HoldsOnlyUnderStatedConditions);
        assert!(
            text.ends_with("exactly when derivative = error (N = 100)"),
            "{text}"
        );
        // Holds when c9 is on and J_r is Table 1's: one "and" term.
        let verdicts: Vec<ClaimVerdict> = v
            .iter()
            .map(|x| {
                if x.c9 && x.jr == Params::paper_plus().jr {
                    ClaimVerdict::Holds
                } else {
                    ClaimVerdict::DoesNotHold
                }
            })
            .collect();
        let (_, text) = conditions(&v, &verdicts);
        assert!(
            text.contains("exactly when c9 = on and Jr = Table 1"),
            "{text}"
        );
        let all = vec![ClaimVerdict::Holds; v.len()];
        assert_eq!(conditions(&v, &all).0, ClaimVerdict::Holds);
        let none = vec![ClaimVerdict::DoesNotHold; v.len()];
        assert_eq!(conditions(&v, &none).0, ClaimVerdict::DoesNotHold);
    }

    #[test]
    fn hover_power_fixes_reach_the_paper_value() {
        let h = hover_power([0.0, 0.0]).expect("hover power");
        for f in &h.fixes {
            // Round-off of a few float operations on values of order 1e2.
            assert!((f.check_w - h.paper_w).abs() < 1e-9 * h.paper_w, "{f:?}");
        }
        assert!((h.frames[0].power_w - h.frames[1].power_w).abs() < 1e-9 * h.frames[0].power_w);
    }

    #[test]
    fn mixer_makes_no_yaw_from_tilt_commands() {
        for n in mixer_yaw_per_tilt().expect("mixers") {
            // B B⁺ = I up to round-off of entries of order 1.
            assert!(n.value.abs() < 1e-9, "{n:?}");
        }
    }
}

//! Named scenarios, their closed-loop runs, and what a run reports.
//!
//! | scenario | set-point (φ, θ, ψ) | initial state |
//! |---|---|---|
//! | `hover` | (0, 0, 0) | hover trim at rest |
//! | `roll45` | (45°, 0, 0) | hover trim at rest; step applied at t = 0 |
//! | `pitch45` | (0, 45°, 0) | as `roll45` |
//! | `yaw45` | (0, 0, 45°) | as `roll45` |
//! | `diag45` | (45°/√2, 45°/√2, 0) | as `roll45` |
//! | `forward` | level-flight trim at `speed` along world x (body x at yaw 0) | that trim |
//! | `forward-diag` | level-flight trim at `speed` along the world diagonal (45° between body x and y at yaw 0) | that trim |
//!
//! Defaults: 10 s, dt = 1 ms, RK4, 5 m/s for the forward scenarios. The level-flight
//! trim ([`level_flight_trim`]) balances thrust, weight and the model's drag at zero
//! body rates and zero moment, by fixed-point iteration on the thrust vector; its
//! force residual is reported.
//!
//! A scenario runs on the shared engine of [`crate::run`] (its grid checks, step loop,
//! envelope check and recorders; the names used here are re-exported from there): a
//! run stops with [`Error::Diverged`] (naming the time, the state component and its
//! value) as soon as a state after a step is not finite or leaves the envelope
//! ([`check_state`]), and a CSV trajectory written up to then holds whole, finite rows
//! only. A sampled controller samples at t = 0 and every [`crate::run::Grid::stride`]
//! steps; its held command sets instantaneous rotors at once.
//!
//! A frame is a preset ([`SimConfig::frame`]) or a user-defined layout of 4, 6 or 8
//! rotors ([`SimConfig::rotors`], the `[[rotors]]` tables of [`crate::config`]).
//!
//! A run samples the state at t = 0 and after every step, and reports a [`Summary`]:
//! the maxima of |φ|, |θ|, |ψ| (degrees) and |Ω_r| (rad/s) over the samples, the energy
//! state at the end, the mean power E / t, the fraction of samples at which a motor
//! limit was active, and every option by name.

use crate::closed_loop::{ClosedLoop, Outputs};
use crate::controller::{Collective, CollectiveTrim, Controller, ControllerOptions, Timing};
use crate::dynamics::{Model, ModelOptions, Plant, State};
use crate::error::{Error, Result, ensure_non_negative};
use crate::frame::{Frame, Geometry, Rotor};
use crate::integrate::{Integrator, System};
use crate::mixer::Mixer;
use crate::params::Params;
use crate::response::{AttitudeStep, StepResponse};
use crate::run::{self, Engine, Grid, ModelSummary, PerRotorCount, Run, RunKind};
use nalgebra::{SVector, Vector3, Vector4};
use serde::Serialize;
use serde::ser::SerializeMap;
use std::io::Write;

pub use crate::run::csv::CsvWriter;
pub use crate::run::{
    FinalState, Instrumented, MAX_BODY_RATE, MAX_INTEGRAL, MAX_STEPS, Maxima, Observer, RunEnd,
    Sample, Trajectory, check_state,
};

/// The rotor counts a user-defined layout may have (the simulator's sizes).
pub const LAYOUT_SIZES: [usize; 3] = run::ROTOR_COUNTS;

/// Default forward speed of the forward scenarios, m/s (not in the paper).
pub const DEFAULT_SPEED: f64 = 5.0;

/// Default angle of the step scenarios, degrees (the paper's 45°).
pub const DEFAULT_STEP_DEG: f64 = 45.0;

/// Most fixed-point iterations of [`level_flight_trim`]. The paper model's world drag
/// does not depend on the attitude, so the map is exact after one iteration (two to see
/// it converged); the reference model's body drag depends on it weakly, and the
/// iteration meets [`TRIM_STEP_TOLERANCE`] in three at 5 and 15 m/s (measured, and
/// held by a test). 200 only bounds the work where the map does not converge.
pub const TRIM_ITERATIONS: usize = 200;

/// [`level_flight_trim`] stops when the thrust vector changes by less than this
/// fraction of the weight in one iteration: about 45 ε, the round-off of evaluating
/// m g e_z − F_d, so the iteration stops once it only moves round-off.
pub const TRIM_STEP_TOLERANCE: f64 = 1e-14;

/// A level-flight trim is accepted when its force residual ‖T + F_d − m g e_z‖ is
/// below this fraction of the weight: nine orders above the converged round-off (about
/// 2e−15 N), and an unconverged iteration (no trim at this speed) stays far above it.
pub const TRIM_RESIDUAL_TOLERANCE: f64 = 1e-6;

/// The named scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScenarioKind {
    /// Hover, set-point level.
    Hover,
    /// 45° roll step.
    Roll45,
    /// 45° pitch step.
    Pitch45,
    /// 45° yaw step.
    Yaw45,
    /// Roll and pitch steps of 45°/√2 each.
    Diag45,
    /// Level flight along body x.
    Forward,
    /// Level flight along the body diagonal.
    ForwardDiag,
}

impl ScenarioKind {
    /// Every scenario.
    pub const ALL: [ScenarioKind; 7] = [
        ScenarioKind::Hover,
        ScenarioKind::Roll45,
        ScenarioKind::Pitch45,
        ScenarioKind::Yaw45,
        ScenarioKind::Diag45,
        ScenarioKind::Forward,
        ScenarioKind::ForwardDiag,
    ];

    /// The paper's three manoeuvres (Figs 11–16).
    pub const STEPS: [ScenarioKind; 3] = [
        ScenarioKind::Roll45,
        ScenarioKind::Pitch45,
        ScenarioKind::Yaw45,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            ScenarioKind::Hover => "hover",
            ScenarioKind::Roll45 => "roll45",
            ScenarioKind::Pitch45 => "pitch45",
            ScenarioKind::Yaw45 => "yaw45",
            ScenarioKind::Diag45 => "diag45",
            ScenarioKind::Forward => "forward",
            ScenarioKind::ForwardDiag => "forward-diag",
        }
    }

    /// The attitude step of the step scenarios, rad (zero for the others).
    pub fn step_setpoint(self) -> Vector3<f64> {
        self.step_setpoint_of(DEFAULT_STEP_DEG)
    }

    /// The attitude step of the step scenarios for a step of `step_deg` degrees, rad
    /// (zero for the others).
    pub fn step_setpoint_of(self, step_deg: f64) -> Vector3<f64> {
        let a = step_deg.to_radians();
        match self {
            ScenarioKind::Roll45 => Vector3::new(a, 0.0, 0.0),
            ScenarioKind::Pitch45 => Vector3::new(0.0, a, 0.0),
            ScenarioKind::Yaw45 => Vector3::new(0.0, 0.0, a),
            ScenarioKind::Diag45 => Vector3::new(a / 2f64.sqrt(), a / 2f64.sqrt(), 0.0),
            _ => Vector3::zeros(),
        }
    }

    /// The world-frame flight direction of the forward scenarios.
    pub fn flight_direction(self) -> Option<Vector3<f64>> {
        match self {
            ScenarioKind::Forward => Some(Vector3::x()),
            ScenarioKind::ForwardDiag => Some(Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt()),
            _ => None,
        }
    }
}
crate::error::name_enum!(ScenarioKind, "scenario");

/// Everything one run needs: the user's choices, as plain data.
///
/// ```
/// use quadspec::{Engine, Frame, Model, ScenarioKind, SimConfig, simulate_any};
/// let mut cfg = SimConfig::new(Frame::Plus, Model::Paper, ScenarioKind::Roll45);
/// cfg.duration = 2.0; // the paper's 45° roll step, 2 s at 1 ms with RK4
/// let summary = simulate_any(&cfg, Engine::Kernel, None)?;
/// // It rolls towards the step (the defaults' motor limits slow it) and hardly pitches.
/// assert!(summary.max_abs_roll_deg > 10.0 && summary.max_abs_pitch_deg < 0.1);
/// assert_eq!(summary.engine, Engine::Kernel);
/// # Ok::<(), quadspec::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Frame preset.
    pub frame: Frame,
    /// Vehicle parameters.
    pub params: Params,
    /// Modelling choices.
    pub model: ModelOptions,
    /// Controller options.
    pub controller: ControllerOptions,
    /// Scenario.
    pub scenario: ScenarioKind,
    /// Forward speed of the forward scenarios, m/s.
    pub speed: f64,
    /// Angle of the step scenarios, degrees (the scenario's name keeps its 45).
    pub step_deg: f64,
    /// Duration, s.
    pub duration: f64,
    /// Step (output interval for dopri5), s.
    pub dt: f64,
    /// Integration method.
    pub integrator: Integrator,
    /// A user-defined rotor layout (4, 6 or 8 rotors, positions in m) replacing the
    /// preset's; `None` flies the preset `frame` with arm length `params.arm_length`.
    pub rotors: Option<Vec<Rotor>>,
}

impl SimConfig {
    /// The paper's parameters for `frame`, the defaults of `model`, derivative on
    /// measurement, 10 s at 1 ms with RK4.
    pub fn new(frame: Frame, model: Model, scenario: ScenarioKind) -> Self {
        SimConfig {
            frame,
            params: frame.paper_params(),
            model: ModelOptions::defaults(model),
            controller: ControllerOptions::default(),
            scenario,
            speed: DEFAULT_SPEED,
            step_deg: DEFAULT_STEP_DEG,
            duration: run::DEFAULT_DURATION,
            dt: run::DEFAULT_DT,
            integrator: run::DEFAULT_INTEGRATOR,
            rotors: None,
        }
    }

    /// The frame's name: the preset's, or `custom` for a user-defined layout.
    pub fn frame_name(&self) -> &str {
        match self.rotors {
            Some(_) => "custom",
            None => self.frame.name(),
        }
    }

    /// Number of rotors of the frame flown.
    pub fn rotor_count(&self) -> usize {
        match &self.rotors {
            Some(r) => r.len(),
            None => self.frame.rotor_count(),
        }
    }

    /// The geometry flown: the user-defined layout, or the preset's at the arm length
    /// (`R` must be [`SimConfig::rotor_count`]).
    pub fn geometry<const R: usize>(&self) -> Result<Geometry<R>> {
        match &self.rotors {
            None => self.frame.geometry::<R>(self.params.arm_length),
            Some(list) => {
                let rotors: [Rotor; R] = list.as_slice().try_into().map_err(|_| {
                    Error::internal(format!(
                        "a layout of {} rotors asked for its geometry with {R}",
                        list.len()
                    ))
                })?;
                Geometry::new("custom", rotors)
            }
        }
    }

    /// The run's grid, checked ([`Grid::new`]), and the speed, the layout's size and
    /// the controller options.
    pub fn grid(&self) -> Result<Grid> {
        let grid = Grid::new(self.duration, self.dt)?;
        ensure_non_negative("speed", self.speed)?;
        crate::error::ensure_positive("step", self.step_deg)?;
        if let Some(list) = &self.rotors
            && !LAYOUT_SIZES.contains(&list.len())
        {
            return Err(Error::RotorCount {
                count: list.len(),
                supported: &LAYOUT_SIZES,
            });
        }
        self.controller.validate()?;
        Ok(grid)
    }

    /// The number of steps between controller samples (`None`: continuous).
    pub fn stride(&self, grid: &Grid) -> Result<Option<u64>> {
        match self.controller.timing {
            Timing::Continuous => Ok(None),
            Timing::Sampled { rate_hz } => grid.stride(rate_hz).map(Some),
        }
    }

    /// The number of steps and the sample stride of a sampled controller; checks what
    /// [`SimConfig::grid`] and [`SimConfig::stride`] check.
    pub fn steps(&self) -> Result<(u64, Option<u64>)> {
        let grid = self.grid()?;
        Ok((grid.steps(), self.stride(&grid)?))
    }

    /// Checks everything a run needs before it starts: [`SimConfig::steps`], the
    /// geometry, the mixer (rank, hover inside the limits), the controller and the trim.
    pub fn check(&self) -> Result<()> {
        struct Check<'a>(&'a SimConfig);
        impl PerRotorCount for Check<'_> {
            type Output = ();
            fn call<const R: usize>(self) -> Result<()> {
                build::<R>(self.0).map(drop)
            }
        }
        self.steps()?;
        run::for_rotor_count(self.rotor_count(), Check(self))
    }
}

/// A trim: attitude, velocity and collective at which the vehicle is in equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim<const R: usize> {
    /// (φ, θ, ψ), rad.
    pub euler: Vector3<f64>,
    /// World velocity, m/s.
    pub velocity: Vector3<f64>,
    /// Collective u1, N.
    pub u1: f64,
    /// Squared rotor speeds B⁺ (u1, 0, 0, 0).
    pub w: SVector<f64, R>,
    /// ‖thrust + drag + weight‖ at the trim, N.
    pub residual: f64,
    /// Fixed-point iterations used.
    pub iterations: usize,
}

/// Level-flight trim at world velocity `velocity` and yaw 0: the thrust vector T that
/// balances weight and the model's drag, T = m g e_z − F_d(v, R(T)), by fixed-point
/// iteration (the drag depends on the attitude only through the body-frame velocity).
/// At zero body rates the trim needs no moment, so u2 = u3 = u4 = 0.
pub fn level_flight_trim<const R: usize>(
    plant: &Plant<R>,
    mixer: &Mixer<R>,
    velocity: Vector3<f64>,
) -> Result<Trim<R>> {
    let p = plant.params();
    let o = plant.options();
    let kd = Vector3::from(p.drag);
    let weight = Vector3::new(0.0, 0.0, p.weight());
    let attitude = |t: &Vector3<f64>| {
        let z = t.normalize();
        Vector3::new((-z.y).clamp(-1.0, 1.0).asin(), z.x.atan2(z.z), 0.0)
    };
    let drag = |euler: &Vector3<f64>| {
        let rot = crate::dynamics::rotation_from_euler(euler);
        match o.model {
            Model::Paper => o.drag.force(&kd, &velocity),
            Model::Reference => rot * o.drag.force(&kd, &(rot.transpose() * velocity)),
        }
    };
    let mut thrust = weight;
    let mut iterations = 0;
    for i in 1..=TRIM_ITERATIONS {
        iterations = i;
        let next = weight - drag(&attitude(&thrust));
        let change = (next - thrust).norm();
        thrust = next;
        if change <= TRIM_STEP_TOLERANCE * p.weight() {
            break;
        }
    }
    let euler = attitude(&thrust);
    let u1 = thrust.norm();
    let rot = crate::dynamics::rotation_from_euler(&euler);
    let residual = (rot.column(2) * u1 + drag(&euler) - weight).norm();
    if !residual.is_finite() || residual > TRIM_RESIDUAL_TOLERANCE * p.weight() {
        return Err(Error::invalid(
            "speed",
            velocity.norm(),
            format!("no level-flight trim found (force residual {residual:e} N)"),
        ));
    }
    Ok(Trim {
        euler,
        velocity,
        u1,
        w: mixer.matrix() * Vector4::new(u1, 0.0, 0.0, 0.0),
        residual,
        iterations,
    })
}

/// Hover trim: level, at rest, u1 = m g, every rotor at B⁺ (m g, 0, 0, 0).
pub fn hover_trim<const R: usize>(mixer: &Mixer<R>, params: &Params) -> Trim<R> {
    Trim {
        euler: Vector3::zeros(),
        velocity: Vector3::zeros(),
        u1: params.weight(),
        w: mixer.hover(),
        residual: 0.0,
        iterations: 0,
    }
}

/// The closed loop and initial state of `cfg` (`R` must be its rotor count).
pub fn build<const R: usize>(cfg: &SimConfig) -> Result<(ClosedLoop<R>, State<R>)> {
    let geometry = cfg.geometry::<R>()?;
    let mixer = Mixer::new(&geometry, &cfg.params)?;
    let plant = Plant::new(cfg.params, &geometry, cfg.model);
    let controller = Controller::new(&cfg.params, cfg.controller)?;
    let trim = match cfg.scenario.flight_direction() {
        Some(dir) => level_flight_trim(&plant, &mixer, dir * cfg.speed)?,
        None => hover_trim(&mixer, &cfg.params),
    };
    let setpoint = trim.euler + cfg.scenario.step_setpoint_of(cfg.step_deg);
    let speeds = trim.w.map(crate::mixer::signed_sqrt);
    let mut x0 = State::at_rest(trim.euler, speeds);
    x0.velocity = trim.velocity;
    let collective = CollectiveTrim {
        u1: trim.u1,
        vertical: trim.u1 * trim.euler.x.cos() * trim.euler.y.cos(),
        z_ref: 0.0,
    };
    Ok((
        ClosedLoop::new(plant, mixer, controller, setpoint, collective),
        x0,
    ))
}

/// The `options` object of a closed-loop run's summary: the modelling options, the
/// controller's and the scenario's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptionsSummary {
    /// The modelling options and the parameters they switch on.
    #[serde(flatten)]
    pub model: ModelSummary,
    /// Derivative mode.
    pub derivative: String,
    /// Filter N, 1/s.
    pub filter_n: f64,
    /// Collective law.
    pub collective: String,
    /// "continuous" or the sample rate in Hz.
    pub timing: String,
    /// Scenario.
    pub scenario: String,
    /// Forward speed, m/s.
    pub speed: f64,
}

impl OptionsSummary {
    /// The options of `cfg`.
    pub fn new(cfg: &SimConfig) -> Self {
        let ControllerOptions {
            derivative,
            filter_n,
            collective,
            timing,
        } = cfg.controller;
        OptionsSummary {
            model: ModelSummary::new(&cfg.model, &cfg.params),
            derivative: derivative.name().into(),
            filter_n,
            collective: match collective {
                Collective::Constant => "constant".into(),
                Collective::AltitudeHold { .. } => "altitude-hold".into(),
            },
            timing: timing.to_string(),
            scenario: cfg.scenario.name().into(),
            speed: cfg.speed,
        }
    }
}

/// What a closed-loop run reports of its own: its options, and for an attitude step
/// its step response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedLoopSetup {
    /// Every option by name.
    pub options: OptionsSummary,
    /// The step response of the commanded axis (roll45, pitch45, yaw45, diag45; `None`
    /// for the other scenarios and for a run that ended early).
    pub step_response: Option<StepResponse>,
}

impl RunKind for ClosedLoopSetup {
    const FINAL_KEY: &'static str = "final_state";
    fn entries<M: SerializeMap>(&self, map: &mut M) -> std::result::Result<(), M::Error> {
        map.serialize_entry("options", &self.options)?;
        map.serialize_entry("step_response", &self.step_response)
    }
}

/// The attitude step of scenario `kind` flown by `sys` from `x0`: from the initial
/// attitude to the set-point for the step scenarios, the set-point held for the others.
pub fn attitude_step<const R: usize>(
    sys: &ClosedLoop<R>,
    x0: &State<R>,
    kind: ScenarioKind,
) -> AttitudeStep {
    if kind.step_setpoint().norm() > 0.0 {
        AttitudeStep::new(&sys.plant().euler(x0), &sys.setpoint())
    } else {
        AttitudeStep::held(&sys.setpoint())
    }
}

/// Feeds every sample's attitude quaternion to an [`AttitudeStep`].
struct StepProbe<'a>(&'a mut AttitudeStep);

impl<const R: usize> Observer<R> for StepProbe<'_> {
    fn observe(&mut self, t: f64, x: &State<R>, _out: &Outputs<R>) -> Result<()> {
        self.0.push(t, &x.quaternion);
        Ok(())
    }
}

/// The summary of a closed-loop run; the field names are the JSON keys (the options
/// under `options`).
pub type Summary = run::Summary<ClosedLoopSetup>;

/// The `options` object of a run's summary.
pub fn options_summary(cfg: &SimConfig) -> OptionsSummary {
    OptionsSummary::new(cfg)
}

impl Run for SimConfig {
    type Setup = ClosedLoopSetup;

    fn rotor_count(&self) -> usize {
        SimConfig::rotor_count(self)
    }

    fn run<const R: usize>(&self, observer: &mut impl Observer<R>) -> Result<Summary> {
        let grid = self.grid()?;
        let stride = self.stride(&grid)?;
        let (mut sys, x0) = build::<R>(self)?;
        let sample = |sys: &mut ClosedLoop<R>, i: u64, t: f64, x: &mut State<R>| {
            if let Some(k) = stride
                && i % k == 0
            {
                sys.sample(x);
                // The new held command sets the (instantaneous) rotor speeds now.
                sys.project(t, x);
            }
        };
        let mut attitude = attitude_step(&sys, &x0, self.scenario);
        let end = run::execute(
            &mut sys,
            x0,
            &grid,
            self.integrator,
            sample,
            &mut (StepProbe(&mut attitude), observer),
        )?;
        Ok(self.summary(&grid, &attitude, Engine::Readable, &end))
    }
}

impl SimConfig {
    /// The summary of a run of this configuration that `engine` flew on `grid` and that
    /// ended in `end`, `attitude` having seen every sample.
    pub fn summary<const R: usize>(
        &self,
        grid: &Grid,
        attitude: &AttitudeStep,
        engine: Engine,
        end: &run::RunEnd<R>,
    ) -> Summary {
        run::Summary::new(
            self.frame_name(),
            self.model.model.name(),
            ClosedLoopSetup {
                options: OptionsSummary::new(self),
                step_response: attitude.response(),
            },
            grid,
            self.integrator,
            engine,
            end,
        )
    }
}

/// Runs `cfg` with `R` rotors (its rotor count), passing every sample to `observer`.
pub fn simulate<const R: usize>(
    cfg: &SimConfig,
    observer: &mut impl Observer<R>,
) -> Result<Summary> {
    cfg.run::<R>(observer)
}

/// Runs `cfg` at its rotor count, writing the CSV trajectory to `csv` when given (on a
/// second thread: [`crate::run::run_any`]).
pub fn simulate_any(cfg: &SimConfig, csv: Option<(&mut dyn Write, &str)>) -> Result<Summary> {
    run::run_any(cfg, csv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_refuses_what_build_refuses() {
        // A custom layout of four rotors all spinning one way has no yaw authority: its
        // grid, speed and controller options are fine, but the mixer refuses it when
        // the loop is built, and `check` says so before any run, with the same error.
        let mut cfg = SimConfig::new(Frame::Cross, Model::Paper, ScenarioKind::Hover);
        let arm = 0.2;
        let one_way = |x, y| crate::frame::Rotor {
            x,
            y,
            spin: crate::frame::Spin::CounterClockwise,
        };
        cfg.rotors = Some(vec![
            one_way(arm, 0.0),
            one_way(0.0, arm),
            one_way(-arm, 0.0),
            one_way(0.0, -arm),
        ]);
        cfg.grid().expect("the grid and options are valid");
        let built = build::<4>(&cfg).expect_err("the build fails");
        let checked = cfg.check().expect_err("the check fails");
        assert_eq!(checked.to_string(), built.to_string());
        assert!(matches!(checked, Error::Layout { .. }), "{checked}");
    }

    #[test]
    fn a_level_flight_trim_the_iteration_does_not_find_is_refused() {
        // Body drag a hundred times larger across x and y than along z, at 20 m/s on
        // the reference model: the fixed-point iteration does not settle (its residual
        // stays hundreds of newtons, finite), and the speed is refused rather than an
        // unbalanced trim returned.
        let mut cfg = SimConfig::new(Frame::Cross, Model::Reference, ScenarioKind::Forward);
        cfg.params = cfg.params.with(|p| p.drag = [1.0, 1.0, 0.01]).unwrap();
        let geometry = cfg.geometry::<4>().unwrap();
        let mixer = Mixer::new(&geometry, &cfg.params).unwrap();
        let plant = Plant::new(cfg.params, &geometry, cfg.model);
        let out = level_flight_trim(&plant, &mixer, Vector3::x() * 20.0);
        assert!(
            matches!(out, Err(Error::InvalidValue { .. })),
            "{:?}",
            out.map(|t| t.residual)
        );
    }

    #[test]
    fn the_forward_trim_collective_holds_the_weight_on_the_paper_model() {
        // The paper model's drag is along the (level) velocity, so at the level-flight
        // trim the thrust's vertical part u1 cos φ cos θ is the weight alone, to the
        // round-off of the product (a few ε of it), while u1 itself is larger.
        for (frame, scenario) in [
            (Frame::Plus, ScenarioKind::Forward),
            (Frame::Cross, ScenarioKind::Forward),
            (Frame::Plus, ScenarioKind::ForwardDiag),
            (Frame::Cross, ScenarioKind::ForwardDiag),
        ] {
            let mut cfg = SimConfig::new(frame, Model::Paper, scenario);
            cfg.speed = 15.0;
            let (closed, _) = build::<4>(&cfg).unwrap();
            let trim = closed.trim();
            let weight = cfg.params.weight();
            assert!(trim.u1 > 1.01 * weight, "{frame}: u1 {}", trim.u1);
            assert!(
                (trim.vertical - weight).abs() <= 8.0 * f64::EPSILON * weight,
                "{frame}: vertical {} N, weight {weight} N",
                trim.vertical
            );
        }
    }

    #[test]
    fn each_step_scenario_steps_its_own_angles() {
        use ScenarioKind::*;
        let a = 45f64.to_radians();
        // Roll, pitch and yaw: 45° on their own axis, nothing on the others.
        for (kind, axis) in [(Roll45, 0), (Pitch45, 1), (Yaw45, 2)] {
            let step = kind.step_setpoint();
            for i in 0..3 {
                assert_eq!(step[i], if i == axis { a } else { 0.0 }, "{kind:?}[{i}]");
            }
        }
        // The diagonal: the same 45° tilt shared equally by roll and pitch, so that the
        // vector's length is 45° (to round-off: a/√2 is rounded twice).
        let d = Diag45.step_setpoint();
        assert_eq!((d.x, d.z), (d.y, 0.0));
        assert!((d.norm() - a).abs() <= 4.0 * f64::EPSILON * a, "{d}");
        for kind in [Hover, Forward, ForwardDiag] {
            assert_eq!(kind.step_setpoint(), Vector3::zeros(), "{kind:?}");
        }
    }

    #[test]
    fn the_forward_scenarios_fly_level_unit_directions() {
        use ScenarioKind::*;
        assert_eq!(Forward.flight_direction(), Some(Vector3::x()));
        let d = ForwardDiag.flight_direction().expect("a direction");
        assert_eq!((d.x, d.z), (d.y, 0.0));
        assert!((d.norm() - 1.0).abs() <= 2.0 * f64::EPSILON, "{d}");
        for kind in [Hover, Roll45, Pitch45, Yaw45, Diag45] {
            assert_eq!(kind.flight_direction(), None, "{kind:?}");
        }
    }

    #[test]
    fn the_level_flight_trim_converges_well_inside_its_cap() {
        for frame in Frame::QUADS {
            for model in Model::ALL {
                for speed in [DEFAULT_SPEED, 15.0] {
                    let cfg = SimConfig::new(frame, model, ScenarioKind::Forward);
                    let geometry = cfg.geometry::<4>().unwrap();
                    let mixer = Mixer::new(&geometry, &cfg.params).unwrap();
                    let plant = Plant::new(cfg.params, &geometry, cfg.model);
                    let trim = level_flight_trim(&plant, &mixer, Vector3::x() * speed).unwrap();
                    // The documented rate (2 for the paper model, 3 for the reference
                    // model), with one iteration of slack.
                    let most = if model == Model::Paper { 3 } else { 4 };
                    assert!(
                        trim.iterations <= most,
                        "{frame} {model} {speed} m/s: {} iterations",
                        trim.iterations
                    );
                    // Converged to round-off of the weight (about 8 N): measured ≤ 2e-15 N.
                    assert!(
                        trim.residual <= 1e-12 * cfg.params.weight(),
                        "{}",
                        trim.residual
                    );
                }
            }
        }
    }
}

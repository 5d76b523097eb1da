//! Open-loop inputs and replay: the plant driven by given rotor speeds, squared rotor
//! speeds or a body wrench, without the PID.
//!
//! # Signal flow
//! input u(t) → (by kind) commanded rotor speeds, through the motor limits → (through
//! the motor lag when τ_m > 0) actual rotor speeds → wrench, Ω_r and power → the
//! rigid-body derivative of [`crate::dynamics::Plant`], with every modelling switch of
//! `simulate`. The controller states of [`State`] stay zero.
//!
//! | kind | values | commanded speeds with limits on | with limits off |
//! |---|---|---|---|
//! | `rotor-speeds` | Ω_i, rad/s, one per rotor | Ω_i clipped to [Ω_min, Ω_max] | Ω_i as given (signed: reversible rotor) |
//! | `omega-squared` | w_i = Ω_i², rad²/s², one per rotor | √ of w_i clipped to [Ω_min², Ω_max²] | sign(w_i) √\|w_i\| |
//! | `wrench` | (u1, u2, u3, u4), N and N·m | the mixer B⁺ u clipped, as in `simulate` | B⁺ u unclipped |
//!
//! Clipping is never silent: the trajectory's `limit_active` column and the summary's
//! `saturated_fraction` report it. The trajectory's `u1_n..u4_nm` columns hold the
//! wrench the input asks for before the limits (for `wrench`, u itself; for the other
//! kinds B · Ω|Ω| of the requested values). With τ_m > 0 the commanded speeds drive
//! Ω̇_i = (Ω_cmd,i − Ω_i)/τ_m; with τ_m = 0 the rotors follow the command at once.
//! (The `omega_i_rad_s` columns of a `simulate` trajectory are the actual speeds: to
//! replay them as they were flown, replay with τ_m = 0, or they pass through the lag a
//! second time.)
//!
//! # Replaying a closed-loop run
//! A `simulate` run with a sampled controller (`--timing <Hz>`, a whole multiple of dt)
//! holds its rotor commands between samples, exactly as the zero-order hold does, so
//! `replay --input <its CSV> --tau-m 0` reproduces its trajectory to round-off. A
//! continuous controller's speeds are smooth: `--hold linear` reproduces that run to
//! O(dt²) (the interpolation error dt²/8 · max|Ω̈|), the zero-order hold only to O(dt).
//!
//! # Sources and hold modes
//! A source is either constant values (`--rotor-speeds 390,390,397,397`) or a CSV time
//! series (`--input log.csv`). Between rows the input is held:
//! - `zoh` (default): zero-order hold, u(t) = row k for t_k ≤ t < t_{k+1}. Each step of
//!   the integrator from t0 to t1 uses the rows of [t0, t1): the derivative evaluated at
//!   the end of a step takes the limit from the left, so that a row at t1 takes effect
//!   at the start of the next step, as the zero-order hold of a sampled controller does.
//!   Row times within 10⁻⁹ (1 + |t|) s of a step boundary count as on it.
//! - `linear`: linear interpolation between neighbouring rows.
//!
//! Both modes hold the first row before it and the last row after it (no
//! extrapolation). When the duration is not given and the source is a file, the run
//! lasts until the last row.
//!
//! # Input CSV
//! A header line, then one row per time. Columns are found by name; their order is
//! free and other columns are ignored (so the trajectory CSV of `simulate` is a valid
//! input). Cells may carry spaces around them; no quoting.
//! - time: `t_s` (or `t`), s; strictly increasing; the first row at or before t = 0;
//! - `rotor-speeds`: `omega_1_rad_s` … `omega_n_rad_s`;
//! - `omega-squared`: `omega_sq_1_rad2_s2` … `omega_sq_n_rad2_s2`;
//! - `wrench`: `u1_n`, `u2_nm`, `u3_nm`, `u4_nm`.
//!
//! Parsing is strict: a missing column, a row with the wrong number of fields, a cell
//! that is not a finite number, a time that does not increase, an empty file or a file
//! without data rows is an [`Error::Input`] naming the line, the column (lines and
//! columns counted from 1; the column is the field number) and the [`InputFault`].
//!
//! # Initial state
//! Position and velocity in the world frame (default 0), attitude as Z-Y-X Euler angles
//! in degrees or a quaternion (w, x, y, z) (default level), body rates (default 0), rotor
//! speeds (default the hover trim; a state only when τ_m > 0). A quaternion whose norm
//! is within [`QUATERNION_TOLERANCE`] of 1 is used as given (renormalised to round-off);
//! any other finite non-zero quaternion is normalised and the summary says so
//! (`initial.quaternion_normalised`, `initial.quaternion_input_norm`).
//!
//! # The run
//! A replay runs on the shared engine of [`crate::run`]: the same grid checks, step
//! loop, envelope check, recorders and summary as `simulate`; its summary is the
//! closed loop's without the controller's options, with the input and the initial
//! state ([`ReplaySetup`]).
//!
//! # Settings file
//! `--config file.toml` takes the keys of [`crate::config`] that apply to every run
//! (`frame`, `model`, `duration`, `dt`, `integrator`, `[options]`, `[params]`) and:
//!
//! ```toml
//! [input]
//! kind = "rotor-speeds"           # rotor-speeds, omega-squared, wrench
//! values = [390, 390, 397, 397]   # constant input, or:
//! # file = "log.csv"              # a CSV time series
//! hold = "zoh"                    # zoh or linear
//!
//! [initial]
//! position = [0, 0, 0]            # m, world
//! velocity = [0, 0, 0]            # m/s, world
//! euler_deg = [0, 0, 0]           # roll, pitch, yaw in degrees, or:
//! # quaternion = [1, 0, 0, 0]     # w, x, y, z
//! body_rates = [0, 0, 0]          # p, q, r in rad/s
//! rotor_speeds = [393.4, 393.4, 393.4, 393.4]  # rad/s
//! ```
//!
//! Flags override the file; an input flag replaces the file's input source, an
//! attitude flag the file's attitude.

use crate::closed_loop::Outputs;
use crate::config::{Command, Settings, read_text};
pub use crate::config::{InitialPatch, InputPatch};
use crate::dynamics::{ModelOptions, Plant, State, quaternion_from_euler};
use crate::error::{Error, FileKind, InputFault, Result};
use crate::frame::Frame;
use crate::integrate::{Integrator, System};
use crate::mixer::{Mix, Mixer, signed_sqrt};
use crate::params::Params;
use crate::run::{self, FinalState, Grid, Instrumented, ModelSummary, Observer, Run, RunKind};
use nalgebra::{SVector, Vector3, Vector4};
use serde::Serialize;
use serde::ser::SerializeMap;
use std::io::Write;

/// Largest deviation of a given quaternion's norm from 1 that is taken as round-off
/// (a quaternion printed with seven significant digits is unit to about 10⁻⁷).
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

mod input;
#[cfg(test)]
mod tests;

pub use input::*;

/// Where the input values come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// The same values for the whole run.
    Constant(Vec<f64>),
    /// A time series.
    Table(InputTable),
}

/// An open-loop input: its kind, its source and the hold between rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// What the values are.
    pub kind: InputKind,
    /// Where they come from.
    pub source: Source,
    /// How a time series is held between rows.
    pub hold: Hold,
}

/// The initial attitude as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Attitude {
    /// Z-Y-X Euler angles (roll, pitch, yaw), degrees.
    EulerDeg(Vector3<f64>),
    /// Quaternion (w, x, y, z), body→world.
    Quaternion(Vector4<f64>),
}

/// The initial state as given (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Initial {
    /// m, world.
    pub position: Vector3<f64>,
    /// m/s, world.
    pub velocity: Vector3<f64>,
    /// Attitude.
    pub attitude: Attitude,
    /// (p, q, r), rad/s.
    pub body_rates: Vector3<f64>,
    /// Rotor speeds, rad/s (None: the hover trim).
    pub rotor_speeds: Option<Vec<f64>>,
}

impl Default for Initial {
    fn default() -> Self {
        Initial {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            attitude: Attitude::EulerDeg(Vector3::zeros()),
            body_rates: Vector3::zeros(),
            rotor_speeds: None,
        }
    }
}

/// One open-loop run, as plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayConfig {
    /// Frame preset.
    pub frame: Frame,
    /// Vehicle parameters (Jr and τ_m included).
    pub params: Params,
    /// Modelling choices.
    pub model: ModelOptions,
    /// Duration, s.
    pub duration: f64,
    /// Step (output interval for dopri5), s.
    pub dt: f64,
    /// Integration method.
    pub integrator: Integrator,
    /// The input.
    pub input: Input,
    /// The initial state.
    pub initial: Initial,
}

impl ReplayConfig {
    /// The paper's parameters and the model's defaults for `frame`, `input`, at rest in
    /// the hover trim, 10 s at 1 ms with RK4.
    pub fn new(frame: Frame, model: crate::dynamics::Model, input: Input) -> Self {
        ReplayConfig {
            frame,
            params: frame.paper_params(),
            model: ModelOptions::defaults(model),
            duration: run::DEFAULT_DURATION,
            dt: run::DEFAULT_DT,
            integrator: run::DEFAULT_INTEGRATOR,
            input,
            initial: Initial::default(),
        }
    }

    /// The run's grid, checked ([`Grid::new`]).
    pub fn grid(&self) -> Result<Grid> {
        Grid::new(self.duration, self.dt)
    }

    /// The number of steps; checks dt, the duration and the step budget.
    pub fn steps(&self) -> Result<u64> {
        Ok(self.grid()?.steps())
    }
}

/// The plant driven by an open-loop input: a [`System`] beside
/// [`crate::closed_loop::ClosedLoop`].
#[derive(Debug, Clone, PartialEq)]
pub struct Replay<const R: usize> {
    plant: Plant<R>,
    mixer: Mixer<R>,
    input: Input,
    omega_min: f64,
    omega_max: f64,
    /// The step being taken (NaN outside a step).
    step: (f64, f64),
}

/// Most values one input row holds (eight rotors).
const MAX_WIDTH: usize = 8;

impl<const R: usize> Replay<R> {
    /// The plant `plant` with mixer `mixer` driven by `input`; checks the input's width
    /// and values.
    pub fn new(plant: Plant<R>, mixer: Mixer<R>, input: Input) -> Result<Self> {
        let width = input.kind.width(R);
        if width > MAX_WIDTH {
            return Err(Error::invalid(
                "input",
                width,
                format!("at most {MAX_WIDTH} values per row"),
            ));
        }
        match &input.source {
            Source::Constant(v) => {
                if v.len() != width {
                    return Err(Error::invalid(
                        input.kind.name(),
                        join(v),
                        format!(
                            "needs {width} comma-separated values ({})",
                            input.kind.columns(R).join(", ")
                        ),
                    ));
                }
                for x in v {
                    crate::error::ensure_finite(input.kind.name(), *x)?;
                }
            }
            Source::Table(t) => {
                if t.width != width || t.times.is_empty() {
                    return Err(Error::invalid(
                        "input",
                        &t.path,
                        format!("needs {width} values per row and at least one row"),
                    ));
                }
            }
        }
        let limits = mixer.limits();
        Ok(Replay {
            omega_min: limits.w_min.sqrt(),
            omega_max: limits.w_max.sqrt(),
            plant,
            mixer,
            input,
            step: (f64::NAN, f64::NAN),
        })
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<R> {
        &self.plant
    }

    /// The mixer.
    pub fn mixer(&self) -> &Mixer<R> {
        &self.mixer
    }

    /// The input.
    pub fn input(&self) -> &Input {
        &self.input
    }

    /// The input values at t (`from_left`: the zero-order hold's limit from the left).
    fn values(&self, t: f64, from_left: bool) -> [f64; MAX_WIDTH] {
        let mut buf = [0.0; MAX_WIDTH];
        let w = self.input.kind.width(R);
        match &self.input.source {
            Source::Constant(v) => buf[..w].copy_from_slice(v),
            Source::Table(table) => table.eval(t, self.input.hold, from_left, &mut buf[..w]),
        }
        buf
    }

    /// The command at t: the wrench asked for before the limits, the mixer's record and
    /// the commanded rotor speeds after the limits.
    fn command(&self, t: f64, from_left: bool) -> (Vector4<f64>, Mix<R>, SVector<f64, R>) {
        let v = self.values(t, from_left);
        let limits_on = self.plant.options().limits;
        let limits = self.mixer.limits();
        match self.input.kind {
            InputKind::RotorSpeeds => {
                // Speeds as their signed squares Ω|Ω| through the limits on Ω²: the
                // square root of a rounded square gives the speed back exactly.
                let requested = SVector::<f64, R>::from_fn(|i, _| v[i] * v[i].abs());
                let mix = limits.clip(requested, limits_on);
                (self.mixer.wrench(&requested), mix, mix.speeds())
            }
            InputKind::OmegaSquared => {
                let requested = SVector::<f64, R>::from_fn(|i, _| v[i]);
                let mix = limits.clip(requested, limits_on);
                (self.mixer.wrench(&requested), mix, mix.speeds())
            }
            InputKind::Wrench => {
                let u = Vector4::new(v[0], v[1], v[2], v[3]);
                let mix = self.mixer.mix(&u, limits_on);
                (u, mix, mix.speeds())
            }
        }
    }

    /// Actual rotor speeds and their rates for the commanded speeds `cmd`.
    fn rotors(&self, x: &State<R>, cmd: &SVector<f64, R>) -> (SVector<f64, R>, SVector<f64, R>) {
        crate::mixer::motor_response(self.plant.params().tau_m, &x.rotor_speeds, cmd)
    }

    /// True when the derivative at t belongs to the end of the current step (where the
    /// zero-order hold takes its limit from the left).
    fn at_step_end(&self, t: f64) -> bool {
        let (t0, t1) = self.step;
        self.input.hold == Hold::Zoh && t >= t1 - STEP_END_FRACTION * (t1 - t0)
    }

    /// The signals at (t, x), with the input's value at t (right-continuous).
    pub fn outputs(&self, t: f64, x: &State<R>) -> Outputs<R> {
        let euler = self.plant.euler(x);
        let (command, mix, cmd) = self.command(t, false);
        let (speeds, _) = self.rotors(x, &cmd);
        Outputs::of(&self.plant, euler, command, mix, speeds)
    }
}

impl<const R: usize> System for Replay<R> {
    type State = State<R>;

    fn derivative(&self, t: f64, x: &State<R>) -> State<R> {
        let (_, _, cmd) = self.command(t, self.at_step_end(t));
        let (speeds, accel) = self.rotors(x, &cmd);
        let mut d = self.plant.rigid_body(x, &speeds, &accel);
        d.rotor_speeds = accel;
        d
    }

    /// Normalises the quaternion, derives the other attitude and, with instantaneous
    /// motors, records the commanded speeds at t as the actual ones.
    fn project(&self, t: f64, x: &mut State<R>) {
        self.plant.sync_attitude(x);
        if self.plant.params().tau_m == 0.0 {
            x.rotor_speeds = self.command(t, false).2;
        }
    }
}

impl<const R: usize> Instrumented<R> for Replay<R> {
    fn signals(&self, t: f64, x: &State<R>) -> Outputs<R> {
        self.outputs(t, x)
    }

    fn begin_step(&mut self, t0: f64, t1: f64) {
        self.step = (t0, t1);
    }
}

fn join(v: &[f64]) -> String {
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

fn vec3(field: &str, v: Vector3<f64>) -> Result<Vector3<f64>> {
    for x in v.iter() {
        crate::error::ensure_finite(field, *x)?;
    }
    Ok(v)
}

/// How the initial attitude was taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AttitudeReport {
    /// The norm of the given quaternion (None when Euler angles were given).
    pub quaternion_input_norm: Option<f64>,
    /// True when the given quaternion was further than [`QUATERNION_TOLERANCE`] from
    /// unit norm and was normalised.
    pub quaternion_normalised: bool,
}

/// The replay system and its initial state for `cfg`.
pub fn build<const R: usize>(cfg: &ReplayConfig) -> Result<(Replay<R>, State<R>, AttitudeReport)> {
    let geometry = cfg.frame.geometry::<R>(cfg.params.arm_length)?;
    let mixer = Mixer::new(&geometry, &cfg.params)?;
    let plant = Plant::new(cfg.params, &geometry, cfg.model);
    let sys = Replay::new(plant, mixer, cfg.input.clone())?;
    let ini = &cfg.initial;
    let mut report = AttitudeReport {
        quaternion_input_norm: None,
        quaternion_normalised: false,
    };
    let quaternion = match ini.attitude {
        Attitude::EulerDeg(e) => quaternion_from_euler(&vec3("euler_deg", e)?.map(f64::to_radians)),
        Attitude::Quaternion(q) => {
            let n = q.norm();
            if !n.is_finite() || n == 0.0 {
                return Err(Error::invalid(
                    "quaternion",
                    join(q.as_slice()),
                    "must be finite and non-zero (w,x,y,z; unit norm)",
                ));
            }
            report.quaternion_input_norm = Some(n);
            report.quaternion_normalised = (n - 1.0).abs() > QUATERNION_TOLERANCE;
            q / n
        }
    };
    let speeds = match &ini.rotor_speeds {
        None => sys.mixer.hover().map(signed_sqrt),
        Some(v) => {
            if v.len() != R {
                return Err(Error::invalid(
                    "initial rotor_speeds",
                    join(v),
                    format!("needs {R} comma-separated values, one per rotor"),
                ));
            }
            for (i, w) in v.iter().enumerate() {
                crate::error::ensure_finite("initial rotor_speeds", *w)?;
                if cfg.model.limits && (*w < sys.omega_min || *w > sys.omega_max) {
                    return Err(Error::invalid(
                        "initial rotor_speeds",
                        join(v),
                        format!(
                            "rotor {} at {w} rad/s is outside the motor limits [{}, {}] rad/s (or turn --limits off)",
                            i + 1,
                            sys.omega_min,
                            sys.omega_max
                        ),
                    ));
                }
            }
            SVector::<f64, R>::from_fn(|i, _| v[i])
        }
    };
    let mut x0 = State {
        position: vec3("position", ini.position)?,
        velocity: vec3("velocity", ini.velocity)?,
        quaternion,
        euler: crate::dynamics::euler_from_quaternion(&quaternion),
        body_rates: vec3("body_rates", ini.body_rates)?,
        rotor_speeds: speeds,
        ..State::zeros()
    };
    if let Attitude::EulerDeg(e) = ini.attitude {
        // Keep the angles as given (no wrap through the quaternion) for the paper model.
        x0.euler = e.map(f64::to_radians);
    }
    Ok((sys, x0, report))
}

/// The `input` object of the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputSummary {
    /// Input kind.
    pub kind: String,
    /// `constant` or the CSV path.
    pub source: String,
    /// Hold mode.
    pub hold: String,
    /// The constant values (None for a file).
    pub values: Option<Vec<f64>>,
    /// Columns used (empty for constant values).
    pub columns: Vec<String>,
    /// Rows of the file (0 for constant values).
    pub rows: usize,
    /// Time of the first row, s.
    pub first_time_s: Option<f64>,
    /// Time of the last row, s.
    pub last_time_s: Option<f64>,
}

/// The initial state of a replay, with how its attitude was taken.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InitialSummary {
    /// The state.
    #[serde(flatten)]
    pub state: FinalState,
    /// How the attitude was taken.
    #[serde(flatten)]
    pub attitude: AttitudeReport,
}

/// What a replay reports of its own: its input, its modelling options (those of a
/// closed-loop run without the controller's) and its initial state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplaySetup {
    /// The input.
    pub input: InputSummary,
    /// Every modelling option by name.
    pub options: ModelSummary,
    /// The initial state.
    pub initial: InitialSummary,
}

impl RunKind for ReplaySetup {
    const FINAL_KEY: &'static str = "final";
    fn entries<M: SerializeMap>(&self, map: &mut M) -> std::result::Result<(), M::Error> {
        map.serialize_entry("input", &self.input)?;
        map.serialize_entry("options", &self.options)?;
        map.serialize_entry("initial", &self.initial)
    }
}

/// The summary of a replay: the run's [`crate::run::Summary`] with a [`ReplaySetup`];
/// the field names are the JSON keys (the final state under `final`).
pub type ReplaySummary = run::Summary<ReplaySetup>;

fn input_summary(input: &Input) -> InputSummary {
    let (source, values, columns, rows, first, last) = match &input.source {
        Source::Constant(v) => (
            "constant".to_string(),
            Some(v.clone()),
            vec![],
            0,
            None,
            None,
        ),
        Source::Table(t) => (
            t.path.clone(),
            None,
            t.columns.clone(),
            t.times.len(),
            t.times.first().copied(),
            t.times.last().copied(),
        ),
    };
    InputSummary {
        kind: input.kind.name().into(),
        source,
        hold: input.hold.name().into(),
        values,
        columns,
        rows,
        first_time_s: first,
        last_time_s: last,
    }
}

impl Run for ReplayConfig {
    type Setup = ReplaySetup;

    fn rotor_count(&self) -> usize {
        self.frame.rotor_count()
    }

    fn run<const R: usize>(&self, observer: &mut impl Observer<R>) -> Result<ReplaySummary> {
        let grid = self.grid()?;
        let (mut sys, x0, report) = build::<R>(self)?;
        let mut initial = None;
        let start = |sys: &mut Replay<R>, i: u64, t: f64, x: &mut State<R>| {
            if i == 0 {
                // With instantaneous motors the rotors follow the input from t = 0.
                sys.project(t, x);
                initial = Some(FinalState::new(x, &sys.plant.euler(x)));
            }
        };
        let end = run::execute(&mut sys, x0, &grid, self.integrator, start, observer)?;
        let setup = ReplaySetup {
            input: input_summary(&self.input),
            options: ModelSummary::new(&self.model, &self.params),
            initial: InitialSummary {
                state: initial.unwrap_or_else(|| FinalState::new(&x0, &x0.euler)),
                attitude: report,
            },
        };
        Ok(run::Summary::new(
            self.frame.name(),
            self.model.model.name(),
            setup,
            &grid,
            self.integrator,
            run::Engine::Readable,
            &end,
        ))
    }
}

/// Runs `cfg` with `R` rotors (its preset's count), passing every sample to `observer`.
pub fn replay<const R: usize>(
    cfg: &ReplayConfig,
    observer: &mut impl Observer<R>,
) -> Result<ReplaySummary> {
    cfg.run::<R>(observer)
}

/// Runs `cfg` at its preset's rotor count, writing the CSV trajectory (the columns of
/// `simulate`) to `csv` when given (on a second thread: [`crate::run::run_any`]).
pub fn replay_any(
    cfg: &ReplayConfig,
    csv: Option<(&mut dyn Write, &str)>,
) -> Result<ReplaySummary> {
    run::run_any(cfg, csv)
}

fn fixed<const N: usize>(field: &str, v: &[f64], what: &str) -> Result<nalgebra::SVector<f64, N>> {
    if v.len() != N {
        return Err(Error::invalid(
            field,
            join(v),
            format!("needs {N} comma-separated values ({what})"),
        ));
    }
    Ok(nalgebra::SVector::<f64, N>::from_fn(|i, _| v[i]))
}

impl ReplayConfig {
    /// The replay `settings` describe (frame plus, paper model by default); reads the
    /// input file if one is named. The settings of a closed-loop run only (scenario,
    /// speed, controller, a user-defined layout) are errors here.
    pub fn from_settings(settings: &Settings) -> Result<ReplayConfig> {
        settings.reject_keys_of_other_commands(Command::Replay)?;
        resolve(settings)
    }
}

/// The replay of `settings` (see [`ReplayConfig::from_settings`]).
fn resolve(settings: &Settings) -> Result<ReplayConfig> {
    let this = settings;
    let common = this.common()?;
    let i = &this.input;
    let kind: InputKind = i.kind.as_deref().unwrap_or("rotor-speeds").parse()?;
    let hold: Hold = i.hold.as_deref().unwrap_or("zoh").parse()?;
    let rotors = common.frame.rotor_count();
    let source = match (&i.values, &i.file) {
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                "input",
                "values and file",
                "give either constant values or a file, not both",
            ));
        }
        (None, None) => {
            return Err(Error::invalid(
                "input",
                "none",
                "give one of --rotor-speeds, --omega-squared, --wrench or --input <file.csv> (or [input] values/file in the config)",
            ));
        }
        (Some(v), None) => Source::Constant(v.clone()),
        (None, Some(path)) => Source::Table(read_csv(path, kind, rotors)?),
    };
    let duration = match (this.duration, &source) {
        (Some(d), _) => d,
        (None, Source::Table(t)) => t.times.last().copied().unwrap_or(0.0),
        (None, Source::Constant(_)) => run::DEFAULT_DURATION,
    };
    let n = &this.initial;
    let attitude = match (&n.euler_deg, &n.quaternion) {
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                "attitude",
                "euler_deg and quaternion",
                "give either Euler angles or a quaternion, not both",
            ));
        }
        (Some(e), None) => {
            Attitude::EulerDeg(fixed::<3>("euler-deg", e, "roll,pitch,yaw in degrees")?)
        }
        (None, Some(q)) => Attitude::Quaternion(fixed::<4>("quaternion", q, "w,x,y,z")?),
        (None, None) => Attitude::EulerDeg(Vector3::zeros()),
    };
    let v3 = |field: &str, v: &Option<Vec<f64>>, what: &str| -> Result<Vector3<f64>> {
        match v {
            Some(v) => fixed::<3>(field, v, what),
            None => Ok(Vector3::zeros()),
        }
    };
    let cfg = ReplayConfig {
        frame: common.frame,
        params: common.params,
        model: common.model,
        duration,
        dt: this.dt.unwrap_or(run::DEFAULT_DT),
        integrator: common.integrator,
        input: Input { kind, source, hold },
        initial: Initial {
            position: v3("position", &n.position, "x,y,z in m")?,
            velocity: v3("velocity", &n.velocity, "vx,vy,vz in m/s")?,
            attitude,
            body_rates: v3("body-rates", &n.body_rates, "p,q,r in rad/s")?,
            rotor_speeds: n.rotor_speeds.clone(),
        },
    };
    cfg.grid()?;
    Ok(cfg)
}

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
//! without data rows is an [`Error::Config`] naming the line and the column (lines and
//! columns counted from 1; the column is the field number).
//!
//! # Initial state
//! Position and velocity in the world frame (default 0), attitude as Z-Y-X Euler angles
//! in degrees or a quaternion (w, x, y, z) (default level), body rates (default 0), rotor
//! speeds (default the hover trim; a state only when τ_m > 0). A quaternion whose norm
//! is within [`QUATERNION_TOLERANCE`] of 1 is used as given (renormalised to round-off);
//! any other finite non-zero quaternion is normalised and the summary says so
//! (`initial.quaternion_normalised`, `initial.quaternion_input_norm`).
//!
//! # Settings file
//! `--config file.toml` takes the keys of `simulate` that apply (`frame`, `model`,
//! `duration`, `dt`, `integrator`, `[options]`, `[params]`; see [`crate::config`]) and:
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
use crate::config::{OptionsPatch, Settings};
use crate::dynamics::{ModelOptions, Plant, State, quaternion_from_euler};
use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::integrate::{Integrator, System};
use crate::mixer::{Mix, Mixer, signed_sqrt};
use crate::params::{Params, ParamsPatch};
use crate::scenario::{CsvWriter, FinalState, Instrumented, Observer, SimConfig, run_loop};
use nalgebra::{SVector, Vector3, Vector4};
use serde::{Deserialize, Serialize};
use std::io::Write;

/// Largest deviation of a given quaternion's norm from 1 that is taken as round-off
/// (a quaternion printed with seven significant digits is unit to about 10⁻⁷).
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// Row times within this many seconds (times 1 + |t|) of a step boundary count as on it.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// What the input values are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputKind {
    /// Rotor speeds Ω_i, rad/s.
    RotorSpeeds,
    /// Squared rotor speeds Ω_i², rad²/s².
    OmegaSquared,
    /// Body wrench (u1, u2, u3, u4), N and N·m.
    Wrench,
}

impl InputKind {
    /// Every kind.
    pub const ALL: [InputKind; 3] = [
        InputKind::RotorSpeeds,
        InputKind::OmegaSquared,
        InputKind::Wrench,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            InputKind::RotorSpeeds => "rotor-speeds",
            InputKind::OmegaSquared => "omega-squared",
            InputKind::Wrench => "wrench",
        }
    }

    /// Number of values for a vehicle with `rotors` rotors.
    pub fn width(self, rotors: usize) -> usize {
        match self {
            InputKind::Wrench => 4,
            _ => rotors,
        }
    }

    /// The CSV column names of this kind's values.
    pub fn columns(self, rotors: usize) -> Vec<String> {
        match self {
            InputKind::RotorSpeeds => (1..=rotors).map(|i| format!("omega_{i}_rad_s")).collect(),
            InputKind::OmegaSquared => (1..=rotors)
                .map(|i| format!("omega_sq_{i}_rad2_s2"))
                .collect(),
            InputKind::Wrench => ["u1_n", "u2_nm", "u3_nm", "u4_nm"]
                .map(String::from)
                .to_vec(),
        }
    }
}
crate::error::name_enum!(InputKind, "input kind");

/// How a time series is held between rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Hold {
    /// Zero-order hold.
    #[default]
    Zoh,
    /// Linear interpolation.
    Linear,
}

impl Hold {
    /// Every mode.
    pub const ALL: [Hold; 2] = [Hold::Zoh, Hold::Linear];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Hold::Zoh => "zoh",
            Hold::Linear => "linear",
        }
    }
}
crate::error::name_enum!(Hold, "hold mode");

/// Names accepted for the time column, in order of preference.
pub const TIME_COLUMNS: [&str; 2] = ["t_s", "t"];

/// A parsed input time series.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// Where it came from (for messages and the summary).
    pub path: String,
    /// The columns used, time first.
    pub columns: Vec<String>,
    /// Row times, s, strictly increasing.
    pub times: Vec<f64>,
    /// Row values, row-major, `width` per row.
    pub values: Vec<f64>,
    /// Values per row.
    pub width: usize,
}

impl InputTable {
    /// The values of row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        &self.values[k * self.width..(k + 1) * self.width]
    }

    /// Zero-order hold at t: the last row at or before t (from the left: strictly
    /// before t), the first row before the first time.
    fn zoh_index(&self, t: f64, from_left: bool) -> usize {
        let eps = TIME_TOLERANCE * (1.0 + t.abs());
        let n = if from_left {
            self.times.partition_point(|&tk| tk < t - eps)
        } else {
            self.times.partition_point(|&tk| tk <= t + eps)
        };
        n.saturating_sub(1)
    }

    /// The held values at t into `out`.
    fn eval(&self, t: f64, hold: Hold, from_left: bool, out: &mut [f64]) {
        let last = self.times.len() - 1;
        match hold {
            Hold::Zoh => out.copy_from_slice(self.row(self.zoh_index(t, from_left))),
            Hold::Linear => {
                if t <= self.times[0] {
                    out.copy_from_slice(self.row(0));
                } else if t >= self.times[last] {
                    out.copy_from_slice(self.row(last));
                } else {
                    let k = self.times.partition_point(|&tk| tk <= t).saturating_sub(1);
                    let (t0, t1) = (self.times[k], self.times[k + 1]);
                    let s = (t - t0) / (t1 - t0);
                    for ((o, a), b) in out.iter_mut().zip(self.row(k)).zip(self.row(k + 1)) {
                        *o = a + s * (b - a);
                    }
                }
            }
        }
    }
}

fn csv_error(path: &str, line: usize, column: usize, message: impl std::fmt::Display) -> Error {
    Error::Config {
        path: path.into(),
        message: format!("line {line}, column {column}: {message}"),
    }
}

/// Parses an input CSV (see the module docs) for `kind` on a vehicle with `rotors`
/// rotors; `path` names it in errors.
pub fn parse_csv(text: &str, path: &str, kind: InputKind, rotors: usize) -> Result<InputTable> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let wanted = kind.columns(rotors);
    if text.trim().is_empty() {
        return Err(csv_error(
            path,
            1,
            1,
            format!(
                "the file is empty: expected a header line naming `t_s` and {}",
                wanted.join(", ")
            ),
        ));
    }
    let lines: Vec<&str> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .collect();
    let header: Vec<&str> = lines[0].split(',').map(str::trim).collect();
    let n = header.len();
    for (i, name) in header.iter().enumerate() {
        if name.is_empty() {
            return Err(csv_error(path, 1, i + 1, "empty column name"));
        }
        if header[..i].contains(name) {
            return Err(csv_error(
                path,
                1,
                i + 1,
                format!("column `{name}` appears twice"),
            ));
        }
    }
    let listing = header.join(", ");
    let time_col = TIME_COLUMNS
        .iter()
        .find_map(|t| header.iter().position(|h| h == t))
        .ok_or_else(|| {
            csv_error(
                path,
                1,
                n + 1,
                format!("missing time column `t_s` (the header has: {listing})"),
            )
        })?;
    let mut cols = Vec::with_capacity(wanted.len());
    for w in &wanted {
        let c = header.iter().position(|h| h == w).ok_or_else(|| {
            csv_error(
                path,
                1,
                n + 1,
                format!("missing column `{w}` for input kind {kind} (the header has: {listing})"),
            )
        })?;
        cols.push(c);
    }
    let last_data = lines
        .iter()
        .rposition(|l| !l.trim().is_empty())
        .unwrap_or(0);
    let mut times = Vec::new();
    let mut values = Vec::new();
    for (idx, raw) in lines.iter().enumerate().take(last_data + 1).skip(1) {
        let line = idx + 1;
        if raw.trim().is_empty() {
            return Err(csv_error(path, line, 1, "empty line among the data rows"));
        }
        let fields: Vec<&str> = raw.split(',').map(str::trim).collect();
        if fields.len() != n {
            return Err(csv_error(
                path,
                line,
                fields.len().min(n) + 1,
                format!("{} fields, the header has {n}", fields.len()),
            ));
        }
        let cell = |c: usize| -> Result<f64> {
            let s = fields[c];
            let v: f64 = s.parse().map_err(|_| {
                csv_error(
                    path,
                    line,
                    c + 1,
                    format!("`{}`: `{s}` is not a number", header[c]),
                )
            })?;
            if !v.is_finite() {
                return Err(csv_error(
                    path,
                    line,
                    c + 1,
                    format!("`{}`: `{s}` is not a finite number", header[c]),
                ));
            }
            Ok(v)
        };
        let t = cell(time_col)?;
        match times.last() {
            None if t > TIME_TOLERANCE => {
                return Err(csv_error(
                    path,
                    line,
                    time_col + 1,
                    format!(
                        "`{}`: the first row is at {t} s; it must be at or before 0 s so that the input is defined from the start (shift the times)",
                        header[time_col]
                    ),
                ));
            }
            Some(&prev) if t <= prev => {
                return Err(csv_error(
                    path,
                    line,
                    time_col + 1,
                    format!(
                        "`{}`: time {t} s is not after the previous row's {prev} s (times must increase strictly)",
                        header[time_col]
                    ),
                ));
            }
            _ => {}
        }
        times.push(t);
        for &c in &cols {
            values.push(cell(c)?);
        }
    }
    if times.is_empty() {
        return Err(csv_error(path, 2, 1, "no data rows after the header"));
    }
    let mut columns = vec![header[time_col].to_string()];
    columns.extend(wanted);
    Ok(InputTable {
        path: path.into(),
        columns,
        times,
        values,
        width: kind.width(rotors),
    })
}

/// Reads and parses an input CSV file.
pub fn read_csv(path: &str, kind: InputKind, rotors: usize) -> Result<InputTable> {
    let bytes = std::fs::read(path).map_err(|e| Error::Config {
        path: path.into(),
        message: e.to_string(),
    })?;
    let text = String::from_utf8(bytes).map_err(|e| Error::Config {
        path: path.into(),
        message: format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })?;
    parse_csv(&text, path, kind, rotors)
}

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
        let base = SimConfig::new(frame, model, crate::scenario::ScenarioKind::Hover);
        ReplayConfig {
            frame,
            params: base.params,
            model: base.model,
            duration: base.duration,
            dt: base.dt,
            integrator: base.integrator,
            input,
            initial: Initial::default(),
        }
    }

    /// The number of steps; checks dt, the duration and the step budget.
    pub fn steps(&self) -> Result<u64> {
        let mut sim = SimConfig::new(
            self.frame,
            self.model.model,
            crate::scenario::ScenarioKind::Hover,
        );
        sim.duration = self.duration;
        sim.dt = self.dt;
        Ok(sim.steps()?.0)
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
        let sq = |w: f64| w * w.abs();
        let record = |requested: SVector<f64, R>, applied: SVector<f64, R>| {
            let clipped = (requested - applied).amax();
            Mix {
                requested,
                applied,
                saturated: clipped > 0.0,
                clipped,
            }
        };
        match self.input.kind {
            InputKind::RotorSpeeds => {
                let want = SVector::<f64, R>::from_fn(|i, _| v[i]);
                let speeds = if limits_on {
                    want.map(|w| w.clamp(self.omega_min, self.omega_max))
                } else {
                    want
                };
                let requested = want.map(sq);
                let mix = record(requested, speeds.map(sq));
                (self.mixer.wrench(&requested), mix, speeds)
            }
            InputKind::OmegaSquared => {
                let requested = SVector::<f64, R>::from_fn(|i, _| v[i]);
                let l = self.mixer.limits();
                let applied = if limits_on {
                    requested.map(|w| w.clamp(l.w_min, l.w_max))
                } else {
                    requested
                };
                let mix = record(requested, applied);
                (self.mixer.wrench(&requested), mix, applied.map(signed_sqrt))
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
        let tau = self.plant.params().tau_m;
        if tau > 0.0 {
            (x.rotor_speeds, (cmd - x.rotor_speeds) / tau)
        } else {
            (*cmd, SVector::zeros())
        }
    }

    /// True when the derivative at t belongs to the end of the current step (where the
    /// zero-order hold takes its limit from the left).
    fn at_step_end(&self, t: f64) -> bool {
        let (t0, t1) = self.step;
        self.input.hold == Hold::Zoh && t >= t1 - 1e-6 * (t1 - t0)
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

/// The modelling options of a replay, by name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayOptions {
    /// Drag law.
    pub drag: String,
    /// Eq 9 yaw term.
    pub c9: bool,
    /// Gyroscopic term.
    pub gyroscopic: bool,
    /// Rotor reaction torque.
    pub reaction: bool,
    /// Motor limits.
    pub limits: bool,
    /// Paper model: η̇ = T ω.
    pub exact_euler_rates: bool,
    /// Thrust-to-weight ratio of the upper limit, or "none".
    pub thrust_to_weight: String,
    /// Motor time constant, s.
    pub tau_m: f64,
    /// Rotor inertia, kg·m².
    pub jr: f64,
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

/// The summary of a replay; the field names are the JSON keys.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplaySummary {
    /// Frame name.
    pub frame: String,
    /// Model name.
    pub model: String,
    /// The input.
    pub input: InputSummary,
    /// Every modelling option by name.
    pub options: ReplayOptions,
    /// The initial state.
    pub initial: InitialSummary,
    /// Duration, s.
    pub duration_s: f64,
    /// Step, s.
    pub dt_s: f64,
    /// Integrator name.
    pub integrator: String,
    /// The final state.
    #[serde(rename = "final")]
    pub final_state: FinalState,
    /// max |φ|, degrees.
    pub max_abs_roll_deg: f64,
    /// max |θ|, degrees.
    pub max_abs_pitch_deg: f64,
    /// max |ψ|, degrees.
    pub max_abs_yaw_deg: f64,
    /// max |Ω_r|, rad/s.
    pub max_abs_omega_r: f64,
    /// E at the end, J.
    pub energy_j: f64,
    /// E / duration, W.
    pub mean_power_w: f64,
    /// Fraction of samples with a motor limit active.
    pub saturated_fraction: f64,
}

impl ReplaySummary {
    /// As pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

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

/// Runs `cfg` with `R` rotors, passing every sample to `observer`.
pub fn replay<const R: usize>(
    cfg: &ReplayConfig,
    observer: &mut impl Observer<R>,
) -> Result<ReplaySummary> {
    let n = cfg.steps()?;
    let (mut sys, x0, report) = build::<R>(cfg)?;
    let mut initial = None;
    let start = |sys: &mut Replay<R>, i: u64, t: f64, x: &mut State<R>| {
        if i == 0 {
            // With instantaneous motors the rotors follow the input from t = 0.
            sys.project(t, x);
            initial = Some(FinalState::new(x, &sys.plant.euler(x)));
        }
    };
    let end = run_loop(
        &mut sys,
        x0,
        n,
        cfg.dt,
        cfg.duration,
        cfg.integrator,
        start,
        observer,
    )?;
    let (x, out, maxima) = (end.state, end.outputs, end.maxima);
    let deg = maxima.euler.map(f64::to_degrees);
    let p = &cfg.params;
    let m = &cfg.model;
    Ok(ReplaySummary {
        frame: cfg.frame.name().into(),
        model: m.model.name().into(),
        input: input_summary(&cfg.input),
        options: ReplayOptions {
            drag: m.drag.name().into(),
            c9: m.c9,
            gyroscopic: m.gyroscopic,
            reaction: m.reaction,
            limits: m.limits,
            exact_euler_rates: m.exact_euler_rates,
            thrust_to_weight: p.thrust_to_weight.to_string(),
            tau_m: p.tau_m,
            jr: p.jr,
        },
        initial: InitialSummary {
            state: initial.unwrap_or_else(|| FinalState::new(&x0, &x0.euler)),
            attitude: report,
        },
        duration_s: cfg.duration,
        dt_s: cfg.dt,
        integrator: cfg.integrator.name().into(),
        final_state: FinalState::new(&x, &out.euler),
        max_abs_roll_deg: deg.x,
        max_abs_pitch_deg: deg.y,
        max_abs_yaw_deg: deg.z,
        max_abs_omega_r: maxima.omega_r,
        energy_j: x.energy,
        mean_power_w: x.energy / cfg.duration,
        saturated_fraction: maxima.saturated_fraction(),
    })
}

/// Runs `cfg` for any preset, writing the CSV trajectory (the columns of `simulate`)
/// to `csv` when given.
pub fn replay_any(
    cfg: &ReplayConfig,
    csv: Option<(&mut dyn Write, &str)>,
) -> Result<ReplaySummary> {
    fn go<const R: usize>(
        cfg: &ReplayConfig,
        csv: Option<(&mut dyn Write, &str)>,
    ) -> Result<ReplaySummary> {
        match csv {
            None => replay::<R>(cfg, &mut ()),
            Some((w, path)) => {
                let mut writer = CsvWriter::new(std::io::BufWriter::new(w), path);
                let result = replay::<R>(cfg, &mut writer);
                // The rows written so far stay valid CSV, also when the run failed.
                let flushed = writer.finish();
                let summary = result?;
                flushed?;
                Ok(summary)
            }
        }
    }
    match cfg.frame.rotor_count() {
        4 => go::<4>(cfg, csv),
        6 => go::<6>(cfg, csv),
        8 => go::<8>(cfg, csv),
        n => Err(Error::Geometry {
            frame: cfg.frame.name().into(),
            reason: format!("{n} rotors are not supported by the simulator"),
        }),
    }
}

/// The `[input]` table of a settings file (each key optional).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputPatch {
    /// `rotor-speeds`, `omega-squared` or `wrench`.
    pub kind: Option<String>,
    /// Constant values.
    pub values: Option<Vec<f64>>,
    /// A CSV time series.
    pub file: Option<String>,
    /// `zoh` or `linear`.
    pub hold: Option<String>,
}

/// The `[initial]` table of a settings file (each key optional).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialPatch {
    /// x, y, z, m.
    pub position: Option<Vec<f64>>,
    /// vx, vy, vz, m/s.
    pub velocity: Option<Vec<f64>>,
    /// roll, pitch, yaw, degrees.
    pub euler_deg: Option<Vec<f64>>,
    /// w, x, y, z.
    pub quaternion: Option<Vec<f64>>,
    /// p, q, r, rad/s.
    pub body_rates: Option<Vec<f64>>,
    /// rad/s, one per rotor.
    pub rotor_speeds: Option<Vec<f64>>,
}

/// Every replay setting, each optional: what a file or the flags say.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplaySettings {
    /// Frame name.
    pub frame: Option<String>,
    /// Model name.
    pub model: Option<String>,
    /// Duration, s (default: the last row of a file, else 10 s).
    pub duration: Option<f64>,
    /// Step, s.
    pub dt: Option<f64>,
    /// Integrator name.
    pub integrator: Option<String>,
    /// Modelling switches.
    #[serde(default)]
    pub options: OptionsPatch,
    /// Parameters over the frame's paper values.
    #[serde(default)]
    pub params: ParamsPatch,
    /// The input.
    #[serde(default)]
    pub input: InputPatch,
    /// The initial state.
    #[serde(default)]
    pub initial: InitialPatch,
}

fn pick<T: Clone>(over: &Option<T>, base: &Option<T>) -> Option<T> {
    over.clone().or_else(|| base.clone())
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

impl ReplaySettings {
    /// Parses a TOML document; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<ReplaySettings> {
        crate::config::parse_toml(text, origin)
    }

    /// Reads and parses a file (must be UTF-8 TOML).
    pub fn from_file(path: &str) -> Result<ReplaySettings> {
        crate::config::read_toml(path)
    }

    /// The settings `simulate` shares.
    fn base(&self) -> Settings {
        Settings {
            frame: self.frame.clone(),
            model: self.model.clone(),
            duration: self.duration,
            dt: self.dt,
            integrator: self.integrator.clone(),
            options: self.options.clone(),
            params: self.params,
            ..Default::default()
        }
    }

    /// `self` with every setting of `over` that is given taking precedence; an input
    /// source in `over` (values or file) replaces this one's, and so does an attitude.
    pub fn overridden_by(&self, over: &ReplaySettings) -> ReplaySettings {
        let base = self.base().overridden_by(&over.base());
        let (oi, bi) = (&over.input, &self.input);
        let source_over = oi.values.is_some() || oi.file.is_some();
        let input = InputPatch {
            kind: pick(&oi.kind, &bi.kind),
            values: if source_over {
                oi.values.clone()
            } else {
                bi.values.clone()
            },
            file: if source_over {
                oi.file.clone()
            } else {
                bi.file.clone()
            },
            hold: pick(&oi.hold, &bi.hold),
        };
        let (o, b) = (&over.initial, &self.initial);
        let attitude_over = o.euler_deg.is_some() || o.quaternion.is_some();
        let initial = InitialPatch {
            position: pick(&o.position, &b.position),
            velocity: pick(&o.velocity, &b.velocity),
            euler_deg: if attitude_over {
                o.euler_deg.clone()
            } else {
                b.euler_deg.clone()
            },
            quaternion: if attitude_over {
                o.quaternion.clone()
            } else {
                b.quaternion.clone()
            },
            body_rates: pick(&o.body_rates, &b.body_rates),
            rotor_speeds: pick(&o.rotor_speeds, &b.rotor_speeds),
        };
        ReplaySettings {
            frame: base.frame,
            model: base.model,
            duration: base.duration,
            dt: base.dt,
            integrator: base.integrator,
            options: base.options,
            params: base.params,
            input,
            initial,
        }
    }

    /// The run these settings describe (frame plus, paper model by default); reads the
    /// input file if one is named.
    pub fn resolve(&self) -> Result<ReplayConfig> {
        let mut base = self.base();
        // The duration is checked below, once a file may have supplied it.
        base.duration = None;
        base.dt = None;
        let sim = base.resolve()?;
        let i = &self.input;
        let kind: InputKind = i.kind.as_deref().unwrap_or("rotor-speeds").parse()?;
        let hold: Hold = i.hold.as_deref().unwrap_or("zoh").parse()?;
        let rotors = sim.frame.rotor_count();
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
        let duration = match (self.duration, &source) {
            (Some(d), _) => d,
            (None, Source::Table(t)) => t.times.last().copied().unwrap_or(0.0),
            (None, Source::Constant(_)) => sim.duration,
        };
        let n = &self.initial;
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
            frame: sim.frame,
            params: sim.params,
            model: sim.model,
            duration,
            dt: self.dt.unwrap_or(sim.dt),
            integrator: sim.integrator,
            input: Input { kind, source, hold },
            initial: Initial {
                position: v3("position", &n.position, "x,y,z in m")?,
                velocity: v3("velocity", &n.velocity, "vx,vy,vz in m/s")?,
                attitude,
                body_rates: v3("body-rates", &n.body_rates, "p,q,r in rad/s")?,
                rotor_speeds: n.rotor_speeds.clone(),
            },
        };
        cfg.steps()?;
        Ok(cfg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Result<InputTable> {
        parse_csv(text, "in.csv", InputKind::RotorSpeeds, 4)
    }

    #[test]
    fn parses_columns_by_name_and_holds() {
        let t = table(
            "omega_2_rad_s, t_s,omega_1_rad_s,omega_3_rad_s,omega_4_rad_s,note\n2,0,1,3,4,x\n20,1,10,30,40,y\n",
        )
        .unwrap();
        assert_eq!(t.times, vec![0.0, 1.0]);
        assert_eq!(t.row(1), &[10.0, 20.0, 30.0, 40.0]);
        let mut out = [0.0; 4];
        t.eval(0.5, Hold::Linear, false, &mut out);
        assert_eq!(out, [5.5, 11.0, 16.5, 22.0]);
        t.eval(0.999, Hold::Zoh, false, &mut out);
        assert_eq!(out, [1.0, 2.0, 3.0, 4.0]);
        t.eval(1.0, Hold::Zoh, false, &mut out);
        assert_eq!(out[0], 10.0);
        t.eval(1.0, Hold::Zoh, true, &mut out);
        assert_eq!(out[0], 1.0);
        t.eval(7.0, Hold::Linear, false, &mut out);
        assert_eq!(out[0], 10.0);
    }

    #[test]
    fn errors_name_line_and_column() {
        let cases = [
            ("", "line 1, column 1"),
            ("t_s,omega_1_rad_s\n0,1\n", "line 1, column 3"),
            (
                "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3,4\n0.1,1,2,x,4\n",
                "line 3, column 4",
            ),
            (
                "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3,4\n0.2,1,2,3,4\n0.1,1,2,3,4\n",
                "line 4, column 1",
            ),
            (
                "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3\n",
                "line 2, column 5",
            ),
            (
                "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n",
                "line 2, column 1",
            ),
            (
                "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3,4\n\n1,1,2,3,4\n",
                "line 3, column 1",
            ),
            (
                "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,NaN,4\n",
                "line 2, column 4",
            ),
        ];
        for (text, want) in cases {
            let msg = table(text).unwrap_err().to_string();
            assert!(msg.contains(want), "{text:?}: {msg}");
        }
    }
}

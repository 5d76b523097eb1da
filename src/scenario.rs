//! Named scenarios (spec §6), the run loop, and what a run reports.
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
//! A run stops with [`Error::Diverged`] (naming the time, the state component and its
//! value) as soon as a state after a step is not finite or leaves the envelope: any
//! body rate beyond [`MAX_BODY_RATE`] or any attitude-error integral beyond
//! [`MAX_INTEGRAL`] ([`check_state`]). The diverged state is not recorded, so a CSV
//! trajectory written up to then holds whole, finite rows only.
//!
//! A frame is a preset ([`SimConfig::frame`]) or a user-defined layout of 4, 6 or 8
//! rotors ([`SimConfig::rotors`], the `[[rotors]]` tables of [`crate::config`]).
//!
//! A run samples the state at t = 0 and after every step, and reports the summary of
//! spec §6 ([`Summary`]): the maxima of |φ|, |θ|, |ψ| (degrees) and |Ω_r| (rad/s) over
//! the samples, the energy state at the end, the mean power E / t, and the fraction of
//! samples at which a motor limit was active.

use crate::closed_loop::{ClosedLoop, Outputs};
use crate::controller::{CollectiveTrim, Controller, ControllerOptions, Timing};
use crate::dynamics::{Model, ModelOptions, Plant, State};
use crate::error::{Error, Result, ensure_positive, num};
use crate::frame::{Frame, Geometry, Rotor};
use crate::integrate::{Integrator, Stepper, System};
use crate::mixer::Mixer;
use crate::params::Params;
use nalgebra::{SVector, Vector3, Vector4};
use serde::Serialize;
use std::io::Write;

/// Largest number of steps one run may take (the step budget).
pub const MAX_STEPS: u64 = 20_000_000;

/// A run stops as diverged when any body rate exceeds this, rad/s (about 10⁴ rpm of
/// the airframe: far beyond anything a multirotor survives).
pub const MAX_BODY_RATE: f64 = 1.0e3;

/// A run stops as diverged when the integral of any attitude error exceeds this, rad·s
/// (an error of π rad held for over five minutes: the PID integrator is wound up).
pub const MAX_INTEGRAL: f64 = 1.0e3;

/// The rotor counts a user-defined layout may have (the simulator's sizes).
pub const LAYOUT_SIZES: [usize; 3] = [4, 6, 8];

/// Default forward speed of the forward scenarios, m/s (not in the paper).
pub const DEFAULT_SPEED: f64 = 5.0;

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
        let a = 45f64.to_radians();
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
            duration: 10.0,
            dt: 1e-3,
            integrator: Integrator::Rk4,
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

    /// The geometry flown: the user-defined layout, or the preset's at the arm length.
    pub fn geometry<const R: usize>(&self) -> Result<Geometry<R>> {
        match &self.rotors {
            None => self.frame.geometry::<R>(self.params.arm_length),
            Some(list) => {
                let rotors: [Rotor; R] = list.as_slice().try_into().map_err(|_| {
                    Error::invalid(
                        "rotors",
                        format!("[{} entries]", list.len()),
                        format!("must hold {R} rotors here"),
                    )
                })?;
                Geometry::new("custom", rotors)
            }
        }
    }

    /// The number of steps and the sample stride of a sampled controller; checks dt,
    /// the duration, the step budget, the speed and the controller options.
    pub fn steps(&self) -> Result<(u64, Option<u64>)> {
        ensure_positive("dt", self.dt)?;
        ensure_positive("duration", self.duration)?;
        if self.dt > self.duration {
            return Err(Error::invalid(
                "dt",
                num(self.dt),
                format!("must not exceed the duration ({} s)", num(self.duration)),
            ));
        }
        let n = (self.duration / self.dt - 1e-9).ceil().max(1.0);
        if n > MAX_STEPS as f64 {
            return Err(Error::invalid(
                "duration",
                num(self.duration),
                format!(
                    "needs {} steps of dt = {} s, more than the budget of {MAX_STEPS} steps (shorten the run or raise dt)",
                    num(n),
                    num(self.dt)
                ),
            ));
        }
        crate::error::ensure_non_negative("speed", self.speed)?;
        if let Some(list) = &self.rotors
            && !LAYOUT_SIZES.contains(&list.len())
        {
            return Err(Error::invalid(
                "rotors",
                format!("[{} entries]", list.len()),
                "a user-defined frame needs 4, 6 or 8 [[rotors]] entries",
            ));
        }
        self.controller.validate()?;
        let stride = match self.controller.timing {
            Timing::Continuous => None,
            Timing::Sampled { rate_hz } => {
                let k = (1.0 / (rate_hz * self.dt)).round();
                if k < 1.0 || ((k * self.dt) - 1.0 / rate_hz).abs() > 1e-9 / rate_hz {
                    return Err(Error::invalid(
                        "sample_rate_hz",
                        rate_hz,
                        format!(
                            "the sample period must be a whole multiple of dt = {} s",
                            self.dt
                        ),
                    ));
                }
                Some(k as u64)
            }
        };
        Ok((n as u64, stride))
    }
}

impl SimConfig {
    /// Checks everything a run needs before it starts: [`SimConfig::steps`], the
    /// geometry, the mixer (rank, hover inside the limits), the controller and the trim.
    pub fn check(&self) -> Result<()> {
        self.steps()?;
        match self.rotor_count() {
            4 => build::<4>(self).map(|_| ()),
            6 => build::<6>(self).map(|_| ()),
            8 => build::<8>(self).map(|_| ()),
            n => Err(Error::Geometry {
                frame: self.frame_name().into(),
                reason: format!("{n} rotors are not supported by the simulator"),
            }),
        }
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
    for i in 1..=200 {
        iterations = i;
        let next = weight - drag(&attitude(&thrust));
        let change = (next - thrust).norm();
        thrust = next;
        if change <= 1e-14 * p.weight() {
            break;
        }
    }
    let euler = attitude(&thrust);
    let u1 = thrust.norm();
    let rot = crate::dynamics::rotation_from_euler(&euler);
    let residual = (rot.column(2) * u1 + drag(&euler) - weight).norm();
    if !residual.is_finite() || residual > 1e-6 * p.weight() {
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

/// The closed loop and initial state of `cfg`.
pub fn build<const R: usize>(cfg: &SimConfig) -> Result<(ClosedLoop<R>, State<R>)> {
    let geometry = cfg.geometry::<R>()?;
    let mixer = Mixer::new(&geometry, &cfg.params)?;
    let plant = Plant::new(cfg.params, &geometry, cfg.model);
    let controller = Controller::new(&cfg.params, cfg.controller)?;
    let trim = match cfg.scenario.flight_direction() {
        Some(dir) => level_flight_trim(&plant, &mixer, dir * cfg.speed)?,
        None => hover_trim(&mixer, &cfg.params),
    };
    let setpoint = trim.euler + cfg.scenario.step_setpoint();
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

/// Receives every sample of a run.
pub trait Observer<const R: usize> {
    /// Called at t = 0 and after every step.
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()>;
}

impl<const R: usize> Observer<R> for () {
    fn observe(&mut self, _t: f64, _x: &State<R>, _out: &Outputs<R>) -> Result<()> {
        Ok(())
    }
}

impl<const R: usize, A: Observer<R>, B: Observer<R>> Observer<R> for (A, B) {
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()> {
        self.0.observe(t, x, out)?;
        self.1.observe(t, x, out)
    }
}

/// One recorded sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const R: usize> {
    /// Time, s.
    pub t: f64,
    /// State.
    pub state: State<R>,
    /// Signals.
    pub outputs: Outputs<R>,
}

/// Records every sample in memory (every `stride`-th one, at least the last).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory<const R: usize> {
    /// The samples.
    pub samples: Vec<Sample<R>>,
    stride: usize,
    seen: usize,
}

impl<const R: usize> Trajectory<R> {
    /// Records every `stride`-th sample (1 = all).
    pub fn every(stride: usize) -> Self {
        Trajectory {
            samples: Vec::new(),
            stride: stride.max(1),
            seen: 0,
        }
    }
}

impl<const R: usize> Observer<R> for Trajectory<R> {
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()> {
        if self.seen % self.stride == 0 {
            self.samples.push(Sample {
                t,
                state: *x,
                outputs: *out,
            });
        }
        self.seen += 1;
        Ok(())
    }
}

/// Writes the trajectory as CSV with named columns and units in the header.
pub struct CsvWriter<W: Write> {
    out: W,
    path: String,
    header_done: bool,
    /// The row being formatted (kept to reuse its allocation).
    row: Vec<u8>,
}

impl<W: Write> CsvWriter<W> {
    /// A writer to `out`; `path` names it in error messages.
    pub fn new(out: W, path: impl Into<String>) -> Self {
        CsvWriter {
            out,
            path: path.into(),
            header_done: false,
            row: Vec::with_capacity(1024),
        }
    }

    /// Flushes the output.
    pub fn finish(mut self) -> Result<()> {
        self.out.flush().map_err(|e| self.io(e))
    }

    fn io(&self, e: std::io::Error) -> Error {
        Error::Io {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    /// The header for `R` rotors.
    pub fn header(rotors: usize) -> String {
        let mut h = String::from(
            "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,p_rad_s,q_rad_s,r_rad_s",
        );
        for i in 1..=rotors {
            h.push_str(&format!(",omega_{i}_rad_s"));
        }
        h.push_str(",omega_r_rad_s,power_w,energy_j,u1_n,u2_nm,u3_nm,u4_nm,limit_active");
        h
    }
}

impl<const R: usize, W: Write> Observer<R> for CsvWriter<W> {
    /// One row: every number in its shortest round-trip form (zmij, the formatter
    /// serde_json uses; `1e-7` rather than `0.0000001`), assembled in a reused row
    /// buffer and written with one call per row.
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()> {
        if !self.header_done {
            let header = Self::header(R);
            self.out
                .write_all(header.as_bytes())
                .and_then(|()| self.out.write_all(b"\n"))
                .map_err(|e| self.io(e))?;
            self.header_done = true;
        }
        let e = out.euler.map(f64::to_degrees);
        let u = out.command;
        let mut buf = zmij::Buffer::new();
        let values = std::iter::once(t)
            .chain(x.position.iter().copied())
            .chain(x.velocity.iter().copied())
            .chain(x.quaternion.iter().copied())
            .chain(e.iter().copied())
            .chain(x.body_rates.iter().copied())
            .chain(out.speeds.iter().copied())
            .chain([out.omega_r, out.power, x.energy, u[0], u[1], u[2], u[3]]);
        // The row is assembled in one buffer and written with one call (a call per
        // number cost as much as the formatting).
        let mut row = std::mem::take(&mut self.row);
        row.clear();
        for (i, v) in values.enumerate() {
            if i > 0 {
                row.push(b',');
            }
            row.extend_from_slice(buf.format(v).as_bytes());
        }
        row.extend_from_slice(if out.mix.saturated { b",1\n" } else { b",0\n" });
        let result = self.out.write_all(&row);
        self.row = row;
        result.map_err(|e| self.io(e))
    }
}

/// The options of a run, by name (the `options` object of the JSON summary).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptionsSummary {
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

/// The state at the end of a run, by name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FinalState {
    /// m.
    pub position: [f64; 3],
    /// m/s.
    pub velocity: [f64; 3],
    /// (w, x, y, z).
    pub quaternion_wxyz: [f64; 4],
    /// (roll, pitch, yaw), degrees.
    pub euler_deg: [f64; 3],
    /// (p, q, r), rad/s.
    pub body_rates: [f64; 3],
    /// rad/s.
    pub rotor_speeds: Vec<f64>,
}

impl FinalState {
    /// From a state and its Euler angles.
    pub fn new<const R: usize>(x: &State<R>, euler: &Vector3<f64>) -> Self {
        FinalState {
            position: x.position.into(),
            velocity: x.velocity.into(),
            quaternion_wxyz: x.quaternion.into(),
            euler_deg: euler.map(f64::to_degrees).into(),
            body_rates: x.body_rates.into(),
            rotor_speeds: x.rotor_speeds.iter().copied().collect(),
        }
    }
}

/// The summary of a run (spec §6); the field names are the JSON keys.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Frame name.
    pub frame: String,
    /// Model name.
    pub model: String,
    /// Every option by name.
    pub options: OptionsSummary,
    /// Duration, s.
    pub duration_s: f64,
    /// Step, s.
    pub dt_s: f64,
    /// Integrator name.
    pub integrator: String,
    /// The final state.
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

impl Summary {
    /// As pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// Folds the samples into the summary's maxima.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Maxima {
    /// max |φ|, |θ|, |ψ|, rad.
    pub euler: Vector3<f64>,
    /// max |Ω_r|, rad/s.
    pub omega_r: f64,
    /// Samples with a motor limit active.
    pub saturated: u64,
    /// Samples seen.
    pub samples: u64,
}

impl Maxima {
    /// Adds one sample.
    pub fn add<const R: usize>(&mut self, out: &Outputs<R>) {
        self.euler = self.euler.zip_map(&out.euler, |m, e| m.max(e.abs()));
        self.omega_r = self.omega_r.max(out.omega_r.abs());
        self.saturated += u64::from(out.mix.saturated);
        self.samples += 1;
    }

    /// The fraction of samples with a motor limit active (0 before any sample).
    pub fn saturated_fraction(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            self.saturated as f64 / self.samples as f64
        }
    }
}

/// Checks a state after a step: finite, body rates inside [`MAX_BODY_RATE`] and the
/// attitude-error integrals inside [`MAX_INTEGRAL`]; the error names the time, the
/// component and its value.
pub fn check_state<const R: usize>(t: f64, x: &State<R>) -> Result<()> {
    if let Some((component, value)) = x.first_non_finite() {
        return Err(Error::Diverged {
            time: t,
            component,
            value,
        });
    }
    for (i, w) in x.body_rates.iter().enumerate() {
        if w.abs() > MAX_BODY_RATE {
            return Err(Error::Diverged {
                time: t,
                component: format!(
                    "{} (|ω| beyond {MAX_BODY_RATE} rad/s)",
                    crate::dynamics::component_name("body_rates", i)
                ),
                value: *w,
            });
        }
    }
    for (i, v) in x.integral.iter().enumerate() {
        if v.abs() > MAX_INTEGRAL {
            return Err(Error::Diverged {
                time: t,
                component: format!(
                    "{} (PID integral wound up beyond {MAX_INTEGRAL} rad·s)",
                    crate::dynamics::component_name("integral", i)
                ),
                value: *v,
            });
        }
    }
    Ok(())
}

/// A [`System`] over [`State`] that reports its signals: what the run loop needs.
/// [`ClosedLoop`] is one; an open-loop replay (`crate::replay`) is another.
pub trait Instrumented<const R: usize>: System<State = State<R>> {
    /// The signals at (t, x).
    fn signals(&self, t: f64, x: &State<R>) -> Outputs<R>;
    /// Called before each step from `t0` to `t1` (systems whose input depends on
    /// which step is being taken, e.g. a zero-order hold, note it here).
    fn begin_step(&mut self, _t0: f64, _t1: f64) {}
}

impl<const R: usize> Instrumented<R> for ClosedLoop<R> {
    fn signals(&self, _t: f64, x: &State<R>) -> Outputs<R> {
        self.outputs(x)
    }
}

/// The end of a run: the last state, its signals and the maxima over the samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEnd<const R: usize> {
    /// The state at the end.
    pub state: State<R>,
    /// Its signals.
    pub outputs: Outputs<R>,
    /// The maxima over every sample.
    pub maxima: Maxima,
}

/// The run loop shared by every [`Instrumented`] system: `n` steps of `dt` (the last
/// one ending exactly at `duration`) with `integrator`, [`check_state`] after each
/// step, `after(sys, i, t, x)` after step i at time t (i = 0 at the start, before the
/// first sample: a sampled controller samples there), and every sample passed to
/// `observer`.
#[allow(clippy::too_many_arguments)]
pub fn run_loop<const R: usize, S: Instrumented<R>>(
    sys: &mut S,
    x0: State<R>,
    n: u64,
    dt: f64,
    duration: f64,
    integrator: Integrator,
    mut after: impl FnMut(&mut S, u64, f64, &mut State<R>),
    observer: &mut impl Observer<R>,
) -> Result<RunEnd<R>> {
    let mut x = x0;
    let mut stepper = Stepper::new(integrator);
    let mut maxima = Maxima::default();
    let mut t = 0.0;
    after(sys, 0, t, &mut x);
    let mut out = sys.signals(t, &x);
    maxima.add(&out);
    observer.observe(t, &x, &out)?;
    for i in 0..n {
        let t_next = if i + 1 == n {
            duration
        } else {
            (i + 1) as f64 * dt
        };
        sys.begin_step(t, t_next);
        x = stepper.step(sys, t, &x, t_next - t)?;
        t = t_next;
        check_state(t, &x)?;
        after(sys, i + 1, t, &mut x);
        out = sys.signals(t, &x);
        maxima.add(&out);
        observer.observe(t, &x, &out)?;
    }
    Ok(RunEnd {
        state: x,
        outputs: out,
        maxima,
    })
}

/// Runs `cfg` with `R` rotors, passing every sample to `observer`.
pub fn simulate<const R: usize>(
    cfg: &SimConfig,
    observer: &mut impl Observer<R>,
) -> Result<Summary> {
    let (n, stride) = cfg.steps()?;
    let (mut sys, x0) = build::<R>(cfg)?;
    let sample = |sys: &mut ClosedLoop<R>, i: u64, t: f64, x: &mut State<R>| {
        if let Some(k) = stride
            && i % k == 0
        {
            sys.sample(x);
            // The new held command sets the (instantaneous) rotor speeds now.
            sys.project(t, x);
        }
    };
    let end = run_loop(
        &mut sys,
        x0,
        n,
        cfg.dt,
        cfg.duration,
        cfg.integrator,
        sample,
        observer,
    )?;
    let (x, out, maxima) = (end.state, end.outputs, end.maxima);
    let deg = maxima.euler.map(f64::to_degrees);
    Ok(Summary {
        frame: cfg.frame_name().into(),
        model: cfg.model.model.name().into(),
        options: options_summary(cfg),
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

/// The `options` object of a run's summary.
pub fn options_summary(cfg: &SimConfig) -> OptionsSummary {
    let c = &cfg.controller;
    OptionsSummary {
        drag: cfg.model.drag.name().into(),
        c9: cfg.model.c9,
        gyroscopic: cfg.model.gyroscopic,
        reaction: cfg.model.reaction,
        limits: cfg.model.limits,
        exact_euler_rates: cfg.model.exact_euler_rates,
        thrust_to_weight: cfg.params.thrust_to_weight.to_string(),
        tau_m: cfg.params.tau_m,
        jr: cfg.params.jr,
        derivative: c.derivative.name().into(),
        filter_n: c.filter_n,
        collective: match c.collective {
            crate::controller::Collective::Constant => "constant".into(),
            crate::controller::Collective::AltitudeHold { .. } => "altitude-hold".into(),
        },
        timing: c.timing.to_string(),
        scenario: cfg.scenario.name().into(),
        speed: cfg.speed,
    }
}

/// Runs `cfg` for any preset, writing the CSV trajectory to `csv` when given.
pub fn simulate_any(cfg: &SimConfig, csv: Option<(&mut dyn Write, &str)>) -> Result<Summary> {
    fn go<const R: usize>(cfg: &SimConfig, csv: Option<(&mut dyn Write, &str)>) -> Result<Summary> {
        match csv {
            None => simulate::<R>(cfg, &mut ()),
            Some((w, path)) => {
                let mut writer = CsvWriter::new(std::io::BufWriter::new(w), path);
                let result = simulate::<R>(cfg, &mut writer);
                // The rows written so far stay valid CSV, also when the run failed.
                let flushed = writer.finish();
                let summary = result?;
                flushed?;
                Ok(summary)
            }
        }
    }
    match cfg.rotor_count() {
        4 => go::<4>(cfg, csv),
        6 => go::<6>(cfg, csv),
        8 => go::<8>(cfg, csv),
        n => Err(Error::Geometry {
            frame: cfg.frame_name().into(),
            reason: format!("{n} rotors are not supported by the simulator"),
        }),
    }
}

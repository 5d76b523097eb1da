//! The simulations of the audit: what one run measures ([`RunMetrics`]), the plan of
//! every run the claims need without duplicates ([`RunPlan`]), and the finished runs,
//! looked up by setup, frame, scenario and counterfactual ([`RunStore`]).
//!
//! A run is a named scenario of [`crate::scenario`] flown with [`crate::scenario::simulate`];
//! its samples are folded, one at a time, into the metrics of [`crate::response`]:
//! the cross-axis angle (rotation-invariant: the swing of the attitude error about
//! axes orthogonal to the commanded one), the commanded-axis step metrics, the
//! largest |Ω_r| and rotor speed, the time spent saturated. Traces for the figures
//! keep every sample of the first [`TRANSIENT_S`] seconds and about
//! [`TRACE_POINTS`] after that.

use crate::closed_loop::Outputs;
use crate::dynamics::State;
use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::kernel::{Fleet, LaneObserver, LaneSample};
use crate::response::{AttitudeStep, StepMetrics};
use crate::run::{Engine, Observer, execute};
use crate::scenario::{ScenarioKind, SimConfig, attitude_step, build, simulate};
use nalgebra::Vector4;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::AuditConfig;
use super::printed::PrintedLoop;
use super::setup::{Conditions, NamedConfig, Setup, Vehicle};

/// Seconds at the start of a run whose every sample the trace keeps (the derivative
/// kick and the first transient live here).
pub const TRANSIENT_S: f64 = 0.25;

/// Samples the trace keeps after [`TRANSIENT_S`] (evenly spaced).
pub const TRACE_POINTS: usize = 1000;

pub use super::setup::Counterfactual;

/// One run a claim needs, for a given setup.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RunRequest {
    /// The frame.
    pub frame: Frame,
    /// The scenario.
    pub scenario: ScenarioKind,
    /// The counterfactual.
    pub counterfactual: Counterfactual,
}

impl RunRequest {
    /// The run as it is.
    pub const fn plain(frame: Frame, scenario: ScenarioKind) -> Self {
        RunRequest {
            frame,
            scenario,
            counterfactual: Counterfactual::None,
        }
    }

    /// The run of both quad frames.
    pub const fn both(scenario: ScenarioKind) -> [RunRequest; 2] {
        [
            RunRequest::plain(Frame::Plus, scenario),
            RunRequest::plain(Frame::Cross, scenario),
        ]
    }
}

/// The one-line command that flies the audit's run `req` of `named` under the scenario
/// `conditions` with `cfg`'s duration, step and engine: `quadspec simulate
/// --configuration <named> --frame <frame> --scenario <scenario> … --json`, whose
/// summary carries the run's numbers to the bit (a run that diverged stops there with
/// the audit's time, component and value). The speed of a level flight and the angle
/// of a step are always given; duration, step and engine only where they are not
/// `simulate`'s defaults (the printed equations fly on the readable engine whatever
/// the audit's); J_r = 0 as `--jr 0`. An error for the equal-drag counterfactual:
/// `simulate` has no flag for the drag constants.
pub fn reproduce_command(
    named: NamedConfig,
    req: &RunRequest,
    conditions: Conditions,
    cfg: &AuditConfig,
) -> Result<String> {
    let setup = Setup {
        conditions,
        ..named.setup()
    };
    let sim = setup.sim_config(
        req.frame,
        req.scenario,
        req.counterfactual,
        &Vehicle::paper(),
        cfg,
    )?;
    let mut words: Vec<String> = [
        "quadspec",
        "simulate",
        "--configuration",
        named.name(),
        "--frame",
        req.frame.name(),
        "--scenario",
        req.scenario.name(),
    ]
    .map(String::from)
    .to_vec();
    let mut flag = |name: &str, value: String| {
        words.push(format!("--{name}"));
        words.push(value);
    };
    if req.scenario.flight_direction().is_some() {
        flag("speed", sim.speed.to_string());
    }
    if req.scenario.step_setpoint().norm() > 0.0 {
        flag("step-deg", sim.step_deg.to_string());
    }
    match req.counterfactual {
        Counterfactual::None => {}
        Counterfactual::NoRotorInertia => flag("jr", "0".into()),
        Counterfactual::EqualDrag => {
            return Err(Error::invalid(
                "counterfactual",
                "equal-drag",
                "simulate has no flag for the drag constants; give them in a --config file's [params] drag",
            ));
        }
    }
    if sim.duration != crate::run::DEFAULT_DURATION {
        flag("duration", sim.duration.to_string());
    }
    if sim.dt != crate::run::DEFAULT_DT {
        flag("dt", sim.dt.to_string());
    }
    if cfg.engine != Engine::Kernel && !setup.printed {
        flag("engine", cfg.engine.name().to_string());
    }
    words.push("--json".into());
    Ok(words.join(" "))
}

/// Where and how a run diverged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Divergence {
    /// Simulation time, s.
    pub time_s: f64,
    /// The state component.
    pub component: String,
    /// Its value.
    pub value: f64,
}

/// A decimated time series of one run, for the figures.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// Time, s.
    pub t: Vec<f64>,
    /// (φ, θ, ψ), degrees.
    pub euler_deg: Vec<[f64; 3]>,
    /// The commanded-axis angle, degrees (0 for hover and level flight).
    pub commanded_deg: Vec<f64>,
    /// The cross-axis angle, degrees.
    pub cross_axis_deg: Vec<f64>,
    /// Ω_r, rad/s.
    pub omega_r: Vec<f64>,
    /// Shaft power, W.
    pub power: Vec<f64>,
    /// Rotor speeds, rad/s.
    pub rotor_speeds: Vec<[f64; 4]>,
}

/// What one run measured. For a run that diverged, the numbers cover the samples
/// before the divergence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics {
    /// The frame.
    pub frame: Frame,
    /// The scenario.
    pub scenario: ScenarioKind,
    /// The counterfactual.
    pub counterfactual: Counterfactual,
    /// Where the run diverged, if it did.
    pub diverged: Option<Divergence>,
    /// The angle of the commanded rotation, degrees (0 for hover and level flight).
    pub step_deg: f64,
    /// The commanded axis's step-response metrics (steps only).
    pub response: Option<StepMetrics>,
    /// Largest cross-axis angle, degrees (hover and level flight: the whole attitude
    /// error from the trim).
    pub max_cross_axis_deg: f64,
    /// Cross-axis angle at the end, degrees.
    pub final_cross_axis_deg: f64,
    /// Largest |ψ|, degrees (the yaw angle the paper plots).
    pub max_abs_yaw_deg: f64,
    /// Largest |φ|, |θ|, |ψ|, degrees (the Euler angles the paper plots).
    pub max_abs_euler_deg: [f64; 3],
    /// Largest |yaw moment| the rotors deliver, N·m.
    pub max_abs_yaw_moment_nm: f64,
    /// Largest |Ω_r|, rad/s.
    pub max_abs_omega_r: f64,
    /// Ω_r at the trim the run starts from (before the set-point step), rad/s.
    pub omega_r_trim: f64,
    /// Largest |Ω_r − Ω_r,trim|, rad/s.
    pub max_omega_r_change: f64,
    /// Largest |Ω_i| over the rotors, rad/s.
    pub max_rotor_speed: f64,
    /// Some rotor was asked to spin backwards (Ω_i² < 0 applied).
    pub rotor_reversed: bool,
    /// Time with some rotor spinning backwards, s.
    pub reversed_time_s: f64,
    /// Time with a motor limit active, s.
    pub saturated_time_s: f64,
    /// Energy at the end, J.
    pub energy_j: f64,
    /// Mean shaft power, W.
    pub mean_power_w: f64,
    /// The trace (kept only where a figure needs it).
    #[serde(skip)]
    pub trace: Trace,
}

impl RunMetrics {
    /// True when the run did not diverge.
    pub fn ok(&self) -> bool {
        self.diverged.is_none()
    }
}

/// Folds a run's samples into [`RunMetrics`].
struct Probe {
    attitude: AttitudeStep,
    max_euler: [f64; 3],
    energy: f64,
    max_yaw_moment: f64,
    max_omega_r: f64,
    omega_r_trim: f64,
    max_omega_r_change: f64,
    max_speed: f64,
    reversed: bool,
    saturated_time: f64,
    reversed_time: f64,
    last: Option<(f64, bool, bool)>,
    stride: usize,
    seen: usize,
    keep_trace: bool,
    trace: Trace,
}

impl Probe {
    fn new(attitude: AttitudeStep, omega_r_trim: f64, stride: usize, keep_trace: bool) -> Self {
        Probe {
            attitude,
            max_euler: [0.0; 3],
            energy: 0.0,
            max_yaw_moment: 0.0,
            max_omega_r: 0.0,
            omega_r_trim,
            max_omega_r_change: 0.0,
            max_speed: 0.0,
            reversed: false,
            saturated_time: 0.0,
            reversed_time: 0.0,
            last: None,
            stride,
            seen: 0,
            keep_trace,
            trace: Trace::default(),
        }
    }
}

/// One sample as the [`Probe`] reads it: the same numbers from the readable model's
/// state and [`Outputs`] and from a lane of the kernel's fleet, so that both engines
/// fold a run alike.
struct Sample {
    t: f64,
    quaternion: Vector4<f64>,
    euler: [f64; 3],
    yaw_moment: f64,
    omega_r: f64,
    speeds: [f64; 4],
    reversed: bool,
    saturated: bool,
    energy: f64,
    power: f64,
}

impl Probe {
    fn fold(&mut self, s: &Sample) {
        let t = s.t;
        self.energy = s.energy;
        self.attitude.push(t, &s.quaternion);
        for k in 0..3 {
            self.max_euler[k] = self.max_euler[k].max(s.euler[k].abs().to_degrees());
        }
        self.max_yaw_moment = self.max_yaw_moment.max(s.yaw_moment.abs());
        self.max_omega_r = self.max_omega_r.max(s.omega_r.abs());
        self.max_omega_r_change = self
            .max_omega_r_change
            .max((s.omega_r - self.omega_r_trim).abs());
        self.max_speed = s.speeds.iter().fold(self.max_speed, |m, w| m.max(w.abs()));
        self.reversed |= s.reversed;
        // A state held since the previous sample counts for the interval between.
        if let Some((t0, saturated, reversed)) = self.last {
            if saturated {
                self.saturated_time += t - t0;
            }
            if reversed {
                self.reversed_time += t - t0;
            }
        }
        self.last = Some((t, s.saturated, s.reversed));
        let in_transient = t <= TRANSIENT_S;
        if self.keep_trace && (in_transient || self.seen % self.stride == 0) {
            let (along, cross) = self.attitude.last();
            let tr = &mut self.trace;
            tr.t.push(t);
            tr.euler_deg.push(s.euler.map(f64::to_degrees));
            tr.commanded_deg.push(along.to_degrees());
            tr.cross_axis_deg.push(cross.to_degrees());
            tr.omega_r.push(s.omega_r);
            tr.power.push(s.power);
            tr.rotor_speeds.push(s.speeds);
        }
        self.seen += 1;
    }
}

/// The readable engine's samples.
impl Observer<4> for Probe {
    fn observe(&mut self, t: f64, x: &State<4>, out: &Outputs<4>) -> Result<()> {
        self.fold(&Sample {
            t,
            quaternion: x.quaternion,
            euler: out.euler.into(),
            yaw_moment: out.wrench[3],
            omega_r: out.omega_r,
            speeds: out.speeds.into(),
            reversed: out.mix.applied.iter().any(|&w| w < 0.0),
            saturated: out.mix.saturated,
            energy: x.energy,
            power: out.power,
        });
        Ok(())
    }
}

/// The kernel's samples, read from the lane without building the readable state.
impl LaneObserver for Probe {
    fn observe(&mut self, s: &LaneSample<'_>) -> Result<()> {
        self.fold(&Sample {
            t: s.t(),
            quaternion: s.quaternion().into(),
            euler: s.euler(),
            yaw_moment: s.wrench()[3],
            omega_r: s.omega_r(),
            speeds: s.speeds(),
            reversed: s.applied().iter().any(|&w| w < 0.0),
            saturated: s.saturated(),
            energy: s.energy(),
            power: s.power(),
        });
        Ok(())
    }
}

/// A run ready to fly: its configuration and the probe that will measure it.
fn prepare(
    setup: &Setup,
    vehicle: &Vehicle,
    req: &RunRequest,
    keep_trace: bool,
    cfg: &AuditConfig,
) -> Result<(SimConfig, Probe)> {
    let sim = setup.sim_config(req.frame, req.scenario, req.counterfactual, vehicle, cfg)?;
    let (n, _) = sim.steps()?;
    let (sys, x0) = build::<4>(&sim)?;
    let stride = (n as usize / TRACE_POINTS).max(1);
    // The trim's rotor speeds are those of x0, before the controller's first sample
    // (which already carries the set-point step) sets them.
    let omega_r_trim = sys.plant().omega_r(&x0.rotor_speeds);
    let attitude = attitude_step(&sys, &x0, req.scenario);
    Ok((sim, Probe::new(attitude, omega_r_trim, stride, keep_trace)))
}

/// Runs `req` under `setup` on the readable model (the as-printed equations on their
/// own loop) and measures it; a divergence is a result, not an error.
fn run_one(
    setup: &Setup,
    vehicle: &Vehicle,
    req: &RunRequest,
    keep_trace: bool,
    cfg: &AuditConfig,
) -> Result<RunMetrics> {
    let (sim, mut probe) = prepare(setup, vehicle, req, keep_trace, cfg)?;
    let result = if setup.printed {
        let (sys, x0) = build::<4>(&sim)?;
        let mut printed = PrintedLoop::new(req.frame, &sys)?;
        execute(
            &mut printed,
            x0,
            &sim.grid()?,
            sim.integrator,
            |_, _, _, _| {},
            &mut probe,
        )
        .map(|_| ())
    } else {
        simulate::<4>(&sim, &mut probe).map(|_| ())
    };
    finish(req, probe, result)
}

/// Fleets of at least this many lanes are flown on all threads; smaller ones on one
/// thread each, side by side.
const PARALLEL_LANES: usize = 256;

/// Flies `jobs` as lanes of the kernel's fleets (one fleet per set of shared options)
/// and measures each; `tick(n)` after every fleet of n runs. Results in job order.
fn run_fleets(
    jobs: &[(Setup, Vehicle, RunRequest, bool)],
    cfg: &AuditConfig,
    tick: &(dyn Fn(usize) + Sync),
) -> Result<Vec<RunMetrics>> {
    let prepared = jobs
        .par_iter()
        .map(|(setup, vehicle, req, trace)| prepare(setup, vehicle, req, *trace, cfg))
        .collect::<Result<Vec<_>>>()?;
    let (sims, probes): (Vec<SimConfig>, Vec<Probe>) = prepared.into_iter().unzip();
    let groups = Fleet::from_configs(&sims)
        .map_err(|e| super::internal(format!("the audit's runs as fleets: {e}")))?;
    let mut probes: Vec<Option<Probe>> = probes.into_iter().map(Some).collect();
    let mut tasks = Vec::with_capacity(groups.len());
    for g in groups {
        let observers = g
            .runs
            .iter()
            .map(|&i| probes[i].take())
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| super::internal("a run in two fleets"))?;
        tasks.push((g, observers));
    }
    let flown = tasks
        .into_par_iter()
        .map(|(mut g, mut observers)| {
            let r = if g.fleet.len() >= PARALLEL_LANES {
                g.fleet.run_par(&mut observers)
            } else {
                g.fleet.run(&mut observers)
            };
            r.map_err(|e| super::internal(format!("a fleet of the audit: {e}")))?;
            let metrics = observers
                .into_iter()
                .enumerate()
                .map(|(lane, probe)| {
                    let result = g.fleet.failure(lane).map_or(Ok(()), |e| Err(e.clone()));
                    finish(&jobs[g.runs[lane]].2, probe, result)
                })
                .collect::<Result<Vec<_>>>()?;
            tick(g.runs.len());
            Ok((g.runs, metrics))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut out: Vec<Option<RunMetrics>> = (0..jobs.len()).map(|_| None).collect();
    for (runs, metrics) in flown {
        for (i, m) in runs.into_iter().zip(metrics) {
            out[i] = Some(m);
        }
    }
    out.into_iter()
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| super::internal("a run in no fleet"))
}

/// The metrics of a run that ended with `result` (a divergence is a result).
fn finish(req: &RunRequest, probe: Probe, result: Result<()>) -> Result<RunMetrics> {
    let (diverged, energy) = match result {
        Ok(()) => (None, probe.energy),
        Err(Error::Diverged {
            time,
            component,
            value,
        }) => (
            Some(Divergence {
                time_s: time,
                component,
                value,
            }),
            probe.energy,
        ),
        Err(e) => return Err(e),
    };
    let end = probe.last.map(|(t, ..)| t).unwrap_or(0.0);
    Ok(RunMetrics {
        frame: req.frame,
        scenario: req.scenario,
        counterfactual: req.counterfactual,
        step_deg: probe.attitude.step().to_degrees(),
        response: if diverged.is_none() {
            probe.attitude.metrics()
        } else {
            None
        },
        diverged,
        max_cross_axis_deg: probe.attitude.max_cross_axis().to_degrees(),
        final_cross_axis_deg: probe.attitude.last_cross_axis().to_degrees(),
        max_abs_yaw_deg: probe.max_euler[2],
        max_abs_euler_deg: probe.max_euler,
        max_abs_yaw_moment_nm: probe.max_yaw_moment,
        max_abs_omega_r: probe.max_omega_r,
        omega_r_trim: probe.omega_r_trim,
        max_omega_r_change: probe.max_omega_r_change,
        max_rotor_speed: probe.max_speed,
        rotor_reversed: probe.reversed,
        reversed_time_s: probe.reversed_time,
        saturated_time_s: probe.saturated_time,
        energy_j: energy,
        mean_power_w: if end > 0.0 { energy / end } else { 0.0 },
        trace: probe.trace,
    })
}

/// The identity of a run: the setup's key, the frame, the scenario, the counterfactual.
type RunKey = ([u64; 14], u64, Frame, ScenarioKind, Counterfactual);

/// The key of `req` under `setup`: conditions the run cannot see (a speed for a step,
/// a step for a level flight) are dropped, so that such runs are flown once.
fn key_of(setup: &Setup, tag: u64, req: &RunRequest) -> RunKey {
    let mut s = *setup;
    s.conditions = s.conditions.seen_by(req.scenario);
    (s.key(), tag, req.frame, req.scenario, req.counterfactual)
}

/// Every run to do, each once.
#[derive(Debug, Default)]
pub struct RunPlan {
    jobs: Vec<(Setup, Vehicle, RunRequest, bool)>,
    index: HashMap<RunKey, usize>,
}

impl RunPlan {
    /// Adds the runs `reqs` of `setup` (those already planned are kept once; `trace`
    /// asks for the traces of the figures).
    pub fn add(&mut self, setup: &Setup, reqs: &[RunRequest], trace: bool) {
        self.add_vehicle(setup, &Vehicle::paper(), reqs, trace);
    }

    /// As [`RunPlan::add`], flown with `vehicle`'s parameters.
    pub fn add_vehicle(
        &mut self,
        setup: &Setup,
        vehicle: &Vehicle,
        reqs: &[RunRequest],
        trace: bool,
    ) {
        for req in reqs {
            let key = key_of(setup, vehicle.tag, req);
            match self.index.get(&key) {
                Some(&i) => self.jobs[i].3 |= trace,
                None => {
                    self.index.insert(key, self.jobs.len());
                    self.jobs.push((*setup, *vehicle, *req, trace));
                }
            }
        }
    }

    /// Number of runs planned.
    pub fn len(&self) -> usize {
        self.jobs.len()
    }

    /// True when nothing is planned.
    pub fn is_empty(&self) -> bool {
        self.jobs.is_empty()
    }

    /// Runs everything on the rayon pool with `cfg.engine` (results in plan order, so
    /// they do not depend on the thread count); `progress(done, total)` as runs end.
    pub fn run(
        self,
        cfg: &AuditConfig,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<RunStore> {
        let total = self.jobs.len();
        let done = AtomicUsize::new(0);
        let tick = |n: usize| progress(done.fetch_add(n, Ordering::Relaxed) + n, total);
        let batched = |(setup, ..): &(Setup, Vehicle, RunRequest, bool)| {
            cfg.engine == Engine::Kernel && !setup.printed
        };
        let (fleet_idx, single_idx): (Vec<usize>, Vec<usize>) =
            (0..total).partition(|&i| batched(&self.jobs[i]));
        let fleet_jobs: Vec<_> = fleet_idx.iter().map(|&i| self.jobs[i]).collect();
        let flown = run_fleets(&fleet_jobs, cfg, &tick)?;
        let single = single_idx
            .par_iter()
            .map(|&i| {
                let (setup, vehicle, req, trace) = &self.jobs[i];
                let r = run_one(setup, vehicle, req, *trace, cfg);
                tick(1);
                r
            })
            .collect::<Result<Vec<_>>>()?;
        let mut metrics: Vec<Option<RunMetrics>> = (0..total).map(|_| None).collect();
        for (i, m) in fleet_idx.into_iter().zip(flown) {
            metrics[i] = Some(m);
        }
        for (i, m) in single_idx.into_iter().zip(single) {
            metrics[i] = Some(m);
        }
        Ok(RunStore {
            index: self.index,
            metrics: metrics
                .into_iter()
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| super::internal("a planned run was not flown"))?,
        })
    }
}

/// The finished runs.
#[derive(Debug)]
pub struct RunStore {
    index: HashMap<RunKey, usize>,
    metrics: Vec<RunMetrics>,
}

impl RunStore {
    /// Number of runs.
    pub fn len(&self) -> usize {
        self.metrics.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.metrics.is_empty()
    }

    /// Flies the runs of `plan` that the store does not hold yet and adds them (in
    /// plan order, so the results do not depend on the thread count); returns how many
    /// were flown. The runs already held (a condition a run cannot see leaves its key
    /// that of the nominal run) are shared.
    pub fn fly_missing(
        &mut self,
        plan: RunPlan,
        cfg: &AuditConfig,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<usize> {
        let mut keyed: Vec<(RunKey, usize)> = plan.index.into_iter().collect();
        keyed.sort_by_key(|&(_, i)| i);
        let mut fresh = RunPlan::default();
        for (key, i) in keyed {
            if !self.index.contains_key(&key) {
                fresh.index.insert(key, fresh.jobs.len());
                fresh.jobs.push(plan.jobs[i]);
            }
        }
        let flown = fresh.len();
        let more = fresh.run(cfg, progress)?;
        let offset = self.metrics.len();
        for (key, i) in more.index {
            self.index.insert(key, offset + i);
        }
        self.metrics.extend(more.metrics);
        Ok(flown)
    }

    /// The runs of `setup`.
    pub fn of<'a>(&'a self, setup: &Setup) -> SetupRuns<'a> {
        self.of_vehicle(setup, 0)
    }

    /// The runs of `setup` flown with the vehicle tagged `tag`.
    pub fn of_vehicle<'a>(&'a self, setup: &Setup, tag: u64) -> SetupRuns<'a> {
        SetupRuns {
            store: self,
            setup: *setup,
            tag,
        }
    }
}

/// The runs of one setup, as the claims see them.
#[derive(Debug, Clone, Copy)]
pub struct SetupRuns<'a> {
    store: &'a RunStore,
    setup: Setup,
    tag: u64,
}

impl<'a> SetupRuns<'a> {
    /// The setup.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// The run `req`; an internal error if it was not planned.
    pub fn get(&self, req: RunRequest) -> Result<&'a RunMetrics> {
        self.store
            .index
            .get(&key_of(&self.setup, self.tag, &req))
            .map(|&i| &self.store.metrics[i])
            .ok_or_else(|| {
                super::internal(format!(
                    "the {} {} run ({:?}) was not planned for {}",
                    req.frame.name(),
                    req.scenario.name(),
                    req.counterfactual,
                    self.setup.label()
                ))
            })
    }

    /// The plain run of `frame` in `scenario`.
    pub fn plain(&self, frame: Frame, scenario: ScenarioKind) -> Result<&'a RunMetrics> {
        self.get(RunRequest::plain(frame, scenario))
    }

    /// The plain runs of the plus and the cross frame in `scenario`.
    pub fn pair(&self, scenario: ScenarioKind) -> Result<[&'a RunMetrics; 2]> {
        Ok([
            self.plain(Frame::Plus, scenario)?,
            self.plain(Frame::Cross, scenario)?,
        ])
    }
}

//! What a run reports: one summary type for every kind of run.

use super::{Engine, Grid, RunEnd};
use crate::dynamics::{ModelOptions, State};
use crate::integrate::Integrator;
use crate::params::Params;
use nalgebra::Vector3;
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

/// The state at the end (or the start) of a run, by name.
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

/// The modelling options of a run and the parameters they switch on, by name: the
/// `options` object every run reports (a closed-loop run adds its controller's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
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

impl ModelSummary {
    /// The options `model` with the parameters `params`.
    pub fn new(model: &ModelOptions, params: &Params) -> Self {
        let ModelOptions {
            model: _,
            drag,
            c9,
            gyroscopic,
            reaction,
            limits,
            exact_euler_rates,
        } = *model;
        ModelSummary {
            drag: drag.name().into(),
            c9,
            gyroscopic,
            reaction,
            limits,
            exact_euler_rates,
            thrust_to_weight: params.thrust_to_weight.to_string(),
            tau_m: params.tau_m,
            jr: params.jr,
        }
    }
}

/// The part of a [`Summary`] that is one kind of run's own, and where the JSON object
/// puts it: its entries come after `frame` and `model`, and the final state is under
/// [`RunKind::FINAL_KEY`].
pub trait RunKind {
    /// The JSON key of the final state.
    const FINAL_KEY: &'static str;
    /// Writes this part's entries into the summary's JSON object.
    fn entries<M: SerializeMap>(&self, map: &mut M) -> Result<(), M::Error>;
}

/// The summary of a run; serialised as one JSON object with the keys `frame`, `model`,
/// the setup's keys, `duration_s`, `dt_s`, `integrator`, `engine`, the final state, and the
/// fields from `max_abs_roll_deg` on.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary<K> {
    /// Frame name.
    pub frame: String,
    /// Model name.
    pub model: String,
    /// What this kind of run reports of its own.
    pub setup: K,
    /// Duration, s.
    pub duration_s: f64,
    /// Step, s.
    pub dt_s: f64,
    /// Integrator name.
    pub integrator: String,
    /// The engine that flew the run.
    pub engine: Engine,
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

impl<K> Summary<K> {
    /// The summary of the run that `engine` flew on `grid` and that ended in `end`.
    pub fn new<const R: usize>(
        frame: impl Into<String>,
        model: impl Into<String>,
        setup: K,
        grid: &Grid,
        integrator: Integrator,
        engine: Engine,
        end: &RunEnd<R>,
    ) -> Self {
        let (x, out, maxima) = (&end.state, &end.outputs, &end.maxima);
        let deg = maxima.euler.map(f64::to_degrees);
        Summary {
            frame: frame.into(),
            model: model.into(),
            setup,
            duration_s: grid.duration(),
            dt_s: grid.dt(),
            integrator: integrator.name().into(),
            engine,
            final_state: FinalState::new(x, &out.euler),
            max_abs_roll_deg: deg.x,
            max_abs_pitch_deg: deg.y,
            max_abs_yaw_deg: deg.z,
            max_abs_omega_r: maxima.omega_r,
            energy_j: x.energy,
            mean_power_w: x.energy / grid.duration(),
            saturated_fraction: maxima.saturated_fraction(),
        }
    }
}

impl<K: RunKind> Summary<K> {
    /// As pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

impl<K: RunKind> Serialize for Summary<K> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("frame", &self.frame)?;
        m.serialize_entry("model", &self.model)?;
        self.setup.entries(&mut m)?;
        m.serialize_entry("duration_s", &self.duration_s)?;
        m.serialize_entry("dt_s", &self.dt_s)?;
        m.serialize_entry("integrator", &self.integrator)?;
        m.serialize_entry("engine", &self.engine)?;
        m.serialize_entry(K::FINAL_KEY, &self.final_state)?;
        m.serialize_entry("max_abs_roll_deg", &self.max_abs_roll_deg)?;
        m.serialize_entry("max_abs_pitch_deg", &self.max_abs_pitch_deg)?;
        m.serialize_entry("max_abs_yaw_deg", &self.max_abs_yaw_deg)?;
        m.serialize_entry("max_abs_omega_r", &self.max_abs_omega_r)?;
        m.serialize_entry("energy_j", &self.energy_j)?;
        m.serialize_entry("mean_power_w", &self.mean_power_w)?;
        m.serialize_entry("saturated_fraction", &self.saturated_fraction)?;
        m.end()
    }
}

//! Linearisation about a trim: A = ∂f/∂x, B = ∂f/∂u in closed form, C and D for chosen
//! outputs, poles with natural frequency and damping, controllability and
//! observability, and the plus-against-cross pole table.
//!
//! # States, inputs, outputs
//! Open loop, 12 states, named as [`crate::dynamics::component_name`] names them:
//! x = (r, v, η, ω) = (position.x..z, velocity.x..z, euler.roll..yaw, body_rates.p..r),
//! r and v in the world frame, η = (φ, θ, ψ) Z-Y-X Euler angles, ω in the body frame.
//! Inputs: the wrench command u = (u1, u2, u3, u4) (N, N·m) through the mixer
//! w = B⁺ u ([`InputKind::Wrench`]), or the squared rotor speeds w_i = Ω_i²
//! ([`InputKind::RotorSquared`]). Closed loop: the PID states are appended,
//! integral.roll..yaw and, with derivative on error, filter.roll..yaw; the inputs are
//! the attitude set-points (φ_ref, θ_ref, ψ_ref). Outputs: any state by name, and
//! `omega_r` (Ω_r = Σ s_i Ω_i, Eq 10). Motors are instantaneous (τ_m = 0, the paper's
//! choice) and the controller continuous: the linearisation rejects other choices.
//!
//! # Attitude parametrisation
//! Both models are linearised in Euler angles. The paper model integrates them
//! (η̇ = ω, or η̇ = T(η) ω with `exact_euler_rates`). The reference model integrates a
//! quaternion; it is linearised in the Z-Y-X Euler angles of that quaternion, whose
//! exact kinematics are η̇ = T(φ, θ) ω (valid for |θ| < 90°; a unit test checks it
//! against the quaternion flow q̇ = ½ q ⊗ (0, ω)). The controller measures the same
//! Euler angles, so the closed loop needs no other map.
//!
//! # Equations differentiated (τ_m = 0, Ω_i = sgn(w_i) √|w_i|)
//! - ṙ = v
//! - v̇ = (u1/m) R(η) e_z + F/m − g e_z, u1 = Σ K_f w_i; paper: F = d(v) (world drag),
//!   reference: F = R d(Rᵀ v) (body drag), with d the drag law of [`DragLaw`]
//! - η̇ = ω (paper) or T(η) ω
//! - J ω̇ = M − ω × (J ω) − g_G J_r Ω_r (q, −p, 0) − c9 J_r Ω_r e_z, M = rows 2–4 of B w
//!
//! with the derivatives ∂(R e_z)/∂η, ∂R/∂η, ∂T/∂η, ∂d/∂v written out below,
//! −∂(ω × Jω)/∂ω = \[Jω\]× − \[ω\]× J and ∂Ω_r/∂w_i = s_i / (2 |Ω_i|). Closed loop,
//! derivative on measurement: u_{k+1} = K_p e_k + K_i I_k − K_d ω_k, e = η_ref − η,
//! İ = e; on error: u_{k+1} = K_p e_k + K_i I_k + K_d N (e_k − x_f,k), ẋ_f = N (e − x_f);
//! collective constant u1 = trim, or the altitude hold of [`crate::controller`]. Then
//! A_cl = [[A + B_w B⁺ ∂u/∂x, B_w B⁺ ∂u/∂x_c], [∂ẋ_c/∂x, ∂ẋ_c/∂x_c]].
//!
//! # Trim
//! Hover: level, at rest, w = B⁺ (m g, 0, 0, 0). Straight level flight at speed V and
//! heading χ (velocity V (cos χ, sin χ, 0), ψ = χ): (φ, θ, u1) solved by Newton's method
//! on the force balance v̇ = 0 of the production [`Plant`], started from
//! [`crate::scenario::level_flight_trim`]; the residual ‖(v̇, η̇, ω̇)‖ of the production
//! derivative at the trim is reported.
//!
//! # Eigen-analysis
//! Poles λ from [`crate::eigen::eigen`]: ω_n = |λ|, ζ = −Re λ / |λ|, τ = −1/Re λ (s;
//! negative for an unstable pole), sorted by ω_n then Im λ; |λ| < [`ZERO_POLE`] is a zero
//! pole (ζ and τ undefined). Controllability and observability ranks come from the
//! orthogonal staircase (Kalman decomposition by SVDs, as MATLAB's `ctrbf`), which does
//! not form the ill-conditioned matrix [B, AB, …]; the singular values of each step are
//! reported. Tolerance: [`STAIRCASE_TOL_FACTOR`] × [`crate::eigen::rank_tolerance`] of
//! the pencil's size and norm.

use crate::closed_loop::ClosedLoop;
use crate::controller::{
    Collective, CollectiveTrim, Controller, ControllerOptions, DerivativeMode, MIN_TILT_COS, Timing,
};
use crate::dynamics::{
    DragLaw, Model, ModelOptions, Plant, State, component_name, euler_rate_matrix,
    quaternion_from_euler, rotation_from_euler,
};
use crate::eigen;
use crate::error::{Error, Result, ensure_finite, ensure_non_negative};
use crate::frame::Frame;
use crate::integrate::System;
use crate::mixer::{Mixer, signed_sqrt};
use crate::params::Params;
use nalgebra::{Complex, DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3, Vector4};
use serde::Serialize;
use std::fmt::Write as _;
use std::str::FromStr;

mod compare;
mod jacobian;
mod poles;
mod rank;
mod render;
#[cfg(test)]
mod tests;
mod trim;

pub use compare::*;
pub use jacobian::*;
pub use poles::*;
pub use rank::*;
pub use render::*;
pub use trim::*;

/// Open-loop state count.
pub const N: usize = 12;

/// A pole with |λ| below this (rad/s) is a zero pole: an integrator (position, or a
/// velocity without drag). At hover the integrator chains (x → v → θ → q) are
/// nilpotent, and the Schur iteration returns them at 0 or within round-off of it
/// (≤ 5e−14 for the frames here); off hover a Jordan block of size k can come out
/// O(ε^{1/k} ‖A‖) from 0 (≈ 1e−7 for k = 2), which this threshold absorbs. No physical pole of these models is this slow (τ > 11 days).
pub const ZERO_POLE: f64 = 1e-6;

/// An eigenpair passes when ‖A v − λ v‖ / ‖A‖_F is below this (backward-stable
/// solver: a few hundred ε for these sizes).
pub const EIGEN_RESIDUAL_TOL: f64 = 1e-12;

/// The 12 open-loop state names.
pub const STATE_NAMES: [&str; N] = [
    "position.x",
    "position.y",
    "position.z",
    "velocity.x",
    "velocity.y",
    "velocity.z",
    "euler.roll",
    "euler.pitch",
    "euler.yaw",
    "body_rates.p",
    "body_rates.q",
    "body_rates.r",
];

/// Default outputs: what a position and attitude sensor measures.
pub const DEFAULT_OUTPUTS: [&str; 6] = [
    "position.x",
    "position.y",
    "position.z",
    "euler.roll",
    "euler.pitch",
    "euler.yaw",
];

/// The trim to linearise about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrimKind {
    /// Level, at rest.
    Hover,
    /// Straight level flight.
    Forward {
        /// Speed, m/s (≥ 0).
        speed: f64,
        /// Heading χ of the velocity and of the nose, rad (0 = world x).
        heading: f64,
    },
}

impl FromStr for TrimKind {
    type Err = Error;
    /// `hover`, `forward:<speed m/s>` or `forward:<speed m/s>:<heading deg>`.
    fn from_str(s: &str) -> Result<TrimKind> {
        let t = s.trim();
        if t.eq_ignore_ascii_case("hover") {
            return Ok(TrimKind::Hover);
        }
        let rule = "must be `hover`, `forward:<speed m/s>` or `forward:<speed m/s>:<heading deg>`";
        let mut parts = t.split(':');
        let head = parts.next().unwrap_or_default();
        if !head.eq_ignore_ascii_case("forward") {
            return Err(Error::invalid("trim", s, rule));
        }
        let number = |p: Option<&str>, field: &str| -> Result<Option<f64>> {
            match p {
                None => Ok(None),
                Some(v) => {
                    let x: f64 = v
                        .trim()
                        .parse()
                        .map_err(|_| Error::invalid(field, v, rule))?;
                    ensure_finite(field, x).map(Some)
                }
            }
        };
        let speed =
            number(parts.next(), "trim speed")?.ok_or_else(|| Error::invalid("trim", s, rule))?;
        ensure_non_negative("trim speed", speed)?;
        let heading = number(parts.next(), "trim heading")?.unwrap_or(0.0);
        if parts.next().is_some() {
            return Err(Error::invalid("trim", s, rule));
        }
        Ok(TrimKind::Forward {
            speed,
            heading: heading.to_radians(),
        })
    }
}

impl std::fmt::Display for TrimKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrimKind::Hover => f.write_str("hover"),
            TrimKind::Forward { speed, heading } => {
                // heading in degrees, rounded to 1e−9 deg so that 30 prints as 30
                let deg = (heading.to_degrees() * 1e9).round() / 1e9;
                write!(f, "forward:{speed}:{deg}")
            }
        }
    }
}

/// The open-loop input vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputKind {
    /// u = (u1, u2, u3, u4) through the mixer.
    Wrench,
    /// w_i = Ω_i².
    RotorSquared,
}

impl InputKind {
    /// Both.
    pub const ALL: [InputKind; 2] = [InputKind::Wrench, InputKind::RotorSquared];
    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Wrench => "wrench",
            InputKind::RotorSquared => "rotor-squared",
        }
    }
}
crate::error::name_enum!(InputKind, "input kind");

/// What to linearise.
#[derive(Debug, Clone, PartialEq)]
pub struct LinSpec {
    /// Frame (its rotor count fixes the number of w inputs).
    pub frame: Frame,
    /// Parameters (τ_m must be 0).
    pub params: Params,
    /// Model and its switches.
    pub model: ModelOptions,
    /// Controller (continuous timing only).
    pub controller: ControllerOptions,
    /// Trim.
    pub trim: TrimKind,
    /// Append the PID states and take the set-points as inputs.
    pub closed_loop: bool,
    /// Open-loop inputs.
    pub inputs: InputKind,
    /// Output names (states, or `omega_r`).
    pub outputs: Vec<String>,
}

impl LinSpec {
    /// Hover, open loop, wrench inputs, [`DEFAULT_OUTPUTS`], the frame's paper
    /// parameters and the model's default switches.
    pub fn new(frame: Frame, model: Model) -> Self {
        LinSpec {
            frame,
            params: frame.paper_params(),
            model: ModelOptions::defaults(model),
            controller: ControllerOptions::default(),
            trim: TrimKind::Hover,
            closed_loop: false,
            inputs: InputKind::Wrench,
            outputs: DEFAULT_OUTPUTS.iter().map(|s| s.to_string()).collect(),
        }
    }
}

/// The operating point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimPoint {
    /// `hover` or `forward:<speed>:<heading deg>`.
    pub kind: String,
    /// (φ, θ, ψ), rad.
    pub euler: [f64; 3],
    /// v in W, m/s.
    pub velocity: [f64; 3],
    /// Collective, N.
    pub u1: f64,
    /// Ω_i², rad²/s².
    pub rotor_speeds_squared: Vec<f64>,
    /// Ω_i, rad/s.
    pub rotor_speeds: Vec<f64>,
    /// Ω_r, rad/s.
    pub omega_r: f64,
    /// ‖(v̇, η̇, ω̇)‖ of the production derivative at the trim (SI units mixed: m/s²,
    /// rad/s, rad/s²).
    pub residual: f64,
    /// Newton iterations (0 for hover).
    pub iterations: usize,
}

/// A linear model ẋ = A x + B u, y = C x + D u about a trim, with named signals.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearisation {
    /// Frame.
    pub frame: Frame,
    /// Model.
    pub model: Model,
    /// PID states appended, set-points as inputs.
    pub closed_loop: bool,
    /// The trim.
    pub trim: TrimPoint,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// A.
    pub a: DMatrix<f64>,
    /// B.
    pub b: DMatrix<f64>,
    /// C.
    pub c: DMatrix<f64>,
    /// D.
    pub d: DMatrix<f64>,
}

/// The linear model of `spec` (any preset frame).
///
/// ```
/// use quadspec::{Frame, LinSpec, Model, linearise};
/// let mut spec = LinSpec::new(Frame::Plus, Model::Paper);
/// spec.closed_loop = true; // the PID's states appended, set-points as inputs
/// let lin = linearise(&spec)?;
/// assert_eq!(lin.a.nrows(), lin.states.len());
/// assert_eq!(lin.b.ncols(), lin.inputs.len());
/// # Ok::<(), quadspec::Error>(())
/// ```
pub fn linearise(spec: &LinSpec) -> Result<Linearisation> {
    match spec.frame.rotor_count() {
        4 => LinearModel::<4>::new(spec)?.linearise(spec),
        6 => LinearModel::<6>::new(spec)?.linearise(spec),
        _ => LinearModel::<8>::new(spec)?.linearise(spec),
    }
}

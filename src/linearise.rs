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

/// The model about one trim, for any rotor count R: the production right-hand sides
/// and their analytic Jacobians at any state.
#[derive(Debug, Clone)]
pub struct LinearModel<const R: usize> {
    plant: Plant<R>,
    mixer: Mixer<R>,
    closed: ClosedLoop<R>,
    spin: SVector<f64, R>,
    x0: SVector<f64, N>,
    w0: SVector<f64, R>,
    trim: TrimPoint,
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// ∂R/∂φ, ∂R/∂θ, ∂R/∂ψ of R = R_z(ψ) R_y(θ) R_x(φ).
pub fn rotation_partials(euler: &Vector3<f64>) -> [Matrix3<f64>; 3] {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let (sp, cp) = euler.z.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cf, -sf, 0.0, sf, cf);
    let ry = Matrix3::new(ct, 0.0, st, 0.0, 1.0, 0.0, -st, 0.0, ct);
    let rz = Matrix3::new(cp, -sp, 0.0, sp, cp, 0.0, 0.0, 0.0, 1.0);
    let drx = Matrix3::new(0.0, 0.0, 0.0, 0.0, -sf, -cf, 0.0, cf, -sf);
    let dry = Matrix3::new(-st, 0.0, ct, 0.0, 0.0, 0.0, -ct, 0.0, -st);
    let drz = Matrix3::new(-sp, -cp, 0.0, cp, -sp, 0.0, 0.0, 0.0, 0.0);
    [rz * ry * drx, rz * dry * rx, drz * ry * rx]
}

/// ∂T/∂φ and ∂T/∂θ of the Euler-rate matrix T(φ, θ) ([`euler_rate_matrix`]).
pub fn euler_rate_partials(euler: &Vector3<f64>) -> [Matrix3<f64>; 2] {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let tt = st / ct;
    let c2 = ct * ct;
    [
        Matrix3::new(
            0.0,
            cf * tt,
            -sf * tt,
            0.0,
            -sf,
            -cf,
            0.0,
            cf / ct,
            -sf / ct,
        ),
        Matrix3::new(
            0.0,
            sf / c2,
            cf / c2,
            0.0,
            0.0,
            0.0,
            0.0,
            sf * st / c2,
            cf * st / c2,
        ),
    ]
}

/// ∂d/∂v of the drag law d at velocity v.
pub fn drag_jacobian(law: DragLaw, kd: &Vector3<f64>, v: &Vector3<f64>) -> Matrix3<f64> {
    match law {
        DragLaw::None => Matrix3::zeros(),
        DragLaw::Linear => -Matrix3::from_diagonal(kd),
        DragLaw::Quadratic => {
            let s = v.norm();
            if s == 0.0 {
                Matrix3::zeros()
            } else {
                -(Matrix3::from_diagonal(kd) * s + kd.component_mul(v) * v.transpose() / s)
            }
        }
        DragLaw::QuadraticPerAxis => -Matrix3::from_diagonal(&(2.0 * kd.component_mul(&v.abs()))),
    }
}

/// The production state of a linearisation state (attitude both ways, PID states).
fn production_state<const R: usize>(x: &[f64], w: &SVector<f64, R>) -> State<R> {
    let v3 = |k: usize| Vector3::new(x[k], x[k + 1], x[k + 2]);
    let euler = v3(6);
    let mut s = State::at_rest(euler, w.map(signed_sqrt));
    s.position = v3(0);
    s.velocity = v3(3);
    s.body_rates = v3(9);
    if x.len() >= 15 {
        s.integral = v3(12);
    }
    if x.len() >= 18 {
        s.filter = v3(15);
    }
    s
}

impl<const R: usize> LinearModel<R> {
    /// The model of `spec` about its trim (rotor count R must be the frame's).
    pub fn new(spec: &LinSpec) -> Result<Self> {
        if spec.frame.rotor_count() != R {
            return Err(Error::invalid(
                "frame",
                spec.frame,
                format!("has {} rotors, not {R}", spec.frame.rotor_count()),
            ));
        }
        if spec.params.tau_m != 0.0 {
            return Err(Error::invalid(
                "tau_m",
                spec.params.tau_m,
                "the linearisation models instantaneous motors only: set tau_m = 0",
            ));
        }
        if spec.controller.timing != Timing::Continuous {
            return Err(Error::invalid(
                "timing",
                spec.controller.timing,
                "the linearisation needs the continuous-time controller",
            ));
        }
        let params = spec.params;
        let geometry = spec.frame.geometry::<R>(params.arm_length)?;
        let mixer = Mixer::new(&geometry, &params)?;
        let plant = Plant::new(params, &geometry, spec.model);
        let controller = Controller::new(&params, spec.controller)?;
        let (euler, velocity, u1, iterations) = match spec.trim {
            TrimKind::Hover => (Vector3::zeros(), Vector3::zeros(), params.weight(), 0),
            TrimKind::Forward { speed, heading } => {
                ensure_non_negative("trim speed", speed)?;
                ensure_finite("trim heading", heading)?;
                forward_trim(&plant, &mixer, speed, heading)?
            }
        };
        let w0 = mixer.matrix() * Vector4::new(u1, 0.0, 0.0, 0.0);
        if let Some(i) = w0.iter().position(|w| *w <= 0.0) {
            return Err(Error::invalid(
                "trim",
                spec.trim,
                format!(
                    "rotor {} stops at the trim (Ω² = {:e}): ∂Ω/∂Ω² is unbounded",
                    i + 1,
                    w0[i]
                ),
            ));
        }
        let mix = mixer.mix(&Vector4::new(u1, 0.0, 0.0, 0.0), spec.model.limits);
        if mix.saturated {
            return Err(Error::invalid(
                "trim",
                spec.trim,
                format!(
                    "a motor limit is active at the trim (clipped by {:e} rad²/s²): the model is not differentiable there",
                    mix.clipped
                ),
            ));
        }
        let collective = CollectiveTrim {
            u1,
            vertical: u1 * euler.x.cos() * euler.y.cos(),
            z_ref: 0.0,
        };
        let closed = ClosedLoop::new(plant.clone(), mixer.clone(), controller, euler, collective);
        let mut x0 = SVector::<f64, N>::zeros();
        x0.fixed_rows_mut::<3>(3).copy_from(&velocity);
        x0.fixed_rows_mut::<3>(6).copy_from(&euler);
        let speeds = w0.map(signed_sqrt);
        let mut lm = LinearModel {
            spin: geometry.spin_signs(),
            trim: TrimPoint {
                kind: spec.trim.to_string(),
                euler: euler.into(),
                velocity: velocity.into(),
                u1,
                rotor_speeds_squared: w0.iter().copied().collect(),
                rotor_speeds: speeds.iter().copied().collect(),
                omega_r: plant.omega_r(&speeds),
                residual: 0.0,
                iterations,
            },
            plant,
            mixer,
            closed,
            x0,
            w0,
        };
        let f = lm.open_rhs(&x0, &w0);
        lm.trim.residual = f.rows(3, N - 3).norm();
        if !lm.trim.residual.is_finite() {
            return Err(Error::invalid(
                "trim",
                spec.trim,
                "the derivative at the trim is not finite",
            ));
        }
        Ok(lm)
    }

    /// The trim.
    pub fn trim(&self) -> &TrimPoint {
        &self.trim
    }

    /// The trim state (position at the origin).
    pub fn trim_state(&self) -> SVector<f64, N> {
        self.x0
    }

    /// Ω² at the trim.
    pub fn trim_inputs(&self) -> SVector<f64, R> {
        self.w0
    }

    /// The mixer.
    pub fn mixer(&self) -> &Mixer<R> {
        &self.mixer
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<R> {
        &self.plant
    }

    /// The number of closed-loop states: 15, or 18 with derivative on error.
    pub fn closed_len(&self) -> usize {
        match self.closed.controller().options().derivative {
            DerivativeMode::Measurement => N + 3,
            DerivativeMode::Error => N + 6,
        }
    }

    /// The closed-loop trim state (PID states zero: the trim needs no moment).
    pub fn closed_trim_state(&self) -> DVector<f64> {
        let mut x = DVector::zeros(self.closed_len());
        x.rows_mut(0, N).copy_from(&self.x0);
        x
    }

    /// The set-point at the trim (the trim attitude).
    pub fn trim_setpoint(&self) -> Vector3<f64> {
        Vector3::new(self.x0[6], self.x0[7], self.x0[8])
    }

    /// The production open-loop right-hand side at Euler-angle state `x` and squared
    /// speeds `w`: [`Plant::rigid_body`] (quaternion set from η for the reference
    /// model), with η̇ = T(η) ω ([`euler_rate_matrix`]) for the reference model.
    pub fn open_rhs(&self, x: &SVector<f64, N>, w: &SVector<f64, R>) -> SVector<f64, N> {
        let s = production_state(x.as_slice(), w);
        let d = self
            .plant
            .rigid_body(&s, &s.rotor_speeds, &SVector::zeros());
        self.pack(&s, &d)
    }

    fn pack(&self, s: &State<R>, d: &State<R>) -> SVector<f64, N> {
        let eta_dot = match self.plant.options().model {
            Model::Paper => d.euler,
            Model::Reference => euler_rate_matrix(&s.euler) * s.body_rates,
        };
        let mut f = SVector::<f64, N>::zeros();
        f.fixed_rows_mut::<3>(0).copy_from(&d.position);
        f.fixed_rows_mut::<3>(3).copy_from(&d.velocity);
        f.fixed_rows_mut::<3>(6).copy_from(&eta_dot);
        f.fixed_rows_mut::<3>(9).copy_from(&d.body_rates);
        f
    }

    /// The production closed-loop right-hand side ([`ClosedLoop`]'s derivative) at the
    /// closed-loop state `x` and attitude set-point `setpoint`.
    pub fn closed_rhs(&self, x: &DVector<f64>, setpoint: &Vector3<f64>) -> DVector<f64> {
        let mut cl = self.closed.clone();
        cl.set_setpoint(*setpoint);
        let s = production_state(x.as_slice(), &self.w0);
        let d = cl.derivative(0.0, &s);
        let mut f = DVector::zeros(self.closed_len());
        f.rows_mut(0, N).copy_from(&self.pack(&s, &d));
        f.rows_mut(N, 3).copy_from(&d.integral);
        if self.closed_len() > N + 3 {
            f.rows_mut(N + 3, 3).copy_from(&d.filter);
        }
        f
    }

    /// ∂Ω_r/∂w_i = s_i / (2 |Ω_i|) at squared speeds `w`.
    pub fn omega_r_gradient(&self, w: &SVector<f64, R>) -> SVector<f64, R> {
        SVector::from_fn(|i, _| self.spin[i] / (2.0 * signed_sqrt(w[i]).abs()))
    }

    /// Analytic A = ∂f/∂x (12 × 12) and B_w = ∂f/∂w (12 × R) at any state `x` and
    /// squared speeds `w` (every w_i ≠ 0).
    pub fn open_jacobians(
        &self,
        x: &SVector<f64, N>,
        w: &SVector<f64, R>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, R>) {
        let p = self.plant.params();
        let o = self.plant.options();
        let reference = o.model == Model::Reference;
        let m = p.mass;
        let kd = Vector3::from(p.drag);
        let v = Vector3::new(x[3], x[4], x[5]);
        let eta = Vector3::new(x[6], x[7], x[8]);
        let om = Vector3::new(x[9], x[10], x[11]);
        let b = self.mixer.effectiveness();
        let u = b * w;
        let u1 = u[0];
        let rot = rotation_from_euler(&eta);
        let dr = rotation_partials(&eta);
        let speeds = w.map(signed_sqrt);
        let omega_r = self.spin.dot(&speeds);
        let grad_r = self.omega_r_gradient(w);
        let mut a = SMatrix::<f64, N, N>::zeros();
        let mut bw = SMatrix::<f64, N, R>::zeros();
        // ṙ = v
        a.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&Matrix3::identity());
        // v̇ = (u1/m) R e_z + F/m − g e_z
        let (df_dv, df_deta) = if reference {
            let vb = rot.transpose() * v;
            let db = drag_jacobian(o.drag, &kd, &vb);
            let fb = o.drag.force(&kd, &vb);
            let dv = rot * db * rot.transpose();
            let de = dr.map(|dk| dk * fb + rot * db * (dk.transpose() * v));
            (dv, de)
        } else {
            (drag_jacobian(o.drag, &kd, &v), [Vector3::zeros(); 3])
        };
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(df_dv / m));
        for k in 0..3 {
            let col = dr[k].column(2) * (u1 / m) + df_deta[k] / m;
            a.fixed_view_mut::<3, 1>(3, 6 + k).copy_from(&col);
        }
        let thrust_dir = rot.column(2) / m;
        for i in 0..R {
            bw.fixed_view_mut::<3, 1>(3, i)
                .copy_from(&(thrust_dir * b[(0, i)]));
        }
        // η̇
        if reference || o.exact_euler_rates {
            let t = euler_rate_matrix(&eta);
            let dt = euler_rate_partials(&eta);
            a.fixed_view_mut::<3, 3>(6, 9).copy_from(&t);
            a.fixed_view_mut::<3, 1>(6, 6).copy_from(&(dt[0] * om));
            a.fixed_view_mut::<3, 1>(6, 7).copy_from(&(dt[1] * om));
        } else {
            a.fixed_view_mut::<3, 3>(6, 9)
                .copy_from(&Matrix3::identity());
        }
        // J ω̇ = M − ω × Jω − g_G J_r Ω_r (q, −p, 0) − c9 J_r Ω_r e_z
        let j = Matrix3::from_diagonal(&Vector3::from(p.inertia));
        let mut dm_dw = SMatrix::<f64, 3, R>::from_fn(|r, c| b[(r + 1, c)]);
        let mut dm_dom = skew(&(j * om)) - skew(&om) * j;
        if o.gyroscopic {
            dm_dom -= p.jr * omega_r * Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            let g = Vector3::new(om.y, -om.x, 0.0) * p.jr;
            dm_dw -= g * grad_r.transpose();
        }
        if o.c9 {
            for i in 0..R {
                dm_dw[(2, i)] -= p.jr * grad_r[i];
            }
        }
        for r in 0..3 {
            let inv = 1.0 / p.inertia[r];
            for c in 0..3 {
                a[(9 + r, 9 + c)] = dm_dom[(r, c)] * inv;
            }
            for c in 0..R {
                bw[(9 + r, c)] = dm_dw[(r, c)] * inv;
            }
        }
        (a, bw)
    }

    /// The command u = (u1..u4) at the closed-loop state `x` and set-point, with
    /// ∂u/∂x (4 × n) and ∂u/∂setpoint (4 × 3).
    pub fn command_jacobians(
        &self,
        x: &DVector<f64>,
        setpoint: &Vector3<f64>,
    ) -> (Vector4<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.closed_len();
        let params = self.plant.params();
        let ctrl = self.closed.controller().options();
        let trim = self.closed.trim();
        let mut du = DMatrix::zeros(4, n);
        let mut dsp = DMatrix::zeros(4, 3);
        let mut u = Vector4::zeros();
        let eta = Vector3::new(x[6], x[7], x[8]);
        match ctrl.collective {
            Collective::Constant => u[0] = trim.u1,
            Collective::AltitudeHold { kp, kd } => {
                let raw = eta.x.cos() * eta.y.cos();
                let tilt = raw.max(MIN_TILT_COS);
                let num = trim.vertical + params.mass * (kp * (trim.z_ref - x[2]) - kd * x[5]);
                u[0] = num / tilt;
                du[(0, 2)] = -params.mass * kp / tilt;
                du[(0, 5)] = -params.mass * kd / tilt;
                if raw > MIN_TILT_COS {
                    du[(0, 6)] = num * eta.x.sin() * eta.y.cos() / (tilt * tilt);
                    du[(0, 7)] = num * eta.x.cos() * eta.y.sin() / (tilt * tilt);
                }
            }
        }
        for k in 0..3 {
            let g = params.gains.axis(k);
            let e = setpoint[k] - eta[k];
            let row = k + 1;
            u[row] = g.kp * e + g.ki * x[N + k];
            du[(row, 6 + k)] = -g.kp;
            dsp[(row, k)] = g.kp;
            du[(row, N + k)] = g.ki;
            match ctrl.derivative {
                DerivativeMode::Measurement => {
                    u[row] -= g.kd * x[9 + k];
                    du[(row, 9 + k)] = -g.kd;
                }
                DerivativeMode::Error => {
                    let nf = ctrl.filter_n;
                    u[row] += g.kd * nf * (e - x[N + 3 + k]);
                    du[(row, 6 + k)] -= g.kd * nf;
                    dsp[(row, k)] += g.kd * nf;
                    du[(row, N + 3 + k)] = -g.kd * nf;
                }
            }
        }
        (u, du, dsp)
    }

    /// Analytic closed-loop A (n × n) and B (n × 3, set-point inputs) at the
    /// closed-loop state `x` and set-point (motor limits inactive).
    pub fn closed_jacobians(
        &self,
        x: &DVector<f64>,
        setpoint: &Vector3<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.closed_len();
        let (u, du, dsp) = self.command_jacobians(x, setpoint);
        let w = self.mixer.matrix() * u;
        let xo = SVector::<f64, N>::from_fn(|i, _| x[i]);
        let (a, bw) = self.open_jacobians(&xo, &w);
        let g = DMatrix::from_fn(N, 4, |i, j| (bw * self.mixer.matrix())[(i, j)]);
        let mut acl = DMatrix::zeros(n, n);
        let mut bcl = DMatrix::zeros(n, 3);
        acl.view_mut((0, 0), (N, N)).copy_from(&a);
        let top = &g * &du;
        let mut view = acl.view_mut((0, 0), (N, n));
        view += &top;
        bcl.view_mut((0, 0), (N, 3)).copy_from(&(&g * &dsp));
        for k in 0..3 {
            // İ = η_ref − η
            acl[(N + k, 6 + k)] = -1.0;
            bcl[(N + k, k)] = 1.0;
            if n > N + 3 {
                let nf = self.closed.controller().options().filter_n;
                acl[(N + 3 + k, 6 + k)] = -nf;
                acl[(N + 3 + k, N + 3 + k)] = -nf;
                bcl[(N + 3 + k, k)] = nf;
            }
        }
        (acl, bcl)
    }

    /// The state names of the open or closed loop.
    pub fn state_names(&self, closed_loop: bool) -> Vec<String> {
        let mut names: Vec<String> = STATE_NAMES.iter().map(|s| s.to_string()).collect();
        if closed_loop {
            names.extend((0..3).map(|k| component_name("integral", k)));
            if self.closed_len() > N + 3 {
                names.extend((0..3).map(|k| component_name("filter", k)));
            }
        }
        names
    }

    /// The linear model at the trim.
    pub fn linearise(&self, spec: &LinSpec) -> Result<Linearisation> {
        let states = self.state_names(spec.closed_loop);
        let (a, b, inputs, omega_c, omega_d) = if spec.closed_loop {
            let x = self.closed_trim_state();
            let sp = self.trim_setpoint();
            let (a, b) = self.closed_jacobians(&x, &sp);
            let (_, du, dsp) = self.command_jacobians(&x, &sp);
            let gm = self.omega_r_gradient(&self.w0).transpose() * self.mixer.matrix();
            let gm = DMatrix::from_row_slice(1, 4, gm.as_slice());
            let inputs = ["euler_ref.roll", "euler_ref.pitch", "euler_ref.yaw"];
            (a, b, inputs.map(String::from).to_vec(), &gm * du, &gm * dsp)
        } else {
            let (a, bw) = self.open_jacobians(&self.x0, &self.w0);
            let grad = self.omega_r_gradient(&self.w0);
            let a = DMatrix::from_fn(N, N, |i, j| a[(i, j)]);
            match spec.inputs {
                InputKind::RotorSquared => (
                    a,
                    DMatrix::from_fn(N, R, |i, j| bw[(i, j)]),
                    (1..=R).map(|i| format!("w{i}")).collect(),
                    DMatrix::zeros(1, N),
                    DMatrix::from_fn(1, R, |_, j| grad[j]),
                ),
                InputKind::Wrench => {
                    let bu = bw * self.mixer.matrix();
                    let gu = grad.transpose() * self.mixer.matrix();
                    (
                        a,
                        DMatrix::from_fn(N, 4, |i, j| bu[(i, j)]),
                        (1..=4).map(|i| format!("u{i}")).collect(),
                        DMatrix::zeros(1, N),
                        DMatrix::from_fn(1, 4, |_, j| gu[j]),
                    )
                }
            }
        };
        let n = states.len();
        let m = inputs.len();
        let mut c = DMatrix::zeros(spec.outputs.len(), n);
        let mut d = DMatrix::zeros(spec.outputs.len(), m);
        for (row, name) in spec.outputs.iter().enumerate() {
            if name == "omega_r" {
                c.row_mut(row).copy_from(&omega_c.row(0));
                d.row_mut(row).copy_from(&omega_d.row(0));
            } else if let Some(k) = states.iter().position(|s| s == name) {
                c[(row, k)] = 1.0;
            } else {
                return Err(Error::UnknownName {
                    kind: "output",
                    value: name.clone(),
                    expected: format!("omega_r, {}", states.join(", ")),
                });
            }
        }
        Ok(Linearisation {
            frame: spec.frame,
            model: spec.model.model,
            closed_loop: spec.closed_loop,
            trim: self.trim.clone(),
            states,
            inputs,
            outputs: spec.outputs.clone(),
            a,
            b,
            c,
            d,
        })
    }
}

/// The straight-flight trim's Newton iteration stops when ‖v̇‖ is below this fraction
/// of g: about 500 ε, the round-off of the acceleration's evaluation (a sum of terms of
/// size g), so that the iteration runs until only round-off is left.
pub const TRIM_NEWTON_TOLERANCE: f64 = 1e-13;

/// Most Newton steps of the straight-flight trim: from the fixed-point guess Newton
/// converges quadratically in a handful of steps where a trim exists; 50 bounds the
/// work where none does (it then stalls at a finite residual, reported as an error).
pub const TRIM_NEWTON_STEPS: usize = 50;

/// A straight-flight trim is accepted when ‖v̇‖ is below this fraction of g: four
/// orders above [`TRIM_NEWTON_TOLERANCE`] (a converged trim), and far below the
/// residual at which Newton stalls where no trim exists (1e−6 m/s² and more).
pub const TRIM_ACCEPT_TOLERANCE: f64 = 1e-9;

/// The central-difference step in φ and θ of the trim's Jacobian, rad: the difference's
/// truncation error (relative h² ≈ 1e−14) is at round-off and its round-off error
/// (ε/h ≈ 2e−9 relative) is ample for a Newton Jacobian, which needs a few digits only
/// (an inexact Jacobian slows Newton, it does not move the root it finds).
pub const TRIM_FD_ANGLE: f64 = 1e-7;

/// The central-difference step in u1 of the trim's Jacobian, as a fraction of the
/// weight (truncation 1e−12, round-off 2e−10 relative; see [`TRIM_FD_ANGLE`]).
pub const TRIM_FD_THRUST: f64 = 1e-6;

/// Newton on (φ, θ, u1) for v̇ = 0 of the production plant at velocity
/// V (cos χ, sin χ, 0) and ψ = χ. Returns (η, v, u1, iterations).
fn forward_trim<const R: usize>(
    plant: &Plant<R>,
    mixer: &Mixer<R>,
    speed: f64,
    heading: f64,
) -> Result<(Vector3<f64>, Vector3<f64>, f64, usize)> {
    let velocity = Vector3::new(heading.cos(), heading.sin(), 0.0) * speed;
    let weight = plant.params().weight();
    // Initial guess: the fixed-point trim of the scenarios, solved in the heading frame.
    let local = Vector3::new(speed, 0.0, 0.0);
    let z0 = match crate::scenario::level_flight_trim(plant, mixer, local) {
        Ok(t) => Vector3::new(t.euler.x, t.euler.y, t.u1),
        Err(_) => Vector3::new(0.0, 0.0, weight),
    };
    let g = plant.params().gravity;
    let accel = straight_flight_acceleration(plant, mixer, velocity, heading);
    let newton = trim_newton(&accel, z0, g, weight);
    let (z, residual, iterations) = (newton.z, newton.residual(), newton.iterations());
    if !newton.accepted(g) {
        return Err(Error::invalid(
            "trim speed",
            speed,
            format!(
                "no straight-flight trim found (acceleration residual {residual:e} m/s² after {iterations} Newton steps)"
            ),
        ));
    }
    Ok((Vector3::new(z.x, z.y, heading), velocity, z.z, iterations))
}

/// v̇ of the production plant at velocity `velocity`, ψ = `heading` and
/// z = (φ, θ, u1): thrust u1 through the mixer, no moments, body rates zero.
fn straight_flight_acceleration<'a, const R: usize>(
    plant: &'a Plant<R>,
    mixer: &'a Mixer<R>,
    velocity: Vector3<f64>,
    heading: f64,
) -> impl Fn(&Vector3<f64>) -> Vector3<f64> + 'a {
    move |z: &Vector3<f64>| {
        let eta = Vector3::new(z.x, z.y, heading);
        let w = mixer.matrix() * Vector4::new(z.z, 0.0, 0.0, 0.0);
        let mut s = State::at_rest(eta, w.map(signed_sqrt));
        s.quaternion = quaternion_from_euler(&eta);
        s.velocity = velocity;
        plant
            .rigid_body(&s, &s.rotor_speeds, &SVector::zeros())
            .velocity
    }
}

/// Newton's iterates on a trim's acceleration residual.
#[derive(Debug, Clone)]
struct TrimNewton {
    /// The last iterate (φ, θ, u1).
    z: Vector3<f64>,
    /// ‖v̇‖ at the start and after each Newton step.
    residuals: Vec<f64>,
}

impl TrimNewton {
    fn residual(&self) -> f64 {
        self.residuals.last().copied().unwrap_or(f64::NAN)
    }

    fn iterations(&self) -> usize {
        self.residuals.len().saturating_sub(1)
    }

    /// A trim: ‖v̇‖ finite and at most [`TRIM_ACCEPT_TOLERANCE`] g, and a positive
    /// thrust (an inverted solution, u1 < 0, is no trim of a quadrotor).
    fn accepted(&self, g: f64) -> bool {
        let r = self.residual();
        r.is_finite() && r <= TRIM_ACCEPT_TOLERANCE * g && self.z.z > 0.0
    }
}

/// Newton on `accel`(z) = 0 from `z0`, with central-difference Jacobians (steps
/// [`TRIM_FD_ANGLE`] in the angles, [`TRIM_FD_THRUST`] of `weight` in the thrust): it
/// stops at the first iterate with ‖v̇‖ ≤ [`TRIM_NEWTON_TOLERANCE`] g, after
/// [`TRIM_NEWTON_STEPS`], or at a singular Jacobian.
fn trim_newton(
    accel: &dyn Fn(&Vector3<f64>) -> Vector3<f64>,
    z0: Vector3<f64>,
    g: f64,
    weight: f64,
) -> TrimNewton {
    let mut z = z0;
    let mut r = accel(&z);
    let mut residuals = vec![r.norm()];
    while r.norm() > TRIM_NEWTON_TOLERANCE * g && residuals.len() <= TRIM_NEWTON_STEPS {
        let mut jac = Matrix3::zeros();
        for k in 0..3 {
            let h = if k == 2 {
                TRIM_FD_THRUST * weight
            } else {
                TRIM_FD_ANGLE
            };
            let mut zp = z;
            let mut zm = z;
            zp[k] += h;
            zm[k] -= h;
            jac.set_column(k, &((accel(&zp) - accel(&zm)) / (2.0 * h)));
        }
        let Some(inv) = jac.try_inverse() else { break };
        z -= inv * r;
        r = accel(&z);
        residuals.push(r.norm());
    }
    TrimNewton { z, residuals }
}

/// The linear model of `spec` (any preset frame).
pub fn linearise(spec: &LinSpec) -> Result<Linearisation> {
    match spec.frame.rotor_count() {
        4 => LinearModel::<4>::new(spec)?.linearise(spec),
        6 => LinearModel::<6>::new(spec)?.linearise(spec),
        _ => LinearModel::<8>::new(spec)?.linearise(spec),
    }
}

/// One pole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pole {
    /// Re λ, 1/s.
    pub real: f64,
    /// Im λ, rad/s.
    pub imag: f64,
    /// ω_n = |λ|, rad/s.
    pub natural_frequency: f64,
    /// ζ = −Re λ / |λ| (None for a zero pole).
    pub damping: Option<f64>,
    /// τ = −1/Re λ, s (None when Re λ = 0; negative when unstable).
    pub time_constant: Option<f64>,
    /// ‖A v − λ v‖ / ‖A‖_F of its eigenpair.
    pub residual: f64,
}

impl Pole {
    /// The pole of eigenvalue `z` (snapped to 0 when |z| < [`ZERO_POLE`]).
    pub fn new(z: Complex<f64>, residual: f64) -> Pole {
        let z = if z.norm() < ZERO_POLE {
            Complex::new(0.0, 0.0)
        } else {
            z
        };
        let wn = z.norm();
        Pole {
            real: z.re,
            imag: z.im,
            natural_frequency: wn,
            damping: (wn > 0.0).then(|| -z.re / wn),
            time_constant: (z.re != 0.0).then(|| -1.0 / z.re),
            residual,
        }
    }

    /// λ.
    pub fn value(&self) -> Complex<f64> {
        Complex::new(self.real, self.imag)
    }
}

/// The poles of A, sorted by ω_n, then Im λ.
pub fn poles(a: &DMatrix<f64>) -> Result<Vec<Pole>> {
    let e = eigen::eigen(a)?;
    let mut p: Vec<Pole> = e
        .values
        .iter()
        .zip(&e.residuals)
        .map(|(z, r)| Pole::new(*z, *r))
        .collect();
    p.sort_by(|x, y| {
        x.natural_frequency
            .total_cmp(&y.natural_frequency)
            .then(x.imag.total_cmp(&y.imag))
            .then(x.real.total_cmp(&y.real))
    });
    Ok(p)
}

/// The staircase's singular-value threshold is this many times
/// [`eigen::rank_tolerance`] of (A, B): each of up to n steps rotates A once more, and a
/// subspace that is invariant in exact arithmetic is so only to a few ε ‖A‖ cond(T) after
/// the model's own evaluation (B B⁺ = I to 1e−16, similarity transforms), so coupling
/// blocks that are zero in exact arithmetic come out at up to ~100 ε ‖A‖. The quad
/// models' smallest accepted singular values are above 1e−5 ‖A‖, far from the
/// resulting ~1e−11 ‖A‖.
pub const STAIRCASE_TOL_FACTOR: f64 = 1e3;

/// A rank from the orthogonal staircase, with the singular values of every step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankReport {
    /// Dimension of the controllable (observable) subspace.
    pub rank: usize,
    /// State dimension.
    pub states: usize,
    /// Singular-value threshold.
    pub tolerance: f64,
    /// Singular values of each staircase step's coupling block.
    pub steps: Vec<Vec<f64>>,
}

impl RankReport {
    /// The smallest singular value accepted as non-zero.
    pub fn smallest_accepted(&self) -> Option<f64> {
        self.steps
            .iter()
            .flatten()
            .copied()
            .filter(|s| *s > self.tolerance)
            .min_by(f64::total_cmp)
    }
}

/// The controllable-subspace dimension of (A, B) by the orthogonal staircase: at each
/// step an SVD of the current coupling block splits the remaining states into the
/// part it reaches (rank r) and the rest; the block coupling the rest to the newly
/// reached part is the next step's input.
pub fn controllability(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<RankReport> {
    let n = a.nrows();
    let scale = a.norm().max(b.norm());
    let tol = STAIRCASE_TOL_FACTOR
        * eigen::rank_tolerance(n, n + b.ncols(), scale.max(f64::MIN_POSITIVE));
    let mut a = a.clone();
    let mut block = b.clone();
    let mut start = 0;
    let mut steps = Vec::new();
    while start < n {
        let (u, s) = eigen::svd_left(&block)?;
        let r = eigen::rank(&s, tol);
        steps.push(s);
        if r == 0 {
            break;
        }
        // Rotate the remaining states by U (A ← Qᵀ A Q with Q = diag(I, U)).
        let rest = n - start;
        let rows = u.transpose() * a.view((start, 0), (rest, n));
        a.view_mut((start, 0), (rest, n)).copy_from(&rows);
        let cols = a.view((0, start), (n, rest)) * &u;
        a.view_mut((0, start), (n, rest)).copy_from(&cols);
        start += r;
        if start == n {
            break;
        }
        block = a.view((start, start - r), (n - start, r)).into_owned();
    }
    Ok(RankReport {
        rank: start,
        states: n,
        tolerance: tol,
        steps,
    })
}

/// The observable-subspace dimension of (A, C): the controllability of (Aᵀ, Cᵀ).
pub fn observability(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<RankReport> {
    controllability(&a.transpose(), &c.transpose())
}

/// Halvings of the bracket in [`cubic_roots`]: a bracket of width 2 (1 + max |coef|)
/// shrinks to adjacent floats in at most about 64 + log2 of its width halvings (52
/// mantissa bits plus the exponent range it crosses); 200 covers any finite
/// coefficients, and bisection cannot diverge.
pub const CUBIC_BISECTIONS: usize = 200;

/// The roots of s³ + a s² + b s + c by bisection for a real root (Cauchy's bound
/// brackets it), polished by Newton, and the quadratic left after deflation: an
/// algorithm independent of the eigen-solver.
pub fn cubic_roots(a: f64, b: f64, c: f64) -> [Complex<f64>; 3] {
    let f = |s: f64| ((s + a) * s + b) * s + c;
    let bound = 1.0 + a.abs().max(b.abs()).max(c.abs());
    let (mut lo, mut hi) = (-bound, bound);
    for _ in 0..CUBIC_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if (f(mid) < 0.0) == (f(lo) < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // CUBIC_BISECTIONS halvings of [−bound, bound] end on adjacent floats: r is the real
    // root to round-off (a Newton polish after it changed nothing, so there is none).
    let r = 0.5 * (lo + hi);
    // s³ + a s² + b s + c = (s − r)(s² + p s + q)
    let p = a + r;
    let q = b + p * r;
    let disc = p * p - 4.0 * q;
    let quad = if disc >= 0.0 {
        let t = -0.5 * (p + p.signum() * disc.sqrt());
        let r1 = t;
        let r2 = if t != 0.0 { q / t } else { 0.0 };
        [Complex::new(r1, 0.0), Complex::new(r2, 0.0)]
    } else {
        let im = 0.5 * (-disc).sqrt();
        [Complex::new(-0.5 * p, -im), Complex::new(-0.5 * p, im)]
    };
    [Complex::new(r, 0.0), quad[0], quad[1]]
}

/// The roots of I_k s³ + K_d s² + K_p s + K_i per axis k (roll, pitch, yaw): the
/// attitude poles of the closed loop at hover with derivative on measurement.
pub fn attitude_characteristic_roots(params: &Params) -> [[Complex<f64>; 3]; 3] {
    let mut out = [[Complex::new(0.0, 0.0); 3]; 3];
    for (k, roots) in out.iter_mut().enumerate() {
        let g = params.gains.axis(k);
        let i = params.inertia[k];
        *roots = cubic_roots(g.kd / i, g.kp / i, g.ki / i);
    }
    out
}

/// The largest relative distance |λ_root − λ_pole| / |λ_root| from a root of the
/// per-axis characteristic polynomials to the nearest closed-loop pole in `poles`.
pub fn attitude_pole_mismatch(params: &Params, poles: &[Pole]) -> f64 {
    attitude_characteristic_roots(params)
        .iter()
        .flatten()
        .map(|root| {
            poles
                .iter()
                .map(|p| (p.value() - root).norm() / root.norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// Poles and ranks of one frame, model and loop at one trim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleTable {
    /// Frame name.
    pub frame: String,
    /// Model name.
    pub model: String,
    /// Closed loop (set-point inputs) or open loop (wrench inputs).
    pub closed_loop: bool,
    /// The trim.
    pub trim: TrimPoint,
    /// Sorted poles.
    pub poles: Vec<Pole>,
    /// The largest eigenpair residual.
    pub max_residual: f64,
    /// Controllability from the inputs.
    pub controllability: RankReport,
    /// Observability from the outputs.
    pub observability: RankReport,
    /// Outputs used for observability.
    pub outputs: Vec<String>,
    /// Closed loop with derivative on measurement at hover: the largest relative
    /// distance from a root of I s³ + K_d s² + K_p s + K_i to a pole.
    pub attitude_mismatch: Option<f64>,
}

impl PoleTable {
    /// The table of a linear model.
    pub fn new(lin: &Linearisation, spec: &LinSpec) -> Result<PoleTable> {
        let poles = poles(&lin.a)?;
        let max_residual = poles.iter().map(|p| p.residual).fold(0.0, f64::max);
        let decoupled = spec.closed_loop
            && spec.trim == TrimKind::Hover
            && spec.controller.derivative == DerivativeMode::Measurement;
        Ok(PoleTable {
            frame: lin.frame.name().to_string(),
            model: lin.model.name().to_string(),
            closed_loop: lin.closed_loop,
            trim: lin.trim.clone(),
            max_residual,
            controllability: controllability(&lin.a, &lin.b)?,
            observability: observability(&lin.a, &lin.c)?,
            outputs: lin.outputs.clone(),
            attitude_mismatch: decoupled.then(|| attitude_pole_mismatch(&spec.params, &poles)),
            poles,
        })
    }

    /// Fixed-precision plain text: the poles, the residual check, the ranks.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} / {} / {} loop / trim {}",
            self.frame,
            self.model,
            if self.closed_loop { "closed" } else { "open" },
            self.trim.kind
        );
        s.push_str(&render_poles(&self.poles));
        let _ = writeln!(
            s,
            "eigenpairs: max ‖Av − λv‖/‖A‖_F {} {:.0e}",
            if self.max_residual <= EIGEN_RESIDUAL_TOL {
                "≤"
            } else {
                ">"
            },
            EIGEN_RESIDUAL_TOL
        );
        if let Some(m) = self.attitude_mismatch {
            let _ = writeln!(
                s,
                "attitude poles vs roots of I s³ + Kd s² + Kp s + Ki: max relative distance {} {ATTITUDE_POLE_TOLERANCE:e}",
                if m <= ATTITUDE_POLE_TOLERANCE {
                    "≤"
                } else {
                    ">"
                }
            );
        }
        for (name, r) in [
            ("controllable", &self.controllability),
            ("observable", &self.observability),
        ] {
            let _ = writeln!(
                s,
                "{name}: rank {} of {} (smallest accepted σ {}, {} staircase steps)",
                r.rank,
                r.states,
                r.smallest_accepted()
                    .map_or("-".into(), |v| format!("{v:.4e}")),
                r.steps.len()
            );
        }
        s
    }
}

fn opt(v: Option<f64>, width: usize) -> String {
    match v {
        Some(x) => format!("{x:>width$.6}"),
        None => format!("{:>width$}", "-"),
    }
}

/// The poles as a fixed-precision table.
pub fn render_poles(poles: &[Pole]) -> String {
    let mut s = format!(
        "{:>3} {:>14} {:>14} {:>12} {:>10} {:>12}\n",
        "#", "Re λ (1/s)", "Im λ (rad/s)", "ωn (rad/s)", "ζ", "τ (s)"
    );
    for (k, p) in poles.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:>3} {:>14.6} {:>14.6} {:>12.6} {} {}",
            k + 1,
            snap6(p.real),
            snap6(p.imag),
            p.natural_frequency,
            opt(p.damping.map(snap6), 10),
            opt(p.time_constant, 12)
        );
    }
    s
}

/// The pole table of `frame` and `model` at hover with the paper parameters of the
/// frame and the model's default switches: closed loop (set-point inputs, PID on
/// measurement) or open loop (wrench inputs); outputs [`DEFAULT_OUTPUTS`].
pub fn hover_pole_table(frame: Frame, model: Model, closed_loop: bool) -> Result<PoleTable> {
    let mut spec = LinSpec::new(frame, model);
    spec.closed_loop = closed_loop;
    pole_table(&spec)
}

/// The pole table of any spec.
pub fn pole_table(spec: &LinSpec) -> Result<PoleTable> {
    PoleTable::new(&linearise(spec)?, spec)
}

/// ∂Ω_r/∂(u2, u3, u4) at hover, rad/s per N·m, for `frame` with its paper parameters:
/// what the first-order model sees of Ω_r for roll, pitch and yaw moment commands
/// (the D row of the output `omega_r`, open loop, wrench inputs).
pub fn omega_r_sensitivity(frame: Frame) -> Result<[f64; 3]> {
    let mut spec = LinSpec::new(frame, Model::Paper);
    spec.outputs = vec!["omega_r".into()];
    let lin = linearise(&spec)?;
    Ok([lin.d[(0, 1)], lin.d[(0, 2)], lin.d[(0, 3)]])
}

/// The pole tracking along the plus-to-cross path succeeded when every tracked pole ends
/// within this distance (1/s) of a cross pole: the round-off of the poles is far inside
/// it, a mode mistracked onto a neighbour far outside (the plus frame's drag poles at
/// −0.174 lie 2e−3 1/s from the attitude poles at −0.176).
pub const PATH_END_TOLERANCE: f64 = 1e-9;

/// The attitude poles of the closed loop agree with the roots of the axis's
/// characteristic cubic I s³ + K_d s² + K_p s + K_i, solved independently, when their
/// relative distance is below this: both are computed to round-off, far inside it,
/// while a gain or an inertia wrong in its fourth digit moves a root by about 1e−4
/// relative, far outside.
pub const ATTITUDE_POLE_TOLERANCE: f64 = 1e-9;

/// Steps of the parameter path from the plus to the cross frame in [`compare_frames`].
pub const PATH_STEPS: usize = 200;

/// Plus against cross: each plus pole paired with the cross pole it becomes when the
/// parameters move from the plus frame's to the cross frame's along a straight line
/// (inertia, drag and every other number of [`Params`]), tracking each pole by linear
/// prediction and nearest match over [`PATH_STEPS`] steps. Sorting both lists and
/// pairing by index would pair different modes where they cross (the plus frame's
/// drag poles at −0.174 lie among the attitude poles at −0.176).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameComparison {
    /// The plus frame's table.
    pub plus: PoleTable,
    /// The cross frame's table.
    pub cross: PoleTable,
    /// Pairs (index into plus.poles, index into cross.poles), in plus order.
    pub pairs: Vec<(usize, usize)>,
    /// The largest distance from a tracked pole at the path's end to its cross pole
    /// (round-off when the tracking succeeded), 1/s.
    pub path_error: f64,
}

fn snap6(v: f64) -> f64 {
    // below half a unit of the 6th decimal: print 0, not −0.000000
    if v.abs() < 5e-7 { 0.0 } else { v }
}

/// The index in `candidates` of the nearest unused value to `target`.
fn nearest_unused(
    target: Complex<f64>,
    candidates: &[Complex<f64>],
    used: &mut [bool],
) -> Option<usize> {
    let best = candidates
        .iter()
        .enumerate()
        .filter(|(j, _)| !used[*j])
        .min_by(|(_, a), (_, b)| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .map(|(j, _)| j);
    if let Some(j) = best {
        used[j] = true;
    }
    best
}

impl FrameComparison {
    /// Compares the plus and cross frames of `spec` (its frame and parameters are
    /// replaced by each frame's paper parameters).
    pub fn new(spec: &LinSpec) -> Result<Self> {
        let mut plus_spec = spec.clone();
        plus_spec.frame = Frame::Plus;
        plus_spec.params = Frame::Plus.paper_params();
        let mut cross_spec = spec.clone();
        cross_spec.frame = Frame::Cross;
        cross_spec.params = Frame::Cross.paper_params();
        let plus = pole_table(&plus_spec)?;
        let cross = pole_table(&cross_spec)?;
        if plus.poles.len() != cross.poles.len() {
            return Err(Error::invalid(
                "frames",
                format!("{} and {}", plus.poles.len(), cross.poles.len()),
                "pole tables to compare must have the same size",
            ));
        }
        let (pa, pb) = (plus_spec.params.spec(), cross_spec.params.spec());
        let mut track: Vec<Complex<f64>> = plus.poles.iter().map(|p| p.value()).collect();
        let mut previous = track.clone();
        for k in 1..=PATH_STEPS {
            let t = k as f64 / PATH_STEPS as f64;
            let mut step = plus_spec.clone();
            step.params = Params::new(pa.lerp(&pb, t))?;
            // the last step is the cross frame itself (geometry included)
            let now = if k == PATH_STEPS {
                cross.poles.iter().map(|p| p.value()).collect::<Vec<_>>()
            } else {
                poles(&linearise(&step)?.a)?
                    .iter()
                    .map(|p| p.value())
                    .collect()
            };
            let mut used = vec![false; now.len()];
            let mut next = track.clone();
            for (i, z) in track.iter().enumerate() {
                let predicted = z * 2.0 - previous[i];
                if let Some(j) = nearest_unused(predicted, &now, &mut used) {
                    next[i] = now[j];
                }
            }
            previous = track;
            track = next;
        }
        let targets: Vec<Complex<f64>> = cross.poles.iter().map(|p| p.value()).collect();
        let mut used = vec![false; targets.len()];
        let mut pairs = Vec::new();
        let mut path_error: f64 = 0.0;
        for (i, z) in track.iter().enumerate() {
            if let Some(j) = nearest_unused(*z, &targets, &mut used) {
                path_error = path_error.max((targets[j] - z).norm());
                pairs.push((i, j));
            }
        }
        Ok(FrameComparison {
            plus,
            cross,
            pairs,
            path_error,
        })
    }

    /// Fixed-precision plain text: plus λ, cross λ and cross − plus.
    pub fn render(&self) -> String {
        let mut s = format!(
            "{:>3} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n",
            "#", "plus Re", "plus Im", "cross Re", "cross Im", "Δ Re", "Δ Im"
        );
        for (k, (i, j)) in self.pairs.iter().enumerate() {
            let p = self.plus.poles[*i];
            let c = self.cross.poles[*j];
            let _ = writeln!(
                s,
                "{:>3} {:>12.6} {:>12.6} {:>12.6} {:>12.6} {:>12.6} {:>12.6}",
                k + 1,
                snap6(p.real),
                snap6(p.imag),
                snap6(c.real),
                snap6(c.imag),
                snap6(c.real - p.real),
                snap6(c.imag - p.imag)
            );
        }
        let _ = writeln!(
            s,
            "pairs by tracking along the parameter path ({PATH_STEPS} steps): end error {} {PATH_END_TOLERANCE:e} 1/s",
            if self.path_error <= PATH_END_TOLERANCE {
                "≤"
            } else {
                ">"
            }
        );
        s
    }
}

fn complex6(re: f64, im: f64) -> String {
    let (re, im) = (snap6(re), snap6(im));
    if im == 0.0 {
        format!("{re:.6}")
    } else {
        format!(
            "{re:.6} {} {:.6}i",
            if im < 0.0 { "−" } else { "+" },
            im.abs()
        )
    }
}

impl FrameComparison {
    /// The comparison as a markdown table: λ, ω_n, ζ and τ per frame, and Δλ.
    pub fn render_markdown(&self) -> String {
        let mut s = String::from(
            "| # | plus λ (1/s) | plus ω_n (rad/s) | plus ζ | plus τ (s) | cross λ (1/s) | cross ω_n (rad/s) | cross ζ | cross τ (s) | Δλ = cross − plus |\n|---|---|---|---|---|---|---|---|---|---|\n",
        );
        let cell = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{:.6}", snap6(x)));
        for (k, (i, j)) in self.pairs.iter().enumerate() {
            let p = self.plus.poles[*i];
            let c = self.cross.poles[*j];
            let _ = writeln!(
                s,
                "| {} | {} | {:.6} | {} | {} | {} | {:.6} | {} | {} | {} |",
                k + 1,
                complex6(p.real, p.imag),
                p.natural_frequency,
                cell(p.damping),
                cell(p.time_constant),
                complex6(c.real, c.imag),
                c.natural_frequency,
                cell(c.damping),
                cell(c.time_constant),
                complex6(c.real - p.real, c.imag - p.imag)
            );
        }
        s
    }
}

/// Plus against cross at hover for `model` (paper parameters of each frame).
pub fn compare_frames(model: Model, closed_loop: bool) -> Result<FrameComparison> {
    let mut spec = LinSpec::new(Frame::Plus, model);
    spec.closed_loop = closed_loop;
    FrameComparison::new(&spec)
}

/// Entries below this fraction of a matrix's largest entry print as `0` in
/// [`render_matrix`]: round-off of exact zeros (B B⁺ = I holds to ~1e−16).
pub const RENDER_ZERO: f64 = 1e-12;

/// A matrix with row and column names, 4 significant digits; entries below
/// [`RENDER_ZERO`] of the largest print as `0` (the CSV and JSON keep every bit).
pub fn render_matrix(m: &DMatrix<f64>, rows: &[String], cols: &[String]) -> String {
    let floor = RENDER_ZERO * m.amax();
    let label = rows.iter().map(|r| r.len()).max().unwrap_or(0).max(1);
    let width = cols
        .iter()
        .map(|c| c.chars().count())
        .max()
        .unwrap_or(0)
        .max(11);
    let mut s = format!("{:label$}", "");
    for c in cols {
        let _ = write!(s, " {c:>width$}");
    }
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        let _ = write!(s, "{r:label$}");
        for j in 0..m.ncols() {
            let v = m[(i, j)];
            if v.abs() <= floor {
                let _ = write!(s, " {:>width$}", "0");
            } else {
                let _ = write!(s, " {v:>width$.4e}");
            }
        }
        s.push('\n');
    }
    s
}

/// A matrix as CSV: a header row of column names, then one row per named row.
pub fn matrix_csv(m: &DMatrix<f64>, rows: &[String], cols: &[String]) -> String {
    let mut s = String::from("row");
    for c in cols {
        let _ = write!(s, ",{c}");
    }
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        s.push_str(r);
        for j in 0..m.ncols() {
            let _ = write!(s, ",{:e}", m[(i, j)]);
        }
        s.push('\n');
    }
    s
}

/// The JSON document of `quadspec linearise --json`.
#[derive(Debug, Clone, Serialize)]
pub struct LinearisationReport {
    /// Frame name.
    pub frame: String,
    /// Model name.
    pub model: String,
    /// Closed loop.
    pub closed_loop: bool,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// A, row-major.
    pub a: Vec<Vec<f64>>,
    /// B, row-major.
    pub b: Vec<Vec<f64>>,
    /// C, row-major.
    pub c: Vec<Vec<f64>>,
    /// D, row-major.
    pub d: Vec<Vec<f64>>,
    /// Poles, ranks and the trim.
    pub table: PoleTable,
}

fn rows_of(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

impl LinearisationReport {
    /// The report of a linear model and its table.
    pub fn new(lin: &Linearisation, table: PoleTable) -> Self {
        LinearisationReport {
            frame: lin.frame.name().to_string(),
            model: lin.model.name().to_string(),
            closed_loop: lin.closed_loop,
            states: lin.states.clone(),
            inputs: lin.inputs.clone(),
            outputs: lin.outputs.clone(),
            a: rows_of(&lin.a),
            b: rows_of(&lin.b),
            c: rows_of(&lin.c),
            d: rows_of(&lin.d),
            table,
        }
    }

    /// Pretty JSON (non-finite numbers cannot occur: every entry is checked by the
    /// eigen-solver's input check).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{euler_from_quaternion, quaternion_rate};

    #[test]
    fn euler_kinematics_match_the_quaternion_flow() {
        // d/dt euler(q(t)) along q̇ = ½ q ⊗ (0, ω) equals T(η) ω; central difference of
        // step h: error O(h²) ≈ 1e−12, round-off ε/h ≈ 1e−10.
        let eta = Vector3::new(0.4, -0.3, 1.2);
        let om = Vector3::new(0.7, -1.1, 0.5);
        let q = quaternion_from_euler(&eta);
        let qd = quaternion_rate(&q, &om);
        let h = 1e-6;
        let fd = (euler_from_quaternion(&(q + qd * h)) - euler_from_quaternion(&(q - qd * h)))
            / (2.0 * h);
        let err = (fd - euler_rate_matrix(&eta) * om).amax();
        assert!(err < 1e-8, "{err}");
    }

    #[test]
    fn closed_loop_state_names_follow_the_derivative_mode() {
        let mut spec = LinSpec::new(Frame::Plus, Model::Paper);
        for (mode, len) in [
            (DerivativeMode::Measurement, N + 3),
            (DerivativeMode::Error, N + 6),
        ] {
            spec.controller.derivative = mode;
            let lm = LinearModel::<4>::new(&spec).unwrap();
            assert_eq!(lm.closed_len(), len);
            let names = lm.state_names(true);
            assert_eq!(names.len(), len, "{mode:?}");
            assert_eq!(names[N], "integral.roll");
            assert_eq!(
                names.last().map(String::as_str),
                Some(if len == N + 6 {
                    "filter.yaw"
                } else {
                    "integral.yaw"
                })
            );
            assert_eq!(lm.state_names(false).len(), N);
        }
    }

    #[test]
    fn trim_kinds_print_and_parse_back() {
        let forward = TrimKind::Forward {
            speed: 5.0,
            heading: 30f64.to_radians(),
        };
        assert_eq!(forward.to_string(), "forward:5:30");
        assert_eq!(TrimKind::Hover.to_string(), "hover");
        for k in [TrimKind::Hover, forward] {
            let back: TrimKind = k.to_string().parse().unwrap();
            assert_eq!(back.to_string(), k.to_string());
        }
    }

    #[test]
    fn input_kind_names_round_trip() {
        let names: Vec<&str> = InputKind::ALL.iter().map(|k| k.name()).collect();
        assert_eq!(names, ["wrench", "rotor-squared"]);
        for k in InputKind::ALL {
            assert_eq!(k.name().parse::<InputKind>().unwrap(), k);
        }
    }

    #[test]
    fn forward_trim_flies_straight_at_the_speed_and_heading() {
        let mut spec = LinSpec::new(Frame::Cross, Model::Reference);
        let (speed, heading) = (5.0, 30f64.to_radians());
        spec.trim = TrimKind::Forward { speed, heading };
        let lm = LinearModel::<4>::new(&spec).unwrap();
        let lin = lm.linearise(&spec).unwrap();
        let v = lin.trim.velocity;
        assert!((v[0] - speed * heading.cos()).abs() < 1e-12, "{v:?}");
        assert!((v[1] - speed * heading.sin()).abs() < 1e-12, "{v:?}");
        assert_eq!(v[2], 0.0);
        assert!((lin.trim.euler[2] - heading).abs() < 1e-15, "ψ = χ");
        // The scenarios' fixed-point guess is already close and Newton converges
        // quadratically: at most a few steps to 1e-13 g (a tolerance below round-off
        // would spend all 50).
        assert!(
            lin.trim.iterations <= 8,
            "{} Newton steps",
            lin.trim.iterations
        );
        assert!(lin.trim.residual < 1e-9 * spec.params.gravity);
        // Far beyond any straight flight (limits off, so that the limit check does not
        // answer first): Newton stalls at a finite residual (1e-6 m/s² here, against
        // 1e-9 g), and that is a typed error, not a trim.
        spec.model.limits = false;
        spec.trim = TrimKind::Forward {
            speed: 1e5,
            heading,
        };
        let err = LinearModel::<4>::new(&spec).expect_err("no trim at 1e5 m/s");
        assert!(err.to_string().contains("no straight-flight trim"), "{err}");
        // It gave up at the cap of 50 Newton steps.
        assert!(err.to_string().contains("after 50 Newton steps"), "{err}");
    }

    #[test]
    fn trim_newton_from_a_cold_start_stops_at_the_first_converged_iterate() {
        // From (φ, θ, u1) = (0, 0, mg), which is no trim in flight (drag needs a tilt),
        // Newton must iterate, stop at the first iterate within TRIM_NEWTON_TOLERANCE g,
        // and land on the trim found from the scenarios' fixed-point guess. Both ends have
        // ‖v̇‖ ≤ 1e−13 g; ∂v̇/∂(φ, θ) is of size g and ∂v̇/∂u1 = 1/m, so they agree to
        // ~1e−13 rad and ~1e−13 mg, and 1e−9 leaves room for the round-off of the
        // finite-difference Jacobians that steered each run. (Much faster, the cold start
        // leaves the basin: at 14 m/s it lands on an inverted solution, u1 < 0, which is
        // why the trim starts from the fixed-point guess.)
        for frame in [Frame::Plus, Frame::Cross] {
            for (speed, heading) in [(2.0_f64, 0.0_f64), (5.0, 0.5), (10.0, -1.7), (8.0, 3.0)] {
                let spec = LinSpec::new(frame, Model::Reference);
                let params = spec.params;
                let geometry = frame.geometry::<4>(params.arm_length).unwrap();
                let mixer = Mixer::new(&geometry, &params).unwrap();
                let plant = Plant::new(params, &geometry, spec.model);
                let (g, weight) = (params.gravity, params.weight());
                let velocity = Vector3::new(heading.cos(), heading.sin(), 0.0) * speed;
                let accel = straight_flight_acceleration(&plant, &mixer, velocity, heading);
                let cold = trim_newton(&accel, Vector3::new(0.0, 0.0, weight), g, weight);
                let case = format!("{frame:?} {speed} m/s at {heading} rad: {cold:?}");
                let (last, before) = cold.residuals.split_last().expect("a start residual");
                assert!(!before.is_empty(), "{case}");
                assert!(*last <= TRIM_NEWTON_TOLERANCE * g, "{case}");
                assert!(
                    before.iter().all(|r| *r > TRIM_NEWTON_TOLERANCE * g),
                    "{case}"
                );
                assert!((accel(&cold.z).norm() - *last).abs() == 0.0, "{case}");
                let (eta, v, u1, _) = forward_trim(&plant, &mixer, speed, heading).unwrap();
                assert_eq!(v, velocity);
                assert!((cold.z.x - eta.x).abs() < 1e-9, "{case}");
                assert!((cold.z.y - eta.y).abs() < 1e-9, "{case}");
                assert!((cold.z.z - u1).abs() < 1e-9 * weight, "{case}");
            }
        }
    }

    #[test]
    fn trim_newton_and_acceptance_at_their_thresholds() {
        // A start exactly at the stop tolerance is converged: no Newton step. The map
        // z ↦ z is its own exact residual, and √(x²) = |x| in IEEE arithmetic, so
        // ‖v̇‖ is the tolerance to the bit.
        let g = 9.80665;
        let at = Vector3::new(TRIM_NEWTON_TOLERANCE * g, 0.0, 0.0);
        let identity = |z: &Vector3<f64>| *z;
        let n = trim_newton(&identity, at, g, 1.0);
        assert_eq!(
            (n.iterations(), n.residual()),
            (0, TRIM_NEWTON_TOLERANCE * g)
        );
        // Twice the tolerance: one exact Newton step on a linear map reaches the root.
        let n = trim_newton(&identity, at * 2.0, g, 1.0);
        assert_eq!(n.iterations(), 1);
        assert!(n.residual() <= TRIM_NEWTON_TOLERANCE * g, "{n:?}");
        // Acceptance: up to and including TRIM_ACCEPT_TOLERANCE g, finite, u1 > 0.
        let with = |r: f64, u1: f64| TrimNewton {
            z: Vector3::new(0.0, 0.0, u1),
            residuals: vec![1.0, r],
        };
        let limit = TRIM_ACCEPT_TOLERANCE * g;
        assert!(with(limit, 1.0).accepted(g));
        assert!(with(0.5 * limit, 1.0).accepted(g));
        assert!(!with(limit * (1.0 + f64::EPSILON), 1.0).accepted(g));
        assert!(!with(f64::NAN, 1.0).accepted(g));
        assert!(!with(f64::INFINITY, 1.0).accepted(g));
        assert!(!with(0.0, 0.0).accepted(g));
        assert!(!with(0.0, -1.0).accepted(g));
    }

    #[test]
    fn every_preset_linearises_with_its_own_rotor_count() {
        // One input per rotor in Ω² form: the dispatch over the rotor count picks the
        // frame's own model (a six-rotor frame is not an eight-rotor one).
        for frame in Frame::ALL {
            let mut spec = LinSpec::new(frame, Model::Reference);
            spec.inputs = InputKind::RotorSquared;
            let lin = linearise(&spec).unwrap_or_else(|e| panic!("{frame:?}: {e}"));
            assert_eq!(lin.b.ncols(), frame.rotor_count(), "{frame:?}");
            assert_eq!(lin.frame, frame);
        }
    }

    #[test]
    fn rotation_partials_are_the_derivatives_of_the_rotation() {
        // Central differences of R(φ, θ, ψ) at a general attitude (no angle at 0 or
        // ±π/2, so that no entry's derivative vanishes by symmetry): step 1e−5,
        // truncation h²/6 ‖R‴‖ ≈ 2e−11, round-off ε/h ≈ 2e−11.
        let eta = Vector3::new(0.4, -0.7, 2.1);
        let h = 1e-5;
        let dr = rotation_partials(&eta);
        for (k, d) in dr.iter().enumerate() {
            let mut up = eta;
            let mut down = eta;
            up[k] += h;
            down[k] -= h;
            let fd = (rotation_from_euler(&up) - rotation_from_euler(&down)) / (2.0 * h);
            let err = (d - fd).amax();
            assert!(err < 1e-9, "angle {k}: {err:e}");
        }
    }

    #[test]
    fn an_output_named_after_a_state_reads_that_state() {
        let spec = LinSpec::new(Frame::Cross, Model::Reference);
        let states = LinearModel::<4>::new(&spec).unwrap().state_names(false);
        for (k, name) in states.iter().enumerate() {
            let mut spec = spec.clone();
            spec.outputs = vec![name.clone()];
            let lin = linearise(&spec).unwrap();
            let mut want = DMatrix::zeros(1, states.len());
            want[(0, k)] = 1.0;
            assert_eq!(lin.c, want, "{name}");
            assert_eq!(lin.d, DMatrix::zeros(1, lin.b.ncols()), "{name}");
        }
    }

    #[test]
    fn attitude_pole_mismatch_is_the_relative_distance_to_the_nearest_pole() {
        let params = Params::paper_plus();
        let roots: Vec<Complex<f64>> = attitude_characteristic_roots(&params)
            .into_iter()
            .flatten()
            .collect();
        let poles =
            |scale: f64| -> Vec<Pole> { roots.iter().map(|r| Pole::new(r * scale, 0.0)).collect() };
        assert_eq!(attitude_pole_mismatch(&params, &poles(1.0)), 0.0);
        // Every pole moved by the same relative δ: each root's nearest pole is its own
        // (the roots are further apart than δ |λ|), at |δ λ| / |λ| = δ up to round-off.
        let delta = 1e-6;
        let m = attitude_pole_mismatch(&params, &poles(1.0 + delta));
        assert!((m - delta).abs() < 1e-12, "{m:e}");
        // No poles at all: no root has a nearest pole.
        assert_eq!(attitude_pole_mismatch(&params, &[]), f64::INFINITY);
    }

    #[test]
    fn controllability_threshold_and_the_empty_system() {
        // The threshold is STAIRCASE_TOL_FACTOR rank tolerances of the n × (n + m) block
        // [B, A] at the larger Frobenius norm.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 3.0]);
        let r = controllability(&a, &b).unwrap();
        assert_eq!(r.rank, 2);
        assert_eq!(
            r.tolerance,
            STAIRCASE_TOL_FACTOR * eigen::rank_tolerance(2, 3, 3.0)
        );
        // No states: rank 0 and no staircase step at all.
        let r = controllability(&DMatrix::zeros(0, 0), &DMatrix::zeros(0, 2)).unwrap();
        assert_eq!((r.rank, r.states, r.steps.len()), (0, 0, 0));
    }

    #[test]
    fn render_matrix_prints_round_off_as_zero() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 1e-12, -2.5, 3e-12]);
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        // The floor is RENDER_ZERO × 2.5: 1e−12 prints as 0, 3e−12 does not.
        assert_eq!(
            render_matrix(&m, &names(&["a", "bb"]), &names(&["x", "y"])),
            "             x           y\n\
             a     1.0000e0           0\n\
             bb   -2.5000e0  3.0000e-12\n"
        );
    }

    #[test]
    fn attitude_poles_are_the_roots_of_the_axis_cubics() {
        let mut spec = LinSpec::new(Frame::Plus, Model::Paper);
        spec.closed_loop = true;
        let table = pole_table(&spec).unwrap();
        let m = table.attitude_mismatch.expect("decoupled at hover");
        assert!(m < 1e-8, "relative distance {m:e}");
    }

    #[test]
    fn snap6_prints_round_off_as_zero() {
        assert_eq!(snap6(4e-7), 0.0);
        assert_eq!(snap6(-4e-7), 0.0);
        assert_eq!(snap6(6e-7), 6e-7);
        // Half a unit of the 6th decimal itself prints (the cut is strict).
        assert_eq!(snap6(5e-7), 5e-7);
        assert_eq!(snap6(-1.5), -1.5);
    }

    #[test]
    fn frame_comparison_markdown_has_a_row_per_pole() {
        let mut spec = LinSpec::new(Frame::Plus, Model::Paper);
        spec.closed_loop = true;
        let cmp = FrameComparison::new(&spec).unwrap();
        let md = cmp.render_markdown();
        assert!(md.starts_with("| # | plus λ (1/s) |"), "{md}");
        assert_eq!(md.lines().count(), 2 + cmp.pairs.len());
        assert!(
            md.lines().nth(2).is_some_and(|l| l.starts_with("| 1 | ")),
            "{md}"
        );
    }

    #[test]
    fn report_json_carries_the_matrices_and_the_table() {
        let spec = LinSpec::new(Frame::Cross, Model::Paper);
        let lin = linearise(&spec).unwrap();
        let table = PoleTable::new(&lin, &spec).unwrap();
        let json = LinearisationReport::new(&lin, table).to_json();
        let v: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        assert_eq!(v["frame"], "cross");
        assert_eq!(v["model"], "paper");
        assert_eq!(v["a"].as_array().map(Vec::len), Some(N));
        assert_eq!(v["states"].as_array().map(Vec::len), Some(N));
        assert!(v["table"]["poles"].is_array());
    }

    #[test]
    fn smallest_accepted_singular_value() {
        let r = RankReport {
            rank: 3,
            states: 4,
            tolerance: 1e-9,
            steps: vec![vec![4.0, 0.25], vec![1e-12, 0.5]],
        };
        assert_eq!(r.smallest_accepted(), Some(0.25));
        // A value equal to the threshold is not counted by the rank, so not accepted.
        let edge = RankReport {
            steps: vec![vec![2.0, 1e-9]],
            ..r.clone()
        };
        assert_eq!(eigen::rank(&edge.steps[0], edge.tolerance), 1);
        assert_eq!(edge.smallest_accepted(), Some(2.0));
        let none = RankReport {
            steps: vec![vec![1e-12]],
            ..r
        };
        assert_eq!(none.smallest_accepted(), None);
    }

    #[test]
    fn nearest_unused_pairs_by_distance_once() {
        let c = |re: f64, im: f64| Complex::new(re, im);
        let candidates = [c(-1.0, 0.0), c(1.1, 0.0), c(1.0, 2.0)];
        let mut used = [false; 3];
        assert_eq!(nearest_unused(c(1.0, 0.0), &candidates, &mut used), Some(1));
        // 1.1 is taken: nearest to 1 + 0.1i is now 1 + 2i (distance 1.9, against 2.002
        // for −1), then the last one left, then none.
        assert_eq!(nearest_unused(c(1.0, 0.1), &candidates, &mut used), Some(2));
        assert_eq!(nearest_unused(c(1.0, 0.0), &candidates, &mut used), Some(0));
        assert_eq!(nearest_unused(c(1.0, 0.0), &candidates, &mut used), None);
    }

    #[test]
    fn matrix_csv_has_a_header_and_named_rows() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, -0.5, 0.0, 2e-7]);
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            matrix_csv(&m, &names(&["a", "b"]), &names(&["x", "y"])),
            "row,x,y\na,1e0,-5e-1\nb,0e0,2e-7\n"
        );
    }

    #[test]
    fn cubic_roots_solve_the_cubic() {
        for (a, b, c) in [
            (6.0_f64, 11.0_f64, 6.0_f64),
            (1.0, 1.0, 1.0),
            (71.7, 18.8, 1.1),
            (0.0, 0.0, -8.0),
        ] {
            let scale = 1.0 + a.abs() + b.abs() + c.abs();
            let roots = cubic_roots(a, b, c);
            for r in roots {
                let v = ((r + a) * r + b) * r + c;
                assert!(v.norm() < 1e-9 * scale, "{a} {b} {c}: {r}");
            }
            // Vieta: the three are the cubic's roots with their multiplicity, not one
            // root three times (a complex pair must be conjugate).
            let [r1, r2, r3] = roots;
            let coef = [
                -(r1 + r2 + r3),
                r1 * r2 + r1 * r3 + r2 * r3,
                -(r1 * r2 * r3),
            ];
            for (got, want) in coef.iter().zip([a, b, c]) {
                assert!((got - want).norm() < 1e-9 * scale, "{a} {b} {c}: {roots:?}");
            }
        }
    }

    #[test]
    fn bad_trim_strings_are_typed_errors() {
        for bad in [
            "forward",
            "forward:x",
            "forward:-1",
            "forward:1:2:3",
            "fly",
            "forward:nan",
        ] {
            let e = bad.parse::<TrimKind>().unwrap_err();
            assert!(e.is_bad_input(), "{bad}: {e}");
        }
        assert_eq!(
            "forward:5".parse::<TrimKind>().unwrap(),
            TrimKind::Forward {
                speed: 5.0,
                heading: 0.0
            }
        );
    }
}

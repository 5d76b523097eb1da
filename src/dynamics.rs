//! The two dynamics models, one vocabulary.
//!
//! # State (both models)
//! [`State`] holds, in this order: position r and velocity v in the world frame W
//! (right-handed, z up; m, m/s); the attitude twice, as Z-Y-X Euler angles
//! (φ, θ, ψ) and as a unit quaternion (w, x, y, z), body→world; body rates
//! ω = (p, q, r) in B (rad/s); rotor speeds Ω_i (rad/s; states only when τ_m > 0);
//! the energy E = ∫ Σ K_h |Ω_i|³ dt (J); and the controller's states (integrals of
//! the angle errors, rad·s, and the derivative-filter states, rad).
//!
//! Each model integrates one attitude representation and derives the other after
//! every step ([`Plant::sync_attitude`]): the paper model integrates the Euler angles,
//! the reference model the quaternion (no gimbal lock).
//!
//! Rotation: R = R_z(ψ) R_y(θ) R_x(φ), body→world. Positive roll lowers the right side,
//! positive pitch lowers the nose, positive yaw turns the nose left. Euler rates:
//! η̇ = T(φ, θ) ω with T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]].
//!
//! # Rotational dynamics (both models)
//! J ω̇ = M − ω × (J ω) − g_G ω × (J_r Ω_r e_z) − g_R J_r Ω̇_r e_z − c9 J_r Ω_r e_z,
//! with J = diag(I_x, I_y, I_z), M = (u2, u3, u4) from the actual rotor speeds,
//! Ω_r = Σ s_i Ω_i (Eq 10), and three switches: g_G the gyroscopic term
//! (ω × (J_r Ω_r e_z) = J_r Ω_r (q, −p, 0), Eqs 39–40 with their typos corrected),
//! g_R the rotor reaction torque (needs τ_m > 0, else Ω̇_r = 0), and c9 the yaw row of
//! Eq 9 as printed (M_G = (0, 0, J_r Ω_r), dimensionally a momentum: an audit option).
//! Written out per axis (the paper model of `docs/model.md`):
//! ṗ = [q r (I_y − I_z) − J_r q Ω_r + u2]/I_x, q̇ = [p r (I_z − I_x) + J_r p Ω_r + u3]/I_y,
//! ṙ = [p q (I_x − I_y) + u4 − c9 J_r Ω_r]/I_z.
//!
//! # Paper model
//! Euler angles integrated with φ̇ = p, θ̇ = q, ψ̇ = r (the small-angle step after
//! Eq 14; [`ModelOptions::exact_euler_rates`] uses T(φ, θ) instead), and Eqs 44–46
//! with signs corrected: m v̇ = u1 R e_z − m g e_z + F_d, with the drag law applied per
//! world axis (Eq 42: linear, F_d = −K_d ⊙ v).
//!
//! # Reference model
//! q̇ = ½ q ⊗ (0, ω); m v̇ = −m g e_z + R (u1 e_z + F_B), with the drag law applied in
//! the body frame to v_B = Rᵀ v (default quadratic: F_B = −‖v_B‖ K_d ⊙ v_B).
//!
//! # Rotors
//! Thrust, hub torque and power use the signed square Ω|Ω| and |Ω|³, so that the
//! idealised reversible rotor of "limits off" (see [`crate::mixer`]) is well defined;
//! with limits on Ω ≥ 0 and these are K_f Ω², K_h Ω², K_h Ω³ (Eqs 16, 17, 47).

use crate::frame::Geometry;
use crate::params::Params;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector4};

/// Which model's shortcuts to take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// The paper's model with its typos corrected (Euler angles, η̇ = ω, world drag).
    Paper,
    /// Rigid-body physics without the shortcuts (quaternion, body drag).
    Reference,
}

impl Model {
    /// Both models.
    pub const ALL: [Model; 2] = [Model::Paper, Model::Reference];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Model::Paper => "paper",
            Model::Reference => "reference",
        }
    }
}

/// The aerodynamic drag law on the airframe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DragLaw {
    /// No drag.
    None,
    /// F = −K_d ⊙ v (Eq 42; K_d in kg/s).
    Linear,
    /// F = −‖v‖ K_d ⊙ v (speed times velocity; K_d in kg/m).
    Quadratic,
    /// F_i = −K_d,i |v_i| v_i (Eq 36 read per component; K_d in kg/m).
    QuadraticPerAxis,
}

impl DragLaw {
    /// Every law.
    pub const ALL: [DragLaw; 4] = [
        DragLaw::None,
        DragLaw::Linear,
        DragLaw::Quadratic,
        DragLaw::QuadraticPerAxis,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            DragLaw::None => "none",
            DragLaw::Linear => "linear",
            DragLaw::Quadratic => "quadratic",
            DragLaw::QuadraticPerAxis => "quadratic-per-axis",
        }
    }

    /// The drag force for velocity `v` (in whichever frame the model applies it).
    pub fn force(self, kd: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            DragLaw::None => Vector3::zeros(),
            DragLaw::Linear => -kd.component_mul(v),
            DragLaw::Quadratic => -kd.component_mul(v) * v.norm(),
            DragLaw::QuadraticPerAxis => -kd.component_mul(&v.component_mul(&v.abs())),
        }
    }
}

crate::error::name_enum!(Model, "model");
crate::error::name_enum!(DragLaw, "drag law");

/// Every modelling choice, as a named switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ModelOptions {
    /// Paper or reference model.
    pub model: Model,
    /// Drag law (paper: per world axis; reference: per body axis).
    pub drag: DragLaw,
    /// The yaw row of Eq 9 as printed, −J_r Ω_r in ṙ.
    pub c9: bool,
    /// The gyroscopic moment −ω × (J_r Ω_r e_z).
    pub gyroscopic: bool,
    /// The rotor reaction torque −J_r Ω̇_r e_z (acts only when τ_m > 0).
    pub reaction: bool,
    /// Motor limits on (clip Ω² to [Ω_min², Ω_max²]) or off (see [`crate::mixer`]).
    pub limits: bool,
    /// Paper model only: integrate η̇ = T(φ, θ) ω instead of η̇ = ω.
    pub exact_euler_rates: bool,
}

impl ModelOptions {
    /// The paper's choices: Euler angles with η̇ = ω, linear world drag (Eq 42),
    /// gyroscopic term (Eqs 39–40), no Eq 9 yaw term (Eq 41 has none), limits on.
    pub const PAPER: ModelOptions = ModelOptions {
        model: Model::Paper,
        drag: DragLaw::Linear,
        c9: false,
        gyroscopic: true,
        reaction: false,
        limits: true,
        exact_euler_rates: false,
    };

    /// The reference choices: quaternion, quadratic body drag, gyroscopic and reaction
    /// terms, limits on.
    pub const REFERENCE: ModelOptions = ModelOptions {
        model: Model::Reference,
        drag: DragLaw::Quadratic,
        c9: false,
        gyroscopic: true,
        reaction: true,
        limits: true,
        exact_euler_rates: false,
    };

    /// The defaults of `model`.
    pub fn defaults(model: Model) -> ModelOptions {
        match model {
            Model::Paper => ModelOptions::PAPER,
            Model::Reference => ModelOptions::REFERENCE,
        }
    }
}

/// The full state of a vehicle under control; see the module docs for units and order.
/// The same type holds a state derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const R: usize> {
    /// r in W, m.
    pub position: Vector3<f64>,
    /// v in W, m/s.
    pub velocity: Vector3<f64>,
    /// (φ, θ, ψ), rad.
    pub euler: Vector3<f64>,
    /// (w, x, y, z), body→world.
    pub quaternion: Vector4<f64>,
    /// (p, q, r) in B, rad/s.
    pub body_rates: Vector3<f64>,
    /// Ω_i, rad/s.
    pub rotor_speeds: SVector<f64, R>,
    /// E, J.
    pub energy: f64,
    /// ∫ e dt per axis (roll, pitch, yaw), rad·s.
    pub integral: Vector3<f64>,
    /// Derivative-filter states x_f per axis, rad.
    pub filter: Vector3<f64>,
}

impl<const R: usize> State<R> {
    /// All zeros (also the zero derivative).
    pub fn zeros() -> Self {
        State {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            euler: Vector3::zeros(),
            quaternion: Vector4::zeros(),
            body_rates: Vector3::zeros(),
            rotor_speeds: SVector::zeros(),
            energy: 0.0,
            integral: Vector3::zeros(),
            filter: Vector3::zeros(),
        }
    }

    /// At rest at the origin with attitude `euler` and rotor speeds `speeds`.
    pub fn at_rest(euler: Vector3<f64>, speeds: SVector<f64, R>) -> Self {
        State {
            euler,
            quaternion: quaternion_from_euler(&euler),
            rotor_speeds: speeds,
            ..State::zeros()
        }
    }

    /// The field names, in the order of [`State::fields`].
    pub const FIELD_NAMES: [&'static str; 9] = [
        "position",
        "velocity",
        "euler",
        "quaternion",
        "body_rates",
        "rotor_speeds",
        "energy",
        "integral",
        "filter",
    ];

    /// Every field as a slice, in the order of [`State::FIELD_NAMES`].
    pub fn fields(&self) -> [&[f64]; 9] {
        [
            self.position.as_slice(),
            self.velocity.as_slice(),
            self.euler.as_slice(),
            self.quaternion.as_slice(),
            self.body_rates.as_slice(),
            self.rotor_speeds.as_slice(),
            std::slice::from_ref(&self.energy),
            self.integral.as_slice(),
            self.filter.as_slice(),
        ]
    }

    /// Visits every component with its field name and index.
    pub fn for_each_component(&self, mut f: impl FnMut(&str, usize, f64)) {
        for (name, field) in Self::FIELD_NAMES.iter().zip(self.fields()) {
            for (i, v) in field.iter().enumerate() {
                f(name, i, *v);
            }
        }
    }

    /// The name and value of the first non-finite component, if any.
    pub fn first_non_finite(&self) -> Option<(String, f64)> {
        let mut found = None;
        self.for_each_component(|field, i, v| {
            if found.is_none() && !v.is_finite() {
                found = Some((component_name(field, i), v));
            }
        });
        found
    }
}

/// A readable name of component `i` of `field`: `body_rates.p`, `euler.roll`,
/// `quaternion.w`, `rotor_speeds.1` (1-based), `position.z`.
pub fn component_name(field: &str, i: usize) -> String {
    let label = match field {
        "body_rates" => ["p", "q", "r"].get(i).map(|s| s.to_string()),
        "euler" | "integral" | "filter" => ["roll", "pitch", "yaw"].get(i).map(|s| s.to_string()),
        "quaternion" => ["w", "x", "y", "z"].get(i).map(|s| s.to_string()),
        "rotor_speeds" => Some((i + 1).to_string()),
        "energy" => None,
        _ => ["x", "y", "z"].get(i).map(|s| s.to_string()),
    };
    match label {
        Some(l) => format!("{field}.{l}"),
        None => field.to_string(),
    }
}

/// R = R_z(ψ) R_y(θ) R_x(φ), body→world, from Euler angles (φ, θ, ψ).
pub fn rotation_from_euler(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let (sp, cp) = euler.z.sin_cos();
    Matrix3::new(
        ct * cp,
        sf * st * cp - cf * sp,
        cf * st * cp + sf * sp,
        ct * sp,
        sf * st * sp + cf * cp,
        cf * st * sp - sf * cp,
        -st,
        sf * ct,
        cf * ct,
    )
}

/// Body→world rotation of a unit quaternion (w, x, y, z).
pub fn rotation_from_quaternion(q: &Vector4<f64>) -> Matrix3<f64> {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// The unit quaternion (w, x, y, z) of R_z(ψ) R_y(θ) R_x(φ).
pub fn quaternion_from_euler(euler: &Vector3<f64>) -> Vector4<f64> {
    let (sf, cf) = (euler.x / 2.0).sin_cos();
    let (st, ct) = (euler.y / 2.0).sin_cos();
    let (sp, cp) = (euler.z / 2.0).sin_cos();
    Vector4::new(
        cf * ct * cp + sf * st * sp,
        sf * ct * cp - cf * st * sp,
        cf * st * cp + sf * ct * sp,
        cf * ct * sp - sf * st * cp,
    )
}

/// Z-Y-X Euler angles (φ, θ, ψ) of a unit quaternion; θ in [−π/2, π/2], φ and ψ in
/// (−π, π].
pub fn euler_from_quaternion(q: &Vector4<f64>) -> Vector3<f64> {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    Vector3::new(roll, pitch, yaw)
}

/// T(φ, θ): η̇ = T ω (Eq 13 with its third row corrected).
pub fn euler_rate_matrix(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let tt = st / ct;
    Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf / ct, cf / ct)
}

/// q̇ = ½ q ⊗ (0, ω), with ω in the body frame.
pub fn quaternion_rate(q: &Vector4<f64>, w: &Vector3<f64>) -> Vector4<f64> {
    let (qw, qx, qy, qz) = (q[0], q[1], q[2], q[3]);
    let (p, r_, s) = (w.x, w.y, w.z);
    0.5 * Vector4::new(
        -qx * p - qy * r_ - qz * s,
        qw * p + qy * s - qz * r_,
        qw * r_ - qx * s + qz * p,
        qw * s + qx * r_ - qy * p,
    )
}

/// The terms of the rotational equation J ω̇ = M − ω × (J ω) − g_G ω × (J_r Ω_r e_z)
/// − g_R J_r Ω̇_r e_z − c9 J_r Ω_r e_z, each a body-frame moment in N·m with its sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidMoments {
    /// M = (u2, u3, u4), the moment the rotors deliver at their actual speeds.
    pub rotors: Vector3<f64>,
    /// −ω × (J ω): ((I_y − I_z) q r, (I_z − I_x) r p, (I_x − I_y) p q).
    pub inertial: Vector3<f64>,
    /// −g_G J_r Ω_r (q, −p, 0).
    pub gyroscopic: Vector3<f64>,
    /// −g_R J_r Ω̇_r e_z.
    pub reaction: Vector3<f64>,
    /// −c9 J_r Ω_r e_z (Eq 9's yaw row as printed).
    pub c9: Vector3<f64>,
}

impl RigidMoments {
    /// J ω̇: the sum of the terms.
    pub fn total(&self) -> Vector3<f64> {
        self.rotors + self.inertial + self.gyroscopic + self.reaction + self.c9
    }
}

/// The vehicle without its controller: parameters, rotor layout and modelling choices.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant<const R: usize> {
    params: Params,
    b: SMatrix<f64, 4, R>,
    spin: SVector<f64, R>,
    options: ModelOptions,
}

impl<const R: usize> Plant<R> {
    /// A plant of `geometry` with `params` and `options`.
    pub fn new(params: Params, geometry: &Geometry<R>, options: ModelOptions) -> Self {
        Plant {
            b: geometry.effectiveness(params.kf, params.kh),
            spin: geometry.spin_signs(),
            params,
            options,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The modelling choices.
    pub fn options(&self) -> &ModelOptions {
        &self.options
    }

    /// The effectiveness matrix B (4 × R) the wrench is computed with.
    pub fn effectiveness(&self) -> &SMatrix<f64, 4, R> {
        &self.b
    }

    /// The spin signs s_i of Ω_r = Σ s_i Ω_i.
    pub fn spin_signs(&self) -> &SVector<f64, R> {
        &self.spin
    }

    /// The body wrench (u1, u2, u3, u4) of the actual rotor speeds: B (Ω_i |Ω_i|).
    pub fn wrench(&self, speeds: &SVector<f64, R>) -> Vector4<f64> {
        self.b * speeds.map(|w| w * w.abs())
    }

    /// Ω_r = Σ s_i Ω_i (Eq 10), rad/s.
    pub fn omega_r(&self, speeds: &SVector<f64, R>) -> f64 {
        self.spin.dot(speeds)
    }

    /// Shaft power Σ K_h |Ω_i|³ (Eq 47), W.
    pub fn power(&self, speeds: &SVector<f64, R>) -> f64 {
        self.params.kh * speeds.iter().map(|w| w.abs().powi(3)).sum::<f64>()
    }

    /// The Euler angles (φ, θ, ψ) of the attitude this model integrates.
    pub fn euler(&self, x: &State<R>) -> Vector3<f64> {
        match self.options.model {
            Model::Paper => x.euler,
            Model::Reference => euler_from_quaternion(&x.quaternion),
        }
    }

    /// Body→world rotation of the attitude this model integrates.
    pub fn rotation(&self, x: &State<R>) -> Matrix3<f64> {
        match self.options.model {
            Model::Paper => rotation_from_euler(&x.euler),
            Model::Reference => rotation_from_quaternion(&x.quaternion),
        }
    }

    /// The terms of the rotational equation J ω̇ = Σ terms at body rates `w`, actual
    /// rotor speeds `speeds` and their rates `accel` (module docs), each switched off
    /// term zero.
    pub fn moments(
        &self,
        w: &Vector3<f64>,
        speeds: &SVector<f64, R>,
        accel: &SVector<f64, R>,
    ) -> RigidMoments {
        self.moments_of_wrench(w, &self.wrench(speeds), speeds, accel)
    }

    /// [`Plant::moments`] with the wrench `u` of `speeds` already computed.
    fn moments_of_wrench(
        &self,
        w: &Vector3<f64>,
        u: &Vector4<f64>,
        speeds: &SVector<f64, R>,
        accel: &SVector<f64, R>,
    ) -> RigidMoments {
        let p = &self.params;
        let o = &self.options;
        let omega_r = self.omega_r(speeds);
        let [ix, iy, iz] = p.inertia;
        let jw = Vector3::new(ix * w.x, iy * w.y, iz * w.z);
        let on = |b: bool| if b { p.jr } else { 0.0 };
        RigidMoments {
            rotors: Vector3::new(u[1], u[2], u[3]),
            inertial: -w.cross(&jw),
            // ω × (J_r Ω_r e_z) = J_r Ω_r (q, −p, 0)
            gyroscopic: -(on(o.gyroscopic) * omega_r * Vector3::new(w.y, -w.x, 0.0)),
            reaction: Vector3::new(0.0, 0.0, -(on(o.reaction) * self.spin.dot(accel))),
            c9: Vector3::new(0.0, 0.0, -(on(o.c9) * omega_r)),
        }
    }

    /// The rigid-body part of the state derivative, given the actual rotor speeds and
    /// their rates of change: position, velocity, attitude and body rates, plus the
    /// power in `energy`. The rotor and controller parts are left zero for the caller.
    pub fn rigid_body(
        &self,
        x: &State<R>,
        speeds: &SVector<f64, R>,
        accel: &SVector<f64, R>,
    ) -> State<R> {
        let p = &self.params;
        let o = &self.options;
        let u = self.wrench(speeds);
        let [ix, iy, iz] = p.inertia;
        let w = x.body_rates;
        let moment = self.moments_of_wrench(&w, &u, speeds, accel).total();
        let body_rates = Vector3::new(moment.x / ix, moment.y / iy, moment.z / iz);
        let kd = Vector3::from(p.drag);
        let rot = self.rotation(x);
        let (euler, quaternion, force) = match o.model {
            Model::Paper => {
                let rates = if o.exact_euler_rates {
                    euler_rate_matrix(&x.euler) * w
                } else {
                    w
                };
                let thrust = rot.column(2) * u[0];
                (
                    rates,
                    Vector4::zeros(),
                    thrust + o.drag.force(&kd, &x.velocity),
                )
            }
            Model::Reference => {
                let vb = rot.transpose() * x.velocity;
                let fb = Vector3::new(0.0, 0.0, u[0]) + o.drag.force(&kd, &vb);
                (
                    Vector3::zeros(),
                    quaternion_rate(&x.quaternion, &w),
                    rot * fb,
                )
            }
        };
        let velocity = force / p.mass - Vector3::new(0.0, 0.0, p.gravity);
        State {
            position: x.velocity,
            velocity,
            euler,
            quaternion,
            body_rates,
            energy: self.power(speeds),
            ..State::zeros()
        }
    }

    /// After a step: normalise the integrated attitude and derive the other one.
    pub fn sync_attitude(&self, x: &mut State<R>) {
        match self.options.model {
            Model::Paper => x.quaternion = quaternion_from_euler(&x.euler),
            Model::Reference => {
                let n = x.quaternion.norm();
                if n > 0.0 && n.is_finite() {
                    x.quaternion /= n;
                }
                x.euler = euler_from_quaternion(&x.quaternion);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quaternion_and_euler_agree() {
        let e = Vector3::new(0.3, -0.4, 1.1);
        let q = quaternion_from_euler(&e);
        assert_relative_eq!(
            rotation_from_quaternion(&q),
            rotation_from_euler(&e),
            epsilon = 1e-14
        );
        assert_relative_eq!(euler_from_quaternion(&q), e, epsilon = 1e-14);
    }

    #[test]
    fn component_names() {
        let table = [
            ("position", 2, "position.z"),
            ("velocity", 0, "velocity.x"),
            ("euler", 0, "euler.roll"),
            ("integral", 1, "integral.pitch"),
            ("filter", 2, "filter.yaw"),
            ("quaternion", 0, "quaternion.w"),
            ("quaternion", 3, "quaternion.z"),
            ("body_rates", 0, "body_rates.p"),
            ("body_rates", 2, "body_rates.r"),
            ("rotor_speeds", 0, "rotor_speeds.1"),
            ("energy", 0, "energy"),
        ];
        for (field, i, want) in table {
            assert_eq!(component_name(field, i), want, "{field}[{i}]");
        }
        // Past the end of a labelled field: the field's name alone.
        assert_eq!(component_name("euler", 3), "euler");
    }

    #[test]
    fn sync_attitude_normalises_and_leaves_a_degenerate_quaternion_alone() {
        let plant = plus_plant(ModelOptions::REFERENCE);
        let mut x = State::<4>::zeros();
        x.quaternion = Vector4::new(2.0, 0.0, 0.0, 0.0);
        plant.sync_attitude(&mut x);
        assert_eq!(x.quaternion, Vector4::new(1.0, 0.0, 0.0, 0.0));
        // ‖q‖ = 0 or ∞: no division (which would make NaN); the divergence check
        // reports such a state with its component.
        x.quaternion = Vector4::zeros();
        plant.sync_attitude(&mut x);
        assert_eq!(x.quaternion, Vector4::zeros());
        x.quaternion = Vector4::new(f64::INFINITY, 0.0, 0.0, 0.0);
        plant.sync_attitude(&mut x);
        assert!(
            x.quaternion.iter().all(|c| !c.is_nan()),
            "not divided by ∞ (∞/∞ = NaN): {:?}",
            x.quaternion
        );
    }

    #[test]
    fn each_drag_law_is_its_formula_and_opposes_the_velocity() {
        // Hand-worked: v∘|v| = (1, −4, 9) and ‖v‖ = √14 for v = (1, −2, 3).
        let kd = Vector3::new(0.1, 0.2, 0.3);
        let v = Vector3::new(1.0, -2.0, 3.0);
        let linear = Vector3::new(-0.1, 0.4, -0.9);
        let table = [
            (DragLaw::None, Vector3::zeros()),
            (DragLaw::Linear, linear),
            (DragLaw::Quadratic, linear * 14f64.sqrt()),
            (DragLaw::QuadraticPerAxis, Vector3::new(-0.1, 0.8, -2.7)),
        ];
        for (law, want) in table {
            let f = law.force(&kd, &v);
            // A product or two of short decimals: a few ulps of values below 4.
            assert_relative_eq!(f, want, epsilon = 1e-15);
            // Drag takes power from the motion and never adds it: F·v ≤ 0.
            assert!(f.dot(&v) <= 0.0, "{}: F·v = {}", law.name(), f.dot(&v));
        }
    }

    #[test]
    fn a_state_at_rest_keeps_its_attitude_in_both_forms() {
        let e = Vector3::new(0.2, -0.1, 0.7);
        let w = SVector::<f64, 4>::new(400.0, 410.0, 420.0, 430.0);
        let x = State::at_rest(e, w);
        assert_eq!(x.euler, e);
        assert_eq!(x.quaternion, quaternion_from_euler(&e));
        assert_eq!(x.rotor_speeds, w);
        let rest = State::<4> {
            euler: e,
            quaternion: x.quaternion,
            rotor_speeds: w,
            ..State::zeros()
        };
        assert_eq!(x, rest, "at the origin, not moving, nothing integrated");
    }

    #[test]
    fn every_component_is_visited_once_in_field_order() {
        let mut x = State::<6>::zeros();
        let mut k = 0.0;
        // Number the components through the public fields, in the documented order.
        for field in [&mut x.position, &mut x.velocity, &mut x.euler] {
            for c in field.iter_mut() {
                k += 1.0;
                *c = k;
            }
        }
        for c in x.quaternion.iter_mut() {
            k += 1.0;
            *c = k;
        }
        for c in x.body_rates.iter_mut() {
            k += 1.0;
            *c = k;
        }
        for c in x.rotor_speeds.iter_mut() {
            k += 1.0;
            *c = k;
        }
        k += 1.0;
        x.energy = k;
        for field in [&mut x.integral, &mut x.filter] {
            for c in field.iter_mut() {
                k += 1.0;
                *c = k;
            }
        }
        let mut seen = Vec::new();
        x.for_each_component(|field, i, v| seen.push((component_name(field, i), v)));
        // 3 + 3 + 3 + 4 + 3 + R + 1 + 3 + 3 components for R = 6.
        assert_eq!(seen.len(), 29);
        for (j, (_, v)) in seen.iter().enumerate() {
            assert_eq!(*v, (j + 1) as f64, "component {j} out of order");
        }
        assert_eq!(seen[0].0, "position.x");
        assert_eq!(seen[13].0, "body_rates.p");
        assert_eq!(seen[21].0, "rotor_speeds.6");
        assert_eq!(seen[22].0, "energy");
        assert_eq!(seen[28].0, "filter.yaw");
    }

    #[test]
    fn the_first_non_finite_component_is_named_with_its_value() {
        let mut x = State::<4>::zeros();
        assert_eq!(x.first_non_finite(), None);
        x.filter.z = f64::INFINITY;
        x.body_rates.y = f64::NEG_INFINITY;
        assert_eq!(
            x.first_non_finite(),
            Some(("body_rates.q".to_string(), f64::NEG_INFINITY))
        );
        x.rotor_speeds[2] = f64::NAN;
        x.body_rates.y = 0.0;
        let (name, v) = x.first_non_finite().expect("a NaN speed");
        assert_eq!(name, "rotor_speeds.3");
        assert!(v.is_nan());
    }

    /// A plus-frame plant of the paper's parameters with `options`.
    fn plus_plant(options: ModelOptions) -> Plant<4> {
        let frame = crate::frame::Frame::Plus;
        let g = frame.geometry::<4>(0.25).expect("plus geometry");
        Plant::new(frame.paper_params(), &g, options)
    }

    #[test]
    fn omega_r_is_the_signed_sum_of_the_rotor_speeds() {
        let plant = plus_plant(ModelOptions::PAPER);
        let s = *plant.spin_signs();
        // Two rotors each way, so equal speeds cancel.
        assert_eq!(s.sum(), 0.0);
        assert!(s.iter().all(|v| v.abs() == 1.0), "spin signs {s:?}");
        assert_eq!(plant.omega_r(&SVector::repeat(400.0)), 0.0);
        for i in 0..4 {
            let mut w = SVector::<f64, 4>::zeros();
            w[i] = 50.0;
            assert_eq!(plant.omega_r(&w), 50.0 * s[i], "rotor {}", i + 1);
        }
    }

    #[test]
    fn the_body_rates_follow_eulers_equations_written_per_axis() {
        // The per-axis form of the module docs, with each switch as a 0/1 factor:
        //   ṗ = [q r (I_y − I_z) − g_G J_r q Ω_r + u2]/I_x
        //   q̇ = [p r (I_z − I_x) + g_G J_r p Ω_r + u3]/I_y
        //   ṙ = [p q (I_x − I_y) + u4 − c9 J_r Ω_r − g_R J_r Ω̇_r]/I_z
        let speeds = SVector::<f64, 4>::new(380.0, 420.0, 400.0, 445.0);
        let accel = SVector::<f64, 4>::new(50.0, -30.0, 20.0, 10.0);
        let mut x = State::at_rest(Vector3::new(0.1, -0.2, 0.3), speeds);
        x.body_rates = Vector3::new(1.5, -2.0, 0.7);
        let (p, q, r) = (1.5, -2.0, 0.7);
        for model in Model::ALL {
            for bits in 0..8u8 {
                let options = ModelOptions {
                    gyroscopic: bits & 1 != 0,
                    reaction: bits & 2 != 0,
                    c9: bits & 4 != 0,
                    ..ModelOptions::defaults(model)
                };
                let plant = plus_plant(options);
                let s = *plant.spin_signs();
                let (omega_r, omega_r_dot) = (s.dot(&speeds), s.dot(&accel));
                let pp = plant.params();
                let [ix, iy, iz] = pp.inertia;
                let (gg, gr, c9) = (
                    f64::from(bits & 1),
                    f64::from((bits >> 1) & 1),
                    f64::from(bits >> 2),
                );
                let u = plant.wrench(&speeds);
                let want = Vector3::new(
                    (q * r * (iy - iz) - gg * pp.jr * q * omega_r + u[1]) / ix,
                    (p * r * (iz - ix) + gg * pp.jr * p * omega_r + u[2]) / iy,
                    (p * q * (ix - iy) + u[3] - c9 * pp.jr * omega_r - gr * pp.jr * omega_r_dot)
                        / iz,
                );
                let got = plant.rigid_body(&x, &speeds, &accel).body_rates;
                // Sums of a few terms up to ~10³ rad/s² each: round-off well below 1e-9.
                assert_relative_eq!(got, want, max_relative = 1e-12, epsilon = 1e-9);
            }
        }
    }

    #[test]
    fn the_attitude_turns_at_the_body_rates_in_each_model() {
        // Ṙ = R [ω]×, body→world: checked by a central difference of the attitude
        // along its derivative, error O(h² ‖ω‖³) plus round-off O(ε/h) ≈ 2e-10.
        let w = Vector3::new(1.5, -2.0, 0.7);
        let mut x = State::<4>::at_rest(Vector3::new(0.3, -0.4, 1.1), SVector::repeat(400.0));
        x.body_rates = w;
        let w_cross = w.cross_matrix();
        let h = 1e-6;
        let at = |plant: &Plant<4>, d: &State<4>, t: f64| {
            let mut y = x;
            y.euler += d.euler * t;
            y.quaternion += d.quaternion * t;
            plant.rotation(&y)
        };
        for (options, integrates) in [
            (ModelOptions::REFERENCE, "q̇ = ½ q ⊗ (0, ω)"),
            (
                ModelOptions {
                    exact_euler_rates: true,
                    ..ModelOptions::PAPER
                },
                "η̇ = T(φ, θ) ω",
            ),
        ] {
            let plant = plus_plant(options);
            let d = plant.rigid_body(&x, &x.rotor_speeds, &SVector::zeros());
            let r_dot = (at(&plant, &d, h) - at(&plant, &d, -h)) / (2.0 * h);
            assert_relative_eq!(r_dot, plant.rotation(&x) * w_cross, epsilon = 1e-8);
            // The other attitude is not integrated: `sync_attitude` derives it.
            match options.model {
                Model::Paper => assert_eq!(d.quaternion, Vector4::zeros(), "{integrates}"),
                Model::Reference => assert_eq!(d.euler, Vector3::zeros(), "{integrates}"),
            }
        }
        // The paper's small-angle shortcut: η̇ = ω.
        let d = plus_plant(ModelOptions::PAPER).rigid_body(&x, &x.rotor_speeds, &SVector::zeros());
        assert_eq!(d.euler, w);
    }

    #[test]
    fn thrust_lifts_along_the_body_axis_and_the_rotors_draw_their_shaft_power() {
        // At rest (no drag): m (v̇ + g e_z) = u1 R e_z, u1 = K_f Σ Ω², and Ė = K_h Σ Ω³.
        let speeds = SVector::<f64, 4>::new(380.0, 420.0, 400.0, 445.0);
        let x = State::at_rest(Vector3::new(0.2, -0.1, 0.3), speeds);
        for model in Model::ALL {
            let plant = plus_plant(ModelOptions::defaults(model));
            let pp = plant.params();
            let d = plant.rigid_body(&x, &speeds, &SVector::zeros());
            let u1 = pp.kf * speeds.iter().map(|w| w * w).sum::<f64>();
            let lift = plant.rotation(&x).column(2) * u1;
            let f = (d.velocity + Vector3::new(0.0, 0.0, pp.gravity)) * pp.mass;
            // ~10 N from sums of four squares: a few ulps of 10 N.
            assert_relative_eq!(f, lift, epsilon = 1e-12);
            let power = pp.kh * speeds.iter().map(|w| w * w * w).sum::<f64>();
            assert_relative_eq!(d.energy, power, max_relative = 1e-14);
            assert_eq!(plant.power(&speeds), d.energy);
        }
    }

    #[test]
    fn drag_takes_power_from_the_motion_in_both_models() {
        // Rotors stopped, body not turning: what is left of m v̇ + m g e_z is the drag.
        let v = Vector3::new(3.0, -2.0, 1.0);
        let mut x = State::<4>::at_rest(Vector3::new(0.2, -0.1, 0.3), SVector::zeros());
        x.velocity = v;
        for model in Model::ALL {
            for law in DragLaw::ALL {
                let plant = plus_plant(ModelOptions {
                    drag: law,
                    ..ModelOptions::defaults(model)
                });
                let pp = plant.params();
                let d = plant.rigid_body(&x, &SVector::zeros(), &SVector::zeros());
                assert_eq!(d.position, v, "ṙ = v");
                let drag = (d.velocity + Vector3::new(0.0, 0.0, pp.gravity)) * pp.mass;
                let kd = Vector3::from(pp.drag);
                // Paper: per world axis; reference: per body axis, turned back to W.
                let want = match model {
                    Model::Paper => law.force(&kd, &v),
                    Model::Reference => {
                        let rot = plant.rotation(&x);
                        rot * law.force(&kd, &(rot.transpose() * v))
                    }
                };
                assert_relative_eq!(drag, want, epsilon = 1e-12);
                if law != DragLaw::None {
                    assert!(
                        drag.dot(&v) < 0.0,
                        "{} {}: F·v = {}",
                        model.name(),
                        law.name(),
                        drag.dot(&v)
                    );
                }
            }
        }
    }

    #[test]
    fn names_are_distinct_and_the_cli_spellings() {
        let drag: Vec<&str> = DragLaw::ALL.iter().map(|d| d.name()).collect();
        assert_eq!(drag, ["none", "linear", "quadratic", "quadratic-per-axis"]);
        let models: Vec<&str> = Model::ALL.iter().map(|m| m.name()).collect();
        assert_eq!(models, ["paper", "reference"]);
    }
}

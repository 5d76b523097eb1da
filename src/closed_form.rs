//! Closed-form reference solutions: library data shared by the property suites, the
//! benchmarks and the CLI. Each is derived here from first principles, independently of
//! the simulator's code paths (no mixer, no integrator), so that the simulator can be
//! checked against it.
//!
//! - [`VerticalDrag`]: level vehicle under constant collective u1 with a linear vertical
//!   drag K_dz (Eq 42): m z̈ = u1 − m g − K_dz ż, solved exactly.
//! - [`AxisymmetricSpin`]: torque-free rotation of a body with I_x = I_y = I_t: the body
//!   rates (p, q) turn at the body precession rate λ = (I_z − I_t) r / I_t about z_B, r
//!   stays constant, and the symmetry axis turns about the (fixed) angular momentum L
//!   at the space precession rate |L| / I_t.
//! - [`hover_speed`], [`hover_power`]: Ω_h² = m g / (n K_f) and
//!   P_h = n K_h Ω_h³ = n K_h (m g / (n K_f))^{3/2} (Eq 47 at hover; 4 K_h (m g/4 K_f)^{3/2}
//!   for a quad).
//! - [`QuadCommand`]: the rotor speeds of the plus and cross quads for a thrust, roll
//!   and pitch command, written out by hand from B (`docs/model.md`), and from them the
//!   change of the residual rotor speed Ω_r (Eq 10) and of the power, exactly and to
//!   leading order in the command.
//!
//! # Ω_r change (derivation)
//! Let w_0 = u1 / (4 K_f), Ω_0 = √w_0, and f(s) = √(w_0 + s) + √(w_0 − s) − 2 Ω_0, the
//! change of the speed sum of a rotor pair moved by ±s in Ω². Since
//! √(1 + x) = 1 + x/2 − x²/8 + x³/16 − 5x⁴/128 + …, the odd powers cancel in the pair and
//! f(s) = −s²/(4 Ω_0³) − 5 s⁴/(64 Ω_0⁷) + O(s⁶).
//!
//! Plus (B of `docs/model.md`): a roll moment u2 moves the counter-clockwise pair (2, 4) by
//! ±a_2 with a_2 = u2 / (2 L K_f), a pitch moment u3 the clockwise pair (1, 3) by ±a_3,
//! a_3 = u3 / (2 L K_f). With Ω_r = −Ω1 + Ω2 − Ω3 + Ω4,
//! ΔΩ_r = f(a_2) − f(a_3) = (a_3² − a_2²) / (4 Ω_0³) + O(a⁴): a roll command lowers
//! Ω_r, a pitch command raises it, both at second order, and an equal roll and pitch
//! command (|u2| = |u3|, a diagonal) leaves it unchanged exactly.
//!
//! Cross (a = L K_f/√2): u2 moves every rotor by b_2 = u2 / (4 a) and u3 by
//! b_3 = u3 / (4 a), so that w = w_0 + (−b_2 − b_3, −b_2 + b_3, b_2 + b_3, b_2 − b_3).
//! The clockwise pair (1, 3) moves by ±(b_2 + b_3), the counter-clockwise pair (2, 4) by
//! ±(b_2 − b_3), and ΔΩ_r = f(b_2 − b_3) − f(b_2 + b_3) = b_2 b_3 / Ω_0³ + O(b⁴)
//! = u2 u3 / (8 L² K_f² Ω_0³) + O(u⁴): zero exactly for a pure roll or a pure pitch
//! command, second order for a diagonal one. The roles of the frames swap, as they must
//! for frames that differ by a 45° yaw.
//!
//! # Power change
//! With g(s) = (w_0 + s)^{3/2} + (w_0 − s)^{3/2} − 2 w_0^{3/2}
//! = (3/4) s² w_0^{−1/2} + (3/64) s⁴ w_0^{−5/2} + O(s⁶), each frame's power change is
//! K_h Σ_pairs g(s). To second order both frames give
//! ΔP = (3/4) K_h w_0^{−1/2} (a_2² + a_3²) (since b² = a²/2 and the cross frame moves
//! twice as many rotors), so P_plus − P_cross is of fourth order:
//! (3/64) K_h w_0^{−5/2} [a_2⁴ + a_3⁴ − (b_2 + b_3)⁴ − (b_2 − b_3)⁴] + O(u⁶).

use crate::error::{Error, Result, ensure_finite, ensure_non_negative, ensure_positive};
use crate::params::Params;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3, Vector4};

/// Vertical motion of a level vehicle under constant collective `thrust` with linear
/// vertical drag: m ż_v = T − m g − K_dz v, z' = v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalDrag {
    mass: f64,
    gravity: f64,
    kdz: f64,
    thrust: f64,
    z0: f64,
    v0: f64,
}

impl VerticalDrag {
    /// Validates the inputs: mass m at least [`crate::params::MIN_SIZE`] kg, positive
    /// gravity g (m/s²); linear vertical
    /// drag K_dz (kg/s, Eq 42) either 0 (uniform acceleration) or large enough that the
    /// time constant m/K_dz and the terminal speed |T − m g|/K_dz stay below 1e12 (s,
    /// m/s; a smaller drag is indistinguishable from none over any flight); finite
    /// collective T = u1 (N), z(0) (m) and ż(0) (m/s).
    pub fn new(mass: f64, gravity: f64, kdz: f64, thrust: f64, z0: f64, v0: f64) -> Result<Self> {
        ensure_positive("mass", mass)?;
        if mass < crate::params::MIN_SIZE {
            return Err(Error::invalid(
                "mass",
                mass,
                format!("must be at least {:e} kg", crate::params::MIN_SIZE),
            ));
        }
        ensure_positive("gravity", gravity)?;
        ensure_non_negative("kdz", kdz)?;
        ensure_finite("thrust", thrust)?;
        ensure_finite("z0", z0)?;
        ensure_finite("v0", v0)?;
        let excess = (thrust - mass * gravity).abs();
        if kdz > 0.0 && !(mass / kdz <= 1e12 && excess / kdz <= 1e12) {
            return Err(Error::invalid(
                "kdz",
                kdz,
                "must be 0 or at least 1e-12 times the mass and the net force (time constant and terminal speed below 1e12), else give 0",
            ));
        }
        Ok(VerticalDrag {
            mass,
            gravity,
            kdz,
            thrust,
            z0,
            v0,
        })
    }

    /// The net force at rest, T − m g, N.
    fn excess(&self) -> f64 {
        self.thrust - self.mass * self.gravity
    }

    /// Terminal velocity (T − m g) / K_dz, m/s (infinite without drag).
    pub fn terminal_velocity(&self) -> f64 {
        if self.kdz > 0.0 {
            self.excess() / self.kdz
        } else {
            f64::INFINITY * self.excess().signum()
        }
    }

    /// Time constant m / K_dz, s (infinite without drag).
    pub fn time_constant(&self) -> f64 {
        if self.kdz > 0.0 {
            self.mass / self.kdz
        } else {
            f64::INFINITY
        }
    }

    /// ż(t) = v_∞ + (v_0 − v_∞) e^{−t/τ} (or v_0 + a t without drag), m/s.
    pub fn velocity(&self, t: f64) -> f64 {
        if self.kdz > 0.0 {
            let vinf = self.terminal_velocity();
            vinf + (self.v0 - vinf) * (-t / self.time_constant()).exp()
        } else {
            self.v0 + self.excess() / self.mass * t
        }
    }

    /// z(t) = z_0 + v_∞ t + (v_0 − v_∞) τ (1 − e^{−t/τ}) (or z_0 + v_0 t + a t²/2), m.
    pub fn position(&self, t: f64) -> f64 {
        if self.kdz > 0.0 {
            let vinf = self.terminal_velocity();
            let tau = self.time_constant();
            // 1 − e^{−x} via exp_m1 keeps full precision for small t/τ.
            self.z0 + vinf * t - (self.v0 - vinf) * tau * (-t / tau).exp_m1()
        } else {
            self.z0 + self.v0 * t + 0.5 * self.excess() / self.mass * t * t
        }
    }
}

/// Torque-free rotation of an axisymmetric rigid body (I_x = I_y = I_t, I_z), starting
/// at attitude `r0` (body→world) with body rates `omega0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisymmetricSpin {
    it: f64,
    iz: f64,
    omega0: Vector3<f64>,
    r0: Matrix3<f64>,
}

impl AxisymmetricSpin {
    /// Validates the inertias (positive, and I_z ≤ 2 I_t, the triangle inequality of a
    /// physical body) and the rates (finite).
    pub fn new(it: f64, iz: f64, omega0: Vector3<f64>, r0: Matrix3<f64>) -> Result<Self> {
        ensure_positive("it", it)?;
        ensure_positive("iz", iz)?;
        if iz > 2.0 * it {
            return Err(Error::invalid(
                "iz",
                iz,
                format!("must not exceed 2 I_t = {} (triangle inequality)", 2.0 * it),
            ));
        }
        for v in omega0.iter().chain(r0.iter()) {
            ensure_finite("omega0/r0", *v)?;
        }
        Ok(AxisymmetricSpin { it, iz, omega0, r0 })
    }

    /// Transverse inertia I_t = I_x = I_y, kg·m².
    pub fn it(&self) -> f64 {
        self.it
    }

    /// Axial inertia I_z, kg·m².
    pub fn iz(&self) -> f64 {
        self.iz
    }

    /// Body rates (p, q, r) at t = 0, rad/s.
    pub fn omega0(&self) -> Vector3<f64> {
        self.omega0
    }

    /// λ = (I_z − I_t) r / I_t, rad/s: the rate at which (p, q) turns about z_B
    /// (counter-clockwise for λ > 0), from Euler's equations
    /// ṗ = −λ q, q̇ = λ p, ṙ = 0.
    pub fn body_precession_rate(&self) -> f64 {
        (self.iz - self.it) * self.omega0.z / self.it
    }

    /// (p, q, r) at time t.
    pub fn body_rates(&self, t: f64) -> Vector3<f64> {
        let (s, c) = (self.body_precession_rate() * t).sin_cos();
        let (p, q) = (self.omega0.x, self.omega0.y);
        Vector3::new(p * c - q * s, p * s + q * c, self.omega0.z)
    }

    /// Kinetic energy ½ ωᵀ J ω, J (constant).
    pub fn kinetic_energy(&self) -> f64 {
        let w = self.omega0;
        0.5 * (self.it * (w.x * w.x + w.y * w.y) + self.iz * w.z * w.z)
    }

    /// Angular momentum in the world frame, R(0) J ω(0), kg·m²/s (constant).
    pub fn angular_momentum(&self) -> Vector3<f64> {
        let w = self.omega0;
        self.r0 * Vector3::new(self.it * w.x, self.it * w.y, self.iz * w.z)
    }

    /// |L| / I_t, rad/s: the rate at which the symmetry axis turns about L.
    pub fn space_precession_rate(&self) -> f64 {
        self.angular_momentum().norm() / self.it
    }

    /// The symmetry axis R(t) e_z in the world frame: R(0) e_z turned about L by
    /// |L| t / I_t.
    pub fn symmetry_axis(&self, t: f64) -> Vector3<f64> {
        let axis0 = self.r0.column(2).into_owned();
        let l = self.angular_momentum();
        if l.norm() == 0.0 {
            return axis0;
        }
        let rot =
            Rotation3::from_axis_angle(&Unit::new_normalize(l), self.space_precession_rate() * t);
        rot * axis0
    }
}

/// Hover rotor speed of `rotors` equal rotors, Ω_h = √(m g / (n K_f)), rad/s.
pub fn hover_speed(params: &Params, rotors: usize) -> f64 {
    hover_speed_of(params.weight(), rotors, params.kf)
}

/// [`hover_speed`] from the weight m g (N) and K_f (N·s²) alone.
pub fn hover_speed_of(weight: f64, rotors: usize, kf: f64) -> f64 {
    (weight / (rotors as f64 * kf)).sqrt()
}

/// Hover power of `rotors` equal rotors, P_h = n K_h Ω_h³ = n K_h (m g / (n K_f))^{3/2}
/// (Eq 47), W. For the quad, 4 K_h (m g / 4 K_f)^{3/2}.
///
/// This is the crate's one closed form of the hover power. The audit checks it
/// independently twice: through the mixer and the plant's power (the hover-power
/// section of the audit) and through a simulated hover (claim C4).
pub fn hover_power(params: &Params, rotors: usize) -> f64 {
    hover_power_of(params.weight(), rotors, params.kf, params.kh)
}

/// [`hover_power`] from the weight m g (N), K_f (N·s²) and K_h (N·m·s²) alone.
pub fn hover_power_of(weight: f64, rotors: usize, kf: f64, kh: f64) -> f64 {
    rotors as f64 * kh * hover_speed_of(weight, rotors, kf).powi(3)
}

/// The two quads of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quad {
    /// Rotors on the body axes.
    Plus,
    /// Rotors on the diagonals.
    Cross,
}

/// A thrust, roll and pitch command to a quad (no yaw), with the parameters that map
/// it to rotor speeds: K_f and L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadCommand {
    kf: f64,
    kh: f64,
    arm_length: f64,
    u1: f64,
    u2: f64,
    u3: f64,
}

impl QuadCommand {
    /// The command (u1, u2, u3, 0) (N, N·m, N·m) for a vehicle with `params`; an error
    /// when either frame would need a negative Ω² for it (the closed forms assume real
    /// rotor speeds).
    pub fn new(params: &Params, u1: f64, u2: f64, u3: f64) -> Result<Self> {
        ensure_positive("u1", u1)?;
        ensure_finite("u2", u2)?;
        ensure_finite("u3", u3)?;
        let c = QuadCommand {
            kf: params.kf,
            kh: params.kh,
            arm_length: params.arm_length,
            u1,
            u2,
            u3,
        };
        for quad in [Quad::Plus, Quad::Cross] {
            let w = c.squared_speeds(quad);
            if !w.iter().all(|v| v.is_finite() && *v >= 0.0) {
                return Err(Error::invalid(
                    "u2, u3",
                    format!("({u2}, {u3})"),
                    format!(
                        "too large for u1 = {u1}: the {quad:?} frame would need Ω² = {:?} (every Ω² must be ≥ 0)",
                        w.as_slice()
                    ),
                ));
            }
        }
        let outputs = [Quad::Plus, Quad::Cross].map(|q| {
            [
                c.omega_r_change(q),
                c.omega_r_change_second_order(q),
                c.omega_r_remainder_bound(q),
                c.power(q),
            ]
        });
        let more = [
            c.power_change_second_order(),
            c.power_difference_fourth_order(),
        ];
        if !outputs.iter().flatten().chain(&more).all(|v| v.is_finite()) {
            return Err(Error::invalid(
                "u1",
                u1,
                "too small or too large for the closed forms: w_0 = u1/(4 K_f) raised to the powers they need leaves the floating-point range",
            ));
        }
        Ok(c)
    }

    /// w_0 = u1 / (4 K_f), rad²/s².
    pub fn w0(&self) -> f64 {
        self.u1 / (4.0 * self.kf)
    }

    /// The pair offsets (s of the clockwise pair 1, 3; s of the counter-clockwise pair
    /// 2, 4): rotor 1 gets w_0 − s_cw, rotor 3 w_0 + s_cw, rotor 2 w_0 − s_ccw, rotor 4
    /// w_0 + s_ccw (see the module docs).
    pub fn pair_offsets(&self, quad: Quad) -> (f64, f64) {
        let lkf = self.arm_length * self.kf;
        match quad {
            // u3 = L K_f (w3 − w1), u2 = L K_f (w4 − w2).
            Quad::Plus => (self.u3 / (2.0 * lkf), self.u2 / (2.0 * lkf)),
            Quad::Cross => {
                let a = lkf / std::f64::consts::SQRT_2;
                let (b2, b3) = (self.u2 / (4.0 * a), self.u3 / (4.0 * a));
                (b2 + b3, b2 - b3)
            }
        }
    }

    /// Ω² per rotor (1..4), rad²/s², by hand from B (`docs/model.md`).
    pub fn squared_speeds(&self, quad: Quad) -> Vector4<f64> {
        let (cw, ccw) = self.pair_offsets(quad);
        let w0 = self.w0();
        Vector4::new(w0 - cw, w0 - ccw, w0 + cw, w0 + ccw)
    }

    /// True when every Ω² is in [0, w_max].
    pub fn inside(&self, quad: Quad, w_max: f64) -> bool {
        self.squared_speeds(quad)
            .iter()
            .all(|&w| (0.0..=w_max).contains(&w))
    }

    /// Exact change of Ω_r from its trim value 0: −Ω1 + Ω2 − Ω3 + Ω4 of
    /// [`QuadCommand::squared_speeds`], rad/s.
    pub fn omega_r_change(&self, quad: Quad) -> f64 {
        let w = self.squared_speeds(quad).map(f64::sqrt);
        -w[0] + w[1] - w[2] + w[3]
    }

    /// Second-order ΔΩ_r: plus (u3² − u2²)/(16 L² K_f² Ω_0³), cross
    /// u2 u3/(8 L² K_f² Ω_0³), rad/s.
    pub fn omega_r_change_second_order(&self, quad: Quad) -> f64 {
        let lkf = self.arm_length * self.kf;
        let o3 = self.w0().powf(1.5);
        match quad {
            Quad::Plus => (self.u3 * self.u3 - self.u2 * self.u2) / (16.0 * lkf * lkf * o3),
            Quad::Cross => self.u2 * self.u3 / (8.0 * lkf * lkf * o3),
        }
    }

    /// Bound on |ΔΩ_r − second order|: the fourth-order term of f is
    /// 5 s⁴/(64 Ω_0⁷) per pair; the higher even terms have the same sign and fall by a
    /// factor below 0.53 x² (x = s/w_0) each, so for |s| ≤ w_0/2 a factor 2 covers the
    /// whole tail.
    pub fn omega_r_remainder_bound(&self, quad: Quad) -> f64 {
        let (cw, ccw) = self.pair_offsets(quad);
        let w0 = self.w0();
        2.0 * 5.0 / 64.0 * (cw.powi(4) + ccw.powi(4)) / w0.powf(3.5)
    }

    /// Shaft power K_h Σ Ω_i³ at the command, W.
    pub fn power(&self, quad: Quad) -> f64 {
        self.kh * self.squared_speeds(quad).map(|w| w.powf(1.5)).sum()
    }

    /// Second-order power change (3/4) K_h w_0^{−1/2} (a_2² + a_3²), W: the same for
    /// both frames.
    pub fn power_change_second_order(&self) -> f64 {
        let lkf = self.arm_length * self.kf;
        let (a2, a3) = (self.u2 / (2.0 * lkf), self.u3 / (2.0 * lkf));
        0.75 * self.kh * (a2 * a2 + a3 * a3) / self.w0().sqrt()
    }

    /// Leading term of P_plus − P_cross, of fourth order in the command:
    /// (3/64) K_h w_0^{−5/2} [s_cw⁴ + s_ccw⁴]_plus − [s_cw⁴ + s_ccw⁴]_cross, W.
    pub fn power_difference_fourth_order(&self) -> f64 {
        let (p1, p2) = self.pair_offsets(Quad::Plus);
        let (c1, c2) = self.pair_offsets(Quad::Cross);
        3.0 / 64.0 * self.kh * (p1.powi(4) + p2.powi(4) - c1.powi(4) - c2.powi(4))
            / self.w0().powf(2.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_hover_power_is_about_337_w() {
        // A plausibility check of the formula, not a copied literal: the value is
        // computed from Table 1 and bracketed loosely.
        let p = hover_power(&Params::paper_plus(), 4);
        assert!((300.0..400.0).contains(&p), "{p}");
    }

    #[test]
    fn vertical_drag_starts_at_its_initial_state() {
        let v = VerticalDrag::new(1.0, 9.81, 0.4, 12.0, 2.0, -1.0).unwrap();
        assert_eq!(v.position(0.0), 2.0);
        assert_eq!(v.velocity(0.0), -1.0);
        assert!(VerticalDrag::new(0.0, 9.81, 0.4, 12.0, 0.0, 0.0).is_err());
    }

    #[test]
    fn pure_roll_leaves_cross_omega_r_at_zero() {
        let p = Params::paper_cross();
        let c = QuadCommand::new(&p, p.weight(), 0.3, 0.0).unwrap();
        assert_eq!(c.omega_r_change_second_order(Quad::Cross), 0.0);
        assert!(c.omega_r_change(Quad::Cross).abs() < 1e-12);
        assert!(c.omega_r_change(Quad::Plus) < 0.0);
    }
}

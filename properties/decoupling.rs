//! Suite 3: decoupling of roll and pitch from yaw and from the residual rotor speed.
//!
//! Exact laws of the mixer and Eq 10 (no dynamics involved, so independent of the Eq 9
//! term c9 and of the gyroscopic term; they need the command inside the motor limits):
//! - Cross, pure roll or pure pitch command: Ω_r stays at its trim value (0) to
//!   round-off.
//! - Plus, pure roll or pure pitch command: Ω_r changes by the closed form of
//!   [`quadspec::closed_form::QuadCommand`] (to round-off), which is
//!   ∓(u2² or u3²)/(16 L² K_f² Ω_0³) to second order (roll lowers Ω_r, pitch raises it)
//!   with a fourth-order remainder inside the stated bound.
//! - Diagonal commands (|u2| = |u3|): the roles swap: the plus frame keeps Ω_r, the cross
//!   frame changes it by u2 u3/(8 L² K_f² Ω_0³) to second order.
//! - Both frames: the yaw moment the rotors deliver for any roll/pitch command is 0 to
//!   round-off.
//!
//! Depends on saturation: once a rotor is clipped the plus frame's roll command makes a
//! yaw moment (its roll pair is a counter-clockwise pair), while a pure cross-frame roll
//! clips a clockwise and a counter-clockwise rotor alike and still makes none.
//!
//! Closed loop (45° roll step), by option:
//! - Cross, any options: pitch, yaw and Ω_r stay 0 to round-off (exact: with Ω_r ≡ 0
//!   the gyroscopic and Eq 9 terms vanish and q = r = 0 is invariant).
//! - Plus, gyroscopic and c9 off, limits off: pitch and yaw also stay 0 (Ω_r ≠ 0 couples
//!   nothing); with limits on a saturated roll makes yaw by itself.
//! - Plus, gyroscopic on: pitch leaves 0 (q̇ = J_r p Ω_r / I_y with Ω_r < 0, so it goes
//!   negative first); plus, c9 on: yaw leaves 0 (ṙ = −J_r Ω_r / I_z > 0), and pitch
//!   follows through the inertia coupling p r (I_z − I_x)/I_y.

use crate::strategies::{self, cases, valid};
use nalgebra::{Vector3, Vector4};
use proptest::prelude::*;
use quadspec::closed_form::{Quad, QuadCommand};
use quadspec::dynamics::{Model, ModelOptions, Plant};
use quadspec::frame::{Frame, Geometry};
use quadspec::mixer::Mixer;
use quadspec::params::Params;
use quadspec::scenario::{ScenarioKind, SimConfig, Trajectory, simulate};

/// What the rotors do for a command: ΔΩ_r from the trim (same u1, no moments), the
/// delivered wrench, whether a limit was hit, and Σ Ω_i (the round-off scale).
pub struct Response {
    /// Ω_r(u) − Ω_r(u1, 0, 0, 0), rad/s.
    pub delta_omega_r: f64,
    /// B (Ω|Ω|) of the commanded speeds.
    pub wrench: Vector4<f64>,
    /// A motor limit was active.
    pub saturated: bool,
    /// Σ |Ω_i|, rad/s.
    pub speed_sum: f64,
}

/// The plant's response to the command u through the mixer (limits on).
pub fn respond(plant: &Plant<4>, mixer: &Mixer<4>, u: &Vector4<f64>) -> Response {
    let trim = mixer.mix(&Vector4::new(u[0], 0.0, 0.0, 0.0), true).speeds();
    let mix = mixer.mix(u, true);
    let speeds = mix.speeds();
    Response {
        delta_omega_r: plant.omega_r(&speeds) - plant.omega_r(&trim),
        wrench: plant.wrench(&speeds),
        saturated: mix.saturated,
        speed_sum: speeds.abs().sum(),
    }
}

/// Round-off of Ω_r: each Ω_i = √w_i carries a relative error of a few ε κ (κ ≈ 1.4 for
/// the quads) from the mixer; 256 ε Σ Ω_i bounds the sum with a wide margin.
fn omega_r_round_off(r: &Response) -> f64 {
    256.0 * f64::EPSILON * r.speed_sum
}

/// Round-off of the yaw moment: K_h Σ Ω_i² with a few ε each.
fn yaw_round_off(plant: &Plant<4>, r: &Response) -> f64 {
    64.0 * f64::EPSILON * plant.params().kh * r.speed_sum * r.speed_sum
}

/// Which moment command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// u2 only.
    Roll,
    /// u3 only.
    Pitch,
    /// u2 = u3.
    Diagonal,
    /// u2 = −u3.
    AntiDiagonal,
}

/// A hover-like trim and a command: u1 ∈ [0.6, 1] m g, and the moment sized so that
/// the rotor pairs move by a fraction x ∈ [0.01, 0.5] of w_0 = u1/(4 K_f), which keeps
/// every Ω² in [0.5 w_0, 1.5 w_0] ⊂ [0, Ω_max²] (Ω_max² ≥ 1.5 m g/(4 K_f)).
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// u1 / (m g).
    pub thrust: f64,
    /// Pair offset / w_0.
    pub x: f64,
    /// Sign of the command.
    pub sign: f64,
    /// Direction.
    pub axis: Axis,
}

fn case(axes: Vec<Axis>) -> impl Strategy<Value = Case> {
    (
        0.6..1.0f64,
        0.01..0.5f64,
        prop::sample::select(vec![-1.0, 1.0]),
        prop::sample::select(axes),
    )
        .prop_map(|(thrust, x, sign, axis)| Case {
            thrust,
            x,
            sign,
            axis,
        })
}

/// The command (u1, u2, u3, 0) of a case for `quad` with parameters `p`: the largest
/// pair offset is x w_0.
pub fn command(p: &Params, quad: Quad, c: &Case) -> Vector4<f64> {
    let u1 = c.thrust * p.weight();
    let w0 = u1 / (4.0 * p.kf);
    let s = c.sign * c.x * w0;
    let lkf = p.arm_length * p.kf;
    // Moment per unit pair offset: plus 2 L K_f on its pair; cross 4a = 2√2 L K_f per
    // axis, and a diagonal moves one pair by b2 + b3 = 2b.
    let (u2, u3) = match (quad, c.axis) {
        (Quad::Plus, Axis::Roll) => (2.0 * lkf * s, 0.0),
        (Quad::Plus, Axis::Pitch) => (0.0, 2.0 * lkf * s),
        (Quad::Plus, Axis::Diagonal) => (2.0 * lkf * s, 2.0 * lkf * s),
        (Quad::Plus, Axis::AntiDiagonal) => (2.0 * lkf * s, -2.0 * lkf * s),
        (Quad::Cross, Axis::Roll) => (2.0 * std::f64::consts::SQRT_2 * lkf * s, 0.0),
        (Quad::Cross, Axis::Pitch) => (0.0, 2.0 * std::f64::consts::SQRT_2 * lkf * s),
        (Quad::Cross, Axis::Diagonal) => (
            std::f64::consts::SQRT_2 * lkf * s,
            std::f64::consts::SQRT_2 * lkf * s,
        ),
        (Quad::Cross, Axis::AntiDiagonal) => (
            std::f64::consts::SQRT_2 * lkf * s,
            -std::f64::consts::SQRT_2 * lkf * s,
        ),
    };
    Vector4::new(u1, u2, u3, 0.0)
}

fn setup(p: &Params, frame: Frame) -> (Plant<4>, Mixer<4>) {
    let g = valid(frame.geometry::<4>(p.arm_length), "quad");
    let mixer = valid(Mixer::new(&g, p), "mixer");
    (Plant::new(*p, &g, ModelOptions::PAPER), mixer)
}

/// Checks ΔΩ_r = 0 (to round-off) and a zero yaw moment.
pub fn check_keeps_omega_r(
    plant: &Plant<4>,
    mixer: &Mixer<4>,
    u: &Vector4<f64>,
) -> Result<(), String> {
    let r = respond(plant, mixer, u);
    if r.saturated {
        return Err("the command saturated (strategy bug)".into());
    }
    if r.delta_omega_r.abs() > omega_r_round_off(&r) {
        return Err(format!(
            "ΔΩ_r = {:e} rad/s is not round-off",
            r.delta_omega_r
        ));
    }
    if r.wrench[3].abs() > yaw_round_off(plant, &r) {
        return Err(format!("yaw moment {:e} N·m is not round-off", r.wrench[3]));
    }
    Ok(())
}

/// Checks ΔΩ_r against the exact closed form (to round-off), the second-order value
/// (within the fourth-order bound), and a zero yaw moment.
pub fn check_changes_omega_r(
    plant: &Plant<4>,
    mixer: &Mixer<4>,
    quad: Quad,
    u: &Vector4<f64>,
) -> Result<(), String> {
    let r = respond(plant, mixer, u);
    if r.saturated {
        return Err("the command saturated (strategy bug)".into());
    }
    let cf = QuadCommand::new(plant.params(), u[0], u[1], u[2]).map_err(|e| e.to_string())?;
    let exact = cf.omega_r_change(quad);
    if (r.delta_omega_r - exact).abs() > omega_r_round_off(&r) {
        return Err(format!(
            "ΔΩ_r = {:e}, closed form {exact:e}",
            r.delta_omega_r
        ));
    }
    let second = cf.omega_r_change_second_order(quad);
    let bound = cf.omega_r_remainder_bound(quad) + omega_r_round_off(&r);
    if (r.delta_omega_r - second).abs() > bound {
        return Err(format!(
            "ΔΩ_r = {:e}, second order {second:e}, remainder above the bound {bound:e}",
            r.delta_omega_r
        ));
    }
    if second == 0.0 || exact.signum() != second.signum() {
        return Err(format!(
            "ΔΩ_r = {exact:e} and its second-order value {second:e} must share a non-zero sign"
        ));
    }
    if r.wrench[3].abs() > yaw_round_off(plant, &r) {
        return Err(format!("yaw moment {:e} N·m is not round-off", r.wrench[3]));
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn exact_cross_roll_or_pitch_keeps_omega_r_and_yaw_at_trim(p in strategies::params(), c in case(vec![Axis::Roll, Axis::Pitch])) {
        let (plant, mixer) = setup(&p, Frame::Cross);
        check_keeps_omega_r(&plant, &mixer, &command(&p, Quad::Cross, &c)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn exact_plus_roll_or_pitch_changes_omega_r_by_the_second_order_closed_form(p in strategies::params(), c in case(vec![Axis::Roll, Axis::Pitch])) {
        let (plant, mixer) = setup(&p, Frame::Plus);
        let u = command(&p, Quad::Plus, &c);
        check_changes_omega_r(&plant, &mixer, Quad::Plus, &u).map_err(TestCaseError::fail)?;
        // Roll lowers Ω_r, pitch raises it (the roll pair spins counter-clockwise).
        let d = respond(&plant, &mixer, &u).delta_omega_r;
        prop_assert!(if c.axis == Axis::Roll { d < 0.0 } else { d > 0.0 }, "{:?}: ΔΩ_r = {d}", c.axis);
    }

    #[test]
    fn exact_diagonal_commands_swap_the_roles(p in strategies::params(), c in case(vec![Axis::Diagonal, Axis::AntiDiagonal])) {
        let (plant, mixer) = setup(&p, Frame::Plus);
        check_keeps_omega_r(&plant, &mixer, &command(&p, Quad::Plus, &c)).map_err(TestCaseError::fail)?;
        let (plant, mixer) = setup(&p, Frame::Cross);
        check_changes_omega_r(&plant, &mixer, Quad::Cross, &command(&p, Quad::Cross, &c)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn exact_mixer_yaw_is_zero_for_any_roll_pitch_command_inside_the_limits(p in strategies::params(), frame in strategies::quad(), angle in 0.0..std::f64::consts::TAU, fraction in strategies::ranges::COMMAND_FRACTION) {
        let (plant, mixer) = setup(&p, frame);
        let u = strategies::command_inside(&mixer, &p, &strategies::planar(angle), fraction);
        let r = respond(&plant, &mixer, &u);
        prop_assert!(!r.saturated);
        prop_assert!(r.wrench[3].abs() <= yaw_round_off(&plant, &r), "{frame}: yaw {:e}", r.wrench[3]);
    }

    #[test]
    fn saturation_lets_the_plus_roll_make_a_yaw_moment_but_not_the_cross_roll(p in strategies::params(), over in 1.2..3.0f64) {
        // A roll command `over` times the largest in-limit one.
        for frame in Frame::QUADS {
            let (plant, mixer) = setup(&p, frame);
            let s = strategies::largest_inside(&mixer, p.weight(), &Vector3::x());
            let r = respond(&plant, &mixer, &Vector4::new(p.weight(), over * s, 0.0, 0.0));
            prop_assert!(r.saturated);
            let yaw = r.wrench[3].abs();
            match frame {
                Frame::Plus => prop_assert!(yaw > 1e-6 * plant.params().kh * mixer.hover()[0], "plus: yaw {yaw:e}"),
                _ => prop_assert!(yaw <= yaw_round_off(&plant, &r), "cross: yaw {yaw:e}"),
            }
        }
    }
}

/// Maxima of |pitch|, |yaw| (rad) and |Ω_r| (rad/s) over a 1 s roll45 run.
fn roll_step_maxima(
    p: &Params,
    frame: Frame,
    model: Model,
    gyroscopic: bool,
    c9: bool,
    limits: bool,
) -> (f64, f64, f64, f64) {
    let mut cfg = SimConfig::new(frame, model, ScenarioKind::Roll45);
    cfg.params = *p;
    cfg.model.gyroscopic = gyroscopic;
    cfg.model.c9 = c9;
    cfg.model.limits = limits;
    cfg.duration = 1.0;
    cfg.dt = 2e-3;
    let mut traj = Trajectory::<4>::every(1);
    valid(simulate(&cfg, &mut traj), "roll45 run");
    let mut m = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for s in &traj.samples {
        m.0 = m.0.max(s.outputs.euler.y.abs());
        m.1 = m.1.max(s.outputs.euler.z.abs());
        m.2 = m.2.max(s.outputs.omega_r.abs());
        m.3 = m.3.min(s.outputs.euler.y);
    }
    m
}

/// Round-off ceiling for "stays 0" in a closed-loop run: the per-step moment round-off
/// (≈ ε L K_f Ω_h²) integrated over 1 s gives angles ≈ 1e−15 rad (observed: below
/// 1e−15 over 40 random vehicles); 1e−12 rad leaves a factor 1000. The couplings are
/// required to exceed 1000 times that (observed ≥ 1.5e−8 rad with J_r ≥ 1e−3 kg·m²).
const STAYS_ZERO: f64 = 1e-12;

proptest! {
    #![proptest_config(cases(6))]

    #[test]
    fn closed_loop_cross_roll_is_decoupled_with_any_options(p in strategies::params(), model in prop::sample::select(Model::ALL.to_vec()), gyro in any::<bool>(), c9 in any::<bool>(), limits in any::<bool>()) {
        // Saturation included: a pure cross roll clips rotors 1 and 2 (or 3 and 4) alike.
        let (pitch, yaw, omega_r, _) = roll_step_maxima(&p, Frame::Cross, model, gyro, c9, limits);
        prop_assert!(pitch <= STAYS_ZERO && yaw <= STAYS_ZERO, "pitch {pitch:e}, yaw {yaw:e}");
        // Round-off of Ω_r as in `omega_r_round_off`, with every speed below 2 Ω_h.
        let tol = 256.0 * f64::EPSILON * 8.0 * quadspec::closed_form::hover_speed(&p, 4);
        prop_assert!(omega_r <= tol, "Ω_r {omega_r:e} > {tol:e}");
    }

    #[test]
    fn closed_loop_plus_coupling_needs_the_gyroscopic_or_the_eq9_term(p in strategies::params(), model in prop::sample::select(Model::ALL.to_vec())) {
        // Needs J_r > 0 for the coupling to exist: the strategies' range starts at 0, so
        // lift it to at least 1e−3 kg·m² (paper: 4.5e−3).
        let p = valid(p.with(|s| s.jr = s.jr.max(1e-3)), "jr");
        // Limits off: a saturated plus roll makes a yaw moment by itself (see above).
        let (pitch, yaw, omega_r, _) = roll_step_maxima(&p, Frame::Plus, model, false, false, false);
        prop_assert!(pitch <= STAYS_ZERO && yaw <= STAYS_ZERO, "no terms: pitch {pitch:e}, yaw {yaw:e}");
        prop_assert!(omega_r > 1e-3, "Ω_r {omega_r:e} should change at second order");
        let (pitch, _, _, min_pitch) = roll_step_maxima(&p, Frame::Plus, model, true, false, false);
        prop_assert!(pitch > 1e3 * STAYS_ZERO && min_pitch < 0.0, "gyroscopic: pitch {pitch:e}, min {min_pitch:e}");
        // (Pitch then follows through the inertia coupling p r (I_z − I_x)/I_y.)
        let (_, yaw, _, _) = roll_step_maxima(&p, Frame::Plus, model, false, true, false);
        prop_assert!(yaw > 1e3 * STAYS_ZERO, "c9: yaw {yaw:e}");
    }
}

/// Mutations through the public seams.
mod mutations {
    use super::*;
    use quadspec::frame::Spin;

    #[test]
    fn a_wrong_omega_r_count_or_a_miswired_motor_is_caught() {
        let p = Params::paper_cross();
        let (plant, mixer) = setup(&p, Frame::Cross);
        let c = Case {
            thrust: 1.0,
            x: 0.2,
            sign: 1.0,
            axis: Axis::Roll,
        };
        let u = command(&p, Quad::Cross, &c);
        assert!(check_keeps_omega_r(&plant, &mixer, &u).is_ok());
        // Ω_r counted with rotors 2 and 3 swapped in spin (−Ω1 − Ω2 + Ω3 + Ω4).
        let g = valid(Frame::Cross.geometry::<4>(p.arm_length), "cross");
        let mut r = *g.rotors();
        r[1].spin = Spin::Clockwise;
        r[2].spin = Spin::CounterClockwise;
        let wrong = Plant::new(
            p,
            &valid(Geometry::new("wrong", r), "wrong"),
            ModelOptions::PAPER,
        );
        assert!(check_keeps_omega_r(&wrong, &mixer, &u).is_err());
        // The mixer built for motors 1 and 4 swapped, flying the true frame.
        let mut r = *g.rotors();
        r.swap(0, 3);
        let miswired = valid(
            Mixer::new(&valid(Geometry::new("miswired", r), "miswired"), &p),
            "mixer",
        );
        assert!(check_keeps_omega_r(&plant, &miswired, &u).is_err());
    }

    #[test]
    fn a_second_order_value_off_by_a_factor_is_caught() {
        // The plus frame's ΔΩ_r checked against the cross frame's formula (zero for a
        // roll command) must fail: the check compares values, not "non-zero".
        let p = Params::paper_plus();
        let (plant, mixer) = setup(&p, Frame::Plus);
        let c = Case {
            thrust: 1.0,
            x: 0.2,
            sign: 1.0,
            axis: Axis::Roll,
        };
        let u = command(&p, Quad::Plus, &c);
        assert!(check_changes_omega_r(&plant, &mixer, Quad::Plus, &u).is_ok());
        assert!(check_changes_omega_r(&plant, &mixer, Quad::Cross, &u).is_err());
    }
}

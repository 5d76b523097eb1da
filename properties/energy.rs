//! Suite 4: energy.
//!
//! Laws:
//! - Hover power (exact): P_h = n K_h (m g / (n K_f))^{3/2} for every preset and random
//!   valid parameters (4 K_h (m g/4 K_f)^{3/2} for the quads), the same for plus and
//!   cross; with the paper's values the formula is evaluated, never a copied number.
//! - Small moment commands (u2, u3) = A·2 L K_f (cos α, sin α) about hover: plus and
//!   cross power agree to second order in the command. The difference is of fourth
//!   order, P_+ − P_x = (3/128) K_h w_0^{3/2} x⁴ cos 4α + R, x = A/w_0, with
//!   |R| ≤ 0.1 K_h w_0^{3/2} x⁶ for x ≤ 0.2 (the x⁶ coefficients of the eight
//!   (1 ± y)^{3/2} terms sum to at most 8·0.00684 = 0.055, the x⁸ ones to 0.024 x²);
//!   and halving the command divides the difference by 16 (1 + O(x²)).
//! - The integrated energy of a hover run is P_h t, for any integrator (the power is
//!   constant at hover, which every method integrates exactly).

use crate::strategies::{self, cases, valid};
use nalgebra::Vector4;
use proptest::prelude::*;
use quadspec::closed_form::{QuadCommand, hover_power};
use quadspec::dynamics::{Model, ModelOptions, Plant};
use quadspec::frame::{Frame, Geometry};
use quadspec::integrate::Integrator;
use quadspec::kernel;
use quadspec::mixer::Mixer;
use quadspec::params::Params;
use quadspec::run::Engine;
use quadspec::scenario::{ScenarioKind, SimConfig};

/// The crate's hover power: the mixer's hover command through the plant.
fn crate_hover_power<const R: usize>(frame: Frame, p: &Params) -> (f64, f64) {
    let g = valid(frame.geometry::<R>(p.arm_length), "preset");
    let mixer = valid(Mixer::new(&g, p), "mixer");
    let plant = Plant::new(*p, &g, ModelOptions::PAPER);
    (
        plant.power(&mixer.hover().map(f64::sqrt)),
        mixer.condition_number(),
    )
}

/// Checks a hover power against n K_h (m g/(n K_f))^{3/2}, to 64 ε κ relative (the
/// hover command carries the mixer's round-off, √ and cube add a few ε).
pub fn check_hover_power(p: &Params, rotors: usize, power: f64, kappa: f64) -> Result<(), String> {
    let want = hover_power(p, rotors);
    let tol = 64.0 * f64::EPSILON * kappa * want;
    if (power - want).abs() <= tol {
        Ok(())
    } else {
        Err(format!("hover power {power} W, formula {want} W"))
    }
}

/// A quad's plant and mixer.
pub struct Quad4 {
    /// Plant.
    pub plant: Plant<4>,
    /// Mixer.
    pub mixer: Mixer<4>,
}

impl Quad4 {
    fn new(p: &Params, g: &Geometry<4>) -> Self {
        Quad4 {
            plant: Plant::new(*p, g, ModelOptions::PAPER),
            mixer: valid(Mixer::new(g, p), "mixer"),
        }
    }
    fn preset(p: &Params, frame: Frame) -> Self {
        Quad4::new(p, &valid(frame.geometry::<4>(p.arm_length), "quad"))
    }
    fn power(&self, u: &Vector4<f64>) -> f64 {
        self.plant.power(&self.mixer.mix(u, true).speeds())
    }
}

/// The command of relative size x = A/w_0 at angle α about hover.
fn command(p: &Params, x: f64, alpha: f64) -> Vector4<f64> {
    let w0 = p.weight() / (4.0 * p.kf);
    let m = x * w0 * 2.0 * p.arm_length * p.kf;
    Vector4::new(p.weight(), m * alpha.cos(), m * alpha.sin(), 0.0)
}

/// Round-off of a power difference: each power carries ≈ 16 ε κ relative error of
/// 4 K_h w_0^{3/2}; 256 ε K_h w_0^{3/2} bounds the difference.
fn power_round_off(p: &Params) -> f64 {
    let w0 = p.weight() / (4.0 * p.kf);
    256.0 * f64::EPSILON * p.kh * w0.powf(1.5)
}

/// Checks P_+ − P_x against its fourth-order closed form within the sixth-order bound.
pub fn check_fourth_order(
    p: &Params,
    plus: &Quad4,
    cross: &Quad4,
    x: f64,
    alpha: f64,
) -> Result<(), String> {
    let u = command(p, x, alpha);
    let d = plus.power(&u) - cross.power(&u);
    let cf = QuadCommand::new(p, u[0], u[1], u[2]).map_err(|e| e.to_string())?;
    let d4 = cf.power_difference_fourth_order();
    let w0 = cf.w0();
    // The closed form is (3/128) K_h w_0^{3/2} x⁴ cos 4α.
    let direct = 3.0 / 128.0 * p.kh * w0.powf(1.5) * x.powi(4) * (4.0 * alpha).cos();
    if (d4 - direct).abs() > 1e-9 * direct.abs() + power_round_off(p) {
        return Err(format!(
            "closed form {d4:e} disagrees with its cos 4α form {direct:e}"
        ));
    }
    let bound = 0.1 * p.kh * w0.powf(1.5) * x.powi(6) + power_round_off(p);
    if (d - d4).abs() > bound {
        return Err(format!(
            "P+ − Px = {d:e} W, fourth-order term {d4:e} W: remainder above {bound:e} W (x = {x}, α = {alpha})"
        ));
    }
    // Second order agrees: both powers exceed hover by the same (3/4) K_h w_0^{−1/2} A²
    // up to fourth order (coefficient (3/64) per pair offset⁴, ≤ 4 offsets ≤ x w_0).
    let dp2 = cf.power_change_second_order();
    let hover = hover_power(p, 4);
    for (name, q) in [("plus", plus), ("cross", cross)] {
        let change = q.power(&u) - hover;
        let tol4 = 4.0 * 3.0 / 64.0 * p.kh * w0.powf(1.5) * x.powi(4) * 1.1 + power_round_off(p);
        if (change - dp2).abs() > tol4 {
            return Err(format!(
                "{name}: power change {change:e} W, second order {dp2:e} W"
            ));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn hover_power_is_the_closed_form_for_every_preset(p in strategies::params()) {
        for frame in Frame::ALL {
            let (power, kappa) = match frame.rotor_count() {
                4 => crate_hover_power::<4>(frame, &p),
                6 => crate_hover_power::<6>(frame, &p),
                _ => crate_hover_power::<8>(frame, &p),
            };
            check_hover_power(&p, frame.rotor_count(), power, kappa).map_err(|e| TestCaseError::fail(format!("{frame}: {e}")))?;
        }
        let (plus, _) = crate_hover_power::<4>(Frame::Plus, &p);
        let (cross, _) = crate_hover_power::<4>(Frame::Cross, &p);
        prop_assert!((plus - cross).abs() <= 64.0 * f64::EPSILON * plus, "plus {plus} W, cross {cross} W");
    }

    #[test]
    fn plus_and_cross_power_agree_to_second_order(p in strategies::params(), x in 0.01..0.2f64, alpha in 0.0..std::f64::consts::TAU) {
        let (plus, cross) = (Quad4::preset(&p, Frame::Plus), Quad4::preset(&p, Frame::Cross));
        check_fourth_order(&p, &plus, &cross, x, alpha).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn halving_the_command_divides_the_power_difference_by_16(p in strategies::params(), x in 0.02..0.2f64, k in 0..8usize) {
        // Along the body axes and the diagonals |cos 4α| = 1: the fourth-order term is
        // largest there, and D(x)/D(x/2) = 16 (1 + r x²)/(1 + r x²/4), |r| ≤ 0.44 (the
        // x⁶/x⁴ coefficient ratio for these directions), so within 16 (1 ± 0.5 x²).
        let alpha = k as f64 * std::f64::consts::FRAC_PI_4;
        let (plus, cross) = (Quad4::preset(&p, Frame::Plus), Quad4::preset(&p, Frame::Cross));
        let d = |x: f64| { let u = command(&p, x, alpha); plus.power(&u) - cross.power(&u) };
        let (full, half) = (d(x), d(x / 2.0));
        let ratio = full / half;
        let tol = 0.5 * x * x + 4.0 * power_round_off(&p) / half.abs();
        prop_assert!((ratio / 16.0 - 1.0).abs() <= tol, "D(x)/D(x/2) = {ratio} (x = {x}, α = {alpha})");
        // Plus takes more power than cross along the body axes, less along the diagonals.
        prop_assert!(if k % 2 == 0 { full > 0.0 } else { full < 0.0 }, "sign of {full:e} at α = {alpha}");
    }
}

fn frame_and_integrator() -> impl Strategy<Value = (Frame, Integrator, Model)> {
    (
        prop::sample::select(Frame::ALL.to_vec()),
        prop::sample::select(Integrator::ALL.to_vec()),
        prop::sample::select(Model::ALL.to_vec()),
    )
}

proptest! {
    #![proptest_config(cases(12))]

    #[test]
    fn hover_energy_is_hover_power_times_time(p in strategies::params(), (frame, integrator, model) in frame_and_integrator(), duration in 0.2..2.0f64, dt_fraction in 0.1..1.0f64) {
        // The hover is an equilibrium, but round-off seeds every mode, and explicit
        // Euler grows the body-rate mode ω̇ = −(k_d/I) ω once h > 2 I/k_d (RK4 once
        // h > 2.78 I/k_d): beyond that the run leaves the hover it is meant to hold. The
        // law is one of the flown equilibrium, so the step is drawn below half the
        // tightest bound, I/k_d over the three axes (and below 10 ms).
        let g = &p.gains;
        let rate_time = [g.roll.kd, g.pitch.kd, g.yaw.kd]
            .iter()
            .zip(p.inertia)
            .map(|(kd, i)| i / kd)
            .fold(f64::INFINITY, f64::min);
        let dt = dt_fraction * rate_time.min(1e-2);
        let mut cfg = SimConfig::new(frame, model, ScenarioKind::Hover);
        cfg.params = p;
        cfg.integrator = integrator;
        cfg.duration = duration;
        cfg.dt = dt;
        let want = hover_power(&p, frame.rotor_count()) * duration;
        // Both engines (the kernel flies the quadrotors with RK4 among these).
        for engine in Engine::ALL {
            let s = kernel::simulate_any(&cfg, engine, None).map_err(|e| TestCaseError::fail(e.to_string()))?;
            // Constant power integrated over ≤ 2000 steps: relative round-off ≤ 2000 ε·few;
            // 1e−10 leaves a wide margin and is far below the 1e−3 any drift would give.
            prop_assert!((s.energy_j - want).abs() <= 1e-10 * want, "{frame} {integrator} {}: {} J vs {want} J", s.engine, s.energy_j);
            prop_assert!((s.mean_power_w - hover_power(&p, frame.rotor_count())).abs() <= 1e-10 * want / duration);
        }
    }
}

/// The paper's vehicle, and mutations through the public seams.
mod mutations {
    use super::*;

    #[test]
    fn paper_hover_power_is_the_formula() {
        // The formula written out from the parameters here, not a copied number.
        let p = Params::paper_plus();
        let formula = 4.0 * p.kh * (p.mass * p.gravity / (4.0 * p.kf)).powf(1.5);
        for frame in Frame::QUADS {
            let (power, kappa) = crate_hover_power::<4>(frame, &frame.paper_params());
            assert!(
                (power - formula).abs() <= 64.0 * f64::EPSILON * kappa * formula,
                "{frame}: {power} vs {formula}"
            );
            assert!(check_hover_power(&p, 4, power, kappa).is_ok());
        }
        eprintln!("paper hover power: {formula:.2} W");
    }

    #[test]
    fn a_wrong_power_law_or_a_wrong_arm_is_caught() {
        let p = Params::paper_plus();
        let g = valid(Frame::Plus.geometry::<4>(p.arm_length), "plus");
        let mixer = valid(Mixer::new(&g, &p), "mixer");
        let speeds = mixer.hover().map(f64::sqrt);
        // Power with Ω² instead of Ω³ (Eq 17's torque law mistaken for Eq 47).
        let squared = p.kh * speeds.map(|w| w * w).sum();
        assert!(check_hover_power(&p, 4, squared, 1.0).is_err());
        // A cross frame with its arm 1 % long: the second-order terms no longer cancel.
        let plus = Quad4::preset(&p, Frame::Plus);
        let cross = Quad4::preset(&p, Frame::Cross);
        assert!(check_fourth_order(&p, &plus, &cross, 0.1, 0.3).is_ok());
        let long = Quad4::new(
            &p,
            &valid(Frame::Cross.geometry::<4>(1.01 * p.arm_length), "long"),
        );
        assert!(check_fourth_order(&p, &plus, &long, 0.1, 0.3).is_err());
    }
}

//! Suite 6: conventions. Each sign of `docs/model.md` (frames, angles, rotors) pinned, for random valid parameters,
//! both quads and both models:
//! - a positive roll moment lowers the right side (body −y), positive pitch lowers the
//!   nose, positive yaw turns the nose left; thrust pushes up, gravity pulls down;
//! - a clockwise rotor (seen from above) gives a +z hub torque, a counter-clockwise one
//!   −z; Ω_r counts clockwise rotors negative, Ω_r = −Ω1 + Ω2 − Ω3 + Ω4 for the quads;
//! - the rotor table of `docs/model.md` (rotor 1 front or front-right, numbering clockwise);
//! - the gyroscopic moment −ω × (J_r Ω_r e_z) and the Eq 9 term −J_r Ω_r e_z enter with
//!   the documented signs; η̇ = T(φ, θ) ω with T's corrected third row;
//! - a positive angle error gives a positive moment command.

use crate::harness::{OpenLoop, run};
use crate::strategies::{self, cases, valid};
use nalgebra::{SVector, Vector3, Vector4};
use proptest::prelude::*;
use quadspec::controller::{Controller, ControllerOptions};
use quadspec::dynamics::{Model, ModelOptions, Plant, State};
use quadspec::frame::{Frame, Geometry, Rotor, Spin};
use quadspec::integrate::rk4;
use quadspec::mixer::Mixer;
use quadspec::params::Params;

/// Flies the moment `m` (N·m, body axes) at hover collective for 0.2 s from a level
/// rest and returns the final state's rotation, body rates and Euler angles.
fn fly(
    plant: &Plant<4>,
    mixer: &Mixer<4>,
    m: Vector3<f64>,
) -> (nalgebra::Matrix3<f64>, Vector3<f64>, Vector3<f64>) {
    let weight = plant.params().weight();
    let sys = OpenLoop {
        plant,
        mixer,
        command: move |_t: f64, _x: &State<4>| Vector4::new(weight, m.x, m.y, m.z),
    };
    let x0 = State::<4>::at_rest(Vector3::zeros(), mixer.hover().map(f64::sqrt));
    let xs = run(&sys, x0, 2e-3, 100, rk4);
    let x = xs[100];
    (plant.rotation(&x), x.body_rates, plant.euler(&x))
}

/// Positive roll moment: p > 0, φ > 0, the right side (body −y) below the left.
pub fn check_roll(plant: &Plant<4>, mixer: &Mixer<4>, moment: f64) -> Result<(), String> {
    let (r, w, e) = fly(plant, mixer, Vector3::new(moment, 0.0, 0.0));
    let right = r * Vector3::new(0.0, -1.0, 0.0);
    if w.x > 0.0 && e.x > 0.0 && right.z < 0.0 {
        Ok(())
    } else {
        Err(format!(
            "roll: p = {}, φ = {}, right side z = {}",
            w.x, e.x, right.z
        ))
    }
}

/// Positive pitch moment: q > 0, θ > 0, the nose (body +x) down.
pub fn check_pitch(plant: &Plant<4>, mixer: &Mixer<4>, moment: f64) -> Result<(), String> {
    let (r, w, e) = fly(plant, mixer, Vector3::new(0.0, moment, 0.0));
    let nose = r * Vector3::x();
    if w.y > 0.0 && e.y > 0.0 && nose.z < 0.0 {
        Ok(())
    } else {
        Err(format!(
            "pitch: q = {}, θ = {}, nose z = {}",
            w.y, e.y, nose.z
        ))
    }
}

/// Positive yaw moment: r > 0, ψ > 0, the nose turned left (world +y at ψ = 0).
pub fn check_yaw(plant: &Plant<4>, mixer: &Mixer<4>, moment: f64) -> Result<(), String> {
    let (r, w, e) = fly(plant, mixer, Vector3::new(0.0, 0.0, moment));
    let nose = r * Vector3::x();
    if w.z > 0.0 && e.z > 0.0 && nose.y > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "yaw: r = {}, ψ = {}, nose y = {}",
            w.z, e.z, nose.y
        ))
    }
}

/// One rotor at speed Ω, the others stopped: hub torque +K_h Ω² for clockwise, −K_h Ω²
/// for counter-clockwise; Ω_r = −Ω for clockwise, +Ω for counter-clockwise.
pub fn check_spin_signs<const R: usize>(
    geometry: &Geometry<R>,
    plant: &Plant<R>,
    omega: f64,
) -> Result<(), String> {
    let kh = plant.params().kh;
    for (i, rotor) in geometry.rotors().iter().enumerate() {
        let mut speeds = SVector::<f64, R>::zeros();
        speeds[i] = omega;
        let (torque, omega_r) = (plant.wrench(&speeds)[3], plant.omega_r(&speeds));
        let (want_torque, want_r) = match rotor.spin {
            Spin::Clockwise => (kh * omega * omega, -omega),
            Spin::CounterClockwise => (-kh * omega * omega, omega),
        };
        // Single products: exact up to one rounding each.
        if (torque - want_torque).abs() > 4.0 * f64::EPSILON * want_torque.abs()
            || omega_r != want_r
        {
            return Err(format!(
                "rotor {} ({:?}): hub torque {torque}, Ω_r {omega_r}",
                i + 1,
                rotor.spin
            ));
        }
    }
    Ok(())
}

fn setup(p: &Params, frame: Frame, model: Model) -> (Geometry<4>, Plant<4>, Mixer<4>) {
    let g = valid(frame.geometry::<4>(p.arm_length), "quad");
    let plant = Plant::new(*p, &g, ModelOptions::defaults(model));
    let mixer = valid(Mixer::new(&g, p), "mixer");
    (g, plant, mixer)
}

proptest! {
    #![proptest_config(cases(16))]

    #[test]
    fn moment_signs_roll_lowers_right_pitch_lowers_nose_yaw_turns_left(p in strategies::params(), frame in strategies::quad(), model in prop::sample::select(Model::ALL.to_vec()), angle in 0.05..0.5f64) {
        // Gyroscopic term off: with the paper's large J_r it precesses (p, q) within the
        // 0.2 s (its own sign is pinned below); the moment's sign is what is checked here.
        let (g, _, mixer) = setup(&p, frame, model);
        let plant = Plant::new(p, &g, ModelOptions { gyroscopic: false, ..ModelOptions::defaults(model) });
        for (k, (axis, check)) in [(Vector3::x(), check_roll as fn(&Plant<4>, &Mixer<4>, f64) -> Result<(), String>), (Vector3::y(), check_pitch), (Vector3::z(), check_yaw)].into_iter().enumerate() {
            // The moment that turns the body by about `angle` in the 0.2 s of `fly`
            // (m = 2 angle I / t²), inside the motor limits.
            let m = (2.0 * angle * p.inertia[k] / 0.04).min(0.9 * strategies::largest_inside(&mixer, p.weight(), &axis));
            check(&plant, &mixer, m).map_err(|e| TestCaseError::fail(format!("{frame} {model:?}: {e}")))?;
        }
    }

    #[test]
    fn clockwise_rotors_push_the_body_plus_z_and_count_negative_in_omega_r(p in strategies::params(), omega in 1.0..2000.0f64) {
        for frame in Frame::QUADS {
            let (g, plant, _) = setup(&p, frame, Model::Reference);
            check_spin_signs(&g, &plant, omega).map_err(TestCaseError::fail)?;
        }
        let g6 = valid(Frame::HexaX.geometry::<6>(p.arm_length), "hexa");
        check_spin_signs(&g6, &Plant::new(p, &g6, ModelOptions::PAPER), omega).map_err(TestCaseError::fail)?;
        prop_assert_eq!(Spin::Clockwise.sign(), -1.0);
    }

    #[test]
    fn quad_omega_r_is_minus_1_plus_2_minus_3_plus_4(p in strategies::params(), frame in strategies::quad(), w in prop::array::uniform4(0.0..2000.0f64)) {
        let (_, plant, _) = setup(&p, frame, Model::Paper);
        let s = SVector::from(w);
        // Equal up to the summation order (a few roundings).
        let d = plant.omega_r(&s) - (-w[0] + w[1] - w[2] + w[3]);
        prop_assert!(d.abs() <= 4.0 * f64::EPSILON * s.sum(), "{d:e}");
    }

    #[test]
    fn thrust_pushes_up_and_gravity_pulls_down(p in strategies::params(), frame in strategies::quad(), model in prop::sample::select(Model::ALL.to_vec()), over in 1.01..1.5f64) {
        let (_, plant, mixer) = setup(&p, frame, model);
        let x = State::<4>::at_rest(Vector3::zeros(), SVector::zeros());
        let up = plant.rigid_body(&x, &mixer.hover().map(|w| (over * w).sqrt()), &SVector::zeros());
        prop_assert!(up.velocity.z > 0.0, "z̈ = {}", up.velocity.z);
        let fall = plant.rigid_body(&x, &SVector::zeros(), &SVector::zeros());
        prop_assert_eq!(fall.velocity, Vector3::new(0.0, 0.0, -p.gravity));
    }

    #[test]
    fn gyroscopic_and_eq9_terms_have_the_spec_signs(p in strategies::params(), model in prop::sample::select(Model::ALL.to_vec()), pq in prop::array::uniform2(-3.0..3.0f64), omega in 100.0..800.0f64) {
        // Counter-clockwise rotors only (2 and 4 of the plus frame, equal speeds): no roll
        // or pitch moment, Ω_r = 2Ω > 0.
        let g = valid(Frame::Plus.geometry::<4>(p.arm_length), "plus");
        let speeds = SVector::<f64, 4>::new(0.0, omega, 0.0, omega);
        let [ix, iy, iz] = p.inertia;
        let mut x = State::<4>::at_rest(Vector3::zeros(), speeds);
        x.body_rates = Vector3::new(pq[0], pq[1], 0.0);
        let omega_r = 2.0 * omega;
        let yaw = -2.0 * p.kh * omega * omega;
        for (gyro, c9) in [(false, false), (true, false), (false, true)] {
            let opts = ModelOptions { gyroscopic: gyro, c9, ..ModelOptions::defaults(model) };
            let d = Plant::new(p, &g, opts).rigid_body(&x, &speeds, &SVector::zeros());
            let (pp, qq) = (pq[0], pq[1]);
            // docs/model.md: ṗ = [q r (I_y − I_z) − J_r q Ω_r + u2]/I_x, q̇ = [p r (I_z − I_x) + J_r p Ω_r + u3]/I_y,
            // ṙ = [p q (I_x − I_y) + u4 − c9 J_r Ω_r]/I_z, here with r = 0, u2 = u3 = 0.
            let g_on = if gyro { 1.0 } else { 0.0 };
            let c = if c9 { 1.0 } else { 0.0 };
            let want = Vector3::new(-g_on * p.jr * qq * omega_r / ix, g_on * p.jr * pp * omega_r / iy, (pp * qq * (ix - iy) + yaw - c * p.jr * omega_r) / iz);
            let tol = 1e-12 * (want.amax() + p.jr * omega_r / ix.min(iy).min(iz) + 1.0);
            prop_assert!((d.body_rates - want).amax() <= tol, "gyro {gyro}, c9 {c9}: {:?} vs {want:?}", d.body_rates);
        }
    }

    #[test]
    fn euler_rates_use_the_corrected_t_matrix(p in strategies::params(), phi in -1.2..1.2f64, theta in -1.2..1.2f64, w in prop::array::uniform3(-3.0..3.0f64)) {
        let g = valid(Frame::Plus.geometry::<4>(p.arm_length), "plus");
        let opts = ModelOptions { exact_euler_rates: true, ..ModelOptions::PAPER };
        let mut x = State::<4>::at_rest(Vector3::new(phi, theta, 0.3), SVector::zeros());
        x.body_rates = Vector3::from(w);
        let d = Plant::new(p, &g, opts).rigid_body(&x, &SVector::zeros(), &SVector::zeros());
        let (sf, cf, ct, tt) = (phi.sin(), phi.cos(), theta.cos(), theta.tan());
        let want = Vector3::new(w[0] + sf * tt * w[1] + cf * tt * w[2], cf * w[1] - sf * w[2], (sf * w[1] + cf * w[2]) / ct);
        prop_assert!((d.euler - want).amax() <= 1e-13 * (1.0 + want.amax()), "{:?} vs {want:?}", d.euler);
    }

    #[test]
    fn positive_angle_error_gives_positive_moment(p in strategies::params(), e in prop::array::uniform3(0.01..1.0f64), k in 0..3usize) {
        let c = valid(Controller::new(&p, ControllerOptions::default()), "controller");
        let mut sp = Vector3::zeros();
        sp[k] = e[k];
        let z = Vector3::zeros();
        let out = c.attitude(&sp, &z, &z, &z, &z);
        for j in 0..3 {
            if j == k { prop_assert!(out.moments[j] > 0.0); } else { prop_assert_eq!(out.moments[j], 0.0); }
        }
    }
}

#[test]
fn rotor_table_of_spec_section_2() {
    let l = 0.3;
    let a = l / 2f64.sqrt();
    let (cw, ccw) = (Spin::Clockwise, Spin::CounterClockwise);
    let plus = [(l, 0.0, cw), (0.0, -l, ccw), (-l, 0.0, cw), (0.0, l, ccw)];
    let cross = [(a, -a, cw), (-a, -a, ccw), (-a, a, cw), (a, a, ccw)];
    for (frame, table) in [(Frame::Plus, plus), (Frame::Cross, cross)] {
        let g = valid(frame.geometry::<4>(l), "quad");
        for (r, (x, y, s)) in g.rotors().iter().zip(table) {
            assert!(
                (r.x - x).abs() <= 1e-15 && (r.y - y).abs() <= 1e-15 && r.spin == s,
                "{frame}: {r:?} vs ({x}, {y}, {s:?})"
            );
        }
    }
}

/// Mutations through the public seams.
mod mutations {
    use super::*;

    fn mirrored(g: &Geometry<4>) -> Geometry<4> {
        let r = g.rotors().map(|r| Rotor { y: -r.y, ..r });
        valid(Geometry::new("mirrored", r), "mirror")
    }

    #[test]
    fn a_mirrored_frame_or_flipped_spins_break_the_sign_checks() {
        let p = Params::paper_plus();
        let (g, plant, mixer) = setup(&p, Frame::Plus, Model::Paper);
        assert!(
            check_roll(&plant, &mixer, 0.05).is_ok()
                && check_pitch(&plant, &mixer, 0.05).is_ok()
                && check_yaw(&plant, &mixer, 0.01).is_ok()
        );
        assert!(check_spin_signs(&g, &plant, 400.0).is_ok());
        // The plant flies a frame mirrored left–right (y → −y) with the true mixer: roll
        // goes the wrong way.
        let wrong = Plant::new(p, &mirrored(&g), ModelOptions::PAPER);
        assert!(check_roll(&wrong, &mixer, 0.05).is_err());
        // Spins flipped in the plant (hub torque and Ω_r of the wrong sign).
        let flipped = g.rotors().map(|r| Rotor {
            spin: if r.spin == Spin::Clockwise {
                Spin::CounterClockwise
            } else {
                Spin::Clockwise
            },
            ..r
        });
        let fg = valid(Geometry::new("flipped", flipped), "flipped");
        let fplant = Plant::new(p, &fg, ModelOptions::PAPER);
        assert!(check_spin_signs(&g, &fplant, 400.0).is_err());
        assert!(check_yaw(&fplant, &mixer, 0.01).is_err());
    }
}

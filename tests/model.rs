//! The model's basic laws: hover is an equilibrium, the documented signs of
//! roll, pitch and yaw, and RK4 against a closed-form solution.

use nalgebra::Vector3;
use quadspec::closed_loop::ClosedLoop;
use quadspec::controller::{CollectiveTrim, Controller, ControllerOptions};
use quadspec::dynamics::{DragLaw, Model, ModelOptions, Plant, State};
use quadspec::frame::Frame;
use quadspec::integrate::{Integrator, Stepper, System};
use quadspec::mixer::Mixer;
use quadspec::run::{PerRotorCount, for_rotor_count};
use quadspec::scenario::{ScenarioKind, SimConfig, build};

/// The largest |component| of a derivative, leaving out the energy (the power is not
/// zero at hover).
fn max_rate<const R: usize>(d: &State<R>) -> f64 {
    let mut m: f64 = 0.0;
    d.for_each_component(|field, _, v| {
        if field != "energy" {
            m = m.max(v.abs());
        }
    });
    m
}

/// The largest rate of the hover trim's derivative, at the frame's rotor count.
struct HoverResidual(Frame, Model);

impl PerRotorCount for HoverResidual {
    type Output = f64;
    fn call<const R: usize>(self) -> quadspec::Result<f64> {
        let cfg = SimConfig::new(self.0, self.1, ScenarioKind::Hover);
        let (sys, x0) = build::<R>(&cfg)?;
        Ok(max_rate(&sys.derivative(0.0, &x0)))
    }
}

#[test]
fn hover_trim_is_an_equilibrium_in_every_frame_and_model() {
    for frame in Frame::ALL {
        for model in Model::ALL {
            let r = for_rotor_count(frame.rotor_count(), HoverResidual(frame, model))
                .expect("hover builds");
            // Round-off: Σ K_f (√w)² − m g is a few ulps of g ≈ 10 m/s².
            assert!(r < 1e-12, "{frame} {model}: |ẋ| = {r:e}");
        }
    }
}

/// World position of the body point `p` after a closed-loop step towards `setpoint`.
fn point_after_step(
    frame: Frame,
    model: Model,
    setpoint: Vector3<f64>,
    p: Vector3<f64>,
) -> Vector3<f64> {
    let cfg = SimConfig::new(frame, model, ScenarioKind::Hover);
    let (mut sys, mut x) = build::<4>(&cfg).expect("builds");
    sys.set_setpoint(setpoint);
    let mut stepper = Stepper::new(Integrator::Rk4);
    for i in 0..300 {
        x = stepper
            .step(&sys, i as f64 * 1e-3, &x, 1e-3)
            .expect("steps");
    }
    sys.plant().rotation(&x) * p
}

#[test]
fn a_roll_command_lowers_the_right_side() {
    let l = 0.3;
    for frame in Frame::QUADS {
        for model in Model::ALL {
            let right = point_after_step(
                frame,
                model,
                Vector3::new(0.2, 0.0, 0.0),
                Vector3::new(0.0, -l, 0.0),
            );
            assert!(
                right.z < -1e-4,
                "{frame} {model}: right side at z = {}",
                right.z
            );
        }
    }
}

#[test]
fn a_pitch_command_lowers_the_nose() {
    for frame in Frame::QUADS {
        for model in Model::ALL {
            let nose = point_after_step(
                frame,
                model,
                Vector3::new(0.0, 0.2, 0.0),
                Vector3::new(0.3, 0.0, 0.0),
            );
            assert!(nose.z < -1e-4, "{frame} {model}: nose at z = {}", nose.z);
        }
    }
}

#[test]
fn a_yaw_command_turns_the_nose_left() {
    for frame in Frame::QUADS {
        for model in Model::ALL {
            let nose = point_after_step(
                frame,
                model,
                Vector3::new(0.0, 0.0, 0.2),
                Vector3::new(0.3, 0.0, 0.0),
            );
            // Left is +y in the world frame at yaw 0.
            assert!(nose.y > 1e-6, "{frame} {model}: nose at y = {}", nose.y);
        }
    }
}

#[test]
fn rk4_matches_vertical_motion_with_linear_drag_to_dt4() {
    // Level attitude, collective 1.2 m g, linear drag: m ż' = u1 − m g − K_dz ż, so
    // ż = v∞ (1 − e^{−t/τ}), z = v∞ (t − τ (1 − e^{−t/τ})), τ = m/K_dz,
    // v∞ = (u1 − m g)/K_dz.
    let frame = Frame::Plus;
    let params = frame.paper_params();
    let geometry = frame.geometry::<4>(params.arm_length).expect("geometry");
    let mixer = Mixer::new(&geometry, &params).expect("mixer");
    let options = ModelOptions {
        drag: DragLaw::Linear,
        ..ModelOptions::defaults(Model::Paper)
    };
    let plant = Plant::new(params, &geometry, options);
    let controller = Controller::new(&params, ControllerOptions::default()).expect("controller");
    let u1 = 1.2 * params.weight();
    let trim = CollectiveTrim {
        u1,
        vertical: u1,
        z_ref: 0.0,
    };
    let sys = ClosedLoop::new(plant, mixer.clone(), controller, Vector3::zeros(), trim);
    let tau = params.mass / params.drag[2];
    let v_inf = (u1 - params.weight()) / params.drag[2];
    let t_end = 5.0;
    let z_exact = v_inf * (t_end - tau * (1.0 - (-t_end / tau).exp()));
    let run = |dt: f64| {
        let speeds = mixer.hover().map(f64::sqrt);
        let mut x = State::<4>::at_rest(Vector3::zeros(), speeds);
        let mut stepper = Stepper::new(Integrator::Rk4);
        let n = (t_end / dt).round() as usize;
        for i in 0..n {
            x = stepper.step(&sys, i as f64 * dt, &x, dt).expect("steps");
        }
        (x.position.z - z_exact).abs()
    };
    for dt in [0.05, 0.1] {
        // RK4 on ẏ = −y/τ: local error (dt/τ)⁵/120 of the transient, so the global
        // error of z is at most about v∞ t_end (dt/τ)⁴/120; allow a factor 10.
        let bound = 10.0 * v_inf * t_end * (dt / tau).powi(4) / 120.0;
        let err = run(dt);
        assert!(err < bound, "dt = {dt}: error {err:e} above {bound:e}");
    }
    // And the error really is fourth order: halving dt divides it by about 16.
    let ratio = run(0.1) / run(0.05);
    assert!((12.0..20.0).contains(&ratio), "error ratio {ratio}");
}

/// The summary's step response of a roll step from level is that of the roll angle
/// (for a roll step the commanded-axis angle is φ while θ and ψ stay 0), folded from
/// the recorded trajectory by the metrics' own tracker; a held attitude has none.
#[test]
fn the_summary_step_response_is_the_roll_angle_of_a_roll_step() {
    use quadspec::response::StepTracker;
    use quadspec::run::Trajectory;
    // The default 10 s: the paper model's roll rises through 90 % after about 6 s.
    let cfg = SimConfig::new(Frame::Plus, Model::Paper, ScenarioKind::Roll45);
    let mut traj = Trajectory::<4>::every(1);
    let summary = quadspec::scenario::simulate::<4>(&cfg, &mut traj).expect("runs");
    let step = 45f64.to_radians();
    let mut tracker = StepTracker::new();
    for s in &traj.samples {
        tracker.push(s.t, s.outputs.euler.x / step);
    }
    let want = tracker.metrics().expect("samples");
    let got = summary.setup.step_response.expect("a step scenario");
    // The commanded-axis angle and φ agree to round-off while θ and ψ are ~1e-6 rad:
    // the metrics agree to that order.
    assert!((got.step_deg - 45.0).abs() < 1e-9);
    assert!((got.metrics.overshoot_pct - want.overshoot_pct).abs() < 1e-6);
    assert!((got.metrics.final_error_pct - want.final_error_pct).abs() < 1e-6);
    let (a, b) = (
        got.metrics.rise_time_s.expect("rises"),
        want.rise_time_s.expect("rises"),
    );
    assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    assert!((got.metrics.settling_time_s - want.settling_time_s).abs() < 1e-6);
    // The scenarios that hold their set-point report no step, whatever their trimmed
    // attitude (the forward flights' is tilted, and along the diagonal yawed too).
    for scenario in [
        ScenarioKind::Hover,
        ScenarioKind::Forward,
        ScenarioKind::ForwardDiag,
    ] {
        for model in Model::ALL {
            let mut cfg = SimConfig::new(Frame::Plus, model, scenario);
            cfg.duration = 0.05;
            let held = quadspec::scenario::simulate::<4>(&cfg, &mut ()).expect("runs");
            assert_eq!(held.setup.step_response, None, "{model} {scenario:?}");
        }
    }
}

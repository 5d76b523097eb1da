//! Suite 5: integrator accuracy.
//!
//! Laws:
//! - Order: on a nonlinear closed-loop run (45° attitude steps, gyroscopic term on,
//!   limits off so that the right-hand side is smooth), the RK4 global error against a
//!   Dormand–Prince reference at 1e−13 tolerance falls with a fitted log–log slope in
//!   [3.7, 4.3] over a dt ladder; explicit Euler's in [0.9, 1.1].
//! - Vertical motion with linear drag matches [`VerticalDrag`] to RK4's own error bound
//!   (t/τ)(h/τ)⁴/120 relative, in both models.
//! - Torque-free rotation of an axisymmetric body (reference model) matches
//!   [`AxisymmetricSpin`]: the body rates turn at the body precession rate
//!   λ = (I_z − I_t) r / I_t, the symmetry axis turns about L at |L|/I_t, and kinetic
//!   energy and world angular momentum are conserved, each to RK4's error bound
//!   C t Ω⁵ h⁴ for the largest rate Ω involved.
//! - The quaternion stays unit to round-off (4 ε) in every reference-model run.
//! - Hover stays hover for 60 s (both quads, both models, RK4 at 1 ms).

use crate::harness::{Hold, log_slope, mechanical_distance, run};
use crate::strategies::{self, cases, valid};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;
use quadspec::closed_form::{AxisymmetricSpin, VerticalDrag};
use quadspec::closed_loop::ClosedLoop;
use quadspec::dynamics::{DragLaw, Model, ModelOptions, Plant, State, rotation_from_quaternion};
use quadspec::frame::Frame;
use quadspec::integrate::{Dopri5Stats, System, Tolerances, dopri5, euler, rk4};
use quadspec::mixer::Mixer;
use quadspec::params::Params;
use quadspec::scenario::{ScenarioKind, SimConfig, Trajectory, build, simulate};

/// One fixed-step method, as a function (so a test can pass a mutated one).
pub type Step<S> = fn(&S, f64, &<S as System>::State, f64) -> <S as System>::State;

/// Sample interval of the error measure, s: every ladder step divides it.
const SAMPLE: f64 = 0.064;

/// Global errors of `step` over the ladder `hs`: the largest distance to `reference`
/// (the states at k·[`SAMPLE`], k = 0..) over the samples up to `t_end`. The maximum over
/// the run, not the end state alone: a damped run forgets its early errors, and its end
/// error then falls faster than hᵖ before the asymptotic range.
pub fn ladder_errors<const R: usize, S: System<State = State<R>>>(
    sys: &S,
    x0: &State<R>,
    t_end: f64,
    hs: &[f64],
    step: Step<S>,
    reference: &[State<R>],
) -> Vec<f64> {
    hs.iter()
        .map(|&h| {
            let n = (t_end / h).round() as usize;
            let stride = (SAMPLE / h).round() as usize;
            let xs = run(sys, *x0, h, n, step);
            reference
                .iter()
                .enumerate()
                .map(|(k, r)| {
                    let d = mechanical_distance(&xs[k * stride], r);
                    if d.is_nan() { f64::INFINITY } else { d }
                })
                .fold(0.0, f64::max)
        })
        .collect()
}

/// The closed loop of a step scenario with the gyroscopic term on and limits off, over
/// `t_end`, and its Dormand–Prince reference end state.
fn step_scenario(
    frame: Frame,
    model: Model,
    scenario: ScenarioKind,
    t_end: f64,
) -> (ClosedLoop<4>, State<4>, Vec<State<4>>) {
    let mut cfg = SimConfig::new(frame, model, scenario);
    cfg.model.limits = false;
    cfg.model.gyroscopic = true;
    let (sys, x0) = valid(build::<4>(&cfg), "scenario");
    let mut stats = Dopri5Stats::default();
    let tol = Tolerances {
        atol: 1e-13,
        rtol: 1e-13,
    };
    let mut reference = vec![x0];
    let (mut x, mut h) = (x0, None);
    for k in 0..(t_end / SAMPLE).round() as usize {
        let (xn, hn) = valid(
            dopri5(
                &sys,
                k as f64 * SAMPLE,
                &x,
                (k + 1) as f64 * SAMPLE,
                h,
                tol,
                &mut stats,
            ),
            "reference",
        );
        (x, h) = (xn, Some(hn));
        reference.push(x);
    }
    (sys, x0, reference)
}

/// Checks that the fitted order of `step` on the ladder lies in `range`.
pub fn check_order<const R: usize, S: System<State = State<R>>>(
    sys: &S,
    x0: &State<R>,
    t_end: f64,
    hs: &[f64],
    step: Step<S>,
    reference: &[State<R>],
    range: std::ops::RangeInclusive<f64>,
) -> Result<f64, String> {
    let errs = ladder_errors(sys, x0, t_end, hs, step, reference);
    // The reference (tolerance 1e−13) must not limit the smallest error.
    if errs.iter().any(|&e| e < REFERENCE_FLOOR) {
        return Err(format!(
            "ladder too fine for the reference: errors {errs:?}"
        ));
    }
    let slope = log_slope(hs, &errs);
    if range.contains(&slope) {
        Ok(slope)
    } else {
        Err(format!(
            "slope {slope:.3} outside {range:?}; errors {errs:?}"
        ))
    }
}

/// Errors below this are not trusted (100 times the reference's tolerance).
const REFERENCE_FLOOR: f64 = 1e-11;

/// Duration of the order runs, s: a whole number of steps of every ladder.
const T_ORDER: f64 = 1.024;

/// RK4's ladder of the roll step (the four smallest steps of the full ladder).
const RK4_LADDER: [f64; 4] = [4e-3, 2e-3, 1e-3, 5e-4];
/// Euler's ladder: h λ from 0.14 to 0.018.
const EULER_LADDER: [f64; 4] = [2e-3, 1e-3, 5e-4, 2.5e-4];

#[test]
fn euler_is_first_order_on_the_plus_roll_step() {
    let (sys, x0, reference) =
        step_scenario(Frame::Plus, Model::Paper, ScenarioKind::Roll45, T_ORDER);
    let s4 = check_order(&sys, &x0, T_ORDER, &RK4_LADDER, rk4, &reference, 3.7..=4.3).unwrap();
    let s1 = check_order(
        &sys,
        &x0,
        T_ORDER,
        &EULER_LADDER,
        euler,
        &reference,
        0.9..=1.1,
    )
    .unwrap();
    eprintln!("plus roll45 (paper model): RK4 slope {s4:.3}, Euler slope {s1:.3}");
}

/// The full doubling ladder, 64 ms down to 0.5 ms (64 ms is unstable for the roll
/// loop, K_d/I_x ≈ 72 1/s; the fit uses the four smallest steps with errors above the
/// floor, h λ ≤ 0.29 for roll and pitch, ≤ 0.14 for yaw, K_d/I_z ≈ 8.9 1/s).
const FULL_LADDER: [f64; 8] = [64e-3, 32e-3, 16e-3, 8e-3, 4e-3, 2e-3, 1e-3, 5e-4];

/// The four consecutive ladder steps with the smallest h whose errors all lie above
/// [`REFERENCE_FLOOR`] (smallest h: deepest in the asymptotic range), and the slope
/// fitted over them.
pub fn asymptotic_slope<const R: usize, S: System<State = State<R>>>(
    sys: &S,
    x0: &State<R>,
    t_end: f64,
    step: Step<S>,
    reference: &[State<R>],
) -> Result<(f64, Vec<f64>, Vec<f64>), String> {
    let errs = ladder_errors(sys, x0, t_end, &FULL_LADDER, step, reference);
    let last = errs
        .iter()
        .rposition(|&e| e >= REFERENCE_FLOOR)
        .ok_or("every error below the floor")?;
    if last < 3 {
        return Err(format!("fewer than four errors above the floor: {errs:?}"));
    }
    let (hs, es) = (
        FULL_LADDER[last - 3..=last].to_vec(),
        errs[last - 3..=last].to_vec(),
    );
    Ok((log_slope(&hs, &es), hs, es))
}

#[test]
fn rk4_is_fourth_order_on_every_step_scenario() {
    // Every quad, model and attitude step: 16 nonlinear closed-loop runs.
    for frame in Frame::QUADS {
        for model in Model::ALL {
            for scenario in [
                ScenarioKind::Roll45,
                ScenarioKind::Pitch45,
                ScenarioKind::Yaw45,
                ScenarioKind::Diag45,
            ] {
                let (sys, x0, reference) = step_scenario(frame, model, scenario, T_ORDER);
                let (slope, hs, es) =
                    asymptotic_slope(&sys, &x0, T_ORDER, rk4, &reference).unwrap();
                eprintln!(
                    "{frame} {model:?} {scenario:?}: RK4 slope {slope:.3} over h = {hs:?} (errors {es:?})"
                );
                assert!(
                    (3.7..=4.3).contains(&slope),
                    "{frame} {model:?} {scenario:?}: slope {slope} over {hs:?}, errors {es:?}"
                );
            }
        }
    }
}

/// RK4's global error bound on ẏ = −y/τ over t with step h, relative to the decaying
/// part: (t/τ)(h/τ)⁴/120 (local error (h/τ)⁵/120 per step), times 10 for margin.
fn rk4_linear_bound(t: f64, h: f64, tau: f64) -> f64 {
    10.0 * (t / tau) * (h / tau).powi(4) / 120.0
}

proptest! {
    #![proptest_config(cases(16))]

    #[test]
    fn vertical_motion_with_linear_drag_matches_the_closed_form(p in strategies::params(), model in prop::sample::select(Model::ALL.to_vec()), thrust in 0.5..1.5f64, v0 in -5.0..5.0f64, no_drag in prop::bool::weighted(0.2)) {
        let p = if no_drag { valid(p.with(|s| s.drag[2] = 0.0), "no drag") } else { p };
        let frame = Frame::Plus;
        let g = valid(frame.geometry::<4>(p.arm_length), "plus");
        let opts = ModelOptions { drag: DragLaw::Linear, ..ModelOptions::defaults(model) };
        let plant = Plant::new(p, &g, opts);
        let u1 = thrust * p.weight();
        let speeds = SVector::<f64, 4>::repeat((u1 / (4.0 * p.kf)).sqrt());
        let sys = Hold { plant: &plant, speeds };
        let mut x0 = State::<4>::at_rest(Vector3::zeros(), speeds);
        x0.velocity.z = v0;
        let exact = valid(VerticalDrag::new(p.mass, p.gravity, p.drag[2], plant.wrench(&speeds)[0], 0.0, v0), "vertical");
        let (h, n) = (5e-3, 600);
        let xs = run(&sys, x0, h, n, rk4);
        let tau = exact.time_constant();
        for (i, x) in xs.iter().enumerate() {
            let t = i as f64 * h;
            let scale = (v0 - exact.terminal_velocity()).abs();
            let bound = if tau.is_finite() { rk4_linear_bound(t, h, tau) * scale } else { 0.0 };
            // Round-off: a few hundred ε of the largest magnitude in play (the closed form
            // cancels v_∞ against v_∞ e^{−t/τ}; v_∞ reaches ≈ 1e3 m/s for weak drag), growing
            // like √n over n steps.
            let vinf = if tau.is_finite() { exact.terminal_velocity().abs() * (1.0 + t + tau) } else { 0.0 };
            let ro = 1e-13 * (1.0 + x.position.z.abs() + x.velocity.z.abs() + vinf) * (1.0 + i as f64).sqrt();
            let (dv, dz) = ((x.velocity.z - exact.velocity(t)).abs(), (x.position.z - exact.position(t)).abs());
            prop_assert!(dv <= bound + ro, "{model:?} t = {t}: ż off by {dv:e} > {:e}", bound + ro);
            let zb = if tau.is_finite() { bound * (1.0 + tau) } else { 0.0 };
            prop_assert!(dz <= zb + ro * (1.0 + t), "{model:?} t = {t}: z off by {dz:e}");
            prop_assert!(x.position.xy().norm() == 0.0 && x.body_rates.norm() == 0.0, "left the vertical");
        }
    }
}

/// The torque-free body of a random axisymmetric vehicle.
fn spin_case() -> impl Strategy<Value = (Params, Vector3<f64>, Vector3<f64>)> {
    (
        strategies::params(),
        strategies::ranges::INERTIA,
        0.1..1.0f64,
        prop::array::uniform3(-5.0..5.0f64),
        (-1.2..1.2f64, -1.2..1.2f64, -3.1..3.1f64),
    )
        .prop_map(|(p, it, f, w, (a, b, c))| {
            let p = valid(
                p.with(|s| s.inertia = [it, it, 2.0 * f * it]),
                "axisymmetric",
            );
            (p, Vector3::from(w), Vector3::new(a, b, c))
        })
}

/// RK4's error bound for a rotation at rate Ω over t: 10 t Ω⁵ h⁴ / 120 (phase error of
/// the local (hΩ)⁵/120 term), relative.
fn rk4_rotation_bound(t: f64, h: f64, omega: f64) -> f64 {
    10.0 * t * omega.powi(5) * h.powi(4) / 120.0
}

/// Round-off floor of a conserved quantity over n steps: √n steps of 16 ε.
fn round_off_floor(n: usize) -> f64 {
    16.0 * f64::EPSILON * (1.0 + n as f64).sqrt() * 10.0
}

/// Checks a torque-free run against the closed form; returns the worst relative errors
/// (body rates, energy, angular momentum, symmetry axis).
pub fn check_torque_free(
    xs: &[State<4>],
    exact: &AxisymmetricSpin,
    h: f64,
) -> Result<[f64; 4], String> {
    let (it, iz) = (exact.it(), exact.iz());
    let e0 = exact.kinetic_energy();
    let l0 = exact.angular_momentum();
    let omega = exact
        .omega0()
        .norm()
        .max(exact.body_precession_rate().abs())
        .max(exact.space_precession_rate());
    let mut worst = [0.0f64; 4];
    for (i, x) in xs.iter().enumerate() {
        let t = i as f64 * h;
        let bound = rk4_rotation_bound(t, h, omega) + round_off_floor(i);
        let w = x.body_rates;
        let scale = exact.omega0().norm();
        let d_rates = (w - exact.body_rates(t)).norm() / scale;
        let e = 0.5 * (it * (w.x * w.x + w.y * w.y) + iz * w.z * w.z);
        let d_energy = (e - e0).abs() / e0;
        let r = rotation_from_quaternion(&x.quaternion);
        let l = r * Vector3::new(it * w.x, it * w.y, iz * w.z);
        let d_momentum = (l - l0).norm() / l0.norm();
        let d_axis = (r.column(2) - exact.symmetry_axis(t)).norm();
        for (k, (d, name)) in [
            (d_rates, "body rates"),
            (d_energy, "kinetic energy"),
            (d_momentum, "angular momentum"),
            (d_axis, "symmetry axis"),
        ]
        .into_iter()
        .enumerate()
        {
            if d > bound {
                return Err(format!("t = {t}: {name} off by {d:e} > {bound:e}"));
            }
            worst[k] = worst[k].max(d);
        }
    }
    Ok(worst)
}

proptest! {
    #![proptest_config(cases(16))]

    #[test]
    fn torque_free_axisymmetric_rotation_precesses_and_conserves((p, w0, euler0) in spin_case()) {
        let g = valid(Frame::Cross.geometry::<4>(p.arm_length), "cross");
        let plant = Plant::new(p, &g, ModelOptions::REFERENCE);
        // No rotor turns: no moment, Ω_r = 0; gravity moves only the centre of mass.
        let sys = Hold { plant: &plant, speeds: SVector::zeros() };
        let mut x0 = State::<4>::at_rest(euler0, SVector::zeros());
        x0.body_rates = w0;
        let exact = valid(AxisymmetricSpin::new(p.inertia[0], p.inertia[2], w0, rotation_from_quaternion(&x0.quaternion)), "spin");
        let (h, n) = (1e-3, 2000);
        let xs = run(&sys, x0, h, n, rk4);
        check_torque_free(&xs, &exact, h).map_err(TestCaseError::fail)?;
        for x in &xs {
            prop_assert!((x.quaternion.norm() - 1.0).abs() <= 4.0 * f64::EPSILON, "|q| − 1 = {:e}", x.quaternion.norm() - 1.0);
        }
    }

    #[test]
    fn quaternion_stays_unit_in_closed_loop_runs(frame in strategies::quad(), model in prop::sample::select(Model::ALL.to_vec()), scenario in prop::sample::select(ScenarioKind::ALL.to_vec())) {
        let mut cfg = SimConfig::new(frame, model, scenario);
        cfg.duration = 1.0;
        cfg.dt = 2e-3;
        let mut traj = Trajectory::<4>::every(1);
        simulate(&cfg, &mut traj).map_err(|e| TestCaseError::fail(e.to_string()))?;
        for s in &traj.samples {
            // Normalised after every step (reference) or built from the Euler angles
            // (paper): unit to a few roundings.
            let d = (s.state.quaternion.norm() - 1.0).abs();
            prop_assert!(d <= 4.0 * f64::EPSILON, "t = {}: |q| − 1 = {d:e}", s.t);
        }
    }
}

#[test]
fn hover_stays_hover_for_60_s() {
    for frame in Frame::QUADS {
        for model in Model::ALL {
            let mut cfg = SimConfig::new(frame, model, ScenarioKind::Hover);
            cfg.duration = 60.0;
            let mut traj = Trajectory::<4>::every(1000);
            valid(simulate(&cfg, &mut traj), "hover");
            let hover = valid(
                Mixer::new(
                    &valid(frame.geometry::<4>(cfg.params.arm_length), "g"),
                    &cfg.params,
                ),
                "mixer",
            )
            .hover()
            .map(f64::sqrt);
            for s in &traj.samples {
                let x = &s.state;
                // Round-off forces (≈ ε m g) over 60 s move the vehicle by ≲ 1e−11 m;
                // angles and rates stay at round-off.
                assert!(
                    x.position.norm() <= 1e-9,
                    "{frame} {model:?} t = {}: drifted to {:?}",
                    s.t,
                    x.position
                );
                assert!(
                    x.velocity.norm() <= 1e-10
                        && x.body_rates.norm() <= 1e-12
                        && x.euler.norm() <= 1e-12,
                    "{frame} {model:?} t = {}: {x:?}",
                    s.t
                );
                assert!(
                    (x.rotor_speeds - hover).amax() <= 1e-9 * hover[0],
                    "{frame} {model:?}: rotor speeds {:?}",
                    x.rotor_speeds
                );
            }
            assert!(
                traj.samples
                    .last()
                    .is_some_and(|s| (s.t - 60.0).abs() < 1e-9)
            );
        }
    }
}

/// Mutations through the public seams.
mod mutations {
    use super::*;
    use quadspec::integrate::OdeState;

    /// RK4 with its weights swapped, (1/3, 1/6, 1/6, 1/3) for (1/6, 1/3, 1/3, 1/6) (a
    /// typo-sized bug): the order conditions Σb = 1 and Σbc = 1/2 still hold, Σbc² = 5/12
    /// ≠ 1/3 does not, so the method is of second order.
    fn bad_rk4<S: System>(sys: &S, t: f64, x: &S::State, h: f64) -> S::State {
        let k1 = sys.derivative(t, x);
        let k2 = sys.derivative(t + h / 2.0, &x.axpy(h / 2.0, &k1));
        let k3 = sys.derivative(t + h / 2.0, &x.axpy(h / 2.0, &k2));
        let k4 = sys.derivative(t + h, &x.axpy(h, &k3));
        x.axpy(h / 3.0, &k1)
            .axpy(h / 6.0, &k2)
            .axpy(h / 6.0, &k3)
            .axpy(h / 3.0, &k4)
    }

    #[test]
    fn a_wrong_runge_kutta_weight_fails_the_order_check() {
        let (sys, x0, reference) =
            step_scenario(Frame::Plus, Model::Paper, ScenarioKind::Roll45, T_ORDER);
        let r = check_order(
            &sys,
            &x0,
            T_ORDER,
            &RK4_LADDER,
            bad_rk4,
            &reference,
            3.7..=4.3,
        );
        assert!(r.as_ref().is_err_and(|e| e.contains("slope")), "{r:?}");
        eprintln!("RK4 with swapped weights: {}", r.unwrap_err());
        // Euler passed off as RK4 fails too.
        assert!(
            check_order(
                &sys,
                &x0,
                T_ORDER,
                &RK4_LADDER,
                euler,
                &reference,
                3.7..=4.3
            )
            .is_err()
        );
    }

    /// The plant without its gyroscopic ω × Jω term (a dropped term) as a system.
    struct NoInertiaCoupling<'a>(&'a Plant<4>);
    impl System for NoInertiaCoupling<'_> {
        type State = State<4>;
        fn derivative(&self, t: f64, x: &State<4>) -> State<4> {
            let mut d = Hold {
                plant: self.0,
                speeds: SVector::zeros(),
            }
            .derivative(t, x);
            let [ix, iy, iz] = self.0.params().inertia;
            let w = x.body_rates;
            // Add back ω × Jω / J: the rates then stay constant.
            d.body_rates += Vector3::new(
                -((iy - iz) * w.y * w.z / ix),
                -((iz - ix) * w.x * w.z / iy),
                -((ix - iy) * w.x * w.y / iz),
            );
            d
        }
        fn project(&self, _t: f64, x: &mut State<4>) {
            self.0.sync_attitude(x);
        }
    }

    /// The plant with its quaternion never renormalised.
    struct NoProjection<'a>(&'a Plant<4>);
    impl System for NoProjection<'_> {
        type State = State<4>;
        fn derivative(&self, t: f64, x: &State<4>) -> State<4> {
            Hold {
                plant: self.0,
                speeds: SVector::zeros(),
            }
            .derivative(t, x)
        }
    }

    #[test]
    fn a_dropped_euler_term_or_a_missing_normalisation_fails_the_torque_free_check() {
        let p = valid(
            Params::paper_cross().with(|s| s.inertia = [0.011, 0.011, 0.02]),
            "axisymmetric",
        );
        let g = valid(Frame::Cross.geometry::<4>(p.arm_length), "cross");
        let plant = Plant::new(p, &g, ModelOptions::REFERENCE);
        let w0 = Vector3::new(1.0, -2.0, 4.0);
        let mut x0 = State::<4>::at_rest(Vector3::new(0.2, -0.3, 0.5), SVector::zeros());
        x0.body_rates = w0;
        let exact =
            AxisymmetricSpin::new(0.011, 0.02, w0, rotation_from_quaternion(&x0.quaternion))
                .unwrap();
        let (h, n) = (1e-3, 2000);
        let good = check_torque_free(
            &run(
                &Hold {
                    plant: &plant,
                    speeds: SVector::zeros(),
                },
                x0,
                h,
                n,
                rk4,
            ),
            &exact,
            h,
        );
        assert!(good.is_ok(), "{good:?}");
        eprintln!(
            "torque-free worst relative errors (rates, energy, momentum, axis): {:?}",
            good.unwrap()
        );
        let bad = check_torque_free(&run(&NoInertiaCoupling(&plant), x0, h, n, rk4), &exact, h);
        assert!(bad.is_err());
        let xs = run(&NoProjection(&plant), x0, h, n, rk4);
        let drift = xs
            .iter()
            .map(|x| (x.quaternion.norm() - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(drift > 4.0 * f64::EPSILON, "drift {drift:e}");
    }
}

//! Suite 7: robustness. For arbitrary inputs in wide ranges (finite numbers from −1e6
//! to 1e6 with zeros and ±1e−300 over-represented; NaN and infinities where a user can
//! type them, in files and on the command line), every model function returns a value
//! or a typed error: no panic (a panic fails the property), and no non-finite number in
//! a value returned without an error.

use crate::strategies::{self, cases, wild};
use nalgebra::{SVector, Vector3, Vector4};
use proptest::prelude::*;
use quadspec::closed_form::{AxisymmetricSpin, QuadCommand, VerticalDrag};
use quadspec::config::Settings;
use quadspec::controller::{Collective, ControllerOptions, DerivativeMode, Timing};
use quadspec::dynamics::{DragLaw, Model, ModelOptions, Plant, State};
use quadspec::frame::{Frame, Geometry, Rotor, Spin};
use quadspec::integrate::Integrator;
use quadspec::kernel;
use quadspec::mixer::Mixer;
use quadspec::params::{Gains, Params, ParamsSpec, PidGains, UpperLimit};
use quadspec::run::Engine;
use quadspec::scenario::{ScenarioKind, SimConfig, level_flight_trim, simulate_any};

/// Checks that every number is finite, naming the first that is not.
pub fn all_finite<'a>(what: &str, xs: impl IntoIterator<Item = &'a f64>) -> Result<(), String> {
    match xs.into_iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("{what}: component {i} is not finite")),
    }
}

fn state_finite<const R: usize>(what: &str, x: &State<R>) -> Result<(), String> {
    match x.first_non_finite() {
        None => Ok(()),
        Some((c, v)) => Err(format!("{what}: {c} = {v}")),
    }
}

fn wild_or_special() -> impl Strategy<Value = f64> {
    prop_oneof![8 => wild::f64(), 1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY])]
}

fn pid() -> impl Strategy<Value = PidGains> {
    (wild::f64(), wild::f64(), wild::f64()).prop_map(|(kp, ki, kd)| PidGains { kp, ki, kd })
}

/// Any parameter values at all (mostly invalid).
fn wild_spec() -> impl Strategy<Value = ParamsSpec> {
    (
        (
            wild_or_special(),
            wild::f64(),
            wild::f64(),
            wild::f64(),
            wild::f64(),
            wild::f64(),
        ),
        (wild::f64x3(), wild::f64x3(), wild::f64(), wild::f64()),
        prop_oneof![
            wild_or_special().prop_map(UpperLimit::ThrustToWeight),
            Just(UpperLimit::None)
        ],
        (pid(), pid(), pid()),
    )
        .prop_map(
            |(
                (mass, gravity, arm_length, kf, kh, jr),
                (inertia, drag, tau_m, omega_min),
                ttw,
                (roll, pitch, yaw),
            )| ParamsSpec {
                mass,
                gravity,
                arm_length,
                kf,
                kh,
                jr,
                inertia,
                drag,
                tau_m,
                omega_min,
                thrust_to_weight: ttw,
                gains: Gains { roll, pitch, yaw },
            },
        )
}

/// Valid parameters, or, one time in three, the paper's with one field set wild (so
/// that many wild values still pass validation and reach the model).
fn params_any() -> impl Strategy<Value = Option<Params>> {
    prop_oneof![
        2 => strategies::params().prop_map(Some),
        1 => (0..12usize, wild::f64(), any::<bool>()).prop_map(|(k, v, cross)| {
            let base = if cross { Params::paper_cross() } else { Params::paper_plus() };
            base.with(|s| match k {
                0 => s.mass = v,
                1 => s.arm_length = v,
                2 => s.kf = v,
                3 => s.kh = v,
                4 => s.jr = v,
                5 => s.inertia[0] = v,
                6 => s.drag[2] = v,
                7 => s.tau_m = v.abs().min(1.0),
                8 => s.omega_min = v,
                9 => s.thrust_to_weight = UpperLimit::ThrustToWeight(v),
                10 => s.gains.roll.kp = v,
                _ => s.gains.yaw.kd = v,
            })
            .ok()
        }),
    ]
}

fn wild_options() -> impl Strategy<Value = ModelOptions> {
    (
        prop::sample::select(Model::ALL.to_vec()),
        prop::sample::select(DragLaw::ALL.to_vec()),
        prop::array::uniform5(any::<bool>()),
    )
        .prop_map(|(model, drag, b)| ModelOptions {
            model,
            drag,
            c9: b[0],
            gyroscopic: b[1],
            reaction: b[2],
            limits: b[3],
            exact_euler_rates: b[4],
        })
}

fn wild_state<const R: usize>() -> impl Strategy<Value = State<R>> {
    (
        wild::f64x3(),
        wild::f64x3(),
        wild::f64x3(),
        [wild::f64(), wild::f64(), wild::f64(), wild::f64()],
        wild::f64x3(),
        prop::array::uniform::<_, R>(wild::f64()),
        wild::f64(),
    )
        .prop_map(|(r, v, e, q, w, s, en)| State {
            position: Vector3::from(r),
            velocity: Vector3::from(v),
            euler: Vector3::from(e),
            quaternion: Vector4::from(q),
            body_rates: Vector3::from(w),
            rotor_speeds: SVector::from(s),
            energy: en,
            integral: Vector3::from(r),
            filter: Vector3::from(e),
        })
}

fn wild_controller() -> impl Strategy<Value = ControllerOptions> {
    (
        prop::sample::select(DerivativeMode::ALL.to_vec()),
        wild_or_special(),
        prop_oneof![
            Just(Collective::Constant),
            (wild::f64(), wild::f64()).prop_map(|(kp, kd)| Collective::AltitudeHold { kp, kd })
        ],
        prop_oneof![
            Just(Timing::Continuous),
            wild_or_special().prop_map(|rate_hz| Timing::Sampled { rate_hz })
        ],
    )
        .prop_map(
            |(derivative, filter_n, collective, timing)| ControllerOptions {
                derivative,
                filter_n,
                collective,
                timing,
            },
        )
}

/// Most steps one wild run may take here (keeps the suite fast; larger runs are
/// checked only up to `SimConfig::steps`).
const MAX_RUN_STEPS: u64 = 2000;

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn params_validation_never_panics_and_accepts_only_finite_values(spec in wild_spec()) {
        if let Ok(p) = Params::new(spec) {
            let s = p.spec();
            all_finite("params", [s.mass, s.gravity, s.arm_length, s.kf, s.kh, s.jr, s.tau_m, s.omega_min].iter().chain(&s.inertia).chain(&s.drag)).map_err(TestCaseError::fail)?;
            prop_assert!(s.mass > 0.0 && s.kf > 0.0 && s.inertia.iter().all(|&i| i > 0.0));
        }
    }

    #[test]
    fn geometry_and_mixer_give_a_finite_mixer_or_an_error(xy in prop::array::uniform8(wild::f64()), spins in prop::array::uniform4(any::<bool>()), p in strategies::params(), u in [wild::f64(), wild::f64(), wild::f64(), wild::f64()], limits in any::<bool>()) {
        let rotors: [Rotor; 4] = std::array::from_fn(|i| Rotor { x: xy[2 * i], y: xy[2 * i + 1], spin: if spins[i] { Spin::Clockwise } else { Spin::CounterClockwise } });
        let Ok(g) = Geometry::new("wild", rotors) else { return Ok(()) };
        let Ok(m) = Mixer::new(&g, &p) else { return Ok(()) };
        all_finite("mixer", m.matrix().iter().chain(m.hover().iter())).map_err(TestCaseError::fail)?;
        prop_assert!(m.condition_number().is_finite());
        let mix = m.mix(&Vector4::from(u), limits);
        all_finite("mix", mix.requested.iter().chain(mix.applied.iter()).chain(mix.speeds().iter())).map_err(TestCaseError::fail)?;
        prop_assert!(mix.clipped.is_finite());
    }

    #[test]
    fn plant_derivative_is_finite_for_any_finite_state(p in params_any(), frame in strategies::quad(), opts in wild_options(), x in wild_state::<4>(), accel in prop::array::uniform4(wild::f64())) {
        let Some(p) = p else { return Ok(()) };
        let Ok(g) = frame.geometry::<4>(p.arm_length) else { return Ok(()) };
        let plant = Plant::new(p, &g, opts);
        // Rotor speeds up to 1e4 rad/s (the wild states' 1e6 would make K_f Ω⁴-sized
        // products overflow no sooner than 1e77 rad/s; 1e6 is kept for the rest).
        let speeds = x.rotor_speeds.map(|w| w.clamp(-1e4, 1e4));
        let d = plant.rigid_body(&x, &speeds, &SVector::from(accel));
        state_finite("rigid_body", &d).map_err(TestCaseError::fail)?;
        all_finite("wrench", plant.wrench(&speeds).iter()).map_err(TestCaseError::fail)?;
        prop_assert!(plant.power(&speeds).is_finite() && plant.omega_r(&speeds).is_finite());
        let mut y = x;
        plant.sync_attitude(&mut y);
        state_finite("sync_attitude", &y).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn simulate_returns_a_finite_summary_or_an_error(
        p in params_any(),
        frame in prop::sample::select(Frame::ALL.to_vec()),
        scenario in prop::sample::select(ScenarioKind::ALL.to_vec()),
        opts in wild_options(),
        controller in wild_controller(),
        integrator in prop::sample::select(vec![Integrator::Euler, Integrator::SemiImplicitEuler, Integrator::Rk4]),
        (duration, dt, speed) in (wild_or_special(), wild_or_special(), wild_or_special()),
    ) {
        let Some(p) = p else { return Ok(()) };
        let mut cfg = SimConfig::new(frame, opts.model, scenario);
        cfg.params = p;
        cfg.model = opts;
        cfg.controller = controller;
        cfg.integrator = integrator;
        cfg.duration = duration;
        cfg.dt = dt;
        cfg.speed = speed;
        let Ok((n, _)) = cfg.steps() else { return Ok(()) };
        if n > MAX_RUN_STEPS {
            return Ok(());
        }
        // Both engines: the kernel flies the quadrotors with RK4 among these.
        for engine in Engine::ALL {
            if let Ok(s) = kernel::simulate_any(&cfg, engine, None) {
                let json = s.to_json();
                prop_assert!(stray_null(&json).is_none(), "non-finite number in the summary ({engine}): {json}");
                all_finite("summary", [s.energy_j, s.mean_power_w, s.max_abs_roll_deg, s.max_abs_omega_r, s.saturated_fraction].iter()).map_err(TestCaseError::fail)?;
            }
        }
    }

    #[test]
    fn dopri5_runs_return_a_finite_summary_or_an_error(p in strategies::params(), frame in strategies::quad(), scenario in prop::sample::select(ScenarioKind::ALL.to_vec()), opts in wild_options(), speed in 0.0..30.0f64) {
        let mut cfg = SimConfig::new(frame, opts.model, scenario);
        cfg.params = p;
        cfg.model = opts;
        cfg.integrator = Integrator::Dopri5;
        cfg.duration = 0.2;
        cfg.dt = 0.01;
        cfg.speed = speed;
        if let Ok(s) = simulate_any(&cfg, None) {
            let json = s.to_json();
            prop_assert!(stray_null(&json).is_none(), "non-finite number in the summary: {json}");
        }
    }

    #[test]
    fn level_flight_trim_is_finite_or_an_error(p in params_any(), opts in wild_options(), v in wild::f64x3()) {
        let Some(p) = p else { return Ok(()) };
        let Ok(g) = Frame::Cross.geometry::<4>(p.arm_length) else { return Ok(()) };
        let Ok(m) = Mixer::new(&g, &p) else { return Ok(()) };
        let plant = Plant::new(p, &g, opts);
        if let Ok(t) = level_flight_trim(&plant, &m, Vector3::from(v)) {
            all_finite("trim", t.euler.iter().chain(t.w.iter()).chain([t.u1, t.residual].iter())).map_err(TestCaseError::fail)?;
        }
    }

    #[test]
    fn closed_forms_are_finite_or_an_error(a in prop::array::uniform6(wild_or_special()), w in wild::f64x3(), t in 0.0..100.0f64, p in strategies::params()) {
        if let Ok(v) = VerticalDrag::new(a[0], a[1], a[2], a[3], a[4], a[5]) {
            prop_assert!(v.position(t).is_finite() && v.velocity(t).is_finite(), "{v:?} at {t}");
        }
        if let Ok(s) = AxisymmetricSpin::new(a[0], a[1], Vector3::from(w), nalgebra::Matrix3::identity()) {
            all_finite("spin", s.body_rates(t).iter().chain(s.symmetry_axis(t).iter())).map_err(TestCaseError::fail)?;
            prop_assert!(s.kinetic_energy().is_finite() && s.space_precession_rate().is_finite());
        }
        if let Ok(c) = QuadCommand::new(&p, a[0], a[1], a[2]) {
            for quad in [quadspec::closed_form::Quad::Plus, quadspec::closed_form::Quad::Cross] {
                all_finite("quad command", [c.omega_r_change(quad), c.omega_r_change_second_order(quad), c.omega_r_remainder_bound(quad), c.power(quad)].iter()).map_err(TestCaseError::fail)?;
            }
            prop_assert!(c.power_change_second_order().is_finite() && c.power_difference_fourth_order().is_finite());
        }
    }
}

const PARAM_KEYS: [&str; 11] = [
    "mass",
    "gravity",
    "arm_length",
    "kf",
    "kh",
    "jr",
    "tau_m",
    "omega_min",
    "thrust_to_weight",
    "inertia",
    "drag",
];

fn toml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        wild::f64().prop_map(|v| format!("{v:e}")),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("\"none\"".to_string()),
        Just("true".to_string()),
        Just("1e309".to_string()),
        prop::array::uniform3(wild::f64())
            .prop_map(|v| format!("[{:e}, {:e}, {:e}]", v[0], v[1], v[2])),
        Just("[nan, 1, 1]".to_string()),
        "\\PC{0,12}",
    ]
}

fn toml_doc() -> impl Strategy<Value = String> {
    prop::collection::vec(
        (prop::sample::select(PARAM_KEYS.to_vec()), toml_value()),
        0..5,
    )
    .prop_map(|kv| kv.iter().map(|(k, v)| format!("{k} = {v}\n")).collect())
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn parsers_never_panic(text in "\\PC{0,60}", doc in toml_doc(), section in prop::sample::select(vec!["", "[params]\n", "[options]\n", "[controller]\n"])) {
        for t in [text.as_str(), doc.as_str()] {
            let _ = t.parse::<Frame>();
            let _ = t.parse::<ScenarioKind>();
            let _ = t.parse::<Integrator>();
            let _ = t.parse::<Model>();
            let _ = t.parse::<DragLaw>();
            let _ = t.parse::<UpperLimit>();
            let _ = t.parse::<Timing>();
            let _ = t.parse::<DerivativeMode>();
            if let Ok(p) = Params::from_toml_str(t, &Params::paper_plus(), "<prop>") {
                let s = p.spec();
                all_finite("toml params", [s.mass, s.kf, s.kh, s.jr].iter().chain(&s.inertia).chain(&s.drag)).map_err(TestCaseError::fail)?;
            }
        }
        let file = format!("{section}{doc}");
        if let Ok(settings) = Settings::from_toml_str(&file, "<prop>")
            && let Ok(cfg) = settings.resolve()
        {
            prop_assert!(cfg.params.mass.is_finite() && cfg.dt.is_finite());
        }
    }
}

/// A mutation through the public seam: the finiteness check flags a value that a
/// broken function would return without an error.
#[test]
fn the_finiteness_checks_reject_a_silent_nan() {
    let mut x = State::<4>::zeros();
    assert!(state_finite("x", &x).is_ok());
    x.body_rates.y = f64::NAN;
    assert!(state_finite("x", &x).is_err());
    assert!(all_finite("v", [1.0, f64::INFINITY].iter()).is_err());
}

/// The summary's keys whose value is null by design: the step response of a run
/// without an attitude step, and the rise time of a response that never rises.
const NULL_BY_DESIGN: [&str; 2] = ["step_response", "rise_time_s"];

/// The path of a null in a summary's JSON outside [`NULL_BY_DESIGN`] (serde_json
/// writes a non-finite f64 as null), or of the text if it is not JSON.
fn stray_null(json: &str) -> Option<String> {
    fn walk(v: &serde_json::Value, path: &str) -> Option<String> {
        use serde_json::Value;
        match v {
            Value::Null => Some(path.to_string()),
            Value::Object(m) => m
                .iter()
                .filter(|(k, v)| !(v.is_null() && NULL_BY_DESIGN.contains(&k.as_str())))
                .find_map(|(k, v)| walk(v, &format!("{path}.{k}"))),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, v)| walk(v, &format!("{path}[{i}]"))),
            _ => None,
        }
    }
    match serde_json::from_str::<serde_json::Value>(json) {
        Ok(v) => walk(&v, ""),
        Err(e) => Some(format!("not JSON: {e}")),
    }
}

#[test]
fn a_stray_null_is_found_and_a_designed_one_is_not() {
    assert_eq!(stray_null(r#"{"a": 1, "step_response": null}"#), None);
    assert_eq!(
        stray_null(r#"{"step_response": {"rise_time_s": null, "overshoot_pct": null}}"#),
        Some(".step_response.overshoot_pct".into())
    );
    assert_eq!(
        stray_null(r#"{"energy_j": null}"#),
        Some(".energy_j".into())
    );
}

//! Suite: the moment budget closes. Its seven parts (the command as the mixer received
//! it, what the limits clipped, what the motor lag changed, the rotor reaction, the
//! gyroscopic moment, the inertial coupling, Eq 9's c9 term) add up to J ω̇ of the
//! closed loop's own derivative at every state, in both models, with every switch.

use crate::strategies::{cases, params, quad, state, valid};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;
use quadspec::budget::{MomentBudget, Part};
use quadspec::closed_loop::ClosedLoop;
use quadspec::controller::{CollectiveTrim, Controller, ControllerOptions, DerivativeMode};
use quadspec::dynamics::{Model, ModelOptions, State};
use quadspec::frame::Frame;
use quadspec::integrate::System;
use quadspec::mixer::Mixer;
use quadspec::params::Params;

/// The switches of one case.
#[derive(Debug, Clone, Copy)]
struct Switches {
    model: Model,
    limits: bool,
    c9: bool,
    gyroscopic: bool,
    reaction: bool,
    tau_m: f64,
    derivative: DerivativeMode,
}

fn switches() -> impl Strategy<Value = Switches> {
    (
        prop::sample::select(Model::ALL.to_vec()),
        any::<[bool; 4]>(),
        prop_oneof![1 => Just(0.0), 2 => 0.005..0.1f64],
        prop::sample::select(vec![DerivativeMode::Error, DerivativeMode::Measurement]),
    )
        .prop_map(|(model, b, tau_m, derivative)| Switches {
            model,
            limits: b[0],
            c9: b[1],
            gyroscopic: b[2],
            reaction: b[3],
            tau_m,
            derivative,
        })
}

/// The closed loop of `p` on `frame` with `sw`, tracking `setpoint`, and the state `x`
/// with the controller states and rotor speeds (`speed_factor` times hover) set.
fn closed_loop(p: Params, frame: Frame, sw: Switches, setpoint: Vector3<f64>) -> ClosedLoop<4> {
    let p = valid(p.with(|s| s.tau_m = sw.tau_m), "tau_m in range");
    let g = valid(frame.geometry::<4>(p.arm_length), "quad geometry");
    let mixer = valid(Mixer::new(&g, &p), "mixer of valid params");
    let options = ModelOptions {
        limits: sw.limits,
        c9: sw.c9,
        gyroscopic: sw.gyroscopic,
        reaction: sw.reaction,
        ..ModelOptions::defaults(sw.model)
    };
    let plant = quadspec::dynamics::Plant::new(p, &g, options);
    let controller = valid(
        Controller::new(
            &p,
            ControllerOptions {
                derivative: sw.derivative,
                ..ControllerOptions::default()
            },
        ),
        "controller",
    );
    ClosedLoop::new(
        plant,
        mixer,
        controller,
        setpoint,
        CollectiveTrim::hover(&p, 0.0),
    )
}

/// |Σ parts − J ω̇| per axis and the round-off bound it must stay within: the sum of
/// seven parts takes six roundings and J (M/J) two more, each at most ε times the
/// gross size Σ|parts|, so 16 ε Σ|parts| leaves a factor two.
fn closure(cl: &ClosedLoop<4>, x: &State<4>) -> (MomentBudget, [f64; 3], [f64; 3]) {
    let out = cl.outputs(x);
    let b = MomentBudget::of(cl.plant(), cl.mixer(), x, &out);
    let d = cl.derivative(0.0, x);
    let inertia = cl.plant().params().inertia;
    let total = b.total();
    let err = [0, 1, 2].map(|k| (total[k] - inertia[k] * d.body_rates[k]).abs());
    let bound =
        [0, 1, 2].map(|k| 16.0 * f64::EPSILON * b.parts.iter().map(|m| m[k].abs()).sum::<f64>());
    (b, err, bound)
}

fn with_controller_states(
    mut x: State<4>,
    cl: &ClosedLoop<4>,
    integral: [f64; 3],
    filter: [f64; 3],
    speed_factor: [f64; 4],
) -> State<4> {
    x.integral = Vector3::from(integral);
    x.filter = Vector3::from(filter);
    let hover = cl.mixer().hover().map(f64::sqrt);
    x.rotor_speeds = SVector::from_fn(|i, _| hover[i] * speed_factor[i]);
    x
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn the_moment_budget_adds_up_to_j_omega_dot_at_every_state(
        p in params(),
        frame in quad(),
        sw in switches(),
        x in state::<4>(),
        setpoint in prop::array::uniform3(-1.5..1.5f64),
        integral in prop::array::uniform3(-2.0..2.0f64),
        filter in prop::array::uniform3(-1.0..1.0f64),
        speed_factor in prop::array::uniform4(0.5..1.5f64),
    ) {
        let cl = closed_loop(p, frame, sw, Vector3::from(setpoint));
        let x = with_controller_states(x, &cl, integral, filter, speed_factor);
        let (b, err, bound) = closure(&cl, &x);
        for k in 0..3 {
            prop_assert!(err[k] <= bound[k], "axis {k}: |Σ − J ω̇| = {} > {} ({sw:?})", err[k], bound[k]);
        }
        // A switched-off term is exactly zero; with the limits off nothing is clipped
        // and with instantaneous motors nothing lags, both to the round-off of B B⁺
        // and of Ω|Ω| against the mixer's Ω² (a few ε of the command's scale).
        let off = |p: Part| b.part(p) == Vector3::zeros();
        prop_assert!(sw.c9 || off(Part::C9));
        prop_assert!(sw.gyroscopic || off(Part::Gyroscopic));
        prop_assert!((sw.reaction && sw.tau_m > 0.0) || b.part(Part::Reaction).norm() == 0.0);
        let scale = cl.outputs(&x).command.abs().max() * 1e-12 + 1e-12;
        if !sw.limits {
            prop_assert!(b.part(Part::Clip).amax() <= scale, "clip {:?}", b.part(Part::Clip));
        }
        if sw.tau_m == 0.0 {
            prop_assert!(b.part(Part::Lag).amax() <= scale, "lag {:?}", b.part(Part::Lag));
        }
    }
}

/// Must-fail: a budget without its gyroscopic part does not close where the
/// gyroscopic moment acts (J_r Ω_r ω large), so the closure check above can fail.
#[test]
fn a_budget_missing_a_part_does_not_close() {
    let p = Params::paper_plus();
    let sw = Switches {
        model: Model::Paper,
        limits: false,
        c9: false,
        gyroscopic: true,
        reaction: false,
        tau_m: 0.0,
        derivative: DerivativeMode::Error,
    };
    let cl = closed_loop(p, Frame::Plus, sw, Vector3::new(0.5, 0.0, 0.3));
    let mut x = State::<4>::at_rest(Vector3::zeros(), SVector::zeros());
    x.body_rates = Vector3::new(2.0, -1.0, 0.5);
    let x = with_controller_states(x, &cl, [0.0; 3], [0.0; 3], [1.0; 4]);
    let (b, err, bound) = closure(&cl, &x);
    assert!(err.iter().zip(bound).all(|(e, b)| *e <= b));
    let gyro = b.part(Part::Gyroscopic);
    assert!(
        gyro.amax() > 0.0,
        "the paper's J_r and a yaw command spin Ω_r up: {gyro:?}"
    );
    let short = b.total() - gyro;
    let inertia = p.inertia;
    let d = cl.derivative(0.0, &x);
    let worst = (0..3)
        .map(|k| (short[k] - inertia[k] * d.body_rates[k]).abs() - bound[k])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst > 0.0, "the short budget closed: {worst}");
}

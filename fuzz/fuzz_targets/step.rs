//! One step of the closed loop from an arbitrary state: the bytes choose the frame,
//! the model, the integrator and the step size, then fill every state component with
//! raw f64 bits (NaN, infinities and subnormals included). The derivative, the step,
//! the outputs and the divergence check must never panic; a step either returns a
//! state or a typed error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use quadspec::dynamics::Model;
use quadspec::frame::Frame;
use quadspec::integrate::{Integrator, Stepper, System};
use quadspec::scenario::{ScenarioKind, SimConfig, build, check_state};

fuzz_target!(|data: &[u8]| {
    let Some((&choice, rest)) = data.split_first() else {
        return;
    };
    let frame = Frame::QUADS[usize::from(choice & 1)];
    let model = Model::ALL[usize::from((choice >> 1) & 1)];
    let integrator = Integrator::ALL[usize::from((choice >> 2) & 3)];
    let scenario = ScenarioKind::ALL[usize::from(choice >> 4) % ScenarioKind::ALL.len()];
    let Ok((sys, mut x)) = build::<4>(&SimConfig::new(frame, model, scenario)) else {
        return;
    };
    let mut words = rest
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
    // Step size: the first word's magnitude, folded into (0, 0.1] when finite.
    let h = match words.next() {
        Some(v) if v.is_finite() && v != 0.0 => v.abs().min(0.1),
        Some(v) => v,
        None => 1e-3,
    };
    let mut fill = |slot: &mut f64| {
        if let Some(v) = words.next() {
            *slot = v;
        }
    };
    x.position.iter_mut().for_each(&mut fill);
    x.velocity.iter_mut().for_each(&mut fill);
    x.euler.iter_mut().for_each(&mut fill);
    x.quaternion.iter_mut().for_each(&mut fill);
    x.body_rates.iter_mut().for_each(&mut fill);
    x.rotor_speeds.iter_mut().for_each(&mut fill);
    fill(&mut x.energy);
    x.integral.iter_mut().for_each(&mut fill);
    x.filter.iter_mut().for_each(&mut fill);
    let _ = sys.derivative(0.0, &x);
    let _ = sys.outputs(&x);
    let _ = check_state(0.0, &x);
    let mut stepper = Stepper::new(integrator);
    if let Ok(next) = stepper.step(&sys, 0.0, &x, h) {
        let _ = check_state(h, &next);
        let _ = sys.outputs(&next);
    }
});

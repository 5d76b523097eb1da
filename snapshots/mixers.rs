//! Effectiveness matrix B and mixer B⁺ of every frame preset, with the paper's values.

use crate::{matrix_table, settings};
use quadspec::frame::Frame;
use quadspec::mixer::Mixer;

fn render<const R: usize>(frame: Frame) -> String {
    let p = frame.paper_params();
    let g = frame.geometry::<R>(p.arm_length).expect("preset geometry");
    let mx = Mixer::new(&g, &p).expect("preset mixer");
    let wrench: Vec<String> = ["u1 [N]", "u2 [N·m]", "u3 [N·m]", "u4 [N·m]"]
        .map(String::from)
        .to_vec();
    let rotors: Vec<String> = g
        .rotors()
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let spin = match r.spin {
                quadspec::frame::Spin::Clockwise => "cw",
                quadspec::frame::Spin::CounterClockwise => "ccw",
            };
            format!("Ω{}² {spin}", i + 1)
        })
        .collect();
    let mut out = format!(
        "frame {}: {} rotors, L = {} m\n\nrotor positions (x, y) [m]:\n",
        frame, R, p.arm_length
    );
    for (i, r) in g.rotors().iter().enumerate() {
        out.push_str(&format!(
            "  {}: ({:+.6}, {:+.6}) {:?}\n",
            i + 1,
            r.x + 0.0,
            r.y + 0.0,
            r.spin
        ));
    }
    out.push_str("\nB (wrench = B · Ω²):\n");
    out.push_str(&matrix_table(mx.effectiveness(), &wrench, &rotors));
    out.push_str("\nmixer B⁺ (Ω² = B⁺ · wrench):\n");
    out.push_str(&matrix_table(mx.matrix(), &rotors, &wrench));
    out.push_str(&format!(
        "\ncondition number (unit-norm rows): {:.6}\n",
        mx.condition_number()
    ));
    out.push_str(&format!(
        "hover Ω² per rotor: {:.6e} rad²/s²\n",
        mx.hover()[0]
    ));
    out
}

fn snapshot(frame: Frame) -> String {
    match frame.rotor_count() {
        4 => render::<4>(frame),
        6 => render::<6>(frame),
        _ => render::<8>(frame),
    }
}

#[test]
fn mixer_matrices_of_every_preset() {
    for frame in Frame::ALL {
        settings()
            .bind(|| insta::assert_snapshot!(format!("mixer_{}", frame.name()), snapshot(frame)));
    }
}

use super::*;
use crate::closed_form::hover_speed_of;
use nalgebra::{Matrix3, Rotation3, Vector3};

#[test]
fn a_bluff_body_passes_the_drag_check() {
    let rho = AIR_DENSITY;
    let area = 0.01;
    let ok = drag_coefficients(rho, &[(Frame::Plus, 0.5 * rho * 1.1 * area, area)]);
    assert!(ok.all_inside);
    assert!((ok.frames[0].cd - 1.1).abs() < 1e-12);
    let paper = drag_coefficients(rho, &paper_drag_cases());
    assert!(!paper.all_inside);
    assert!(
        paper
            .frames
            .iter()
            .all(|f| f.cd > 8.0 * BLUFF_BODY_CD_RANGE[1])
    );
}

/// A frame turned by 45° about z: the diagonal of R J Rᵀ keeps I_x + I_y and I_z.
#[test]
fn a_turned_frame_passes_the_invariance_check() {
    let j = Matrix3::new(0.011, 0.0004, 0.0, 0.0004, 0.0112, 0.0, 0.0, 0.0, 0.0218);
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
    let jt = r.matrix() * j * r.matrix().transpose();
    let diag = |m: &Matrix3<f64>| [m[(0, 0)], m[(1, 1)], m[(2, 2)]];
    let v = inertia_invariance(diag(&j), diag(&jt));
    assert!(v.invariant, "{v:?}");
    assert!(v.planar_sum_difference.abs() < 1e-15);
    // The product of inertia shows up as I_x − I_y after the turn.
    assert!(!v.symmetric[1]);
    let symmetric = inertia_invariance([0.011, 0.011, 0.02], [0.011, 0.011, 0.02]);
    assert!(symmetric.invariant && symmetric.symmetric == [true, true]);
    // Rounding of the last printed digit is not a violation; twice as much is.
    let rounded = inertia_invariance([0.01105, 0.01111, 0.02179], [0.01106, 0.01111, 0.02179]);
    assert!(rounded.invariant);
    let off = inertia_invariance([0.01105, 0.01111, 0.02179], [0.01108, 0.01111, 0.02179]);
    assert!(!off.invariant);
}

#[test]
fn citations_are_judged_by_the_captions() {
    let caps = paper_captions();
    for c in &caps {
        assert!(
            c.quote.text.starts_with(&format!("Figure {}.", c.figure)),
            "{}",
            c.quote.text
        );
    }
    let q = quotes::HOVER_180_W;
    let cite = |cited: &[u8], each: &[Need], together: &[Need]| Citation {
        quote: q,
        cited: cited.to_vec(),
        each: each.to_vec(),
        together: together.to_vec(),
    };
    let r = check_citations(
        &caps,
        &[
            cite(&[17], &[Need::Power], &[]),
            cite(&[11], &[Need::Power], &[]),
            cite(&[99], &[Need::Power], &[]),
            cite(
                &[12, 15],
                &[Need::Response {
                    frame: None,
                    motion: Some(Motion::Roll),
                }],
                &[
                    Need::Response {
                        frame: Some(Frame::Plus),
                        motion: None,
                    },
                    Need::Response {
                        frame: Some(Frame::Cross),
                        motion: None,
                    },
                ],
            ),
        ],
    );
    let right: Vec<bool> = r.citations.iter().map(|c| c.right).collect();
    assert_eq!(right, [true, false, false, true]);
    assert_eq!(r.wrong, 2);
    let paper = check_citations(&caps, &results_citations());
    assert_eq!(paper.wrong, 3);
    for c in results_citations() {
        // Each cited number is in the sentence, or inside a range "a-b" it prints.
        let (lo, hi) = (c.cited[0], c.cited[c.cited.len() - 1]);
        let range = c.quote.text.contains(&format!("{lo}-{hi}"));
        for n in &c.cited {
            let named = c.quote.text.contains(&n.to_string());
            assert!(named || range, "{} cites {n}", c.quote.text);
        }
    }
}

#[test]
fn axis_names_are_judged_by_the_motion() {
    let right = AxisNaming {
        frame: Frame::Plus,
        motion: Motion::Pitch,
        named: BodyAxis::Y,
        quote: quotes::PLUS_PITCH_AXIS,
    };
    let wrong = AxisNaming {
        named: BodyAxis::X,
        ..right.clone()
    };
    assert!(axis_names(std::slice::from_ref(&right)).wrong.is_empty());
    assert_eq!(axis_names(&[right, wrong]).wrong.len(), 1);
    assert_eq!(axis_names(&paper_axis_namings()).wrong.len(), 1);
}

#[test]
fn residual_speeds_follow_the_mixer() {
    let p = PaperInputs::paper().unwrap();
    let w = residual_speed_wording(&p);
    assert_eq!(w.cases.len(), 6);
    let of = |frame, motion| {
        w.cases
            .iter()
            .find(|c| c.frame == frame && c.motion == motion)
            .unwrap()
            .omega_r
    };
    // Cross, pure roll: Ω_r stays 0 (round-off of Σ ±√w at Ω ≈ 400 rad/s).
    assert!(of(Frame::Cross, Motion::Roll).abs() < 1e-10);
    // Plus, roll: the closed form −u2²/(16 L² K_f² Ω_0³) to leading order (the next
    // term is smaller by (u2/(2 L K_f Ω_0²))² ≈ 5e-3).
    let omega0 = hover_speed_of(p.weight(), 4, p.kf);
    let u2 = Gains::PAPER.roll.kp * std::f64::consts::FRAC_PI_4;
    let lk = p.arm_length * p.kf;
    let lead = -u2 * u2 / (16.0 * lk * lk * omega0.powi(3));
    assert!((of(Frame::Plus, Motion::Roll) / lead - 1.0).abs() < 1e-2);
    // Yaw: the two frames' yaw rows are equal, so are their Ω_r.
    assert!((of(Frame::Plus, Motion::Yaw) - of(Frame::Cross, Motion::Yaw)).abs() < 1e-9);
    // A singular B gives no case rather than a NaN.
    let mut singular = p.clone();
    singular.b_cross = nalgebra::Matrix4::zeros();
    assert_eq!(residual_speed_wording(&singular).cases.len(), 3);
}

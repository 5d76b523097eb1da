//! Suite: the model check of conventions ([`quadspec::conventions`]) finds what it must.
//!
//! - The crate's own plus and cross conventions are found consistent with their own B
//!   (rows), their own mixer (the crate's [`Mixer`], inverted by SVD, not by the
//!   search), their own Ω_r and their spins, for random valid parameters.
//! - A frame relabelled at random (numbering, spins, axes, hub sign) is found under
//!   exactly that relabelling and its mirror image (front and back swapped with y, which
//!   no row of B can tell apart), and under exactly that relabelling once the places
//!   are stated too.
//! - A hand-made inconsistent equation is never found consistent: a roll or pitch row
//!   whose coefficients do not sum to zero (the rotors' centroid is the hub in every
//!   labelling), a yaw row with a zero coefficient (every rotor has a hub torque), a
//!   mixer whose thrust column does not sum to 1 (B's thrust row is (K_f, .., K_f) in
//!   every labelling), a recipe that raises more rotors than it lowers (it changes the
//!   thrust).
//!
//! Tolerances: the search's [`ROUND_OFF`] (scaled entries are 0, ±¼, ±½ or ±1, so any
//! mismatch is at least ¼, round-off a few 1e-16); integrality of a derived row is
//! asserted to 1e-12 before it is rounded to the printed integers.

use crate::strategies::{self, cases, valid};
use nalgebra::Matrix4;
use proptest::prelude::*;
use quadspec::conventions::{
    Component, Constants, LABELLINGS, LabelledFrame, Labelling, LabellingSet, PrintedRow,
    ROUND_OFF, Sense, Statement, consistent_set,
};
use quadspec::frame::Frame;
use quadspec::mixer::Mixer;
use quadspec::params::Params;

/// Rows u_k = Σ c_i Ω_i² from a scaled effectiveness matrix whose entries are integers.
fn rows_of(b: &Matrix4<f64>) -> Statement {
    let rows = (0..4)
        .map(|k| {
            let coefficients = std::array::from_fn(|i| {
                let v = b[(k, i)];
                assert!((v - v.round()).abs() < 1e-12, "entry {v} is not an integer");
                v.round() as i8
            });
            let component = [
                Component::Thrust,
                Component::Roll,
                Component::Pitch,
                Component::Yaw,
            ][k];
            PrintedRow {
                component,
                coefficients,
            }
        })
        .collect();
    Statement::Rows { rows }
}

fn mixer_of(m: &Matrix4<f64>) -> Statement {
    Statement::Mixer {
        lhs: vec![1, 2, 3, 4],
        rows: (0..4)
            .map(|i| std::array::from_fn(|j| Some(m[(i, j)])))
            .collect(),
    }
}

fn residual_of(c: [f64; 4]) -> Statement {
    Statement::ResidualSpeed {
        coefficients: c.map(|v| v.round() as i8),
    }
}

fn all_of(frame: Frame, statements: &[Statement], c: &Constants) -> LabellingSet {
    statements.iter().fold(
        (0..LABELLINGS).fold(LabellingSet::empty(), |mut s, i| {
            s.insert(i);
            s
        }),
        |acc, st| acc.intersection(&valid(consistent_set(frame, st, c), "the search")),
    )
}

fn only(indices: &[usize]) -> LabellingSet {
    let mut s = LabellingSet::empty();
    for &i in indices {
        s.insert(i);
    }
    s
}

fn labelling() -> impl Strategy<Value = Labelling> {
    (0..LABELLINGS).prop_map(|i| Labelling::from_index(i).expect("in range"))
}

fn constants(p: &Params) -> Constants {
    Constants::from_params(p)
}

proptest! {
    #![proptest_config(cases(16))]

    #[test]
    fn the_crate_conventions_are_found_with_their_own_b(
        frame in strategies::quad(),
        p in strategies::params(),
    ) {
        let c = constants(&p);
        let lf = valid(LabelledFrame::new(frame, p.arm_length, p.kf, p.kh), "quad");
        let g = valid(frame.geometry::<4>(p.arm_length), "quad");
        let u = lf.units();
        let d = Matrix4::from_diagonal(&nalgebra::Vector4::new(u.kf, u.lever, u.lever, u.kh));
        let d_inv = d.try_inverse().expect("positive units");
        let b = d_inv * g.effectiveness(p.kf, p.kh);
        let m = *valid(Mixer::new(&g, &p), "a valid frame").matrix() * d;
        let spins = g.rotors().map(|r| r.spin);
        let statements = [
            rows_of(&b),
            mixer_of(&m),
            residual_of(std::array::from_fn(|i| g.spin_signs()[i])),
            Statement::Spins { spins },
        ];
        let crate_index = Labelling::CRATE.index();
        for st in &statements {
            let s = valid(consistent_set(frame, st, &c), "the search");
            prop_assert!(s.contains(crate_index), "{st:?}");
        }
        let mirror = lf.mirrored(&Labelling::CRATE).index();
        prop_assert_eq!(all_of(frame, &statements, &c), only(&[crate_index, mirror]));
    }

    #[test]
    fn a_relabelled_frame_is_found_under_exactly_that_relabelling(
        frame in strategies::quad(),
        p in strategies::params(),
        l in labelling(),
    ) {
        let c = constants(&p);
        let lf = valid(LabelledFrame::new(frame, p.arm_length, p.kf, p.kh), "quad");
        let d = valid(lf.derive(&l), "a labelling of a preset");
        let mut statements = vec![
            rows_of(&d.b),
            residual_of(d.omega_r),
            Statement::Spins { spins: d.spins },
        ];
        if let Some(inv) = d.b.try_inverse().filter(|_| d.full_rank) {
            statements.push(mixer_of(&inv));
        }
        let mirror = lf.mirrored(&l);
        prop_assert_ne!(mirror, l);
        let found = all_of(frame, &statements, &c);
        prop_assert_eq!(&found, &only(&[l.index(), mirror.index()]));
        // Naming the places removes the mirror image (the plus frame's places are the
        // four directions; the cross frame has none of them, so only the plus is tried).
        if frame == Frame::Plus {
            use quadspec::conventions::Direction::*;
            let places = d.places.map(|[x, y]| {
                if x > 0.5 { Front } else if x < -0.5 { Back } else if y > 0.5 { Left } else { Right }
            });
            statements.push(Statement::Places { places });
            prop_assert_eq!(all_of(frame, &statements, &c), only(&[l.index()]));
        }
    }

    #[test]
    fn a_tilt_row_off_the_centroid_is_never_consistent(
        frame in strategies::quad(),
        coefficients in proptest::array::uniform4(-2i8..=2),
        pitch in any::<bool>(),
    ) {
        let sum: i32 = coefficients.iter().map(|&c| i32::from(c)).sum();
        // Make the sum non-zero: the rotors' centroid is the hub in every labelling,
        // so Σ y_i = Σ x_i = 0 and every roll or pitch row sums to zero.
        let mut coefficients = coefficients;
        if sum == 0 {
            coefficients[0] = if coefficients[0] < 2 { coefficients[0] + 1 } else { 1 };
        }
        let component = if pitch { Component::Pitch } else { Component::Roll };
        let st = Statement::Rows { rows: vec![PrintedRow { component, coefficients }] };
        let s = valid(consistent_set(frame, &st, &Constants::paper()), "the search");
        prop_assert!(s.is_empty(), "{coefficients:?} found under {} labellings", s.len());
    }

    #[test]
    fn a_yaw_row_with_a_rotor_missing_is_never_consistent(
        frame in strategies::quad(),
        signs in proptest::array::uniform4(prop_oneof![Just(-1i8), Just(1i8)]),
        missing in 0usize..4,
    ) {
        let mut coefficients = signs;
        coefficients[missing] = 0;
        let st = Statement::Rows {
            rows: vec![PrintedRow { component: Component::Yaw, coefficients }],
        };
        let s = valid(consistent_set(frame, &st, &Constants::paper()), "the search");
        prop_assert!(s.is_empty());
        // The must-pass twin: with every rotor present the row is found.
        let st = Statement::Rows {
            rows: vec![PrintedRow { component: Component::Yaw, coefficients: signs }],
        };
        let s = valid(consistent_set(frame, &st, &Constants::paper()), "the search");
        prop_assert!(!s.is_empty());
    }

    #[test]
    fn a_mixer_that_misses_the_thrust_is_never_consistent(
        frame in strategies::quad(),
        entries in proptest::array::uniform16(-1.0f64..1.0),
        excess in prop_oneof![-0.5f64..-1e-3, 1e-3f64..0.5],
    ) {
        let mut m = Matrix4::from_row_slice(&entries);
        let sum: f64 = (0..4).map(|i| m[(i, 0)]).sum();
        // Column 0 sums to 1 + excess: (B M)_00 = Σ_i M_i0 in every labelling.
        m[(0, 0)] += 1.0 + excess - sum;
        let s = valid(consistent_set(frame, &mixer_of(&m), &Constants::paper()), "the search");
        prop_assert!(s.is_empty());
        prop_assert!(excess.abs() > ROUND_OFF);
    }

    #[test]
    fn a_recipe_that_changes_the_thrust_is_never_consistent(
        frame in strategies::quad(),
        order in Just(vec![1u8, 2, 3, 4]).prop_shuffle(),
        // (raised, lowered) rotor counts that differ and fit in four rotors.
        (raised, lowered) in prop::sample::select(vec![
            (1usize, 0usize), (1, 2), (1, 3), (2, 0), (2, 1), (3, 0), (3, 1), (4, 0),
            (0, 1), (0, 2),
        ]),
    ) {
        let st = Statement::Recipe {
            raise: order[..raised].to_vec(),
            lower: order[raised..raised + lowered].to_vec(),
            component: Component::Roll,
            sense: Sense::Either,
        };
        let s = valid(consistent_set(frame, &st, &Constants::paper()), "the search");
        prop_assert!(s.is_empty());
    }
}

//! Suite 1: mixer invertibility.
//!
//! Laws (all exact in exact arithmetic; tolerances are round-off scaled by the
//! condition number of the row-scaled B, κ, which the mixer reports):
//! - B · B⁺ = I for every preset and every random full-rank layout of 4, 6 or 8 rotors.
//! - B⁺ (B w) = w for every w in the row space of B (every w for 4 rotors); for more
//!   rotors B⁺ B is the orthogonal projector onto that space, so B (B⁺ B w − w) = 0.
//! - A rank-deficient layout (one spin for all, rotors on one line, adjacent pairs
//!   spinning alike) is rejected with a typed geometry error.
//! - With equal motors the cross frame's roll and pitch authority (largest moment
//!   inside the motor limits) is exactly √2 times the plus frame's; thrust and yaw
//!   authority are equal.

use crate::strategies::{self, cases, ranges, valid};
use nalgebra::{DMatrix, Matrix4, SMatrix, SVector, Vector4};
use proptest::prelude::*;
use quadspec::error::{Error, LayoutFault};
use quadspec::frame::{Frame, Geometry, Rotor, Spin};
use quadspec::mixer::{Limits, Mixer};
use quadspec::params::Params;

/// Round-off allowance per unit of condition number: a backward-stable 4 × 4 solve has
/// relative error ≲ c n ε κ with a small c; 64 ε leaves room for the row scaling and the
/// eigenvalue-based inverse of B Bᵀ.
const ROUND_OFF: f64 = 64.0 * f64::EPSILON;

/// Checks B · M = I with the rows of B scaled to unit norm (so that the entries are
/// dimensionless): max |S B M S⁻¹ − I| ≤ ROUND_OFF · κ.
pub fn check_right_inverse<const R: usize>(
    b: &SMatrix<f64, 4, R>,
    m: &SMatrix<f64, R, 4>,
    kappa: f64,
) -> Result<(), String> {
    let s = Matrix4::from_diagonal(&Vector4::from_fn(|k, _| 1.0 / b.row(k).norm()));
    let s_inv = Matrix4::from_diagonal(&Vector4::from_fn(|k, _| b.row(k).norm()));
    let err = (s * b * m * s_inv - Matrix4::identity()).amax();
    let tol = ROUND_OFF * kappa;
    if err <= tol {
        Ok(())
    } else {
        Err(format!("|S B B⁺ S⁻¹ − I| = {err:e} > {tol:e}"))
    }
}

/// Checks B⁺ (B w) = w for w = B⁺ u (in the row space of B), and B (B⁺ B v − v) = 0 for
/// any v, to ROUND_OFF · κ relative to |w| (resp. |B v|).
pub fn check_round_trip<const R: usize>(
    b: &SMatrix<f64, 4, R>,
    m: &SMatrix<f64, R, 4>,
    kappa: f64,
    u: &Vector4<f64>,
    v: &SVector<f64, R>,
) -> Result<(), String> {
    let w = m * u;
    let back = m * (b * w);
    let err = (back - w).amax();
    let tol = ROUND_OFF * kappa * w.amax();
    if err > tol {
        return Err(format!("|B⁺ B w − w| = {err:e} > {tol:e} for w = {w:?}"));
    }
    let s = Matrix4::from_diagonal(&Vector4::from_fn(|k, _| 1.0 / b.row(k).norm()));
    let resid = s * b * (m * (b * v) - v);
    let scale = (s * b).abs() * v.abs();
    for k in 0..4 {
        if resid[k].abs() > ROUND_OFF * kappa * scale[k] {
            return Err(format!(
                "B (B⁺ B v − v) row {k} = {:e} is not round-off",
                resid[k]
            ));
        }
    }
    Ok(())
}

/// Authority of each wrench component: the largest (B w)_k over the box
/// w ∈ [w_min, w_max]^R, a linear programme solved per row in closed form
/// (each rotor at the end of its range that its coefficient favours).
pub fn authority<const R: usize>(b: &SMatrix<f64, 4, R>, limits: &Limits) -> Vector4<f64> {
    Vector4::from_fn(|k, _| {
        b.row(k)
            .iter()
            .map(|c| (c * limits.w_max).max(c * limits.w_min))
            .sum()
    })
}

/// Checks the authority ratios cross/plus: √2 for roll and pitch, 1 for thrust and yaw,
/// to 16 ε (a handful of roundings in the sums and in the rotor positions).
pub fn check_authority_ratio(
    plus: &SMatrix<f64, 4, 4>,
    cross: &SMatrix<f64, 4, 4>,
    limits: &Limits,
) -> Result<(), String> {
    let (ap, ac) = (authority(plus, limits), authority(cross, limits));
    let want = [1.0, std::f64::consts::SQRT_2, std::f64::consts::SQRT_2, 1.0];
    for k in 0..4 {
        let ratio = ac[k] / ap[k];
        if (ratio - want[k]).abs() > 16.0 * f64::EPSILON * want[k] {
            return Err(format!(
                "authority ratio of row {k} is {ratio:.17}, want {:.17}",
                want[k]
            ));
        }
    }
    Ok(())
}

fn check_mixer<const R: usize>(
    mixer: &Mixer<R>,
    u: &Vector4<f64>,
    v: &SVector<f64, R>,
) -> Result<(), String> {
    let (b, m, k) = (
        mixer.effectiveness(),
        mixer.matrix(),
        mixer.condition_number(),
    );
    check_right_inverse(b, m, k)?;
    check_round_trip(b, m, k, u, v)
}

/// The condition number of the row-scaled B, computed here from its singular values,
/// independently of the mixer's eigenvalue route.
fn condition_by_svd<const R: usize>(b: &SMatrix<f64, 4, R>) -> f64 {
    let s = Matrix4::from_diagonal(&Vector4::from_fn(|k, _| 1.0 / b.row(k).norm()));
    let bs = DMatrix::from_iterator(4, R, (s * b).iter().copied());
    let sv = bs.singular_values();
    sv.max() / sv.min()
}

fn wrench() -> impl Strategy<Value = Vector4<f64>> {
    (0.1..30.0f64, -2.0..2.0f64, -2.0..2.0f64, -0.5..0.5f64)
        .prop_map(|(a, b, c, d)| Vector4::new(a, b, c, d))
}

fn squares<const R: usize>() -> impl Strategy<Value = SVector<f64, R>> {
    prop::array::uniform::<_, R>(0.0..1e6f64).prop_map(SVector::from)
}

proptest! {
    #![proptest_config(cases(32))]

    #[test]
    fn mixer_inverts_b_for_every_preset(p in strategies::params(), u in wrench(), v4 in squares::<4>(), v6 in squares::<6>(), v8 in squares::<8>()) {
        for frame in Frame::ALL {
            let r = match frame.rotor_count() {
                4 => Mixer::new(&valid(frame.geometry::<4>(p.arm_length), "preset"), &p).map(|m| check_mixer(&m, &u, &v4)),
                6 => Mixer::new(&valid(frame.geometry::<6>(p.arm_length), "preset"), &p).map(|m| check_mixer(&m, &u, &v6)),
                _ => Mixer::new(&valid(frame.geometry::<8>(p.arm_length), "preset"), &p).map(|m| check_mixer(&m, &u, &v8)),
            };
            let r = r.map_err(|e| TestCaseError::fail(format!("{frame}: {e}")))?;
            r.map_err(|e| TestCaseError::fail(format!("{frame}: {e}")))?;
        }
    }

    #[test]
    fn mixer_inverts_b_for_random_quads(p in strategies::params(), g in strategies::geometry::<4>(0.3), u in wrench(), v in squares::<4>()) {
        let mixer = Mixer::new(&g, &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
        check_mixer(&mixer, &u, &v).map_err(TestCaseError::fail)?;
        // The mixer's κ agrees with an SVD (to its own round-off).
        let k = condition_by_svd(mixer.effectiveness());
        prop_assert!((k - mixer.condition_number()).abs() <= 1e-8 * k, "{k} vs {}", mixer.condition_number());
    }

    #[test]
    fn mixer_inverts_b_for_random_hexas(p in strategies::params(), g in strategies::geometry::<6>(0.3), u in wrench(), v in squares::<6>()) {
        let mixer = Mixer::new(&g, &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
        check_mixer(&mixer, &u, &v).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn mixer_inverts_b_for_random_octos(p in strategies::params(), g in strategies::geometry::<8>(0.3), u in wrench(), v in squares::<8>()) {
        let mixer = Mixer::new(&g, &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
        check_mixer(&mixer, &u, &v).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn rank_deficient_layouts_are_rejected((g, kind) in strategies::rank_deficient(), p in strategies::params()) {
        match Mixer::new(&g, &p) {
            Err(Error::Layout { fault: LayoutFault::OneSpin { .. } | LayoutFault::RankDeficient { .. } | LayoutFault::NoAuthority { .. }, .. }) => {}
            Err(e) => prop_assert!(false, "{kind:?}: wrong error {e}"),
            Ok(m) => prop_assert!(false, "{kind:?} accepted with κ = {:e}", m.condition_number()),
        }
    }

    #[test]
    fn cross_roll_and_pitch_authority_is_sqrt2_times_plus(p in strategies::params(), w_min_frac in 0.0..0.3f64) {
        let mp = Mixer::new(&valid(Frame::Plus.geometry::<4>(p.arm_length), "plus"), &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let mc = Mixer::new(&valid(Frame::Cross.geometry::<4>(p.arm_length), "cross"), &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // The box: the mixer's limits, with a finite top when there is no upper limit
        // (authority is then unbounded; any finite top shows the same ratios).
        let lim = mp.limits();
        let w_max = if lim.w_max.is_finite() { lim.w_max } else { 4.0 * mp.hover()[0] };
        let limits = Limits { w_min: w_min_frac * mp.hover()[0], w_max };
        prop_assert_eq!(mp.limits(), mc.limits());
        check_authority_ratio(mp.effectiveness(), mc.effectiveness(), &limits).map_err(TestCaseError::fail)?;
    }
}

/// Mutations through the public seams: each check rejects a deliberately wrong input.
mod mutations {
    use super::*;

    fn paper_mixer(frame: Frame) -> Mixer<4> {
        let p = Params::paper_plus();
        valid(
            Mixer::new(&valid(frame.geometry::<4>(p.arm_length), "preset"), &p),
            "mixer",
        )
    }

    #[test]
    fn swapped_mixer_columns_are_not_an_inverse() {
        let mx = paper_mixer(Frame::Plus);
        let mut m = *mx.matrix();
        m.swap_columns(1, 2); // roll and pitch outputs swapped
        assert!(check_right_inverse(mx.effectiveness(), &m, mx.condition_number()).is_err());
        let mut m = *mx.matrix();
        m.swap_rows(1, 3); // motors 2 and 4 swapped
        assert!(check_right_inverse(mx.effectiveness(), &m, mx.condition_number()).is_err());
        let u = Vector4::new(8.0, 0.1, 0.0, 0.0);
        assert!(
            check_round_trip(
                mx.effectiveness(),
                &m,
                mx.condition_number(),
                &u,
                &SVector::zeros()
            )
            .is_err()
        );
    }

    #[test]
    fn flipped_sign_in_b_is_caught() {
        let mx = paper_mixer(Frame::Cross);
        let mut b = *mx.effectiveness();
        b[(2, 0)] = -b[(2, 0)]; // rotor 1's pitch arm sign flipped
        assert!(check_right_inverse(&b, mx.matrix(), mx.condition_number()).is_err());
    }

    #[test]
    fn arm_measured_along_the_axes_breaks_the_sqrt2_ratio() {
        // A "cross" with its rotors at (±L, ±L) (the arm length misread as the offset
        // along each body axis): ratio 2 instead of √2.
        let p = Params::paper_plus();
        let l = p.arm_length;
        let r = |x, y, spin| Rotor { x, y, spin };
        let (cw, ccw) = (Spin::Clockwise, Spin::CounterClockwise);
        let wrong = valid(
            Geometry::new(
                "wrong-cross",
                [r(l, -l, cw), r(-l, -l, ccw), r(-l, l, cw), r(l, l, ccw)],
            ),
            "wrong cross",
        );
        let plus = paper_mixer(Frame::Plus);
        let limits = plus.limits();
        assert!(
            check_authority_ratio(
                plus.effectiveness(),
                &wrong.effectiveness(p.kf, p.kh),
                &limits
            )
            .is_err()
        );
        let cross = paper_mixer(Frame::Cross);
        assert!(
            check_authority_ratio(plus.effectiveness(), cross.effectiveness(), &limits).is_ok()
        );
    }

    #[test]
    fn the_named_ranges_admit_the_paper_values() {
        // The strategies cover the paper's vehicle (else the suite would test others).
        let p = Params::paper_plus();
        assert!(ranges::MASS.contains(&p.mass) && ranges::ARM.contains(&p.arm_length));
        assert!(ranges::KF.contains(&p.kf) && ranges::KH_OVER_KF.contains(&(p.kh / p.kf)));
        assert!(ranges::JR.contains(&p.jr) && ranges::INERTIA.contains(&p.inertia[0]));
    }
}

//! Suite: the attainable moment set (control authority).
//!
//! Laws:
//! - the support function (a continuous knapsack, solved by sorting) equals the
//!   maximum of d·m over the images of the slice's vertices, enumerated by brute force,
//!   for random 4-, 6- and 8-rotor frames, collectives and directions; the largest pure
//!   moment (an exact enumeration of basic solutions) equals the ray's exit through the
//!   convex hull's facets, and is attainable while a step beyond it is not;
//! - a frame turned by an angle about z has the set turned by that angle in the
//!   roll-pitch plane (same support values, pure moments and volume);
//! - the hull's volume equals a Monte Carlo estimate (membership decided by the exact
//!   feasibility of B w = (T, m) in the box, not by the hull) within four standard
//!   errors at a fixed seed, and the facets' own volume formula;
//! - plus and cross: the support function and the largest pure moment along the body
//!   axes follow the closed forms of `quadspec::authority` in the motor limits and the
//!   collective: the pure ratio cross/plus is √2 everywhere, the support ratio only at
//!   the middle of the motor range;
//! - a motor range shrunk to a point gives a point; a collective outside the range is a
//!   typed error naming the range.

use crate::strategies::{self, cases, valid};
use nalgebra::Vector3;
use proptest::prelude::*;
use quadspec::authority::{AttainableSet, FEASIBLE};
use quadspec::error::{AuthorityFault, Error};
use quadspec::frame::{Frame, Geometry, Rotor};
use quadspec::mixer::{Limits, Mixer};
use quadspec::params::{Params, UpperLimit};
use quadspec::stats::Stream;
use std::f64::consts::SQRT_2;

/// Relative tolerance between two exact computations of one number by different sums
/// (the knapsack's sorted sum against a vertex's sum; a 3 × 3 solve against a facet
/// plane): each is a sum of n ≤ 8 products, a few ε each, and the basic solutions are
/// accepted up to FEASIBLE = 1e−9 of Ω²_max outside the box, so a computed maximum may
/// exceed the exact one by that fraction of the moment scale. 1e−8 covers both with a
/// margin of ten and is far below any difference that matters (1e−8 N·m).
const EXACT: f64 = 10.0 * FEASIBLE;

/// The moment scale of a set: Σ_i |B_m column i| Ω²_max, the largest moment any rotor
/// combination could reach, to which the tolerances are relative.
fn scale(set: &AttainableSet) -> f64 {
    let p = set
        .polytope()
        .map(|p| p.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max));
    p.unwrap_or(1.0).max(f64::MIN_POSITIVE)
}

/// The set of `geometry` with `params` at `fraction` of its collective range.
fn set_at<const R: usize>(g: &Geometry<R>, p: &Params, fraction: f64) -> AttainableSet {
    let mixer = valid(Mixer::new(g, p), "a strategy's mixer");
    let hover = valid(
        AttainableSet::new(g.name(), &mixer, p.weight()),
        "hover set",
    );
    let (lo, hi) = hover.collective_range();
    valid(
        AttainableSet::new(g.name(), &mixer, lo + fraction * (hi - lo)),
        "a collective inside the range",
    )
}

/// Checks `h` against the maximum of d·m over the images of the slice vertices, and
/// that no vertex exceeds it.
pub fn check_support(set: &AttainableSet, d: &Vector3<f64>, h: f64) -> Result<(), String> {
    let d = d.normalize();
    let best = set
        .slice_vertices()
        .iter()
        .map(|w| d.dot(&set.moment(w)))
        .fold(f64::NEG_INFINITY, f64::max);
    let tol = EXACT * scale(set);
    if (h - best).abs() <= tol {
        Ok(())
    } else {
        Err(format!(
            "h = {h} but the slice vertices reach {best} (tolerance {tol:e})"
        ))
    }
}

/// Checks the pure moment `p` along `d` against the exit of the ray s d through the
/// hull's facets, and that p d is attainable while (p + margin) d is not.
pub fn check_pure(set: &AttainableSet, d: &Vector3<f64>, p: f64) -> Result<(), String> {
    let d = d.normalize();
    let poly = set.polytope().map_err(|e| e.to_string())?;
    let exit = poly
        .facets
        .iter()
        .filter(|f| f.normal.dot(&d) > 0.0)
        .map(|f| f.offset / f.normal.dot(&d))
        .fold(f64::INFINITY, f64::min);
    let s = scale(set);
    // The exit divides by n·d of the facet it leaves through; for a facet nearly
    // parallel to d that division loses accuracy, so the tolerance grows as 1/(n·d)
    // (capped at a thousandfold). The attainability tests below are exact either way.
    let through = poly
        .facets
        .iter()
        .filter(|f| f.normal.dot(&d) > 0.0)
        .map(|f| (f.offset / f.normal.dot(&d), f.normal.dot(&d)))
        .fold((f64::INFINITY, 1.0), |a, b| if b.0 < a.0 { b } else { a })
        .1;
    let tol = EXACT * s / through.max(1e-3);
    if (p - exit).abs() > tol {
        return Err(format!(
            "p = {p} but the ray leaves the hull at {exit} (tolerance {tol:e})"
        ));
    }
    if !set.attains(&(d * p)) {
        return Err(format!("p d = {:?} is not attainable", d * p));
    }
    // One part in a thousand of the scale beyond is outside: far above FEASIBLE.
    if set.attains(&(d * (p + 1e-3 * s))) {
        return Err(format!("a moment beyond p = {p} along d is attainable"));
    }
    Ok(())
}

fn support_case<const R: usize>(
    g: &Geometry<R>,
    p: &Params,
    fraction: f64,
    d: &Vector3<f64>,
) -> Result<(), TestCaseError> {
    let set = set_at(g, p, fraction);
    let h = set
        .support(d)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    check_support(&set, d, h.value).map_err(TestCaseError::fail)?;
    // The maximiser is in the slice and delivers its value.
    prop_assert!(
        set.attains(&h.moment),
        "support point {:?} not attainable",
        h.moment
    );
    Ok(())
}

fn pure_case<const R: usize>(
    g: &Geometry<R>,
    p: &Params,
    d: &Vector3<f64>,
) -> Result<(), TestCaseError> {
    let set = set_at(g, p, hover_fraction::<R>(g, p));
    let pure = set
        .pure(d)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    check_pure(&set, d, pure).map_err(TestCaseError::fail)?;
    let h = set
        .support(d)
        .map_err(|e| TestCaseError::fail(e.to_string()))?
        .value;
    prop_assert!(pure <= h + EXACT * scale(&set), "p = {pure} > h = {h}");
    Ok(())
}

/// The fraction of the collective range at which the vehicle hovers (0 is attainable
/// there, which the pure moment needs).
fn hover_fraction<const R: usize>(g: &Geometry<R>, p: &Params) -> f64 {
    let mixer = valid(Mixer::new(g, p), "a strategy's mixer");
    let set = valid(
        AttainableSet::new(g.name(), &mixer, p.weight()),
        "hover set",
    );
    let (lo, hi) = set.collective_range();
    (p.weight() - lo) / (hi - lo)
}

/// `g` turned by `angle` about z.
fn turned<const R: usize>(g: &Geometry<R>, angle: f64) -> Geometry<R> {
    let (s, c) = angle.sin_cos();
    let rotors = g.rotors().map(|r| Rotor {
        x: c * r.x - s * r.y,
        y: s * r.x + c * r.y,
        spin: r.spin,
    });
    valid(Geometry::new("turned", rotors), "a turned geometry")
}

/// A moment direction turned by `angle` in the roll-pitch plane.
fn turn(d: &Vector3<f64>, angle: f64) -> Vector3<f64> {
    let (s, c) = angle.sin_cos();
    Vector3::new(c * d.x - s * d.y, s * d.x + c * d.y, d.z)
}

/// Checks that the set of `g` turned by `angle` has, along d turned by `applied`, the
/// support value, pure moment and volume of the set of `g` along d.
pub fn check_turned<const R: usize>(
    g: &Geometry<R>,
    p: &Params,
    angle: f64,
    applied: f64,
    d: &Vector3<f64>,
) -> Result<(), String> {
    let e = |e: Error| e.to_string();
    let a = AttainableSet::of_geometry(g, p, None).map_err(e)?;
    let b = AttainableSet::of_geometry(&turned(g, angle), p, None).map_err(e)?;
    let rd = turn(d, applied);
    let tol = EXACT * scale(&a);
    let (ha, hb) = (
        a.support(d).map_err(e)?.value,
        b.support(&rd).map_err(e)?.value,
    );
    if (ha - hb).abs() > tol {
        return Err(format!("support {ha} turned to {hb}"));
    }
    let (pa, pb) = (a.pure(d).map_err(e)?, b.pure(&rd).map_err(e)?);
    if (pa - pb).abs() > tol {
        return Err(format!("pure moment {pa} turned to {pb}"));
    }
    let (va, vb) = (
        a.polytope().map_err(e)?.volume,
        b.polytope().map_err(e)?.volume,
    );
    // Volumes are sums of products of three coordinates: relative round-off.
    if (va - vb).abs() > EXACT * va {
        return Err(format!("volume {va} turned to {vb}"));
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(24))]

    #[test]
    fn support_equals_the_maximum_over_the_slice_vertices_4(p in strategies::limited_params(4), g in strategies::geometry::<4>(0.3), f in 0.02..0.98f64, d in strategies::moment_direction()) {
        support_case(&g, &p, f, &d)?;
    }

    #[test]
    fn support_equals_the_maximum_over_the_slice_vertices_6(p in strategies::limited_params(6), g in strategies::geometry::<6>(0.3), f in 0.02..0.98f64, d in strategies::moment_direction()) {
        support_case(&g, &p, f, &d)?;
    }

    #[test]
    fn support_equals_the_maximum_over_the_slice_vertices_8(p in strategies::limited_params(8), g in strategies::geometry::<8>(0.3), f in 0.02..0.98f64, d in strategies::moment_direction()) {
        support_case(&g, &p, f, &d)?;
    }

    #[test]
    fn pure_moment_is_where_the_ray_leaves_the_hull_4(p in strategies::limited_params(4), g in strategies::geometry::<4>(0.3), d in strategies::moment_direction()) {
        pure_case(&g, &p, &d)?;
    }

    #[test]
    fn pure_moment_is_where_the_ray_leaves_the_hull_6(p in strategies::limited_params(6), g in strategies::geometry::<6>(0.3), d in strategies::moment_direction()) {
        pure_case(&g, &p, &d)?;
    }

    #[test]
    fn pure_moment_is_where_the_ray_leaves_the_hull_8(p in strategies::limited_params(8), g in strategies::geometry::<8>(0.3), d in strategies::moment_direction()) {
        pure_case(&g, &p, &d)?;
    }

    #[test]
    fn a_turned_frame_has_the_turned_set(p in strategies::limited_params(6), g in strategies::geometry::<6>(0.3), angle in -3.2..3.2f64, d in strategies::moment_direction()) {
        check_turned(&g, &p, angle, angle, &d).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn a_turned_quad_has_the_turned_set(p in strategies::limited_params(4), g in strategies::geometry::<4>(0.3), angle in -3.2..3.2f64, d in strategies::moment_direction()) {
        check_turned(&g, &p, angle, angle, &d).map_err(TestCaseError::fail)?;
    }
}

/// The closed forms of `quadspec::authority`'s module docs along +roll for a quad
/// with mean Ω² w̄, bounds [a, b], arm L and K_f, K_h: (support, pure) of roll, and
/// (support = pure) of yaw.
pub fn closed_form(
    frame: Frame,
    l: f64,
    kf: f64,
    kh: f64,
    a: f64,
    b: f64,
    wbar: f64,
) -> (f64, f64, f64) {
    let (rho, delta) = (wbar - a, b - a);
    let yaw = 4.0 * kh * rho.min(delta - rho);
    match frame {
        Frame::Plus => (
            l * kf * (4.0 * rho).min(delta).min(4.0 * (delta - rho)),
            2.0 * l * kf * rho.min(delta - rho),
            yaw,
        ),
        _ => {
            let v = 2.0 * SQRT_2 * l * kf * rho.min(delta - rho);
            (v, v, yaw)
        }
    }
}

/// Checks the computed roll, pitch and yaw measures of `frame` with `p` at collective
/// `t` against `form`, along ± each body axis.
pub fn check_closed_form(
    frame: Frame,
    p: &Params,
    t: f64,
    form: impl Fn(Frame, f64, f64, f64, f64, f64, f64) -> (f64, f64, f64),
) -> Result<(), String> {
    let e = |e: Error| e.to_string();
    let set = AttainableSet::preset(frame, p, Some(t)).map_err(e)?;
    let lim = set.limits();
    let (h, pure, yaw) = form(
        frame,
        p.arm_length,
        p.kf,
        p.kh,
        lim.w_min,
        lim.w_max,
        t / (4.0 * p.kf),
    );
    let tol = EXACT * scale(&set);
    for d in [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()] {
        let got = (set.support(&d).map_err(e)?.value, set.pure(&d).map_err(e)?);
        if (got.0 - h).abs() > tol || (got.1 - pure).abs() > tol {
            return Err(format!(
                "{frame} along {d:?}: (h, p) = {got:?}, closed form ({h}, {pure})"
            ));
        }
    }
    for d in [Vector3::z(), -Vector3::z()] {
        let got = (set.support(&d).map_err(e)?.value, set.pure(&d).map_err(e)?);
        if (got.0 - yaw).abs() > tol || (got.1 - yaw).abs() > tol {
            return Err(format!("{frame} yaw: (h, p) = {got:?}, closed form {yaw}"));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn plus_and_cross_body_axes_follow_the_closed_forms(frame in strategies::quad(), p in strategies::limited_params(4), ratio in 1.2..8.0f64, f in 0.0..=1.0f64) {
        let p = valid(p.with(|s| s.thrust_to_weight = UpperLimit::ThrustToWeight(ratio)), "a ratio above 1");
        let set = valid(AttainableSet::preset(frame, &p, None), "hover set");
        let (lo, hi) = set.collective_range();
        check_closed_form(frame, &p, lo + f * (hi - lo), closed_form).map_err(TestCaseError::fail)?;
    }
}

/// The ratio cross/plus along roll: √2 for the pure moment at every collective; for
/// the support function √2 at the middle of the range and 1/√2 near either end.
#[test]
fn cross_to_plus_ratio_is_root_two_for_the_pure_moment_and_only_mid_range_for_the_support() {
    let p = valid(
        Params::paper_plus().with(|s| s.thrust_to_weight = UpperLimit::ThrustToWeight(2.0)),
        "ratio 2",
    );
    let at = |frame: Frame, f: f64| {
        let s = valid(AttainableSet::preset(frame, &p, None), "hover");
        let (lo, hi) = s.collective_range();
        let s = valid(
            AttainableSet::preset(frame, &p, Some(lo + f * (hi - lo))),
            "inside",
        );
        (
            valid(s.support(&Vector3::x()), "h").value,
            valid(s.pure(&Vector3::x()), "p"),
        )
    };
    for (f, support_ratio) in [
        (0.5, SQRT_2),
        (0.1, 1.0 / SQRT_2),
        (0.9, 1.0 / SQRT_2),
        (0.375, 1.5 / SQRT_2),
    ] {
        let (hp, pp) = at(Frame::Plus, f);
        let (hc, pc) = at(Frame::Cross, f);
        // Ratios of two exact values: EXACT relative.
        assert!(
            (pc / pp - SQRT_2).abs() < EXACT,
            "pure ratio {} at {f}",
            pc / pp
        );
        assert!(
            (hc / hp - support_ratio).abs() < EXACT,
            "support ratio {} at {f}",
            hc / hp
        );
    }
}

/// Monte Carlo volume: `samples` uniform points in the box around the vertices, each
/// decided by the exact feasibility of B w = (T, m) (not by the hull); returns the
/// estimate and its standard error.
fn monte_carlo_volume(set: &AttainableSet, samples: u64, seed: u64) -> (f64, f64) {
    let poly = valid(set.polytope(), "polytope");
    let lo = poly
        .vertices
        .iter()
        .fold(Vector3::repeat(f64::INFINITY), |a, v| a.inf(v));
    let hi = poly
        .vertices
        .iter()
        .fold(Vector3::repeat(f64::NEG_INFINITY), |a, v| a.sup(v));
    let span = hi - lo;
    let box_volume = span.x * span.y * span.z;
    let mut hits = 0u64;
    for i in 0..samples {
        let mut r = Stream::new(seed, i);
        let m = lo
            + Vector3::new(
                r.uniform() * span.x,
                r.uniform() * span.y,
                r.uniform() * span.z,
            );
        if set.attains(&m) {
            hits += 1;
        }
    }
    let q = hits as f64 / samples as f64;
    (
        box_volume * q,
        box_volume * (q * (1.0 - q) / samples as f64).sqrt(),
    )
}

/// Checks `volume` against the Monte Carlo estimate: within four standard errors (a
/// correct volume fails this with probability 6e−5 at a random seed; the seed is fixed,
/// so the test is deterministic).
pub fn check_volume(set: &AttainableSet, volume: f64, samples: u64) -> Result<(), String> {
    let (mc, se) = monte_carlo_volume(set, samples, 20_240_601);
    if (volume - mc).abs() <= 4.0 * se {
        Ok(())
    } else {
        Err(format!(
            "{}: volume {volume} vs Monte Carlo {mc} ± {se}",
            set.frame()
        ))
    }
}

#[test]
fn volume_equals_a_monte_carlo_estimate() {
    for frame in Frame::ALL {
        let set = valid(
            AttainableSet::preset(frame, &frame.paper_params(), None),
            "preset",
        );
        let poly = valid(set.polytope(), "polytope");
        // 4000 samples for the quads and 1500 for the larger frames, whose exact
        // membership test enumerates more bases; four standard errors are then
        // 6 % to 10 % of the volume.
        let samples = if frame.rotor_count() == 4 { 4000 } else { 1500 };
        check_volume(&set, poly.volume, samples).unwrap();
        // The facets' volume (divergence theorem) agrees with the hull crate's to
        // round-off of sums of products of three coordinates.
        let v = poly.hull_volume;
        assert!(
            (v - poly.volume).abs() < EXACT * poly.volume,
            "{frame}: {v} vs {}",
            poly.volume
        );
    }
}

#[test]
fn a_motor_range_shrunk_to_a_point_gives_a_point() {
    for frame in Frame::QUADS {
        let p = frame.paper_params();
        let g = valid(frame.geometry::<4>(p.arm_length), "preset");
        let mixer = valid(Mixer::new(&g, &p), "mixer");
        let w = p.weight() / (4.0 * p.kf);
        let point = Limits { w_min: w, w_max: w };
        let set = valid(
            AttainableSet::with_limits(frame.name(), &mixer, point, p.weight()),
            "a point range",
        );
        let poly = valid(set.polytope(), "polytope");
        assert_eq!(poly.vertices.len(), 1, "{frame}");
        assert!(poly.facets.is_empty() && poly.volume == 0.0, "{frame}");
        assert_eq!(poly.inscribed_radius(), Some(0.0));
        // Every measure is 0 to the round-off of B w: a sum of four moments of
        // L K_f w each, a few ε of each (64 ε of their sum allows for the sorting's
        // sums of Ω² as well).
        let tol = 64.0 * f64::EPSILON * 4.0 * p.arm_length * p.kf * w;
        for d in [Vector3::x(), Vector3::new(1.0, -2.0, 0.5)] {
            let h = valid(set.support(&d), "h").value;
            let pure = valid(set.pure(&d), "p");
            assert!(
                h.abs() < tol && pure.abs() < tol,
                "{frame}: h {h}, p {pure}, tolerance {tol}"
            );
        }
        // Must-fail: a range that is not a point gives a solid.
        let wide = Limits {
            w_min: 0.5 * w,
            w_max: 1.5 * w,
        };
        let solid = valid(
            AttainableSet::with_limits(frame.name(), &mixer, wide, p.weight()),
            "a range",
        );
        assert!(valid(solid.polytope(), "polytope").volume > 0.0);
    }
}

#[test]
fn a_collective_outside_the_range_is_a_typed_error() {
    let p = Params::paper_plus();
    let hover = valid(AttainableSet::preset(Frame::Plus, &p, None), "hover");
    let (lo, hi) = hover.collective_range();
    for t in [hi * 1.001, lo - 0.1, -1.0] {
        let e = AttainableSet::preset(Frame::Plus, &p, Some(t)).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Authority {
                    fault: AuthorityFault::CollectiveOutside { .. },
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(
            e.is_bad_input() && e.to_string().contains("outside the range"),
            "{e}"
        );
    }
    assert!(
        AttainableSet::preset(Frame::Plus, &p, Some(f64::NAN))
            .unwrap_err()
            .is_bad_input()
    );
    // Must-fail of the check itself: the ends of the range are inside.
    assert!(AttainableSet::preset(Frame::Plus, &p, Some(hi)).is_ok());
    let free = valid(
        p.with(|s| s.thrust_to_weight = UpperLimit::None),
        "no limit",
    );
    let e = AttainableSet::preset(Frame::Plus, &free, None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Authority {
                fault: AuthorityFault::Unbounded,
                ..
            }
        ),
        "{e:?}"
    );
}

/// Each check above rejects a broken input.
#[test]
fn the_checks_catch_broken_sets() {
    let p = Params::paper_plus();
    let plus = valid(AttainableSet::preset(Frame::Plus, &p, None), "plus");
    let d = Vector3::new(0.3, -0.8, 0.5);
    // The knapsack filled in the wrong order gives the minimum, −h(−d).
    let wrong = -valid(plus.support(&-d), "h").value;
    assert!(check_support(&plus, &d, wrong).is_err());
    // A pure moment off by 1 %.
    let pure = valid(plus.pure(&d), "p");
    assert!(check_pure(&plus, &d, 1.01 * pure).is_err());
    // The turn applied the wrong way.
    let g = valid(Frame::Plus.geometry::<4>(p.arm_length), "plus");
    assert!(check_turned(&g, &p, 0.4, -0.4, &Vector3::new(1.0, 0.2, 0.1)).is_err());
    // A volume 15 % too large.
    let v = valid(plus.polytope(), "polytope").volume;
    assert!(check_volume(&plus, 1.15 * v, 4000).is_err());
    // The plus and cross closed forms swapped, off the middle of the range.
    let swapped = |f: Frame, l, kf, kh, a, b, w| {
        let other = if f == Frame::Plus {
            Frame::Cross
        } else {
            Frame::Plus
        };
        closed_form(other, l, kf, kh, a, b, w)
    };
    assert!(check_closed_form(Frame::Plus, &p, 0.7 * p.weight(), swapped).is_err());
    assert!(check_closed_form(Frame::Cross, &p, 0.7 * p.weight(), swapped).is_err());
}

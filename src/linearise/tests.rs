use super::*;
use crate::dynamics::{euler_from_quaternion, quaternion_rate};

#[test]
fn euler_kinematics_match_the_quaternion_flow() {
    // d/dt euler(q(t)) along q̇ = ½ q ⊗ (0, ω) equals T(η) ω; central difference of
    // step h: error O(h²) ≈ 1e−12, round-off ε/h ≈ 1e−10.
    let eta = Vector3::new(0.4, -0.3, 1.2);
    let om = Vector3::new(0.7, -1.1, 0.5);
    let q = quaternion_from_euler(&eta);
    let qd = quaternion_rate(&q, &om);
    let h = 1e-6;
    let fd =
        (euler_from_quaternion(&(q + qd * h)) - euler_from_quaternion(&(q - qd * h))) / (2.0 * h);
    let err = (fd - euler_rate_matrix(&eta) * om).amax();
    assert!(err < 1e-8, "{err}");
}

#[test]
fn closed_loop_state_names_follow_the_derivative_mode() {
    let mut spec = LinSpec::new(Frame::Plus, Model::Paper);
    for (mode, len) in [
        (DerivativeMode::Measurement, N + 3),
        (DerivativeMode::Error, N + 6),
    ] {
        spec.controller.derivative = mode;
        let lm = LinearModel::<4>::new(&spec).unwrap();
        assert_eq!(lm.closed_len(), len);
        let names = lm.state_names(true);
        assert_eq!(names.len(), len, "{mode:?}");
        assert_eq!(names[N], "integral.roll");
        assert_eq!(
            names.last().map(String::as_str),
            Some(if len == N + 6 {
                "filter.yaw"
            } else {
                "integral.yaw"
            })
        );
        assert_eq!(lm.state_names(false).len(), N);
    }
}

#[test]
fn trim_kinds_print_and_parse_back() {
    let forward = TrimKind::Forward {
        speed: 5.0,
        heading: 30f64.to_radians(),
    };
    assert_eq!(forward.to_string(), "forward:5:30");
    assert_eq!(TrimKind::Hover.to_string(), "hover");
    for k in [TrimKind::Hover, forward] {
        let back: TrimKind = k.to_string().parse().unwrap();
        assert_eq!(back.to_string(), k.to_string());
    }
}

#[test]
fn input_kind_names_round_trip() {
    let names: Vec<&str> = InputKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(names, ["wrench", "rotor-squared"]);
    for k in InputKind::ALL {
        assert_eq!(k.name().parse::<InputKind>().unwrap(), k);
    }
}

#[test]
fn forward_trim_flies_straight_at_the_speed_and_heading() {
    let mut spec = LinSpec::new(Frame::Cross, Model::Reference);
    let (speed, heading) = (5.0, 30f64.to_radians());
    spec.trim = TrimKind::Forward { speed, heading };
    let lm = LinearModel::<4>::new(&spec).unwrap();
    let lin = lm.linearise(&spec).unwrap();
    let v = lin.trim.velocity;
    assert!((v[0] - speed * heading.cos()).abs() < 1e-12, "{v:?}");
    assert!((v[1] - speed * heading.sin()).abs() < 1e-12, "{v:?}");
    assert_eq!(v[2], 0.0);
    assert!((lin.trim.euler[2] - heading).abs() < 1e-15, "ψ = χ");
    // The scenarios' fixed-point guess is already close and Newton converges
    // quadratically: at most a few steps to 1e-13 g (a tolerance below round-off
    // would spend all 50).
    assert!(
        lin.trim.iterations <= 8,
        "{} Newton steps",
        lin.trim.iterations
    );
    assert!(lin.trim.residual < 1e-9 * spec.params.gravity);
    // Far beyond any straight flight (limits off, so that the limit check does not
    // answer first): Newton stalls at a finite residual (1e-6 m/s² here, against
    // 1e-9 g), and that is a typed error, not a trim.
    spec.model.limits = false;
    spec.trim = TrimKind::Forward {
        speed: 1e5,
        heading,
    };
    let err = LinearModel::<4>::new(&spec).expect_err("no trim at 1e5 m/s");
    assert!(err.to_string().contains("no straight-flight trim"), "{err}");
    // It gave up at the cap of 50 Newton steps.
    assert!(err.to_string().contains("after 50 Newton steps"), "{err}");
}

#[test]
fn trim_newton_from_a_cold_start_stops_at_the_first_converged_iterate() {
    // From (φ, θ, u1) = (0, 0, mg), which is no trim in flight (drag needs a tilt),
    // Newton must iterate, stop at the first iterate within TRIM_NEWTON_TOLERANCE g,
    // and land on the trim found from the scenarios' fixed-point guess. Both ends have
    // ‖v̇‖ ≤ 1e−13 g; ∂v̇/∂(φ, θ) is of size g and ∂v̇/∂u1 = 1/m, so they agree to
    // ~1e−13 rad and ~1e−13 mg, and 1e−9 leaves room for the round-off of the
    // finite-difference Jacobians that steered each run. (Much faster, the cold start
    // leaves the basin: at 14 m/s it lands on an inverted solution, u1 < 0, which is
    // why the trim starts from the fixed-point guess.)
    for frame in [Frame::Plus, Frame::Cross] {
        for (speed, heading) in [(2.0_f64, 0.0_f64), (5.0, 0.5), (10.0, -1.7), (8.0, 3.0)] {
            let spec = LinSpec::new(frame, Model::Reference);
            let params = spec.params;
            let geometry = frame.geometry::<4>(params.arm_length).unwrap();
            let mixer = Mixer::new(&geometry, &params).unwrap();
            let plant = Plant::new(params, &geometry, spec.model);
            let (g, weight) = (params.gravity, params.weight());
            let velocity = Vector3::new(heading.cos(), heading.sin(), 0.0) * speed;
            let accel = straight_flight_acceleration(&plant, &mixer, velocity, heading);
            let cold = trim_newton(&accel, Vector3::new(0.0, 0.0, weight), g, weight);
            let case = format!("{frame:?} {speed} m/s at {heading} rad: {cold:?}");
            let (last, before) = cold.residuals.split_last().expect("a start residual");
            assert!(!before.is_empty(), "{case}");
            assert!(*last <= TRIM_NEWTON_TOLERANCE * g, "{case}");
            assert!(
                before.iter().all(|r| *r > TRIM_NEWTON_TOLERANCE * g),
                "{case}"
            );
            assert!((accel(&cold.z).norm() - *last).abs() == 0.0, "{case}");
            let (eta, v, u1, _) = forward_trim(&plant, &mixer, speed, heading).unwrap();
            assert_eq!(v, velocity);
            assert!((cold.z.x - eta.x).abs() < 1e-9, "{case}");
            assert!((cold.z.y - eta.y).abs() < 1e-9, "{case}");
            assert!((cold.z.z - u1).abs() < 1e-9 * weight, "{case}");
        }
    }
}

#[test]
fn trim_newton_and_acceptance_at_their_thresholds() {
    // A start exactly at the stop tolerance is converged: no Newton step. The map
    // z ↦ z is its own exact residual, and √(x²) = |x| in IEEE arithmetic, so
    // ‖v̇‖ is the tolerance to the bit.
    let g = 9.80665;
    let at = Vector3::new(TRIM_NEWTON_TOLERANCE * g, 0.0, 0.0);
    let identity = |z: &Vector3<f64>| *z;
    let n = trim_newton(&identity, at, g, 1.0);
    assert_eq!(
        (n.iterations(), n.residual()),
        (0, TRIM_NEWTON_TOLERANCE * g)
    );
    // Twice the tolerance: one exact Newton step on a linear map reaches the root.
    let n = trim_newton(&identity, at * 2.0, g, 1.0);
    assert_eq!(n.iterations(), 1);
    assert!(n.residual() <= TRIM_NEWTON_TOLERANCE * g, "{n:?}");
    // Acceptance: up to and including TRIM_ACCEPT_TOLERANCE g, finite, u1 > 0.
    let with = |r: f64, u1: f64| TrimNewton {
        z: Vector3::new(0.0, 0.0, u1),
        residuals: vec![1.0, r],
    };
    let limit = TRIM_ACCEPT_TOLERANCE * g;
    assert!(with(limit, 1.0).accepted(g));
    assert!(with(0.5 * limit, 1.0).accepted(g));
    assert!(!with(limit * (1.0 + f64::EPSILON), 1.0).accepted(g));
    assert!(!with(f64::NAN, 1.0).accepted(g));
    assert!(!with(f64::INFINITY, 1.0).accepted(g));
    assert!(!with(0.0, 0.0).accepted(g));
    assert!(!with(0.0, -1.0).accepted(g));
}

#[test]
fn every_preset_linearises_with_its_own_rotor_count() {
    // One input per rotor in Ω² form: the dispatch over the rotor count picks the
    // frame's own model (a six-rotor frame is not an eight-rotor one).
    for frame in Frame::ALL {
        let mut spec = LinSpec::new(frame, Model::Reference);
        spec.inputs = InputKind::RotorSquared;
        let lin = linearise(&spec).unwrap_or_else(|e| panic!("{frame:?}: {e}"));
        assert_eq!(lin.b.ncols(), frame.rotor_count(), "{frame:?}");
        assert_eq!(lin.frame, frame);
    }
}

#[test]
fn rotation_partials_are_the_derivatives_of_the_rotation() {
    // Central differences of R(φ, θ, ψ) at a general attitude (no angle at 0 or
    // ±π/2, so that no entry's derivative vanishes by symmetry): step 1e−5,
    // truncation h²/6 ‖R‴‖ ≈ 2e−11, round-off ε/h ≈ 2e−11.
    let eta = Vector3::new(0.4, -0.7, 2.1);
    let h = 1e-5;
    let dr = rotation_partials(&eta);
    for (k, d) in dr.iter().enumerate() {
        let mut up = eta;
        let mut down = eta;
        up[k] += h;
        down[k] -= h;
        let fd = (rotation_from_euler(&up) - rotation_from_euler(&down)) / (2.0 * h);
        let err = (d - fd).amax();
        assert!(err < 1e-9, "angle {k}: {err:e}");
    }
}

#[test]
fn an_output_named_after_a_state_reads_that_state() {
    let spec = LinSpec::new(Frame::Cross, Model::Reference);
    let states = LinearModel::<4>::new(&spec).unwrap().state_names(false);
    for (k, name) in states.iter().enumerate() {
        let mut spec = spec.clone();
        spec.outputs = vec![name.clone()];
        let lin = linearise(&spec).unwrap();
        let mut want = DMatrix::zeros(1, states.len());
        want[(0, k)] = 1.0;
        assert_eq!(lin.c, want, "{name}");
        assert_eq!(lin.d, DMatrix::zeros(1, lin.b.ncols()), "{name}");
    }
}

#[test]
fn attitude_pole_mismatch_is_the_relative_distance_to_the_nearest_pole() {
    let params = Params::paper_plus();
    let roots: Vec<Complex<f64>> = attitude_characteristic_roots(&params)
        .into_iter()
        .flatten()
        .collect();
    let poles =
        |scale: f64| -> Vec<Pole> { roots.iter().map(|r| Pole::new(r * scale, 0.0)).collect() };
    assert_eq!(attitude_pole_mismatch(&params, &poles(1.0)), 0.0);
    // Every pole moved by the same relative δ: each root's nearest pole is its own
    // (the roots are further apart than δ |λ|), at |δ λ| / |λ| = δ up to round-off.
    let delta = 1e-6;
    let m = attitude_pole_mismatch(&params, &poles(1.0 + delta));
    assert!((m - delta).abs() < 1e-12, "{m:e}");
    // No poles at all: no root has a nearest pole.
    assert_eq!(attitude_pole_mismatch(&params, &[]), f64::INFINITY);
}

#[test]
fn controllability_threshold_and_the_empty_system() {
    // The threshold is STAIRCASE_TOL_FACTOR rank tolerances of the n × (n + m) block
    // [B, A] at the larger Frobenius norm.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 3.0]);
    let r = controllability(&a, &b).unwrap();
    assert_eq!(r.rank, 2);
    assert_eq!(
        r.tolerance,
        STAIRCASE_TOL_FACTOR * eigen::rank_tolerance(2, 3, 3.0)
    );
    // No states: rank 0 and no staircase step at all.
    let r = controllability(&DMatrix::zeros(0, 0), &DMatrix::zeros(0, 2)).unwrap();
    assert_eq!((r.rank, r.states, r.steps.len()), (0, 0, 0));
}

#[test]
fn render_matrix_prints_round_off_as_zero() {
    let m = DMatrix::from_row_slice(2, 2, &[1.0, 1e-12, -2.5, 3e-12]);
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    // The floor is RENDER_ZERO × 2.5: 1e−12 prints as 0, 3e−12 does not.
    assert_eq!(
        render_matrix(&m, &names(&["a", "bb"]), &names(&["x", "y"])),
        "             x           y\n\
         a     1.0000e0           0\n\
         bb   -2.5000e0  3.0000e-12\n"
    );
}

#[test]
fn attitude_poles_are_the_roots_of_the_axis_cubics() {
    let mut spec = LinSpec::new(Frame::Plus, Model::Paper);
    spec.closed_loop = true;
    let table = pole_table(&spec).unwrap();
    let m = table.attitude_mismatch.expect("decoupled at hover");
    assert!(m < 1e-8, "relative distance {m:e}");
}

#[test]
fn snap6_prints_round_off_as_zero() {
    assert_eq!(snap6(4e-7), 0.0);
    assert_eq!(snap6(-4e-7), 0.0);
    assert_eq!(snap6(6e-7), 6e-7);
    // Half a unit of the 6th decimal itself prints (the cut is strict).
    assert_eq!(snap6(5e-7), 5e-7);
    assert_eq!(snap6(-1.5), -1.5);
}

#[test]
fn frame_comparison_markdown_has_a_row_per_pole() {
    let mut spec = LinSpec::new(Frame::Plus, Model::Paper);
    spec.closed_loop = true;
    let cmp = FrameComparison::new(&spec).unwrap();
    let md = cmp.render_markdown();
    assert!(md.starts_with("| # | plus λ (1/s) |"), "{md}");
    assert_eq!(md.lines().count(), 2 + cmp.pairs.len());
    assert!(
        md.lines().nth(2).is_some_and(|l| l.starts_with("| 1 | ")),
        "{md}"
    );
}

#[test]
fn report_json_carries_the_matrices_and_the_table() {
    let spec = LinSpec::new(Frame::Cross, Model::Paper);
    let lin = linearise(&spec).unwrap();
    let table = PoleTable::new(&lin, &spec).unwrap();
    let json = LinearisationReport::new(&lin, table).to_json();
    let v: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
    assert_eq!(v["frame"], "cross");
    assert_eq!(v["model"], "paper");
    assert_eq!(v["a"].as_array().map(Vec::len), Some(N));
    assert_eq!(v["states"].as_array().map(Vec::len), Some(N));
    assert!(v["table"]["poles"].is_array());
}

#[test]
fn smallest_accepted_singular_value() {
    let r = RankReport {
        rank: 3,
        states: 4,
        tolerance: 1e-9,
        steps: vec![vec![4.0, 0.25], vec![1e-12, 0.5]],
    };
    assert_eq!(r.smallest_accepted(), Some(0.25));
    // A value equal to the threshold is not counted by the rank, so not accepted.
    let edge = RankReport {
        steps: vec![vec![2.0, 1e-9]],
        ..r.clone()
    };
    assert_eq!(eigen::rank(&edge.steps[0], edge.tolerance), 1);
    assert_eq!(edge.smallest_accepted(), Some(2.0));
    let none = RankReport {
        steps: vec![vec![1e-12]],
        ..r
    };
    assert_eq!(none.smallest_accepted(), None);
}

#[test]
fn nearest_unused_pairs_by_distance_once() {
    let c = |re: f64, im: f64| Complex::new(re, im);
    let candidates = [c(-1.0, 0.0), c(1.1, 0.0), c(1.0, 2.0)];
    let mut used = [false; 3];
    assert_eq!(nearest_unused(c(1.0, 0.0), &candidates, &mut used), Some(1));
    // 1.1 is taken: nearest to 1 + 0.1i is now 1 + 2i (distance 1.9, against 2.002
    // for −1), then the last one left, then none.
    assert_eq!(nearest_unused(c(1.0, 0.1), &candidates, &mut used), Some(2));
    assert_eq!(nearest_unused(c(1.0, 0.0), &candidates, &mut used), Some(0));
    assert_eq!(nearest_unused(c(1.0, 0.0), &candidates, &mut used), None);
}

#[test]
fn matrix_csv_has_a_header_and_named_rows() {
    let m = DMatrix::from_row_slice(2, 2, &[1.0, -0.5, 0.0, 2e-7]);
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert_eq!(
        matrix_csv(&m, &names(&["a", "b"]), &names(&["x", "y"])),
        "row,x,y\na,1e0,-5e-1\nb,0e0,2e-7\n"
    );
}

#[test]
fn cubic_roots_solve_the_cubic() {
    for (a, b, c) in [
        (6.0_f64, 11.0_f64, 6.0_f64),
        (1.0, 1.0, 1.0),
        (71.7, 18.8, 1.1),
        (0.0, 0.0, -8.0),
    ] {
        let scale = 1.0 + a.abs() + b.abs() + c.abs();
        let roots = cubic_roots(a, b, c);
        for r in roots {
            let v = ((r + a) * r + b) * r + c;
            assert!(v.norm() < 1e-9 * scale, "{a} {b} {c}: {r}");
        }
        // Vieta: the three are the cubic's roots with their multiplicity, not one
        // root three times (a complex pair must be conjugate).
        let [r1, r2, r3] = roots;
        let coef = [
            -(r1 + r2 + r3),
            r1 * r2 + r1 * r3 + r2 * r3,
            -(r1 * r2 * r3),
        ];
        for (got, want) in coef.iter().zip([a, b, c]) {
            assert!((got - want).norm() < 1e-9 * scale, "{a} {b} {c}: {roots:?}");
        }
    }
}

#[test]
fn bad_trim_strings_are_typed_errors() {
    for bad in [
        "forward",
        "forward:x",
        "forward:-1",
        "forward:1:2:3",
        "fly",
        "forward:nan",
    ] {
        let e = bad.parse::<TrimKind>().unwrap_err();
        assert!(e.is_bad_input(), "{bad}: {e}");
    }
    assert_eq!(
        "forward:5".parse::<TrimKind>().unwrap(),
        TrimKind::Forward {
            speed: 5.0,
            heading: 0.0
        }
    );
}

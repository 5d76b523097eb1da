//! Laws of the linearisation (src/linearise/):
//! - the analytic Jacobians equal forward-mode automatic differentiation (num-dual) of
//!   an independent, scalar-generic restatement of the model equations (the per-axis
//!   form of the spec, not the cross-product form of the crate), at hover, at trims and
//!   at random non-trim states, open and closed loop, both models, every drag law;
//! - the restatement evaluates to the production derivative ([`LinearModel::open_rhs`],
//!   [`LinearModel::closed_rhs`], i.e. `Plant::rigid_body` and `ClosedLoop`), and both
//!   the analytic and the AD Jacobian equal central differences of that production
//!   derivative, which closes the loop to the model that is simulated;
//! - the closed-loop attitude poles at hover are the roots of I s³ + K_d s² + K_p s + K_i;
//! - eigenpairs have small residuals, trims are equilibria, Ω_r's first-order
//!   sensitivity at hover is zero for roll and pitch and −1/(2 Ω_h K_h) for yaw.
//!
//! Tolerances. Analytic against AD: both are closed-form evaluations of the same
//! derivatives, so they agree to round-off: |Δ| ≤ 1e−10 (1 + |J|) on the scaled
//! Jacobian (columns multiplied by the variable's typical size, see [`scales`]).
//! Against central differences with relative step h = 1e−5: truncation O(h²) ≈ 1e−10
//! times the third derivative, round-off ε |f| / h ≈ 2e−11 |f|; |f| ≤ 1e3 here, so
//! |Δ| ≤ 1e−6 (1 + |J|) holds with a margin of ~50.

use nalgebra::{DMatrix, DVector, SVector, Vector3};
use num_dual::{Dual64, DualNum};
use proptest::prelude::*;
use quadspec::controller::{Collective, ControllerOptions, DerivativeMode};
use quadspec::dynamics::{DragLaw, Model, ModelOptions};
use quadspec::frame::Frame;
use quadspec::linearise::{
    self, LinSpec, LinearModel, N, TrimKind, attitude_characteristic_roots, poles,
};

/// Everything the restated equations need, as plain numbers.
#[derive(Debug, Clone)]
struct Cfg {
    m: f64,
    g: f64,
    kd: [f64; 3],
    inertia: [f64; 3],
    jr: f64,
    b: [[f64; 4]; 4],
    mixer: [[f64; 4]; 4],
    spin: [f64; 4],
    reference: bool,
    drag: DragLaw,
    c9: bool,
    gyro: bool,
    exact: bool,
    gains: [[f64; 3]; 3],
    error_mode: bool,
    filter_n: f64,
    u1: f64,
    alt: Option<(f64, f64, f64)>,
}

fn cfg(spec: &LinSpec, lm: &LinearModel<4>) -> Cfg {
    let p = &spec.params;
    let geometry = spec.frame.geometry::<4>(p.arm_length).unwrap();
    let s = geometry.spin_signs();
    let b = lm.mixer().effectiveness();
    let mx = lm.mixer().matrix();
    let t = lm.trim();
    Cfg {
        m: p.mass,
        g: p.gravity,
        kd: p.drag,
        inertia: p.inertia,
        jr: p.jr,
        b: std::array::from_fn(|i| std::array::from_fn(|j| b[(i, j)])),
        mixer: std::array::from_fn(|i| std::array::from_fn(|j| mx[(i, j)])),
        spin: [s[0], s[1], s[2], s[3]],
        reference: spec.model.model == Model::Reference,
        drag: spec.model.drag,
        c9: spec.model.c9,
        gyro: spec.model.gyroscopic,
        exact: spec.model.exact_euler_rates,
        gains: std::array::from_fn(|k| {
            let g = p.gains.axis(k);
            [g.kp, g.ki, g.kd]
        }),
        error_mode: spec.controller.derivative == DerivativeMode::Error,
        filter_n: spec.controller.filter_n,
        u1: t.u1,
        alt: match spec.controller.collective {
            Collective::Constant => None,
            Collective::AltitudeHold { kp, kd } => {
                Some((kp, kd, t.u1 * t.euler[0].cos() * t.euler[1].cos()))
            }
        },
    }
}

fn c<D: DualNum<Primitive = f64> + Copy>(v: f64) -> D {
    D::from(v)
}

/// Drag law d(v) (crate::dynamics::DragLaw, restated).
fn drag<D: DualNum<Primitive = f64> + Copy>(law: DragLaw, kd: [f64; 3], v: [D; 3]) -> [D; 3] {
    match law {
        DragLaw::None => [c(0.0); 3],
        DragLaw::Linear => std::array::from_fn(|i| -v[i] * kd[i]),
        DragLaw::Quadratic => {
            let s2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            if s2.re() == 0.0 {
                [c(0.0); 3]
            } else {
                let s = s2.sqrt();
                std::array::from_fn(|i| -v[i] * s * kd[i])
            }
        }
        DragLaw::QuadraticPerAxis => std::array::from_fn(|i| -v[i] * v[i].abs() * kd[i]),
    }
}

/// R = R_z(ψ) R_y(θ) R_x(φ), entry by entry (`docs/model.md`).
fn rot<D: DualNum<Primitive = f64> + Copy>(e: [D; 3]) -> [[D; 3]; 3] {
    let (sf, cf) = e[0].sin_cos();
    let (st, ct) = e[1].sin_cos();
    let (sp, cp) = e[2].sin_cos();
    [
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
        [-st, sf * ct, cf * ct],
    ]
}

/// The open-loop equations of `docs/model.md` (dynamics), per axis, in Euler angles.
fn open<D: DualNum<Primitive = f64> + Copy>(k: &Cfg, x: &[D], w: &[D]) -> Vec<D> {
    let omega: Vec<D> = w.iter().map(|wi| wi.sqrt()).collect();
    let omega_r = (0..4).fold(c::<D>(0.0), |a, i| a + omega[i] * k.spin[i]);
    let u: [D; 4] = std::array::from_fn(|r| (0..4).fold(c::<D>(0.0), |a, i| a + w[i] * k.b[r][i]));
    let v = [x[3], x[4], x[5]];
    let eta = [x[6], x[7], x[8]];
    let (p, q, r) = (x[9], x[10], x[11]);
    let rm = rot(eta);
    let force: [D; 3] = if k.reference {
        let vb: [D; 3] =
            std::array::from_fn(|i| rm[0][i] * v[0] + rm[1][i] * v[1] + rm[2][i] * v[2]);
        let mut fb = drag(k.drag, k.kd, vb);
        fb[2] += u[0];
        std::array::from_fn(|i| rm[i][0] * fb[0] + rm[i][1] * fb[1] + rm[i][2] * fb[2])
    } else {
        let d = drag(k.drag, k.kd, v);
        std::array::from_fn(|i| rm[i][2] * u[0] + d[i])
    };
    let [ix, iy, iz] = k.inertia;
    let gyro = if k.gyro { k.jr } else { 0.0 };
    let pd = (q * r * (iy - iz) - q * omega_r * gyro + u[1]) / ix;
    let qd = (p * r * (iz - ix) + p * omega_r * gyro + u[2]) / iy;
    let c9 = if k.c9 { k.jr } else { 0.0 };
    let rd = (p * q * (ix - iy) + u[3] - omega_r * c9) / iz;
    let eta_dot = if k.reference || k.exact {
        let (sf, cf) = eta[0].sin_cos();
        let (st, ct) = eta[1].sin_cos();
        [
            p + (q * sf + r * cf) * st / ct,
            q * cf - r * sf,
            (q * sf + r * cf) / ct,
        ]
    } else {
        [p, q, r]
    };
    vec![
        v[0],
        v[1],
        v[2],
        force[0] / k.m,
        force[1] / k.m,
        force[2] / k.m - k.g,
        eta_dot[0],
        eta_dot[1],
        eta_dot[2],
        pd,
        qd,
        rd,
    ]
}

/// The closed loop of `docs/model.md` (controller): PID per axis, constant or altitude-hold
/// collective, mixer B⁺ (limits inactive), then the open loop.
fn closed<D: DualNum<Primitive = f64> + Copy>(k: &Cfg, x: &[D], sp: &[D]) -> Vec<D> {
    let mut u = [c::<D>(0.0); 4];
    u[0] = match k.alt {
        None => c(k.u1),
        Some((kp, kd, vertical)) => {
            let tilt = x[6].cos() * x[7].cos();
            (c::<D>(vertical) + (x[2] * (-kp) - x[5] * kd) * k.m) / tilt
        }
    };
    let mut extra = Vec::new();
    let mut filt = Vec::new();
    for a in 0..3 {
        let [kp, ki, kd] = k.gains[a];
        let e = sp[a] - x[6 + a];
        u[a + 1] = e * kp + x[N + a] * ki;
        if k.error_mode {
            let xf = x[N + 3 + a];
            u[a + 1] += (e - xf) * (kd * k.filter_n);
            filt.push((e - xf) * k.filter_n);
        } else {
            u[a + 1] -= x[9 + a] * kd;
        }
        extra.push(e);
    }
    let w: Vec<D> = (0..4)
        .map(|i| (0..4).fold(c::<D>(0.0), |acc, j| acc + u[j] * k.mixer[i][j]))
        .collect();
    let mut f = open(k, &x[..N], &w);
    f.extend(extra);
    f.extend(filt);
    f
}

/// ∂f/∂z by forward-mode AD, one direction per column.
fn ad_jacobian(f: impl Fn(&[Dual64]) -> Vec<Dual64>, z: &[f64]) -> DMatrix<f64> {
    let cols: Vec<Vec<f64>> = (0..z.len())
        .map(|j| {
            let zd: Vec<Dual64> = z
                .iter()
                .enumerate()
                .map(|(i, v)| Dual64::new(*v, if i == j { 1.0 } else { 0.0 }))
                .collect();
            f(&zd).iter().map(|d| d.eps).collect()
        })
        .collect();
    DMatrix::from_fn(cols[0].len(), z.len(), |i, j| cols[j][i])
}

/// ∂f/∂z by central differences with step 1e−5 · scale_j.
fn fd_jacobian(f: impl Fn(&[f64]) -> Vec<f64>, z: &[f64], scale: &[f64]) -> DMatrix<f64> {
    let cols: Vec<Vec<f64>> = (0..z.len())
        .map(|j| {
            let h = FD_STEP * scale[j];
            let mut zp = z.to_vec();
            let mut zm = z.to_vec();
            zp[j] += h;
            zm[j] -= h;
            let (fp, fm) = (f(&zp), f(&zm));
            fp.iter()
                .zip(&fm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect()
        })
        .collect();
    DMatrix::from_fn(cols[0].len(), z.len(), |i, j| cols[j][i])
}

/// Typical size of each variable: 1 for states and set-points, Ω_h² for w_i.
fn scales(states: usize, w0: &[f64]) -> Vec<f64> {
    let mut s = vec![1.0; states];
    s.extend_from_slice(w0);
    s
}

/// max over entries of |a − b| / (tol (1 + |a|) + extra_j) after scaling column j by
/// `scale[j]`: at most 1 when the two agree.
fn scaled_error(a: &DMatrix<f64>, b: &DMatrix<f64>, scale: &[f64], tol: f64, extra: &[f64]) -> f64 {
    let mut worst: f64 = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let (x, y) = (a[(i, j)] * scale[j], b[(i, j)] * scale[j]);
            worst = worst.max((x - y).abs() / (tol * (1.0 + x.abs()) + extra[j]));
        }
    }
    worst
}

/// The quadratic drag laws ‖v‖ v and |v_i| v_i are C¹ but not C² where a velocity
/// component (or the speed) is 0, so there a central difference of step h is off by
/// up to 2 max(K_d) h / m per unit of velocity step instead of O(h²). The velocity
/// columns (3..6) get that allowance; for the reference model, whose body velocity
/// R(η)ᵀ v moves by up to ‖v‖ h under an angle step h, so do the angle columns (6..9),
/// scaled by ‖v‖². Every other column keeps the plain tolerance.
fn kink_allowance(spec: &LinSpec, columns: usize, speed: f64) -> Vec<f64> {
    let kd = spec.params.drag.iter().copied().fold(0.0, f64::max);
    let quadratic = matches!(
        spec.model.drag,
        DragLaw::Quadratic | DragLaw::QuadraticPerAxis
    );
    let base = 2.0 * kd * FD_STEP / spec.params.mass;
    let reference = spec.model.model == Model::Reference;
    (0..columns)
        .map(|j| match (quadratic, j) {
            (true, 3..=5) => base,
            (true, 6..=8) if reference => base * speed * speed,
            _ => 0.0,
        })
        .collect()
}

const AD_TOL: f64 = 1e-10;
const FD_STEP: f64 = 1e-5;
const FD_TOL: f64 = 1e-6;

fn arb_model() -> impl Strategy<Value = ModelOptions> {
    (
        prop_oneof![Just(Model::Paper), Just(Model::Reference)],
        prop::sample::select(DragLaw::ALL.to_vec()),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(model, drag, c9, gyroscopic, exact)| ModelOptions {
            drag,
            c9,
            gyroscopic,
            exact_euler_rates: exact,
            ..ModelOptions::defaults(model)
        })
}

fn arb_frame() -> impl Strategy<Value = Frame> {
    prop_oneof![Just(Frame::Plus), Just(Frame::Cross)]
}

/// A state away from any trim: |θ| ≤ 1.2 rad keeps T(η) finite (cos θ ≥ 0.36);
/// velocities and rates of flight; w within ±40 % of hover.
fn arb_open_point() -> impl Strategy<Value = ([f64; N], [f64; 4])> {
    (
        prop::array::uniform3(-50.0..50.0f64),
        prop::array::uniform3(-10.0..10.0f64),
        (-1.2..1.2f64, -1.2..1.2f64, -3.1..3.1f64),
        prop::array::uniform3(-3.0..3.0f64),
        prop::array::uniform4(0.6..1.4f64),
    )
        .prop_map(|(r, v, (phi, th, psi), w, ws)| {
            let mut x = [0.0; N];
            x[..3].copy_from_slice(&r);
            x[3..6].copy_from_slice(&v);
            x[6..9].copy_from_slice(&[phi, th, psi]);
            x[9..].copy_from_slice(&w);
            (x, ws)
        })
}

fn check_open(spec: &LinSpec, x: &[f64; N], w_rel: &[f64; 4]) -> Result<(), TestCaseError> {
    let lm = LinearModel::<4>::new(spec).unwrap();
    let k = cfg(spec, &lm);
    let w0 = lm.trim_inputs();
    let w = SVector::<f64, 4>::from_fn(|i, _| w0[i] * w_rel[i]);
    let xs = SVector::<f64, N>::from_row_slice(x);
    // the restatement is the production model
    let prod = lm.open_rhs(&xs, &w);
    let mine = open::<f64>(&k, x, w.as_slice());
    for i in 0..N {
        // both evaluate the same ~30 flops: round-off relative to the terms summed
        prop_assert!(
            (prod[i] - mine[i]).abs() <= 1e-11 * (1.0 + prod[i].abs()),
            "row {i}: {} vs {}",
            prod[i],
            mine[i]
        );
    }
    let (a, bw) = lm.open_jacobians(&xs, &w);
    let analytic = DMatrix::from_fn(
        N,
        N + 4,
        |i, j| if j < N { a[(i, j)] } else { bw[(i, j - N)] },
    );
    let mut z = x.to_vec();
    z.extend(w.iter());
    let ad = ad_jacobian(|zd| open(&k, &zd[..N], &zd[N..]), &z);
    let fd = fd_jacobian(
        |zz| {
            let xs = SVector::<f64, N>::from_row_slice(&zz[..N]);
            let ws = SVector::<f64, 4>::from_row_slice(&zz[N..]);
            lm.open_rhs(&xs, &ws).iter().copied().collect()
        },
        &z,
        &scales(N, w0.as_slice()),
    );
    let sc = scales(N, w0.as_slice());
    let none = vec![0.0; sc.len()];
    let kink = kink_allowance(
        spec,
        sc.len(),
        (z[3] * z[3] + z[4] * z[4] + z[5] * z[5]).sqrt(),
    );
    let e_ad = scaled_error(&analytic, &ad, &sc, AD_TOL, &none);
    prop_assert!(e_ad <= 1.0, "analytic vs AD {e_ad:e} of the tolerance");
    let e_fd = scaled_error(&analytic, &fd, &sc, FD_TOL, &kink);
    prop_assert!(
        e_fd <= 1.0,
        "analytic vs central differences {e_fd:e} of the tolerance"
    );
    let e_adfd = scaled_error(&ad, &fd, &sc, FD_TOL, &kink);
    prop_assert!(
        e_adfd <= 1.0,
        "AD vs central differences {e_adfd:e} of the tolerance"
    );
    Ok(())
}

fn spec_of(frame: Frame, model: ModelOptions) -> LinSpec {
    let mut s = LinSpec::new(frame, model.model);
    s.model = model;
    s
}

proptest! {
    #[test]
    fn open_loop_jacobians_at_random_states(frame in arb_frame(), model in arb_model(), (x, w) in arb_open_point()) {
        check_open(&spec_of(frame, model), &x, &w)?;
    }

    #[test]
    fn open_loop_jacobians_at_hover(frame in arb_frame(), model in arb_model()) {
        check_open(&spec_of(frame, model), &[0.0; N], &[1.0; 4])?;
    }

    #[test]
    fn open_loop_jacobians_at_forward_trims(
        frame in arb_frame(), model in arb_model(), speed in 0.5..5.0f64, heading in -180.0..180.0f64,
    ) {
        let mut spec = spec_of(frame, model);
        spec.trim = TrimKind::Forward { speed, heading: heading.to_radians() };
        let lm = LinearModel::<4>::new(&spec).unwrap();
        let x0: [f64; N] = std::array::from_fn(|i| lm.trim_state()[i]);
        check_open(&spec, &x0, &[1.0; 4])?;
        // the trim is an equilibrium of everything but the position:
        // Newton stops at 1e−13 g; the derivative's round-off is ~1e−15 g
        prop_assert!(lm.trim().residual <= 1e-9, "residual {}", lm.trim().residual);
        // and it is the state handed out: there ṙ = v at the commanded speed and the
        // rest of the derivative vanishes (the same 1e-9 bound)
        let f = lm.open_rhs(&lm.trim_state(), &lm.trim_inputs());
        let v = Vector3::new(f[0], f[1], f[2]);
        prop_assert!((v.norm() - speed).abs() <= 1e-9 * speed, "ṙ = {v:?} at {speed} m/s");
        prop_assert!(f.rows(3, N - 3).norm() <= 1e-9, "derivative at the trim {f:?}");
    }
}

/// A closed-loop point near the trim whose command stays inside the motor limits
/// (worst case |Δw| ≈ 1.1e5 rad²/s² from the PID terms below, against Ω² ≈ 1.55e5
/// at hover and at most 1.75e5 at 3 m/s, with the limits [0, 3.1e5]): angle errors ±0.3 rad, rates ±0.5 rad/s,
/// integrals ±0.5 rad·s, filter states within ±0.002 rad of the error, z and ż ±0.2.
fn arb_closed_offset() -> impl Strategy<Value = (Vec<f64>, [f64; 3])> {
    (
        prop::collection::vec(-1.0..1.0f64, 18),
        prop::array::uniform3(-0.3..0.3f64),
    )
        .prop_map(|(r, sp)| (r, sp))
}

fn check_closed(spec: &LinSpec, offset: &[f64], sp_off: &[f64; 3]) -> Result<(), TestCaseError> {
    let lm = LinearModel::<4>::new(spec).unwrap();
    let k = cfg(spec, &lm);
    let n = lm.closed_len();
    let mut x = lm.closed_trim_state();
    let sp = lm.trim_setpoint() + Vector3::from_row_slice(sp_off);
    let amp = [
        5.0, 5.0, 0.2, 2.0, 2.0, 0.2, 0.3, 0.3, 0.3, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5,
    ];
    for i in 0..15 {
        x[i] += offset[i] * amp[i];
    }
    if n > 15 {
        for a in 0..3 {
            x[15 + a] = sp[a] - x[6 + a] + 0.002 * offset[15 + a];
        }
    }
    let prod = lm.closed_rhs(&x, &sp);
    let mine = closed::<f64>(&k, x.as_slice(), sp.as_slice());
    for i in 0..n {
        prop_assert!(
            (prod[i] - mine[i]).abs() <= 1e-10 * (1.0 + prod[i].abs()),
            "row {i}: {} vs {}",
            prod[i],
            mine[i]
        );
    }
    let (a, b) = lm.closed_jacobians(&x, &sp);
    let analytic = DMatrix::from_fn(
        n,
        n + 3,
        |i, j| if j < n { a[(i, j)] } else { b[(i, j - n)] },
    );
    let mut z: Vec<f64> = x.iter().copied().collect();
    z.extend(sp.iter());
    let ad = ad_jacobian(|zd| closed(&k, &zd[..n], &zd[n..]), &z);
    // With derivative on error the angles, filter states and set-points reach the
    // command with gain K_d N ≈ 79 N·m/rad, so w moves ~1e7 rad²/s² per rad and the
    // O(h²) truncation of a unit-scaled step is ~1e−6 relative: scale their steps
    // by 0.1 (truncation ×0.01, round-off ε |f| / h still below 1e−8).
    let mut sc = vec![1.0; n + 3];
    if n > 15 {
        for j in (6..9).chain(15..18).chain(n..n + 3) {
            sc[j] = 0.1;
        }
    }
    let fd = fd_jacobian(
        |zz| {
            let xs = DVector::from_row_slice(&zz[..n]);
            let s = Vector3::from_row_slice(&zz[n..]);
            lm.closed_rhs(&xs, &s).iter().copied().collect()
        },
        &z,
        &sc,
    );
    let none = vec![0.0; sc.len()];
    let kink = kink_allowance(
        spec,
        sc.len(),
        (z[3] * z[3] + z[4] * z[4] + z[5] * z[5]).sqrt(),
    );
    let e_ad = scaled_error(&analytic, &ad, &sc, AD_TOL, &none);
    prop_assert!(e_ad <= 1.0, "analytic vs AD {e_ad:e} of the tolerance");
    let e_fd = scaled_error(&analytic, &fd, &sc, FD_TOL, &kink);
    prop_assert!(
        e_fd <= 1.0,
        "analytic vs central differences {e_fd:e} of the tolerance"
    );
    let e_adfd = scaled_error(&ad, &fd, &sc, FD_TOL, &kink);
    prop_assert!(
        e_adfd <= 1.0,
        "AD vs central differences {e_adfd:e} of the tolerance"
    );
    Ok(())
}

fn arb_controller() -> impl Strategy<Value = ControllerOptions> {
    (any::<bool>(), any::<bool>()).prop_map(|(error, alt)| ControllerOptions {
        derivative: if error {
            DerivativeMode::Error
        } else {
            DerivativeMode::Measurement
        },
        collective: if alt {
            Collective::ALTITUDE_HOLD
        } else {
            Collective::Constant
        },
        ..ControllerOptions::default()
    })
}

proptest! {
    #[test]
    fn closed_loop_jacobians_near_hover(
        frame in arb_frame(), model in arb_model(), ctrl in arb_controller(),
        (offset, sp) in arb_closed_offset(),
    ) {
        let mut spec = spec_of(frame, model);
        spec.controller = ctrl;
        spec.closed_loop = true;
        check_closed(&spec, &offset, &sp)?;
        check_closed(&spec, &[0.0; 18], &[0.0; 3])?;
    }

    #[test]
    fn closed_loop_jacobians_near_forward_trims(
        frame in arb_frame(), model in arb_model(), ctrl in arb_controller(),
        speed in 0.5..3.0f64, heading in -180.0..180.0f64, (offset, sp) in arb_closed_offset(),
    ) {
        let mut spec = spec_of(frame, model);
        spec.controller = ctrl;
        spec.closed_loop = true;
        spec.trim = TrimKind::Forward { speed, heading: heading.to_radians() };
        check_closed(&spec, &offset, &sp)?;
    }

    /// For any positive roll gains and any physical roll inertia (the triangle
    /// inequality with the paper's I_y, I_z bounds I_x to [0.0107, 0.0329]), the closed-loop attitude poles at hover
    /// are the roots of I s³ + K_d s² + K_p s + K_i (computed by a cubic solver, not
    /// the eigen-solver). Tolerance 1e−6 relative: a simple root moves by
    /// O(ε κ), a nearly double one by O(√ε) ≈ 1.5e−8.
    #[test]
    fn hover_attitude_poles_are_the_pid_cubic_roots(
        frame in arb_frame(), model in prop_oneof![Just(Model::Paper), Just(Model::Reference)],
        kp in 0.01..2.0f64, ki in 0.001..0.5f64, kd in 0.05..2.0f64, ix in 0.011..0.032f64,
    ) {
        let mut spec = LinSpec::new(frame, model);
        spec.closed_loop = true;
        spec.params = spec.params.with(|s| {
            s.gains.roll.kp = kp;
            s.gains.roll.ki = ki;
            s.gains.roll.kd = kd;
            s.inertia[0] = ix;
        }).unwrap();
        let lin = linearise::linearise(&spec).unwrap();
        let p = poles(&lin.a).unwrap();
        for root in attitude_characteristic_roots(&spec.params).iter().flatten() {
            let nearest = p.iter().map(|q| (q.value() - root).norm()).fold(f64::INFINITY, f64::min);
            prop_assert!(nearest <= 1e-6 * root.norm(), "root {root}: nearest pole {nearest:e} away");
        }
        // eigenpairs of a backward-stable solver
        prop_assert!(p.iter().all(|q| q.residual <= linearise::EIGEN_RESIDUAL_TOL));
    }
}

/// Ω_r's first-order sensitivity at hover: zero for roll and pitch commands in both
/// frames (rotors on each roll or pitch pair turn the same way, so their speed changes
/// cancel in Σ s_i Ω_i), −1/(2 Ω_h K_h) for yaw (every rotor contributes
/// s_i · s_i / (4 K_h) / (2 Ω_h) with the sign of −1); checked against central
/// differences of the production mixer and Plant::omega_r.
#[test]
fn omega_r_sensitivity_at_hover() {
    for frame in Frame::QUADS {
        let s = linearise::omega_r_sensitivity(frame).unwrap();
        let p = frame.paper_params();
        let lm = LinearModel::<4>::new(&LinSpec::new(frame, Model::Paper)).unwrap();
        let omega_h = lm.trim().rotor_speeds[0];
        let yaw = -1.0 / (2.0 * omega_h * p.kh);
        assert!(
            (s[2] - yaw).abs() <= 1e-12 * yaw.abs(),
            "{frame}: {} vs {yaw}",
            s[2]
        );
        // exact zeros up to the round-off of B⁺ (1e−16 relative)
        assert!(
            s[0].abs() <= 1e-12 * yaw.abs() && s[1].abs() <= 1e-12 * yaw.abs(),
            "{frame}: {s:?}"
        );
        let u0 = nalgebra::Vector4::new(p.weight(), 0.0, 0.0, 0.0);
        for k in 0..3 {
            let h = 1e-4; // N·m; Ω_r is quadratic in u for roll/pitch: FD error O(h²)
            let omega_r = |d: f64| {
                let mut u = u0;
                u[k + 1] += d;
                let sp = lm.mixer().mix(&u, true).speeds();
                lm.plant().omega_r(&sp)
            };
            let fd = (omega_r(h) - omega_r(-h)) / (2.0 * h);
            assert!(
                (fd - s[k]).abs() <= 1e-6 * yaw.abs(),
                "{frame} axis {k}: {fd} vs {}",
                s[k]
            );
        }
    }
}

fn arb_matrix(n: usize) -> impl Strategy<Value = DMatrix<f64>> {
    prop::collection::vec(-10.0..10.0f64, n * n).prop_map(move |v| DMatrix::from_vec(n, n, v))
}

proptest! {
    /// The eigen-decomposition of any real matrix: every pair has a residual of
    /// round-off size, Σ λ = trace A and Π λ = det A (relative 1e−10: the sums and
    /// products of 6 values of size ≤ 60 lose a few hundred ε).
    #[test]
    fn eigenpairs_satisfy_trace_and_determinant(a in arb_matrix(6)) {
        let e = quadspec::eigen::eigen(&a).unwrap();
        prop_assert!(e.residuals.iter().all(|r| *r <= linearise::EIGEN_RESIDUAL_TOL), "{:?}", e.residuals);
        let sum: nalgebra::Complex<f64> = e.values.iter().sum();
        let prod: nalgebra::Complex<f64> = e.values.iter().product();
        let scale = a.norm();
        prop_assert!((sum.re - a.trace()).abs() <= 1e-10 * scale && sum.im.abs() <= 1e-10 * scale);
        let det = a.determinant();
        prop_assert!((prod.re - det).abs() <= 1e-10 * scale.powi(6) && prod.im.abs() <= 1e-10 * scale.powi(6));
    }

    /// The staircase rank of a system built with a known uncontrollable part:
    /// A = T blockdiag(A1, A2) T⁻¹ and B = T (B1; 0) with (A1, B1) a controllable pair
    /// of size k (its Kalman matrix, well conditioned for k ≤ 3, has |det| > 1e−2) and
    /// A2 arbitrary, T well conditioned: the rank is exactly k. Observability is the
    /// same law for (Aᵀ, Bᵀ).
    #[test]
    fn staircase_rank_finds_the_uncontrollable_part(
        k in 1usize..4, a1 in prop::collection::vec(-2.0..2.0f64, 9), b1 in prop::collection::vec(0.5..2.0f64, 3),
        a2 in prop::collection::vec(-2.0..2.0f64, 9), t in prop::collection::vec(-0.5..0.5f64, 36),
    ) {
        let n = 6;
        let mut a = DMatrix::zeros(n, n);
        for i in 0..k { for j in 0..k { a[(i, j)] = a1[3 * i + j]; } }
        for i in k..n { for j in k..n { a[(i, j)] = a2[(3 * (i - k) + (j - k)) % 9]; } }
        let mut b = DMatrix::zeros(n, 1);
        for i in 0..k { b[(i, 0)] = b1[i]; }
        // the small pair is controllable: det of its Kalman matrix well away from 0
        let ak = a.view((0, 0), (k, k)).into_owned();
        let bk = b.view((0, 0), (k, 1)).into_owned();
        let mut kal = DMatrix::zeros(k, k);
        let mut col = bk.clone();
        for j in 0..k { kal.set_column(j, &col.column(0)); col = &ak * col; }
        prop_assume!(kal.determinant().abs() > 1e-2);
        // T = I + small random, well conditioned
        let tm = DMatrix::identity(n, n) + DMatrix::from_vec(n, n, t) * 0.3;
        let tinv = tm.clone().try_inverse().unwrap();
        let a = &tm * a * &tinv;
        let b = &tm * b;
        let r = linearise::controllability(&a, &b).unwrap();
        prop_assert_eq!(r.rank, k, "{:?}", r);
        let o = linearise::observability(&a.transpose(), &b.transpose()).unwrap();
        prop_assert_eq!(o.rank, k);
    }
}

/// Straight flight with unequal drag constants (K_dx ≠ K_dy) at a heading of 30°:
/// for the paper model's world drag the scenarios' fixed-point trim (ψ = 0, solved in
/// the heading frame) is then only a guess, and Newton on the production force balance
/// must finish the job; both models end at an equilibrium.
#[test]
fn forward_trim_with_anisotropic_drag_needs_newton() {
    for model in Model::ALL {
        let mut spec = LinSpec::new(Frame::Plus, model);
        spec.params = spec.params.with(|s| s.drag = [0.05, 0.3, 0.4]).unwrap();
        spec.trim = TrimKind::Forward {
            speed: 6.0,
            heading: 30f64.to_radians(),
        };
        let lm = LinearModel::<4>::new(&spec).unwrap();
        let t = lm.trim();
        // the reference model's body drag does not see the heading: its guess is exact
        assert!(
            model == Model::Reference || t.iterations > 0,
            "{model}: {t:?}"
        );
        // Newton stops at 1e−13 g on v̇; the full residual adds round-off only
        assert!(t.residual <= 1e-9, "{model}: {t:?}");
        assert!((t.euler[2] - 30f64.to_radians()).abs() < 1e-15);
    }
}

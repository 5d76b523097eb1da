//! Suite 2: the 45° symmetry.
//!
//! The X form of each preset is its plus form yawed clockwise by half a rotor spacing
//! (45° for the quads), with the same rotor numbering and spins: rotor i of the cross
//! frame is rotor i of the plus frame, moved. Laws:
//! - Wrench (exact, linear algebra): for any rotor speeds, B_x w = D B_+ w with
//!   D = diag(1, R(−π/n), 1): thrust and yaw equal, the (roll, pitch) moment vector
//!   turned by −π/n. Checked for quads, hexas and octos.
//! - Trajectory (metamorphic, reference model): with I_x = I_y and K_dx = K_dy the two
//!   labellings describe one physical vehicle. A plus-frame moment about the diagonal
//!   (u2, u3) = R(45°)(δ(t), 0) and a cross-frame body-x moment δ(t), each with the same
//!   rate damping −k ω, from initial states related by R_z(45°), give the same motion:
//!   ω_+ = R_z ω_x, v_+ = R_z v_x, r_+ = R_z r_x, R_+ = R_z R_x R_zᵀ, equal rotor speeds
//!   and energy. RK4 commutes with the rotation, so the two runs differ by round-off
//!   only. The law is open-loop on purpose: the paper's PID acts on Euler angles, which
//!   are not equivariant under a yaw of the body axes (nor is the paper model's
//!   η̇ = ω), so a closed-loop version holds only to first order in the angles.

use crate::harness::{OpenLoop, run};
use crate::strategies::{self, cases, valid};
use nalgebra::{Matrix2, Matrix3, Rotation3, SMatrix, SVector, Vector2, Vector3, Vector4};
use proptest::prelude::*;
use quadspec::dynamics::{ModelOptions, Plant, State, rotation_from_quaternion};
use quadspec::frame::{Frame, Geometry, Rotor};
use quadspec::integrate::rk4;
use quadspec::mixer::Mixer;
use quadspec::params::Params;

/// Checks B_x w = diag(1, R(angle), 1) B_+ w, to 8 ε of Σ|B_ki w_i| per row (each row
/// is a sum of R products whose factors carry one rounding each, plus the rotation).
pub fn check_rotated_wrench<const R: usize>(
    b_plus: &SMatrix<f64, 4, R>,
    b_x: &SMatrix<f64, 4, R>,
    angle: f64,
    w: &SVector<f64, R>,
) -> Result<(), String> {
    let up = b_plus * w;
    let ux = b_x * w;
    let (s, c) = angle.sin_cos();
    let m = Matrix2::new(c, -s, s, c) * Vector2::new(up[1], up[2]);
    let want = Vector4::new(up[0], m.x, m.y, up[3]);
    let scale = (b_plus.abs() * w.abs()).max() + (b_x.abs() * w.abs()).max();
    let err = (ux - want).amax();
    if err <= 8.0 * R as f64 * f64::EPSILON * scale {
        Ok(())
    } else {
        Err(format!(
            "X-form wrench {ux:?} is not the turned plus wrench {want:?} (error {err:e})"
        ))
    }
}

fn check_pair<const R: usize>(
    plus: Frame,
    x: Frame,
    p: &Params,
    w: &SVector<f64, R>,
) -> Result<(), String> {
    let gp = valid(plus.geometry::<R>(p.arm_length), "plus form");
    let gx = valid(x.geometry::<R>(p.arm_length), "x form");
    let angle = -std::f64::consts::PI / R as f64;
    let (bp, bx) = (gp.effectiveness(p.kf, p.kh), gx.effectiveness(p.kf, p.kh));
    check_rotated_wrench(&bp, &bx, angle, w)?;
    // Through the plant (signed squares of the speeds), the same.
    let speeds = w.map(|v| v.sqrt());
    let pp = Plant::new(*p, &gp, ModelOptions::REFERENCE);
    let px = Plant::new(*p, &gx, ModelOptions::REFERENCE);
    let (up, ux) = (pp.wrench(&speeds), px.wrench(&speeds));
    let (s, c) = angle.sin_cos();
    let m = Matrix2::new(c, -s, s, c) * Vector2::new(up[1], up[2]);
    let err = (ux - Vector4::new(up[0], m.x, m.y, up[3])).amax();
    if err > 64.0 * f64::EPSILON * up[0] * p.arm_length {
        return Err(format!("plant wrench differs by {err:e}"));
    }
    Ok(())
}

/// R_z(45°): cross-body components → plus-body components.
fn yaw45() -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4).matrix()
}

/// Initial conditions and command of one metamorphic run, in cross-frame axes.
#[derive(Debug, Clone, Copy)]
pub struct Manoeuvre {
    /// Roll-moment amplitude δ, as a fraction of the cross frame's largest in-limit
    /// roll moment at hover.
    pub amplitude: f64,
    /// Period of δ(t) = amplitude sin(2π t / period), s.
    pub period: f64,
    /// Rate damping k, N·m·s/rad (all three axes; equivariant because it is isotropic).
    pub damping: f64,
    /// A constant yaw moment, N·m (invariant under the yaw).
    pub yaw: f64,
    /// Initial body rates, cross axes.
    pub omega0: Vector3<f64>,
    /// Initial velocity, cross world axes.
    pub v0: Vector3<f64>,
}

fn manoeuvre() -> impl Strategy<Value = Manoeuvre> {
    (
        0.05..0.6f64,
        0.4..2.0f64,
        0.0..0.02f64,
        -0.01..0.01f64,
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-5.0..5.0f64),
    )
        .prop_map(|(amplitude, period, damping, yaw, w, v)| Manoeuvre {
            amplitude,
            period,
            damping,
            yaw,
            omega0: Vector3::from(w),
            v0: Vector3::from(v),
        })
}

/// The largest distance over the run between the plus trajectory and the turned cross
/// trajectory (rates rad/s, velocities m/s, positions m, rotation entries, speeds
/// relative to hover, energy relative to hover energy), given the plus geometry, the
/// cross geometry the plant flies with and the one its mixer was built for (the same,
/// unless a test miswires the motors on purpose), and the direction of the plus
/// frame's moment (π/4 is the cross frame's body x axis).
pub fn metamorphic_distance(
    p: &Params,
    plus: &Geometry<4>,
    cross: &Geometry<4>,
    cross_mixer: &Geometry<4>,
    mv: &Manoeuvre,
    plus_diagonal: f64,
) -> Result<f64, String> {
    let opts = ModelOptions::REFERENCE;
    let pp = Plant::new(*p, plus, opts);
    let px = Plant::new(*p, cross, opts);
    let mp = Mixer::new(plus, p).map_err(|e| e.to_string())?;
    let mx = Mixer::new(cross_mixer, p).map_err(|e| e.to_string())?;
    let weight = p.weight();
    let roll_max = strategies::largest_inside(&mx, weight, &Vector3::x());
    let delta = mv.amplitude * roll_max;
    let drive = move |t: f64| delta * (std::f64::consts::TAU * t / mv.period).sin();
    let k = mv.damping;
    let yaw = mv.yaw;
    let (dc, ds) = (plus_diagonal.cos(), plus_diagonal.sin());
    let cross_sys = OpenLoop {
        plant: &px,
        mixer: &mx,
        command: move |t: f64, x: &State<4>| {
            let w = x.body_rates;
            Vector4::new(weight, drive(t) - k * w.x, -k * w.y, yaw - k * w.z)
        },
    };
    let plus_sys = OpenLoop {
        plant: &pp,
        mixer: &mp,
        command: move |t: f64, x: &State<4>| {
            let w = x.body_rates;
            Vector4::new(
                weight,
                dc * drive(t) - k * w.x,
                ds * drive(t) - k * w.y,
                yaw - k * w.z,
            )
        },
    };
    let q = yaw45();
    let hover = mx.hover().map(f64::sqrt);
    let mut xc = State::<4>::at_rest(Vector3::zeros(), hover);
    xc.body_rates = mv.omega0;
    xc.velocity = mv.v0;
    let mut xp = xc;
    xp.body_rates = q * mv.omega0;
    xp.velocity = q * mv.v0;
    let (h, n) = (2e-3, 1000);
    let tc = run(&cross_sys, xc, h, n, rk4);
    let tp = run(&plus_sys, xp, h, n, rk4);
    let e_ref = hover.map(|w| w.powi(3)).sum() * p.kh * h * n as f64;
    let mut worst: f64 = 0.0;
    for (a, b) in tp.iter().zip(&tc) {
        let ra = rotation_from_quaternion(&a.quaternion);
        let rb = q * rotation_from_quaternion(&b.quaternion) * q.transpose();
        worst = worst
            .max((a.body_rates - q * b.body_rates).amax())
            .max((a.velocity - q * b.velocity).amax())
            .max((a.position - q * b.position).amax())
            .max((ra - rb).amax())
            .max((a.rotor_speeds - b.rotor_speeds).amax() / hover[0])
            .max((a.energy - b.energy).abs() / e_ref);
    }
    Ok(worst)
}

/// Round-off through 1000 RK4 steps of a damped system: each step adds a few ε of
/// relative error and the motion (bounded rates, |ω| ≲ 10 rad/s over 2 s) amplifies it
/// at most by e^{|ω| t}; 1e−9 leaves a wide margin over the ≈ 1e−13 observed while
/// being far below any modelling difference (a swapped motor gives ≳ 1e−3).
const METAMORPHIC_TOL: f64 = 1e-9;

proptest! {
    #![proptest_config(cases(32))]

    #[test]
    fn x_form_wrench_is_the_plus_wrench_turned(p in strategies::params(), w4 in prop::array::uniform4(0.0..1e6f64), w6 in prop::array::uniform6(0.0..1e6f64), w8 in prop::array::uniform8(0.0..1e6f64)) {
        check_pair::<4>(Frame::Plus, Frame::Cross, &p, &SVector::from(w4)).map_err(TestCaseError::fail)?;
        check_pair::<6>(Frame::HexaPlus, Frame::HexaX, &p, &SVector::from(w6)).map_err(TestCaseError::fail)?;
        check_pair::<8>(Frame::OctaPlus, Frame::OctaX, &p, &SVector::from(w8)).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(cases(8))]

    #[test]
    fn plus_diagonal_roll_is_cross_body_roll(p in strategies::symmetric_params(), mv in manoeuvre()) {
        let plus = valid(Frame::Plus.geometry::<4>(p.arm_length), "plus");
        let cross = valid(Frame::Cross.geometry::<4>(p.arm_length), "cross");
        let d = metamorphic_distance(&p, &plus, &cross, &cross, &mv, std::f64::consts::FRAC_PI_4).map_err(TestCaseError::fail)?;
        prop_assert!(d <= METAMORPHIC_TOL, "distance {d:e}");
    }
}

/// Mutations through the public seams.
mod mutations {
    use super::*;
    use quadspec::frame::Spin;

    fn swapped_cross(p: &Params) -> Geometry<4> {
        let g = valid(Frame::Cross.geometry::<4>(p.arm_length), "cross");
        let mut r: [Rotor; 4] = *g.rotors();
        // Motors 1 and 2 swapped (miswired: label 1 drives the rotor at place 2).
        r.swap(0, 1);
        valid(Geometry::new("swapped", r), "swapped cross")
    }

    #[test]
    fn swapped_motors_break_the_wrench_symmetry() {
        let p = Params::paper_plus();
        let plus = valid(Frame::Plus.geometry::<4>(p.arm_length), "plus");
        let w = SVector::<f64, 4>::new(1.0e5, 1.3e5, 1.6e5, 1.9e5);
        let bp = plus.effectiveness(p.kf, p.kh);
        let bad = swapped_cross(&p).effectiveness(p.kf, p.kh);
        assert!(
            bad != valid(Frame::Cross.geometry::<4>(p.arm_length), "cross")
                .effectiveness(p.kf, p.kh)
        );
        assert!(check_rotated_wrench(&bp, &bad, -std::f64::consts::FRAC_PI_4, &w).is_err());
        // The right angle matters: +45° is the wrong way.
        let good =
            valid(Frame::Cross.geometry::<4>(p.arm_length), "cross").effectiveness(p.kf, p.kh);
        assert!(check_rotated_wrench(&bp, &good, -std::f64::consts::FRAC_PI_4, &w).is_ok());
        assert!(check_rotated_wrench(&bp, &good, std::f64::consts::FRAC_PI_4, &w).is_err());
    }

    #[test]
    fn metamorphic_law_rejects_a_swapped_motor_a_flipped_spin_and_the_wrong_diagonal() {
        let p = valid(
            Params::paper_plus().with(|s| {
                s.inertia = [0.011, 0.011, 0.02];
                s.drag = [0.12, 0.12, 0.4];
            }),
            "symmetric",
        );
        let plus = valid(Frame::Plus.geometry::<4>(p.arm_length), "plus");
        let cross = valid(Frame::Cross.geometry::<4>(p.arm_length), "cross");
        let mv = Manoeuvre {
            amplitude: 0.3,
            period: 1.0,
            damping: 0.01,
            yaw: 0.002,
            omega0: Vector3::new(0.2, -0.1, 0.3),
            v0: Vector3::new(1.0, 2.0, 0.0),
        };
        let ok = metamorphic_distance(&p, &plus, &cross, &cross, &mv, std::f64::consts::FRAC_PI_4)
            .unwrap();
        assert!(ok <= METAMORPHIC_TOL, "{ok:e}");
        let swapped = metamorphic_distance(
            &p,
            &plus,
            &swapped_cross(&p),
            &cross,
            &mv,
            std::f64::consts::FRAC_PI_4,
        )
        .unwrap();
        assert!(swapped > 1e3 * METAMORPHIC_TOL, "{swapped:e}");
        let mut r = *cross.rotors();
        // Every spin reversed (reversing only some makes the frame rank-deficient).
        for rotor in r.iter_mut() {
            rotor.spin = match rotor.spin {
                Spin::Clockwise => Spin::CounterClockwise,
                Spin::CounterClockwise => Spin::Clockwise,
            };
        }
        let flipped = valid(Geometry::new("flipped", r), "flipped");
        let d = metamorphic_distance(
            &p,
            &plus,
            &flipped,
            &flipped,
            &mv,
            std::f64::consts::FRAC_PI_4,
        )
        .unwrap();
        assert!(d > 1e3 * METAMORPHIC_TOL, "{d:e}");
        let wrong =
            metamorphic_distance(&p, &plus, &cross, &cross, &mv, -std::f64::consts::FRAC_PI_4)
                .unwrap();
        assert!(wrong > 1e3 * METAMORPHIC_TOL, "{wrong:e}");
        eprintln!(
            "metamorphic distance: law {ok:e}, swapped {swapped:e}, flipped {d:e}, wrong diagonal {wrong:e}"
        );
    }
}

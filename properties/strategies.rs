//! The one place for proptest strategies. Every input is valid by construction (no
//! `prop_assume!`): parameters inside named physical ranges, frames with their rotors in
//! cyclic order and alternating spins (full rank), states inside a stated envelope,
//! commands scaled to stay inside the motor limits. The [`wild`] strategies are the
//! exception on purpose: arbitrary finite numbers for the robustness suite.
//!
//! Case counts: [`cases`] gives a low default per suite; proptest's macro applies the
//! `PROPTEST_CASES` environment variable over it (`contextualize_config`), so
//! `PROPTEST_CASES=1000 cargo test --test properties` runs every property 1000 times.

#![allow(dead_code)]

use nalgebra::{SVector, Vector3, Vector4};
use proptest::prelude::*;
use quadspec::frame::{Frame, Geometry, Rotor, Spin};
use quadspec::mixer::Mixer;
use quadspec::params::{Gains, Params, ParamsSpec, UpperLimit};

/// Named ranges of the valid-parameter strategies (SI units).
pub mod ranges {
    use std::ops::RangeInclusive;

    /// Mass, kg: a 300 g racer to a 3 kg camera quad (paper: 0.841).
    pub const MASS: RangeInclusive<f64> = 0.3..=3.0;
    /// Gravity, m/s²: anywhere on the Earth's surface (assumed 9.81).
    pub const GRAVITY: RangeInclusive<f64> = 9.78..=9.83;
    /// Arm length, m (paper: 0.30).
    pub const ARM: RangeInclusive<f64> = 0.1..=0.6;
    /// Thrust coefficient K_f, N·s² (paper: 1.3328e−5).
    pub const KF: RangeInclusive<f64> = 2e-6..=5e-5;
    /// K_h / K_f, m (paper: 0.104; real propellers ≈ 0.01–0.03).
    pub const KH_OVER_KF: RangeInclusive<f64> = 0.005..=0.15;
    /// Rotor inertia J_r, kg·m² (paper: 0.0045).
    pub const JR: RangeInclusive<f64> = 0.0..=5e-3;
    /// Transverse inertias I_x, I_y, kg·m² (paper: ≈ 0.011).
    pub const INERTIA: RangeInclusive<f64> = 0.003..=0.06;
    /// I_z above |I_x − I_y|, as a fraction of 2 min(I_x, I_y) (keeps the triangle
    /// inequality by construction; 1 is the flat-plate limit).
    pub const IZ_FRACTION: RangeInclusive<f64> = 0.3..=1.0;
    /// Horizontal drag K_dx, K_dy (paper: 0.104, 0.1465).
    pub const DRAG_H: RangeInclusive<f64> = 0.0..=0.5;
    /// Vertical drag K_dz (paper: 0.4044).
    pub const DRAG_V: RangeInclusive<f64> = 0.0..=0.8;
    /// Thrust-to-weight ratio at full throttle (assumed 2).
    pub const THRUST_TO_WEIGHT: RangeInclusive<f64> = 1.5..=4.0;
    /// Radial perturbation of a random geometry, fraction of the arm length.
    pub const RADIUS_FACTOR: RangeInclusive<f64> = 0.75..=1.25;
    /// Angular perturbation of a random geometry, fraction of the rotor spacing.
    pub const ANGLE_JITTER: RangeInclusive<f64> = -0.12..=0.12;
    /// Roll and pitch of a random state, rad (±70°: clear of the Euler singularity).
    pub const TILT: RangeInclusive<f64> = -1.22..=1.22;
    /// Body rates of a random state, rad/s.
    pub const RATE: RangeInclusive<f64> = -5.0..=5.0;
    /// Velocity components of a random state, m/s.
    pub const SPEED: RangeInclusive<f64> = -10.0..=10.0;
    /// Fraction of the largest in-limit command along a direction.
    pub const COMMAND_FRACTION: RangeInclusive<f64> = 0.05..=0.95;
}

/// The default configuration with `n` cases (overridden by `PROPTEST_CASES`).
pub fn cases(n: u32) -> ProptestConfig {
    ProptestConfig::with_cases(n)
}

/// Unwraps a constructor of an input that is valid by construction.
pub fn valid<T, E: std::fmt::Display>(r: Result<T, E>, what: &str) -> T {
    match r {
        Ok(v) => v,
        Err(e) => panic!("strategy bug: {what} is not valid by construction: {e}"),
    }
}

fn inertia() -> impl Strategy<Value = [f64; 3]> {
    (ranges::INERTIA, ranges::INERTIA, ranges::IZ_FRACTION).prop_map(|(ix, iy, f)| {
        let iz = (ix - iy).abs() + f * 2.0 * ix.min(iy);
        [ix, iy, iz]
    })
}

/// Valid parameters: every field in its named range, gains of Table 3, instantaneous
/// motors, Ω_min = 0.
pub fn params() -> impl Strategy<Value = Params> {
    (
        (ranges::MASS, ranges::GRAVITY, ranges::ARM, ranges::KF),
        (ranges::KH_OVER_KF, ranges::JR, inertia()),
        (ranges::DRAG_H, ranges::DRAG_H, ranges::DRAG_V),
        prop_oneof![
            4 => ranges::THRUST_TO_WEIGHT.prop_map(UpperLimit::ThrustToWeight),
            1 => Just(UpperLimit::None),
        ],
    )
        .prop_map(
            |((mass, gravity, arm, kf), (ratio, jr, inertia), (kdx, kdy, kdz), ttw)| {
                let spec = ParamsSpec {
                    mass,
                    gravity,
                    arm_length: arm,
                    kf,
                    kh: ratio * kf,
                    jr,
                    inertia,
                    drag: [kdx, kdy, kdz],
                    tau_m: 0.0,
                    omega_min: 0.0,
                    thrust_to_weight: ttw,
                    gains: Gains::PAPER,
                };
                valid(Params::new(spec), "params()")
            },
        )
}

/// Valid parameters of a body symmetric about z: I_x = I_y and K_dx = K_dy, so that the
/// plus and cross labellings describe the same physical vehicle.
pub fn symmetric_params() -> impl Strategy<Value = Params> {
    (
        params(),
        ranges::INERTIA,
        ranges::IZ_FRACTION,
        ranges::DRAG_H,
    )
        .prop_map(|(p, it, f, kd)| {
            valid(
                p.with(|s| {
                    s.inertia = [it, it, f * 2.0 * it];
                    s.drag = [kd, kd, s.drag[2]];
                }),
                "symmetric_params()",
            )
        })
}

/// One of the paper's two quads.
pub fn quad() -> impl Strategy<Value = Frame> {
    prop::sample::select(Frame::QUADS.to_vec())
}

/// A random layout of `R` rotors of full rank: the regular plus layout with each rotor
/// moved along its arm by [`ranges::RADIUS_FACTOR`] and around the centre by
/// [`ranges::ANGLE_JITTER`] of the spacing, spins alternating. The rotors stay in cyclic
/// order with alternating spins, so the yaw row cannot be an affine function of the
/// positions (its values alternate in sign around a convex polygon) and B has rank 4.
pub fn geometry<const R: usize>(arm: f64) -> impl Strategy<Value = Geometry<R>> {
    (
        prop::array::uniform::<_, R>(ranges::RADIUS_FACTOR),
        prop::array::uniform::<_, R>(ranges::ANGLE_JITTER),
        any::<bool>(),
    )
        .prop_map(move |(radius, jitter, first_cw)| {
            let step = std::f64::consts::TAU / R as f64;
            let rotors = std::array::from_fn(|k| {
                let angle = -(k as f64 + jitter[k]) * step;
                let cw = (k % 2 == 0) == first_cw;
                Rotor {
                    x: arm * radius[k] * angle.cos(),
                    y: arm * radius[k] * angle.sin(),
                    spin: if cw {
                        Spin::Clockwise
                    } else {
                        Spin::CounterClockwise
                    },
                }
            });
            valid(Geometry::new("random", rotors), "geometry()")
        })
}

/// Why a rank-deficient layout is rank-deficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Deficiency {
    /// Every rotor spins the same way: yaw is proportional to thrust.
    SameSpin,
    /// Every rotor on one line through the centre: roll and pitch are proportional.
    Collinear,
    /// Quad with adjacent pairs spinning alike on a regular layout: the yaw row is an
    /// affine function of the rotor positions (a combination of the other three rows).
    AdjacentPairs,
}

/// A layout of 4 rotors whose B has rank below 4, and why.
pub fn rank_deficient() -> impl Strategy<Value = (Geometry<4>, Deficiency)> {
    let spin = |cw: bool| {
        if cw {
            Spin::Clockwise
        } else {
            Spin::CounterClockwise
        }
    };
    (
        prop::sample::select(vec![
            Deficiency::SameSpin,
            Deficiency::Collinear,
            Deficiency::AdjacentPairs,
        ]),
        ranges::ARM,
        -std::f64::consts::PI..std::f64::consts::PI,
        prop::array::uniform4(any::<bool>()),
    )
        .prop_map(move |(kind, arm, heading, cw)| {
            let r = |x: f64, y: f64, s: bool| Rotor {
                x,
                y,
                spin: spin(s),
            };
            let (c, s) = (heading.cos(), heading.sin());
            let rotors = match kind {
                Deficiency::SameSpin => {
                    let all = cw[0];
                    std::array::from_fn(|k| {
                        let a = -(k as f64) * std::f64::consts::FRAC_PI_2 + heading;
                        r(arm * a.cos(), arm * a.sin(), all)
                    })
                }
                Deficiency::Collinear => {
                    let t = [1.0, -1.0, 0.5, -0.5];
                    std::array::from_fn(|k| r(arm * t[k] * c, arm * t[k] * s, k % 2 == 0))
                }
                Deficiency::AdjacentPairs => {
                    let spins = [true, true, false, false];
                    std::array::from_fn(|k| {
                        let a = -(k as f64) * std::f64::consts::FRAC_PI_2 + heading;
                        r(arm * a.cos(), arm * a.sin(), spins[k])
                    })
                }
            };
            (
                valid(Geometry::new("deficient", rotors), "rank_deficient()"),
                kind,
            )
        })
}

/// A state inside the envelope of [`ranges`]: any position near the origin, tilt,
/// heading, velocity and body rates, with the given rotor speeds.
pub fn state<const R: usize>() -> impl Strategy<Value = quadspec::dynamics::State<R>> {
    (
        prop::array::uniform3(-100.0..100.0f64),
        prop::array::uniform3(ranges::SPEED),
        (
            ranges::TILT,
            ranges::TILT,
            -std::f64::consts::PI..std::f64::consts::PI,
        ),
        prop::array::uniform3(ranges::RATE),
    )
        .prop_map(|(pos, vel, (phi, theta, psi), rates)| {
            let mut x = quadspec::dynamics::State::<R>::at_rest(
                Vector3::new(phi, theta, psi),
                SVector::zeros(),
            );
            x.position = Vector3::from(pos);
            x.velocity = Vector3::from(vel);
            x.body_rates = Vector3::from(rates);
            x
        })
}

/// A unit direction in the (u2, u3) plane at angle `angle` from the roll axis.
pub fn planar(angle: f64) -> Vector3<f64> {
    Vector3::new(angle.cos(), angle.sin(), 0.0)
}

/// A random direction of the moment command (u2, u3, u4), unit norm.
pub fn moment_direction() -> impl Strategy<Value = Vector3<f64>> {
    (0.0..std::f64::consts::TAU, -1.0..1.0f64).prop_map(|(a, z)| {
        let r = (1.0 - z * z).sqrt();
        Vector3::new(r * a.cos(), r * a.sin(), z)
    })
}

/// The largest s such that B⁺ (u1, s·m) stays inside the motor limits, for thrust `u1`
/// and moment direction `m`.
pub fn largest_inside<const R: usize>(mixer: &Mixer<R>, u1: f64, m: &Vector3<f64>) -> f64 {
    let base = mixer.matrix() * Vector4::new(u1, 0.0, 0.0, 0.0);
    let dir = mixer.matrix() * Vector4::new(0.0, m.x, m.y, m.z);
    let lim = mixer.limits();
    let mut s = f64::INFINITY;
    for (b, d) in base.iter().zip(dir.iter()) {
        if *d > 0.0 {
            s = s.min((lim.w_max - b) / d);
        } else if *d < 0.0 {
            s = s.min((lim.w_min - b) / d);
        }
    }
    s
}

/// A moment command along `m` at `fraction` of the largest one inside the limits about
/// the hover collective.
pub fn command_inside<const R: usize>(
    mixer: &Mixer<R>,
    params: &Params,
    m: &Vector3<f64>,
    fraction: f64,
) -> Vector4<f64> {
    let s = largest_inside(mixer, params.weight(), m) * fraction;
    Vector4::new(params.weight(), s * m.x, s * m.y, s * m.z)
}

/// Arbitrary finite numbers for the robustness suite: wide magnitudes, both signs,
/// zero, and tiny values.
pub mod wild {
    use proptest::prelude::*;

    /// Any finite f64 between −1e6 and 1e6, with zero, ±tiny and the unit interval
    /// over-represented.
    pub fn f64() -> impl Strategy<Value = f64> {
        prop_oneof![
            3 => -1e6..1e6f64,
            3 => -2.0..2.0f64,
            1 => Just(0.0),
            1 => Just(-0.0),
            1 => Just(1e-300),
            1 => Just(-1e-300),
            1 => prop::sample::select(vec![1e-12, 1e-6, 1e3, 1e5, -1e5]),
        ]
    }

    /// Three of them.
    pub fn f64x3() -> impl Strategy<Value = [f64; 3]> {
        [f64(), f64(), f64()]
    }
}

/// Valid parameters with a motor range that has a floor: [`params`] with an upper
/// limit always (the attainable moment set is bounded only then) and Ω_min up to
/// 0.8 of the hover speed of `rotors` rotors, so that hover stays inside the range.
pub fn limited_params(rotors: usize) -> impl Strategy<Value = Params> {
    (params(), ranges::THRUST_TO_WEIGHT, 0.0..0.8f64).prop_map(move |(p, r, floor)| {
        let hover = quadspec::closed_form::hover_speed(&p, rotors);
        valid(
            p.with(|s| {
                s.thrust_to_weight = UpperLimit::ThrustToWeight(r);
                s.omega_min = floor * hover;
            }),
            "limited_params()",
        )
    })
}

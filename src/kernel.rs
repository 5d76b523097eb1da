//! The step kernel: a fast single-vehicle RK4 step and a batched, SIMD, multi-core
//! step for quadrotors.
//!
//! The readable model ([`crate::dynamics`], [`crate::controller`], [`crate::mixer`],
//! [`crate::closed_loop`]) is the one the specification is tested on; this module is a
//! second implementation of exactly the same equations, written for speed, and tested
//! against it (`tests/kernel.rs`: same trajectories to round-off over random states
//! and options). It covers every option of the readable model for four rotors: both
//! models, every drag law, the c9, gyroscopic and reaction switches, limits on/off,
//! η̇ = ω or η̇ = T ω, motor lag τ_m ≥ 0, both derivative modes, both collective laws,
//! and the continuous or the sampled controller.
//!
//! # What makes it fast
//! - One flat, branch-light function over plain arrays, generic over the number type
//!   [`Lane`]: `f64` for one vehicle, [`V`] (a pack of [`LANES`] `f64`) for the batch.
//! - The options that decide which state fields are integrated (reference or paper
//!   model, sampled or continuous controller, τ_m > 0) are type parameters (a private
//!   `Shape`): each of the eight combinations is compiled on its own, without the
//!   fields, copies and branches it does not use, and chosen once per call. The other
//!   options are branches on constants of [`FastQuad`], the same for every vehicle.
//! - With a sampled controller and instantaneous motors (τ_m = 0) the mixer output is
//!   the same at the four RK4 stages (the command is held): it is computed once.
//! - The transcendental functions are branch-free polynomial versions (Cephes' atan
//!   and sin/cos kernels with Cody–Waite reduction, ≈ 1 ulp) that vectorise, instead of
//!   calls into libm: [`atan2`], [`asin`], [`sin_cos`]. The readable model uses libm;
//!   the two agree to a few ulp (tested), so the trajectories agree to round-off.
//! - One vehicle uses the SIMD lanes across its own angles and rotors: the three
//!   sin/cos of the Euler angles, the three atan2 of the attitude and the four √ of
//!   the mixer are each one pack operation.
//! - Products and sums are fused multiply-adds (axpy of the RK4 stages, the dot
//!   products, the polynomials): one rounding instead of two, so the kernel and the
//!   readable model differ by round-off (`tests/kernel.rs`: within 1e-6 relative
//!   over 100 steps of random states and options, where that tolerance is derived),
//!   never by physics. 1/‖q‖ is one division and four products.
//!
//! # Batch layout and SIMD
//! [`Batch`] stores the vehicles as blocks of [`LANES`] vehicles, each block a
//! [`Quad<V>`] (a structure of arrays inside the block, "AoSoA"): every state component
//! of the block's vehicles is one [`V`], so each arithmetic operation is one SIMD
//! instruction on all lanes. The lane loops of [`V`] are vectorised by the compiler
//! (autovectorisation, checked in the bench binary: `objdump -d` of the
//! `FastQuad::blocks_avx2` instances shows about 11 900 packed `v…pd ymm` arithmetic
//! instructions (2800 of them fused multiply-adds) against about 125 scalar ones, and
//! the selections as `vblendvpd`). The kernel is compiled twice: for the baseline
//! x86-64 target (SSE2, 2 lanes per instruction, the library's correctly rounded
//! `fma`) and with AVX2 and FMA enabled (4 lanes, `vfmadd`), chosen at run time by
//! CPU feature detection. Only correctly rounded IEEE operations (+, −, ×, ÷, √, fused
//! multiply-add, min, max) are used, so both versions, the batch and the
//! single-vehicle path, give bit-identical results. [`Batch::step_par`] splits the
//! blocks over the rayon thread pool. (An AVX-512 build was measured and dropped: on
//! this machine class it was 30–50 % slower than AVX2 for the same code.)
//!
//! # Stepping semantics
//! [`FastQuad::step`] is one [`crate::integrate::Stepper::step`] with RK4 (RK4, then the
//! projection: attitude sync and, with τ_m = 0, the commanded rotor speeds);
//! [`FastQuad::sample`] is [`ClosedLoop::sample`]. [`Batch::step`] runs both for every
//! vehicle: a flight controller sampled at the step rate, which matches
//! [`crate::scenario::simulate`] when the sample period equals the step.

// The Cephes coefficients are quoted digit for digit as published.
#![allow(clippy::excessive_precision)]

use crate::closed_loop::ClosedLoop;
use crate::controller::{Collective, DerivativeMode, MIN_TILT_COS, Timing};
use crate::dynamics::{DragLaw, Model, State};
use nalgebra::{SVector, Vector3, Vector4};
use rayon::prelude::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Vehicles per block of the batch (and per SIMD pack [`V`]).
pub const LANES: usize = 4;
// `lanes!` writes the four lanes out.
const _: () = assert!(LANES == 4);

/// The number type of the kernel: one vehicle (`f64`) or a pack of them ([`V`]).
/// Every method is the lane-wise IEEE operation, so all implementations give the same
/// result per lane; the selections are lane-wise too (blends, not branches).
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// self · a + b with one rounding (fused multiply-add: one instruction where the
    /// CPU has FMA, the correctly rounded library `fma` otherwise, so every version
    /// gives the same result).
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// self · a + b with one rounding, a scalar `a`.
    fn mul_add_f(self, a: f64, b: Self) -> Self;
    /// √x.
    fn sqrt(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// max(x, o) (`f64::max`).
    fn max(self, o: f64) -> Self;
    /// min(x, o) (`f64::min`).
    fn min(self, o: f64) -> Self;
    /// |x| with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// Lane-wise `if a > b { x } else { y }`.
    fn if_gt(a: Self, b: Self, x: Self, y: Self) -> Self;
    /// Lane-wise `if a == b { x } else { y }`.
    fn if_eq(a: Self, b: Self, x: Self, y: Self) -> Self;
    /// True when every lane is below `limit` in magnitude (false for NaN).
    fn all_below(self, limit: f64) -> bool;
    /// `f` applied to every lane (the slow fallbacks).
    fn each(self, f: fn(f64) -> f64) -> Self;

    /// sign(x) √|x| ([`crate::mixer::signed_sqrt`], equal for every x).
    #[inline(always)]
    fn signed_sqrt(self) -> Self {
        self.abs().sqrt().copysign(self)
    }
    /// n where 0 < n < ∞, else 1 (the guard of the quaternion normalisation).
    #[inline(always)]
    fn norm_guard(self) -> Self {
        let one = Self::splat(1.0);
        let finite = Self::if_gt(Self::splat(f64::INFINITY), self, self, one);
        Self::if_gt(self, Self::splat(0.0), finite, one)
    }
    /// atan2(self, x), see [`atan2`].
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        atan2_lanes(self, x)
    }
    /// (sin x, cos x), see [`sin_cos`]; libm beyond [`SIN_COS_LIMIT`].
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        if self.all_below(SIN_COS_LIMIT) {
            sin_cos_lanes(self)
        } else {
            (self.each(f64::sin), self.each(f64::cos))
        }
    }

    // The three- and four-fold versions below let one vehicle (`f64`) use the SIMD
    // lanes across its angles and rotors: the lanes of a [`V`] compute exactly what
    // `f64` computes, so the results are the same either way.

    /// [`Lane::sin_cos`] of three angles.
    #[inline(always)]
    fn sin_cos3(a: [Self; 3]) -> [(Self, Self); 3] {
        a.map(Lane::sin_cos)
    }
    /// [`Lane::atan2`] of three pairs.
    #[inline(always)]
    fn atan2_3(y: [Self; 3], x: [Self; 3]) -> [Self; 3] {
        [y[0].atan2(x[0]), y[1].atan2(x[1]), y[2].atan2(x[2])]
    }
    /// [`Lane::signed_sqrt`] of four values.
    #[inline(always)]
    fn signed_sqrt4(a: [Self; 4]) -> [Self; 4] {
        a.map(Lane::signed_sqrt)
    }
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        f64::mul_add(self, a, b)
    }
    #[inline(always)]
    fn mul_add_f(self, a: f64, b: Self) -> Self {
        f64::mul_add(self, a, b)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: f64) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: f64) -> Self {
        f64::min(self, o)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn if_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
        if a > b { x } else { y }
    }
    #[inline(always)]
    fn if_eq(a: Self, b: Self, x: Self, y: Self) -> Self {
        if a == b { x } else { y }
    }
    #[inline(always)]
    fn all_below(self, limit: f64) -> bool {
        self.abs() < limit
    }
    #[inline(always)]
    fn each(self, f: fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn sin_cos3(a: [Self; 3]) -> [(Self, Self); 3] {
        let (s, c) = V([a[0], a[1], a[2], 0.0]).sin_cos();
        [(s.0[0], c.0[0]), (s.0[1], c.0[1]), (s.0[2], c.0[2])]
    }
    #[inline(always)]
    fn atan2_3(y: [Self; 3], x: [Self; 3]) -> [Self; 3] {
        let a = V([y[0], y[1], y[2], 0.0]).atan2(V([x[0], x[1], x[2], 1.0]));
        [a.0[0], a.0[1], a.0[2]]
    }
    #[inline(always)]
    fn signed_sqrt4(a: [Self; 4]) -> [Self; 4] {
        V(a).signed_sqrt().0
    }
}

/// A pack of [`LANES`] `f64`, one per vehicle; the operations are lane loops that the
/// compiler turns into SIMD instructions.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct V(pub [f64; LANES]);

/// `V` from a lane expression, written out lane by lane: straight-line code, which
/// the SLP vectoriser packs into SIMD instructions and which compiles fast at low
/// optimisation levels (a loop per operation does not).
macro_rules! lanes {
    (|$i:ident| $e:expr) => {{
        V([
            {
                let $i = 0;
                $e
            },
            {
                let $i = 1;
                $e
            },
            {
                let $i = 2;
                $e
            },
            {
                let $i = 3;
                $e
            },
        ])
    }};
}

macro_rules! lane_binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, o: V) -> V {
                lanes!(|i| self.0[i] $op o.0[i])
            }
        }
        impl $tr<f64> for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, o: f64) -> V {
                lanes!(|i| self.0[i] $op o)
            }
        }
    };
}
lane_binop!(Add, add, +);
lane_binop!(Sub, sub, -);
lane_binop!(Mul, mul, *);
lane_binop!(Div, div, /);

impl Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        lanes!(|i| -self.0[i])
    }
}

impl Lane for V {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        V([v; LANES])
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        lanes!(|i| self.0[i].mul_add(a.0[i], b.0[i]))
    }
    #[inline(always)]
    fn mul_add_f(self, a: f64, b: Self) -> Self {
        lanes!(|i| self.0[i].mul_add(a, b.0[i]))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        lanes!(|i| self.0[i].sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        lanes!(|i| self.0[i].abs())
    }
    #[inline(always)]
    fn max(self, o: f64) -> Self {
        lanes!(|i| self.0[i].max(o))
    }
    #[inline(always)]
    fn min(self, o: f64) -> Self {
        lanes!(|i| self.0[i].min(o))
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        lanes!(|i| self.0[i].copysign(sign.0[i]))
    }
    #[inline(always)]
    fn if_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
        lanes!(|i| if a.0[i] > b.0[i] { x.0[i] } else { y.0[i] })
    }
    #[inline(always)]
    fn if_eq(a: Self, b: Self, x: Self, y: Self) -> Self {
        lanes!(|i| if a.0[i] == b.0[i] { x.0[i] } else { y.0[i] })
    }
    #[inline(always)]
    fn all_below(self, limit: f64) -> bool {
        let [a, b, c, d] = self.0;
        (a.abs() < limit) & (b.abs() < limit) & (c.abs() < limit) & (d.abs() < limit)
    }
    fn each(self, f: fn(f64) -> f64) -> Self {
        lanes!(|i| f(self.0[i]))
    }
}

// Cephes atan (as in Go's math/atan.go): atan t = t + t z P(z)/Q(z), z = t², on
// |t| ≤ 0.66 after reduction by tan(3π/8) and 0.66.
const ATAN_P: [f64; 5] = [
    -8.750608600031904122785e-01,
    -1.615753718733365076637e+01,
    -7.500855792314704667340e+01,
    -1.228866684490136173410e+02,
    -6.485021904942025371773e+01,
];
const ATAN_Q: [f64; 5] = [
    2.485846490142306297962e+01,
    1.650270098316988542046e+02,
    4.328810604912902668951e+02,
    4.853903996359136964868e+02,
    1.945506571482613964425e+02,
];
/// π/2 = FRAC_PI_2 + MOREBITS.
const MOREBITS: f64 = 6.123233995736765886130e-17;
const TAN_3PI_8: f64 = 2.414_213_562_373_095;

/// atan2(y, x) without branches (it vectorises): the octant reduction is one
/// division, its numerator and denominator selected from |y| and |x|; Cephes' rational
/// kernel; about 1 ulp. atan2(±0, x ≥ 0) = ±0, atan2(±0, x < 0) = ±π, as libm; not
/// meant for infinities.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    atan2_lanes(y, x)
}

#[inline(always)]
fn atan2_lanes<T: Lane>(y: T, x: T) -> T {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    let s = T::splat;
    let zero = s(0.0);
    let ax = x.abs();
    let ay = y.abs();
    let big = ax * TAN_3PI_8;
    let mid = ax * 0.66;
    let num = T::if_gt(ay, big, -ax, T::if_gt(ay, mid, ay - ax, ay));
    let den = T::if_gt(ay, big, ay, T::if_gt(ay, mid, ay + ax, ax));
    let base = T::if_gt(ay, big, s(FRAC_PI_2), T::if_gt(ay, mid, s(FRAC_PI_4), zero));
    let more = T::if_gt(
        ay,
        big,
        s(MOREBITS),
        T::if_gt(ay, mid, s(0.5 * MOREBITS), zero),
    );
    let t = T::if_eq(ay, zero, zero, num / den);
    let z = t * t;
    let c = T::splat;
    let p = z
        .mul_add_f(ATAN_P[0], c(ATAN_P[1]))
        .mul_add(z, c(ATAN_P[2]))
        .mul_add(z, c(ATAN_P[3]))
        .mul_add(z, c(ATAN_P[4]));
    let q = (z + ATAN_Q[0])
        .mul_add(z, c(ATAN_Q[1]))
        .mul_add(z, c(ATAN_Q[2]))
        .mul_add(z, c(ATAN_Q[3]))
        .mul_add(z, c(ATAN_Q[4]));
    let a = (base + t.mul_add(z * p / q, t)) + more;
    let a = T::if_gt(zero, x, -a + PI, a);
    a.copysign(y)
}

/// asin x for x in [−1, 1], as atan2(x, √((1 − x)(1 + x))).
#[inline(always)]
pub fn asin<T: Lane>(x: T) -> T {
    x.atan2(((-x + 1.0) * (x + 1.0)).sqrt())
}

// Cephes sin/cos kernels on [−π/4, π/4] (as in Go's math/sin.go).
const SIN_C: [f64; 6] = [
    1.58962301576546568060e-10,
    -2.50507477628578072866e-8,
    2.75573136213857245213e-6,
    -1.98412698295895385996e-4,
    8.33333333332211858878e-3,
    -1.66666666666666307295e-1,
];
const COS_C: [f64; 6] = [
    -1.13585365213876817300e-11,
    2.08757008419747316778e-9,
    -2.75573141792967388112e-7,
    2.48015872888517045348e-5,
    -1.38888888888730564116e-3,
    4.16666666666665929218e-2,
];
// π/2 in three parts; the first two have short mantissas so that k·part is exact.
const PIO2_A: f64 = 1.570_796_251_296_997_070_31;
const PIO2_B: f64 = 7.549_789_415_861_596_353_36e-8;
const PIO2_C: f64 = 5.390_302_858_158_119_052_90e-15;
/// 1.5 · 2⁵²: (x + M) − M rounds x to an integer (ties to even) for |x| < 2⁵¹.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// [`sin_cos`] is used below this |x|; libm above (the three-part reduction keeps
/// about 1 ulp up to here).
pub const SIN_COS_LIMIT: f64 = 1.0e6;

/// (sin x, cos x) without branches for |x| < [`SIN_COS_LIMIT`]: x = k π/2 + r with
/// |r| ≤ π/4 (Cody–Waite), Cephes' polynomials for sin r and cos r, and the quadrant
/// k mod 4 by selection; about 1 ulp.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    sin_cos_lanes(x)
}

#[inline(always)]
fn sin_cos_lanes<T: Lane>(x: T) -> (T, T) {
    let s = T::splat;
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = (-k).mul_add_f(PIO2_C, (-k).mul_add_f(PIO2_B, (-k).mul_add_f(PIO2_A, x)));
    let z = r * r;
    let horner = |c: &[f64; 6]| {
        z.mul_add_f(c[0], s(c[1]))
            .mul_add(z, s(c[2]))
            .mul_add(z, s(c[3]))
            .mul_add(z, s(c[4]))
            .mul_add(z, s(c[5]))
    };
    let ps = horner(&SIN_C);
    let pc = horner(&COS_C);
    let sr = (r * z).mul_add(ps, r);
    let cr = (z * z).mul_add(pc, -(z * 0.5) + 1.0);
    // k mod 4 in {−2, −1, 0, 1, 2} (±2 are the same quadrant).
    let q = k - ((k * 0.25 + ROUND_MAGIC) - ROUND_MAGIC) * 4.0;
    let aq = q.abs();
    let (one, minus) = (s(1.0), s(-1.0));
    // Odd quadrants swap sin and cos.
    let a = T::if_eq(aq, one, cr, sr);
    let b = T::if_eq(aq, one, sr, cr);
    // sin > 0 in quadrants 0, 1; cos > 0 in quadrants 0, −1.
    let sin_sign = T::if_gt(q, s(-0.5), T::if_gt(q, s(1.5), minus, one), minus);
    let cos_sign = T::if_gt(q, s(-1.5), T::if_gt(q, s(0.5), minus, one), minus);
    (a * sin_sign, b * cos_sign)
}

/// The state of one vehicle (`T = f64`) or of one block of [`LANES`] vehicles
/// (`T = V`), in the order and units of [`State`], plus the held command of a sampled
/// controller (which the readable model keeps in its [`ClosedLoop`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quad<T> {
    /// r in W, m.
    pub position: [T; 3],
    /// v in W, m/s.
    pub velocity: [T; 3],
    /// (φ, θ, ψ), rad.
    pub euler: [T; 3],
    /// (w, x, y, z).
    pub quaternion: [T; 4],
    /// (p, q, r), rad/s.
    pub body_rates: [T; 3],
    /// Ω_i, rad/s.
    pub rotor_speeds: [T; 4],
    /// E, J.
    pub energy: T,
    /// ∫e dt per axis, rad·s.
    pub integral: [T; 3],
    /// Derivative-filter states, rad.
    pub filter: [T; 3],
    /// Held (u1, u2, u3, u4) of a sampled controller.
    pub held: [T; 4],
}

/// ((a0 b0 + a1 b1) + a2 b2) + a3 b3, the summation order of nalgebra's products,
/// with fused multiply-adds.
#[inline(always)]
fn dot4<T: Lane>(a: &[T; 4], b: &[f64; 4]) -> T {
    a[3].mul_add_f(
        b[3],
        a[2].mul_add_f(b[2], a[1].mul_add_f(b[1], a[0] * b[0])),
    )
}

/// [f(a0), f(a1), f(a2), f(a3)] (written out: `array::map` is not always inlined).
#[inline(always)]
fn map4<A: Copy, T>(a: &[A; 4], f: impl Fn(A) -> T) -> [T; 4] {
    [f(a[0]), f(a[1]), f(a[2]), f(a[3])]
}

#[inline(always)]
fn axpy3<T: Lane>(x: [T; 3], a: f64, d: [T; 3]) -> [T; 3] {
    [
        d[0].mul_add_f(a, x[0]),
        d[1].mul_add_f(a, x[1]),
        d[2].mul_add_f(a, x[2]),
    ]
}

#[inline(always)]
fn axpy4<T: Lane>(x: [T; 4], a: f64, d: [T; 4]) -> [T; 4] {
    [
        d[0].mul_add_f(a, x[0]),
        d[1].mul_add_f(a, x[1]),
        d[2].mul_add_f(a, x[2]),
        d[3].mul_add_f(a, x[3]),
    ]
}

impl<T: Lane> Quad<T> {
    /// self + a · d (the held command is kept), as [`crate::integrate::OdeState::axpy`],
    /// skipping the fields whose derivative is identically zero under the kernel's
    /// options (x + 0 · a = x: the result is the same).
    #[inline(always)]
    fn axpy<S: Shape>(&self, a: f64, d: &Quad<T>, filter: bool) -> Quad<T> {
        let live = Live::of::<S>(filter);
        Quad {
            position: axpy3(self.position, a, d.position),
            velocity: axpy3(self.velocity, a, d.velocity),
            euler: if live.euler {
                axpy3(self.euler, a, d.euler)
            } else {
                self.euler
            },
            quaternion: if live.quaternion {
                axpy4(self.quaternion, a, d.quaternion)
            } else {
                self.quaternion
            },
            body_rates: axpy3(self.body_rates, a, d.body_rates),
            rotor_speeds: if live.rotors {
                axpy4(self.rotor_speeds, a, d.rotor_speeds)
            } else {
                self.rotor_speeds
            },
            energy: d.energy.mul_add_f(a, self.energy),
            integral: if live.integral {
                axpy3(self.integral, a, d.integral)
            } else {
                self.integral
            },
            filter: if live.filter {
                axpy3(self.filter, a, d.filter)
            } else {
                self.filter
            },
            held: self.held,
        }
    }
}

/// The rotor speeds and what they deliver.
#[derive(Debug, Clone, Copy)]
struct Rotors<T> {
    speeds: [T; 4],
    f: [T; 4],
    omega_r: T,
    power: T,
}

/// The options that change which state fields are integrated, as constants (types)
/// so that every variant is compiled without the fields and branches it does not use.
trait Shape {
    /// Reference model (quaternion integrated) rather than the paper model (Euler
    /// angles integrated).
    const REF: bool;
    /// Sampled controller (command held over the step, no controller states in the
    /// ODE) rather than the continuous one.
    const SAMPLED: bool;
    /// τ_m > 0: the rotor speeds are states.
    const LAG: bool;
}

/// The [`Shape`] with the given constants.
struct Sh<const REF: bool, const SAMPLED: bool, const LAG: bool>;

impl<const R: bool, const S: bool, const L: bool> Shape for Sh<R, S, L> {
    const REF: bool = R;
    const SAMPLED: bool = S;
    const LAG: bool = L;
}

/// Runs `$body` with `$S` the [`Shape`] of the kernel `$k` (one branch per call, then
/// straight-line code).
macro_rules! with_shape {
    ($k:expr, $S:ident, $body:expr) => {{
        let k = $k;
        match (k.reference, k.sampled.is_some(), k.tau_m > 0.0) {
            (false, false, false) => {
                type $S = Sh<false, false, false>;
                $body
            }
            (false, false, true) => {
                type $S = Sh<false, false, true>;
                $body
            }
            (false, true, false) => {
                type $S = Sh<false, true, false>;
                $body
            }
            (false, true, true) => {
                type $S = Sh<false, true, true>;
                $body
            }
            (true, false, false) => {
                type $S = Sh<true, false, false>;
                $body
            }
            (true, false, true) => {
                type $S = Sh<true, false, true>;
                $body
            }
            (true, true, false) => {
                type $S = Sh<true, true, false>;
                $body
            }
            (true, true, true) => {
                type $S = Sh<true, true, true>;
                $body
            }
        }
    }};
}

/// Which state fields have a non-zero derivative under the kernel's options.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Live {
    /// Paper model: the Euler angles are integrated.
    euler: bool,
    /// Reference model: the quaternion is integrated.
    quaternion: bool,
    /// τ_m > 0: the rotor speeds are states.
    rotors: bool,
    /// Continuous controller: the integrals are states.
    integral: bool,
    /// Continuous controller with derivative on error: the filter states.
    filter: bool,
}

impl Live {
    /// The live fields of shape `S`; `filter`: the derivative is on the error.
    #[inline(always)]
    fn of<S: Shape>(filter: bool) -> Live {
        Live {
            euler: !S::REF,
            quaternion: S::REF,
            rotors: S::LAG,
            integral: !S::SAMPLED,
            filter: !S::SAMPLED && filter,
        }
    }
}

/// The closed loop of a quadrotor ([`ClosedLoop<4>`]) as constants for the kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct FastQuad {
    reference: bool,
    drag: DragLaw,
    c9: bool,
    gyroscopic: bool,
    reaction: bool,
    limits: bool,
    exact_euler_rates: bool,
    mass: f64,
    /// 1/m and 1/I: a product instead of a division (equal to round-off; a division
    /// costs several times a product).
    inv_mass: f64,
    inv_inertia: [f64; 3],
    gravity: f64,
    jr: f64,
    kh: f64,
    inertia: [f64; 3],
    kd: [f64; 3],
    tau_m: f64,
    /// B by rows.
    b: [[f64; 4]; 4],
    /// B⁺ by rows.
    m: [[f64; 4]; 4],
    spin: [f64; 4],
    w_min: f64,
    w_max: f64,
    /// (K_p, K_i, K_d) of roll, pitch, yaw.
    gains: [[f64; 3]; 3],
    derivative_on_error: bool,
    filter_n: f64,
    altitude: Option<(f64, f64)>,
    trim_u1: f64,
    trim_vertical: f64,
    z_ref: f64,
    /// (T_s, e^{−N T_s}) of a sampled controller.
    sampled: Option<(f64, f64)>,
    setpoint: [f64; 3],
    held: [f64; 4],
    /// The instruction set this CPU has (detected once, in [`FastQuad::new`]).
    level: SimdLevel,
}

impl FastQuad {
    /// The kernel of `sys`, with the command `sys` holds now.
    pub fn new(sys: &ClosedLoop<4>) -> Self {
        let plant = sys.plant();
        let p = plant.params();
        let o = plant.options();
        let c = sys.controller().options();
        let b = plant.effectiveness();
        let m = sys.mixer().matrix();
        let lim = sys.mixer().limits();
        let g = &p.gains;
        let trim = sys.trim();
        let sp = sys.setpoint();
        let held = sys.held();
        FastQuad {
            reference: o.model == Model::Reference,
            drag: o.drag,
            c9: o.c9,
            gyroscopic: o.gyroscopic,
            reaction: o.reaction,
            limits: o.limits,
            exact_euler_rates: o.exact_euler_rates,
            mass: p.mass,
            inv_mass: 1.0 / p.mass,
            inv_inertia: p.inertia.map(|i| 1.0 / i),
            gravity: p.gravity,
            jr: p.jr,
            kh: p.kh,
            inertia: p.inertia,
            kd: p.drag,
            tau_m: p.tau_m,
            b: std::array::from_fn(|i| std::array::from_fn(|j| b[(i, j)])),
            m: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
            spin: std::array::from_fn(|i| plant.spin_signs()[i]),
            w_min: lim.w_min,
            w_max: lim.w_max,
            gains: [g.roll, g.pitch, g.yaw].map(|a| [a.kp, a.ki, a.kd]),
            derivative_on_error: c.derivative == DerivativeMode::Error,
            filter_n: c.filter_n,
            altitude: match c.collective {
                Collective::Constant => None,
                Collective::AltitudeHold { kp, kd } => Some((kp, kd)),
            },
            trim_u1: trim.u1,
            trim_vertical: trim.vertical,
            z_ref: trim.z_ref,
            sampled: match c.timing {
                Timing::Continuous => None,
                Timing::Sampled { rate_hz } => {
                    let ts = 1.0 / rate_hz;
                    Some((ts, (-c.filter_n * ts).exp()))
                }
            },
            setpoint: [sp.x, sp.y, sp.z],
            held: [held.x, held.y, held.z, held.w],
            level: simd_level(),
        }
    }

    /// True when the controller is sampled (then [`FastQuad::sample`] acts).
    pub fn is_sampled(&self) -> bool {
        self.sampled.is_some()
    }

    /// The kernel state of `x`, with the held command of the closed loop this kernel
    /// was made from.
    pub fn load(&self, x: &State<4>) -> Quad<f64> {
        let a3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
        let a4 = |v: &Vector4<f64>| [v.x, v.y, v.z, v.w];
        Quad {
            position: a3(&x.position),
            velocity: a3(&x.velocity),
            euler: a3(&x.euler),
            quaternion: a4(&x.quaternion),
            body_rates: a3(&x.body_rates),
            rotor_speeds: a4(&x.rotor_speeds),
            energy: x.energy,
            integral: a3(&x.integral),
            filter: a3(&x.filter),
            held: self.held,
        }
    }

    /// The readable state of `q` (the held command is dropped).
    pub fn store(&self, q: &Quad<f64>) -> State<4> {
        State {
            position: Vector3::from(q.position),
            velocity: Vector3::from(q.velocity),
            euler: Vector3::from(q.euler),
            quaternion: Vector4::from(q.quaternion),
            body_rates: Vector3::from(q.body_rates),
            rotor_speeds: SVector::<f64, 4>::from(q.rotor_speeds),
            energy: q.energy,
            integral: Vector3::from(q.integral),
            filter: Vector3::from(q.filter),
        }
    }

    /// One RK4 step of `h` seconds and the projection (one [`crate::integrate::Stepper`]
    /// step with RK4).
    pub fn step(&self, q: &mut Quad<f64>, h: f64) {
        self.one(q, h, Op::Step);
    }

    /// [`ClosedLoop::sample`]: with a sampled controller, computes and holds the command
    /// and advances the controller states; nothing when continuous.
    pub fn sample(&self, q: &mut Quad<f64>) {
        self.one(q, 0.0, Op::Sample);
    }

    /// [`FastQuad::step`] then [`FastQuad::sample`].
    pub fn step_and_sample(&self, q: &mut Quad<f64>, h: f64) {
        self.one(q, h, Op::StepAndSample);
    }

    /// `op` on one vehicle of shape `S`.
    #[inline(always)]
    fn one_generic<S: Shape>(&self, q: &mut Quad<f64>, h: f64, op: Op) {
        if op != Op::Sample {
            self.step_lanes::<f64, S>(q, h);
        }
        if op != Op::Step {
            self.sample_lanes::<f64, S>(q, op == Op::StepAndSample);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn one_avx2<S: Shape>(&self, q: &mut Quad<f64>, h: f64, op: Op) {
        self.one_generic::<S>(q, h, op);
    }

    #[inline(never)]
    fn one_baseline<S: Shape>(&self, q: &mut Quad<f64>, h: f64, op: Op) {
        self.one_generic::<S>(q, h, op);
    }

    /// One vehicle, compiled per [`Shape`] and for the widest instruction set the CPU
    /// has (the same operations in every version: the results are identical).
    fn one(&self, q: &mut Quad<f64>, h: f64, op: Op) {
        with_shape!(
            self,
            S,
            match self.level {
                // SAFETY: the CPU supports the features (checked by `simd_level`).
                #[cfg(target_arch = "x86_64")]
                SimdLevel::Avx2 => unsafe { self.one_avx2::<S>(q, h, op) },
                SimdLevel::Baseline => self.one_baseline::<S>(q, h, op),
            }
        )
    }

    #[inline(always)]
    fn euler_of<T: Lane, S: Shape>(&self, x: &Quad<T>) -> [T; 3] {
        if !S::REF {
            return x.euler;
        }
        let [w, a, b, c] = x.quaternion;
        // roll = atan2(.., ..), pitch = asin s = atan2(s, √((1 − s)(1 + s))) ([`asin`]),
        // yaw = atan2(.., ..), the three at once.
        let s = ((w * b - c * a) * 2.0).max(-1.0).min(1.0);
        T::atan2_3(
            [(w * a + b * c) * 2.0, s, (w * c + a * b) * 2.0],
            [
                -((a * a + b * b) * 2.0) + 1.0,
                ((-s + 1.0) * (s + 1.0)).sqrt(),
                -((b * b + c * c) * 2.0) + 1.0,
            ],
        )
    }

    /// The attitude PID: (moments, e, ẋ_f).
    #[inline(always)]
    fn attitude<T: Lane>(&self, x: &Quad<T>, euler: &[T; 3]) -> ([T; 3], [T; 3], [T; 3]) {
        let mut m = [T::splat(0.0); 3];
        let mut e = [T::splat(0.0); 3];
        let mut df = [T::splat(0.0); 3];
        for k in 0..3 {
            let [kp, ki, kd] = self.gains[k];
            e[k] = -euler[k] + self.setpoint[k];
            let d = if self.derivative_on_error {
                df[k] = (e[k] - x.filter[k]) * self.filter_n;
                df[k] * kd
            } else {
                x.body_rates[k] * (-kd)
            };
            m[k] = (e[k] * kp + x.integral[k] * ki) + d;
        }
        (m, e, df)
    }

    #[inline(always)]
    fn collective<T: Lane>(&self, x: &Quad<T>, euler: &[T; 3]) -> T {
        match self.altitude {
            None => T::splat(self.trim_u1),
            Some((kp, kd)) => {
                let tilt = (euler[0].sin_cos().1 * euler[1].sin_cos().1).max(MIN_TILT_COS);
                ((((-x.position[2] + self.z_ref) * kp - x.velocity[2] * kd) * self.mass)
                    + self.trim_vertical)
                    / tilt
            }
        }
    }

    /// The command u and the controller-state derivatives.
    #[inline(always)]
    fn command<T: Lane, S: Shape>(&self, x: &Quad<T>) -> ([T; 4], [T; 3], [T; 3]) {
        if S::SAMPLED {
            let z = T::splat(0.0);
            return (x.held, [z; 3], [z; 3]);
        }
        let euler = self.euler_of::<T, S>(x);
        let (m, e, df) = self.attitude(x, &euler);
        let u1 = self.collective(x, &euler);
        ([u1, m[0], m[1], m[2]], e, df)
    }

    /// Commanded rotor speeds: signed √ of B⁺ u, clipped when the limits are on.
    #[inline(always)]
    fn mix<T: Lane>(&self, u: &[T; 4]) -> [T; 4] {
        T::signed_sqrt4(map4(&self.m, |r| {
            let w = dot4(u, &r);
            if self.limits {
                w.max(self.w_min).min(self.w_max)
            } else {
                w
            }
        }))
    }

    /// Wrench B (Ω|Ω|), Ω_r and power of the actual rotor speeds.
    #[inline(always)]
    fn rotors<T: Lane>(&self, speeds: &[T; 4]) -> Rotors<T> {
        let sq = map4(speeds, |w| w * w.abs());
        let f = [
            dot4(&sq, &self.b[0]),
            dot4(&sq, &self.b[1]),
            dot4(&sq, &self.b[2]),
            dot4(&sq, &self.b[3]),
        ];
        let omega_r = dot4(speeds, &self.spin);
        let c = map4(speeds, |w| w.abs() * w.abs() * w.abs());
        let power = (((c[0] + c[1]) + c[2]) + c[3]) * self.kh;
        Rotors {
            speeds: *speeds,
            f,
            omega_r,
            power,
        }
    }

    /// The drag law's force for velocity `v` ([`DragLaw::force`]).
    #[inline(always)]
    fn drag_force<T: Lane>(&self, v: [T; 3]) -> [T; 3] {
        let kd = self.kd;
        match self.drag {
            DragLaw::None => [T::splat(0.0); 3],
            DragLaw::Linear => [-(v[0] * kd[0]), -(v[1] * kd[1]), -(v[2] * kd[2])],
            DragLaw::Quadratic => {
                let n = ((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2]).sqrt();
                [
                    -(v[0] * kd[0]) * n,
                    -(v[1] * kd[1]) * n,
                    -(v[2] * kd[2]) * n,
                ]
            }
            DragLaw::QuadraticPerAxis => [
                -((v[0] * v[0].abs()) * kd[0]),
                -((v[1] * v[1].abs()) * kd[1]),
                -((v[2] * v[2].abs()) * kd[2]),
            ],
        }
    }

    /// The state derivative, given the commanded speeds when they are known for the
    /// whole step (held command, τ_m = 0).
    #[inline(always)]
    fn derivative<T: Lane, S: Shape>(&self, x: &Quad<T>, known: Option<&Rotors<T>>) -> Quad<T> {
        let zero = T::splat(0.0);
        let (u, d_integral, d_filter) = self.command::<T, S>(x);
        let (accel, computed);
        let rotors = match known {
            Some(k) => {
                accel = [zero; 4];
                k
            }
            None => {
                let cmd = self.mix(&u);
                let speeds = if S::LAG {
                    accel = map4(&[0, 1, 2, 3], |i| (cmd[i] - x.rotor_speeds[i]) / self.tau_m);
                    x.rotor_speeds
                } else {
                    accel = [zero; 4];
                    cmd
                };
                computed = self.rotors(&speeds);
                &computed
            }
        };
        let Rotors {
            f, omega_r, power, ..
        } = *rotors;
        // Rotational dynamics.
        let [ix, iy, iz] = self.inertia;
        let [p, q, r] = x.body_rates;
        let (jx, jy, jz) = (p * ix, q * iy, r * iz);
        let mut mx = f[1] - (q * jz - r * jy);
        let mut my = f[2] - (r * jx - p * jz);
        let mut mz = f[3] - (p * jy - q * jx);
        if self.gyroscopic {
            let g = omega_r * self.jr;
            mx = mx - g * q;
            my = my - g * (-p);
        }
        if self.reaction {
            let da = dot4(&accel, &self.spin);
            mz = mz - da * self.jr;
        }
        if self.c9 {
            mz = mz - omega_r * self.jr;
        }
        let [jix, jiy, jiz] = self.inv_inertia;
        let body_rates = [mx * jix, my * jiy, mz * jiz];
        let v = x.velocity;
        let (euler, quaternion, force) = if S::REF {
            let [qw, qx, qy, qz] = x.quaternion;
            let r00 = -((qy * qy + qz * qz) * 2.0) + 1.0;
            let r01 = (qx * qy - qw * qz) * 2.0;
            let r02 = (qx * qz + qw * qy) * 2.0;
            let r10 = (qx * qy + qw * qz) * 2.0;
            let r11 = -((qx * qx + qz * qz) * 2.0) + 1.0;
            let r12 = (qy * qz - qw * qx) * 2.0;
            let r20 = (qx * qz - qw * qy) * 2.0;
            let r21 = (qy * qz + qw * qx) * 2.0;
            let r22 = -((qx * qx + qy * qy) * 2.0) + 1.0;
            let vb = [
                (r00 * v[0] + r10 * v[1]) + r20 * v[2],
                (r01 * v[0] + r11 * v[1]) + r21 * v[2],
                (r02 * v[0] + r12 * v[1]) + r22 * v[2],
            ];
            let fd = self.drag_force(vb);
            let fb = [fd[0] + 0.0, fd[1] + 0.0, f[0] + fd[2]];
            let force = [
                (r00 * fb[0] + r01 * fb[1]) + r02 * fb[2],
                (r10 * fb[0] + r11 * fb[1]) + r12 * fb[2],
                (r20 * fb[0] + r21 * fb[1]) + r22 * fb[2],
            ];
            let qd = [
                ((-qx * p - qy * q) - qz * r) * 0.5,
                ((qw * p + qy * r) - qz * q) * 0.5,
                ((qw * q - qx * r) + qz * p) * 0.5,
                ((qw * r + qx * q) - qy * p) * 0.5,
            ];
            ([zero; 3], qd, force)
        } else {
            let [(sf, cf), (st, ct), (sp, cp)] = T::sin_cos3(x.euler);
            let rates = if self.exact_euler_rates {
                let tt = st / ct;
                [
                    (p + (sf * tt) * q) + (cf * tt) * r,
                    (p * 0.0 + cf * q) + (-sf) * r,
                    (p * 0.0 + (sf / ct) * q) + (cf / ct) * r,
                ]
            } else {
                [p, q, r]
            };
            let thrust = [
                (cf * st * cp + sf * sp) * f[0],
                (cf * st * sp - sf * cp) * f[0],
                (cf * ct) * f[0],
            ];
            let fd = self.drag_force(v);
            (
                rates,
                [zero; 4],
                [thrust[0] + fd[0], thrust[1] + fd[1], thrust[2] + fd[2]],
            )
        };
        Quad {
            position: v,
            velocity: [
                force[0] * self.inv_mass,
                force[1] * self.inv_mass,
                force[2] * self.inv_mass - self.gravity,
            ],
            euler,
            quaternion,
            body_rates,
            rotor_speeds: accel,
            energy: power,
            integral: d_integral,
            filter: d_filter,
            held: [zero; 4],
        }
    }

    /// RK4 and the projection, for one vehicle or one block.
    #[inline(always)]
    fn step_lanes<T: Lane, S: Shape>(&self, x: &mut Quad<T>, h: f64) {
        // Held command and instantaneous motors: the commanded speeds are the same at
        // every stage.
        let held = (S::SAMPLED && !S::LAG).then(|| self.rotors(&self.mix(&x.held)));
        let known = held.as_ref();
        let f = self.derivative_on_error;
        let k1 = self.derivative::<T, S>(x, known);
        let k2 = self.derivative::<T, S>(&x.axpy::<S>(h / 2.0, &k1, f), known);
        let k3 = self.derivative::<T, S>(&x.axpy::<S>(h / 2.0, &k2, f), known);
        let k4 = self.derivative::<T, S>(&x.axpy::<S>(h, &k3, f), known);
        let mut n = x
            .axpy::<S>(h / 6.0, &k1, f)
            .axpy::<S>(h / 3.0, &k2, f)
            .axpy::<S>(h / 3.0, &k3, f)
            .axpy::<S>(h / 6.0, &k4, f);
        // Projection: sync the attitudes, then the commanded speeds when τ_m = 0.
        if S::REF {
            let qn = n.quaternion;
            let norm = (((qn[0] * qn[0] + qn[1] * qn[1]) + qn[2] * qn[2]) + qn[3] * qn[3])
                .sqrt()
                .norm_guard();
            let inv = T::splat(1.0) / norm;
            n.quaternion = map4(&qn, |c| c * inv);
            n.euler = self.euler_of::<T, S>(&n);
        } else {
            let [(sf, cf), (st, ct), (sp, cp)] = T::sin_cos3(n.euler.map(|a| a / 2.0));
            n.quaternion = [
                cf * ct * cp + sf * st * sp,
                sf * ct * cp - cf * st * sp,
                cf * st * cp + sf * ct * sp,
                cf * ct * sp - sf * st * cp,
            ];
        }
        if !S::LAG {
            n.rotor_speeds = match held {
                Some(c) => c.speeds,
                None => self.mix(&self.command::<T, S>(&n).0),
            };
        }
        *x = n;
    }

    /// `fresh`: `x` comes from [`FastQuad::step_lanes`], whose projection has just set
    /// `x.euler` from the quaternion (bit for bit what `euler_of` computes).
    #[inline(always)]
    fn sample_lanes<T: Lane, S: Shape>(&self, x: &mut Quad<T>, fresh: bool) {
        if !S::SAMPLED {
            return;
        }
        let Some((ts, decay)) = self.sampled else {
            return;
        };
        let euler = if fresh {
            x.euler
        } else {
            self.euler_of::<T, S>(x)
        };
        let (m, e, _) = self.attitude(x, &euler);
        for (k, &ek) in e.iter().enumerate() {
            x.integral[k] = x.integral[k] + ek * ts;
            if self.derivative_on_error {
                x.filter[k] = ek + (x.filter[k] - ek) * decay;
            }
        }
        let u1 = self.collective(x, &euler);
        x.held = [u1, m[0], m[1], m[2]];
    }

    /// `op` on every block, of shape `S`.
    #[inline(always)]
    fn blocks_generic<S: Shape>(&self, blocks: &mut [Quad<V>], h: f64, op: Op) {
        for b in blocks.iter_mut() {
            if op != Op::Sample {
                self.step_lanes::<V, S>(b, h);
            }
            if op != Op::Step {
                self.sample_lanes::<V, S>(b, op == Op::StepAndSample);
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn blocks_avx2<S: Shape>(&self, blocks: &mut [Quad<V>], h: f64, op: Op) {
        self.blocks_generic::<S>(blocks, h, op);
    }

    #[inline(never)]
    fn blocks_baseline<S: Shape>(&self, blocks: &mut [Quad<V>], h: f64, op: Op) {
        self.blocks_generic::<S>(blocks, h, op);
    }

    /// `op` on every block, compiled per [`Shape`] and with the widest SIMD the CPU has.
    fn blocks(&self, blocks: &mut [Quad<V>], h: f64, op: Op) {
        with_shape!(
            self,
            S,
            match self.level {
                // SAFETY: the CPU supports the features (checked by `simd_level`).
                #[cfg(target_arch = "x86_64")]
                SimdLevel::Avx2 => unsafe { self.blocks_avx2::<S>(blocks, h, op) },
                SimdLevel::Baseline => self.blocks_baseline::<S>(blocks, h, op),
            }
        )
    }
}

/// What [`FastQuad::one`] and [`FastQuad::blocks`] do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Op {
    Step,
    Sample,
    StepAndSample,
}

/// The instruction sets the kernel is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SimdLevel {
    /// AVX2 and FMA: 4-wide f64, fused multiply-add.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// x86-64 baseline (SSE2).
    Baseline,
}

/// The widest [`SimdLevel`] of this CPU (the detection is cached by the standard
/// library).
#[inline]
fn simd_level() -> SimdLevel {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            return SimdLevel::Avx2;
        }
    }
    SimdLevel::Baseline
}

/// Blocks per rayon task of [`Batch::step_par`] (about 5 µs of work: small enough for
/// work stealing to even out a core that is held up, large against the cost of a
/// task; measured better than a few large tasks per thread).
const PAR_BLOCKS: usize = 32;

/// Many quadrotors of one closed loop (same parameters, options and set-point),
/// different states; see the module docs for the layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    kernel: FastQuad,
    blocks: Vec<Quad<V>>,
    len: usize,
}

impl Batch {
    /// A batch of `states` (each with the kernel's held command). The last block is
    /// padded with copies of the last vehicle, stepped but never reported.
    pub fn new(kernel: FastQuad, states: &[State<4>]) -> Self {
        let mut blocks = Vec::with_capacity(states.len().div_ceil(LANES));
        for chunk in states.chunks(LANES) {
            let qs: [Quad<f64>; LANES] =
                std::array::from_fn(|l| kernel.load(&chunk[l.min(chunk.len() - 1)]));
            blocks.push(pack(&qs));
        }
        Batch {
            kernel,
            blocks,
            len: states.len(),
        }
    }

    /// Number of vehicles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are no vehicles.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The kernel.
    pub fn kernel(&self) -> &FastQuad {
        &self.kernel
    }

    /// The kernel state of vehicle `i`.
    pub fn quad(&self, i: usize) -> Option<Quad<f64>> {
        if i >= self.len {
            return None;
        }
        Some(unpack(&self.blocks[i / LANES], i % LANES))
    }

    /// The state of vehicle `i`.
    pub fn get(&self, i: usize) -> Option<State<4>> {
        self.quad(i).map(|q| self.kernel.store(&q))
    }

    /// A controller sample for every vehicle ([`FastQuad::sample`]), as a run does at
    /// t = 0.
    pub fn sample(&mut self) {
        self.kernel.blocks(&mut self.blocks, 0.0, Op::Sample);
    }

    /// One step of `h` seconds and a controller sample for every vehicle, on this thread.
    pub fn step(&mut self, h: f64) {
        self.kernel.blocks(&mut self.blocks, h, Op::StepAndSample);
    }

    /// As [`Batch::step`], with the blocks spread over the rayon thread pool; the
    /// result is identical.
    pub fn step_par(&mut self, h: f64) {
        let kernel = &self.kernel;
        self.blocks
            .par_chunks_mut(PAR_BLOCKS)
            .for_each(|c| kernel.blocks(c, h, Op::StepAndSample));
    }
}

fn pack(qs: &[Quad<f64>; LANES]) -> Quad<V> {
    let v = |f: &dyn Fn(&Quad<f64>) -> f64| V(std::array::from_fn(|l| f(&qs[l])));
    Quad {
        position: std::array::from_fn(|k| v(&|q| q.position[k])),
        velocity: std::array::from_fn(|k| v(&|q| q.velocity[k])),
        euler: std::array::from_fn(|k| v(&|q| q.euler[k])),
        quaternion: std::array::from_fn(|k| v(&|q| q.quaternion[k])),
        body_rates: std::array::from_fn(|k| v(&|q| q.body_rates[k])),
        rotor_speeds: std::array::from_fn(|k| v(&|q| q.rotor_speeds[k])),
        energy: v(&|q| q.energy),
        integral: std::array::from_fn(|k| v(&|q| q.integral[k])),
        filter: std::array::from_fn(|k| v(&|q| q.filter[k])),
        held: std::array::from_fn(|k| v(&|q| q.held[k])),
    }
}

fn unpack(b: &Quad<V>, l: usize) -> Quad<f64> {
    Quad {
        position: b.position.map(|v| v.0[l]),
        velocity: b.velocity.map(|v| v.0[l]),
        euler: b.euler.map(|v| v.0[l]),
        quaternion: b.quaternion.map(|v| v.0[l]),
        body_rates: b.body_rates.map(|v| v.0[l]),
        rotor_speeds: b.rotor_speeds.map(|v| v.0[l]),
        energy: b.energy.0[l],
        integral: b.integral.map(|v| v.0[l]),
        filter: b.filter.map(|v| v.0[l]),
        held: b.held.map(|v| v.0[l]),
    }
}

//! The number types of the kernel: one vehicle (`f64`), a pack of four vehicles
//! ([`V`], lane loops the compiler vectorises) and, on x86-64, a pack of eight (`Z`,
//! AVX-512 intrinsics); the branch-free transcendental functions over them.
//!
//! Every operation is the lane-wise IEEE operation (+, −, ×, ÷, √, fused multiply-add,
//! min, max, selections), so every implementation gives the same result per lane, bit
//! for bit: a vehicle's numbers do not depend on how many lanes it shares an
//! instruction with, or with whom.

// The Cephes coefficients are quoted digit for digit as published.
#![allow(clippy::excessive_precision)]

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The number type of the kernel: one vehicle (`f64`) or a pack of them ([`V`], and
/// the AVX-512 pack of eight). Every method is the lane-wise IEEE operation, so all
/// implementations give the same result per lane; the selections are lane-wise too
/// (blends, not branches).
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
    /// Vehicles per value.
    const N: usize;
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// The lanes `v[0..N]`.
    fn from_lanes(v: &[f64]) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> f64;
    /// Writes the lanes to `out[0..N]`.
    fn write(self, out: &mut [f64]);
    /// Bit `i` set where lane `i` is not 0 (NaN included).
    fn mask(self) -> u32;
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
    /// max(x, o): `f64::max` on `f64` and `V` (the other operand where one is NaN).
    /// The x86 packs give what `vmaxpd` gives, `if x > o { x } else { o }`: the same
    /// where `x` is NaN, but NaN where `o` is, and `o` where both are zeros.
    fn max(self, o: Self) -> Self;
    /// min(x, o): `f64::min` on `f64` and `V`; on the x86 packs what `vminpd` gives,
    /// `if x < o { x } else { o }`.
    fn min(self, o: Self) -> Self;
    /// |x| with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// Lane-wise `if a > b { x } else { y }`.
    fn if_gt(a: Self, b: Self, x: Self, y: Self) -> Self;
    /// Lane-wise `if a == b { x } else { y }`.
    fn if_eq(a: Self, b: Self, x: Self, y: Self) -> Self;
    /// True when every lane is below `limit` in magnitude (false for NaN).
    fn all_below(self, limit: f64) -> bool;
    /// True when every lane lies in [lo, hi) (false for NaN).
    fn all_in(self, lo: f64, hi: f64) -> bool;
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
    /// [`crate::controller::wrap_angle`]: unchanged (bit for bit) in [−π, π), the
    /// library's exact remainder beyond.
    #[inline(always)]
    fn wrap_angle(self) -> Self {
        use std::f64::consts::PI;
        if self.all_in(-PI, PI) {
            self
        } else {
            self.each(crate::controller::wrap_angle)
        }
    }

    // (`array::map` is avoided in the kernel's hot code: it is not always inlined, and a
    // closure left out of line loses the target features of its caller.)

    // The three- and four-fold versions below let one vehicle (`f64`) use the SIMD
    // lanes across its angles and rotors: the lanes of a [`V`] compute exactly what
    // `f64` computes, so the results are the same either way.

    /// [`Lane::sin_cos`] of three angles.
    #[inline(always)]
    fn sin_cos3(a: [Self; 3]) -> [(Self, Self); 3] {
        [a[0].sin_cos(), a[1].sin_cos(), a[2].sin_cos()]
    }
    /// [`Lane::atan2`] of three pairs.
    #[inline(always)]
    fn atan2_3(y: [Self; 3], x: [Self; 3]) -> [Self; 3] {
        [y[0].atan2(x[0]), y[1].atan2(x[1]), y[2].atan2(x[2])]
    }
    /// [`Lane::signed_sqrt`] of four values.
    #[inline(always)]
    fn signed_sqrt4(a: [Self; 4]) -> [Self; 4] {
        [
            a[0].signed_sqrt(),
            a[1].signed_sqrt(),
            a[2].signed_sqrt(),
            a[3].signed_sqrt(),
        ]
    }
}

impl Lane for f64 {
    const N: usize = 1;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn from_lanes(v: &[f64]) -> Self {
        v[0]
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        out[0] = self;
    }
    #[inline(always)]
    fn mask(self) -> u32 {
        u32::from(self != 0.0)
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
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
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
    fn all_in(self, lo: f64, hi: f64) -> bool {
        (lo..hi).contains(&self)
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

/// A pack of four `f64`, one per vehicle; the operations are lane loops that the
/// compiler turns into SIMD instructions (4-wide under AVX2, two 2-wide SSE2
/// instructions on the x86-64 baseline).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct V(pub [f64; 4]);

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
    const N: usize = 4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        V([v; 4])
    }
    #[inline(always)]
    fn from_lanes(v: &[f64]) -> Self {
        V([v[0], v[1], v[2], v[3]])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        out[..4].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn mask(self) -> u32 {
        let [a, b, c, d] = self.0.map(|v| u32::from(v != 0.0));
        a | (b << 1) | (c << 2) | (d << 3)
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
    fn max(self, o: Self) -> Self {
        lanes!(|i| self.0[i].max(o.0[i]))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        lanes!(|i| self.0[i].min(o.0[i]))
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
    #[inline(always)]
    fn all_in(self, lo: f64, hi: f64) -> bool {
        let ok = |v: f64| (v >= lo) & (v < hi);
        let [a, b, c, d] = self.0;
        ok(a) & ok(b) & ok(c) & ok(d)
    }
    fn each(self, f: fn(f64) -> f64) -> Self {
        lanes!(|i| f(self.0[i]))
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::Y;
#[cfg(quadspec_avx512)]
pub(crate) use x86::Z;

/// The packs of the x86-64 SIMD builds: four `f64` in one AVX2 register (`Y`) and eight
/// in one AVX-512 register (`Z`), each operation one intrinsic (so that the compiler
/// neither scalarises nor regroups the lanes).
///
/// # Safety invariant
/// The arithmetic of [`Y`] is AVX2 and FMA instructions, that of [`Z`] AVX-512F. A
/// pack may be stored, copied and converted anywhere (that is plain data), but its
/// [`Lane`] operations run only inside the kernel's functions compiled with
/// `#[target_feature(enable = "avx2,fma")]` (for `Y`) or
/// `#[target_feature(enable = "avx512f,avx2,fma")]` (for `Z`), which are called only
/// after the CPU was found to have those features (see `super::Simd`). The types are
/// private to the kernel so that no other code can break this.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Lane;
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// `$body` in an `unsafe` block: the intrinsics need the features of the pack's
    /// build, which the invariant of the module guarantees.
    macro_rules! simd {
        ($body:expr) => {
            // SAFETY: the pack is operated on only in code compiled for its build and
            // run on a CPU that has it (the invariant of the module).
            unsafe { $body }
        };
    }

    /// Implements the arithmetic operators of a pack type from its intrinsics.
    macro_rules! binops {
        ($ty:ident, $set1:ident, $(($tr:ident, $f:ident, $intr:ident)),*) => {
            $(
                impl $tr for $ty {
                    type Output = $ty;
                    #[inline(always)]
                    fn $f(self, o: $ty) -> $ty {
                        simd!($ty($intr(self.0, o.0)))
                    }
                }
                impl $tr<f64> for $ty {
                    type Output = $ty;
                    #[inline(always)]
                    fn $f(self, o: f64) -> $ty {
                        simd!($ty($intr(self.0, $set1(o))))
                    }
                }
            )*
        };
    }

    /// Four lanes in one AVX2 register.
    #[derive(Clone, Copy)]
    #[repr(transparent)]
    pub(crate) struct Y(pub(crate) __m256d);

    impl Y {
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            // SAFETY: `__m256d` and `[f64; 4]` are 32 bytes, every bit pattern valid.
            unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) }
        }
        #[inline(always)]
        fn from_array(a: [f64; 4]) -> Y {
            // SAFETY: as in `to_array`.
            Y(unsafe { std::mem::transmute::<[f64; 4], __m256d>(a) })
        }
        /// The sign bit of every lane.
        #[inline(always)]
        fn sign() -> __m256d {
            simd!(_mm256_set1_pd(-0.0))
        }
        /// Bit i set where lane i of `m` (a comparison) is true.
        #[inline(always)]
        fn bits(m: __m256d) -> u32 {
            simd!(_mm256_movemask_pd(m) as u32)
        }
    }

    impl std::fmt::Debug for Y {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            self.to_array().fmt(f)
        }
    }

    impl PartialEq for Y {
        fn eq(&self, o: &Y) -> bool {
            self.to_array() == o.to_array()
        }
    }

    binops!(
        Y,
        _mm256_set1_pd,
        (Add, add, _mm256_add_pd),
        (Sub, sub, _mm256_sub_pd),
        (Mul, mul, _mm256_mul_pd),
        (Div, div, _mm256_div_pd)
    );

    impl Neg for Y {
        type Output = Y;
        #[inline(always)]
        fn neg(self) -> Y {
            // −x flips the sign bit (as f64's negation, also for 0 and NaN).
            simd!(Y(_mm256_xor_pd(self.0, Y::sign())))
        }
    }

    impl Lane for Y {
        const N: usize = 4;
        #[inline(always)]
        fn splat(v: f64) -> Self {
            simd!(Y(_mm256_set1_pd(v)))
        }
        #[inline(always)]
        fn from_lanes(v: &[f64]) -> Self {
            Y::from_array([v[0], v[1], v[2], v[3]])
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            self.to_array()[i]
        }
        #[inline(always)]
        fn write(self, out: &mut [f64]) {
            out[..4].copy_from_slice(&self.to_array());
        }
        #[inline(always)]
        fn mask(self) -> u32 {
            Y::bits(simd!(_mm256_cmp_pd::<_CMP_NEQ_UQ>(
                self.0,
                _mm256_setzero_pd()
            )))
        }
        #[inline(always)]
        fn mul_add(self, a: Self, b: Self) -> Self {
            simd!(Y(_mm256_fmadd_pd(self.0, a.0, b.0)))
        }
        #[inline(always)]
        fn mul_add_f(self, a: f64, b: Self) -> Self {
            simd!(Y(_mm256_fmadd_pd(self.0, _mm256_set1_pd(a), b.0)))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            simd!(Y(_mm256_sqrt_pd(self.0)))
        }
        #[inline(always)]
        fn abs(self) -> Self {
            simd!(Y(_mm256_andnot_pd(Y::sign(), self.0)))
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // vmaxpd returns its second operand where either is NaN or both are
            // zeros: `o` for a NaN `self`, as f64::max, but NaN for a NaN `o` (the
            // trait's docs).
            simd!(Y(_mm256_max_pd(self.0, o.0)))
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            simd!(Y(_mm256_min_pd(self.0, o.0)))
        }
        #[inline(always)]
        fn copysign(self, sign: Self) -> Self {
            simd!(Y(_mm256_or_pd(
                _mm256_andnot_pd(Y::sign(), self.0),
                _mm256_and_pd(Y::sign(), sign.0)
            )))
        }
        #[inline(always)]
        fn if_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
            simd!(Y(_mm256_blendv_pd(
                y.0,
                x.0,
                _mm256_cmp_pd::<_CMP_GT_OQ>(a.0, b.0)
            )))
        }
        #[inline(always)]
        fn if_eq(a: Self, b: Self, x: Self, y: Self) -> Self {
            simd!(Y(_mm256_blendv_pd(
                y.0,
                x.0,
                _mm256_cmp_pd::<_CMP_EQ_OQ>(a.0, b.0)
            )))
        }
        #[inline(always)]
        fn all_below(self, limit: f64) -> bool {
            let m = simd!(_mm256_cmp_pd::<_CMP_LT_OQ>(
                self.abs().0,
                _mm256_set1_pd(limit)
            ));
            Y::bits(m) == 0xF
        }
        #[inline(always)]
        fn all_in(self, lo: f64, hi: f64) -> bool {
            let m = simd!(_mm256_and_pd(
                _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, _mm256_set1_pd(lo)),
                _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, _mm256_set1_pd(hi))
            ));
            Y::bits(m) == 0xF
        }
        fn each(self, f: fn(f64) -> f64) -> Self {
            Y::from_array(self.to_array().map(f))
        }
    }

    #[cfg(quadspec_avx512)]
    pub(crate) use z::Z;

    /// The AVX-512 pack. Its intrinsics are stable from Rust 1.89: `build.rs` sets
    /// `quadspec_avx512` on x86-64 with such a compiler, and older compilers build
    /// the kernel without it (blocks of 4 at most).
    #[cfg(quadspec_avx512)]
    #[allow(clippy::incompatible_msrv)]
    mod z {
        use super::*;

        /// Eight lanes in one AVX-512 register.
        #[derive(Clone, Copy)]
        #[repr(transparent)]
        pub(crate) struct Z(pub(crate) __m512d);

        impl Z {
            #[inline(always)]
            fn to_array(self) -> [f64; 8] {
                // SAFETY: `__m512d` and `[f64; 8]` are 64 bytes, every bit pattern valid.
                unsafe { std::mem::transmute::<__m512d, [f64; 8]>(self.0) }
            }
            #[inline(always)]
            fn from_array(a: [f64; 8]) -> Z {
                // SAFETY: as in `to_array`.
                Z(unsafe { std::mem::transmute::<[f64; 8], __m512d>(a) })
            }
            /// The sign bit of every lane.
            #[inline(always)]
            fn sign() -> __m512i {
                simd!(_mm512_set1_epi64(i64::MIN))
            }
        }

        impl std::fmt::Debug for Z {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                self.to_array().fmt(f)
            }
        }

        impl PartialEq for Z {
            fn eq(&self, o: &Z) -> bool {
                self.to_array() == o.to_array()
            }
        }

        binops!(
            Z,
            _mm512_set1_pd,
            (Add, add, _mm512_add_pd),
            (Sub, sub, _mm512_sub_pd),
            (Mul, mul, _mm512_mul_pd),
            (Div, div, _mm512_div_pd)
        );

        impl Neg for Z {
            type Output = Z;
            #[inline(always)]
            fn neg(self) -> Z {
                // −x flips the sign bit (as f64's negation, also for 0 and NaN).
                simd!(Z(_mm512_castsi512_pd(_mm512_xor_si512(
                    _mm512_castpd_si512(self.0),
                    Z::sign()
                ))))
            }
        }

        impl Lane for Z {
            const N: usize = 8;
            #[inline(always)]
            fn splat(v: f64) -> Self {
                simd!(Z(_mm512_set1_pd(v)))
            }
            #[inline(always)]
            fn from_lanes(v: &[f64]) -> Self {
                Z::from_array(std::array::from_fn(|i| v[i]))
            }
            #[inline(always)]
            fn lane(self, i: usize) -> f64 {
                self.to_array()[i]
            }
            #[inline(always)]
            fn write(self, out: &mut [f64]) {
                out[..8].copy_from_slice(&self.to_array());
            }
            #[inline(always)]
            fn mask(self) -> u32 {
                u32::from(simd!(_mm512_cmp_pd_mask::<_CMP_NEQ_UQ>(
                    self.0,
                    _mm512_setzero_pd()
                )))
            }
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                simd!(Z(_mm512_fmadd_pd(self.0, a.0, b.0)))
            }
            #[inline(always)]
            fn mul_add_f(self, a: f64, b: Self) -> Self {
                simd!(Z(_mm512_fmadd_pd(self.0, _mm512_set1_pd(a), b.0)))
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                simd!(Z(_mm512_sqrt_pd(self.0)))
            }
            #[inline(always)]
            fn abs(self) -> Self {
                simd!(Z(_mm512_abs_pd(self.0)))
            }
            #[inline(always)]
            fn max(self, o: Self) -> Self {
                // As `Y::max`.
                simd!(Z(_mm512_max_pd(self.0, o.0)))
            }
            #[inline(always)]
            fn min(self, o: Self) -> Self {
                simd!(Z(_mm512_min_pd(self.0, o.0)))
            }
            #[inline(always)]
            fn copysign(self, sign: Self) -> Self {
                // Bitwise select (imm 0xD8: c ? b : a) with c the sign bit: the magnitude
                // of `self`, the sign of `sign`.
                simd!(Z(_mm512_castsi512_pd(_mm512_ternarylogic_epi64::<0xD8>(
                    _mm512_castpd_si512(self.0),
                    _mm512_castpd_si512(sign.0),
                    Z::sign()
                ))))
            }
            #[inline(always)]
            fn if_gt(a: Self, b: Self, x: Self, y: Self) -> Self {
                simd!(Z(_mm512_mask_blend_pd(
                    _mm512_cmp_pd_mask::<_CMP_GT_OQ>(a.0, b.0),
                    y.0,
                    x.0
                )))
            }
            #[inline(always)]
            fn if_eq(a: Self, b: Self, x: Self, y: Self) -> Self {
                simd!(Z(_mm512_mask_blend_pd(
                    _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(a.0, b.0),
                    y.0,
                    x.0
                )))
            }
            #[inline(always)]
            fn all_below(self, limit: f64) -> bool {
                simd!(
                    _mm512_cmp_pd_mask::<_CMP_LT_OQ>(_mm512_abs_pd(self.0), _mm512_set1_pd(limit))
                        == 0xFF
                )
            }
            #[inline(always)]
            fn all_in(self, lo: f64, hi: f64) -> bool {
                simd!(
                    (_mm512_cmp_pd_mask::<_CMP_GE_OQ>(self.0, _mm512_set1_pd(lo))
                        & _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, _mm512_set1_pd(hi)))
                        == 0xFF
                )
            }
            fn each(self, f: fn(f64) -> f64) -> Self {
                Z::from_array(self.to_array().map(f))
            }
        }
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
    let p = z
        .mul_add_f(ATAN_P[0], s(ATAN_P[1]))
        .mul_add(z, s(ATAN_P[2]))
        .mul_add(z, s(ATAN_P[3]))
        .mul_add(z, s(ATAN_P[4]));
    let q = (z + ATAN_Q[0])
        .mul_add(z, s(ATAN_Q[1]))
        .mul_add(z, s(ATAN_Q[2]))
        .mul_add(z, s(ATAN_Q[3]))
        .mul_add(z, s(ATAN_Q[4]));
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

/// c0 z⁵ + c1 z⁴ + … + c5 by Horner's rule with fused multiply-adds.
#[inline(always)]
fn horner6<T: Lane>(z: T, c: &[f64; 6]) -> T {
    let s = T::splat;
    z.mul_add_f(c[0], s(c[1]))
        .mul_add(z, s(c[2]))
        .mul_add(z, s(c[3]))
        .mul_add(z, s(c[4]))
        .mul_add(z, s(c[5]))
}

#[inline(always)]
fn sin_cos_lanes<T: Lane>(x: T) -> (T, T) {
    let s = T::splat;
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = (-k).mul_add_f(PIO2_C, (-k).mul_add_f(PIO2_B, (-k).mul_add_f(PIO2_A, x)));
    let z = r * r;
    let ps = horner6(z, &SIN_C);
    let pc = horner6(z, &COS_C);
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

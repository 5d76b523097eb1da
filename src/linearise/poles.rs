//! Poles: eigenvalues with natural frequency, damping and time constant, and the
//! attitude poles' closed form (the roots of I s³ + K_d s² + K_p s + K_i), an
//! algorithm independent of the eigen-solver.

use super::*;

/// One pole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pole {
    /// Re λ, 1/s.
    pub real: f64,
    /// Im λ, rad/s.
    pub imag: f64,
    /// ω_n = |λ|, rad/s.
    pub natural_frequency: f64,
    /// ζ = −Re λ / |λ| (None for a zero pole).
    pub damping: Option<f64>,
    /// τ = −1/Re λ, s (None when Re λ = 0; negative when unstable).
    pub time_constant: Option<f64>,
    /// ‖A v − λ v‖ / ‖A‖_F of its eigenpair.
    pub residual: f64,
}

impl Pole {
    /// The pole of eigenvalue `z` (snapped to 0 when |z| < [`ZERO_POLE`]).
    pub fn new(z: Complex<f64>, residual: f64) -> Pole {
        let z = if z.norm() < ZERO_POLE {
            Complex::new(0.0, 0.0)
        } else {
            z
        };
        let wn = z.norm();
        Pole {
            real: z.re,
            imag: z.im,
            natural_frequency: wn,
            damping: (wn > 0.0).then(|| -z.re / wn),
            time_constant: (z.re != 0.0).then(|| -1.0 / z.re),
            residual,
        }
    }

    /// λ.
    pub fn value(&self) -> Complex<f64> {
        Complex::new(self.real, self.imag)
    }
}

/// The poles of A, sorted by ω_n, then Im λ.
pub fn poles(a: &DMatrix<f64>) -> Result<Vec<Pole>> {
    let e = eigen::eigen(a)?;
    let mut p: Vec<Pole> = e
        .values
        .iter()
        .zip(&e.residuals)
        .map(|(z, r)| Pole::new(*z, *r))
        .collect();
    p.sort_by(|x, y| {
        x.natural_frequency
            .total_cmp(&y.natural_frequency)
            .then(x.imag.total_cmp(&y.imag))
            .then(x.real.total_cmp(&y.real))
    });
    Ok(p)
}

/// Halvings of the bracket in [`cubic_roots`]: a bracket of width 2 (1 + max |coef|)
/// shrinks to adjacent floats in at most about 64 + log2 of its width halvings (52
/// mantissa bits plus the exponent range it crosses); 200 covers any finite
/// coefficients, and bisection cannot diverge.
pub const CUBIC_BISECTIONS: usize = 200;

/// The roots of s³ + a s² + b s + c by bisection for a real root (Cauchy's bound
/// brackets it), polished by Newton, and the quadratic left after deflation: an
/// algorithm independent of the eigen-solver.
pub fn cubic_roots(a: f64, b: f64, c: f64) -> [Complex<f64>; 3] {
    let f = |s: f64| ((s + a) * s + b) * s + c;
    let bound = 1.0 + a.abs().max(b.abs()).max(c.abs());
    let (mut lo, mut hi) = (-bound, bound);
    for _ in 0..CUBIC_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if (f(mid) < 0.0) == (f(lo) < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // CUBIC_BISECTIONS halvings of [−bound, bound] end on adjacent floats: r is the real
    // root to round-off (a Newton polish after it changed nothing, so there is none).
    let r = 0.5 * (lo + hi);
    // s³ + a s² + b s + c = (s − r)(s² + p s + q)
    let p = a + r;
    let q = b + p * r;
    let disc = p * p - 4.0 * q;
    let quad = if disc >= 0.0 {
        let t = -0.5 * (p + p.signum() * disc.sqrt());
        let r1 = t;
        let r2 = if t != 0.0 { q / t } else { 0.0 };
        [Complex::new(r1, 0.0), Complex::new(r2, 0.0)]
    } else {
        let im = 0.5 * (-disc).sqrt();
        [Complex::new(-0.5 * p, -im), Complex::new(-0.5 * p, im)]
    };
    [Complex::new(r, 0.0), quad[0], quad[1]]
}

/// The roots of I_k s³ + K_d s² + K_p s + K_i per axis k (roll, pitch, yaw): the
/// attitude poles of the closed loop at hover with derivative on measurement.
pub fn attitude_characteristic_roots(params: &Params) -> [[Complex<f64>; 3]; 3] {
    let mut out = [[Complex::new(0.0, 0.0); 3]; 3];
    for (k, roots) in out.iter_mut().enumerate() {
        let g = params.gains.axis(k);
        let i = params.inertia[k];
        *roots = cubic_roots(g.kd / i, g.kp / i, g.ki / i);
    }
    out
}

/// The largest relative distance |λ_root − λ_pole| / |λ_root| from a root of the
/// per-axis characteristic polynomials to the nearest closed-loop pole in `poles`.
pub fn attitude_pole_mismatch(params: &Params, poles: &[Pole]) -> f64 {
    attitude_characteristic_roots(params)
        .iter()
        .flatten()
        .map(|root| {
            poles
                .iter()
                .map(|p| (p.value() - root).norm() / root.norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

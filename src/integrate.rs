//! Integrators, generic over the system they step.
//!
//! A [`System`] gives the derivative ẋ = f(t, x) of a state that implements
//! [`OdeState`], and may project the state after each step (the reference model
//! renormalises its quaternion there, which keeps it unit to round-off).
//!
//! - [`Integrator::Euler`]: x ← x + h f(t, x) (order 1).
//! - [`Integrator::SemiImplicitEuler`]: the dynamic components (velocities, rates,
//!   everything that is not a kinematic coordinate) first, x⁺_d = x_d + h f_d(t, x),
//!   then the kinematic coordinates (position, attitude) from the updated state,
//!   x⁺_k = x_k + h f_k(t, x⁺) (symplectic Euler, order 1).
//! - [`Integrator::Rk4`]: the classic fourth-order Runge–Kutta (order 4).
//! - [`Integrator::Dopri5`]: the embedded Dormand–Prince 5(4) pair with FSAL, local
//!   extrapolation and error control in the max norm
//!   |e_i| / (atol + rtol max(|x_i|, |x⁺_i|)) ≤ 1; used for reference solutions. One
//!   call of [`Stepper::step`] advances over the full interval h with as many adaptive
//!   sub-steps as the tolerance needs. Its step-size control is the standard one of
//!   Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed.,
//!   Section II.4, "Automatic Step Size Control"): h_new = h · min(facmax, max(facmin,
//!   fac · err^(−1/5))) with the constants [`SAFETY`], [`MAX_SHRINK`] and
//!   [`MAX_GROWTH`], no growth right after a rejected step, and the guards
//!   [`MIN_STEP_FRACTION`] and [`MAX_SUBSTEPS`].

use crate::dynamics::State;
use crate::error::{Error, Result};
use nalgebra::SVector;

/// A state the integrators can combine linearly.
pub trait OdeState: Copy {
    /// self + a · d.
    fn axpy(&self, a: f64, d: &Self) -> Self;
    /// The components that are kinematic coordinates (position, attitude) kept, the
    /// others zeroed; used by the semi-implicit Euler method.
    fn kinematic_part(&self) -> Self;
    /// The complement of [`OdeState::kinematic_part`].
    fn dynamic_part(&self) -> Self;
    /// max_i |err_i| / (atol + rtol max(|a_i|, |b_i|)).
    fn error_norm(err: &Self, a: &Self, b: &Self, atol: f64, rtol: f64) -> f64;
}

/// An ODE ẋ = f(t, x).
pub trait System {
    /// The state type.
    type State: OdeState;
    /// f(t, x).
    fn derivative(&self, t: f64, x: &Self::State) -> Self::State;
    /// Applied after every completed step (default: nothing).
    fn project(&self, _t: f64, _x: &mut Self::State) {}
}

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Integrator {
    /// Explicit Euler.
    Euler,
    /// Semi-implicit (symplectic) Euler.
    SemiImplicitEuler,
    /// Classic RK4.
    Rk4,
    /// Adaptive Dormand–Prince 5(4).
    Dopri5,
}

impl Integrator {
    /// Every method.
    pub const ALL: [Integrator; 4] = [
        Integrator::Euler,
        Integrator::SemiImplicitEuler,
        Integrator::Rk4,
        Integrator::Dopri5,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::SemiImplicitEuler => "semi-implicit",
            Integrator::Rk4 => "rk4",
            Integrator::Dopri5 => "dopri5",
        }
    }
}

crate::error::name_enum!(Integrator, "integrator");

/// Tolerances of the adaptive method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Absolute tolerance.
    pub atol: f64,
    /// Relative tolerance.
    pub rtol: f64,
}

/// The adaptive method's default absolute and relative tolerance: its runs serve as
/// reference solutions for the fixed-step methods' convergence tests, so its error
/// must sit well below theirs at the steps tested, while a tolerance near round-off
/// (1e−16 relative) would only multiply the sub-steps (the step scales as tol^(1/5):
/// 1e−9 costs a tenth of the sub-steps of 1e−14).
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

impl Default for Tolerances {
    /// atol = rtol = [`DEFAULT_TOLERANCE`].
    fn default() -> Self {
        Tolerances {
            atol: DEFAULT_TOLERANCE,
            rtol: DEFAULT_TOLERANCE,
        }
    }
}

/// One explicit Euler step.
pub fn euler<S: System>(sys: &S, t: f64, x: &S::State, h: f64) -> S::State {
    x.axpy(h, &sys.derivative(t, x))
}

/// One semi-implicit Euler step (see the module docs).
pub fn semi_implicit_euler<S: System>(sys: &S, t: f64, x: &S::State, h: f64) -> S::State {
    let x1 = x.axpy(h, &sys.derivative(t, x).dynamic_part());
    x1.axpy(h, &sys.derivative(t, &x1).kinematic_part())
}

/// One classic RK4 step.
pub fn rk4<S: System>(sys: &S, t: f64, x: &S::State, h: f64) -> S::State {
    let k1 = sys.derivative(t, x);
    let k2 = sys.derivative(t + h / 2.0, &x.axpy(h / 2.0, &k1));
    let k3 = sys.derivative(t + h / 2.0, &x.axpy(h / 2.0, &k2));
    let k4 = sys.derivative(t + h, &x.axpy(h, &k3));
    x.axpy(h / 6.0, &k1)
        .axpy(h / 3.0, &k2)
        .axpy(h / 3.0, &k3)
        .axpy(h / 6.0, &k4)
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: b − b̂.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// The safety factor `fac` of the step-size controller (Hairer, Nørsett & Wanner I,
/// Section II.4): the next step is aimed at 0.9 of the one the error estimate allows, so that
/// it is accepted with high probability. The book's choice (it lists 0.8, 0.9,
/// 0.25^(1/5) and 0.38^(1/5)); Hairer's `DOPRI5` code uses 0.9.
pub const SAFETY: f64 = 0.9;

/// The smallest factor `facmin` by which one step may shrink the next: a step is cut at
/// most to a fifth, so that one bad error estimate cannot collapse the step size
/// (0.2 is `DOPRI5`'s `fac1`).
pub const MAX_SHRINK: f64 = 0.2;

/// The largest factor `facmax` by which one step may grow the next, also used when the
/// error estimate is exactly zero: the upper end of the range 1.5–5 the book gives,
/// which lets the step recover quickly after a transient without trusting one small
/// estimate too far.
pub const MAX_GROWTH: f64 = 5.0;

/// The exponent of the error in the step-size update, −1/(q + 1) with q = 4, the order
/// of the embedded (error-estimating) solution.
pub const ERROR_EXPONENT: f64 = -0.2;

/// The first sub-step, when none is proposed, is this fraction of the interval: one
/// output interval is already a small step (dt), and a guess that is too large costs
/// one or two rejections of [`MAX_SHRINK`] each (a simpler start than the book's
/// estimate of the derivatives' size, which would cost two derivative evaluations).
pub const FIRST_STEP_FRACTION: f64 = 0.1;

/// A rejected step proposal below this fraction of the interval stops the integration
/// with [`Error::Integration`]: the error estimate does not shrink with h (a
/// discontinuity or a stiff system), and 10¹² more sub-steps per interval would be a
/// hang rather than an answer. (A step that falls below the spacing of floats at t is
/// caught before, as one that does not advance the time.)
pub const MIN_STEP_FRACTION: f64 = 1e-12;

/// Most sub-steps in one interval before the integration stops with
/// [`Error::Integration`]: a guard against a loop that makes no progress (10⁷ sub-steps
/// of a 1 ms interval are 10⁻¹⁰ s each, far below any dynamics of these models).
pub const MAX_SUBSTEPS: u64 = 10_000_000;

/// Counters of the adaptive method.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dopri5Stats {
    /// Accepted sub-steps.
    pub accepted: u64,
    /// Rejected sub-steps.
    pub rejected: u64,
}

/// Integrates from `t0` to `t1` with adaptive Dormand–Prince 5(4), starting with step
/// `h0` (or a guess when `None`). Returns the state at `t1` and the proposed next step
/// size, for the next call.
pub fn dopri5<S: System>(
    sys: &S,
    t0: f64,
    x0: &S::State,
    t1: f64,
    h0: Option<f64>,
    tol: Tolerances,
    stats: &mut Dopri5Stats,
) -> Result<(S::State, f64)> {
    let span = t1 - t0;
    if span == 0.0 {
        return Ok((*x0, h0.unwrap_or(0.0)));
    }
    let min_step = span.abs() * MIN_STEP_FRACTION;
    let mut h = h0.unwrap_or(span * FIRST_STEP_FRACTION).min(span);
    let mut t = t0;
    let mut x = *x0;
    let mut k1 = sys.derivative(t, &x);
    let mut guard = 0u64;
    while t < t1 {
        guard += 1;
        if guard > MAX_SUBSTEPS {
            return Err(Error::Integration {
                integrator: "dopri5",
                time: t,
                reason: format!("more than {MAX_SUBSTEPS} sub-steps in one interval"),
            });
        }
        let last = t + h >= t1;
        let hh = if last { t1 - t } else { h };
        // A step that does not move the time (negative, zero, subnormal, or below the
        // spacing of floats at t) would repeat forever: stop with an error instead. It
        // is never NaN: a NaN proposal `h0` gives way to the span in `f64::min`, and
        // every later step is the last one times a finite factor or what is left of
        // the interval.
        if hh <= 0.0 || t + hh == t {
            return Err(Error::Integration {
                integrator: "dopri5",
                time: t,
                reason: format!("step size {hh:e} s does not advance the time"),
            });
        }
        let k2 = sys.derivative(t + C2 * hh, &x.axpy(hh * A21, &k1));
        let k3 = sys.derivative(t + C3 * hh, &x.axpy(hh * A31, &k1).axpy(hh * A32, &k2));
        let k4 = sys.derivative(
            t + C4 * hh,
            &x.axpy(hh * A41, &k1)
                .axpy(hh * A42, &k2)
                .axpy(hh * A43, &k3),
        );
        let k5 = sys.derivative(
            t + C5 * hh,
            &x.axpy(hh * A51, &k1)
                .axpy(hh * A52, &k2)
                .axpy(hh * A53, &k3)
                .axpy(hh * A54, &k4),
        );
        let k6 = sys.derivative(
            t + hh,
            &x.axpy(hh * A61, &k1)
                .axpy(hh * A62, &k2)
                .axpy(hh * A63, &k3)
                .axpy(hh * A64, &k4)
                .axpy(hh * A65, &k5),
        );
        let xn = x
            .axpy(hh * B1, &k1)
            .axpy(hh * B3, &k3)
            .axpy(hh * B4, &k4)
            .axpy(hh * B5, &k5)
            .axpy(hh * B6, &k6);
        let k7 = sys.derivative(t + hh, &xn);
        let zero = x.axpy(-1.0, &x);
        let err = zero
            .axpy(hh * E1, &k1)
            .axpy(hh * E3, &k3)
            .axpy(hh * E4, &k4)
            .axpy(hh * E5, &k5)
            .axpy(hh * E6, &k6)
            .axpy(hh * E7, &k7);
        let en = S::State::error_norm(&err, &x, &xn, tol.atol, tol.rtol);
        if !en.is_finite() {
            return Err(Error::Integration {
                integrator: "dopri5",
                time: t,
                reason: "non-finite error estimate".into(),
            });
        }
        let factor = if en == 0.0 {
            MAX_GROWTH
        } else {
            (SAFETY * en.powf(ERROR_EXPONENT)).clamp(MAX_SHRINK, MAX_GROWTH)
        };
        if en <= 1.0 {
            t = if last { t1 } else { t + hh };
            x = xn;
            sys.project(t, &mut x);
            k1 = sys.derivative(t, &x);
            stats.accepted += 1;
            // A step cut short to land on t1 does not shrink the proposal.
            h = if last {
                h.max(hh * factor)
            } else {
                hh * factor
            };
        } else {
            stats.rejected += 1;
            h = hh * factor.min(1.0);
            if h < min_step {
                return Err(Error::Integration {
                    integrator: "dopri5",
                    time: t,
                    reason: format!("step size {h:e} s below the floor {min_step:e} s"),
                });
            }
        }
    }
    Ok((x, h))
}

/// A stepping object: fixed-step methods are stateless, the adaptive one remembers its
/// step size between calls.
#[derive(Debug, Clone, Copy)]
pub struct Stepper {
    /// The method.
    pub integrator: Integrator,
    /// Tolerances of the adaptive method.
    pub tolerances: Tolerances,
    h: Option<f64>,
    /// Counters of the adaptive method.
    pub stats: Dopri5Stats,
}

impl Stepper {
    /// A stepper for `integrator` with default tolerances.
    pub fn new(integrator: Integrator) -> Self {
        Stepper {
            integrator,
            tolerances: Tolerances::default(),
            h: None,
            stats: Dopri5Stats::default(),
        }
    }

    /// A stepper with given tolerances.
    pub fn with_tolerances(integrator: Integrator, tolerances: Tolerances) -> Self {
        Stepper {
            tolerances,
            ..Stepper::new(integrator)
        }
    }

    /// Advances `x` from `t` to `t + h` and projects it.
    pub fn step<S: System>(&mut self, sys: &S, t: f64, x: &S::State, h: f64) -> Result<S::State> {
        let mut next = match self.integrator {
            Integrator::Euler => euler(sys, t, x, h),
            Integrator::SemiImplicitEuler => semi_implicit_euler(sys, t, x, h),
            Integrator::Rk4 => rk4(sys, t, x, h),
            Integrator::Dopri5 => {
                let (xn, hn) = dopri5(sys, t, x, t + h, self.h, self.tolerances, &mut self.stats)?;
                self.h = Some(hn);
                xn
            }
        };
        sys.project(t + h, &mut next);
        Ok(next)
    }
}

impl<const N: usize> OdeState for SVector<f64, N> {
    fn axpy(&self, a: f64, d: &Self) -> Self {
        self + d * a
    }
    /// A plain vector has no kinematic coordinates: semi-implicit Euler on it is
    /// explicit Euler.
    fn kinematic_part(&self) -> Self {
        SVector::zeros()
    }
    fn dynamic_part(&self) -> Self {
        *self
    }
    fn error_norm(err: &Self, a: &Self, b: &Self, atol: f64, rtol: f64) -> f64 {
        let mut m: f64 = 0.0;
        for i in 0..N {
            m = m.max(err[i].abs() / (atol + rtol * a[i].abs().max(b[i].abs())));
        }
        m
    }
}

impl<const R: usize> OdeState for State<R> {
    fn axpy(&self, a: f64, d: &Self) -> Self {
        State {
            position: self.position + d.position * a,
            velocity: self.velocity + d.velocity * a,
            euler: self.euler + d.euler * a,
            quaternion: self.quaternion + d.quaternion * a,
            body_rates: self.body_rates + d.body_rates * a,
            rotor_speeds: self.rotor_speeds + d.rotor_speeds * a,
            energy: self.energy + d.energy * a,
            integral: self.integral + d.integral * a,
            filter: self.filter + d.filter * a,
        }
    }
    fn kinematic_part(&self) -> Self {
        State {
            position: self.position,
            euler: self.euler,
            quaternion: self.quaternion,
            ..State::zeros()
        }
    }
    fn dynamic_part(&self) -> Self {
        State {
            position: nalgebra::Vector3::zeros(),
            euler: nalgebra::Vector3::zeros(),
            quaternion: nalgebra::Vector4::zeros(),
            ..*self
        }
    }
    fn error_norm(err: &Self, a: &Self, b: &Self, atol: f64, rtol: f64) -> f64 {
        let mut m: f64 = 0.0;
        for ((e, a), b) in err.fields().iter().zip(a.fields()).zip(b.fields()) {
            for ((e, a), b) in e.iter().zip(a).zip(b) {
                m = m.max(e.abs() / (atol + rtol * a.abs().max(b.abs())));
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    /// ẍ = −x: a harmonic oscillator.
    struct Oscillator;
    impl System for Oscillator {
        type State = Vector2<f64>;
        fn derivative(&self, _t: f64, x: &Vector2<f64>) -> Vector2<f64> {
            Vector2::new(x.y, -x.x)
        }
    }

    /// ẋ = t³: a non-autonomous ODE, so that the stage times matter (every closed-loop
    /// test system is autonomous and cannot see them).
    struct Cubic;
    impl System for Cubic {
        type State = nalgebra::Vector1<f64>;
        fn derivative(&self, t: f64, _x: &Self::State) -> Self::State {
            nalgebra::Vector1::new(t * t * t)
        }
    }

    #[test]
    fn stage_times_are_right_on_a_quadrature() {
        let h = 0.1;
        let n = 10;
        let run = |integrator: Integrator| {
            let mut stepper = Stepper::new(integrator);
            let mut x = nalgebra::Vector1::new(0.0);
            for i in 0..n {
                x = stepper.step(&Cubic, i as f64 * h, &x, h).unwrap();
            }
            x[0]
        };
        // RK4 on a pure quadrature is Simpson's rule: exact for cubics (round-off only).
        assert!((run(Integrator::Rk4) - 0.25).abs() < 1e-15);
        // dopri5 is exact for polynomials of degree ≤ 4 as well.
        assert!((run(Integrator::Dopri5) - 0.25).abs() < 1e-14);
        // Euler is the left Riemann sum h Σ (i h)³ = h⁴ (n(n−1)/2)².
        let left = h.powi(4) * ((n * (n - 1) / 2) as f64).powi(2);
        assert!((run(Integrator::Euler) - left).abs() < 1e-15);
        // No kinematic part in a plain vector: semi-implicit Euler is Euler here.
        assert!((run(Integrator::SemiImplicitEuler) - left).abs() < 1e-15);
    }

    /// ẋ = t x: non-autonomous and state-dependent, x(t) = x(t0) e^{(t² − t0²)/2}.
    struct Growth;
    impl System for Growth {
        type State = nalgebra::Vector1<f64>;
        fn derivative(&self, t: f64, x: &Self::State) -> Self::State {
            x * t
        }
    }

    #[test]
    fn dopri5_fixed_steps_are_accurate_on_a_non_autonomous_ode() {
        // Eight accepted steps of h = 1/8 over [0, 1] (tolerances so loose that nothing
        // is rejected). On a pure quadrature (ẋ = t³) the stage k2 has weight b2 = 0 and
        // cannot be seen; here it feeds k3..k6 through x. The fifth-order global error
        // is 4.5e-10 (the same to the digit from a separate evaluation of the
        // Dormand–Prince tableau); 1e-8 leaves a factor 20, and a wrong stage time or
        // coefficient (order ≤ 3: e.g. t + C2 + h for t + C2 h gives 4e-6) misses it by
        // orders of magnitude.
        let loose = Tolerances {
            atol: 1.0,
            rtol: 1.0,
        };
        let n = 8;
        let h = 1.0 / n as f64;
        let mut x = nalgebra::Vector1::new(1.0);
        let mut stats = Dopri5Stats::default();
        for i in 0..n {
            let t = i as f64 * h;
            x = dopri5(&Growth, t, &x, t + h, Some(h), loose, &mut stats)
                .unwrap()
                .0;
        }
        assert_eq!((stats.accepted, stats.rejected), (n, 0));
        let err = (x[0] - 0.5f64.exp()).abs();
        assert!(err < 1e-8, "global error {err:e}");
    }

    /// ẋ = 0: every error estimate is 0, so dopri5's step sequence is its step-size
    /// logic alone.
    struct Still;
    impl System for Still {
        type State = nalgebra::Vector1<f64>;
        fn derivative(&self, _t: f64, _x: &Self::State) -> Self::State {
            nalgebra::Vector1::zeros()
        }
    }

    #[test]
    fn dopri5_step_size_logic() {
        let tol = Tolerances::default();
        let x0 = nalgebra::Vector1::new(1.0);
        // An empty interval: the state back, and the proposal (none given: 0).
        let mut stats = Dopri5Stats::default();
        let (x, h) = dopri5(&Still, 5.0, &x0, 5.0, None, tol, &mut stats).unwrap();
        assert_eq!((x, h, stats.accepted), (x0, 0.0, 0));
        // No proposal: the first step is a tenth of the interval, then ×5 per error-free
        // step (0.1, 0.5), and the last is cut to land on t1 (0.4): three steps.
        let mut stats = Dopri5Stats::default();
        let (_, h) = dopri5(&Still, 0.0, &x0, 1.0, None, tol, &mut stats).unwrap();
        assert_eq!((stats.accepted, stats.rejected), (3, 0));
        // The step cut short to land on t1 does not shrink the proposal: it stays 2.5
        // (the 0.5 step's ×5), not 0.4 × 5; and it grows from a last step that was
        // the whole (shortened) proposal: 0.9 × 5.
        assert_eq!(h, 2.5);
        let (_, h) = dopri5(&Still, 0.0, &x0, 0.9, Some(1.0), tol, &mut stats).unwrap();
        assert_eq!(h, 4.5);
        // A step below half the float spacing at t (0.75 · 2⁻⁵³ at t = 1) does not move
        // the time: a typed error, not a step that silently goes nowhere.
        let tiny = 0.75 * f64::EPSILON / 2.0;
        let mut stats = Dopri5Stats::default();
        let err = dopri5(&Still, 1.0, &x0, 2.0, Some(tiny), tol, &mut stats)
            .expect_err("a step that does not advance");
        assert!(err.to_string().contains("does not advance"), "{err}");
    }

    #[test]
    fn dopri5_rejects_and_its_steps_scale_as_the_fifth_root_of_the_tolerance() {
        let run = |tol: f64, h0: Option<f64>| {
            let mut stats = Dopri5Stats::default();
            let t = Tolerances {
                atol: tol,
                rtol: tol,
            };
            let x0 = nalgebra::Vector1::new(1.0);
            let (x, _) = dopri5(&Growth, 0.0, &x0, 1.0, h0, t, &mut stats).unwrap();
            assert!(
                (x[0] - 0.5f64.exp()).abs() < 1e3 * tol,
                "{x} at tol {tol:e}"
            );
            stats
        };
        // A first step of the whole interval is too long at 1e-10: rejected, counted.
        assert!(run(1e-10, Some(1.0)).rejected >= 1);
        // An error estimate of order 5 (local error ∝ h⁵ against the tolerance) makes
        // the step count grow as tol^(−1/5): ×10 for five decades. A wrong stage in the
        // estimate (order 2: ∝ tol^(−1/2), ×316) or no control at all falls outside
        // [5, 20], which leaves room for the integer step counts at the coarse end.
        let coarse = run(1e-5, None).accepted as f64;
        let fine = run(1e-10, None).accepted as f64;
        let ratio = fine / coarse;
        assert!((5.0..=20.0).contains(&ratio), "{fine} / {coarse} steps");
    }

    /// ẋ = 1e10 past t = 0.5, 0 before: no step across the jump meets a tolerance.
    struct Jump;
    impl System for Jump {
        type State = nalgebra::Vector1<f64>;
        fn derivative(&self, t: f64, _x: &Self::State) -> Self::State {
            nalgebra::Vector1::new(if t < 0.5 { 0.0 } else { 1e10 })
        }
    }

    #[test]
    fn dopri5_stops_at_the_step_floor() {
        let mut stats = Dopri5Stats::default();
        let x0 = nalgebra::Vector1::new(0.0);
        let err = dopri5(
            &Jump,
            0.0,
            &x0,
            1.0,
            None,
            Tolerances::default(),
            &mut stats,
        )
        .expect_err("the jump cannot be stepped over");
        assert!(err.to_string().contains("below the floor"), "{err}");
    }

    #[test]
    fn a_proposal_exactly_at_the_step_floor_is_still_tried() {
        // The floor is exclusive: a proposal cut to exactly span · MIN_STEP_FRACTION is
        // tried once more, and only the next cut, below it, stops the run. The first
        // proposal is chosen so that one cut lands on the floor to the bit.
        let floor = MIN_STEP_FRACTION;
        let mut h0 = floor / MAX_SHRINK;
        for _ in 0..64 {
            let landed = h0 * MAX_SHRINK;
            if landed == floor {
                break;
            }
            let bits = h0.to_bits();
            h0 = f64::from_bits(if landed < floor { bits + 1 } else { bits - 1 });
        }
        assert_eq!(h0 * MAX_SHRINK, floor, "no proposal lands on the floor");
        let mut stats = Dopri5Stats::default();
        let out = dopri5(
            &Drift::<true>,
            0.0,
            &Pinned(0.0),
            1.0,
            Some(h0),
            Tolerances::default(),
            &mut stats,
        );
        assert!(matches!(out, Err(Error::Integration { time: 0.0, .. })));
        assert_eq!((stats.accepted, stats.rejected), (0, 2));
    }

    #[test]
    fn a_stepper_keeps_the_tolerances_it_is_given() {
        let tight = Tolerances {
            atol: 1e-12,
            rtol: 1e-11,
        };
        assert_ne!(tight, Tolerances::default());
        let stepper = Stepper::with_tolerances(Integrator::Dopri5, tight);
        assert_eq!(stepper.tolerances, tight);
        assert_eq!(stepper.integrator, Integrator::Dopri5);
        // And it steps with them: more sub-steps than the defaults over the same span.
        let count = |mut stepper: Stepper| {
            stepper
                .step(&Oscillator, 0.0, &Vector2::new(1.0, 0.0), 1.0)
                .unwrap();
            stepper.stats.accepted
        };
        assert!(count(stepper) > count(Stepper::new(Integrator::Dopri5)));
    }

    /// Records the time of the last projection.
    struct Recorder(std::cell::Cell<f64>);
    impl System for Recorder {
        type State = nalgebra::Vector1<f64>;
        fn derivative(&self, _t: f64, _x: &Self::State) -> Self::State {
            nalgebra::Vector1::zeros()
        }
        fn project(&self, t: f64, _x: &mut Self::State) {
            self.0.set(t);
        }
    }

    #[test]
    fn every_integrator_projects_at_the_end_of_the_step() {
        for integrator in Integrator::ALL {
            let sys = Recorder(std::cell::Cell::new(f64::NAN));
            let mut stepper = Stepper::new(integrator);
            stepper
                .step(&sys, 2.0, &nalgebra::Vector1::new(1.0), 0.25)
                .unwrap();
            assert_eq!(sys.0.get(), 2.25, "{integrator}");
        }
    }

    #[test]
    fn kinematic_and_dynamic_parts_split_the_state() {
        let mut x = State::<4>::zeros();
        x.position = Vector3::new(1.0, 2.0, 3.0);
        x.velocity = Vector3::new(4.0, 5.0, 6.0);
        x.euler = Vector3::new(0.1, 0.2, 0.3);
        x.quaternion = nalgebra::Vector4::new(0.9, 0.1, 0.2, 0.3);
        x.body_rates = Vector3::new(7.0, 8.0, 9.0);
        x.rotor_speeds = SVector::from([10.0, 11.0, 12.0, 13.0]);
        x.energy = 14.0;
        x.integral = Vector3::new(15.0, 16.0, 17.0);
        x.filter = Vector3::new(18.0, 19.0, 20.0);
        let k = x.kinematic_part();
        let d = x.dynamic_part();
        // Kinematic: the coordinates (position and both attitudes); dynamic: the rest.
        assert_eq!(
            (k.position, k.euler, k.quaternion),
            (x.position, x.euler, x.quaternion)
        );
        assert_eq!(k.axpy(1.0, &d), x);
        assert_eq!(d.position, Vector3::zeros());
        assert_eq!(d.euler, Vector3::zeros());
        assert_eq!(d.quaternion, nalgebra::Vector4::zeros());
        assert_eq!(
            (d.velocity, d.body_rates, d.energy),
            (x.velocity, x.body_rates, x.energy)
        );
    }

    #[test]
    fn error_norm_is_the_worst_scaled_component() {
        // |e| / (atol + rtol max(|a|, |b|)) with the scale from the larger of a, b:
        // 2.2e-3 / (1e-4 + 1e-5 · 100) = 2 for the first component, 0.5 for the second.
        let (atol, rtol) = (1e-4, 1e-5);
        let e = Vector2::new(2.2e-3, -1e-4);
        let a = Vector2::new(-100.0, 0.0);
        let b = Vector2::new(50.0, 10.0);
        let n = Vector2::error_norm(&e, &a, &b, atol, rtol);
        assert!((n - 2.0).abs() < 1e-12, "{n}");
        // The same in a full state, the worst component anywhere.
        let mut es = State::<4>::zeros();
        let mut xs = State::<4>::zeros();
        let mut ys = State::<4>::zeros();
        es.rotor_speeds[2] = 2.2e-3;
        xs.rotor_speeds[2] = 100.0;
        ys.rotor_speeds[2] = -50.0;
        es.energy = 1e-4;
        let n = State::error_norm(&es, &xs, &ys, atol, rtol);
        assert!((n - 2.0).abs() < 1e-12, "{n}");
    }

    #[test]
    fn integrator_names_round_trip() {
        let names: Vec<&str> = Integrator::ALL.iter().map(|i| i.name()).collect();
        assert_eq!(names, ["euler", "semi-implicit", "rk4", "dopri5"]);
        for i in Integrator::ALL {
            assert_eq!(i.name().parse::<Integrator>().unwrap(), i);
            assert_eq!(i.to_string(), i.name());
        }
    }

    #[test]
    fn rk4_is_fourth_order_on_the_oscillator() {
        let err = |h: f64| {
            let n = (1.0 / h).round() as usize;
            let mut x = Vector2::new(1.0, 0.0);
            for i in 0..n {
                x = rk4(&Oscillator, i as f64 * h, &x, h);
            }
            (x.x - 1f64.cos()).abs()
        };
        let ratio = err(0.02) / err(0.01);
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }

    #[test]
    fn dopri5_meets_its_tolerance() {
        let mut stats = Dopri5Stats::default();
        let tol = Tolerances {
            atol: 1e-11,
            rtol: 1e-11,
        };
        let (x, _) = dopri5(
            &Oscillator,
            0.0,
            &Vector2::new(1.0, 0.0),
            3.0,
            None,
            tol,
            &mut stats,
        )
        .unwrap();
        assert!((x.x - 3f64.cos()).abs() < 1e-9, "{}", x.x - 3f64.cos());
        assert!(stats.accepted > 5);
    }

    /// A scalar whose error estimate is pinned: at 10¹⁰ when `REJECT` (every sub-step
    /// is rejected, and the next proposal cut by [`MAX_SHRINK`], since 0.9 · 10⁻² is
    /// below it), else at SAFETY⁵, where the step-size factor SAFETY · err^(−1/5) is 1:
    /// every sub-step is accepted and the step never changes (up to the rounding of the
    /// factor, 1 ± 2⁻⁵², which over 10⁷ steps moves it by about 10⁻⁹ of itself).
    #[derive(Clone, Copy)]
    struct Pinned<const REJECT: bool>(f64);
    impl<const REJECT: bool> OdeState for Pinned<REJECT> {
        fn axpy(&self, a: f64, d: &Self) -> Self {
            Pinned(self.0 + a * d.0)
        }
        fn kinematic_part(&self) -> Self {
            *self
        }
        fn dynamic_part(&self) -> Self {
            Pinned(0.0)
        }
        fn error_norm(_: &Self, _: &Self, _: &Self, _: f64, _: f64) -> f64 {
            if REJECT { 1e10 } else { SAFETY.powi(5) }
        }
    }

    /// ẋ = 1 on a [`Pinned`] state.
    struct Drift<const REJECT: bool>;
    impl<const REJECT: bool> System for Drift<REJECT> {
        type State = Pinned<REJECT>;
        fn derivative(&self, _t: f64, _x: &Self::State) -> Self::State {
            Pinned(1.0)
        }
    }

    #[test]
    fn dopri5_stops_after_its_sub_step_cap() {
        // Steps of a 2·10⁷th of the interval, never changed: the interval would take
        // twice the cap. The run stops with an error once the cap is reached, after
        // exactly MAX_SUBSTEPS accepted steps, half way along.
        let h = 1.0 / (2 * MAX_SUBSTEPS) as f64;
        let mut stats = Dopri5Stats::default();
        let tol = Tolerances::default();
        let out = dopri5(
            &Drift::<false>,
            0.0,
            &Pinned(0.0),
            1.0,
            Some(h),
            tol,
            &mut stats,
        );
        match out {
            Err(Error::Integration {
                integrator: "dopri5",
                time,
                ..
            }) => assert!((time - 0.5).abs() < 1e-6, "stopped at t = {time}"),
            Err(e) => panic!("another error: {e}"),
            Ok((x, _)) => panic!("ran to the end past the cap, x = {}", x.0),
        }
        assert_eq!((stats.accepted, stats.rejected), (MAX_SUBSTEPS, 0));
    }
}

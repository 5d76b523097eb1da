//! Small systems and helpers the suites share: the plant with held rotor speeds, the
//! plant driven open-loop by a wrench command through the mixer, fixed-step runs, and
//! the least-squares slope of a convergence ladder.

#![allow(dead_code)]

use nalgebra::{SVector, Vector4};
use quadspec::dynamics::{Plant, State};
use quadspec::integrate::System;
use quadspec::mixer::Mixer;

/// The plant with rotor speeds held at `speeds` (no controller, no mixer).
pub struct Hold<'a, const R: usize> {
    /// The plant.
    pub plant: &'a Plant<R>,
    /// Ω_i, rad/s.
    pub speeds: SVector<f64, R>,
}

impl<const R: usize> System for Hold<'_, R> {
    type State = State<R>;
    fn derivative(&self, _t: f64, x: &State<R>) -> State<R> {
        self.plant.rigid_body(x, &self.speeds, &SVector::zeros())
    }
    fn project(&self, _t: f64, x: &mut State<R>) {
        self.plant.sync_attitude(x);
    }
}

/// The plant driven by a wrench command u(t, x) through the mixer (limits as in the
/// plant's options), instantaneous motors.
pub struct OpenLoop<'a, const R: usize, F: Fn(f64, &State<R>) -> Vector4<f64>> {
    /// The plant.
    pub plant: &'a Plant<R>,
    /// The mixer.
    pub mixer: &'a Mixer<R>,
    /// The command law.
    pub command: F,
}

impl<const R: usize, F: Fn(f64, &State<R>) -> Vector4<f64>> OpenLoop<'_, R, F> {
    /// The rotor speeds at (t, x).
    pub fn speeds(&self, t: f64, x: &State<R>) -> SVector<f64, R> {
        let u = (self.command)(t, x);
        self.mixer.mix(&u, self.plant.options().limits).speeds()
    }
}

impl<const R: usize, F: Fn(f64, &State<R>) -> Vector4<f64>> System for OpenLoop<'_, R, F> {
    type State = State<R>;
    fn derivative(&self, t: f64, x: &State<R>) -> State<R> {
        let speeds = self.speeds(t, x);
        self.plant.rigid_body(x, &speeds, &SVector::zeros())
    }
    fn project(&self, t: f64, x: &mut State<R>) {
        self.plant.sync_attitude(x);
        x.rotor_speeds = self.speeds(t, x);
    }
}

/// Runs `n` fixed steps of `h` with `step`, projecting after each, and returns the
/// states at every step (first = x0).
pub fn run<S: System>(
    sys: &S,
    x0: S::State,
    h: f64,
    n: usize,
    step: impl Fn(&S, f64, &S::State, f64) -> S::State,
) -> Vec<S::State> {
    let mut out = Vec::with_capacity(n + 1);
    let mut x = x0;
    out.push(x);
    for i in 0..n {
        let t = i as f64 * h;
        x = step(sys, t, &x, h);
        sys.project(t + h, &mut x);
        out.push(x);
    }
    out
}

/// Least-squares slope of log(err) against log(h).
pub fn log_slope(h: &[f64], err: &[f64]) -> f64 {
    let xs: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let ys: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = xs.len() as f64;
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// Max-norm distance of the mechanical parts of two states (position, velocity,
/// Euler angles, quaternion, body rates).
pub fn mechanical_distance<const R: usize>(a: &State<R>, b: &State<R>) -> f64 {
    [
        (a.position - b.position).amax(),
        (a.velocity - b.velocity).amax(),
        (a.euler - b.euler).amax(),
        (a.quaternion - b.quaternion).amax(),
        (a.body_rates - b.body_rates).amax(),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

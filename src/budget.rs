//! The moment budget: the moment about each body axis split into its causes, and each
//! cause integrated twice into the angle it contributes.
//!
//! # The split
//! The rotational equation of [`crate::dynamics`], J ω̇ = M − ω × (J ω) − g_G ω × (J_r
//! Ω_r e_z) − g_R J_r Ω̇_r e_z − c9 J_r Ω_r e_z, with the rotor moment M itself split
//! along the signal path of [`crate::closed_loop`] (controller → mixer → limits →
//! motors), gives seven parts ([`Part`]), each a body-frame moment in N·m:
//!
//! | part | moment |
//! |---|---|
//! | command | (u2, u3, u4) as the mixer received it |
//! | clip | B w_applied − (u2, u3, u4): what the motor limits changed of it (B the effectiveness, w_applied the clipped Ω²) |
//! | lag | M(Ω_actual) − B w_applied: what the motor lag changed of what the rotors deliver |
//! | reaction | −g_R J_r Ω̇_r e_z |
//! | gyroscopic | −g_G J_r Ω_r (q, −p, 0) |
//! | inertial | −ω × (J ω) = ((I_y − I_z) q r, (I_z − I_x) r p, (I_x − I_y) p q) |
//! | c9 | −c9 J_r Ω_r e_z (Eq 9's yaw row as printed) |
//!
//! The first three add up to M exactly in exact arithmetic, so the parts add up to J ω̇
//! at every sample, to round-off.
//!
//! # From moments to angles
//! A net moment or impulse says little about an excursion: at its peak the rate, and
//! with it the net impulse, is near zero. Each part is therefore integrated twice,
//! a_k(T) = ∫₀ᵀ ∫₀ᵗ m_k(s)/I_k ds dt = ∫₀ᵀ (T − s) m_k(s)/I_k ds (Cauchy's formula for a
//! repeated integral), so that the parts add up to ∫₀ᵀ ω_k dt − ω_k(0) T, the angle the
//! body turned about axis k. The quadrature is the trapezoid rule over the run's
//! samples; its error is estimated per part by Richardson's comparison with every
//! second sample, |Q_h − Q_2h|/3, and the closure (the parts' sum against the trapezoid
//! rule on the recorded ω) is reported as its own number.
//!
//! How the Euler angle the paper plots differs from ∫ω dt about the same body axis
//! (ψ̇ ≠ r at a tilt: η̇ = T(φ, θ) ω) is the kinematic difference, also its own number.

use nalgebra::{SVector, Vector3};

use crate::closed_loop::{Outputs, motors};
use crate::dynamics::{Plant, State};
use crate::error::Result;
use crate::mixer::Mixer;
use crate::run::Observer;

/// A part of the moment about a body axis (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// The controller's command as the mixer received it.
    Command,
    /// What the motor limits changed of it.
    Clip,
    /// What the motor lag changed of what the rotors deliver.
    Lag,
    /// The rotor reaction −J_r Ω̇_r e_z.
    Reaction,
    /// The gyroscopic moment −J_r Ω_r (q, −p, 0).
    Gyroscopic,
    /// The inertial coupling −ω × (J ω).
    Inertial,
    /// Eq 9's yaw row as printed, −J_r Ω_r e_z.
    C9,
}

impl Part {
    /// Every part, in the order of [`MomentBudget::parts`].
    pub const ALL: [Part; 7] = [
        Part::Command,
        Part::Clip,
        Part::Lag,
        Part::Reaction,
        Part::Gyroscopic,
        Part::Inertial,
        Part::C9,
    ];

    /// A short label for tables and charts.
    pub fn label(self) -> &'static str {
        match self {
            Part::Command => "command",
            Part::Clip => "clip",
            Part::Lag => "motor lag",
            Part::Reaction => "rotor reaction J_r Ω̇_r",
            Part::Gyroscopic => "gyroscopic J_r Ω_r ω",
            Part::Inertial => "inertial coupling",
            Part::C9 => "c9 J_r Ω_r",
        }
    }
}

/// The moment about each body axis split into [`Part::ALL`], N·m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentBudget {
    /// One body-frame moment per part, in [`Part::ALL`] order.
    pub parts: [Vector3<f64>; 7],
}

impl MomentBudget {
    /// The budget in state `x` whose signals (command, mixer result, actual speeds) are
    /// `out`, on `plant` flown through `mixer`.
    pub fn of<const R: usize>(
        plant: &Plant<R>,
        mixer: &Mixer<R>,
        x: &State<R>,
        out: &Outputs<R>,
    ) -> Self {
        let command = out.command.fixed_rows::<3>(1).into_owned();
        let clipped = mixer
            .wrench(&out.mix.applied)
            .fixed_rows::<3>(1)
            .into_owned();
        let (speeds, accel): (SVector<f64, R>, SVector<f64, R>) =
            motors(plant.params().tau_m, x, &out.mix);
        let m = plant.moments(&x.body_rates, &speeds, &accel);
        MomentBudget {
            parts: [
                command,
                clipped - command,
                m.rotors - clipped,
                m.reaction,
                m.gyroscopic,
                m.inertial,
                m.c9,
            ],
        }
    }

    /// The moment of part `p`.
    pub fn part(&self, p: Part) -> Vector3<f64> {
        self.parts[Part::ALL.iter().position(|q| *q == p).unwrap_or(0)]
    }

    /// The sum of the parts: J ω̇.
    pub fn total(&self) -> Vector3<f64> {
        self.parts.iter().fold(Vector3::zeros(), |a, b| a + b)
    }
}

/// One sample of a budgeted run: each part's angular acceleration m/I about each body
/// axis, the body rates and the Euler angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BudgetSample {
    /// Time, s.
    pub t: f64,
    /// m_k / I_k per part (rows in [`Part::ALL`] order) and axis, rad/s².
    pub accel: [[f64; 3]; 7],
    /// (p, q, r), rad/s.
    pub rates: [f64; 3],
    /// (φ, θ, ψ), rad.
    pub euler: [f64; 3],
}

/// Records the budget of every sample of a run.
#[derive(Debug, Clone)]
pub struct BudgetRecorder<'a, const R: usize> {
    plant: &'a Plant<R>,
    mixer: &'a Mixer<R>,
    /// The samples, in time order.
    pub samples: Vec<BudgetSample>,
}

impl<'a, const R: usize> BudgetRecorder<'a, R> {
    /// A recorder for runs of `plant` through `mixer`.
    pub fn new(plant: &'a Plant<R>, mixer: &'a Mixer<R>) -> Self {
        BudgetRecorder {
            plant,
            mixer,
            samples: Vec::new(),
        }
    }
}

impl<const R: usize> Observer<R> for BudgetRecorder<'_, R> {
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()> {
        let b = MomentBudget::of(self.plant, self.mixer, x, out);
        let inertia = self.plant.params().inertia;
        let accel = b.parts.map(|m| [0, 1, 2].map(|k| m[k] / inertia[k]));
        self.samples.push(BudgetSample {
            t,
            accel,
            rates: x.body_rates.into(),
            euler: out.euler.into(),
        });
        Ok(())
    }
}

/// ∫₀ᵀ (T − s) f(s) ds by the trapezoid rule over samples `(t_i, f_i)`, i ≤ `end`
/// (T = t_end), every `step`-th sample (the last interval always ending at `end`).
fn repeated_integral(t: &[f64], f: &[f64], end: usize, step: usize) -> f64 {
    let tend = t[end];
    let mut idx: Vec<usize> = (0..=end).step_by(step).collect();
    if idx.last() != Some(&end) {
        idx.push(end);
    }
    idx.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            0.5 * (t[b] - t[a]) * ((tend - t[a]) * f[a] + (tend - t[b]) * f[b])
        })
        .sum()
}

/// ∫₀ᵀ f dt by the trapezoid rule over the samples up to `end`.
fn integral(t: &[f64], f: &[f64], end: usize) -> f64 {
    (1..=end)
        .map(|i| 0.5 * (t[i] - t[i - 1]) * (f[i] + f[i - 1]))
        .sum()
}

/// One part's angle about one body axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PartAngle {
    /// The part.
    pub part: Part,
    /// ∫₀ᵀ ∫₀ᵗ m/I ds dt, rad.
    pub angle: f64,
    /// The Richardson estimate of its quadrature error, rad.
    pub quadrature_error: f64,
}

/// The budget of one body axis up to a time T.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxisAngles {
    /// Each part's angle, in [`Part::ALL`] order.
    pub parts: Vec<PartAngle>,
    /// Their sum, rad.
    pub sum: f64,
    /// ω_k(0) T, rad.
    pub initial_rate: f64,
    /// ∫₀ᵀ ω_k dt by the trapezoid rule on the recorded rates, rad.
    pub rate_integral: f64,
    /// sum + initial_rate − rate_integral: how far the budget is from closing, rad.
    pub closure: f64,
}

/// The budget of body axis `k` from the first sample to sample `end`.
pub fn axis_angles(samples: &[BudgetSample], k: usize, end: usize) -> AxisAngles {
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let end = end.min(samples.len().saturating_sub(1));
    let parts: Vec<PartAngle> = Part::ALL
        .iter()
        .enumerate()
        .map(|(j, &part)| {
            let f: Vec<f64> = samples.iter().map(|s| s.accel[j][k]).collect();
            let fine = repeated_integral(&t, &f, end, 1);
            let coarse = repeated_integral(&t, &f, end, 2);
            PartAngle {
                part,
                angle: fine,
                quadrature_error: (fine - coarse).abs() / 3.0,
            }
        })
        .collect();
    let sum = parts.iter().map(|p| p.angle).sum::<f64>();
    let w: Vec<f64> = samples.iter().map(|s| s.rates[k]).collect();
    let initial_rate = samples.first().map_or(0.0, |s| s.rates[k]) * (t[end] - t[0]);
    let rate_integral = integral(&t, &w, end);
    AxisAngles {
        parts,
        sum,
        initial_rate,
        rate_integral,
        closure: sum + initial_rate - rate_integral,
    }
}

/// The change of Euler angle `k` from the first sample to each sample, unwrapped
/// (each increment taken in (−π, π]).
pub fn euler_change(samples: &[BudgetSample], k: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(samples.len());
    let mut acc = 0.0;
    for (i, s) in samples.iter().enumerate() {
        if i > 0 {
            acc += crate::controller::wrap_angle(s.euler[k] - samples[i - 1].euler[k]);
        }
        out.push(acc);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The repeated integral of a constant c to T is c T²/2 and of a ramp s is T³/6:
    /// the trapezoid rule is exact for the first ((T − s) c is linear) and errs by
    /// T h²/12 · |g''| = T h²/6 ≈ 3.3e-7 for the second (g = (T − s) s, g'' = −2).
    #[test]
    fn the_repeated_integral_matches_its_closed_forms() {
        let h = 1e-3;
        let t: Vec<f64> = (0..=2000).map(|i| i as f64 * h).collect();
        let ones = vec![3.0; t.len()];
        assert!((repeated_integral(&t, &ones, 2000, 1) - 3.0 * 2.0 * 2.0 / 2.0).abs() < 1e-12);
        let ramp = t.clone();
        let exact = 8.0 / 6.0;
        let q = repeated_integral(&t, &ramp, 2000, 1);
        assert!((q - exact).abs() < 1e-6, "{q}");
        // The Richardson estimate is of the size of the actual error.
        let e = (q - repeated_integral(&t, &ramp, 2000, 2)).abs() / 3.0;
        assert!(
            e > 0.3 * (q - exact).abs() && e < 3.0 * (q - exact).abs(),
            "{e}"
        );
        assert!((integral(&t, &ramp, 2000) - 2.0).abs() < 1e-12);
    }
}

//! What an attitude step response looks like, in numbers: the step-response metrics of
//! the commanded axis and a rotation-invariant measure of the motion about the other
//! axes.
//!
//! # Attitude error without Euler angles
//! A step commands the rotation from the initial attitude q₀ to the set-point q_d: the
//! rotation q₀⁻¹ ⊗ q_d, by the angle θ_d about the unit axis **a** (its axis–angle
//! form). At time t the vehicle is at q; split the error e = q_d⁻¹ ⊗ q (expressed in the
//! set-point's body axes) into a *twist* about **a** and a *swing* about an axis
//! orthogonal to **a** (the swing–twist decomposition, e = swing ⊗ twist). With
//! e = (w, **v**):
//!
//! $$ \text{swing angle} = 2 \operatorname{atan2}\!\left(\lVert \mathbf v - (\mathbf v\cdot\mathbf a)\mathbf a \rVert,\ \sqrt{w^2 + (\mathbf v\cdot\mathbf a)^2}\right) $$
//!
//! is the **cross-axis angle** ([`cross_axis_angle`]): the part of the attitude the
//! command did not ask for. It is the same number for the same physical motion whatever
//! the body axes are called, so a roll step, a pitch step and a diagonal step are
//! measured alike (an Euler-angle difference is not: it depends on the order of the
//! rotations and on the axis). Because **a** is invariant under the rotation q₀⁻¹ q_d,
//! **a** has the same components in the initial and in the set-point body axes.
//!
//! The **commanded-axis angle** ([`commanded_angle`]) is the twist of q₀⁻¹ ⊗ q about
//! **a**, 2 atan2(**v**·**a**, w), wrapped to (−π, π]: 0 at the start and θ_d when the
//! step is complete. For a roll step from level it is exactly the roll angle while
//! pitch and yaw stay zero.
//!
//! # Step-response metrics
//! With y(t) the commanded-axis angle divided by the step θ_d ([`StepTracker`] folds
//! the samples one at a time, with linear interpolation between samples):
//! - rise time: from the first time y reaches 0.1 to the first time it reaches 0.9
//!   (undefined if it never does);
//! - overshoot: max(0, max y − 1), in % of the step;
//! - settling time: the last time y is outside the band 1 ± [`SETTLING_BAND`] (the
//!   entry into the band for good); 0 if y never leaves the band; the end of the run,
//!   with `settled = false`, if y is outside the band at the end;
//! - final error: |y(t_end) − 1| in % of the step.
//!
//! # Censored metrics
//! A run ends at t_end whether or not its response got there. A rise or a settling
//! that did not happen by then is not a number but a bound: the event lies beyond
//! t_end (for the rise, beyond t_end − the time the response passed 10 %). [`Event`]
//! carries either the measured time or that bound, and its comparisons say
//! *undecided* wherever the bound leaves the answer open: two censored times are
//! never alike (both could be anything beyond their bounds), while a censored time
//! still fails a limit its bound already passes (settling beyond 10 s fails "settles
//! within 5 s").

use nalgebra::{Vector3, Vector4};
use serde::Serialize;

/// Half-width of the settling band, as a fraction of the step (the common ±2 %).
pub const SETTLING_BAND: f64 = 0.02;

/// Fraction of the step at which the rise starts.
pub const RISE_FROM: f64 = 0.1;

/// Fraction of the step at which the rise ends.
pub const RISE_TO: f64 = 0.9;

/// Hamilton product a ⊗ b of quaternions (w, x, y, z).
pub fn quat_mul(a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    )
}

/// The conjugate (the inverse of a unit quaternion).
pub fn quat_conj(q: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(q[0], -q[1], -q[2], -q[3])
}

/// The rotation from `from` to `to` as (angle in [0, π], unit axis); the axis is
/// (1, 0, 0) for a rotation by zero.
pub fn relative_rotation(from: &Vector4<f64>, to: &Vector4<f64>) -> (f64, Vector3<f64>) {
    let mut d = quat_mul(&quat_conj(from), to);
    if d[0] < 0.0 {
        d = -d;
    }
    let v = Vector3::new(d[1], d[2], d[3]);
    let s = v.norm();
    let angle = 2.0 * s.atan2(d[0]);
    if s > 0.0 {
        (angle, v / s)
    } else {
        (0.0, Vector3::x())
    }
}

/// The angle of the rotation about axes orthogonal to the unit vector `axis` that
/// takes `setpoint` to `q` (the swing of the error `setpoint⁻¹ ⊗ q`), rad, in [0, π].
/// With `axis` = 0 it is the whole error angle (for a set-point that is held, not
/// stepped to).
pub fn cross_axis_angle(setpoint: &Vector4<f64>, q: &Vector4<f64>, axis: &Vector3<f64>) -> f64 {
    CrossAxis::of(setpoint, q, axis).angle()
}

/// The cross-axis angle as the two arguments of its arctangent, 2 atan2(`perp`,
/// `base`): `perp` = ‖**v** − (**v**·**a**)**a**‖ and `base` = √(w² + (**v**·**a**)²)
/// of the error e = (w, **v**), both ≥ 0. The angle grows with `perp` / `base`, so two
/// samples are ordered by cross-multiplying, without the arctangent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossAxis {
    perp: f64,
    base: f64,
}

impl CrossAxis {
    /// The zero angle.
    pub const ZERO: CrossAxis = CrossAxis {
        perp: 0.0,
        base: 1.0,
    };

    /// The parts for the attitude `q` against `setpoint` about `axis`
    /// ([`cross_axis_angle`]).
    pub fn of(setpoint: &Vector4<f64>, q: &Vector4<f64>, axis: &Vector3<f64>) -> CrossAxis {
        let e = quat_mul(&quat_conj(setpoint), q);
        let v = Vector3::new(e[1], e[2], e[3]);
        let along = v.dot(axis);
        CrossAxis {
            perp: (v - axis * along).norm(),
            base: (e[0] * e[0] + along * along).sqrt(),
        }
    }

    /// The angle, rad, in [0, π].
    pub fn angle(&self) -> f64 {
        2.0 * self.perp.atan2(self.base)
    }

    /// True when this angle is larger than `other`'s: perp · base′ > perp′ · base
    /// (both parts are ≥ 0; false when either holds a NaN, as `f64::max` keeps the
    /// number it has).
    pub fn exceeds(&self, other: &CrossAxis) -> bool {
        self.perp * other.base > other.perp * self.base
    }
}

/// The twist of `initial⁻¹ ⊗ q` about the unit vector `axis`, rad, in (−π, π]: how far
/// the vehicle has turned about the commanded axis.
pub fn commanded_angle(initial: &Vector4<f64>, q: &Vector4<f64>, axis: &Vector3<f64>) -> f64 {
    let d = quat_mul(&quat_conj(initial), q);
    let along = Vector3::new(d[1], d[2], d[3]).dot(axis);
    wrap_pi(2.0 * along.atan2(d[0]))
}

/// `x` wrapped to (−π, π], for |x| ≤ 2π (twice an arctangent): one turn added or taken
/// away, which is exact, as `x % 2π` would be, without the cost of the remainder.
fn wrap_pi(x: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    if x > std::f64::consts::PI {
        x - two_pi
    } else if x <= -std::f64::consts::PI {
        x + two_pi
    } else {
        x
    }
}

/// The time of an event of a response: measured, or censored by the end of the run
/// (the event lies beyond `beyond`, s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Event {
    /// The event happened at this time, s.
    Measured(f64),
    /// The event did not happen within the run: its time is larger than `beyond`, s.
    Censored {
        /// The lower bound, s.
        beyond: f64,
    },
}

impl Event {
    /// The measured time, if there is one.
    pub fn measured(self) -> Option<f64> {
        match self {
            Event::Measured(t) => Some(t),
            Event::Censored { .. } => None,
        }
    }

    /// The time, or the bound it lies beyond, s.
    pub fn bound(self) -> f64 {
        match self {
            Event::Measured(t) | Event::Censored { beyond: t } => t,
        }
    }

    /// True when censored.
    pub fn is_censored(self) -> bool {
        matches!(self, Event::Censored { .. })
    }

    /// Whether the event happens by `limit`: `Some(t ≤ limit)` when measured;
    /// `Some(false)` when censored beyond `limit` or at it (the event is later still);
    /// `None` when censored below `limit` (it may or may not happen by then).
    pub fn within(self, limit: f64) -> Option<bool> {
        match self {
            Event::Measured(t) => Some(t <= limit),
            Event::Censored { beyond } if beyond >= limit => Some(false),
            Event::Censored { .. } => None,
        }
    }

    /// Whether two events are within `tolerance` of each other: `Some(|a − b| ≤ tol)`
    /// when both are measured; `Some(false)` when one is measured at t and the other is
    /// censored beyond t + tolerance (they differ by more, whatever the censored one's
    /// time); `None` otherwise, in particular for two censored events, which are never
    /// alike.
    pub fn alike(self, other: Event, tolerance: f64) -> Option<bool> {
        match (self, other) {
            (Event::Measured(a), Event::Measured(b)) => Some((a - b).abs() <= tolerance),
            (Event::Measured(t), Event::Censored { beyond })
            | (Event::Censored { beyond }, Event::Measured(t)) => {
                if beyond - t > tolerance {
                    Some(false)
                } else {
                    None
                }
            }
            (Event::Censored { .. }, Event::Censored { .. }) => None,
        }
    }
}

/// The step-response metrics of one run's commanded axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepMetrics {
    /// From [`RISE_FROM`] to [`RISE_TO`] of the step, s; `None` if the response never
    /// gets there.
    pub rise_time_s: Option<f64>,
    /// max(0, peak − step) in % of the step.
    pub overshoot_pct: f64,
    /// The last time the response is outside ±[`SETTLING_BAND`] of the step, s.
    pub settling_time_s: f64,
    /// False when the response is outside the band at the end of the run.
    pub settled: bool,
    /// |response − step| at the end, % of the step.
    pub final_error_pct: f64,
    /// The time the response first reached [`RISE_FROM`] of the step, s (absent when
    /// it never did).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rise_from_s: Option<f64>,
    /// The time of the last sample, s: the end of the run.
    pub end_s: f64,
}

impl StepMetrics {
    /// The rise time as an [`Event`]: measured, or censored beyond the time from the
    /// start of the rise (or from the start of the run) to the end.
    pub fn rise(&self) -> Event {
        match self.rise_time_s {
            Some(t) => Event::Measured(t),
            None => Event::Censored {
                beyond: self.end_s - self.rise_from_s.unwrap_or(self.end_s),
            },
        }
    }

    /// The settling time as an [`Event`]: measured when the response is inside the
    /// band at the end, else censored beyond the end of the run.
    pub fn settling(&self) -> Event {
        if self.settled {
            Event::Measured(self.settling_time_s)
        } else {
            Event::Censored { beyond: self.end_s }
        }
    }
}

/// Folds samples (t, y) of a normalised step response (y = response / step) into
/// [`StepMetrics`], one sample at a time, without storing them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTracker {
    previous: Option<(f64, f64)>,
    rise_from: Option<f64>,
    rise_to: Option<f64>,
    peak: f64,
    /// Time of the last entry into the band after being outside (or of the last
    /// sample outside, while outside).
    settling: f64,
    outside: bool,
    ever_outside: bool,
}

impl Default for StepTracker {
    fn default() -> Self {
        StepTracker::new()
    }
}

/// The time at which the segment (t0, y0)–(t1, y1) reaches `level`.
fn crossing(t0: f64, y0: f64, t1: f64, y1: f64, level: f64) -> f64 {
    if y1 == y0 {
        t1
    } else {
        t0 + (t1 - t0) * ((level - y0) / (y1 - y0)).clamp(0.0, 1.0)
    }
}

impl StepTracker {
    /// No samples yet.
    pub fn new() -> Self {
        StepTracker {
            previous: None,
            rise_from: None,
            rise_to: None,
            peak: f64::NEG_INFINITY,
            settling: 0.0,
            outside: false,
            ever_outside: false,
        }
    }

    /// Adds the sample y at time t (times increasing).
    pub fn push(&mut self, t: f64, y: f64) {
        let out = (y - 1.0).abs() > SETTLING_BAND;
        match self.previous {
            None => {
                if y >= RISE_FROM {
                    self.rise_from = Some(t);
                }
                if y >= RISE_TO {
                    self.rise_to = Some(t);
                }
                if out {
                    self.settling = t;
                }
            }
            Some((t0, y0)) => {
                if self.rise_from.is_none() && y >= RISE_FROM {
                    self.rise_from = Some(crossing(t0, y0, t, y, RISE_FROM));
                }
                if self.rise_to.is_none() && y >= RISE_TO {
                    self.rise_to = Some(crossing(t0, y0, t, y, RISE_TO));
                }
                if out {
                    self.settling = t;
                } else if self.outside {
                    // Entered the band between the samples: at the edge it crossed.
                    let edge = if y0 > 1.0 {
                        1.0 + SETTLING_BAND
                    } else {
                        1.0 - SETTLING_BAND
                    };
                    self.settling = crossing(t0, y0, t, y, edge);
                }
            }
        }
        self.outside = out;
        self.ever_outside |= out;
        self.peak = self.peak.max(y);
        self.previous = Some((t, y));
    }

    /// The metrics of the samples so far (`None` before the first sample).
    pub fn metrics(&self) -> Option<StepMetrics> {
        let (end, last) = self.previous?;
        Some(StepMetrics {
            rise_time_s: match (self.rise_from, self.rise_to) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            },
            overshoot_pct: 100.0 * (self.peak - 1.0).max(0.0),
            settling_time_s: if self.ever_outside {
                self.settling
            } else {
                0.0
            },
            settled: !self.outside,
            final_error_pct: 100.0 * (last - 1.0).abs(),
            rise_from_s: self.rise_from,
            end_s: end,
        })
    }
}

/// One run's attitude step, folded sample by sample from the state's attitude
/// quaternion: the step-response metrics of the commanded axis ([`StepTracker`]) and
/// the largest and last cross-axis angle. A run with no step (initial attitude =
/// set-point) tracks only the cross-axis angle, which is then the whole attitude error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeStep {
    initial: Vector4<f64>,
    setpoint: Vector4<f64>,
    axis: Vector3<f64>,
    step: f64,
    tracker: StepTracker,
    /// The [`CrossAxis`] parts of the largest cross-axis angle so far.
    max_cross: CrossAxis,
    last_cross: CrossAxis,
    last_along: f64,
}

/// What [`AttitudeStep::response`] reports: the fields `simulate --json` prints under
/// `step_response`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepResponse {
    /// The commanded rotation, degrees.
    pub step_deg: f64,
    /// The metrics of the commanded axis.
    #[serde(flatten)]
    pub metrics: StepMetrics,
    /// The largest cross-axis angle, degrees.
    pub max_cross_axis_deg: f64,
}

impl AttitudeStep {
    /// A step from the attitude `initial` to `setpoint` (Euler angles φ, θ, ψ, rad).
    pub fn new(initial: &Vector3<f64>, setpoint: &Vector3<f64>) -> Self {
        let initial = crate::dynamics::quaternion_from_euler(initial);
        let setpoint = crate::dynamics::quaternion_from_euler(setpoint);
        let (step, axis) = relative_rotation(&initial, &setpoint);
        let axis = if step > 0.0 { axis } else { Vector3::zeros() };
        AttitudeStep::of(initial, setpoint, step, axis)
    }

    /// The step by `step` about the unit `axis` (zero without a step) from the
    /// quaternion `initial` to `setpoint`, before any sample.
    fn of(initial: Vector4<f64>, setpoint: Vector4<f64>, step: f64, axis: Vector3<f64>) -> Self {
        AttitudeStep {
            initial,
            setpoint,
            axis,
            step,
            tracker: StepTracker::new(),
            max_cross: CrossAxis::ZERO,
            last_cross: CrossAxis::ZERO,
            last_along: 0.0,
        }
    }

    /// No step: the attitude `setpoint` (Euler angles, rad) is held from the start; the
    /// cross-axis angle is then the whole attitude error.
    pub fn held(setpoint: &Vector3<f64>) -> Self {
        // Not `new(setpoint, setpoint)`: q⁻¹ ⊗ q of a tilted q carries round-off in its
        // vector part (about 1e-20), which would make a step of that angle about an
        // axis of noise, and the step's metrics of noise.
        let setpoint = crate::dynamics::quaternion_from_euler(setpoint);
        AttitudeStep::of(setpoint, setpoint, 0.0, Vector3::zeros())
    }

    /// The commanded rotation, rad (0 for a held attitude).
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Adds the sample at time `t` with the attitude quaternion `q` (w, x, y, z; unit,
    /// either sign): the state's own quaternion, so that no sample pays for a
    /// conversion from Euler angles. It must be the attitude of the sample: the models
    /// keep it so after every step ([`crate::dynamics::Plant::sync_attitude`]), and
    /// [`crate::scenario::build`]'s initial state holds it too. The cross-axis angle's
    /// arctangent is taken only when it is asked for ([`AttitudeStep::last`],
    /// [`AttitudeStep::max_cross_axis`]): the largest is found by comparing the parts
    /// (the angle grows with their ratio).
    pub fn push(&mut self, t: f64, q: &Vector4<f64>) {
        let cross = CrossAxis::of(&self.setpoint, q, &self.axis);
        if cross.exceeds(&self.max_cross) {
            self.max_cross = cross;
        }
        self.last_cross = cross;
        if self.step > 0.0 {
            let a = commanded_angle(&self.initial, q, &self.axis);
            self.tracker.push(t, a / self.step);
            self.last_along = a;
        }
    }

    /// The last sample's commanded-axis angle (0 without a step) and cross-axis angle,
    /// rad.
    pub fn last(&self) -> (f64, f64) {
        (self.last_along, self.last_cross.angle())
    }

    /// The largest cross-axis angle so far, rad.
    pub fn max_cross_axis(&self) -> f64 {
        self.max_cross.angle()
    }

    /// The cross-axis angle of the last sample, rad.
    pub fn last_cross_axis(&self) -> f64 {
        self.last_cross.angle()
    }

    /// The step-response metrics (`None` without a step or before the first sample).
    pub fn metrics(&self) -> Option<StepMetrics> {
        if self.step > 0.0 {
            self.tracker.metrics()
        } else {
            None
        }
    }

    /// The report of a step (`None` without one or before the first sample).
    pub fn response(&self) -> Option<StepResponse> {
        Some(StepResponse {
            step_deg: self.step.to_degrees(),
            metrics: self.metrics()?,
            max_cross_axis_deg: self.max_cross.angle().to_degrees(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::quaternion_from_euler;
    use approx::assert_abs_diff_eq;

    fn track(f: impl Fn(f64) -> f64, dt: f64, t_end: f64) -> StepMetrics {
        let mut s = StepTracker::new();
        let n = (t_end / dt).round() as usize;
        for k in 0..=n {
            let t = k as f64 * dt;
            s.push(t, f(t));
        }
        s.metrics().expect("samples")
    }

    /// y = 1 − e^{−t/τ}: rise τ ln 9, settling τ ln 50, no overshoot. The
    /// interpolation error is below dt² |y''| ≈ 1e-10 s at dt = 1e-4, τ = 0.5.
    #[test]
    fn first_order_lag_has_its_closed_form_metrics() {
        let tau = 0.5;
        let m = track(|t| 1.0 - (-t / tau).exp(), 1e-4, 10.0);
        assert_abs_diff_eq!(
            m.rise_time_s.expect("rises"),
            tau * 9f64.ln(),
            epsilon = 1e-8
        );
        assert_abs_diff_eq!(m.settling_time_s, tau * 50f64.ln(), epsilon = 1e-8);
        assert_eq!(m.overshoot_pct, 0.0);
        assert!(m.settled);
        assert_abs_diff_eq!(
            m.final_error_pct,
            100.0 * (-10.0f64 / tau).exp(),
            epsilon = 1e-12
        );
    }

    /// y = 1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t): overshoot
    /// exp(−πζ/√(1−ζ²)); the settling time is the last root of |y − 1| = 0.02, found
    /// here independently by bisection on the closed form.
    #[test]
    fn second_order_system_has_its_closed_form_overshoot_and_settling() {
        let (zeta, omega) = (0.3_f64, 4.0_f64);
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let y = |t: f64| {
            1.0 - (-zeta * omega * t).exp()
                * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin())
        };
        let m = track(y, 1e-4, 20.0);
        let overshoot = 100.0 * (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert_abs_diff_eq!(m.overshoot_pct, overshoot, epsilon = 1e-6);
        // The last time |y − 1| = band: scan back from the end for the last sample
        // outside, then bisect between it and the next one.
        let dt = 1e-3;
        let mut k = (20.0 / dt) as usize;
        while (y(k as f64 * dt) - 1.0).abs() <= SETTLING_BAND {
            k -= 1;
        }
        let (mut a, mut b) = (k as f64 * dt, (k + 1) as f64 * dt);
        for _ in 0..60 {
            let mid = 0.5 * (a + b);
            if (y(mid) - 1.0).abs() > SETTLING_BAND {
                a = mid;
            } else {
                b = mid;
            }
        }
        // Linear interpolation over dt = 1e-4 of a curve with |y''| ≤ ω² ≈ 16:
        // error ≤ dt² · 16 / 8 / |y'| ≈ 2e-8 / |y'| (|y'| ≈ 0.1 there).
        assert_abs_diff_eq!(m.settling_time_s, 0.5 * (a + b), epsilon = 1e-6);
        assert!(m.settled);
        // Rise from 10 % to 90 %: bisection on the closed form as well.
        let first = |level: f64| {
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if y(mid) >= level {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            hi
        };
        assert_abs_diff_eq!(
            m.rise_time_s.expect("rises"),
            first(RISE_TO) - first(RISE_FROM),
            epsilon = 1e-7
        );
    }

    #[test]
    fn a_response_that_never_rises_or_settles_says_so() {
        let m = track(|t| 0.05 * t, 1e-2, 1.0);
        assert_eq!(m.rise_time_s, None);
        assert!(!m.settled);
        // y = 0.05 t reaches 0.1 at t = 2, after the run's end: the rise is censored
        // beyond 0 s, the settling beyond the end.
        assert_eq!(m.rise(), Event::Censored { beyond: 0.0 });
        assert_eq!(m.settling(), Event::Censored { beyond: 1.0 });
        // y = 0.5 t passes 0.1 at t = 0.2 and never 0.9 within 1 s: the rise lasts
        // beyond 0.8 s (to interpolation round-off).
        let half = track(|t| 0.5 * t, 1e-2, 1.0);
        assert_abs_diff_eq!(half.rise().bound(), 0.8, epsilon = 1e-12);
        assert!(half.rise().is_censored());
        assert_abs_diff_eq!(m.settling_time_s, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(m.final_error_pct, 95.0, epsilon = 1e-9);
        // Already at the set-point and staying there: settled at 0, no rise needed.
        let m = track(|_| 1.0, 1e-2, 1.0);
        assert_eq!(m.settling_time_s, 0.0);
        assert_eq!(m.rise_time_s, Some(0.0));
    }

    /// y = 1 − e^{−t/τ} settles at τ ln 50 (a measured event); cut at a t_end before
    /// that, it is censored beyond t_end, and the comparisons follow the bounds.
    #[test]
    fn censored_settling_compares_by_its_bound() {
        let tau = 0.5;
        let settle = tau * 50f64.ln();
        let long = track(|t| 1.0 - (-t / tau).exp(), 1e-4, 10.0).settling();
        assert_abs_diff_eq!(long.measured().expect("settles"), settle, epsilon = 1e-8);
        let short = track(|t| 1.0 - (-t / tau).exp(), 1e-4, 1.0).settling();
        assert_eq!(short, Event::Censored { beyond: 1.0 });
        // Two censored settlings are never alike, not even with themselves.
        assert_eq!(short.alike(short, 100.0), None);
        // A censored settling beyond 1 s fails "within 0.5 s" and leaves "within 5 s"
        // open; the measured one decides both.
        assert_eq!(short.within(0.5), Some(false));
        assert_eq!(short.within(1.0), Some(false));
        assert_eq!(short.within(5.0), None);
        assert_eq!(long.within(5.0), Some(true));
        assert_eq!(long.within(1.0), Some(false));
        // Measured at τ ln 50 ≈ 1.956 s against censored beyond 1 s: apart by more than
        // 0.5 s is not known (the censored one may settle at 1.9 s); against censored
        // beyond 3 s it is.
        assert_eq!(long.alike(short, 0.5), None);
        let later = Event::Censored { beyond: 3.0 };
        assert_eq!(long.alike(later, 0.5), Some(false));
        assert_eq!(later.alike(long, 0.5), Some(false));
        assert_eq!(long.alike(Event::Measured(settle + 0.05), 0.1), Some(true));
        assert_eq!(long.alike(Event::Measured(settle + 0.5), 0.1), Some(false));
    }

    /// The cross-axis angle does not depend on how the body axes are named: the same
    /// physical motion seen in axes turned by 45° about z gives the same number, and a
    /// rotation about the commanded axis alone gives zero.
    #[test]
    fn cross_axis_angle_is_rotation_invariant_and_blind_to_the_commanded_axis() {
        let q_roll = quaternion_from_euler(&Vector3::new(0.6, 0.0, 0.0));
        let x = Vector3::x();
        let on_axis = quaternion_from_euler(&Vector3::new(0.2, 0.0, 0.0));
        assert_abs_diff_eq!(
            cross_axis_angle(&q_roll, &on_axis, &x),
            0.0,
            epsilon = 1e-15
        );
        // A small pitch on top of the roll: the cross-axis angle is the pitch.
        let tilted = quat_mul(
            &q_roll,
            &quaternion_from_euler(&Vector3::new(0.0, 0.1, 0.0)),
        );
        assert_abs_diff_eq!(cross_axis_angle(&q_roll, &tilted, &x), 0.1, epsilon = 1e-14);
        // Conjugate everything by a 45° turn about z: same angle.
        let turn = quaternion_from_euler(&Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_4));
        let conj = |q: &Vector4<f64>| quat_mul(&quat_mul(&turn, q), &quat_conj(&turn));
        let axis = crate::dynamics::rotation_from_quaternion(&turn) * x;
        assert_abs_diff_eq!(
            cross_axis_angle(&conj(&q_roll), &conj(&tilted), &axis),
            0.1,
            epsilon = 1e-14
        );
        // With no commanded axis, the whole error angle.
        assert_abs_diff_eq!(
            cross_axis_angle(&q_roll, &tilted, &Vector3::zeros()),
            0.1,
            epsilon = 1e-14
        );
    }

    /// Swing–twist: for e = swing(β about y) ⊗ twist(α about x) the cross-axis angle
    /// about x is β whatever the twist α (the twist enters the arctangent's base as
    /// (v·a)², alongside w²).
    #[test]
    fn the_cross_axis_angle_is_the_swing_whatever_the_twist() {
        let about = |axis: Vector3<f64>, angle: f64| {
            let (s, c) = (angle / 2.0).sin_cos();
            Vector4::new(c, axis.x * s, axis.y * s, axis.z * s)
        };
        let identity = Vector4::new(1.0, 0.0, 0.0, 0.0);
        for (alpha, beta) in [(0.5, 0.2), (1.2, 0.05), (-0.9, 0.7)] {
            let e = quat_mul(&about(Vector3::y(), beta), &about(Vector3::x(), alpha));
            assert_abs_diff_eq!(
                cross_axis_angle(&identity, &e, &Vector3::x()),
                beta,
                epsilon = 1e-14
            );
        }
    }

    /// The step keeps the largest and the last cross-axis angle and the last
    /// commanded-axis angle of the samples it was given.
    #[test]
    fn an_attitude_step_keeps_the_largest_and_the_last_sample() {
        let mut s = AttitudeStep::new(&Vector3::zeros(), &Vector3::new(0.4, 0.0, 0.0));
        assert_abs_diff_eq!(s.step(), 0.4, epsilon = 1e-15);
        // Rolled by r, pitched by p on top: commanded angle r, cross-axis angle p
        // (about the set-point's axes: the pitch is measured after the roll error).
        let sample = |r: f64, p: f64| {
            quat_mul(
                &quaternion_from_euler(&Vector3::new(r, 0.0, 0.0)),
                &quaternion_from_euler(&Vector3::new(0.0, p, 0.0)),
            )
        };
        for (k, (r, p)) in [(0.0, 0.0), (0.2, 0.03), (0.38, 0.07), (0.41, 0.01)]
            .into_iter()
            .enumerate()
        {
            s.push(k as f64 * 0.01, &sample(r, p));
        }
        assert_abs_diff_eq!(s.max_cross_axis(), 0.07, epsilon = 1e-13);
        assert_abs_diff_eq!(s.last_cross_axis(), 0.01, epsilon = 1e-13);
        let (along, cross) = s.last();
        assert_abs_diff_eq!(along, 0.41, epsilon = 1e-13);
        assert_abs_diff_eq!(cross, 0.01, epsilon = 1e-13);
        // The largest is kept when a smaller one comes after it.
        assert!(CrossAxis::of(&s.setpoint, &sample(0.4, 0.07), &s.axis).exceeds(&CrossAxis::ZERO));
        assert!(!CrossAxis::ZERO.exceeds(&CrossAxis::ZERO));
    }

    /// `exceeds` orders two cross-axis angles as the angles themselves, large ones
    /// (whose parts are far from (0, 1)) included.
    #[test]
    fn exceeds_orders_as_the_angles_do() {
        let identity = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let pitched = |p: f64| {
            let parts = CrossAxis::of(
                &identity,
                &quaternion_from_euler(&Vector3::new(0.0, p, 0.0)),
                &Vector3::x(),
            );
            assert_abs_diff_eq!(parts.angle(), p, epsilon = 1e-14);
            parts
        };
        let angles = [0.0, 0.1, 0.5, 1.0, 1.5];
        for &a in &angles {
            for &b in &angles {
                assert_eq!(pitched(a).exceeds(&pitched(b)), a > b, "{a} against {b}");
            }
        }
    }

    /// One turn added or taken away, to land in (−π, π].
    #[test]
    fn wrap_pi_lands_in_the_half_open_turn() {
        use std::f64::consts::PI;
        let cases = [
            (0.3, 0.3),
            (-0.3, -0.3),
            (PI, PI),
            (-PI, PI),
            (1.5 * PI, -0.5 * PI),
            (-1.5 * PI, 0.5 * PI),
            (2.0 * PI, 0.0),
        ];
        for (x, want) in cases {
            assert_abs_diff_eq!(wrap_pi(x), want, epsilon = 1e-15);
        }
    }

    /// A held tilted attitude is no step at all, not a step of round-off (q⁻¹ ⊗ q of many
    /// of these set-points has a vector part of about 1e-20).
    #[test]
    fn a_held_tilted_attitude_has_no_step() {
        for i in -6..=6 {
            for j in -6..=6 {
                for yaw in [0.0, 0.785, 2.0] {
                    let s = Vector3::new(0.05 * f64::from(i), 0.05 * f64::from(j), yaw);
                    let held = AttitudeStep::held(&s);
                    assert_eq!((held.step(), held.axis), (0.0, Vector3::zeros()), "{s}");
                }
            }
        }
        let setpoint = Vector3::new(0.05, -0.12, 0.785);
        let mut held = AttitudeStep::held(&setpoint);
        let q = quaternion_from_euler(&Vector3::new(0.06, -0.12, 0.785));
        held.push(0.0, &q);
        assert_eq!(held.metrics(), None);
        assert_eq!(held.response(), None);
        // The whole attitude error is cross-axis: here 0.01 rad, give or take the
        // coupling of the Euler angles.
        assert!((held.max_cross_axis() - 0.01).abs() < 1e-3);
    }

    #[test]
    fn relative_rotation_and_commanded_angle_agree_on_a_step() {
        let q0 = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let qd = quaternion_from_euler(&Vector3::new(0.3, 0.3, 0.0));
        let (angle, axis) = relative_rotation(&q0, &qd);
        assert_abs_diff_eq!(commanded_angle(&q0, &qd, &axis), angle, epsilon = 1e-14);
        assert_abs_diff_eq!(axis.norm(), 1.0, epsilon = 1e-15);
        // Halfway along the axis: half the angle, no cross-axis part.
        let half = Vector4::new(
            (angle / 4.0).cos(),
            axis.x * (angle / 4.0).sin(),
            axis.y * (angle / 4.0).sin(),
            axis.z * (angle / 4.0).sin(),
        );
        assert_abs_diff_eq!(
            commanded_angle(&q0, &half, &axis),
            angle / 2.0,
            epsilon = 1e-14
        );
        assert_abs_diff_eq!(cross_axis_angle(&qd, &half, &axis), 0.0, epsilon = 1e-14);
        assert_eq!(relative_rotation(&q0, &q0), (0.0, Vector3::x()));
        // −q is the same rotation as q: the same angle, in [0, π], and axis.
        let (back, back_axis) = relative_rotation(&q0, &-qd);
        assert_abs_diff_eq!(back, angle, epsilon = 1e-15);
        assert_abs_diff_eq!(back_axis, axis, epsilon = 1e-15);
    }
}

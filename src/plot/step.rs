//! Step-response metrics measured on the drawn samples, and their marks on a figure.
//!
//! For a step of the set-point from `initial` to `target` at time `start`, with the
//! response y(t) normalised as ŷ = (y − initial) / (target − initial):
//! - rise time: from the first time ŷ reaches 0.1 to the first time after it that ŷ
//!   reaches 0.9 (crossings interpolated linearly between samples);
//! - overshoot: (max ŷ − 1) in % of the step, 0 when ŷ never passes 1;
//! - settling time: the last time |ŷ − 1| > `band` (the ±2 % band for `band` = 0.02),
//!   measured from `start`; `None` when the response is still outside the band at the
//!   last sample, 0 when it never leaves it.
//!
//! The marks are measured on the same samples that the figure draws, so that a mark
//! sits on the curve.

use super::Role;

/// The measured step response of one series, drawn as marks on a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct StepMarks {
    /// Who the response belongs to ("plus roll φ"): the prefix of its legend entries.
    pub label: String,
    /// The colour of the marks (that of the measured series).
    pub role: Role,
    /// When the set-point steps.
    pub start: f64,
    /// The value before the step.
    pub initial: f64,
    /// The set-point after the step.
    pub target: f64,
    /// The settling band as a fraction of the step (0.02 for ±2 %).
    pub band: f64,
    /// Times at which the response reaches 10 % and 90 % of the step.
    pub rise: Option<(f64, f64)>,
    /// Time and value of the largest excursion past the target, if it passes it.
    pub peak: Option<(f64, f64)>,
    /// Time from which the response stays inside the band (absolute, not from
    /// `start`); `None` when it has not settled by the last sample.
    pub settled_at: Option<f64>,
    /// Time of the last sample: a peak there is a lower bound of the overshoot.
    pub end: f64,
}

/// The time at which the segment from `a` to `b` reaches `level` (linear
/// interpolation); `a.1 < level <= b.1` or the reverse.
fn crossing(a: (f64, f64), b: (f64, f64), level: f64) -> f64 {
    if b.1 == a.1 {
        return b.0;
    }
    a.0 + (level - a.1) / (b.1 - a.1) * (b.0 - a.0)
}

impl StepMarks {
    /// Measures the response `points` (time, value) to a step from `initial` to
    /// `target` at `start`; `None` for a zero step or fewer than two samples after
    /// `start`.
    pub fn measure(
        label: impl Into<String>,
        role: Role,
        points: &[(f64, f64)],
        start: f64,
        initial: f64,
        target: f64,
        band: f64,
    ) -> Option<StepMarks> {
        let step = target - initial;
        if step == 0.0 || !step.is_finite() {
            return None;
        }
        let norm: Vec<(f64, f64)> = points
            .iter()
            .filter(|(t, v)| *t >= start && t.is_finite() && v.is_finite())
            .map(|&(t, v)| (t, (v - initial) / step))
            .collect();
        if norm.len() < 2 {
            return None;
        }
        let first_reaching = |level: f64, from: usize| -> Option<(usize, f64)> {
            (from.max(1)..norm.len()).find_map(|i| {
                (norm[i].1 >= level).then(|| {
                    let t = if norm[i - 1].1 < level {
                        crossing(norm[i - 1], norm[i], level)
                    } else {
                        norm[i - 1].0
                    };
                    (i, t)
                })
            })
        };
        let rise = first_reaching(0.1, 1)
            .and_then(|(i, t10)| first_reaching(0.9, i).map(|(_, t90)| (t10, t90.max(t10))));
        let peak = norm
            .iter()
            .copied()
            .fold(None, |best: Option<(f64, f64)>, p| match best {
                Some(b) if b.1 >= p.1 => Some(b),
                _ => Some(p),
            })
            .filter(|p| p.1 > 1.0)
            .map(|(t, y)| (t, initial + y * step));
        let outside = |y: f64| (y - 1.0).abs() > band;
        let settled_at = match norm.iter().rposition(|p| outside(p.1)) {
            None => Some(start),
            Some(i) if i + 1 == norm.len() => None,
            Some(i) => {
                let (a, b) = (norm[i], norm[i + 1]);
                let level = if a.1 > 1.0 { 1.0 + band } else { 1.0 - band };
                Some(crossing(a, b, level))
            }
        };
        let end = norm.last().map_or(start, |p| p.0);
        Some(StepMarks {
            end,
            label: label.into(),
            role,
            start,
            initial,
            target,
            band,
            rise,
            peak,
            settled_at,
        })
    }

    /// Rise time 10 % → 90 %, when the response gets there.
    pub fn rise_time(&self) -> Option<f64> {
        self.rise.map(|(a, b)| b - a)
    }

    /// Overshoot in % of the step (0 without one).
    pub fn overshoot_pct(&self) -> f64 {
        self.peak.map_or(0.0, |(_, v)| {
            100.0 * ((v - self.initial) / (self.target - self.initial) - 1.0)
        })
    }

    /// Whether the largest excursion is the last sample (the response may go higher
    /// after the run: the overshoot is a lower bound).
    pub fn peak_at_end(&self) -> bool {
        self.peak.is_some_and(|(t, _)| t >= self.end)
    }

    /// Settling time from the step, when the response settles within the run.
    pub fn settling_time(&self) -> Option<f64> {
        self.settled_at.map(|t| t - self.start)
    }

    /// The edges of the settling band, in data units (low, high).
    pub fn band_edges(&self) -> (f64, f64) {
        let half = self.band * (self.target - self.initial).abs();
        (self.target - half, self.target + half)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(f: impl Fn(f64) -> f64, t_end: f64, n: usize) -> Vec<(f64, f64)> {
        (0..=n)
            .map(|i| {
                let t = t_end * i as f64 / n as f64;
                (t, f(t))
            })
            .collect()
    }

    /// First-order lag y = A (1 − e^(−t/τ)): rise τ ln 9, settling τ ln 50, no
    /// overshoot. Linear interpolation between samples 1 ms apart errs by at most
    /// (Δt)² max|ÿ| / 8 in value, about 1e-7 τ here: the tolerance is 1e-5 τ.
    #[test]
    fn first_order_lag() {
        let (tau, a) = (0.5, 45.0);
        let pts = sampled(|t| a * (1.0 - (-t / tau).exp()), 5.0, 5000);
        let m = StepMarks::measure("lag", Role::Plus, &pts, 0.0, 0.0, a, 0.02).expect("a step");
        assert!((m.rise_time().unwrap_or(f64::NAN) - tau * 9f64.ln()).abs() < 1e-5 * tau);
        assert!((m.settling_time().unwrap_or(f64::NAN) - tau * 50f64.ln()).abs() < 1e-5 * tau);
        assert_eq!(m.overshoot_pct(), 0.0);
        assert_eq!(m.peak, None);
    }

    /// Second-order system, ζ = 0.3, ω_n = 10 rad/s: peak overshoot
    /// exp(−πζ/√(1 − ζ²)) at t_p = π / (ω_n √(1 − ζ²)). The sampled maximum misses
    /// the true peak by at most ÿ Δt²/2 ~ 5e-5 of the step for Δt = 1 ms.
    #[test]
    fn second_order_overshoot() {
        let (z, wn): (f64, f64) = (0.3, 10.0);
        let wd = wn * (1.0 - z * z).sqrt();
        let y = |t: f64| {
            1.0 - (-z * wn * t).exp() * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin())
        };
        let pts = sampled(|t| -10.0 * y(t), 4.0, 4000);
        let m = StepMarks::measure("so", Role::Cross, &pts, 0.0, 0.0, -10.0, 0.02).expect("a step");
        let expected = 100.0 * (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp();
        assert!(
            (m.overshoot_pct() - expected).abs() < 5e-3,
            "{} vs {expected}",
            m.overshoot_pct()
        );
        let (tp, vp) = m.peak.unwrap_or_default();
        assert!((tp - std::f64::consts::PI / wd).abs() < 1.5e-3 && vp < -10.0);
        // Settled inside the run, after the peak.
        assert!(m.settling_time().is_some_and(|ts| ts > tp));
        let (lo, hi) = m.band_edges();
        assert!((lo + 10.2).abs() < 1e-12 && (hi + 9.8).abs() < 1e-12);
    }

    #[test]
    fn unfinished_and_zero_steps() {
        // A ramp still outside the band at the end: no settling, no 90 %.
        let pts = sampled(|t| t, 1.0, 100);
        let m = StepMarks::measure("ramp", Role::Plus, &pts, 0.0, 0.0, 2.0, 0.02).expect("a step");
        assert_eq!(m.settling_time(), None);
        assert_eq!(m.rise, None);
        // Still rising past the target at the end: the peak is the last sample.
        let m = StepMarks::measure("ramp", Role::Plus, &pts, 0.0, 0.0, 0.5, 0.02).expect("a step");
        assert!(m.peak_at_end() && (m.overshoot_pct() - 100.0).abs() < 1e-9);
        assert_eq!(
            StepMarks::measure("flat", Role::Plus, &pts, 0.0, 1.0, 1.0, 0.02),
            None
        );
        // Samples before the step are ignored.
        let late = StepMarks::measure("late", Role::Plus, &pts, 2.0, 0.0, 2.0, 0.02);
        assert_eq!(late, None);
    }
}

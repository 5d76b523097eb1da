//! The plus frame's poles against the cross frame's, each pole tracked along the path
//! of layouts between them.

use super::*;

/// The pole tracking along the plus-to-cross path succeeded when every tracked pole ends
/// within this distance (1/s) of a cross pole: the round-off of the poles is far inside
/// it, a mode mistracked onto a neighbour far outside (the plus frame's drag poles at
/// −0.174 lie 2e−3 1/s from the attitude poles at −0.176).
pub const PATH_END_TOLERANCE: f64 = 1e-9;

/// The attitude poles of the closed loop agree with the roots of the axis's
/// characteristic cubic I s³ + K_d s² + K_p s + K_i, solved independently, when their
/// relative distance is below this: both are computed to round-off, far inside it,
/// while a gain or an inertia wrong in its fourth digit moves a root by about 1e−4
/// relative, far outside.
pub const ATTITUDE_POLE_TOLERANCE: f64 = 1e-9;

/// Steps of the parameter path from the plus to the cross frame in [`compare_frames`].
pub const PATH_STEPS: usize = 200;

/// Plus against cross: each plus pole paired with the cross pole it becomes when the
/// parameters move from the plus frame's to the cross frame's along a straight line
/// (inertia, drag and every other number of [`Params`]), tracking each pole by linear
/// prediction and nearest match over [`PATH_STEPS`] steps. Sorting both lists and
/// pairing by index would pair different modes where they cross (the plus frame's
/// drag poles at −0.174 lie among the attitude poles at −0.176).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameComparison {
    /// The plus frame's table.
    pub plus: PoleTable,
    /// The cross frame's table.
    pub cross: PoleTable,
    /// Pairs (index into plus.poles, index into cross.poles), in plus order.
    pub pairs: Vec<(usize, usize)>,
    /// The largest distance from a tracked pole at the path's end to its cross pole
    /// (round-off when the tracking succeeded), 1/s.
    pub path_error: f64,
}

pub(super) fn snap6(v: f64) -> f64 {
    // below half a unit of the 6th decimal: print 0, not −0.000000
    if v.abs() < 5e-7 { 0.0 } else { v }
}

/// The index in `candidates` of the nearest unused value to `target`.
pub(super) fn nearest_unused(
    target: Complex<f64>,
    candidates: &[Complex<f64>],
    used: &mut [bool],
) -> Option<usize> {
    let best = candidates
        .iter()
        .enumerate()
        .filter(|(j, _)| !used[*j])
        .min_by(|(_, a), (_, b)| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .map(|(j, _)| j);
    if let Some(j) = best {
        used[j] = true;
    }
    best
}

impl FrameComparison {
    /// Compares the plus and cross frames of `spec` (its frame and parameters are
    /// replaced by each frame's paper parameters).
    pub fn new(spec: &LinSpec) -> Result<Self> {
        let mut plus_spec = spec.clone();
        plus_spec.frame = Frame::Plus;
        plus_spec.params = Frame::Plus.paper_params();
        let mut cross_spec = spec.clone();
        cross_spec.frame = Frame::Cross;
        cross_spec.params = Frame::Cross.paper_params();
        let plus = pole_table(&plus_spec)?;
        let cross = pole_table(&cross_spec)?;
        if plus.poles.len() != cross.poles.len() {
            return Err(Error::invalid(
                "frames",
                format!("{} and {}", plus.poles.len(), cross.poles.len()),
                "pole tables to compare must have the same size",
            ));
        }
        let (pa, pb) = (plus_spec.params.spec(), cross_spec.params.spec());
        let mut track: Vec<Complex<f64>> = plus.poles.iter().map(|p| p.value()).collect();
        let mut previous = track.clone();
        for k in 1..=PATH_STEPS {
            let t = k as f64 / PATH_STEPS as f64;
            let mut step = plus_spec.clone();
            step.params = Params::new(pa.lerp(&pb, t))?;
            // the last step is the cross frame itself (geometry included)
            let now = if k == PATH_STEPS {
                cross.poles.iter().map(|p| p.value()).collect::<Vec<_>>()
            } else {
                poles(&linearise(&step)?.a)?
                    .iter()
                    .map(|p| p.value())
                    .collect()
            };
            let mut used = vec![false; now.len()];
            let mut next = track.clone();
            for (i, z) in track.iter().enumerate() {
                let predicted = z * 2.0 - previous[i];
                if let Some(j) = nearest_unused(predicted, &now, &mut used) {
                    next[i] = now[j];
                }
            }
            previous = track;
            track = next;
        }
        let targets: Vec<Complex<f64>> = cross.poles.iter().map(|p| p.value()).collect();
        let mut used = vec![false; targets.len()];
        let mut pairs = Vec::new();
        let mut path_error: f64 = 0.0;
        for (i, z) in track.iter().enumerate() {
            if let Some(j) = nearest_unused(*z, &targets, &mut used) {
                path_error = path_error.max((targets[j] - z).norm());
                pairs.push((i, j));
            }
        }
        Ok(FrameComparison {
            plus,
            cross,
            pairs,
            path_error,
        })
    }

    /// Fixed-precision plain text: plus λ, cross λ and cross − plus.
    pub fn render(&self) -> String {
        let mut s = format!(
            "{:>3} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n",
            "#", "plus Re", "plus Im", "cross Re", "cross Im", "Δ Re", "Δ Im"
        );
        for (k, (i, j)) in self.pairs.iter().enumerate() {
            let p = self.plus.poles[*i];
            let c = self.cross.poles[*j];
            let _ = writeln!(
                s,
                "{:>3} {:>12.6} {:>12.6} {:>12.6} {:>12.6} {:>12.6} {:>12.6}",
                k + 1,
                snap6(p.real),
                snap6(p.imag),
                snap6(c.real),
                snap6(c.imag),
                snap6(c.real - p.real),
                snap6(c.imag - p.imag)
            );
        }
        let _ = writeln!(
            s,
            "pairs by tracking along the parameter path ({PATH_STEPS} steps): end error {} {PATH_END_TOLERANCE:e} 1/s",
            if self.path_error <= PATH_END_TOLERANCE {
                "≤"
            } else {
                ">"
            }
        );
        s
    }
}

pub(super) fn complex6(re: f64, im: f64) -> String {
    let (re, im) = (snap6(re), snap6(im));
    if im == 0.0 {
        format!("{re:.6}")
    } else {
        format!(
            "{re:.6} {} {:.6}i",
            if im < 0.0 { "−" } else { "+" },
            im.abs()
        )
    }
}

impl FrameComparison {
    /// The comparison as a markdown table: λ, ω_n, ζ and τ per frame, and Δλ.
    pub fn render_markdown(&self) -> String {
        let mut s = String::from(
            "| # | plus λ (1/s) | plus ω_n (rad/s) | plus ζ | plus τ (s) | cross λ (1/s) | cross ω_n (rad/s) | cross ζ | cross τ (s) | Δλ = cross − plus |\n|---|---|---|---|---|---|---|---|---|---|\n",
        );
        let cell = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{:.6}", snap6(x)));
        for (k, (i, j)) in self.pairs.iter().enumerate() {
            let p = self.plus.poles[*i];
            let c = self.cross.poles[*j];
            let _ = writeln!(
                s,
                "| {} | {} | {:.6} | {} | {} | {} | {:.6} | {} | {} | {} |",
                k + 1,
                complex6(p.real, p.imag),
                p.natural_frequency,
                cell(p.damping),
                cell(p.time_constant),
                complex6(c.real, c.imag),
                c.natural_frequency,
                cell(c.damping),
                cell(c.time_constant),
                complex6(c.real - p.real, c.imag - p.imag)
            );
        }
        s
    }
}

/// Plus against cross at hover for `model` (paper parameters of each frame).
pub fn compare_frames(model: Model, closed_loop: bool) -> Result<FrameComparison> {
    let mut spec = LinSpec::new(Frame::Plus, model);
    spec.closed_loop = closed_loop;
    FrameComparison::new(&spec)
}

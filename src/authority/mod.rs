//! Control authority: the attainable moment set (AMS) of a frame at a collective
//! thrust, within its motor limits.
//!
//! # The set
//! With w = (Ω_1², …, Ω_n²) in the box [a, b]ⁿ (a = Ω²_min, b = Ω²_max) and
//! u = B w ([`crate::frame`]: u1 the collective, (u2, u3, u4) the roll, pitch and yaw
//! moments), the AMS at collective T is
//!
//! 𝓜(T) = { (u2, u3, u4) = B_m w : w ∈ [a, b]ⁿ, K_f Σ w_i = T },
//!
//! the image under the moment rows B_m of the slice of the box by a hyperplane. It is a
//! convex polytope; it is empty unless n K_f a ≤ T ≤ n K_f b, and a single point at
//! either end. Its vertices are images of vertices of the slice, and a slice vertex has
//! n − 1 rotors at a bound and one in between: it lies on an edge of the box. So
//! [`AttainableSet::slice_vertices`] enumerates them (n · 2ⁿ⁻¹ candidates) and
//! [`Polytope`] takes their convex hull (vertices, facets, volume) with the `chull`
//! crate.
//!
//! # Two measures along a direction
//! For a unit direction d of moment space:
//!
//! - the **support function** h(d) = max { d·m : m ∈ 𝓜(T) }, the other components
//!   free. It is max (B_mᵀ d)·w over the slice: a continuous knapsack, solved exactly by
//!   filling the rotors in decreasing order of their coefficient (B_mᵀ d)_i
//!   ([`AttainableSet::support`]);
//! - the **largest pure moment** p(d) = max { s : s d ∈ 𝓜(T) }, the other components
//!   zero. With e1, e2 an orthonormal basis of d⊥ it is the linear programme
//!   max (B_mᵀ d)·w subject to K_f Σ w = T, (B_mᵀ e1)·w = 0, (B_mᵀ e2)·w = 0, w in the box,
//!   solved exactly by enumerating its basic solutions (three free rotors, the others
//!   at a bound; [`AttainableSet::pure`]). It needs 0 ∈ 𝓜(T).
//!
//! Always p(d) ≤ h(d); they are equal where the support point along d has no other
//! component. The largest ball about 0 inside 𝓜(T) (the isotropic authority) has the
//! radius min_d h(d), reached at a facet normal: [`Polytope::inscribed_radius`].
//!
//! # Plus and cross along a body axis (closed forms)
//! Write w̄ = T / (4 K_f) (the mean Ω²), ρ = w̄ − a (room below), δ = b − a (the range)
//! and so δ − ρ = b − w̄ (room above). With the rotor table of [`crate::frame`]:
//!
//! - **plus, roll** u2 = L K_f (w4 − w2). The support fills w4 first, then the two
//!   rotors on the pitch axis, then w2: with the budget 4ρ above a,
//!   h = L K_f [min(4ρ, δ) − max(0, 4ρ − 3δ)] = L K_f min(4ρ, δ, 4(δ − ρ)).
//!   The pure roll needs w1 = w3 (no pitch) and w1 + w3 = w2 + w4 (no yaw), so
//!   w1 = w3 = w̄, w2 + w4 = 2w̄ and p = 2 L K_f min(ρ, δ − ρ).
//! - **cross, roll** u2 = (L K_f/√2)(w3 + w4 − w1 − w2). The support fills w3 and w4,
//!   then w1 and w2: h = (L K_f/√2) min(4ρ, 4(δ − ρ)) = 2√2 L K_f min(ρ, δ − ρ). The pure
//!   roll (no pitch: w1 + w4 = w2 + w3; no yaw: w1 + w3 = w2 + w4) forces w1 = w2 = t,
//!   w3 = w4 = 2w̄ − t, so p = (L K_f/√2) 4(w̄ − t) with t as small as the box allows:
//!   p = 2√2 L K_f min(ρ, δ − ρ) = h.
//! - Pitch is the same as roll for both frames (a quarter-turn of the layout), and
//!   **yaw** is the same for both: u4 = K_h (w1 + w3 − w2 − w4), h = p = 4 K_h min(ρ, δ − ρ).
//!
//! So the cross-to-plus ratio is **√2 for the pure moment at every collective**, but
//! for the support function it is 2√2 min(ρ, δ − ρ) / min(4ρ, δ, 4(δ − ρ)): √2 only at
//! the middle of the motor range (ρ = δ/2), falling linearly to 1/√2 at a quarter of the
//! range from either limit (ρ ≤ δ/4 or ρ ≥ 3δ/4), where the plus frame's one rotor on
//! the axis outreaches the cross frame's pair. At hover with Ω_min = 0 and
//! thrust-to-weight r (b = r w̄): ρ/δ = 1/r, so the ratio is √2 for r = 2 (the paper's
//! assumed limit), 2√2/r for 2 ≤ r ≤ 4, and 1/√2 for r ≥ 4. Along the diagonals the
//! roles swap (the frames differ by a 45° yaw).
//!
//! # Yaw against tilt
//! [`AttainableSet::yaw_range`] is the slice of 𝓜(T) at given roll and pitch moments:
//! the interval of yaw moments still attainable, again an exact enumeration (three
//! equalities). [`AttainableSet::tilt_reach`] is the largest roll-pitch moment along an
//! angle with yaw free, where that interval closes.

mod enumerate;
pub mod figures;
mod polytope;
mod summary;

pub use enumerate::FEASIBLE;
pub use polytope::{Facet, Polytope};
pub use summary::{AuthoritySummary, AxisAuthority, DirectionSample, SAMPLE_STEP_DEG};

use crate::error::{AuthorityFault, Error, Result, ensure_finite};
use crate::frame::{Frame, Geometry};
use crate::mixer::{Limits, Mixer};
use crate::params::{Params, UpperLimit};
use nalgebra::{Vector3, Vector4};

/// The largest rotor count handled: the enumerations cost n · 2ⁿ⁻¹ slice vertices and
/// C(n, 3) · 2ⁿ⁻³ basic solutions, 24 576 and 112 640 for 12 rotors.
pub const MAX_ROTORS: usize = 12;

/// The attainable moment set of one frame at one collective thrust.
#[derive(Debug, Clone, PartialEq)]
pub struct AttainableSet {
    frame: String,
    columns: Vec<Vector4<f64>>,
    limits: Limits,
    collective: f64,
    zero_inside: bool,
}

/// The maximiser of the support function along a direction.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportPoint {
    /// h(d), N·m.
    pub value: f64,
    /// The moment (u2, u3, u4) where it is reached, N·m.
    pub moment: Vector3<f64>,
    /// The rotors' Ω² there, rad²/s².
    pub w: Vec<f64>,
}

/// The yaw moments attainable with a given roll and pitch moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawRange {
    /// Smallest yaw moment, N·m.
    pub min: f64,
    /// Largest yaw moment, N·m.
    pub max: f64,
}

impl AttainableSet {
    /// The set of the frame of `mixer` (its B and its motor limits) at `collective`
    /// thrust, N.
    pub fn new<const R: usize>(
        frame: impl Into<String>,
        mixer: &Mixer<R>,
        collective: f64,
    ) -> Result<Self> {
        Self::with_limits(frame, mixer, mixer.limits(), collective)
    }

    /// The same with other motor limits (e.g. a range shrunk to a point).
    pub fn with_limits<const R: usize>(
        frame: impl Into<String>,
        mixer: &Mixer<R>,
        limits: Limits,
        collective: f64,
    ) -> Result<Self> {
        let frame = frame.into();
        let fault = |fault: AuthorityFault| Error::Authority {
            frame: frame.clone(),
            fault,
        };
        if R > MAX_ROTORS {
            return Err(fault(AuthorityFault::TooManyRotors {
                rotors: R,
                max: MAX_ROTORS,
            }));
        }
        if limits.w_max == f64::INFINITY {
            return Err(fault(AuthorityFault::Unbounded));
        }
        if !(limits.w_min.is_finite()
            && limits.w_max.is_finite()
            && limits.w_min >= 0.0
            && limits.w_min <= limits.w_max)
        {
            return Err(Error::invalid(
                "motor limits",
                format!("[{}, {}]", limits.w_min, limits.w_max),
                "Ω²_min and Ω²_max must be finite with 0 ≤ Ω²_min ≤ Ω²_max",
            ));
        }
        ensure_finite("collective", collective)?;
        let b = mixer.effectiveness();
        let columns: Vec<Vector4<f64>> = (0..R).map(|i| b.column(i).into_owned()).collect();
        let mut set = AttainableSet {
            frame: frame.clone(),
            columns,
            limits,
            collective,
            zero_inside: false,
        };
        let (min, max) = set.collective_range();
        if !(collective >= min && collective <= max) {
            return Err(fault(AuthorityFault::CollectiveOutside {
                collective,
                min,
                max,
            }));
        }
        set.zero_inside = set.attains(&Vector3::zeros());
        Ok(set)
    }

    /// The set of a geometry with `params` at `collective` (hover, m g, when `None`).
    pub fn of_geometry<const R: usize>(
        geometry: &Geometry<R>,
        params: &Params,
        collective: Option<f64>,
    ) -> Result<Self> {
        let mixer = Mixer::new(geometry, params)?;
        Self::new(
            geometry.name(),
            &mixer,
            collective.unwrap_or(params.weight()),
        )
    }

    /// The set of a preset frame with `params` at `collective` (hover when `None`).
    pub fn preset(frame: Frame, params: &Params, collective: Option<f64>) -> Result<Self> {
        let arm = params.arm_length;
        match frame.rotor_count() {
            4 => Self::of_geometry(&frame.geometry::<4>(arm)?, params, collective),
            6 => Self::of_geometry(&frame.geometry::<6>(arm)?, params, collective),
            8 => Self::of_geometry(&frame.geometry::<8>(arm)?, params, collective),
            n => Err(Error::internal(format!(
                "preset `{frame}` has {n} rotors, which no geometry size covers"
            ))),
        }
    }

    /// The set of a preset with the paper's parameters for its form, the upper motor
    /// limit `thrust_to_weight` when given (the paper's assumed 2 otherwise), at
    /// `collective` (hover when `None`): what `quadspec authority` takes.
    pub fn paper_preset(
        frame: Frame,
        thrust_to_weight: Option<UpperLimit>,
        collective: Option<f64>,
    ) -> Result<Self> {
        let mut params = frame.paper_params();
        if let Some(limit) = thrust_to_weight {
            params = params.with(|s| s.thrust_to_weight = limit)?;
        }
        Self::preset(frame, &params, collective)
    }

    /// The frame's name.
    pub fn frame(&self) -> &str {
        &self.frame
    }

    /// Number of rotors.
    pub fn rotors(&self) -> usize {
        self.columns.len()
    }

    /// The collective thrust T, N.
    pub fn collective(&self) -> f64 {
        self.collective
    }

    /// The motor limits on Ω².
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// [Σ K_f Ω²_min, Σ K_f Ω²_max], N: the collectives at which the set is non-empty.
    pub fn collective_range(&self) -> (f64, f64) {
        let t: f64 = self.thrust_row().iter().sum();
        (t * self.limits.w_min, t * self.limits.w_max)
    }

    /// True when the zero moment is attainable at this collective (always for the
    /// regular presets: every rotor at the mean).
    pub fn zero_inside(&self) -> bool {
        self.zero_inside
    }

    fn thrust_row(&self) -> Vec<f64> {
        self.columns.iter().map(|c| c[0]).collect()
    }

    /// (B_mᵀ d)_i: each rotor's moment per unit Ω² along `d`.
    fn moment_row(&self, d: &Vector3<f64>) -> Vec<f64> {
        self.columns
            .iter()
            .map(|c| d.dot(&Vector3::new(c[1], c[2], c[3])))
            .collect()
    }

    /// The moment B_m w of squared speeds `w`, N·m.
    pub fn moment(&self, w: &[f64]) -> Vector3<f64> {
        self.columns
            .iter()
            .zip(w)
            .map(|(c, wi)| Vector3::new(c[1], c[2], c[3]) * *wi)
            .sum()
    }

    /// `d` as a unit vector, or the typed error for a non-finite or zero direction.
    pub fn unit(&self, d: &Vector3<f64>) -> Result<Vector3<f64>> {
        let norm = d.norm();
        if d.iter().all(|v| v.is_finite()) && norm > 0.0 && norm.is_finite() {
            Ok(d / norm)
        } else {
            Err(Error::Authority {
                frame: self.frame.clone(),
                fault: AuthorityFault::Direction {
                    roll: d.x,
                    pitch: d.y,
                    yaw: d.z,
                },
            })
        }
    }

    /// The support function h(d) along `d` (normalised here), with its maximiser.
    pub fn support(&self, d: &Vector3<f64>) -> Result<SupportPoint> {
        let d = self.unit(d)?;
        let w = enumerate::knapsack(
            &self.moment_row(&d),
            &self.thrust_row(),
            self.collective,
            self.limits.w_min,
            self.limits.w_max,
        );
        let moment = self.moment(&w);
        Ok(SupportPoint {
            value: d.dot(&moment),
            moment,
            w,
        })
    }

    /// The vertices of the slice {w ∈ box : K_f Σ w = T}: every rotor but one at a
    /// bound, that one between them (duplicates kept).
    pub fn slice_vertices(&self) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        enumerate::basic_solutions(
            &[self.thrust_row()],
            &[self.collective],
            self.limits.w_min,
            self.limits.w_max,
            &mut |w| {
                out.push(w.to_vec());
                std::ops::ControlFlow::Continue(())
            },
        );
        out
    }

    /// True when the moment `m` is attainable at this collective: the system
    /// B w = (T, m) has a solution in the box (exact, by its basic solutions).
    pub fn attains(&self, m: &Vector3<f64>) -> bool {
        let rows: Vec<Vec<f64>> = (0..4)
            .map(|k| self.columns.iter().map(|c| c[k]).collect())
            .collect();
        enumerate::feasible(
            &rows,
            &[self.collective, m.x, m.y, m.z],
            self.limits.w_min,
            self.limits.w_max,
        )
    }

    fn zero_outside(&self) -> Error {
        Error::Authority {
            frame: self.frame.clone(),
            fault: AuthorityFault::ZeroMomentOutside {
                collective: self.collective,
            },
        }
    }

    /// The largest pure moment p(d) along `d` (normalised here): max s with s d̂ in the
    /// set, N·m. An error when the zero moment is not attainable.
    pub fn pure(&self, d: &Vector3<f64>) -> Result<f64> {
        let d = self.unit(d)?;
        if !self.zero_inside {
            return Err(self.zero_outside());
        }
        let (e1, e2) = complement(&d);
        let rows = vec![
            self.thrust_row(),
            self.moment_row(&e1),
            self.moment_row(&e2),
        ];
        let best = enumerate::maximise(
            &self.moment_row(&d),
            &rows,
            &[self.collective, 0.0, 0.0],
            self.limits.w_min,
            self.limits.w_max,
        );
        match best {
            // s = 0 is feasible, so the optimum is ≥ 0 but for the round-off of an
            // exact 0 (a set shrunk to a point).
            Some((s, _)) => Ok(s.max(0.0)),
            None => Err(Error::internal(
                "the pure-moment programme has no basic solution though 0 is attainable",
            )),
        }
    }

    /// The yaw moments attainable together with roll moment `roll` and pitch moment
    /// `pitch` (N·m); `None` when no yaw moment goes with them.
    pub fn yaw_range(&self, roll: f64, pitch: f64) -> Option<YawRange> {
        let rows = vec![
            self.thrust_row(),
            self.moment_row(&Vector3::x()),
            self.moment_row(&Vector3::y()),
        ];
        let rhs = [self.collective, roll, pitch];
        let (lo, hi) = (self.limits.w_min, self.limits.w_max);
        let max = enumerate::maximise(&self.moment_row(&Vector3::z()), &rows, &rhs, lo, hi)?.0;
        let min = -enumerate::maximise(&self.moment_row(&-Vector3::z()), &rows, &rhs, lo, hi)?.0;
        Some(YawRange { min, max })
    }

    /// The largest roll-pitch moment along the angle `alpha` from the roll axis
    /// (towards pitch), yaw free, N·m. An error when 0 is not attainable.
    pub fn tilt_reach(&self, alpha: f64) -> Result<f64> {
        ensure_finite("tilt angle", alpha)?;
        if !self.zero_inside {
            return Err(self.zero_outside());
        }
        let (s, c) = alpha.sin_cos();
        let rows = vec![
            self.thrust_row(),
            self.moment_row(&Vector3::new(-s, c, 0.0)),
        ];
        let best = enumerate::maximise(
            &self.moment_row(&Vector3::new(c, s, 0.0)),
            &rows,
            &[self.collective, 0.0],
            self.limits.w_min,
            self.limits.w_max,
        );
        match best {
            Some((v, _)) => Ok(v.max(0.0)),
            None => Err(Error::internal(
                "the tilt programme has no basic solution though 0 is attainable",
            )),
        }
    }

    /// The polytope: vertices, facets, volume.
    pub fn polytope(&self) -> Result<Polytope> {
        Polytope::of(self)
    }
}

/// An orthonormal basis (e1, e2) of the plane normal to the unit vector `d`.
fn complement(d: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let axis = if d.x.abs() <= d.y.abs() && d.x.abs() <= d.z.abs() {
        Vector3::x()
    } else if d.y.abs() <= d.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let e1 = d.cross(&axis).normalize();
    (e1, d.cross(&e1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(frame: Frame) -> AttainableSet {
        AttainableSet::preset(frame, &frame.paper_params(), None).unwrap()
    }

    #[test]
    fn paper_quads_follow_the_closed_forms_at_hover() {
        // Paper limits: Ω_min = 0, thrust-to-weight 2, so ρ = δ/2 and every measure
        // along a body axis is 2 L K_f ρ (plus, pure) or 2√2 L K_f ρ (cross).
        for frame in Frame::QUADS {
            let p = frame.paper_params();
            let s = set(frame);
            let rho = p.weight() / (4.0 * p.kf);
            let want = if frame == Frame::Cross {
                2.0 * std::f64::consts::SQRT_2
            } else {
                2.0
            } * p.arm_length
                * p.kf
                * rho;
            let h = s.support(&Vector3::x()).unwrap().value;
            let pure = s.pure(&Vector3::x()).unwrap();
            let plus_h = p.arm_length * p.kf * (4.0 * rho).min(2.0 * rho);
            let want_h = if frame == Frame::Cross { want } else { plus_h };
            assert!(
                (h - want_h).abs() < 1e-12 * want_h,
                "{frame}: {h} vs {want_h}"
            );
            assert!(
                (pure - want).abs() < 1e-9 * want,
                "{frame}: {pure} vs {want}"
            );
        }
    }

    #[test]
    fn bad_direction_and_collective_are_typed_errors() {
        let s = set(Frame::Plus);
        for d in [Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 1.0)] {
            let e = s.support(&d).unwrap_err();
            assert!(matches!(
                e,
                Error::Authority {
                    fault: AuthorityFault::Direction { .. },
                    ..
                }
            ));
            assert!(e.is_bad_input());
        }
        let p = Params::paper_plus();
        let e = AttainableSet::preset(Frame::Plus, &p, Some(3.0 * p.weight())).unwrap_err();
        assert!(e.to_string().contains("outside the range"), "{e}");
        assert!(e.is_bad_input());
    }

    #[test]
    fn yaw_range_closes_at_the_tilt_reach() {
        let s = set(Frame::Cross);
        let reach = s.tilt_reach(0.0).unwrap();
        let open = s.yaw_range(0.5 * reach, 0.0).unwrap();
        assert!(open.max > 0.0 && open.min < 0.0, "{open:?}");
        let shut = s.yaw_range(reach, 0.0).unwrap();
        assert!(shut.max - shut.min < 1e-6 * open.max, "{shut:?}");
        assert!(s.yaw_range(1.01 * reach, 0.0).is_none());
    }
}

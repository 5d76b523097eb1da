//! The mixer: from a wrench command u = (u1, u2, u3, u4) to squared rotor speeds, and
//! the motor limits.
//!
//! The mixer matrix is the Moore–Penrose pseudo-inverse B⁺ = Bᵀ (B Bᵀ)⁻¹ (computed
//! through the SVD of the row-scaled B) of the effectiveness matrix B of [`crate::frame`] (for four rotors, B⁻¹), so that
//! B · B⁺ = I: every wrench is delivered exactly while no limit is hit, and for more
//! than four rotors B⁺ u is the command of least Σ Ω_i⁴.
//!
//! Rank is judged on B with each row scaled to unit norm (its rows carry different
//! units: N, N·m, N·m, N·m): a frame whose scaled B has a condition number above
//! [`MAX_CONDITION`] (for example all rotors spinning one way, so that yaw is tied to
//! thrust) is rejected with a typed error.
//!
//! # Motor limits
//! With limits on, each Ω_i² is clipped to [Ω_min², Ω_max²], where Ω_max² comes from the
//! thrust-to-weight ratio: n K_f Ω_max² = ratio · m g (the assumption of [`crate::params`]). Clipping is never
//! silent: [`Mix`] carries the requested and the applied command, whether a limit was
//! active and by how much. With limits off the command is applied as it is, negative
//! values included: an idealised reversible rotor with Ω_i = sign(w_i) √|w_i|, so that
//! the wrench of the linear mixer is delivered exactly (this is what "no limits" means
//! in the audit).

use crate::error::{Error, LayoutFault, Result, WrenchAxis};
use crate::frame::Geometry;
use crate::params::{Params, UpperLimit};
use nalgebra::{Matrix4, SMatrix, SVector, Vector4};

/// Condition number of the row-scaled B above which a frame is rejected: a layout this
/// close to singular needs rotor commands 10⁸ times larger for one wrench axis than for
/// another, and an exactly singular B comes out of the SVD with a condition number
/// near 1/ε ≈ 4.5e15, far above it.
pub const MAX_CONDITION: f64 = 1e8;

/// Motor limits on Ω², rad²/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Ω_min².
    pub w_min: f64,
    /// Ω_max² (infinite when there is no upper limit).
    pub w_max: f64,
}

/// One mixer evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mix<const R: usize> {
    /// B⁺ u, before the limits.
    pub requested: SVector<f64, R>,
    /// What the motors are asked for, after the limits (equal to `requested` with
    /// limits off).
    pub applied: SVector<f64, R>,
    /// True when any rotor was clipped.
    pub saturated: bool,
    /// The largest |requested − applied| over the rotors, rad²/s².
    pub clipped: f64,
}

impl<const R: usize> Mix<R> {
    /// Commanded rotor speeds Ω_i = sign(w_i) √|w_i|, rad/s.
    pub fn speeds(&self) -> SVector<f64, R> {
        self.applied.map(signed_sqrt)
    }
}

/// sign(w) √|w|: the rotor speed whose signed square Ω|Ω| is w.
pub fn signed_sqrt(w: f64) -> f64 {
    w.signum() * w.abs().sqrt()
}

/// A frame's mixer with its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Mixer<const R: usize> {
    b: SMatrix<f64, 4, R>,
    m: SMatrix<f64, R, 4>,
    condition: f64,
    limits: Limits,
    hover: SVector<f64, R>,
}

impl<const R: usize> Mixer<R> {
    /// Builds B from the geometry and the parameters, inverts it and checks that the
    /// vehicle can hover inside its limits.
    ///
    /// ```
    /// use quadspec::{Frame, Mixer, Params};
    /// let p = Params::paper_cross();
    /// let mixer = Mixer::new(&Frame::Cross.geometry::<4>(p.arm_length)?, &p)?;
    /// // The hover speeds give the weight and no moment.
    /// let u = mixer.wrench(&mixer.hover());
    /// assert!((u[0] - p.weight()).abs() < 1e-9 * p.weight());
    /// assert!(u[1].abs() < 1e-9 && u[2].abs() < 1e-9 && u[3].abs() < 1e-9);
    /// # Ok::<(), quadspec::Error>(())
    /// ```
    pub fn new(geometry: &Geometry<R>, params: &Params) -> Result<Self> {
        let frame = geometry.name().to_string();
        let b = geometry.effectiveness(params.kf, params.kh);
        let bad = |fault: LayoutFault| Error::Layout {
            frame: frame.clone(),
            fault,
        };
        let mut scale = Matrix4::<f64>::zeros();
        for (k, axis) in WrenchAxis::ALL.into_iter().enumerate() {
            let norm = b.row(k).norm();
            if !norm.is_finite() {
                return Err(bad(LayoutFault::NonFiniteEffectiveness { axis, norm }));
            }
            if norm <= 0.0 {
                return Err(bad(LayoutFault::NoAuthority { axis }));
            }
            scale[(k, k)] = 1.0 / norm;
        }
        let spins = geometry.spin_signs();
        if spins.iter().all(|&s| s == spins[0]) {
            return Err(bad(LayoutFault::OneSpin {
                rotors: R,
                clockwise: spins[0] < 0.0,
            }));
        }
        if R < 4 {
            return Err(bad(LayoutFault::TooFewRotors { rotors: R }));
        }
        // Condition number and pseudo-inverse from the SVD of the row-scaled B. (Through
        // the Gram matrix B Bᵀ the condition number is squared, so that round-off alone
        // puts it near 1e8 = MAX_CONDITION for an exactly rank-deficient B, and such a
        // frame could be accepted with a meaningless mixer.)
        let bs = scale * b;
        let svd = nalgebra::DMatrix::from_column_slice(4, R, bs.as_slice()).svd(true, true);
        let (lo, hi) = (svd.singular_values.min(), svd.singular_values.max());
        let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
        if condition.is_nan() || condition > MAX_CONDITION {
            return Err(bad(LayoutFault::RankDeficient {
                condition,
                limit: MAX_CONDITION,
            }));
        }
        // With the condition number bounded, the pseudo-inverse exists: its only error
        // is a negative threshold.
        let pinv = svd
            .pseudo_inverse(0.0)
            .map_err(|e| Error::internal(format!("pseudo-inverse of the mixer: {e}")))?;
        let ms = SMatrix::<f64, R, 4>::from_column_slice(pinv.as_slice());
        // One Newton–Schulz step X ← X (2I − B X) removes the SVD's iteration error
        // (≈ 100 ε): the residual I − B X is then at the round-off of one product.
        let ms = ms + ms * (Matrix4::identity() - bs * ms);
        let m = ms * scale;
        let w_max = match params.thrust_to_weight {
            UpperLimit::ThrustToWeight(r) => r * params.weight() / (R as f64 * params.kf),
            UpperLimit::None => f64::INFINITY,
        };
        let limits = Limits {
            w_min: params.omega_min * params.omega_min,
            w_max,
        };
        let hover = m * Vector4::new(params.weight(), 0.0, 0.0, 0.0);
        for (i, &w) in hover.iter().enumerate() {
            if !(w.is_finite() && w >= 0.0 && w >= limits.w_min && w <= limits.w_max) {
                return Err(bad(LayoutFault::CannotHover {
                    rotor: i + 1,
                    w,
                    w_min: limits.w_min,
                    w_max: limits.w_max,
                }));
            }
        }
        Ok(Mixer {
            b,
            m,
            condition,
            limits,
            hover,
        })
    }

    /// The effectiveness matrix B (4 × R).
    pub fn effectiveness(&self) -> &SMatrix<f64, 4, R> {
        &self.b
    }

    /// The mixer matrix B⁺ (R × 4).
    pub fn matrix(&self) -> &SMatrix<f64, R, 4> {
        &self.m
    }

    /// Condition number of B with unit-norm rows.
    pub fn condition_number(&self) -> f64 {
        self.condition
    }

    /// The motor limits.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// Ω² at hover: B⁺ (m g, 0, 0, 0). For the regular presets every entry is
    /// m g / (n K_f).
    pub fn hover(&self) -> SVector<f64, R> {
        self.hover
    }

    /// The wrench B w of squared speeds w.
    pub fn wrench(&self, w: &SVector<f64, R>) -> Vector4<f64> {
        self.b * w
    }

    /// B⁺ u, clipped to the limits when `limits_on`.
    pub fn mix(&self, u: &Vector4<f64>, limits_on: bool) -> Mix<R> {
        self.limits.clip(self.m * u, limits_on)
    }
}

impl Limits {
    /// The squared speeds `requested` through these limits (`on`; unchanged when off),
    /// with the record of what was clipped: every command path (the PID's mixer, an
    /// input table, the printed mixer) clips here.
    pub fn clip<const R: usize>(&self, requested: SVector<f64, R>, on: bool) -> Mix<R> {
        if !on {
            return Mix {
                requested,
                applied: requested,
                saturated: false,
                clipped: 0.0,
            };
        }
        let applied = requested.map(|w| w.clamp(self.w_min, self.w_max));
        // The largest clipping, NaN when a requested speed is NaN (`amax` alone would
        // keep or skip a NaN by its position).
        let clipped = if requested.iter().any(|w| w.is_nan()) {
            f64::NAN
        } else {
            (requested - applied).amax()
        };
        Mix {
            requested,
            applied,
            saturated: clipped > 0.0,
            clipped,
        }
    }
}

/// The motors' response to the commanded speeds `commanded`: the actual speeds and
/// their rates. With a lag (τ_m > 0) the actual speeds are the state's `actual`, moving
/// as Ω̇ = (Ω_cmd − Ω) / τ_m; instantaneous motors (τ_m = 0) spin at the command. Every
/// loop (the PID's, replay's, the printed equations') takes its rotors from here.
pub fn motor_response<const R: usize>(
    tau_m: f64,
    actual: &SVector<f64, R>,
    commanded: &SVector<f64, R>,
) -> (SVector<f64, R>, SVector<f64, R>) {
    if tau_m > 0.0 {
        (*actual, (commanded - actual) / tau_m)
    } else {
        (*commanded, SVector::zeros())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{Frame, Rotor, Spin};

    #[test]
    fn quad_mixer_inverts_b() {
        for frame in Frame::QUADS {
            let p = frame.paper_params();
            let mx = Mixer::new(&frame.geometry::<4>(p.arm_length).unwrap(), &p).unwrap();
            let err = (mx.effectiveness() * mx.matrix() - Matrix4::identity()).amax();
            assert!(err < 1e-12, "{frame}: {err}");
            let w = SVector::<f64, 4>::new(1.0e5, 1.2e5, 1.4e5, 1.6e5);
            let back = mx.matrix() * mx.wrench(&w);
            assert!((back - w).amax() < 1e-12 * w.amax() * mx.condition_number());
        }
    }

    #[test]
    fn hover_is_uniform_for_regular_frames() {
        let p = Params::paper_plus();
        let mx = Mixer::new(&Frame::HexaX.geometry::<6>(p.arm_length).unwrap(), &p).unwrap();
        let want = p.weight() / (6.0 * p.kf);
        for w in mx.hover().iter() {
            assert!((w - want).abs() < 1e-9 * want);
        }
    }

    #[test]
    fn all_rotors_one_way_is_rank_deficient() {
        let p = Params::paper_plus();
        let cw = Spin::Clockwise;
        let r = |x, y| Rotor { x, y, spin: cw };
        let g = Geometry::new(
            "same-spin",
            [r(0.3, 0.0), r(0.0, -0.3), r(-0.3, 0.0), r(0.0, 0.3)],
        )
        .unwrap();
        let e = Mixer::new(&g, &p).unwrap_err();
        assert!(e.to_string().contains("rank-deficient"), "{e}");
    }

    #[test]
    fn adjacent_pairs_spinning_alike_are_rejected_at_every_heading() {
        // Spins (cw, cw, ccw, ccw) on a regular quad make the yaw row an affine function
        // of the positions: rank 3. Through the Gram matrix the condition number of this
        // exactly singular B came out near 1e8 from round-off, and some headings were
        // accepted (found by properties/mixer.rs::rank_deficient_layouts_are_rejected).
        let p = Params::paper_plus();
        let spins = [
            Spin::Clockwise,
            Spin::Clockwise,
            Spin::CounterClockwise,
            Spin::CounterClockwise,
        ];
        for k in 0..2000 {
            let heading = k as f64 * 0.00314;
            let rotors: [Rotor; 4] = std::array::from_fn(|i| {
                let a = heading - i as f64 * std::f64::consts::FRAC_PI_2;
                Rotor {
                    x: 0.3 * a.cos(),
                    y: 0.3 * a.sin(),
                    spin: spins[i],
                }
            });
            let g = Geometry::new("pairs", rotors).unwrap();
            assert!(Mixer::new(&g, &p).is_err(), "heading {heading} accepted");
        }
    }

    #[test]
    fn clipping_is_reported() {
        let p = Params::paper_plus();
        let mx = Mixer::new(&Frame::Plus.geometry::<4>(p.arm_length).unwrap(), &p).unwrap();
        let m = mx.mix(&Vector4::new(p.weight(), 10.0, 0.0, 0.0), true);
        assert!(m.saturated && m.clipped > 0.0);
        let free = mx.mix(&Vector4::new(p.weight(), 10.0, 0.0, 0.0), false);
        assert!(!free.saturated && free.applied == free.requested);
        // A NaN command is not clipped to a limit: it stays NaN, and so does the
        // clipping, whichever rotor it reaches first (the divergence check sees it).
        for k in 1..4 {
            let mut u = Vector4::new(p.weight(), 0.0, 0.0, 0.0);
            u[k] = f64::NAN;
            let m = mx.mix(&u, true);
            assert!(m.applied.iter().any(|w| w.is_nan()), "{k}");
            assert!(m.clipped.is_nan() && !m.saturated, "{k}: {}", m.clipped);
        }
    }

    #[test]
    fn signed_sqrt_keeps_the_sign() {
        assert_eq!(signed_sqrt(9.0), 3.0);
        assert_eq!(signed_sqrt(-4.0), -2.0);
        assert_eq!(signed_sqrt(0.0), 0.0);
    }

    #[test]
    fn limits_from_the_thrust_to_weight_ratio() {
        let p = Params::paper_plus()
            .with(|s| {
                s.omega_min = 100.0;
                s.thrust_to_weight = UpperLimit::ThrustToWeight(2.5);
            })
            .unwrap();
        let mx = Mixer::new(&Frame::Plus.geometry::<4>(p.arm_length).unwrap(), &p).unwrap();
        let l = mx.limits();
        assert_eq!(l.w_min, 100.0 * 100.0);
        assert!((l.w_max - 2.5 * p.weight() / (4.0 * p.kf)).abs() < 1e-9 * l.w_max);
        let free = Params::paper_plus()
            .with(|s| s.thrust_to_weight = UpperLimit::None)
            .unwrap();
        let mx = Mixer::new(&Frame::Plus.geometry::<4>(free.arm_length).unwrap(), &free).unwrap();
        assert_eq!(mx.limits().w_max, f64::INFINITY);
    }

    #[test]
    fn mix_inside_the_limits_is_exact_and_unsaturated() {
        let p = Params::paper_plus();
        let mx = Mixer::new(&Frame::Plus.geometry::<4>(p.arm_length).unwrap(), &p).unwrap();
        let u = Vector4::new(p.weight(), 0.01, -0.02, 0.003);
        let m = mx.mix(&u, true);
        assert_eq!(m.requested, mx.matrix() * u);
        assert_eq!(m.applied, m.requested);
        assert!(!m.saturated);
        assert_eq!(m.clipped, 0.0);
        assert_eq!(m.speeds(), m.applied.map(f64::sqrt));
        // The wrench of the applied command is the command (B B⁺ = I).
        assert!((mx.wrench(&m.applied) - u).amax() < 1e-12 * p.weight());
        // At hover the wrench is the weight alone.
        let h = mx.wrench(&mx.hover());
        assert!((h - Vector4::new(p.weight(), 0.0, 0.0, 0.0)).amax() < 1e-12 * p.weight());
    }

    #[test]
    fn clipping_amount_is_the_largest_excess() {
        let p = Params::paper_plus();
        let mx = Mixer::new(&Frame::Plus.geometry::<4>(p.arm_length).unwrap(), &p).unwrap();
        let m = mx.mix(&Vector4::new(p.weight(), 2.0, 0.0, 0.0), true);
        let want = m
            .requested
            .iter()
            .map(|w| (w - w.clamp(mx.limits().w_min, mx.limits().w_max)).abs())
            .fold(0.0, f64::max);
        assert!(m.saturated);
        assert_eq!(m.clipped, want);
        assert!(
            m.applied
                .iter()
                .all(|w| *w >= 0.0 && *w <= mx.limits().w_max)
        );
        // Without limits, negative Ω² are reversed rotors.
        let free = mx.mix(&Vector4::new(0.0, 2.0, 0.0, 0.0), false);
        assert!(free.applied.iter().any(|w| *w < 0.0));
        assert_eq!(free.speeds(), free.applied.map(signed_sqrt));
    }

    #[test]
    fn condition_number_of_row_scaled_b() {
        let p = Params::paper_plus();
        // The regular quads have orthogonal rows of B: condition 1.
        for frame in Frame::QUADS {
            let mx = Mixer::new(&frame.geometry::<4>(p.arm_length).unwrap(), &p).unwrap();
            assert!((mx.condition_number() - 1.0).abs() < 1e-12, "{frame}");
        }
        // An irregular layout: compare with the singular values of the scaled B.
        let r = |x, y, spin| Rotor { x, y, spin };
        let g = Geometry::new(
            "irregular",
            [
                r(0.4, 0.1, Spin::Clockwise),
                r(-0.2, -0.3, Spin::CounterClockwise),
                r(-0.3, 0.1, Spin::Clockwise),
                r(0.1, 0.35, Spin::CounterClockwise),
            ],
        )
        .unwrap();
        let mx = Mixer::new(&g, &p).unwrap();
        let b = g.effectiveness(p.kf, p.kh);
        let mut scaled = b;
        for k in 0..4 {
            let n = b.row(k).norm();
            scaled.row_mut(k).scale_mut(1.0 / n);
        }
        let sv = scaled.singular_values();
        let want = sv.max() / sv.min();
        assert!(want > 1.5, "{want}");
        assert!((mx.condition_number() - want).abs() < 1e-9 * want);
        assert!((mx.effectiveness() - b).amax() == 0.0);
        let err = (b * mx.matrix() - Matrix4::identity()).amax();
        assert!(err < 1e-12 * want, "{err}");
    }
}

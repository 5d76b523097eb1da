//! The numbers the claims need beyond the simulations, computed once from the
//! parameters and the mixers: the hover rotor speed, the mixer's yaw moment per unit
//! roll or pitch command, the roll and pitch authority at the motor limits, the first-
//! order sensitivity of Ω_r to a yaw command, and the damping of the translational
//! motion by the drag.

use crate::dynamics::{DragLaw, Model, ModelOptions};
use crate::error::Result;
use crate::frame::Frame;
use crate::linearise::{LinSpec, drag_jacobian, linearise};
use crate::mixer::Mixer;
use crate::params::Params;
use crate::scenario::{ScenarioKind, SimConfig, build};
use nalgebra::{DMatrix, Vector3, Vector4};
use serde::Serialize;

use super::setup::Vehicle;

/// What the mixer of one frame does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MixerFacts {
    /// The frame.
    pub frame: Frame,
    /// Yaw moment delivered per N·m of roll command, at hover, inside the limits.
    pub yaw_per_roll: f64,
    /// Yaw moment delivered per N·m of pitch command, at hover, inside the limits.
    pub yaw_per_pitch: f64,
    /// The largest pure roll moment from hover before a rotor reaches a limit
    /// (Ω² ∈ [0, Ω_max²], thrust-to-weight 2), N·m.
    pub roll_authority_nm: f64,
    /// The same for pitch, N·m.
    pub pitch_authority_nm: f64,
    /// ∂Ω_r/∂u4 at hover (the linearisation), rad/s per N·m.
    pub omega_r_per_yaw_moment: f64,
}

/// The attainable moment set of one frame at hover thrust within its motor limits
/// ([`crate::authority`]): both measures along the roll axis and along the diagonal
/// between roll and pitch, its volume and the largest moment ball it contains.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AuthorityFacts {
    /// The frame.
    pub frame: Frame,
    /// The largest pure roll moment (pitch and yaw zero), N·m.
    pub pure_roll_nm: f64,
    /// The largest pure moment along (e_x + e_y)/√2, N·m.
    pub pure_diagonal_nm: f64,
    /// The support function along the roll axis (the other components free), N·m.
    pub support_roll_nm: f64,
    /// The support function along (e_x + e_y)/√2, N·m.
    pub support_diagonal_nm: f64,
    /// The set's volume, N³·m³.
    pub volume_n3m3: f64,
    /// The radius of the largest moment ball about 0 inside the set, N·m.
    pub isotropic_radius_nm: f64,
}

/// The attainable moment set of `frame` with `params` at hover thrust.
fn authority_facts(frame: Frame, params: &Params) -> Result<AuthorityFacts> {
    let set = crate::authority::AttainableSet::preset(frame, params, None)?;
    let roll = Vector3::new(1.0, 0.0, 0.0);
    let diagonal = Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt();
    let poly = set.polytope()?;
    Ok(AuthorityFacts {
        frame,
        pure_roll_nm: set.pure(&roll)?,
        pure_diagonal_nm: set.pure(&diagonal)?,
        support_roll_nm: set.support(&roll)?.value,
        support_diagonal_nm: set.support(&diagonal)?.value,
        volume_n3m3: poly.volume_from_facets(),
        isotropic_radius_nm: poly.inscribed_radius().ok_or_else(|| {
            crate::error::Error::internal(format!(
                "the {frame} frame's hover moment set does not contain the zero moment"
            ))
        })?,
    })
}

/// The damping of the translational motion by the drag, one model and frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Damping {
    /// The model (its drag law).
    pub model: Model,
    /// The frame.
    pub frame: Frame,
    /// The flight speed of the trim, m/s.
    pub speed_m_s: f64,
    /// The eigenvalues of (1/m) ∂F_drag/∂v at the trim, 1/s, ascending.
    pub poles_per_s: [f64; 3],
}

impl Damping {
    /// The slowest translational pole (closest to zero), 1/s.
    pub fn slowest(&self) -> f64 {
        self.poles_per_s[2]
    }
}

/// The static facts of both frames.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Facts {
    /// Duration of the audit's runs, s.
    pub duration_s: f64,
    /// Hover rotor speed Ω_h (both frames), rad/s.
    pub omega_h: f64,
    /// Table 1's drag constants, plus frame (K_dx, K_dy, K_dz).
    pub drag_plus: [f64; 3],
    /// The cross frame's.
    pub drag_cross: [f64; 3],
    /// Table 2's inertias, plus frame.
    pub inertia_plus: [f64; 3],
    /// The cross frame's.
    pub inertia_cross: [f64; 3],
    /// The mixers, plus then cross.
    pub mixers: [MixerFacts; 2],
    /// The attainable moment sets of plus and cross at hover.
    pub authority: [AuthorityFacts; 2],
    /// Translational damping, per model (paper, reference) and frame (plus, cross).
    pub damping: Vec<Damping>,
}

impl Facts {
    /// Computes the facts; `speed` is the level-flight speed of the damping trim,
    /// `duration` the runs' duration.
    pub fn new(speed: f64, duration: f64) -> Result<Facts> {
        Facts::for_vehicle(&Vehicle::paper(), speed, duration)
    }

    /// The facts of `vehicle`'s parameters.
    pub fn for_vehicle(vehicle: &Vehicle, speed: f64, duration: f64) -> Result<Facts> {
        let (plus, cross) = (vehicle.plus, vehicle.cross);
        let mut damping = Vec::new();
        for model in Model::ALL {
            for frame in Frame::QUADS {
                damping.push(translational_damping(
                    model,
                    frame,
                    &vehicle.params(frame),
                    speed,
                )?);
            }
        }
        Ok(Facts {
            duration_s: duration,
            omega_h: (plus.weight() / (4.0 * plus.kf)).sqrt(),
            drag_plus: plus.drag,
            drag_cross: cross.drag,
            inertia_plus: plus.inertia,
            inertia_cross: cross.inertia,
            mixers: [
                mixer_facts(Frame::Plus, &plus)?,
                mixer_facts(Frame::Cross, &cross)?,
            ],
            authority: [
                authority_facts(Frame::Plus, &plus)?,
                authority_facts(Frame::Cross, &cross)?,
            ],
            damping,
        })
    }

    /// The mixer facts of `frame`.
    pub fn mixer(&self, frame: Frame) -> &MixerFacts {
        if frame == Frame::Plus {
            &self.mixers[0]
        } else {
            &self.mixers[1]
        }
    }

    /// The translational damping of `frame` under `model`.
    pub fn damping(&self, model: Model, frame: Frame) -> Option<&Damping> {
        self.damping
            .iter()
            .find(|d| d.model == model && d.frame == frame)
    }
}

/// The largest t ≥ 0 with B⁺(m g, t d) inside [0, Ω_max²] for every rotor.
fn authority(mixer: &Mixer<4>, weight: f64, direction: Vector4<f64>) -> f64 {
    let hover = mixer.matrix() * Vector4::new(weight, 0.0, 0.0, 0.0);
    let slope = mixer.matrix() * direction;
    let lim = mixer.limits();
    let (lo, hi) = (lim.w_min, lim.w_max);
    let mut t = f64::INFINITY;
    for i in 0..4 {
        if slope[i] > 0.0 {
            t = t.min((hi - hover[i]) / slope[i]);
        } else if slope[i] < 0.0 {
            t = t.min((lo - hover[i]) / slope[i]);
        }
    }
    t
}

fn mixer_facts(frame: Frame, params: &Params) -> Result<MixerFacts> {
    let params = *params;
    let g = frame.geometry::<4>(params.arm_length)?;
    let mixer = Mixer::new(&g, &params)?;
    let hover = Vector4::new(params.weight(), 0.0, 0.0, 0.0);
    let yaw_per = |u: Vector4<f64>| {
        let w = mixer.mix(&(hover + u), false).applied;
        mixer.wrench(&w)[3]
    };
    Ok(MixerFacts {
        frame,
        yaw_per_roll: yaw_per(Vector4::y()),
        yaw_per_pitch: yaw_per(Vector4::z()),
        roll_authority_nm: authority(&mixer, params.weight(), Vector4::y()),
        pitch_authority_nm: authority(&mixer, params.weight(), Vector4::z()),
        omega_r_per_yaw_moment: {
            let mut spec = LinSpec::new(frame, Model::Paper);
            spec.params = params;
            spec.outputs = vec!["omega_r".into()];
            linearise(&spec)?.d[(0, 3)]
        },
    })
}

/// The eigenvalues of (1/m) ∂F_drag/∂v at the level-flight trim of `frame` at
/// `speed` along body x: for the paper model's linear world drag −K_d/m per axis; for
/// the reference model's quadratic body drag −(K_d/m)(‖v‖ I + v vᵀ/‖v‖) in the body
/// axes of the trim (zero at rest: a quadratic law has no damping at zero speed).
fn translational_damping(
    model: Model,
    frame: Frame,
    params: &Params,
    speed: f64,
) -> Result<Damping> {
    let mut cfg = SimConfig::new(frame, model, ScenarioKind::Forward);
    cfg.params = *params;
    cfg.speed = speed;
    let (sys, x0) = build::<4>(&cfg)?;
    let plant = sys.plant();
    let p = plant.params();
    let kd = Vector3::from(p.drag);
    let opts: ModelOptions = *plant.options();
    let v = match model {
        Model::Paper => x0.velocity,
        Model::Reference => {
            crate::dynamics::rotation_from_euler(&plant.euler(&x0)).transpose() * x0.velocity
        }
    };
    let law = match model {
        Model::Paper => DragLaw::Linear,
        Model::Reference => opts.drag,
    };
    let j = drag_jacobian(law, &kd, &v) / p.mass;
    // The crate's eigen-decomposition, not nalgebra's `complex_eigenvalues`: that one
    // iterates without a cap and never returns on a non-finite matrix, where this one
    // refuses it with a typed error.
    let j = DMatrix::from_column_slice(3, 3, j.as_slice());
    let mut ev: Vec<f64> = crate::eigen::eigen(&j)?
        .values
        .iter()
        .map(|z| z.re)
        .collect();
    ev.sort_by(f64::total_cmp);
    Ok(Damping {
        model,
        frame,
        speed_m_s: speed,
        poles_per_s: [ev[0], ev[1], ev[2]],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_cross_frame_has_root_two_the_roll_authority_and_neither_mixer_yaws() {
        let f = Facts::new(5.0, 10.0).expect("facts");
        let (p, x) = (f.mixer(Frame::Plus), f.mixer(Frame::Cross));
        assert_relative_eq!(
            x.roll_authority_nm / p.roll_authority_nm,
            2f64.sqrt(),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            x.pitch_authority_nm / p.pitch_authority_nm,
            2f64.sqrt(),
            max_relative = 1e-12
        );
        for m in &f.mixers {
            assert!(m.yaw_per_roll.abs() < 1e-12 && m.yaw_per_pitch.abs() < 1e-12);
        }
    }

    /// Linear drag: −K_d/m exactly; quadratic drag at speed V along body x: −2 K_dx V/m
    /// along the flight and −K_d V/m across it (to the trim's small pitch).
    #[test]
    fn damping_is_minus_kd_over_m_for_linear_drag() {
        let f = Facts::new(5.0, 10.0).expect("facts");
        let d = f.damping(Model::Paper, Frame::Plus).expect("paper plus");
        let p = Params::paper_plus();
        assert_relative_eq!(d.slowest(), -p.drag[0] / p.mass, max_relative = 1e-12);
        let r = f
            .damping(Model::Reference, Frame::Cross)
            .expect("reference cross");
        let c = Params::paper_cross();
        // The trim pitches the body, so v_B lies in the body x–z plane and e_y is an
        // eigenvector of −K (‖v‖ I + v vᵀ/‖v‖): eigenvalue −K_dy ‖v‖, the slowest, since
        // the x–z block is at least min(K_dx, K_dz) ‖v‖ in magnitude.
        assert_relative_eq!(r.slowest(), -c.drag[1] * 5.0 / c.mass, max_relative = 1e-9);
        assert!(r.poles_per_s.iter().all(|&p| p < 0.0));
    }
}

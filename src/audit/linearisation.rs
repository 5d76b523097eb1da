//! The linearisation at hover, for the report: the closed-loop poles of both frames
//! paired by continuation in the parameters, the controllability and observability
//! ranks, and the first-order sensitivity of Ω_r to the moment commands.

use crate::dynamics::Model;
use crate::error::Result;
use crate::frame::Frame;
use crate::linearise::{compare_frames, omega_r_sensitivity};
use serde::Serialize;

/// One pair of poles, plus and cross.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolePair {
    /// The plus frame's pole (re, im), 1/s.
    pub plus: [f64; 2],
    /// The cross frame's pole paired with it, 1/s.
    pub cross: [f64; 2],
}

/// The hover comparison of one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelPoles {
    /// The model.
    pub model: Model,
    /// The closed-loop poles (Table 3's PID, derivative on measurement), paired.
    pub pairs: Vec<PolePair>,
    /// Controllable and observable ranks of each frame's closed loop, with the state
    /// count: (frame, controllable, observable, states).
    pub ranks: Vec<(Frame, usize, usize, usize)>,
}

/// ∂Ω_r/∂(u2, u3, u4) at hover of one frame, rad/s per N·m.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OmegaRSensitivity {
    /// The frame.
    pub frame: Frame,
    /// (roll, pitch, yaw).
    pub per_moment: [f64; 3],
}

/// The section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearisationSection {
    /// Per model.
    pub models: Vec<ModelPoles>,
    /// Per frame.
    pub omega_r_sensitivity: Vec<OmegaRSensitivity>,
    /// The largest |Δλ| between paired poles over both models, 1/s.
    pub largest_pole_difference: f64,
}

/// Entries below this are round-off of an exact zero (the sensitivities are about
/// 1e3 rad/(s·N·m) where they are not zero).
const ZERO_SENSITIVITY: f64 = 1e-9;

/// Computes the section.
pub fn linearisation_section() -> Result<LinearisationSection> {
    let mut models = Vec::new();
    let mut largest: f64 = 0.0;
    for model in Model::ALL {
        let cmp = compare_frames(model, true)?;
        let mut pairs = Vec::new();
        for &(i, j) in &cmp.pairs {
            let (a, b) = (&cmp.plus.poles[i], &cmp.cross.poles[j]);
            largest = largest.max((b.real - a.real).hypot(b.imag - a.imag));
            pairs.push(PolePair {
                plus: [a.real, a.imag],
                cross: [b.real, b.imag],
            });
        }
        let ranks = [(Frame::Plus, &cmp.plus), (Frame::Cross, &cmp.cross)]
            .into_iter()
            .map(|(f, t)| {
                (
                    f,
                    t.controllability.rank,
                    t.observability.rank,
                    t.controllability.states,
                )
            })
            .collect();
        models.push(ModelPoles {
            model,
            pairs,
            ranks,
        });
    }
    let mut sens = Vec::new();
    for frame in Frame::QUADS {
        let d = omega_r_sensitivity(frame)?;
        sens.push(OmegaRSensitivity {
            frame,
            per_moment: d.map(|v| if v.abs() < ZERO_SENSITIVITY { 0.0 } else { v }),
        });
    }
    Ok(LinearisationSection {
        models,
        omega_r_sensitivity: sens,
        largest_pole_difference: largest,
    })
}

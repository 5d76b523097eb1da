//! Checks the first misprint list missed, as typed results: Eq 37's implied drag
//! coefficients, Table 2 against a 45° turn, the Results text's figure references, the
//! axes the text names for each moment, the terms Eq 38 drops from Eq 4, and the words
//! "small" and "absent" for the cross frame's residual speed.
//!
//! Each is a pure function of its data (so that a hand-built counter-example can make
//! it fail) plus the paper's data, quoted.

use super::{
    AIR_DENSITY, BLUFF_BODY_CD_RANGE, BLUFF_BODY_CD_SOURCE, PaperInputs, TABLE2_ROUNDING,
    residual_rotor_speed,
};
use crate::frame::Frame;
use crate::paper::Quote;
use crate::paper::quotes::{self, captions, citations};
use crate::params::Gains;
use nalgebra::Vector4;
use serde::Serialize;

fn frame_name<S: serde::Serializer>(f: &Frame, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(f.name())
}

// ---------------------------------------------------------------------------
// Eq 37: drag coefficients
// ---------------------------------------------------------------------------

/// One frame's drag coefficient implied by Eq 37.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ImpliedDrag {
    /// The frame.
    #[serde(serialize_with = "frame_name")]
    pub frame: Frame,
    /// Table 1's horizontal K_d, kg/m.
    pub kd: f64,
    /// The Results text's effective area, m².
    pub area_m2: f64,
    /// C_D = 2 K_d/(ρ A).
    pub cd: f64,
    /// C_D over the top of the bluff-body range.
    pub times_bluff_body_max: f64,
}

/// Eq 37, K_d = ½ ρ C_D A, solved for C_D with Table 1's K_d and the text's areas.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DragCoefficients {
    /// ρ, kg/m³.
    pub air_density: f64,
    /// Range of bluff bodies ([`BLUFF_BODY_CD_RANGE`]).
    pub bluff_body_range: [f64; 2],
    /// Its source.
    pub source: &'static str,
    /// Per frame.
    pub frames: Vec<ImpliedDrag>,
    /// Whether every implied C_D lies inside the range.
    pub all_inside: bool,
}

/// C_D = 2 K_d/(ρ A) for each (frame, K_d, A), against the bluff-body range.
pub fn drag_coefficients(air_density: f64, cases: &[(Frame, f64, f64)]) -> DragCoefficients {
    let frames: Vec<ImpliedDrag> = cases
        .iter()
        .map(|&(frame, kd, area_m2)| {
            let cd = 2.0 * kd / (air_density * area_m2);
            ImpliedDrag {
                frame,
                kd,
                area_m2,
                cd,
                times_bluff_body_max: cd / BLUFF_BODY_CD_RANGE[1],
            }
        })
        .collect();
    let all_inside = frames
        .iter()
        .all(|f| (BLUFF_BODY_CD_RANGE[0]..=BLUFF_BODY_CD_RANGE[1]).contains(&f.cd));
    DragCoefficients {
        air_density,
        bluff_body_range: BLUFF_BODY_CD_RANGE,
        source: BLUFF_BODY_CD_SOURCE,
        frames,
        all_inside,
    }
}

// ---------------------------------------------------------------------------
// Table 2 against a 45° turn
// ---------------------------------------------------------------------------

/// Table 2 against "the same frame" turned by 45° about z: I_x + I_y and I_z must not
/// change, and a frame with 4-fold symmetry has I_x = I_y.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InertiaInvariance {
    /// Plus (I_x, I_y, I_z), kg·m².
    pub plus: [f64; 3],
    /// Cross (I_x, I_y, I_z), kg·m².
    pub cross: [f64; 3],
    /// I_x + I_y of the plus frame.
    pub planar_sum_plus: f64,
    /// I_x + I_y of the cross frame.
    pub planar_sum_cross: f64,
    /// Plus minus cross I_x + I_y.
    pub planar_sum_difference: f64,
    /// The same relative to the cross frame's sum.
    pub planar_sum_relative: f64,
    /// Plus minus cross I_z.
    pub iz_difference: f64,
    /// I_x − I_y, plus and cross.
    pub asymmetry: [f64; 2],
    /// The largest difference of two sums that rounding to the printed digits explains
    /// (4 × [`TABLE2_ROUNDING`]); for one difference of entries, half of it.
    pub rounding_bound: f64,
    /// Whether both invariants hold within rounding.
    pub invariant: bool,
    /// Whether each frame has I_x = I_y within rounding (plus, cross).
    pub symmetric: [bool; 2],
}

/// Compares the two frames' inertias (`plus`, `cross`, each (I_x, I_y, I_z)).
pub fn inertia_invariance(plus: [f64; 3], cross: [f64; 3]) -> InertiaInvariance {
    let sum = |i: [f64; 3]| i[0] + i[1];
    let bound = 4.0 * TABLE2_ROUNDING;
    let d_sum = sum(plus) - sum(cross);
    let d_z = plus[2] - cross[2];
    // Each margin adds a round-off allowance of the printed digits' size.
    let within = |x: f64, b: f64| x.abs() <= b * (1.0 + 1e-9);
    InertiaInvariance {
        plus,
        cross,
        planar_sum_plus: sum(plus),
        planar_sum_cross: sum(cross),
        planar_sum_difference: d_sum,
        planar_sum_relative: d_sum / sum(cross),
        iz_difference: d_z,
        asymmetry: [plus[0] - plus[1], cross[0] - cross[1]],
        rounding_bound: bound,
        invariant: within(d_sum, bound) && within(d_z, bound / 2.0),
        symmetric: [
            within(plus[0] - plus[1], bound / 2.0),
            within(cross[0] - cross[1], bound / 2.0),
        ],
    }
}

// ---------------------------------------------------------------------------
// Figure references
// ---------------------------------------------------------------------------

/// An attitude motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// Rolling.
    Roll,
    /// Pitching.
    Pitch,
    /// Yawing.
    Yaw,
}

/// What a figure shows, read from its caption.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Shows {
    /// The two layouts and the coordinate frames.
    Layouts,
    /// Flow trajectories around both frames.
    FlowTrajectories,
    /// The Simulink model that computes the power.
    PowerModel,
    /// One frame's attitude response to one motion.
    Response {
        /// The frame.
        #[serde(serialize_with = "frame_name")]
        frame: Frame,
        /// The motion.
        motion: Motion,
    },
    /// The predicted power of both frames.
    Power,
}

/// What a citing sentence needs a figure to show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Need {
    /// The layouts.
    Layouts,
    /// The flow.
    FlowTrajectories,
    /// The power model.
    PowerModel,
    /// The power.
    Power,
    /// An attitude response of this frame (any if `None`) to this motion (any if
    /// `None`).
    Response {
        /// Plus, cross or either.
        #[serde(serialize_with = "opt_frame_name")]
        frame: Option<Frame>,
        /// The motion, or any.
        motion: Option<Motion>,
    },
}

fn opt_frame_name<S: serde::Serializer>(f: &Option<Frame>, s: S) -> Result<S::Ok, S::Error> {
    match f {
        Some(f) => s.serialize_str(f.name()),
        None => s.serialize_str("any"),
    }
}

impl Need {
    /// The need in words ("an attitude response of the cross frame").
    pub fn describe(self) -> String {
        match self {
            Need::Layouts => "the layouts".into(),
            Need::FlowTrajectories => "the flow trajectories".into(),
            Need::PowerModel => "the power model".into(),
            Need::Power => "the power".into(),
            Need::Response { frame, motion } => format!(
                "a{} response of {}",
                motion.map_or(String::new(), |m| format!(" {m:?}").to_lowercase()),
                frame.map_or("either frame".to_string(), |f| format!("the {f} frame"))
            ),
        }
    }

    /// Whether a figure showing `shows` meets the need.
    pub fn met_by(self, shows: Shows) -> bool {
        match (self, shows) {
            (Need::Layouts, Shows::Layouts)
            | (Need::FlowTrajectories, Shows::FlowTrajectories)
            | (Need::PowerModel, Shows::PowerModel)
            | (Need::Power, Shows::Power) => true,
            (
                Need::Response { frame, motion },
                Shows::Response {
                    frame: f,
                    motion: m,
                },
            ) => frame.is_none_or(|x| x == f) && motion.is_none_or(|x| x == m),
            _ => false,
        }
    }
}

/// A figure caption.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Caption {
    /// The figure number.
    pub figure: u8,
    /// What it shows.
    pub shows: Shows,
    /// The caption.
    pub quote: Quote,
}

/// A sentence citing figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Citation {
    /// The sentence.
    pub quote: Quote,
    /// The figures it cites.
    pub cited: Vec<u8>,
    /// Each cited figure must meet one of these.
    pub each: Vec<Need>,
    /// Each of these must be met by some cited figure.
    pub together: Vec<Need>,
}

/// One citation checked against the captions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CitationCheck {
    /// The citation.
    pub citation: Citation,
    /// Cited figures that meet none of `each` (or have no caption).
    pub wrong_figures: Vec<u8>,
    /// Needs of `together` that no cited figure meets.
    pub unmet: Vec<Need>,
    /// Whether the citation points at the right figures.
    pub right: bool,
}

/// The figure references checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureReferences {
    /// Per citation.
    pub citations: Vec<CitationCheck>,
    /// Citations that point at a wrong figure.
    pub wrong: usize,
}

/// Checks each citation's figures against the captions.
pub fn check_citations(captions: &[Caption], citations: &[Citation]) -> FigureReferences {
    let shows = |n: u8| captions.iter().find(|c| c.figure == n).map(|c| c.shows);
    let checks: Vec<CitationCheck> = citations
        .iter()
        .map(|c| {
            let wrong_figures: Vec<u8> = c
                .cited
                .iter()
                .copied()
                .filter(|&n| shows(n).is_none_or(|s| !c.each.iter().any(|need| need.met_by(s))))
                .collect();
            let unmet: Vec<Need> = c
                .together
                .iter()
                .copied()
                .filter(|need| {
                    !c.cited
                        .iter()
                        .any(|&n| shows(n).is_some_and(|s| need.met_by(s)))
                })
                .collect();
            CitationCheck {
                right: wrong_figures.is_empty() && unmet.is_empty(),
                citation: c.clone(),
                wrong_figures,
                unmet,
            }
        })
        .collect();
    FigureReferences {
        wrong: checks.iter().filter(|c| !c.right).count(),
        citations: checks,
    }
}

/// The captions of the figures the Results text cites.
pub fn paper_captions() -> Vec<Caption> {
    let response = |figure, frame, motion, quote| Caption {
        figure,
        shows: Shows::Response { frame, motion },
        quote,
    };
    let (plus, cross) = (Frame::Plus, Frame::Cross);
    vec![
        Caption {
            figure: 2,
            shows: Shows::Layouts,
            quote: captions::FIG2,
        },
        Caption {
            figure: 7,
            shows: Shows::FlowTrajectories,
            quote: captions::FIG7,
        },
        Caption {
            figure: 10,
            shows: Shows::PowerModel,
            quote: captions::FIG10,
        },
        response(11, plus, Motion::Pitch, captions::FIG11),
        response(12, plus, Motion::Roll, captions::FIG12),
        response(13, plus, Motion::Yaw, captions::FIG13),
        response(14, cross, Motion::Pitch, captions::FIG14),
        response(15, cross, Motion::Roll, captions::FIG15),
        response(16, cross, Motion::Yaw, captions::FIG16),
        Caption {
            figure: 17,
            shows: Shows::Power,
            quote: captions::FIG17,
        },
    ]
}

/// The Results text's citations, with what each sentence needs.
pub fn results_citations() -> Vec<Citation> {
    let any_response = |frame| Need::Response {
        frame,
        motion: None,
    };
    let plus_pitch = Need::Response {
        frame: Some(Frame::Plus),
        motion: Some(Motion::Pitch),
    };
    let cite = |quote, cited: &[u8], each: &[Need], together: &[Need]| Citation {
        quote,
        cited: cited.to_vec(),
        each: each.to_vec(),
        together: together.to_vec(),
    };
    vec![
        cite(citations::FLOW, &[7], &[Need::FlowTrajectories], &[]),
        cite(
            crate::paper::quotes::conventions::PLUS_ROLL_RECIPE,
            &[2],
            &[Need::Layouts],
            &[],
        ),
        cite(citations::CROSS_LAYOUT, &[2], &[Need::Layouts], &[]),
        cite(
            citations::PLUS_PITCHING,
            &[10, 11],
            &[plus_pitch],
            &[plus_pitch],
        ),
        cite(
            citations::OMEGA_R_COMPARISON,
            &[12, 13],
            &[any_response(None)],
            &[
                any_response(Some(Frame::Plus)),
                any_response(Some(Frame::Cross)),
            ],
        ),
        cite(citations::POWER_SAME, &[14, 15, 16], &[Need::Power], &[]),
        cite(quotes::HOVER_180_W, &[17], &[Need::Power], &[]),
    ]
}

// ---------------------------------------------------------------------------
// Axis names
// ---------------------------------------------------------------------------

/// A body axis named by the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum BodyAxis {
    /// X, out of the nose.
    X,
    /// Y, out of the left side.
    Y,
    /// Z, out of the top.
    Z,
}

impl Motion {
    /// The axis of the motion with the paper's axes (X out of the nose, Y out of the left
    /// side, Z up): roll about the nose axis, pitch about the lateral one, yaw about Z.
    pub fn axis(self) -> BodyAxis {
        match self {
            Motion::Roll => BodyAxis::X,
            Motion::Pitch => BodyAxis::Y,
            Motion::Yaw => BodyAxis::Z,
        }
    }
}

/// A sentence naming the axis of a moment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisNaming {
    /// The frame's section.
    #[serde(serialize_with = "frame_name")]
    pub frame: Frame,
    /// The moment.
    pub motion: Motion,
    /// The axis the sentence names.
    pub named: BodyAxis,
    /// The sentence.
    pub quote: Quote,
}

/// The axis namings checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisNames {
    /// Every naming.
    pub namings: Vec<AxisNaming>,
    /// Those naming an axis that is not the motion's.
    pub wrong: Vec<AxisNaming>,
    /// The body-axis sentence the motions' axes follow from.
    pub axes: Quote,
}

/// Checks each naming against [`Motion::axis`].
pub fn axis_names(namings: &[AxisNaming]) -> AxisNames {
    AxisNames {
        wrong: namings
            .iter()
            .filter(|n| n.named != n.motion.axis())
            .cloned()
            .collect(),
        namings: namings.to_vec(),
        axes: quotes::BODY_AXES,
    }
}

/// The paper's sentences naming the axes of its moments (sections 3 and the plus
/// section).
pub fn paper_axis_namings() -> Vec<AxisNaming> {
    let n = |frame, motion, named, quote| AxisNaming {
        frame,
        motion,
        named,
        quote,
    };
    use BodyAxis::{X, Y, Z};
    use Motion::{Pitch, Roll, Yaw};
    vec![
        n(Frame::Cross, Roll, X, quotes::CROSS_ROLL_AXIS),
        n(Frame::Cross, Pitch, X, quotes::CROSS_PITCH_AXIS),
        n(Frame::Cross, Yaw, Z, quotes::CROSS_YAW_AXIS),
        n(Frame::Plus, Roll, X, quotes::PLUS_ROLL_AXIS),
        n(Frame::Plus, Pitch, Y, quotes::PLUS_PITCH_AXIS),
        n(Frame::Plus, Yaw, Z, quotes::PLUS_YAW_AXIS),
    ]
}

// ---------------------------------------------------------------------------
// Eq 4 against its substitution, Eq 38
// ---------------------------------------------------------------------------

/// A term of the angular balance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TermKind {
    /// J ω̇ (or as printed).
    Inertial,
    /// ω × J ω.
    RigidGyroscopic,
    /// The rotors' gyroscopic or reaction term (M_G).
    Rotor,
    /// The applied moments (M_B).
    Applied,
    /// The aerodynamic drag moment (M_d).
    DragMoment,
    /// A term with no counterpart (Eq 38's "+ [p q r]").
    Stray,
}

/// Eq 4's terms: J W, W × J W, M_G, M_B, M_d.
pub const EQ4_TERMS: [TermKind; 5] = [
    TermKind::Inertial,
    TermKind::RigidGyroscopic,
    TermKind::Rotor,
    TermKind::Applied,
    TermKind::DragMoment,
];

/// Eq 38's terms as printed: J (φ̈, θ̈, ψ̈, ψ̈), ω × J ω, [p q r], (0, 0, J_r Ω),
/// (l u2, l u3, u1).
pub const EQ38_TERMS: [TermKind; 5] = [
    TermKind::Inertial,
    TermKind::RigidGyroscopic,
    TermKind::Stray,
    TermKind::Rotor,
    TermKind::Applied,
];

/// The kinds of `general` that `substituted` has none of.
pub fn substituted_terms_missing(general: &[TermKind], substituted: &[TermKind]) -> Vec<TermKind> {
    general
        .iter()
        .copied()
        .filter(|k| !substituted.contains(k))
        .collect()
}

// ---------------------------------------------------------------------------
// Ω_r: "small" and "absent"
// ---------------------------------------------------------------------------

/// Ω_r of one frame for one command.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResidualSpeedCase {
    /// The frame.
    #[serde(serialize_with = "frame_name")]
    pub frame: Frame,
    /// The command's motion.
    pub motion: Motion,
    /// The moment commanded, N·m (Table 3's proportional gain times 45°).
    pub moment: f64,
    /// Ω_r = −Ω1 + Ω2 − Ω3 + Ω4 of the mixed rotor speeds, rad/s (0 at hover).
    pub omega_r: f64,
}

/// The cross frame's residual speed against the words "small" (abstract) and "absent"
/// (conclusion).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResidualSpeedWording {
    /// The abstract's, the Results text's and the conclusion's words.
    pub quotes: Vec<Quote>,
    /// The first command of each 45° step (hover collective plus K_p × 45°), each frame.
    pub cases: Vec<ResidualSpeedCase>,
    /// The cross frame's largest |Ω_r| over the three steps, rad/s.
    pub cross_largest: f64,
    /// The plus frame's largest |Ω_r| over the roll and pitch steps, rad/s.
    pub plus_tilt_largest: f64,
}

/// Ω_r of the rotor speeds that deliver hover thrust plus `moment` on `motion`, from the
/// effectiveness matrix `b`; `None` when b is singular or a rotor would need Ω² < 0.
fn residual_for(
    b: &nalgebra::Matrix4<f64>,
    weight: f64,
    motion: Motion,
    moment: f64,
) -> Option<f64> {
    let mut u = Vector4::new(weight, 0.0, 0.0, 0.0);
    u[match motion {
        Motion::Roll => 1,
        Motion::Pitch => 2,
        Motion::Yaw => 3,
    }] = moment;
    let w = b.try_inverse()? * u;
    w.iter()
        .all(|&x| x >= 0.0)
        .then(|| residual_rotor_speed(&w.map(f64::sqrt)))
}

/// The residual speeds of the paper's 45° steps at their first instant, both frames.
pub fn residual_speed_wording(inputs: &PaperInputs) -> ResidualSpeedWording {
    let weight = inputs.mass * inputs.gravity;
    let step = std::f64::consts::FRAC_PI_4;
    let mut cases = Vec::new();
    for (frame, b) in [
        (Frame::Plus, &inputs.b_plus),
        (Frame::Cross, &inputs.b_cross),
    ] {
        for motion in [Motion::Roll, Motion::Pitch, Motion::Yaw] {
            let kp = match motion {
                Motion::Roll => Gains::PAPER.roll.kp,
                Motion::Pitch => Gains::PAPER.pitch.kp,
                Motion::Yaw => Gains::PAPER.yaw.kp,
            };
            let moment = kp * step;
            if let Some(omega_r) = residual_for(b, weight, motion, moment) {
                cases.push(ResidualSpeedCase {
                    frame,
                    motion,
                    moment,
                    omega_r,
                });
            }
        }
    }
    let largest = |f: &dyn Fn(&ResidualSpeedCase) -> bool| {
        cases
            .iter()
            .filter(|c| f(c))
            .map(|c| c.omega_r.abs())
            .fold(0.0, f64::max)
    };
    ResidualSpeedWording {
        quotes: vec![
            quotes::claims::PLUS_INSTABILITY,
            citations::OMEGA_R_COMPARISON,
            quotes::CONCLUSION_OMEGA_R_ABSENT,
        ],
        cross_largest: largest(&|c| c.frame == Frame::Cross),
        plus_tilt_largest: largest(&|c| c.frame == Frame::Plus && c.motion != Motion::Yaw),
        cases,
    }
}

/// The drag cases of the paper: Table 1's K_d with the Results text's areas.
pub(super) fn paper_drag_cases() -> [(Frame, f64, f64); 2] {
    let kd = |f: Frame| f.paper_params().drag[0];
    [
        (Frame::Plus, kd(Frame::Plus), super::EFFECTIVE_AREA_PLUS_M2),
        (
            Frame::Cross,
            kd(Frame::Cross),
            super::EFFECTIVE_AREA_CROSS_M2,
        ),
    ]
}

/// Air density of the drag check.
pub(super) const DRAG_AIR_DENSITY: f64 = AIR_DENSITY;

#[cfg(test)]
mod tests;

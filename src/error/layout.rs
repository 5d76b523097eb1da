//! Why a rotor layout cannot be flown: the faults of [`crate::frame`] and [`crate::mixer`]
//! behind [`super::Error::Layout`].

use super::WrenchAxis;

/// Why a rotor layout cannot be flown (rotors are numbered from 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutFault {
    /// A layout without rotors.
    #[error("a frame needs at least one rotor")]
    NoRotors,
    /// A hub position that is not a finite number.
    #[error("rotor {rotor} position ({x}, {y}) must be finite")]
    NonFinitePosition {
        /// The rotor.
        rotor: usize,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
    },
    /// A rotor at the centre (within the coincidence tolerance of the frame's reach).
    #[error("rotor {rotor} sits at the centre ({x}, {y}): it gives no roll or pitch moment")]
    AtCentre {
        /// The rotor.
        rotor: usize,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
    },
    /// Two rotors at one place.
    #[error("rotors {first} and {second} coincide at ({x}, {y})")]
    Coincident {
        /// The first rotor.
        first: usize,
        /// The second rotor.
        second: usize,
        /// The first one's x, m.
        x: f64,
        /// The first one's y, m.
        y: f64,
    },
    /// A row of the effectiveness matrix overflowed.
    #[error(
        "the {axis} row of the effectiveness matrix is not finite (norm {norm}): K_f, K_h or a rotor position is too large"
    )]
    NonFiniteEffectiveness {
        /// The row.
        axis: WrenchAxis,
        /// Its norm.
        norm: f64,
    },
    /// A wrench component no rotor produces (a zero row of the effectiveness matrix).
    #[error("no rotor produces a {axis}: rank below 4")]
    NoAuthority {
        /// The component.
        axis: WrenchAxis,
    },
    /// Every rotor spins the same way: the yaw moment is tied to the thrust.
    #[error(
        "all {rotors} rotors spin {}: the yaw moment is tied to the thrust (rank-deficient effectiveness matrix, yaw uncontrollable); make half of them spin the other way",
        if *.clockwise { "clockwise" } else { "counter-clockwise" }
    )]
    OneSpin {
        /// Number of rotors.
        rotors: usize,
        /// True when they all spin clockwise (seen from above).
        clockwise: bool,
    },
    /// Fewer than four rotors cannot command four wrench components.
    #[error(
        "{rotors} rotors give rank below 4: thrust, roll, pitch and yaw cannot all be commanded independently"
    )]
    TooFewRotors {
        /// Number of rotors.
        rotors: usize,
    },
    /// The row-scaled effectiveness matrix is (numerically) rank-deficient.
    #[error(
        "effectiveness matrix is rank-deficient or badly conditioned (condition number {condition:.3e} > {limit:e}): thrust, roll, pitch and yaw cannot all be commanded independently"
    )]
    RankDeficient {
        /// Its condition number (infinite for an exactly singular matrix).
        condition: f64,
        /// The largest accepted.
        limit: f64,
    },
    /// The hover command of a rotor lies outside the motor limits.
    #[error(
        "cannot hover inside the motor limits: rotor {rotor} needs Ω² = {w:.6e} outside [{w_min:.6e}, {w_max:.6e}] rad²/s² ({})",
        hover_fix(*.w, *.w_min, *.w_max)
    )]
    CannotHover {
        /// The rotor.
        rotor: usize,
        /// Its hover command Ω², rad²/s².
        w: f64,
        /// The lower limit Ω_min², rad²/s².
        w_min: f64,
        /// The upper limit Ω_max², rad²/s².
        w_max: f64,
    },
}

/// What to change when a rotor's hover command `w` lies outside [w_min, w_max].
fn hover_fix(w: f64, w_min: f64, w_max: f64) -> &'static str {
    if !w.is_finite() {
        "the parameters are out of range"
    } else if w < 0.0 {
        "it would need negative thrust: the centre of mass must lie inside the rotors"
    } else if w < w_min {
        "lower `omega_min`"
    } else if w > w_max {
        "raise `thrust_to_weight`"
    } else {
        "inside the limits"
    }
}

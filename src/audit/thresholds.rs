//! The thresholds of the verdicts, each stated once with its reason.
//!
//! The paper decides its claims by looking at plots (Figs 11–17): a difference it could
//! see is one of about a hundredth of a plot's range. The audit takes that reading
//! resolution, [`PLOT_RESOLUTION`], as its one yardstick for "the same" and "visible",
//! and derives the other thresholds from it, so that no claim passes or fails on a
//! threshold of its own. Every deciding number is in the report, so a reader can apply
//! another yardstick.

/// The smallest difference one can read off a plot like the paper's, as a fraction of
/// the plotted range (a line width on a figure a few hundred pixels tall).
pub const PLOT_RESOLUTION: f64 = 0.01;

/// An angle about an axis that was not commanded is visible at this fraction of the
/// step (0.45° on the paper's 45° steps).
pub const VISIBLE_FRACTION: f64 = PLOT_RESOLUTION;

/// Two energies (or powers) are the same when they differ by at most this fraction of
/// the smaller (C3, C5 and C11 use this one tolerance).
pub const ENERGY_EQUAL_RELATIVE: f64 = PLOT_RESOLUTION;

/// Two step responses are alike when their rise and settling times differ by at most
/// this fraction of the run's duration (0.1 s on a 10-s plot) and their overshoot and
/// final error by at most this fraction of the step (1 percentage point).
pub const RESPONSE_ALIKE_FRACTION: f64 = PLOT_RESOLUTION;

/// A response tracks "identically" (C8) when its overshoot and its final error are at
/// most this fraction of the step and it has settled in the ±2 % band.
pub const TRACKING_FRACTION: f64 = PLOT_RESOLUTION;

/// Ω_r is "very small" (C10) below this fraction of the hover rotor speed.
pub const OMEGA_R_SMALL_OF_HOVER: f64 = PLOT_RESOLUTION;

/// Ω_r stays at its trim value when it moves by at most this fraction of the hover
/// rotor speed: the round-off of an exact zero (the cross frame's Ω_r under a pure roll
/// command is exactly its trim value; in double precision it moves by about 1e-13 rad/s).
pub const OMEGA_R_AT_TRIM_OF_HOVER: f64 = 1e-9;

/// "Ω_r is small in the cross frame" (C2): its change is at most this fraction of the
/// plus frame's in the same manoeuvre (an order of magnitude).
pub const OMEGA_R_SMALL_RATIO: f64 = 0.1;

/// "Caused by Ω_r" (C2): at least this fraction of the plus frame's cross-axis angle
/// disappears when Ω_r is decoupled (J_r = 0): the larger part.
pub const CAUSE_FRACTION: f64 = 0.5;

/// A stated round figure (the paper's 180 W) matches a computed value within this
/// fraction: "180" carries two significant digits.
pub const ROUND_FIGURE_RELATIVE: f64 = 0.05;

/// A combination of the factorial is admissible only if no rotor exceeds the speed of
/// this thrust-to-weight ratio (the motor limits' assumption, applied as a bound on the
/// runs with the limits off).
pub const ADMISSIBLE_THRUST_TO_WEIGHT: f64 = 2.0;

/// The paper's attitude step, degrees: the range of its attitude plots (Figs 11–16),
/// the scale of a visible angle where no step is commanded (level flight).
pub const PAPER_STEP_DEG: f64 = 45.0;

/// The visible angle on the paper's attitude plots, degrees (0.45°).
pub const VISIBLE_ANGLE_DEG: f64 = VISIBLE_FRACTION * PAPER_STEP_DEG;

/// Two numbers of the factorial are tied when they differ by at most this fraction of
/// the spread of the values over the combinations (or of their size): runs whose
/// switches do not change the physics (a term multiplied by zero) agree to round-off,
/// and so do the kernel and the readable model after 10 000 RK4 steps (about 1e-13 of
/// the spread); the headline then names the first of the tied combinations, whichever
/// engine flew them.
pub const TIE_RELATIVE: f64 = 1e-9;

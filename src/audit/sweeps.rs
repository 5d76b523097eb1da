//! One parameter varied from a named configuration, the other choices fixed: J_r over
//! four decades, the derivative filter N, and the motor time constant τ_m (the rotor
//! reaction torque J_r Ω̇_r is the one yaw mechanism of a pure roll that the plus frame
//! has and the cross frame has not, and it needs τ_m > 0).

use serde::Serialize;

use super::claims::Verdict;
use super::runs::SetupRuns;
use super::setup::{NamedConfig, Setup};
use crate::error::Result;
use crate::frame::Frame;
use crate::scenario::ScenarioKind;

/// The parameter a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Swept {
    /// Rotor inertia J_r, kg·m².
    Jr,
    /// Derivative filter N, 1/s (derivative on the error).
    FilterN,
    /// Motor time constant τ_m, s, with the reaction torque on.
    MotorLag,
}

impl Swept {
    /// The parameter with its unit.
    pub fn label(self) -> &'static str {
        match self {
            Swept::Jr => "J_r (kg·m²)",
            Swept::FilterN => "derivative filter N (1/s)",
            Swept::MotorLag => "motor time constant τ_m (s)",
        }
    }

    /// `setup` with this parameter at `value`.
    pub fn apply(self, setup: &Setup, value: f64) -> Setup {
        let mut s = *setup;
        match self {
            Swept::Jr => s.jr = value,
            Swept::FilterN => s.filter_n = value,
            Swept::MotorLag => {
                s.tau_m = value;
                s.reaction = true;
            }
        }
        s
    }
}

/// A sweep to run.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The configuration it starts from.
    pub base: NamedConfig,
    /// The parameter.
    pub parameter: Swept,
    /// Its values, increasing.
    pub values: Vec<f64>,
}

impl SweepSpec {
    /// The setups of the points, in order.
    pub fn setups(&self) -> Vec<Setup> {
        let base = self.base.setup();
        self.values
            .iter()
            .map(|&v| self.parameter.apply(&base, v))
            .collect()
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The parameter's value.
    pub value: f64,
    /// Every claim's verdict, as (claim, verdict).
    pub verdicts: Vec<(&'static str, Verdict)>,
    /// roll45: the plus frame's largest cross-axis angle, degrees.
    pub plus_roll45_cross_axis_deg: f64,
    /// roll45: plus minus cross largest cross-axis angle, degrees.
    pub roll45_cross_axis_difference_deg: f64,
    /// roll45: plus minus cross largest |ψ|, degrees.
    pub roll45_yaw_difference_deg: f64,
    /// roll45: the plus frame's largest change of Ω_r, rad/s.
    pub plus_roll45_omega_r_change: f64,
}

/// A verdict that changes between two neighbouring points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerdictChange {
    /// The claim.
    pub claim: &'static str,
    /// The value before and its verdict.
    pub from: (f64, Verdict),
    /// The value after and its verdict.
    pub to: (f64, Verdict),
}

/// A finished sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    /// The configuration it starts from.
    pub base: NamedConfig,
    /// The parameter.
    pub parameter: Swept,
    /// The points.
    pub points: Vec<SweepPoint>,
    /// Where a verdict changes.
    pub changes: Vec<VerdictChange>,
}

/// The point of `runs` at `value`, with the claims' verdicts.
pub fn point(
    value: f64,
    runs: &SetupRuns<'_>,
    verdicts: Vec<(&'static str, Verdict)>,
) -> Result<SweepPoint> {
    let [p, c] = runs.pair(ScenarioKind::Roll45)?;
    Ok(SweepPoint {
        value,
        verdicts,
        plus_roll45_cross_axis_deg: p.max_cross_axis_deg,
        roll45_cross_axis_difference_deg: p.max_cross_axis_deg - c.max_cross_axis_deg,
        roll45_yaw_difference_deg: p.max_abs_yaw_deg - c.max_abs_yaw_deg,
        plus_roll45_omega_r_change: runs
            .plain(Frame::Plus, ScenarioKind::Roll45)?
            .max_omega_r_change,
    })
}

/// The sweep from its points: the verdict changes between neighbours.
pub fn report(spec: &SweepSpec, points: Vec<SweepPoint>) -> SweepReport {
    let mut changes = Vec::new();
    for w in points.windows(2) {
        for ((claim, a), (_, b)) in w[0].verdicts.iter().zip(&w[1].verdicts) {
            if a != b {
                changes.push(VerdictChange {
                    claim,
                    from: (w[0].value, *a),
                    to: (w[1].value, *b),
                });
            }
        }
    }
    SweepReport {
        base: spec.base,
        parameter: spec.parameter,
        points,
        changes,
    }
}

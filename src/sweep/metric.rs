//! What a sweep keeps of each run: fields of the run summary and of its step response,
//! by the names `quadspec simulate --json` prints them under.

use crate::scenario::Summary;

/// A field of a run's summary or step response that a sweep can keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Metric {
    /// max |φ|, degrees.
    MaxAbsRollDeg,
    /// max |θ|, degrees.
    MaxAbsPitchDeg,
    /// max |ψ|, degrees.
    MaxAbsYawDeg,
    /// max |Ω_r|, rad/s.
    MaxAbsOmegaR,
    /// Energy at the end, J.
    EnergyJ,
    /// Energy over duration, W.
    MeanPowerW,
    /// Fraction of samples with a motor limit active.
    SaturatedFraction,
    /// The step's commanded rotation, degrees.
    StepDeg,
    /// Rise time, s (none if the response never rises).
    RiseTimeS,
    /// Overshoot, % of the step.
    OvershootPct,
    /// Settling time, s.
    SettlingTimeS,
    /// Whether the response is settled at the end.
    Settled,
    /// Final error, % of the step.
    FinalErrorPct,
    /// When the response first reached the start of the rise, s.
    RiseFromS,
    /// The time of the last sample, s.
    EndS,
    /// The largest cross-axis angle, degrees.
    MaxCrossAxisDeg,
}

/// A kept value: a number, a yes/no, or nothing (a step metric of a run without a step,
/// a rise that never happened).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A number.
    Number(f64),
    /// A yes/no.
    Flag(bool),
    /// Nothing.
    Absent,
}

impl Metric {
    /// Every metric, summary fields first, then the step response's in the order
    /// `simulate --json` prints them.
    pub const ALL: [Metric; 16] = [
        Metric::MaxAbsRollDeg,
        Metric::MaxAbsPitchDeg,
        Metric::MaxAbsYawDeg,
        Metric::MaxAbsOmegaR,
        Metric::EnergyJ,
        Metric::MeanPowerW,
        Metric::SaturatedFraction,
        Metric::StepDeg,
        Metric::RiseTimeS,
        Metric::OvershootPct,
        Metric::SettlingTimeS,
        Metric::Settled,
        Metric::FinalErrorPct,
        Metric::RiseFromS,
        Metric::EndS,
        Metric::MaxCrossAxisDeg,
    ];

    /// The field's name in `simulate --json` (and in the sweep file and outputs).
    pub fn name(self) -> &'static str {
        match self {
            Metric::MaxAbsRollDeg => "max_abs_roll_deg",
            Metric::MaxAbsPitchDeg => "max_abs_pitch_deg",
            Metric::MaxAbsYawDeg => "max_abs_yaw_deg",
            Metric::MaxAbsOmegaR => "max_abs_omega_r",
            Metric::EnergyJ => "energy_j",
            Metric::MeanPowerW => "mean_power_w",
            Metric::SaturatedFraction => "saturated_fraction",
            Metric::StepDeg => "step_deg",
            Metric::RiseTimeS => "rise_time_s",
            Metric::OvershootPct => "overshoot_pct",
            Metric::SettlingTimeS => "settling_time_s",
            Metric::Settled => "settled",
            Metric::FinalErrorPct => "final_error_pct",
            Metric::RiseFromS => "rise_from_s",
            Metric::EndS => "end_s",
            Metric::MaxCrossAxisDeg => "max_cross_axis_deg",
        }
    }

    /// The unit, as the CSV header writes it in brackets.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::MaxAbsRollDeg
            | Metric::MaxAbsPitchDeg
            | Metric::MaxAbsYawDeg
            | Metric::StepDeg
            | Metric::MaxCrossAxisDeg => "deg",
            Metric::MaxAbsOmegaR => "rad/s",
            Metric::EnergyJ => "J",
            Metric::MeanPowerW => "W",
            Metric::SaturatedFraction => "1",
            Metric::RiseTimeS | Metric::SettlingTimeS | Metric::RiseFromS | Metric::EndS => "s",
            Metric::OvershootPct | Metric::FinalErrorPct => "%",
            Metric::Settled => "true/false",
        }
    }

    /// Whether the field belongs to the step response (absent for a run without a
    /// step, and under `step_response` in `simulate --json`).
    pub fn of_step(self) -> bool {
        Metric::ALL[7..].contains(&self)
    }

    /// The value of this field in `s`.
    pub fn of(self, s: &Summary) -> Value {
        let number = Value::Number;
        let maybe = |x: Option<f64>| x.map_or(Value::Absent, Value::Number);
        if !self.of_step() {
            return number(match self {
                Metric::MaxAbsRollDeg => s.max_abs_roll_deg,
                Metric::MaxAbsPitchDeg => s.max_abs_pitch_deg,
                Metric::MaxAbsYawDeg => s.max_abs_yaw_deg,
                Metric::MaxAbsOmegaR => s.max_abs_omega_r,
                Metric::EnergyJ => s.energy_j,
                Metric::MeanPowerW => s.mean_power_w,
                _ => s.saturated_fraction,
            });
        }
        let Some(r) = &s.setup.step_response else {
            return Value::Absent;
        };
        let m = &r.metrics;
        match self {
            Metric::StepDeg => number(r.step_deg),
            Metric::RiseTimeS => maybe(m.rise_time_s),
            Metric::OvershootPct => number(m.overshoot_pct),
            Metric::SettlingTimeS => number(m.settling_time_s),
            Metric::Settled => Value::Flag(m.settled),
            Metric::FinalErrorPct => number(m.final_error_pct),
            Metric::RiseFromS => maybe(m.rise_from_s),
            Metric::EndS => number(m.end_s),
            _ => number(r.max_cross_axis_deg),
        }
    }
}

crate::error::name_enum!(Metric, "sweep metric");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_metrics_are_the_fields_simulate_prints_under_step_response() {
        let cfg = crate::config::Settings::from_toml_str(
            "scenario = \"roll45\"\nduration = 0.3\n",
            "<t>",
        )
        .and_then(|s| s.resolve())
        .expect("config");
        let summary = crate::scenario::simulate_any(&cfg, None).expect("run");
        let json: serde_json::Value =
            serde_json::from_str(&summary.to_json()).expect("simulate's JSON");
        for m in Metric::ALL {
            let field = if m.of_step() {
                &json["step_response"][m.name()]
            } else {
                &json[m.name()]
            };
            let expected = match m.of(&summary) {
                Value::Number(x) => serde_json::json!(x),
                Value::Flag(b) => serde_json::json!(b),
                Value::Absent => serde_json::Value::Null,
            };
            assert_eq!(field, &expected, "{}", m.name());
        }
    }
}

//! C4: at hover both frames draw 180 W.

use super::{
    BarChart, Claim, ClaimFigure, Description, Numbers, Outcome, Threshold, Unit, Verdict,
};
use crate::audit::facts::Facts;
use crate::audit::runs::{RunRequest, SetupRuns};
use crate::audit::thresholds::{ENERGY_EQUAL_RELATIVE, ROUND_FIGURE_RELATIVE};
use crate::error::Result;
use crate::misprints::PAPER_HOVER_POWER_W;
use crate::paper::Quote;
use crate::params::Params;
use crate::scenario::ScenarioKind;

/// C4.
pub struct HoverPower;

const QUOTES: &[Quote] = &[crate::paper::quotes::HOVER_180_W];

#[derive(Debug, Clone, PartialEq)]
struct Evidence {
    /// Mean shaft power of the simulated hover, plus and cross, W.
    simulated_w: [f64; 2],
    /// 4 K_h Ω_h³ at the hover trim, W.
    analytic_w: f64,
    /// The hover rotor speed Ω_h of the trim, rad/s.
    omega_h: f64,
    /// The largest rotor speed of the simulated hover, plus and cross, rad/s.
    max_rotor_speed: [f64; 2],
}

/// The two frames draw the same hover power.
fn same(e: &Evidence) -> bool {
    let [p, c] = e.simulated_w;
    super::c03_same_energy::relative_difference(p, c) <= ENERGY_EQUAL_RELATIVE
}

fn close(w: f64) -> bool {
    ((w - PAPER_HOVER_POWER_W) / PAPER_HOVER_POWER_W).abs() <= ROUND_FIGURE_RELATIVE
}

fn decide(e: &Evidence) -> Verdict {
    let [p, c] = e.simulated_w;
    Verdict::of_parts(close(p) && close(c) && same(e), false)
}

fn outcome(e: &Evidence) -> Outcome {
    let mut n = Numbers::new();
    let plus_power = n.number(
        "plus_hover_mean_power_w",
        "plus: mean power of the simulated hover",
        e.simulated_w[0],
        Unit::W,
    );
    let p = plus_power.show();
    let c = n.add(
        "cross_hover_mean_power_w",
        "cross: mean power of the simulated hover",
        e.simulated_w[1],
        Unit::W,
    );
    let a = n.add(
        "hover_power_analytic_w",
        "4 K_h Ω_h³ at the hover trim (Eq 47)",
        e.analytic_w,
        Unit::W,
    );
    let paper = n.add(
        "paper_hover_power_w",
        "the paper's hover power (Fig. 17)",
        PAPER_HOVER_POWER_W,
        Unit::W,
    );
    let over = n.add(
        "hover_power_excess_pct",
        "the simulated hover power above the paper's",
        100.0 * (e.simulated_w[0] - PAPER_HOVER_POWER_W) / PAPER_HOVER_POWER_W,
        Unit::Pct,
    );
    let wh = n.add(
        "hover_rotor_speed",
        "Ω_h at the hover trim (Ω_h² = m g / 4 K_f)",
        e.omega_h,
        Unit::RadPerS,
    );
    let wp = n.add(
        "plus_hover_max_rotor_speed",
        "plus: largest rotor speed of the simulated hover",
        e.max_rotor_speed[0],
        Unit::RadPerS,
    );
    let wc = n.add(
        "cross_hover_max_rotor_speed",
        "cross: largest rotor speed of the simulated hover",
        e.max_rotor_speed[1],
        Unit::RadPerS,
    );
    let m = if same(e) {
        format!(
            "Both frames hover with every rotor at Ω_h = {wh} (largest rotor speed {wp} plus, {wc} cross), so they draw the same power: {p} (plus) and {c} (cross) in the simulated hover, {a} from Eq 47 at the trim: {over} above the paper's {paper}. Table 1's K_h, K_f and m fix the hover power: the model's options and the controller cannot change a trimmed hover."
        )
    } else {
        let d = n.add(
            "hover_power_difference_pct",
            "|P_plus − P_cross| / P, simulated hover",
            100.0 * super::c03_same_energy::relative_difference(e.simulated_w[0], e.simulated_w[1]),
            Unit::Pct,
        );
        format!(
            "The frames do not hover alike: they draw {p} (plus) and {c} (cross) in the simulated hover, {d} apart, with rotors up to {wp} (plus) and {wc} (cross) against the trim's Ω_h = {wh} for every rotor and {a} from Eq 47 at the trim; the paper gives {paper}. Rotor speeds that differ from Ω_h carry the hover collective unequally, and the power, cubic in the speed, differs with them."
        )
    };
    let summary = format!(
        "The simulated hover draws {p} (plus) and {c} (cross) against the paper's {paper}; Eq 47 at the hover trim gives {a}."
    );
    let verdict = decide(e);
    let mut o = Outcome::new(verdict, n, m, summary);
    o.charted = vec![e.simulated_w[0], e.simulated_w[1], PAPER_HOVER_POWER_W];
    o.descriptions.push(Description {
        quote: crate::paper::quotes::HOVER_180_W,
        check: "C4's hover power is within 5 % of 180 W",
        reproduced: verdict == Verdict::Holds,
        evidence: plus_power,
    });
    o
}

impl Claim for HoverPower {
    fn id(&self) -> &'static str {
        "C4"
    }
    fn title(&self) -> &'static str {
        "both frames draw 180 W at hover"
    }
    fn quotes(&self) -> &'static [Quote] {
        QUOTES
    }
    fn reading(&self) -> &'static str {
        "\"When quads over are stable\" is read as hovering (the extraction most likely lost the h of \"hover\"), and \"the power of the collective speed\" as the shaft power Σ K_h Ω_i³ of Eq 47 with every rotor at the hover speed."
    }
    fn test(&self) -> String {
        format!(
            "hover, both frames: the mean shaft power of the simulated hover within {:.0} % of the paper's {PAPER_HOVER_POWER_W} W (a round figure of two significant digits), and the two frames equal within {:.0} %.",
            100.0 * ROUND_FIGURE_RELATIVE,
            100.0 * ENERGY_EQUAL_RELATIVE
        )
    }
    fn needs(&self) -> Vec<RunRequest> {
        RunRequest::both(ScenarioKind::Hover).to_vec()
    }
    fn threshold(&self, _o: &Outcome, _facts: &Facts) -> Option<Threshold> {
        // Close to the paper's figure within its round-off band.
        Some(Threshold::band(
            PAPER_HOVER_POWER_W,
            ROUND_FIGURE_RELATIVE * PAPER_HOVER_POWER_W,
        ))
    }
    fn headline(&self) -> &'static str {
        "plus_hover_mean_power_w"
    }
    fn figure(&self) -> ClaimFigure {
        ClaimFigure::Bars(BarChart {
            stem: "hover-power",
            title: "Hover power of both frames against the paper's 180 W",
            caption: "The mean shaft power of the simulated hover, plus and cross, per configuration, and the paper's value.",
            axis: ("shaft power", "W"),
            categories: vec!["plus".into(), "cross".into(), "paper (Fig. 17)".into()],
        })
    }
    fn evaluate(&self, runs: &SetupRuns<'_>, facts: &Facts) -> Result<Outcome> {
        let [p, c] = runs.pair(ScenarioKind::Hover)?;
        Ok(outcome(&Evidence {
            simulated_w: [p.mean_power_w, c.mean_power_w],
            analytic_w: crate::closed_form::hover_power(&Params::paper_plus(), 4),
            omega_h: facts.omega_h,
            max_rotor_speed: [p.max_rotor_speed, c.max_rotor_speed],
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_only_near_180_watts_in_both_frames() {
        let e = |p: f64, c: f64| Evidence {
            simulated_w: [p, c],
            analytic_w: p,
            omega_h: 400.0,
            max_rotor_speed: [400.0, 400.0],
        };
        assert_eq!(decide(&e(182.0, 181.0)), Verdict::Holds);
        assert_eq!(decide(&e(337.5, 337.5)), Verdict::DoesNotHold);
        assert_eq!(decide(&e(180.0, 300.0)), Verdict::DoesNotHold);
        // Two different powers are not attributed to one rotor speed.
        let m = outcome(&e(750.27, 337.46)).mechanism;
        assert!(
            m.contains("do not hover alike") && !m.contains("same power"),
            "{m}"
        );
        assert!(outcome(&e(337.5, 337.5)).mechanism.contains("same power"));
    }
}

//! Hover power (Eq 47 at the hover trim) against the paper's 180 W, with the single
//! parameter changes that would give the paper's value and the momentum-theory check.
//!
//! The power here is an independent check of the closed form
//! [`crate::closed_form::hover_power`]: it is read off the mixer's hover command and the
//! plant's power, not computed from the formula (the test below compares the two).

use crate::dynamics::{ModelOptions, Plant};
use crate::error::Result;
use crate::frame::Frame;
use crate::misprints;
use crate::mixer::{Mixer, signed_sqrt};
use crate::params::Params;
use serde::Serialize;

/// Hover power of one frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverFrame {
    /// The frame.
    pub frame: Frame,
    /// Hover rotor speed from the mixer, rad/s.
    pub omega_h: f64,
    /// Σ K_h Ω_h³ at the mixer's hover, W.
    pub power_w: f64,
}

/// One single-parameter change that gives the paper's hover power.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerFix {
    /// Parameter name.
    pub parameter: String,
    /// Table 1's value.
    pub table_value: f64,
    /// The value that gives the paper's hover power.
    pub needed_value: f64,
    /// Unit.
    pub unit: String,
    /// Hover power recomputed with the changed parameter (mixer and plant), W.
    pub check_w: f64,
}

/// The hover-power section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverPower {
    /// Both frames.
    pub frames: Vec<HoverFrame>,
    /// The paper's value (Fig. 17), W.
    pub paper_w: f64,
    /// K_h, K_f or m alone changed to give the paper's value.
    pub fixes: Vec<PowerFix>,
    /// Rotor diameter of the momentum-theory check, m.
    pub diameter_m: f64,
    /// Ideal hover power at that diameter, W.
    pub ideal_w: f64,
    /// Figure of merit P_ideal / P_h.
    pub figure_of_merit: f64,
    /// Largest diameter that fits the frame (adjacent rotors √2 L apart), m.
    pub max_diameter_m: f64,
    /// Figure of merit at that diameter.
    pub figure_of_merit_max_diameter: f64,
    /// Figure of merit with the paper's hover power at the stated diameter.
    pub figure_of_merit_paper_power: f64,
}

fn hover_power_of(frame: Frame, params: &Params) -> Result<(f64, f64)> {
    let g = frame.geometry::<4>(params.arm_length)?;
    let mixer = Mixer::new(&g, params)?;
    let speeds = mixer.hover().map(signed_sqrt);
    let plant = Plant::new(*params, &g, ModelOptions::PAPER);
    Ok((speeds[0], plant.power(&speeds)))
}

/// The section, from the paper's parameters.
pub fn hover_power() -> Result<HoverPower> {
    let paper = misprints::PAPER_HOVER_POWER_W;
    let mut frames = Vec::new();
    for frame in Frame::QUADS {
        let (omega_h, power_w) = hover_power_of(frame, &frame.paper_params())?;
        frames.push(HoverFrame {
            frame,
            omega_h,
            power_w,
        });
    }
    let base = Params::paper_plus();
    let p0 = frames[0].power_w;
    // P_h = 4 K_h (m g / 4 K_f)^{3/2}: P ∝ K_h K_f^{-3/2} m^{3/2}.
    let kh = base.kh * paper / p0;
    let kf = base.kf * (p0 / paper).powf(2.0 / 3.0);
    let mass = base.mass * (paper / p0).powf(2.0 / 3.0);
    let mut fixes = Vec::new();
    for (name, table, needed, unit, params) in [
        ("K_h", base.kh, kh, "N·m·s²", base.with(|s| s.kh = kh)?),
        ("K_f", base.kf, kf, "N·s²", base.with(|s| s.kf = kf)?),
        ("m", base.mass, mass, "kg", base.with(|s| s.mass = mass)?),
    ] {
        let (_, check_w) = hover_power_of(Frame::Plus, &params)?;
        fixes.push(PowerFix {
            parameter: name.into(),
            table_value: table,
            needed_value: needed,
            unit: unit.into(),
            check_w,
        });
    }
    let weight = base.weight();
    let d = misprints::PROP_DIAMETER_M;
    let ideal = misprints::ideal_hover_power(weight, 4.0, d, misprints::AIR_DENSITY);
    let d_max = std::f64::consts::SQRT_2 * base.arm_length;
    let ideal_max = misprints::ideal_hover_power(weight, 4.0, d_max, misprints::AIR_DENSITY);
    Ok(HoverPower {
        frames,
        paper_w: paper,
        fixes,
        diameter_m: d,
        ideal_w: ideal,
        figure_of_merit: ideal / p0,
        max_diameter_m: d_max,
        figure_of_merit_max_diameter: ideal_max / p0,
        figure_of_merit_paper_power: ideal / paper,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn every_fix_gives_the_papers_power_and_both_frames_agree() {
        let h = hover_power().expect("hover power");
        assert_relative_eq!(
            h.frames[0].power_w,
            h.frames[1].power_w,
            max_relative = 1e-12
        );
        for f in &h.fixes {
            assert_relative_eq!(f.check_w, h.paper_w, max_relative = 1e-9);
        }
    }

    /// The mixer-and-plant power agrees with the closed form, which it checks
    /// independently (round-off of a square root and a cube: 1e-12 relative).
    #[test]
    fn the_independent_check_agrees_with_the_closed_form() {
        let h = hover_power().expect("hover power");
        for f in &h.frames {
            let closed = crate::closed_form::hover_power(&f.frame.paper_params(), 4);
            assert_relative_eq!(f.power_w, closed, max_relative = 1e-12);
        }
    }
}

//! Figures of the attainable moment sets, over the crate's plotting code: the largest
//! roll-pitch moment against direction (both measures), and the yaw authority left
//! against the tilt demand.

use super::AttainableSet;
use crate::error::Result;
use crate::frame::Frame;
use crate::plot::{Axis, Chart, Dash, Figure, Lines, Panel, Role, Series, TimeView};
use nalgebra::Vector3;

/// Directions per turn in the direction figure: one a degree.
const DIRECTIONS: u32 = 360;

/// Tilt demands per curve in the yaw figure, from 0 to the tilt reach.
const TILT_STEPS: u32 = 60;

/// The colour of a preset: plus and cross their own, the others the shared palette.
pub fn role(frame: Frame) -> Role {
    match frame {
        Frame::Plus => Role::Plus,
        Frame::Cross => Role::Cross,
        other => Role::Other(other as u8 - 2),
    }
}

/// The largest roll-pitch moment against the direction in the roll-pitch plane, by
/// both measures: the largest pure moment p (solid) and the support function h
/// (dashed), for each set.
pub fn directions(
    sets: &[(&AttainableSet, Role)],
    file_name: &str,
    subtitle: &str,
) -> Result<Figure> {
    let mut series = Vec::new();
    for (set, role) in sets {
        let mut pure = Vec::new();
        let mut support = Vec::new();
        for k in 0..=DIRECTIONS {
            let deg = f64::from(k) * 360.0 / f64::from(DIRECTIONS);
            let a = deg.to_radians();
            let d = Vector3::new(a.cos(), a.sin(), 0.0);
            pure.push((deg, set.pure(&d)?));
            support.push((deg, set.support(&d)?.value));
        }
        series.push(Series::new(
            format!("{}: pure moment p", set.frame()),
            *role,
            Dash::Solid,
            pure,
        ));
        series.push(Series::new(
            format!("{}: support h", set.frame()),
            *role,
            Dash::Dashed,
            support,
        ));
    }
    let names: Vec<&str> = sets.iter().map(|(s, _)| s.frame()).collect();
    Ok(Figure {
        file_name: file_name.to_string(),
        title: format!(
            "Largest roll-pitch moment against direction: {}",
            names.join(", ")
        ),
        subtitle: subtitle.to_string(),
        caption: "Solid: the largest pure moment along the direction (the other roll-pitch component and yaw zero); dashed: the support function, the largest component along it with the others free. The direction is the angle from the roll axis towards the pitch axis; 0° and 90° are the body axes, 45° a diagonal.".into(),
        chart: Chart::Lines(Lines {
            x: Axis::linear("direction from the roll axis", "deg").with_range(0.0, 360.0),
            view: TimeView::Full,
            panels: vec![Panel::new(Axis::linear("moment", "N·m"), series)],
        }),
    })
}

/// The yaw moments still attainable against the roll-pitch moment demanded, along
/// the roll axis (top) and the diagonal (bottom): the largest (solid) and smallest
/// (dashed) yaw moment for each set, up to the tilt reach where the interval closes.
pub fn yaw_against_tilt(
    sets: &[(&AttainableSet, Role)],
    file_name: &str,
    subtitle: &str,
) -> Result<Figure> {
    let mut panels = Vec::new();
    for (label, alpha) in [
        ("along the roll axis", 0.0),
        ("along the diagonal", std::f64::consts::FRAC_PI_4),
    ] {
        let mut series = Vec::new();
        for (set, role) in sets {
            let reach = set.tilt_reach(alpha)?;
            let mut max = Vec::new();
            let mut min = Vec::new();
            for k in 0..=TILT_STEPS {
                let s = reach * f64::from(k) / f64::from(TILT_STEPS);
                if let Some(r) = set.yaw_range(s * alpha.cos(), s * alpha.sin()) {
                    max.push((s, r.max));
                    min.push((s, r.min));
                }
            }
            series.push(Series::new(
                format!("{}: largest yaw", set.frame()),
                *role,
                Dash::Solid,
                max,
            ));
            series.push(Series::new(
                format!("{}: smallest yaw", set.frame()),
                *role,
                Dash::Dashed,
                min,
            ));
        }
        panels.push(Panel::new(
            Axis::linear(format!("yaw moment, tilt {label}"), "N·m"),
            series,
        ));
    }
    let names: Vec<&str> = sets.iter().map(|(s, _)| s.frame()).collect();
    Ok(Figure {
        file_name: file_name.to_string(),
        title: format!("Yaw authority left against tilt demand: {}", names.join(", ")),
        subtitle: subtitle.to_string(),
        caption: "The interval of yaw moments attainable together with a roll-pitch moment of the given size, along the roll axis (top) and the diagonal (bottom), up to the largest roll-pitch moment with yaw free, where the interval closes.".into(),
        chart: Chart::Lines(Lines {
            x: Axis::linear("roll-pitch moment demanded", "N·m"),
            view: TimeView::Full,
            panels,
        }),
    })
}

//! SVG figures of the audit: stacked panels of time series, drawn with plotters' SVG
//! backend.
//!
//! A [`Figure`] is plain data (title, x label, panels of labelled lines), so that the
//! audit builds its figures without touching plotters and the tests can check what a
//! figure contains. [`render_svg`] draws one figure as an SVG document; every title,
//! axis label, tick label and legend entry becomes an SVG `<text>` element. No font
//! files are read: without plotters' `ttf`/`ab_glyph` features its text layout is a
//! size estimate, and the SVG names the font family (`sans-serif`) for the viewer.

use crate::error::{Error, Result};
use plotters::prelude::*;

/// Width of a figure, px.
pub const WIDTH: u32 = 1000;

/// Height of one panel, px.
pub const PANEL_HEIGHT: u32 = 260;

/// Height of the title band, px.
const TITLE_HEIGHT: u32 = 60;

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line (a simulated signal).
    Solid,
    /// A dashed line (a set-point or reference).
    Dashed,
}

/// One labelled line of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Legend text.
    pub label: String,
    /// (x, y) points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Solid or dashed.
    pub stroke: Stroke,
    /// Index into the palette.
    pub color: usize,
}

/// One panel: a y axis with its label and the lines drawn on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// y-axis label with its unit, e.g. "roll φ (deg)".
    pub y_label: String,
    /// The lines.
    pub lines: Vec<Line>,
}

/// A figure: a title and panels stacked vertically over a shared x quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name inside the figures folder, e.g. "roll45_plus.svg".
    pub file_name: String,
    /// Title (says frame, scenario and what is shown).
    pub title: String,
    /// Second title line (says model and options).
    pub subtitle: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

const PALETTE: [RGBColor; 6] = [
    // The "tab10" colours, then black for set-points.
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x00, 0x00, 0x00),
];

/// The colour of palette entry `i` (wraps around).
fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The range covering every finite value, padded by 5 % (a flat signal gets a range
/// of ±1 about its value, or ±5 % of its magnitude when that is larger).
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = (0.05 * lo.abs()).max(1.0);
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn plot_error(file: &str, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: file.to_string(),
        message: format!("cannot draw the figure: {e}"),
    }
}

/// Draws `fig` as an SVG document.
pub fn render_svg(fig: &Figure) -> Result<String> {
    let panels = fig.panels.len().max(1);
    let height = TITLE_HEIGHT + PANEL_HEIGHT * panels as u32;
    let mut svg = String::new();
    {
        let err = |e: &dyn std::fmt::Display| plot_error(&fig.file_name, e);
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let body = root
            .titled(&fig.title, ("sans-serif", 18))
            .map_err(|e| err(&e))?
            .titled(&fig.subtitle, ("sans-serif", 13))
            .map_err(|e| err(&e))?;
        let x_range = padded_range(
            fig.panels
                .iter()
                .flat_map(|p| p.lines.iter())
                .flat_map(|l| l.points.iter().map(|p| p.0)),
        );
        let x_range = {
            // Time axes start where the data start: no padding on the left.
            let lo = fig
                .panels
                .iter()
                .flat_map(|p| p.lines.iter())
                .flat_map(|l| l.points.iter().map(|p| p.0))
                .filter(|v| v.is_finite())
                .fold(f64::INFINITY, f64::min);
            if lo.is_finite() && lo < x_range.1 {
                (lo, x_range.1)
            } else {
                x_range
            }
        };
        for (area, panel) in body.split_evenly((panels, 1)).iter().zip(&fig.panels) {
            let y_range = padded_range(
                panel
                    .lines
                    .iter()
                    .flat_map(|l| l.points.iter().map(|p| p.1)),
            );
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
                .map_err(|e| err(&e))?;
            let span = y_range.1 - y_range.0;
            let y_ticks = |v: &f64| tick_label(*v, span);
            chart
                .configure_mesh()
                .y_label_formatter(&y_ticks)
                .x_desc(fig.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 14))
                .draw()
                .map_err(|e| err(&e))?;
            for line in &panel.lines {
                let c = color(line.color);
                let points: Vec<(f64, f64)> = line
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect();
                let anno = match line.stroke {
                    Stroke::Solid => chart
                        .draw_series(LineSeries::new(points, c.stroke_width(2)))
                        .map_err(|e| err(&e))?,
                    Stroke::Dashed => chart
                        .draw_series(DashedLineSeries::new(points, 8, 5, c.stroke_width(2)))
                        .map_err(|e| err(&e))?,
                };
                anno.label(line.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font(("sans-serif", 13))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

/// A tick label with as many decimals as the axis span needs (about five ticks), in
/// scientific notation for spans below 10⁻³ or values of 10⁵ and more, so that a
/// panel of tiny values (a cross-axis angle at round-off) does not read "0.0" at
/// every tick.
pub fn tick_label(v: f64, span: f64) -> String {
    let step = span / 5.0;
    if !(step.is_finite() && step > 0.0) {
        return format!("{v}");
    }
    if step < 1e-3 || v.abs() >= 1e5 {
        return format!("{v:.1e}");
    }
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// Draws `fig` into `dir/fig.file_name`; returns the path written.
pub fn write_svg(fig: &Figure, dir: &std::path::Path) -> Result<std::path::PathBuf> {
    let svg = render_svg(fig)?;
    let path = dir.join(&fig.file_name);
    std::fs::write(&path, svg).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    Ok(path)
}

/// The contents of every `<text>` element of an SVG document, trimmed, in document
/// order (with the XML escapes of `&`, `<`, `>` undone): what a reader sees.
pub fn svg_texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        rest = &rest[start..];
        let Some(open_end) = rest.find('>') else {
            break;
        };
        let Some(close) = rest.find("</text>") else {
            break;
        };
        if close > open_end {
            let inner = rest[open_end + 1..close]
                .trim()
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&");
            out.push(inner);
        }
        rest = &rest[close + "</text>".len()..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure() -> Figure {
        Figure {
            file_name: "t.svg".into(),
            title: "plus / paper model: roll step".into(),
            subtitle: "limits on".into(),
            x_label: "time t (s)".into(),
            panels: vec![Panel {
                y_label: "roll φ (deg)".into(),
                lines: vec![
                    Line {
                        label: "roll φ".into(),
                        points: (0..50)
                            .map(|i| (f64::from(i) * 0.1, f64::from(i).sin()))
                            .collect(),
                        stroke: Stroke::Solid,
                        color: 0,
                    },
                    Line {
                        label: "set-point".into(),
                        points: vec![(0.0, 1.0), (4.9, 1.0)],
                        stroke: Stroke::Dashed,
                        color: 5,
                    },
                ],
            }],
        }
    }

    /// Text is written as <text> elements without any font file.
    #[test]
    fn svg_contains_title_axis_labels_and_legend_as_text() {
        let svg = render_svg(&figure()).expect("renders");
        let texts = svg_texts(&svg);
        for text in [
            "plus / paper model: roll step",
            "time t (s)",
            "roll φ (deg)",
            "set-point",
        ] {
            assert!(
                texts.iter().any(|t| t == text),
                "missing <text> for {text}: {texts:?}"
            );
        }
    }

    #[test]
    fn flat_and_empty_ranges_are_padded() {
        assert_eq!(padded_range([2.0, 2.0].into_iter()), (1.0, 3.0));
        assert_eq!(padded_range(std::iter::empty()), (-1.0, 1.0));
        let (lo, hi) = padded_range([0.0, 10.0, f64::NAN].into_iter());
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
    }
}

//! Pixel-space drawing over plotters' SVG backend: clipped, dashed, decimated
//! polylines, rectangles, text, and the legend column.
//!
//! Coordinates are SVG pixels (x right, y down) as `f64`, rounded only when handed to
//! plotters. Dash patterns are laid out here along the path's length, so that a
//! dashed, dotted or dash-dot line looks the same whatever the sampling of the data.

use super::{Dash, Role};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A pixel point.
pub type Px = (f64, f64);

/// An axis-aligned box in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl Rect {
    /// Width.
    pub fn w(&self) -> f64 {
        self.x1 - self.x0
    }
    /// Height.
    pub fn h(&self) -> f64 {
        self.y1 - self.y0
    }
}

/// The dash pattern of a line style (on, off, on, off, … in px); empty for solid.
pub fn pattern(dash: Dash) -> &'static [f64] {
    match dash {
        Dash::Solid => &[],
        Dash::Dashed => &[9.0, 5.0],
        Dash::Dotted => &[2.0, 4.0],
        Dash::DashDot => &[10.0, 4.0, 2.5, 4.0],
    }
}

/// The pieces of `path` that are "on" under `pattern` (alternating on/off lengths,
/// starting with on), measured along the path; the whole path when `pattern` is empty.
pub fn dash_path(path: &[Px], pattern: &[f64]) -> Vec<Vec<Px>> {
    if pattern.is_empty() || pattern.iter().sum::<f64>() <= 0.0 {
        return if path.len() >= 2 {
            vec![path.to_vec()]
        } else {
            Vec::new()
        };
    }
    let mut out: Vec<Vec<Px>> = Vec::new();
    let mut k = 0; // index into the pattern
    let mut left = pattern[0]; // length left in the current pattern entry
    let mut current: Vec<Px> = path.first().map(|&p| vec![p]).unwrap_or_default();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let mut done = 0.0;
        while len - done > left {
            done += left;
            let t = done / len;
            let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if k % 2 == 0 {
                current.push(p);
                out.push(std::mem::take(&mut current));
            } else {
                current = vec![p];
            }
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= len - done;
        if k % 2 == 0 {
            current.push(b);
        }
    }
    if k % 2 == 0 && current.len() >= 2 {
        out.push(current);
    }
    out
}

/// `path` clipped to `r`: the runs of the path inside the box (Liang–Barsky on each
/// segment), a new run wherever the path leaves and re-enters.
pub fn clip_path(path: &[Px], r: &Rect) -> Vec<Vec<Px>> {
    let mut out: Vec<Vec<Px>> = Vec::new();
    let mut current: Vec<Px> = Vec::new();
    for w in path.windows(2) {
        match clip_segment(w[0], w[1], r) {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    if current.len() >= 2 {
                        out.push(std::mem::take(&mut current));
                    }
                    current = vec![p];
                }
                current.push(q);
            }
            None => {
                if current.len() >= 2 {
                    out.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() >= 2 {
        out.push(current);
    }
    out
}

fn clip_segment(a: Px, b: Px, r: &Rect) -> Option<(Px, Px)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((
        if t0 == 0.0 { a } else { at(t0) },
        if t1 == 1.0 { b } else { at(t1) },
    ))
}

/// Drops points closer than `tol` px (in both directions) to the last kept one, keeping
/// the last point: a 10⁴-sample trace across 900 px keeps its shape at a fraction of
/// the size.
pub fn decimate(path: &[Px], tol: f64) -> Vec<Px> {
    let mut out: Vec<Px> = Vec::with_capacity(path.len().min(4096));
    for (i, &p) in path.iter().enumerate() {
        let keep = match out.last() {
            None => true,
            Some(&q) => (p.0 - q.0).abs() >= tol || (p.1 - q.1).abs() >= tol || i + 1 == path.len(),
        };
        if keep {
            out.push(p);
        }
    }
    out
}

/// The colour of a role: the Okabe–Ito palette (distinguishable with the common
/// colour-vision deficiencies), blue for the plus frame and vermilion for the cross
/// frame throughout the report, black for set-points.
pub fn role_color(role: Role) -> RGBColor {
    const OTHERS: [RGBColor; 5] = [
        RGBColor(0x00, 0x9e, 0x73),
        RGBColor(0xcc, 0x79, 0xa7),
        RGBColor(0xe6, 0x9f, 0x00),
        RGBColor(0x56, 0xb4, 0xe9),
        RGBColor(0x66, 0x66, 0x66),
    ];
    match role {
        Role::Plus => RGBColor(0x00, 0x72, 0xb2),
        Role::Cross => RGBColor(0xd5, 0x5e, 0x00),
        Role::SetPoint => RGBColor(0x00, 0x00, 0x00),
        Role::Other(i) => OTHERS[usize::from(i) % OTHERS.len()],
    }
}

/// Line width of a role, px: the plus frame is drawn wider, so that where the cross
/// frame's line lies on top of it the plus line still shows at both edges.
pub fn role_width(role: Role) -> u32 {
    match role {
        Role::Plus => 3,
        Role::SetPoint => 1,
        Role::Cross | Role::Other(_) => 2,
    }
}

/// Text colours.
pub const INK: RGBColor = RGBColor(0x1a, 0x1a, 0x1a);
/// Secondary text and axes.
pub const MUTED: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Grid lines.
pub const GRID: RGBColor = RGBColor(0xe3, 0xe3, 0xe3);

/// Font sizes as plotters takes them (it writes `size / 1.24` as the SVG font size).
pub mod font {
    /// Title.
    pub const TITLE: f64 = 21.0;
    /// Subtitle, column headers.
    pub const SUBTITLE: f64 = 16.0;
    /// Axis labels.
    pub const AXIS: f64 = 17.0;
    /// Tick labels, legend.
    pub const TICK: f64 = 15.5;
}

/// Estimated width in px of `text` at plotters size `size` (sans-serif averages about
/// 0.55 em per character, bold about 0.62).
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * 0.55 * size / 1.24
}

/// Like [`text_width`] for bold text.
pub fn bold_text_width(text: &str, size: f64) -> f64 {
    text_width(text, size) * 0.62 / 0.55
}

/// Splits `text` into lines no wider than `width` px at `size`, at spaces (not at
/// no-break spaces).
pub fn wrap(text: &str, size: f64, width: f64) -> Vec<String> {
    wrap_measured(text, width, |s| text_width(s, size))
}

/// [`wrap`] for bold text.
pub fn wrap_bold(text: &str, size: f64, width: f64) -> Vec<String> {
    wrap_measured(text, width, |s| bold_text_width(s, size))
}

fn wrap_measured(text: &str, width: f64, measure: impl Fn(&str) -> f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if !line.is_empty() && measure(&candidate) > width {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Horizontal and vertical text anchors.
#[derive(Debug, Clone, Copy)]
pub enum Anchor {
    /// Left end at the point, vertically centred.
    Left,
    /// Right end at the point, vertically centred.
    Right,
    /// Centred on the point horizontally, top at the point.
    Top,
    /// Centred on the point in both directions.
    Center,
}

/// One SVG document being drawn.
pub struct Canvas<'a> {
    area: DrawingArea<SVGBackend<'a>, Shift>,
    file: String,
}

fn round(p: Px) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

impl<'a> Canvas<'a> {
    /// A white canvas of `size` px writing into `svg`.
    pub fn new(svg: &'a mut String, size: (u32, u32), file: &str) -> Result<Canvas<'a>> {
        let area = SVGBackend::with_string(svg, size).into_drawing_area();
        let c = Canvas {
            area,
            file: file.to_string(),
        };
        c.area.fill(&WHITE).map_err(|e| c.err(e))?;
        Ok(c)
    }

    fn err(&self, e: impl std::fmt::Display) -> Error {
        Error::Io {
            path: self.file.clone(),
            message: format!("cannot draw the figure: {e}"),
        }
    }

    /// Finishes the document.
    pub fn finish(self) -> Result<()> {
        self.area.present().map_err(|e| self.err(e))
    }

    /// A polyline with a line style, clipped to `clip`.
    pub fn line(
        &self,
        path: &[Px],
        clip: &Rect,
        color: RGBAColor,
        width: u32,
        dash: Dash,
    ) -> Result<()> {
        for run in clip_path(&decimate(path, 1.2), clip) {
            for piece in dash_path(&run, pattern(dash)) {
                let pts: Vec<(i32, i32)> = piece.into_iter().map(round).collect();
                self.area
                    .draw(&PathElement::new(pts, color.stroke_width(width)))
                    .map_err(|e| self.err(e))?;
            }
        }
        Ok(())
    }

    /// A straight segment.
    pub fn segment(&self, a: Px, b: Px, color: RGBAColor, width: u32, dash: Dash) -> Result<()> {
        let r = Rect {
            x0: a.0.min(b.0) - 1.0,
            y0: a.1.min(b.1) - 1.0,
            x1: a.0.max(b.0) + 1.0,
            y1: a.1.max(b.1) + 1.0,
        };
        self.line(&[a, b], &r, color, width, dash)
    }

    /// A rectangle, filled or outlined.
    pub fn rect(&self, r: &Rect, color: RGBAColor, filled: bool) -> Result<()> {
        let style = if filled {
            color.filled()
        } else {
            color.stroke_width(1)
        };
        self.area
            .draw(&Rectangle::new(
                [round((r.x0, r.y0)), round((r.x1, r.y1))],
                style,
            ))
            .map_err(|e| self.err(e))
    }

    /// A filled polygon.
    pub fn polygon(&self, pts: &[Px], color: RGBAColor) -> Result<()> {
        let pts: Vec<(i32, i32)> = pts.iter().copied().map(round).collect();
        self.area
            .draw(&Polygon::new(pts, color.filled()))
            .map_err(|e| self.err(e))
    }

    /// Text at `at`.
    pub fn text(
        &self,
        s: &str,
        at: Px,
        size: f64,
        color: RGBColor,
        anchor: Anchor,
        bold: bool,
    ) -> Result<()> {
        self.text_styled(s, at, size, color, anchor, bold, FontTransform::None)
    }

    /// Text turned a quarter anticlockwise (a y-axis label), centred on `at`.
    pub fn vertical_text(&self, s: &str, at: Px, size: f64, color: RGBColor) -> Result<()> {
        self.text_styled(
            s,
            at,
            size,
            color,
            Anchor::Center,
            false,
            FontTransform::Rotate270,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn text_styled(
        &self,
        s: &str,
        at: Px,
        size: f64,
        color: RGBColor,
        anchor: Anchor,
        bold: bool,
        transform: FontTransform,
    ) -> Result<()> {
        if s.is_empty() {
            return Ok(());
        }
        let pos = match anchor {
            Anchor::Left => Pos::new(HPos::Left, VPos::Center),
            Anchor::Right => Pos::new(HPos::Right, VPos::Center),
            Anchor::Top => Pos::new(HPos::Center, VPos::Top),
            Anchor::Center => Pos::new(HPos::Center, VPos::Center),
        };
        let style = if bold {
            FontStyle::Bold
        } else {
            FontStyle::Normal
        };
        let font = FontDesc::new(FontFamily::SansSerif, size, style).transform(transform);
        let ts = TextStyle {
            font,
            color: color.to_backend_color(),
            pos,
        };
        self.area
            .draw(&Text::new(s.to_string(), round(at), ts))
            .map_err(|e| self.err(e))
    }
}

/// What a legend entry shows before its words.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Key {
    /// A line sample in a colour, width and style.
    Line(RGBColor, u32, Dash),
    /// A filled swatch (a band, a bar, a histogram).
    Swatch(RGBColor, f64),
    /// A bracket |—| (a rise-time mark).
    Bracket(RGBColor),
    /// A triangle (a peak).
    Peak(RGBColor),
    /// No glyph (a statement such as "no overshoot").
    None,
}

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The key glyph.
    pub key: Key,
    /// The words.
    pub label: String,
}

/// Legend line height, px.
const LEGEND_LINE: f64 = 18.0;

/// Height in px of `entries` laid out in a column `width` px wide.
pub fn legend_height(entries: &[Entry], width: f64) -> f64 {
    entries
        .iter()
        .map(|e| wrap(&e.label, font::TICK, width - 40.0).len().max(1) as f64 * LEGEND_LINE + 4.0)
        .sum()
}

/// Draws `entries` top-down from `(x, y)` in a column `width` px wide, labels wrapped.
pub fn legend(c: &Canvas, entries: &[Entry], x: f64, y: f64, width: f64) -> Result<()> {
    let mut y = y;
    for e in entries {
        let lines = wrap(&e.label, font::TICK, width - 40.0);
        let mid = y + LEGEND_LINE / 2.0;
        let (kx0, kx1) = (x, x + 30.0);
        match e.key {
            Key::Line(color, w, dash) => {
                c.segment((kx0, mid), (kx1, mid), color.to_rgba(), w, dash)?;
            }
            Key::Swatch(color, alpha) => {
                let r = Rect {
                    x0: kx0 + 4.0,
                    y0: mid - 6.0,
                    x1: kx1 - 4.0,
                    y1: mid + 6.0,
                };
                c.rect(&r, color.mix(alpha), true)?;
                c.rect(&r, color.to_rgba(), false)?;
            }
            Key::Bracket(color) => {
                let k = color.to_rgba();
                c.segment((kx0 + 3.0, mid), (kx1 - 3.0, mid), k, 2, Dash::Solid)?;
                c.segment(
                    (kx0 + 3.0, mid - 5.0),
                    (kx0 + 3.0, mid + 5.0),
                    k,
                    2,
                    Dash::Solid,
                )?;
                c.segment(
                    (kx1 - 3.0, mid - 5.0),
                    (kx1 - 3.0, mid + 5.0),
                    k,
                    2,
                    Dash::Solid,
                )?;
            }
            Key::Peak(color) => {
                let cx = 0.5 * (kx0 + kx1);
                c.polygon(
                    &[
                        (cx - 5.0, mid - 4.0),
                        (cx + 5.0, mid - 4.0),
                        (cx, mid + 4.0),
                    ],
                    color.to_rgba(),
                )?;
            }
            Key::None => {}
        }
        let tx = x + 38.0;
        for (i, line) in lines.iter().enumerate() {
            c.text(
                line,
                (tx, mid + i as f64 * LEGEND_LINE),
                font::TICK,
                INK,
                Anchor::Left,
                false,
            )?;
        }
        y += lines.len().max(1) as f64 * LEGEND_LINE + 4.0;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on_length(pieces: &[Vec<Px>]) -> f64 {
        pieces
            .iter()
            .flat_map(|p| p.windows(2))
            .map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt())
            .sum()
    }

    #[test]
    fn dashes_follow_the_pattern_along_the_path() {
        // 30 px in three samples, pattern 8 on / 5 off: on 0–8, 13–21, 26–30.
        let path = [(0.0, 0.0), (10.0, 0.0), (30.0, 0.0)];
        let pieces = dash_path(&path, &[8.0, 5.0]);
        assert_eq!(pieces.len(), 3);
        assert!((on_length(&pieces) - 20.0).abs() < 1e-9);
        assert_eq!(pieces[1].first(), Some(&(13.0, 0.0)));
        // The sample at 10 px lies inside the first off gap: the pieces are straight.
        assert_eq!(pieces[0], vec![(0.0, 0.0), (8.0, 0.0)]);
        // Solid: the path itself.
        assert_eq!(dash_path(&path, &[]), vec![path.to_vec()]);
    }

    #[test]
    fn clipping_keeps_the_inside_runs() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        // In, out through the top, back in.
        let path = [(1.0, 5.0), (5.0, -5.0), (9.0, 5.0)];
        let runs = clip_path(&path, &r);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(1.0, 5.0), (3.0, 0.0)]);
        assert_eq!(runs[1], vec![(7.0, 0.0), (9.0, 5.0)]);
        assert!(clip_path(&[(20.0, 20.0), (30.0, 30.0)], &r).is_empty());
    }

    #[test]
    fn decimation_keeps_ends_and_large_moves() {
        let path: Vec<Px> = (0..1000).map(|i| (f64::from(i) * 0.01, 0.0)).collect();
        let d = decimate(&path, 0.5);
        assert_eq!(d.first(), path.first());
        assert_eq!(d.last(), path.last());
        assert!(d.len() < 30, "{}", d.len());
    }

    #[test]
    fn wrapping_breaks_at_spaces_within_the_width() {
        let lines = wrap("plus frame rise 0.31 s from 10 to 90 %", 15.5, 120.0);
        assert!(lines.len() > 1);
        assert!(
            lines
                .iter()
                .all(|l| text_width(l, 15.5) <= 120.0 || !l.contains(' '))
        );
        assert_eq!(lines.join(" "), "plus frame rise 0.31 s from 10 to 90 %");
    }
}

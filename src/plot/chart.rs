//! Layout and drawing of the three kinds of chart.

use super::draw::{
    self, Anchor, Canvas, Entry, GRID, INK, Key, MUTED, Px, Rect, font, role_color, role_width,
};
use super::ticks::{AxisMap, Scale, Ticks, data_range, format_plain, nice_step, padded_range};
use super::{
    Axis, Bars, Chart, Dash, Figure, Histogram, Lines, Mark, Panel, Role, TimeView, WIDTH,
};
use crate::error::Result;
use plotters::style::{Color, RGBColor};

/// Left and right page margins, px.
const MARGIN: f64 = 16.0;
/// Width of the legend column, px.
const LEGEND_W: f64 = 236.0;
/// Gap between the data and the legend, px.
const LEGEND_GAP: f64 = 22.0;
/// Height of a line chart's plot box, px.
const PLOT_H: f64 = 190.0;
/// Height of a bar chart's or histogram's plot box, px.
const BIG_PLOT_H: f64 = 300.0;
/// Space under a plot box for x tick labels, px.
const X_TICKS: f64 = 24.0;
/// Space for the x-axis label, px.
const X_LABEL: f64 = 28.0;
/// Vertical gap between panels, px.
const ROW_GAP: f64 = 16.0;
/// Horizontal gap between the zoomed and the whole-run columns, px.
const COL_GAP: f64 = 44.0;
/// Column headers of a split view, px.
const HEADER: f64 = 24.0;
/// Line height of titles, px.
const TITLE_LINE: f64 = 25.0;
/// Line height of y-axis labels (rotated), px.
const Y_LABEL_LINE: f64 = 19.0;

/// Right edge of the data area.
fn data_right() -> f64 {
    f64::from(WIDTH) - MARGIN - LEGEND_W - LEGEND_GAP
}

/// `v` with `n` significant digits, in plain decimals.
fn sig(v: f64, n: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format_plain(v, 0);
    }
    let d = n - 1 - v.abs().log10().floor() as i32;
    format_plain(v, d.max(0) as usize)
}

/// [`sig`] without trailing zeros after the decimal point ("0.25", "2").
fn short(v: f64, n: i32) -> String {
    let s = sig(v, n);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

struct Titles {
    title: Vec<String>,
    subtitle: Vec<String>,
}

impl Titles {
    fn new(fig: &Figure) -> Titles {
        let w = f64::from(WIDTH) - 2.0 * MARGIN;
        Titles {
            title: draw::wrap_bold(&fig.title, font::TITLE, w),
            subtitle: draw::wrap(&fig.subtitle, font::SUBTITLE, w),
        }
    }

    fn height(&self) -> f64 {
        12.0 + TITLE_LINE * self.title.len() as f64 + 20.0 * self.subtitle.len() as f64 + 14.0
    }

    fn draw(&self, c: &Canvas) -> Result<()> {
        let mut y = 12.0 + TITLE_LINE / 2.0;
        for line in &self.title {
            c.text(line, (MARGIN, y), font::TITLE, INK, Anchor::Left, true)?;
            y += TITLE_LINE;
        }
        y -= 3.0;
        for line in &self.subtitle {
            c.text(
                line,
                (MARGIN, y),
                font::SUBTITLE,
                MUTED,
                Anchor::Left,
                false,
            )?;
            y += 20.0;
        }
        Ok(())
    }
}

pub fn render(fig: &Figure) -> Result<String> {
    let titles = Titles::new(fig);
    match &fig.chart {
        Chart::Lines(l) => lines(fig, &titles, l),
        Chart::Bars(b) => bars(fig, &titles, b),
        Chart::Histogram(h) => histogram(fig, &titles, h),
    }
}

// ---------------------------------------------------------------------------
// Shared pieces
// ---------------------------------------------------------------------------

/// A plot box with its two axis maps.
struct Frame {
    rect: Rect,
    x: AxisMap,
    y: AxisMap,
}

impl Frame {
    fn px(&self, p: (f64, f64)) -> Option<Px> {
        Some((
            self.rect.x0 + self.x.frac(p.0)? * self.rect.w(),
            self.rect.y1 - self.y.frac(p.1)? * self.rect.h(),
        ))
    }
    fn px_x(&self, x: f64) -> Option<f64> {
        Some(self.rect.x0 + self.x.frac(x)? * self.rect.w())
    }
    fn px_y(&self, y: f64) -> Option<f64> {
        Some(self.rect.y1 - self.y.frac(y)? * self.rect.h())
    }

    /// The data points as pixel runs, broken where a point cannot be drawn.
    fn runs(&self, points: &[(f64, f64)]) -> Vec<Vec<Px>> {
        let mut runs = vec![Vec::new()];
        for &p in points {
            match self.px(p) {
                Some(q) => runs.last_mut().map(|r| r.push(q)).unwrap_or_default(),
                None => {
                    if runs.last().is_some_and(|r| !r.is_empty()) {
                        runs.push(Vec::new());
                    }
                }
            }
        }
        runs.retain(|r| r.len() >= 2);
        runs
    }

    fn grid(&self, c: &Canvas, xt: &Ticks, yt: &Ticks) -> Result<()> {
        let r = &self.rect;
        let faint = RGBColor(0xf1, 0xf1, 0xf1).to_rgba();
        for t in &yt.ticks {
            if let Some(y) = self.px_y(t.value) {
                let col = if t.label.is_some() {
                    GRID.to_rgba()
                } else {
                    faint
                };
                c.segment((r.x0, y), (r.x1, y), col, 1, Dash::Solid)?;
            }
        }
        for t in &xt.ticks {
            if let Some(x) = self.px_x(t.value) {
                let col = if t.label.is_some() {
                    GRID.to_rgba()
                } else {
                    faint
                };
                c.segment((x, r.y0), (x, r.y1), col, 1, Dash::Solid)?;
            }
        }
        Ok(())
    }

    /// The x axis line, its ticks and labels; with `y_labels`, the y axis's too.
    fn axes(&self, c: &Canvas, xt: &Ticks, yt: &Ticks, y_labels: bool) -> Result<()> {
        let r = &self.rect;
        let axis = MUTED.to_rgba();
        c.segment((r.x0, r.y1), (r.x1, r.y1), axis, 1, Dash::Solid)?;
        c.segment((r.x0, r.y0), (r.x0, r.y1), axis, 1, Dash::Solid)?;
        for t in &xt.ticks {
            let Some(x) = self.px_x(t.value) else {
                continue;
            };
            let len = if t.label.is_some() { 5.0 } else { 3.0 };
            c.segment((x, r.y1), (x, r.y1 + len), axis, 1, Dash::Solid)?;
            if let Some(l) = &t.label {
                c.text(l, (x, r.y1 + 7.0), font::TICK, INK, Anchor::Top, false)?;
            }
        }
        for t in &yt.ticks {
            let Some(y) = self.px_y(t.value) else {
                continue;
            };
            let len = if t.label.is_some() { 5.0 } else { 3.0 };
            c.segment((r.x0 - len, y), (r.x0, y), axis, 1, Dash::Solid)?;
            if let (Some(l), true) = (&t.label, y_labels) {
                c.text(l, (r.x0 - 8.0, y), font::TICK, INK, Anchor::Right, false)?;
            }
        }
        Ok(())
    }
}

/// Ticks kept inside the mapped range (a log axis's decades can fall outside).
fn ticks_in(map: &AxisMap) -> Ticks {
    let mut t = map.ticks();
    t.ticks.retain(|k| {
        map.frac(k.value)
            .is_some_and(|f| (-1e-9..=1.0 + 1e-9).contains(&f))
    });
    t
}

/// The map of an axis over `values`: its fixed range, else the padded data range,
/// else a unit range (an empty panel).
fn fitted(axis: &Axis, values: impl Iterator<Item = f64>) -> AxisMap {
    let (lo, hi) = axis
        .range
        .or_else(|| padded_range(axis.scale, values))
        .unwrap_or(match axis.scale {
            Scale::Linear => (0.0, 1.0),
            Scale::Log => (1.0, 10.0),
        });
    AxisMap {
        scale: axis.scale,
        lo,
        hi,
    }
}

/// A y-axis label in one line where it fits along the box and the x tick band under
/// it, else in two.
fn y_label_lines(label: &str, height: f64) -> Vec<String> {
    let lines = draw::wrap(label, font::AXIS, height + X_TICKS);
    if lines.len() <= 2 {
        lines
    } else {
        vec![label.to_string()]
    }
}

fn max_label_width(t: &Ticks) -> f64 {
    t.labels()
        .iter()
        .map(|l| draw::text_width(l, font::TICK))
        .fold(0.0, f64::max)
}

fn draw_y_label(c: &Canvas, lines: &[String], x_right: f64, y_mid: f64) -> Result<()> {
    let n = lines.len() as f64;
    for (i, l) in lines.iter().enumerate() {
        let x = x_right - (n - i as f64 - 0.5) * Y_LABEL_LINE;
        c.vertical_text(l, (x, y_mid), font::AXIS, INK)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Line charts
// ---------------------------------------------------------------------------

/// Drawing order: the plus frame first (it is wider), set-points last (they are thin).
fn rank(role: Role) -> u8 {
    match role {
        Role::Plus => 0,
        Role::Other(_) => 1,
        Role::Cross => 2,
        Role::SetPoint => 3,
    }
}

fn mark_values(m: &Mark) -> Vec<f64> {
    match m {
        Mark::Level { y, .. } => vec![*y],
        Mark::Time { .. } => Vec::new(),
        Mark::Band { lo, hi, .. } => vec![*lo, *hi],
        Mark::Step(s) => {
            let (lo, hi) = s.band_edges();
            let mut v = vec![lo, hi, s.initial, s.target];
            v.extend(s.peak.map(|p| p.1));
            v
        }
    }
}

fn legend_entries(p: &Panel) -> Vec<Entry> {
    let mut out: Vec<Entry> = p
        .series
        .iter()
        .map(|s| {
            let mut label = s.label.clone();
            if p.y.scale == Scale::Log {
                let finite = || s.points.iter().filter(|q| q.1.is_finite());
                if finite().all(|q| q.1 <= 0.0) {
                    label.push_str(" (not drawn: no value above 0)");
                } else if finite().any(|q| q.1 <= 0.0) {
                    label.push_str(" (gaps where ≤ 0)");
                }
            }
            Entry {
                key: Key::Line(role_color(s.role), role_width(s.role).max(2), s.dash),
                label,
            }
        })
        .collect();
    for m in &p.marks {
        match m {
            Mark::Level {
                label, role, dash, ..
            } => out.push(Entry {
                key: Key::Line(role_color(*role), 1, *dash),
                label: label.clone(),
            }),
            Mark::Time { label, role, .. } => out.push(Entry {
                key: Key::Line(role_color(*role), 1, Dash::Dotted),
                label: label.clone(),
            }),
            Mark::Band { label, role, .. } => out.push(Entry {
                key: Key::Swatch(role_color(*role), 0.15),
                label: label.clone(),
            }),
            Mark::Step(s) => {
                let color = role_color(s.role);
                let band = format!("±{}\u{a0}%", short(100.0 * s.band, 2));
                out.push(Entry {
                    key: Key::Bracket(color),
                    label: match s.rise_time() {
                        Some(t) => format!("{}: rise {}\u{a0}s (10→90\u{a0}%)", s.label, sig(t, 3)),
                        None => format!("{}: does not reach 90\u{a0}% in the run", s.label),
                    },
                });
                out.push(Entry {
                    key: if s.peak.is_some() {
                        Key::Peak(color)
                    } else {
                        Key::None
                    },
                    label: match s.peak {
                        Some(_) if s.peak_at_end() => format!(
                            "{}: overshoot at least {}\u{a0}% (largest at the end of the run)",
                            s.label,
                            sig(s.overshoot_pct(), 3)
                        ),
                        Some(_) => format!(
                            "{}: overshoot {}\u{a0}%",
                            s.label,
                            sig(s.overshoot_pct(), 3)
                        ),
                        None => format!("{}: no overshoot", s.label),
                    },
                });
                out.push(Entry {
                    key: Key::Swatch(color, 0.15),
                    label: match s.settling_time() {
                        Some(t) => {
                            format!("{}: settles in {}\u{a0}s ({band} band)", s.label, sig(t, 3))
                        }
                        None => format!("{}: not inside the {band} band at the end", s.label),
                    },
                });
            }
        }
    }
    out
}

struct Column {
    x: AxisMap,
    x0: f64,
    x1: f64,
    header: Option<String>,
    /// An x interval shaded grey (where the zoomed column is).
    shade: Option<(f64, f64)>,
}

fn columns(l: &Lines, left: f64) -> Vec<Column> {
    let xs = || {
        l.panels
            .iter()
            .flat_map(|p| p.series.iter())
            .flat_map(|s| s.points.iter().map(|p| p.0))
    };
    let right = data_right();
    let tight = |scale: Scale| -> (f64, f64) {
        l.x.range
            .or_else(|| data_range(scale, xs()).filter(|(a, b)| b > a))
            .unwrap_or(match scale {
                Scale::Linear => (0.0, 1.0),
                Scale::Log => (1e-3, 1.0),
            })
    };
    let one = |scale: Scale| {
        let (lo, hi) = tight(scale);
        vec![Column {
            x: AxisMap { scale, lo, hi },
            x0: left,
            x1: right,
            header: None,
            shade: None,
        }]
    };
    match l.view {
        TimeView::Full => one(l.x.scale),
        TimeView::Log => one(Scale::Log),
        TimeView::Split { first } => {
            let (lo, hi) = tight(Scale::Linear);
            if !(first > 0.0 && lo + first < hi) {
                return one(Scale::Linear);
            }
            let split = left + 0.4 * (right - left - COL_GAP);
            let unit = if l.x.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", l.x.unit)
            };
            vec![
                Column {
                    x: AxisMap {
                        scale: Scale::Linear,
                        lo,
                        hi: lo + first,
                    },
                    x0: left,
                    x1: split,
                    header: Some(format!("first {}{unit}", short(first, 3))),
                    shade: None,
                },
                Column {
                    x: AxisMap {
                        scale: Scale::Linear,
                        lo,
                        hi,
                    },
                    x0: split + COL_GAP,
                    x1: right,
                    header: Some(format!("whole run, {}{unit}", short(hi - lo, 3))),
                    shade: Some((lo, lo + first)),
                },
            ]
        }
    }
}

struct Row<'a> {
    panel: &'a Panel,
    y: AxisMap,
    yt: Ticks,
    label: Vec<String>,
    legend: Vec<Entry>,
    height: f64,
}

fn lines(fig: &Figure, titles: &Titles, l: &Lines) -> Result<String> {
    let rows: Vec<Row> = l
        .panels
        .iter()
        .map(|p| {
            let values = p
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|q| q.1))
                .chain(p.marks.iter().flat_map(mark_values));
            let y = fitted(&p.y, values);
            let yt = ticks_in(&y);
            let label = y_label_lines(&p.y.label(yt.factor), PLOT_H);
            let legend = legend_entries(p);
            let height = PLOT_H.max(draw::legend_height(&legend, LEGEND_W) + 4.0);
            Row {
                panel: p,
                y,
                yt,
                label,
                legend,
                height,
            }
        })
        .collect();
    let label_w = rows.iter().map(|r| r.label.len()).max().unwrap_or(1) as f64 * Y_LABEL_LINE;
    let tick_w = rows
        .iter()
        .map(|r| max_label_width(&r.yt))
        .fold(0.0, f64::max);
    let left = MARGIN + label_w + 8.0 + tick_w + 10.0;
    let cols = columns(l, left);
    let split = cols.len() > 1;
    let top = titles.height() + if split { HEADER } else { 0.0 };
    let body: f64 = rows.iter().map(|r| r.height + X_TICKS).sum::<f64>()
        + ROW_GAP * rows.len().saturating_sub(1) as f64;
    let height = top + body + X_LABEL + 10.0;
    let mut svg = String::new();
    {
        let c = Canvas::new(&mut svg, (WIDTH, height.ceil() as u32), &fig.file_name)?;
        titles.draw(&c)?;
        if split {
            for col in &cols {
                if let Some(h) = &col.header {
                    let at = (0.5 * (col.x0 + col.x1), top - HEADER + 2.0);
                    c.text(h, at, font::SUBTITLE, MUTED, Anchor::Top, true)?;
                }
            }
        }
        let mut y0 = top;
        for row in &rows {
            let plot_top = y0 + 0.5 * (row.height - PLOT_H);
            for (k, col) in cols.iter().enumerate() {
                let frame = Frame {
                    rect: Rect {
                        x0: col.x0,
                        y0: plot_top,
                        x1: col.x1,
                        y1: plot_top + PLOT_H,
                    },
                    x: col.x,
                    y: row.y,
                };
                draw_lines_box(&c, &frame, row, col, k == 0)?;
            }
            draw_y_label(
                &c,
                &row.label,
                left - tick_w - 18.0,
                plot_top + 0.5 * PLOT_H,
            )?;
            draw::legend(&c, &row.legend, data_right() + LEGEND_GAP, y0, LEGEND_W)?;
            y0 += row.height + X_TICKS + ROW_GAP;
        }
        let label_y = y0 - ROW_GAP + 4.0;
        for col in &cols {
            let factor = ticks_in(&col.x).factor;
            let at = (0.5 * (col.x0 + col.x1), label_y);
            c.text(&l.x.label(factor), at, font::AXIS, INK, Anchor::Top, false)?;
        }
        c.finish()?;
    }
    Ok(svg)
}

fn draw_lines_box(c: &Canvas, f: &Frame, row: &Row, col: &Column, y_labels: bool) -> Result<()> {
    let xt = ticks_in(&f.x);
    let r = f.rect;
    f.grid(c, &xt, &row.yt)?;
    if let Some((a, b)) = col.shade
        && let (Some(xa), Some(xb)) = (f.px_x(a), f.px_x(b))
    {
        let shade = Rect {
            x0: xa.max(r.x0),
            y0: r.y0,
            x1: xb.min(r.x1),
            y1: r.y1,
        };
        c.rect(&shade, RGBColor(0x88, 0x88, 0x88).mix(0.12), true)?;
    }
    // Bands under the lines.
    for m in &row.panel.marks {
        let (lo, hi, role, from) = match m {
            Mark::Band { lo, hi, role, .. } => (*lo, *hi, *role, f.x.lo),
            Mark::Step(s) => {
                let (lo, hi) = s.band_edges();
                (lo, hi, s.role, s.start)
            }
            _ => continue,
        };
        if let (Some(ya), Some(yb)) = (f.px_y(hi), f.px_y(lo)) {
            let x0 = f.px_x(from).unwrap_or(r.x0).clamp(r.x0, r.x1);
            let band = Rect {
                x0,
                y0: ya.clamp(r.y0, r.y1),
                x1: r.x1,
                y1: yb.clamp(r.y0, r.y1),
            };
            if band.h() > 0.0 && band.w() > 0.0 {
                c.rect(&band, role_color(role).mix(0.15), true)?;
            }
        }
    }
    let mut order: Vec<usize> = (0..row.panel.series.len()).collect();
    order.sort_by_key(|&i| rank(row.panel.series[i].role));
    for i in order {
        let s = &row.panel.series[i];
        for run in f.runs(&s.points) {
            c.line(
                &run,
                &r,
                role_color(s.role).to_rgba(),
                role_width(s.role),
                s.dash,
            )?;
        }
    }
    for (k, m) in row.panel.marks.iter().enumerate() {
        draw_mark(c, f, m, k)?;
    }
    f.axes(c, &xt, &row.yt, y_labels)
}

/// Draws mark `m`, the `k`-th of its panel (rise brackets of several responses are
/// stacked 14 px apart about the half-step level so that they do not cover each other).
fn draw_mark(c: &Canvas, f: &Frame, m: &Mark, k: usize) -> Result<()> {
    let r = f.rect;
    match m {
        Mark::Level { y, role, dash, .. } => {
            if let Some(py) = f.px_y(*y) {
                c.line(
                    &[(r.x0, py), (r.x1, py)],
                    &r,
                    role_color(*role).to_rgba(),
                    1,
                    *dash,
                )?;
            }
        }
        Mark::Time { x, role, .. } => {
            if let Some(px) = f.px_x(*x) {
                c.line(
                    &[(px, r.y0), (px, r.y1)],
                    &r,
                    role_color(*role).to_rgba(),
                    1,
                    Dash::Dotted,
                )?;
            }
        }
        Mark::Band { .. } => {}
        Mark::Step(s) => {
            let color = role_color(s.role).to_rgba();
            let up = s.target >= s.initial;
            if let Some((t10, t90)) = s.rise
                && let (Some(a), Some(b), Some(y)) = (
                    f.px_x(t10),
                    f.px_x(t90),
                    f.px_y(0.5 * (s.initial + s.target)),
                )
            {
                let y = y + if up { -14.0 } else { 14.0 } * k as f64;
                c.line(&[(a, y), (b, y)], &r, color, 2, Dash::Solid)?;
                for x in [a, b] {
                    c.line(&[(x, y - 6.0), (x, y + 6.0)], &r, color, 2, Dash::Solid)?;
                }
            }
            if let Some((tp, vp)) = s.peak
                && let Some((x, y)) = f.px((tp, vp))
            {
                c.line(&[(r.x0, y), (r.x1, y)], &r, color, 1, Dash::Dotted)?;
                let d = if up { -1.0 } else { 1.0 };
                if x >= r.x0 && x <= r.x1 && y >= r.y0 - 1.0 && y <= r.y1 + 1.0 {
                    c.polygon(
                        &[
                            (x - 5.0, y + d * 11.0),
                            (x + 5.0, y + d * 11.0),
                            (x, y + d * 2.0),
                        ],
                        color,
                    )?;
                }
            }
            if let Some(ts) = s.settled_at
                && let Some(x) = f.px_x(ts)
            {
                c.line(&[(x, r.y0), (x, r.y1)], &r, color, 2, Dash::Dotted)?;
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Bar charts and histograms
// ---------------------------------------------------------------------------

fn bars(fig: &Figure, titles: &Titles, b: &Bars) -> Result<String> {
    let values = b.series.iter().flat_map(|s| s.bars.iter()).flat_map(|bar| {
        let (lo, hi) = bar.interval.unwrap_or((bar.value, bar.value));
        [bar.value, lo, hi]
    });
    let y = match (b.y.range, b.y.scale) {
        (Some(_), _) | (None, Scale::Log) => fitted(&b.y, values),
        (None, Scale::Linear) => {
            let hi = values.filter(|v| v.is_finite()).fold(0.0f64, f64::max);
            AxisMap {
                scale: Scale::Linear,
                lo: 0.0,
                hi: if hi > 0.0 { 1.08 * hi } else { 1.0 },
            }
        }
    };
    let yt = ticks_in(&y);
    let label = y_label_lines(&b.y.label(yt.factor), BIG_PLOT_H);
    let tick_w = max_label_width(&yt);
    let left = MARGIN + label.len() as f64 * Y_LABEL_LINE + 8.0 + tick_w + 10.0;
    let n = b.categories.len().max(1);
    let slot = (data_right() - left) / n as f64;
    let cat_lines: Vec<Vec<String>> = b
        .categories
        .iter()
        .map(|s| draw::wrap(s, font::TICK, slot - 6.0))
        .collect();
    let cat_h = cat_lines.iter().map(Vec::len).max().unwrap_or(1) as f64 * 18.0 + 10.0;
    let mut legend: Vec<Entry> = b
        .series
        .iter()
        .map(|s| Entry {
            key: Key::Swatch(role_color(s.role), 0.85),
            label: s.label.clone(),
        })
        .collect();
    if b.series
        .iter()
        .flat_map(|s| &s.bars)
        .any(|bar| bar.interval.is_some())
        && !b.intervals.is_empty()
    {
        legend.push(Entry {
            key: Key::Line(INK, 2, Dash::Solid),
            label: b.intervals.clone(),
        });
    }
    let top = titles.height();
    let height = top + BIG_PLOT_H.max(draw::legend_height(&legend, LEGEND_W)) + cat_h + 10.0;
    let mut svg = String::new();
    {
        let c = Canvas::new(&mut svg, (WIDTH, height.ceil() as u32), &fig.file_name)?;
        titles.draw(&c)?;
        let rect = Rect {
            x0: left,
            y0: top,
            x1: data_right(),
            y1: top + BIG_PLOT_H,
        };
        let frame = Frame {
            rect,
            x: AxisMap {
                scale: Scale::Linear,
                lo: 0.0,
                hi: 1.0,
            },
            y,
        };
        let no_x = Ticks {
            ticks: Vec::new(),
            factor: 0,
        };
        frame.grid(&c, &no_x, &yt)?;
        let base = frame.px_y(0.0).unwrap_or(rect.y1).clamp(rect.y0, rect.y1);
        let ns = b.series.len().max(1) as f64;
        let bar_w = 0.78 * slot / ns;
        for (si, s) in b.series.iter().enumerate() {
            let color = role_color(s.role);
            for (k, bar) in s.bars.iter().enumerate().take(n) {
                let x0 = left + k as f64 * slot + 0.11 * slot + si as f64 * bar_w;
                let xm = x0 + 0.5 * bar_w;
                let mut top_px = base;
                if let Some(yv) = frame.px_y(bar.value) {
                    let yv = yv.clamp(rect.y0, rect.y1);
                    let r = Rect {
                        x0: x0 + 1.0,
                        y0: yv.min(base),
                        x1: x0 + bar_w - 1.0,
                        y1: yv.max(base),
                    };
                    c.rect(&r, color.mix(0.85), true)?;
                    top_px = yv;
                }
                if let Some((lo, hi)) = bar.interval
                    && let (Some(a), Some(z)) = (frame.px_y(lo), frame.px_y(hi))
                {
                    let (a, z) = (a.clamp(rect.y0, rect.y1), z.clamp(rect.y0, rect.y1));
                    let k = INK.to_rgba();
                    let cap = (0.18 * bar_w).clamp(3.0, 9.0);
                    c.segment((xm, a), (xm, z), k, 2, Dash::Solid)?;
                    c.segment((xm - cap, a), (xm + cap, a), k, 2, Dash::Solid)?;
                    c.segment((xm - cap, z), (xm + cap, z), k, 2, Dash::Solid)?;
                    top_px = top_px.min(z);
                }
                if b.values && bar.value.is_finite() {
                    let decimals = (yt
                        .labels()
                        .iter()
                        .map(|l| l.split('.').nth(1).map_or(0, str::len))
                        .max()
                        .unwrap_or(0)
                        + 1)
                    .min(4);
                    let scale = 10f64.powi(yt.factor);
                    let text = format_plain(bar.value / scale, decimals);
                    c.text(
                        &text,
                        (xm, top_px - 11.0),
                        font::TICK * 0.9,
                        INK,
                        Anchor::Center,
                        false,
                    )?;
                }
            }
        }
        frame.axes(&c, &no_x, &yt, true)?;
        for (k, lines) in cat_lines.iter().enumerate() {
            let xm = left + (k as f64 + 0.5) * slot;
            for (i, l) in lines.iter().enumerate() {
                c.text(
                    l,
                    (xm, rect.y1 + 8.0 + 18.0 * i as f64),
                    font::TICK,
                    INK,
                    Anchor::Top,
                    false,
                )?;
            }
        }
        draw_y_label(&c, &label, left - tick_w - 18.0, top + 0.5 * BIG_PLOT_H)?;
        draw::legend(&c, &legend, data_right() + LEGEND_GAP, top, LEGEND_W)?;
        c.finish()?;
    }
    Ok(svg)
}

/// Common bin edges for every sample: 1-2-5 widths on a linear axis, equal ratios on
/// a log axis.
pub(crate) fn bin_edges(scale: Scale, values: impl Iterator<Item = f64>, bins: usize) -> Vec<f64> {
    let Some((lo, hi)) = data_range(scale, values) else {
        return Vec::new();
    };
    let bins = bins.max(1);
    match scale {
        Scale::Linear => {
            let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
            let step = nice_step(span, bins as f64);
            let first = (lo / step).floor() as i64;
            let mut last = (hi / step).ceil() as i64;
            if last == first {
                last += 1;
            }
            (first..=last).map(|i| i as f64 * step).collect()
        }
        Scale::Log => {
            let (lo, hi) = if hi > lo {
                (lo, hi)
            } else {
                (lo / 2.0, hi * 2.0)
            };
            let r = (hi / lo).powf(1.0 / bins as f64);
            let mut e: Vec<f64> = (0..=bins).map(|i| lo * r.powi(i as i32)).collect();
            // The top edge a hair above the largest value, so that it is counted.
            if let Some(top) = e.last_mut() {
                *top = hi * (1.0 + 1e-12);
            }
            e
        }
    }
}

/// Counts of `values` in the bins `edges` (each bin [a, b), the last one closed).
pub(crate) fn bin_counts(edges: &[f64], values: &[f64]) -> Vec<usize> {
    let mut counts = vec![0; edges.len().saturating_sub(1)];
    for &v in values {
        if !v.is_finite() || counts.is_empty() {
            continue;
        }
        let i = edges.partition_point(|&e| e <= v);
        if i == 0 {
            continue;
        }
        let bin = if i >= edges.len() {
            if v == edges[edges.len() - 1] {
                counts.len() - 1
            } else {
                continue;
            }
        } else {
            i - 1
        };
        counts[bin] += 1;
    }
    counts
}

fn histogram(fig: &Figure, titles: &Titles, h: &Histogram) -> Result<String> {
    let drawable = |v: &f64| v.is_finite() && (h.x.scale == Scale::Linear || *v > 0.0);
    let edges = match h.x.range {
        Some((lo, hi)) => bin_edges(h.x.scale, [lo, hi].into_iter(), h.bins),
        None => bin_edges(
            h.x.scale,
            h.series.iter().flat_map(|s| s.values.iter().copied()),
            h.bins,
        ),
    };
    let counts: Vec<Vec<usize>> = h
        .series
        .iter()
        .map(|s| {
            let kept: Vec<f64> = s.values.iter().copied().filter(drawable).collect();
            bin_counts(&edges, &kept)
        })
        .collect();
    let max = counts.iter().flatten().copied().max().unwrap_or(0);
    let x = match (edges.first(), edges.last()) {
        (Some(&lo), Some(&hi)) if hi > lo => AxisMap {
            scale: h.x.scale,
            lo,
            hi,
        },
        _ => fitted(&h.x, std::iter::empty()),
    };
    let y = AxisMap {
        scale: Scale::Linear,
        lo: 0.0,
        hi: (max.max(1) as f64) * 1.08,
    };
    let (xt, yt) = (ticks_in(&x), ticks_in(&y));
    let bin_text = match (h.x.scale, edges.get(1).zip(edges.first())) {
        (Scale::Linear, Some((b, a))) => {
            let unit = if h.x.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", h.x.unit)
            };
            format!("samples per bin of {}{unit}", short(b - a, 3))
        }
        (Scale::Log, Some((b, a))) => format!("samples per bin (×{} wide)", short(b / a, 3)),
        _ => "samples per bin".to_string(),
    };
    let label = y_label_lines(&bin_text, BIG_PLOT_H);
    let tick_w = max_label_width(&yt);
    let left = MARGIN + label.len() as f64 * Y_LABEL_LINE + 8.0 + tick_w + 10.0;
    let legend: Vec<Entry> = h
        .series
        .iter()
        .map(|s| {
            let left_out = s.values.iter().filter(|v| !drawable(v)).count();
            let n = s.values.len() - left_out;
            let mut label = format!("{} (n = {n}", s.label);
            if left_out > 0 {
                label.push_str(&format!(", {left_out} not drawable left out"));
            }
            label.push(')');
            Entry {
                key: Key::Swatch(role_color(s.role), 0.3),
                label,
            }
        })
        .collect();
    let top = titles.height();
    let height =
        top + BIG_PLOT_H.max(draw::legend_height(&legend, LEGEND_W)) + X_TICKS + X_LABEL + 10.0;
    let mut svg = String::new();
    {
        let c = Canvas::new(&mut svg, (WIDTH, height.ceil() as u32), &fig.file_name)?;
        titles.draw(&c)?;
        let rect = Rect {
            x0: left,
            y0: top,
            x1: data_right(),
            y1: top + BIG_PLOT_H,
        };
        let frame = Frame { rect, x, y };
        frame.grid(&c, &xt, &yt)?;
        for (s, counts) in h.series.iter().zip(&counts) {
            let color = role_color(s.role);
            let mut outline: Vec<Px> = Vec::new();
            for (i, &n) in counts.iter().enumerate() {
                let (Some(a), Some(b), Some(yv)) = (
                    frame.px_x(edges[i]),
                    frame.px_x(edges[i + 1]),
                    frame.px_y(n as f64),
                ) else {
                    continue;
                };
                outline.push((a, yv));
                outline.push((b, yv));
            }
            if let (Some(first), Some(last)) = (outline.first().copied(), outline.last().copied()) {
                let mut poly = vec![(first.0, rect.y1)];
                poly.extend(outline.iter().copied());
                poly.push((last.0, rect.y1));
                c.polygon(&poly, color.mix(0.3))?;
                let mut edge = poly.clone();
                edge.dedup();
                c.line(
                    &edge,
                    &Rect {
                        y1: rect.y1 + 1.0,
                        ..rect
                    },
                    color.to_rgba(),
                    2,
                    Dash::Solid,
                )?;
            }
        }
        frame.axes(&c, &xt, &yt, true)?;
        draw_y_label(&c, &label, left - tick_w - 18.0, top + 0.5 * BIG_PLOT_H)?;
        let at = (0.5 * (rect.x0 + rect.x1), rect.y1 + X_TICKS + 4.0);
        c.text(
            &h.x.label(xt.factor),
            at,
            font::AXIS,
            INK,
            Anchor::Top,
            false,
        )?;
        draw::legend(&c, &legend, data_right() + LEGEND_GAP, top, LEGEND_W)?;
        c.finish()?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_cover_every_value_once() {
        let values: Vec<f64> = (0..100).map(|i| f64::from(i) * 0.37 - 5.0).collect();
        let edges = bin_edges(Scale::Linear, values.iter().copied(), 10);
        assert!(
            edges.first().is_some_and(|&e| e <= -5.0) && edges.last().is_some_and(|&e| e >= 31.63)
        );
        assert_eq!(bin_counts(&edges, &values).iter().sum::<usize>(), 100);
        let logv: Vec<f64> = (1..=50).map(|i| 10f64.powf(f64::from(i) / 10.0)).collect();
        let edges = bin_edges(Scale::Log, logv.iter().copied(), 5);
        assert_eq!(edges.len(), 6);
        assert_eq!(bin_counts(&edges, &logv).iter().sum::<usize>(), 50);
        // Equal ratios: ten values per bin.
        assert!(
            bin_counts(&edges, &logv).iter().all(|&n| n == 10),
            "{:?}",
            bin_counts(&edges, &logv)
        );
    }

    #[test]
    fn significant_digits_in_plain_decimals() {
        assert_eq!(sig(0.031_24, 3), "0.0312");
        assert_eq!(sig(1.254, 3), "1.25");
        assert_eq!(sig(123.4, 3), "123");
        assert_eq!(sig(0.0, 3), "0");
    }
}

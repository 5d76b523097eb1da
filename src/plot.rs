//! SVG figures of the audit, drawn over plotters' SVG backend: panels of time series,
//! bar charts with interval whiskers, and overlaid histograms.
//!
//! A [`Figure`] is plain data, so that the audit builds its figures without touching
//! plotters and the tests can check what a figure contains. [`render_svg`] draws one
//! as an SVG document; every title, axis label, tick label and legend entry is an SVG
//! `<text>` element ([`svg_texts`] reads them back). No font file is read: text
//! widths are estimated, and the SVG names the font family (`sans-serif`).
//!
//! What a reader can rely on in every figure:
//! - **One colour per role** ([`Role`]): the plus frame blue, the cross frame
//!   vermilion, set-points black, in every figure of the report. Quantities that share
//!   a panel are told apart by line style ([`Dash`]). The plus frame's line is drawn
//!   wider and first, so where the cross frame's line lies on it both show.
//! - **Legends outside the data**, in a column right of each panel; step-response
//!   marks ([`StepMarks`]) say their numbers there.
//! - **Plain tick labels** with the unit, and any power of ten, on the axis label
//!   (see [`ticks`]); log axes ([`Scale::Log`]) where a quantity spans decades.
//! - **The transient visible**: [`TimeView::Split`] draws the first fraction of the
//!   run beside the whole run (with the zoomed interval shaded in the whole run);
//!   [`TimeView::Log`] puts time on a log axis.
//! - **A caption** ([`Figure::caption`]), shown under the figure by the HTML and
//!   markdown renderings of the report.

mod chart;
mod draw;
mod step;
pub mod ticks;

pub use step::StepMarks;
pub use ticks::Scale;

use crate::error::{Error, Result};

/// Width of every figure, px.
pub const WIDTH: u32 = 960;

/// Whom a line, bar or histogram belongs to: this decides its colour, the same in
/// every figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The plus frame (blue).
    Plus,
    /// The cross frame (vermilion).
    Cross,
    /// A set-point or reference (black, thin).
    SetPoint,
    /// Anything else: entry `n` of the remaining palette (green, purple, orange, sky
    /// blue, grey, then again).
    Other(u8),
}

/// How a line is drawn: quantities sharing a panel get different styles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Dash, dot.
    DashDot,
}

/// An axis: the quantity, its unit and its scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// What is measured ("roll φ", "time t").
    pub quantity: String,
    /// Its unit ("deg", "rad/s"; empty for a pure number).
    pub unit: String,
    /// Linear or log.
    pub scale: Scale,
    /// Fixed limits; `None` to fit the data.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis fitted to the data.
    pub fn linear(quantity: impl Into<String>, unit: impl Into<String>) -> Axis {
        Axis {
            quantity: quantity.into(),
            unit: unit.into(),
            scale: Scale::Linear,
            range: None,
        }
    }

    /// A log axis fitted to the positive data.
    pub fn log(quantity: impl Into<String>, unit: impl Into<String>) -> Axis {
        Axis {
            scale: Scale::Log,
            ..Axis::linear(quantity, unit)
        }
    }

    /// The same axis with fixed limits.
    pub fn with_range(mut self, lo: f64, hi: f64) -> Axis {
        self.range = Some((lo, hi));
        self
    }

    /// The axis label: "roll φ (deg)", with a pulled-out power of ten
    /// "pitch θ (×10⁻⁴ deg)".
    pub fn label(&self, factor: i32) -> String {
        let unit = match (ticks::factor_prefix(factor), self.unit.as_str()) {
            (f, "") => f,
            (f, u) if f.is_empty() => u.to_string(),
            (f, u) => format!("{f} {u}"),
        };
        if unit.is_empty() {
            self.quantity.clone()
        } else {
            format!("{} ({unit})", self.quantity)
        }
    }
}

/// One labelled line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text ("plus pitch θ").
    pub label: String,
    /// Whose it is (its colour).
    pub role: Role,
    /// Its line style.
    pub dash: Dash,
    /// (x, y) points in drawing order; a non-finite point breaks the line.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A line.
    pub fn new(
        label: impl Into<String>,
        role: Role,
        dash: Dash,
        points: Vec<(f64, f64)>,
    ) -> Series {
        Series {
            label: label.into(),
            role,
            dash,
            points,
        }
    }
}

/// A mark drawn on a panel, with its own legend entry.
#[derive(Debug, Clone, PartialEq)]
pub enum Mark {
    /// A horizontal line at `y`.
    Level {
        /// Where.
        y: f64,
        /// Legend text.
        label: String,
        /// Colour.
        role: Role,
        /// Line style.
        dash: Dash,
    },
    /// A vertical line at `x`.
    Time {
        /// Where.
        x: f64,
        /// Legend text.
        label: String,
        /// Colour.
        role: Role,
    },
    /// A shaded band between two levels.
    Band {
        /// Lower edge.
        lo: f64,
        /// Upper edge.
        hi: f64,
        /// Legend text.
        label: String,
        /// Colour.
        role: Role,
    },
    /// Step-response metrics: the ±band around the set-point, the rise interval, the
    /// peak and the settling time.
    Step(StepMarks),
}

/// One panel of a line chart: a y axis, lines and marks.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The y axis.
    pub y: Axis,
    /// The lines, in legend order.
    pub series: Vec<Series>,
    /// The marks.
    pub marks: Vec<Mark>,
}

impl Panel {
    /// A panel of lines without marks.
    pub fn new(y: Axis, series: Vec<Series>) -> Panel {
        Panel {
            y,
            series,
            marks: Vec::new(),
        }
    }
}

/// How the x (time) axis of a line chart is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeView {
    /// One linear axis over the whole run.
    Full,
    /// The first `first` x units (the transient) beside the whole run, both with the
    /// same y axis.
    Split {
        /// Length of the zoomed interval from the first sample.
        first: f64,
    },
    /// One log axis from the first positive x to the last: every decade of time gets
    /// the same width.
    Log,
}

/// Panels of lines stacked over a shared x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Lines {
    /// The x axis (its scale is used by [`TimeView::Full`]).
    pub x: Axis,
    /// Whole run, split, or log time.
    pub view: TimeView,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// One bar, with an optional interval (a whisker from `lo` to `hi`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    /// The bar's height.
    pub value: f64,
    /// The interval drawn as a whisker (e.g. a 95 % confidence interval).
    pub interval: Option<(f64, f64)>,
}

/// The bars of one series, one per category.
#[derive(Debug, Clone, PartialEq)]
pub struct BarSeries {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub role: Role,
    /// One bar per category, in category order.
    pub bars: Vec<Bar>,
}

/// Grouped bars: per category, one bar of each series side by side.
#[derive(Debug, Clone, PartialEq)]
pub struct Bars {
    /// Category names, left to right.
    pub categories: Vec<String>,
    /// The y axis (bars start at 0 on a linear axis).
    pub y: Axis,
    /// The series.
    pub series: Vec<BarSeries>,
    /// What the whiskers are, for the legend ("95 % Wilson interval"); empty for no
    /// legend entry.
    pub intervals: String,
    /// Print each bar's value above it.
    pub values: bool,
}

/// The values of one distribution.
#[derive(Debug, Clone, PartialEq)]
pub struct HistSeries {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub role: Role,
    /// The sample; non-finite values (and values ≤ 0 on a log axis) are not counted,
    /// and the legend says how many were left out.
    pub values: Vec<f64>,
}

/// Histograms of several samples on common bins, overlaid (translucent fill, outline
/// in the series' colour).
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// The x axis (log: bins of equal ratio).
    pub x: Axis,
    /// About how many bins (rounded to 1-2-5 bin widths on a linear axis).
    pub bins: usize,
    /// The samples.
    pub series: Vec<HistSeries>,
}

/// What a figure draws.
#[derive(Debug, Clone, PartialEq)]
pub enum Chart {
    /// Panels of lines.
    Lines(Lines),
    /// Grouped bars.
    Bars(Bars),
    /// Overlaid histograms.
    Histogram(Histogram),
}

/// A figure: titles, a caption, and what it draws.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name inside the figures folder, e.g. "roll45_plus.svg".
    pub file_name: String,
    /// Title (says frames, scenario and what is shown).
    pub title: String,
    /// Second title line (says model and options).
    pub subtitle: String,
    /// What the figure shows, in a sentence (under the figure in the report).
    pub caption: String,
    /// The drawing.
    pub chart: Chart,
}

impl Figure {
    /// The figure as a block of the report: rendered to SVG, anchored at `id`.
    pub fn to_document(&self, id: impl Into<String>) -> Result<crate::document::Figure> {
        Ok(crate::document::Figure {
            id: id.into(),
            file: self.file_name.clone(),
            title: self.title.clone(),
            svg: render_svg(self)?,
            caption: self.caption.clone(),
        })
    }
}

/// Draws `fig` as an SVG document.
pub fn render_svg(fig: &Figure) -> Result<String> {
    chart::render(fig)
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
/// order (with the XML escapes of `&`, `<`, `>`, `"`, `'` undone): what a reader sees.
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
                .replace("&quot;", "\"")
                .replace("&apos;", "'")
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

    /// One figure of each kind, with the awkward cases: a tiny cross-axis angle, a
    /// quantity spanning decades, a step with overshoot, a series at zero on a log axis.
    pub(crate) fn gallery() -> Vec<Figure> {
        let t: Vec<f64> = (0..=2000).map(|i| f64::from(i) * 0.005).collect();
        let (z, wn): (f64, f64) = (0.35, 18.0);
        let wd = wn * (1.0 - z * z).sqrt();
        let step = |t: f64, k: f64| {
            45.0 * (1.0
                - (-z * wn * k * t).exp()
                    * ((wd * k * t).cos() + z / (1.0 - z * z).sqrt() * (wd * k * t).sin()))
        };
        let plus: Vec<(f64, f64)> = t.iter().map(|&t| (t, step(t, 1.0))).collect();
        let cross: Vec<(f64, f64)> = t.iter().map(|&t| (t, step(t, 0.7))).collect();
        let tiny = |a: f64| -> Vec<(f64, f64)> {
            t.iter()
                .map(|&t| (t, -a * 2.6e-4 * (1.0 - (-t / 0.02).exp())))
                .collect()
        };
        let mark = |label: &str, role, pts: &[(f64, f64)]| {
            StepMarks::measure(label, role, pts, 0.0, 0.0, 45.0, 0.02).map(Mark::Step)
        };
        let attitude = Figure {
            file_name: "gallery_attitude.svg".into(),
            title: "plus and cross frames, roll45: roll against the set-point (test model)".into(),
            subtitle: "a second-order response, ζ = 0.35".into(),
            caption: "Roll of both frames with step-response marks.".into(),
            chart: Chart::Lines(Lines {
                x: Axis::linear("time t", "s"),
                view: TimeView::Split { first: 0.5 },
                panels: vec![
                    Panel {
                        y: Axis::linear("roll φ", "deg"),
                        series: vec![
                            Series::new("plus roll φ", Role::Plus, Dash::Solid, plus.clone()),
                            Series::new("cross roll φ", Role::Cross, Dash::Solid, cross.clone()),
                            Series::new(
                                "set-point",
                                Role::SetPoint,
                                Dash::Dashed,
                                vec![(0.0, 45.0), (10.0, 45.0)],
                            ),
                        ],
                        marks: [
                            mark("plus", Role::Plus, &plus),
                            mark("cross", Role::Cross, &cross),
                        ]
                        .into_iter()
                        .flatten()
                        .collect(),
                    },
                    Panel::new(
                        Axis::linear("cross-axis angle", "deg"),
                        vec![
                            Series::new("plus pitch θ", Role::Plus, Dash::Solid, tiny(1.0)),
                            Series::new("plus yaw ψ", Role::Plus, Dash::Dashed, tiny(0.5)),
                            Series::new("cross pitch θ", Role::Cross, Dash::Dotted, tiny(0.8)),
                            Series::new("cross yaw ψ", Role::Cross, Dash::DashDot, tiny(0.3)),
                        ],
                    ),
                    Panel::new(
                        Axis::log("|Ω_r|", "rad/s"),
                        vec![
                            Series::new(
                                "plus |Ω_r|",
                                Role::Plus,
                                Dash::Solid,
                                t.iter()
                                    .map(|&t| (t, 200.0 * (-t * 3.0).exp() + 1e-4))
                                    .collect(),
                            ),
                            Series::new(
                                "cross |Ω_r|",
                                Role::Cross,
                                Dash::Solid,
                                t.iter().map(|&t| (t, 0.0)).collect(),
                            ),
                        ],
                    ),
                ],
            }),
        };
        let log_time = Figure {
            file_name: "gallery_logtime.svg".into(),
            title: "log time axis".into(),
            subtitle: String::new(),
            caption: "The same response on a log time axis.".into(),
            chart: Chart::Lines(Lines {
                x: Axis::linear("time t", "s"),
                view: TimeView::Log,
                panels: vec![Panel::new(
                    Axis::linear("roll φ", "deg"),
                    vec![
                        Series::new("plus roll φ", Role::Plus, Dash::Solid, plus),
                        Series::new("cross roll φ", Role::Cross, Dash::Solid, cross),
                    ],
                )],
            }),
        };
        let bars = Figure {
            file_name: "gallery_bars.svg".into(),
            title: "fraction of samples in which each claim holds".into(),
            subtitle: String::new(),
            caption: "Verdict fractions with intervals.".into(),
            chart: Chart::Bars(Bars {
                categories: ["C1", "C2", "C3", "C4 (hover power)"]
                    .map(String::from)
                    .to_vec(),
                y: Axis::linear("fraction holding", "").with_range(0.0, 1.0),
                series: vec![
                    BarSeries {
                        label: "paper model".into(),
                        role: Role::Plus,
                        bars: [0.9, 0.1, 0.5, 1.0]
                            .map(|v: f64| Bar {
                                value: v,
                                interval: Some(((v - 0.08).max(0.0), (v + 0.08).min(1.0))),
                            })
                            .to_vec(),
                    },
                    BarSeries {
                        label: "reference model".into(),
                        role: Role::Cross,
                        bars: [0.7, 0.0, 0.45, 1.0]
                            .map(|v: f64| Bar {
                                value: v,
                                interval: Some(((v - 0.1).max(0.0), (v + 0.1).min(1.0))),
                            })
                            .to_vec(),
                    },
                ],
                intervals: "95 % interval".into(),
                values: true,
            }),
        };
        let sample = |mean: f64, sd: f64, n: u32| -> Vec<f64> {
            // A deterministic normal-looking sample: sums of 12 uniform fractions.
            (0..n)
                .map(|i| {
                    let u: f64 = (0..12)
                        .map(|k| (f64::from(i * 12 + k) * 0.618_033_988_75) % 1.0)
                        .sum();
                    mean + sd * (u - 6.0)
                })
                .collect()
        };
        let mut with_nan = sample(1.6, 0.25, 400);
        with_nan.push(f64::NAN);
        let hist = Figure {
            file_name: "gallery_histogram.svg".into(),
            title: "largest cross-axis angle over 400 perturbed vehicles".into(),
            subtitle: String::new(),
            caption: "Two distributions overlaid.".into(),
            chart: Chart::Histogram(Histogram {
                x: Axis::linear("largest cross-axis angle", "deg"),
                bins: 24,
                series: vec![
                    HistSeries {
                        label: "plus".into(),
                        role: Role::Plus,
                        values: sample(2.0, 0.3, 400),
                    },
                    HistSeries {
                        label: "cross".into(),
                        role: Role::Cross,
                        values: with_nan,
                    },
                ],
            }),
        };
        let jr: Vec<f64> = (0..=8)
            .map(|i| 1e-6 * 10f64.powf(f64::from(i) * 0.5))
            .collect();
        let sweep = Figure {
            file_name: "gallery_sweep.svg".into(),
            title: "largest |Ω_r| against the rotor inertia J_r".into(),
            subtitle: String::new(),
            caption: "A sweep over four decades on log axes.".into(),
            chart: Chart::Lines(Lines {
                x: Axis::log("rotor inertia J_r", "kg·m²"),
                view: TimeView::Full,
                panels: vec![Panel {
                    y: Axis::log("largest |Ω_r|", "rad/s"),
                    series: vec![
                        Series::new(
                            "plus",
                            Role::Plus,
                            Dash::Solid,
                            jr.iter().map(|&j| (j, 3e-3 / j)).collect(),
                        ),
                        Series::new(
                            "cross",
                            Role::Cross,
                            Dash::Dashed,
                            jr.iter().map(|&j| (j, 1e-4 / j.sqrt())).collect(),
                        ),
                    ],
                    marks: vec![Mark::Time {
                        x: 4.5e-3,
                        label: "Table 1's J_r".into(),
                        role: Role::SetPoint,
                    }],
                }],
            }),
        };
        vec![attitude, log_time, bars, hist, sweep]
    }

    /// Draws the gallery into the temp dir (to look at) and checks what a reader sees.
    #[test]
    fn gallery_draws_with_readable_text() {
        let dir = std::env::temp_dir().join("quadspec-figure-gallery");
        let _ = std::fs::create_dir_all(&dir);
        for fig in gallery() {
            let svg = render_svg(&fig).expect("draws");
            let _ = std::fs::write(dir.join(&fig.file_name), &svg);
            let texts = svg_texts(&svg);
            assert!(texts.contains(&fig.title), "{}: no title", fig.file_name);
            for t in &texts {
                assert!(
                    !t.starts_with("-0") && !t.starts_with("\u{2212}0 ") && t != "\u{2212}0",
                    "{}: {t}",
                    fig.file_name
                );
                assert!(
                    !t.contains("e-") && !t.contains("e0"),
                    "{}: exponent in {t}",
                    fig.file_name
                );
            }
        }
    }

    #[test]
    fn attitude_figure_says_its_metrics_and_pulls_out_the_factor() {
        let svg = render_svg(&gallery()[0]).expect("draws");
        // Legend entries wrap: read the words in order.
        let texts = svg_texts(&svg).join(" ");
        let has = |s: &str| texts.contains(s);
        assert!(
            has("plus: rise") && has("cross: overshoot") && has("settles in"),
            "{texts:?}"
        );
        assert!(has("cross-axis angle (×10⁻⁴ deg)"), "{texts:?}");
        assert!(has("first 0.5 s") && has("whole run, 10 s"), "{texts:?}");
        assert!(
            has("cross |Ω_r| (not drawn: no value above 0)"),
            "{texts:?}"
        );
        // Log ticks at powers of ten.
        assert!(has("10⁻²") || has("0.01"), "{texts:?}");
    }

    #[test]
    fn histogram_and_bars_say_counts_and_left_out_values() {
        let g = gallery();
        let texts = svg_texts(&render_svg(&g[3]).expect("draws")).join(" ");
        assert!(
            texts.contains("cross (n = 400, 1 not drawable left out)"),
            "{texts:?}"
        );
        assert!(texts.contains("samples per bin of 0.05 deg"), "{texts:?}");
        let texts = svg_texts(&render_svg(&g[2]).expect("draws"));
        for s in ["C1", "95 % interval", "reference model", "0.90", "1.0"] {
            assert!(texts.iter().any(|t| t == s), "{s}: {texts:?}");
        }
    }

    #[test]
    fn axis_labels_carry_unit_and_factor() {
        assert_eq!(Axis::linear("roll φ", "deg").label(0), "roll φ (deg)");
        assert_eq!(
            Axis::linear("pitch θ", "deg").label(-4),
            "pitch θ (×10⁻⁴ deg)"
        );
        assert_eq!(Axis::linear("fraction", "").label(0), "fraction");
        assert_eq!(Axis::linear("count", "").label(3), "count (×10³)");
    }
}

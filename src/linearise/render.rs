//! Text and CSV renderings: pole tables, named matrices, the linearisation report.

use super::*;

/// Poles and ranks of one frame, model and loop at one trim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleTable {
    /// Frame name.
    pub frame: String,
    /// Model name.
    pub model: String,
    /// Closed loop (set-point inputs) or open loop (wrench inputs).
    pub closed_loop: bool,
    /// The trim.
    pub trim: TrimPoint,
    /// Sorted poles.
    pub poles: Vec<Pole>,
    /// The largest eigenpair residual.
    pub max_residual: f64,
    /// Controllability from the inputs.
    pub controllability: RankReport,
    /// Observability from the outputs.
    pub observability: RankReport,
    /// Outputs used for observability.
    pub outputs: Vec<String>,
    /// Closed loop with derivative on measurement at hover: the largest relative
    /// distance from a root of I s³ + K_d s² + K_p s + K_i to a pole.
    pub attitude_mismatch: Option<f64>,
}

impl PoleTable {
    /// The table of a linear model.
    pub fn new(lin: &Linearisation, spec: &LinSpec) -> Result<PoleTable> {
        let poles = poles(&lin.a)?;
        let max_residual = poles.iter().map(|p| p.residual).fold(0.0, f64::max);
        let decoupled = spec.closed_loop
            && spec.trim == TrimKind::Hover
            && spec.controller.derivative == DerivativeMode::Measurement;
        Ok(PoleTable {
            frame: lin.frame.name().to_string(),
            model: lin.model.name().to_string(),
            closed_loop: lin.closed_loop,
            trim: lin.trim.clone(),
            max_residual,
            controllability: controllability(&lin.a, &lin.b)?,
            observability: observability(&lin.a, &lin.c)?,
            outputs: lin.outputs.clone(),
            attitude_mismatch: decoupled.then(|| attitude_pole_mismatch(&spec.params, &poles)),
            poles,
        })
    }

    /// Fixed-precision plain text: the poles, the residual check, the ranks.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} / {} / {} loop / trim {}",
            self.frame,
            self.model,
            if self.closed_loop { "closed" } else { "open" },
            self.trim.kind
        );
        s.push_str(&render_poles(&self.poles));
        let _ = writeln!(
            s,
            "eigenpairs: max ‖Av − λv‖/‖A‖_F {} {:.0e}",
            if self.max_residual <= EIGEN_RESIDUAL_TOL {
                "≤"
            } else {
                ">"
            },
            EIGEN_RESIDUAL_TOL
        );
        if let Some(m) = self.attitude_mismatch {
            let _ = writeln!(
                s,
                "attitude poles vs roots of I s³ + Kd s² + Kp s + Ki: max relative distance {} {ATTITUDE_POLE_TOLERANCE:e}",
                if m <= ATTITUDE_POLE_TOLERANCE {
                    "≤"
                } else {
                    ">"
                }
            );
        }
        for (name, r) in [
            ("controllable", &self.controllability),
            ("observable", &self.observability),
        ] {
            let _ = writeln!(
                s,
                "{name}: rank {} of {} (smallest accepted σ {}, {} staircase steps)",
                r.rank,
                r.states,
                r.smallest_accepted()
                    .map_or("-".into(), |v| format!("{v:.4e}")),
                r.steps.len()
            );
        }
        s
    }
}

pub(super) fn opt(v: Option<f64>, width: usize) -> String {
    match v {
        Some(x) => format!("{x:>width$.6}"),
        None => format!("{:>width$}", "-"),
    }
}

/// The poles as a fixed-precision table.
pub fn render_poles(poles: &[Pole]) -> String {
    let mut s = format!(
        "{:>3} {:>14} {:>14} {:>12} {:>10} {:>12}\n",
        "#", "Re λ (1/s)", "Im λ (rad/s)", "ωn (rad/s)", "ζ", "τ (s)"
    );
    for (k, p) in poles.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:>3} {:>14.6} {:>14.6} {:>12.6} {} {}",
            k + 1,
            snap6(p.real),
            snap6(p.imag),
            p.natural_frequency,
            opt(p.damping.map(snap6), 10),
            opt(p.time_constant, 12)
        );
    }
    s
}

/// The pole table of `frame` and `model` at hover with the paper parameters of the
/// frame and the model's default switches: closed loop (set-point inputs, PID on
/// measurement) or open loop (wrench inputs); outputs [`DEFAULT_OUTPUTS`].
pub fn hover_pole_table(frame: Frame, model: Model, closed_loop: bool) -> Result<PoleTable> {
    let mut spec = LinSpec::new(frame, model);
    spec.closed_loop = closed_loop;
    pole_table(&spec)
}

/// The pole table of any spec.
pub fn pole_table(spec: &LinSpec) -> Result<PoleTable> {
    PoleTable::new(&linearise(spec)?, spec)
}

/// ∂Ω_r/∂(u2, u3, u4) at hover, rad/s per N·m, for `frame` with its paper parameters:
/// what the first-order model sees of Ω_r for roll, pitch and yaw moment commands
/// (the D row of the output `omega_r`, open loop, wrench inputs).
pub fn omega_r_sensitivity(frame: Frame) -> Result<[f64; 3]> {
    let mut spec = LinSpec::new(frame, Model::Paper);
    spec.outputs = vec!["omega_r".into()];
    let lin = linearise(&spec)?;
    Ok([lin.d[(0, 1)], lin.d[(0, 2)], lin.d[(0, 3)]])
}

/// Entries below this fraction of a matrix's largest entry print as `0` in
/// [`render_matrix`]: round-off of exact zeros (B B⁺ = I holds to ~1e−16).
pub const RENDER_ZERO: f64 = 1e-12;

/// A matrix with row and column names, 4 significant digits; entries below
/// [`RENDER_ZERO`] of the largest print as `0` (the CSV and JSON keep every bit).
pub fn render_matrix(m: &DMatrix<f64>, rows: &[String], cols: &[String]) -> String {
    let floor = RENDER_ZERO * m.amax();
    let label = rows.iter().map(|r| r.len()).max().unwrap_or(0).max(1);
    let width = cols
        .iter()
        .map(|c| c.chars().count())
        .max()
        .unwrap_or(0)
        .max(11);
    let mut s = format!("{:label$}", "");
    for c in cols {
        let _ = write!(s, " {c:>width$}");
    }
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        let _ = write!(s, "{r:label$}");
        for j in 0..m.ncols() {
            let v = m[(i, j)];
            if v.abs() <= floor {
                let _ = write!(s, " {:>width$}", "0");
            } else {
                let _ = write!(s, " {v:>width$.4e}");
            }
        }
        s.push('\n');
    }
    s
}

/// A matrix as CSV: a header row of column names, then one row per named row.
pub fn matrix_csv(m: &DMatrix<f64>, rows: &[String], cols: &[String]) -> String {
    let mut s = String::from("row");
    for c in cols {
        let _ = write!(s, ",{c}");
    }
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        s.push_str(r);
        for j in 0..m.ncols() {
            let _ = write!(s, ",{:e}", m[(i, j)]);
        }
        s.push('\n');
    }
    s
}

/// The JSON document of `quadspec linearise --json`.
#[derive(Debug, Clone, Serialize)]
pub struct LinearisationReport {
    /// Frame name.
    pub frame: String,
    /// Model name.
    pub model: String,
    /// Closed loop.
    pub closed_loop: bool,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// A, row-major.
    pub a: Vec<Vec<f64>>,
    /// B, row-major.
    pub b: Vec<Vec<f64>>,
    /// C, row-major.
    pub c: Vec<Vec<f64>>,
    /// D, row-major.
    pub d: Vec<Vec<f64>>,
    /// Poles, ranks and the trim.
    pub table: PoleTable,
}

pub(super) fn rows_of(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

impl LinearisationReport {
    /// The report of a linear model and its table.
    pub fn new(lin: &Linearisation, table: PoleTable) -> Self {
        LinearisationReport {
            frame: lin.frame.name().to_string(),
            model: lin.model.name().to_string(),
            closed_loop: lin.closed_loop,
            states: lin.states.clone(),
            inputs: lin.inputs.clone(),
            outputs: lin.outputs.clone(),
            a: rows_of(&lin.a),
            b: rows_of(&lin.b),
            c: rows_of(&lin.c),
            d: rows_of(&lin.d),
            table,
        }
    }

    /// Pretty JSON (non-finite numbers cannot occur: every entry is checked by the
    /// eigen-solver's input check).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

//! The open-loop input as data: what its values are ([`InputKind`]), how it is held
//! between rows ([`Hold`]), and a logged time series read from CSV ([`InputTable`],
//! [`parse_csv`]) with every fault reported by line and column.

use super::*;

/// Row times within this many seconds (times 1 + |t|) of a step boundary count as on it:
/// a time written with nine decimals, or summed from steps of dt, lands within round-off
/// (about 1e−15 (1 + |t|)) of the boundary it means, far inside this; no step is this
/// short.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The zero-order hold takes its limit from the left for a derivative evaluated within
/// this fraction of a step of the step's end (RK4's and dopri5's last stages sit exactly
/// at the end; the others at most 8/9 of the way, far from it).
pub const STEP_END_FRACTION: f64 = 1e-6;

/// What the input values are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputKind {
    /// Rotor speeds Ω_i, rad/s.
    RotorSpeeds,
    /// Squared rotor speeds Ω_i², rad²/s².
    OmegaSquared,
    /// Body wrench (u1, u2, u3, u4), N and N·m.
    Wrench,
}

impl InputKind {
    /// Every kind.
    pub const ALL: [InputKind; 3] = [
        InputKind::RotorSpeeds,
        InputKind::OmegaSquared,
        InputKind::Wrench,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            InputKind::RotorSpeeds => "rotor-speeds",
            InputKind::OmegaSquared => "omega-squared",
            InputKind::Wrench => "wrench",
        }
    }

    /// Number of values for a vehicle with `rotors` rotors.
    pub fn width(self, rotors: usize) -> usize {
        match self {
            InputKind::Wrench => 4,
            _ => rotors,
        }
    }

    /// The CSV column names of this kind's values.
    pub fn columns(self, rotors: usize) -> Vec<String> {
        match self {
            InputKind::RotorSpeeds => (1..=rotors).map(|i| format!("omega_{i}_rad_s")).collect(),
            InputKind::OmegaSquared => (1..=rotors)
                .map(|i| format!("omega_sq_{i}_rad2_s2"))
                .collect(),
            InputKind::Wrench => ["u1_n", "u2_nm", "u3_nm", "u4_nm"]
                .map(String::from)
                .to_vec(),
        }
    }
}
crate::error::name_enum!(InputKind, "input kind");

/// How a time series is held between rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Hold {
    /// Zero-order hold.
    #[default]
    Zoh,
    /// Linear interpolation.
    Linear,
}

impl Hold {
    /// Every mode.
    pub const ALL: [Hold; 2] = [Hold::Zoh, Hold::Linear];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Hold::Zoh => "zoh",
            Hold::Linear => "linear",
        }
    }
}
crate::error::name_enum!(Hold, "hold mode");

/// Names accepted for the time column, in order of preference.
pub const TIME_COLUMNS: [&str; 2] = ["t_s", "t"];

/// A parsed input time series.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// Where it came from (for messages and the summary).
    pub path: String,
    /// The columns used, time first.
    pub columns: Vec<String>,
    /// Row times, s, strictly increasing.
    pub times: Vec<f64>,
    /// Row values, row-major, `width` per row.
    pub values: Vec<f64>,
    /// Values per row.
    pub width: usize,
}

impl InputTable {
    /// The values of row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        &self.values[k * self.width..(k + 1) * self.width]
    }

    /// Zero-order hold at t: the last row at or before t (from the left: strictly
    /// before t), the first row before the first time.
    fn zoh_index(&self, t: f64, from_left: bool) -> usize {
        let eps = TIME_TOLERANCE * (1.0 + t.abs());
        let n = if from_left {
            self.times.partition_point(|&tk| tk < t - eps)
        } else {
            self.times.partition_point(|&tk| tk <= t + eps)
        };
        n.saturating_sub(1)
    }

    /// The held values at t into `out`.
    pub(super) fn eval(&self, t: f64, hold: Hold, from_left: bool, out: &mut [f64]) {
        let last = self.times.len() - 1;
        match hold {
            Hold::Zoh => out.copy_from_slice(self.row(self.zoh_index(t, from_left))),
            Hold::Linear => {
                if t <= self.times[0] {
                    out.copy_from_slice(self.row(0));
                } else if t >= self.times[last] {
                    out.copy_from_slice(self.row(last));
                } else {
                    let k = self.times.partition_point(|&tk| tk <= t).saturating_sub(1);
                    let (t0, t1) = (self.times[k], self.times[k + 1]);
                    let s = (t - t0) / (t1 - t0);
                    for ((o, a), b) in out.iter_mut().zip(self.row(k)).zip(self.row(k + 1)) {
                        *o = a + s * (b - a);
                    }
                }
            }
        }
    }
}

pub(super) fn input_error(path: &str, line: usize, column: usize, fault: InputFault) -> Error {
    Error::Input {
        path: path.into(),
        line,
        column,
        fault,
    }
}

/// Parses an input CSV (see the module docs) for `kind` on a vehicle with `rotors`
/// rotors; `path` names it in errors.
pub fn parse_csv(text: &str, path: &str, kind: InputKind, rotors: usize) -> Result<InputTable> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let wanted = kind.columns(rotors);
    if text.trim().is_empty() {
        return Err(input_error(
            path,
            1,
            1,
            InputFault::Empty {
                expected: wanted.join(", "),
            },
        ));
    }
    let lines: Vec<&str> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .collect();
    let header = Header::parse(lines[0], path, kind, &wanted)?;
    let last_data = lines
        .iter()
        .rposition(|l| !l.trim().is_empty())
        .unwrap_or(0);
    let mut times = Vec::new();
    let mut values = Vec::new();
    for (idx, raw) in lines.iter().enumerate().take(last_data + 1).skip(1) {
        let (t, row) = header.row(raw, idx + 1, times.last().copied())?;
        times.push(t);
        values.extend(row);
    }
    if times.is_empty() {
        return Err(input_error(path, 2, 1, InputFault::NoRows));
    }
    let mut columns = vec![header.names[header.time].to_string()];
    columns.extend(wanted);
    Ok(InputTable {
        path: path.into(),
        columns,
        times,
        values,
        width: kind.width(rotors),
    })
}

/// An input CSV's header: its column names, and where the time and the values are.
pub(super) struct Header<'a> {
    path: &'a str,
    names: Vec<&'a str>,
    time: usize,
    values: Vec<usize>,
}

impl<'a> Header<'a> {
    /// Checks the header line (names present and distinct, the time column and every
    /// column of `wanted` there) and finds the columns.
    fn parse(line: &'a str, path: &'a str, kind: InputKind, wanted: &[String]) -> Result<Self> {
        let names: Vec<&str> = line.split(',').map(str::trim).collect();
        let n = names.len();
        for (i, name) in names.iter().enumerate() {
            if name.is_empty() {
                return Err(input_error(path, 1, i + 1, InputFault::EmptyColumnName));
            }
            if names[..i].contains(name) {
                return Err(input_error(
                    path,
                    1,
                    i + 1,
                    InputFault::DuplicateColumn {
                        name: name.to_string(),
                    },
                ));
            }
        }
        let listing = names.join(", ");
        let time = TIME_COLUMNS
            .iter()
            .find_map(|t| names.iter().position(|h| h == t))
            .ok_or_else(|| {
                input_error(
                    path,
                    1,
                    n + 1,
                    InputFault::MissingTime {
                        header: listing.clone(),
                    },
                )
            })?;
        let values = wanted
            .iter()
            .map(|w| {
                names.iter().position(|h| h == w).ok_or_else(|| {
                    input_error(
                        path,
                        1,
                        n + 1,
                        InputFault::MissingColumn {
                            name: w.clone(),
                            kind: kind.name(),
                            header: listing.clone(),
                        },
                    )
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Header {
            path,
            names,
            time,
            values,
        })
    }

    /// The time and the values of data line `line` (`raw`), after a row at `previous`.
    fn row(&self, raw: &str, line: usize, previous: Option<f64>) -> Result<(f64, Vec<f64>)> {
        let (path, n) = (self.path, self.names.len());
        if raw.trim().is_empty() {
            return Err(input_error(path, line, 1, InputFault::EmptyLine));
        }
        let fields: Vec<&str> = raw.split(',').map(str::trim).collect();
        if fields.len() != n {
            return Err(input_error(
                path,
                line,
                fields.len().min(n) + 1,
                InputFault::FieldCount {
                    found: fields.len(),
                    expected: n,
                },
            ));
        }
        let cell = |c: usize| -> Result<f64> {
            // `parsed`: a number, but not a finite one.
            let fault = |parsed: bool| {
                let (column, text) = (self.names[c].to_string(), fields[c].to_string());
                let fault = if parsed {
                    InputFault::NotFinite { column, text }
                } else {
                    InputFault::NotANumber { column, text }
                };
                input_error(path, line, c + 1, fault)
            };
            match fields[c].parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(fault(true)),
                Err(_) => Err(fault(false)),
            }
        };
        let t = cell(self.time)?;
        let column = || self.names[self.time].to_string();
        let fault = match previous {
            None if t > TIME_TOLERANCE => Some(InputFault::LateStart {
                column: column(),
                time: t,
            }),
            Some(prev) if t <= prev => Some(InputFault::NotIncreasing {
                column: column(),
                time: t,
                previous: prev,
            }),
            _ => None,
        };
        if let Some(fault) = fault {
            return Err(input_error(path, line, self.time + 1, fault));
        }
        let values = self
            .values
            .iter()
            .map(|&c| cell(c))
            .collect::<Result<Vec<_>>>()?;
        Ok((t, values))
    }
}

/// Reads and parses an input CSV file.
pub fn read_csv(path: &str, kind: InputKind, rotors: usize) -> Result<InputTable> {
    parse_csv(&read_text(path, FileKind::Input)?, path, kind, rotors)
}

//! Vehicle parameters: the paper's Tables 1–3 in SI units, validated.
//!
//! | field | symbol | paper value | source |
//! |---|---|---|---|
//! | `mass` | m | 0.841 kg | Table 1 |
//! | `gravity` | g | 9.81 m/s² | not in the paper (assumed) |
//! | `arm_length` | L | 0.30 m | Table 1 ("30 Cm") |
//! | `kf` | K_f | 1.3328e−5 N·s² | Table 1, Eq 16 (F_i = K_f Ω_i²) |
//! | `kh` | K_h | 1.3858e−6 N·m·s² | Table 1, Eq 17 (M_i = K_h Ω_i²) |
//! | `jr` | J_r | 0.0045 kg·m² | Table 1, Eq 9 |
//! | `inertia` | (I_x, I_y, I_z) | plus (0.01105, 0.01111, 0.02179), cross (0.01121, 0.01114, 0.02179) kg·m² | Table 2 |
//! | `drag` | (K_dx, K_dy, K_dz) | plus (0.1465, 0.1465, 0.4044), cross (0.1040, 0.1040, 0.4044) | Table 1 (printed in kg/m: Eq 36's quadratic law; Eq 42 uses them in a linear law, kg/s) |
//! | `gains` | K_P, K_I, K_D per axis | roll, pitch (0.2082, 0.01214, 0.7931); yaw (0.0507, 0.00296, 0.1933) | Table 3 |
//! | `tau_m` | τ_m | 0 s (instantaneous motors, as in the paper) | assumption |
//! | `omega_min` | Ω_min | 0 rad/s | assumption |
//! | `thrust_to_weight` | n K_f Ω_max² / (m g) | 2 (`none`: no upper limit) | assumption |
//!
//! [`Params`] can only be built through [`Params::new`], which checks every rule; it
//! derefs to the plain [`ParamsSpec`] for reading. To change a value, take the spec,
//! edit it and validate again ([`Params::with`]).
//!
//! TOML: a file holds any subset of the fields of [`ParamsSpec`] (gains as
//! `[gains.roll]` tables, `thrust_to_weight = "none"` for no limit), applied over a base
//! (the paper's values for the chosen frame); an unknown key is an error.

use crate::error::{Error, Result, ensure_finite, ensure_non_negative, ensure_positive, num};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Deref;

/// PID gains of one axis (Table 3). The output is a moment in N·m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidGains {
    /// Proportional gain, N·m/rad.
    pub kp: f64,
    /// Integral gain, N·m/(rad·s).
    pub ki: f64,
    /// Derivative gain, N·m·s/rad.
    pub kd: f64,
}

/// Gains of the three attitude axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// Roll axis.
    pub roll: PidGains,
    /// Pitch axis.
    pub pitch: PidGains,
    /// Yaw axis.
    pub yaw: PidGains,
}

impl Gains {
    /// Table 3: identical for both frames.
    pub const PAPER: Gains = Gains {
        roll: PidGains {
            kp: 0.2082,
            ki: 0.01214,
            kd: 0.7931,
        },
        pitch: PidGains {
            kp: 0.2082,
            ki: 0.01214,
            kd: 0.7931,
        },
        yaw: PidGains {
            kp: 0.0507,
            ki: 0.00296,
            kd: 0.1933,
        },
    };

    /// The gains of axis 0 (roll), 1 (pitch) or 2 (yaw).
    pub fn axis(&self, k: usize) -> PidGains {
        match k {
            0 => self.roll,
            1 => self.pitch,
            _ => self.yaw,
        }
    }
}

/// Upper motor limit, as a thrust-to-weight ratio at full speed on every rotor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UpperLimit {
    /// n K_f Ω_max² = ratio · m g.
    ThrustToWeight(f64),
    /// No upper limit.
    None,
}

impl fmt::Display for UpperLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UpperLimit::ThrustToWeight(r) => write!(f, "{r}"),
            UpperLimit::None => write!(f, "none"),
        }
    }
}

impl std::str::FromStr for UpperLimit {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        if s.trim().eq_ignore_ascii_case("none") {
            return Ok(UpperLimit::None);
        }
        s.trim()
            .parse::<f64>()
            .map(UpperLimit::ThrustToWeight)
            .map_err(|_| {
                Error::invalid(
                    "thrust_to_weight",
                    s,
                    "must be a number greater than 1 or `none`",
                )
            })
    }
}

impl Serialize for UpperLimit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            UpperLimit::ThrustToWeight(r) => s.serialize_f64(*r),
            UpperLimit::None => s.serialize_str("none"),
        }
    }
}

impl<'de> Deserialize<'de> for UpperLimit {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Num(f64),
            Int(i64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Num(x) => Ok(UpperLimit::ThrustToWeight(x)),
            Raw::Int(x) => Ok(UpperLimit::ThrustToWeight(x as f64)),
            Raw::Text(t) if t.eq_ignore_ascii_case("none") => Ok(UpperLimit::None),
            Raw::Text(t) => Err(serde::de::Error::custom(format!(
                "must be a number greater than 1 or \"none\", got \"{t}\""
            ))),
        }
    }
}

/// The raw parameter values, SI units. Read through [`Params`]; see the module table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsSpec {
    /// m, kg (Table 1).
    pub mass: f64,
    /// g, m/s² (assumed: the paper gives none).
    pub gravity: f64,
    /// L, centre to rotor axis, m (Table 1).
    pub arm_length: f64,
    /// K_f, N·s² (Table 1, Eq 16).
    pub kf: f64,
    /// K_h, N·m·s² (Table 1, Eq 17).
    pub kh: f64,
    /// J_r, rotor inertia about its axis, kg·m² (Table 1, Eq 9).
    pub jr: f64,
    /// (I_x, I_y, I_z), kg·m² (Table 2).
    pub inertia: [f64; 3],
    /// (K_dx, K_dy, K_dz) (Table 1); kg/m in a quadratic law, kg/s in a linear one.
    pub drag: [f64; 3],
    /// Motor time constant τ_m, s; 0 = instantaneous (the paper).
    pub tau_m: f64,
    /// Lower motor limit Ω_min, rad/s.
    pub omega_min: f64,
    /// Upper motor limit as a thrust-to-weight ratio, or none.
    pub thrust_to_weight: UpperLimit,
    /// Attitude PID gains (Table 3).
    pub gains: Gains,
}

impl ParamsSpec {
    /// The paper's plus-frame values (Tables 1–3 plus the documented assumptions).
    pub const PAPER_PLUS: ParamsSpec = ParamsSpec {
        mass: 0.841,
        gravity: 9.81,
        arm_length: 0.30,
        kf: 1.3328e-5,
        kh: 1.3858e-6,
        jr: 0.0045,
        inertia: [0.01105, 0.01111, 0.02179],
        drag: [0.1465, 0.1465, 0.4044],
        tau_m: 0.0,
        omega_min: 0.0,
        thrust_to_weight: UpperLimit::ThrustToWeight(2.0),
        gains: Gains::PAPER,
    };

    /// The paper's cross-frame values: as plus but for inertia (Table 2) and horizontal
    /// drag (Table 1).
    pub const PAPER_CROSS: ParamsSpec = ParamsSpec {
        inertia: [0.01121, 0.01114, 0.02179],
        drag: [0.1040, 0.1040, 0.4044],
        ..ParamsSpec::PAPER_PLUS
    };
}

/// Validated parameters. Every value is finite; gravity is positive; mass, arm length,
/// K_f, K_h and the inertias are at least [`MIN_SIZE`]; J_r, drag, τ_m and Ω_min are not negative; the inertias
/// obey the triangle inequality (a physical body); the thrust-to-weight ratio exceeds 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Params(ParamsSpec);

impl Deref for Params {
    type Target = ParamsSpec;
    fn deref(&self) -> &ParamsSpec {
        &self.0
    }
}

impl Params {
    /// Validates `spec`; the error names the first field that breaks a rule.
    pub fn new(spec: ParamsSpec) -> Result<Params> {
        ensure_sizeable("mass", spec.mass)?;
        ensure_positive("gravity", spec.gravity)?;
        ensure_sizeable("arm_length", spec.arm_length)?;
        ensure_sizeable("kf", spec.kf)?;
        ensure_sizeable("kh", spec.kh)?;
        let weight = spec.mass * spec.gravity;
        if !weight.is_finite() {
            return Err(Error::invalid(
                "mass * gravity",
                num(weight),
                format!(
                    "the weight must be a finite number of newtons (mass = {}, gravity = {})",
                    num(spec.mass),
                    num(spec.gravity)
                ),
            ));
        }
        ensure_non_negative("jr", spec.jr)?;
        for (name, v) in ["inertia[0] (Ix)", "inertia[1] (Iy)", "inertia[2] (Iz)"]
            .iter()
            .zip(spec.inertia)
        {
            ensure_sizeable(name, v)?;
        }
        let [ix, iy, iz] = spec.inertia;
        for (pair, a, b, name, c) in [
            ("Ix + Iy", ix, iy, "Iz", iz),
            ("Iy + Iz", iy, iz, "Ix", ix),
            ("Iz + Ix", iz, ix, "Iy", iy),
        ] {
            if a + b < c {
                return Err(Error::invalid(
                    "inertia",
                    format!("[{ix}, {iy}, {iz}]"),
                    format!(
                        "must obey the triangle inequality of a physical body (each principal inertia at most the sum of the other two), but {pair} = {} < {name} = {c}",
                        a + b
                    ),
                ));
            }
        }
        for (name, v) in ["drag[0] (Kdx)", "drag[1] (Kdy)", "drag[2] (Kdz)"]
            .iter()
            .zip(spec.drag)
        {
            ensure_non_negative(name, v)?;
        }
        ensure_non_negative("tau_m", spec.tau_m)?;
        ensure_non_negative("omega_min", spec.omega_min)?;
        if let UpperLimit::ThrustToWeight(r) = spec.thrust_to_weight {
            ensure_finite("thrust_to_weight", r)?;
            if r <= 1.0 {
                return Err(Error::invalid(
                    "thrust_to_weight",
                    num(r),
                    "must be greater than 1 (or `none`), else the vehicle cannot hover",
                ));
            }
        }
        for (axis, g) in [
            ("roll", spec.gains.roll),
            ("pitch", spec.gains.pitch),
            ("yaw", spec.gains.yaw),
        ] {
            for (k, v) in [("kp", g.kp), ("ki", g.ki), ("kd", g.kd)] {
                ensure_non_negative(&format!("gains.{axis}.{k}"), v)?;
            }
        }
        Ok(Params(spec))
    }

    /// The paper's plus-frame parameters.
    pub fn paper_plus() -> Params {
        Params(ParamsSpec::PAPER_PLUS)
    }

    /// The paper's cross-frame parameters.
    pub fn paper_cross() -> Params {
        Params(ParamsSpec::PAPER_CROSS)
    }

    /// The plain values.
    pub fn spec(&self) -> ParamsSpec {
        self.0
    }

    /// A copy with `edit` applied, validated again.
    pub fn with(&self, edit: impl FnOnce(&mut ParamsSpec)) -> Result<Params> {
        let mut s = self.0;
        edit(&mut s);
        Params::new(s)
    }

    /// Weight m g, N.
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }

    /// Parses a TOML document holding any subset of the fields, applied over `base`.
    /// `origin` names the source in error messages (a path, or `<string>`).
    pub fn from_toml_str(text: &str, base: &Params, origin: &str) -> Result<Params> {
        let patch: ParamsPatch = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
        patch.apply(base)
    }

    /// The full parameter set as a TOML document (loads back to the same value).
    pub fn to_toml_string(&self) -> String {
        // Serialising plain numbers and tables cannot fail.
        toml::to_string(&self.0).unwrap_or_default()
    }
}

/// The smallest value accepted for the quantities the model divides by or scales
/// rotor speeds with (mass, arm length, K_f, K_h, inertias), SI units: far below any
/// vehicle (a 1 g drone has I ≈ 1e−7 kg·m², K_f ≈ 1e−8 N·s²), and far enough above 0
/// that the divisions stay finite (with m = 1e−300 kg, F/m overflowed to infinity for
/// finite states: found by properties/robustness.rs).
pub const MIN_SIZE: f64 = 1e-9;

/// Checks that `value` is finite and at least [`MIN_SIZE`].
fn ensure_sizeable(field: &str, value: f64) -> Result<f64> {
    ensure_positive(field, value)?;
    if value >= MIN_SIZE {
        Ok(value)
    } else {
        Err(Error::invalid(
            field,
            value,
            format!("must be at least {MIN_SIZE:e} (SI units): smaller is not a vehicle"),
        ))
    }
}

/// One-line rendering of a TOML parse error, with line and column.
/// One-line rendering of a TOML parse error, with line and column, and the dotted key
/// (`params.mass`) the error is about when the line shows one.
pub fn toml_error(origin: &str, text: &str, e: &toml::de::Error) -> Error {
    let msg = e.message().trim().replace('\n', " ");
    let (key, place) = match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            (
                key_at(text, span.start),
                format!(" (line {line}, column {col})"),
            )
        }
        None => (None, String::new()),
    };
    let message = match key {
        // A top-level key the parser's message already names needs no prefix.
        Some(k) if k.contains('.') || !msg.contains(&format!("`{k}`")) => {
            format!("`{k}`: {msg}{place}")
        }
        _ => format!("{msg}{place}"),
    };
    Error::Config {
        path: origin.to_string(),
        message,
    }
}

/// The dotted key of the `key = value` line holding byte `offset`, prefixed by the
/// table header above it (`[params.gains.roll]`, `[[rotors]]`); `None` when that line
/// is not a plain `key = value` line.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let start = text.get(..offset)?.rfind('\n').map_or(0, |i| i + 1);
    let line = text[start..].lines().next().unwrap_or("");
    let (lhs, _) = line.split_once('=')?;
    let key = lhs.trim().replace(['"', '\'', ' '], "");
    let plain = |k: &str| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    };
    if !plain(&key) {
        return None;
    }
    let header = text[..start].lines().rev().find_map(|l| {
        let l = l.trim();
        l.starts_with('[').then(|| {
            l.trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .replace(['"', '\'', ' '], "")
        })
    });
    match header {
        Some(h) if plain(&h) => Some(format!("{h}.{key}")),
        _ => Some(key),
    }
}

/// Partial gains of one axis, as read from TOML.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidPatch {
    pub kp: Option<f64>,
    pub ki: Option<f64>,
    pub kd: Option<f64>,
}

impl PidPatch {
    fn apply(&self, g: &mut PidGains) {
        if let Some(v) = self.kp {
            g.kp = v;
        }
        if let Some(v) = self.ki {
            g.ki = v;
        }
        if let Some(v) = self.kd {
            g.kd = v;
        }
    }
}

/// Partial gains, as read from TOML.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainsPatch {
    pub roll: Option<PidPatch>,
    pub pitch: Option<PidPatch>,
    pub yaw: Option<PidPatch>,
}

/// Any subset of [`ParamsSpec`], as read from TOML; unknown keys are rejected.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsPatch {
    pub mass: Option<f64>,
    pub gravity: Option<f64>,
    pub arm_length: Option<f64>,
    pub kf: Option<f64>,
    pub kh: Option<f64>,
    pub jr: Option<f64>,
    pub inertia: Option<[f64; 3]>,
    pub drag: Option<[f64; 3]>,
    pub tau_m: Option<f64>,
    pub omega_min: Option<f64>,
    pub thrust_to_weight: Option<UpperLimit>,
    pub gains: Option<GainsPatch>,
}

impl ParamsPatch {
    /// The patch applied over `base`, validated.
    pub fn apply(&self, base: &Params) -> Result<Params> {
        let mut s = base.spec();
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(v) = self.$f { s.$f = v; } )* };
        }
        set!(
            mass,
            gravity,
            arm_length,
            kf,
            kh,
            jr,
            inertia,
            drag,
            tau_m,
            omega_min,
            thrust_to_weight
        );
        if let Some(g) = self.gains {
            if let Some(p) = g.roll {
                p.apply(&mut s.gains.roll);
            }
            if let Some(p) = g.pitch {
                p.apply(&mut s.gains.pitch);
            }
            if let Some(p) = g.yaw {
                p.apply(&mut s.gains.yaw);
            }
        }
        Params::new(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_values_are_valid() {
        assert!(Params::new(ParamsSpec::PAPER_PLUS).is_ok());
        assert!(Params::new(ParamsSpec::PAPER_CROSS).is_ok());
    }

    #[test]
    fn toml_round_trip() {
        let p = Params::paper_cross();
        let text = p.to_toml_string();
        let q = Params::from_toml_str(&text, &Params::paper_plus(), "<test>").unwrap();
        assert_eq!(p, q);
    }

    #[test]
    fn unknown_key_is_rejected() {
        let e = Params::from_toml_str("mas = 1.0", &Params::paper_plus(), "<test>").unwrap_err();
        assert!(e.to_string().contains("mas"), "{e}");
    }

    #[test]
    fn zero_mass_names_the_field() {
        let e = Params::paper_plus().with(|s| s.mass = 0.0).unwrap_err();
        assert_eq!(e.to_string(), "invalid `mass` = 0: must be greater than 0");
    }

    #[test]
    fn triangle_inequality() {
        let e = Params::paper_plus()
            .with(|s| s.inertia = [0.01, 0.01, 0.03])
            .unwrap_err();
        assert!(e.to_string().contains("triangle"), "{e}");
    }
}

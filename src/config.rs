//! Run settings from a TOML file and from command-line flags (flags override the file).
//!
//! A file holds any subset of:
//!
//! ```toml
//! frame = "plus"            # plus, cross, hexa-plus, hexa-x, octa-plus, octa-x
//! model = "paper"           # paper, reference
//! scenario = "roll45"       # hover, roll45, pitch45, yaw45, diag45, forward, forward-diag
//! duration = 10.0           # s
//! dt = 0.001                # s
//! integrator = "rk4"        # euler, semi-implicit, rk4, dopri5
//! speed = 5.0               # m/s, forward scenarios
//!
//! [options]                 # modelling switches (defaults depend on the model)
//! drag = "linear"           # none, linear, quadratic, quadratic-per-axis
//! c9 = false
//! gyroscopic = true
//! reaction = false
//! limits = true
//! exact_euler_rates = false
//!
//! [controller]
//! derivative = "measurement"  # or "error"
//! filter_n = 100.0
//! collective = "constant"     # or "altitude-hold"
//! timing = "continuous"       # or a sample rate in Hz, e.g. "1000"
//!
//! [params]                  # any field of quadspec::params::ParamsSpec
//! mass = 0.841
//! thrust_to_weight = "none"
//! [params.gains.roll]
//! kp = 0.2082
//! ```
//!
//! # A user-defined frame
//! Instead of a preset `frame`, a file may give its own rotor layout as 4, 6 or 8
//! `[[rotors]]` tables: the hub position (x forward, y left, in m, body frame) and the
//! spin seen from above, `"cw"` or `"ccw"`. The frame is then named `custom`, its
//! parameters start from the paper's plus-frame values (give your own in `[params]`;
//! `arm_length` is not used for a custom layout) and it is checked like a preset: no
//! rotor at the centre, no two rotors at one place, and thrust, roll, pitch and yaw
//! independently controllable (not all rotors spinning one way). A preset `frame` and
//! `[[rotors]]` in the same file is an error; a `--frame` flag replaces the file's layout.
//!
//! ```toml
//! [[rotors]]
//! x = 0.3
//! y = 0.0
//! spin = "cw"
//! [[rotors]]
//! x = 0.0
//! y = -0.3
//! spin = "ccw"
//! # ... two more (or four or six more)
//! ```
//!
//! Unknown keys and wrong types are errors with line and column; an empty file and a
//! file that is not UTF-8 are errors too.

use crate::controller::{Collective, DerivativeMode, Timing};
use crate::dynamics::{DragLaw, Model, ModelOptions};
use crate::error::{Error, Result};
use crate::frame::{Frame, Rotor, Spin};
use crate::integrate::Integrator;
use crate::params::{ParamsPatch, toml_error};
use crate::scenario::{ScenarioKind, SimConfig};
use serde::Deserialize;

/// Modelling switches, each optional.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptionsPatch {
    /// Drag law name.
    pub drag: Option<String>,
    /// Eq 9 yaw term.
    pub c9: Option<bool>,
    /// Gyroscopic term.
    pub gyroscopic: Option<bool>,
    /// Reaction torque.
    pub reaction: Option<bool>,
    /// Motor limits.
    pub limits: Option<bool>,
    /// Paper model: η̇ = T ω.
    pub exact_euler_rates: Option<bool>,
}

/// Controller options, each optional.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerPatch {
    /// `measurement` or `error`.
    pub derivative: Option<String>,
    /// Filter coefficient N, 1/s.
    pub filter_n: Option<f64>,
    /// `constant` or `altitude-hold`.
    pub collective: Option<String>,
    /// `continuous` or a sample rate in Hz.
    pub timing: Option<String>,
}

/// Spin of a user-defined rotor, as written in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpinName {
    /// Clockwise seen from above.
    Cw,
    /// Counter-clockwise seen from above.
    Ccw,
}

/// One `[[rotors]]` entry of a user-defined frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorEntry {
    /// Hub x, m (forward).
    pub x: f64,
    /// Hub y, m (left).
    pub y: f64,
    /// `cw` or `ccw`, seen from above.
    pub spin: SpinName,
}

impl RotorEntry {
    /// As a [`Rotor`].
    pub fn rotor(&self) -> Rotor {
        Rotor {
            x: self.x,
            y: self.y,
            spin: match self.spin {
                SpinName::Cw => Spin::Clockwise,
                SpinName::Ccw => Spin::CounterClockwise,
            },
        }
    }
}

/// Every run setting, each optional: what a file or the flags say.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Frame name.
    pub frame: Option<String>,
    /// Model name.
    pub model: Option<String>,
    /// Scenario name.
    pub scenario: Option<String>,
    /// Duration, s.
    pub duration: Option<f64>,
    /// Step, s.
    pub dt: Option<f64>,
    /// Integrator name.
    pub integrator: Option<String>,
    /// Forward speed, m/s.
    pub speed: Option<f64>,
    /// Modelling switches.
    #[serde(default)]
    pub options: OptionsPatch,
    /// Controller options.
    #[serde(default)]
    pub controller: ControllerPatch,
    /// Parameters over the frame's paper values.
    #[serde(default)]
    pub params: ParamsPatch,
    /// A user-defined rotor layout (`[[rotors]]` tables) instead of a preset frame.
    pub rotors: Option<Vec<RotorEntry>>,
}

fn pick<T: Clone>(over: &Option<T>, base: &Option<T>) -> Option<T> {
    over.clone().or_else(|| base.clone())
}

/// Parses a TOML document into `T`; an empty document is an error; `origin` names the
/// source in messages (a path, or `<string>`).
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, origin: &str) -> Result<T> {
    if text.trim().is_empty() {
        return Err(Error::Config {
            path: origin.into(),
            message: "the file is empty".into(),
        });
    }
    toml::from_str(text).map_err(|e| toml_error(origin, text, &e))
}

/// Reads a UTF-8 TOML file into `T`; a non-UTF-8 byte is reported with its line and
/// column.
pub fn read_toml<T: serde::de::DeserializeOwned>(path: &str) -> Result<T> {
    let bytes = std::fs::read(path).map_err(|e| Error::Config {
        path: path.into(),
        message: format!("cannot read it: {e}"),
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        let col = at - bytes[..at].iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1) + 1;
        Error::Config {
            path: path.into(),
            message: format!(
                "not UTF-8 text: byte 0x{:02x} at line {line}, column {col} (save the file as UTF-8)",
                bytes.get(at).copied().unwrap_or(0)
            ),
        }
    })?;
    parse_toml(&text, path)
}

impl Settings {
    /// Parses a TOML document; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Settings> {
        parse_toml(text, origin)
    }

    /// Reads and parses a file (must be UTF-8 TOML).
    pub fn from_file(path: &str) -> Result<Settings> {
        read_toml(path)
    }

    /// `self` with every setting of `over` that is given taking precedence.
    pub fn overridden_by(&self, over: &Settings) -> Settings {
        let o = &over.options;
        let b = &self.options;
        let oc = &over.controller;
        let bc = &self.controller;
        let op = &over.params;
        let bp = &self.params;
        Settings {
            frame: pick(&over.frame, &self.frame),
            // A preset frame given on top replaces the layout underneath.
            rotors: if over.frame.is_some() || over.rotors.is_some() {
                over.rotors.clone()
            } else {
                self.rotors.clone()
            },
            model: pick(&over.model, &self.model),
            scenario: pick(&over.scenario, &self.scenario),
            duration: pick(&over.duration, &self.duration),
            dt: pick(&over.dt, &self.dt),
            integrator: pick(&over.integrator, &self.integrator),
            speed: pick(&over.speed, &self.speed),
            options: OptionsPatch {
                drag: pick(&o.drag, &b.drag),
                c9: pick(&o.c9, &b.c9),
                gyroscopic: pick(&o.gyroscopic, &b.gyroscopic),
                reaction: pick(&o.reaction, &b.reaction),
                limits: pick(&o.limits, &b.limits),
                exact_euler_rates: pick(&o.exact_euler_rates, &b.exact_euler_rates),
            },
            controller: ControllerPatch {
                derivative: pick(&oc.derivative, &bc.derivative),
                filter_n: pick(&oc.filter_n, &bc.filter_n),
                collective: pick(&oc.collective, &bc.collective),
                timing: pick(&oc.timing, &bc.timing),
            },
            params: ParamsPatch {
                mass: pick(&op.mass, &bp.mass),
                gravity: pick(&op.gravity, &bp.gravity),
                arm_length: pick(&op.arm_length, &bp.arm_length),
                kf: pick(&op.kf, &bp.kf),
                kh: pick(&op.kh, &bp.kh),
                jr: pick(&op.jr, &bp.jr),
                inertia: pick(&op.inertia, &bp.inertia),
                drag: pick(&op.drag, &bp.drag),
                tau_m: pick(&op.tau_m, &bp.tau_m),
                omega_min: pick(&op.omega_min, &bp.omega_min),
                thrust_to_weight: pick(&op.thrust_to_weight, &bp.thrust_to_weight),
                gains: pick(&op.gains, &bp.gains),
            },
        }
    }

    /// The run these settings describe, over the defaults of [`SimConfig::new`]
    /// (frame plus, paper model, scenario hover).
    pub fn resolve(&self) -> Result<SimConfig> {
        let frame: Frame = self.frame.as_deref().unwrap_or("plus").parse()?;
        if let (Some(name), Some(_)) = (&self.frame, &self.rotors) {
            return Err(Error::invalid(
                "frame",
                name,
                "give either a preset `frame` or a `[[rotors]]` layout, not both",
            ));
        }
        let model: Model = self.model.as_deref().unwrap_or("paper").parse()?;
        let scenario: ScenarioKind = self.scenario.as_deref().unwrap_or("hover").parse()?;
        let mut cfg = SimConfig::new(frame, model, scenario);
        cfg.rotors = self
            .rotors
            .as_ref()
            .map(|list| list.iter().map(RotorEntry::rotor).collect());
        cfg.params = self.params.apply(&cfg.params)?;
        if let Some(v) = self.duration {
            cfg.duration = v;
        }
        if let Some(v) = self.dt {
            cfg.dt = v;
        }
        if let Some(v) = self.speed {
            cfg.speed = v;
        }
        if let Some(v) = &self.integrator {
            cfg.integrator = v.parse::<Integrator>()?;
        }
        let o = &self.options;
        let m: &mut ModelOptions = &mut cfg.model;
        if let Some(v) = &o.drag {
            m.drag = v.parse::<DragLaw>()?;
        }
        macro_rules! flag {
            ($($f:ident),*) => { $( if let Some(v) = o.$f { m.$f = v; } )* };
        }
        flag!(c9, gyroscopic, reaction, limits, exact_euler_rates);
        let c = &self.controller;
        if let Some(v) = &c.derivative {
            cfg.controller.derivative = v.parse::<DerivativeMode>()?;
        }
        if let Some(v) = c.filter_n {
            cfg.controller.filter_n = v;
        }
        if let Some(v) = &c.collective {
            cfg.controller.collective = match v.trim() {
                "constant" => Collective::Constant,
                "altitude-hold" => Collective::ALTITUDE_HOLD,
                other => {
                    return Err(Error::UnknownName {
                        kind: "collective",
                        value: other.into(),
                        expected: "constant, altitude-hold".into(),
                    });
                }
            };
        }
        if let Some(v) = &c.timing {
            cfg.controller.timing = v.parse::<Timing>()?;
        }
        cfg.check()?;
        Ok(cfg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_override_the_file() {
        let file = Settings::from_toml_str(
            "frame = \"cross\"\ndt = 0.002\n[params]\njr = 0.001\n",
            "<t>",
        )
        .unwrap();
        let flags = Settings {
            dt: Some(0.0005),
            ..Default::default()
        };
        let cfg = file.overridden_by(&flags).resolve().unwrap();
        assert_eq!(cfg.frame, Frame::Cross);
        assert_eq!(cfg.dt, 0.0005);
        assert_eq!(cfg.params.jr, 0.001);
    }

    #[test]
    fn misspelt_key_is_an_error_with_position() {
        let e =
            Settings::from_toml_str("frame = \"plus\"\ndurration = 3.0\n", "cfg.toml").unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("durration") && msg.contains("line 2"), "{msg}");
    }

    #[test]
    fn a_custom_layout_of_the_plus_rotors_flies_as_the_plus_preset() {
        // A preset's keys come before the array of tables (after it they would belong
        // to the last rotor).
        let text = "scenario = \"roll45\"\nduration = 0.2\n\
                    [[rotors]]\nx = 0.3\ny = 0.0\nspin = \"cw\"\n\
                    [[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n\
                    [[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n\
                    [[rotors]]\nx = 0.0\ny = 0.3\nspin = \"ccw\"\n";
        let custom = Settings::from_toml_str(text, "<t>")
            .unwrap()
            .resolve()
            .unwrap();
        assert_eq!(custom.rotor_count(), 4);
        assert_eq!(custom.frame_name(), "custom");
        let preset = Settings::from_toml_str("scenario = \"roll45\"\nduration = 0.2\n", "<t>")
            .unwrap()
            .resolve()
            .unwrap();
        let a = crate::scenario::simulate_any(&custom, None).unwrap();
        let b = crate::scenario::simulate_any(&preset, None).unwrap();
        assert_eq!(a.frame, "custom");
        // The same rotors in the same order: the same run, bit for bit.
        assert_eq!(a.final_state, b.final_state);
        assert_eq!(a.max_abs_roll_deg.to_bits(), b.max_abs_roll_deg.to_bits());
        // A --frame flag replaces the file's layout.
        let flags = Settings {
            frame: Some("cross".into()),
            ..Default::default()
        };
        let over = Settings::from_toml_str(text, "<t>")
            .unwrap()
            .overridden_by(&flags)
            .resolve()
            .unwrap();
        assert_eq!((over.frame_name(), over.rotors.is_none()), ("cross", true));
    }

    #[test]
    fn a_custom_hexa_layout_is_accepted() {
        let mut text = String::from("duration = 0.05\n");
        for k in 0..6 {
            let a = -(k as f64) * std::f64::consts::TAU / 6.0;
            let spin = if k % 2 == 0 { "cw" } else { "ccw" };
            text.push_str(&format!(
                "[[rotors]]\nx = {}\ny = {}\nspin = \"{spin}\"\n",
                0.3 * a.cos(),
                0.3 * a.sin()
            ));
        }
        let cfg = Settings::from_toml_str(&text, "<t>")
            .unwrap()
            .resolve()
            .unwrap();
        assert_eq!(cfg.rotor_count(), 6);
        let s = crate::scenario::simulate_any(&cfg, None).unwrap();
        assert_eq!(s.final_state.rotor_speeds.len(), 6);
    }
}

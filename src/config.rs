//! Run settings from a TOML file and from command-line flags (flags override the file).
//!
//! One [`Settings`] type serves both run subcommands: `simulate` resolves it with
//! [`Settings::resolve`], `replay` with [`crate::replay::ReplayConfig::from_settings`];
//! a key of the other subcommand (`scenario`, `speed`, `step_deg`, `[controller]` and `[[rotors]]`
//! for `simulate`; `[input]` and `[initial]` for `replay`, documented in
//! [`crate::replay`]) is an error. Every table is declared once
//! (`settings_table!` in [`crate::params`]) with its keys and its merge.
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
//! step_deg = 45.0           # degrees, the step scenarios' angle (their names keep 45)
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
use crate::error::{Error, FileKind, Result};
use crate::frame::{Frame, Rotor, Spin};
use crate::integrate::Integrator;
use crate::params::{Merge, Params, ParamsPatch, settings_table, toml_error};
use crate::run::DEFAULT_INTEGRATOR;
use crate::scenario::{ScenarioKind, SimConfig};
use serde::Deserialize;

settings_table! {
    /// Modelling switches, each optional.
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
}

impl OptionsPatch {
    /// The switches given, applied over `m`.
    pub fn apply(&self, m: &mut ModelOptions) -> Result<()> {
        let OptionsPatch {
            drag,
            c9,
            gyroscopic,
            reaction,
            limits,
            exact_euler_rates,
        } = self;
        if let Some(v) = drag {
            m.drag = v.parse::<DragLaw>()?;
        }
        for (given, switch) in [
            (c9, &mut m.c9),
            (gyroscopic, &mut m.gyroscopic),
            (reaction, &mut m.reaction),
            (limits, &mut m.limits),
            (exact_euler_rates, &mut m.exact_euler_rates),
        ] {
            if let Some(v) = given {
                *switch = *v;
            }
        }
        Ok(())
    }
}

settings_table! {
    /// Controller options, each optional.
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

settings_table! {
    /// The `[input]` table of a replay (each key optional; see [`crate::replay`]).
    pub struct InputPatch {
        /// `rotor-speeds`, `omega-squared` or `wrench`.
        pub kind: Option<String>,
        /// Constant values.
        pub values: Option<Vec<f64>>,
        /// A CSV time series.
        pub file: Option<String>,
        /// `zoh` or `linear`.
        pub hold: Option<String>,
    }
}

settings_table! {
    /// The `[initial]` table of a replay (each key optional; see [`crate::replay`]).
    pub struct InitialPatch {
        /// x, y, z, m.
        pub position: Option<Vec<f64>>,
        /// vx, vy, vz, m/s.
        pub velocity: Option<Vec<f64>>,
        /// roll, pitch, yaw, degrees.
        pub euler_deg: Option<Vec<f64>>,
        /// w, x, y, z.
        pub quaternion: Option<Vec<f64>>,
        /// p, q, r, rad/s.
        pub body_rates: Option<Vec<f64>>,
        /// rad/s, one per rotor.
        pub rotor_speeds: Option<Vec<f64>>,
    }
}

/// The run subcommands, for the keys that belong to one of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    /// `quadspec simulate`: a closed-loop scenario.
    Simulate,
    /// `quadspec replay`: an open-loop input.
    Replay,
}

impl Command {
    /// The subcommand's name.
    pub fn name(self) -> &'static str {
        match self {
            Command::Simulate => "simulate",
            Command::Replay => "replay",
        }
    }
}

settings_table! {
    /// Every run setting, each optional: what a file or the flags say. One type for
    /// both run subcommands: the keys of the other one are errors
    /// ([`Settings::reject_keys_of_other_commands`]).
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
        /// Angle of the step scenarios, degrees.
        pub step_deg: Option<f64>,
        /// Modelling switches.
        pub options: OptionsPatch,
        /// Controller options.
        pub controller: ControllerPatch,
        /// Parameters over the frame's paper values.
        pub params: ParamsPatch,
        /// A user-defined rotor layout (`[[rotors]]` tables) instead of a preset frame.
        pub rotors: Option<Vec<RotorEntry>>,
        /// The open-loop input (replay).
        pub input: InputPatch,
        /// The initial state (replay).
        pub initial: InitialPatch,
    }
}

/// What the settings of every run resolve to, besides the run's own keys.
#[derive(Debug, Clone, PartialEq)]
pub struct Common {
    /// Frame preset.
    pub frame: Frame,
    /// The model and its switches.
    pub model: ModelOptions,
    /// Parameters.
    pub params: Params,
    /// Integration method.
    pub integrator: Integrator,
}

/// Reads a UTF-8 text file; `kind` names it in errors, and a byte that is not UTF-8
/// is reported with its line and column.
pub fn read_text(path: &str, kind: FileKind) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::Unreadable {
        kind,
        path: path.into(),
        message: e.to_string(),
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        let column = at
            - bytes[..at]
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |i| i + 1)
            + 1;
        Error::NotUtf8 {
            kind,
            path: path.into(),
            byte: bytes.get(at).copied().unwrap_or(0),
            line,
            column,
        }
    })
}

/// Parses a TOML document into `T`; an empty document is an error; `origin` names the
/// source in messages (a path, or `<string>`).
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, origin: &str) -> Result<T> {
    if text.trim().is_empty() {
        return Err(Error::EmptyConfig {
            path: origin.into(),
        });
    }
    toml::from_str(text).map_err(|e| toml_error(origin, text, &e))
}

/// Reads a UTF-8 TOML file into `T`.
pub fn read_toml<T: serde::de::DeserializeOwned>(path: &str) -> Result<T> {
    parse_toml(&read_text(path, FileKind::Config)?, path)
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

    /// `self` with every setting of `over` that is given taking precedence (tables
    /// merge key by key). A choice made in `over` replaces the whole choice in `self`:
    /// a preset `frame` replaces a layout, an input source (values or file) the other
    /// source, an attitude (Euler angles or quaternion) the other form.
    pub fn overridden_by(&self, over: &Settings) -> Settings {
        let mut merged = over.clone().merge(self.clone());
        if over.frame.is_some() || over.rotors.is_some() {
            merged.rotors = over.rotors.clone();
        }
        let (oi, on) = (&over.input, &over.initial);
        if oi.values.is_some() || oi.file.is_some() {
            merged.input.values = oi.values.clone();
            merged.input.file = oi.file.clone();
        }
        if on.euler_deg.is_some() || on.quaternion.is_some() {
            merged.initial.euler_deg = on.euler_deg.clone();
            merged.initial.quaternion = on.quaternion.clone();
        }
        merged
    }

    /// An error naming the first key given here that belongs to the other run
    /// subcommand than `command`.
    pub fn reject_keys_of_other_commands(&self, command: Command) -> Result<()> {
        let given = match command {
            Command::Simulate => [
                ("input", self.input != InputPatch::default()),
                ("initial", self.initial != InitialPatch::default()),
            ]
            .to_vec(),
            Command::Replay => [
                ("scenario", self.scenario.is_some()),
                ("speed", self.speed.is_some()),
                ("step_deg", self.step_deg.is_some()),
                ("controller", self.controller != ControllerPatch::default()),
                ("rotors", self.rotors.is_some()),
            ]
            .to_vec(),
        };
        match given.into_iter().find(|(_, given)| *given) {
            Some((key, _)) => Err(Error::NotForCommand {
                key,
                command: command.name(),
            }),
            None => Ok(()),
        }
    }

    /// The run these settings describe, over the defaults of [`SimConfig::new`]
    /// (frame plus, paper model, scenario hover); checked ([`SimConfig::check`]).
    pub fn resolve(&self) -> Result<SimConfig> {
        self.reject_keys_of_other_commands(Command::Simulate)?;
        let cfg = self.unchecked()?;
        cfg.check()?;
        Ok(cfg)
    }

    /// The settings every run shares, resolved: the frame preset, the model and its
    /// switches, the parameters over the frame's paper values, the integrator.
    pub fn common(&self) -> Result<Common> {
        let frame: Frame = self.frame.as_deref().unwrap_or("plus").parse()?;
        let model: Model = self.model.as_deref().unwrap_or("paper").parse()?;
        let mut options = ModelOptions::defaults(model);
        self.options.apply(&mut options)?;
        let params = self.params.apply(&frame.paper_params())?;
        let integrator = match &self.integrator {
            Some(v) => v.parse::<Integrator>()?,
            None => DEFAULT_INTEGRATOR,
        };
        Ok(Common {
            frame,
            model: options,
            params,
            integrator,
        })
    }

    /// The run these settings describe, its grid and vehicle not yet checked.
    pub(crate) fn unchecked(&self) -> Result<SimConfig> {
        let common = self.common()?;
        if let (Some(name), Some(_)) = (&self.frame, &self.rotors) {
            return Err(Error::invalid(
                "frame",
                name,
                "give either a preset `frame` or a `[[rotors]]` layout, not both",
            ));
        }
        let scenario: ScenarioKind = self.scenario.as_deref().unwrap_or("hover").parse()?;
        let mut cfg = SimConfig::new(common.frame, common.model.model, scenario);
        cfg.model = common.model;
        cfg.params = common.params;
        cfg.integrator = common.integrator;
        cfg.rotors = self
            .rotors
            .as_ref()
            .map(|list| list.iter().map(RotorEntry::rotor).collect());
        if let Some(v) = self.duration {
            cfg.duration = v;
        }
        if let Some(v) = self.dt {
            cfg.dt = v;
        }
        if let Some(v) = self.speed {
            cfg.speed = v;
        }
        if let Some(v) = self.step_deg {
            cfg.step_deg = v;
        }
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

//! `quadspec replay`: the flags of the open-loop run (see `quadspec::replay`) and its
//! report.

use crate::RunFlags;
use clap::Args;
use quadspec::config::{InitialPatch, InputPatch, Settings};
use quadspec::error::Result;
use quadspec::replay::ReplayConfig;
use std::io::Write;

/// A comma-separated list of numbers.
#[derive(Debug, Clone)]
pub struct List(Vec<f64>);

fn parse_list(s: &str) -> std::result::Result<List, String> {
    s.split(',')
        .map(|x| {
            x.trim().parse::<f64>().map_err(|_| {
                format!(
                    "`{}` is not a number (expected a comma-separated list)",
                    x.trim()
                )
            })
        })
        .collect::<std::result::Result<Vec<_>, _>>()
        .map(List)
}

#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("source").args(["rotor_speeds", "omega_squared", "wrench", "input"]))]
#[command(group = clap::ArgGroup::new("attitude").args(["euler_deg", "quaternion"]))]
pub struct ReplayArgs {
    /// Constant rotor-speed commands, rad/s, one per rotor (into the motor model).
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "A,B,C,D")]
    rotor_speeds: Option<List>,
    /// Constant Ω² commands, rad²/s², one per rotor.
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "A,B,C,D")]
    omega_squared: Option<List>,
    /// Constant body wrench u1 (N), u2, u3, u4 (N·m), through the mixer and the limits.
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "U1,U2,U3,U4")]
    wrench: Option<List>,
    /// A CSV time series: `t_s` and one column per input (see --input-kind).
    #[arg(long, value_name = "FILE.csv")]
    input: Option<String>,
    /// What the CSV columns are: rotor-speeds (omega_i_rad_s), omega-squared
    /// (omega_sq_i_rad2_s2) or wrench (u1_n, u2_nm, u3_nm, u4_nm) [default: rotor-speeds].
    #[arg(long, value_name = "KIND", conflicts_with_all = ["rotor_speeds", "omega_squared", "wrench"])]
    input_kind: Option<String>,
    /// Between CSV rows: zoh (zero-order hold) or linear (interpolation) [default: zoh].
    #[arg(long, value_name = "zoh|linear")]
    hold: Option<String>,
    /// Initial position in the world frame, m [default: 0,0,0].
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "X,Y,Z")]
    position: Option<List>,
    /// Initial velocity in the world frame, m/s [default: 0,0,0].
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "VX,VY,VZ")]
    velocity: Option<List>,
    /// Initial attitude as Z-Y-X Euler angles, degrees [default: 0,0,0].
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "ROLL,PITCH,YAW")]
    euler_deg: Option<List>,
    /// Initial attitude as a unit quaternion, body→world.
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "W,X,Y,Z")]
    quaternion: Option<List>,
    /// Initial body rates, rad/s [default: 0,0,0].
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "P,Q,R")]
    body_rates: Option<List>,
    /// Initial rotor speeds, rad/s (states only when --tau-m > 0) [default: hover trim].
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true, value_name = "A,B,C,D")]
    initial_rotor_speeds: Option<List>,
    /// The flags every run shares.
    #[command(flatten)]
    run: RunFlags,
}

impl ReplayArgs {
    fn settings(&self) -> Settings {
        let list = |l: &Option<List>| l.as_ref().map(|l| l.0.clone());
        let mut input = InputPatch {
            file: self.input.clone(),
            kind: self.input_kind.clone(),
            hold: self.hold.clone(),
            values: None,
        };
        let constant = [
            ("rotor-speeds", &self.rotor_speeds),
            ("omega-squared", &self.omega_squared),
            ("wrench", &self.wrench),
        ];
        for (kind, values) in constant {
            if let Some(v) = values {
                input.kind = Some(kind.into());
                input.values = Some(v.0.clone());
            }
        }
        Settings {
            input,
            initial: InitialPatch {
                position: list(&self.position),
                velocity: list(&self.velocity),
                euler_deg: list(&self.euler_deg),
                quaternion: list(&self.quaternion),
                body_rates: list(&self.body_rates),
                rotor_speeds: list(&self.initial_rotor_speeds),
            },
            ..self.run.settings()
        }
    }
}

pub fn replay(args: &ReplayArgs) -> Result<()> {
    let cfg = ReplayConfig::from_settings(&args.run.layered(&args.settings())?)?;
    let summary = args.run.run(&cfg)?;
    let a = &summary.setup.initial.attitude;
    if let (true, Some(n)) = (a.quaternion_normalised, a.quaternion_input_norm) {
        eprintln!("note: the initial quaternion had norm {n}; it was normalised");
    }
    let text = if args.run.json {
        summary.to_json()
    } else {
        let f = &summary.final_state;
        let v = |x: &[f64]| {
            x.iter()
                .map(|v| format!("{v:.6}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        [
            format!(
                "{} / {} / replay of {} ({}, {}): {} s at dt = {} s ({})",
                summary.frame,
                summary.model,
                summary.setup.input.kind,
                summary.setup.input.source,
                summary.setup.input.hold,
                summary.duration_s,
                summary.dt_s,
                summary.integrator
            ),
            format!("  final position     {} m", v(&f.position)),
            format!("  final velocity     {} m/s", v(&f.velocity)),
            format!("  final euler        {} deg", v(&f.euler_deg)),
            format!("  final body rates   {} rad/s", v(&f.body_rates)),
            format!("  final rotor speeds {} rad/s", v(&f.rotor_speeds)),
            format!("  max |Ω_r|   {:10.4} rad/s", summary.max_abs_omega_r),
            format!("  energy      {:10.4} J", summary.energy_j),
            format!(
                "  saturated   {:10.4} (fraction of samples)",
                summary.saturated_fraction
            ),
        ]
        .join("\n")
    };
    // A closed pipe (`quadspec replay ... | head`) is not an error worth a panic.
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{text}").and_then(|()| out.flush());
    Ok(())
}

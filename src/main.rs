//! The `quadspec` command line.
//!
//! Exit status: 0 on success, 2 for bad input (one line on stderr naming the problem),
//! 1 for a failure inside a valid run (divergence, an output file that cannot be
//! written).

use clap::{Args, Parser, Subcommand};
use quadspec::config::Settings;
use quadspec::error::{Error, Result};
use quadspec::params::UpperLimit;
use quadspec::scenario::simulate_any;
use std::process::ExitCode;

/// Executable reference model of plus- and cross-configuration quadcopters, and an
/// audit of Ali & Jaber's comparison paper.
#[derive(Debug, Parser)]
#[command(name = "quadspec", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run one scenario and print its summary (spec §6).
    Simulate(SimulateArgs),
}

/// An on/off switch.
fn parse_switch(s: &str) -> std::result::Result<bool, String> {
    match s.trim().to_ascii_lowercase().as_str() {
        "on" | "true" | "yes" | "1" => Ok(true),
        "off" | "false" | "no" | "0" => Ok(false),
        other => Err(format!("expected on or off, got `{other}`")),
    }
}

/// A thrust-to-weight ratio or `none`.
fn parse_upper_limit(s: &str) -> std::result::Result<UpperLimit, String> {
    s.parse::<UpperLimit>().map_err(|e| e.to_string())
}

#[derive(Debug, Args)]
struct SimulateArgs {
    /// TOML file with any of the settings below (flags override it); see the
    /// `quadspec::config` docs for the keys.
    #[arg(long, value_name = "PATH")]
    config: Option<String>,
    /// Frame preset: plus, cross, hexa-plus, hexa-x, octa-plus, octa-x [default: plus].
    #[arg(long)]
    frame: Option<String>,
    /// Dynamics model: paper (Euler angles, η̇ = ω, linear world drag) or reference
    /// (quaternion, quadratic body drag) [default: paper].
    #[arg(long)]
    model: Option<String>,
    /// Scenario: hover, roll45, pitch45, yaw45, diag45, forward, forward-diag [default: hover].
    #[arg(long)]
    scenario: Option<String>,
    /// PID derivative on `measurement` (−Kd ω) or on `error` (filtered, N) [default: measurement].
    #[arg(long)]
    derivative: Option<String>,
    /// Derivative filter coefficient N, 1/s [default: 100].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    filter_n: Option<f64>,
    /// Collective: `constant` (u1 = m g) or `altitude-hold` (tilt-compensated) [default: constant].
    #[arg(long)]
    collective: Option<String>,
    /// Controller timing: `continuous` or a sample rate in Hz (zero-order hold) [default: continuous].
    #[arg(long, allow_negative_numbers = true)]
    timing: Option<String>,
    /// The yaw row of Eq 9 as printed (−Jr Ω_r in ṙ): on or off [default: off].
    #[arg(long, value_parser = parse_switch, value_name = "on|off")]
    c9: Option<bool>,
    /// Gyroscopic moment −ω × (Jr Ω_r e_z): on or off [default: on].
    #[arg(long, value_parser = parse_switch, value_name = "on|off")]
    gyroscopic: Option<bool>,
    /// Rotor reaction torque −Jr Ω̇_r e_z (needs --tau-m > 0): on or off [default: off for paper, on for reference].
    #[arg(long, value_parser = parse_switch, value_name = "on|off")]
    reaction: Option<bool>,
    /// Motor limits: on (clip Ω² to [Ωmin², Ωmax²]) or off (ideal reversible rotors) [default: on].
    #[arg(long, value_parser = parse_switch, value_name = "on|off")]
    limits: Option<bool>,
    /// Paper model only: integrate η̇ = T(φ, θ) ω instead of η̇ = ω: on or off [default: off].
    #[arg(long, value_parser = parse_switch, value_name = "on|off")]
    exact_euler_rates: Option<bool>,
    /// Drag law: none, linear, quadratic, quadratic-per-axis [default: linear for paper, quadratic for reference].
    #[arg(long)]
    drag: Option<String>,
    /// Upper motor limit as thrust-to-weight ratio, or `none` [default: 2].
    #[arg(long, value_parser = parse_upper_limit, value_name = "RATIO|none", allow_negative_numbers = true)]
    thrust_to_weight: Option<UpperLimit>,
    /// Rotor inertia Jr, kg·m² [default: 0.0045, Table 1].
    #[arg(long, value_name = "KG_M2", allow_negative_numbers = true)]
    jr: Option<f64>,
    /// Motor time constant τ_m, s (0 = instantaneous) [default: 0].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    tau_m: Option<f64>,
    /// Speed of the forward scenarios, m/s [default: 5].
    #[arg(long, value_name = "M_S", allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Duration, s [default: 10].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Step, s (output interval for dopri5) [default: 0.001].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Integrator: euler, semi-implicit, rk4, dopri5 [default: rk4].
    #[arg(long)]
    integrator: Option<String>,
    /// Write the trajectory as CSV to this file.
    #[arg(long, value_name = "PATH")]
    csv: Option<String>,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    json: bool,
}

impl SimulateArgs {
    fn settings(&self) -> Settings {
        let mut s = Settings {
            frame: self.frame.clone(),
            model: self.model.clone(),
            scenario: self.scenario.clone(),
            duration: self.duration,
            dt: self.dt,
            integrator: self.integrator.clone(),
            speed: self.speed,
            ..Default::default()
        };
        s.options.drag = self.drag.clone();
        s.options.c9 = self.c9;
        s.options.gyroscopic = self.gyroscopic;
        s.options.reaction = self.reaction;
        s.options.limits = self.limits;
        s.options.exact_euler_rates = self.exact_euler_rates;
        s.controller.derivative = self.derivative.clone();
        s.controller.filter_n = self.filter_n;
        s.controller.collective = self.collective.clone();
        s.controller.timing = self.timing.clone();
        s.params.jr = self.jr;
        s.params.tau_m = self.tau_m;
        s.params.thrust_to_weight = self.thrust_to_weight;
        s
    }
}

fn simulate(args: &SimulateArgs) -> Result<()> {
    let file = match &args.config {
        Some(path) => Settings::from_file(path)?,
        None => Settings::default(),
    };
    let cfg = file.overridden_by(&args.settings()).resolve()?;
    let summary = match &args.csv {
        Some(path) => {
            let mut f = std::fs::File::create(path).map_err(|e| Error::Io {
                path: path.clone(),
                message: e.to_string(),
            })?;
            simulate_any(&cfg, Some((&mut f, path)))?
        }
        None => simulate_any(&cfg, None)?,
    };
    if args.json {
        println!("{}", summary.to_json());
    } else {
        println!(
            "{} / {} / {}: {} s at dt = {} s ({})",
            summary.frame,
            summary.model,
            summary.options.scenario,
            summary.duration_s,
            summary.dt_s,
            summary.integrator
        );
        println!("  max |roll|  {:10.4} deg", summary.max_abs_roll_deg);
        println!("  max |pitch| {:10.4} deg", summary.max_abs_pitch_deg);
        println!("  max |yaw|   {:10.4} deg", summary.max_abs_yaw_deg);
        println!("  max |Ω_r|   {:10.4} rad/s", summary.max_abs_omega_r);
        println!("  energy      {:10.4} J", summary.energy_j);
        println!("  mean power  {:10.4} W", summary.mean_power_w);
        println!(
            "  saturated   {:10.4} (fraction of samples)",
            summary.saturated_fraction
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                return ExitCode::SUCCESS;
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                eprint!("{e}");
                return ExitCode::from(2);
            }
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("error: bad arguments");
            eprintln!("{first}");
            return ExitCode::from(2);
        }
    };
    let result = match &cli.command {
        Command::Simulate(args) => simulate(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_bad_input() { 2 } else { 1 })
        }
    }
}

//! The paper's equations exactly as printed, flown: the `as-printed` configuration.
//!
//! Where a printed equation can be evaluated it is used as printed, misprints
//! included; where it cannot, the nearest evaluable reading is used and said:
//!
//! | part | as printed | nearest evaluable reading where needed |
//! |---|---|---|
//! | cross mixer (Eq 23) | five rows, the first with three entries | row 1 completed with −√2/(L K_f), the printed row 4 dropped (a lost entry and a repeated row: the one reading of the extraction that is a 4 × 4 matrix the convention search finds an inverse) |
//! | plus mixer (Eq 30) | four rows for three rotors on the left side; −K_h where 1/K_h belongs in row 4; no 1/K_f in row 2 | Ω₃² restored as the left side's third entry; the entries as printed |
//! | cross wrench (Eq 22) | u2 and u3 rows as printed (swapped against Eq 21) | – |
//! | plus wrench (Eq 29) | the printed matrix (u3 = L K_f (Ω₁² − Ω₃²)) | – |
//! | rotation (Eqs 39–41) | φ̈ = ψ̇θ̇ (I_y − I_z)/I_x − (J_r/I_x) θ̇ Ω_r + (l/I_x) u2; θ̈ = ψ̇φ̇ (I_y − I_x)/I_z + (J_r/I_x) θ̇ Ω_r + (l/I_y) u3; ψ̈ = φ̇θ̇ (I_y − I_z)/I_x + (l/I_z) u4, with l = L and η̇ = ω | – |
//! | translation (Eqs 44–46) | ẍ by Eq 44, ÿ by Eq 45; Eq 46 repeats Eq 45, so there is no z equation | z̈ from Eq 43's third row: (u1/m) cφ cθ − g − (K_dz/m) ż |
//!
//! The residual speed is Eq 10's, Ω_r = −Ω₁ + Ω₂ − Ω₃ + Ω₄, the power Eq 47's, the
//! controller the paper's PID ([`crate::controller`]), the rotor speeds the signed
//! square roots of the mixer's Ω² (instantaneous motors; with the limits off a rotor
//! may reverse).

use nalgebra::{Matrix4, SVector, Vector3, Vector4};

use crate::closed_loop::{ClosedLoop, Outputs};
use crate::controller::{CollectiveTrim, Controller, Timing};
use crate::dynamics::{Model, ModelOptions, State, quaternion_from_euler};
use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::integrate::System;
use crate::mixer::{Limits, Mix, signed_sqrt};
use crate::paper::printed::{
    EQ22_ROWS, EQ23_PRINTED, EQ29_ROWS, EQ30_PRINTED, Entry, RowUnits, eq39_41_printed,
    eq43_printed_thrust_direction, eq44_printed, eq45_printed, mixer_matrix, residual_rotor_speed,
    wrench_matrix,
};
use crate::params::Params;
use crate::response::AttitudeStep;
use crate::run::Instrumented;
use crate::run::{Engine, Observer, execute};
use crate::scenario::{SimConfig, Summary, attitude_step, build};
use std::io::Write;

/// The paper's row units of `frame` (the lever L K_f of the plus frame, L K_f/√2 of the
/// cross).
fn row_units(frame: Frame, p: &Params) -> RowUnits {
    let lever = match frame {
        Frame::Plus => p.arm_length * p.kf,
        _ => p.arm_length * p.kf / std::f64::consts::SQRT_2,
    };
    RowUnits {
        kf: p.kf,
        lever,
        kh: p.kh,
    }
}

/// The printed mixer of `frame` (Ω² = M u), at its nearest evaluable reading.
pub fn printed_mixer(frame: Frame, p: &Params) -> Result<Matrix4<f64>> {
    let units = row_units(frame, p);
    let rows: [[Entry; 4]; 4] = match frame {
        Frame::Plus => EQ30_PRINTED,
        Frame::Cross => {
            let mut first = EQ23_PRINTED[0];
            first[2] = Entry::InvLever(-1);
            [first, EQ23_PRINTED[1], EQ23_PRINTED[2], EQ23_PRINTED[4]]
        }
        other => {
            return Err(crate::error::Error::UnknownName {
                kind: "frame with a printed mixer",
                value: other.name().into(),
                expected: "plus, cross".into(),
            });
        }
    };
    mixer_matrix(&rows, &units)
        .ok_or_else(|| super::internal("an entry of the printed mixer is missing".to_string()))
}

/// The printed wrench rows of `frame` (u = B Ω²): Eq 29 (plus) and Eq 22 (cross).
pub fn printed_wrench(frame: Frame, p: &Params) -> Result<Matrix4<f64>> {
    let rows = match frame {
        Frame::Plus => &EQ29_ROWS,
        Frame::Cross => &EQ22_ROWS,
        other => {
            return Err(crate::error::Error::UnknownName {
                kind: "frame with printed wrench rows",
                value: other.name().into(),
                expected: "plus, cross".into(),
            });
        }
    };
    Ok(wrench_matrix(rows, &row_units(frame, p)))
}

/// The closed loop of the paper's printed equations.
#[derive(Debug, Clone)]
pub struct PrintedLoop {
    params: Params,
    controller: Controller,
    setpoint: Vector3<f64>,
    trim: CollectiveTrim,
    mixer: Matrix4<f64>,
    wrench: Matrix4<f64>,
    /// The Ω² limits, and whether they are on.
    limits: (Limits, bool),
    gyroscopic: bool,
}

impl PrintedLoop {
    /// The printed loop flying what `reference` (the corrected closed loop of the same
    /// run) flies: its parameters, controller, set-point and collective trim.
    pub fn new(frame: Frame, reference: &ClosedLoop<4>) -> Result<Self> {
        let params = *reference.plant().params();
        let lim = reference.mixer().limits();
        let o = reference.plant().options();
        Ok(PrintedLoop {
            params,
            controller: *reference.controller(),
            setpoint: reference.setpoint(),
            trim: *reference.trim(),
            mixer: printed_mixer(frame, &params)?,
            wrench: printed_wrench(frame, &params)?,
            limits: (lim, o.limits),
            gyroscopic: o.gyroscopic,
        })
    }

    fn command(&self, x: &State<4>) -> (Vector4<f64>, Vector3<f64>, Vector3<f64>) {
        let out = self.controller.attitude(
            &self.setpoint,
            &x.euler,
            &x.body_rates,
            &x.integral,
            &x.filter,
        );
        let u1 = self.controller.collective(
            &self.params,
            &self.trim,
            &x.euler,
            x.position.z,
            x.velocity.z,
        );
        let m = out.moments;
        (
            Vector4::new(u1, m.x, m.y, m.z),
            out.d_integral,
            out.d_filter,
        )
    }

    fn mix(&self, u: &Vector4<f64>) -> Mix<4> {
        let (limits, on) = self.limits;
        limits.clip(self.mixer * u, on)
    }

    fn signals(&self, x: &State<4>) -> (Outputs<4>, Vector3<f64>, Vector3<f64>) {
        let (command, d_integral, d_filter) = self.command(x);
        let mix = self.mix(&command);
        let speeds: SVector<f64, 4> = mix.applied.map(signed_sqrt);
        let w = mix.applied;
        let omega_r = residual_rotor_speed(&speeds);
        let power = self.params.kh * speeds.iter().map(|s| s.abs().powi(3)).sum::<f64>();
        let out = Outputs {
            euler: x.euler,
            command,
            mix,
            speeds,
            omega_r,
            power,
            wrench: self.wrench * w,
        };
        (out, d_integral, d_filter)
    }
}

impl System for PrintedLoop {
    type State = State<4>;

    fn derivative(&self, _t: f64, x: &State<4>) -> State<4> {
        let p = &self.params;
        let (out, d_integral, d_filter) = self.signals(x);
        let u = out.wrench;
        let jr = if self.gyroscopic { p.jr } else { 0.0 };
        let angles = (x.euler.x, x.euler.y, x.euler.z);
        let (m, v) = (p.mass, x.velocity);
        let mut d = State::zeros();
        d.position = v;
        // Eq 44 (x), Eq 45 (y); Eq 46 repeats Eq 45, so z from Eq 43's third row.
        let z_row = eq43_printed_thrust_direction(angles.0, angles.1, angles.2)[2];
        d.velocity = Vector3::new(
            eq44_printed(angles, u[0], m, p.drag[0], v.x),
            eq45_printed(angles, u[0], m, p.drag[1], v.y),
            u[0] / m * z_row - p.gravity - p.drag[2] / m * v.z,
        );
        // η̇ = ω, as the paper's Eqs 39–41 read the Euler rates.
        d.euler = x.body_rates;
        let moments = Vector3::new(u[1], u[2], u[3]);
        d.body_rates = eq39_41_printed(
            &x.body_rates,
            out.omega_r,
            &moments,
            p.inertia,
            jr,
            p.arm_length,
        );
        d.energy = out.power;
        d.integral = d_integral;
        d.filter = d_filter;
        d
    }

    fn project(&self, _t: f64, x: &mut State<4>) {
        x.quaternion = quaternion_from_euler(&x.euler);
        x.rotor_speeds = self.signals(x).0.speeds;
    }
}

impl Instrumented<4> for PrintedLoop {
    fn signals(&self, _t: f64, x: &State<4>) -> Outputs<4> {
        PrintedLoop::signals(self, x).0
    }
}

/// The choices of `cfg` the printed equations have no place for, refused: only the
/// plus and cross presets have printed mixers and wrench rows, and the printed loop is
/// the paper model's (η̇ = ω, Eqs 44–45's linear drag, no Eq 9 term in Eq 41, rotor
/// speeds straight from the mixer, a continuous controller). Everything else (the
/// parameters, the controller's gains, derivative and collective, the limits, the
/// gyroscopic term, the scenario, speed, step, grid and integrator) it flies as given.
pub fn check(cfg: &SimConfig) -> Result<()> {
    let refuse = |field: &str, value: &str, rule: &str| {
        Err(Error::invalid(
            field,
            value,
            format!("the paper's equations as printed (--configuration as-printed) {rule}"),
        ))
    };
    let m = &cfg.model;
    if cfg.rotors.is_some() || !Frame::QUADS.contains(&cfg.frame) {
        return refuse(
            "frame",
            cfg.frame_name(),
            "have mixers and wrench rows for the plus and cross frames only",
        );
    }
    if m.model != Model::Paper {
        return refuse("model", m.model.name(), "are the paper model's equations");
    }
    if m.drag != ModelOptions::PAPER.drag {
        return refuse(
            "drag",
            m.drag.name(),
            "carry their own linear drag (Eqs 44–45 and Eq 43's z row)",
        );
    }
    if m.c9 {
        return refuse("c9", "on", "have no J_r Ω_r term in Eq 41");
    }
    if m.exact_euler_rates {
        return refuse(
            "exact_euler_rates",
            "on",
            "read the Euler rates as η̇ = ω (Eqs 39–41)",
        );
    }
    if cfg.params.tau_m > 0.0 {
        return refuse(
            "tau_m",
            &cfg.params.tau_m.to_string(),
            "set the rotor speeds from the mixer directly (no motor lag)",
        );
    }
    if m.reaction {
        return refuse("reaction", "on", "have no rotor reaction torque");
    }
    if cfg.controller.timing != Timing::Continuous {
        return refuse("timing", "a sample rate", "fly the continuous controller");
    }
    Ok(())
}

/// Feeds every sample's attitude to the step response.
struct StepOf<'a>(&'a mut AttitudeStep);

impl Observer<4> for StepOf<'_> {
    fn observe(&mut self, t: f64, x: &State<4>, _out: &Outputs<4>) -> Result<()> {
        self.0.push(t, &x.quaternion);
        Ok(())
    }
}

/// `cfg` flown on the printed equations ([`check`]ed first) exactly as the audit flies
/// its as-printed runs: the printed loop of the corrected loop `cfg` builds (its trim,
/// set-point and controller), on the readable engine, every sample passed to
/// `observer`; the summary names the model "paper (as printed)".
pub fn simulate(cfg: &SimConfig, observer: &mut dyn Observer<4>) -> Result<Summary> {
    check(cfg)?;
    let grid = cfg.grid()?;
    let (sys, x0) = build::<4>(cfg)?;
    let mut printed = PrintedLoop::new(cfg.frame, &sys)?;
    let mut attitude = attitude_step(&sys, &x0, cfg.scenario);
    let end = execute(
        &mut printed,
        x0,
        &grid,
        cfg.integrator,
        |_, _, _, _| {},
        &mut (StepOf(&mut attitude), observer),
    )?;
    let mut summary = cfg.summary(&grid, &attitude, Engine::Readable, &end);
    summary.model = format!("{} (as printed)", cfg.model.model.name());
    Ok(summary)
}

/// [`simulate`] writing the CSV trajectory to `csv` when given (on a second thread,
/// as [`crate::scenario::simulate_any`] does).
pub fn simulate_any(cfg: &SimConfig, csv: Option<(&mut dyn Write, &str)>) -> Result<Summary> {
    match csv {
        None => simulate(cfg, &mut ()),
        Some((out, path)) => crate::run::csv::record::<4, _>(out, path, |rows| simulate(cfg, rows)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The cross frame's mixer at its reading is the inverse of Eq 21's wrench rows
    /// (the crate's B): only its wrench rows (Eq 22) are misprinted.
    #[test]
    fn the_cross_mixer_reading_inverts_the_consistent_cross_b() {
        let p = Params::paper_cross();
        let b = Frame::Cross
            .geometry::<4>(p.arm_length)
            .expect("geometry")
            .effectiveness(p.kf, p.kh);
        let m = printed_mixer(Frame::Cross, &p).expect("mixer");
        assert_relative_eq!(b * m, Matrix4::identity(), epsilon = 1e-9);
        // Eq 22 swaps the roll and pitch rows of that B.
        let w = printed_wrench(Frame::Cross, &p).expect("wrench");
        assert_relative_eq!(w.row(1), b.row(2), epsilon = 1e-12);
        assert_relative_eq!(w.row(2), b.row(1), epsilon = 1e-12);
    }

    /// The printed plus mixer cannot hover: its row for rotor 2 has no collective
    /// entry, so a pure collective command leaves rotor 2 stopped.
    #[test]
    fn the_printed_plus_mixer_gives_rotor_2_no_collective() {
        let p = Params::paper_plus();
        let m = printed_mixer(Frame::Plus, &p).expect("mixer");
        let w = m * Vector4::new(p.weight(), 0.0, 0.0, 0.0);
        assert_eq!(w[1], 0.0);
        assert!(w[0] > 0.0 && w[2] > 0.0 && w[3] > 0.0);
        // And the printed Eq 29 wrench of Eq 30's output is not the command.
        let b = printed_wrench(Frame::Plus, &p).expect("wrench");
        assert!((b * w)[0] < p.weight());
    }
}

//! Inputs found by the fuzz targets in `fuzz/`, kept as regression tests.

use quadspec::Error;
use quadspec::dynamics::Model;
use quadspec::frame::Frame;
use quadspec::integrate::{Integrator, Stepper};
use quadspec::scenario::{ScenarioKind, SimConfig, build};
use std::process::Command;

/// fuzz/step, input `zwEAAAAAAAAA` (base64): dopri5 over an interval of one
/// subnormal (5e-324 s). Its first sub-step, a tenth of the interval, rounds to 0 s,
/// so the time never advanced and the loop ran to its 10⁷ sub-step guard (a "slow
/// unit", seconds to minutes). Now it stops at once with a typed error.
#[test]
fn dopri5_over_a_subnormal_interval_stops_at_once() {
    let cfg = SimConfig::new(Frame::Plus, Model::Paper, ScenarioKind::Hover);
    let (sys, x) = build::<4>(&cfg).expect("paper plus hover");
    let mut stepper = Stepper::new(Integrator::Dopri5);
    match stepper.step(&sys, 0.0, &x, 5e-324) {
        Err(Error::Integration { reason, .. }) => {
            assert!(reason.contains("does not advance the time"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(stepper.stats.accepted + stepper.stats.rejected, 0);
    // A normal small interval still integrates.
    let mut stepper = Stepper::new(Integrator::Dopri5);
    let next = stepper
        .step(&sys, 0.0, &x, 1e-300)
        .expect("a tiny normal step");
    assert_eq!(next.position, x.position);
}

/// The same through the command line: one line, exit status 1 (a valid input whose run
/// failed), without the minutes-long wait.
#[test]
fn the_cli_reports_a_subnormal_dopri5_step() {
    let out = Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .args([
            "simulate",
            "--integrator",
            "dopri5",
            "--dt",
            "5e-324",
            "--duration",
            "5e-324",
        ])
        .output()
        .expect("run quadspec");
    let stderr = String::from_utf8(out.stderr).expect("UTF-8");
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    insta::assert_snapshot!(lines[0], @"error: integrator dopri5 failed at t = 0.000000 s: step size 0e0 s does not advance the time");
}

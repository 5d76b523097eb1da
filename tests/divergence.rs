//! Divergence is detected, not propagated: a run that leaves the finite numbers or the
//! stated envelope (|ω| ≤ `MAX_BODY_RATE`, |∫e| ≤ `MAX_INTEGRAL`) stops with an error
//! naming the time, the component and the value (exit status 1: the input was valid,
//! the run failed), and the CSV written up to then is still well-formed CSV.

use quadspec::Error;
use quadspec::dynamics::State;
use quadspec::scenario::{MAX_BODY_RATE, MAX_INTEGRAL, check_state};
use std::path::PathBuf;
use std::process::Command;

/// Runs `quadspec simulate` in a scratch directory with `config` as `run.toml` and
/// the trajectory written to `run.csv`; returns (exit code, stderr, CSV text).
fn run(name: &str, config: &str, args: &[&str]) -> (Option<i32>, String, String) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("divergence")
        .join(name);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    std::fs::write(dir.join("run.toml"), config).expect("write run.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .current_dir(&dir)
        .args(["simulate", "--config", "run.toml", "--csv", "run.csv"])
        .args(args)
        .output()
        .expect("run quadspec");
    let csv = std::fs::read_to_string(dir.join("run.csv")).expect("read run.csv");
    (
        out.status.code(),
        String::from_utf8(out.stderr).expect("UTF-8 stderr"),
        csv,
    )
}

/// The CSV is well formed: a header, then rows of exactly as many fields as the
/// header, each a finite number, with strictly increasing time. Returns the rows and
/// the last row's time.
fn check_csv(csv: &str) -> (usize, f64) {
    assert!(csv.ends_with('\n'), "the last row is cut off");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    assert_eq!(header[0], "t_s");
    let mut rows = 0;
    let mut last_t = f64::NEG_INFINITY;
    for (i, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), header.len(), "row {}: {line}", i + 1);
        let values: Vec<f64> = fields
            .iter()
            .map(|f| {
                f.parse::<f64>()
                    .unwrap_or_else(|_| panic!("row {}: `{f}`", i + 1))
            })
            .collect();
        assert!(
            values.iter().all(|v| v.is_finite()),
            "row {}: {line}",
            i + 1
        );
        assert!(values[0] > last_t, "row {}: time does not increase", i + 1);
        last_t = values[0];
        rows += 1;
    }
    (rows, last_t)
}

/// A derivative gain far beyond the explicit Euler stability limit (K_d h / I_x ≈ 9
/// at h = 10 ms: each step multiplies the roll rate by about −8) with ideal rotors:
/// the roll rate leaves the envelope within a few steps.
#[test]
fn absurd_gains_stop_at_the_body_rate_bound_and_the_csv_stays_valid() {
    let (code, stderr, csv) = run(
        "absurd_gains",
        "[params.gains.roll]\nkd = 10.0\n",
        &[
            "--scenario",
            "roll45",
            "--limits",
            "off",
            "--integrator",
            "euler",
            "--dt",
            "0.01",
        ],
    );
    assert_eq!(code, Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    insta::assert_snapshot!(lines[0], @"error: run diverged at t = 0.060000 s: body_rates.p (|ω| beyond 1000 rad/s) = -3941.643");
    let (rows, last_t) = check_csv(&csv);
    // t = 0 and the five steps before the diverged one; the bad state is not written.
    assert_eq!(rows, 6);
    assert!((last_t - 0.05).abs() < 1e-12, "{last_t}");
}

/// No roll gains at all: the 45° roll error is never corrected and its integral grows
/// as (π/4) t, crossing MAX_INTEGRAL at t = MAX_INTEGRAL / (π/4) ≈ 1273.2 s.
#[test]
fn an_uncorrected_error_stops_when_the_integral_winds_up() {
    let (code, stderr, csv) = run(
        "wind_up",
        "[params.gains.roll]\nkp = 0.0\nki = 0.0\nkd = 0.0\n",
        &["--scenario", "roll45", "--dt", "0.1", "--duration", "2000"],
    );
    assert_eq!(code, Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    insta::assert_snapshot!(lines[0], @"error: run diverged at t = 1273.300000 s: integral.roll (PID integral wound up beyond 1000 rad·s) = 1000.047");
    let crossing = MAX_INTEGRAL / std::f64::consts::FRAC_PI_4;
    let (rows, last_t) = check_csv(&csv);
    // The last row written is the last step inside the envelope: within one step of
    // the crossing, before it.
    assert!(
        last_t < crossing && crossing - last_t < 0.1 + 1e-9,
        "{last_t}"
    );
    assert_eq!(rows, 12733);
}

/// The library check names the first non-finite component, with its time and value.
#[test]
fn a_non_finite_state_names_its_component() {
    let mut x = State::<4>::zeros();
    x.quaternion[0] = 1.0;
    assert_eq!(check_state(0.5, &x), Ok(()));
    x.velocity.y = f64::NAN;
    x.body_rates.x = f64::INFINITY;
    match check_state(1.5, &x) {
        Err(Error::Diverged {
            time,
            component,
            value,
        }) => {
            assert_eq!(time, 1.5);
            assert_eq!(component, "velocity.y");
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
}

/// Both bounds are strict: the bound itself is inside the envelope, the next float
/// above is outside, on every axis.
#[test]
fn the_envelope_bounds_are_exact() {
    let next_up = |v: f64| f64::from_bits(v.to_bits() + 1);
    for axis in 0..3 {
        let mut x = State::<6>::zeros();
        x.body_rates[axis] = -MAX_BODY_RATE;
        x.integral[axis] = MAX_INTEGRAL;
        assert_eq!(check_state(2.0, &x), Ok(()));
        x.body_rates[axis] = -next_up(MAX_BODY_RATE);
        let e = check_state(2.0, &x).expect_err("rate beyond the bound");
        assert!(
            e.to_string()
                .contains(&format!("body_rates.{}", ["p", "q", "r"][axis])),
            "{e}"
        );
        assert!(!e.is_bad_input());
        x.body_rates[axis] = 0.0;
        x.integral[axis] = -next_up(MAX_INTEGRAL);
        let e = check_state(2.0, &x).expect_err("integral beyond the bound");
        assert!(
            e.to_string()
                .contains(&format!("integral.{}", ["roll", "pitch", "yaw"][axis])),
            "{e}"
        );
    }
}

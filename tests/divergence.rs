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
/// as (π/4) t, crossing MAX_INTEGRAL at t = MAX_INTEGRAL / (π/4) ≈ 1273.2 s, on either
/// engine. The step, 20 ms, keeps RK4 stable on the pitch and yaw loops, which still
/// hold the level attitude: at 0.1 s they are not (a disturbance grows about 60-fold a
/// step), and only the readable model's exactly symmetric arithmetic stays on that
/// unstable equilibrium, where the kernel's round-off leaves it within a second.
#[test]
fn an_uncorrected_error_stops_when_the_integral_winds_up() {
    for engine in ["kernel", "readable"] {
        let (code, stderr, csv) = run(
            &format!("wind_up_{engine}"),
            "[params.gains.roll]\nkp = 0.0\nki = 0.0\nkd = 0.0\n",
            &[
                "--scenario",
                "roll45",
                "--dt",
                "0.02",
                "--duration",
                "2000",
                "--engine",
                engine,
            ],
        );
        assert_eq!(code, Some(1), "{stderr}");
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{stderr}");
        // The same line from both engines.
        insta::allow_duplicates! {
            insta::assert_snapshot!(lines[0], @"error: run diverged at t = 1273.240000 s: integral.roll (PID integral wound up beyond 1000 rad·s) = 1000.000");
        }
        let crossing = MAX_INTEGRAL / std::f64::consts::FRAC_PI_4;
        let (rows, last_t) = check_csv(&csv);
        // The last row written is the last step inside the envelope: within one step of
        // the crossing, before it.
        assert!(
            last_t < crossing && crossing - last_t < 0.02 + 1e-9,
            "{engine}: {last_t}"
        );
        assert_eq!(rows, 63_662, "{engine}");
    }
}

/// The engines part where exact arithmetic decides: at dt = 0.1 s RK4 is unstable on
/// the pitch and yaw loops, and the level attitude they hold is an unstable
/// equilibrium. The readable model's exactly symmetric arithmetic never leaves it, so
/// its run goes on until the roll integral winds up; the kernel's round-off (1e-18)
/// grows about 60-fold a step and the body-rate bound stops the run within 2 s. Both
/// are the same unstable system; `--engine readable` is the reference.
#[test]
fn an_unstable_equilibrium_is_left_on_the_kernel_and_held_on_the_readable_model() {
    let outcome = |engine: &str| {
        let (code, stderr, csv) = run(
            &format!("equilibrium_{engine}"),
            "[params.gains.roll]\nkp = 0.0\nki = 0.0\nkd = 0.0\n",
            &[
                "--scenario",
                "roll45",
                "--dt",
                "0.1",
                "--duration",
                "2000",
                "--engine",
                engine,
            ],
        );
        assert_eq!(code, Some(1), "{stderr}");
        (stderr, check_csv(&csv).1)
    };
    let (readable, _) = outcome("readable");
    insta::assert_snapshot!(readable.trim(), @"error: run diverged at t = 1273.300000 s: integral.roll (PID integral wound up beyond 1000 rad·s) = 1000.047");
    let (kernel, last_t) = outcome("kernel");
    assert!(
        kernel.contains("body_rates") && last_t < 2.0,
        "{kernel} after {last_t} s"
    );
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

/// A writer that accepts `room` bytes, then fails (a full disk), and may fail its
/// flush.
struct Failing {
    written: Vec<u8>,
    room: usize,
    flush_fails: bool,
}

impl std::io::Write for Failing {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.written.len() + buf.len() > self.room {
            return Err(std::io::Error::other("disk full"));
        }
        self.written.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        if self.flush_fails {
            Err(std::io::Error::other("flush failed"))
        } else {
            Ok(())
        }
    }
}

/// The samples of a 1 s hover.
fn hover_samples() -> Vec<quadspec::run::Sample<4>> {
    use quadspec::dynamics::Model;
    use quadspec::frame::Frame;
    use quadspec::scenario::{ScenarioKind, SimConfig};
    let mut cfg = SimConfig::new(Frame::Plus, Model::Paper, ScenarioKind::Hover);
    cfg.duration = 1.0;
    let mut traj = quadspec::run::Trajectory::<4>::every(1);
    quadspec::scenario::simulate::<4>(&cfg, &mut traj).expect("run");
    traj.samples
}

#[test]
fn a_csv_write_error_stops_the_run_with_that_error() {
    use quadspec::run::Observer;
    use quadspec::run::csv::record;
    let samples = hover_samples();
    let mut out = Failing {
        written: Vec::new(),
        room: 100_000,
        flush_fails: false,
    };
    let mut seen = 0;
    let result = record::<4, _>(&mut out, "full.csv", |csv| {
        for s in samples.iter().cycle().take(100_000) {
            csv.observe(s.t, &s.state, &s.outputs)?;
            seen += 1;
        }
        Ok(())
    });
    match result {
        Err(Error::Io { path, message }) => {
            assert_eq!(path, "full.csv");
            assert!(message.contains("disk full"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // The run stopped within a few blocks of the failure, not at its end.
    assert!(
        seen < 10_000,
        "{seen} samples taken after the output failed"
    );
    // What was written is whole rows (blocks are written whole or not at all).
    let text = String::from_utf8(out.written).expect("UTF-8");
    assert!(text.is_empty() || text.ends_with('\n'));
}

#[test]
fn after_a_run_error_the_csv_holds_every_row_before_it_and_the_run_error_wins() {
    use quadspec::run::Observer;
    use quadspec::run::csv::{BLOCK_ROWS, record};
    let samples = hover_samples();
    let rows = 3 * BLOCK_ROWS + 5;
    let diverged = || Error::Diverged {
        time: 1.0,
        component: "body_rates.p".into(),
        value: 1e4,
    };
    for flush_fails in [false, true] {
        let mut out = Failing {
            written: Vec::new(),
            room: usize::MAX,
            flush_fails,
        };
        let result: quadspec::Result<()> = record::<4, _>(&mut out, "run.csv", |csv| {
            for s in samples.iter().take(rows) {
                csv.observe(s.t, &s.state, &s.outputs)?;
            }
            Err(diverged())
        });
        // The run's own error comes first, also when the flush then fails.
        assert_eq!(result, Err(diverged()), "flush fails: {flush_fails}");
        let text = String::from_utf8(out.written).expect("UTF-8");
        let (n, _) = check_csv(&text);
        assert_eq!(n, rows, "every row before the error, each whole");
    }
    // Without a run error, a failing flush is the error.
    let mut out = Failing {
        written: Vec::new(),
        room: usize::MAX,
        flush_fails: true,
    };
    let result = record::<4, _>(&mut out, "run.csv", |csv| {
        for s in samples.iter().take(10) {
            csv.observe(s.t, &s.state, &s.outputs)?;
        }
        Ok(())
    });
    assert!(
        matches!(&result, Err(Error::Io { message, .. }) if message.contains("flush failed")),
        "{result:?}"
    );
}

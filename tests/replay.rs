//! Open-loop inputs and replay: hover at rest, the analytic yaw acceleration,
//! a closed-loop run reproduced from its own CSV, and strict CSV errors from the binary.

use nalgebra::Vector3;
use quadspec::config::Settings;
use quadspec::controller::Timing;
use quadspec::dynamics::{Model, State};
use quadspec::frame::Frame;
use quadspec::integrate::System;
use quadspec::mixer::signed_sqrt;
use quadspec::replay::{self, Hold, Input, InputKind, ReplayConfig, Source, build, parse_csv};
use quadspec::scenario::{CsvWriter, Observer, ScenarioKind, SimConfig, Trajectory, simulate};
use std::process::{Command, Output};

const QUADS: [Frame; 2] = [Frame::Plus, Frame::Cross];

fn constant(kind: InputKind, values: Vec<f64>) -> Input {
    Input {
        kind,
        source: Source::Constant(values),
        hold: Hold::Zoh,
    }
}

/// The largest deviation from rest over a trajectory: position, velocity, attitude
/// angles and body rates (each in its SI unit).
fn max_deviation(samples: &Trajectory<4>) -> f64 {
    samples
        .samples
        .iter()
        .map(|s| {
            let x = &s.state;
            x.position
                .amax()
                .max(x.velocity.amax())
                .max(s.outputs.euler.amax())
                .max(x.body_rates.amax())
        })
        .fold(0.0, f64::max)
}

#[test]
fn open_loop_hover_stays_at_rest() {
    for frame in QUADS {
        for model in Model::ALL {
            let p = frame.paper_params();
            let w_h = p.weight() / (4.0 * p.kf);
            let inputs = [
                constant(InputKind::RotorSpeeds, vec![w_h.sqrt(); 4]),
                constant(InputKind::OmegaSquared, vec![w_h; 4]),
                constant(InputKind::Wrench, vec![p.weight(), 0.0, 0.0, 0.0]),
            ];
            for input in inputs {
                let kind = input.kind;
                let mut cfg = ReplayConfig::new(frame, model, input);
                cfg.duration = 2.0;
                let mut traj = Trajectory::every(1);
                let s = replay::replay::<4>(&cfg, &mut traj).unwrap();
                // At the hover trim u1 = m g and M = 0 up to the rounding of √ and of
                // B's entries (relative 1e-15), so the state drifts by round-off only
                // (measured 3e-15 plus, 1.3e-13 cross, in 2 s).
                // 1e-9 leaves five orders of margin yet fails for a speed error of
                // 1e-6 rad/s on one rotor (|z| ≈ 2 g (δΩ/Ω) t²/2 ≈ 1e-7 m).
                let dev = max_deviation(&traj);
                assert!(dev < 1e-9, "{frame} {model} {kind}: deviation {dev:e}");
                assert_eq!(s.saturated_fraction, 0.0, "{frame} {model} {kind}");
                assert_eq!(traj.samples.len(), 2001);
                // P_h = 4 Kh Ω_h³ (Eq 47), E = P_h t.
                let p_h = 4.0 * p.kh * w_h.powf(1.5);
                assert!((s.mean_power_w - p_h).abs() < 1e-9 * p_h);
            }
        }
    }
}

#[test]
fn yaw_only_pattern_gives_the_analytic_yaw_acceleration() {
    // Rotors 1 and 3 spin clockwise (s = −1), 2 and 4 counter-clockwise: the hub
    // torques give u4 = Kh (Ω1² − Ω2² + Ω3² − Ω4²) and, with ω = 0, ṙ = u4 / Iz,
    // ṗ = q̇ = 0 (opposite rotors at equal speeds cancel their thrust moments).
    let (a, b) = (400.0, 380.0);
    for frame in QUADS {
        for model in Model::ALL {
            for c9 in [false, true] {
                let mut cfg = ReplayConfig::new(
                    frame,
                    model,
                    constant(InputKind::RotorSpeeds, vec![a, b, a, b]),
                );
                cfg.model.c9 = c9;
                let (sys, x0, _) = build::<4>(&cfg).unwrap();
                let d: State<4> = sys.derivative(0.0, &x0);
                let p = &cfg.params;
                let [ix, iy, iz] = p.inertia;
                // c9: the yaw row of Eq 9 as printed adds −Jr Ω_r, Ω_r = −a + b − a + b.
                let omega_r = 2.0 * (b - a);
                let want =
                    (2.0 * p.kh * (a * a - b * b) - f64::from(u8::from(c9)) * p.jr * omega_r) / iz;
                // Same products in another order: round-off, relative 1e-15.
                assert!(
                    (d.body_rates.z - want).abs() < 1e-12 * want.abs(),
                    "{frame} {model} c9={c9}: ṙ = {} vs {want}",
                    d.body_rates.z
                );
                // Thrust moments cancel to the round-off of ±L (or ±L/√2) times
                // Kf Ω² / I ≈ 1e-16 · 2 N · 0.2 m / 0.011 kg m² ≈ 4e-15 rad/s².
                assert!(
                    d.body_rates.x.abs() * ix < 1e-12 * want.abs() * iz
                        && d.body_rates.y.abs() * iy < 1e-12 * want.abs() * iz,
                    "{frame} {model}: ṗ = {}, q̇ = {}",
                    d.body_rates.x,
                    d.body_rates.y
                );
            }
        }
    }
}

/// Runs a closed-loop scenario with a sampled controller, returning its CSV text and
/// its trajectory.
fn recorded(frame: Frame, model: Model) -> (SimConfig, String, Trajectory<4>) {
    let mut cfg = SimConfig::new(frame, model, ScenarioKind::Roll45);
    cfg.duration = 2.0;
    // 250 Hz: the command changes every 4 steps of 1 ms and is held in between.
    cfg.controller.timing = Timing::Sampled { rate_hz: 250.0 };
    let mut buf = Vec::new();
    let traj = {
        let mut obs = (CsvWriter::new(&mut buf, "sim.csv"), Trajectory::every(1));
        simulate::<4>(&cfg, &mut obs).unwrap();
        let (w, traj) = obs;
        w.finish().unwrap();
        traj
    };
    (cfg, String::from_utf8(buf).unwrap(), traj)
}

fn replay_of(sim: &SimConfig, csv: &str, hold: Hold) -> Trajectory<4> {
    let table = parse_csv(csv, "sim.csv", InputKind::RotorSpeeds, 4).unwrap();
    let mut cfg = ReplayConfig::new(
        sim.frame,
        sim.model.model,
        Input {
            kind: InputKind::RotorSpeeds,
            source: Source::Table(table),
            hold,
        },
    );
    cfg.params = sim.params;
    cfg.model = sim.model;
    cfg.duration = sim.duration;
    cfg.dt = sim.dt;
    cfg.integrator = sim.integrator;
    let mut traj = Trajectory::every(1);
    replay::replay::<4>(&cfg, &mut traj).unwrap();
    traj
}

/// The largest difference between two trajectories over position (m), velocity (m/s),
/// quaternion, body rates (rad/s) and rotor speeds (rad/s, relative to 400 rad/s).
fn max_difference(a: &Trajectory<4>, b: &Trajectory<4>) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(s, r)| {
            assert_eq!(s.t, r.t);
            let (x, y) = (&s.state, &r.state);
            (x.position - y.position)
                .amax()
                .max((x.velocity - y.velocity).amax())
                .max((x.quaternion - y.quaternion).amax())
                .max((x.body_rates - y.body_rates).amax())
                .max((s.outputs.speeds - r.outputs.speeds).amax() / 400.0)
                .max((x.energy - y.energy).abs() / 400.0)
        })
        .fold(0.0, f64::max)
}

#[test]
fn replaying_a_sampled_closed_loop_run_reproduces_it() {
    for frame in QUADS {
        for model in Model::ALL {
            let (sim, csv, closed) = recorded(frame, model);
            let zoh = max_difference(&closed, &replay_of(&sim, &csv, Hold::Zoh));
            // The sampled controller holds its command between samples and the CSV
            // stores the rotor speeds of every sample exactly (shortest round-trip
            // formatting), so the zero-order hold feeds the plant the same speeds in
            // every RK4 stage: the two runs do the same arithmetic (measured: 0 to
            // 1e-15). 1e-9 allows for round-off only; a hold that feeds the next row
            // to the last RK4 stage of a step (right-continuous at t1) differs by
            // about 4e-2 and fails.
            assert!(zoh < 1e-9, "{frame} {model}: zoh replay differs by {zoh:e}");
            // Control: linear interpolation smears each jump of the held command over
            // one step, which the trajectory shows far above that tolerance (measured
            // about 0.1).
            let lin = max_difference(&closed, &replay_of(&sim, &csv, Hold::Linear));
            assert!(
                lin > 1e-3,
                "{frame} {model}: linear replay differs by only {lin:e}"
            );
        }
    }
}

#[test]
fn replays_of_a_continuous_run_converge_at_the_order_of_their_hold() {
    // A continuous controller makes the rotor speeds smooth in t; the CSV samples them
    // every dt. Linear interpolation errs by at most dt²/8 max|Ω̈|, so the replayed
    // trajectory differs by O(dt²) (RK4's own O(dt⁴) is far smaller): halving dt
    // divides the difference by about 4 (measured 4.005). The zero-order hold errs by
    // O(dt) max|Ω̇|: halving dt halves the difference (measured 2.02). Checked as ratios
    // in [3, 5] and [1.5, 2.5].
    let diff = |dt: f64, hold: Hold| {
        let mut cfg = SimConfig::new(Frame::Cross, Model::Reference, ScenarioKind::Roll45);
        cfg.duration = 1.0;
        cfg.dt = dt;
        let mut buf = Vec::new();
        let mut obs = (CsvWriter::new(&mut buf, "sim.csv"), Trajectory::every(1));
        simulate::<4>(&cfg, &mut obs).unwrap();
        let (w, closed) = obs;
        w.finish().unwrap();
        let csv = String::from_utf8(buf).unwrap();
        max_difference(&closed, &replay_of(&cfg, &csv, hold))
    };
    for (hold, range) in [(Hold::Linear, 3.0..=5.0), (Hold::Zoh, 1.5..=2.5)] {
        let (coarse, fine) = (diff(2e-3, hold), diff(1e-3, hold));
        let ratio = coarse / fine;
        assert!(
            range.contains(&ratio),
            "{hold}: differences {coarse:e} at 2 ms, {fine:e} at 1 ms: ratio {ratio}"
        );
    }
}

#[test]
fn the_initial_state_is_taken_as_given() {
    let p = Frame::Plus.paper_params();
    let mut cfg = ReplayConfig::new(
        Frame::Plus,
        Model::Reference,
        constant(InputKind::RotorSpeeds, vec![393.0; 4]),
    );
    cfg.initial.position = Vector3::new(1.0, -2.0, 3.0);
    cfg.initial.velocity = Vector3::new(0.5, 0.0, -0.25);
    cfg.initial.body_rates = Vector3::new(0.1, 0.2, -0.3);
    cfg.initial.attitude = replay::Attitude::Quaternion(nalgebra::Vector4::new(2.0, 0.0, 0.0, 0.0));
    let (_, x0, report) = build::<4>(&cfg).unwrap();
    assert_eq!(x0.position, Vector3::new(1.0, -2.0, 3.0));
    assert_eq!(x0.velocity, Vector3::new(0.5, 0.0, -0.25));
    assert_eq!(x0.body_rates, Vector3::new(0.1, 0.2, -0.3));
    assert_eq!(x0.quaternion, nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0));
    assert!(report.quaternion_normalised && report.quaternion_input_norm == Some(2.0));
    // Default rotor speeds: the hover trim.
    let hover = signed_sqrt(p.weight() / (4.0 * p.kf));
    assert!(
        x0.rotor_speeds
            .iter()
            .all(|w| (w - hover).abs() < 1e-12 * hover)
    );
    cfg.initial.attitude = replay::Attitude::Quaternion(nalgebra::Vector4::zeros());
    assert!(build::<4>(&cfg).is_err());
}

/// Records nothing; counts samples (an Observer used to check the sample count).
struct Count(usize);
impl Observer<4> for Count {
    fn observe(
        &mut self,
        _t: f64,
        _x: &State<4>,
        _out: &quadspec::closed_loop::Outputs<4>,
    ) -> quadspec::Result<()> {
        self.0 += 1;
        Ok(())
    }
}

#[test]
fn a_file_source_sets_the_default_duration() {
    let csv = "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,393,393,393,393\n0.05,394,394,394,394\n";
    let path = tmp("duration.csv");
    std::fs::write(&path, csv).unwrap();
    let mut s = Settings::default();
    s.input.file = Some(path.display().to_string());
    let cfg = ReplayConfig::from_settings(&s).unwrap();
    assert_eq!(cfg.duration, 0.05);
    let mut count = Count(0);
    replay::replay::<4>(&cfg, &mut count).unwrap();
    assert_eq!(count.0, 51);
}

fn quadspec(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("quadspec-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

#[test]
fn replay_cli_prints_the_final_state() {
    let out = quadspec(&[
        "replay",
        "--frame",
        "cross",
        "--model",
        "reference",
        "--rotor-speeds",
        "390,390,397,397",
        "--duration",
        "1",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let f = &v["final"];
    for key in [
        "position",
        "velocity",
        "quaternion_wxyz",
        "euler_deg",
        "body_rates",
        "rotor_speeds",
    ] {
        assert!(f[key].is_array(), "final.{key} missing: {f}");
    }
    assert_eq!(
        f["rotor_speeds"],
        serde_json::json!([390.0, 390.0, 397.0, 397.0])
    );
    assert_eq!(v["duration_s"], 1.0);
}

#[test]
fn replay_cli_writes_the_simulate_columns() {
    let csv = tmp("traj.csv");
    let out = quadspec(&[
        "replay",
        "--wrench",
        "8.25,0.01,0,0",
        "--euler-deg",
        "5,-3,10",
        "--duration",
        "0.1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        quadspec::scenario::CsvWriter::<Vec<u8>>::header(4)
    );
    let first: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        first[11..14]
            .iter()
            .map(|s| s.parse::<f64>().unwrap().round())
            .collect::<Vec<_>>(),
        vec![5.0, -3.0, 10.0]
    );
    assert_eq!(text.lines().count(), 102);
}

#[test]
fn bad_csv_names_line_and_column_and_exits_2() {
    let header = "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s";
    let cases = [
        (
            "missing-column",
            "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s\n0,1,2,3\n".to_string(),
            "line 1, column 5: missing column `omega_4_rad_s`",
        ),
        (
            "non-monotonic",
            format!("{header}\n0,393,393,393,393\n0.02,393,393,393,393\n0.01,393,393,393,393\n"),
            "line 4, column 1",
        ),
        (
            "non-numeric",
            format!("{header}\n0,393,393,393,393\n0.01,393,fast,393,393\n"),
            "line 3, column 3",
        ),
        (
            "empty",
            String::new(),
            "line 1, column 1: the file is empty",
        ),
    ];
    for (name, text, want) in cases {
        let path = tmp(&format!("{name}.csv"));
        std::fs::write(&path, text).unwrap();
        let out = quadspec(&[
            "replay",
            "--input",
            path.to_str().unwrap(),
            "--duration",
            "0.05",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        // The file is an input, not a config.
        assert!(err.starts_with("error: input `"), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: one line: {err}");
    }
}

#[test]
fn bad_replay_flags_exit_2() {
    for args in [
        vec!["replay"],
        vec!["replay", "--rotor-speeds", "390,390,397"],
        vec!["replay", "--rotor-speeds", "390,390,397,x"],
        vec![
            "replay",
            "--rotor-speeds",
            "390,390,397,397",
            "--wrench",
            "8,0,0,0",
        ],
        vec![
            "replay",
            "--rotor-speeds",
            "390,390,397,397",
            "--quaternion",
            "0,0,0,0",
        ],
        vec![
            "replay",
            "--rotor-speeds",
            "390,390,397,397",
            "--hold",
            "cubic",
        ],
        vec!["replay", "--input", "/nonexistent/quadspec.csv"],
    ] {
        let out = quadspec(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn rotor_speed_commands_pass_through_the_first_order_motor() {
    // Ω̇ = (Ω_cmd − Ω)/τ_m from the hover trim Ω_h: Ω(t) = Ω_cmd + (Ω_h − Ω_cmd) e^{−t/τ_m}.
    let tau = 0.05;
    let cmd = 400.0;
    for frame in QUADS {
        let mut cfg = ReplayConfig::new(
            frame,
            Model::Reference,
            constant(InputKind::RotorSpeeds, vec![cmd; 4]),
        );
        cfg.params = cfg.params.with(|s| s.tau_m = tau).unwrap();
        cfg.duration = 0.2;
        let p = &cfg.params;
        let hover = (p.weight() / (4.0 * p.kf)).sqrt();
        let mut traj = Trajectory::every(1);
        replay::replay::<4>(&cfg, &mut traj).unwrap();
        for s in &traj.samples {
            let want = cmd + (hover - cmd) * (-s.t / tau).exp();
            // RK4 on a linear ODE: local error (h/τ)⁵/120 |ΔΩ| ≈ 2e-10 rad/s per step
            // for h = 1 ms, below 1e-7 rad/s over 200 steps; 1e-6 leaves margin.
            for w in s.state.rotor_speeds.iter() {
                assert!((w - want).abs() < 1e-6, "{frame} t={}: {w} vs {want}", s.t);
            }
            assert_eq!(s.outputs.speeds, s.state.rotor_speeds);
            // Equal speeds on every rotor: no moment, the attitude stays level.
            assert!(
                s.outputs.euler.amax() < 1e-12,
                "{frame}: {}",
                s.outputs.euler
            );
        }
    }
}

#[test]
fn commands_beyond_the_motor_limits_are_clipped_and_reported() {
    let p = Frame::Plus.paper_params();
    // Thrust-to-weight 2: 4 Kf Ω_max² = 2 m g.
    let w_max = 2.0 * p.weight() / (4.0 * p.kf);
    for (limits, speed) in [(true, w_max.sqrt()), (false, 1000.0)] {
        let mut cfg = ReplayConfig::new(
            Frame::Plus,
            Model::Paper,
            constant(InputKind::RotorSpeeds, vec![1000.0; 4]),
        );
        cfg.model.limits = limits;
        cfg.duration = 0.05;
        let s = replay::replay::<4>(&cfg, &mut ()).unwrap();
        assert_eq!(s.saturated_fraction, if limits { 1.0 } else { 0.0 });
        for w in &s.final_state.rotor_speeds {
            assert!((w - speed).abs() < 1e-12 * speed, "limits {limits}: {w}");
        }
    }
}

#[test]
fn a_settings_file_sets_input_and_initial_state_and_flags_override_it() {
    let path = tmp("replay.toml");
    std::fs::write(
        &path,
        "frame = \"cross\"\nmodel = \"reference\"\nduration = 0.01\n[params]\ntau_m = 0.02\n\
         [input]\nkind = \"omega-squared\"\nvalues = [160000, 150000, 160000, 150000]\n\
         [initial]\nposition = [0, 0, 10]\neuler_deg = [0, 0, 30]\nrotor_speeds = [390, 390, 390, 390]\n",
    )
    .unwrap();
    let file = Settings::from_file(path.to_str().unwrap()).unwrap();
    let cfg = ReplayConfig::from_settings(&file).unwrap();
    assert_eq!(cfg.frame, Frame::Cross);
    assert_eq!(cfg.params.tau_m, 0.02);
    assert_eq!(cfg.input.kind, InputKind::OmegaSquared);
    assert_eq!(cfg.initial.position, Vector3::new(0.0, 0.0, 10.0));
    let (_, x0, _) = build::<4>(&cfg).unwrap();
    assert!((x0.euler.z - 30f64.to_radians()).abs() < 1e-15);
    assert_eq!(x0.rotor_speeds.as_slice(), &[390.0; 4]);
    let flags = Settings {
        input: replay::InputPatch {
            kind: Some("wrench".into()),
            values: Some(vec![8.0, 0.0, 0.0, 0.0]),
            ..Default::default()
        },
        initial: replay::InitialPatch {
            quaternion: Some(vec![1.0, 0.0, 0.0, 0.0]),
            ..Default::default()
        },
        ..Default::default()
    };
    let cfg = ReplayConfig::from_settings(&file.overridden_by(&flags)).unwrap();
    assert_eq!(cfg.input.kind, InputKind::Wrench);
    assert_eq!(cfg.input.source, Source::Constant(vec![8.0, 0.0, 0.0, 0.0]));
    assert!(matches!(
        cfg.initial.attitude,
        replay::Attitude::Quaternion(_)
    ));
    assert_eq!(cfg.initial.position, Vector3::new(0.0, 0.0, 10.0));
}

//! Determinism: the same inputs give bit-identical outputs. The binary is run twice
//! and its stdout (the JSON summary) and CSV trajectory compared byte for byte; the
//! library is run in rayon pools of different sizes and the results compared.
//!
//! [`in_pool`] and [`same_in_every_pool`] are the reusable part: any parallel sweep
//! (the audit's included) can be checked with them.

use quadspec::dynamics::Model;
use quadspec::frame::Frame;
use quadspec::integrate::Integrator;
use quadspec::scenario::{ScenarioKind, SimConfig, simulate_any};
use rayon::prelude::*;
use std::path::PathBuf;
use std::process::Command;

/// Runs `f` inside a fresh rayon pool of `threads` threads.
pub fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("build a rayon pool")
        .install(f)
}

/// Runs `f` in pools of 1, 2 and 4 threads and checks that every result equals the
/// first; returns it.
pub fn same_in_every_pool<T: Send + PartialEq + std::fmt::Debug>(f: impl Fn() -> T + Sync) -> T {
    let first = in_pool(1, &f);
    for threads in [2, 4] {
        assert_eq!(in_pool(threads, &f), first, "{threads} threads");
    }
    first
}

/// One run of the binary: (stdout, CSV bytes).
fn run_binary(name: &str, args: &[&str]) -> (Vec<u8>, Vec<u8>) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("determinism")
        .join(name);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    let _ = std::fs::remove_file(dir.join("run.csv"));
    let out = Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .current_dir(&dir)
        .args(["simulate", "--json", "--csv", "run.csv"])
        .args(args)
        .output()
        .expect("run quadspec");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read(dir.join("run.csv")).expect("read run.csv");
    (out.stdout, csv)
}

/// Twice the same command, in two directories: the same bytes.
fn assert_binary_deterministic(args: &[&str]) {
    let a = run_binary("a", args);
    let b = run_binary("b", args);
    assert!(!a.0.is_empty() && a.1.len() > 1000, "{args:?}: no output");
    assert!(a.0 == b.0, "{args:?}: JSON summaries differ");
    assert!(a.1 == b.1, "{args:?}: CSV trajectories differ");
}

#[test]
fn the_binary_writes_the_same_bytes_twice() {
    // Fixed-step paper model with the sampled controller, and the adaptive integrator
    // on the reference model with motor lag: the two code paths with the most state.
    assert_binary_deterministic(&[
        "--frame",
        "cross",
        "--scenario",
        "roll45",
        "--timing",
        "500",
        "--duration",
        "0.5",
    ]);
    assert_binary_deterministic(&[
        "--model",
        "reference",
        "--scenario",
        "forward-diag",
        "--integrator",
        "dopri5",
        "--tau-m",
        "0.02",
        "--dt",
        "0.01",
        "--duration",
        "0.5",
    ]);
}

/// A small sweep over frames, models, scenarios and integrators, run in parallel.
fn sweep() -> Vec<String> {
    let mut cfgs = Vec::new();
    for frame in [Frame::Plus, Frame::Cross, Frame::HexaX] {
        for model in Model::ALL {
            for scenario in [ScenarioKind::Yaw45, ScenarioKind::Forward] {
                let mut cfg = SimConfig::new(frame, model, scenario);
                cfg.duration = 0.2;
                cfg.dt = 0.002;
                cfg.integrator = if model == Model::Paper {
                    Integrator::Rk4
                } else {
                    Integrator::Dopri5
                };
                cfgs.push(cfg);
            }
        }
    }
    cfgs.par_iter()
        .map(|cfg| match simulate_any(cfg, None) {
            Ok(s) => s.to_json(),
            Err(e) => format!("error: {e}"),
        })
        .collect()
}

#[test]
fn a_parallel_sweep_is_the_same_for_any_thread_count() {
    let results = same_in_every_pool(sweep);
    assert_eq!(results.len(), 12);
    assert!(results.iter().all(|r| r.starts_with('{')), "{results:?}");
}

#[test]
fn the_library_gives_bit_identical_summaries() {
    let mut cfg = SimConfig::new(Frame::Plus, Model::Reference, ScenarioKind::Diag45);
    cfg.duration = 0.3;
    let a = simulate_any(&cfg, None).expect("run");
    let b = simulate_any(&cfg, None).expect("run");
    assert_eq!(a.to_json(), b.to_json());
    let bits = |s: &quadspec::scenario::Summary| {
        s.final_state
            .quaternion_wxyz
            .iter()
            .chain(&s.final_state.body_rates)
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
}

/// The samples of a 2 s roll step (2001 samples), the input of the CSV tests.
fn samples() -> Vec<quadspec::run::Sample<4>> {
    let cfg = SimConfig::new(Frame::Plus, Model::Paper, ScenarioKind::Roll45);
    let mut cfg = cfg;
    cfg.duration = 2.0;
    let mut traj = quadspec::run::Trajectory::<4>::every(1);
    quadspec::scenario::simulate::<4>(&cfg, &mut traj).expect("run");
    traj.samples
}

/// The CSV of `rows` samples written on the caller's thread.
fn inline_csv(samples: &[quadspec::run::Sample<4>], rows: usize) -> Vec<u8> {
    use quadspec::run::Observer;
    let mut out = Vec::new();
    let mut w = quadspec::scenario::CsvWriter::new(&mut out, "inline");
    for s in samples.iter().cycle().take(rows) {
        w.observe(s.t, &s.state, &s.outputs).expect("write");
    }
    w.finish().expect("flush");
    out
}

#[test]
fn the_csv_thread_writes_the_same_bytes_in_order_whoever_formats() {
    use quadspec::run::Observer;
    use quadspec::run::csv::{BLOCK_ROWS, record_with};
    let samples = samples();
    // 40 full blocks and a partial one: the formatting thread is far behind a body
    // that only copies numbers, so with few blocks in flight the step thread formats
    // some itself and the reorder queue must put them in their place.
    let rows = 40 * BLOCK_ROWS + 17;
    let want = inline_csv(&samples, rows);
    let blocks = rows.div_ceil(BLOCK_ROWS);
    for in_flight in [0, 1, 2, 4, 64] {
        let mut out = Vec::new();
        let here = record_with::<4, _>(&mut out, "thread", in_flight, |csv| {
            for s in samples.iter().cycle().take(rows) {
                csv.observe(s.t, &s.state, &s.outputs)?;
            }
            Ok(csv.formatted_here())
        })
        .expect("record");
        assert!(out == want, "in flight {in_flight}: the bytes differ");
        match in_flight {
            // Every block formatted on the step thread (the partial one at the end is
            // counted after the body returned).
            0 => assert_eq!(here, blocks - 1),
            // More room than blocks: the step thread never formats.
            64 => assert_eq!(here, 0),
            _ => assert!(here < blocks),
        }
    }
}

//! Criterion benches of whole runs on the run engine: a 10 s scenario at dt = 1 ms
//! (10 000 RK4 steps, 10 001 samples) without and with its CSV trajectory.
//!
//! Ids: `run_10s/<model>/plus/<csv>` with `<csv>` one of
//! - `none`: no CSV (`simulate_any(cfg, None)`);
//! - `thread`: the CSV to a sink through the run engine, its formatting on a second
//!   thread (`simulate_any(cfg, Some((sink, _)))`, what `--csv` does with
//!   `--engine readable`);
//! - `inline`: the CSV to a sink formatted on the step thread ([`CsvWriter`] as the
//!   observer), for what the second thread buys;
//! - `kernel_none` and `kernel_thread`: `none` and `thread` on the step kernel
//!   (`kernel::simulate_any(cfg, Engine::Kernel, _)`, what `quadspec simulate` and
//!   `--csv` run by default); the others are on the readable model;
//!
//! `run_10s_ratio/<model>/plus/thread_over_none` and `.../kernel_thread_over_none`
//! (the same on the kernel), the two runs alternated (`thread`, `none`, `thread`, ...)
//! so that both see the same load on a shared machine, whose
//! reported "time" is the ratio of their totals in milliseconds (1 ms = a ratio of 1);
//! and `csv_rows_10s/<model>/plus`, the formatting of the 10 001 rows alone
//! (`.../copy_calls`: the same with a copy call per number, the formatter before its
//! fixed-size copies; `.../copy_calls_over_pieces`: the two alternated, their ratio).
//!
//! The configurations are those of `benches/step.rs`: the `roll45` scenario (a 45° roll
//! step, so the mixer clips) on the paper model with the continuous controller, and on
//! the reference model with the PID sampled every step. Every bench checks its result.
//! After the runs the bench prints, for each model, the ratio of the medians of
//! `thread` (and `inline`) to `none` from this criterion run (the goal: `thread` at
//! most 1.2× `none`).
//!
//! `cargo bench --bench run` runs them; `cargo bench --bench run -- --test` runs each
//! once.

use criterion::{Criterion, Throughput};
use quadspec::controller::Timing;
use quadspec::dynamics::Model;
use quadspec::frame::Frame;
use quadspec::kernel;
use quadspec::run::Engine;
use quadspec::run::csv::{format_rows, push_row, row_width};
use quadspec::scenario::{self, CsvWriter, ScenarioKind, SimConfig, Trajectory};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::SystemTime;

const DT: f64 = 1e-3;

/// The bench configuration of `model` on the plus frame.
fn config(model: Model) -> SimConfig {
    let mut cfg = SimConfig::new(Frame::Plus, model, ScenarioKind::Roll45);
    if model == Model::Reference {
        cfg.controller.timing = Timing::Sampled { rate_hz: 1.0 / DT };
    }
    cfg
}

/// The roll step is followed and the run is finite.
fn check(s: &scenario::Summary) {
    assert!(
        s.max_abs_roll_deg > 30.0 && s.max_abs_roll_deg < 90.0,
        "roll {}",
        s.max_abs_roll_deg
    );
    assert!(s.energy_j.is_finite() && s.energy_j > 0.0);
}

/// A sink that counts the bytes and lines it is given (so the bench checks the CSV
/// was written whole without keeping it).
#[derive(Default)]
struct Counting {
    bytes: usize,
    lines: usize,
}

impl std::io::Write for Counting {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.bytes += buf.len();
        self.lines += buf.iter().filter(|&&b| b == b'\n').count();
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("run_10s");
    g.sample_size(20);
    g.throughput(Throughput::Elements(10_000));
    for model in Model::ALL {
        let cfg = config(model);
        let id = |csv: &str| format!("{}/plus/{csv}", model.name());
        check(&scenario::simulate_any(&cfg, None).expect("run"));
        let mut counted = Counting::default();
        check(&scenario::simulate_any(&cfg, Some((&mut counted, "sink"))).expect("run"));
        assert_eq!(counted.lines, 10_002, "header + 10 001 rows");
        let mut inline = Counting::default();
        {
            let mut w = CsvWriter::new(&mut inline, "sink");
            check(&scenario::simulate::<4>(&cfg, &mut w).expect("run"));
        }
        assert_eq!(inline.bytes, counted.bytes, "the same CSV either way");

        g.bench_function(id("none"), |b| {
            b.iter(|| scenario::simulate_any(black_box(&cfg), None))
        });
        g.bench_function(id("thread"), |b| {
            b.iter(|| {
                let mut sink = std::io::sink();
                scenario::simulate_any(black_box(&cfg), Some((&mut sink, "sink")))
            })
        });
        g.bench_function(id("inline"), |b| {
            b.iter(|| {
                let mut w = CsvWriter::new(std::io::sink(), "sink");
                scenario::simulate::<4>(black_box(&cfg), &mut w)
            })
        });
        let fast = kernel::simulate_any(&cfg, Engine::Kernel, None).expect("run");
        assert_eq!(fast.engine, Engine::Kernel);
        check(&fast);
        let mut rows = Counting::default();
        check(&kernel::simulate_any(&cfg, Engine::Kernel, Some((&mut rows, "sink"))).expect("run"));
        assert_eq!(rows.lines, 10_002, "header + 10 001 rows on the kernel too");
        g.bench_function(id("kernel_none"), |b| {
            b.iter(|| kernel::simulate_any(black_box(&cfg), Engine::Kernel, None))
        });
        g.bench_function(id("kernel_thread"), |b| {
            b.iter(|| {
                let mut sink = std::io::sink();
                kernel::simulate_any(black_box(&cfg), Engine::Kernel, Some((&mut sink, "sink")))
            })
        });
    }
    g.finish();

    // The paired ratio: each sample alternates the two runs, so a change of the load
    // during the measurement reaches both; on the readable model and on the kernel.
    let mut g = c.benchmark_group("run_10s_ratio");
    g.sample_size(20);
    for model in Model::ALL {
        let cfg = config(model);
        for engine in [Engine::Readable, Engine::Kernel] {
            // `kernel::simulate_any` with `Engine::Readable` is `scenario::simulate_any`.
            let run = |csv: bool| {
                let mut sink = std::io::sink();
                let out = csv.then_some((&mut sink as &mut dyn std::io::Write, "sink"));
                kernel::simulate_any(black_box(&cfg), engine, out)
            };
            let prefix = if engine == Engine::Kernel {
                "kernel_"
            } else {
                ""
            };
            let id = format!("{}/plus/{prefix}thread_over_none", model.name());
            g.bench_function(id, |b| {
                b.iter_custom(|iters| {
                    let (mut thread, mut none) = (0.0, 0.0);
                    for _ in 0..iters {
                        let start = std::time::Instant::now();
                        black_box(run(true)).expect("run");
                        thread += start.elapsed().as_secs_f64();
                        let start = std::time::Instant::now();
                        black_box(run(false)).expect("run");
                        none += start.elapsed().as_secs_f64();
                    }
                    // The ratio, as milliseconds per iteration.
                    std::time::Duration::from_secs_f64(thread / none * 1e-3 * iters as f64)
                })
            });
        }
    }
    g.finish();

    // The formatting alone: the 10 001 rows of a recorded run.
    let mut g = c.benchmark_group("csv_rows_10s");
    g.sample_size(20);
    g.throughput(Throughput::Elements(10_001));
    for model in Model::ALL {
        let cfg = config(model);
        let mut traj = Trajectory::<4>::every(1);
        scenario::simulate::<4>(&cfg, &mut traj).expect("run");
        let mut numbers = Vec::new();
        for s in &traj.samples {
            push_row(&mut numbers, s.t, &s.state, &s.outputs);
        }
        let mut text = Vec::with_capacity(4 << 20);
        g.bench_function(format!("{}/plus", model.name()), |b| {
            b.iter(|| {
                text.clear();
                format_rows(black_box(&numbers), row_width(4), &mut text);
                assert!(text.len() > 10_001 * 100);
            })
        });
        // The same rows with a copy call per number, as `format_rows` wrote them
        // before it copied each text in fixed-size pieces: the same bytes.
        let mut calls = Vec::with_capacity(4 << 20);
        format_rows_with_calls(&numbers, row_width(4), &mut calls);
        text.clear();
        format_rows(&numbers, row_width(4), &mut text);
        assert!(calls == text, "the same CSV either way");
        g.bench_function(format!("{}/plus/copy_calls", model.name()), |b| {
            b.iter(|| {
                calls.clear();
                format_rows_with_calls(black_box(&numbers), row_width(4), &mut calls);
            })
        });
        // The two alternated, as `run_10s_ratio`: the ratio of their totals (copy
        // calls over fixed-size pieces) as milliseconds per iteration.
        g.bench_function(
            format!("{}/plus/copy_calls_over_pieces", model.name()),
            |b| {
                b.iter_custom(|iters| {
                    let (mut with_calls, mut pieces) = (0.0, 0.0);
                    for _ in 0..iters {
                        let start = std::time::Instant::now();
                        calls.clear();
                        format_rows_with_calls(black_box(&numbers), row_width(4), &mut calls);
                        with_calls += start.elapsed().as_secs_f64();
                        let start = std::time::Instant::now();
                        text.clear();
                        format_rows(black_box(&numbers), row_width(4), &mut text);
                        pieces += start.elapsed().as_secs_f64();
                    }
                    std::time::Duration::from_secs_f64(with_calls / pieces * 1e-3 * iters as f64)
                })
            },
        );
    }
    g.finish();
}

/// [`format_rows`] as it was written before its fixed-size copies: each number's text
/// appended with `extend_from_slice` (a `memcpy` call of a length known at run time).
fn format_rows_with_calls(values: &[f64], width: usize, text: &mut Vec<u8>) {
    let mut buf = zmij::Buffer::new();
    for row in values.chunks_exact(width) {
        let (flag, numbers) = row.split_last().unwrap_or((&0.0, &[]));
        for (i, v) in numbers.iter().enumerate() {
            if i > 0 {
                text.push(b',');
            }
            text.extend_from_slice(buf.format(*v).as_bytes());
        }
        text.extend_from_slice(if *flag != 0.0 { b",1\n" } else { b",0\n" });
    }
}

/// Where criterion writes its results (as criterion finds it).
fn criterion_home() -> Option<PathBuf> {
    if let Some(home) = std::env::var_os("CRITERION_HOME") {
        return Some(PathBuf::from(home));
    }
    if let Some(target) = std::env::var_os("CARGO_TARGET_DIR") {
        return Some(PathBuf::from(target).join("criterion"));
    }
    // target/release/deps/run-<hash>
    let exe = std::env::current_exe().ok()?;
    Some(exe.parent()?.parent()?.parent()?.join("criterion"))
}

/// The median of `group/id` measured by this process (written after `start`), ns.
fn median(group: &str, id: &str, start: SystemTime) -> Option<f64> {
    let path = criterion_home()?
        .join(group)
        .join(id.replace('/', "_"))
        .join("new")
        .join("estimates.json");
    if std::fs::metadata(&path).ok()?.modified().ok()? < start {
        return None;
    }
    let text = std::fs::read_to_string(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["median"]["point_estimate"].as_f64()
}

/// Prints the ratios of the medians measured by this process.
fn ratios(start: SystemTime) {
    for model in Model::ALL {
        let name = model.name();
        let id = |csv: &str| format!("{name}/plus/{csv}");
        let verdict = |r: f64| if r <= 1.2 { "met" } else { "not met" };
        if let (Some(none), Some(thread), Some(inline)) = (
            median("run_10s", &id("none"), start),
            median("run_10s", &id("thread"), start),
            median("run_10s", &id("inline"), start),
        ) {
            println!(
                "run_10s/{name}/plus: none {:.3} ms, thread {:.3} ms ({:.3}× none: goal ≤ 1.2×, {}), inline {:.3} ms ({:.3}× none)",
                none / 1e6,
                thread / 1e6,
                thread / none,
                verdict(thread / none),
                inline / 1e6,
                inline / none,
            );
        }
        if let (Some(none), Some(k_none), Some(k_thread)) = (
            median("run_10s", &id("none"), start),
            median("run_10s", &id("kernel_none"), start),
            median("run_10s", &id("kernel_thread"), start),
        ) {
            println!(
                "run_10s/{name}/plus on the kernel: none {:.3} ms ({:.2}× faster than the readable none), thread {:.3} ms ({:.3}× kernel none: goal ≤ 1.2×, {})",
                k_none / 1e6,
                none / k_none,
                k_thread / 1e6,
                k_thread / k_none,
                verdict(k_thread / k_none),
            );
        }
        for engine in ["", "kernel_"] {
            if let Some(p) = median(
                "run_10s_ratio",
                &id(&format!("{engine}thread_over_none")),
                start,
            ) {
                let r = p / 1e6;
                println!(
                    "run_10s_ratio/{name}/plus/{engine}thread_over_none: thread / none alternated {r:.3} (goal ≤ 1.2, {})",
                    verdict(r)
                );
            }
        }
        if let Some(r) = median("csv_rows_10s", &format!("{name}/plus"), start) {
            println!("csv_rows_10s/{name}/plus: {:.3} ms", r / 1e6);
            if let Some(c) = median("csv_rows_10s", &format!("{name}/plus/copy_calls"), start) {
                println!(
                    "csv_rows_10s/{name}/plus/copy_calls: {:.3} ms ({:.3}× the fixed-size copies)",
                    c / 1e6,
                    c / r
                );
            }
            if let Some(p) = median(
                "csv_rows_10s",
                &format!("{name}/plus/copy_calls_over_pieces"),
                start,
            ) {
                println!(
                    "csv_rows_10s/{name}/plus/copy_calls_over_pieces: {:.3} alternated",
                    p / 1e6
                );
            }
        }
    }
}

fn main() {
    let start = SystemTime::now();
    let mut c = Criterion::default().configure_from_args();
    runs(&mut c);
    c.final_summary();
    ratios(start);
}

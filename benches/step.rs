//! Criterion benches of the step. Ids are hierarchical:
//! `derivative/{paper,reference}/{plus,cross}`, `rk4_step/...`, `scenario_10s/...`,
//! `scenario_10s_csv/...`, `csv_writer_10s/...` (the CSV alone: the rows of a recorded run
//! through `CsvWriter`, on this thread; `benches/run.rs` has the formatting alone),
//! `fast_rk4_step/...` (the kernel's single-vehicle path), `batch/N`, `batch_avx2/N`
//! (the 4-lane build), `batch_paper/N`, `batch_lag/N` (τ_m = 0.03 s), `batch_par/N`
//! (both cores), `fleet/N` and `fleet/N_maxima` (the per-lane batch, without and with
//! observation), all per vehicle-step throughput; with `--features cpp-baseline` also
//! `cpp_step/reference/plus`, `cpp_batch4/N` and `cpp_batch8/N` (the plain C++ step).
//!
//! The configurations are the targets' ones: the reference model (quaternion, quadratic
//! body drag, gyroscopic and reaction terms, mixer with limits) with the PID sampled once
//! per step (1 kHz, zero-order hold), and the paper model with the continuous
//! controller, both on the `roll45` scenario (a 45° roll step, so the mixer clips) at
//! dt = 1 ms with RK4. Every bench checks its result, so it cannot time the wrong thing.
//!
//! `cargo bench --bench step` runs them; `cargo bench -- --test` runs each once.

use criterion::{Criterion, Throughput, criterion_group};
use quadspec::closed_loop::ClosedLoop;
use quadspec::controller::Timing;
use quadspec::dynamics::{Model, State};
use quadspec::frame::Frame;
use quadspec::integrate::{Integrator, Stepper, System};
use quadspec::kernel::{Batch, FastQuad, Fleet, Simd, Span};
use quadspec::run::csv::CsvWriter;
use quadspec::run::{Maxima, Observer, Trajectory};
use quadspec::scenario::{self, ScenarioKind, SimConfig};
use std::hint::black_box;

const DT: f64 = 1e-3;

/// The bench configuration of `model` on `frame`.
fn config(frame: Frame, model: Model) -> SimConfig {
    let mut cfg = SimConfig::new(frame, model, ScenarioKind::Roll45);
    if model == Model::Reference {
        cfg.controller.timing = Timing::Sampled { rate_hz: 1.0 / DT };
    }
    cfg
}

fn cases() -> Vec<(String, Frame, Model)> {
    let mut v = Vec::new();
    for model in Model::ALL {
        for frame in Frame::QUADS {
            v.push((format!("{}/{}", model.name(), frame.name()), frame, model));
        }
    }
    v
}

/// The closed loop and a state 50 ms into the roll step (rates and errors non-zero).
fn warmed(frame: Frame, model: Model) -> (ClosedLoop<4>, State<4>) {
    warmed_cfg(&config(frame, model))
}

fn assert_sane(x: &State<4>) {
    assert!(x.first_non_finite().is_none(), "non-finite state");
    assert!(
        (x.quaternion.norm() - 1.0).abs() < 1e-9,
        "quaternion not unit"
    );
    assert!(
        x.body_rates.x.abs() > 1e-6,
        "the roll step must be under way"
    );
}

fn derivative(c: &mut Criterion) {
    let mut g = c.benchmark_group("derivative");
    for (id, frame, model) in cases() {
        let (sys, x) = warmed(frame, model);
        let d = sys.derivative(0.05, &x);
        assert!(d.body_rates.x.abs() > 0.0 && d.first_non_finite().is_none());
        g.bench_function(&id, |b| {
            b.iter(|| sys.derivative(black_box(0.05), black_box(&x)))
        });
    }
    g.finish();
}

fn rk4_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("rk4_step");
    g.throughput(Throughput::Elements(1));
    for (id, frame, model) in cases() {
        let (mut sys, x0) = warmed(frame, model);
        let sampled = sys.sample_period().is_some();
        let mut stepper = Stepper::new(Integrator::Rk4);
        let mut step = |sys: &mut ClosedLoop<4>, x: &State<4>| {
            let mut x = stepper.step(sys, 0.05, x, DT).expect("rk4 step");
            if sampled {
                sys.sample(&mut x);
            }
            x
        };
        let x1 = step(&mut sys, &x0);
        assert_sane(&x1);
        assert!(x1 != x0);
        g.bench_function(&id, |b| b.iter(|| step(&mut sys, black_box(&x0))));
    }
    g.finish();
}

fn fast_rk4_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("fast_rk4_step");
    g.throughput(Throughput::Elements(1));
    for (id, frame, model) in cases() {
        let (sys, x0) = warmed(frame, model);
        let fast = FastQuad::new(&sys);
        let mut reference_sys = sys.clone();
        let mut reference = x0;
        let mut stepper = Stepper::new(Integrator::Rk4);
        reference = stepper
            .step(&reference_sys, 0.05, &reference, DT)
            .expect("rk4 step");
        if reference_sys.sample_period().is_some() {
            reference_sys.sample(&mut reference);
        }
        let q0 = fast.load(&x0);
        let mut q = q0;
        fast.step_and_sample(&mut q, DT);
        let x1 = fast.store(&q);
        assert_sane(&x1);
        assert!((x1.body_rates - reference.body_rates).amax() < 1e-9);
        g.bench_function(&id, |b| {
            b.iter(|| {
                let mut q = black_box(q0);
                fast.step_and_sample(&mut q, DT);
                q
            })
        });
    }
    g.finish();
}

/// Summary checks of the roll45 scenario: the step is followed and the run is finite.
fn assert_roll45(s: &scenario::Summary) {
    assert!(
        s.max_abs_roll_deg > 30.0 && s.max_abs_roll_deg < 90.0,
        "roll {}",
        s.max_abs_roll_deg
    );
    assert!(s.energy_j.is_finite() && s.energy_j > 0.0);
}

fn scenario_10s(c: &mut Criterion) {
    let mut g = c.benchmark_group("scenario_10s");
    g.sample_size(10);
    g.throughput(Throughput::Elements(10_000));
    for (id, frame, model) in cases() {
        let cfg = config(frame, model);
        assert_roll45(&scenario::simulate::<4>(&cfg, &mut ()).expect("run"));
        g.bench_function(&id, |b| {
            b.iter(|| scenario::simulate::<4>(black_box(&cfg), &mut ()))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("scenario_10s_csv");
    g.sample_size(10);
    g.throughput(Throughput::Elements(10_000));
    for (id, frame, model) in cases() {
        let cfg = config(frame, model);
        let mut buf: Vec<u8> = Vec::with_capacity(4 << 20);
        let s = scenario::simulate_any(&cfg, Some((&mut buf, "bench"))).expect("run");
        assert_roll45(&s);
        assert_eq!(
            buf.iter().filter(|&&b| b == b'\n').count(),
            10_002,
            "header + 10001 rows"
        );
        g.bench_function(&id, |b| {
            b.iter(|| {
                buf.clear();
                scenario::simulate_any(black_box(&cfg), Some((&mut buf, "bench")))
            })
        });
    }
    g.finish();

    // The CSV alone: the 10 001 rows of a recorded run written again.
    let mut g = c.benchmark_group("csv_writer_10s");
    g.sample_size(10);
    g.throughput(Throughput::Elements(10_001));
    for (id, frame, model) in cases() {
        let cfg = config(frame, model);
        let mut traj = Trajectory::<4>::every(1);
        scenario::simulate::<4>(&cfg, &mut traj).expect("run");
        assert_eq!(traj.samples.len(), 10_001);
        let mut buf: Vec<u8> = Vec::with_capacity(4 << 20);
        g.bench_function(&id, |b| {
            b.iter(|| {
                buf.clear();
                let mut w = CsvWriter::new(&mut buf, "bench");
                for s in &traj.samples {
                    w.observe(s.t, &s.state, &s.outputs).expect("format");
                }
                w.finish().expect("flush");
                assert!(buf.len() > 10_001 * 100);
            })
        });
    }
    g.finish();
}

/// `n` states of the warmed `frame`/`model` case, each with a slightly different roll
/// rate (so no two lanes are equal).
fn spread_states(x0: &State<4>, n: usize) -> Vec<State<4>> {
    (0..n)
        .map(|i| {
            let mut x = *x0;
            x.body_rates.x *= 1.0 + 1e-3 * i as f64;
            x
        })
        .collect()
}

/// The uniform batch of `sys` over `states`, stepped once and checked.
fn checked_batch(fast: &FastQuad, states: &[State<4>], simd: Simd) -> Batch {
    let mut b0 = Batch::with_simd(fast.clone(), states, simd);
    b0.step(DT);
    assert_sane(&b0.get(0).expect("vehicle 0"));
    Batch::with_simd(fast.clone(), states, simd)
}

/// The bench's reference configuration with τ_m = 0.03 s (motor lag, reaction torque).
fn lag_config(frame: Frame) -> SimConfig {
    let mut cfg = config(frame, Model::Reference);
    cfg.params = cfg.params.with(|s| s.tau_m = 0.03).expect("valid tau_m");
    cfg
}

/// The closed loop of `cfg` and a state 50 ms into its roll step.
fn warmed_cfg(cfg: &SimConfig) -> (ClosedLoop<4>, State<4>) {
    let (mut sys, mut x) = scenario::build::<4>(cfg).expect("bench config builds");
    let mut stepper = Stepper::new(Integrator::Rk4);
    let sampled = sys.sample_period().is_some();
    if sampled {
        sys.sample(&mut x);
    }
    for i in 0..50 {
        x = stepper
            .step(&sys, i as f64 * DT, &x, DT)
            .expect("warm-up step");
        if sampled {
            sys.sample(&mut x);
        }
    }
    (sys, x)
}

/// `n` runs of the bench's reference configuration that differ in every number a
/// Monte Carlo study draws (mass, inertia, J_r, drag, gains, roll set-point), on both
/// frames, over a span long enough for any bench (10⁴ s).
fn fleet_runs(n: usize) -> (Vec<(ClosedLoop<4>, State<4>)>, Span) {
    let mut span = None;
    let runs = (0..n)
        .map(|i| {
            let u = (i as f64 * 0.618_033_988_749_895).fract() - 0.5;
            let frame = if i % 2 == 0 {
                Frame::Plus
            } else {
                Frame::Cross
            };
            let mut cfg = config(frame, Model::Reference);
            cfg.duration = 1.0e4;
            cfg.params = cfg
                .params
                .with(|s| {
                    s.mass *= 1.0 + 0.1 * u;
                    s.inertia = s.inertia.map(|v| v * (1.0 - 0.1 * u));
                    s.jr *= 1.0 + 0.5 * u;
                    s.drag = s.drag.map(|v| v * (1.0 + 0.3 * u));
                    s.gains.roll.kp *= 1.0 + 0.2 * u;
                })
                .expect("valid draw");
            span.get_or_insert_with(|| Span::of(&cfg).expect("span"));
            scenario::build::<4>(&cfg).expect("draw builds")
        })
        .collect();
    (runs, span.expect("n > 0"))
}

fn batch(c: &mut Criterion) {
    let (sys, x0) = warmed(Frame::Plus, Model::Reference);
    let fast = FastQuad::new(&sys);
    let simd = Simd::detect();
    let mut g = c.benchmark_group("batch");
    for n in [1usize, 64, 1024, 16384] {
        let mut bt = checked_batch(&fast, &spread_states(&x0, n), simd);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(n.to_string(), |b| b.iter(|| bt.step(black_box(DT))));
        assert!(bt.get(n - 1).expect("last").first_non_finite().is_none());
    }
    g.finish();

    // The same on the 4-lane AVX2 build (the lane-width lever).
    let mut g = c.benchmark_group("batch_avx2");
    let n = 1024;
    let mut bt = checked_batch(&fast, &spread_states(&x0, n), Simd::Avx2);
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function(n.to_string(), |b| b.iter(|| bt.step(black_box(DT))));
    g.finish();

    // The paper model (continuous controller) and the reference model with a motor lag.
    for (name, cfg) in [
        ("batch_paper", config(Frame::Plus, Model::Paper)),
        ("batch_lag", lag_config(Frame::Plus)),
    ] {
        let (sys, x0) = warmed_cfg(&cfg);
        let fast = FastQuad::new(&sys);
        let mut g = c.benchmark_group(name);
        let mut bt = Batch::with_simd(fast.clone(), &spread_states(&x0, n), simd);
        bt.step(DT);
        assert!(bt.get(0).expect("vehicle 0").first_non_finite().is_none());
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(n.to_string(), |b| b.iter(|| bt.step(black_box(DT))));
        g.finish();
    }

    let mut g = c.benchmark_group("batch_par");
    for n in [1024usize, 16384] {
        let states = spread_states(&x0, n);
        let mut bt = Batch::new(fast.clone(), &states);
        let mut serial = bt.clone();
        bt.step_par(DT);
        serial.step(DT);
        assert_eq!(bt.get(n - 1), serial.get(n - 1), "parallel = serial");
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(n.to_string(), |b| b.iter(|| bt.step_par(black_box(DT))));
    }
    g.finish();

    // The per-lane batch: every lane its own numbers and frame, one step per iteration,
    // without observation and with the run maxima folded every step.
    let mut g = c.benchmark_group("fleet");
    let (runs, span) = fleet_runs(n);
    let mut fleet = Fleet::new(&runs, span).expect("one fleet");
    let mut none = vec![(); n];
    assert!(fleet.step(&mut none).expect("observers"));
    assert!(fleet.failure(0).is_none() && fleet.failure(n - 1).is_none());
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function(n.to_string(), |b| {
        b.iter(|| fleet.step(&mut none).expect("observers"))
    });
    let mut fleet = Fleet::new(&runs, span).expect("one fleet");
    let mut maxima = vec![Maxima::default(); n];
    assert!(fleet.step(&mut maxima).expect("observers"));
    assert!(maxima[0].samples == 2 && maxima[n - 1].euler.x > 0.0);
    g.bench_function(format!("{n}_maxima"), |b| {
        b.iter(|| fleet.step(&mut maxima).expect("observers"))
    });
    g.finish();
}

/// The plain C++ step beside the kernel (`--features cpp-baseline`): one vehicle, and
/// blocks of 4 and 8 vehicles, on the same state as `fast_rk4_step/reference/plus` and
/// `batch/1024`; each checked against the kernel.
#[cfg(feature = "cpp-baseline")]
fn cpp(c: &mut Criterion) {
    use quadspec::kernel::baseline::{Cpp, CppBatch};
    let (sys, x0) = warmed(Frame::Plus, Model::Reference);
    let cpp = Cpp::new(&sys).expect("the bench configuration");
    let fast = FastQuad::new(&sys);
    let mut q = fast.load(&x0);
    fast.step_and_sample(&mut q, DT);
    let want = fast.store(&q);
    let mut g = c.benchmark_group("cpp_step");
    g.throughput(Throughput::Elements(1));
    let q0 = cpp.load(&x0);
    let mut one = q0;
    cpp.step_and_sample(&mut one, DT);
    assert!((cpp.store(&one).body_rates - want.body_rates).amax() < 1e-9);
    g.bench_function("reference/plus", |b| {
        b.iter(|| {
            let mut q = black_box(q0);
            cpp.step_and_sample(&mut q, DT);
            q
        })
    });
    g.finish();
    let n = 1024;
    let states = spread_states(&x0, n);
    for width in [4, 8] {
        let mut g = c.benchmark_group(format!("cpp_batch{width}"));
        let mut bt = CppBatch::new(&cpp, &states, width).expect("width");
        bt.step(DT);
        let got = bt.get(0).expect("vehicle 0");
        assert!((got.body_rates - want.body_rates).amax() < 1e-9);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(n.to_string(), |b| b.iter(|| bt.step(black_box(DT))));
        g.finish();
    }
}

#[cfg(not(feature = "cpp-baseline"))]
fn cpp(_c: &mut Criterion) {}

criterion_group!(
    benches,
    derivative,
    rk4_step,
    fast_rk4_step,
    scenario_10s,
    batch,
    cpp
);

/// Instruction counting on a loaded machine: `STEP_BENCH_COUNT="<case> <iterations>"
/// valgrind --tool=callgrind target/release/deps/step-*` runs one case that many times
/// and nothing else; the difference of two iteration counts divided by their difference
/// is the instructions per iteration. Cases: `rk4/<model>/<frame>`,
/// `fast/<model>/<frame>`, `batch/<n>`, `batch_paper/<n>`, `batch_lag/<n>`, `fleet/<n>`
/// (one step of n vehicles), `scenario/<model>/<frame>`
/// and `scenario_csv/<model>/<frame>` (one 10 s run).
fn count_mode(spec: &str) {
    let mut it = spec.split_whitespace();
    let case = it.next().expect("case");
    let iterations: usize = it.next().and_then(|n| n.parse().ok()).expect("iterations");
    let parts: Vec<&str> = case.split('/').collect();
    let pick = |m: &str, f: &str| {
        let model: Model = m.parse().expect("model");
        let frame: Frame = f.parse().expect("frame");
        (frame, model)
    };
    match parts.as_slice() {
        ["rk4", m, f] => {
            let (frame, model) = pick(m, f);
            let (mut sys, x0) = warmed(frame, model);
            let sampled = sys.sample_period().is_some();
            let mut stepper = Stepper::new(Integrator::Rk4);
            for _ in 0..iterations {
                let mut x = stepper.step(&sys, 0.05, black_box(&x0), DT).expect("step");
                if sampled {
                    sys.sample(&mut x);
                }
                black_box(x);
            }
        }
        ["fast", m, f] => {
            let (frame, model) = pick(m, f);
            let (sys, x0) = warmed(frame, model);
            let fast = FastQuad::new(&sys);
            let q0 = fast.load(&x0);
            for _ in 0..iterations {
                let mut q = black_box(q0);
                fast.step_and_sample(&mut q, DT);
                black_box(q);
            }
        }
        [kind @ ("batch" | "batch_paper" | "batch_lag"), n] => {
            let cfg = match *kind {
                "batch" => config(Frame::Plus, Model::Reference),
                "batch_paper" => config(Frame::Plus, Model::Paper),
                _ => lag_config(Frame::Plus),
            };
            let (sys, x0) = warmed_cfg(&cfg);
            let n: usize = n.parse().expect("n");
            let mut bt = Batch::new(FastQuad::new(&sys), &spread_states(&x0, n));
            for _ in 0..iterations {
                bt.step(black_box(DT));
            }
            black_box(bt.get(0));
        }
        ["fleet", n] => {
            let n: usize = n.parse().expect("n");
            let (runs, span) = fleet_runs(n);
            let mut fleet = Fleet::new(&runs, span).expect("one fleet");
            let mut none = vec![(); n];
            for _ in 0..iterations {
                fleet.step(&mut none).expect("observers");
            }
            black_box(fleet.state(0));
        }
        [kind @ ("scenario" | "scenario_csv"), m, f] => {
            let (frame, model) = pick(m, f);
            let cfg = config(frame, model);
            let mut buf: Vec<u8> = Vec::with_capacity(4 << 20);
            for _ in 0..iterations {
                buf.clear();
                let csv = (*kind == "scenario_csv")
                    .then_some((&mut buf as &mut dyn std::io::Write, "count"));
                black_box(scenario::simulate_any(&cfg, csv).expect("run"));
            }
        }
        _ => panic!("unknown case {case}"),
    }
}

fn main() {
    if let Ok(spec) = std::env::var("STEP_BENCH_COUNT") {
        count_mode(&spec);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}

//! Criterion bench of the audit's Monte Carlo study: `monte_carlo/<draws>` flies
//! `<draws>` paired draws of the paper's parameters under both drawn configurations
//! (paper-faithful and physical), every manoeuvre a claim needs, both frames, 10 s at
//! the study's step (the audit's 1 ms) each, as `quadspec audit` does, and reports the throughput in
//! vehicle-steps per second (criterion's "elements").
//!
//! `cargo bench --bench audit` runs it; `cargo bench --bench audit -- --test` runs it
//! once.

use criterion::{Criterion, Throughput};
use quadspec::audit::{AuditConfig, monte_carlo};
use std::hint::black_box;

/// Draws per iteration: enough for every chunk of work to reach both cores.
const DRAWS: usize = 4;

fn bench(c: &mut Criterion) {
    let mut cfg = AuditConfig::paper();
    cfg.mc.draws = DRAWS;
    let probe = monte_carlo(&cfg).expect("the study runs");
    let steps_per_run = (cfg.duration / cfg.mc.dt).round() as u64;
    let vehicle_steps = probe.runs as u64 * steps_per_run;
    let mut group = c.benchmark_group("monte_carlo");
    group.sample_size(10);
    group.throughput(Throughput::Elements(vehicle_steps));
    group.bench_function(DRAWS.to_string(), |b| {
        b.iter(|| {
            let r = monte_carlo(black_box(&cfg)).expect("the study runs");
            assert_eq!(r.runs, probe.runs);
            r
        })
    });
    group.finish();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}

//! No heap allocation in the step loop (issue 6), shown with a counting global
//! allocator. Its own test target (`cargo test --test alloc`) so that the allocator
//! counts nothing but these tests; the counter is per thread, so the test harness's
//! other threads do not disturb it.
//!
//! Covered: the readable model's `ClosedLoop::derivative`, `outputs`, `sample`,
//! `Stepper::step` with every integrator and `check_state`; whole runs of
//! `scenario::simulate` (the allocation count of a run does not depend on its length);
//! the kernel's single-vehicle step and `Batch::step`. Not covered: `Batch::step_par`,
//! whose work runs on rayon's threads (the kernel it calls is the one `Batch::step`
//! runs).

use quadspec::closed_loop::ClosedLoop;
use quadspec::controller::Timing;
use quadspec::dynamics::{Model, State};
use quadspec::frame::Frame;
use quadspec::integrate::{Integrator, Stepper, System};
use quadspec::kernel::{Batch, FastQuad};
use quadspec::scenario::{self, ScenarioKind, SimConfig};
use std::alloc::{GlobalAlloc, Layout, System as Sys};
use std::cell::Cell;

thread_local! {
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a
// const-initialised thread-local without destructor, which does not allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded with the caller's layout.
        unsafe { Sys.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded with the caller's layout.
        unsafe { Sys.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded with the caller's pointer, layout and size.
        unsafe { Sys.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded with the caller's pointer and layout.
        unsafe { Sys.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made on this thread by `f`.
fn allocations(f: impl FnOnce()) -> u64 {
    let before = COUNT.with(Cell::get);
    f();
    COUNT.with(Cell::get) - before
}

/// The counter sees an allocation (so a zero below means something).
#[test]
fn the_counter_counts() {
    let n = allocations(|| {
        let v = std::hint::black_box(vec![1.0f64; 16]);
        assert_eq!(v.len(), 16);
    });
    assert_eq!(n, 1);
}

fn configs() -> Vec<SimConfig> {
    let mut v = Vec::new();
    for model in Model::ALL {
        for frame in Frame::QUADS {
            for sampled in [false, true] {
                let mut cfg = SimConfig::new(frame, model, ScenarioKind::Roll45);
                if sampled {
                    cfg.controller.timing = Timing::Sampled { rate_hz: 1000.0 };
                }
                v.push(cfg);
            }
        }
    }
    // Motor lag and the derivative on error, too.
    let mut lag = SimConfig::new(Frame::Cross, Model::Reference, ScenarioKind::Diag45);
    lag.params = lag.params.with(|s| s.tau_m = 0.02).expect("valid tau_m");
    lag.controller.derivative = quadspec::controller::DerivativeMode::Error;
    v.push(lag);
    v
}

fn built(cfg: &SimConfig) -> (ClosedLoop<4>, State<4>) {
    scenario::build::<4>(cfg).expect("config builds")
}

#[test]
fn readable_step_loop_does_not_allocate() {
    for cfg in configs() {
        for integrator in Integrator::ALL {
            let (mut sys, mut x) = built(&cfg);
            let mut stepper = Stepper::new(integrator);
            let sampled = sys.sample_period().is_some();
            let n = allocations(|| {
                let mut t = 0.0;
                for _ in 0..200 {
                    x = stepper.step(&sys, t, &x, 1e-3).expect("step");
                    t += 1e-3;
                    quadspec::run::check_state(t, &x).expect("finite");
                    if sampled {
                        sys.sample(&mut x);
                    }
                    let out = sys.outputs(&x);
                    let d = sys.derivative(t, &x);
                    std::hint::black_box((out, d));
                }
            });
            assert_eq!(
                n,
                0,
                "{} {} {}: {n} allocations in 200 steps",
                cfg.frame,
                cfg.model.model.name(),
                integrator.name()
            );
        }
    }
}

#[test]
fn a_run_allocates_the_same_for_any_length() {
    for cfg in configs() {
        let run = |duration: f64| {
            let mut c = cfg.clone();
            c.duration = duration;
            allocations(|| {
                scenario::simulate::<4>(&c, &mut ()).expect("run");
            })
        };
        let (short, long) = (run(0.01), run(1.0));
        assert_eq!(short, long, "{}: the step loop allocates", cfg.frame);
    }
}

#[test]
fn kernel_step_loop_does_not_allocate() {
    for cfg in configs() {
        let (mut sys, mut x) = built(&cfg);
        if sys.sample_period().is_some() {
            sys.sample(&mut x);
        }
        let fast = FastQuad::new(&sys);
        let mut q = fast.load(&x);
        let mut batch = Batch::new(fast.clone(), &vec![x; 37]);
        let n = allocations(|| {
            for _ in 0..200 {
                fast.step_and_sample(&mut q, 1e-3);
                batch.step(1e-3);
            }
        });
        std::hint::black_box((&q, &batch));
        assert_eq!(n, 0, "{}: {n} allocations in 200 kernel steps", cfg.frame);
        assert!(fast.store(&q).first_non_finite().is_none());
    }
}

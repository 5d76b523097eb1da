//! Tick labels of the figures: plain decimals, no `−0`, the power of ten on the axis
//! label, log ticks at powers of ten.

use quadspec::plot::ticks::{linear_ticks, log_ticks};
use quadspec::plot::{Axis, Scale};

fn row(scale: Scale, lo: f64, hi: f64) -> String {
    let t = match scale {
        Scale::Linear => linear_ticks(lo, hi),
        Scale::Log => log_ticks(lo, hi),
    };
    let axis = Axis {
        scale,
        ..Axis::linear("q", "deg")
    };
    format!(
        "{scale:?} [{lo:e}, {hi:e}] -> {} | {}",
        axis.label(t.factor),
        t.labels().join("  ")
    )
}

#[test]
fn plot_ticks() {
    let cases = [
        (Scale::Linear, 0.0, 45.0),
        (Scale::Linear, -2.7e-4, 1.2e-5),
        (Scale::Linear, -1.0e-8, 1.1e-8),
        (Scale::Linear, -0.35, 0.35),
        (Scale::Linear, 337.3, 337.7),
        (Scale::Linear, 0.0, 2.0),
        (Scale::Linear, 0.0, 0.25),
        (Scale::Linear, -233.0, 85.0),
        (Scale::Linear, 0.0, 3.2e6),
        (Scale::Log, 1e-6, 1e-2),
        (Scale::Log, 0.004, 300.0),
        (Scale::Log, 1e-13, 300.0),
        (Scale::Log, 1.5, 8.0),
    ];
    let table: Vec<String> = cases.iter().map(|&(s, lo, hi)| row(s, lo, hi)).collect();
    crate::settings().bind(|| insta::assert_snapshot!("plot_ticks", table.join("\n")));
}

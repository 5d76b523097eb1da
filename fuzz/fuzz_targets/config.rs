//! The TOML config loader end to end: any text either is rejected with a one-line
//! error, or resolves to a run that (shortened to at most 20 steps) finishes with a
//! finite summary or stops with a one-line error, on both engines. Never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use quadspec::config::Settings;
use quadspec::kernel::simulate_any;
use quadspec::run::Engine;

fn one_line(e: &quadspec::Error) {
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "a multi-line message: {msg:?}");
    assert!(!msg.is_empty());
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let settings = match Settings::from_toml_str(text, "<fuzz>") {
        Ok(s) => s,
        Err(e) => return one_line(&e),
    };
    let mut cfg = match settings.resolve() {
        Ok(c) => c,
        Err(e) => {
            assert!(e.is_bad_input(), "resolve gave a run failure: {e}");
            return one_line(&e);
        }
    };
    // Keep every input cheap: at most 20 steps (dt ≤ duration still holds).
    cfg.duration = cfg.duration.min(20.0 * cfg.dt);
    for engine in Engine::ALL {
        match simulate_any(&cfg, engine, None) {
            Ok(s) => {
                let numbers = [
                    s.max_abs_roll_deg,
                    s.max_abs_pitch_deg,
                    s.max_abs_yaw_deg,
                    s.max_abs_omega_r,
                    s.energy_j,
                    s.mean_power_w,
                    s.saturated_fraction,
                ];
                assert!(
                    numbers.iter().all(|v| v.is_finite()),
                    "a non-finite summary: {numbers:?}"
                );
            }
            Err(e) => one_line(&e),
        }
    }
});

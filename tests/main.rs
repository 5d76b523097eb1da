mod bad_input;
mod determinism;
mod divergence;
mod fuzz_regressions;

mod bad_input;
mod determinism;
mod divergence;

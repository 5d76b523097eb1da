//! Integration tests: the model through its public API, and the `quadspec` binary.

mod audit;
mod cli;
mod model;
mod replay;
mod kernel;

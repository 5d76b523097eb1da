//! The executable spec (draft).

mod harness;
mod mixer;
mod strategies;
mod symmetry;

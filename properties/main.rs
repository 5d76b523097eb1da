//! The executable spec (draft).

mod decoupling;
mod harness;
mod mixer;
mod strategies;
mod symmetry;

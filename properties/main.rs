//! The executable spec (draft).

mod conventions;
mod decoupling;
mod energy;
mod harness;
mod integrators;
mod mixer;
mod robustness;
mod strategies;
mod symmetry;

//! The executable spec (draft).

mod decoupling;
mod energy;
mod harness;
mod integrators;
mod mixer;
mod strategies;
mod symmetry;

//! The executable spec (draft).

mod decoupling;
mod energy;
mod harness;
mod mixer;
mod strategies;
mod symmetry;
mod integrators;

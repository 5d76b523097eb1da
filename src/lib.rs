//! # quadspec
//!
//! An executable, verified reference model of plus- and cross-configuration
//! quadcopters (and other multirotors), and an audit of K.K. Ali and A.A. Jaber,
//! "Comparing Dynamic Model and Flight Control of Plus and Cross Quadcopter
//! Configurations" (FME Transactions). Equation numbers (Eq N) refer to that paper.
//!
//! Layers, each importing only those before it:
//! [`error`] → [`params`] → [`frame`] → [`mixer`] → [`dynamics`] → [`controller`] →
//! [`integrate`] → [`closed_loop`] → [`run`] → [`budget`] → [`scenario`] → [`config`] → [`replay`]; the attainable moment sets of
//! [`authority`] are taken from the [`mixer`]; the paper's printed
//! equations and their checks are in [`misprints`], with the dimension type of
//! [`units`]. [`sweep`] flies grids and random designs of [`config`]'s settings, with
//! the audit's named configurations and shard checks.
//!
//! Conventions (stated in full in [`frame`] and [`dynamics`]): world frame right-handed
//! with z up; body frame x forward, y left, z up; Z-Y-X Euler angles with
//! R = R_z(ψ) R_y(θ) R_x(φ); positive roll lowers the right side, positive pitch lowers
//! the nose, positive yaw turns the nose left; rotors 1 and 3 spin clockwise seen from
//! above, Ω_r = −Ω1 + Ω2 − Ω3 + Ω4.

pub mod audit;
pub mod authority;
pub mod budget;
pub mod closed_form;
pub mod closed_loop;
pub mod config;
pub mod controller;
pub mod conventions;
pub mod document;
pub mod dynamics;
pub mod eigen;
pub mod error;
pub mod frame;
pub mod integrate;
pub mod kernel;
pub mod linearise;
pub mod misprints;
pub mod mixer;
pub mod paper;
pub mod params;
pub mod plot;
pub mod replay;
pub mod response;
pub mod run;
pub mod scenario;
pub mod stats;
pub mod sweep;
pub mod units;

pub use error::{Error, Result};

//! The planning core of silrrt: configurations and their metric, obstacle
//! geometry, the four robots, scene files, the sampling-based planners, the
//! seeded problem generator and the RRT* demonstrations.
//!
//! This crate knows nothing of GPUs, windows, recording or the command line
//! (see `docs/architecture.md`). Long runs report through [`progress`], which
//! a binary fills with a progress bar.

pub mod certify;
pub mod config;
pub mod demos;
pub mod generate;
pub mod geometry;
pub mod io;
pub mod named;
pub mod planner;
pub mod progress;
pub mod robot;
pub mod scene;

pub use config::Config;
pub use scene::Scene;

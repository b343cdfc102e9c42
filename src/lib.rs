//! silrrt: SIL-RRT* and its baselines, in Rust.
//!
//! The planning core (this crate's `config`, `geometry`, `robot`, `scene`,
//! `planner`, `generate` and `demos` modules) knows nothing of GPUs, windows
//! or recording; later layers build on it: `model` and `train` (burn),
//! `render` (wgpu), `record` (Rerun), `app` (the winit + egui workbench over
//! `render`), and the binary's commands.

pub mod app;
pub mod bench;
pub mod config;
pub mod demos;
pub mod generate;
pub mod geometry;
pub mod io;
pub mod model;
pub mod planner;
pub mod record;
pub mod render;
pub mod robot;
pub mod scene;
pub mod train;

pub use config::Config;
pub use scene::Scene;

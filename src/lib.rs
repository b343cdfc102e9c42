//! silrrt: SIL-RRT\* and its baselines, in Rust.
//!
//! This crate is the command line (`src/main.rs`) and a facade over the
//! workspace's layers, so that one `silrrt::` path reaches all of them
//! (see `docs/architecture.md`):
//!
//! - `silrrt-core`: [`certify`], [`config`], [`geometry`], [`robot`], [`scene`],
//!   [`planner`], [`generate`], [`demos`], [`io`], [`progress`];
//! - `silrrt-learn`: [`model`], [`train`], [`checkpoint`], [`registry`];
//! - `silrrt-eval`: [`eval`] (the benchmark);
//! - `silrrt-render`: [`render`]; `silrrt-record`: [`record`];
//! - `silrrt-app`: [`app`]; `silrrt-import`: [`import`].

pub use silrrt_core::{
    Config, Scene, certify, config, demos, generate, geometry, io, named, planner, progress, robot,
    scene,
};
pub use silrrt_learn::{checkpoint, model, registry, train};

/// The workbench (`silrrt-app`).
pub use silrrt_app as app;
/// The benchmark (`silrrt-eval`).
pub use silrrt_eval as eval;
/// Scene importers (`silrrt-import`).
pub use silrrt_import as import;
/// Rerun recordings (`silrrt-record`).
pub use silrrt_record as record;
/// The renderer (`silrrt-render`).
pub use silrrt_render as render;

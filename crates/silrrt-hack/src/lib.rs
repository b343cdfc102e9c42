//! No code: this crate exists for its `Cargo.toml`, which `cargo hakari`
//! generates. It depends on the third-party crates whose features the
//! workspace's members would otherwise resolve differently when built alone,
//! with the union of those features. The root crate and the Python package
//! depend on it, so `cargo test --release` and maturin's `-p silrrt-py` build
//! compile burn, wgpu and the crates below them once, not twice
//! (docs/build.md).

//! The wgpu renderer: draws a scene and a search snapshot ([`Frame`]) off
//! screen or into the workbench's window, through the same
//! [`renderer::SceneRenderer`].
//!
//! - [`frame`]: what a picture shows (plain data).
//! - [`draw2d`], [`draw3d`]: tessellation into a [`mesh::Mesh`] on the CPU.
//! - [`view`]: the 2D fit and the 3D orbit camera.
//! - [`renderer`]: pipelines, passes and off-screen readback.
//! - [`gpu`]: a device without a window (a GPU, or Mesa lavapipe).
//! - [`text`]: the figures' font (Noto Sans), shaped and rasterised.
//! - [`palette`], [`grid`]: colours and the trajectory grid's layout.
//! - [`chart`]: line charts (plotters), as PNG or SVG.
//! - [`svg`]: vector figures from the same frame data; [`format`]: PNG or SVG.
//!
//! The planning core does not depend on this module.

pub mod chart;
pub mod draw2d;
pub mod draw3d;
pub mod format;
pub mod frame;
pub mod golden;
pub mod gpu;
pub mod grid;
pub mod mesh;
pub mod palette;
pub mod renderer;
pub mod svg;
pub mod text;
pub mod view;

pub use format::Format;
pub use frame::{Frame, Layers, Style};
pub use gpu::{Gpu, RenderError};
pub use renderer::Offscreen;

/// Encodes `img` as PNG bytes.
pub fn encode_png(img: &image::RgbaImage) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    Ok(bytes)
}

/// Encodes `img` as PNG and writes it atomically.
pub fn save_png(img: &image::RgbaImage, path: &std::path::Path) -> std::io::Result<()> {
    let bytes = encode_png(img).map_err(std::io::Error::other)?;
    silrrt_core::io::write_atomic(path, &bytes)
}

/// Whether the environment asks for render tests to fail rather than skip
/// when there is no adapter (`.ci/run` sets `SILRRT_REQUIRE_GPU=1`).
pub fn gpu_required() -> bool {
    std::env::var("SILRRT_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

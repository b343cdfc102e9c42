//! The colours of every layer, shared by the renderer and the Rerun logger so
//! that a frame and its structured data look alike.

/// An sRGB colour with alpha, 8 bits per channel.
pub type Rgba = [u8; 4];

/// Empty space inside the bounds.
pub const BACKGROUND: Rgba = [250, 250, 247, 255];
/// Outside the bounds (the margin around the workspace).
pub const MARGIN: Rgba = [222, 224, 228, 255];
/// The bounds' outline.
pub const BOUNDS: Rgba = [120, 126, 136, 255];
/// Obstacles (boxes and balls).
pub const OBSTACLE: Rgba = [62, 72, 86, 255];
/// The forward tree (rooted at the start).
pub const FORWARD_TREE: Rgba = [37, 110, 220, 255];
/// The backward tree (rooted at the goal).
pub const BACKWARD_TREE: Rgba = [236, 133, 0, 255];
/// The final path.
pub const PATH: Rgba = [214, 30, 90, 255];
/// The start configuration.
pub const START: Rgba = [20, 150, 70, 255];
/// The goal region.
pub const GOAL: Rgba = [20, 150, 70, 90];
/// The latest sample.
pub const SAMPLE: Rgba = [200, 0, 200, 255];
/// The learned sampler's 1σ and 2σ ellipses.
pub const GAUSSIAN: Rgba = [130, 60, 230, 255];
/// A robot body's fill.
pub const BODY_FILL: Rgba = [90, 170, 230, 110];
/// A robot body's outline.
pub const BODY_EDGE: Rgba = [25, 60, 110, 255];
/// Label text.
pub const TEXT: Rgba = [20, 20, 24, 255];

/// A colour as linear-space floats for the GPU (the render target is sRGB).
pub fn linear(c: Rgba) -> [f32; 4] {
    fn to_linear(u: u8) -> f32 {
        let s = u as f32 / 255.0;
        if s <= 0.04045 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        }
    }
    [
        to_linear(c[0]),
        to_linear(c[1]),
        to_linear(c[2]),
        c[3] as f32 / 255.0,
    ]
}

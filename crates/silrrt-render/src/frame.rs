//! What one picture shows: a scene, optionally a search snapshot, a path and
//! robot bodies. Plain data, built by the recorder, the figure and the app.

use super::view::{OrbitCamera, PanZoom};
use silrrt_core::config::Config;
use silrrt_core::planner::replay::SearchSnapshot;
use silrrt_core::scene::Scene;

/// Which layers to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layers {
    /// Both trees' edges and nodes.
    pub trees: bool,
    /// The latest sample.
    pub sample: bool,
    /// The learned sampler's 1σ and 2σ ellipses.
    pub gaussian: bool,
    /// The path.
    pub path: bool,
    /// Robot bodies (rigid body and snake).
    pub bodies: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Layers {
            trees: true,
            sample: true,
            gaussian: true,
            path: true,
            bodies: true,
        }
    }
}

/// A frame's content.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'a> {
    /// The workspace.
    pub scene: &'a Scene,
    /// The search, if any.
    pub search: Option<&'a SearchSnapshot>,
    /// The path to draw thick (may be empty).
    pub path: &'a [Config],
    /// Configurations at which to draw the robot's body.
    pub bodies: &'a [Config],
    /// Layers to show.
    pub layers: Layers,
}

impl<'a> Frame<'a> {
    /// Just the scene, with the robot at its start and goal.
    pub fn scene_only(scene: &'a Scene, bodies: &'a [Config]) -> Self {
        Frame {
            scene,
            search: None,
            path: &[],
            bodies,
            layers: Layers::default(),
        }
    }
}

/// How to draw a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// 4× multisample anti-aliasing (pixel tests turn it off).
    pub msaa: bool,
    /// The camera for 3D scenes.
    pub camera: OrbitCamera,
    /// Pan and zoom for 2D scenes.
    pub pan_zoom: PanZoom,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            width: 640,
            height: 640,
            msaa: true,
            camera: OrbitCamera::default(),
            pan_zoom: PanZoom::default(),
        }
    }
}

/// Bodies worth drawing for a path: its start, its end and a few between.
pub fn bodies_along(path: &[Config], count: usize) -> Vec<Config> {
    if path.len() <= count.max(2) {
        return path.to_vec();
    }
    let n = count.max(2);
    (0..n)
        .map(|i| path[i * (path.len() - 1) / (n - 1)])
        .collect()
}

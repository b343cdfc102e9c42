//! Geometry shared by robots and scenes: angles, obstacles, and the parry
//! collision world built once per scene.

pub mod angle;
pub mod obstacle;
pub mod world;

pub use obstacle::{Bounds, Obstacle};
pub use world::CollisionWorld;

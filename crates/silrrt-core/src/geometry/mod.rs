//! Geometry shared by robots and scenes: angles, obstacles, and the
//! collision world built once per scene (parry shapes, and the point robots'
//! vectorised lanes).

pub mod angle;
pub mod lanes;
pub mod obstacle;
pub mod polygon;
pub mod world;

pub use obstacle::{Bounds, Obstacle};
pub use world::CollisionWorld;

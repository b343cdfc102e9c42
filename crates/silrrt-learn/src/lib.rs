//! silrrt's learned parts, in burn: the SIL-RRT\* sampler and the
//! path-length estimator ([`model`]), their training, WSIL and the MPNet
//! baseline ([`train`]), model folders and checkpoints, and the one
//! [`registry`] of planners that every front end dispatches through.
//!
//! Builds on `silrrt-core`; knows nothing of rendering, recording or the
//! command line.

pub mod checkpoint;
pub mod model;
pub mod registry;
pub mod train;

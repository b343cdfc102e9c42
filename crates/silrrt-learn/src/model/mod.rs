//! Learned models in burn: the SIL-RRT* sampler (a Perceiver encoder over
//! obstacle surface points and a causal Perceiver-IO decoder over the tree's
//! recent nodes, giving a Gaussian) and the path-length estimator; and the
//! MPNet baseline (`mpnet`, `mpnet_planner`).
//!
//! A model folder holds `model.json` (environment and both configs),
//! `sampler.bpk`, `estimator.bpk` (burnpack records) and `provenance.json`.

pub mod backend;
pub mod blocks;
pub mod cloud_grid;
pub mod cpu_decoder;
pub mod cpu_encoder;
pub mod cpu_kernels;
pub mod encoder;
pub mod estimator_net;
pub mod features;
pub mod inference_cache;
pub mod learned_sampler;
pub mod local;
pub mod mpnet;
pub mod mpnet_planner;
pub mod probe;
pub mod sampler_net;
pub mod store;

pub use backend::BackendKind;
pub use estimator_net::{EstimatorConfig, EstimatorNet};
pub use features::Features;
pub use learned_sampler::LearnedSampler;
pub use sampler_net::{DecoderInput, LocalAttention, Mixture, SamplerConfig, SamplerNet};
pub use store::{ModelError, ModelMeta, Models};

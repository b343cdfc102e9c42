//! The sampler's encoder for one scene, in plain Rust on the CPU, with the
//! weights of a [`SamplerNet`] copied out once: the counterpart of
//! [`super::cpu_decoder`], built from the same layers.
//!
//! Why: a plan that draws from the network pays for its scene's encoding
//! before its first learned draw, and on burn's CPU backend most of that is
//! the overhead of small operations and their allocations, not arithmetic.
//! It follows [`PerceiverEncoder::forward`](super::encoder::PerceiverEncoder)
//! for one cloud: embed the points, one cross-attention of the learned
//! latents to them, then unmasked self-attention blocks among the latents.
//! `tests/models.rs` checks it against burn to 1e-5.

use super::cpu_decoder::{Causal, Cross, Dense, Work, param};
use super::sampler_net::SamplerNet;
use std::cell::RefCell;

/// The encoder of one network, copied out of burn.
#[derive(Clone, Debug)]
pub struct CpuEncoder {
    embed: Dense,
    /// `[latents][width]`: the learned queries.
    latents: Vec<f32>,
    width: usize,
    cross: Cross,
    blocks: Vec<Causal>,
}

thread_local! {
    static WORK: RefCell<Work> = RefCell::new(Work::default());
}

impl CpuEncoder {
    /// Copies the encoder's weights out of `net`.
    pub fn of(net: &SamplerNet) -> CpuEncoder {
        let (embed, latents, cross, blocks) = net.encoder().parts();
        let width = latents.val().dims()[1];
        CpuEncoder {
            embed: Dense::of(embed),
            latents: param(latents),
            width,
            cross: Cross::of(cross),
            blocks: blocks.iter().map(Causal::of).collect(),
        }
    }

    /// The latents' width.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The latents' rows (`[latents][width]`) for one cloud: `points` holds
    /// rows of the point dimension, normalised as the network reads them.
    pub fn encode(&self, points: &[f32]) -> Vec<f32> {
        WORK.with(|work| match work.try_borrow_mut() {
            Ok(mut work) => self.encode_with(points, &mut work),
            // Only an encode inside an encode on one thread could get here.
            Err(_) => self.encode_with(points, &mut Work::default()),
        })
    }

    fn encode_with(&self, points: &[f32], work: &mut Work) -> Vec<f32> {
        let w = self.width;
        self.embed.rows(points, &mut work.points);
        self.cross.context(
            &work.points,
            w,
            &mut work.normed,
            &mut work.k_rows,
            &mut work.points_kt,
            &mut work.points_v,
        );
        work.x.clear();
        work.x.extend_from_slice(&self.latents);
        let mut split = work.split(w, 0);
        self.cross.forward(split.points, &mut split.rows);
        for block in &self.blocks {
            block.forward_unmasked(work);
        }
        work.x.clone()
    }
}

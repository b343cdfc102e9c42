//! The learned sampler as a planner [`Sampler`]: encodes the obstacles once
//! per plan, then decodes a Gaussian (or a mixture of them) per draw,
//! conditioned on the tree's target and the last nodes of its newest branch
//! (and, for a local-points decoder, the surface points near the newest
//! node). A draw from a mixture picks a component by its weight, then
//! samples it. A uniform draw is mixed in with a fixed probability, which
//! keeps the planner probabilistically complete.
//!
//! A tree whose last extension added nothing asks again with the same
//! target and branch, so each tree keeps its last decoded mixture and
//! re-samples it (with the current stall widening) instead of running the
//! decoder again: the draws, and so the plan, are the same for a seed.

use super::cloud_grid::CloudGrid;
use super::cpu_decoder::RowCache;
use super::inference_cache::{CpuNetwork, InferenceCache, SceneEncoding};
use super::local::push_local_context;
use super::{DecoderInput, Features, Mixture, SamplerNet};
use burn::tensor::{Device, Tensor, TensorData};
use rand::{RngExt, SeedableRng};
use silrrt_core::config::{Config, MAX_DIMS};
use silrrt_core::generate::workspace_bounds;
use silrrt_core::generate::{CLOUD_POINTS, PointCloud};
use silrrt_core::geometry::Obstacle;
use silrrt_core::planner::nn::SearchScratch;
pub use silrrt_core::planner::sampler::standard_normal;
use silrrt_core::planner::{Gaussian, PlanRng, Sample, SampleRequest, Sampler};
use silrrt_core::robot::Robot;
use silrrt_core::robot::{CollisionChecker, ProvenFree};
use silrrt_core::scene::{Scene, SceneParts};
use std::sync::Arc;
use std::time::{Duration, Instant};

pub use silrrt_core::planner::draws::{
    DEFAULT_FREE_DRAW_TRIES, DEFAULT_MAX_WIDENING, DEFAULT_MIXTURE_DRAWS, DEFAULT_STALL_GROWTH,
    DEFAULT_UNIFORM_MIX, DrawOptions,
};

/// One component of a learned draw's mixture: its weight and its Gaussian
/// in configuration space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Component {
    /// The softmax weight (1 for a single-Gaussian head).
    pub weight: f64,
    /// Mean configuration and standard deviation per coordinate.
    pub gaussian: Gaussian,
}

/// Time spent in the networks during one plan.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NetTiming {
    /// Encoder time (once per plan; zero when the scene's latents came
    /// from a [`InferenceCache`]).
    pub encode: Duration,
    /// Total decoder time.
    pub decode: Duration,
    /// Decoder calls.
    pub decodes: u32,
    /// Learned draws that re-sampled a tree's cached mixture instead of
    /// calling the decoder (its input had not changed, or its end had
    /// moved along the branch: [`DrawOptions::mixture_draws`]).
    pub reused: u32,
    /// Token rows of the CPU decoder's first block copied from earlier
    /// draws of the plan instead of computed ([`RowCache`]).
    pub rows_reused: u64,
}

/// A tree's last decoded mixture and the decoder input it came from.
#[derive(Debug)]
struct DecodedDraw {
    /// The decoder's token rows (target, then branch): with the scene's
    /// latents, all the decoder reads.
    tokens: Vec<f32>,
    logits: Vec<f32>,
    mean: Vec<f32>,
    log_std: Vec<f32>,
}

/// Samples from the sampler network.
pub struct LearnedSampler<'m> {
    net: &'m SamplerNet,
    device: Device,
    /// How often it draws uniformly and how it widens a stalled tree.
    pub draws: DrawOptions,
    context_nodes: usize,
    features: Option<Features>,
    /// The plan's latents and normalised surface cloud (the cloud for
    /// local-points decoders).
    encoded: Option<Arc<SceneEncoding>>,
    /// Where plans on the same obstacles share their encoding, and this
    /// network's tag in it.
    inference_cache: Option<(&'m InferenceCache, u8)>,
    /// Network time of the current plan.
    pub timing: NetTiming,
    /// Surface points near the newest node the decoder reads (from the
    /// network's config; 0 for a global-only decoder).
    local_points: usize,
    /// Per tree: the newest node at the last draw, and how many draws in a
    /// row found it unchanged.
    stall: [(Option<Config>, u32); 2],
    /// Whether a draw with the same decoder input as its tree's last one
    /// re-samples that mixture (true; false runs the decoder every time,
    /// which tests use to check that nothing else changes).
    pub reuse_decoded: bool,
    /// Per tree: the last decoded mixture.
    decoded: [Option<DecodedDraw>; 2],
    /// Per tree: draws since its last decode that re-sampled the mixture
    /// after the tree's end had moved ([`DrawOptions::mixture_draws`]).
    moved_draws: [u32; 2],
    /// Whether draws on burn's CPU backend run the decoder by
    /// [`CpuDecoder`](super::cpu_decoder::CpuDecoder) and its scene by
    /// [`CpuEncoder`](super::cpu_encoder::CpuEncoder) (true), or both
    /// through burn (false; same mixtures within 1e-5, several times
    /// slower).
    pub use_cpu_decoder: bool,
    /// The CPU decoder and encoder of this plan, when they run.
    cpu: Option<CpuNetwork>,
    /// The CPU decoder's first-block rows of this plan, reused across its
    /// draws (the same mixtures to the bit); emptied by `begin`.
    rows: RowCache,
    /// Whether draws use `rows` (true; false computes every row, which
    /// tests use to check that nothing else changes).
    pub reuse_rows: bool,
    /// The buffers of the free test's nearest-node searches, kept between
    /// draws so that they allocate nothing.
    nearest_scratch: SearchScratch,
}

impl<'m> LearnedSampler<'m> {
    /// A sampler running `net` on `device`.
    pub fn new(
        net: &'m SamplerNet,
        context_nodes: usize,
        device: Device,
        uniform_mix: f64,
    ) -> Self {
        LearnedSampler {
            net,
            device,
            draws: DrawOptions::with_uniform_mix(uniform_mix),
            context_nodes,
            features: None,
            encoded: None,
            inference_cache: None,
            timing: NetTiming::default(),
            local_points: net.local_points(),
            stall: [(None, 0), (None, 0)],
            reuse_decoded: true,
            decoded: [None, None],
            moved_draws: [0, 0],
            use_cpu_decoder: true,
            cpu: None,
            rows: RowCache::default(),
            reuse_rows: true,
            nearest_scratch: SearchScratch::default(),
        }
    }

    /// The sampler with `draws`' uniform mix and widening.
    pub fn with_draw_options(mut self, draws: DrawOptions) -> Self {
        self.draws = draws;
        self
    }

    /// Takes the scene's encoding from `cache` (under this network's tag
    /// `network`) when it holds one, and leaves it there otherwise.
    pub fn with_inference_cache(mut self, cache: &'m InferenceCache, network: u8) -> Self {
        self.inference_cache = Some((cache, network));
        self
    }

    /// The scene's normalised surface cloud and its latents, computed now.
    fn encode(&self, scene: &Scene, features: &Features) -> Option<SceneEncoding> {
        let cloud = scene_surface(scene);
        if cloud.surface.is_empty() {
            return None;
        }
        let mut pts = Vec::with_capacity(cloud.surface.len());
        for p in cloud.surface.chunks(cloud.dims) {
            features.push_point(p, &mut pts);
        }
        let (latents, cpu) = match &self.cpu {
            Some(cpu) => {
                let rows = cpu.encoder.encode(&pts);
                let context = cpu.decoder.context_of_rows(&rows);
                let width = cpu.encoder.width();
                let shape = [1, rows.len() / width.max(1), width];
                let latents = Tensor::<3>::from_data(TensorData::new(rows, shape), &self.device);
                (latents, Some(context))
            }
            None => {
                let n = cloud.surface_len();
                let x = Tensor::<3>::from_data(
                    TensorData::new(pts.clone(), [1, n, cloud.dims]),
                    &self.device,
                );
                let latents = self.net.encode(x);
                // Force the computation now, so the encoder's time is counted here.
                let _ = latents.clone().slice([0..1, 0..1, 0..1]).into_data();
                (latents, None)
            }
        };
        Some(SceneEncoding {
            cpu,
            latents,
            // Only a local-points decoder searches the cloud.
            grid: if self.local_points > 0 {
                CloudGrid::new(&pts, cloud.dims)
            } else {
                CloudGrid::default()
            },
            cloud: pts,
        })
    }

    /// Runs the decoder on one query and reads its mixture back.
    fn decode(
        &mut self,
        features: &Features,
        latents: Tensor<3>,
        tokens: Vec<f32>,
        newest: &Config,
        scene: &Scene,
    ) -> DecodedDraw {
        let td = Features::token_dim(&scene.robot);
        let t = tokens.len() / td;
        let k = self.local_points;
        let mut local = Vec::new();
        let (cloud, grid) = self
            .encoded
            .as_ref()
            .map_or((&[][..], None), |e| (&e.cloud[..], Some(&e.grid)));
        push_local_context(features, cloud, grid, newest, k, &mut local);
        let pd = Features::point_dim(&scene.robot);
        let cpu = self
            .cpu
            .as_ref()
            .map(|c| &c.decoder)
            .zip(self.encoded.as_ref().and_then(|e| e.cpu.as_ref()));
        let (logits, mean, log_std) = match cpu {
            Some((dec, ctx)) => {
                let rows = self.reuse_rows.then_some(&mut self.rows);
                let out = dec.decode_reusing(ctx, &tokens, &local, rows);
                self.timing.rows_reused = self.rows.hits;
                out
            }
            None => {
                let input = DecoderInput::from_rows(
                    tokens.clone(),
                    Vec::new(),
                    local,
                    1,
                    t,
                    td,
                    k,
                    pd,
                    &self.device,
                );
                read_mixture(self.net.decode(latents, input)).unwrap_or_default()
            }
        };
        DecodedDraw {
            tokens,
            logits,
            mean,
            log_std,
        }
    }

    /// The mixture a learned draw for this query samples from, in
    /// configuration space (before any stall widening): the scene is encoded
    /// (or taken from the inference cache), then the decoder runs once on
    /// `target` and `branch` (the tree's newest branch, ending at the node
    /// being extended). Empty when every draw would be uniform: no obstacles
    /// to condition on, or an empty branch. For studying and plotting the
    /// distribution (the Python package's `Model.mixture`).
    pub fn mixture(&mut self, scene: &Scene, target: &Config, branch: &[Config]) -> Vec<Component> {
        self.begin(scene);
        let (Some(features), Some(encoded), Some(&newest)) =
            (self.features, self.encoded.clone(), branch.last())
        else {
            return Vec::new();
        };
        let td = Features::token_dim(&scene.robot);
        let mut tokens = Vec::with_capacity((self.context_nodes + 1) * td);
        query_tokens(&features, target, branch, self.context_nodes, &mut tokens);
        let d = self.decode(&features, encoded.latents.clone(), tokens, &newest, scene);
        let dims = scene.robot.dims();
        let weights = softmax(&d.logits);
        let mixture = DrawnMixture {
            logits: &d.logits,
            mean: &d.mean,
            log_std: &d.log_std,
            dims,
        };
        (0..d.logits.len())
            .filter(|c| d.mean.len() >= (c + 1) * dims && d.log_std.len() >= (c + 1) * dims)
            .map(|c| Component {
                weight: weights[c],
                // Unwidened: the network's own distribution.
                gaussian: mixture.gaussian(c, &features, &newest, 1.0),
            })
            .collect()
    }

    /// A draw that is not a learned one: the plan's fallback (uniform, or a
    /// bridge test).
    fn fallback(request: &SampleRequest<'_>, rng: &mut PlanRng) -> Sample {
        request.fallback.sample(request.scene, rng)
    }
}

/// The seed of a scene's cloud: fixed, so any scene file works and a plan
/// is reproducible.
const SCENE_CLOUD_SEED: u64 = 0x5157_2a11;

/// The cloud of a scene's obstacles, surface and interior (MPNet reads the
/// interior).
pub fn scene_cloud(scene: &Scene) -> PointCloud {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(SCENE_CLOUD_SEED);
    PointCloud::sample(scene.bounds.dims, &scene.obstacles, CLOUD_POINTS, &mut rng)
}

/// The surface cloud a plan encodes: [`scene_cloud`]'s surface points, the
/// same ones, without sampling the interior.
pub fn scene_surface(scene: &Scene) -> PointCloud {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(SCENE_CLOUD_SEED);
    PointCloud::sample_surface(scene.bounds.dims, &scene.obstacles, CLOUD_POINTS, &mut rng)
}

/// A planner's query for the decoder: the target's token, then those of the
/// last `context_nodes` nodes of the branch, ending at the newest node, so
/// that the decoder reads its last token (no padding, no readout vector).
pub fn query_tokens(
    features: &Features,
    target: &Config,
    branch: &[Config],
    context_nodes: usize,
    tokens: &mut Vec<f32>,
) {
    let branch = &branch[branch.len().saturating_sub(context_nodes)..];
    features.push_token(target, tokens);
    for q in branch {
        features.push_token(q, tokens);
    }
}

/// Builds the decoder inputs of one training query: tokens `[1, T,
/// token_dim]`, padded to `T = context_nodes + 1`, and the one-hot readout
/// `[1, T, 1]` at the newest node.
pub fn decoder_inputs(
    features: &Features,
    target: &Config,
    branch: &[Config],
    context_nodes: usize,
    token_dim: usize,
    tokens: &mut Vec<f32>,
    readout: &mut Vec<f32>,
) {
    let t = context_nodes + 1;
    let used = branch.len().min(context_nodes);
    query_tokens(features, target, branch, context_nodes, tokens);
    tokens.resize(tokens.len() + (t - 1 - used) * token_dim, 0.0);
    for i in 0..t {
        readout.push(if i == used { 1.0 } else { 0.0 });
    }
}

impl Sampler for LearnedSampler<'_> {
    fn begin(&mut self, scene: &Scene) {
        self.timing = NetTiming::default();
        self.stall = [(None, 0), (None, 0)];
        self.decoded = [None, None];
        self.moved_draws = [0, 0];
        self.rows.clear();
        let features = Features::new(scene.robot, scene.bounds);
        self.features = Some(features);
        self.cpu = (self.use_cpu_decoder && self.device == Device::flex()).then(|| {
            match self.inference_cache {
                Some((cache, network)) => cache.cpu_network(network, self.net),
                None => CpuNetwork::of(self.net),
            }
        });
        // No obstacles: nothing to condition on; every draw is uniform.
        self.encoded = if scene.obstacles.is_empty() {
            None
        } else {
            let started = Instant::now();
            let (encoded, hit) = match self.inference_cache {
                Some((cache, network)) => {
                    cache.get_or_encode(network, scene, || self.encode(scene, &features))
                }
                None => (self.encode(scene, &features).map(Arc::new), false),
            };
            if !hit {
                self.timing.encode = started.elapsed();
            }
            encoded
        };
    }

    fn sample(&mut self, request: &SampleRequest<'_>, rng: &mut PlanRng) -> Sample {
        let scene = request.scene;
        let (Some(features), Some(latents)) = (
            self.features,
            self.encoded.as_ref().map(|e| e.latents.clone()),
        ) else {
            return Self::fallback(request, rng);
        };
        if request.branch.is_empty() {
            return Self::fallback(request, rng);
        }
        // A draw whose tree still has the same newest node means the last
        // extension of this tree added nothing: the tree is stalled.
        let newest = request.branch[request.branch.len() - 1];
        let side = (request.side == silrrt_core::planner::TreeSide::Backward) as usize;
        let stall = &mut self.stall[side];
        // The tree's end at its last draw, for the branch test below.
        let last_end = stall.0;
        stall.1 = if stall.0 == Some(newest) {
            stall.1 + 1
        } else {
            0
        };
        stall.0 = Some(newest);
        let widen = self.draws.widening(stall.1);
        if rng.random::<f64>() < self.draws.uniform_mix {
            return Self::fallback(request, rng);
        }
        let started = Instant::now();
        let td = Features::token_dim(&scene.robot);
        let mut tokens = Vec::with_capacity((self.context_nodes + 1) * td);
        query_tokens(
            &features,
            request.target,
            request.branch,
            self.context_nodes,
            &mut tokens,
        );
        let same_input = self.decoded[side]
            .as_ref()
            .is_some_and(|d| self.reuse_decoded && d.tokens == tokens);
        // The tree's end at its last draw is an ancestor of the end now:
        // the branch went on, and the step the mixture predicted still
        // points along it.
        let continued =
            || last_end.is_some_and(|p| request.branch[..request.branch.len() - 1].contains(&p));
        let moved_ok = self.decoded[side].is_some()
            && self.moved_draws[side] + 1 < self.draws.mixture_draws
            && continued();
        if same_input {
            self.timing.reused += 1;
        } else if moved_ok {
            self.moved_draws[side] += 1;
            self.timing.reused += 1;
        } else {
            self.moved_draws[side] = 0;
            let d = self.decode(&features, latents, tokens, &newest, scene);
            self.timing.decode += started.elapsed();
            self.timing.decodes += 1;
            self.decoded[side] = Some(d);
        }
        let Some(DecodedDraw {
            logits,
            mean,
            log_std,
            ..
        }) = &self.decoded[side]
        else {
            return Self::fallback(request, rng);
        };
        let dims = scene.robot.dims();
        let components = logits.len();
        if components == 0 || mean.len() != components * dims || log_std.len() != mean.len() {
            return Self::fallback(request, rng);
        }
        let mixture = DrawnMixture {
            logits,
            mean,
            log_std,
            dims,
        };
        let tries = self.draws.free_draw_tries.max(1);
        let mut checker = (tries > 1).then(|| scene.checker());
        let mut tried = 0;
        loop {
            let (config, c) = mixture.draw(&features, &newest, widen, scene, rng);
            tried += 1;
            // The last try is not tested: the extension tests it anyway.
            let found = match checker.as_mut() {
                Some(c) if tried < tries => {
                    // Where the extension will start: the node nearest the draw.
                    let scratch = &mut self.nearest_scratch;
                    let from = || {
                        request
                            .tree
                            .map_or(newest, |t| *t.config(t.nearest_shared(&config, scratch).0))
                    };
                    reachable(c, scene, from, &config, request.step_size)
                }
                _ => Some(ProvenFree::default()),
            };
            if let Some(proven) = found {
                let gaussian = mixture.gaussian(c, &features, &newest, widen);
                let mut sample = Sample::unchecked(config, Some(gaussian));
                sample.checks = checker.map_or(0, |c| c.checks());
                sample.proven = proven;
                return sample;
            }
        }
    }
}

/// Whether a learned draw's `config` is worth extending towards: it is
/// collision-free, and so is the motion of the first step towards it from
/// `from()`, the tree's node nearest to it (where the extension starts; the
/// newest node, which its Gaussian is centred on, when the request holds no
/// tree), at most `step` long. `from` is asked only for a free `config`, so
/// a colliding try costs no nearest-node search. The motion test covers the
/// poses between the step's ends, as [`CollisionChecker::motion_valid`]
/// does: the step's end is the draw itself when the draw lies within a step,
/// and is left to the extension otherwise. `Some` holds what was found free,
/// for the plan's checker.
fn reachable(
    checker: &mut CollisionChecker<'_>,
    scene: &Scene,
    from: impl FnOnce() -> Config,
    config: &Config,
    step: f64,
) -> Option<ProvenFree> {
    if !checker.config_valid(config) {
        return None;
    }
    let from = from();
    let first = scene.robot.steer(&from, config, step);
    checker.motion_valid(&from, &first).then_some(ProvenFree {
        config: Some(*config),
        motion: Some((from, first)),
    })
}

/// A decoded mixture as a learned draw samples it: flat logits, means and
/// log-stds of `dims` values per component.
struct DrawnMixture<'a> {
    logits: &'a [f32],
    mean: &'a [f32],
    log_std: &'a [f32],
    dims: usize,
}

impl DrawnMixture<'_> {
    /// Component `c`'s means and log-stds.
    fn component(&self, c: usize) -> (&[f32], &[f32]) {
        let d = self.dims;
        (
            &self.mean[c * d..(c + 1) * d],
            &self.log_std[c * d..(c + 1) * d],
        )
    }

    /// One configuration: a component by its weight, then its Gaussian
    /// around `newest`, widened by `widen`, moved into the configuration
    /// space; with the component it came from.
    fn draw(
        &self,
        features: &Features,
        newest: &Config,
        widen: f64,
        scene: &Scene,
        rng: &mut PlanRng,
    ) -> (Config, usize) {
        // One component draws no extra random number, so a single-Gaussian
        // model plans exactly as before the mixture head existed.
        let c = if self.logits.len() > 1 {
            pick_component(self.logits, rng.random::<f64>())
        } else {
            0
        };
        let (mean, log_std) = self.component(c);
        // On the stack: a draw may make up to `free_draw_tries` of these.
        let mut offset = [0f32; MAX_DIMS];
        for i in 0..self.dims {
            let s = (log_std[i] as f64).exp() * widen;
            offset[i] = (mean[i] as f64 + s * standard_normal(rng)) as f32;
        }
        // A draw outside the configuration space is moved to its border.
        let config = scene.robot.clamp_into(
            &scene.bounds,
            &features.apply_offset(newest, &offset[..self.dims]),
        );
        (config, c)
    }

    /// Component `c`'s Gaussian in configuration space around `newest`,
    /// widened by `widen`: what a draw from it reports.
    fn gaussian(&self, c: usize, features: &Features, newest: &Config, widen: f64) -> Gaussian {
        let (mean, log_std) = self.component(c);
        let mut std = Config::zeros(self.dims);
        for i in 0..self.dims {
            std[i] = (log_std[i] as f64).exp() * widen * features.offset_scale(i);
        }
        Gaussian {
            mean: features.apply_offset(newest, mean),
            std,
        }
    }
}

/// Reads a single query's mixture back in one transfer: its logits (`[0]`
/// for a single Gaussian, whose weight is 1 and whose logits are not read),
/// means and log-stds, each flat. `None` if the backend returned something
/// of another size.
#[allow(clippy::type_complexity)]
pub fn read_mixture(out: Mixture) -> Option<(Vec<f32>, Vec<f32>, Vec<f32>)> {
    let [_, k, d] = out.mean.dims();
    let flat = |t: Tensor<3>| t.reshape([1, k * d]);
    let mut parts = vec![flat(out.mean), flat(out.log_std)];
    if k > 1 {
        parts.insert(0, out.logits);
    }
    let all: Vec<f32> = Tensor::cat(parts, 1).into_data().try_to_vec().ok()?;
    let skip = if k > 1 { k } else { 0 };
    if all.len() != skip + 2 * k * d {
        return None;
    }
    let logits = if k > 1 { all[..k].to_vec() } else { vec![0.0] };
    let (mean, log_std) = all[skip..].split_at(k * d);
    Some((logits, mean.to_vec(), log_std.to_vec()))
}

/// The component a uniform draw `u` in [0, 1) picks from a mixture with
/// these logits: the first whose cumulative softmax weight exceeds `u`.
pub fn pick_component(logits: &[f32], u: f64) -> usize {
    let mut acc = 0.0;
    for (i, wi) in softmax(logits).iter().enumerate() {
        acc += wi;
        if u < acc {
            return i;
        }
    }
    logits.len().saturating_sub(1)
}

/// A mixture's component weights from its logits (shifted by the largest,
/// so huge logits do not overflow).
fn softmax(logits: &[f32]) -> Vec<f64> {
    let top = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let w: Vec<f64> = logits.iter().map(|&l| ((l - top) as f64).exp()).collect();
    let total: f64 = w.iter().sum();
    w.iter().map(|wi| wi / total).collect()
}

/// Plans with SIL-RRT\* (BiRRT\* over the learned sampler) and returns the
/// outcome with the networks' share of the time: [`plan_learned`] with
/// [`SilRrtStar`](silrrt_core::planner::bidir::SilRrtStar).
pub fn plan_sil_rrt_star(
    scene: &Scene,
    net: &SamplerNet,
    context_nodes: usize,
    device: &Device,
    draws: DrawOptions,
    settings: &silrrt_core::planner::PlanSettings,
    inference_cache: Option<(&InferenceCache, u8)>,
) -> (silrrt_core::planner::PlanOutcome, NetTiming) {
    let net = LearnedNet {
        net,
        context_nodes,
        device,
    };
    plan_learned(
        scene,
        &silrrt_core::planner::bidir::SilRrtStar,
        net,
        draws,
        settings,
        inference_cache,
    )
}

/// Runs `net` through one short plan on a small scene of `robot`, so that
/// what the first plan in a process would otherwise pay once (burn's first
/// kernels, the CPU network's copy into `cache`, the first growth of the
/// buffers a draw reuses) is paid when the model is loaded. Front ends call
/// it after loading a sampler model.
pub fn warm_up(net: LearnedNet<'_>, robot: Robot, cache: Option<(&InferenceCache, u8)>) {
    let Some(scene) = warm_up_scene(robot) else {
        return;
    };
    let settings = silrrt_core::planner::PlanSettings {
        max_samples: 8,
        uniform_first: Some(0),
        ..Default::default()
    };
    let planner = silrrt_core::planner::bidir::RrtConnect;
    plan_learned(
        &scene,
        &planner,
        net,
        DrawOptions::default(),
        &settings,
        cache,
    );
}

/// [`warm_up`]'s scene: one ball in the middle of the workspace, the start
/// and the goal on either side of it, the robot's joints straight.
fn warm_up_scene(robot: Robot) -> Option<Scene> {
    let dims = robot.workspace_dims();
    let bounds = workspace_bounds(dims);
    let at = |v: f64| {
        let mut q = Config::zeros(robot.dims());
        for i in 0..dims {
            q[i] = bounds.min[i] + v * (bounds.max[i] - bounds.min[i]);
        }
        q
    };
    let centre = at(0.5);
    let radius = 0.05 * (bounds.max[0] - bounds.min[0]);
    let obstacle = match dims {
        2 => Obstacle::Ball2d {
            center: [centre[0], centre[1]],
            radius,
        },
        _ => Obstacle::Ball3d {
            center: [centre[0], centre[1], centre[2]],
            radius,
        },
    };
    let parts = SceneParts {
        name: "warm-up".into(),
        robot,
        bounds,
        obstacles: vec![obstacle],
        start: at(0.3),
        goal: at(0.7),
        goal_radius: silrrt_core::scene::DEFAULT_GOAL_RADIUS,
        collision_resolution: silrrt_core::scene::DEFAULT_COLLISION_RESOLUTION,
        step_size: silrrt_core::scene::DEFAULT_STEP_SIZE,
    };
    Scene::new(parts).ok()
}

/// A sampler network with what a plan needs to run it.
#[derive(Clone, Copy)]
pub struct LearnedNet<'a> {
    /// The network.
    pub net: &'a SamplerNet,
    /// Branch nodes a query reads besides the target (the model's own).
    pub context_nodes: usize,
    /// Where it runs.
    pub device: &'a Device,
}

/// Plans with a bidirectional tree `planner` whose draws come from the
/// learned sampler, and returns the outcome with the networks' share of the
/// time. With an inference cache (and the network's tag in it), plans on
/// the same obstacles encode them once, and the CPU decoder's weights are
/// copied out once.
pub fn plan_learned(
    scene: &Scene,
    planner: &dyn silrrt_core::planner::Planner,
    net: LearnedNet<'_>,
    draws: DrawOptions,
    settings: &silrrt_core::planner::PlanSettings,
    inference_cache: Option<(&InferenceCache, u8)>,
) -> (silrrt_core::planner::PlanOutcome, NetTiming) {
    let mut sampler = LearnedSampler::new(
        net.net,
        net.context_nodes,
        net.device.clone(),
        draws.uniform_mix,
    )
    .with_draw_options(draws);
    if let Some((cache, network)) = inference_cache {
        sampler = sampler.with_inference_cache(cache, network);
    }
    // On the heap, so that the planner's stack frames lie as deep as a
    // classic plan's: with the sampler (about 900 bytes) on this frame, a
    // `sil-connect` plan that never begins its sampler, the same as
    // RRT-Connect's draw for draw, was measurably slower than it
    // (docs/experiments/sil-connect.md).
    let mut sampler = Box::new(sampler);
    let out = planner.plan(scene, sampler.as_mut(), settings);
    (out, sampler.timing)
}

#[cfg(test)]
mod tests {
    use super::{DrawOptions, pick_component, reachable};
    use silrrt_core::config::Config;
    use silrrt_core::scene::Scene;

    #[test]
    fn a_draw_is_reachable_when_it_and_the_first_step_towards_it_are_free() {
        // A point in a 32-wide square; a wall from x = 10 to 11 across y in
        // [0, 20].
        let scene = Scene::from_json(
            "wall.json",
            r#"{"version": 1, "name": "wall", "robot": {"kind": "point2d"},
            "bounds": {"min": [0, 0], "max": [32, 32]},
            "obstacles": [{"box": {"center": [10.5, 10], "half_extents": [0.5, 10]}}],
            "start": [1, 1], "goal": [30, 1]}"#,
        )
        .unwrap();
        let q = |x: f64, y: f64| Config::from_slice(&[x, y]).unwrap();
        let mut checker = scene.checker();
        let newest = q(9.0, 5.0);
        let mut reach =
            |x, y, step| reachable(&mut checker, &scene, || newest, &q(x, y), step).is_some();
        // Free, on the near side.
        assert!(reach(8.0, 6.0, 2.0));
        // In the wall.
        assert!(!reach(10.5, 5.0, 2.0));
        // Free, but the step towards it crosses the wall.
        assert!(!reach(11.5, 5.0, 2.0));
        // Free and far: only the first step counts, and it is free.
        assert!(reach(9.0, 30.0, 2.0));
        // Beyond the wall and far: a first step of 0.9 stops short of the
        // wall (at x = 9.9), one of 2 runs into it.
        assert!(reach(30.0, 5.0, 0.9));
        assert!(!reach(30.0, 5.0, 2.0));
        assert!(checker.checks() > 6);
        // What it found free: the draw, and the first step's motion (to the
        // draw when it lies within a step, short of it otherwise).
        let proven = reachable(&mut checker, &scene, || newest, &q(9.0, 30.0), 2.0).unwrap();
        assert_eq!(proven.config, Some(q(9.0, 30.0)));
        assert_eq!(proven.motion, Some((newest, q(9.0, 7.0))));
        let near = reachable(&mut checker, &scene, || newest, &q(8.0, 6.0), 2.0).unwrap();
        assert_eq!(near.motion, Some((newest, q(8.0, 6.0))));
        // The start (a nearest-node search in a plan) is asked for a free
        // draw alone: once for a free one, never for one in the wall.
        let asked = std::cell::Cell::new(0);
        let from = || {
            asked.set(asked.get() + 1);
            newest
        };
        assert!(reachable(&mut checker, &scene, from, &q(10.5, 5.0), 2.0).is_none());
        assert_eq!(asked.get(), 0);
        assert!(reachable(&mut checker, &scene, from, &q(8.0, 6.0), 2.0).is_some());
        assert_eq!(asked.get(), 1);
    }

    #[test]
    fn the_warm_up_scene_is_valid_for_every_robot() {
        for env in silrrt_core::generate::Env::ALL {
            assert!(super::warm_up_scene(env.robot()).is_some(), "{env:?}");
        }
    }

    #[test]
    fn a_stalled_tree_widens_by_the_growth_up_to_the_largest_widening() {
        let draws = DrawOptions {
            uniform_mix: 0.3,
            stall_growth: 1.2,
            max_widening: 4.0,
            free_draw_tries: 1,
            mixture_draws: 1,
        };
        assert_eq!(draws.widening(0), 1.0);
        assert!((draws.widening(1) - 1.2).abs() < 1e-12);
        assert!((draws.widening(5) - 1.2f64.powi(5)).abs() < 1e-12);
        // 1.2^8 = 4.3 is past the cap, and it stays there.
        assert_eq!(draws.widening(8), 4.0);
        assert_eq!(draws.widening(1000), 4.0);
        let off = DrawOptions {
            stall_growth: 1.0,
            ..draws
        };
        assert_eq!(off.widening(50), 1.0);
    }

    #[test]
    fn a_draw_picks_components_by_their_softmax_weight() {
        // Weights 0.5, 0.25, 0.25 (logits log 2, 0, 0, shifted by 7).
        let logits = [7.0 + 2f32.ln(), 7.0, 7.0];
        assert_eq!(pick_component(&logits, 0.0), 0);
        assert_eq!(pick_component(&logits, 0.49), 0);
        assert_eq!(pick_component(&logits, 0.51), 1);
        assert_eq!(pick_component(&logits, 0.76), 2);
        assert_eq!(pick_component(&logits, 0.999_999), 2);
        assert_eq!(pick_component(&[0.0], 0.7), 0);
        // Huge logits do not overflow.
        assert_eq!(pick_component(&[1e30, 0.0], 0.9), 0);
    }
}

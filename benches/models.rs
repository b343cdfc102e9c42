//! Learned-model benchmarks: loading a shipped model, the encoder once per
//! plan, the decoder once per sample and a whole SIL-RRT* plan on the CPU
//! backend (`flex`); the encoder and decoder again on wgpu (a real GPU, or
//! lavapipe; skipped with a message when there is no adapter). The group
//! `decoder_heads_2d_cpu` times one draw's decoder work (inputs, nearest
//! surface points when used, the network) for the paper's head and the
//! mixture and local-points options (docs/learned-sampler.md). Run with
//! `cargo bench --bench models`.

use burn::tensor::{Device, Tensor, TensorData};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use silrrt::Scene;
use silrrt::model::cloud_grid::CloudGrid;
use silrrt::model::cpu_decoder::{CpuDecoder, RowCache};
use silrrt::model::inference_cache::InferenceCache;
use silrrt::model::learned_sampler::{DrawOptions, plan_sil_rrt_star, read_mixture};
use silrrt::model::local::{push_nearest_points, push_nearest_points_by_grid};
use silrrt::model::{DecoderInput, ModelMeta, Models};
use silrrt::planner::PlanSettings;
use std::hint::black_box;

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn models(c: &mut Criterion) {
    let device = Device::flex();
    let dir = root("assets/models/2d");
    let mut g = c.benchmark_group("model_2d_cpu");
    g.bench_function("load", |b| {
        b.iter(|| Models::load(&dir, &device).expect("shipped model"))
    });
    let m = Models::load(&dir, &device).expect("shipped model");
    networks(&mut g, &m, &device);
    let scene = Scene::load(root("scenes/2d-forest.json")).expect("shipped scene");
    // Plans on one scene, a new seed each; without a cache the encoder runs
    // every plan, with one (as `evaluate`, `bench` and the workbench plan)
    // once in all.
    let cache = InferenceCache::default();
    let mut seed = 0;
    for (name, cache) in [
        ("sil_rrt_star_plan/2d-forest", None),
        (
            "sil_rrt_star_plan_cached_latents/2d-forest",
            Some((&cache, 0)),
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                let settings = PlanSettings {
                    max_samples: 200,
                    seed,
                    ..PlanSettings::default()
                };
                let ctx = m.meta.sampler.context_nodes;
                plan_sil_rrt_star(
                    &scene,
                    &m.sampler,
                    ctx,
                    &device,
                    DrawOptions::default(),
                    &settings,
                    cache,
                )
            })
        });
    }
    g.finish();
}

/// The encoder per plan and the decoder per sample of `m` on `device`.
fn networks(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    m: &Models,
    device: &Device,
) {
    let points: Vec<f32> = (0..2000)
        .map(|i| ((i * 37 % 101) as f32 / 50.0) - 1.0)
        .collect();
    let cloud = || Tensor::<3>::from_data(TensorData::new(points.clone(), [1, 1000, 2]), device);
    g.bench_function("encoder_per_plan", |b| {
        b.iter(|| black_box(m.sampler.encode(cloud())).into_data())
    });
    let latents = m.sampler.encode(cloud());
    let tokens: Vec<f32> = (0..12).map(|i| i as f32 / 12.0).collect();
    // As the planner asks: the target and two branch nodes, the newest last.
    g.bench_function("decoder_per_sample", |b| {
        b.iter(|| {
            let t =
                Tensor::<3>::from_data(TensorData::new(tokens[..6].to_vec(), [1, 3, 2]), device);
            let input = DecoderInput {
                tokens: t,
                readout: None,
                local: None,
            };
            let out = m.sampler.decode(latents.clone(), input);
            (out.mean.into_data(), out.log_std.into_data())
        })
    });
}

/// One draw's decoder work for each head and decoder option, on freshly
/// initialised 2D networks (the time does not depend on the weights).
fn decoder_heads(c: &mut Criterion) {
    let device = Device::flex();
    let mut g = c.benchmark_group("decoder_heads_2d_cpu");
    let points: Vec<f32> = (0..2000)
        .map(|i| ((i * 37 % 101) as f32 / 50.0) - 1.0)
        .collect();
    let tokens: Vec<f32> = (0..12).map(|i| i as f32 / 12.0).collect();
    let one_hot = vec![0f32, 0.0, 1.0, 0.0, 0.0, 0.0];
    use silrrt::model::LocalAttention::{Joint, Separate};
    // The first row is the paper's decoder pass (padded to 6 tokens, a
    // one-hot readout): the reference of the cost target. The others are
    // the pass the planner makes (the target and two branch nodes, the last
    // token read).
    let two = ModelMeta::for_env(silrrt::generate::Env::TwoD)
        .sampler
        .decoder_blocks;
    let wide = ModelMeta::for_env(silrrt::generate::Env::TwoD)
        .sampler
        .width;
    // The last is the rigid body's design, with the positions added after
    // the cross-attention to the latents (`late`). One Gaussian with 8 joint
    // points is the snake's design (its two context nodes make the three
    // tokens here). The rigid body's design at half the width is last: what
    // a leaner decoder would save a learned draw on the clock.
    for (components, k, how, blocks, width, padded, late) in [
        (1, 0, Joint, two, wide, true, false),
        (1, 0, Joint, two, wide, false, false),
        (4, 0, Joint, two, wide, false, false),
        (1, 16, Joint, two, wide, false, false),
        (1, 8, Joint, two, wide, false, false),
        (1, 16, Joint, two, 48, false, false),
        (4, 16, Joint, two, wide, false, false),
        (4, 16, Separate, two, wide, false, false),
        (4, 16, Separate, 1, wide, false, false),
        (4, 8, Separate, 1, wide, false, false),
        (4, 16, Separate, 1, 48, false, false),
        (8, 16, Joint, two, wide, false, false),
        (4, 8, Separate, 1, wide, false, true),
        (4, 8, Separate, 1, 32, false, true),
    ] {
        let mut meta = ModelMeta::for_env(silrrt::generate::Env::TwoD);
        meta.sampler.late_positions = late;
        meta.sampler.width = width;
        meta.sampler.decoder_blocks = blocks;
        meta.sampler.components = components;
        meta.sampler.local_points = k;
        meta.sampler.local_attention = how;
        let net = meta.sampler.init(&device);
        let cloud = Tensor::<3>::from_data(TensorData::new(points.clone(), [1, 1000, 2]), &device);
        let latents = net.encode(cloud);
        let name = if padded {
            format!("{}, padded", meta.sampler.head_name())
        } else {
            meta.sampler.head_name()
        };
        let (rows, readout, t) = if padded {
            (tokens.clone(), one_hot.clone(), 6)
        } else {
            (tokens[..6].to_vec(), Vec::new(), 3)
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut local = Vec::new();
                push_nearest_points(&points, 2, &tokens[4..6], k, &mut local);
                let input = DecoderInput::from_rows(
                    rows.clone(),
                    readout.clone(),
                    local,
                    1,
                    t,
                    2,
                    k,
                    2,
                    &device,
                );
                let out = net.decode(latents.clone(), input);
                if padded {
                    // Mean and log-std read back apart, as the sampler did.
                    black_box((out.mean.into_data(), out.log_std.into_data()));
                    None
                } else {
                    read_mixture(out)
                }
            })
        });
        if !padded {
            // The same draw by the CPU decoder the planner runs on `flex`,
            // its nearest points found through the cloud's grid, which a
            // plan builds once per scene.
            let fast = CpuDecoder::of(&net);
            let ctx = fast.context(&latents);
            let grid = CloudGrid::new(&points, 2);
            let nearest = |at: &[f32], local: &mut Vec<f32>| {
                push_nearest_points_by_grid(&grid, &points, 2, at, k, local)
            };
            g.bench_function(format!("{}, cpu decoder", meta.sampler.head_name()), |b| {
                b.iter(|| {
                    let mut local = Vec::new();
                    nearest(&tokens[4..6], &mut local);
                    fast.decode(&ctx, &rows, &local)
                })
            });
            // A full branch: the target and the five newest nodes, which
            // is what most of a plan's draws decode.
            let six_tokens = || {
                let mut local = Vec::new();
                nearest(&tokens[10..12], &mut local);
                fast.decode(&ctx, &tokens, &local)
            };
            g.bench_function(
                format!("{}, cpu decoder, 6 tokens", meta.sampler.head_name()),
                |b| b.iter(six_tokens),
            );
            // A child's draw after its parent's in the same plan: the
            // parent's query (the target and the five nodes before the
            // newest) fills the plan's row cache first, as in a plan,
            // where most rows of a draw were seen by an earlier one.
            let parent: Vec<f32> = [&tokens[..2], &[0.9, -0.3][..], &tokens[2..10]].concat();
            g.bench_function(
                format!(
                    "{}, cpu decoder, 6 tokens, parent first",
                    meta.sampler.head_name()
                ),
                |b| {
                    b.iter_batched(
                        || {
                            let mut cache = RowCache::default();
                            let mut local = Vec::new();
                            nearest(&tokens[8..10], &mut local);
                            fast.decode_reusing(&ctx, &parent, &local, Some(&mut cache));
                            cache
                        },
                        |mut cache| {
                            let mut local = Vec::new();
                            nearest(&tokens[10..12], &mut local);
                            fast.decode_reusing(&ctx, &tokens, &local, Some(&mut cache))
                        },
                        BatchSize::SmallInput,
                    )
                },
            );
            // The same with the caches evicted before each draw (1 MiB
            // written, twice the L2 of the machine the docs quote), as a
            // plan's collision checks may leave them: what separates a
            // draw in a plan from one in this loop.
            eprintln!(
                "{}: a draw reads {} KiB of decoder weights",
                meta.sampler.head_name(),
                fast.weight_bytes() / 1024
            );
            let mut junk = vec![0u8; 1 << 20];
            g.bench_function(
                format!(
                    "{}, cpu decoder, 6 tokens, caches evicted",
                    meta.sampler.head_name()
                ),
                |b| {
                    b.iter_batched(
                        || {
                            junk.iter_mut()
                                .step_by(64)
                                .for_each(|v| *v = v.wrapping_add(1))
                        },
                        |()| six_tokens(),
                        BatchSize::PerIteration,
                    )
                },
            );
        }
    }
    g.finish();
}

fn models_wgpu(c: &mut Criterion) {
    match silrrt::render::Gpu::headless() {
        Ok(gpu) => eprintln!("wgpu adapter: {}", gpu.describe()),
        Err(e) => {
            eprintln!("skipped model_2d_wgpu: {e}");
            return;
        }
    }
    let device = silrrt::model::BackendKind::Wgpu.device();
    let m = Models::load(root("assets/models/2d"), &device).expect("shipped model");
    let mut g = c.benchmark_group("model_2d_wgpu");
    // A software adapter takes milliseconds per call: keep the run short.
    g.sample_size(10);
    networks(&mut g, &m, &device);
    g.finish();
}

criterion_group!(benches, models, decoder_heads, models_wgpu);
criterion_main!(benches);

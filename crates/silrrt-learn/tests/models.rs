//! The learned models: shapes, learning on a tiny set, save/load, bad model
//! files, the CPU and wgpu backends agreeing, the CPU decoder against burn,
//! the learned draws, and SIL-RRT\* paths on the shipped scenes.

use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor, TensorData};
use silrrt_core::Scene;
use silrrt_core::generate::Env;
use silrrt_core::planner::PlanSettings;
use silrrt_core::planner::validate::validate_path;
use silrrt_learn::model::learned_sampler::{DEFAULT_UNIFORM_MIX, DrawOptions, plan_sil_rrt_star};
use silrrt_learn::model::store::{ModelError, load_module, save_module};
use silrrt_learn::model::{DecoderInput, SamplerNet};
use silrrt_learn::model::{ModelMeta, Models};
use silrrt_learn::registry::{ModelRole, model_folder};

fn cpu() -> Device {
    let d = Device::flex();
    d.seed(7);
    d
}

/// The CPU device, the shipped scene `scenes/SCENE.json` and the shipped
/// model folder `assets/models/FOLDER`.
fn shipped(scene: &str, folder: &str) -> (Device, Scene, Models) {
    let dev = cpu();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let scene = Scene::load(format!("{root}/scenes/{scene}.json")).unwrap();
    let m = Models::load(format!("{root}/assets/models/{folder}"), &dev).unwrap();
    (dev, scene, m)
}

fn ramp(shape: &[usize], device: &Device) -> Vec<f32> {
    let _ = device;
    let n: usize = shape.iter().product();
    (0..n)
        .map(|i| ((i * 37 % 101) as f32 / 50.0) - 1.0)
        .collect()
}

fn t3(shape: [usize; 3], device: &Device) -> Tensor<3> {
    Tensor::from_data(TensorData::new(ramp(&shape, device), shape), device)
}

fn readout(b: usize, t: usize, at: usize, device: &Device) -> Tensor<3> {
    let v: Vec<f32> = (0..b * t)
        .map(|i| if i % t == at { 1.0 } else { 0.0 })
        .collect();
    Tensor::from_data(TensorData::new(v, [b, t, 1]), device)
}

/// The first component's mean and log-std of a global-only decode.
fn decode(
    net: &SamplerNet,
    lat: Tensor<3>,
    tokens: Tensor<3>,
    ro: Tensor<3>,
) -> (Tensor<2>, Tensor<2>) {
    let input = DecoderInput {
        tokens,
        readout: Some(ro),
        local: None,
    };
    net.decode(lat, input).component(0)
}

fn to_vec<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_to_vec().unwrap()
}

#[test]
fn output_shapes() {
    let dev = cpu();
    for env in Env::ALL {
        let meta = ModelMeta::for_env(env);
        let m = Models::init(meta.clone(), &dev);
        let pd = meta.sampler.point_dim;
        let td = meta.sampler.token_dim;
        let t = meta.sampler.context_nodes + 1;
        let lat = m.sampler.encode(t3([2, 50, pd], &dev));
        assert_eq!(lat.dims(), [2, 32, 64]);
        let lat3 = lat.select(
            0,
            Tensor::from_data(TensorData::new(vec![0i64, 1, 1], [3]), &dev),
        );
        let (mean, log_std) = decode(
            &m.sampler,
            lat3,
            t3([3, t, td], &dev),
            readout(3, t, 2, &dev),
        );
        assert_eq!(mean.dims(), [3, meta.sampler.out_dim]);
        assert_eq!(log_std.dims(), [3, meta.sampler.out_dim]);
        let elat = m.estimator.encode(t3([3, 50, pd], &dev));
        assert_eq!(m.estimator.predict(elat, t3([3, 2, td], &dev)).dims(), [3]);
    }
}

#[test]
fn causal_decoder_ignores_tokens_after_the_readout() {
    let dev = cpu();
    let meta = ModelMeta::for_env(Env::TwoD);
    let m = Models::init(meta, &dev);
    let lat = m.sampler.encode(t3([1, 30, 2], &dev));
    let a = t3([1, 6, 2], &dev);
    let mut v = to_vec(a.clone());
    for x in &mut v[3 * 2..] {
        *x += 5.0; // change the tokens after position 2
    }
    let b = Tensor::<3>::from_data(TensorData::new(v, [1, 6, 2]), &dev);
    let (ma, _) = decode(&m.sampler, lat.clone(), a, readout(1, 6, 2, &dev));
    let (mb, _) = decode(&m.sampler, lat, b, readout(1, 6, 2, &dev));
    for (x, y) in to_vec(ma).iter().zip(to_vec(mb)) {
        assert!((x - y).abs() < 1e-5);
    }
}

/// Fresh 2D networks of the decoder designs: the paper's head, a mixture
/// of 4 with 16 local points beside the latents and in their own block,
/// the last with one causal block instead of two, two narrower ones, and
/// the positions added after the cross-attention to the latents.
fn fresh_head_variants(dev: &Device) -> Vec<Models> {
    use silrrt_learn::model::LocalAttention;
    let two = ModelMeta::for_env(Env::TwoD).sampler.decoder_blocks;
    let wide = ModelMeta::for_env(Env::TwoD).sampler.width;
    [
        (1, 0, LocalAttention::Joint, two, wide, false),
        (4, 16, LocalAttention::Joint, two, wide, false),
        (4, 16, LocalAttention::Separate, two, wide, false),
        (4, 16, LocalAttention::Separate, 1, wide, false),
        // A narrower network: heads of 12, products of 48 columns.
        (1, 16, LocalAttention::Joint, two, 48, false),
        (4, 16, LocalAttention::Separate, 1, 48, false),
        (4, 8, LocalAttention::Separate, 1, wide, true),
        (1, 0, LocalAttention::Joint, two, wide, true),
    ]
    .into_iter()
    .map(|(components, k, how, blocks, width, late)| {
        let mut meta = ModelMeta::for_env(Env::TwoD);
        meta.sampler.width = width;
        meta.sampler.decoder_blocks = blocks;
        meta.sampler.components = components;
        meta.sampler.local_points = k;
        meta.sampler.local_attention = how;
        meta.sampler.late_positions = late;
        Models::init(meta, dev)
    })
    .collect()
}

#[test]
fn a_planners_unpadded_query_reads_what_the_padded_one_hot_readout_reads() {
    let dev = cpu();
    for m in fresh_head_variants(&dev) {
        let s = &m.meta.sampler;
        let (components, k, how) = (s.components, s.local_points, s.local_attention);
        let lat = m.sampler.encode(t3([1, 30, 2], &dev));
        let local = (k > 0).then(|| t3([1, k, 3], &dev));
        // The newest node at position 2: padded to 6 tokens, or cut after it.
        let padded = DecoderInput {
            tokens: t3([1, 6, 2], &dev),
            readout: Some(readout(1, 6, 2, &dev)),
            local: local.clone(),
        };
        let cut = DecoderInput {
            tokens: t3([1, 6, 2], &dev).narrow(1, 0, 3),
            readout: None,
            local,
        };
        let (a, b) = (
            m.sampler.decode(lat.clone(), padded),
            m.sampler.decode(lat, cut),
        );
        for (x, y) in [
            (to_vec(a.mean), to_vec(b.mean)),
            (to_vec(a.log_std), to_vec(b.log_std)),
            (to_vec(a.logits), to_vec(b.logits)),
        ] {
            for (p, q) in x.iter().zip(&y) {
                assert!((p - q).abs() < 1e-5, "{components} {k} {how:?}: {p} vs {q}");
            }
        }
    }
}

#[test]
fn nll_falls_by_half_on_a_tiny_set() {
    let dev = cpu().autodiff();
    let meta = ModelMeta::for_env(Env::TwoD);
    let mut m = Models::init(meta, &dev);
    let mut opt = AdamConfig::new().init();
    let target = Tensor::<2>::from_data(
        TensorData::new(vec![0.1f32, -0.2, 0.3, 0.05, -0.1, 0.2, 0.0, 0.15], [4, 2]),
        &dev,
    );
    let points = t3([1, 40, 2], &dev);
    let tokens = t3([4, 6, 2], &dev);
    let ro = readout(4, 6, 1, &dev);
    let idx = || Tensor::from_data(TensorData::new(vec![0i64; 4], [4]), &dev);
    let loss = |m: &Models| {
        let lat = m.sampler.encode(points.clone()).select(0, idx());
        let input = DecoderInput {
            tokens: tokens.clone(),
            readout: Some(ro.clone()),
            local: None,
        };
        m.sampler.decode(lat, input).nll(target.clone()).mean()
    };
    // Adam at the training loop's learning rate. With the log-std at its
    // floor a single step can spike the loss, so the test judges the median
    // of the last 51 steps rather than the final one.
    let mut history = Vec::with_capacity(300);
    for _ in 0..300 {
        let l = loss(&m);
        history.push(to_vec(l.clone())[0]);
        let g = GradientsParams::from_grads(l.backward(), &m.sampler);
        m.sampler = opt.step(3e-4, m.sampler, g);
    }
    let first = history[0];
    let mut tail = history[249..].to_vec();
    tail.sort_by(f32::total_cmp);
    let median = tail[tail.len() / 2];
    assert!(first > 0.0, "initial NLL {first}");
    assert!(
        median <= first / 2.0,
        "NLL {first} -> median {median} over the last 51 steps"
    );
}

/// A 2D sampler with a 3-Gaussian mixture head and an 8-point local
/// decoder, and the local context of each of `b` queries.
fn rich_2d(dev: &Device, b: usize) -> (Models, Tensor<3>) {
    let mut meta = ModelMeta::for_env(Env::TwoD);
    meta.sampler.components = 3;
    meta.sampler.local_points = 8;
    // The same local context for every query.
    let local = t3([1, 8, 3], dev).repeat_dim(0, b);
    (Models::init(meta, dev), local)
}

#[test]
fn a_mixture_with_local_points_learns_and_survives_save_and_load() {
    let dev = cpu().autodiff();
    let (_, local) = rich_2d(&dev, 8);
    // Two modes of target for the same input, x = +0.3 and −0.3 (±0.02),
    // with y = ±0.05 in both: a spread no std has to reach its floor for.
    let mut rows = Vec::new();
    for sign in [1.0f32, -1.0] {
        for (x, y) in [(0.32, 0.05), (0.28, -0.05), (0.32, -0.05), (0.28, 0.05)] {
            rows.extend([sign * x, y]);
        }
    }
    let target = Tensor::<2>::from_data(TensorData::new(rows, [8, 2]), &dev);
    let points = t3([1, 40, 2], &dev);
    let tokens = Tensor::<3>::from_data(TensorData::new(vec![0.1f32; 8 * 6 * 2], [8, 6, 2]), &dev);
    let ro = readout(8, 6, 1, &dev);
    let idx = || Tensor::from_data(TensorData::new(vec![0i64; 8], [8]), &dev);
    let run = |m: &Models| {
        let lat = m.sampler.encode(points.clone()).select(0, idx());
        let input = DecoderInput {
            tokens: tokens.clone(),
            readout: Some(ro.clone()),
            local: Some(local.clone()),
        };
        m.sampler.decode(lat, input)
    };
    // The weights come from burn's global seed, which parallel tests share,
    // so an initialisation differs between runs; one in a few starts on a
    // plateau that 600 steps do not leave. Up to three fresh starts, the
    // first that learns is checked (the last one when none does).
    let train = || {
        let (mut m, _) = rich_2d(&dev, 8);
        assert_eq!(m.meta.sampler.head_name(), "mixture-3+local-8");
        let mut opt = AdamConfig::new().init();
        let mut history = Vec::new();
        for _ in 0..600 {
            let l = run(&m).nll(target.clone()).mean();
            history.push(to_vec(l.clone())[0]);
            let g = GradientsParams::from_grads(l.backward(), &m.sampler);
            m.sampler = opt.step(3e-3, m.sampler, g);
        }
        history
    };
    let learned = |h: &[f32]| {
        let mut tail = h[500..].to_vec();
        tail.sort_by(f32::total_cmp);
        tail[tail.len() / 2] < -1.36 + 0.05
    };
    let mut history = train();
    for _ in 1..3 {
        if learned(&history) {
            break;
        }
        history = train();
    }
    let mut tail = history[500..].to_vec();
    tail.sort_by(f32::total_cmp);
    // One Gaussian's NLL is at least that of the targets' own mean and
    // variance per axis: ½ log(2πe·0.0904) + ½ log(2πe·0.0025) = −1.36.
    // The network gets there from about +2 whether or not the mixture has
    // split yet (with identical inputs it may sit at that saddle for a
    // while; a component on each mode gets to about −3.4).
    let median = tail[tail.len() / 2];
    assert!(median < -1.36 + 0.05, "{} -> median {median}", history[0]);
    assert!(
        history[0] > median + 2.0,
        "{} -> median {median}",
        history[0]
    );

    // Save and load: the same mixture, component weights included.
    let plain = cpu();
    let (fresh, local) = rich_2d(&plain, 1);
    let dir = tempfile::tempdir().unwrap();
    fresh.save(dir.path()).unwrap();
    let back = Models::load(dir.path(), &plain).unwrap();
    assert_eq!(back.meta.sampler, fresh.meta.sampler);
    let out = |m: &Models| {
        let lat = m.sampler.encode(t3([1, 30, 2], &plain));
        let input = DecoderInput {
            tokens: t3([1, 6, 2], &plain),
            readout: Some(readout(1, 6, 3, &plain)),
            local: Some(local.clone()),
        };
        let o = m.sampler.decode(lat, input);
        [to_vec(o.logits), to_vec(o.mean), to_vec(o.log_std)].concat()
    };
    assert_eq!(out(&fresh), out(&back));
}

#[test]
fn save_and_load_give_the_same_outputs() {
    let dev = cpu();
    let m = Models::init(ModelMeta::for_env(Env::Rigid), &dev);
    let dir = tempfile::tempdir().unwrap();
    m.save(dir.path()).unwrap();
    let back = Models::load(dir.path(), &dev).unwrap();
    let x = t3([1, 30, 2], &dev);
    let tok = t3([1, 6, 4], &dev);
    let (a, _) = decode(
        &m.sampler,
        m.sampler.encode(x.clone()),
        tok.clone(),
        readout(1, 6, 3, &dev),
    );
    let (b, _) = decode(
        &back.sampler,
        back.sampler.encode(x.clone()),
        tok,
        readout(1, 6, 3, &dev),
    );
    assert_eq!(to_vec(a), to_vec(b));
    let et = t3([1, 2, 4], &dev);
    let ea = m
        .estimator
        .predict(m.estimator.encode(x.clone()), et.clone());
    let eb = back.estimator.predict(back.estimator.encode(x), et);
    assert_eq!(to_vec(ea), to_vec(eb));
}

#[test]
fn bad_model_files_give_clear_errors() {
    let dev = cpu();
    let dir = tempfile::tempdir().unwrap();
    let m = Models::init(ModelMeta::for_env(Env::TwoD), &dev);
    m.save(dir.path()).unwrap();
    let weights = dir.path().join("sampler.bpk");
    let good = std::fs::read(&weights).unwrap();

    // Truncated.
    std::fs::write(&weights, &good[..good.len() / 2]).unwrap();
    let e = Models::load(dir.path(), &dev).unwrap_err();
    assert!(matches!(e, ModelError::Weights { .. }), "{e}");
    assert!(e.to_string().contains("sampler.bpk"), "{e}");

    // Garbage.
    std::fs::write(&weights, b"definitely not a burnpack file").unwrap();
    let e = Models::load(dir.path(), &dev).unwrap_err();
    assert!(e.to_string().contains("sampler.bpk"), "{e}");

    // Weights of another environment's network (other input sizes).
    let other = Models::init(ModelMeta::for_env(Env::Snake), &dev);
    save_module(other.sampler, &weights).unwrap();
    let e = Models::load(dir.path(), &dev).unwrap_err();
    assert!(matches!(e, ModelError::Weights { .. }), "{e}");
    std::fs::write(&weights, &good).unwrap();

    // A malformed model.json names the field.
    let meta = dir.path().join("model.json");
    let text = std::fs::read_to_string(&meta)
        .unwrap()
        .replace("\"2d\"", "\"4d\"");
    std::fs::write(&meta, text).unwrap();
    let e = Models::load(dir.path(), &dev).unwrap_err();
    assert!(e.to_string().contains("model.json: env"), "{e}");

    // Sizes that would ask for a huge network are refused before any
    // allocation, naming the field.
    for (field, from, to) in [
        (
            "sampler.latents",
            "\"latents\": 32",
            "\"latents\": 4294967296",
        ),
        (
            "estimator.token_blocks",
            "\"token_blocks\": 1",
            "\"token_blocks\": 99999",
        ),
    ] {
        m.save(dir.path()).unwrap();
        let text = std::fs::read_to_string(&meta).unwrap();
        assert!(text.contains(from), "{text}");
        std::fs::write(&meta, text.replacen(from, to, 1)).unwrap();
        let e = Models::load(dir.path(), &dev).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }

    // A 2D model on a snake scene.
    m.save(dir.path()).unwrap();
    let loaded = Models::load(dir.path(), &dev).unwrap();
    let e = loaded.check_env(&Env::Snake.robot()).unwrap_err();
    assert!(
        e.to_string()
            .contains("the model is for the `2d` environment"),
        "{e}"
    );

    // Loading into a module also reports a missing file by name.
    let e = load_module(m.sampler.clone(), &dir.path().join("nope.bpk"), "sampler").unwrap_err();
    assert!(e.to_string().contains("nope.bpk"));
}

/// The wgpu backend (a real GPU, or Mesa lavapipe in CI) computes the same
/// forward pass as the CPU backend. Set SILRRT_SKIP_WGPU=1 to skip it on a
/// machine without any Vulkan driver.
#[test]
fn wgpu_matches_cpu() {
    if std::env::var_os("SILRRT_SKIP_WGPU").is_some() {
        eprintln!("skipped: SILRRT_SKIP_WGPU is set");
        return;
    }
    let cpu = cpu();
    let gpu = silrrt_learn::model::BackendKind::Wgpu.device();
    let m = Models::init(ModelMeta::for_env(Env::Snake), &cpu);
    let dir = tempfile::tempdir().unwrap();
    m.save(dir.path()).unwrap();
    let g = Models::load(dir.path(), &gpu).unwrap();
    let run = |m: &Models, d: &Device| {
        let lat = m.sampler.encode(t3([1, 200, 2], d));
        let (mean, ls) = decode(&m.sampler, lat, t3([1, 6, 8], d), readout(1, 6, 4, d));
        let c = m
            .estimator
            .predict(m.estimator.encode(t3([1, 200, 2], d)), t3([1, 2, 8], d));
        [to_vec(mean), to_vec(ls), to_vec(c)].concat()
    };
    let a = run(&m, &cpu);
    let b = run(&g, &gpu);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!(
            (x - y).abs() <= 1e-3 * (1.0 + x.abs()),
            "cpu {x} vs wgpu {y}"
        );
    }
}

#[test]
fn sil_rrt_star_paths_are_valid_on_shipped_scenes() {
    let dev = cpu();
    let dir = concat!(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."), "/scenes");
    let models = concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/assets/models"
    );
    let settings = PlanSettings {
        max_samples: 20_000,
        ..PlanSettings::default()
    };
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let scene = Scene::load(path).unwrap();
        let env = Env::of_robot(&scene.robot);
        // The shipped models, the default and the paper-faithful one: fixed
        // weights, so the plans are reproducible.
        for role in [ModelRole::Pretrained, ModelRole::Paper] {
            let folder = std::path::Path::new(models).join(model_folder(env, role));
            let m = Models::load(&folder, &dev).unwrap();
            let (out, timing) = plan_sil_rrt_star(
                &scene,
                &m.sampler,
                m.meta.sampler.context_nodes,
                &dev,
                DrawOptions::default(),
                &settings,
                None,
            );
            assert!(out.solved, "{} with {}", scene.name, folder.display());
            assert_eq!(out.planner, "sil-rrt-star");
            validate_path(&scene, &out.path, scene.collision_resolution / 2.0).unwrap();
            assert!(timing.decodes > 0);
        }
        // An untrained network (its weights come from burn's global seed,
        // which parallel tests share, so they differ between runs) may fail
        // to solve, but whatever path it returns is valid: validity is the
        // planner's, not the model's.
        let m = Models::init(ModelMeta::for_env(env), &dev);
        let short = PlanSettings {
            max_samples: 2000,
            ..settings.clone()
        };
        let (out, _) = plan_sil_rrt_star(
            &scene,
            &m.sampler,
            5,
            &dev,
            DrawOptions::with_uniform_mix(0.1),
            &short,
            None,
        );
        if out.solved {
            validate_path(&scene, &out.path, scene.collision_resolution / 2.0).unwrap();
        }
    }
}

/// A SIL-RRT\* plan of `scene` with `m`'s sampler at `seed` (300 samples at
/// most), the sampler set up by `set` first; the outcome and its network
/// timing.
fn plan_learned(
    m: &Models,
    scene: &Scene,
    seed: u64,
    set: impl Fn(&mut silrrt_learn::model::LearnedSampler),
) -> (
    silrrt_core::planner::PlanOutcome,
    silrrt_learn::model::learned_sampler::NetTiming,
) {
    use silrrt_core::planner::Planner;
    use silrrt_core::planner::bidir::SilRrtStar;
    use silrrt_learn::model::LearnedSampler;
    let settings = PlanSettings {
        max_samples: 300,
        seed,
        ..PlanSettings::default()
    };
    let mut s = LearnedSampler::new(
        &m.sampler,
        m.meta.sampler.context_nodes,
        cpu(),
        DEFAULT_UNIFORM_MIX,
    );
    set(&mut s);
    let out = SilRrtStar.plan(scene, &mut s, &settings);
    (out, s.timing)
}

#[test]
fn a_stalled_tree_resamples_its_cached_mixture_and_plans_exactly_as_without() {
    let (_, scene, m) = shipped("2d-two-rooms", "2d");
    let (mut reused, mut saved_calls) = (0, 0);
    for seed in 0..4 {
        // One draw per changed input: the re-samples here are the stalls'.
        let run = |reuse: bool| {
            plan_learned(&m, &scene, seed, |s| {
                s.reuse_decoded = reuse;
                s.draws.mixture_draws = 1;
            })
        };
        let ((a, ta), (b, tb)) = (run(true), run(false));
        assert_eq!(a.path, b.path, "seed {seed}");
        assert_eq!((a.samples, a.solved), (b.samples, b.solved), "seed {seed}");
        assert_eq!(tb.reused, 0);
        assert_eq!(ta.decodes + ta.reused, tb.decodes, "seed {seed}");
        reused += ta.reused;
        saved_calls += tb.decodes - ta.decodes;
    }
    // A wall between two rooms stalls the trees: some draws are re-samples.
    assert!(
        reused > 0 && saved_calls == reused,
        "{reused} {saved_calls}"
    );
}

#[test]
fn reusing_first_block_rows_leaves_every_plan_the_same() {
    let (_, scene, m) = shipped("rigid-warehouse", "rigid");
    let mut rows_reused = 0;
    for seed in 0..3 {
        let run = |reuse: bool| plan_learned(&m, &scene, seed, |s| s.reuse_rows = reuse);
        let ((a, ta), (b, tb)) = (run(true), run(false));
        assert_eq!(a.path, b.path, "seed {seed}");
        assert_eq!((a.samples, a.cost), (b.samples, b.cost), "seed {seed}");
        assert_eq!(a.collision_checks, b.collision_checks, "seed {seed}");
        assert_eq!(ta.decodes, tb.decodes, "seed {seed}");
        assert_eq!(tb.rows_reused, 0);
        rows_reused += ta.rows_reused;
    }
    // At least the target's row recurs from the second decode of a tree on.
    assert!(rows_reused > 0);
}

/// Draw options of learned draws only (no uniform mix), a stalled tree's
/// Gaussian twice as wide per draw in a row that added nothing, up to 1000
/// times: draws that reach far from the tree, with `free_draw_tries` tries
/// each.
fn far_learned_draws(free_draw_tries: u32) -> DrawOptions {
    DrawOptions {
        uniform_mix: 0.0,
        stall_growth: 2.0,
        max_widening: 1000.0,
        free_draw_tries,
        ..DrawOptions::default()
    }
}

#[test]
fn a_tree_draws_from_one_mixture_while_its_branch_goes_on() {
    let (_, scene, m) = shipped("rigid-warehouse", "rigid");
    // Over 30 seeds: decoder calls per learned draw with `k` draws per
    // mixture along the branch.
    let totals = |k: u32| {
        let (mut calls, mut draws) = (0, 0);
        for seed in 0..30 {
            let (out, t) = plan_learned(&m, &scene, seed, |s| {
                s.draws.mixture_draws = k;
            });
            assert!(out.solved, "k {k} seed {seed}");
            calls += t.decodes;
            draws += t.decodes + t.reused;
        }
        (calls as f64 / draws as f64, draws)
    };
    let (one, _) = totals(1);
    let (along, along_draws) = totals(5);
    assert!(along_draws > 20);
    // A branch that goes on draws from its last mixture instead of decoding.
    assert!(along < one, "{along} {one}");
}

#[test]
fn what_a_learned_draw_proved_free_is_not_tested_again_and_plans_are_unchanged() {
    use silrrt_core::planner::bidir::SilRrtStar;
    use silrrt_core::planner::{PlanRng, Planner, Sample, SampleRequest, Sampler};
    use silrrt_core::robot::ProvenFree;
    use silrrt_learn::model::LearnedSampler;
    /// The learned sampler with its proofs dropped: the plan's checker
    /// tests everything itself, as it did before proofs were handed on.
    struct Forgetful<'m>(LearnedSampler<'m>);
    impl Sampler for Forgetful<'_> {
        fn begin(&mut self, scene: &Scene) {
            self.0.begin(scene);
        }
        fn sample(&mut self, request: &SampleRequest<'_>, rng: &mut PlanRng) -> Sample {
            let mut s = self.0.sample(request, rng);
            s.proven = ProvenFree::default();
            s
        }
    }
    for (scene, folder) in [("rigid-warehouse", "rigid"), ("snake-gap", "snake")] {
        let (_, scene, m) = shipped(scene, folder);
        let sampler = || {
            LearnedSampler::new(
                &m.sampler,
                m.meta.sampler.context_nodes,
                cpu(),
                DEFAULT_UNIFORM_MIX,
            )
        };
        let (mut with, mut without) = (0, 0);
        for seed in 0..3 {
            let settings = PlanSettings {
                max_samples: 300,
                seed,
                ..PlanSettings::default()
            };
            let a = SilRrtStar.plan(&scene, &mut sampler(), &settings);
            let b = SilRrtStar.plan(&scene, &mut Forgetful(sampler()), &settings);
            assert_eq!(
                (a.solved, a.samples, a.nodes, &a.path),
                (b.solved, b.samples, b.nodes, &b.path),
                "{folder} seed {seed}"
            );
            with += a.collision_checks;
            without += b.collision_checks;
        }
        assert!(with < without, "{folder}: {with} checks against {without}");
    }
}

#[test]
fn every_learned_draw_lies_in_the_configuration_space() {
    use silrrt_core::planner::events::SearchEvent;
    use silrrt_core::robot::Robot;
    let (dev, scene, m) = shipped("snake-gap", "snake");
    let Robot::Snake2d(snake) = scene.robot else {
        panic!("snake-gap is a snake scene")
    };
    // Without the clamp, many of these draws would fall past the
    // workspace's border or the joint limits.
    let draws = far_learned_draws(1);
    let (mut learned, mut on_border) = (0, 0);
    for seed in 0..3 {
        let settings = PlanSettings {
            max_samples: 300,
            seed,
            record_events: true,
            ..PlanSettings::default()
        };
        let (out, _) = plan_sil_rrt_star(&scene, &m.sampler, 5, &dev, draws, &settings, None);
        for e in &out.events {
            let SearchEvent::Sample {
                config,
                gaussian: Some(_),
                ..
            } = e
            else {
                continue;
            };
            learned += 1;
            let b = &scene.bounds;
            for i in 0..2 {
                assert!((b.min[i]..=b.max[i]).contains(&config[i]), "{config:?}");
                on_border += (config[i] == b.min[i] || config[i] == b.max[i]) as usize;
            }
            for j in 3..5 {
                assert!(config[j].abs() <= snake.joint_limit, "{config:?}");
                on_border += (config[j].abs() == snake.joint_limit) as usize;
            }
        }
    }
    // The widened draws did reach the border, where the clamp put them.
    assert!(learned > 100 && on_border > 0, "{learned} {on_border}");
}

#[test]
fn free_draw_tries_keep_learned_draws_out_of_the_obstacles_within_one_sample() {
    use silrrt_core::planner::events::SearchEvent;
    let (dev, scene, m) = shipped("rigid-slot", "rigid");
    let ctx = m.meta.sampler.context_nodes;
    /// Counts over three seeds.
    #[derive(Debug, Default)]
    struct Totals {
        learned: usize,
        colliding: usize,
        samples: usize,
        checks: u64,
    }
    impl Totals {
        fn colliding_share(&self) -> f64 {
            self.colliding as f64 / self.learned as f64
        }
        fn checks_per_sample(&self) -> f64 {
            self.checks as f64 / self.samples as f64
        }
    }
    let run = |tries| {
        let mut totals = Totals::default();
        for seed in 0..3 {
            let settings = PlanSettings {
                max_samples: 100,
                seed,
                record_events: true,
                ..PlanSettings::default()
            };
            // Widened far, so that many land in the obstacles.
            let draws = far_learned_draws(tries);
            let (out, _) = plan_sil_rrt_star(&scene, &m.sampler, ctx, &dev, draws, &settings, None);
            let mut checker = scene.checker();
            let mut events = 0;
            for e in &out.events {
                if let SearchEvent::Sample {
                    config, gaussian, ..
                } = e
                {
                    events += 1;
                    if gaussian.is_some() {
                        totals.learned += 1;
                        totals.colliding += !checker.config_valid(config) as usize;
                    }
                }
            }
            // However many configurations a draw tried, it is one sample.
            assert_eq!(events, out.samples);
            totals.samples += out.samples;
            totals.checks += out.collision_checks;
        }
        totals
    };
    let (one, ten) = (run(1), run(10));
    assert!(one.learned > 50 && ten.learned > 50, "{one:?} {ten:?}");
    // With one try half the draws collide; with ten, a draw collides only
    // when no try was free and reachable by a free first step, and its
    // last, untested one collides (about one draw in five here: the slot's
    // mouth is narrow).
    assert!(one.colliding_share() > 0.4, "{one:?}");
    assert!(
        ten.colliding_share() < one.colliding_share() / 2.0,
        "{one:?} {ten:?}"
    );
    // The configurations a draw tested count among the checks: more per
    // sample than the extension alone makes.
    assert!(
        ten.checks_per_sample() > one.checks_per_sample(),
        "{one:?} {ten:?}"
    );
}

#[test]
fn plans_on_the_same_obstacles_share_cached_latents_and_plan_as_without() {
    use silrrt_learn::model::inference_cache::InferenceCache;
    let (dev, scene, m) = shipped("rigid-slot", "rigid");
    let cache = InferenceCache::default();
    let plan = |seed, cache: Option<(&InferenceCache, u8)>| {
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
            &dev,
            DrawOptions::default(),
            &settings,
            cache,
        )
    };
    let (first, t1) = plan(1, Some((&cache, 0)));
    assert!(t1.encode > std::time::Duration::ZERO);
    // Another plan on the same obstacles: no encoder.
    let (second, t2) = plan(2, Some((&cache, 0)));
    assert_eq!(t2.encode, std::time::Duration::ZERO);
    assert_eq!(cache.len(), 1);
    for (seed, cached) in [(1, first), (2, second)] {
        let (fresh, _) = plan(seed, None);
        assert_eq!(cached.path, fresh.path, "seed {seed}");
        assert_eq!(cached.samples, fresh.samples, "seed {seed}");
    }
}

#[test]
fn the_cpu_encoder_gives_burns_latents_within_1e_5() {
    use silrrt_learn::model::cpu_encoder::CpuEncoder;
    let dev = cpu();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut nets = fresh_head_variants(&dev);
    for folder in ["2d", "rigid", "3d", "snake"] {
        nets.push(Models::load(format!("{root}/assets/models/{folder}"), &dev).unwrap());
    }
    for m in &nets {
        let pd = m.meta.sampler.point_dim;
        // Clouds of one point, a few, and a full one's size.
        for n in [1, 40, 1000] {
            let points = t3([1, n, pd], &dev);
            let rows: Vec<f32> = points.clone().into_data().try_to_vec().unwrap();
            let burn: Vec<f32> = m.sampler.encode(points).into_data().try_to_vec().unwrap();
            let fast = CpuEncoder::of(&m.sampler);
            let mine = fast.encode(&rows);
            assert_eq!(burn.len(), mine.len());
            for (x, y) in burn.iter().zip(&mine) {
                assert!(
                    (x - y).abs() <= 1e-5 * (1.0 + x.abs()),
                    "n={n}: burn {x} vs cpu {y}"
                );
            }
        }
    }
}

#[test]
fn the_cpu_decoder_gives_burns_mixture_within_1e_5() {
    use silrrt_learn::model::cpu_decoder::CpuDecoder;
    use silrrt_learn::model::learned_sampler::read_mixture;
    let dev = cpu();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut nets = fresh_head_variants(&dev);
    // Trained weights too: the paper's head, both local designs, and the
    // rigid body's one-block decoder.
    for folder in ["2d-paper", "2d", "rigid", "3d", "snake"] {
        nets.push(Models::load(format!("{root}/assets/models/{folder}"), &dev).unwrap());
    }
    for m in &nets {
        let s = &m.meta.sampler;
        let (pd, td, k) = (s.point_dim, s.token_dim, s.local_points);
        let lat = m.sampler.encode(t3([1, 40, pd], &dev));
        let fast = CpuDecoder::of(&m.sampler);
        let ctx = fast.context(&lat);
        // A query holds the target and at most `context_nodes` nodes.
        let full = s.context_nodes + 1;
        for t in [1, 3, 6].into_iter().filter(|&t| t <= full) {
            let tokens: Vec<f32> = (0..t * td)
                .map(|i| ((i * 7 % 11) as f32 - 5.0) / 6.0)
                .collect();
            let local: Vec<f32> = (0..k * (pd + 1))
                .map(|i| ((i * 5 % 13) as f32 - 6.0) / 4.0)
                .collect();
            let input = DecoderInput::from_rows(
                tokens.clone(),
                Vec::new(),
                local.clone(),
                1,
                t,
                td,
                k,
                pd,
                &dev,
            );
            let burn = read_mixture(m.sampler.decode(lat.clone(), input)).unwrap();
            let mine = fast.decode(&ctx, &tokens, &local);
            for (a, b) in [(&burn.0, &mine.0), (&burn.1, &mine.1), (&burn.2, &mine.2)] {
                assert_eq!(a.len(), b.len(), "{}", s.head_name());
                for (x, y) in a.iter().zip(b) {
                    assert!(
                        (x - y).abs() <= 1e-5 * (1.0 + x.abs()),
                        "{} t={t}: burn {x} vs cpu {y}",
                        s.head_name()
                    );
                }
            }
        }
    }
}

#[test]
fn the_cpu_decoder_counts_the_weights_a_draw_reads() {
    use silrrt_learn::model::cpu_decoder::CpuDecoder;
    let dev = cpu();
    let nets = fresh_head_variants(&dev);
    // The paper's head, layer by layer: a linear layer is w·w' + w', a
    // norm 2w, an MLP a norm and w → 2w → w; the first block's keys and
    // values come from the latents once per scene.
    let s = &nets[0].meta.sampler;
    let (w, td, out) = (s.width, s.token_dim, s.out_dim);
    let linear = |a: usize, b: usize| a * b + b;
    let norm = 2 * w;
    let mlp = norm + linear(w, 2 * w) + linear(2 * w, w);
    let cross = norm + 2 * linear(w, w) + mlp;
    let causal = norm + 4 * linear(w, w) + mlp;
    let head = linear(w, w) + linear(w, out);
    let floats = linear(td, w)
        + (s.context_nodes + 1) * w
        + cross
        + s.decoder_blocks * causal
        + norm
        + 2 * head;
    assert_eq!(CpuDecoder::of(&nets[0].sampler).weight_bytes(), 4 * floats);
    // Local points beside the latents add their embedding, and the first
    // block's keys and values are then read by every draw.
    let local = linear(s.point_dim + 1, w) + linear(w, w) + norm + 2 * linear(w, w);
    let mixture = 2 * (linear(w, 4 * out) - linear(w, out)) + linear(w, w) + linear(w, 4);
    assert_eq!(
        CpuDecoder::of(&nets[1].sampler).weight_bytes(),
        4 * (floats + local + mixture)
    );
}

#[test]
fn the_cpu_decoder_reusing_first_block_rows_gives_the_same_mixtures_to_the_bit() {
    use silrrt_learn::model::cpu_decoder::{CpuDecoder, RowCache};
    let dev = cpu();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    // A global-only decoder, one whose local points have their own block
    // (both reuse rows), and a joint one (which cannot); then fresh
    // one-block designs with the positions added before and after the
    // first block, of which the second reuses every row seen before.
    let mut nets: Vec<(String, Models, bool)> =
        [("2d-paper", true), ("rigid", true), ("3d", false)]
            .into_iter()
            .map(|(folder, reuses)| {
                let m = Models::load(format!("{root}/assets/models/{folder}"), &dev).unwrap();
                (folder.to_string(), m, reuses)
            })
            .collect();
    let mut fresh = fresh_head_variants(&dev);
    let late = fresh.remove(6);
    let early = fresh.remove(3);
    assert!(late.meta.sampler.late_positions && !early.meta.sampler.late_positions);
    nets.push(("fresh, positions first".into(), early, true));
    nets.push(("fresh, late positions".into(), late, true));
    let mut hits = Vec::new();
    let mut rows_and_tokens = None;
    for (folder, m, reuses) in nets {
        let s = &m.meta.sampler;
        let (pd, td, k) = (s.point_dim, s.token_dim, s.local_points);
        let lat = m.sampler.encode(t3([1, 40, pd], &dev));
        let fast = CpuDecoder::of(&m.sampler);
        let ctx = fast.context(&lat);
        let node = |i: usize| -> Vec<f32> {
            (0..td)
                .map(|j| ((i * 7 + j * 3) % 11) as f32 / 6.0 - 0.8)
                .collect()
        };
        let mut cache = RowCache::default();
        let mut all_rows = Vec::new();
        // A branch growing from the root past the context (six tokens),
        // then another branch beside it, then the first again.
        let mut queries: Vec<Vec<usize>> = (1..=8).map(|n| (0..n).collect()).collect();
        queries.push(vec![0, 1, 2, 9]);
        queries.push(vec![0, 1, 2, 9, 10]);
        queries.push((0..8).collect());
        for q in &queries {
            let mut tokens = node(100);
            for &i in &q[q.len().saturating_sub(s.context_nodes)..] {
                tokens.extend(node(i));
            }
            let local: Vec<f32> = (0..k * (pd + 1))
                .map(|i| ((i * 5 + q.len()) % 13) as f32 / 4.0 - 1.5)
                .collect();
            let plain = fast.decode(&ctx, &tokens, &local);
            let reused = fast.decode_reusing(&ctx, &tokens, &local, Some(&mut cache));
            assert_eq!(plain, reused, "{folder}, branch {q:?}");
            all_rows.extend(
                tokens
                    .chunks(td)
                    .map(|r| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>()),
            );
        }
        let distinct: std::collections::HashSet<_> = all_rows.iter().collect();
        rows_and_tokens = Some((all_rows.len(), distinct.len()));
        assert_eq!(cache.hits > 0, reuses, "{folder}: {} hits", cache.hits);
        assert_eq!(cache.is_empty(), !reuses, "{folder}");
        hits.push(cache.hits);
    }
    // With late positions every row but the first sight of each token is
    // copied; with the positions first, only rows at a place they held
    // before.
    let (rows, tokens) = rows_and_tokens.unwrap_or_default();
    let (early, late) = (hits[3], hits[4]);
    assert_eq!(late, (rows - tokens) as u64, "late positions");
    assert!(early < late, "{early} hits against {late}");
}

/// What a planner asks the forward tree's sampler for, at the default step.
fn forward_request<'a>(
    scene: &'a Scene,
    branch: &'a [silrrt_core::Config],
    tree: Option<&'a silrrt_core::planner::tree::Tree>,
) -> silrrt_core::planner::SampleRequest<'a> {
    silrrt_core::planner::SampleRequest {
        scene,
        side: silrrt_core::planner::TreeSide::Forward,
        target: &scene.goal,
        branch,
        fallback: silrrt_core::planner::Fallback::Uniform,
        step_size: scene.step_size,
        tree,
    }
}

#[test]
fn a_free_draws_first_step_is_tested_from_the_node_nearest_it() {
    use rand::SeedableRng;
    use silrrt_core::planner::tree::Tree;
    use silrrt_core::planner::{PlanRng, Sampler};
    use silrrt_learn::model::learned_sampler::LearnedSampler;
    let dev = cpu();
    // A wall from x = 15.5 to 16.5, y in [4, 28]; the tree's newest node
    // just before it, another node just behind it.
    let scene = Scene::from_json(
        "wall.json",
        r#"{"version": 1, "name": "wall", "robot": {"kind": "point2d"},
        "bounds": {"min": [0, 0], "max": [32, 32]},
        "obstacles": [{"box": {"center": [16, 16], "half_extents": [0.5, 12]}}],
        "start": [2, 16], "goal": [30, 16]}"#,
    )
    .unwrap();
    let q = |x: f64, y: f64| silrrt_core::Config::from_slice(&[x, y]).unwrap();
    let mut tree = Tree::new(&scene.robot, scene.start, 8);
    let behind = tree.add(q(17.0, 16.5), 0, 15.0);
    let newest = tree.add(q(15.0, 16.0), 0, 13.0);
    assert_ne!(behind, newest);
    let branch = [scene.start, q(15.0, 16.0)];
    let folder = std::path::Path::new(concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/assets/models"
    ))
    .join(model_folder(Env::TwoD, ModelRole::Pretrained));
    let m = Models::load(&folder, &dev).unwrap();
    // Draws past the wall (x > 16.5), out of 300, with the tree in the
    // request and without it (the first step then starts at the newest
    // node, from which every step past the wall is blocked).
    let past_the_wall = |with_tree: bool| {
        let mut s = LearnedSampler::new(&m.sampler, m.meta.sampler.context_nodes, dev.clone(), 0.0)
            .with_draw_options(DrawOptions {
                uniform_mix: 0.0,
                free_draw_tries: 50,
                ..DrawOptions::default()
            });
        s.begin(&scene);
        let request = forward_request(&scene, &branch, with_tree.then_some(&tree));
        let mut checker = scene.checker();
        let mut past = 0;
        for seed in 0..300 {
            let c = s.sample(&request, &mut PlanRng::seed_from_u64(seed)).config;
            if c[0] > 16.5 {
                past += 1;
                // Its first step goes from the node behind the wall, free.
                let first = scene.robot.steer(&q(17.0, 16.5), &c, 2.0);
                assert!(!with_tree || checker.motion_valid(&q(17.0, 16.5), &first));
            }
        }
        past
    };
    let (with, without) = (past_the_wall(true), past_the_wall(false));
    assert!(
        with > without,
        "{with} draws past the wall against {without}"
    );
}

#[test]
fn a_mixture_query_gives_the_gaussians_a_draw_samples_from() {
    use rand::SeedableRng;
    use silrrt_core::planner::{PlanRng, Sampler};
    use silrrt_learn::model::learned_sampler::LearnedSampler;
    let dev = cpu();
    let scene = Scene::load(concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/scenes/2d-forest.json"
    ))
    .unwrap();
    let folder = std::path::Path::new(concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/assets/models"
    ))
    .join(model_folder(Env::TwoD, ModelRole::Pretrained));
    let m = Models::load(&folder, &dev).unwrap();
    let k = m.meta.sampler.context_nodes;
    let branch = [scene.start];
    let mixture =
        LearnedSampler::new(&m.sampler, k, dev.clone(), 0.0).mixture(&scene, &scene.goal, &branch);
    assert!(!mixture.is_empty());
    let total: f64 = mixture.iter().map(|c| c.weight).sum();
    assert!((total - 1.0).abs() < 1e-9, "weights sum to {total}");
    // A learned draw (no uniform mix, no stall) samples one of them.
    let mut sampler = LearnedSampler::new(&m.sampler, k, dev.clone(), 0.0);
    sampler.begin(&scene);
    let request = forward_request(&scene, &branch, None);
    let drawn = sampler
        .sample(&request, &mut PlanRng::seed_from_u64(7))
        .gaussian
        .expect("a learned draw");
    let close = |a: &silrrt_core::Config, b: &silrrt_core::Config| {
        a.as_slice()
            .iter()
            .zip(b.as_slice())
            .all(|(x, y)| (x - y).abs() < 1e-9)
    };
    assert!(
        mixture
            .iter()
            .any(|c| close(&c.gaussian.mean, &drawn.mean) && close(&c.gaussian.std, &drawn.std)),
        "{drawn:?} is not one of {mixture:?}"
    );
    // No branch to extend: every draw is uniform.
    let none = LearnedSampler::new(&m.sampler, k, dev, 0.0).mixture(&scene, &scene.goal, &[]);
    assert!(none.is_empty());
}

/// SIL-RRT\* on a shipped scene and on the same scene at OMPL.app's scale
/// (110 wide) and at a tenth: the network reads positions relative to the
/// bounds, and every length the plan uses follows the scene, so the plans
/// succeed alike and take samples within noise (40 seeds each).
#[test]
fn sil_rrt_star_plans_a_scaled_scene_alike() {
    for (scene, folder) in [
        ("2d-forest", "2d"),
        ("rigid-slot", "rigid"),
        ("snake-gap", "snake"),
    ] {
        let (_, scene, m) = shipped(scene, folder);
        for k in [110.0 / 32.0, 0.1] {
            let big = Scene::new(scene.parts().scaled(k)).unwrap();
            let (mut solved, mut samples) = ([0usize; 2], [0usize; 2]);
            for seed in 0..40 {
                for (i, s) in [&scene, &big].into_iter().enumerate() {
                    let (out, _) = plan_learned(&m, s, seed, |_| {});
                    solved[i] += out.solved as usize;
                    samples[i] += out.samples;
                }
            }
            // Most plans are the same draw for draw; in a narrow slot the
            // last bits of rounding part some, which then differ as two
            // seeds do.
            assert!(
                solved[0].abs_diff(solved[1]) <= 4,
                "{} ×{k}: {solved:?}",
                scene.name
            );
            let (a, b) = (samples[0] as f64, samples[1] as f64);
            assert!(
                (a - b).abs() <= 0.3 * a.max(b) + 40.0,
                "{} ×{k}: {samples:?} samples",
                scene.name
            );
        }
    }
}

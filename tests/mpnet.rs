//! The MPNet baseline: shapes, an overfit test, save/load, bad files, and
//! MPNetNR's paths on the shipped scenes through the independent validator.

mod common;

use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor, TensorData};
use rand::SeedableRng;
use silrrt::generate::Env;
use silrrt::model::mpnet::{Mpnet, MpnetConfig};
use silrrt::model::mpnet_planner::{MpnetSettings, plan_mpnet_nr};
use silrrt::planner::validate::validate_path;
use silrrt::scene::Scene;

fn cpu() -> Device {
    Device::flex()
}

fn t2(v: Vec<f32>, shape: [usize; 2], d: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v, shape), d)
}

fn ramp(n: usize) -> Vec<f32> {
    (0..n)
        .map(|i| ((i * 37 % 101) as f32 / 50.0) - 1.0)
        .collect()
}

fn to_vec(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_to_vec().unwrap()
}

#[test]
fn output_shapes() {
    let d = cpu();
    for env in Env::ALL {
        let cfg = MpnetConfig::for_env(env);
        let net = cfg.init(&d);
        let w = cfg.points * cfg.point_dim;
        let z = net.encode(t2(ramp(3 * w), [3, w], &d));
        assert_eq!(z.dims(), [3, cfg.latent]);
        let tok = |n| t2(ramp(n * cfg.token_dim), [n, cfg.token_dim], &d);
        let out = net.step(z, tok(3), tok(3));
        assert_eq!(out.dims(), [3, cfg.out_dim], "{env:?}");
        assert_eq!(net.cae_loss(t2(ramp(2 * w), [2, w], &d)).dims(), [1]);
    }
}

#[test]
fn dropout_stays_on_at_inference_and_masks_make_it_reproducible() {
    let d = cpu();
    let cfg = MpnetConfig::for_env(Env::TwoD);
    let net = cfg.init(&d);
    let w = cfg.points * cfg.point_dim;
    let z = net.encode(t2(ramp(w), [1, w], &d));
    let tok = || t2(ramp(cfg.token_dim), [1, cfg.token_dim], &d);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let m1 = net.dropout_masks(1, &mut rng, &d);
    let m2 = net.dropout_masks(1, &mut rng, &d);
    let a = to_vec(net.step_masked(z.clone(), tok(), tok(), Some(m1.clone())));
    let b = to_vec(net.step_masked(z.clone(), tok(), tok(), Some(m1)));
    let c = to_vec(net.step_masked(z, tok(), tok(), Some(m2)));
    assert_eq!(a, b, "the same masks give the same output");
    assert_ne!(a, c, "other masks give another output: dropout is active");
}

#[test]
fn planner_mse_falls_by_half_on_a_tiny_set() {
    let d = cpu().autodiff();
    let cfg = MpnetConfig::for_env(Env::TwoD).with_dropout(0.0);
    let mut net = cfg.init(&d);
    let w = cfg.points * cfg.point_dim;
    let cloud = t2(ramp(2 * w), [2, w], &d);
    let cur = t2(ramp(8 * 2), [8, 2], &d);
    let goal = t2(ramp(8 * 2).into_iter().rev().collect(), [8, 2], &d);
    let target = t2(
        (0..16).map(|i| (i as f32 * 0.13).sin() * 0.5).collect(),
        [8, 2],
        &d,
    );
    let idx = Tensor::<1, burn::tensor::Int>::from_data(
        TensorData::new(vec![0i64, 1, 0, 1, 0, 1, 0, 1], [8]),
        &d,
    );
    let mut opt = AdamConfig::new().init();
    let mut first = None;
    let mut last = 0.0;
    for _ in 0..200 {
        let z = net.encode(cloud.clone()).select(0, idx.clone());
        let loss = (net.step(z, cur.clone(), goal.clone()) - target.clone())
            .powf_scalar(2.0)
            .mean();
        let v: f32 = loss.clone().into_data().try_to_vec().unwrap()[0];
        first.get_or_insert(v);
        last = v;
        let g = GradientsParams::from_grads(loss.backward(), &net);
        net = opt.step(1e-3, net, g);
    }
    assert!(last < first.unwrap() * 0.5, "{first:?} -> {last}");
}

#[test]
fn save_and_load_give_the_same_outputs_and_bad_files_give_clear_errors() {
    let d = cpu();
    let dir = tempfile::tempdir().unwrap();
    let m = Mpnet::init(Env::Rigid, &d);
    m.save(dir.path()).unwrap();
    let back = Mpnet::load(dir.path(), &d).unwrap();
    let cfg = &m.meta.config;
    let w = cfg.points * cfg.point_dim;
    let x = t2(ramp(w), [1, w], &d);
    assert_eq!(to_vec(m.net.encode(x.clone())), to_vec(back.net.encode(x)));
    assert_eq!(m.net.num_params(), back.net.num_params());

    let bpk = dir.path().join("mpnet.bpk");
    let bytes = std::fs::read(&bpk).unwrap();
    std::fs::write(&bpk, &bytes[..bytes.len() / 2]).unwrap();
    let err = Mpnet::load(dir.path(), &d).unwrap_err().to_string();
    assert!(err.contains("mpnet.bpk"), "{err}");

    let json = dir.path().join("mpnet.json");
    let text = std::fs::read_to_string(&json).unwrap();
    std::fs::write(&json, text.replace("\"rigid\"", "\"3d\"")).unwrap();
    let err = Mpnet::load(dir.path(), &d).unwrap_err().to_string();
    assert!(err.contains("mpnet.json") && err.contains("3d"), "{err}");
    std::fs::write(&json, "{ not json").unwrap();
    assert!(Mpnet::load(dir.path(), &d).is_err());
}

#[test]
fn mpnet_nr_paths_on_shipped_scenes_pass_the_validator() {
    let d = cpu();
    let root = env!("CARGO_MANIFEST_DIR");
    let mut solved = 0;
    for file in [
        "2d-forest",
        "2d-two-rooms",
        "rigid-warehouse",
        "3d-clutter",
        "snake-garden",
    ] {
        let scene = Scene::load(format!("{root}/scenes/{file}.json")).unwrap();
        let env = Env::of_robot(&scene.robot);
        let model = Mpnet::load(format!("{root}/assets/models/{}-mpnet", env.name()), &d)
            .expect("shipped MPNet model");
        for seed in 0..3 {
            let out = plan_mpnet_nr(
                &scene,
                &model,
                &d,
                &MpnetSettings {
                    seed,
                    ..Default::default()
                },
            );
            assert!(out.samples > 0, "network calls are reported as samples");
            if out.solved {
                solved += 1;
                validate_path(&scene, &out.path, scene.collision_resolution / 2.0)
                    .unwrap_or_else(|e| panic!("{file}: {e}"));
                assert_eq!(out.path[0], scene.start);
                assert_eq!(*out.path.last().unwrap(), scene.goal);
            } else {
                assert!(out.path.is_empty());
            }
        }
    }
    assert!(solved > 0, "MPNetNR solved none of the shipped scenes");
}

#[test]
fn mpnet_training_resumes_from_its_checkpoint() {
    use silrrt::train::mpnet::{MpnetOptions, train_mpnet};
    let dir = tempfile::tempdir().unwrap();
    let set = common::tiny_train_set(dir.path());
    let out = dir.path().join("mpnet");
    let opts = MpnetOptions {
        iterations: 4,
        batch: 8,
        clouds_per_batch: 2,
        checkpoint_every: 2,
        ..MpnetOptions::default()
    };
    let killed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut stop = |it: usize, _: f64, _: f64| {
            if it == 3 {
                panic!("simulated kill");
            }
        };
        train_mpnet(&set, &out, &opts, &mut stop)
    }));
    assert!(killed.is_err());
    assert!(out.join("checkpoint/state.json").is_file());
    let mut seen = Vec::new();
    let report = train_mpnet(&set, &out, &opts, &mut |it, p, c| {
        assert!(p.is_finite() && c.is_finite());
        seen.push(it);
    })
    .unwrap();
    assert!(report.resumed);
    assert_eq!(seen, vec![3, 4]);
    assert_eq!(Mpnet::load(&out, &cpu()).unwrap().meta.env, Env::TwoD);
}

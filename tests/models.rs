//! Training through the facade (a tiny set, resuming from a checkpoint)
//! and the backend probe against the renderer's GPU; the models' own tests
//! are silrrt-learn's (`crates/silrrt-learn/tests/models.rs`).

mod common;

use burn::tensor::Device;
use silrrt::generate::Env;
use silrrt::model::Models;

fn cpu() -> Device {
    let d = Device::flex();
    d.seed(7);
    d
}

#[test]
fn training_refuses_set_weights_that_do_not_fit_its_sets() {
    use silrrt::train::{TrainError, TrainOptions, data::SetWeightsError, train};
    let dir = tempfile::tempdir().unwrap();
    let set = common::tiny_train_set(dir.path());
    let opts = TrainOptions {
        set_weights: Some(vec![1.0, 1.0]),
        ..common::tiny_training()
    };
    let out = dir.path().join("model");
    let err = train(std::slice::from_ref(&set), &out, &opts, &mut |_, _, _| {}).unwrap_err();
    assert!(
        matches!(
            err,
            TrainError::SetWeights(SetWeightsError::Count {
                weights: 2,
                sets: 1
            })
        ),
        "{err}"
    );
    assert!(!out.join("model.json").exists());
}

#[test]
fn training_resumes_from_its_checkpoint_and_writes_a_loadable_model() {
    use silrrt::train::{TrainOptions, train};
    let dir = tempfile::tempdir().unwrap();
    let set = common::tiny_train_set(dir.path());
    let out = dir.path().join("model");
    let opts = TrainOptions {
        iterations: 4,
        batch: 8,
        clouds_per_batch: 2,
        checkpoint_every: 2,
        ..TrainOptions::default()
    };
    // A run killed after its first checkpoint (at iteration 2).
    let killed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut stop = |it: usize, _: f64, _: f64| {
            if it == 3 {
                panic!("simulated kill");
            }
        };
        train(std::slice::from_ref(&set), &out, &opts, &mut stop)
    }));
    assert!(killed.is_err());
    assert!(out.join("checkpoint/state.json").is_file());
    let mut seen = Vec::new();
    let mut log = |it: usize, nll: f64, mse: f64| {
        assert!(nll.is_finite() && mse.is_finite());
        seen.push(it);
    };
    let report = train(std::slice::from_ref(&set), &out, &opts, &mut log).unwrap();
    assert!(report.resumed);
    assert_eq!(
        seen,
        vec![3, 4],
        "the resumed run starts after the checkpoint"
    );
    assert_eq!(report.data_paths, 6);
    assert!(!out.join("checkpoint").exists());
    let m = Models::load(&out, &cpu()).unwrap();
    assert_eq!(m.meta.env, Env::TwoD);
}

/// `--backend auto`'s probe, made to time the software adapter too: on
/// lavapipe the CPU wins by far (the probe itself skips software adapters
/// for that reason). Planning only: lavapipe's first training steps take
/// minutes of shader compilation (the training probe's CPU path has its
/// unit test in `silrrt-learn`).
#[test]
fn the_backend_probe_times_wgpu_and_picks_the_faster() {
    use silrrt::model::BackendKind;
    use silrrt::model::probe::{Timing, Workload, measure};
    if let Err(e) = silrrt::render::Gpu::headless() {
        assert!(!silrrt::render::gpu_required(), "{e}");
        eprintln!("skipping: {e}");
        return;
    }
    let p = measure(Workload::Planning, true);
    eprintln!("{}", p.describe());
    let (Timing::Measured(cpu), Some((_, Timing::Measured(gpu)))) = (&p.cpu, &p.wgpu) else {
        panic!("{p:?}")
    };
    assert_eq!(p.choice == BackendKind::Wgpu, gpu < cpu, "{p:?}");
}

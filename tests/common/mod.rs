//! Helpers shared by the end-to-end tests.

use silrrt::demos::{DemoOptions, run_demos};
use silrrt::generate::set::generate_set;
use silrrt::generate::{Env, ProblemSet, SetKind, SetSpec, Shard};
use std::path::Path;

/// A 2D train set of 2 workspaces × 3 scenarios in `dir/train`, with
/// demonstrations (300-sample RRT*).
#[allow(dead_code)]
pub fn tiny_train_set(dir: &Path) -> ProblemSet {
    let data = dir.join("train");
    let spec = SetSpec {
        workspaces: 2,
        scenarios: 3,
        ..SetKind::Train.spec()
    };
    generate_set(&data, Env::TwoD, SetKind::Train, spec, Shard::ALL).unwrap();
    let set = ProblemSet::open(&data).unwrap();
    run_demos(
        &set,
        DemoOptions {
            samples: 300,
            ..DemoOptions::default()
        },
    )
    .unwrap();
    set
}

/// [`tiny_train_set`] and a model trained on it for 2 iterations in
/// `dir/base`: the set's folder and the model's.
#[allow(dead_code)]
pub fn tiny_set_and_model(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let set = tiny_train_set(dir);
    let base = tiny_model(&set, dir, tiny_training());
    (set.dir.clone(), base)
}

/// Two iterations of small batches: enough to write a model folder.
#[allow(dead_code)]
pub fn tiny_training() -> silrrt::train::TrainOptions {
    silrrt::train::TrainOptions {
        iterations: 2,
        batch: 8,
        clouds_per_batch: 2,
        ..silrrt::train::TrainOptions::default()
    }
}

/// Trains a model on `set` with `opts` into `dir/base` and returns that folder.
#[allow(dead_code)]
pub fn tiny_model(
    set: &ProblemSet,
    dir: &Path,
    opts: silrrt::train::TrainOptions,
) -> std::path::PathBuf {
    let base = dir.join("base");
    silrrt::train::train(std::slice::from_ref(set), &base, &opts, &mut |_, _, _| {}).unwrap();
    base
}

/// `silrrt <command> --env 2d --backend cpu --model M --data D --out O`:
/// a 2D fine-tuning run (`wsil`, `dagger`) on these folders, on the CPU.
#[allow(dead_code)]
pub fn fine_tune_command(
    command: &str,
    model: &Path,
    data: &Path,
    out: &Path,
) -> std::process::Command {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_silrrt"));
    c.args([command, "--env", "2d", "--backend", "cpu"])
        .arg("--model")
        .arg(model)
        .arg("--data")
        .arg(data)
        .arg("--out")
        .arg(out);
    c
}

/// Whether wgpu finds an adapter (rendering needs one); without one the
/// caller skips, unless `SILRRT_REQUIRE_GPU=1` (as `.ci/run` sets) makes
/// it a failure.
#[allow(dead_code)]
pub fn has_adapter() -> bool {
    match silrrt::render::Gpu::headless() {
        Ok(_) => true,
        Err(e) if silrrt::render::gpu_required() => panic!("SILRRT_REQUIRE_GPU=1 but: {e}"),
        Err(e) => {
            eprintln!("skipping: {e}");
            false
        }
    }
}

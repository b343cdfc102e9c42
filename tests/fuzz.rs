//! Fuzz targets for the parsers of untrusted files: the scene loader, the
//! OMPL.app importer (`.cfg` and COLLADA), the ROS map importer (YAML and
//! image) and the model-folder loader.
//!
//! Each target mutates the seed corpus in `tests/fuzz-corpus/<target>/`
//! (bit flips, interesting bytes and numbers, cuts, repeats, splices with
//! another seed), decisions drawn through `arbitrary` from a seeded
//! generator, and feeds the result to the parser; a panic is a failure, and
//! the input that caused it is written to `$CARGO_TARGET_TMPDIR/fuzz-crash-*`.
//! They run for `SILRRT_FUZZ_SECONDS` each (default 20) and are ignored by
//! `cargo test`:
//!
//! ```text
//! SILRRT_FUZZ_SECONDS=900 cargo test --release --test fuzz -- --ignored --test-threads 1
//! ```

use arbitrary::Unstructured;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn corpus(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz-corpus")
        .join(target)
}

/// The seed files of a target, by name.
fn seeds(target: &str) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(corpus(target))
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    v.sort();
    v
}

fn budget() -> Duration {
    let s = std::env::var("SILRRT_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20.0);
    Duration::from_secs_f64(s)
}

/// Numbers a parser may trip on, as text.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1e308",
    "-1e308",
    "1e309",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "-1",
    "4294967296",
    "18446744073709551616",
    "9007199254740993",
    "0.1",
    "1e6",
    "1000001",
    "65535",
    "2147483647",
    "",
];

/// Bytes a parser may trip on.
const BYTES: &[u8] = b"\0\xff\x7f\x80{}[]<>\"',:=#&;\n\r\t \\/-.eE0123456789";

/// One mutation of `data`, `other` being another seed to splice from.
fn mutate_once(u: &mut Unstructured, data: &mut Vec<u8>, other: &[u8]) -> arbitrary::Result<()> {
    let len = data.len();
    let at = |u: &mut Unstructured, n: usize| -> arbitrary::Result<usize> {
        if n == 0 { Ok(0) } else { u.choose_index(n) }
    };
    match u.choose_index(8)? {
        0 if len > 0 => {
            let i = at(u, len)?;
            data[i] ^= 1 << u.choose_index(8)?;
        }
        1 if len > 0 => {
            let i = at(u, len)?;
            data[i] = *u.choose(BYTES)?;
        }
        2 => {
            let i = at(u, len + 1)?;
            let n = u.int_in_range(1..=8)?;
            for _ in 0..n {
                data.insert(i.min(data.len()), *u.choose(BYTES)?);
            }
        }
        3 if len > 0 => {
            let i = at(u, len)?;
            let n = u.int_in_range(1..=64usize)?.min(len - i);
            data.drain(i..i + n);
        }
        4 if len > 0 => {
            // Repeat a slice (deep nesting, long arrays).
            let i = at(u, len)?;
            let n = u.int_in_range(1..=64usize)?.min(len - i);
            let piece: Vec<u8> = data[i..i + n].to_vec();
            let times = u.int_in_range(1..=16)?;
            for _ in 0..times {
                data.splice(i..i, piece.iter().copied());
            }
        }
        5 => {
            // Replace a run of digits with an interesting number.
            let digits: Vec<usize> = (0..len).filter(|&i| data[i].is_ascii_digit()).collect();
            if let Some(&i) = digits.get(at(u, digits.len())?) {
                let mut j = i;
                while j < data.len() && (data[j].is_ascii_digit() || b".eE-+".contains(&data[j])) {
                    j += 1;
                }
                data.splice(i..j, u.choose(NUMBERS)?.bytes());
            }
        }
        6 if !other.is_empty() => {
            let i = at(u, len + 1)?;
            let j = at(u, other.len())?;
            let n = u.int_in_range(1..=256usize)?.min(other.len() - j);
            data.splice(i.min(data.len()).., other[j..j + n].iter().copied());
        }
        _ => data.truncate(at(u, len + 1)?),
    }
    Ok(())
}

/// A mutant of one of the seeds: which one, and its bytes.
fn mutant(rng: &mut ChaCha8Rng, seeds: &[(String, Vec<u8>)]) -> (usize, Vec<u8>) {
    let mut entropy = vec![0u8; 256];
    rng.fill_bytes(&mut entropy);
    let mut u = Unstructured::new(&entropy);
    let which = u.choose_index(seeds.len()).unwrap_or(0);
    let other = &seeds[u.choose_index(seeds.len()).unwrap_or(0)].1;
    let mut data = seeds[which].1.clone();
    let times = u.int_in_range(1..=8).unwrap_or(1);
    for _ in 0..times {
        if mutate_once(&mut u, &mut data, other).is_err() {
            break;
        }
    }
    (which, data)
}

/// Runs `target` on mutants for the budget; `run` gets a folder holding
/// every seed file, one of them (named) replaced by the mutant.
fn fuzz(target: &str, run: impl Fn(&Path, &str)) {
    let seeds = seeds(target);
    let seed = std::env::var("SILRRT_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0u64);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in &seeds {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    // Quiet the panic hook: caught panics are reported below, with input.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let (start, budget) = (Instant::now(), budget());
    let mut runs = 0u64;
    while start.elapsed() < budget {
        let (which, data) = mutant(&mut rng, &seeds);
        let name = &seeds[which].0;
        std::fs::write(dir.path().join(name), &data).unwrap();
        let result =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(dir.path(), name)));
        std::fs::write(dir.path().join(name), &seeds[which].1).unwrap();
        runs += 1;
        if let Err(cause) = result {
            std::panic::set_hook(hook);
            let crash =
                Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-crash-{target}-{name}"));
            std::fs::write(&crash, &data).unwrap();
            let why = cause
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| cause.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!(
                "{target}: a mutant of {name} panicked after {runs} runs: {why}; input in {}",
                crash.display()
            );
        }
    }
    std::panic::set_hook(hook);
    eprintln!(
        "{target}: {runs} runs in {:.0} s, no panic",
        start.elapsed().as_secs_f64()
    );
}

#[test]
#[ignore = "long-running: SILRRT_FUZZ_SECONDS=N cargo test --release --test fuzz -- --ignored"]
fn fuzz_scene_parser() {
    fuzz("scene", |dir, name| {
        let path = dir.join(name);
        if let Ok(scene) = silrrt::Scene::load(&path) {
            // What loads must plan (a few samples) without panicking too.
            let settings = silrrt::planner::PlanSettings {
                max_samples: 20,
                ..Default::default()
            };
            for kind in silrrt::planner::registry::PlannerKind::CLASSIC {
                let _ =
                    silrrt::planner::registry::plan_classic(&scene, &kind.combination(), &settings);
            }
            let _ = scene.to_json();
        }
    });
}

#[test]
#[ignore = "long-running: SILRRT_FUZZ_SECONDS=N cargo test --release --test fuzz -- --ignored"]
fn fuzz_omplapp_importer() {
    fuzz("omplapp", |dir, _| {
        let _ = silrrt::import::omplapp::import(&dir.join("tiny.cfg"));
    });
}

#[test]
#[ignore = "long-running: SILRRT_FUZZ_SECONDS=N cargo test --release --test fuzz -- --ignored"]
fn fuzz_ros_map_importer() {
    fuzz("ros-map", |dir, _| {
        let options = silrrt::import::ros_map::RosMapOptions {
            robot: silrrt::robot::Robot::Point2d,
            start: None,
            goal: None,
            unknown_is_free: false,
        };
        let _ = silrrt::import::ros_map::import(&dir.join("map.yaml"), &options);
    });
}

/// The shipped 2D model's weights, for the model-folder target, whose
/// corpus holds its JSON files: each run mutates one of those, or cuts or
/// flips the weights.
#[test]
#[ignore = "long-running: SILRRT_FUZZ_SECONDS=N cargo test --release --test fuzz -- --ignored"]
fn fuzz_model_folder_loader() {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/2d");
    let weights: Vec<(String, Vec<u8>)> = ["sampler.bpk", "estimator.bpk"]
        .iter()
        .map(|f| (f.to_string(), std::fs::read(shipped.join(f)).unwrap()))
        .collect();
    let device = burn::tensor::Device::flex();
    let counter = std::cell::Cell::new(0u64);
    fuzz("model", |dir, _| {
        // Every fourth run damages a weight file instead (the JSON seed
        // stays as written).
        let n = counter.get();
        counter.set(n + 1);
        let mut rng = ChaCha8Rng::seed_from_u64(n);
        for (name, bytes) in &weights {
            let mut b = bytes.clone();
            if n.is_multiple_of(4) {
                match rng.random_range(0..3) {
                    0 => b.truncate(rng.random_range(0..b.len())),
                    1 => {
                        for _ in 0..rng.random_range(1..16) {
                            let i = rng.random_range(0..b.len());
                            b[i] ^= 1 << rng.random_range(0..8);
                        }
                    }
                    _ => b.splice(0..0, [0u8; 8]).for_each(drop),
                }
            }
            std::fs::write(dir.join(name), &b).unwrap();
        }
        let _ = silrrt::model::Models::load(dir, &device);
    });
}

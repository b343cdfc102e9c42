//! The layering of docs/architecture.md, checked on the dependency graph:
//! the planning core builds without the GPU, UI, recording, learning and
//! command-line crates, the renderer without the learned parts, and the
//! Python package (python/) without the renderer, the workbench or Rerun.

use std::process::Command;

/// The normal (non-dev) dependencies of a workspace crate, by name.
///
/// Not `--offline`: on a fresh machine the Python package's own crates
/// (pyo3, numpy) are not downloaded until pip builds it, after the tests,
/// and `cargo tree` needs them.
fn dependencies(package: &str) -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["tree", "-e", "normal", "--prefix", "none", "-p", package])
        .args(["--format", "{p}"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree -p {package}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let mut names: Vec<String> = text
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect();
    names.sort();
    names.dedup();
    names
}

fn assert_none_of(package: &str, forbidden: &[&str]) {
    let deps = dependencies(package);
    assert!(deps.iter().any(|d| d == package), "{package}: {deps:?}");
    let found: Vec<&String> = deps
        .iter()
        .filter(|d| {
            forbidden
                .iter()
                .any(|f| d == f || d.starts_with(&format!("{f}-")))
        })
        .collect();
    assert!(found.is_empty(), "{package} depends on {found:?}");
}

#[test]
fn the_core_knows_no_gpu_ui_recording_learning_or_cli_crate() {
    assert_none_of(
        "silrrt-core",
        &[
            "burn",
            "cubecl",
            "wgpu",
            "re_sdk",
            "rerun",
            "egui",
            "winit",
            "clap",
            "indicatif",
            "image",
            "silrrt-learn",
        ],
    );
}

#[test]
fn the_renderer_and_the_learned_parts_do_not_know_each_other() {
    assert_none_of(
        "silrrt-render",
        &["burn", "re_sdk", "egui", "winit", "clap", "silrrt-learn"],
    );
    assert_none_of(
        "silrrt-learn",
        &[
            "re_sdk",
            "egui",
            "winit",
            "clap",
            "indicatif",
            "silrrt-render",
        ],
    );
}

#[test]
fn the_python_package_builds_on_core_learn_and_eval_only() {
    assert_none_of(
        "silrrt-py",
        &[
            "silrrt-render",
            "silrrt-record",
            "silrrt-app",
            "re_sdk",
            "rerun",
            "egui",
            "winit",
            "clap",
            "image",
        ],
    );
    let deps = dependencies("silrrt-py");
    for d in [
        "silrrt-core",
        "silrrt-learn",
        "silrrt-eval",
        "pyo3",
        "numpy",
    ] {
        assert!(deps.iter().any(|x| x == d), "silrrt-py lacks {d}: {deps:?}");
    }
}

#[test]
fn the_check_sees_what_a_crate_does_use() {
    // A layer above does depend on these, so an empty graph cannot pass.
    let deps = dependencies("silrrt-app");
    for d in ["silrrt-core", "egui", "winit", "wgpu"] {
        assert!(
            deps.iter().any(|x| x == d),
            "silrrt-app lacks {d}: {deps:?}"
        );
    }
}

//! `silrrt bench` as a user runs it: records, table, figure, resume, and
//! reproducibility.

use silrrt::eval::csv::from_csv;
use std::process::Command;

fn bench(sets: &std::path::Path, out: &std::path::Path, planners: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .args(["bench", "--env", "2d", "--set", "test", "--workspaces", "1"])
        .args(["--trials", "2", "--planners", planners])
        .arg("--sets")
        .arg(sets)
        // No models here: learned planners are listed as absent.
        .arg("--models")
        .arg(sets.join("no-models"))
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn bench_writes_records_table_and_figure_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let (sets, out) = (dir.path().join("sets"), dir.path().join("out"));
    let run = bench(&sets, &out, "rrt-star,birrt-star,sil-rrt-star");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let csv = std::fs::read_to_string(out.join("2d/records.csv")).unwrap();
    let (records, bad) = from_csv(&csv);
    // 1 workspace × 10 scenarios × 2 planners × 2 seeds.
    assert_eq!((records.len(), bad), (40, 0));
    let table = std::fs::read_to_string(out.join("table.md")).unwrap();
    assert!(table.contains("| rrt-star | 20 |"), "{table}");
    assert!(
        table.contains("| sil-rrt-star | absent: no model at"),
        "absent planners are listed as absent"
    );
    let png = image::open(out.join("success-vs-budget.png")).unwrap();
    assert!(png.width() > 100);

    // A second run finds every plan done and adds nothing.
    let again = bench(&sets, &out, "rrt-star,birrt-star");
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("40 already done"));
    assert_eq!(
        std::fs::read_to_string(out.join("2d/records.csv")).unwrap(),
        csv
    );

    // The same seeds give the same samples and costs in a fresh run.
    let out2 = dir.path().join("out2");
    assert!(bench(&sets, &out2, "rrt-star,birrt-star").status.success());
    let (fresh, _) = from_csv(&std::fs::read_to_string(out2.join("2d/records.csv")).unwrap());
    let key = |r: &silrrt::eval::PlanRecord| {
        (
            r.planner.clone(),
            r.scenario,
            r.seed,
            r.samples,
            r.cost.to_bits(),
        )
    };
    let mut a: Vec<_> = records.iter().map(key).collect();
    let mut b: Vec<_> = fresh.iter().map(key).collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
}

#[test]
fn bench_resumes_after_a_cut_records_file() {
    let dir = tempfile::tempdir().unwrap();
    let (sets, out) = (dir.path().join("sets"), dir.path().join("out"));
    assert!(bench(&sets, &out, "rrt-star").status.success());
    let path = out.join("2d/records.csv");
    let csv = std::fs::read_to_string(&path).unwrap();
    // Keep the header and 5 records, and half of a sixth line: as after a kill.
    let lines: Vec<&str> = csv.lines().collect();
    let cut = format!("{}\n{}", lines[..6].join("\n"), &lines[6][..10]);
    std::fs::write(&path, cut).unwrap();
    let run = bench(&sets, &out, "rrt-star");
    assert!(run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("5 already done") && err.contains("1 unreadable"),
        "{err}"
    );
    let (records, bad) = from_csv(&std::fs::read_to_string(&path).unwrap());
    assert_eq!((records.len(), bad), (20, 0));
}

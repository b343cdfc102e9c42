//! The benchmark on scene files rather than a problem set: the imported
//! public problems (OMPL.app's planar ones, ROS maps). Each scene is a
//! problem of its own; [`scene_table`] reports, per scene and planner, the
//! success, the success within each time budget and the median time to
//! the first solution.

use super::PlanRecord;
use super::budget::TIME_BUDGETS_MS;
use super::clock::{first_solution_ms, median_time, ms};

/// One row per (scene, planner): plans, solved, success within each of
/// [`TIME_BUDGETS_MS`], the median first-solution time (unsolved plans
/// count as infinitely long) and the median samples of the solved plans.
/// A record's `workspace` is its scene's index in `scene_names`.
pub fn scene_table(records: &[PlanRecord], scene_names: &[String]) -> String {
    let planners = super::planner_names(records);
    let budgets: String = TIME_BUDGETS_MS
        .iter()
        .map(|b| format!(" ≤ {b} ms |"))
        .collect();
    let mut s = format!(
        "| scene | planner | plans | solved |{budgets} median time (ms) | median samples (solved) |\n|---|---|---|---|{}---|---|\n",
        "---|".repeat(TIME_BUDGETS_MS.len())
    );
    for (i, scene) in scene_names.iter().enumerate() {
        for planner in &planners {
            let mine: Vec<&PlanRecord> = records
                .iter()
                .filter(|r| r.workspace == i && r.planner == *planner)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let n = mine.len() as f64;
            let pct = |k: usize| format!("{:.0}%", 100.0 * k as f64 / n);
            let mut times: Vec<f64> = mine.iter().map(|r| first_solution_ms(r)).collect();
            let within: String = TIME_BUDGETS_MS
                .iter()
                .map(|b| format!(" {} |", pct(times.iter().filter(|t| **t <= *b).count())))
                .collect();
            let mut samples: Vec<f64> = mine
                .iter()
                .filter(|r| r.solved)
                .map(|r| r.samples as f64)
                .collect();
            let median_samples = if samples.is_empty() {
                "–".to_string()
            } else {
                format!("{:.0}", median_time(&mut samples))
            };
            let solved = mine.iter().filter(|r| r.solved).count();
            s.push_str(&format!(
                "| {scene} | {planner} | {} | {} |{within} {} | {median_samples} |\n",
                mine.len(),
                pct(solved),
                ms(median_time(&mut times)),
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_record;

    #[test]
    fn rows_per_scene_and_planner() {
        let mut a = test_record("rrt-connect", (0, 0, 0), true, 10);
        a.time_ms = 2.0;
        let b = test_record("rrt-connect", (0, 0, 1), false, 500);
        let mut c = test_record("rrt-connect", (1, 0, 0), true, 30);
        c.time_ms = 50.0;
        let t = scene_table(&[a, b, c], &["maze".into(), "trap".into()]);
        let rows: Vec<&str> = t.lines().skip(2).collect();
        assert_eq!(rows.len(), 2, "{t}");
        // Half solved in the maze: the median time is infinite.
        assert!(
            rows[0].starts_with("| maze | rrt-connect | 2 | 50% |"),
            "{}",
            rows[0]
        );
        assert!(rows[0].contains("| ∞ | 10 |"), "{}", rows[0]);
        assert!(rows[1].contains("| 50.0 | 30 |"), "{}", rows[1]);
    }
}

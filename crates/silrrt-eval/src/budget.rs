//! Success rate against sample budget: the fraction of plans solved within
//! `b` samples, for every `b` up to the cap. A plan stops at its first
//! solution, so one run at the full cap gives the whole curve.

use super::PlanRecord;

/// `curve[b]` = fraction of `planner`'s plans solved with at most `b` samples.
pub fn success_curve(records: &[PlanRecord], planner: &str, cap: usize) -> Vec<f64> {
    let runs: Vec<&PlanRecord> = records.iter().filter(|r| r.planner == planner).collect();
    let mut solved_at = vec![0usize; cap + 1];
    for r in runs.iter().filter(|r| r.solved) {
        solved_at[r.samples.min(cap)] += 1;
    }
    let n = runs.len().max(1) as f64;
    let mut acc = 0;
    solved_at
        .into_iter()
        .map(|k| {
            acc += k;
            acc as f64 / n
        })
        .collect()
}

/// The wall-clock budgets of the time-to-solution table, ms.
pub const TIME_BUDGETS_MS: [f64; 5] = [1.0, 3.0, 10.0, 30.0, 100.0];

/// The fraction of `planner`'s plans among `records` that found their first
/// solution within each budget (ms). A plan stops at its first solution or
/// its sample cap, so a budget beyond the time a capped failure took is a
/// lower bound of what a run with that time budget would solve.
pub fn time_success(records: &[&PlanRecord], planner: &str, budgets_ms: &[f64]) -> Vec<f64> {
    let runs: Vec<&&PlanRecord> = records.iter().filter(|r| r.planner == planner).collect();
    let n = runs.len().max(1) as f64;
    budgets_ms
        .iter()
        .map(|&b| runs.iter().filter(|r| r.solved && r.time_ms <= b).count() as f64 / n)
        .collect()
}

/// A Markdown table of every planner's success within each of
/// [`TIME_BUDGETS_MS`], over `records`.
pub fn time_budget_table(records: &[&PlanRecord]) -> String {
    let budgets: Vec<String> = TIME_BUDGETS_MS
        .iter()
        .map(|b| format!("≤ {b} ms"))
        .collect();
    let mut header = vec!["planner"];
    header.extend(budgets.iter().map(String::as_str));
    let owned: Vec<PlanRecord> = records.iter().map(|r| (*r).clone()).collect();
    super::markdown(
        &header,
        super::planner_names(&owned).into_iter().map(|name| {
            let mut row = vec![name.to_string()];
            row.extend(
                time_success(records, name, &TIME_BUDGETS_MS)
                    .into_iter()
                    .map(|f| format!("{:.1}%", 100.0 * f)),
            );
            row
        }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_counts_plans_solved_within_each_budget() {
        let r = |samples, solved| PlanRecord {
            planner: "p".into(),
            workspace: 0,
            scenario: 0,
            seed: 0,
            solved,
            samples,
            cost: 1.0,
            time_ms: 0.0,
            collision_checks: 0,
            nodes: 0,
            encode_ms: 0.0,
            decode_ms: 0.0,
            decodes: 0,
            reused_draws: 0,
            correct: None,
            progress: Vec::new(),
        };
        let recs = vec![r(1, true), r(3, true), r(5, false), r(3, true)];
        let c = success_curve(&recs, "p", 5);
        assert_eq!(c, vec![0.0, 0.25, 0.25, 0.75, 0.75, 0.75]);
    }

    #[test]
    fn time_success_counts_first_solutions_within_each_budget() {
        let r = |ms: f64, solved: bool| {
            let mut r = crate::test_record("p", (0, 0, 0), solved, 1);
            r.time_ms = ms;
            r
        };
        // A failure at 0.5 ms counts for no budget.
        let recs = [r(0.8, true), r(4.0, true), r(0.5, false), r(60.0, true)];
        let refs: Vec<&PlanRecord> = recs.iter().collect();
        let f = time_success(&refs, "p", &TIME_BUDGETS_MS);
        assert_eq!(f, vec![0.25, 0.25, 0.5, 0.5, 0.75]);
        let t = time_budget_table(&refs);
        assert!(
            t.contains("| p | 25.0% | 25.0% | 50.0% | 50.0% | 75.0% |"),
            "{t}"
        );
    }
}

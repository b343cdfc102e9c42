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
        };
        let recs = vec![r(1, true), r(3, true), r(5, false), r(3, true)];
        let c = success_curve(&recs, "p", 5);
        assert_eq!(c, vec![0.0, 0.25, 0.25, 0.75, 0.75, 0.75]);
    }
}

//! Success over all problems and over the certified ones: a problem that no
//! long independent run could solve (`silrrt certify`) is kept in the
//! benchmark and counted in the first, not in the second.

use super::PlanRecord;
use std::collections::HashMap;

/// One planner's success over the certified problems.
#[derive(Clone, Debug, PartialEq)]
pub struct CertifiedSuccess {
    /// The planner.
    pub planner: String,
    /// Plans run on every problem.
    pub plans: usize,
    /// Fraction solved among them.
    pub success: f64,
    /// Plans run on certified problems.
    pub certified_plans: usize,
    /// Fraction solved among those.
    pub certified_success: f64,
}

/// Whether `r`'s problem is certified (`Some(true)` in `certified`).
pub fn on_certified(r: &PlanRecord, certified: &HashMap<(usize, usize), Option<bool>>) -> bool {
    matches!(certified.get(&(r.workspace, r.scenario)), Some(Some(true)))
}

/// Per planner, in first-appearance order; `None` when no record's problem
/// has a certificates file (the set was never certified).
pub fn certified_success(
    records: &[PlanRecord],
    certified: &HashMap<(usize, usize), Option<bool>>,
) -> Option<Vec<CertifiedSuccess>> {
    let any = records
        .iter()
        .any(|r| matches!(certified.get(&(r.workspace, r.scenario)), Some(Some(_))));
    if !any {
        return None;
    }
    let rate = |n: usize, k: usize| if n == 0 { 0.0 } else { k as f64 / n as f64 };
    Some(
        super::planner_names(records)
            .into_iter()
            .map(|name| {
                let mine: Vec<&PlanRecord> = records.iter().filter(|r| r.planner == name).collect();
                let cert: Vec<&PlanRecord> = mine
                    .iter()
                    .copied()
                    .filter(|r| on_certified(r, certified))
                    .collect();
                CertifiedSuccess {
                    planner: name.to_string(),
                    plans: mine.len(),
                    success: rate(mine.len(), mine.iter().filter(|r| r.solved).count()),
                    certified_plans: cert.len(),
                    certified_success: rate(cert.len(), cert.iter().filter(|r| r.solved).count()),
                }
            })
            .collect(),
    )
}

/// The rows as a Markdown table.
pub fn certified_table(rows: &[CertifiedSuccess]) -> String {
    let header = [
        "planner",
        "plans",
        "success",
        "plans on certified problems",
        "success on certified problems",
    ];
    super::markdown(
        &header,
        rows.iter().map(|r| {
            vec![
                r.planner.clone(),
                r.plans.to_string(),
                format!("{:.2}%", 100.0 * r.success),
                r.certified_plans.to_string(),
                format!("{:.2}%", 100.0 * r.certified_success),
            ]
        }),
    )
}

/// What `evaluate` and `bench` print after their summary table when the set
/// has certificates: success over all and over certified problems, then
/// every planner paired with uniform BiRRT\* ([`super::paired`]). Empty for
/// a set that was never certified.
pub fn certified_report(
    records: &[PlanRecord],
    certified: &HashMap<(usize, usize), Option<bool>>,
) -> String {
    let mut s = String::new();
    if let Some(rows) = certified_success(records, certified) {
        s.push_str("Success over all problems and over the certified ones (`silrrt certify`):\n\n");
        s.push_str(&certified_table(&rows));
        s.push('\n');
    }
    if let Some(rows) = super::paired::paired_with_baseline(records, certified) {
        s.push_str("Against uniform BiRRT* on the same certified problems and seeds:\n\n");
        s.push_str(&super::paired::paired_table(&rows));
        s.push('\n');
        let on: Vec<&PlanRecord> = records
            .iter()
            .filter(|r| on_certified(r, certified))
            .collect();
        s.push_str(
            "Success within a wall-clock budget, certified problems (first solution; a plan \
             stopped by its sample cap is a failure at every budget):\n\n",
        );
        s.push_str(&super::budget::time_budget_table(&on));
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(planner: &str, workspace: usize, scenario: usize, solved: bool) -> PlanRecord {
        crate::test_record(planner, (workspace, scenario, 0), solved, 1)
    }

    #[test]
    fn uncertified_problems_count_in_all_but_not_in_certified() {
        let records = vec![
            rec("a", 0, 0, true),
            rec("a", 0, 1, false),
            rec("a", 1, 0, false),
            rec("b", 0, 0, false),
            rec("b", 0, 1, false),
            rec("b", 1, 0, false),
        ];
        let mut cert = HashMap::new();
        cert.insert((0, 0), Some(true));
        cert.insert((0, 1), Some(false));
        cert.insert((1, 0), Some(true));
        let rows = certified_success(&records, &cert).unwrap();
        assert_eq!(rows[0].planner, "a");
        assert_eq!((rows[0].plans, rows[0].certified_plans), (3, 2));
        assert!((rows[0].success - 1.0 / 3.0).abs() < 1e-12);
        assert!((rows[0].certified_success - 0.5).abs() < 1e-12);
        assert_eq!(rows[1].certified_success, 0.0);
        let table = certified_table(&rows);
        assert!(table.contains("| a | 3 | 33.33% | 2 | 50.00% |"), "{table}");
    }

    #[test]
    fn a_set_without_certificates_reports_nothing() {
        let records = vec![rec("a", 0, 0, true)];
        let mut cert = HashMap::new();
        cert.insert((0, 0), None);
        assert!(certified_success(&records, &cert).is_none());
        assert!(certified_success(&records, &HashMap::new()).is_none());
    }
}

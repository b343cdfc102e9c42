//! The benchmark on the clock: every planner under the same wall-clock
//! limit and no sample cap (OMPL's `time_limit`), judged by how soon it
//! finds a path. [`clock_table`] gives each planner's success within
//! [`TIME_BUDGETS_MS`](super::budget::TIME_BUDGETS_MS) and its median time
//! to the first solution; [`versus_table`] compares each planner with a
//! reference one (uniform RRT-Connect) problem by problem, on the problems
//! the reference solves.

use super::PlanRecord;
use super::budget::{TIME_BUDGETS_MS, time_success};
use std::collections::BTreeMap;

/// The median of `times`, where an unsolved plan counts as infinitely long
/// (`f64::INFINITY`): infinite when half or more of them are.
pub fn median_time(times: &mut [f64]) -> f64 {
    if times.is_empty() {
        return f64::INFINITY;
    }
    times.sort_by(f64::total_cmp);
    let n = times.len();
    if n % 2 == 1 {
        times[n / 2]
    } else {
        0.5 * (times[n / 2 - 1] + times[n / 2])
    }
}

/// A plan's time to its first solution, infinite when it found none.
pub(crate) fn first_solution_ms(r: &PlanRecord) -> f64 {
    if r.solved {
        r.progress.first().map_or(r.time_ms, |&(ms, _)| ms)
    } else {
        f64::INFINITY
    }
}

/// Formats a time in ms for a table: `∞` for infinite, three significant
/// digits otherwise.
pub(crate) fn ms(t: f64) -> String {
    if t.is_infinite() {
        "∞".into()
    } else if t >= 10.0 {
        format!("{t:.1}")
    } else if t >= 1.0 {
        format!("{t:.2}")
    } else {
        format!("{t:.3}")
    }
}

/// Per planner: plans, solved, success within each budget, and the median
/// time to the first solution (unsolved plans count as infinitely long).
pub fn clock_table(records: &[PlanRecord]) -> String {
    let refs: Vec<&PlanRecord> = records.iter().collect();
    let budgets: Vec<String> = TIME_BUDGETS_MS
        .iter()
        .map(|b| format!("≤ {b} ms"))
        .collect();
    let mut header = vec!["planner", "plans", "solved"];
    header.extend(budgets.iter().map(String::as_str));
    header.push("median time to first solution (ms)");
    super::markdown(
        &header,
        super::planner_names(records).into_iter().map(|name| {
            let mine: Vec<&PlanRecord> = records.iter().filter(|r| r.planner == name).collect();
            let solved = mine.iter().filter(|r| r.solved).count();
            let mut row = vec![
                name.to_string(),
                mine.len().to_string(),
                format!("{:.1}%", 100.0 * solved as f64 / mine.len().max(1) as f64),
            ];
            row.extend(
                time_success(&refs, name, &TIME_BUDGETS_MS)
                    .into_iter()
                    .map(|f| format!("{:.1}%", 100.0 * f)),
            );
            let mut t: Vec<f64> = mine.iter().map(|r| first_solution_ms(r)).collect();
            row.push(ms(median_time(&mut t)));
            row
        }),
    )
}

/// One problem's plans by one planner: the median over its seeds of the
/// time to the first solution, and of the samples drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProblemTime {
    /// Median time to the first solution, ms (infinite when half or more of
    /// the seeds failed).
    pub time_ms: f64,
    /// Median samples drawn.
    pub samples: f64,
    /// Whether every seed solved it.
    pub all_solved: bool,
}

/// Each problem's [`ProblemTime`] for `planner`, by (workspace, scenario).
pub fn problem_times(
    records: &[PlanRecord],
    planner: &str,
) -> BTreeMap<(usize, usize), ProblemTime> {
    let mut by: BTreeMap<(usize, usize), Vec<&PlanRecord>> = BTreeMap::new();
    for r in records.iter().filter(|r| r.planner == planner) {
        by.entry((r.workspace, r.scenario)).or_default().push(r);
    }
    by.into_iter()
        .map(|(k, runs)| {
            let mut t: Vec<f64> = runs.iter().map(|r| first_solution_ms(r)).collect();
            let mut s: Vec<f64> = runs.iter().map(|r| r.samples as f64).collect();
            let p = ProblemTime {
                time_ms: median_time(&mut t),
                samples: median_time(&mut s),
                all_solved: runs.iter().all(|r| r.solved),
            };
            (k, p)
        })
        .collect()
}

/// The per-problem comparison of one planner with the reference on a set
/// of problems.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Versus {
    /// Problems compared.
    pub problems: usize,
    /// The planner's median per-problem time over the reference's.
    pub ratio_of_medians: f64,
    /// The median of the per-problem time ratios.
    pub median_ratio: f64,
}

/// Compares `planner` with `reference` on the problems `keep` selects by the
/// reference's [`ProblemTime`] (only problems the reference solves in every
/// seed are offered). `None` when no problem is left.
pub fn versus(
    records: &[PlanRecord],
    planner: &str,
    reference: &str,
    keep: impl Fn(&ProblemTime) -> bool,
) -> Option<Versus> {
    let theirs = problem_times(records, reference);
    versus_times(&problem_times(records, planner), &theirs, keep)
}

/// [`versus`] on problem times already gathered: the planner's (`mine`)
/// and the reference's (`theirs`).
fn versus_times(
    mine: &BTreeMap<(usize, usize), ProblemTime>,
    theirs: &BTreeMap<(usize, usize), ProblemTime>,
    keep: impl Fn(&ProblemTime) -> bool,
) -> Option<Versus> {
    let pairs: Vec<(f64, f64)> = theirs
        .iter()
        .filter(|(_, r)| r.all_solved && keep(r))
        .filter_map(|(k, r)| mine.get(k).map(|m| (m.time_ms, r.time_ms)))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let mut a: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let mut b: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    // A problem the reference solves in no time at all is compared at the
    // clock's resolution.
    let mut r: Vec<f64> = pairs.iter().map(|&(m, t)| m / t.max(1e-6)).collect();
    Some(Versus {
        problems: pairs.len(),
        ratio_of_medians: median_time(&mut a) / median_time(&mut b).max(1e-6),
        median_ratio: median_time(&mut r),
    })
}

/// The samples above which a problem counts as hard for the reference:
/// the "where RRT-Connect needs more than 1000 samples".
pub const HARD_FOR_REFERENCE_SAMPLES: f64 = 1000.0;

/// Every other planner against `reference`, on the problems it solves in
/// every seed, and on those of them where it needs more than
/// [`HARD_FOR_REFERENCE_SAMPLES`] samples (its median over seeds).
pub fn versus_table(records: &[PlanRecord], reference: &str) -> String {
    let cell = |v: Option<Versus>| match v {
        Some(v) => format!(
            "{} | {}× | {}×",
            v.problems,
            ratio(v.ratio_of_medians),
            ratio(v.median_ratio)
        ),
        None => "0 | – | –".into(),
    };
    let mut s = format!(
        "Against {reference}, on the problems it solves in every seed (time: each problem's median \
         over seeds, unsolved counting as infinite):\n\n| planner | problems | ratio of median \
         times | median of ratios | problems where {reference} needs > {} samples | ratio of \
         median times | median of ratios |\n|---|---|---|---|---|---|---|\n",
        HARD_FOR_REFERENCE_SAMPLES
    );
    let theirs = problem_times(records, reference);
    for name in super::planner_names(records) {
        if name == reference {
            continue;
        }
        let mine = problem_times(records, name);
        let all = versus_times(&mine, &theirs, |_| true);
        let hard = versus_times(&mine, &theirs, |p| p.samples > HARD_FOR_REFERENCE_SAMPLES);
        s.push_str(&format!("| {name} | {} | {} |\n", cell(all), cell(hard)));
    }
    s
}

fn ratio(x: f64) -> String {
    if x.is_infinite() {
        "∞".into()
    } else {
        format!("{x:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(
        planner: &str,
        problem: usize,
        seed: u64,
        ms: Option<f64>,
        samples: usize,
    ) -> PlanRecord {
        let mut r = crate::test_record(planner, (problem, 0, seed), ms.is_some(), samples);
        r.time_ms = ms.unwrap_or(100.0);
        r
    }

    #[test]
    fn medians_count_failures_as_infinite() {
        assert_eq!(median_time(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median_time(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(
            median_time(&mut [1.0, f64::INFINITY, f64::INFINITY]),
            f64::INFINITY
        );
        assert_eq!(median_time(&mut [1.0, 2.0, f64::INFINITY]), 2.0);
        assert_eq!(median_time(&mut []), f64::INFINITY);
    }

    #[test]
    fn the_first_solution_is_timed_by_its_progress_entry() {
        let mut r = rec("p", 0, 0, Some(9.0), 10);
        r.progress = vec![(2.0, 5.0), (8.0, 4.0)];
        assert_eq!(first_solution_ms(&r), 2.0);
        assert_eq!(first_solution_ms(&rec("p", 0, 0, None, 10)), f64::INFINITY);
    }

    #[test]
    fn the_clock_table_reports_budgets_and_the_median() {
        let recs = vec![
            rec("p", 0, 0, Some(0.5), 1),
            rec("p", 1, 0, Some(20.0), 1),
            rec("p", 2, 0, None, 1),
            rec("p", 3, 0, Some(2.0), 1),
        ];
        let t = clock_table(&recs);
        assert!(
            t.contains("| p | 4 | 75.0% | 25.0% | 50.0% | 50.0% | 75.0% | 75.0% | 11.0 |"),
            "{t}"
        );
    }

    #[test]
    fn versus_compares_problem_medians_on_the_references_solved_problems() {
        let mut recs = Vec::new();
        // Problem 0: easy for the reference (1 ms), twice as slow for p.
        // Problem 1: hard for the reference (2000 samples, 10 ms), p takes
        // 2 ms. Problem 2: the reference fails one seed, so it is left out.
        for seed in 0..3 {
            recs.push(rec("ref", 0, seed, Some(1.0), 50));
            recs.push(rec("p", 0, seed, Some(2.0), 20));
            recs.push(rec("ref", 1, seed, Some(10.0), 2000));
            recs.push(rec("p", 1, seed, Some(2.0), 100));
            recs.push(rec("ref", 2, seed, (seed > 0).then_some(1.0), 50));
            recs.push(rec("p", 2, seed, None, 100));
        }
        let all = versus(&recs, "p", "ref", |_| true).unwrap();
        assert_eq!(all.problems, 2);
        assert!((all.ratio_of_medians - 2.0 / 5.5).abs() < 1e-12, "{all:?}");
        assert!(
            (all.median_ratio - 0.5 * (2.0 + 0.2)).abs() < 1e-12,
            "{all:?}"
        );
        let hard = versus(&recs, "p", "ref", |p| p.samples > 1000.0).unwrap();
        assert_eq!(hard.problems, 1);
        assert!((hard.ratio_of_medians - 0.2).abs() < 1e-12);
        assert!(versus(&recs, "p", "ref", |p| p.samples > 1e6).is_none());
        let t = versus_table(&recs, "ref");
        assert!(
            t.contains("| p | 2 | 0.36× | 1.10× | 1 | 0.20× | 0.20× |"),
            "{t}"
        );
        assert!(!t.contains("| ref |"), "{t}");
    }
}

//! A learned planner against uniform BiRRT\* on the same problems and seeds:
//! the share of BiRRT\*'s failures it removes, both planners' median samples
//! and median time to the first solution on the plans both solve, and the
//! median times again where BiRRT\* needed more than
//! [`SLOW_BASELINE_SAMPLES`], the problems where samples are dear. These are issue-level targets of the
//! learned sampler (docs/experiments/hard-sets.md), so `evaluate` and
//! `bench` print them beside the success tables.

use super::{PlanRecord, Stats};
use std::collections::HashMap;

/// The planner every other one is paired with.
pub const BASELINE: &str = "birrt-star";

/// A plan the baseline solves with more samples than this is a slow one:
/// where a learned sampler's fewer samples should buy time.
pub const SLOW_BASELINE_SAMPLES: usize = 100;

/// One planner paired with [`BASELINE`] over the certified problems.
#[derive(Clone, Debug, PartialEq)]
pub struct Paired {
    /// The planner.
    pub planner: String,
    /// Plans (problem × seed) both ran on certified problems.
    pub plans: usize,
    /// Of them, the baseline's failures ...
    pub baseline_failures: usize,
    /// ... and this planner's.
    pub failures: usize,
    /// Plans both solved.
    pub both_solved: usize,
    /// This planner's median samples on those.
    pub median_samples: f64,
    /// The baseline's median samples on those.
    pub baseline_median_samples: f64,
    /// This planner's median time to its first solution on those, ms.
    pub median_time_ms: f64,
    /// The baseline's.
    pub baseline_median_time_ms: f64,
    /// Plans both solved where the baseline needed more than
    /// [`SLOW_BASELINE_SAMPLES`].
    pub slow_plans: usize,
    /// This planner's median time on those, ms.
    pub slow_median_time_ms: f64,
    /// The baseline's.
    pub slow_baseline_median_time_ms: f64,
}

impl Paired {
    /// The share of the baseline's failures this planner removes,
    /// `1 − failures / baseline_failures` (negative when it fails more;
    /// `None` when the baseline never fails).
    pub fn failures_removed(&self) -> Option<f64> {
        (self.baseline_failures > 0)
            .then(|| 1.0 - self.failures as f64 / self.baseline_failures as f64)
    }
}

/// Every planner other than the baseline, paired with it on the plans whose
/// problem is certified (`Some(true)`); `None` without a baseline or without
/// certificates.
pub fn paired_with_baseline(
    records: &[PlanRecord],
    certified: &HashMap<(usize, usize), Option<bool>>,
) -> Option<Vec<Paired>> {
    let ok = |r: &PlanRecord| super::certified::on_certified(r, certified);
    let key = |r: &PlanRecord| (r.workspace, r.scenario, r.seed);
    let base: HashMap<_, &PlanRecord> = records
        .iter()
        .filter(|r| r.planner == BASELINE && ok(r))
        .map(|r| (key(r), r))
        .collect();
    if base.is_empty() {
        return None;
    }
    let rows = super::planner_names(records)
        .into_iter()
        .filter(|&name| name != BASELINE)
        .map(|name| {
            let mut row = Paired {
                planner: name.to_string(),
                plans: 0,
                baseline_failures: 0,
                failures: 0,
                both_solved: 0,
                median_samples: f64::NAN,
                baseline_median_samples: f64::NAN,
                median_time_ms: f64::NAN,
                baseline_median_time_ms: f64::NAN,
                slow_plans: 0,
                slow_median_time_ms: f64::NAN,
                slow_baseline_median_time_ms: f64::NAN,
            };
            let (mut mine, mut theirs) = (Vec::new(), Vec::new());
            let (mut my_ms, mut their_ms) = (Vec::new(), Vec::new());
            let (mut my_slow_ms, mut their_slow_ms) = (Vec::new(), Vec::new());
            for r in records.iter().filter(|r| r.planner == name && ok(r)) {
                let Some(b) = base.get(&key(r)) else {
                    continue;
                };
                row.plans += 1;
                row.failures += !r.solved as usize;
                row.baseline_failures += !b.solved as usize;
                if r.solved && b.solved {
                    mine.push(r.samples as f64);
                    theirs.push(b.samples as f64);
                    my_ms.push(r.time_ms);
                    their_ms.push(b.time_ms);
                    if b.samples > SLOW_BASELINE_SAMPLES {
                        my_slow_ms.push(r.time_ms);
                        their_slow_ms.push(b.time_ms);
                    }
                }
            }
            row.both_solved = mine.len();
            if !mine.is_empty() {
                row.median_samples = Stats::of(&mine).median;
                row.baseline_median_samples = Stats::of(&theirs).median;
                row.median_time_ms = Stats::of(&my_ms).median;
                row.baseline_median_time_ms = Stats::of(&their_ms).median;
            }
            row.slow_plans = my_slow_ms.len();
            if !my_slow_ms.is_empty() {
                row.slow_median_time_ms = Stats::of(&my_slow_ms).median;
                row.slow_baseline_median_time_ms = Stats::of(&their_slow_ms).median;
            }
            row
        })
        .collect();
    Some(rows)
}

/// The rows as a Markdown table.
pub fn paired_table(rows: &[Paired]) -> String {
    let failures = format!("failures ({BASELINE} / it)");
    let removed = format!("{BASELINE}'s failures removed");
    let samples = format!("median samples (it / {BASELINE})");
    let ms = format!("median ms to first solution (it / {BASELINE})");
    let slow = format!("both solved, {BASELINE} > {SLOW_BASELINE_SAMPLES} samples");
    let slow_ms = format!("median ms on those (it / {BASELINE})");
    let header = [
        "planner",
        "plans",
        &failures,
        &removed,
        "both solved",
        &samples,
        &ms,
        &slow,
        &slow_ms,
    ];
    let pair = |a: f64, b: f64| {
        if a.is_nan() {
            "–".to_string()
        } else {
            format!("{a:.3} / {b:.3}")
        }
    };
    super::markdown(
        &header,
        rows.iter().map(|r| {
            vec![
                r.planner.clone(),
                r.plans.to_string(),
                format!("{} / {}", r.baseline_failures, r.failures),
                r.failures_removed()
                    .map_or("–".to_string(), |f| format!("{:.1}%", 100.0 * f)),
                r.both_solved.to_string(),
                format!("{} / {}", r.median_samples, r.baseline_median_samples),
                pair(r.median_time_ms, r.baseline_median_time_ms),
                r.slow_plans.to_string(),
                pair(r.slow_median_time_ms, r.slow_baseline_median_time_ms),
            ]
        }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record whose time is 0.01 ms per sample.
    fn rec(planner: &str, ws: usize, seed: u64, solved: bool, samples: usize) -> PlanRecord {
        let mut r = crate::test_record(planner, (ws, 0, seed), solved, samples);
        r.time_ms = samples as f64 * 0.01;
        r
    }

    #[test]
    fn failures_and_samples_are_compared_plan_by_plan_on_certified_problems() {
        let records = vec![
            // Problem 0: both solve, seeds 0, 1 and 2.
            rec("birrt-star", 0, 0, true, 100),
            rec("sil", 0, 0, true, 10),
            rec("birrt-star", 0, 1, true, 300),
            rec("sil", 0, 1, true, 30),
            rec("birrt-star", 0, 2, true, 200),
            rec("sil", 0, 2, true, 20),
            // Problem 1: BiRRT* fails twice, the learned planner once.
            rec("birrt-star", 1, 0, false, 500),
            rec("sil", 1, 0, true, 40),
            rec("birrt-star", 1, 1, false, 500),
            rec("sil", 1, 1, false, 500),
            // Problem 2 is not certified: left out.
            rec("birrt-star", 2, 0, false, 500),
            rec("sil", 2, 0, true, 1),
        ];
        let mut cert = HashMap::new();
        cert.insert((0, 0), Some(true));
        cert.insert((1, 0), Some(true));
        cert.insert((2, 0), Some(false));
        let rows = paired_with_baseline(&records, &cert).unwrap();
        assert_eq!(rows.len(), 1);
        let r = &rows[0];
        assert_eq!((r.plans, r.baseline_failures, r.failures), (5, 2, 1));
        assert_eq!(r.failures_removed(), Some(0.5));
        assert_eq!(r.both_solved, 3);
        assert_eq!((r.median_samples, r.baseline_median_samples), (20.0, 200.0));
        assert_eq!((r.median_time_ms, r.baseline_median_time_ms), (0.2, 2.0));
        // BiRRT* needed more than 100 samples on seeds 1 and 2 of problem 0.
        assert_eq!(r.slow_plans, 2);
        assert!((r.slow_median_time_ms - 0.2).abs() < 1e-12, "{r:?}");
        assert_eq!(r.slow_baseline_median_time_ms, 2.0);
        let t = paired_table(&rows);
        assert!(
            t.contains(
                "| sil | 5 | 2 / 1 | 50.0% | 3 | 20 / 200 | 0.200 / 2.000 | 2 | 0.200 / 2.000 |"
            ),
            "{t}"
        );
        // No certificates, or no baseline: no table.
        assert!(paired_with_baseline(&records, &HashMap::new()).is_none());
        assert!(paired_with_baseline(&records[1..2], &cert).is_none());
    }
}

//! Per-plan records as CSV: one header line, then one line per plan. Every
//! field is a number or a planner name (no commas or quotes), so the format
//! is plain comma-separated values that any tool reads.

use super::PlanRecord;

/// The header line.
pub const HEADER: &str = "planner,workspace,scenario,seed,solved,samples,cost,time_ms,collision_checks,nodes,encode_ms,decode_ms,decodes,reused_draws,correct,progress";

/// The records as CSV text (header included).
pub fn to_csv(records: &[PlanRecord]) -> String {
    let mut s = String::with_capacity(64 * (records.len() + 1));
    s.push_str(HEADER);
    s.push('\n');
    for r in records {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.planner,
            r.workspace,
            r.scenario,
            r.seed,
            r.solved as u8,
            r.samples,
            r.cost,
            r.time_ms,
            r.collision_checks,
            r.nodes,
            r.encode_ms,
            r.decode_ms,
            r.decodes,
            r.reused_draws,
            match r.correct {
                Some(true) => "1",
                Some(false) => "0",
                None => "",
            },
            r.progress
                .iter()
                .map(|(ms, cost)| format!("{ms}:{cost}"))
                .collect::<Vec<_>>()
                .join("|")
        ));
    }
    s
}

fn parse_line(line: &str) -> Option<PlanRecord> {
    let f: Vec<&str> = line.trim().split(',').collect();
    // Files written before the last three columns have 13 to 15.
    if !(13..=16).contains(&f.len()) || f[0].is_empty() {
        return None;
    }
    Some(PlanRecord {
        planner: f[0].to_string(),
        workspace: f[1].parse().ok()?,
        scenario: f[2].parse().ok()?,
        seed: f[3].parse().ok()?,
        solved: match f[4] {
            "1" => true,
            "0" => false,
            _ => return None,
        },
        samples: f[5].parse().ok()?,
        cost: f[6].parse().ok()?,
        time_ms: f[7].parse().ok()?,
        collision_checks: f[8].parse().ok()?,
        nodes: f[9].parse().ok()?,
        encode_ms: f[10].parse().ok()?,
        decode_ms: f[11].parse().ok()?,
        decodes: f[12].parse().ok()?,
        reused_draws: match f.get(13) {
            Some(v) => v.parse().ok()?,
            None => 0,
        },
        correct: match f.get(14).copied() {
            Some("1") => Some(true),
            Some("0") => Some(false),
            Some("") | None => None,
            Some(_) => return None,
        },
        progress: match f.get(15).copied() {
            None | Some("") => Vec::new(),
            Some(text) => text
                .split('|')
                .map(|p| {
                    let (ms, cost) = p.split_once(':')?;
                    Some((ms.parse().ok()?, cost.parse().ok()?))
                })
                .collect::<Option<Vec<_>>>()?,
        },
    })
}

/// Parses CSV text written by [`to_csv`]. Returns the records and the number
/// of lines that did not parse (a file cut short by a kill ends in one).
pub fn from_csv(text: &str) -> (Vec<PlanRecord>, usize) {
    let mut bad = 0;
    let mut out = Vec::new();
    for line in text
        .lines()
        .skip_while(|l| l.trim() == HEADER)
        .filter(|l| !l.trim().is_empty())
    {
        match parse_line(line) {
            Some(r) => out.push(r),
            None => bad += 1,
        }
    }
    (out, bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(planner: &str, solved: bool) -> PlanRecord {
        PlanRecord {
            planner: planner.into(),
            workspace: 3,
            scenario: 1,
            seed: 2,
            solved,
            samples: 17,
            cost: if solved { 12.5 } else { f64::NAN },
            time_ms: 0.25,
            collision_checks: 99,
            nodes: 20,
            encode_ms: 0.0,
            decode_ms: 0.0,
            decodes: 4,
            reused_draws: 3,
            correct: solved.then_some(true),
            progress: if solved {
                vec![(0.1, 14.0), (0.25, 12.5)]
            } else {
                Vec::new()
            },
        }
    }

    #[test]
    fn round_trips_and_skips_a_cut_line() {
        let records = vec![rec("rrt-star", true), rec("sil-rrt-star", false)];
        let mut text = to_csv(&records);
        let (back, bad) = from_csv(&text);
        assert_eq!(bad, 0);
        assert_eq!(back.len(), 2);
        assert_eq!(back[0], records[0]);
        assert!(back[1].cost.is_nan() && !back[1].solved);
        text.push_str("rrt-star,4,0,0,1,1");
        let (back, bad) = from_csv(&text);
        assert_eq!((back.len(), bad), (2, 1));
    }

    #[test]
    fn a_line_from_before_the_reused_column_reads_as_none_reused() {
        let old = "rrt-star,3,1,2,1,17,12.5,0.25,99,20,0,0,4";
        let (back, bad) = from_csv(old);
        assert_eq!(bad, 0);
        assert_eq!(back[0].decodes, 4);
        assert_eq!(back[0].reused_draws, 0);
        assert_eq!(back[0].correct, None);
        let before_correct = "rrt-star,3,1,2,1,17,12.5,0.25,99,20,0,0,4,3";
        assert_eq!(from_csv(before_correct).0[0].correct, None);
        let audited_false = "rrt-star,3,1,2,1,17,12.5,0.25,99,20,0,0,4,3,0";
        assert_eq!(from_csv(audited_false).0[0].correct, Some(false));
        assert_eq!(
            from_csv("rrt-star,3,1,2,1,17,12.5,0.25,99,20,0,0,4,3,x").1,
            1
        );
        assert!(from_csv(before_correct).0[0].progress.is_empty());
        let bad_progress = "rrt-star,3,1,2,1,17,12.5,0.25,99,20,0,0,4,3,1,0.1:x";
        assert_eq!(from_csv(bad_progress).1, 1);
    }
}

//! The benchmark in OMPL's log format, so that silrrt's runs open in
//! Planner Arena next to anyone else's: `ompl_benchmark_statistics.py`
//! (OMPL's `scripts/`, or `/usr/bin/ompl_benchmark_statistics` from Debian's
//! `ompl-demos`) turns a log into its SQLite database.
//!
//! The grammar is the one that script reads (docs/benchmark.md shows a log):
//! a header (library and version, experiment name and properties, host,
//! date, the setup and CPU as `<<<|`…`|>>>` blocks, seed, limits, run count,
//! total time, enum types), then per planner its name, its common
//! properties, the typed names of the per-run properties, and one line per
//! run of values each followed by `; `, an empty value standing for NULL.
//! With progress (`bench --anytime`), a planner's runs are followed by the
//! progress properties (`time REAL`, `best cost REAL`) and one line per run
//! of `time,cost,;` samples, each run's cost over time. A planner's block
//! ends with `.`.

use super::PlanRecord;
use std::fmt::Write;

/// The experiment a log describes (one environment's problem set).
#[derive(Clone, Debug)]
pub struct OmplExperiment {
    /// One word (the script keeps the last word of the line), e.g.
    /// `silrrt-2d-test`.
    pub name: String,
    /// The library's version, written as `silrrt version X`.
    pub version: String,
    /// Experiment properties as (name, SQL type, value); names one word.
    pub properties: Vec<(String, String, String)>,
    /// The machine's name.
    pub hostname: String,
    /// When the benchmark started, in words.
    pub date: String,
    /// What was run: the command, the set, the rules (several lines).
    pub setup: String,
    /// The CPU, in words.
    pub cpuinfo: String,
    /// The first seed; a planner's runs use this seed and the next ones.
    pub seed: u64,
    /// Wall seconds spent on this experiment.
    pub total_time_s: f64,
    /// Each run's time limit in seconds (0: none, the runs are capped by
    /// samples).
    pub time_limit_s: f64,
}

/// One planner's runs.
#[derive(Clone, Debug)]
pub struct OmplPlanner<'a> {
    /// The registry's name.
    pub name: String,
    /// Its settings as (name, value), written as common properties.
    pub settings: Vec<(String, String)>,
    /// Its runs.
    pub runs: Vec<&'a PlanRecord>,
    /// Whether to write the runs' cost over time (anytime runs).
    pub progress: bool,
}

/// The per-run properties, with their SQL types, in the order their values
/// are written.
pub const RUN_PROPERTIES: [(&str, &str); 10] = [
    ("time", "REAL"),
    ("solved", "BOOLEAN"),
    ("solution length", "REAL"),
    ("samples", "INTEGER"),
    ("collision checks", "INTEGER"),
    ("graph states", "INTEGER"),
    ("correct solution", "BOOLEAN"),
    ("workspace", "INTEGER"),
    ("scenario", "INTEGER"),
    ("seed", "INTEGER"),
];

/// A value of a run, or nothing (NULL) when it is not a finite number.
fn real(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

fn run_values(r: &PlanRecord) -> [String; 10] {
    [
        real(r.time_ms / 1e3),
        (r.solved as u8).to_string(),
        if r.solved {
            real(r.cost)
        } else {
            String::new()
        },
        r.samples.to_string(),
        r.collision_checks.to_string(),
        r.nodes.to_string(),
        r.correct
            .map_or_else(String::new, |c| (c as u8).to_string()),
        r.workspace.to_string(),
        r.scenario.to_string(),
        r.seed.to_string(),
    ]
}

/// Text on one line: a multi-line value would break the grammar.
fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

/// The log of one experiment.
pub fn ompl_log(exp: &OmplExperiment, planners: &[OmplPlanner]) -> String {
    let mut s = String::new();
    let word = |w: &str| w.split_whitespace().collect::<Vec<_>>().join("_");
    // Writing to a String cannot fail.
    let _ = writeln!(s, "silrrt version {}", word(&exp.version));
    let _ = writeln!(s, "Experiment {}", word(&exp.name));
    let _ = writeln!(s, "{} experiment properties", exp.properties.len());
    for (name, ty, value) in &exp.properties {
        let _ = writeln!(s, "{} {} = {}", word(name), word(ty), one_line(value));
    }
    let _ = writeln!(s, "Running on {}", word(&exp.hostname));
    let _ = writeln!(s, "Starting at {}", one_line(&exp.date));
    let block = |s: &mut String, text: &str| {
        s.push_str("<<<|\n");
        for line in text.lines() {
            // A line starting with the end marker would end the block early.
            let line = if line.starts_with("|>>>") {
                " |>>>"
            } else {
                line
            };
            s.push_str(line);
            s.push('\n');
        }
        s.push_str("|>>>\n");
    };
    block(&mut s, &exp.setup);
    block(&mut s, &exp.cpuinfo);
    let _ = writeln!(s, "{} is the random seed", exp.seed);
    // Samples or time bound a run, never memory.
    let _ = writeln!(s, "{} seconds per run", exp.time_limit_s);
    let _ = writeln!(s, "0 MB per run");
    let runs = planners.iter().map(|p| p.runs.len()).max().unwrap_or(0);
    let _ = writeln!(s, "{runs} runs per planner");
    let _ = writeln!(s, "{} seconds spent to collect the data", exp.total_time_s);
    let _ = writeln!(s, "0 enum types");
    let _ = writeln!(s, "{} planners", planners.len());
    for p in planners {
        let _ = writeln!(s, "{}", word(&p.name));
        let _ = writeln!(s, "{} common properties", p.settings.len());
        for (k, v) in &p.settings {
            let _ = writeln!(s, "{} = {}", one_line(k), one_line(v));
        }
        let _ = writeln!(s, "{} properties for each run", RUN_PROPERTIES.len());
        for (name, ty) in RUN_PROPERTIES {
            let _ = writeln!(s, "{name} {ty}");
        }
        let _ = writeln!(s, "{} runs", p.runs.len());
        for r in &p.runs {
            for v in run_values(r) {
                s.push_str(&v);
                s.push_str("; ");
            }
            s.push('\n');
        }
        if p.progress {
            // Seconds, as the runs' `time`.
            let _ = writeln!(
                s,
                "2 progress properties for each run\ntime REAL\nbest cost REAL"
            );
            let _ = writeln!(s, "{} runs", p.runs.len());
            for r in &p.runs {
                for (ms, cost) in &r.progress {
                    let _ = write!(s, "{},{},;", real(ms / 1e3), real(*cost));
                }
                s.push('\n');
            }
        }
        s.push_str(".\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn experiment() -> OmplExperiment {
        OmplExperiment {
            name: "silrrt-2d-test".into(),
            version: "0.1.0".into(),
            properties: vec![("problems".into(), "INTEGER".into(), "2".into())],
            hostname: "box".into(),
            date: "Wed, 16 Dec 2026 16:00:00 GMT".into(),
            setup: "silrrt bench --env 2d\n|>>> not an end".into(),
            cpuinfo: "2 cores".into(),
            seed: 0,
            total_time_s: 1.5,
            time_limit_s: 0.0,
        }
    }

    #[test]
    fn a_log_follows_the_grammar_line_by_line() {
        let solved = crate::test_record("birrt-star", (0, 1, 2), true, 7);
        let mut failed = crate::test_record("birrt-star", (1, 0, 0), false, 500);
        failed.cost = f64::NAN;
        failed.correct = None;
        let planners = [OmplPlanner {
            name: "birrt-star".into(),
            settings: vec![("max samples INTEGER".into(), "500".into())],
            runs: vec![&solved, &failed],
            progress: false,
        }];
        let log = ompl_log(&experiment(), &planners);
        let lines: Vec<&str> = log.lines().collect();
        assert_eq!(lines[0], "silrrt version 0.1.0");
        assert_eq!(lines[1], "Experiment silrrt-2d-test");
        assert_eq!(lines[2], "1 experiment properties");
        assert_eq!(lines[3], "problems INTEGER = 2");
        assert_eq!(lines[4], "Running on box");
        assert!(lines[5].starts_with("Starting at "));
        // The setup block cannot be closed by its own text.
        assert_eq!(
            &lines[6..10],
            ["<<<|", "silrrt bench --env 2d", " |>>>", "|>>>"]
        );
        assert_eq!(lines.iter().filter(|l| **l == "|>>>").count(), 2);
        assert!(log.contains("\n2 runs per planner\n1.5 seconds spent to collect the data\n0 enum types\n1 planners\nbirrt-star\n1 common properties\nmax samples INTEGER = 500\n10 properties for each run\ntime REAL\n"));
        let runs_at = lines.iter().position(|l| *l == "2 runs").unwrap();
        let first: Vec<&str> = lines[runs_at + 1].split("; ").collect();
        // Ten values, each followed by "; " (the script drops what follows the last).
        assert_eq!(first.len(), 11);
        assert_eq!(first[..7], ["0.0001", "1", "1", "7", "1", "2", "1"]);
        let second: Vec<&str> = lines[runs_at + 2].split("; ").collect();
        // Unsolved: no length and no verdict (NULL).
        assert_eq!(second[..7], ["0.0001", "0", "", "500", "1", "2", ""]);
        assert_eq!(lines[runs_at + 3], ".");
        assert_eq!(lines.len(), runs_at + 4);
    }

    #[test]
    fn anytime_runs_add_their_cost_over_time() {
        let mut solved = crate::test_record("birrt-star", (0, 1, 2), true, 7);
        solved.progress = vec![(0.5, 30.0), (2.0, 25.5)];
        let mut failed = crate::test_record("birrt-star", (1, 0, 0), false, 500);
        failed.progress.clear();
        let planners = [OmplPlanner {
            name: "birrt-star".into(),
            settings: Vec::new(),
            runs: vec![&solved, &failed],
            progress: true,
        }];
        let log = ompl_log(&experiment(), &planners);
        let tail = &log[log.find("2 progress properties").unwrap()..];
        // Seconds, each sample `time,cost,` and `;`; an unsolved run has none.
        assert_eq!(
            tail,
            "2 progress properties for each run\ntime REAL\nbest cost REAL\n2 runs\n0.0005,30,;0.002,25.5,;\n\n.\n"
        );
    }
}

//! The loss log of `train` and `wsil`: every iteration's losses kept in
//! `<out>/losses.csv`, and drawn at the end as `<out>/losses.png` or `.svg`.
//!
//! Each row is appended as its iteration ends, so a killed run keeps every
//! row it finished. A resumed run continues from its checkpoint: its first
//! row drops the rows from that iteration on (the run redoes them), in one
//! atomic rewrite of the file. A row cut short by a kill is skipped when
//! the file is read back.

use super::figures;
use anyhow::{Context, Result};
use silrrt::render::Format;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Iterations averaged by the curves' running mean.
const WINDOW: usize = 100;

/// Losses by iteration, with their names.
pub struct LossLog {
    path: PathBuf,
    names: [&'static str; 2],
    rows: Vec<(usize, [f64; 2])>,
    /// The file rows are appended to, once the first row has rewritten it.
    append: Option<std::fs::File>,
}

impl LossLog {
    /// The log of the run writing into `out`; a resumed run continues the
    /// rows that are already there.
    pub fn open(out: &Path, names: [&'static str; 2]) -> Self {
        let path = out.join("losses.csv");
        let rows = std::fs::read_to_string(&path)
            .map(|text| parse(&text))
            .unwrap_or_default();
        LossLog {
            path,
            names,
            rows,
            append: None,
        }
    }

    /// Records iteration `it`'s losses. The first call drops rows from `it`
    /// on (a resumed run redoes the iterations after its checkpoint).
    pub fn push(&mut self, it: usize, losses: [f64; 2]) -> Result<()> {
        if self.append.is_none() {
            self.rows.retain(|(i, _)| *i < it);
            self.save()?;
            let file = std::fs::OpenOptions::new()
                .append(true)
                .open(&self.path)
                .with_context(|| format!("opening {}", self.path.display()))?;
            self.append = Some(file);
        }
        self.rows.push((it, losses));
        let line = format!("{it},{},{}\n", losses[0], losses[1]);
        if let Some(f) = &mut self.append {
            f.write_all(line.as_bytes())
                .with_context(|| format!("writing {}", self.path.display()))?;
        }
        Ok(())
    }

    fn save(&self) -> Result<()> {
        let mut text = format!("iteration,{},{}\n", self.names[0], self.names[1]);
        for (i, [a, b]) in &self.rows {
            text.push_str(&format!("{i},{a},{b}\n"));
        }
        silrrt::io::write_atomic(&self.path, text.as_bytes())
            .with_context(|| format!("writing {}", self.path.display()))
    }

    /// Writes the CSV and the figure (`losses.<format>`); returns the figure's path.
    pub fn finish(&self, titles: [&str; 2], format: Format) -> Result<PathBuf> {
        self.save()?;
        let panels = (0..2)
            .map(|k| {
                let points: Vec<(f64, f64)> = self
                    .rows
                    .iter()
                    .map(|(i, l)| (*i as f64, l[k]))
                    .filter(|p| p.1.is_finite())
                    .collect();
                figures::loss_panel(titles[k], &points, WINDOW)
            })
            .collect();
        let dir = self.path.parent().unwrap_or(Path::new("."));
        figures::write(&figures::loss_chart(panels), dir, "losses", format)
    }
}

/// The rows of a log's text: whole lines only (a kill can cut the last).
fn parse(text: &str) -> Vec<(usize, [f64; 2])> {
    text.split_inclusive('\n')
        .skip(1)
        .filter_map(|line| line.strip_suffix('\n'))
        .filter_map(|line| {
            let mut f = line.split(',');
            let i = f.next()?.parse().ok()?;
            let a = f.next()?.parse().ok()?;
            let b = f.next()?.parse().ok()?;
            Some((i, [a, b]))
        })
        .collect()
}

/// `--figure-format` of the trainers.
#[derive(clap::Args, Debug)]
pub struct CurveArgs {
    /// Format of the loss curves written at the end (`losses.png` or `.svg`
    /// in --out, beside `losses.csv`).
    #[arg(long, value_parser = super::args::named::<Format>(), default_value = "png")]
    pub figure_format: Format,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_resumed_log_keeps_the_rows_before_its_first_new_iteration() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = LossLog::open(dir.path(), ["nll", "mse"]);
        for it in 1..=250 {
            log.push(it, [it as f64, 0.5]).unwrap();
        }
        drop(log);
        // Killed here, in the middle of a row: every finished row is on disk.
        let csv = dir.path().join("losses.csv");
        let mut f = std::fs::OpenOptions::new().append(true).open(&csv).unwrap();
        f.write_all(b"251,0.1,0.").unwrap();
        let again = LossLog::open(dir.path(), ["nll", "mse"]);
        assert_eq!(again.rows.len(), 250);
        let mut again = again;
        again.push(151, [-1.0, 0.25]).unwrap();
        assert_eq!(again.rows.len(), 151);
        assert_eq!(again.rows[149], (150, [150.0, 0.5]));
        assert_eq!(again.rows[150], (151, [-1.0, 0.25]));
        let fig = again
            .finish(["Sampler NLL", "Estimator MSE"], Format::Svg)
            .unwrap();
        assert_eq!(fig, dir.path().join("losses.svg"));
        let svg = std::fs::read_to_string(&fig).unwrap();
        assert!(svg.contains("Sampler NLL") && svg.contains("Iteration"));
        let csv = std::fs::read_to_string(dir.path().join("losses.csv")).unwrap();
        assert_eq!(csv.lines().count(), 152);
        assert!(csv.starts_with("iteration,nll,mse\n1,1,0.5\n"));
    }
}

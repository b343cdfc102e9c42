//! Argument pieces shared by the commands: the value parser for the
//! library's named enums, the Rerun options, and the terminal progress bar
//! the library reports through. The plan request's own flags are derived on
//! [`silrrt::planner::PlanRequest`].

use silrrt::record::Sink;
use std::path::PathBuf;

/// The value parser of a named enum (`--env 2d`): the core's, so that the
/// plan request and the commands parse names the same way.
pub use silrrt::named::parser as named;

/// The `--record FILE.rrd` / `--connect [URL]` options, for any command
/// that can log to Rerun.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RerunArgs {
    /// Log to this Rerun file (`.rrd`).
    #[arg(long, value_name = "FILE.rrd")]
    pub record: Option<PathBuf>,
    /// Log to a running Rerun viewer (default address `rerun+http://127.0.0.1:9876/proxy`).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "")]
    pub connect: Option<String>,
}

impl RerunArgs {
    /// The chosen sink; `None` when neither option was given.
    pub fn sink(&self) -> Option<Sink> {
        if let Some(p) = &self.record {
            return Some(Sink::File(p.clone()));
        }
        self.connect
            .as_ref()
            .map(|u| Sink::Connect((!u.is_empty()).then(|| u.clone())))
    }
}

/// The library's progress, drawn as `indicatif` bars on stderr (hidden when
/// stderr is not a terminal).
pub struct TerminalProgress;

impl silrrt::progress::ProgressSink for TerminalProgress {
    fn begin(&self, what: &str, len: u64) -> Box<dyn silrrt::progress::ProgressTask> {
        Box::new(Bar(progress_bar(len, what)))
    }
}

struct Bar(indicatif::ProgressBar);

impl silrrt::progress::ProgressTask for Bar {
    fn advance(&self, n: u64) {
        self.0.inc(n);
    }
    fn set(&self, pos: u64, message: &str) {
        self.0.set_position(pos);
        self.0.set_message(message.to_string());
    }
    fn finish(&self) {
        self.0.finish();
    }
}

/// A progress bar of `len` units on stderr, labelled `what`.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    styled_bar(
        len,
        &format!("{what} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} (eta {{eta}})"),
    )
}

/// A progress bar for `len` training iterations, labelled `name`, with room
/// for the losses.
pub fn training_bar(len: usize, name: &str) -> indicatif::ProgressBar {
    styled_bar(
        len as u64,
        &format!("{name} [{{elapsed_precise}}] {{bar:30}} {{pos}}/{{len}} {{msg}} (eta {{eta}})"),
    )
}

/// A bar of `len` units drawn with an indicatif template (the default
/// style if the template does not parse).
fn styled_bar(len: u64, template: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use silrrt::generate::Env;

    #[derive(Parser, Debug)]
    struct Probe {
        #[arg(long, value_parser = named::<Env>(), default_value = "2d")]
        env: Env,
    }

    #[test]
    fn named_values_parse_and_bad_ones_list_the_choices() {
        assert_eq!(
            Probe::try_parse_from(["p", "--env", "rigid"]).unwrap().env,
            Env::Rigid
        );
        assert_eq!(Probe::try_parse_from(["p"]).unwrap().env, Env::TwoD);
        let e = Probe::try_parse_from(["p", "--env", "4d"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("4d") && e.contains("snake"), "{e}");
    }
}

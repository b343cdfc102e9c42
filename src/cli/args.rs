//! Argument pieces shared by the commands: value parsers for the library's
//! named enums, the Rerun options, and the terminal progress bar the
//! library reports through.

use clap::builder::{PossibleValue, TypedValueParser};
use silrrt::model::learned_sampler::DrawOptions;
use silrrt::named::Named;
use silrrt::planner::Fallback;
use silrrt::planner::sampler::DEFAULT_BRIDGE_SIGMA;
use silrrt::record::Sink;
use silrrt::registry::{PlanError, draw_options};
use std::marker::PhantomData;
use std::path::PathBuf;

/// Parses a library enum by its fixed names (`--env 2d`, `--planner
/// birrt-star`); `--help` lists the names.
#[derive(Clone)]
pub struct NamedParser<T>(PhantomData<T>);

/// The value parser of a [`Named`] enum.
pub fn named<T: Named + Send + Sync>() -> NamedParser<T> {
    NamedParser(PhantomData)
}

impl<T: Named + Send + Sync + Clone> TypedValueParser for NamedParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        let text = value.to_string_lossy();
        T::from_name(&text).ok_or_else(|| {
            let mut err = clap::Error::new(clap::error::ErrorKind::InvalidValue).with_cmd(cmd);
            if let Some(arg) = arg {
                err.insert(
                    clap::error::ContextKind::InvalidArg,
                    clap::error::ContextValue::String(arg.to_string()),
                );
            }
            err.insert(
                clap::error::ContextKind::InvalidValue,
                clap::error::ContextValue::String(text.into_owned()),
            );
            err.insert(
                clap::error::ContextKind::ValidValue,
                clap::error::ContextValue::Strings(
                    T::names().into_iter().map(String::from).collect(),
                ),
            );
            err
        })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(T::names().into_iter().map(PossibleValue::new)))
    }
}

/// SIL-RRT\*'s draw options, for every command that plans with it.
#[derive(clap::Args, Debug, Clone)]
pub struct DrawArgs {
    /// Probability of a uniform draw instead of a learned one.
    #[arg(long, default_value_t = DrawOptions::default().uniform_mix)]
    pub uniform_mix: f64,
    /// Factor by which a tree's Gaussian widens per draw in a row that
    /// added nothing to it (1 = off).
    #[arg(long, default_value_t = DrawOptions::default().stall_growth)]
    pub stall_growth: f64,
    /// The largest widening of a stalled tree's Gaussian (`inf`: none).
    #[arg(long, default_value_t = DrawOptions::default().max_widening)]
    pub max_widening: f64,
    /// How many configurations a learned draw may sample from its mixture
    /// to find one that is free and whose first step from the tree's node
    /// nearest to it is free, all in one sample (1 = the paper's: a draw may
    /// collide).
    #[arg(long, default_value_t = DrawOptions::default().free_draw_tries)]
    pub free_draw_tries: u32,
    /// How many learned draws in a row a tree may take from one decoded
    /// mixture while its branch goes on, each around the tree's newest node
    /// (1 = run the decoder whenever its input changed).
    #[arg(long, default_value_t = DrawOptions::default().mixture_draws)]
    pub mixture_draws: u32,
    /// Let those draws follow a tree end that moved elsewhere too (by a
    /// connection, or an extension from another node): fewer decoder calls,
    /// for about a point less of the hard sets.
    #[arg(long)]
    pub mixture_draws_anywhere: bool,
}

impl DrawArgs {
    /// The options, checked.
    pub fn options(&self) -> Result<DrawOptions, PlanError> {
        draw_options(DrawOptions {
            uniform_mix: self.uniform_mix,
            stall_growth: self.stall_growth,
            max_widening: self.max_widening,
            free_draw_tries: self.free_draw_tries,
            mixture_draws: self.mixture_draws,
            mixture_draws_anywhere: self.mixture_draws_anywhere,
        })
    }
}

/// How the planners make a draw that is not a learned one, for the
/// commands that plan (`plan`, `evaluate`).
#[derive(clap::Args, Debug, Clone)]
pub struct FallbackArgs {
    /// Draws that are not learned ones (every draw of BiRRT*, RRT*, RRT and
    /// RRT-Connect, SIL-RRT*'s uniform mix): `uniform` (the paper's) or
    /// `bridge` (a bridge test for narrow passages).
    #[arg(long, value_parser = Fallback::NAMES, default_value = "uniform")]
    pub fallback: String,
    /// The bridge test's std of the second configuration's offset, in
    /// workspace units.
    #[arg(long, default_value_t = DEFAULT_BRIDGE_SIGMA)]
    pub bridge_sigma: f64,
}

impl FallbackArgs {
    /// The fallback, checked.
    pub fn fallback(&self) -> anyhow::Result<Fallback> {
        Fallback::named(&self.fallback, self.bridge_sigma)
            .map_err(|e| anyhow::anyhow!("--fallback / --bridge-sigma: {e}"))
    }
}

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

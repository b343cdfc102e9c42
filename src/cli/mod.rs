//! Command-line parsing and dispatch. Each subcommand lives in its own module.

mod args;
mod bench;
mod certify;
mod common;
mod dagger;
mod demos;
mod evaluate;
mod figure;
mod figures;
mod generate;
mod gui;
mod import;
mod loss_log;
mod plan;
mod record;
mod train;
mod train_mpnet;
mod wsil;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// SIL-RRT* and its baselines: plan, generate problem sets, make
/// demonstrations. With no command, opens the workbench window.
#[derive(Parser, Debug)]
#[command(name = "silrrt", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan on one scene file.
    Plan(plan::PlanArgs),
    /// Generate a problem set (docs/protocol.md §2).
    Generate(generate::GenerateArgs),
    /// Run RRT* demonstrations on a train set (resumable).
    Demos(demos::DemosArgs),
    /// Certify which problems of a set are solvable, by long independent runs (resumable).
    Certify(certify::CertifyArgs),
    /// Validate scene files and report the first problem in each.
    Check(plan::CheckArgs),
    /// Make a scene from an OMPL.app planar problem or a ROS occupancy map.
    Import(import::ImportArgs),
    /// Train the sampler and the estimator on demonstrations.
    Train(train::TrainArgs),
    /// Failure-driven data: rounds of SIL-RRT* on train problems, expert labels for the hard ones, fine-tuning (resumable).
    Dagger(dagger::DaggerArgs),
    /// Evaluate a model on a test set against RRT* and BiRRT*.
    Evaluate(evaluate::EvaluateArgs),
    /// Plan, then render the search every N samples into a Rerun `.rrd` (and a PNG).
    Record(record::RecordArgs),
    /// Draw the trajectory grid (the paper's Fig. 4) as a PNG.
    Figure(figure::FigureArgs),
    /// Fine-tune a model by weighted self-imitation learning (WSIL).
    Wsil(wsil::WsilArgs),
    /// Benchmark planners on the test sets (docs/protocol.md §3): CSV, table, figure.
    Bench(bench::BenchArgs),
    /// Train the MPNet baseline (contractive autoencoder and planning network).
    TrainMpnet(train_mpnet::TrainMpnetArgs),
    /// Open the workbench window (edit scenes, watch planners and WSIL).
    Gui(gui::GuiArgs),
    /// Print every command and flag as Markdown: the reference part of
    /// docs/commands.md.
    #[command(hide = true)]
    MarkdownHelp,
}

/// Every command and flag as Markdown, from the clap definitions.
fn markdown_help() -> String {
    let options = clap_markdown::MarkdownOptions::new()
        .title("silrrt".to_string())
        .show_footer(false)
        .show_table_of_contents(true);
    clap_markdown::help_markdown_custom::<Cli>(&options)
}

/// Parses the arguments, runs the command, and reports errors on stderr.
pub fn run() -> ExitCode {
    silrrt::progress::install(Box::new(args::TerminalProgress));
    let cli = Cli::parse();
    let command = cli.command.unwrap_or(Command::Gui(gui::GuiArgs::default()));
    let result = match command {
        Command::Plan(a) => plan::run(a),
        Command::Generate(a) => generate::run(a),
        Command::Demos(a) => demos::run(a),
        Command::Certify(a) => certify::run(a),
        Command::Check(a) => plan::check(a),
        Command::Import(a) => import::run(a),
        Command::Train(a) => train::run(a),
        Command::Dagger(a) => dagger::run(a),
        Command::Evaluate(a) => evaluate::run(a),
        Command::Record(a) => record::run(a),
        Command::Figure(a) => figure::run(a),
        Command::Wsil(a) => wsil::run(a),
        Command::Bench(a) => bench::run(a),
        Command::TrainMpnet(a) => train_mpnet::run(a),
        Command::Gui(a) => gui::run(a),
        Command::MarkdownHelp => {
            print!("{}", markdown_help());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

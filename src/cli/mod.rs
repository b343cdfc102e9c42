//! Command-line parsing and dispatch. Each subcommand lives in its own module.

mod demos;
mod evaluate;
mod generate;
mod plan;
mod train;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// SIL-RRT* and its baselines: plan, generate problem sets, make demonstrations.
#[derive(Parser, Debug)]
#[command(name = "silrrt", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan on one scene file.
    Plan(plan::PlanArgs),
    /// Generate a problem set (PROTOCOL §2).
    Generate(generate::GenerateArgs),
    /// Run RRT* demonstrations on a train set (resumable).
    Demos(demos::DemosArgs),
    /// Validate scene files and report the first problem in each.
    Check(plan::CheckArgs),
    /// Train the sampler and the estimator on demonstrations.
    Train(train::TrainArgs),
    /// Evaluate a model on a test set against RRT* and BiRRT*.
    Evaluate(evaluate::EvaluateArgs),
}

/// Parses the arguments, runs the command, and reports errors on stderr.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Plan(a) => plan::run(a),
        Command::Generate(a) => generate::run(a),
        Command::Demos(a) => demos::run(a),
        Command::Check(a) => plan::check(a),
        Command::Train(a) => train::run(a),
        Command::Evaluate(a) => evaluate::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

//! `cfree`, the command line: `cfree demo` runs the lecture's narrow-passage experiment,
//! `cfree plan` solves a scene file, `cfree sample` draws and measures point sets,
//! `cfree bench` runs a benchmark config into a Planner Arena database.
//!
//! Exit status: 0 done (for `cfree plan`: solved), 1 `cfree plan` ran but found no solution
//! in its limits, 2 bad input. Every error is one line on stderr naming the flag (or file) and
//! the value; nothing panics on user input.

mod bench_cmd;
mod bench_mbm;
mod demo_cmd;
mod kino_cmd;
mod plan_cmd;
mod render;
mod sample_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// cfree — fast, trustworthy sampling-based motion planning.
#[derive(Parser, Debug)]
#[command(name = "cfree", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
// Parsed once per run: the size of the largest variant (plan's flags) does not matter.
#[allow(clippy::large_enum_variant)]
enum Command {
    /// The lecture's experiment: RRT-Connect on the narrow-passage scene with several
    /// sampler/engine pairs; prints a table and draws a tree and path.
    #[command(allow_negative_numbers = true)]
    Demo(demo_cmd::DemoArgs),
    /// Solve a scene file: print a summary, write the result as JSON and draw it.
    #[command(allow_negative_numbers = true)]
    Plan(plan_cmd::PlanArgs),
    /// Draw a point set with a random engine or a quasi-random sequence, print its dispersion
    /// and discrepancy, and write it as CSV, SVG or PNG.
    #[command(allow_negative_numbers = true)]
    Sample(sample_cmd::SampleArgs),
    /// Run a benchmark config (problems × planner configs × seeds) into a Planner Arena
    /// SQLite database; runs already recorded are skipped. `cfree bench report DB` draws one.
    Bench(bench_cmd::BenchArgs),
}

/// A user-facing error: one line, exit status 2.
#[derive(Debug)]
pub struct CliError(pub String);

impl<E: std::fmt::Display> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError(e.to_string())
    }
}

/// `cfree plan`: a kinodynamic scene (one with a `[system]` table) goes to `kino_cmd`, any
/// other to `plan_cmd`.
fn plan(args: plan_cmd::PlanArgs) -> Result<bool, CliError> {
    let scene = plan_cmd::load(&args)?;
    if scene.kino.is_some() {
        kino_cmd::run(&scene, &args)
    } else {
        plan_cmd::run(&scene, &args)
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            let msg = e.render().to_string();
            let first = msg.lines().next().unwrap_or("error: bad arguments");
            eprintln!("{first}");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Sample(args) => sample_cmd::run(args).map(|()| true),
        Command::Plan(args) => plan(args),
        Command::Demo(args) => demo_cmd::run(args).map(|()| true),
        Command::Bench(args) => bench_cmd::run(args).map(|()| true),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(CliError(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}

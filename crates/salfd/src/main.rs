//! The `salfd` command line: a thin layer that parses arguments, shows progress and calls the
//! library crates. Each subcommand lives in its own module under `cmd/`.
//!
//! Exit codes: 0 success, 1 a check failed (the plan is not buildable, …), 2 the input could not
//! be read or the command could not run.

mod cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Simulation-aided learning from demonstration for robotic LEGO construction.
#[derive(Parser)]
#[command(name = "salfd", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check that a plan can be built top-down by one arm and taken apart in reverse.
    Validate(cmd::validate::Args),
    /// Summarise a plan: bricks by type and colour, extent, layers, buildability.
    Info(cmd::info::Args),
    /// Convert a plan between formats (task JSON, LDraw, BrickGPT text).
    Convert(cmd::convert::Args),
    /// Compare a plan with the truth (a plan, or a recording's truth.json) step by step (exit 0
    /// identical, 1 different).
    Compare(cmd::compare::Args),
    /// Write the disassembly sequence of a plan that can be built and stands (exit 1 when not).
    Disassemble(cmd::disassemble::Args),
    /// Check that every state of building the plan, and of taking it apart, stands.
    Stability(cmd::stability::Args),
    /// Write the robot's assembly and disassembly programs for a plan, checked and simulated.
    Robot(cmd::robot::Args),
    /// Record a synthetic demonstration of a person building the plan (RGB-D, L515 model); a
    /// plan that cannot be built is refused (exit 1) unless --allow-unbuildable.
    Demo(cmd::demo::Args),
    /// Draw a structure as a PNG or JPEG picture.
    Render(cmd::render::Args),
    /// Find the camera → plate pose from a recording's still first frames and write its
    /// recording.json (exit 2 when the plate cannot be fitted).
    Calibrate(cmd::calibrate::Args),
    /// Learn the construction plan from a recording directory.
    Learn(cmd::learn::Args),
    /// Evaluate the methods on fresh demonstrations of every task (the paper's Tables I and II).
    Eval(cmd::eval::Args),
    /// List the built-in example plans, or write them into a folder.
    Examples(cmd::examples::Args),
    /// Write a random plan, buildable and standing in every state, from a seed.
    Generate(cmd::generate::Args),
    /// Benchmark the hot paths (release build).
    Bench(cmd::bench::Args),
    /// Make training data with the twin and train the networks from scratch.
    Train(cmd::train::Args),
    /// Measure the networks on the model card's held-out set.
    Card(cmd::card::Args),
}

/// Lets a closed pipe (`salfd info plan.json | head`) end the process quietly, as it does for
/// other command-line tools, instead of failing the next write.
fn quiet_on_broken_pipe() {
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    let result = match Cli::parse().command {
        Command::Validate(args) => cmd::validate::run(args),
        Command::Info(args) => cmd::info::run(args),
        Command::Convert(args) => cmd::convert::run(args),
        Command::Compare(args) => cmd::compare::run(args),
        Command::Disassemble(args) => cmd::disassemble::run(args),
        Command::Stability(args) => cmd::stability::run(args),
        Command::Robot(args) => cmd::robot::run(args),
        Command::Demo(args) => cmd::demo::run(args),
        Command::Render(args) => cmd::render::run(args),
        Command::Calibrate(args) => cmd::calibrate::run(args),
        Command::Learn(args) => cmd::learn::run(args),
        Command::Eval(args) => cmd::eval::run(args),
        Command::Examples(args) => cmd::examples::run(args),
        Command::Generate(args) => cmd::generate::run(args),
        Command::Bench(args) => cmd::bench::run(args),
        Command::Train(args) => cmd::train::run(args),
        Command::Card(args) => cmd::card::run(args),
    };
    result.unwrap_or_else(|err| {
        eprintln!("error: {err:#}");
        ExitCode::from(2)
    })
}

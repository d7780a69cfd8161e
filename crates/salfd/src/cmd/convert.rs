//! `salfd convert IN OUT`: convert a plan between formats, chosen by extension or flag. What the
//! output format cannot hold (LDraw: the task keys; BrickGPT text: also colours and square
//! bricks' orientation) is named on stderr.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use lego::formats::{self, Format, WriteOptions};

use super::plan_args::{PlanArgs, parse_format};
use super::ranges::parse_z_base;

/// Arguments of `salfd convert`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: PlanArgs,
    /// Where to write the converted plan.
    output: PathBuf,
    /// The output format, when the output's extension does not say.
    #[arg(long, value_parser = parse_format)]
    to: Option<Format>,
    /// The layer number written for bricks resting on the plate (task JSON).
    #[arg(long, default_value_t = 1, value_parser = parse_z_base)]
    out_z_base: u32,
}

/// Runs `salfd convert`.
pub fn run(args: Args) -> Result<ExitCode> {
    let structure = args.input.read()?;
    let options = WriteOptions {
        format: args.to,
        z_base: args.out_z_base,
    };
    if let Some(format) = args.to.or_else(|| Format::from_path(&args.output)) {
        let lost = format.losses(&structure);
        if !lost.is_empty() {
            eprintln!(
                "note: {} does not hold {}; not written",
                format.name(),
                lost.join(", ")
            );
        }
    }
    formats::write_path(&structure, &args.output, &options).context("cannot write the plan")?;
    println!(
        "{} -> {} ({} bricks)",
        args.input.plan.display(),
        args.output.display(),
        structure.len()
    );
    Ok(ExitCode::SUCCESS)
}

//! `salfd disassemble PLAN -o OUT`: the plan's steps in reverse, written out when the plan can be
//! built and stands in every state (the states of taking it apart in reverse are the same);
//! else its verdict on stderr, exit 1 and nothing written.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use lego::formats::{self, Format, WriteOptions};

use super::plan_args::{PlanArgs, parse_format};
use super::verdict::objections;

/// Arguments of `salfd disassemble`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
    /// Where to write the disassembly sequence (step 1 is lifted off first).
    #[arg(short, long)]
    output: PathBuf,
    /// The output format, when the output's extension does not say.
    #[arg(long, value_parser = parse_format)]
    to: Option<Format>,
}

/// Runs `salfd disassemble`.
pub fn run(args: Args) -> Result<ExitCode> {
    let structure = args.plan.read()?;
    if let Some(lines) = objections(&structure, &args.plan.plan.display().to_string())? {
        for line in lines {
            eprintln!("{line}");
        }
        eprintln!("refused: this plan cannot be built and taken apart as written; nothing written");
        return Ok(ExitCode::from(1));
    }
    let options = WriteOptions {
        format: args.to,
        z_base: 1,
    };
    formats::write_path(&structure.reversed(), &args.output, &options)
        .context("cannot write the disassembly sequence")?;
    println!(
        "{}: {} steps of disassembly written to {}",
        args.plan.plan.display(),
        structure.len(),
        args.output.display()
    );
    Ok(ExitCode::SUCCESS)
}

//! `salfd disassemble PLAN -o OUT`: the plan's steps in reverse, checked feasible, written out.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use lego::buildability;
use lego::formats::{self, Format, WriteOptions};

use super::plan_args::{PlanArgs, parse_format};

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
    let order: Vec<usize> = (0..structure.len()).rev().collect();
    let findings = buildability::disassembly_order(&structure, &order);
    if !findings.is_empty() {
        for finding in &findings {
            eprintln!("{}: {finding}", args.plan.plan.display());
        }
        eprintln!("refused: the reverse of this plan cannot be taken apart; nothing written");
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

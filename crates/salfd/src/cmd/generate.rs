//! `salfd generate -o PLAN [--seed S] [--bricks N] [--layers L]`: a random plan as people build
//! them (walls, towers, overhangs, bridges of the paper's seven bricks in every colour), buildable
//! top-down and standing in every state, the same for the same seed ([`lego::generate`]).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use lego::formats::{WriteOptions, write_path};
use lego::generate::{GenerateOptions, random_plan};

use super::outputs::writable_parent;
use super::plan_args::output_format;
use super::ranges::parse_count;

/// Arguments of `salfd generate`.
#[derive(clap::Args)]
pub struct Args {
    /// Where to write the plan (task JSON, LDraw or BrickGPT text, by extension).
    #[arg(short, long)]
    output: PathBuf,
    /// The seed; the same seed gives the same plan.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Bricks in the plan.
    #[arg(long, default_value_t = GenerateOptions::default().bricks, value_parser = parse_count)]
    bricks: usize,
    /// The most layers the plan may reach.
    #[arg(long, default_value_t = GenerateOptions::default().max_layers,
          value_parser = clap::value_parser!(u32).range(1..=40))]
    layers: u32,
}

/// Runs `salfd generate`.
pub fn run(args: Args) -> Result<ExitCode> {
    output_format(&args.output).context("cannot write the plan there")?;
    writable_parent(&args.output, "plan")?;
    let options = GenerateOptions {
        bricks: args.bricks,
        max_layers: args.layers,
        ..GenerateOptions::default()
    };
    let plan = random_plan(args.seed, &options)?;
    write_path(&plan, &args.output, &WriteOptions::default())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    println!(
        "{}: {} bricks, {} layers (seed {})",
        args.output.display(),
        plan.len(),
        plan.top_layer(),
        args.seed
    );
    Ok(ExitCode::SUCCESS)
}

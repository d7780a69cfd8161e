//! `salfd validate PLAN`: print the buildability findings and whether every state of building the
//! plan stands; exit 0 when buildable and stable, 1 when not.

use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};

use super::plan_args::PlanArgs;

/// Arguments of `salfd validate`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
}

/// Runs `salfd validate`.
pub fn run(args: Args) -> Result<ExitCode> {
    let structure = args.plan.read()?;
    let name = args.plan.plan.display();
    let progress = ProgressBar::new(structure.len() as u64).with_style(
        ProgressStyle::with_template("stability {bar:40} {pos}/{len} states {elapsed}")
            .expect("valid progress template"),
    );
    let verdict = lego::validate_with_progress(&structure, |k| progress.set_position(k as u64));
    progress.finish_and_clear();
    for line in verdict.to_string().lines() {
        println!("{name}: {line}");
    }
    // The findings come first, even when the stability analysis failed.
    verdict
        .stability()
        .map_err(Clone::clone)
        .with_context(|| format!("{name}: cannot analyse the plan's stability"))?;
    Ok(if verdict.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

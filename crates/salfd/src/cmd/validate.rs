//! `salfd validate PLAN`: print the buildability findings and whether every state of building the
//! plan stands; exit 0 when buildable and stable, 1 when not.

use std::process::ExitCode;

use anyhow::{Context, Result};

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
    let verdict = lego::validate(&structure);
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

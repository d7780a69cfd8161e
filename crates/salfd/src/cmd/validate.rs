//! `salfd validate PLAN`: print the buildability findings; exit 0 when buildable, 1 when not.

use std::process::ExitCode;

use anyhow::Result;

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
    let report = lego::buildability::check(&structure);
    let name = args.plan.plan.display();
    for finding in &report.findings {
        println!("{name}: {finding}");
    }
    if report.is_buildable() {
        println!("{name}: buildable ({} bricks)", structure.len());
        Ok(ExitCode::SUCCESS)
    } else {
        println!("{name}: not buildable ({} findings)", report.findings.len());
        Ok(ExitCode::from(1))
    }
}

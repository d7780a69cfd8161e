//! `salfd validate PLAN`: print the buildability findings and whether every state of building the
//! plan stands; exit 0 when buildable and stable, 1 when not.

use std::process::ExitCode;

use anyhow::{Context, Result};

use super::plan_args::PlanArgs;
use super::stability::weakest_words;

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
    // Disassembly in reverse passes through the same states as assembly.
    let sequence = lego::stability::analyse_sequence(&structure)
        .with_context(|| format!("{name}: cannot analyse the plan's stability"))?;
    let fall = sequence.first_assembly_fall();
    if let Some(step) = fall {
        let state = &sequence.states[step - 1];
        println!(
            "{name}: step {step}: unstable: the structure falls once this brick is placed (weakest: {})",
            weakest_words(&structure.prefix(step), state)
        );
    }
    if report.is_buildable() && fall.is_none() {
        println!(
            "{name}: buildable and stable in every state ({} bricks)",
            structure.len()
        );
        Ok(ExitCode::SUCCESS)
    } else {
        println!(
            "{name}: not buildable ({} findings{})",
            report.findings.len(),
            if fall.is_some() { ", unstable" } else { "" }
        );
        Ok(ExitCode::from(1))
    }
}

//! `salfd compare PLAN TRUTH`: exit 0 when the plans agree step by step, else 1 and the differing
//! steps with the plan loss split into its terms.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use lego::compare::compare;

use super::plan_args::PlanArgs;

/// Arguments of `salfd compare`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
    /// The true plan (read with the same options; its format from its extension).
    truth: PathBuf,
}

/// Runs `salfd compare`.
pub fn run(args: Args) -> Result<ExitCode> {
    let learned = args.plan.read()?;
    let truth = PlanArgs {
        plan: args.truth,
        format: None,
        ..args.plan
    }
    .read()?;
    let comparison = compare(&learned, &truth);
    let show = |b: &Option<lego::Brick>| b.as_ref().map_or("(none)".to_owned(), |b| b.to_string());
    for d in &comparison.differences {
        println!(
            "step {}: learned {} | truth {}  (position {}, type {}, orientation {}, colour {})",
            d.step,
            show(&d.learned),
            show(&d.truth),
            d.loss.position,
            d.loss.kind,
            d.loss.orientation,
            d.loss.colour
        );
    }
    let loss = comparison.loss;
    println!(
        "L = {} (position {}, type {}, orientation {}); colour errors {}; {} of {} steps differ",
        loss.total(),
        loss.position,
        loss.kind,
        loss.orientation,
        loss.colour,
        comparison.differences.len(),
        learned.len().max(truth.len())
    );
    Ok(if comparison.identical() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

//! `salfd info PLAN`: bricks by type and colour, extent, layers and the buildability summary.

use std::collections::BTreeMap;
use std::process::ExitCode;

use anyhow::Result;
use lego::{BrickKind, Colour};

use super::plan_args::PlanArgs;

/// Arguments of `salfd info`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
}

/// Runs `salfd info`.
pub fn run(args: Args) -> Result<ExitCode> {
    let structure = args.plan.read()?;
    println!("plan: {}", args.plan.plan.display());
    println!(
        "plate: {}x{} studs",
        structure.plate.width, structure.plate.depth
    );
    println!("bricks: {}", structure.len());
    let mut counts: BTreeMap<(BrickKind, Colour), usize> = BTreeMap::new();
    for brick in &structure.bricks {
        *counts.entry((brick.kind, brick.colour)).or_default() += 1;
    }
    for ((kind, colour), n) in &counts {
        println!("  {n:>4} x {kind} {colour}");
    }
    let mass: f64 = structure.bricks.iter().map(|b| b.kind.mass_kg()).sum();
    println!("mass: {:.1} g", mass * 1000.0);
    if let Some((x0, y0, x1, y1)) = structure.extent() {
        println!(
            "extent: x {x0}..{x1}, y {y0}..{y1} ({} x {} studs), layers 1..{}",
            x1 - x0,
            y1 - y0,
            structure.top_layer()
        );
    }
    let report = lego::buildability::check(&structure);
    if report.is_buildable() {
        println!("buildable: yes");
    } else {
        println!("buildable: no ({} findings)", report.findings.len());
        for finding in &report.findings {
            println!("  {finding}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

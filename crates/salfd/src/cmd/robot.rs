//! `salfd robot PLAN -o DIR`: the FANUC programs that assemble the plan from storage and take it
//! apart again, checked sample by sample, optionally run in the simulated workcell.
//!
//! Exit codes: 0 written (and, with `--simulate`, simulated to the plan and back); 1 refused (not
//! buildable, out of reach, tool blocked, brick missing from storage) or simulated wrong;
//! 2 unreadable input.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use robot::RobotError;
use robot::export::{FILE_NAMES, fanuc_ls, files, write_all};
use robot::program::{Options, build};
use robot::simulate::verify;
use robot::storage::{paper_workcell, stock, stored_bricks};
use robot::workcell::Workcell;

use super::plan_args::PlanArgs;

/// Arguments of `salfd robot`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
    /// The folder to write the programs to (created if missing).
    #[arg(short, long)]
    output: PathBuf,
    /// The workcell (the authors' env_setup.json or ours); the paper's by default.
    #[arg(long)]
    workcell: Option<PathBuf>,
    /// Lay out a storage holding exactly what the plan needs, write it to this workcell file and
    /// use it (the plan's own `brick_seq`, copies in some other storage, give way to the new ones).
    #[arg(long)]
    stock: Option<PathBuf>,
    /// Run the written programs in the simulated workcell and check the results.
    #[arg(long)]
    simulate: bool,
    /// Fraction of the robot's maximum joint speeds to use, 0 < X ≤ 1.
    #[arg(long, default_value_t = Options::default().speed_scale, value_parser = parse_speed_scale)]
    speed_scale: f64,
}

/// Parses `--speed-scale`.
fn parse_speed_scale(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x > 0.0 && x <= 1.0 => Ok(x),
        _ => Err(format!("'{text}' is not a speed scale in (0, 1]")),
    }
}

/// Runs `salfd robot`.
pub fn run(args: Args) -> Result<ExitCode> {
    let mut plan = args.plan.read()?;
    let name = args.plan.plan.display().to_string();
    let mut workcell = match &args.workcell {
        Some(path) => Workcell::read_path(path).context("cannot read the workcell")?,
        None => paper_workcell(),
    };
    if args.stock.is_some() {
        match stock(&plan, &workcell) {
            Some(stocked) => {
                workcell = stocked;
                plan.bricks.iter_mut().for_each(|b| b.meta.brick_seq = None);
            }
            None => {
                eprintln!("{name}: refused: the plan's bricks do not fit the reachable storage");
                return Ok(ExitCode::from(1));
            }
        }
    }
    let options = Options {
        speed_scale: args.speed_scale,
    };
    let programs = match build(&plan, &workcell, &options) {
        Ok(p) => p,
        Err(e @ RobotError::Io { .. }) => return Err(e.into()),
        Err(e) => {
            eprintln!("{name}: refused: {e}; nothing written");
            return Ok(ExitCode::from(1));
        }
    };
    if let Some(path) = &args.stock {
        lego::atomic::write(path, workcell.to_json().as_bytes())
            .with_context(|| format!("cannot write the workcell {}", path.display()))?;
        println!(
            "{name}: storage for {} bricks written to {} (a picture of it needs the twin's renderer)",
            workcell.slots.len(),
            path.display()
        );
    }
    write_all(&args.output, &files(&programs, options.speed_scale))?;
    let n = plan.len().max(1) as f64;
    println!(
        "{name}: {} bricks; assembly {:.1} s ({:.2} s a brick, slowest {:.2} s), disassembly {:.1} s ({:.2} s a brick) at speed scale {}",
        plan.len(),
        programs.assembly.duration(),
        programs.assembly.duration() / n,
        programs
            .assembly
            .step_seconds
            .iter()
            .cloned()
            .fold(0.0, f64::max),
        programs.disassembly.duration(),
        programs.disassembly.duration() / n,
        options.speed_scale
    );
    println!(
        "{name}: wrote {} to {}",
        FILE_NAMES.join(", "),
        args.output.display()
    );
    if !args.simulate {
        return Ok(ExitCode::SUCCESS);
    }
    let read = |file: &str| -> Result<_> {
        let path = args.output.join(file);
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        Ok(fanuc_ls::parse(&text, &path.display().to_string())?)
    };
    let stored = stored_bricks(&workcell, &programs.plan, &programs.slots);
    match verify(
        &read("ASSEMBLY.LS")?,
        &read("DISASSEMBLY.LS")?,
        &plan,
        &workcell,
        &stored,
    ) {
        Ok(report) if report.built_matches_plan && report.storage_restored => {
            println!("{name}: simulated: the build equals the plan and the storage is restored");
            Ok(ExitCode::SUCCESS)
        }
        Ok(report) => {
            if !report.built_matches_plan {
                eprintln!("{name}: simulated: the build differs from the plan");
            }
            if !report.storage_restored {
                eprintln!("{name}: simulated: the storage is not as it was");
            }
            Ok(ExitCode::from(1))
        }
        Err(e) => {
            eprintln!("{name}: {e}");
            Ok(ExitCode::from(1))
        }
    }
}

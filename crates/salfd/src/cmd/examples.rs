//! `salfd examples [--write DIR]`: the built-in example plans, a line each (bricks, layers, whether
//! every state stands), or written into DIR as `NAME.json` — all of them or, when one cannot be
//! written, none (DIR is left as it was).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use lego::atomic::StagedDir;
use lego::examples::ALL;

use super::outputs::writable_dir;

/// Arguments of `salfd examples`.
#[derive(clap::Args)]
pub struct Args {
    /// Write the examples into this folder (created if missing) as NAME.json.
    #[arg(long)]
    write: Option<PathBuf>,
}

/// Runs `salfd examples`.
pub fn run(args: Args) -> Result<ExitCode> {
    match &args.write {
        None => {
            for example in ALL {
                let plan = example.structure();
                println!(
                    "{:<18} {:>3} bricks {:>2} layers  {}",
                    example.name,
                    plan.len(),
                    plan.top_layer(),
                    if lego::validate(&plan).is_ok() {
                        "buildable and stable"
                    } else {
                        "NOT valid"
                    }
                );
            }
            println!(
                "(a command that reads a plan takes these by name where no such file is: salfd validate temple)"
            );
        }
        Some(dir) => write_into(dir)?,
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes every example into `dir` through a folder staged beside it, so that a failure leaves
/// `dir` as it was.
fn write_into(dir: &std::path::Path) -> Result<()> {
    writable_dir(dir, "examples")?;
    let cannot = || format!("cannot write the examples into {}", dir.display());
    let staged = StagedDir::beside(dir).with_context(cannot)?;
    for example in ALL {
        std::fs::write(staged.path().join(example.file_name()), example.text)
            .with_context(|| format!("cannot write {}", dir.join(example.file_name()).display()))?;
    }
    staged.commit().with_context(cannot)?;
    println!("{} examples written to {}", ALL.len(), dir.display());
    Ok(())
}

//! `salfd compare PLAN TRUTH`: exit 0 when the plans agree step by step, else 1 and the differing
//! steps with the plan loss split into its terms. TRUTH is a plan file, or the `truth.json` of a
//! recording `salfd demo` wrote (or that recording's directory), whose `task` is the plan.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use lego::Structure;
use lego::compare::compare;
use lego::formats::{self, Format, ReadOptions};
use twin::recording::{TRUTH_FILE, Truth};

use super::plan_args::PlanArgs;

/// Arguments of `salfd compare`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
    /// The true plan (read with the same options; its format from its extension), or a
    /// recording's truth.json, or the recording directory.
    truth: PathBuf,
}

/// Runs `salfd compare`.
pub fn run(args: Args) -> Result<ExitCode> {
    let learned = args.plan.read()?;
    let truth = read_truth(&args.truth, &args.plan)?;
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

/// The true plan `path` names: a recording's truth (a directory holding [`TRUTH_FILE`], or that
/// file itself), else a plan file read with `plan`'s options but its own extension.
fn read_truth(path: &Path, plan: &PlanArgs) -> Result<Structure> {
    let truth_file = if path.is_dir() {
        path.join(TRUTH_FILE)
    } else {
        path.to_path_buf()
    };
    // A recording's truth.json is read as such; a plan that only shares its name is a plan.
    let json: Option<serde_json::Value> = if path.is_dir() {
        Some(rgbd::recording::read_json(&truth_file).context("cannot read the recording's truth")?)
    } else if path.file_name().is_some_and(|name| name == TRUTH_FILE) {
        rgbd::recording::read_json(&truth_file)
            .ok()
            .filter(is_recording_truth)
    } else {
        None
    };
    let Some(json) = json else {
        return PlanArgs {
            plan: path.to_path_buf(),
            format: None,
            ..plan.clone()
        }
        .read();
    };
    let truth: Truth = serde_json::from_value(json)
        .map_err(|e| rgbd::RgbdError::malformed(&truth_file, e.to_string()))
        .context("cannot read the recording's truth")?;
    // `salfd demo` writes the task with the authors' 1-based layers.
    let options = ReadOptions {
        format: Some(Format::TaskJson),
        z_base: 1,
        plate: plan.plate,
    };
    let name = format!("{} (its \"task\")", truth_file.display());
    let task = serde_json::to_string_pretty(&truth.task).context("the truth's task")?;
    formats::read_str(&task, Format::TaskJson, &name, &options)
        .context("cannot read the recording's truth")
}

/// Whether `json` is a recording's truth (it holds the demonstrated `task` and per-frame labels)
/// rather than a plan that happens to be named `truth.json`.
fn is_recording_truth(json: &serde_json::Value) -> bool {
    json.get("task").is_some_and(|t| t.is_object()) && json.get("frames").is_some()
}

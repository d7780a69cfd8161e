//! `salfd learn DIR -o PLAN.json`: learns the construction plan from a recording directory (the
//! twin's demonstration layout, which a real recording also uses), streaming its frames.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use learn::candidates::Networks;
use learn::pipeline::{LearnOptions, Learner, learn_recording};
use learn::{LearnError, Method};
use lego::formats::{WriteOptions, write_path};
use twin::Recording;
use vision::weights::WeightsSource;

/// Arguments of `salfd learn`.
#[derive(clap::Args)]
pub struct Args {
    /// The recording directory (color/, depth/, camera_intrinsic.json, recording.json).
    dir: PathBuf,
    /// Where to write the learned plan (task JSON).
    #[arg(short, long)]
    output: PathBuf,
    /// The method: salfd (with simulation verification), lfd (without) or baseline (rule-based).
    #[arg(long, default_value = "salfd", value_parser = parse_method)]
    method: Method,
    /// Verification accepts the first candidate whose similarity exceeds this.
    #[arg(long, default_value_t = 0.5)]
    delta_s: f32,
    /// A directory of network weights (keyframe, extractor and verifier .safetensors) instead
    /// of the embedded ones.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Write an HTML report of the learning into this directory.
    #[arg(long)]
    report: Option<PathBuf>,
}

/// Parses a `--method` value.
pub fn parse_method(name: &str) -> Result<Method, String> {
    Method::from_name(name).ok_or_else(|| {
        format!(
            "unknown method '{name}'; one of: {}",
            Method::ALL.map(Method::name).join(", ")
        )
    })
}

/// The networks from `--weights DIR` or the embedded weights.
pub fn load_networks(weights: Option<PathBuf>) -> Result<Networks> {
    let source = weights.map_or(WeightsSource::Embedded, WeightsSource::Dir);
    Networks::load(&source).context(
        "cannot load the networks (give trained weights with --weights DIR, or use --method baseline)",
    )
}

/// Runs `salfd learn`.
pub fn run(args: Args) -> Result<ExitCode> {
    let recording = Recording::open(&args.dir).context("cannot open the recording")?;
    let options = LearnOptions {
        delta_s: args.delta_s,
        ..LearnOptions::new(args.method)
    };
    let learner = if args.method.uses_networks() {
        Learner::for_method(&recording.info, options, &load_networks(args.weights)?)
    } else {
        Learner::baseline(&recording.info, options)
    };
    let bar = ProgressBar::new(recording.len() as u64).with_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames ({per_sec}, {eta})")
            .expect("valid template"),
    );
    bar.set_message(format!("learning ({})", args.method.name()));
    let learned = learner
        .and_then(|l| learn_recording(&recording, l, |_| bar.inc(1)))
        .with_context(|| format!("cannot learn {}", args.dir.display()));
    bar.finish_and_clear();
    let learned = learned?;
    if let Some(dir) = &args.report {
        let page = learn::report::write(&learned, dir)
            .with_context(|| format!("cannot write the report to {}", dir.display()))?;
        println!("report: {}", page.display());
    }
    for step in learned.steps.iter().filter(|s| s.unsure) {
        println!(
            "unsure: {} (no candidate above delta_s = {}; best score {:.3})",
            step.brick,
            args.delta_s,
            step.score.unwrap_or(0.0)
        );
    }
    let plan = match learned.plan() {
        Ok(plan) => plan,
        Err(e @ LearnError::Unlearned(_)) => {
            eprintln!("error: {e}; no plan written");
            return Ok(ExitCode::from(1));
        }
        Err(e) => return Err(e.into()),
    };
    write_path(plan, &args.output, &WriteOptions::default())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    println!(
        "learned {} bricks from {} frames ({} keyframes) -> {}",
        plan.len(),
        learned.frames,
        learned.keyframes.len(),
        args.output.display()
    );
    let report = lego::buildability::check(plan);
    if !report.is_buildable() {
        for finding in &report.findings {
            eprintln!("not buildable: {finding}");
        }
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

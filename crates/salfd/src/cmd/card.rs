//! `salfd card [--weights DIR] [--demos N] [--steps N] [--json OUT]`: the model card's
//! figures, the networks measured on the held-out set (`vision::training::heldout`).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::ProgressBar;
use vision::training::heldout::{self, HeldOut, HeldOutConfig};

use super::ranges::{parse_count, parse_delta_s};

/// Arguments of `salfd card`.
#[derive(clap::Args)]
pub struct Args {
    /// A directory of weights instead of the embedded ones.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Whole demonstrations for the keyframe figures.
    #[arg(long, default_value_t = HeldOutConfig::card().demos, value_parser = parse_count)]
    demos: usize,
    /// Whole demonstrations in each world (default, randomized, heldout) for the keyframe
    /// figures per world.
    #[arg(long, default_value_t = HeldOutConfig::card().world_demos)]
    world_demos: usize,
    /// Steps for the extraction and verification figures.
    #[arg(long, default_value_t = HeldOutConfig::card().steps, value_parser = parse_count)]
    steps: usize,
    /// Steps in each world (default, randomized, heldout) for those figures per world.
    #[arg(long, default_value_t = HeldOutConfig::card().world_steps)]
    world_steps: usize,
    /// The verifier's threshold δ_s the accuracy is measured at.
    #[arg(long, default_value_t = HeldOutConfig::card().delta_s, value_parser = parse_delta_s)]
    delta_s: f32,
    /// Also write the figures as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
}

/// Runs `salfd card`.
pub fn run(args: Args) -> Result<ExitCode> {
    let nets = super::learn::load_networks(args.weights)?;
    let config = HeldOutConfig {
        demos: args.demos,
        world_demos: args.world_demos,
        steps: args.steps,
        world_steps: args.world_steps,
        delta_s: args.delta_s,
        ..HeldOutConfig::card()
    };
    let spinner = ProgressBar::new_spinner().with_message(format!(
        "rendering {} demonstrations and {} steps, {} and {} in each world, with the twin, measuring",
        config.demos, config.steps, config.world_demos, config.world_steps
    ));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let start = Instant::now();
    let figures = heldout::measure(&nets.keyframe, &nets.extractor, &nets.verifier, &config);
    spinner.finish_and_clear();
    print!("{}", markdown(&figures));
    println!("measured in {:.1} s", start.elapsed().as_secs_f64());
    if let Some(path) = args.json {
        lego::atomic::write(&path, serde_json::to_string_pretty(&figures)?.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The figures as markdown tables.
pub fn markdown(f: &HeldOut) -> String {
    let mut out = format!(
        "Keyframe network: frame accuracy {:.4}\n\n| demonstration | frames | still stretches | keyframes | recall | precision |\n|---|---|---|---|---|---|\n",
        f.keyframe_frame_accuracy
    );
    for (i, d) in f.keyframe_demos.iter().enumerate() {
        out += &format!(
            "| {} | {} | {} | {} | {:.3} | {:.3} |\n",
            i + 1,
            d.frames,
            d.still_stretches,
            d.keyframes,
            d.recall,
            d.precision
        );
    }
    out += "\n| world | demonstrations | frame accuracy | keyframe recall | keyframe precision | exact demonstrations |\n|---|---|---|---|---|---|\n";
    for w in &f.keyframe_worlds {
        out += &format!(
            "| {} | {} | {:.3} | {:.3} | {:.3} | {} |\n",
            w.world, w.demos, w.frame_accuracy, w.recall, w.precision, w.exact_demos
        );
    }
    out += &format!(
        "\n| steps of | steps | top-1 | top-5 | type | orientation | colour | ‖μ − p‖ median | 90 % | 99 % | verifier samples | ROC AUC | accuracy at δ_s = {} |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        f.delta_s
    );
    for s in std::iter::once(&f.steps).chain(&f.step_worlds) {
        let q = s.position_error;
        out += &format!(
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {:.4} | {:.4} |\n",
            s.world,
            s.extract_steps,
            s.extract_top1,
            s.extract_top5,
            s.extract_heads[0],
            s.extract_heads[1],
            s.extract_heads[2],
            q.p50,
            q.p90,
            q.p99,
            s.verify_samples,
            s.verify_roc_auc,
            s.verify_accuracy
        );
    }
    out
}

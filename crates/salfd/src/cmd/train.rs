//! `salfd train keyframe|extract|verify|all [--seed N] [--samples N] [--epochs N] -o DIR`:
//! make training data with the twin, train the networks from scratch, write their weights
//! (safetensors) and per-epoch metrics (JSON) to DIR.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use vision::training::dataset::{self, DataConfig};
use vision::training::keyframe_data;
use vision::training::train::{self, EpochReport, Objective, Progress, TrainConfig};
use vision::weights::{self, Network};

use super::ranges::{parse_count, parse_learning_rate};
use super::world_arg::read_world;
use twin::TrainingWorld;

/// Frames the keyframe network's data take from each demonstration.
const KEYFRAME_FRAMES_PER_DEMO: usize = 16;
/// Width of the keyframe network's training frames: its input is 64x48, so a quarter of the
/// recording's pixels still averages 5x5 of them into each input pixel, at a quarter of the
/// rendering (and twice the sensor noise per input pixel, which the network learns to ignore).
const KEYFRAME_FRAME_WIDTH: u32 = 320;

/// Which network to train.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Which {
    /// The keyframe detector.
    Keyframe,
    /// The task extractor.
    Extract,
    /// The verifier.
    Verify,
    /// All three.
    All,
}

/// Arguments of `salfd train`.
#[derive(clap::Args)]
pub struct Args {
    /// Which network to train.
    #[arg(value_enum)]
    network: Which,
    /// Seed of the data and the training.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Training samples per network (a fifth as many more are made for validation); by default
    /// 8000 frames for the keyframe network and 6000 steps for the extractor and the verifier
    /// (the verifier sees each step's truth and four hard negatives).
    #[arg(long, value_parser = parse_count)]
    samples: Option<usize>,
    /// Passes over the training set; by default 8 for the keyframe network, 14 for the
    /// extractor and 4 for the verifier.
    #[arg(long, value_parser = parse_count)]
    epochs: Option<usize>,
    /// Adam's learning rate, in (0, 1].
    #[arg(long, default_value_t = 2e-3, value_parser = parse_learning_rate)]
    learning_rate: f64,
    /// Samples per optimiser step.
    #[arg(long, default_value_t = 32, value_parser = parse_count)]
    batch_size: usize,
    /// The worlds the training data's set-ups are drawn from, comma-separated: `default`,
    /// `randomized` or TOML files; each demonstration or step draws one of them. An
    /// evaluation-only world (`heldout`) is refused. By default the keyframe network's data
    /// come from `default,randomized` and the extractor's and the verifier's from `default`.
    #[arg(long, value_delimiter = ',')]
    world: Vec<String>,
    /// Directory for the weights and the metrics.
    #[arg(short = 'o', long)]
    output: PathBuf,
}

/// Runs `salfd train`.
pub fn run(args: Args) -> Result<ExitCode> {
    let config = |default_epochs: usize| TrainConfig {
        epochs: args.epochs.unwrap_or(default_epochs),
        batch_size: args.batch_size,
        learning_rate: args.learning_rate,
        seed: args.seed,
    };
    let worlds = |default: &[&str]| -> Result<Vec<TrainingWorld>> {
        let names: Vec<&str> = if args.world.is_empty() {
            default.to_vec()
        } else {
            args.world.iter().map(String::as_str).collect()
        };
        names
            .into_iter()
            .map(|name| TrainingWorld::new(read_world(name)?).map_err(anyhow::Error::msg))
            .collect()
    };
    let (keyframe_worlds, pair_worlds) =
        (worlds(&["default", "randomized"])?, worlds(&["default"])?);
    let start = Instant::now();
    let data = |offset: u64, worlds: &[TrainingWorld]| DataConfig {
        seed: args.seed.wrapping_mul(0x9E37_79B9).wrapping_add(offset),
        worlds: worlds.to_vec(),
        ..DataConfig::default()
    };
    let keyframe_data = |offset: u64| DataConfig {
        width: KEYFRAME_FRAME_WIDTH,
        ..data(offset, &keyframe_worlds)
    };
    let validation = |n: usize| n.div_ceil(5).max(1);
    if matches!(args.network, Which::Keyframe | Which::All) {
        let n = args.samples.unwrap_or(8000);
        let (mut train_set, valid_set) = made("keyframe frames", || {
            (
                keyframe_data::keyframe_samples(&keyframe_data(1), n, KEYFRAME_FRAMES_PER_DEMO),
                keyframe_data::keyframe_samples(
                    &keyframe_data(2),
                    validation(n),
                    KEYFRAME_FRAMES_PER_DEMO,
                ),
            )
        });
        keyframe_data::permute_colours(&mut train_set, keyframe_data(1).seed);
        let objective = train::KeyframeObjective::default();
        fit(
            &objective,
            &train_set,
            &valid_set,
            config(8),
            Network::Keyframe,
            &args.output,
        )?;
    }
    if matches!(args.network, Which::Extract | Which::Verify | Which::All) {
        let n = args.samples.unwrap_or(6000);
        let ((train_pairs, missed), (valid_pairs, _)) = made("keyframe pairs", || {
            (
                dataset::pair_samples(&data(3, &pair_worlds), n),
                dataset::pair_samples(&data(4, &pair_worlds), validation(n)),
            )
        });
        println!("change detection missed {missed} of {} steps", n + missed);
        if matches!(args.network, Which::Extract | Which::All) {
            let split = |pairs: &[dataset::PairSamples]| {
                pairs.iter().map(|p| p.extract.clone()).collect::<Vec<_>>()
            };
            let objective = train::ExtractObjective::default();
            fit(
                &objective,
                &split(&train_pairs),
                &split(&valid_pairs),
                config(14),
                Network::Extractor,
                &args.output,
            )?;
        }
        if matches!(args.network, Which::Verify | Which::All) {
            let split = |pairs: &[dataset::PairSamples]| {
                pairs
                    .iter()
                    .flat_map(|p| p.verify.clone())
                    .collect::<Vec<_>>()
            };
            let objective = train::VerifyObjective::default();
            fit(
                &objective,
                &split(&train_pairs),
                &split(&valid_pairs),
                config(4),
                Network::Verifier,
                &args.output,
            )?;
        }
    }
    println!(
        "data and training took {:.1} min in all",
        start.elapsed().as_secs_f64() / 60.0
    );
    Ok(ExitCode::SUCCESS)
}

/// Runs `make` behind a spinner and reports how long it took.
fn made<T>(what: &str, make: impl FnOnce() -> T) -> T {
    let spinner =
        ProgressBar::new_spinner().with_message(format!("rendering {what} with the twin"));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let start = Instant::now();
    let made = make();
    spinner.finish_and_clear();
    println!("made {what} in {:.1} s", start.elapsed().as_secs_f64());
    made
}

/// Trains one network with a progress bar, prints and writes its epoch reports, saves its
/// weights.
fn fit<O: Objective>(
    objective: &O,
    train_set: &[O::Sample],
    valid_set: &[O::Sample],
    config: TrainConfig,
    network: Network,
    output: &Path,
) -> Result<()> {
    let bar = ProgressBar::new(0).with_style(
        ProgressStyle::with_template(
            "{msg} epoch {prefix} [{bar:30}] {pos}/{len} batches {elapsed}",
        )
        .expect("valid template"),
    );
    bar.set_message(
        network
            .file_name()
            .trim_end_matches(".safetensors")
            .to_string(),
    );
    let start = Instant::now();
    let trained = train::train(
        objective,
        train_set,
        valid_set,
        config,
        |progress| match progress {
            Progress::Batch { done, total } => {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            }
            Progress::Epoch(report) => {
                bar.set_prefix(format!("{}", report.epoch + 1));
                bar.suspend(|| println!("{}", describe(&report)));
            }
        },
    );
    bar.finish_and_clear();
    let (model, reports) = trained.with_context(|| {
        format!("training the {network:?} network stopped; its weights are not written")
    })?;
    let path = weights::save(&model, network, output)
        .with_context(|| format!("saving the {network:?} weights"))?;
    let metrics_path = output.join(network.file_name().replace(".safetensors", ".metrics.json"));
    let kept = reports
        .iter()
        .min_by(|a, b| a.valid_loss.total_cmp(&b.valid_loss))
        .map_or(0, |r| r.epoch);
    let json = serde_json::json!({
        "network": network.file_name(),
        "kept_epoch": kept,
        "train_samples": train_set.len(),
        "valid_samples": valid_set.len(),
        "seed": config.seed,
        "epochs": config.epochs,
        "batch_size": config.batch_size,
        "learning_rate": config.learning_rate,
        "seconds": start.elapsed().as_secs_f64(),
        "reports": reports.iter().map(|r| serde_json::json!({
            "epoch": r.epoch,
            "train_loss": r.train_loss,
            "valid_loss": r.valid_loss,
            "metrics": r.metrics.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
        })).collect::<Vec<_>>(),
    });
    let temporary = metrics_path.with_extension("json.partial");
    std::fs::write(&temporary, serde_json::to_string_pretty(&json)?)
        .with_context(|| format!("writing {}", temporary.display()))?;
    std::fs::rename(&temporary, &metrics_path)
        .with_context(|| format!("writing {}", metrics_path.display()))?;
    println!(
        "{}: trained in {:.1} s, kept epoch {kept} (lowest validation loss), weights {}, metrics {}",
        network.file_name(),
        start.elapsed().as_secs_f64(),
        path.display(),
        metrics_path.display()
    );
    Ok(())
}

/// One line per epoch: losses and metrics.
fn describe(report: &EpochReport) -> String {
    let metrics: Vec<String> = report
        .metrics
        .iter()
        .map(|(k, v)| format!("{k} {v:.3}"))
        .collect();
    format!(
        "epoch {}: train loss {:.4}, validation loss {:.4}, {}",
        report.epoch,
        report.train_loss,
        report.valid_loss,
        metrics.join(", ")
    )
}

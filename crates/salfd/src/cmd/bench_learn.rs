//! `salfd bench learn`: how fast each method learns a recording on disk, against real time.
//!
//! The twin records the temple (23 bricks, embedded) at 30 fps into a temporary
//! directory (or `--recording DIR` is read as it is); then every method learns it from disk,
//! streaming, PNG decoding included, and the wall time is set against the recording's length.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::ProgressBar;
use learn::Method;
use learn::{LearnOptions, Learner, learn_recording};
use rgbd::ColourFormat;
use rgbd::Recording;
use twin::recording::write_demonstration;
use twin::{DemoOptions, Demonstration};

/// The example the benchmark's recording shows: the paper's temple.
const TEMPLE: &str = "temple";

/// Arguments of `salfd bench learn`.
#[derive(clap::Args)]
pub struct Args {
    /// Learn this recording instead of one the twin records now.
    #[arg(long)]
    recording: Option<PathBuf>,
    /// Frames per second of the recording the twin makes.
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
    /// Seed of the recording the twin makes.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A directory of network weights instead of the embedded ones.
    #[arg(long)]
    weights: Option<PathBuf>,
}

/// Runs `salfd bench learn`.
pub fn run(args: Args) -> Result<()> {
    let temporary = tempfile::tempdir().context("cannot make a temporary directory")?;
    let dir = match &args.recording {
        Some(dir) => dir.clone(),
        None => {
            let plan = lego::examples::find(TEMPLE)
                .expect("the temple is a built-in example")
                .structure();
            let mut options = DemoOptions::new(plan.plate);
            options.fps = args.fps;
            options.seed = args.seed;
            let demo = Demonstration::new(&plan, options);
            let dir = temporary.path().join("recording");
            let bar =
                ProgressBar::new(demo.len() as u64).with_message("the twin records the temple");
            write_demonstration(&demo, &dir, ColourFormat::Png, &|n| {
                bar.set_position(n as u64)
            })
            .context("cannot write the recording")?;
            bar.finish_and_clear();
            dir
        }
    };
    let nets = super::learn::load_networks(args.weights)?;
    let recording = Recording::open(&dir).context("cannot open the recording")?;
    let info = recording.info;
    let seconds = info.frames as f64 / info.fps;
    println!(
        "learn: {} frames ({seconds:.1} s at {} fps), {} rayon threads",
        info.frames,
        info.fps,
        rayon::current_num_threads()
    );
    for method in Method::ALL {
        let learner = Learner::for_method(&info, LearnOptions::new(method), &nets)?;
        let start = Instant::now();
        let learned = learn_recording(&recording, learner, |_| {})?;
        let wall = start.elapsed().as_secs_f64();
        println!(
            "  {:8}: {wall:6.2} s = {:5.1}x real time ({:.0} frames/s), {} steps, {} keyframes",
            method.name(),
            seconds / wall,
            info.frames as f64 / wall,
            learned.steps.len(),
            learned.keyframes.len()
        );
    }
    Ok(())
}

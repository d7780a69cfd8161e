//! `salfd learn DIR -o PLAN.json`: learns the construction plan from a recording directory (the
//! twin's demonstration layout, which a real recording also uses), streaming its frames.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use learn::{LearnError, Method};
use learn::{LearnOptions, Learner, learn_recording};
use lego::Structure;
use lego::formats::{Format, ReadOptions, WriteOptions, write_path};
use rgbd::Recording;
use twin::{DemoOptions, Demonstration};
use vision::Networks;
use vision::weights::WeightsSource;

use super::calibrate::calibrate_recording;
use super::outputs::{writable_dir, writable_parent};
use super::ranges::{parse_delta_s, parse_fps};
use super::world_arg::read_world;
use lego::Plate;
use rgbd::calibrate::{CalibrateOptions, Corner, STILL_FRAMES};
use rgbd::recording::{INTRINSIC_FILE, calibration_path, is_bag};

/// The example `--demo` demonstrates when given no plan: the spiral (5 bricks, 5 layers), small
/// enough that the whole job — demonstration, learning, checks and the robot — takes seconds.
const DEFAULT_DEMO: &str = "spiral";

/// Arguments of `salfd learn`.
#[derive(clap::Args)]
pub struct Args {
    /// The recording: a directory (color/, depth/, camera_intrinsic.json, recording.json) or a
    /// RealSense .bag (its calibration beside it as NAME.recording.json).
    #[arg(required_unless_present = "demo")]
    dir: Option<PathBuf>,
    /// Instead of a recording: let the twin demonstrate this plan (the embedded spiral when no
    /// file is given) in memory, learn it and compare the result with the plan.
    #[arg(long, num_args = 0..=1, conflicts_with = "dir")]
    demo: Option<Option<PathBuf>>,
    /// Seed of the `--demo` demonstration.
    #[arg(long, default_value_t = 0, requires = "demo")]
    seed: u64,
    /// The world the `--demo` demonstration's set-up is drawn from (`default`, `randomized`,
    /// `heldout` or a TOML file).
    #[arg(long, requires = "demo")]
    world: Option<String>,
    /// Where to write the learned plan (task JSON).
    #[arg(short, long)]
    output: PathBuf,
    /// The method: salfd (with simulation verification), lfd (without) or baseline (rule-based).
    #[arg(long, default_value = "salfd", value_parser = parse_method)]
    method: Method,
    /// Verification accepts the first candidate whose similarity exceeds this.
    #[arg(long, default_value_t = learn::DELTA_S, value_parser = parse_delta_s)]
    delta_s: f32,
    /// A directory of network weights (keyframe, extractor and verifier .safetensors) instead
    /// of the embedded ones.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Write an HTML report of the learning into this directory.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Then have the robot build the learned plan: write its programs into this directory and
    /// run them in the simulated workcell (as `salfd robot PLAN -o DIR --simulate`).
    #[arg(long)]
    robot: Option<PathBuf>,
    /// For a recording without recording.json (as Open3D's RealSense recorder writes it): its
    /// frames per second (a .bag's come from its timestamps); it is calibrated from its first
    /// frames (`salfd calibrate`).
    #[arg(long, default_value_t = 15.0, conflicts_with = "demo", value_parser = parse_fps)]
    fps: f64,
}

/// The recording at `dir` (a directory or a .bag); one without a `recording.json` is
/// calibrated from its first, still frames (plate 48x48, origin at the image's top-right
/// corner), and says so. The inner error is why it could not be calibrated.
fn open_or_calibrate(dir: &Path, fps: f64) -> Result<Result<Recording, String>> {
    let frames_without_calibration = is_bag(dir) || dir.join(INTRINSIC_FILE).exists();
    if calibration_path(dir).exists() || !frames_without_calibration {
        return Ok(Ok(
            Recording::open(dir).context("cannot open the recording")?
        ));
    }
    let recording = Recording::open_uncalibrated(dir, fps, Plate::STANDARD)
        .context("cannot open the recording")?;
    let options = CalibrateOptions {
        plate: Plate::STANDARD,
        origin: Corner::TopRight,
    };
    Ok(
        calibrate_recording(&recording, STILL_FRAMES, &options)?.map(|calibration| {
            println!(
                "{}: no {}: calibrated from the first {STILL_FRAMES} frames ({} of 4 plate edges \
                 in view, stud contrast {:.2}); `salfd calibrate` writes it with a picture to \
                 check",
                dir.display(),
                calibration_path(dir).display(),
                calibration.edges_seen,
                calibration.lattice_contrast
            );
            recording.with_camera(calibration.camera)
        }),
    )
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

/// The plan `--demo` names: a file, a built-in example's name, or by default the spiral.
fn demo_plan(path: Option<&Path>) -> Result<Structure> {
    let path = path.unwrap_or(Path::new(DEFAULT_DEMO));
    match lego::examples::named(path) {
        Some(example) => Ok(example.structure()),
        None => lego::formats::read_path(path, &ReadOptions::default())
            .context("cannot read the --demo plan"),
    }
}

fn progress_bar(frames: usize, method: Method) -> ProgressBar {
    let bar = ProgressBar::new(frames as u64).with_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames ({per_sec}, {eta})")
            .expect("valid template"),
    );
    bar.set_message(format!("learning ({})", method.name()));
    bar
}

/// Whether the learned plan is buildable and stands in every state: says which, on stderr the
/// reasons it is not.
fn is_valid(plan: &Structure) -> Result<bool> {
    let verdict = lego::validate(plan);
    if !verdict.is_buildable() {
        for finding in verdict.findings() {
            eprintln!("not buildable: {finding}");
        }
        return Ok(false);
    }
    verdict
        .stability()
        .map_err(Clone::clone)
        .context("cannot analyse the learned plan's stability")?;
    if let Some(fall) = verdict.first_fall() {
        eprintln!(
            "unstable: the learned plan falls once step {} is placed (weakest: {})",
            fall.step, fall.weakest
        );
        return Ok(false);
    }
    println!("the learned plan is buildable and stands in every state");
    Ok(true)
}

/// The plan as the file it was written to holds it ([`Format::kept`]): what the robot builds, as
/// `salfd robot` would from that file.
fn as_written(plan: &Structure, output: &Path) -> Structure {
    Format::from_path(output).map_or_else(|| plan.clone(), |format| format.kept(plan))
}

/// Says why the recording gave no plan (exit 1: it was read, but there is nothing to build).
fn no_plan(reason: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {reason}; no plan written");
    ExitCode::from(1)
}

/// Runs `salfd learn`.
pub fn run(args: Args) -> Result<ExitCode> {
    super::plan_args::output_format(&args.output).context("cannot write the learned plan there")?;
    writable_parent(&args.output, "learned plan")?;
    if let Some(dir) = &args.report {
        writable_dir(dir, "report")?;
    }
    if let Some(dir) = &args.robot {
        writable_dir(dir, "robot's programs")?;
    }
    let options = LearnOptions {
        delta_s: args.delta_s,
        ..LearnOptions::new(args.method)
    };
    let nets = match args.method.uses_networks() {
        true => Some(load_networks(args.weights.clone())?),
        false => None,
    };
    let make = |info: &rgbd::RecordingInfo| match &nets {
        Some(nets) => Learner::for_method(info, options, nets),
        None => Learner::baseline(info, options),
    };
    let (learned, what, truth) = if let Some(plan) = &args.demo {
        let truth = demo_plan(plan.as_deref())?;
        let world = read_world(args.world.as_deref().unwrap_or("default"))?;
        let demo = Demonstration::new(
            &truth,
            DemoOptions {
                seed: args.seed,
                world,
                ..DemoOptions::new(truth.plate)
            },
        );
        let info = rgbd::RecordingInfo::new(
            *demo.calibration(),
            demo.options().fps,
            demo.len(),
            truth.plate,
        );
        let bar = progress_bar(demo.len(), args.method);
        let learned = make(&info).and_then(|mut learner| {
            for frame in demo.frames() {
                learner.push(frame.label.index, frame.rgbd)?;
                bar.inc(1);
            }
            learner.finish()
        });
        bar.finish_and_clear();
        (learned, "the demonstration".to_string(), Some(truth))
    } else {
        let dir = args.dir.as_ref().expect("clap requires DIR without --demo");
        let recording = match open_or_calibrate(dir, args.fps)? {
            Ok(recording) => recording,
            Err(reason) => {
                eprintln!("{}: cannot calibrate: {reason}", dir.display());
                return Ok(ExitCode::from(2));
            }
        };
        let bar = progress_bar(recording.len(), args.method);
        let learned =
            make(&recording.info).and_then(|l| learn_recording(&recording, l, |_| bar.inc(1)));
        bar.finish_and_clear();
        (learned, dir.display().to_string(), None)
    };
    let learned = match learned {
        Err(e @ LearnError::NothingPlaced { .. }) => return Ok(no_plan(e)),
        learned => learned.with_context(|| format!("cannot learn {what}"))?,
    };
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
        Err(e @ LearnError::Unlearned(_)) => return Ok(no_plan(e)),
        Err(e) => return Err(e.into()),
    };
    if plan.is_empty() {
        return Ok(no_plan(format!(
            "no brick was learned from {} frames: the {} still scenes show no brick placed on \
             the plate",
            learned.frames,
            learned.keyframes.len()
        )));
    }
    write_path(plan, &args.output, &WriteOptions::default())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    println!(
        "learned {} bricks from {} frames ({} keyframes) -> {}",
        plan.len(),
        learned.frames,
        learned.keyframes.len(),
        args.output.display()
    );
    let mut differs = false;
    if let Some(truth) = &truth {
        print!(
            "{}",
            lego::formats::write_string(plan, Format::TaskJson, &WriteOptions::default())
        );
        let comparison = lego::compare::compare(plan, truth);
        let loss = comparison.loss;
        println!(
            "compared with the demonstrated plan: {} of {} steps differ; L = {} (position {}, type {}, orientation {}), colour errors {}",
            comparison.differences.len(),
            plan.len().max(truth.len()),
            loss.total(),
            loss.position,
            loss.kind,
            loss.orientation,
            loss.colour
        );
        differs = !comparison.identical();
    }
    if !is_valid(plan)? {
        return Ok(ExitCode::from(1));
    }
    if let Some(dir) = &args.robot {
        let name = args.output.display().to_string();
        let built = super::robot::build_into(&name, &as_written(plan, &args.output), dir)?;
        if built != ExitCode::SUCCESS {
            return Ok(built);
        }
    }
    Ok(if differs {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

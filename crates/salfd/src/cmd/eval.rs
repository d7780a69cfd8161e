//! `salfd eval`: the paper's Tables I and II on fresh in-memory demonstrations of every task.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};
use learn::Method;
use learn::eval::{EvalOptions, Task, evaluate, markdown, overall, page, read_tasks, summarise};
use learn::{KeyframeJudge, LearnOptions, Rules};
use lego::generate::{GenerateOptions, random_plan_between};
use twin::SensorProfile;
use vision::Networks;

use super::learn::{load_networks, parse_method};
use super::outputs::writable_parent;
use super::ranges::{parse_count, parse_delta_s};
use super::render::parse_size;
use super::world_arg::read_world;

/// `--keyframes`: which judge finds the keyframes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Keyframes {
    /// Each method's own.
    Method,
    /// Frame differencing, for every method.
    Differencing,
}

/// `--ablate`: a rule of the methods that can be switched off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Rule {
    /// The candidates resting where the depth rose (the step's rise), beside the extractor's.
    DepthCandidates,
    /// The window's calibration registered against the twin's render of the plan so far.
    WindowRegistration,
    /// The brick taken duelling its rivals in shape on the observed depth (SaLfD).
    Duels,
    /// The brick taken in the colour its top shows against the twin (SaLfD and the baseline).
    ColourFromTop,
    /// That colour read under the room's light as the bricks read so far show it.
    RoomLight,
}

/// The rules on, `ablated` switched off.
fn rules_without(ablated: &[Rule]) -> Rules {
    let on = |rule| !ablated.contains(&rule);
    Rules {
        depth_candidates: on(Rule::DepthCandidates),
        window_registration: on(Rule::WindowRegistration),
        duels: on(Rule::Duels),
        colour_from_top: on(Rule::ColourFromTop),
        room_light: on(Rule::RoomLight),
    }
}

/// Arguments of `salfd eval`.
#[derive(clap::Args)]
pub struct Args {
    /// Task files, directories of them, or names of built-in examples (default: every built-in
    /// example).
    #[arg(long, num_args = 1..)]
    tasks: Vec<PathBuf>,
    /// The plans demonstrated when no --tasks are given: the built-in examples, or random plans
    /// (`salfd generate`'s, 8–20 bricks, up to 7 layers).
    #[arg(long, value_enum, default_value_t = Structures::Examples, conflicts_with = "tasks")]
    structures: Structures,
    /// How many random plans (`--structures random`).
    #[arg(long, default_value_t = 100, value_parser = parse_count)]
    count: usize,
    /// The seed of the first random plan; plan i has seed S + i.
    #[arg(long, default_value_t = 1_000_000)]
    structure_seed: u64,
    /// Trials per task.
    #[arg(long, default_value_t = 10)]
    trials: usize,
    /// The methods, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "baseline,lfd,salfd", value_parser = parse_method)]
    methods: Vec<Method>,
    /// A sensor profile (TOML) instead of the default.
    #[arg(long)]
    profile: Option<PathBuf>,
    /// The world every demonstration's set-up is drawn from: `default`, `randomized`,
    /// `heldout` or a TOML file (`salfd demo --print-world`).
    #[arg(long, default_value = "default")]
    world: String,
    /// Calibrate each demonstration from its first frames (as `salfd calibrate` does) instead
    /// of giving the methods the calibration recorded with it.
    #[arg(long)]
    calibrate: bool,
    /// Record colour with a colour sensor of its own at this size, WxH (an L515's: 70° x 43°,
    /// 15 mm beside the depth sensor) and register it to depth as a RealSense .bag's colour is
    /// read, instead of the twin's colour aligned to depth.
    #[arg(long, value_parser = parse_size)]
    colour_sensor: Option<(u32, u32)>,
    /// The seed every trial's seed is drawn from.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Verification threshold.
    #[arg(long, default_value_t = learn::DELTA_S, value_parser = parse_delta_s)]
    delta_s: f32,
    /// Which judge finds the keyframes: each method's own (the keyframe network for lfd and
    /// salfd), or frame differencing for every method (the keyframe network's ablation).
    #[arg(long, value_enum, default_value_t = Keyframes::Method)]
    keyframes: Keyframes,
    /// Rules of the methods to switch off, comma-separated, for an ablation.
    #[arg(long, value_enum, value_delimiter = ',')]
    ablate: Vec<Rule>,
    /// Network weights directory instead of the embedded weights.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Use freshly initialised (untrained) networks: for timing the pipeline only.
    #[arg(long, conflicts_with = "weights")]
    initial_weights: bool,
    /// Write every trial and the tables as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the results page (the command that made it, and the tables) as markdown here.
    #[arg(long)]
    markdown: Option<PathBuf>,
}

/// The plans `salfd eval` demonstrates when no --tasks are given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Structures {
    /// The built-in examples.
    Examples,
    /// Random plans.
    Random,
}

/// The random plans of `--structures random`: seeds `first .. first + count`, named by seed.
fn random_tasks(first: u64, count: usize) -> Result<Vec<Task>> {
    let options = GenerateOptions {
        max_layers: 7,
        ..GenerateOptions::default()
    };
    (first..first + count as u64)
        .map(|seed| {
            let structure = random_plan_between(seed, 8..=20, &options)
                .with_context(|| format!("random plan {seed}"))?;
            Ok(Task {
                name: format!("random-{seed}"),
                structure,
            })
        })
        .collect()
}

/// Writes `text` to `path` through a temporary file beside it.
fn write_atomically(path: &Path, text: &str) -> Result<()> {
    lego::atomic::write(path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Runs `salfd eval`.
pub fn run(args: Args) -> Result<ExitCode> {
    for path in args.json.iter().chain(&args.markdown) {
        writable_parent(path, "results")?;
    }
    let tasks = match (args.tasks.is_empty(), args.structures) {
        (false, _) => read_tasks(&args.tasks).map_err(anyhow::Error::msg)?,
        (true, Structures::Examples) => Task::examples(),
        (true, Structures::Random) => random_tasks(args.structure_seed, args.count)?,
    };
    if args.trials == 0 {
        bail!("--trials must be at least 1");
    }
    let profile = match &args.profile {
        Some(path) => SensorProfile::read(path).context("cannot read the profile")?,
        None => SensorProfile::default(),
    };
    let world = read_world(&args.world)?;
    let nets: Option<Networks> = if !args.methods.iter().any(|m| m.uses_networks()) {
        None
    } else if args.initial_weights {
        Some(Networks::initial(args.seed))
    } else {
        Some(load_networks(args.weights)?)
    };
    let options = EvalOptions {
        trials: args.trials,
        methods: args.methods.clone(),
        profile,
        world,
        calibrate: args.calibrate,
        colour_sensor: args
            .colour_sensor
            .map(|(w, h)| twin::recording::offset_colour_sensor(w, h)),
        seed: args.seed,
        learn: LearnOptions {
            delta_s: args.delta_s,
            keyframes: match args.keyframes {
                Keyframes::Method => KeyframeJudge::Method,
                Keyframes::Differencing => KeyframeJudge::Differencing,
            },
            rules: rules_without(&args.ablate),
            ..LearnOptions::new(Method::Salfd)
        },
    };
    let bar = ProgressBar::new((tasks.len() * args.trials) as u64).with_style(
        ProgressStyle::with_template("eval [{bar:40}] {pos}/{len} trials ({elapsed}, {eta}) {msg}")
            .expect("valid template"),
    );
    let trials = evaluate(&tasks, &options, nets.as_ref(), |t| {
        bar.set_message(format!("{} #{}", t.task, t.trial));
        bar.inc(1);
    });
    bar.finish_and_clear();
    let rows = summarise(&tasks, &trials, &args.methods);
    let table = markdown(&rows, &args.methods);
    println!("{table}");
    println!("{}", overall(&trials, &args.methods));
    if args.initial_weights {
        println!("(networks with initial, untrained weights: timings only)");
    }
    if let Some(path) = &args.json {
        let json = serde_json::json!({ "tables": rows, "trials": trials });
        write_atomically(path, &serde_json::to_string_pretty(&json)?)?;
    }
    if let Some(path) = &args.markdown {
        let command: Vec<String> = std::iter::once("salfd".to_string())
            .chain(std::env::args().skip(1))
            .collect();
        write_atomically(
            path,
            &page(&rows, &trials, &args.methods, &command.join(" ")),
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

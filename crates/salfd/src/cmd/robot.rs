//! `salfd robot PLAN -o DIR`: the FANUC programs that assemble the plan from storage and take it
//! apart again, checked sample by sample, optionally run in the simulated workcell.
//!
//! Pictures (rendered with the twin, [`robot::picture`]): `--stock FILE` also writes a picture of
//! the stocked storage plate to FILE with the extension `.png` (or `--stock-picture PATH`);
//! `--frames DIR` writes frames of the arm at work during the assembly: `pick.png`, `carry.png`,
//! `place.png` and `built.png` of step `--frame-step K` (the middle step by default), or, with
//! `--frame-count N`, `frame_0001.png`… at N moments evenly spaced in time.
//!
//! Exit codes: 0 written (and, with `--simulate`, simulated to the plan and back); 1 refused (not
//! buildable, out of reach, tool blocked, brick missing from storage) or simulated wrong;
//! 2 unreadable input.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use lego::Structure;
use lego::atomic::StagedDir;
use robot::export::{FILE_NAMES, write_all};
use robot::picture::{evenly, moment_picture, png_bytes, storage_picture, story, workcell_camera};
use robot::program::Options;
use robot::simulate::World;
use robot::storage::{paper_workcell, stock};
use robot::timeline::{Moment, Timeline};
use robot::workcell::Workcell;
use robot::{Built, RobotError, build_and_simulate};

use super::outputs::{writable_dir, writable_parent};
use super::plan_args::PlanArgs;
use super::render::parse_size;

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
    /// Where to write the picture of the stocked storage plate (default: the `--stock` file with
    /// the extension `.png`).
    #[arg(long, requires = "stock")]
    stock_picture: Option<PathBuf>,
    /// Write frames of the arm at work during the assembly to this folder (created if missing).
    #[arg(long)]
    frames: Option<PathBuf>,
    /// The step whose pick, carry and place the frames show (default: the middle step).
    #[arg(long, requires = "frames", conflicts_with = "frame_count")]
    frame_step: Option<usize>,
    /// Instead of one step's moments, N frames evenly spaced over the whole assembly.
    #[arg(long, requires = "frames", value_parser = clap::value_parser!(u32).range(1..=10000))]
    frame_count: Option<u32>,
    /// Size of the pictures, WxH.
    #[arg(long, default_value = "960x540", value_parser = parse_size)]
    picture_size: (u32, u32),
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
    let name = args.plan.plan.display().to_string();
    check_outputs(&args)?;
    let Some((plan, workcell)) = plan_and_workcell(&args, &name)? else {
        return Ok(ExitCode::from(1));
    };
    let options = Options {
        speed_scale: args.speed_scale,
    };
    let Some(built) = unless_refused(&name, build_and_simulate(&plan, &workcell, &options))? else {
        return Ok(ExitCode::from(1));
    };
    // The frames' moments are chosen before anything is written: a bad --frame-step writes nothing.
    let moments = match &args.frames {
        Some(_) => {
            let start = World {
                built: Vec::new(),
                stored: built.stored.clone(),
            };
            let timeline = Timeline::new(&built.programs.assembly, &workcell, start)?;
            Some(frame_moments(&args, &timeline, built.programs.plan.len())?)
        }
        None => None,
    };
    // The frames are rendered first, beside their folder, and moved in once the rest is written.
    let frames = match (&args.frames, &moments) {
        (Some(dir), Some(moments)) => Some(render_frames(&args, dir, moments, &workcell)?),
        _ => None,
    };
    if let Some(path) = &args.stock {
        write_stock(&args, &name, path, &workcell)?;
    }
    write_all(&args.output, &built.files)?;
    if let (Some(staged), Some(dir), Some(moments)) = (frames, &args.frames, &moments) {
        staged
            .commit()
            .with_context(|| format!("cannot write the frames into {}", dir.display()))?;
        println!(
            "{name}: {} frames of the assembly written to {}",
            moments.len(),
            dir.display()
        );
    }
    print_written(&name, &built, options.speed_scale, &args.output);
    Ok(if args.simulate {
        simulation_verdict(&name, &built)
    } else {
        ExitCode::SUCCESS
    })
}

/// Checks, before any work, that every output can be written where it is asked for.
fn check_outputs(args: &Args) -> Result<()> {
    writable_dir(&args.output, "programs")?;
    if let Some(dir) = &args.frames {
        writable_dir(dir, "frames")?;
    }
    if let Some(path) = &args.stock {
        writable_parent(path, "stocked workcell")?;
    }
    Ok(())
}

/// The plan and the workcell, its storage stocked for the plan with `--stock`; `None` once a
/// refusal is said.
fn plan_and_workcell(args: &Args, name: &str) -> Result<Option<(Structure, Workcell)>> {
    let mut plan = args.plan.read()?;
    let workcell = match &args.workcell {
        Some(path) => Workcell::read_path(path).context("cannot read the workcell")?,
        None => paper_workcell(),
    };
    if args.stock.is_none() {
        return Ok(Some((plan, workcell)));
    }
    match stock(&plan, &workcell) {
        Some(stocked) => {
            plan.bricks.iter_mut().for_each(|b| b.meta.brick_seq = None);
            Ok(Some((plan, stocked)))
        }
        None => {
            eprintln!("{name}: refused: the plan's bricks do not fit the reachable storage");
            Ok(None)
        }
    }
}

/// Builds `plan` with the robot in memory and writes its programs into `dir`, saying so: the
/// exit code as `salfd robot PLAN -o DIR --simulate` gives it (`name` names the plan).
pub(super) fn build_into(name: &str, plan: &Structure, dir: &Path) -> Result<ExitCode> {
    let options = Options::default();
    let Some(built) = unless_refused(name, build_and_simulate(plan, &paper_workcell(), &options))?
    else {
        return Ok(ExitCode::from(1));
    };
    write_all(dir, &built.files)?;
    print_written(name, &built, options.speed_scale, dir);
    Ok(simulation_verdict(name, &built))
}

/// The built plan, or `None` once a refusal is said (nothing is written then); an unreadable
/// input is an error.
fn unless_refused(name: &str, built: Result<Built, RobotError>) -> Result<Option<Built>> {
    match built {
        Ok(built) => Ok(Some(built)),
        Err(e @ RobotError::Io { .. }) => Err(e.into()),
        Err(e) => {
            eprintln!("{name}: refused: {e}; nothing written");
            if matches!(e, RobotError::MissingBrick { .. }) {
                eprintln!(
                    "{name}: `salfd robot {name} -o DIR --stock storage.json` lays out a storage \
                     holding exactly the plan's bricks"
                );
            }
            Ok(None)
        }
    }
}

/// Writes the stocked workcell to `path` and its storage plate's picture beside it.
fn write_stock(args: &Args, name: &str, path: &Path, workcell: &Workcell) -> Result<()> {
    let picture = args
        .stock_picture
        .clone()
        .unwrap_or_else(|| path.with_extension("png"));
    anyhow::ensure!(
        path != picture,
        "the stock picture would overwrite the workcell file {}",
        path.display()
    );
    let (w, h) = args.picture_size;
    let png = png_bytes(&storage_picture(workcell, w, h)?)?;
    lego::atomic::write(path, workcell.to_json().as_bytes())
        .with_context(|| format!("cannot write the workcell {}", path.display()))?;
    lego::atomic::write(&picture, &png)
        .with_context(|| format!("cannot write {}", picture.display()))?;
    println!(
        "{name}: storage for {} bricks written to {}, its picture to {}",
        workcell.slots.len(),
        path.display(),
        picture.display()
    );
    Ok(())
}

/// Says how long the programs take and where they were written.
fn print_written(name: &str, built: &Built, speed_scale: f64, dir: &Path) {
    let (assembly, disassembly) = (&built.programs.assembly, &built.programs.disassembly);
    let bricks = built.programs.plan.len();
    let n = bricks.max(1) as f64;
    println!(
        "{name}: {bricks} bricks; assembly {:.1} s ({:.2} s a brick, slowest {:.2} s), disassembly {:.1} s ({:.2} s a brick) at speed scale {speed_scale}",
        assembly.duration(),
        assembly.duration() / n,
        assembly.step_seconds.iter().cloned().fold(0.0, f64::max),
        disassembly.duration(),
        disassembly.duration() / n,
    );
    for i in 0..bricks {
        let of = |p: &robot::program::Program| {
            let e = p.path_errors[i];
            format!(
                "{:.2} s, off path {:.3} mm {:.3}°",
                p.step_seconds[i], e.mm, e.deg
            )
        };
        println!(
            "{name}: step {}: assembly {}; disassembly {}",
            i + 1,
            of(assembly),
            of(disassembly)
        );
    }
    for (program, which) in [(assembly, "assembly"), (disassembly, "disassembly")] {
        if let Some((step, error)) = program.worst_path_error() {
            println!(
                "{name}: {which}: on a brick the tool strays at most {:.3} mm and {:.3}° from its \
                 planned path (at step {step}; each step's in timing.json)",
                error.mm, error.deg
            );
        }
    }
    println!(
        "{name}: wrote {} to {}",
        FILE_NAMES.join(", "),
        dir.display()
    );
}

/// Says what the simulated run found: exit 0 when the build equals the plan and the storage is
/// restored, 1 otherwise.
fn simulation_verdict(name: &str, built: &Built) -> ExitCode {
    match &built.simulation {
        Ok(_) if built.simulated_right() => {
            println!("{name}: simulated: the build equals the plan and the storage is restored");
            ExitCode::SUCCESS
        }
        Ok(report) => {
            if !report.built_matches_plan {
                eprintln!("{name}: simulated: the build differs from the plan");
            }
            if !report.storage_restored {
                eprintln!("{name}: simulated: the storage is not as it was");
            }
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("{name}: {e}");
            ExitCode::from(1)
        }
    }
}

/// The moments the frames show (see the module notes), named.
fn frame_moments(
    args: &Args,
    timeline: &Timeline<'_>,
    steps: usize,
) -> Result<Vec<(String, Moment)>> {
    Ok(match args.frame_count {
        Some(n) => evenly(timeline, n as usize)
            .into_iter()
            .enumerate()
            .map(|(i, m)| (format!("frame_{:04}", i + 1), m))
            .collect(),
        None => {
            let step = args.frame_step.unwrap_or(steps.div_ceil(2));
            story(timeline, step)
                .with_context(|| format!("--frame-step {step}: the plan has {steps} steps"))?
                .into_iter()
                .map(|(name, m)| (name.to_string(), m))
                .collect()
        }
    })
}

/// Renders the frames of the arm at work, `NAME.png`, into a folder staged beside `dir`.
fn render_frames(
    args: &Args,
    dir: &Path,
    moments: &[(String, Moment)],
    workcell: &Workcell,
) -> Result<StagedDir> {
    let staged = StagedDir::beside(dir)
        .with_context(|| format!("cannot write the frames beside {}", dir.display()))?;
    let (w, h) = args.picture_size;
    let camera = workcell_camera(workcell, w, h);
    let bar = ProgressBar::new(moments.len() as u64).with_style(
        ProgressStyle::with_template("frames [{bar:40}] {pos}/{len}, eta {eta}")
            .expect("template is valid")
            .progress_chars("=> "),
    );
    for (name, moment) in moments {
        let file = format!("{name}.png");
        let png = png_bytes(&moment_picture(workcell, moment, &camera)?)?;
        std::fs::write(staged.path().join(&file), &png)
            .with_context(|| format!("cannot write {}", dir.join(&file).display()))?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(staged)
}

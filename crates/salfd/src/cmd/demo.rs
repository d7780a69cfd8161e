//! `salfd demo PLAN -o DIR`: a synthetic demonstration of a person building the plan, recorded
//! through the L515 sensor model in the Open3D / RealSense layout.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rgbd::bag::Compression;
use rgbd::{Camera, ColourFormat, Recording};
use twin::recording::{offset_colour_sensor, write_demonstration, write_demonstration_bag};
use twin::{DemoOptions, Demonstration, SensorProfile};

use super::outputs::writable_parent;
use super::plan_args::PlanArgs;
use super::ranges::{parse_fps, parse_seconds_per_brick};
use super::render::parse_size;
use super::verdict::objections;
use super::world_arg::read_world;

/// Arguments of `salfd demo`. The plan may be left out with `--print-profile` or
/// `--print-world`.
#[derive(clap::Args)]
#[command(mut_arg("plan", |a| a.required(false).required_unless_present_any(["print_profile", "print_world"])))]
pub struct Args {
    #[command(flatten)]
    plan: Option<PlanArgs>,
    /// The output directory (must not exist or be empty).
    #[arg(short, long, required_unless_present_any = ["print_profile", "print_world"])]
    output: Option<PathBuf>,
    /// Seed of every random choice (timeline, skin tone, calibration error, light, noise, and
    /// the set-up drawn from the world).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// A sensor profile (TOML); see --print-profile for every key.
    #[arg(long)]
    profile: Option<PathBuf>,
    /// The world the set-up is drawn from: `default`, `randomized`, `heldout` or a TOML file
    /// (see --print-world).
    #[arg(long, default_value = "default")]
    world: String,
    /// Frames per second (1 to 120).
    #[arg(long, default_value_t = 10.0, value_parser = parse_fps)]
    fps: f64,
    /// Image size, WxH (the L515's field of view at any size).
    #[arg(long, default_value = "640x480", value_parser = parse_size)]
    size: (u32, u32),
    /// Mean time the person takes per brick, seconds (1 to 60).
    #[arg(long, default_value_t = 5.0, value_parser = parse_seconds_per_brick)]
    seconds_per_brick: f64,
    /// Probability of a hand passing over the plate without placing, before each step.
    #[arg(long, default_value_t = 0.1)]
    pass_over: f64,
    /// Record a plan that cannot be built or falls (with a warning) instead of refusing it.
    #[arg(long)]
    allow_unbuildable: bool,
    /// Store colour as JPEG (quality 95) instead of PNG.
    #[arg(long)]
    jpeg: bool,
    /// Also write the demonstration as a RealSense .bag (the SDK's layout, LZ4-compressed) at
    /// this file: the directory's frames as written, without its calibration (learning the bag
    /// calibrates it, as a real camera's recording).
    #[arg(long)]
    bag: Option<PathBuf>,
    /// The .bag's colour from a colour sensor of its own at this size, WxH (an L515's: 70° x
    /// 43°, 15 mm beside the depth sensor), rendered at every frame, instead of the directory's
    /// colour aligned to depth.
    #[arg(long, requires = "bag", value_parser = parse_size)]
    bag_colour: Option<(u32, u32)>,
    /// Print the sensor profile (the default, or --profile's) with every key documented, and
    /// exit.
    #[arg(long)]
    print_profile: bool,
    /// Print the world (--world's) with every key documented, and exit.
    #[arg(long)]
    print_world: bool,
}

/// Runs `salfd demo`.
pub fn run(args: Args) -> Result<ExitCode> {
    let profile = match &args.profile {
        Some(path) => SensorProfile::read(path)?,
        None => SensorProfile::default(),
    };
    let world = read_world(&args.world)?;
    if args.print_profile || args.print_world {
        if args.print_profile {
            print!("{}", profile.documented_toml());
        }
        if args.print_world {
            print!("{}", world.documented_toml());
        }
        return Ok(ExitCode::SUCCESS);
    }
    anyhow::ensure!(
        (0.0..=1.0).contains(&args.pass_over),
        "--pass-over is a probability, got {}",
        args.pass_over
    );
    let (Some(plan), Some(output)) = (&args.plan, &args.output) else {
        anyhow::bail!("salfd demo needs a PLAN and -o DIR (or --print-profile, --print-world)");
    };
    if let Some(bag) = &args.bag {
        writable_parent(bag, "bag")?;
    }
    let structure = plan.read()?;
    if let Some(lines) = objections(&structure, &plan.plan.display().to_string())? {
        if !args.allow_unbuildable {
            for line in lines {
                eprintln!("{line}");
            }
            eprintln!(
                "refused: a person could not build this plan as written; --allow-unbuildable records it anyway; nothing written"
            );
            return Ok(ExitCode::from(1));
        }
        for line in lines {
            eprintln!("warning: {line}");
        }
        eprintln!(
            "warning: recording a plan that cannot be built as written (--allow-unbuildable)"
        );
    }
    let mut options = DemoOptions::new(structure.plate);
    options.seed = args.seed;
    options.fps = args.fps;
    options.calibration = Camera::overhead(structure.plate, args.size.0, args.size.1);
    options.profile = profile;
    options.world = world;
    options.behaviour.seconds_per_brick = args.seconds_per_brick;
    options.behaviour.pass_over_probability = args.pass_over;
    let demo = Demonstration::new(&structure, options);
    let bar = ProgressBar::new(demo.len() as u64).with_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames, {per_sec}, eta {eta}")
            .expect("template is valid")
            .progress_chars("=> "),
    );
    bar.set_message("rendering");
    let format = if args.jpeg {
        ColourFormat::Jpeg
    } else {
        ColourFormat::Png
    };
    let info = write_demonstration(&demo, output, format, &|n| bar.set_position(n as u64))
        .context("cannot write the demonstration")?;
    bar.finish_and_clear();
    if let Some(bag) = &args.bag {
        let recording = Recording::open(output).context("cannot read the demonstration back")?;
        bar.reset();
        bar.set_message("writing the .bag");
        let progress = |n: usize| bar.set_position(n as u64);
        match args.bag_colour {
            None => rgbd::bag::write_recording(&recording, bag, Compression::Lz4, &progress),
            Some((w, h)) => {
                let sensor = offset_colour_sensor(w, h);
                write_demonstration_bag(&demo, &recording, sensor, bag, &progress)
            }
        }
        .context("cannot write the .bag")?;
        bar.finish_and_clear();
        println!(
            "wrote {} (RealSense .bag, {} frames)",
            bag.display(),
            info.frames
        );
    }
    let real = demo.real().camera;
    let calibration = demo.calibration();
    println!(
        "wrote {} frames ({:.1} s at {} fps, {}x{}) of {} bricks to {}",
        info.frames,
        info.frames as f64 / info.fps,
        info.fps,
        args.size.0,
        args.size.1,
        structure.len(),
        output.display()
    );
    if demo.room().world != "default" {
        println!("world: {}", describe(demo.room()));
    }
    println!(
        "calibration error: {:.2} mm, {:.3}°, focal {:+.2}%",
        (real.pose.translation - calibration.pose.translation).length() * 1e3,
        real.pose.angle_to(&calibration.pose).to_degrees(),
        (real.intrinsics.fx / calibration.intrinsics.fx - 1.0) * 100.0
    );
    Ok(ExitCode::SUCCESS)
}

/// One line of what the world drew: camera distance and tilt, light, the person, the capture.
fn describe(room: &twin::Room) -> String {
    let light = room.lighting;
    let lights = 1 + light.fills.iter().filter(|f| f.is_on()).count();
    let camera = room.camera.map_or_else(
        || "camera as calibrated".to_string(),
        |pose| {
            let axis = pose.rotation.z_axis;
            format!(
                "camera {:.2} m up, {:.0}° from vertical",
                pose.translation.z,
                (-axis.z).clamp(-1.0, 1.0).acos().to_degrees()
            )
        },
    );
    format!(
        "{} ({camera}, {lights} light(s), person on the {:?} side{}{}{})",
        room.world,
        room.side,
        if room.glove.is_some() { ", gloves" } else { "" },
        if room.resting.is_some() {
            ", a resting hand"
        } else {
            ""
        },
        room.jpeg_quality
            .map_or(String::new(), |q| format!(", JPEG {q}")),
    )
}

//! `salfd bench TOPIC`: release-build benchmarks of the hot paths, printed as figures.

use std::process::ExitCode;

use anyhow::Result;
use clap::Subcommand;
use lego::formats::{self, Format, ReadOptions, WriteOptions};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};

use super::timing::median_time;

/// Arguments of `salfd bench`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    topic: Topic,
}

#[derive(Subcommand)]
enum Topic {
    /// Buildability checks of a large running-bond wall.
    Validate {
        /// Number of bricks in the wall.
        #[arg(long, default_value_t = 10_000)]
        bricks: usize,
    },
    /// Writing and reading a large wall in every plan format.
    Formats {
        /// Number of bricks in the wall.
        #[arg(long, default_value_t = 10_000)]
        bricks: usize,
    },
    /// Stability analysis of 50- and 250-brick structures and of every state of 50-brick plans.
    Stability,
    /// The robot's closed-form inverse kinematics on random reachable poses.
    Ik {
        /// Number of poses.
        #[arg(long, default_value_t = 100_000)]
        poses: usize,
    },
    /// Inference of the three networks: keyframe frames/s, extraction and verification per brick.
    Vision {
        /// Frames for the keyframe network.
        #[arg(long, default_value_t = 3000)]
        frames: usize,
        /// Frames per keyframe batch.
        #[arg(long, default_value_t = 30)]
        batch: usize,
        /// Bricks to extract and verify.
        #[arg(long, default_value_t = 50)]
        bricks: usize,
        /// Candidates verified per brick.
        #[arg(long, default_value_t = 5)]
        candidates: usize,
    },
    /// Learning a 30 fps recording of the temple from disk with every method, against real time.
    Learn(super::bench_learn::Args),
    /// Calibration from the still frames of twin demonstrations, against the true camera.
    Calibrate(super::bench_calibrate::Args),
    /// Writing and reading RealSense .bag recordings, colour aligned and from a sensor beside
    /// depth.
    Bag(super::bench_bag::Args),
    /// The robot's programs for random plans and the examples: seconds a brick, path errors,
    /// refusals.
    Robot(super::bench_robot::Args),
    /// RGB-D rendering of a fifty-brick scene at 640x480 and 96x96.
    Render {
        /// Frames at 640x480 per configuration (twenty times as many at 96x96).
        #[arg(long, default_value_t = 200)]
        frames: usize,
    },
}

/// Runs `salfd bench`.
pub fn run(args: Args) -> Result<ExitCode> {
    match args.topic {
        Topic::Validate { bricks } => bench_validate(bricks),
        Topic::Formats { bricks } => bench_formats(bricks)?,
        Topic::Stability => super::bench_stability::run()?,
        Topic::Ik { poses } => bench_ik(poses),
        Topic::Vision {
            frames,
            batch,
            bricks,
            candidates,
        } => bench_vision(frames, batch, bricks, candidates),
        Topic::Render { frames } => super::bench_render::run(frames),
        Topic::Learn(args) => super::bench_learn::run(args)?,
        Topic::Calibrate(args) => super::bench_calibrate::run(args)?,
        Topic::Bag(args) => super::bench_bag::run(args)?,
        Topic::Robot(args) => super::bench_robot::run(args)?,
    }
    Ok(ExitCode::SUCCESS)
}

/// A running-bond wall of 2x4 bricks, 20 x 20 bricks a layer, alternate layers shifted by two
/// studs, laid layer by layer: buildable, `n` bricks in all.
pub fn wall(n: usize) -> Structure {
    const PER_ROW: u32 = 20;
    let plate = Plate {
        width: PER_ROW * 2,
        depth: PER_ROW * 4 + 2,
    };
    let bricks = (0..n as u32)
        .map(|i| {
            let layer = i / (PER_ROW * PER_ROW);
            let (row, col) = ((i / PER_ROW) % PER_ROW, i % PER_ROW);
            Brick::new(
                BrickKind::B2x4,
                Colour::ALL[(i % 11) as usize],
                col * 2,
                row * 4 + 2 * (layer % 2),
                layer + 1,
                Orientation::AlongY,
            )
        })
        .collect();
    Structure::new(plate, bricks)
}

fn bench_validate(bricks: usize) {
    let structure = wall(bricks);
    let report = lego::buildability::check(&structure);
    let t = median_time(|| lego::buildability::check(&structure));
    println!(
        "validate: {} bricks, {} layers, plate {}x{}: {:.2} ms ({:.0} ns/brick), buildable: {}",
        structure.len(),
        structure.top_layer(),
        structure.plate.width,
        structure.plate.depth,
        t.as_secs_f64() * 1e3,
        t.as_nanos() as f64 / bricks.max(1) as f64,
        report.is_buildable()
    );
}

fn bench_formats(bricks: usize) -> Result<()> {
    let structure = wall(bricks);
    let read_options = ReadOptions {
        plate: structure.plate,
        ..ReadOptions::default()
    };
    for format in Format::ALL {
        let write = || formats::write_string(&structure, format, &WriteOptions::default());
        let text = write();
        let read = || formats::read_str(&text, format, "bench", &read_options);
        anyhow::ensure!(
            read()? == format.kept(&structure),
            "{} does not read back what it wrote",
            format.name()
        );
        let (tw, tr) = (median_time(write), median_time(read));
        println!(
            "{:>4}: {} bricks, {} KiB: write {:.2} ms, read {:.2} ms ({:.0} ns/brick)",
            format.name(),
            structure.len(),
            text.len() / 1024,
            tw.as_secs_f64() * 1e3,
            tr.as_secs_f64() * 1e3,
            tr.as_nanos() as f64 / bricks.max(1) as f64
        );
    }
    Ok(())
}

fn bench_ik(poses: usize) {
    let f = robot::bench::ik(poses, 7);
    println!(
        "ik: {} poses: {:.2} µs a solve (slowest batch of 1000: {:.2} µs), {:.1} solutions within the limits a pose, FK∘IK error at most {:.1e} m",
        f.poses, f.mean_us, f.worst_batch_us, f.mean_solutions, f.max_position_error
    );
}

fn bench_vision(frames: usize, batch: usize, bricks: usize, candidates: usize) {
    let keyframe = vision::bench::keyframe(frames, batch);
    println!(
        "keyframe: {} frames in batches of {}: {:.0} frames/s ({:.3} ms/frame)",
        keyframe.frames,
        keyframe.batch,
        keyframe.frames_per_s(),
        keyframe.elapsed.as_secs_f64() * 1e3 / keyframe.frames.max(1) as f64
    );
    let brick = vision::bench::brick(bricks, candidates);
    println!(
        "brick: {} bricks: extraction + ranking {:.2} ms, twin renders of {} candidates {:.2} ms, \
         their verification {:.2} ms, together {:.2} ms per brick",
        brick.bricks,
        brick.extract.as_secs_f64() * 1e3,
        brick.candidates,
        brick.render.as_secs_f64() * 1e3,
        brick.verify.as_secs_f64() * 1e3,
        (brick.extract + brick.render + brick.verify).as_secs_f64() * 1e3
    );
}

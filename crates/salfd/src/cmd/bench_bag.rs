//! `salfd bench bag`: writing and reading RealSense bags of a demonstration's frames, colour
//! aligned to depth and from a 1280x720 colour sensor beside it (registered when read).

use std::time::Instant;

use anyhow::{Context, Result};
use lego::Plate;
use rgbd::bag::{BagStreams, Compression, RealSenseWriter};
use rgbd::{Recording, RgbdFrame};
use twin::recording::offset_colour_sensor;

/// Arguments of `salfd bench bag`.
#[derive(clap::Args)]
pub struct Args {
    /// Frames per bag (640x480 depth).
    #[arg(long, default_value_t = 300)]
    frames: usize,
}

/// Runs the benchmark: per configuration, frames written and read per second.
pub fn run(args: Args) -> Result<()> {
    let plan = lego::examples::find("spiral")
        .expect("the spiral is built in")
        .structure();
    let demo = twin::Demonstration::new(&plan, twin::DemoOptions::new(plan.plate));
    let source: Vec<RgbdFrame> = demo.frames().take(args.frames).map(|f| f.rgbd).collect();
    let depth_k = demo.calibration().intrinsics;
    let dir = tempfile::tempdir().context("cannot make a temporary folder")?;
    println!("{} frames of 640x480 depth, LZ4 chunks", source.len());
    for (name, sensor) in [
        ("colour aligned to depth", None),
        (
            "colour 1280x720 beside depth",
            Some(offset_colour_sensor(1280, 720)),
        ),
    ] {
        let colour_sensor = sensor.unwrap_or(rgbd::bag::ColourSensor::aligned(depth_k));
        let ck = colour_sensor.intrinsics;
        let colour = vec![128u8; 3 * ck.width as usize * ck.height as usize];
        let path = dir.path().join("bench.bag");
        let streams = BagStreams {
            depth: depth_k,
            colour: colour_sensor,
            fps: 30.0,
        };
        let start = Instant::now();
        let mut writer = RealSenseWriter::create(&path, streams, Compression::Lz4)?;
        for frame in &source {
            let frame_colour = if sensor.is_none() {
                &frame.colour
            } else {
                &colour
            };
            writer.push(&frame.depth, frame_colour)?;
        }
        writer.finish()?;
        let write_fps = source.len() as f64 / start.elapsed().as_secs_f64();
        let bytes = std::fs::metadata(&path)?.len();
        let start = Instant::now();
        let recording = Recording::open_uncalibrated(&path, 30.0, Plate::STANDARD)?;
        let opened_s = start.elapsed().as_secs_f64();
        for index in 0..recording.len() {
            std::hint::black_box(recording.read_frame(index)?);
        }
        let read_fps = recording.len() as f64 / start.elapsed().as_secs_f64();
        println!(
            "{name:30} write {write_fps:6.1} frames/s  open {:5.1} ms  read {read_fps:6.1} frames/s \
             (colour and depth)  {:.2} MB/frame",
            opened_s * 1e3,
            bytes as f64 / 1e6 / source.len() as f64
        );
    }
    Ok(())
}

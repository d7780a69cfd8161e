//! `salfd calibrate RECORDING`: the camera → plate pose found from the recording's first,
//! still frames, written as its `recording.json`, with a picture of the found studs over the
//! first frame for a person to check.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use glam::DVec3;
use image::{Rgb, RgbImage};
use lego::Plate;
use lego::catalogue::STUD_PITCH;
use rgbd::calibrate::{CalibrateOptions, Calibration, Corner, STILL_FRAMES, calibrate};
use rgbd::{Camera, Recording};

use super::outputs::writable_parent;
use super::plan_args::parse_plate;
use super::ranges::parse_fps;
use rgbd::recording::{calibration_path, intrinsics_path, is_bag};

/// Arguments of `salfd calibrate`.
#[derive(clap::Args)]
pub struct Args {
    /// The recording: a directory (color/, depth/, camera_intrinsic.json; any recording.json is
    /// ignored and replaced) or a RealSense .bag.
    recording: PathBuf,
    /// Where to write the calibrated recording.json (default: inside the recording's
    /// directory, or beside its .bag as NAME.recording.json).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// The plate's size in studs, WxD.
    #[arg(long, default_value = "48x48", value_parser = parse_plate)]
    plate: Plate,
    /// The plate corner of stud cell (0, 0) as the image shows it: top-left, top-right,
    /// bottom-left or bottom-right.
    #[arg(long, default_value = "top-right", value_parser = parse_corner)]
    origin: Corner,
    /// The recording's frames per second (1 to 120; a .bag's come from its timestamps).
    #[arg(long, default_value_t = 15.0, value_parser = parse_fps)]
    fps: f64,
    /// Still frames at the start to calibrate from (nothing may move in them).
    #[arg(long, default_value_t = STILL_FRAMES)]
    still_frames: usize,
    /// The picture of the found studs over the first frame (default: calibration.png inside
    /// the recording's directory, or NAME.calibration.png beside its .bag).
    #[arg(long)]
    picture: Option<PathBuf>,
}

fn parse_corner(text: &str) -> Result<Corner, String> {
    text.parse()
}

/// Runs `salfd calibrate`.
pub fn run(args: Args) -> Result<ExitCode> {
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| calibration_path(&args.recording));
    let picture = args.picture.clone().unwrap_or_else(|| {
        if is_bag(&args.recording) {
            args.recording.with_extension("calibration.png")
        } else {
            args.recording.join("calibration.png")
        }
    });
    writable_parent(&output, "calibration")?;
    writable_parent(&picture, "picture")?;
    let recording = Recording::open_uncalibrated(&args.recording, args.fps, args.plate)?;
    let options = CalibrateOptions {
        plate: args.plate,
        origin: args.origin,
    };
    let found = calibrate_recording(&recording, args.still_frames, &options)?;
    let first = recording.read_frame(0)?.colour_image();
    match found {
        Ok(calibration) => {
            save(&overlay(first, &calibration.camera, args.plate), &picture)?;
            if (calibration.focal_scale - 1.0).abs() > FOCAL_TOLERANCE {
                refine_focal(&args.recording, &calibration)?;
            }
            recording
                .with_camera(calibration.camera)
                .info
                .write(&output)?;
            report(&calibration, &output, &picture);
            Ok(ExitCode::SUCCESS)
        }
        Err(reason) => {
            save(&first, &picture)?;
            eprintln!(
                "{}: cannot calibrate: {reason}; see {} (nothing else written)",
                args.recording.display(),
                picture.display()
            );
            Ok(ExitCode::from(2))
        }
    }
}

/// Calibrates `recording` from its first `still` frames: the found calibration, or why not.
pub fn calibrate_recording(
    recording: &Recording,
    still: usize,
    options: &CalibrateOptions,
) -> Result<Result<Calibration, String>> {
    let frames = (0..still.clamp(1, recording.len()))
        .map(|i| recording.read_frame(i))
        .collect::<Result<Vec<_>, _>>()?;
    let info = &recording.info;
    Ok(calibrate(
        &frames,
        &info.camera.intrinsics,
        info.depth_unit_m,
        options,
    ))
}

/// A focal length off by more than this is corrected in the recording's intrinsics.
const FOCAL_TOLERANCE: f64 = 5e-4;

/// Writes the found focal length into the recording's `camera_intrinsic.json`, keeping the
/// stated one beside it as `camera_intrinsic.stated.json` (once: a second calibration keeps
/// the first stated file); a .bag keeps its stated intrinsics inside and gets the found ones
/// beside it as NAME.camera_intrinsic.json.
fn refine_focal(dir: &Path, calibration: &Calibration) -> Result<()> {
    let current = intrinsics_path(dir);
    let stated = if is_bag(dir) {
        dir.to_path_buf()
    } else {
        dir.join("camera_intrinsic.stated.json")
    };
    if !stated.exists() {
        std::fs::copy(&current, &stated).with_context(|| {
            format!("cannot keep the stated intrinsics as {}", stated.display())
        })?;
    }
    rgbd::recording::write_intrinsics(&current, &calibration.camera.intrinsics)?;
    println!(
        "focal length {:+.2} % from the stated one: wrote it into {} (the stated one is in {})",
        (calibration.focal_scale - 1.0) * 100.0,
        current.display(),
        stated.display()
    );
    Ok(())
}

fn report(calibration: &Calibration, output: &Path, picture: &Path) {
    let pose = calibration.camera.pose;
    let centre = pose.to_camera(DVec3::ZERO);
    println!(
        "calibrated: camera {:.3} m from the plate's origin corner; {} of 4 edges in view, \
         stud contrast {:.2}, lattice fit RMS {:.2} mm, plate top RMS {:.2} mm between the \
         studs ({} points)",
        centre.length(),
        calibration.edges_seen,
        calibration.lattice_contrast,
        calibration.lattice_rms_mm,
        calibration.plane_rms_mm,
        calibration.plate_points
    );
    println!(
        "wrote {} and {} (check that the dots sit on the studs)",
        output.display(),
        picture.display()
    );
}

/// The first frame with the found stud centres dotted and the plate's outline drawn, the
/// origin's corner marked.
fn overlay(mut image: RgbImage, camera: &Camera, plate: Plate) -> RgbImage {
    let mut dot = |p: DVec3, colour: Rgb<u8>, radius: i64| {
        let Some((u, v, _)) = camera.project(p) else {
            return;
        };
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                let (x, y) = (u.round() as i64 + dx, v.round() as i64 + dy);
                if (0..i64::from(image.width())).contains(&x)
                    && (0..i64::from(image.height())).contains(&y)
                {
                    image.put_pixel(x as u32, y as u32, colour);
                }
            }
        }
    };
    let pitch = STUD_PITCH;
    let stud_top = 0.0017;
    for i in 0..plate.width {
        for j in 0..plate.depth {
            let centre = DVec3::new(
                (f64::from(i) + 0.5) * pitch,
                (f64::from(j) + 0.5) * pitch,
                stud_top,
            );
            dot(centre, Rgb([255, 0, 255]), 0);
        }
    }
    let (w, d) = (
        f64::from(plate.width) * pitch,
        f64::from(plate.depth) * pitch,
    );
    let corners = [[0.0, 0.0], [w, 0.0], [w, d], [0.0, d], [0.0, 0.0]];
    for pair in corners.windows(2) {
        for k in 0..=200 {
            let t = f64::from(k) / 200.0;
            let p = DVec3::new(
                pair[0][0] + (pair[1][0] - pair[0][0]) * t,
                pair[0][1] + (pair[1][1] - pair[0][1]) * t,
                0.0,
            );
            dot(p, Rgb([0, 255, 255]), 0);
        }
    }
    dot(DVec3::ZERO, Rgb([255, 255, 0]), 3);
    image
}

fn save(image: &RgbImage, path: &Path) -> Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .context("cannot encode the picture")?;
    lego::atomic::write(path, &bytes).with_context(|| format!("cannot write {}", path.display()))
}

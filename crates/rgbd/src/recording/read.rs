//! Reading a recording: checked when opened (files present, numbered without gaps, metadata
//! within range, every frame image whole and of the right size and colour type by its header;
//! a RealSense .bag's streams and index), then streamed frame by frame.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::check::{FrameKind, check_frame, check_size};
use super::json::RecordingJson;
use super::layout::{
    COLOUR_DIR, DEPTH_DIR, INTRINSIC_FILE, IntrinsicJson, RECORDING_FILE, RecordingInfo,
};
use crate::bag::{ColourSensor, RealSenseBag};
use crate::camera::{Camera, Intrinsics};
use crate::error::RgbdError;
use crate::frame::RgbdFrame;
use lego::Plate;

/// An opened recording.
#[derive(Clone, Debug)]
pub struct Recording {
    /// Where it is: its directory, or its `.bag` file.
    pub path: PathBuf,
    /// What it states about itself.
    pub info: RecordingInfo,
    frames: Frames,
}

/// Where a recording's frames come from.
#[derive(Clone, Debug)]
enum Frames {
    /// A directory's numbered images.
    Files {
        colour: Vec<PathBuf>,
        depth: Vec<PathBuf>,
    },
    /// A RealSense bag's streams.
    Bag(Arc<RealSenseBag>),
}

/// True when `path` names a RealSense `.bag` file rather than a recording directory.
pub fn is_bag(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("bag"))
}

/// Where the calibration (`recording.json`) of the recording at `path` is: inside its directory,
/// or beside its `.bag` as `NAME.recording.json`.
pub fn calibration_path(path: &Path) -> PathBuf {
    if is_bag(path) {
        path.with_extension(RECORDING_FILE)
    } else {
        path.join(RECORDING_FILE)
    }
}

/// Where corrected intrinsics of the recording at `path` are kept: its `camera_intrinsic.json`,
/// or beside its `.bag` as `NAME.camera_intrinsic.json` (which then replaces the bag's own).
pub fn intrinsics_path(path: &Path) -> PathBuf {
    if is_bag(path) {
        path.with_extension(INTRINSIC_FILE)
    } else {
        path.join(INTRINSIC_FILE)
    }
}

/// Reads the JSON file at `path` as a `T`, naming the file in any error.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, RgbdError> {
    let text = fs::read_to_string(path).map_err(|e| RgbdError::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| RgbdError::malformed(path, e.to_string()))
}

/// The frame images of one folder, in index order: names must be `NNNNNN.ext` with an accepted
/// extension and the indices 0, 1, 2, … without gaps.
fn frame_files(dir: &Path, extensions: &[&str]) -> Result<Vec<PathBuf>, RgbdError> {
    let entries = fs::read_dir(dir).map_err(|e| RgbdError::io(dir, e))?;
    let mut indexed = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| RgbdError::io(dir, e))?.path();
        let (Some(stem), Some(ext)) = (
            path.file_stem().and_then(|s| s.to_str()),
            path.extension().and_then(|s| s.to_str()),
        ) else {
            continue;
        };
        if !extensions.contains(&ext.to_ascii_lowercase().as_str()) {
            continue;
        }
        let index: usize = stem.parse().map_err(|_| {
            RgbdError::malformed(
                &path,
                "frame files must be named by their number, e.g. 000000.png",
            )
        })?;
        indexed.push((index, path));
    }
    indexed.sort();
    for (expected, (index, path)) in indexed.iter().enumerate() {
        if *index != expected {
            let missing = dir.join(format!("{expected:06}"));
            return Err(RgbdError::malformed(
                &missing,
                format!(
                    "frame {expected} is missing (the next frame is {})",
                    path.display()
                ),
            ));
        }
        if indexed
            .get(expected + 1)
            .is_some_and(|(next, _)| next == index)
        {
            return Err(RgbdError::malformed(
                path,
                format!("frame {index} appears twice"),
            ));
        }
    }
    Ok(indexed.into_iter().map(|(_, p)| p).collect())
}

impl Recording {
    /// Opens the recording at `path`: a directory, or a `.bag` with its calibration beside it
    /// ([`calibration_path`]).
    pub fn open(path: &Path) -> Result<Recording, RgbdError> {
        let (intrinsics, frames) = frames_of(path)?;
        let recording_path = calibration_path(path);
        let json: RecordingJson = read_json(&recording_path)?;
        let info = RecordingInfo {
            colour_sensor: frames.colour_sensor(),
            ..RecordingInfo::from_json(json, intrinsics, &recording_path)?
        };
        let count = frames.len();
        if count != info.frames {
            return Err(RgbdError::malformed(
                &recording_path,
                format!(
                    "states {} frames but the recording holds {count}",
                    info.frames
                ),
            ));
        }
        Ok(Recording {
            path: path.to_path_buf(),
            info,
            frames,
        })
    }

    /// Opens the frames and intrinsics at `path` without a `recording.json` (a recording as
    /// Open3D's RealSense recorder or the RealSense SDK writes it) on `plate`, at the frame rate
    /// of its timestamps where it has them (a .bag) and `fps` otherwise. Its camera pose is the
    /// default set-up's until [`Recording::with_camera`] gives it a calibrated one.
    pub fn open_uncalibrated(path: &Path, fps: f64, plate: Plate) -> Result<Recording, RgbdError> {
        let (intrinsics, frames) = frames_of(path)?;
        let fps = frames.fps().unwrap_or(fps);
        let camera = Camera {
            intrinsics,
            pose: Camera::default_for(plate).pose,
        };
        Ok(Recording {
            path: path.to_path_buf(),
            info: RecordingInfo {
                colour_sensor: frames.colour_sensor(),
                ..RecordingInfo::new(camera, fps, frames.len(), plate)
            },
            frames,
        })
    }

    /// The recording with `camera` (intrinsics and pose) as its calibration; its image size
    /// stays the frames'.
    pub fn with_camera(mut self, camera: Camera) -> Recording {
        let (width, height) = (
            self.info.camera.intrinsics.width,
            self.info.camera.intrinsics.height,
        );
        self.info.camera = camera;
        self.info.camera.intrinsics.width = width;
        self.info.camera.intrinsics.height = height;
        self
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// True when there are no frames (never for an opened recording).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Reads frame `index`.
    pub fn read_frame(&self, index: usize) -> Result<RgbdFrame, RgbdError> {
        if let Frames::Bag(bag) = &self.frames {
            let k = &self.info.camera.intrinsics;
            let (colour, depth) = bag.read_frame(index, k)?;
            return Ok(RgbdFrame {
                width: k.width,
                height: k.height,
                colour,
                depth,
            });
        }
        let mut frame = self.read_colour(index)?;
        frame.depth = self.read_depth(index)?;
        Ok(frame)
    }

    /// True when reading a frame's colour needs its depth (a bag whose colour sensor sits beside
    /// depth: the colour is registered through it); [`Recording::read_frame`] then costs no more
    /// than [`Recording::read_colour`].
    pub fn colour_needs_depth(&self) -> bool {
        self.frames.colour_sensor().is_some()
    }

    /// Reads frame `index`'s colour image only; its depth reads 0 (no return) everywhere. For
    /// readers that look at depth in a few frames only ([`Recording::read_depth`]): decoding
    /// the depth image is much of the cost of reading a frame.
    pub fn read_colour(&self, index: usize) -> Result<RgbdFrame, RgbdError> {
        let path = match &self.frames {
            Frames::Files { colour, .. } => &colour[index],
            Frames::Bag(bag) => {
                let k = &self.info.camera.intrinsics;
                let depth = vec![0; k.width as usize * k.height as usize];
                return Ok(RgbdFrame {
                    width: k.width,
                    height: k.height,
                    colour: bag.read_colour(index, k)?,
                    depth,
                });
            }
        };
        let colour = image::open(path).map_err(|e| RgbdError::malformed(path, e.to_string()))?;
        FrameKind::Colour.check_colour_type(path, colour.color())?;
        let colour = colour.into_rgb8();
        check_size(path, colour.dimensions(), &self.info.camera.intrinsics)?;
        let (w, h) = colour.dimensions();
        let depth = image::ImageBuffer::new(w, h);
        Ok(RgbdFrame::from_images(colour, depth).expect("sizes agree"))
    }

    /// Reads frame `index`'s depth image, in depth counts row by row.
    pub fn read_depth(&self, index: usize) -> Result<Vec<u16>, RgbdError> {
        let path = match &self.frames {
            Frames::Files { depth, .. } => &depth[index],
            Frames::Bag(bag) => return bag.read_depth(index),
        };
        let depth = image::open(path).map_err(|e| RgbdError::malformed(path, e.to_string()))?;
        FrameKind::Depth.check_colour_type(path, depth.color())?;
        let depth = depth.into_luma16();
        check_size(path, depth.dimensions(), &self.info.camera.intrinsics)?;
        Ok(depth.into_raw())
    }

    /// Every frame in order, read one at a time.
    pub fn frames(&self) -> impl Iterator<Item = Result<RgbdFrame, RgbdError>> + '_ {
        (0..self.len()).map(|i| self.read_frame(i))
    }
}

impl Frames {
    fn len(&self) -> usize {
        match self {
            Frames::Files { colour, .. } => colour.len(),
            Frames::Bag(bag) => bag.len(),
        }
    }

    /// The colour sensor whose colour is registered to depth as frames are read, where the
    /// frames' colour is not aligned to depth.
    fn colour_sensor(&self) -> Option<ColourSensor> {
        match self {
            Frames::Files { .. } => None,
            Frames::Bag(bag) => bag.colour_sensor(),
        }
    }

    /// The frame rate of the frames' timestamps, where they have them.
    fn fps(&self) -> Option<f64> {
        match self {
            Frames::Files { .. } => None,
            Frames::Bag(bag) => Some(bag.fps()),
        }
    }
}

/// The depth intrinsics and the frames of the recording at `path`: a checked `.bag`, or a
/// directory's checked colour and depth frame files. Corrected intrinsics beside a `.bag`
/// ([`intrinsics_path`]) replace its own.
fn frames_of(path: &Path) -> Result<(Intrinsics, Frames), RgbdError> {
    if is_bag(path) {
        let bag = RealSenseBag::open(path)?;
        let corrected = intrinsics_path(path);
        let intrinsics = if corrected.exists() {
            let k = read_json::<IntrinsicJson>(&corrected)?.intrinsics(&corrected)?;
            let stated = bag.depth_intrinsics();
            if (k.width, k.height) != (stated.width, stated.height) {
                return Err(RgbdError::malformed(
                    &corrected,
                    format!(
                        "is for {}x{} images but {}'s depth is {}x{}",
                        k.width,
                        k.height,
                        path.display(),
                        stated.width,
                        stated.height
                    ),
                ));
            }
            k
        } else {
            bag.depth_intrinsics()
        };
        return Ok((intrinsics, Frames::Bag(Arc::new(bag))));
    }
    let (intrinsics, colour, depth) = files_of(path)?;
    Ok((intrinsics, Frames::Files { colour, depth }))
}

/// The intrinsics and the checked colour and depth frame files of the recording in `dir`.
fn files_of(dir: &Path) -> Result<(Intrinsics, Vec<PathBuf>, Vec<PathBuf>), RgbdError> {
    if !dir.is_dir() {
        return Err(RgbdError::malformed(dir, "is not a recording directory"));
    }
    let intrinsic_path = dir.join(INTRINSIC_FILE);
    let intrinsics = read_json::<IntrinsicJson>(&intrinsic_path)?.intrinsics(&intrinsic_path)?;
    let colour = frame_files(&dir.join(COLOUR_DIR), &["png", "jpg", "jpeg"])?;
    let depth = frame_files(&dir.join(DEPTH_DIR), &["png"])?;
    if colour.len() != depth.len() {
        let (longer, n) = if colour.len() > depth.len() {
            (&colour, depth.len())
        } else {
            (&depth, colour.len())
        };
        return Err(RgbdError::malformed(
            &longer[n],
            format!(
                "has no partner: {} colour frames but {} depth frames",
                colour.len(),
                depth.len()
            ),
        ));
    }
    if colour.is_empty() {
        return Err(RgbdError::malformed(
            &dir.join(COLOUR_DIR),
            "holds no frames",
        ));
    }
    for (colour, depth) in colour.iter().zip(&depth) {
        check_frame(colour, FrameKind::Colour, &intrinsics)?;
        check_frame(depth, FrameKind::Depth, &intrinsics)?;
    }
    Ok((intrinsics, colour, depth))
}

//! Reading a recording: checked when opened (files present, numbered without gaps, metadata
//! within range, every frame image whole and of the right size and colour type by its header),
//! then streamed frame by frame.

use std::fs;
use std::path::{Path, PathBuf};

use super::check::{FrameKind, check_frame, check_size};
use super::json::RecordingJson;
use super::layout::{
    COLOUR_DIR, DEPTH_DIR, INTRINSIC_FILE, IntrinsicJson, RECORDING_FILE, RecordingInfo,
};
use crate::camera::{Camera, Intrinsics};
use crate::error::RgbdError;
use crate::frame::RgbdFrame;
use lego::Plate;

/// An opened recording.
#[derive(Clone, Debug)]
pub struct Recording {
    /// The recording's directory.
    pub dir: PathBuf,
    /// What it states about itself.
    pub info: RecordingInfo,
    colour: Vec<PathBuf>,
    depth: Vec<PathBuf>,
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
    /// Opens the recording in `dir`.
    pub fn open(dir: &Path) -> Result<Recording, RgbdError> {
        let (intrinsics, colour, depth) = frames_of(dir)?;
        let recording_path = dir.join(RECORDING_FILE);
        let json: RecordingJson = read_json(&recording_path)?;
        let info = RecordingInfo::from_json(json, intrinsics, &recording_path)?;
        if colour.len() != info.frames {
            return Err(RgbdError::malformed(
                &recording_path,
                format!(
                    "states {} frames but color/ and depth/ hold {}",
                    info.frames,
                    colour.len()
                ),
            ));
        }
        Ok(Recording {
            dir: dir.to_path_buf(),
            info,
            colour,
            depth,
        })
    }

    /// Opens the frames and intrinsics in `dir` without its `recording.json` (a recording as
    /// Open3D's RealSense recorder writes it), at `fps` on `plate`. Its camera pose is the
    /// default set-up's until [`Recording::with_camera`] gives it a calibrated one.
    pub fn open_uncalibrated(dir: &Path, fps: f64, plate: Plate) -> Result<Recording, RgbdError> {
        let (intrinsics, colour, depth) = frames_of(dir)?;
        let camera = Camera {
            intrinsics,
            pose: Camera::default_for(plate).pose,
        };
        Ok(Recording {
            dir: dir.to_path_buf(),
            info: RecordingInfo::new(camera, fps, colour.len(), plate),
            colour,
            depth,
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
        self.colour.len()
    }

    /// True when there are no frames (never for an opened recording).
    pub fn is_empty(&self) -> bool {
        self.colour.is_empty()
    }

    /// Reads frame `index`.
    pub fn read_frame(&self, index: usize) -> Result<RgbdFrame, RgbdError> {
        let mut frame = self.read_colour(index)?;
        frame.depth = self.read_depth(index)?;
        Ok(frame)
    }

    /// Reads frame `index`'s colour image only; its depth reads 0 (no return) everywhere. For
    /// readers that look at depth in a few frames only ([`Recording::read_depth`]): decoding
    /// the depth image is much of the cost of reading a frame.
    pub fn read_colour(&self, index: usize) -> Result<RgbdFrame, RgbdError> {
        let path = &self.colour[index];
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
        let path = &self.depth[index];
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

/// The intrinsics and the checked colour and depth frame files of the recording in `dir`.
fn frames_of(dir: &Path) -> Result<(Intrinsics, Vec<PathBuf>, Vec<PathBuf>), RgbdError> {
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

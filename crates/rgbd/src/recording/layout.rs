//! The JSON files of a recording.

use std::path::Path;

use glam::{DMat3, DVec3};
use lego::Plate;
use lego::catalogue::STUD_PITCH;
use serde::{Deserialize, Serialize};

use super::bounds;
use super::json::{PlateJson, PoseJson, RecordingJson};
use super::write::write_json_atomically;
use crate::bag::ColourSensor;
use crate::camera::{Camera, DEPTH_UNIT_M, Intrinsics, Pose};
use crate::error::RgbdError;

/// File names inside a recording directory.
pub(super) const COLOUR_DIR: &str = "color";
pub(super) const DEPTH_DIR: &str = "depth";
/// The intrinsics' file name inside a recording directory (Open3D's).
pub const INTRINSIC_FILE: &str = "camera_intrinsic.json";
/// The calibration and metadata's file name inside a recording directory.
pub const RECORDING_FILE: &str = "recording.json";

/// The name of frame `index`'s image with extension `ext`.
pub(super) fn frame_name(index: usize, ext: &str) -> String {
    format!("{index:06}.{ext}")
}

/// Open3D's `camera_intrinsic.json`.
#[derive(Debug, Serialize, Deserialize)]
pub(super) struct IntrinsicJson {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) intrinsic_matrix: [f64; 9],
}

impl IntrinsicJson {
    pub(super) fn of(k: &Intrinsics) -> IntrinsicJson {
        IntrinsicJson {
            width: k.width,
            height: k.height,
            intrinsic_matrix: k.matrix_column_major(),
        }
    }

    pub(super) fn intrinsics(&self, path: &Path) -> Result<Intrinsics, RgbdError> {
        let m = self.intrinsic_matrix;
        let (fx, fy, cx, cy) = (m[0], m[4], m[6], m[7]);
        if self.width == 0 || self.height == 0 || !(fx > 0.0 && fy > 0.0) || m[8] != 1.0 {
            return Err(RgbdError::malformed(
                path,
                "intrinsic_matrix must be [fx, 0, 0, 0, fy, 0, cx, cy, 1] with positive focal \
                 lengths, and width and height positive",
            ));
        }
        let k = Intrinsics {
            width: self.width,
            height: self.height,
            fx,
            fy,
            cx,
            cy,
        };
        bounds::check_intrinsics(&k).map_err(|m| RgbdError::malformed(path, m))?;
        Ok(k)
    }
}

/// What a recording states about itself: the calibrated camera and the plate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordingInfo {
    /// Frames per second.
    pub fps: f64,
    /// Number of frames.
    pub frames: usize,
    /// Metres per depth count.
    pub depth_unit_m: f64,
    /// The calibrated camera.
    pub camera: Camera,
    /// The plate's size.
    pub plate: Plate,
    /// The colour sensor whose colour was registered to depth (a RealSense bag's), whose view
    /// may be narrower than the depth sensor's; `None` where colour is aligned to depth (a
    /// directory's frames, as Open3D's recorder aligns them).
    pub colour_sensor: Option<ColourSensor>,
}

impl RecordingInfo {
    pub(super) fn json(&self) -> RecordingJson {
        RecordingJson {
            fps: self.fps,
            frames: self.frames,
            depth_unit_m: self.depth_unit_m,
            depth_scale: 1.0 / self.depth_unit_m,
            camera: PoseJson::of(&self.camera.pose),
            plate: PlateJson {
                width_studs: self.plate.width,
                depth_studs: self.plate.depth,
                stud_pitch_m: STUD_PITCH,
                pose: PoseJson::of(&Pose {
                    rotation: DMat3::IDENTITY,
                    translation: DVec3::ZERO,
                }),
            },
        }
    }

    pub(super) fn from_json(
        json: RecordingJson,
        intrinsics: Intrinsics,
        path: &Path,
    ) -> Result<RecordingInfo, RgbdError> {
        let bad = |m: String| RgbdError::malformed(path, m);
        bounds::check_recording(&json).map_err(bad)?;
        let pose = json.camera.pose("camera").map_err(bad)?;
        let camera = Camera { intrinsics, pose };
        let plate = Plate {
            width: json.plate.width_studs,
            depth: json.plate.depth_studs,
        };
        bounds::check_view(&camera, plate).map_err(bad)?;
        Ok(RecordingInfo {
            fps: json.fps,
            frames: json.frames,
            depth_unit_m: json.depth_unit_m,
            camera,
            plate,
            colour_sensor: None,
        })
    }

    /// Writes this as a `recording.json` at `path`, atomically ([`write_json_atomically`]).
    pub fn write(&self, path: &Path) -> Result<(), RgbdError> {
        write_json_atomically(path, &self.json())
    }

    /// The metadata of a recording with this calibration, depth in the L515's unit
    /// ([`DEPTH_UNIT_M`]).
    pub fn new(camera: Camera, fps: f64, frames: usize, plate: Plate) -> RecordingInfo {
        RecordingInfo {
            fps,
            frames,
            depth_unit_m: DEPTH_UNIT_M,
            camera,
            plate,
            colour_sensor: None,
        }
    }
}

/// Writes intrinsics as a `camera_intrinsic.json` (Open3D's layout) at `path`, atomically.
pub fn write_intrinsics(path: &Path, k: &Intrinsics) -> Result<(), RgbdError> {
    write_json_atomically(path, &IntrinsicJson::of(k))
}

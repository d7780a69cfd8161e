//! The JSON forms of a recording's metadata: `recording.json` with its camera pose and plate.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::camera::Pose;

/// A pose as JSON: `rotation` rows of the camera → plate rotation and `translation` in metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseJson {
    /// Rows of the rotation matrix (camera → plate; its columns are the camera's x, y, z axes).
    pub rotation: [[f64; 3]; 3],
    /// The optical centre in the plate frame, metres.
    pub translation: [f64; 3],
}

impl PoseJson {
    /// The JSON form of a pose.
    pub fn of(pose: &Pose) -> PoseJson {
        let r = pose.rotation.transpose();
        PoseJson {
            rotation: [
                r.x_axis.to_array(),
                r.y_axis.to_array(),
                r.z_axis.to_array(),
            ],
            translation: pose.translation.to_array(),
        }
    }

    /// The pose, checked to be a rotation with a finite translation; an error names the pose
    /// as `field` (e.g. `camera`).
    pub fn pose(&self, field: &str) -> Result<Pose, String> {
        let rows = self.rotation.map(DVec3::from_array);
        let rotation = DMat3::from_cols(rows[0], rows[1], rows[2]).transpose();
        let error = (rotation.transpose() * rotation - DMat3::IDENTITY)
            .to_cols_array()
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let proper = error < 1e-4 && rotation.determinant() > 0.0;
        if !proper || self.translation.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "{field}.rotation must be a proper rotation matrix (rows) and {field}.translation \
                 finite"
            ));
        }
        Ok(Pose {
            rotation,
            translation: DVec3::from_array(self.translation),
        })
    }
}

/// The plate as `recording.json` states it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlateJson {
    /// Studs along x.
    pub width_studs: u32,
    /// Studs along y.
    pub depth_studs: u32,
    /// Stud pitch, metres.
    pub stud_pitch_m: f64,
    /// The plate frame in the recording's world frame (the identity: the world is the plate
    /// frame, origin at the minimum corner of stud cell (0, 0) on the plate's top face).
    pub pose: PoseJson,
}

/// `recording.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct RecordingJson {
    pub(super) fps: f64,
    pub(super) frames: usize,
    /// Metres per depth count.
    pub(super) depth_unit_m: f64,
    /// Open3D's `depth_scale`: counts per metre.
    pub(super) depth_scale: f64,
    /// The calibrated camera → plate pose (OpenCV camera axes: x right, y down, z forward).
    pub(super) camera: PoseJson,
    pub(super) plate: PlateJson,
}

//! Recordings on disk in the Open3D / RealSense layout, written by the twin or by a real camera:
//!
//! ```text
//! DIR/color/000000.png      8-bit sRGB colour (.png or .jpg), aligned to depth
//! DIR/depth/000000.png      16-bit depth in counts of depth_unit_m (0 = no return)
//! DIR/camera_intrinsic.json Open3D's form: width, height, intrinsic_matrix (column-major)
//! DIR/recording.json        fps, depth unit, calibrated camera pose in the plate frame, plate
//! ```
//!
//! A synthetic recording may hold files of its own beside these (the twin's `truth.json`).

pub(crate) mod bounds;
mod check;
mod json;
mod layout;
mod read;
mod write;

pub use json::{PlateJson, PoseJson};
pub use layout::{INTRINSIC_FILE, RECORDING_FILE, RecordingInfo, write_intrinsics};
pub use read::{Recording, calibration_path, intrinsics_path, is_bag, read_json};
pub use write::{ColourFormat, RecordingWriter, write_json};

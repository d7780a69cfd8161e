//! The camera's world: what an RGB-D camera over the baseplate delivers and what is known about
//! it, independent of where the frames come from (a real Intel RealSense L515 or the digital
//! twin).
//!
//! - [`camera`]: pinhole intrinsics, the camera → plate pose, projection and unprojection;
//! - [`frame`]: an RGB-D frame, 8-bit sRGB colour pixel-aligned to 16-bit depth;
//! - [`colour`]: sRGB encoding and decoding;
//! - [`calibrate`]: the camera → plate pose found from a recording's still frames;
//! - [`recording`]: recordings on disk (the Open3D / RealSense layout and `recording.json`),
//!   read checked and streamed, written atomically.
//!
//! Frames: the plate frame in metres has its origin at the minimum corner of stud cell (0, 0) on
//! the plate's top face, x and y along the stud indices, z up; camera axes are OpenCV's (x right,
//! y down, z forward).

pub mod bag;
pub mod calibrate;
pub mod camera;
pub mod colour;
pub mod error;
pub mod frame;
pub mod recording;

pub use camera::{Camera, Intrinsics, Pose};
pub use error::RgbdError;
pub use frame::RgbdFrame;
pub use recording::{ColourFormat, Recording, RecordingInfo, RecordingWriter};

//! RealSense SDK recordings (`.bag`): ROS1 bags (format 2.0) in the SDK's topic layout, read by
//! their index one chunk at a time and written so that librealsense's playback reads them.
//!
//! The reader and writer are the crate's own: the format is seven record kinds, the SDK's
//! layout a dozen topics, and a small reader keeps memory bounded by one chunk, names the
//! file and the record in every error, and needs no ROS installation.
//!
//! - [`reader`] and [`writer`]: the bag container (chunks, uncompressed or LZ4, and index);
//! - [`RealSenseBag`]: a bag's depth and colour streams as a recording's frames;
//! - [`RealSenseWriter`]: a recording's frames as a bag;
//! - [`register`]: colour from a colour sensor beside the depth sensor, registered to depth.

mod export;
mod messages;
pub mod reader;
mod realsense;
mod record;
pub mod register;
mod ros;
mod topics;
pub mod writer;

pub use export::{BagStreams, RealSenseWriter, write_recording};
pub use realsense::RealSenseBag;
pub use record::BagTime;
pub use register::{ColourSensor, Distortion};
pub use writer::Compression;

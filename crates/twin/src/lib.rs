//! The digital twin: the scene (baseplate, bricks with studs, hand, extra shapes), the RealSense
//! L515 camera, a fast exact ray-casting renderer of shaded colour and metric depth, the sensor
//! model (noise, bias, dropouts, drift, calibration error), synthetic human demonstrations and
//! recordings in the Open3D / RealSense layout.
//!
//! Frames: the plate frame in metres has its origin at the minimum corner of stud cell (0, 0) on
//! the plate's top face, x and y along the stud indices, z up.

pub mod camera;
pub mod colour;
pub mod frame;
pub mod geometry;
pub mod render;
pub mod scene;

pub use camera::{Camera, Intrinsics, Pose};
pub use frame::RgbdFrame;
pub use render::{GBuffer, RenderOptions, Renderer, render};
pub use scene::{BrickInstance, Lighting, Primitive, Scene, Surface};
pub mod error;
pub mod sensor;

pub use error::TwinError;
pub use sensor::{SensorModel, SensorProfile, SimToReal};
pub mod demo;

pub use demo::{DemoFrame, DemoOptions, Demonstration, FrameLabel};
pub mod recording;

pub use recording::{Recording, RecordingInfo};
pub mod bench;

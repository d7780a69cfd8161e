//! The digital twin: the scene (baseplate, bricks with studs, hand, extra shapes), a fast exact
//! ray-casting renderer of shaded colour and metric depth through an L515-like camera
//! ([`rgbd::Camera`]), the sensor model (noise, bias, dropouts, drift, calibration error),
//! synthetic human demonstrations, and their recordings in the camera's layout with the truth
//! beside them.
//!
//! Frames are [`rgbd`]'s: the plate frame in metres has its origin at the minimum corner of stud
//! cell (0, 0) on the plate's top face, x and y along the stud indices, z up.
//!
//! # Use
//!
//! Render what the twin expects a calibrated camera to see (verification of a candidate):
//!
//! ```
//! # use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
//! use rgbd::{Camera, RgbdFrame};
//! use twin::{GBuffer, RenderOptions, Renderer, Scene};
//! let plan = Structure::new(Plate::STANDARD, vec![
//!     Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongY),
//! ]);
//! let camera = Camera::overhead(Plate::STANDARD, 96, 72); // or a recording's `info.camera`
//! let mut scene = Scene::of_structure(&plan);
//! scene.bricks[0].set_colour([0, 255, 0]); // per-brick colour override
//! let mut renderer = Renderer::new(); // keep one per camera stream and thread
//! let (mut g, mut frame) = (GBuffer::default(), RgbdFrame::default());
//! renderer.render_clean(&scene, &camera, &mut g, &mut frame, RenderOptions::default());
//! assert_eq!(frame.depth.len(), 96 * 72);
//! ```
//!
//! Make a demonstration in memory ([`Demonstration::frames`] streams with bounded memory,
//! [`Demonstration::frame`] makes any frame), or write it with
//! [`recording::write_demonstration`] and read any recording back with [`rgbd::Recording::open`].

#[cfg(feature = "bench")]
pub mod bench;
pub mod demo;
pub mod geometry;
pub mod recording;
pub mod render;
pub mod scene;
pub mod sensor;
pub mod world;

pub use demo::{DemoFrame, DemoOptions, Demonstration, FrameLabel};
pub use recording::{Truth, write_demonstration};
pub use render::{GBuffer, RenderOptions, Renderer, render};
pub use scene::{BrickInstance, FillLight, Lighting, Primitive, Scene, Surface, TablePattern};
pub use sensor::{SensorModel, SensorProfile, SimToReal};
pub use world::{Room, TrainingWorld, World};

//! A demonstration as a RealSense `.bag` whose colour comes from a colour sensor of its own
//! (another resolution, beside the depth sensor), as a real camera records it: depth as the
//! demonstration's directory holds it, colour rendered from the colour sensor at each frame.

use std::path::Path;

use rgbd::bag::{BagStreams, ColourSensor, Compression, RealSenseWriter};
use rgbd::{Intrinsics, Recording, RgbdError};

use crate::demo::Demonstration;
use crate::render::{GBuffer, RenderOptions, Renderer};

/// An L515-like colour sensor: `width` x `height` at a 70° x 43°
/// field of view with its principal point a little off centre, 15 mm to the side of the depth
/// sensor and turned by a few tenths of a degree, without lens distortion.
pub fn offset_colour_sensor(width: u32, height: u32) -> ColourSensor {
    let mut intrinsics = Intrinsics::from_fov(width, height, 70.0, 43.0);
    intrinsics.cx += f64::from(width) * 0.004;
    intrinsics.cy -= f64::from(height) * 0.003;
    ColourSensor {
        intrinsics,
        distortion: rgbd::bag::Distortion::None,
        rotation: glam::DMat3::from_rotation_y(0.004) * glam::DMat3::from_rotation_z(-0.003),
        translation: glam::DVec3::new(0.0146, 0.0002, -0.0003),
    }
}

/// Writes `demo`, whose frames `recording` holds (its directory as written), as a RealSense bag
/// at `path` with colour from `sensor`; `progress` hears of every frame.
pub fn write_demonstration_bag(
    demo: &Demonstration,
    recording: &Recording,
    sensor: ColourSensor,
    path: &Path,
    progress: &dyn Fn(usize),
) -> Result<(), RgbdError> {
    let streams = BagStreams {
        depth: recording.info.camera.intrinsics,
        colour: sensor,
        fps: recording.info.fps,
    };
    let mut writer = RealSenseWriter::create(path, streams, Compression::Lz4)?;
    let mut renderer = Renderer::new();
    let mut g = GBuffer::default();
    for index in 0..recording.len() {
        let depth = recording.read_depth(index)?;
        let colour = demo.colour_with(
            index,
            &sensor,
            &mut renderer,
            &mut g,
            RenderOptions::default(),
        );
        writer.push(&depth, &colour)?;
        progress(index + 1);
    }
    writer.finish()
}

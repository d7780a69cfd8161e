//! A demonstration seen by a colour sensor of its own, as a real RGB-D camera has one beside
//! its depth sensor: another resolution, another lens position, the same instant. Its frames
//! are what a RealSense `.bag` records as the colour stream before any registration to depth.

use rgbd::bag::ColourSensor;
use rgbd::camera::{Camera, Pose};
use rgbd::frame::RgbdFrame;

use super::Demonstration;
use crate::render::{GBuffer, RenderOptions, Renderer};
use crate::sensor::capture::jpeg_round_trip;

impl Demonstration {
    /// The colour sensor's camera at frame `index`: the recording camera (its nudge included)
    /// moved by the sensor's extrinsics, with the sensor's intrinsics.
    pub fn colour_camera_at(&self, index: usize, sensor: &ColourSensor) -> Camera {
        let depth = self.camera_at(index).pose;
        // p_colour = R p_depth + t, so the colour sensor's camera → plate rotation is
        // R_depth Rᵀ and its optical centre R_depth (−Rᵀ t) + t_depth.
        let rotation = depth.rotation * sensor.rotation.transpose();
        let translation = depth.translation - rotation * sensor.translation;
        Camera {
            intrinsics: sensor.intrinsics,
            pose: Pose {
                rotation,
                translation,
            },
        }
    }

    /// Frame `index`'s colour as `sensor` records it: RGB8 at the sensor's size, with the
    /// frame's exposure, white balance, noise, the hand's blur and the room's compression (the
    /// room's lens and registration error belong to the aligned colour and are left out: the
    /// bag states this sensor's geometry exactly).
    pub fn colour_with(
        &self,
        index: usize,
        sensor: &ColourSensor,
        renderer: &mut Renderer,
        g: &mut GBuffer,
        options: RenderOptions,
    ) -> Vec<u8> {
        let camera = self.colour_camera_at(index, sensor);
        renderer.render_into(&self.scene(index), &camera, g, options);
        self.expose_and_blur(index, &camera, g);
        let mut rgbd = RgbdFrame::default();
        self.sensor
            .apply(g, index as u64, self.time_of(index), &mut rgbd, options);
        if let Some(quality) = self.room.jpeg_quality {
            jpeg_round_trip(&mut rgbd, quality);
        }
        rgbd.colour
    }
}

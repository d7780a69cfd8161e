//! The camera each keyframe is read through.
//!
//! A camera on a tripod or a clamp gets knocked: a few millimetres and a few tenths of a degree
//! move the plate in the image by up to a stud at 0.8 m, and every step read after through the
//! camera registered at the first keyframe would land a stud off. So every keyframe is
//! registered on its own ([`vision::patch::register`]) against the twin's render of the first
//! keyframe's state: the same render for all (rendered once), so that a keyframe's camera does
//! not depend on the steps read so far being right, and the plate's edge against the table,
//! which no brick moves, anchors it. The newest keyframe's camera is kept: it is the next
//! step's keyframe before.

use lego::{Plate, Structure};
use rgbd::bag::ColourSensor;
use rgbd::{Camera, RecordingInfo, RgbdFrame};
use twin::Renderer;
use vision::patch::Surroundings;

use crate::keyframes::Keyframe;

/// The cameras of a recording's keyframes.
pub(crate) struct CameraTrack {
    calibration: Camera,
    plate: Plate,
    /// The colour sensor whose view the comparisons keep to, where colour was registered.
    colour: Option<ColourSensor>,
    /// The twin's render of the first keyframe's state, in the twin's own surroundings.
    twin: RgbdFrame,
    /// The newest keyframe registered: its frame and its camera.
    newest: (usize, Camera),
}

impl CameraTrack {
    /// The track of a recording described by `info` whose first keyframe shows `plan`.
    pub(crate) fn start(keyframe: &Keyframe, info: &RecordingInfo, plan: &Structure) -> Self {
        let twin = vision::patch::render_twin(
            plan,
            &info.camera,
            &Surroundings::default(),
            &mut Renderer::new(),
        );
        let colour = info.colour_sensor;
        let camera = vision::patch::register(
            &keyframe.rgbd,
            &twin,
            &info.camera,
            info.plate,
            colour.as_ref(),
        )
        .corrected(&info.camera);
        CameraTrack {
            calibration: info.camera,
            plate: info.plate,
            colour,
            twin,
            newest: (keyframe.frame, camera),
        }
    }

    /// The surroundings the first keyframe, `keyframe`, shows through its camera: the colour
    /// of the plate, which the twin then draws its plate in.
    pub(crate) fn surroundings(&mut self, keyframe: &Keyframe) -> Surroundings {
        let camera = self.camera(keyframe);
        Surroundings::seen(&keyframe.rgbd, &self.twin, &camera, self.plate)
    }

    /// The camera `keyframe` is read through.
    pub(crate) fn camera(&mut self, keyframe: &Keyframe) -> Camera {
        if self.newest.0 != keyframe.frame {
            let registration = vision::patch::register(
                &keyframe.rgbd,
                &self.twin,
                &self.calibration,
                self.plate,
                self.colour.as_ref(),
            );
            self.newest = (keyframe.frame, registration.corrected(&self.calibration));
        }
        self.newest.1
    }
}

/// `camera` moved as the registration moved from `from` to `to`: a camera refined on one
/// keyframe, carried to another that was seen from elsewhere.
pub(crate) fn carried(camera: &Camera, from: &Camera, to: &Camera) -> Camera {
    let mut carried = *camera;
    carried.pose.translation += to.pose.translation - from.pose.translation;
    carried
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use lego::catalogue::STUD_PITCH;
    use lego::{Brick, BrickKind, Colour, Orientation};
    use twin::world::Capture;
    use twin::{DemoOptions, Demonstration, World};

    /// How far from `p` the camera `found` puts what the `real` camera saw of plate point `p`,
    /// metres.
    fn misplacement(found: &Camera, real: &Camera, p: DVec3) -> f64 {
        let (u, v, _) = real.project(p).expect("in view");
        (found.on_plane(u, v, 0.0).expect("on the plate") - p).length()
    }

    /// The largest misplacement over the plate's middle and the corners of its middle half.
    fn worst(found: &Camera, real: &Camera, plate: Plate) -> f64 {
        let (w, d) = (f64::from(plate.width), f64::from(plate.depth));
        [
            (0.5, 0.5),
            (0.25, 0.25),
            (0.75, 0.25),
            (0.25, 0.75),
            (0.75, 0.75),
        ]
        .iter()
        .map(|(fx, fy)| DVec3::new(fx * w * STUD_PITCH, fy * d * STUD_PITCH, 0.0))
        .map(|p| misplacement(found, real, p))
        .fold(0.0, f64::max)
    }

    #[test]
    fn a_camera_knocked_during_the_recording_is_followed() {
        let plate = Plate::STANDARD;
        let brick = |x, y| Brick::new(BrickKind::B2x4, Colour::Red, x, y, 1, Orientation::AlongX);
        let plan = Structure::new(plate, vec![brick(20, 20), brick(26, 24), brick(20, 28)]);
        let world = World {
            capture: Capture {
                nudge_m: [0.004, 0.004],
                nudge_deg: [0.4, 0.4],
                ..World::default().capture
            },
            ..World::default()
        };
        let demo = Demonstration::new(
            &plan,
            DemoOptions {
                seed: 3,
                world,
                ..DemoOptions::new(plate)
            },
        );
        let info = RecordingInfo {
            fps: 10.0,
            frames: demo.len(),
            depth_unit_m: 0.00025,
            camera: *demo.calibration(),
            plate,
            colour_sensor: None,
        };
        let keyframe = |frame: usize| Keyframe {
            frame,
            stretch: frame..frame + 1,
            confidence: 1.0,
            rgbd: demo.frame(frame).rgbd,
        };
        let (first, last) = (keyframe(0), keyframe(demo.len() - 1));
        let mut track = CameraTrack::start(&first, &info, &Structure::new(plate, Vec::new()));
        let at_first = track.camera(&first);
        // Half a stud: what a brick may be read off by before its window takes the next cell.
        let half_stud = STUD_PITCH / 2.0;
        assert!(worst(&at_first, demo.camera_at(0), plate) < half_stud);
        // The knock moves the plate in the image by more than half a stud ...
        let stale = worst(&at_first, demo.camera_at(last.frame), plate);
        assert!(
            stale > half_stud,
            "the knock moved the plate by {stale} m only"
        );
        // ... and the last keyframe, the plan built, is read through a camera that followed it.
        let followed = worst(&track.camera(&last), demo.camera_at(last.frame), plate);
        assert!(
            followed < half_stud,
            "{followed} m off after the knock (stale: {stale} m)"
        );
    }
}

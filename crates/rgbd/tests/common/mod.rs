//! A valid recording for the tests to damage.

use std::path::Path;

use lego::Plate;
use rgbd::{Camera, ColourFormat, RecordingInfo, RecordingWriter, RgbdFrame};

/// Writes a valid recording of `frames` blank 64x48 frames into `dir`, seen by the default
/// overhead camera, its colour frames in `format`.
pub fn write_recording(dir: &Path, format: ColourFormat, frames: usize) {
    let camera = Camera::overhead(Plate::STANDARD, 64, 48);
    let writer = RecordingWriter::create(dir, format).unwrap();
    for i in 0..frames {
        writer.write_frame(i, &RgbdFrame::new(64, 48)).unwrap();
    }
    writer
        .finish(&RecordingInfo::new(camera, 15.0, frames, Plate::STANDARD))
        .unwrap();
}

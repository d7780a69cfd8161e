//! Recordings written with the writer read back frame for frame, and a writer that does not
//! finish leaves nothing behind.

use lego::Plate;
use rgbd::{Camera, ColourFormat, Recording, RecordingInfo, RecordingWriter, RgbdFrame};

fn frame(seed: u8, camera: &Camera) -> RgbdFrame {
    let k = camera.intrinsics;
    let mut frame = RgbdFrame::new(k.width, k.height);
    for (i, c) in frame.colour.iter_mut().enumerate() {
        *c = (i as u8).wrapping_mul(7).wrapping_add(seed);
    }
    for (i, d) in frame.depth.iter_mut().enumerate() {
        *d = if i % 11 == 0 {
            0
        } else {
            2000 + (i as u16 % 500) + u16::from(seed)
        };
    }
    frame
}

#[test]
fn a_written_recording_reads_back_frame_for_frame() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("rec");
    let camera = Camera::overhead(Plate::STANDARD, 64, 48);
    let frames: Vec<RgbdFrame> = (0..3).map(|i| frame(i, &camera)).collect();
    let writer = RecordingWriter::create(&dir, ColourFormat::Png).unwrap();
    for (i, f) in frames.iter().enumerate() {
        writer.write_frame(i, f).unwrap();
    }
    assert!(
        !dir.exists(),
        "nothing is in place before the writer finishes"
    );
    let info = RecordingInfo::new(camera, 15.0, frames.len(), Plate::STANDARD);
    writer.finish(&info).unwrap();
    let recording = Recording::open(&dir).unwrap();
    assert_eq!(recording.len(), 3);
    assert_eq!(recording.info.fps, 15.0);
    assert_eq!(recording.info.camera.intrinsics, camera.intrinsics);
    let pose = recording.info.camera.pose;
    assert!(pose.angle_to(&camera.pose) < 1e-6);
    assert!((pose.translation - camera.pose.translation).length() < 1e-12);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(&recording.read_frame(i).unwrap(), f, "frame {i}");
    }
}

#[test]
fn a_writer_dropped_unfinished_leaves_nothing_and_a_full_directory_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("rec");
    let camera = Camera::overhead(Plate::STANDARD, 32, 24);
    {
        let writer = RecordingWriter::create(&dir, ColourFormat::Jpeg).unwrap();
        writer.write_frame(0, &frame(1, &camera)).unwrap();
    }
    assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 0);
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("keep.txt"), "mine").unwrap();
    let refused = RecordingWriter::create(&dir, ColourFormat::Png).unwrap_err();
    assert!(refused.to_string().contains("not empty"), "{refused}");
    assert_eq!(
        std::fs::read_to_string(dir.join("keep.txt")).unwrap(),
        "mine"
    );
}

//! Recordings written with the writer read back frame for frame, and a writer that does not
//! finish leaves nothing behind.

mod frames;

use frames::patterned_frame;
use lego::Plate;
use rgbd::{Camera, ColourFormat, Recording, RecordingInfo, RecordingWriter, RgbdFrame};

#[test]
fn a_written_recording_reads_back_frame_for_frame() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("rec");
    let camera = Camera::overhead(Plate::STANDARD, 64, 48);
    let frames: Vec<RgbdFrame> = (0..3)
        .map(|i| patterned_frame(i, &camera.intrinsics))
        .collect();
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
        writer
            .write_frame(0, &patterned_frame(1, &camera.intrinsics))
            .unwrap();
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

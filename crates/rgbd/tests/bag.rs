//! RealSense bags: a recording written as a bag reads back frame for frame (uncompressed and
//! LZ4), colour from an offset sensor at another resolution registers to depth, and damaged
//! bags are refused with the file named.

mod frames;

use frames::patterned_frame;
use glam::{DMat3, DVec3};
use lego::Plate;
use rgbd::bag::{
    BagStreams, ColourSensor, Compression, Distortion, RealSenseWriter, write_recording,
};
use rgbd::{
    Camera, ColourFormat, Intrinsics, Recording, RecordingInfo, RecordingWriter, RgbdFrame,
};

fn directory_recording(dir: &std::path::Path, frames: &[RgbdFrame], camera: Camera) -> Recording {
    let writer = RecordingWriter::create(dir, ColourFormat::Png).unwrap();
    for (i, f) in frames.iter().enumerate() {
        writer.write_frame(i, f).unwrap();
    }
    writer
        .finish(&RecordingInfo::new(
            camera,
            15.0,
            frames.len(),
            Plate::STANDARD,
        ))
        .unwrap();
    Recording::open(dir).unwrap()
}

#[test]
fn a_recording_written_as_a_bag_reads_back_frame_for_frame() {
    let root = tempfile::tempdir().unwrap();
    let camera = Camera::overhead(Plate::STANDARD, 64, 48);
    let frames: Vec<RgbdFrame> = (0..5)
        .map(|i| patterned_frame(i, &camera.intrinsics))
        .collect();
    let recording = directory_recording(&root.path().join("rec"), &frames, camera);
    for compression in [Compression::None, Compression::Lz4] {
        let path = root.path().join(format!("rec-{compression:?}.bag"));
        write_recording(&recording, &path, compression, &|_| ()).unwrap();
        let bag = Recording::open_uncalibrated(&path, 30.0, Plate::STANDARD).unwrap();
        assert_eq!(bag.len(), frames.len(), "{compression:?}");
        assert!(!bag.colour_needs_depth(), "colour aligned to depth");
        assert!(
            (bag.info.fps - 15.0).abs() < 1e-6,
            "fps from the timestamps: {}",
            bag.info.fps
        );
        assert_eq!(bag.info.camera.intrinsics, camera.intrinsics);
        for (i, f) in frames.iter().enumerate() {
            assert_eq!(&bag.read_frame(i).unwrap(), f, "{compression:?} frame {i}");
        }
    }
}

/// The wall's distance from the camera, metres.
const WALL_Z: f64 = 0.5;
/// Where the colour sensor sits, in the depth sensor's frame.
const BASELINE: DVec3 = DVec3::new(0.015, 0.0, 0.0);

/// The colour of the wall at its point x (depth-sensor coordinates, metres).
fn wall(x: f64) -> f64 {
    (128.0 + x * 1000.0).clamp(0.0, 255.0)
}

/// Writes a bag of two frames of a flat wall [`WALL_Z`] away, its colour a function of the
/// wall's x coordinate ([`wall`]), seen by a 64x48 depth sensor and a 128x72 colour sensor
/// [`BASELINE`] beside it; returns the depth sensor's stated intrinsics.
fn write_wall_bag(path: &std::path::Path) -> Intrinsics {
    let depth_k = Intrinsics::l515(64, 48);
    let colour_k = Intrinsics::l515(128, 72);
    let sensor = ColourSensor {
        intrinsics: colour_k,
        distortion: Distortion::None,
        rotation: DMat3::IDENTITY,
        translation: BASELINE,
    };
    let depth = vec![(WALL_Z / rgbd::camera::DEPTH_UNIT_M) as u16; 64 * 48];
    let colour: Vec<u8> = (0..72 * 128)
        .flat_map(|i| {
            let u = f64::from(i % 128);
            let x = (u - colour_k.cx) / colour_k.fx * WALL_Z - BASELINE.x;
            [wall(x) as u8, 10, 20]
        })
        .collect();
    let streams = BagStreams {
        depth: depth_k,
        colour: sensor,
        fps: 30.0,
    };
    let mut writer = RealSenseWriter::create(path, streams, Compression::Lz4).unwrap();
    writer.push(&depth, &colour).unwrap();
    writer.push(&depth, &colour).unwrap();
    writer.finish().unwrap();
    depth_k
}

/// Asserts that `frame`'s colour is the wall's where a depth pixel of intrinsics `k` sees it.
fn assert_shows_the_wall_through(frame: &RgbdFrame, k: &Intrinsics) {
    for v in 0..48u32 {
        for u in 8..56u32 {
            let x = (f64::from(u) - k.cx) / k.fx * WALL_Z;
            let got = f64::from(frame.colour_at(u, v)[0]);
            if !(12.0..243.0).contains(&wall(x)) {
                // Within two colour pixels of where the wall's colour clips, a footprint's
                // mean is not the linear colour at its centre.
                continue;
            }
            assert!(
                (got - wall(x)).abs() <= 1.5,
                "pixel ({u}, {v}): {got} vs {}",
                wall(x)
            );
        }
    }
}

#[test]
fn colour_from_an_offset_sensor_at_another_resolution_registers_to_depth() {
    let root = tempfile::tempdir().unwrap();
    let path = root.path().join("offset.bag");
    let depth_k = write_wall_bag(&path);
    let bag = Recording::open_uncalibrated(&path, 15.0, Plate::STANDARD).unwrap();
    assert_eq!(bag.info.camera.intrinsics, depth_k);
    assert!(bag.info.colour_sensor.is_some());
    // Its colour is registered through depth, so a reader takes whole frames.
    assert!(bag.colour_needs_depth());
    let read = bag.read_frame(1).unwrap();
    assert_eq!(read.colour, bag.read_colour(1).unwrap().colour);
    assert_eq!(read.depth, bag.read_depth(1).unwrap());
    assert_shows_the_wall_through(&read, &depth_k);
}

#[test]
fn colour_is_registered_through_the_focal_length_calibration_found() {
    let root = tempfile::tempdir().unwrap();
    let path = root.path().join("offset.bag");
    let stated = write_wall_bag(&path);
    // Calibration found the depth sensor's focal length 5 % longer than the bag states: a
    // depth pixel sees another point of the wall, which has another colour.
    let mut found = Camera::default_for(Plate::STANDARD);
    found.intrinsics = Intrinsics {
        fx: stated.fx * 1.05,
        fy: stated.fy * 1.05,
        ..stated
    };
    let bag = Recording::open_uncalibrated(&path, 15.0, Plate::STANDARD)
        .unwrap()
        .with_camera(found);
    assert_shows_the_wall_through(&bag.read_frame(1).unwrap(), &found.intrinsics);
    assert_shows_the_wall_through(&bag.read_colour(1).unwrap(), &found.intrinsics);
}

#[test]
fn a_damaged_bag_is_refused_naming_the_file() {
    let root = tempfile::tempdir().unwrap();
    let camera = Camera::overhead(Plate::STANDARD, 32, 24);
    let frames: Vec<RgbdFrame> = (0..3)
        .map(|i| patterned_frame(i, &camera.intrinsics))
        .collect();
    let recording = directory_recording(&root.path().join("rec"), &frames, camera);
    let path = root.path().join("whole.bag");
    write_recording(&recording, &path, Compression::None, &|_| ()).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let cut = root.path().join("cut.bag");
    for len in [0, 10, 13, 4109, bytes.len() / 2, bytes.len() - 1] {
        std::fs::write(&cut, &bytes[..len]).unwrap();
        let error = Recording::open_uncalibrated(&cut, 15.0, Plate::STANDARD)
            .err()
            .unwrap_or_else(|| panic!("a bag cut to {len} bytes opened"));
        assert!(error.to_string().contains("cut.bag"), "{error}");
    }
    let not_bag = root.path().join("text.bag");
    std::fs::write(&not_bag, "hello").unwrap();
    let error = Recording::open_uncalibrated(&not_bag, 15.0, Plate::STANDARD).unwrap_err();
    assert!(error.to_string().contains("not a ROS bag"), "{error}");
}

/// A bag the RealSense SDK's recorder wrote (tests/realsense/record_sdk.py): D400 layout,
/// depth in 1 mm units, colour 1280x720 on another sensor, LZ4 chunks.
#[test]
fn a_bag_the_realsense_sdk_recorded_reads_with_its_units_and_registration() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/sdk-2.56.5.bag");
    let bag = Recording::open_uncalibrated(&path, 15.0, Plate::STANDARD).unwrap();
    let k = bag.info.camera.intrinsics;
    assert_eq!((k.width, k.height, k.fx, k.fy), (640, 480, 380.5, 381.25));
    assert!((bag.info.fps - 30.0).abs() < 3.0, "fps {}", bag.info.fps);
    assert!(bag.len() >= 4, "{} frames", bag.len());
    let mut values = Vec::new();
    for i in 0..bag.len() {
        let frame = bag.read_frame(i).unwrap();
        let counts = frame.depth[0];
        assert!(
            frame.depth.iter().all(|&d| d == counts),
            "frame {i}: uniform depth"
        );
        // 1 mm counts become the L515's quarter-millimetre counts.
        let sdk = (counts / 4 - 1000) / 10;
        assert_eq!(counts, 4 * (1000 + 10 * sdk), "frame {i}");
        let centre = frame.colour_at(320, 240);
        let sdk = u32::from(sdk);
        assert_eq!(
            centre,
            [(40 * sdk) as u8, (255 - 40 * sdk) as u8, 100],
            "frame {i}"
        );
        values.push(sdk);
    }
    assert!(
        values.windows(2).all(|w| w[1] == w[0] + 1),
        "frames in order: {values:?}"
    );
}

//! Recordings on disk: round trip and every kind of bad input.

use std::fs;
use std::path::Path;

use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::ColourFormat;
use rgbd::{Camera, Recording};
use twin::recording::write_demonstration;
use twin::{DemoOptions, Demonstration};

fn demo() -> Demonstration {
    let plan = Structure::new(
        Plate::STANDARD,
        vec![Brick::new(
            BrickKind::B2x2,
            Colour::Green,
            22,
            22,
            1,
            Orientation::AlongY,
        )],
    );
    let mut options = DemoOptions::new(Plate::STANDARD);
    options.fps = 2.0;
    options.calibration = Camera::overhead(Plate::STANDARD, 64, 48);
    Demonstration::new(&plan, options)
}

fn written(dir: &Path) -> Demonstration {
    let d = demo();
    write_demonstration(&d, dir, ColourFormat::Png, &|_| {}).unwrap();
    d
}

#[test]
fn a_written_demonstration_reads_back_frame_for_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rec");
    let d = written(&dir);
    let rec = Recording::open(&dir).unwrap();
    assert_eq!(rec.len(), d.len());
    assert_eq!(rec.info.camera, *d.calibration());
    assert_eq!(rec.info.plate, Plate::STANDARD);
    for (read, made) in rec.frames().zip(d.frames()) {
        assert_eq!(read.unwrap(), made.rgbd);
    }
    let truth = twin::recording::read_truth(&rec).unwrap().unwrap();
    let labels: Vec<_> = d.frames().map(|f| f.label).collect();
    assert_eq!(truth.frames, labels);
    assert_eq!(truth.task["1"]["brick_id"], 12);
    let intrinsic: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("camera_intrinsic.json")).unwrap())
            .unwrap();
    assert_eq!(intrinsic["width"], 64);
    assert_eq!(intrinsic["intrinsic_matrix"].as_array().unwrap().len(), 9);
    // Nothing is left beside the output.
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1);
}

fn error_of(dir: &Path) -> String {
    Recording::open(dir)
        .and_then(|r| r.frames().collect::<Result<Vec<_>, _>>().map(|_| ()))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_recordings_are_reported_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let fresh = |name: &str| {
        let dir = tmp.path().join(name);
        written(&dir);
        dir
    };

    let dir = fresh("missing");
    fs::remove_file(dir.join("color/000001.png")).unwrap();
    let err = error_of(&dir);
    assert!(err.contains("000001") && err.contains("missing"), "{err}");

    let dir = fresh("extra");
    let n = Recording::open(&dir).unwrap().len();
    fs::copy(
        dir.join("depth/000000.png"),
        dir.join(format!("depth/{n:06}.png")),
    )
    .unwrap();
    let err = error_of(&dir);
    assert!(err.contains(&format!("depth/{n:06}.png")), "{err}");

    let dir = fresh("sizes");
    image::RgbImage::new(32, 24)
        .save(dir.join("color/000000.png"))
        .unwrap();
    let err = error_of(&dir);
    assert!(
        err.contains("color/000000.png") && err.contains("32x24"),
        "{err}"
    );

    let dir = fresh("eight_bit");
    image::GrayImage::new(64, 48)
        .save(dir.join("depth/000000.png"))
        .unwrap();
    let err = error_of(&dir);
    assert!(
        err.contains("depth/000000.png") && err.contains("16-bit"),
        "{err}"
    );

    let dir = fresh("no_meta");
    fs::remove_file(dir.join("recording.json")).unwrap();
    let err = error_of(&dir);
    assert!(err.contains("recording.json"), "{err}");

    let dir = fresh("bad_meta");
    fs::write(dir.join("recording.json"), "{\"fps\": 30}").unwrap();
    let err = error_of(&dir);
    assert!(
        err.contains("recording.json") && err.contains("missing field"),
        "{err}"
    );

    let dir = fresh("bad_pose");
    let text = fs::read_to_string(dir.join("recording.json")).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["camera"]["rotation"][0] = serde_json::json!([2.0, 0.0, 0.0]);
    fs::write(dir.join("recording.json"), json.to_string()).unwrap();
    let err = error_of(&dir);
    assert!(err.contains("rotation"), "{err}");
}

#[test]
fn writing_refuses_a_non_empty_directory_and_leaves_it_alone() {
    let tmp = tempfile::tempdir().unwrap();
    fs::write(tmp.path().join("keep.txt"), "mine").unwrap();
    let err = write_demonstration(&demo(), tmp.path(), ColourFormat::Png, &|_| {}).unwrap_err();
    assert!(err.to_string().contains("not empty"));
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1);
}

#[test]
fn a_jpeg_recording_reads_back_with_exact_depth_and_close_colour() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rec");
    let d = demo();
    write_demonstration(&d, &dir, ColourFormat::Jpeg, &|_| {}).unwrap();
    assert!(dir.join("color/000000.jpg").exists());
    let rec = Recording::open(&dir).unwrap();
    let read = rec.read_frame(0).unwrap();
    let made = d.frame(0).rgbd;
    assert_eq!(read.depth, made.depth);
    let mean_error = read
        .colour
        .iter()
        .zip(&made.colour)
        .map(|(&a, &b)| f64::from(a.abs_diff(b)))
        .sum::<f64>()
        / read.colour.len() as f64;
    assert!(mean_error < 4.0, "mean colour error {mean_error}");
}

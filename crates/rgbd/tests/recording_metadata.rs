//! A recording whose metadata no camera over a LEGO plate could state is refused when opened,
//! naming the file, the field and what it accepts.

mod common;

use std::path::Path;

use rgbd::{ColourFormat, Recording};
use serde_json::{Value, json};

/// Sets `pointer` (a JSON pointer) of `file` in `dir` to `value`.
fn edit(dir: &Path, file: &str, pointer: &str, value: Value) {
    let path = dir.join(file);
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    *doc.pointer_mut(pointer).unwrap() = value;
    std::fs::write(&path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
}

/// Opens a fresh recording with one field changed: the error's text (or "opened").
fn open_with(file: &str, pointer: &str, value: Value) -> String {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("rec");
    common::write_recording(&dir, ColourFormat::Png, 2);
    edit(&dir, file, pointer, value);
    match Recording::open(&dir) {
        Ok(_) => "opened".into(),
        Err(e) => e.to_string(),
    }
}

fn assert_refused(file: &str, pointer: &str, value: Value, says: &[&str]) {
    let said = open_with(file, pointer, value.clone());
    assert!(said.contains(file), "{pointer} = {value}: {said}");
    for words in says {
        assert!(said.contains(words), "{pointer} = {value}: {said}");
    }
}

#[test]
fn the_written_recording_opens() {
    assert_eq!(open_with("recording.json", "/fps", json!(15.0)), "opened");
}

#[test]
fn recording_json_out_of_range_is_refused_naming_the_field_and_range() {
    let file = "recording.json";
    let fps = ["fps must be between 1 and 1000"];
    assert_refused(file, "/fps", json!(1e12), &fps);
    assert_refused(file, "/fps", json!(0.5), &fps);
    let frames = ["frames must be between 1 and 1000000"];
    assert_refused(file, "/frames", json!(1u64 << 60), &frames);
    let pitch = ["plate.stud_pitch_m must be LEGO's 0.008 m", "0.00792"];
    assert_refused(file, "/plate/stud_pitch_m", json!(-0.008), &pitch);
    assert_refused(file, "/plate/stud_pitch_m", json!(0.0), &pitch);
    assert_refused(file, "/plate/stud_pitch_m", json!(0.016), &pitch);
    assert_refused(
        file,
        "/plate/pose/rotation",
        json!([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        &["plate.pose.rotation must be a proper rotation"],
    );
    assert_refused(
        file,
        "/plate/pose/translation",
        json!([0.1, 0.0, 0.0]),
        &["plate.pose must be the identity"],
    );
    assert_refused(
        file,
        "/plate/width_studs",
        json!(4_000_000_000u32),
        &["plate.width_studs must be between 1 and 256"],
    );
}

#[test]
fn intrinsics_no_camera_has_are_refused_naming_the_field() {
    let file = "camera_intrinsic.json";
    // intrinsic_matrix is column-major: [fx, 0, 0, 0, fy, 0, cx, cy, 1].
    let inside = ["must lie inside the 64x48 image"];
    assert_refused(file, "/intrinsic_matrix/6", json!(1e9), &["cx", inside[0]]);
    assert_refused(file, "/intrinsic_matrix/7", json!(-3.0), &["cy", inside[0]]);
    let fov = ["field of view", "between 10° and 170°"];
    assert_refused(
        file,
        "/intrinsic_matrix/0",
        json!(1e6),
        &["fx", fov[0], fov[1]],
    );
    assert_refused(
        file,
        "/intrinsic_matrix/4",
        json!(0.5),
        &["fy", fov[0], fov[1]],
    );
}

#[test]
fn a_camera_far_away_or_looking_elsewhere_is_refused() {
    let file = "recording.json";
    assert_refused(
        file,
        "/camera/translation",
        json!([1000.0, 0.2, 0.5]),
        &["camera.translation", "must be within 3 m"],
    );
    // Turned to look straight up, away from the plate below.
    assert_refused(
        file,
        "/camera/rotation",
        json!([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        &["plate's centre is not in the calibrated camera's image"],
    );
    // Two centimetres above the plate's centre, looking down: only a patch of it is in view.
    assert_refused(
        file,
        "/camera/translation",
        json!([0.192, 0.192, 0.02]),
        &["sees", "% of the plate; at least 25% must be in view"],
    );
}

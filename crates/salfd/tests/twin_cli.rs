//! `salfd demo` and `salfd render` end to end.

use std::path::Path;
use std::process::Command;

fn salfd(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_salfd"))
        .args(args)
        .output()
        .expect("salfd runs")
}

fn plan(dir: &Path) -> String {
    let path = dir.join("plan.json");
    std::fs::write(
        &path,
        r#"{"1": {"x": 20, "y": 20, "z": 1, "brick_id": 2, "ori": 0, "color": 4},
            "2": {"x": 20, "y": 21, "z": 2, "brick_id": 12, "ori": 0, "color": 14}}"#,
    )
    .unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn demo_writes_a_recording_the_reader_accepts() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan(tmp.path());
    let out = tmp.path().join("rec");
    let run = salfd(&[
        "demo",
        &plan,
        "-o",
        out.to_str().unwrap(),
        "--size",
        "64x48",
        "--fps",
        "2",
        "--seed",
        "4",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let rec = rgbd::Recording::open(&out).unwrap();
    assert_eq!(rec.info.camera.intrinsics.width, 64);
    // A rate the reader would refuse is refused before anything is written.
    let slow = tmp.path().join("slow");
    let run = salfd(&["demo", &plan, "-o", slow.to_str().unwrap(), "--fps", "0.5"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("between 1 and 120"));
    assert!(!slow.exists());
    assert_eq!(
        twin::recording::read_truth(&rec)
            .unwrap()
            .unwrap()
            .frames
            .last()
            .unwrap()
            .step,
        2
    );
}

#[test]
fn demo_prints_the_documented_profile_and_rejects_a_bad_one() {
    let run = salfd(&["demo", "--print-profile"]);
    assert!(run.status.success());
    let text = String::from_utf8(run.stdout).unwrap();
    assert!(
        text.contains("brick_bias_max_m = 0.004")
            && text.contains("# Largest constant depth offset")
    );
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "depth_noise = 1\n").unwrap();
    let plan = plan(tmp.path());
    let out = tmp.path().join("rec");
    let run = salfd(&[
        "demo",
        &plan,
        "-o",
        out.to_str().unwrap(),
        "--profile",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("bad.toml"));
    assert!(!out.exists());
}

#[test]
fn render_draws_a_png_of_the_plan() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan(tmp.path());
    let png = tmp.path().join("plan.png");
    let run = salfd(&[
        "render",
        &plan,
        "-o",
        png.to_str().unwrap(),
        "--size",
        "160x120",
        "--supersample",
        "2",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (160, 120));
}

#[test]
fn a_world_is_printed_written_back_and_recorded_and_heldout_never_trains() {
    let tmp = tempfile::tempdir().unwrap();
    let printed = salfd(&["demo", "--print-world", "--world", "randomized"]);
    assert!(printed.status.success());
    let text = String::from_utf8_lossy(&printed.stdout).into_owned();
    assert!(
        text.contains("# Each light's colour temperature, kelvin"),
        "{text}"
    );
    // The printed world, edited, is a world file.
    let file = tmp.path().join("bench_top.toml");
    std::fs::write(
        &file,
        text.replace("name = \"randomized\"", "name = \"bench top\""),
    )
    .unwrap();
    let plan = plan(tmp.path());
    let out = tmp.path().join("rec");
    let run = salfd(&[
        "demo",
        &plan,
        "-o",
        out.to_str().unwrap(),
        "--size",
        "64x48",
        "--fps",
        "2",
        "--world",
        file.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(String::from_utf8_lossy(&run.stdout).contains("world: bench top"));
    let rec = rgbd::Recording::open(&out).unwrap();
    assert_eq!(
        twin::recording::read_truth(&rec).unwrap().unwrap().world,
        "bench top"
    );
    // An unknown world names the named ones; nothing is written.
    let nowhere = tmp.path().join("nowhere");
    let run = salfd(&[
        "demo",
        &plan,
        "-o",
        nowhere.to_str().unwrap(),
        "--world",
        "mars",
    ]);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr).into_owned();
    assert!(
        err.contains("mars") && err.contains("randomized, heldout"),
        "{err}"
    );
    assert!(!nowhere.exists());
    // Training refuses the held-out world before making any data.
    let weights = tmp.path().join("weights");
    let run = salfd(&[
        "train",
        "verify",
        "--world",
        "heldout",
        "-o",
        weights.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr).into_owned();
    assert!(err.contains("evaluation only"), "{err}");
    assert!(!weights.exists());
}

#[test]
fn calibrate_writes_the_recordings_calibration_or_refuses_with_the_picture() {
    let tmp = tempfile::tempdir().unwrap();
    let rec = tmp.path().join("rec");
    let run = salfd(&[
        "demo",
        "spiral",
        "-o",
        rec.to_str().unwrap(),
        "--fps",
        "1",
        "--seed",
        "2",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stated = rgbd::Recording::open(&rec).unwrap().info.camera.pose;
    std::fs::remove_file(rec.join("recording.json")).unwrap();
    let run = salfd(&[
        "calibrate",
        rec.to_str().unwrap(),
        "--fps",
        "1",
        "--still-frames",
        "1",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(rec.join("calibration.png").exists());
    let found = rgbd::Recording::open(&rec).unwrap().info.camera.pose;
    // The stated calibration is the real camera's within the twin's calibration error.
    assert!((found.translation - stated.translation).length() < 0.01);
    assert!(found.angle_to(&stated).to_degrees() < 1.0);
    // Depth that shows no plate: refused with the picture, and no recording.json.
    std::fs::remove_file(rec.join("recording.json")).unwrap();
    let flat = image::ImageBuffer::<image::Luma<u16>, _>::from_pixel(640, 480, image::Luma([2000]));
    flat.save(rec.join("depth/000000.png")).unwrap();
    std::fs::remove_file(rec.join("calibration.png")).unwrap();
    let run = salfd(&[
        "calibrate",
        rec.to_str().unwrap(),
        "--fps",
        "1",
        "--still-frames",
        "1",
    ]);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr).into_owned();
    assert!(
        err.contains("cannot calibrate") && err.contains("calibration.png"),
        "{err}"
    );
    assert!(rec.join("calibration.png").exists());
    assert!(!rec.join("recording.json").exists());
}

//! `salfd learn` and `salfd eval` end to end on the twin's recordings.

use std::path::Path;
use std::process::Command;

fn salfd(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_salfd"))
        .args(args)
        .output()
        .expect("salfd runs")
}

fn text(out: &std::process::Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// A flat two-brick plan and its recording made by `salfd demo` (with `extra` arguments).
fn recording_with(dir: &Path, extra: &[&str]) -> (String, String) {
    let plan = dir.join("truth.json");
    std::fs::write(
        &plan,
        r#"{"1": {"x": 20, "y": 20, "z": 1, "brick_id": 2, "ori": 0, "color": 4},
            "2": {"x": 24, "y": 19, "z": 1, "brick_id": 12, "ori": 0, "color": 14}}"#,
    )
    .unwrap();
    let rec = dir.join("rec");
    let run = salfd(
        &[
            "demo",
            plan.to_str().unwrap(),
            "-o",
            rec.to_str().unwrap(),
            "--seed",
            "3",
            "--pass-over",
            "0",
        ]
        .into_iter()
        .chain(extra.iter().copied())
        .collect::<Vec<_>>(),
    );
    assert!(run.status.success(), "{}", text(&run));
    (
        plan.to_string_lossy().into_owned(),
        rec.to_string_lossy().into_owned(),
    )
}

/// A flat two-brick plan and its recording made by `salfd demo`.
fn recording(dir: &Path) -> (String, String) {
    recording_with(dir, &[])
}

#[test]
fn the_baseline_learns_a_recording_and_places_its_bricks_where_the_truth_has_them() {
    let tmp = tempfile::tempdir().unwrap();
    let (truth, rec) = recording(tmp.path());
    let learned = tmp.path().join("learned.json");
    let run = salfd(&[
        "learn",
        &rec,
        "-o",
        learned.to_str().unwrap(),
        "--method",
        "baseline",
    ]);
    assert!(run.status.success(), "{}", text(&run));
    assert!(text(&run).contains("learned 2 bricks"), "{}", text(&run));
    // The rule-based baseline finds every brick's place here; its type and colour reading is
    // weaker (this seed's red 2x4 comes out as a black 1x4), which `salfd eval` measures.
    let compare = salfd(&["compare", learned.to_str().unwrap(), &truth]);
    assert!(
        text(&compare).contains("(position 0,"),
        "{}",
        text(&compare)
    );

    // A missing frame: refused with the file named, and no plan written.
    std::fs::remove_file(Path::new(&rec).join("color/000007.png")).unwrap();
    let again = tmp.path().join("again.json");
    let run = salfd(&[
        "learn",
        &rec,
        "-o",
        again.to_str().unwrap(),
        "--method",
        "baseline",
    ]);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("frame 7 is missing"), "{}", text(&run));
    assert!(!again.exists());
}

#[test]
fn a_recording_without_its_calibration_is_calibrated_and_learned_the_same() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, rec) = recording(tmp.path());
    let learn = |out: &Path| {
        salfd(&[
            "learn",
            &rec,
            "-o",
            out.to_str().unwrap(),
            "--method",
            "baseline",
            "--fps",
            "10",
        ])
    };
    let with = tmp.path().join("with.json");
    assert!(learn(&with).status.success());
    std::fs::remove_file(Path::new(&rec).join("recording.json")).unwrap();
    let without = tmp.path().join("without.json");
    let run = learn(&without);
    assert!(run.status.success(), "{}", text(&run));
    assert!(
        text(&run).contains("recording.json: calibrated from the first 10 frames"),
        "{}",
        text(&run)
    );
    let compare = salfd(&["compare", without.to_str().unwrap(), with.to_str().unwrap()]);
    assert_eq!(compare.status.code(), Some(0), "{}", text(&compare));
}

#[test]
fn a_demonstrations_bag_learns_the_plan_its_directory_does() {
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("rec.bag");
    let (_, rec) = recording_with(tmp.path(), &["--bag", bag.to_str().unwrap()]);
    std::fs::remove_file(Path::new(&rec).join("recording.json")).unwrap();
    let learn = |input: &str, out: &Path| {
        let run = salfd(&[
            "learn",
            input,
            "-o",
            out.to_str().unwrap(),
            "--method",
            "baseline",
        ]);
        assert!(run.status.success(), "{}", text(&run));
        run
    };
    let from_dir = tmp.path().join("dir.json");
    learn(&rec, &from_dir);
    let from_bag = tmp.path().join("bag.json");
    let run = learn(bag.to_str().unwrap(), &from_bag);
    assert!(
        text(&run).contains("rec.recording.json: calibrated from the first 10 frames"),
        "{}",
        text(&run)
    );
    let compare = salfd(&[
        "compare",
        from_bag.to_str().unwrap(),
        from_dir.to_str().unwrap(),
    ]);
    assert_eq!(compare.status.code(), Some(0), "{}", text(&compare));

    // Calibrated beside the bag, it is learned from that calibration.
    let run = salfd(&["calibrate", bag.to_str().unwrap()]);
    assert!(run.status.success(), "{}", text(&run));
    assert!(tmp.path().join("rec.recording.json").exists());
    assert!(tmp.path().join("rec.calibration.png").exists());
    let again = tmp.path().join("again.json");
    let run = learn(bag.to_str().unwrap(), &again);
    assert!(!text(&run).contains("calibrated from"), "{}", text(&run));
    let compare = salfd(&[
        "compare",
        again.to_str().unwrap(),
        from_dir.to_str().unwrap(),
    ]);
    assert_eq!(compare.status.code(), Some(0), "{}", text(&compare));

    // A bag cut short is refused naming it, and no plan written.
    let bytes = std::fs::read(&bag).unwrap();
    let cut = tmp.path().join("cut.bag");
    std::fs::write(&cut, &bytes[..bytes.len() / 3]).unwrap();
    let out = tmp.path().join("cut.json");
    let run = salfd(&["learn", cut.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("cut.bag"), "{}", text(&run));
    assert!(!out.exists());
}

#[test]
fn a_bag_with_colour_from_a_sensor_of_its_own_learns_the_plan() {
    // An L515's colour: 1280x720 beside the depth sensor, registered to depth as it is read,
    // through the focal length the bag's own calibration finds.
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("rec.bag");
    let (truth, _) = recording_with(
        tmp.path(),
        &["--bag", bag.to_str().unwrap(), "--bag-colour", "1280x720"],
    );
    let learned = tmp.path().join("learned.json");
    let run = salfd(&[
        "learn",
        bag.to_str().unwrap(),
        "-o",
        learned.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", text(&run));
    let compare = salfd(&["compare", learned.to_str().unwrap(), &truth]);
    assert_eq!(compare.status.code(), Some(0), "{}", text(&compare));
}

#[test]
fn networks_without_weights_are_refused_with_advice() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, rec) = recording(tmp.path());
    let out = tmp.path().join("plan.json");
    let empty = tmp.path().join("no-weights");
    std::fs::create_dir(&empty).unwrap();
    let run = salfd(&[
        "learn",
        &rec,
        "-o",
        out.to_str().unwrap(),
        "--weights",
        empty.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("--weights"), "{}", text(&run));
    assert!(!out.exists());
}

#[test]
fn eval_prints_and_writes_the_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = tmp.path().join("pair.json");
    std::fs::write(
        &plan,
        r#"{"1": {"x": 22, "y": 22, "z": 1, "brick_id": 5, "ori": 1, "color": 1}}"#,
    )
    .unwrap();
    let md = tmp.path().join("tables.md");
    let json = tmp.path().join("tables.json");
    let run = salfd(&[
        "eval",
        "--tasks",
        plan.to_str().unwrap(),
        "--trials",
        "2",
        "--methods",
        "baseline",
        "--markdown",
        md.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", text(&run));
    let table = std::fs::read_to_string(&md).unwrap();
    assert!(table.contains("| pair (1) | 2 |"), "{table}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(json["trials"].as_array().unwrap().len(), 2);
    assert_ne!(json["trials"][0]["seed"], json["trials"][1]["seed"]);
}

/// The README's main job: the twin demonstrates the embedded default, the shipped networks learn
/// it exactly, and the robot builds it in simulation.
#[test]
fn the_main_job_learns_the_embedded_demonstration_and_builds_it() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = tmp.path().join("plan.json");
    let robot = tmp.path().join("robot");
    let run = salfd(&[
        "learn",
        "--demo",
        "-o",
        plan.to_str().unwrap(),
        "--robot",
        robot.to_str().unwrap(),
    ]);
    let said = text(&run);
    assert_eq!(run.status.code(), Some(0), "{said}");
    assert!(said.contains("0 of 5 steps differ"), "{said}");
    assert!(said.contains("the build equals the plan"), "{said}");
    let compare = salfd(&[
        "compare",
        plan.to_str().unwrap(),
        "../../examples/spiral.json",
    ]);
    assert_eq!(compare.status.code(), Some(0), "{}", text(&compare));
    assert!(robot.join("ASSEMBLY.LS").exists());
}

/// `salfd learn REC -o OUT --method baseline`.
fn learn_baseline(rec: &str, out: &Path) -> std::process::Output {
    salfd(&[
        "learn",
        rec,
        "-o",
        out.to_str().unwrap(),
        "--method",
        "baseline",
    ])
}

/// The frames of the twin's recording `rec` in which the hand is out of view.
fn still_frames(rec: &Path) -> Vec<usize> {
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(rec.join("truth.json")).unwrap()).unwrap();
    let frames = truth["frames"].as_array().unwrap();
    (0..frames.len())
        .filter(|&i| frames[i]["hand_visible"] == false)
        .collect()
}

/// Replaces frame `i`'s colour and depth images with frame 0's.
fn copy_first_frame_over(rec: &Path, i: usize) {
    for dir in ["color", "depth"] {
        let from = rec.join(dir).join("000000.png");
        std::fs::copy(from, rec.join(dir).join(format!("{i:06}.png"))).unwrap();
    }
}

#[test]
fn a_recording_with_no_brick_placed_exits_1_and_writes_no_plan() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, rec) = recording(tmp.path());
    let rec = Path::new(&rec);
    // Every still scene shows the empty plate: the hand comes and goes, nothing stays.
    for i in still_frames(rec).into_iter().filter(|&i| i > 0) {
        copy_first_frame_over(rec, i);
    }
    let out = tmp.path().join("learned.json");
    let run = learn_baseline(rec.to_str().unwrap(), &out);
    assert_eq!(run.status.code(), Some(1), "{}", text(&run));
    assert!(
        text(&run).contains("no brick was learned"),
        "{}",
        text(&run)
    );
    assert!(!out.exists());
    // Nothing but the empty plate, ever: one still scene.
    let frames = std::fs::read_dir(rec.join("color")).unwrap().count();
    for i in 1..frames {
        copy_first_frame_over(rec, i);
    }
    let run = learn_baseline(rec.to_str().unwrap(), &out);
    assert_eq!(run.status.code(), Some(1), "{}", text(&run));
    assert!(
        text(&run).contains("only one still scene"),
        "{}",
        text(&run)
    );
    assert!(!out.exists());
}

#[test]
fn an_output_that_is_a_directory_or_has_no_plan_extension_is_refused_before_learning() {
    let tmp = tempfile::tempdir().unwrap();
    // No recording is there: the output is checked first.
    let missing = tmp.path().join("no-recording");
    let missing = missing.to_str().unwrap();
    let dir = format!("{}/", tmp.path().join("out").display());
    let run = learn_baseline(missing, Path::new(&dir));
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("is a directory"), "{}", text(&run));
    assert!(text(&run).contains("out/plan.json"), "{}", text(&run));
    let run = learn_baseline(missing, tmp.path());
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("is a directory"), "{}", text(&run));
    let run = learn_baseline(missing, &tmp.path().join("plan"));
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(
        text(&run).contains("must end in one of .json, .ldr, .mpd, .txt"),
        "{}",
        text(&run)
    );
    assert!(!text(&run).contains("--format"), "{}", text(&run));
}

/// Replaces `from` with `to` in the file at `path` (once, which must be there).
fn replace_in(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "{} lacks {from}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

#[test]
fn a_camera_that_cannot_see_the_plate_is_refused_at_open_naming_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, rec) = recording(tmp.path());
    let rec = Path::new(&rec);
    let out = tmp.path().join("learned.json");
    let intrinsic = rec.join("camera_intrinsic.json");
    let kept = std::fs::read_to_string(&intrinsic).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&kept).unwrap();
    let cx = doc["intrinsic_matrix"][6].to_string();
    replace_in(&intrinsic, &cx, "1e9");
    let run = learn_baseline(rec.to_str().unwrap(), &out);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(
        text(&run).contains("camera_intrinsic.json"),
        "{}",
        text(&run)
    );
    assert!(text(&run).contains("cx must lie inside"), "{}", text(&run));
    assert!(!out.exists());
    std::fs::write(&intrinsic, kept).unwrap();

    let meta = rec.join("recording.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&meta).unwrap()).unwrap();
    let mut moved = doc.clone();
    moved["camera"]["translation"][0] = 1000.0.into();
    std::fs::write(&meta, moved.to_string()).unwrap();
    let run = learn_baseline(rec.to_str().unwrap(), &out);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("recording.json"), "{}", text(&run));
    assert!(text(&run).contains("camera.translation"), "{}", text(&run));
    assert!(!out.exists());
}

#[test]
fn a_damaged_frame_the_learner_never_decodes_is_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, rec) = recording(tmp.path());
    let rec = Path::new(&rec);
    let out = tmp.path().join("learned.json");
    // A frame with the hand in view is never a keyframe: its depth is not decoded.
    let still = still_frames(rec);
    let moving = (0..).find(|i| !still.contains(i)).unwrap();
    let depth = rec.join("depth").join(format!("{moving:06}.png"));
    let kept = std::fs::read(&depth).unwrap();
    image::GrayImage::new(640, 480).save(&depth).unwrap();
    let run = learn_baseline(rec.to_str().unwrap(), &out);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    let name = format!("depth/{moving:06}.png");
    assert!(text(&run).contains(&name), "{}", text(&run));
    assert!(text(&run).contains("16-bit greyscale"), "{}", text(&run));
    assert!(!out.exists());
    std::fs::write(&depth, kept).unwrap();

    let colour = rec.join("color").join(format!("{moving:06}.png"));
    image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::new(640, 480)
        .save(&colour)
        .unwrap();
    let run = learn_baseline(rec.to_str().unwrap(), &out);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(
        text(&run).contains(&format!("color/{moving:06}.png")),
        "{}",
        text(&run)
    );
    assert!(text(&run).contains("8-bit RGB"), "{}", text(&run));
    assert!(!out.exists());
}

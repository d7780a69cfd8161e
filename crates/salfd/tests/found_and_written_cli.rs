//! A user anywhere finds the examples, and a command either writes all its outputs or says at
//! once why it cannot: the built-in examples from any folder, output folders checked before the
//! work, errors from the system printed once with the user's path, and a pointer to `--stock`
//! when the storage lacks a brick.

use std::path::Path;
use std::process::{Command, Output};

/// Runs salfd in `dir`.
fn salfd_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_salfd"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("salfd runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn the_examples_are_found_from_any_folder() {
    let away = tempfile::tempdir().unwrap();
    let list = salfd_in(away.path(), &["examples"]);
    assert_eq!(list.status.code(), Some(0), "{}", text(&list.stderr));
    let listed = text(&list.stdout);
    assert_eq!(
        listed.matches("buildable and stable").count(),
        11,
        "{listed}"
    );
    assert!(
        listed.contains("temple") && listed.contains(" 23 bricks"),
        "{listed}"
    );

    let validate = salfd_in(away.path(), &["validate", "temple"]);
    assert_eq!(
        validate.status.code(),
        Some(0),
        "{}",
        text(&validate.stderr)
    );
    assert!(text(&validate.stdout).contains("buildable and stable in every state (23 bricks)"));

    let eval = salfd_in(
        away.path(),
        &[
            "eval",
            "--tasks",
            "spiral",
            "--trials",
            "1",
            "--methods",
            "baseline",
        ],
    );
    assert_eq!(eval.status.code(), Some(0), "{}", text(&eval.stderr));
    assert!(
        text(&eval.stdout).contains("spiral"),
        "{}",
        text(&eval.stdout)
    );

    let unknown = salfd_in(away.path(), &["validate", "tempel"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        text(&unknown.stderr)
            .contains("tempel: cannot read: no such file, and no built-in example is called that"),
        "{}",
        text(&unknown.stderr)
    );
    let missing = salfd_in(away.path(), &["validate", "gone.json"]);
    assert_eq!(
        text(&missing.stderr).matches("No such file").count(),
        0,
        "{}",
        text(&missing.stderr)
    );

    let write = salfd_in(away.path(), &["examples", "--write", "plans"]);
    assert_eq!(write.status.code(), Some(0), "{}", text(&write.stderr));
    let written = std::fs::read_to_string(away.path().join("plans/temple.json")).unwrap();
    let shipped = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/temple.json");
    assert_eq!(written, std::fs::read_to_string(shipped).unwrap());
    assert_eq!(
        std::fs::read_dir(away.path().join("plans"))
            .unwrap()
            .count(),
        11
    );
}

/// A folder no file can be made in, or `None` when this process can write anywhere (root).
fn read_only_folder(parent: &Path) -> Option<std::path::PathBuf> {
    use std::os::unix::fs::PermissionsExt;
    let dir = parent.join("read-only");
    std::fs::create_dir(&dir).unwrap();
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).unwrap();
    match std::fs::write(dir.join("probe"), b"") {
        Ok(()) => None,
        Err(_) => Some(dir),
    }
}

/// Runs `salfd robot spiral -o programs --frames FRAMES` in `dir`, which must exit 2 with
/// nothing written: what it said.
fn refused_frames(dir: &Path, frames: &Path) -> String {
    let run = salfd_in(
        dir,
        &[
            "robot",
            "spiral",
            "-o",
            "programs",
            "--frames",
            frames.to_str().unwrap(),
        ],
    );
    assert_eq!(run.status.code(), Some(2), "{}", text(&run.stderr));
    let said = text(&run.stderr);
    assert!(!dir.join("programs").exists(), "nothing written: {said}");
    said
}

#[test]
fn an_output_that_cannot_be_written_stops_the_command_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    // A file where a folder should be works for every user, root included.
    let blocker = tmp.path().join("blocker");
    std::fs::write(&blocker, b"").unwrap();
    let frames = blocker.join("frames");
    let said = refused_frames(tmp.path(), &frames);
    assert!(
        said.contains("cannot write the frames into") && said.contains("is not a folder"),
        "{said}"
    );
    assert!(!said.contains("probe"), "no temporary path: {said}");

    let Some(read_only) = read_only_folder(tmp.path()) else {
        eprintln!("running as a user who can write anywhere: the read-only folder case is skipped");
        return;
    };
    let frames = read_only.join("frames");
    let said = refused_frames(tmp.path(), &frames);
    assert!(said.contains("does not take new files"), "{said}");
    assert_eq!(
        said.matches("Permission denied").count(),
        1,
        "printed once: {said}"
    );
    assert!(
        !said.contains(".partial") && !said.contains(".tmp"),
        "no temporary path: {said}"
    );
}

#[test]
fn a_plan_the_storage_cannot_stock_points_to_stock() {
    let tmp = tempfile::tempdir().unwrap();
    // Eight red 2x4 bricks stacked: the paper's storage holds six.
    let bricks: Vec<String> = (1..=8)
        .map(|z| {
            format!(r#""{z}": {{"x": 20, "y": 20, "z": {z}, "brick_id": 2, "ori": 0, "color": 4}}"#)
        })
        .collect();
    std::fs::write(
        tmp.path().join("tower.json"),
        format!("{{{}}}", bricks.join(",")),
    )
    .unwrap();
    let run = salfd_in(tmp.path(), &["robot", "tower.json", "-o", "programs"]);
    assert_eq!(run.status.code(), Some(1), "{}", text(&run.stderr));
    let said = text(&run.stderr);
    assert!(said.contains("the storage has no free"), "{said}");
    assert!(said.contains("--stock"), "{said}");
    let stocked = salfd_in(
        tmp.path(),
        &[
            "robot",
            "tower.json",
            "-o",
            "programs",
            "--stock",
            "storage.json",
        ],
    );
    assert_eq!(stocked.status.code(), Some(0), "{}", text(&stocked.stderr));
}

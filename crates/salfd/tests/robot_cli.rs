//! `salfd robot`: exit codes and what it writes.

use std::path::Path;
use std::process::Command;

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");

fn salfd(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_salfd"))
        .args(args)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code().unwrap(), text)
}

#[test]
fn robot_writes_simulates_refuses_and_reports_unreadable_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("spiral");
    let plan = format!("{EXAMPLES}/spiral.json");
    let stock = dir.path().join("stock.json");
    let (code, text) = salfd(&[
        "robot",
        &plan,
        "-o",
        out.to_str().unwrap(),
        "--simulate",
        "--stock",
        stock.to_str().unwrap(),
        "--speed-scale",
        "1",
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("simulated: the build equals the plan"),
        "{text}"
    );
    for f in robot::export::FILE_NAMES {
        assert!(out.join(f).is_file(), "{f} written");
    }
    let stocked = robot::workcell::Workcell::read_path(&stock).unwrap();
    assert_eq!(stocked.slots.len(), 5);

    // A ring of four 2x6s around a 4x4 pocket, filled last by two 2x4s: the second is walled in
    // on all four sides at its own layer, so no press side leaves the tool room.
    let pocket = dir.path().join("pocket.json");
    std::fs::write(
        &pocket,
        r#"{
        "1": {"x": 20, "y": 20, "z": 1, "brick_id": 3, "ori": 1},
        "2": {"x": 26, "y": 20, "z": 1, "brick_id": 3, "ori": 0},
        "3": {"x": 22, "y": 26, "z": 1, "brick_id": 3, "ori": 1},
        "4": {"x": 20, "y": 22, "z": 1, "brick_id": 3, "ori": 0},
        "5": {"x": 22, "y": 22, "z": 1, "brick_id": 2, "ori": 0},
        "6": {"x": 24, "y": 22, "z": 1, "brick_id": 2, "ori": 0}
    }"#,
    )
    .unwrap();
    let refused = dir.path().join("pocket");
    let (code, text) = salfd(&[
        "robot",
        pocket.to_str().unwrap(),
        "-o",
        refused.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("step 6") && text.contains("nothing written"),
        "{text}"
    );
    assert!(!Path::new(&refused).exists());

    let (code, _) = salfd(&[
        "robot",
        "no-such-plan.json",
        "-o",
        refused.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    let (code, _) = salfd(&[
        "robot",
        &plan,
        "-o",
        refused.to_str().unwrap(),
        "--workcell",
        &plan,
    ]);
    assert_eq!(code, 2);
    let (code, _) = salfd(&[
        "robot",
        &plan,
        "-o",
        refused.to_str().unwrap(),
        "--speed-scale",
        "2",
    ]);
    assert_eq!(code, 2);
}

/// Decodes a PNG and checks its size and that it is not blank (the luminance varies).
fn assert_picture(path: &Path, size: (u32, u32)) {
    let image = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    assert_eq!(image.dimensions(), size, "{}", path.display());
    let luma: Vec<f64> = image
        .pixels()
        .map(|p| p.0.iter().map(|&c| f64::from(c)).sum::<f64>() / 3.0)
        .collect();
    let mean = luma.iter().sum::<f64>() / luma.len() as f64;
    let variance = luma.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luma.len() as f64;
    assert!(variance > 100.0, "{}: variance {variance}", path.display());
}

/// The names in a folder, sorted (temporary files of atomic writes would show here).
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn robot_draws_the_stocked_storage_and_frames_of_the_arm() {
    let dir = tempfile::tempdir().unwrap();
    let plan = format!("{EXAMPLES}/spiral.json");
    let stock = dir.path().join("stock.json");
    let frames = dir.path().join("frames");
    let out = dir.path().join("programs");
    let (code, text) = salfd(&[
        "robot",
        &plan,
        "-o",
        out.to_str().unwrap(),
        "--stock",
        stock.to_str().unwrap(),
        "--frames",
        frames.to_str().unwrap(),
        "--picture-size",
        "320x180",
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("its picture to"), "{text}");
    assert_eq!(
        names(dir.path()),
        ["frames", "programs", "stock.json", "stock.png"]
    );
    assert_picture(&dir.path().join("stock.png"), (320, 180));
    assert_eq!(
        names(&frames),
        ["built.png", "carry.png", "pick.png", "place.png"]
    );
    for name in names(&frames) {
        assert_picture(&frames.join(name), (320, 180));
    }

    // N frames evenly spaced; the stock picture where asked.
    let film = dir.path().join("film");
    let picture = dir.path().join("storage.png");
    let (code, text) = salfd(&[
        "robot",
        &plan,
        "-o",
        out.to_str().unwrap(),
        "--stock",
        stock.to_str().unwrap(),
        "--stock-picture",
        picture.to_str().unwrap(),
        "--frames",
        film.to_str().unwrap(),
        "--frame-count",
        "3",
        "--picture-size",
        "64x48",
    ]);
    assert_eq!(code, 0, "{text}");
    assert_eq!(
        names(&film),
        ["frame_0001.png", "frame_0002.png", "frame_0003.png"]
    );
    assert_picture(&picture, (64, 48));

    // A step the plan lacks is refused by name, and nothing is written.
    let nothing = dir.path().join("nothing");
    let (code, text) = salfd(&[
        "robot",
        &plan,
        "-o",
        nothing.to_str().unwrap(),
        "--frames",
        film.to_str().unwrap(),
        "--frame-step",
        "99",
    ]);
    assert_eq!(code, 2, "{text}");
    assert!(
        text.contains("--frame-step 99: the plan has 5 steps"),
        "{text}"
    );
    assert!(!nothing.exists());
}

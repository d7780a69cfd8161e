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

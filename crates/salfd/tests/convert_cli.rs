//! `salfd convert` end to end: task JSON to LDraw and back, BrickGPT text, and bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use lego::formats::{self, Format, ReadOptions};

fn salfd(args: &[&Path]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_salfd"))
        .args(args)
        .output()
        .expect("salfd runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn reference_task(name: &str) -> Option<PathBuf> {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/reference"
    ))
    .join("robotic_lego_manipulation")
    .join(name);
    if path.is_file() {
        Some(path)
    } else {
        println!(
            "skipped: {} not found (../shared/reference)",
            path.display()
        );
        None
    }
}

/// Converts `input` to each path in turn, each conversion reading the previous output.
fn convert_chain(input: &Path, outputs: &[&Path]) {
    let mut from = input;
    for &to in outputs {
        let out = salfd(&[Path::new("convert"), from, to]);
        assert!(
            out.status.success(),
            "convert {from:?} {to:?}: {}",
            stderr(&out)
        );
        from = to;
    }
}

#[test]
fn reference_task_survives_json_to_ldraw_to_json() {
    let Some(input) = reference_task("chair.json") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let ldr = dir.path().join("chair.ldr");
    let json = dir.path().join("chair.json");
    let out = salfd(&[Path::new("convert"), &input, &ldr]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("ldr does not hold the task keys"),
        "the dropped robot keys are named: {}",
        stderr(&out)
    );
    convert_chain(&ldr, &[&json]);
    let original = formats::read_path(&input, &ReadOptions::default()).unwrap();
    let back = formats::read_path(&json, &ReadOptions::default()).unwrap();
    assert_eq!(back, Format::Ldraw.kept(&original));
    let ldraw = std::fs::read_to_string(&ldr).unwrap();
    assert_eq!(ldraw.matches("0 STEP").count(), original.len());
}

#[test]
fn a_plan_keeps_its_bricks_through_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("plan.json");
    std::fs::write(
        &json,
        r#"{"1": {"x": 0, "y": 0, "z": 1, "brick_id": 2, "ori": 1, "color": 4},
            "2": {"x": 1, "y": 0, "z": 2, "brick_id": 12, "ori": 1, "color": 0},
            "3": {"x": 2, "y": 1, "z": 3, "brick_id": 6, "ori": 0, "color": 14}}"#,
    )
    .unwrap();
    let [ldr, mpd, json2] = ["plan.ldr", "plan.mpd", "again.json"].map(|n| dir.path().join(n));
    convert_chain(&json, &[&ldr, &mpd, &json2]);
    let original = formats::read_path(&json, &ReadOptions::default()).unwrap();
    let back = formats::read_path(&json2, &ReadOptions::default()).unwrap();
    assert_eq!(
        back, original,
        "colours and square orientation survive LDraw"
    );

    let txt = dir.path().join("plan.txt");
    let out = salfd(&[Path::new("convert"), &json, &txt]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("txt does not hold the colours"),
        "{}",
        stderr(&out)
    );
    assert_eq!(
        std::fs::read_to_string(&txt).unwrap(),
        "4x2 (0,0,0)\n2x2 (1,0,1)\n1x6 (2,1,2)\n"
    );
}

#[test]
fn a_bad_input_exits_2_naming_the_file_and_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let ldr = dir.path().join("bad.ldr");
    std::fs::write(
        &ldr,
        "0 model\n1 4 40 0 20 1 0 0 0 1 0 0 0 1 3001.dat\n1 4 40 -24 20 0.7 0 0.7 0 1 0 -0.7 0 0.7 3001.dat\n",
    )
    .unwrap();
    let json = dir.path().join("out.json");
    let out = salfd(&[Path::new("convert"), &ldr, &json]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("bad.ldr:3:"), "{err}");
    assert!(err.contains("multiple of 90°"), "{err}");
    assert!(!json.exists(), "nothing is written for a bad input");

    let bad_json = dir.path().join("bad.json");
    std::fs::write(
        &bad_json,
        r#"{"1": {"x": 0, "y": 0, "z": 1, "brick_id": 2, "ori": 0},
            "2": {"x": 0, "y": 0, "z": 2, "brick_id": 77, "ori": 0}}"#,
    )
    .unwrap();
    let out = salfd(&[Path::new("convert"), &bad_json, &dir.path().join("out.ldr")]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("bad.json: step \"2\": unknown brick id 77"),
        "{err}"
    );
}

//! Input a command cannot work with is refused with words that say what is wrong, and nothing is
//! written: plans with no bricks, flags out of range, pictures of unknown formats, plans that
//! cannot be built. And `salfd compare` reads the truth `salfd demo` writes.

use std::path::Path;
use std::process::{Command, Output};

fn salfd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_salfd"))
        .args(args)
        .output()
        .expect("salfd runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Writes `text` to `dir/name` and gives its path.
fn file(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// A two-brick stack that can be built.
const STACK: &str = r#"{"1": {"x": 20, "y": 20, "z": 1, "brick_id": 2, "ori": 0, "color": 4},
    "2": {"x": 20, "y": 21, "z": 2, "brick_id": 12, "ori": 0, "color": 14}}"#;

/// A brick on the plate and one in the air above nothing.
const FLOATING: &str = "2x4 (0,0,0)\n2x2 (10,10,2)\n";

#[test]
fn plans_with_no_bricks_are_refused_in_every_format() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, text) in [("e.json", "{}"), ("e.ldr", ""), ("e.txt", "\n")] {
        let plan = file(tmp.path(), name, text);
        let run = salfd(&["validate", &plan]);
        assert_eq!(run.status.code(), Some(2), "{name}");
        assert!(
            stderr(&run).contains(&format!("{plan}: the plan has no bricks")),
            "{name}: {}",
            stderr(&run)
        );
    }
}

#[test]
fn flags_out_of_range_are_refused_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = file(tmp.path(), "plan.json", STACK);
    let out = tmp.path().join("out");
    let out = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["validate", &plan, "--z-base", "5"], "--z-base"),
        (
            &["convert", &plan, out, "--out-z-base", "7"],
            "--out-z-base",
        ),
        (
            &["learn", "--demo", "-o", out, "--delta-s", "NaN"],
            "--delta-s",
        ),
        (
            &["learn", "--demo", "-o", out, "--delta-s", "2"],
            "--delta-s",
        ),
        (&["eval", "--delta-s", "0"], "--delta-s"),
        (&["card", "--delta-s", "1.5"], "--delta-s"),
        (&["card", "--demos", "0"], "--demos"),
        (&["card", "--steps", "0"], "--steps"),
        (
            &["train", "keyframe", "-o", out, "--learning-rate", "NaN"],
            "--learning-rate",
        ),
        (
            &["train", "keyframe", "-o", out, "--learning-rate", "1e30"],
            "--learning-rate",
        ),
        (
            &["train", "keyframe", "-o", out, "--samples", "0"],
            "--samples",
        ),
        (
            &["train", "keyframe", "-o", out, "--epochs", "0"],
            "--epochs",
        ),
        (
            &["train", "keyframe", "-o", out, "--batch-size", "0"],
            "--batch-size",
        ),
        (
            &["demo", &plan, "-o", out, "--seconds-per-brick", "1e9"],
            "--seconds-per-brick",
        ),
    ];
    for (args, flag) in cases {
        let run = salfd(args);
        let words = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {words}");
        assert!(
            words.contains("invalid value") && words.contains(flag),
            "{args:?}: {words}"
        );
        assert!(!Path::new(out).exists(), "{args:?} wrote {out}");
    }
    let run = salfd(&["demo", &plan, "-o", out, "--seconds-per-brick", "1e9"]);
    assert!(
        stderr(&run).contains("from 1 to 60 seconds"),
        "{}",
        stderr(&run)
    );
}

#[test]
fn render_writes_the_format_its_extension_names() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = file(tmp.path(), "plan.json", STACK);
    let small = ["--size", "16x12", "--supersample", "1"];
    for (name, magic) in [
        ("r.png", &b"\x89PNG"[..]),
        ("r.jpg", &b"\xff\xd8\xff"[..]),
        ("r.JPEG", &b"\xff\xd8\xff"[..]),
    ] {
        let path = tmp.path().join(name);
        let run = salfd(&[&["render", &plan, "-o", path.to_str().unwrap()], &small[..]].concat());
        assert!(run.status.success(), "{name}: {}", stderr(&run));
        assert!(std::fs::read(&path).unwrap().starts_with(magic), "{name}");
    }
    let bmp = tmp.path().join("r.bmp");
    let run = salfd(&[&["render", &plan, "-o", bmp.to_str().unwrap()], &small[..]].concat());
    assert_eq!(run.status.code(), Some(2));
    assert!(
        stderr(&run).contains("r.bmp: a picture is written as PNG (.png) or JPEG"),
        "{}",
        stderr(&run)
    );
    assert!(!bmp.exists());
}

#[test]
fn disassemble_refuses_a_plan_that_cannot_be_built() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = file(tmp.path(), "floating.txt", FLOATING);
    let out = tmp.path().join("apart.json");
    let run = salfd(&["disassemble", &plan, "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("step 2: floating"),
        "{}",
        stderr(&run)
    );
    assert!(stderr(&run).contains("nothing written"), "{}", stderr(&run));
    assert!(!out.exists());
}

/// `salfd demo` of `plan` at a tiny size into `dir`, with `extra` arguments.
fn demo(plan: &str, dir: &Path, extra: &[&str]) -> Output {
    let base = [
        "demo",
        plan,
        "-o",
        dir.to_str().unwrap(),
        "--size",
        "32x24",
        "--fps",
        "1",
    ];
    salfd(&[&base[..], extra].concat())
}

#[test]
fn demo_refuses_a_plan_that_cannot_be_built_unless_allowed() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = file(tmp.path(), "floating.txt", FLOATING);
    let rec = tmp.path().join("rec");
    let run = demo(&plan, &rec, &[]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("step 2: floating"),
        "{}",
        stderr(&run)
    );
    assert!(
        stderr(&run).contains("--allow-unbuildable"),
        "{}",
        stderr(&run)
    );
    assert!(!rec.exists());
    let run = demo(&plan, &rec, &["--allow-unbuildable"]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(stderr(&run).contains("warning: "), "{}", stderr(&run));
    assert!(rec.join("truth.json").exists());
}

#[test]
fn compare_reads_the_truth_of_a_recording() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = file(tmp.path(), "plan.json", STACK);
    let rec = tmp.path().join("rec");
    let run = demo(&plan, &rec, &[]);
    assert!(run.status.success(), "{}", stderr(&run));
    let truth = rec.join("truth.json");
    for target in [&truth, &rec] {
        let run = salfd(&["compare", &plan, target.to_str().unwrap()]);
        assert_eq!(run.status.code(), Some(0), "{target:?}: {}", stderr(&run));
        assert!(String::from_utf8_lossy(&run.stdout).contains("0 of 2 steps differ"));
    }
    let other = file(tmp.path(), "other.txt", "2x4 (0,0,0)\n");
    let run = salfd(&["compare", &other, truth.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
}

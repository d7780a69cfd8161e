//! `salfd validate` end to end: exit codes 0 (buildable), 1 (not), 2 (unreadable), and
//! BrickGPT's verdicts on its own checks — collision, floating, not connected, in and out of
//! bounds — on small BrickGPT text plans on BrickGPT's 20x20 world.

use std::process::Output;

struct Verdict {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Runs `salfd validate` on a BrickGPT text plan on a 20x20 plate.
fn validate(plan: &str) -> Verdict {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("plan.txt");
    std::fs::write(&path, plan).unwrap();
    let output: Output = std::process::Command::new(env!("CARGO_BIN_EXE_salfd"))
        .arg("validate")
        .arg(&path)
        .args(["--plate", "20x20"])
        .output()
        .expect("salfd runs");
    Verdict {
        code: output.status.code(),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

#[test]
fn a_stable_stack_is_buildable() {
    let v = validate("2x4 (0,0,0)\n4x2 (0,0,1)\n2x2 (1,1,2)\n");
    assert_eq!(v.code, Some(0), "{}", v.stdout);
    assert!(
        v.stdout
            .contains("buildable and stable in every state (3 bricks)"),
        "{}",
        v.stdout
    );
}

#[test]
fn collision_is_named_with_both_steps() {
    let v = validate("2x4 (0,0,0)\n2x4 (1,2,0)\n");
    assert_eq!(v.code, Some(1), "{}", v.stdout);
    assert!(
        v.stdout.contains("step 2: collision with step 1"),
        "{}",
        v.stdout
    );
}

#[test]
fn a_brick_touching_no_layer_is_floating() {
    let v = validate("2x4 (0,0,0)\n2x2 (10,10,2)\n");
    assert_eq!(v.code, Some(1), "{}", v.stdout);
    assert!(v.stdout.contains("step 2: floating"), "{}", v.stdout);
    assert!(!v.stdout.contains("step 1:"), "{}", v.stdout);
}

#[test]
fn bricks_linked_only_to_each_other_are_not_connected() {
    let v = validate("2x4 (0,0,0)\n2x2 (10,10,1)\n2x2 (11,11,2)\n");
    assert_eq!(v.code, Some(1), "{}", v.stdout);
    assert!(v.stdout.contains("step 2: not connected"), "{}", v.stdout);
    assert!(v.stdout.contains("step 3: not connected"), "{}", v.stdout);
    assert!(!v.stdout.contains(": floating:"), "{}", v.stdout);
}

#[test]
fn bricks_at_the_plate_edge_are_in_bounds_and_past_it_out() {
    let v = validate("2x4 (18,16,0)\n4x2 (16,0,0)\n");
    assert_eq!(v.code, Some(0), "{}", v.stdout);
    let v = validate("2x4 (19,16,0)\n");
    assert_eq!(v.code, Some(1), "{}", v.stdout);
    assert!(v.stdout.contains("step 1: out of bounds"), "{}", v.stdout);
    let v = validate("4x2 (0,19,0)\n");
    assert!(v.stdout.contains("step 1: out of bounds"), "{}", v.stdout);
}

#[test]
fn an_unreadable_plan_exits_2_naming_the_line() {
    let v = validate("2x4 (0,0,0)\n3x3 (0,0,1)\n");
    assert_eq!(v.code, Some(2));
    assert!(
        v.stderr.contains("plan.txt:2: no 3x3 brick"),
        "{}",
        v.stderr
    );
    let missing = std::process::Command::new(env!("CARGO_BIN_EXE_salfd"))
        .args(["validate", "/nonexistent/plan.json"])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/plan.json: cannot read"),
        "{}",
        String::from_utf8_lossy(&missing.stderr)
    );
}

#[test]
fn a_staircase_that_falls_is_refused_as_unstable() {
    // FACTS.md: 2x4 bricks stepped two studs along x, one per layer: 19 levels stand, 20 fall.
    let dir = tempfile::tempdir().unwrap();
    let run = |levels: u32| {
        let plan: String = (0..levels)
            .map(|i| format!("4x2 ({},0,{i})\n", 2 * i))
            .collect();
        let path = dir.path().join(format!("stairs{levels}.txt"));
        std::fs::write(&path, plan).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_salfd"))
            .arg("validate")
            .arg(&path)
            .output()
            .expect("salfd runs");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let (code, stdout) = run(19);
    assert_eq!(code, Some(0), "{stdout}");
    let (code, stdout) = run(20);
    assert_eq!(code, Some(1), "{stdout}");
    assert!(stdout.contains("step 20: unstable"), "{stdout}");
}

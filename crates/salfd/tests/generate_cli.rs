//! `salfd generate` writes random plans that validate and repeat with their seed, and
//! `salfd eval --structures random` demonstrates such plans.

use std::process::{Command, Output};

fn salfd(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_salfd"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("salfd runs")
}

fn said(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned() + &String::from_utf8_lossy(&output.stderr)
}

#[test]
fn a_generated_plan_validates_and_repeats_with_its_seed() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, seed) in [("a.json", "7"), ("b.json", "7"), ("c.json", "8")] {
        let run = salfd(
            tmp.path(),
            &["generate", "-o", name, "--seed", seed, "--bricks", "14"],
        );
        assert_eq!(run.status.code(), Some(0), "{}", said(&run));
        assert!(said(&run).contains("14 bricks"), "{}", said(&run));
        let validate = salfd(tmp.path(), &["validate", name]);
        assert_eq!(validate.status.code(), Some(0), "{}", said(&validate));
    }
    let read = |n: &str| std::fs::read_to_string(tmp.path().join(n)).unwrap();
    assert_eq!(read("a.json"), read("b.json"));
    assert_ne!(read("a.json"), read("c.json"));
    let refused = salfd(tmp.path(), &["generate", "-o", "d.json", "--bricks", "0"]);
    assert_eq!(refused.status.code(), Some(2), "{}", said(&refused));
    assert!(!tmp.path().join("d.json").exists());
}

#[test]
fn eval_demonstrates_random_plans() {
    let tmp = tempfile::tempdir().unwrap();
    let run = salfd(
        tmp.path(),
        &[
            "eval",
            "--structures",
            "random",
            "--count",
            "2",
            "--structure-seed",
            "5",
            "--trials",
            "1",
            "--methods",
            "baseline",
        ],
    );
    assert_eq!(run.status.code(), Some(0), "{}", said(&run));
    let out = said(&run);
    assert!(
        out.contains("random-5") && out.contains("random-6"),
        "{out}"
    );
}

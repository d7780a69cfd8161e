//! `salfd stability`: exit codes and the JSON report, on plans written to a temporary folder.

use std::path::Path;
use std::process::{Command, Output};

/// A task JSON of 2x4 bricks lying along x at y = 21, one step per `(x, z)`.
fn plan(steps: &[(u32, u32)]) -> String {
    let entries: Vec<String> = steps
        .iter()
        .enumerate()
        .map(|(i, (x, z))| {
            format!(
                "\"{}\": {{\"x\": {x}, \"y\": 21, \"z\": {z}, \"brick_id\": 2, \"ori\": 1}}",
                i + 1
            )
        })
        .collect();
    format!("{{{}}}", entries.join(", "))
}

/// A staircase of `levels` steps, each 2 studs along from the one below.
fn staircase(levels: u32) -> Vec<(u32, u32)> {
    (1..=levels).map(|z| (2 * (z - 1), z)).collect()
}

fn salfd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_salfd"))
        .args(args)
        .output()
        .expect("salfd runs")
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn a_standing_plan_exits_0() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "low.json", &plan(&staircase(5)));
    let out = salfd(&["stability", &path]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("every state stands"), "{text}");
}

#[test]
fn a_plan_that_falls_exits_1_and_names_the_step_and_brick() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "high.json", &plan(&staircase(20)));
    let out = salfd(&["stability", &path, "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["all_stand"], false);
    assert_eq!(report["first_assembly_fall"], 20);
    assert_eq!(report["first_disassembly_fall"], 0);
    let last = &report["assembly"][19];
    assert_eq!(last["verdict"], "falls");
    assert_eq!(last["weakest"]["step"], 2);
    assert_eq!(last["weakest"]["status"], "breaks");
    assert_eq!(report["assembly"][18]["verdict"], "stands");
    assert_eq!(report["disassembly"][1]["state_after_step"], 19);
    assert_eq!(report["disassembly"][1]["verdict"], "stands");
    assert_eq!(report["finished"]["bricks"].as_array().unwrap().len(), 20);
}

#[test]
fn an_unreadable_plan_exits_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "broken.json", "{\"1\": {\"x\": 0}");
    let out = salfd(&["stability", &path]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("broken.json"));
}

#[test]
fn render_stability_colours_the_loaded_step_red_and_the_free_top_green() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "stairs.json", &plan(&staircase(19)));
    let png = dir.path().join("stairs.png");
    let out = salfd(&[
        "render",
        &path,
        "--stability",
        "--supersample",
        "1",
        "--size",
        "320x240",
        "-o",
        png.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("stability: stands"), "{text}");
    let image = image::open(&png).unwrap().to_rgb8();
    let is = |want: [u8; 3]| {
        image.pixels().any(|p| {
            p.0.iter()
                .zip(want)
                .all(|(&a, b)| (i32::from(a) - i32::from(b)).abs() < 60)
        })
    };
    let [hot, cool] = [0.95, 0.0].map(lego::stability::score_colour);
    assert!(is(hot), "no brick near capacity drawn");
    assert!(is(cool), "no relaxed brick drawn");
}

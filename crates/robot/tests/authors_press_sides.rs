//! The authors' own plans were built by their robot, so every `press_side` they give in a plan
//! that one arm builds top-down must leave the tool room by our footprint model and press-side
//! codes (`lego::PressSide`). (Their plans built with a second arm's support are left out.)

use lego::formats::{self, ReadOptions};
use robot::tool::obstruction;

const REFERENCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/reference/robotic_lego_manipulation"
);

#[test]
fn every_press_side_in_the_authors_plans_is_clear() {
    let Ok(entries) = std::fs::read_dir(REFERENCE) else {
        println!("skipped: {REFERENCE} is absent");
        return;
    };
    let mut checked = 0;
    let mut blocked = Vec::new();
    for entry in entries {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.ends_with(".json") || name.starts_with("env_setup") || name == "lego_library.json"
        {
            continue;
        }
        let z_base = if name == "test.json" { 0 } else { 1 };
        let options = ReadOptions {
            z_base,
            ..ReadOptions::default()
        };
        let plan = formats::read_path(&path, &options).unwrap();
        if !lego::buildability::check(&plan).is_buildable() {
            continue;
        }
        for (i, brick) in plan.bricks.iter().enumerate() {
            let Some(side) = brick.meta.press_side else {
                continue;
            };
            checked += 1;
            if let Some(other) = obstruction(brick, side, &plan.bricks[..i]) {
                blocked.push(format!(
                    "{name} step {}: side {} hits {other}",
                    i + 1,
                    side.code()
                ));
            }
        }
    }
    println!("{checked} press sides checked");
    assert!(checked >= 90, "only {checked} press sides checked");
    assert!(blocked.is_empty(), "{blocked:#?}");
}

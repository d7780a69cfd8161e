//! The formats against real plans: every task file of the authors (in `../shared/reference/`)
//! and of the project's `examples/` survives LDraw (and MPD, and BrickGPT text) and back, and
//! BrickGPT's `.txt` and `.ldr` of the same design read as the same structure. The tests on the
//! reference files skip, saying so, when those files are absent.

use std::path::{Path, PathBuf};

use lego::Structure;
use lego::formats::{self, Format, ReadOptions, WriteOptions};

fn reference() -> Option<PathBuf> {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/reference"
    ));
    if dir.is_dir() {
        Some(dir.to_path_buf())
    } else {
        println!(
            "skipped: reference files not found at {} (../shared/reference)",
            dir.display()
        );
        None
    }
}

/// The authors' task files: every JSON file but the workcell and brick library files.
fn task_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join("robotic_lego_manipulation"))
        .expect("the reference folder lists")
        .map(|entry| entry.expect("a readable entry").path())
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            name.ends_with(".json") && !name.starts_with("env_setup") && name != "lego_library.json"
        })
        .collect();
    files.sort();
    files
}

/// The layer number of bricks on the plate in an authors' file: `test.json` is StableLego's.
fn z_base(path: &Path) -> u32 {
    u32::from(path.file_name().unwrap() != "test.json")
}

fn round_trip(structure: &Structure, format: Format) -> Structure {
    let text = formats::write_string(structure, format, &WriteOptions::default());
    formats::read_str(&text, format, "round trip", &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{} does not read back: {e}\n{text}", format.name()))
}

/// Reads the plan at `path` and checks that every format gives back what it holds of it.
fn survives_every_format(path: &Path, z_base: u32) {
    let options = ReadOptions {
        z_base,
        ..ReadOptions::default()
    };
    let plan =
        formats::read_path(path, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(!plan.is_empty(), "{}", path.display());
    assert_eq!(
        round_trip(&plan, Format::TaskJson),
        plan,
        "{}",
        path.display()
    );
    for format in [Format::Ldraw, Format::Mpd, Format::BrickGpt] {
        assert_eq!(
            round_trip(&plan, format),
            format.kept(&plan),
            "{} through {}",
            path.display(),
            format.name()
        );
    }
}

#[test]
fn every_task_file_survives_every_format() {
    let Some(dir) = reference() else { return };
    let files = task_files(&dir);
    assert!(
        files.len() >= 12,
        "expected the 12 task files, found {files:?}"
    );
    for path in files {
        survives_every_format(&path, z_base(&path));
    }
}

#[test]
fn every_example_survives_every_format() {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples"));
    let mut count = 0;
    for entry in std::fs::read_dir(dir).expect("examples/ lists") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            survives_every_format(&path, 1);
            count += 1;
        }
    }
    assert!(count >= 11, "expected the eleven examples, found {count}");
}

#[test]
fn task_files_convert_to_ldraw_files_and_back() {
    let Some(dir) = reference() else { return };
    let out = tempfile::tempdir().unwrap();
    for path in task_files(&dir) {
        let options = ReadOptions {
            z_base: z_base(&path),
            ..ReadOptions::default()
        };
        let plan = formats::read_path(&path, &options).unwrap();
        let ldr = out.path().join("plan.ldr");
        formats::write_path(&plan, &ldr, &WriteOptions::default()).unwrap();
        let json = out.path().join("plan.json");
        let from_ldr = formats::read_path(&ldr, &ReadOptions::default()).unwrap();
        formats::write_path(&from_ldr, &json, &WriteOptions::default()).unwrap();
        let back = formats::read_path(&json, &ReadOptions::default()).unwrap();
        assert_eq!(back, Format::Ldraw.kept(&plan), "{}", path.display());
    }
}

#[test]
fn brickgpt_text_and_ldraw_of_the_same_design_agree() {
    let Some(dir) = reference() else { return };
    for design in ["chair", "guitar"] {
        let read = |ext: &str| {
            let path = dir.join("brickgpt").join(format!("{design}.{ext}"));
            formats::read_path(&path, &ReadOptions::default())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        };
        let text = read("txt");
        let ldraw = read("ldr");
        assert!(text.len() > 20, "{design}: {} bricks", text.len());
        assert!(
            ldraw
                .bricks
                .iter()
                .all(|b| b.colour == lego::Colour::MediumLime),
            "{design}: BrickGPT writes colour 115"
        );
        // The text holds no colour: compare everything else, brick by brick in order.
        assert_eq!(Format::BrickGpt.kept(&ldraw), text, "{design}");
        // And our own LDraw of the text design reads back as the design.
        assert_eq!(round_trip(&text, Format::Ldraw), text, "{design}");
    }
}

/// The position and part of each type 1 line of an LDraw text, in order.
fn placements(ldraw: &str) -> Vec<([f64; 3], String)> {
    ldraw
        .lines()
        .filter(|l| l.starts_with("1 "))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let at = |i: usize| f[i].parse::<f64>().unwrap();
            ([at(2), at(3), at(4)], f[14].to_ascii_lowercase())
        })
        .collect()
}

#[test]
fn our_ldraw_of_brickgpt_designs_puts_every_part_where_brickgpt_does() {
    let Some(dir) = reference() else { return };
    for design in ["chair", "guitar"] {
        let path = dir.join("brickgpt").join(format!("{design}.txt"));
        let plan = formats::read_path(&path, &ReadOptions::default()).unwrap();
        let ours = formats::write_string(&plan, Format::Ldraw, &WriteOptions::default());
        let theirs = std::fs::read_to_string(path.with_extension("ldr")).unwrap();
        assert_eq!(placements(&ours), placements(&theirs), "{design}");
    }
}

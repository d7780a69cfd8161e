//! The project's example plans in `examples/`: the paper's eight prompts with its brick counts and
//! three stacks, each buildable top-down by one arm, in the paper's bricks, in the middle of the
//! plate, and written as salfd writes task JSON.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use lego::formats::{self, Format, ReadOptions, WriteOptions};
use lego::{BrickKind, Colour, Structure, buildability};

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");

/// Whether a prompt is a flat character (every brick on the plate) or a 3D object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    Flat,
    Solid,
}

/// The paper's prompts: file stem, the paper's brick count, shape.
const PROMPTS: [(&str, usize, Shape); 8] = [
    ("ai", 10, Shape::Flat),
    ("ri", 12, Shape::Flat),
    ("human", 17, Shape::Solid),
    ("chair", 21, Shape::Solid),
    ("spiral", 5, Shape::Solid),
    ("bridge", 19, Shape::Solid),
    ("pyramid", 15, Shape::Solid),
    ("temple", 23, Shape::Solid),
];

/// The stacks straight up: file stem, brick, colour.
const STACKS: [(&str, BrickKind, Colour); 3] = [
    ("stack_1x8_red", BrickKind::B1x8, Colour::Red),
    ("stack_2x6_red", BrickKind::B2x6, Colour::Red),
    ("stack_1x6_yellow", BrickKind::B1x6, Colour::Yellow),
];

/// How many bricks high a stack is.
const STACK_HEIGHT: u32 = 6;

/// The stud cells `[MIDDLE.0, MIDDLE.1)` along x and y that every example keeps within, so that a
/// camera above the plate's centre sees it whole.
const MIDDLE: (u32, u32) = (12, 36);

fn path_of(stem: &str) -> PathBuf {
    Path::new(EXAMPLES).join(format!("{stem}.json"))
}

fn read(path: &Path) -> Structure {
    formats::read_path(path, &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{} does not read: {e}", path.display()))
}

fn example_paths() -> Vec<PathBuf> {
    let dir = fs::canonicalize(EXAMPLES).expect("examples/ exists");
    let mut paths: Vec<PathBuf> = fs::read_dir(dir)
        .expect("examples/ is readable")
        .map(|entry| entry.expect("examples/ entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    paths
}

fn colours(structure: &Structure) -> BTreeSet<Colour> {
    structure.bricks.iter().map(|b| b.colour).collect()
}

#[test]
fn every_example_is_buildable_by_one_arm() {
    let paths = example_paths();
    assert!(!paths.is_empty(), "no examples found in {EXAMPLES}");
    for path in paths {
        let report = buildability::check(&read(&path));
        let findings: Vec<String> = report.findings.iter().map(ToString::to_string).collect();
        assert!(
            report.is_buildable(),
            "{} is not buildable:\n{}",
            path.display(),
            findings.join("\n")
        );
    }
}

#[test]
fn every_example_is_a_listed_prompt_or_stack_and_in_the_readme() {
    let listed: BTreeSet<&str> = PROMPTS
        .iter()
        .map(|p| p.0)
        .chain(STACKS.iter().map(|s| s.0))
        .collect();
    let on_disk: BTreeSet<String> = example_paths()
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    let on_disk: BTreeSet<&str> = on_disk.iter().map(String::as_str).collect();
    assert_eq!(on_disk, listed, "examples/*.json and the lists here differ");
    let readme = fs::read_to_string(Path::new(EXAMPLES).join("README.md"))
        .expect("examples/README.md is readable");
    for stem in listed {
        assert!(
            readme.contains(&format!("`{stem}.json`")),
            "examples/README.md does not describe {stem}.json"
        );
    }
}

#[test]
fn prompts_have_the_papers_brick_counts_and_shapes() {
    for (stem, count, shape) in PROMPTS {
        let structure = read(&path_of(stem));
        assert_eq!(
            structure.len(),
            count,
            "{stem}.json: the paper's {stem} has {count} bricks"
        );
        match shape {
            Shape::Flat => assert_eq!(structure.top_layer(), 1, "{stem}.json is a flat letter"),
            Shape::Solid => assert!(structure.top_layer() > 1, "{stem}.json is 3D"),
        }
    }
}

#[test]
fn prompts_use_black_among_at_least_three_colours() {
    for (stem, ..) in PROMPTS {
        let used = colours(&read(&path_of(stem)));
        assert!(used.contains(&Colour::Black), "{stem}.json uses no black");
        assert!(used.len() >= 3, "{stem}.json uses only {used:?}");
    }
}

#[test]
fn stacks_are_six_like_bricks_straight_up() {
    for (stem, kind, colour) in STACKS {
        let structure = read(&path_of(stem));
        let first = &structure.bricks[0];
        assert_eq!(structure.len(), STACK_HEIGHT as usize, "{stem}.json");
        for (layer, brick) in (1..).zip(&structure.bricks) {
            assert_eq!(
                brick.z, layer,
                "{stem}.json: brick {layer} is not on layer {layer}"
            );
            assert_eq!(
                (brick.kind, brick.colour),
                (kind, colour),
                "{stem}.json layer {layer}"
            );
            assert_eq!(
                (brick.x, brick.y, brick.ori),
                (first.x, first.y, first.ori),
                "{stem}.json: layer {layer} is not straight above layer 1"
            );
        }
    }
}

#[test]
fn examples_use_the_papers_bricks_in_the_middle_of_the_plate() {
    for path in example_paths() {
        let structure = read(&path);
        for (step, brick) in (1..).zip(&structure.bricks) {
            assert!(
                BrickKind::PAPER.contains(&brick.kind),
                "{} step {step}: {:?} is not one of the paper's bricks",
                path.display(),
                brick.kind
            );
        }
        let (x0, y0, x1, y1) = structure.extent().expect("an example has bricks");
        assert!(
            x0 >= MIDDLE.0 && y0 >= MIDDLE.0 && x1 <= MIDDLE.1 && y1 <= MIDDLE.1,
            "{} spans x {x0}..{x1}, y {y0}..{y1}: outside the middle {MIDDLE:?}",
            path.display()
        );
    }
}

#[test]
fn examples_are_written_as_salfd_writes_them() {
    for path in example_paths() {
        let text = fs::read_to_string(&path).expect("example is readable");
        let written =
            formats::write_string(&read(&path), Format::TaskJson, &WriteOptions::default());
        assert_eq!(
            text,
            written,
            "{} is not normalised: run `salfd convert` on it",
            path.display()
        );
    }
}

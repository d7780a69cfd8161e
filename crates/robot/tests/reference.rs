//! Our constants and readers against the authors' own files in `../shared/reference/` (skipped
//! with a message where that folder is absent).

use std::path::PathBuf;

use lego::BrickKind;
use robot::dh::{BASE_HEIGHT, ToolFrame, parse_table};
use robot::workcell::Workcell;

fn reference(sub: &str) -> Option<PathBuf> {
    let path = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/reference"
    ))
    .join(sub);
    if path.exists() {
        Some(path)
    } else {
        println!("skipped: {} is absent", path.display());
        None
    }
}

#[test]
fn the_dh_tables_match_the_authors_robot_properties() {
    let Some(dir) = reference("robotic_lego_manipulation/robot_properties") else {
        return;
    };
    for (tool, file) in ToolFrame::ALL {
        let path = dir.join(file);
        let rows = parse_table(&std::fs::read_to_string(&path).unwrap(), file).unwrap();
        assert_eq!(rows.len(), 6, "{file}");
        for (i, (theirs, ours)) in rows.iter().zip(tool.table()).enumerate() {
            let pairs = [
                (theirs.theta_offset, ours.theta_offset),
                (theirs.d, ours.d),
                (theirs.a, ours.a),
                (theirs.alpha, ours.alpha),
            ];
            for (a, b) in pairs {
                assert!((a - b).abs() < 1e-6, "{file} row {}: {a} vs {b}", i + 1);
            }
        }
    }
    // FANUC_base.txt: the first DH frame 0.33 m above the mount.
    let base = std::fs::read_to_string(dir.join("FANUC_base.txt")).unwrap();
    let numbers: Vec<f64> = base
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(numbers.len(), 16);
    assert!((numbers[11] - BASE_HEIGHT).abs() < 1e-12);
}

#[test]
fn the_papers_workcell_reads_with_size_named_slots() {
    let Some(path) = reference("salfd_workcell/env_setup.json") else {
        return;
    };
    let cell = Workcell::read_path(&path).unwrap();
    assert_eq!(cell.slots.len(), 46);
    assert_eq!((cell.assembly.width, cell.assembly.depth), (48, 48));
    assert!((cell.storage.centre[0] - 0.924808).abs() < 1e-12);
    let b24_3 = cell.slots.iter().find(|s| s.name == "b24_3").unwrap();
    assert_eq!(
        (b24_3.kind, b24_3.x, b24_3.y, b24_3.z),
        (BrickKind::B2x4, 3, 14, 1)
    );
    assert!(cell.slots.iter().all(|s| s.colour.is_none()));
    let b12 = cell
        .slots
        .iter()
        .filter(|s| s.kind == BrickKind::B1x2)
        .count();
    assert_eq!(b12, 12);
}

#[test]
fn the_authors_earlier_workcells_read_with_id_named_slots() {
    let Some(dir) = reference("robotic_lego_manipulation") else {
        return;
    };
    let cell = Workcell::read_path(&dir.join("env_setup_bridge.json")).unwrap();
    let kind = |name: &str| cell.slots.iter().find(|s| s.name == name).unwrap().kind;
    assert_eq!(kind("b2_1"), BrickKind::B2x4);
    assert_eq!(kind("b5_11"), BrickKind::B1x4);
    assert_eq!(kind("b6_1"), BrickKind::B1x6);
    assert!((cell.assembly.rpy[2] - 0.01672).abs() < 1e-12);
    for file in [
        "env_setup.json",
        "env_setup_stairs.json",
        "env_setup_tower.json",
    ] {
        Workcell::read_path(&dir.join(file)).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn malformed_workcells_are_refused_naming_the_key() {
    let plates = r#""assemble_plate": {"x": 0.5, "y": 0, "z": 0, "width": 48, "height": 48},
                    "storage_plate": {"x": 0.5, "y": 0.3, "z": 0, "width": 48, "height": 48}"#;
    let cases = [
        ("{}".to_string(), "assemble_plate"),
        (
            format!("{{{plates}, \"b24\": {{\"x\": 1, \"y\": 1, \"z\": 1}}}}"),
            "b24",
        ),
        (
            format!("{{{plates}, \"b24_1\": {{\"x\": 47, \"y\": 1, \"z\": 1}}}}"),
            "off the storage plate",
        ),
        (
            format!("{{{plates}, \"b24_1\": {{\"x\": 1, \"y\": 1}}}}"),
            "\"z\"",
        ),
        (
            format!("{{{plates}, \"b24_1\": {{\"x\": 1, \"y\": 1, \"z\": 1, \"colour\": 3}}}}"),
            "colour",
        ),
    ];
    for (text, needle) in cases {
        let err = Workcell::from_json_str(&text, "cell.json")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("cell.json: ") && err.contains(needle),
            "{err}"
        );
    }
}

#[test]
fn the_authors_plans_build_and_simulate_on_a_stocked_storage() {
    use lego::formats::{self, ReadOptions};
    use robot::program::{Options, build};
    use robot::simulate::verify;
    use robot::storage::{paper_workcell, stock, stored_bricks};
    let Some(dir) = reference("robotic_lego_manipulation") else {
        return;
    };
    // RI winds the wrist far enough that, without unwinding while crossing, a twist would flip it.
    for name in ["AI", "RI", "chair", "bridge"] {
        let mut plan =
            formats::read_path(&dir.join(format!("{name}.json")), &ReadOptions::default()).unwrap();
        plan.bricks.iter_mut().for_each(|b| b.meta.brick_seq = None);
        let cell = stock(&plan, &paper_workcell()).unwrap();
        let programs =
            build(&plan, &cell, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let stored = stored_bricks(&cell, &programs.plan, &programs.slots);
        let report = verify(
            &programs.assembly.waypoints,
            &programs.disassembly.waypoints,
            &plan,
            &cell,
            &stored,
        )
        .unwrap();
        assert!(
            report.built_matches_plan && report.storage_restored,
            "{name}"
        );
    }
}

//! Every example plan in `examples/` yields programs on the default workcell that pass every
//! check, read back from the written `.LS` files and simulate to the plan and back to storage,
//! and whose programs keep the tool on its planned path while it is on a brick, within 4 s a
//! brick.

use lego::formats::{self, ReadOptions};
use robot::export::{fanuc_ls, files, write_all};
use robot::program::{Options, build};
use robot::simulate::verify;
use robot::storage::{paper_workcell, stored_bricks};

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");

#[test]
fn every_example_builds_simulates_and_comes_apart() {
    let mut paths: Vec<_> = std::fs::read_dir(EXAMPLES)
        .expect("examples/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 11, "the project's examples");
    let workcell = paper_workcell();
    let options = Options::default();
    for path in &paths {
        let name = path.file_stem().unwrap().to_string_lossy();
        let plan = formats::read_path(path, &ReadOptions::default()).unwrap();
        let built = build(&plan, &workcell, &options);
        let programs = built.unwrap_or_else(|e| panic!("{name}: {e}"));
        let dir = tempfile::tempdir().unwrap();
        write_all(dir.path(), &files(&programs, options.speed_scale)).unwrap();
        let read = |f: &str| {
            let p = dir.path().join(f);
            fanuc_ls::parse(
                &std::fs::read_to_string(&p).unwrap(),
                &p.display().to_string(),
            )
            .unwrap()
        };
        let stored = stored_bricks(&workcell, &programs.plan, &programs.slots);
        let report = verify(
            &read("ASSEMBLY.LS"),
            &read("DISASSEMBLY.LS"),
            &plan,
            &workcell,
            &stored,
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            report.built_matches_plan,
            "{name}: the simulated build differs from the plan"
        );
        assert!(
            report.storage_restored,
            "{name}: the storage is not as it was"
        );
        // On a brick the stream keeps to the straight path (0.5 mm, 0.2°); a brick takes at most
        // 4 s on average and no step over 5 s at the default speed.
        let n = plan.bricks.len() as f64;
        for (program, which) in [
            (&programs.assembly, "assembly"),
            (&programs.disassembly, "disassembly"),
        ] {
            let (step, strays) = program.worst_path_error().unwrap();
            assert!(
                strays.mm <= 0.5,
                "{name}: {which} step {step} strays {:.2} mm from its path",
                strays.mm
            );
            assert!(
                program.path_errors.iter().all(|e| e.deg <= 0.2),
                "{name}: {which} turns off its path"
            );
            assert!(
                program.duration() / n <= 4.0,
                "{name}: {which} takes {:.2} s a brick",
                program.duration() / n
            );
            let slowest = program.step_seconds.iter().copied().fold(0.0, f64::max);
            assert!(
                slowest <= 5.0,
                "{name}: a {which} step takes {slowest:.2} s"
            );
        }
        let worst = programs
            .assembly
            .step_seconds
            .iter()
            .cloned()
            .fold(0.0, f64::max);
        println!(
            "{name}: {} bricks, assembly {:.1} s ({:.2} s/brick, slowest {:.2} s), disassembly {:.1} s ({:.2} s/brick)",
            plan.bricks.len(),
            programs.assembly.duration(),
            programs.assembly.duration() / n,
            worst,
            programs.disassembly.duration(),
            programs.disassembly.duration() / n,
        );
    }
}

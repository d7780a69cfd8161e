//! Programs for plans built in code: built, checked, timed and simulated.

use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use robot::RobotError;
use robot::export::{fanuc_ls, files, write_all};
use robot::program::{Options, Programs, build};
use robot::simulate::verify;
use robot::storage::{paper_workcell, stock, stored_bricks};
use robot::workcell::Workcell;

fn brick(kind: BrickKind, colour: Colour, x: u32, y: u32, z: u32, ori: Orientation) -> Brick {
    Brick::new(kind, colour, x, y, z, ori)
}

/// A 2x4 staircase of `n` levels stepped 2 studs along x.
pub fn staircase(n: u32) -> Structure {
    let bricks = (0..n)
        .map(|i| {
            brick(
                BrickKind::B2x4,
                Colour::Red,
                20 + 2 * i,
                20,
                i + 1,
                Orientation::AlongX,
            )
        })
        .collect();
    Structure::new(Plate::STANDARD, bricks)
}

/// A small wall with bricks side by side and a second course across the joints.
pub fn wall() -> Structure {
    use BrickKind::*;
    use Orientation::*;
    let bricks = vec![
        brick(B1x4, Colour::Blue, 10, 10, 1, AlongX),
        brick(B1x4, Colour::Blue, 14, 10, 1, AlongX),
        brick(B1x2, Colour::Yellow, 18, 10, 1, AlongX),
        brick(B1x8, Colour::White, 12, 10, 2, AlongX),
        brick(B2x2, Colour::Green, 10, 11, 1, AlongY),
        brick(B2x6, Colour::Black, 12, 11, 1, AlongX),
        brick(B1x6, Colour::Red, 10, 12, 2, AlongY),
        brick(B1x2, Colour::Orange, 20, 10, 1, AlongX),
    ];
    Structure::new(Plate::STANDARD, bricks)
}

#[test]
fn plans_yield_checked_programs_within_the_paper_time() {
    let workcell = paper_workcell();
    for (name, plan) in [("staircase", staircase(5)), ("wall", wall())] {
        let programs =
            build(&plan, &workcell, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let asm = &programs.assembly;
        let dis = &programs.disassembly;
        println!(
            "{name}: assembly {:.2} s ({:?}), disassembly {:.2} s",
            asm.duration(),
            asm.step_seconds
                .iter()
                .map(|t| format!("{t:.2}"))
                .collect::<Vec<_>>(),
            dis.duration()
        );
        assert!(
            programs
                .plan
                .bricks
                .iter()
                .all(|b| b.meta.press_side.is_some() && b.meta.brick_seq.is_some())
        );
        for program in [asm, dis] {
            let slowest = program.step_seconds.iter().copied().fold(0.0, f64::max);
            assert!(slowest <= 5.0, "{name}: a step takes {slowest:.2} s");
        }
        simulate_written_programs(&programs, &plan, &workcell, name);
    }
}

/// Writes the programs, reads the `.LS` files back and runs them in the simulated world.
fn simulate_written_programs(
    programs: &Programs,
    plan: &Structure,
    workcell: &Workcell,
    name: &str,
) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    write_all(&out, &files(programs, 0.5)).unwrap();
    let read = |f: &str| {
        let path = out.join(f);
        fanuc_ls::parse(&std::fs::read_to_string(&path).unwrap(), f).unwrap()
    };
    let stored = stored_bricks(workcell, &programs.plan, &programs.slots);
    let report = verify(
        &read("ASSEMBLY.LS"),
        &read("DISASSEMBLY.LS"),
        plan,
        workcell,
        &stored,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(
        report.built_matches_plan,
        "{name}: built {:?}",
        report.built
    );
    assert!(report.storage_restored, "{name}: storage not restored");
}

#[test]
fn a_wrong_program_simulates_to_the_wrong_structure() {
    let workcell = paper_workcell();
    let plan = staircase(3);
    let programs = build(&plan, &workcell, &Options::default()).unwrap();
    let stored = stored_bricks(&workcell, &programs.plan, &programs.slots);
    // The same programs against a plan one stud off: the simulated build does not match it.
    let mut moved = plan.clone();
    moved.bricks[2].x += 1;
    let report = verify(
        &programs.assembly.waypoints,
        &programs.disassembly.waypoints,
        &moved,
        &workcell,
        &stored,
    )
    .unwrap();
    assert!(!report.built_matches_plan);
    // A press waypoint nudged 1 mm sideways is refused as off the grid or pressing nothing.
    let mut nudged = programs.assembly.waypoints.clone();
    let press = nudged
        .iter()
        .rposition(|w| w.stage == robot::motion::Stage::Press)
        .unwrap();
    nudged[press].q[0] += 0.001 / 0.55;
    let err = verify(
        &nudged,
        &programs.disassembly.waypoints,
        &plan,
        &workcell,
        &stored,
    )
    .unwrap_err();
    assert!(
        matches!(err, RobotError::Simulation { step: 3, .. }),
        "{err}"
    );
}

#[test]
fn a_plate_moved_out_of_reach_is_refused_naming_the_step() {
    let mut workcell = paper_workcell();
    workcell.assembly.centre[0] = 1.3;
    let err = build(&staircase(2), &workcell, &Options::default()).unwrap_err();
    assert!(
        matches!(err, RobotError::Unreachable { step: 1, .. }),
        "{err}"
    );
}

#[test]
fn a_brick_the_storage_lacks_is_refused_naming_the_step() {
    let workcell = paper_workcell();
    let mut plan = staircase(2);
    plan.bricks[1].colour = Colour::Pink;
    plan.bricks[1].kind = BrickKind::B1x1;
    let err = build(&plan, &workcell, &Options::default()).unwrap_err();
    assert!(
        matches!(err, RobotError::MissingBrick { step: 2, .. }),
        "{err}"
    );
}

#[test]
fn a_brick_walled_in_on_every_side_is_refused_as_blocked() {
    use BrickKind::*;
    use Orientation::*;
    // A 2x2 dropped into a 2x2 hole with bricks hard against all four edges.
    let ring = vec![
        brick(B2x4, Colour::Red, 20, 20, 1, AlongY),
        brick(B2x4, Colour::Red, 24, 20, 1, AlongY),
        brick(B2x2, Colour::Blue, 22, 20, 1, AlongY),
        brick(B2x2, Colour::Blue, 22, 24, 1, AlongY),
        brick(B2x2, Colour::Black, 22, 22, 1, AlongY),
    ];
    let plan = Structure::new(Plate::STANDARD, ring);
    let err = build(&plan, &paper_workcell(), &Options::default()).unwrap_err();
    assert!(matches!(err, RobotError::Blocked { step: 5, .. }), "{err}");
}

#[test]
fn a_stocked_storage_holds_exactly_the_plan_and_builds_it() {
    let plan = wall();
    let workcell = stock(&plan, &paper_workcell()).unwrap();
    assert_eq!(workcell.slots.len(), plan.bricks.len());
    let text = workcell.to_json();
    let back = Workcell::from_json_str(&text, "stocked").unwrap();
    assert_eq!(back, workcell);
    let programs = build(&plan, &workcell, &Options::default()).unwrap();
    simulate_written_programs(&programs, &plan, &workcell, "stocked wall");
}

#[test]
fn the_same_plan_gives_the_same_files() {
    let workcell = paper_workcell();
    let a = files(
        &build(&wall(), &workcell, &Options::default()).unwrap(),
        0.5,
    );
    let b = files(
        &build(&wall(), &workcell, &Options::default()).unwrap(),
        0.5,
    );
    assert_eq!(a, b);
}

#[test]
fn an_unbuildable_plan_is_refused_naming_the_step() {
    let mut plan = staircase(3);
    plan.bricks[2].x += 6; // the top step no longer rests on the one below
    let err = build(&plan, &paper_workcell(), &Options::default()).unwrap_err();
    assert!(matches!(err, RobotError::NotBuildable { .. }), "{err}");
    assert!(err.to_string().contains("step 3"), "{err}");
}

#[test]
fn a_plan_that_would_fall_is_refused_before_any_motion() {
    // The published 2x4 staircase: 20 levels stepped two studs along x fall (FACTS.md).
    let mut plan = staircase(20);
    for brick in &mut plan.bricks {
        brick.x -= 18;
    }
    assert!(lego::buildability::check(&plan).is_buildable());
    // The paper's storage holds too few red 2x4 bricks: that cheap check refuses it first.
    let err = build(&plan, &paper_workcell(), &Options::default()).unwrap_err();
    assert!(matches!(err, RobotError::MissingBrick { .. }), "{err}");
    let stocked = robot::storage::stock(&plan, &paper_workcell()).unwrap();
    let err = build(&plan, &stocked, &Options::default()).unwrap_err();
    assert!(
        matches!(err, RobotError::Unstable { step: 20, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("would fall"), "{err}");
}

#[test]
fn each_step_reports_how_far_the_stream_strays_from_its_path() {
    let programs = build(&wall(), &paper_workcell(), &Options::default()).unwrap();
    for program in [&programs.assembly, &programs.disassembly] {
        assert_eq!(program.path_errors.len(), 8);
        for error in &program.path_errors {
            assert!(error.mm.is_finite() && error.deg.is_finite(), "{error:?}");
            // Every brick is pressed, twisted and lifted: some departure is measured.
            assert!(error.mm > 0.0, "{error:?}");
        }
    }
    // The moves on a brick follow their straight paths.
    for program in [&programs.assembly, &programs.disassembly] {
        let (_, worst) = program.worst_path_error().unwrap();
        assert!(worst.mm <= 0.5, "{worst:?}");
        assert!(program.path_errors.iter().all(|e| e.deg <= 0.2));
    }
    let timing: serde_json::Value = serde_json::from_str(
        &files(&programs, 0.5)
            .into_iter()
            .find(|(name, _)| name == "timing.json")
            .unwrap()
            .1,
    )
    .unwrap();
    let steps = timing["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 8);
    for (step, program) in [
        ("assembly", &programs.assembly),
        ("disassembly", &programs.disassembly),
    ] {
        for (k, s) in steps.iter().enumerate() {
            assert_eq!(
                s[step]["max_path_error_mm"].as_f64(),
                Some(program.path_errors[k].mm)
            );
            assert_eq!(s[step]["seconds"].as_f64(), Some(program.step_seconds[k]));
        }
    }
}

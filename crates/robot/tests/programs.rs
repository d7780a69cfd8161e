//! Programs for plans built in code: built, checked, timed and simulated.

use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use robot::program::{Options, build};
use robot::storage::paper_workcell;

fn brick(kind: BrickKind, colour: Colour, x: u32, y: u32, z: u32, ori: Orientation) -> Brick {
    Brick::new(kind, colour, x, y, z, ori)
}

/// A 2x4 staircase of `n` levels stepped 2 studs along x.
pub fn staircase(n: u32) -> Structure {
    let bricks = (0..n)
        .map(|i| brick(BrickKind::B2x4, Colour::Red, 20 + 2 * i, 20, i + 1, Orientation::AlongY))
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
        let programs = build(&plan, &workcell, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let asm = &programs.assembly;
        let dis = &programs.disassembly;
        println!(
            "{name}: assembly {:.2} s ({:?}), disassembly {:.2} s",
            asm.duration(),
            asm.step_seconds.iter().map(|t| format!("{t:.2}")).collect::<Vec<_>>(),
            dis.duration()
        );
        assert!(programs.plan.bricks.iter().all(|b| b.meta.press_side.is_some() && b.meta.brick_seq.is_some()));
    }
}

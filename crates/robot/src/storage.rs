//! Which stored brick each step uses, and storage layouts: the paper's default storage and a
//! storage stocked with exactly what a plan needs.
//!
//! A slot is free when its brick is still in storage; bricks stacked on one another are taken
//! from the top. A step that names a `brick_seq` gets that copy (`b{code}_{seq}` of its kind);
//! otherwise the first free top slot of the step's kind and colour (a slot without a colour, as
//! in the authors' files, serves any colour).

use lego::{Brick, BrickKind, Colour, Orientation, Structure};

use crate::dh::ToolFrame;
use crate::error::RobotError;
use crate::ik::solve_all;
use crate::tool::grab_pose;
use crate::workcell::{PlatePose, Slot, Workcell, size_code};

/// The stud columns `0..n` of `plate` where the tool reaches every edge of a brick at every
/// stud row, in layers 1 to 3 (checked with the IK on 2x4 probes): where storage can be laid out.
/// In the paper's workcell the far part of the storage plate is beyond the arm's reach.
pub fn reachable_columns(plate: &PlatePose) -> u32 {
    let reachable = |x: u32| {
        (1..=3).all(|z| {
            (0..=plate.depth.saturating_sub(4)).step_by(2).all(|y| {
                let probe =
                    Brick::new(BrickKind::B2x4, Colour::Black, x, y, z, Orientation::AlongY);
                lego::PressSide::ALL.iter().all(|side| {
                    !solve_all(&grab_pose(plate, &probe, *side), ToolFrame::Tool, &[0.0; 6])
                        .is_empty()
                })
            })
        })
    };
    // Columns 0..n hold a brick when a 2-wide probe at n − 2 is reachable.
    (0..plate.width.saturating_sub(1))
        .take_while(|&x| reachable(x))
        .last()
        .map_or(0, |x| x + 2)
}

/// The default storage: for each (type, colour), the most that any plan in the project's
/// `examples/` uses, rounded up to a stack of three (`crates/robot/tests/examples.rs` checks that
/// every example finds its bricks here).
pub const DEFAULT_STOCK: [(BrickKind, Colour, u32); 35] = {
    use BrickKind::*;
    use Colour::*;
    [
        (B2x4, Black, 3),
        (B2x4, Blue, 3),
        (B2x4, Red, 6),
        (B2x4, Pink, 3),
        (B2x4, Yellow, 3),
        (B2x4, White, 3),
        (B2x4, LightBluishGrey, 3),
        (B2x4, DarkBluishGrey, 6),
        (B2x6, Black, 6),
        (B2x6, Red, 6),
        (B2x6, Yellow, 3),
        (B2x6, LightBluishGrey, 6),
        (B1x8, Black, 3),
        (B1x8, Red, 6),
        (B1x8, Yellow, 3),
        (B1x8, White, 3),
        (B1x8, Orange, 6),
        (B1x4, Blue, 3),
        (B1x4, Red, 3),
        (B1x4, Yellow, 3),
        (B1x6, Blue, 3),
        (B1x6, Green, 3),
        (B1x6, Red, 3),
        (B1x6, Yellow, 6),
        (B1x2, Blue, 3),
        (B1x2, Yellow, 6),
        (B1x2, White, 3),
        (B1x2, Orange, 3),
        (B2x2, Black, 9),
        (B2x2, Blue, 6),
        (B2x2, Green, 3),
        (B2x2, Yellow, 3),
        (B2x2, White, 9),
        (B2x2, Orange, 3),
        (B2x2, DarkBluishGrey, 6),
    ]
};

/// For each plan step, the index of the workcell slot its brick comes from.
///
/// Refuses the first step whose brick the storage lacks, naming it.
pub fn allocate(plan: &Structure, workcell: &Workcell) -> Result<Vec<usize>, RobotError> {
    let mut taken = vec![false; workcell.slots.len()];
    let mut out = Vec::with_capacity(plan.bricks.len());
    for (i, brick) in plan.bricks.iter().enumerate() {
        let step = i + 1;
        let fits =
            |slot: &Slot| slot.kind == brick.kind && slot.colour.is_none_or(|c| c == brick.colour);
        let chosen = match brick.meta.brick_seq {
            Some(seq) => {
                let index = workcell
                    .slots
                    .iter()
                    .position(|s| s.kind == brick.kind && s.seq() == Some(seq))
                    .ok_or_else(|| missing(step, brick, format!("no copy number {seq}")))?;
                let slot = &workcell.slots[index];
                if !fits(slot) {
                    return Err(missing(
                        step,
                        brick,
                        format!("{} holds another colour", slot.name),
                    ));
                }
                if taken[index] {
                    return Err(missing(step, brick, format!("{} is used twice", slot.name)));
                }
                if covered(workcell, &taken, index) {
                    return Err(missing(
                        step,
                        brick,
                        format!("{} lies under another stored brick", slot.name),
                    ));
                }
                index
            }
            None => nearest_free_slot(workcell, &taken, brick, fits)
                .ok_or_else(|| missing(step, brick, "all used by earlier steps".to_string()))?,
        };
        taken[chosen] = true;
        out.push(chosen);
    }
    Ok(out)
}

/// Of the free slots that fit `brick` and have nothing stored on them, the one nearest where it
/// goes on the build plate (the shortest crossing); the first such slot on a tie.
fn nearest_free_slot(
    workcell: &Workcell,
    taken: &[bool],
    brick: &Brick,
    fits: impl Fn(&Slot) -> bool,
) -> Option<usize> {
    let target = workcell.assembly.brick_frame(brick).translation.vector;
    let distance = |s: usize| {
        let stored = workcell.slots[s].brick(brick.colour);
        (workcell.storage.brick_frame(&stored).translation.vector - target).norm()
    };
    (0..workcell.slots.len())
        .filter(|&s| !taken[s] && fits(&workcell.slots[s]) && !covered(workcell, taken, s))
        .min_by(|&a, &b| distance(a).total_cmp(&distance(b)))
}

/// True when a slot still in storage sits on slot `index`.
fn covered(workcell: &Workcell, taken: &[bool], index: usize) -> bool {
    let below = workcell.slots[index].brick(Colour::Black);
    workcell.slots.iter().enumerate().any(|(j, s)| {
        !taken[j] && s.z > below.z && s.brick(Colour::Black).overlaps_footprint(&below)
    })
}

fn missing(step: usize, brick: &Brick, reason: String) -> RobotError {
    RobotError::MissingBrick {
        step,
        kind: brick.kind,
        colour: brick.colour,
        reason,
    }
}

/// The brick in every slot, coloured as the step that uses it needs where the slot names no
/// colour (the authors' files).
pub fn stored_bricks(workcell: &Workcell, plan: &Structure, slots: &[usize]) -> Vec<Brick> {
    let mut bricks = workcell.stored_bricks();
    for (brick, &slot) in plan.bricks.iter().zip(slots) {
        bricks[slot] = workcell.slots[slot].brick(brick.colour);
    }
    bricks
}

/// The plan with each step's `brick_seq` set to the copy it uses.
pub fn with_brick_seq(plan: &Structure, workcell: &Workcell, slots: &[usize]) -> Structure {
    let mut plan = plan.clone();
    for (brick, &slot) in plan.bricks.iter_mut().zip(slots) {
        brick.meta.brick_seq = workcell.slots[slot].seq();
    }
    plan
}

/// Lays out stacks of `(kind, colour, count)` on `plate` within stud columns `0..reach_x`, every
/// brick along y with a free stud all round, stacks at most `max_stack` high. `None` when it does
/// not fit.
pub fn layout(
    items: &[(BrickKind, Colour, u32)],
    plate: &PlatePose,
    reach_x: u32,
    max_stack: u32,
) -> Option<Vec<Slot>> {
    // Columns of one brick width: (x, width, next free y).
    let mut columns: Vec<(u32, u32, u32)> = Vec::new();
    let mut next_x = 0;
    let mut slots = Vec::new();
    let mut copies = std::collections::BTreeMap::<BrickKind, u32>::new();
    for &(kind, colour, count) in items {
        let mut left = count;
        while left > 0 {
            let height = left.min(max_stack);
            left -= height;
            let (w, l) = (kind.short(), kind.long());
            let column = columns
                .iter_mut()
                .find(|(_, width, y)| *width == w && y + l <= plate.depth);
            let (x, y) = match column {
                Some(c) => {
                    let y = c.2;
                    c.2 += l + 1;
                    (c.0, y)
                }
                None => {
                    if next_x + w > reach_x.min(plate.width) || l > plate.depth {
                        return None;
                    }
                    columns.push((next_x, w, l + 1));
                    next_x += w + 1;
                    (next_x - w - 1, 0)
                }
            };
            for z in 1..=height {
                let n = copies.entry(kind).or_insert(0);
                *n += 1;
                slots.push(Slot {
                    name: format!("b{}_{}", size_code(kind), n),
                    kind,
                    colour: Some(colour),
                    x,
                    y,
                    z,
                    ori: Orientation::AlongY,
                });
            }
        }
    }
    Some(slots)
}

/// The paper's two plates (from its `env_setup.json`).
pub fn paper_plates() -> (PlatePose, PlatePose) {
    let plate = |x: f64, y: f64| PlatePose {
        centre: [x, y, 0.0016],
        rpy: [0.0; 3],
        width: 48,
        depth: 48,
    };
    (plate(0.5395, -0.0015), plate(0.924808, -0.0008))
}

/// The default workcell: the paper's plates, and [`DEFAULT_STOCK`] on the reachable part of the
/// storage plate in stacks of at most three.
pub fn paper_workcell() -> Workcell {
    let (assembly, storage) = paper_plates();
    let reach = reachable_columns(&storage);
    let slots = layout(&sorted(DEFAULT_STOCK.to_vec()), &storage, reach, 3)
        .expect("the default storage fits the reachable part of the plate");
    Workcell {
        assembly,
        storage,
        slots,
    }
}

/// Longest bricks first packs the columns best.
fn sorted(mut items: Vec<(BrickKind, Colour, u32)>) -> Vec<(BrickKind, Colour, u32)> {
    items.sort_by_key(|(k, c, _)| (std::cmp::Reverse(k.long()), k.short(), *c));
    items
}

/// A workcell with `base`'s plates whose storage holds exactly the bricks `plan` needs, stacked
/// as low as fits in the reachable columns ([`reachable_columns`]). `None` when even stacks of
/// three do not fit.
pub fn stock(plan: &Structure, base: &Workcell) -> Option<Workcell> {
    let reach_x = reachable_columns(&base.storage);
    let mut counts = std::collections::BTreeMap::<(BrickKind, Colour), u32>::new();
    for b in &plan.bricks {
        *counts.entry((b.kind, b.colour)).or_insert(0) += 1;
    }
    let items = sorted(counts.into_iter().map(|((k, c), n)| (k, c, n)).collect());
    (1..=3).find_map(|stack| {
        layout(&items, &base.storage, reach_x, stack).map(|slots| Workcell {
            assembly: base.assembly.clone(),
            storage: base.storage.clone(),
            slots,
        })
    })
}

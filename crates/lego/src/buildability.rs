//! Buildability: can the plan be built, brick by brick, by one arm pressing bricks down from
//! above, and taken apart again in reverse?
//!
//! The checks, each reported with the step number (1-based) of the brick concerned:
//! - **out of bounds**: the footprint leaves the plate, or the layer is below 1;
//! - **collision**: the brick fills a stud cell an earlier brick fills;
//! - **floating**: the brick shares no stud cell with a brick one layer below or above (nor
//!   rests on the plate) — BrickGPT's check;
//! - **not connected**: the brick is not linked to the plate through stud contacts;
//! - **assembly order**: when placed, the brick rests on nothing yet (it would need support from
//!   above or a second arm), or it goes under a brick already placed (it cannot be pressed down);
//! - **disassembly order**, the plan in reverse: a brick still has a brick above it when it is to
//!   be lifted off, or lifting it leaves a brick resting on nothing.
//!
//! Every check is linear in the number of bricks (each visits the brick's own stud cells, and the
//! column above them for the order checks).

use std::fmt;

use crate::{Brick, Occupancy, Structure};

/// One reason a plan cannot be built as written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Finding {
    /// The brick's footprint leaves the plate (or its layer is below 1).
    OutOfBounds {
        /// The step placing the brick.
        step: usize,
    },
    /// The brick fills a stud cell an earlier brick fills.
    Collision {
        /// The step placing the brick.
        step: usize,
        /// The earlier step whose brick is in the way.
        with: usize,
    },
    /// The brick shares no stud cell with a brick one layer below or above.
    Floating {
        /// The step placing the brick.
        step: usize,
    },
    /// The brick is not linked to the plate through stud contacts.
    NotConnected {
        /// The step placing the brick.
        step: usize,
    },
    /// When placed, the brick rests on nothing yet.
    UnsupportedWhenPlaced {
        /// The step placing the brick.
        step: usize,
    },
    /// The brick goes under a brick already placed, so it cannot be pressed down from above.
    PlacedUnder {
        /// The step placing the brick.
        step: usize,
        /// The earlier step whose brick is above it.
        under: usize,
    },
    /// In disassembly, the brick cannot be lifted off: a brick is still above it.
    BlockedWhenRemoved {
        /// The step that placed the brick.
        step: usize,
        /// The step whose brick is still above it.
        under: usize,
    },
    /// In disassembly, lifting the brick off leaves another resting on nothing.
    LeavesHanging {
        /// The step that placed the brick being removed.
        step: usize,
        /// The step whose brick is left hanging.
        hanging: usize,
    },
}

impl Finding {
    /// The step the finding is about.
    pub fn step(&self) -> usize {
        match *self {
            Finding::OutOfBounds { step }
            | Finding::Collision { step, .. }
            | Finding::Floating { step }
            | Finding::NotConnected { step }
            | Finding::UnsupportedWhenPlaced { step }
            | Finding::PlacedUnder { step, .. }
            | Finding::BlockedWhenRemoved { step, .. }
            | Finding::LeavesHanging { step, .. } => step,
        }
    }

    /// A short name of the kind of finding, e.g. `"collision"`.
    pub fn name(&self) -> &'static str {
        match self {
            Finding::OutOfBounds { .. } => "out of bounds",
            Finding::Collision { .. } => "collision",
            Finding::Floating { .. } => "floating",
            Finding::NotConnected { .. } => "not connected",
            Finding::UnsupportedWhenPlaced { .. } => "unsupported when placed",
            Finding::PlacedUnder { .. } => "placed under",
            Finding::BlockedWhenRemoved { .. } => "blocked when removed",
            Finding::LeavesHanging { .. } => "leaves hanging",
        }
    }
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "step {}: {}", self.step(), self.name())?;
        match *self {
            Finding::OutOfBounds { .. } => write!(f, ": the brick leaves the plate"),
            Finding::Collision { with, .. } => write!(f, " with step {with}"),
            Finding::Floating { .. } => {
                write!(f, ": no brick one layer below or above shares a stud cell")
            }
            Finding::NotConnected { .. } => write!(f, ": no chain of stud contacts to the plate"),
            Finding::UnsupportedWhenPlaced { .. } => write!(
                f,
                ": nothing below it yet (it would need support from above or a second arm)"
            ),
            Finding::PlacedUnder { under, .. } => write!(
                f,
                ": step {under} is already above it, so it cannot be pressed down"
            ),
            Finding::BlockedWhenRemoved { under, .. } => {
                write!(f, " in disassembly: step {under} is still above it")
            }
            Finding::LeavesHanging { hanging, .. } => write!(
                f,
                " in disassembly: removing it leaves step {hanging} resting on nothing"
            ),
        }
    }
}

/// All findings of a plan; empty when it is buildable.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Report {
    /// The findings, by check and then by step.
    pub findings: Vec<Finding>,
}

impl Report {
    /// True when the plan can be built as written and taken apart in reverse.
    pub fn is_buildable(&self) -> bool {
        self.findings.is_empty()
    }
}

/// Runs every check on `structure` in its order.
pub fn check(structure: &Structure) -> Report {
    let mut findings = Vec::new();
    let occupancy = placement(structure, &mut findings);
    connection(structure, &occupancy, &mut findings);
    assembly_order(structure, &mut findings);
    let order: Vec<usize> = (0..structure.len()).rev().collect();
    findings.extend(disassembly_order(structure, &order));
    Report { findings }
}

/// Out of bounds and collisions; returns the occupancy of the whole structure.
fn placement(structure: &Structure, findings: &mut Vec<Finding>) -> Occupancy {
    let mut occupancy = Occupancy::new(structure.plate);
    for (i, brick) in structure.bricks.iter().enumerate() {
        if !structure.plate.contains(brick) {
            findings.push(Finding::OutOfBounds { step: i + 1 });
        }
        if let Some(&other) = occupancy.collisions(brick).first() {
            findings.push(Finding::Collision {
                step: i + 1,
                with: other + 1,
            });
        }
        occupancy.fill(i, brick);
    }
    occupancy
}

/// Floating bricks, and bricks not linked to the plate (a search from the bricks of layer 1).
fn connection(structure: &Structure, occupancy: &Occupancy, findings: &mut Vec<Finding>) {
    let bricks = &structure.bricks;
    let neighbours = |brick: &Brick| {
        let mut n = occupancy.below(brick);
        n.extend(occupancy.above(brick));
        n
    };
    let mut grounded = vec![false; bricks.len()];
    let mut stack: Vec<usize> = (0..bricks.len()).filter(|&i| bricks[i].z == 1).collect();
    for &i in &stack {
        grounded[i] = true;
    }
    while let Some(i) = stack.pop() {
        for j in neighbours(&bricks[i]) {
            if !grounded[j] {
                grounded[j] = true;
                stack.push(j);
            }
        }
    }
    for (i, brick) in bricks.iter().enumerate() {
        if grounded[i] {
            continue;
        }
        if neighbours(brick).is_empty() {
            findings.push(Finding::Floating { step: i + 1 });
        } else {
            findings.push(Finding::NotConnected { step: i + 1 });
        }
    }
}

/// The highest brick over any of a footprint's cells, from a height map of the bricks so far.
struct Columns {
    width: usize,
    /// Per stud cell: (top layer, step index of the brick there), or `None`.
    top: Vec<Option<(u32, usize)>>,
}

impl Columns {
    fn new(structure: &Structure) -> Self {
        let width = structure.plate.width as usize;
        Columns {
            width,
            top: vec![None; width * structure.plate.depth as usize],
        }
    }

    fn slots<'a>(&'a self, brick: &'a Brick) -> impl Iterator<Item = usize> + 'a {
        let depth = self.top.len() / self.width.max(1);
        brick
            .cells()
            .filter(move |&(x, y)| (x as usize) < self.width && (y as usize) < depth)
            .map(move |(x, y)| y as usize * self.width + x as usize)
    }

    /// The placed brick highest above `brick`'s footprint, if any is higher than it.
    fn above(&self, brick: &Brick) -> Option<usize> {
        self.slots(brick)
            .filter_map(|s| self.top[s])
            .filter(|&(z, _)| z > brick.z)
            .max_by_key(|&(z, _)| z)
            .map(|(_, i)| i)
    }

    fn place(&mut self, index: usize, brick: &Brick) {
        let slots: Vec<usize> = self.slots(brick).collect();
        for s in slots {
            if self.top[s].is_none_or(|(z, _)| z < brick.z) {
                self.top[s] = Some((brick.z, index));
            }
        }
    }
}

/// Top-down assembly: each brick must rest on something when placed and nothing may be above it.
fn assembly_order(structure: &Structure, findings: &mut Vec<Finding>) {
    let mut occupancy = Occupancy::new(structure.plate);
    let mut columns = Columns::new(structure);
    for (i, brick) in structure.bricks.iter().enumerate() {
        if brick.z > 1 && occupancy.below(brick).is_empty() {
            findings.push(Finding::UnsupportedWhenPlaced { step: i + 1 });
        }
        if let Some(j) = columns.above(brick) {
            findings.push(Finding::PlacedUnder {
                step: i + 1,
                under: j + 1,
            });
        }
        occupancy.fill(i, brick);
        columns.place(i, brick);
    }
}

/// Checks a disassembly sequence: `order` lists brick indices in the order they are lifted off.
/// Each brick must have nothing above it when lifted, and lifting it must leave no brick resting
/// on nothing.
pub fn disassembly_order(structure: &Structure, order: &[usize]) -> Vec<Finding> {
    let bricks = &structure.bricks;
    let mut occupancy = Occupancy::of(structure);
    let top = structure.top_layer();
    let mut findings = Vec::new();
    for &i in order {
        let brick = &bricks[i];
        let blocker =
            ((brick.z + 1)..=top).find_map(|z| occupancy.in_footprint(brick, z).first().copied());
        if let Some(j) = blocker {
            findings.push(Finding::BlockedWhenRemoved {
                step: i + 1,
                under: j + 1,
            });
        }
        occupancy.clear(i, brick);
        for j in occupancy.above(brick) {
            if occupancy.below(&bricks[j]).is_empty() {
                findings.push(Finding::LeavesHanging {
                    step: i + 1,
                    hanging: j + 1,
                });
            }
        }
    }
    findings
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BrickKind, Colour, Orientation, Plate};

    fn b(kind: BrickKind, x: u32, y: u32, z: u32) -> Brick {
        Brick::new(kind, Colour::Red, x, y, z, Orientation::AlongY)
    }

    fn findings(bricks: Vec<Brick>) -> Vec<Finding> {
        check(&Structure::new(Plate::STANDARD, bricks)).findings
    }

    #[test]
    fn a_stack_is_buildable() {
        let stack = (1..=6).map(|z| b(BrickKind::B2x4, 3, 3, z)).collect();
        assert_eq!(findings(stack), vec![]);
    }

    #[test]
    fn out_of_bounds_and_collision_are_named_with_their_steps() {
        let f = findings(vec![
            b(BrickKind::B2x4, 0, 0, 1),
            b(BrickKind::B2x4, 1, 2, 1),
            b(BrickKind::B2x4, 47, 0, 1),
        ]);
        assert!(
            f.contains(&Finding::Collision { step: 2, with: 1 }),
            "{f:?}"
        );
        assert!(f.contains(&Finding::OutOfBounds { step: 3 }), "{f:?}");
        assert!(!f.contains(&Finding::OutOfBounds { step: 1 }));
    }

    #[test]
    fn floating_and_not_connected_differ() {
        let f = findings(vec![b(BrickKind::B2x2, 10, 10, 3)]);
        assert!(f.contains(&Finding::Floating { step: 1 }), "{f:?}");
        let f = findings(vec![
            b(BrickKind::B2x2, 10, 10, 3),
            b(BrickKind::B2x2, 11, 11, 4),
        ]);
        assert!(f.contains(&Finding::NotConnected { step: 1 }), "{f:?}");
        assert!(f.contains(&Finding::NotConnected { step: 2 }), "{f:?}");
        assert!(!f.iter().any(|x| matches!(x, Finding::Floating { .. })));
    }

    #[test]
    fn a_bridge_built_from_below_needs_its_pillars_first() {
        let pillars = vec![
            b(BrickKind::B1x2, 0, 0, 1),
            b(BrickKind::B1x2, 0, 6, 1),
            b(BrickKind::B1x8, 0, 0, 2),
        ];
        assert_eq!(findings(pillars.clone()), vec![]);
        let top_first = vec![pillars[0].clone(), pillars[2].clone(), pillars[1].clone()];
        let f = findings(top_first);
        assert_eq!(
            f,
            vec![
                Finding::PlacedUnder { step: 3, under: 2 },
                Finding::BlockedWhenRemoved { step: 3, under: 2 }
            ]
        );
    }

    #[test]
    fn a_brick_hung_from_above_is_unsupported_when_placed_and_in_disassembly() {
        // 1x8 on a pillar at one end, then a 1x2 hung under its other end.
        let f = findings(vec![
            b(BrickKind::B1x2, 0, 0, 1),
            b(BrickKind::B1x8, 0, 0, 2),
            b(BrickKind::B1x2, 0, 6, 1),
        ]);
        assert!(
            f.contains(&Finding::PlacedUnder { step: 3, under: 2 }),
            "{f:?}"
        );
        let hung = vec![
            b(BrickKind::B1x2, 0, 0, 1),
            b(BrickKind::B1x2, 0, 0, 2),
            b(BrickKind::B1x8, 0, 0, 3),
            b(BrickKind::B1x2, 0, 6, 2),
        ];
        let f = findings(hung);
        assert!(
            f.contains(&Finding::UnsupportedWhenPlaced { step: 4 }),
            "{f:?}"
        );
        assert!(
            f.contains(&Finding::PlacedUnder { step: 4, under: 3 }),
            "{f:?}"
        );
        assert!(
            f.contains(&Finding::BlockedWhenRemoved { step: 4, under: 3 }),
            "{f:?}"
        );
    }

    #[test]
    fn disassembly_that_pulls_a_support_first_leaves_a_brick_hanging() {
        let s = Structure::new(
            Plate::STANDARD,
            vec![b(BrickKind::B2x2, 0, 0, 1), b(BrickKind::B2x2, 0, 0, 2)],
        );
        assert_eq!(disassembly_order(&s, &[1, 0]), vec![]);
        let f = disassembly_order(&s, &[0, 1]);
        assert!(f.contains(&Finding::BlockedWhenRemoved { step: 1, under: 2 }));
        assert!(f.contains(&Finding::LeavesHanging {
            step: 1,
            hanging: 2
        }));
    }
}

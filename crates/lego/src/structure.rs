//! A structure: the ordered list of bricks placed on a plate, the construction plan.

use serde::{Deserialize, Serialize};

use crate::Brick;

/// A baseplate, measured in studs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Plate {
    /// Studs along x.
    pub width: u32,
    /// Studs along y.
    pub depth: u32,
}

impl Plate {
    /// The paper's 48x48 baseplate.
    pub const STANDARD: Plate = Plate {
        width: 48,
        depth: 48,
    };

    /// True when the brick's whole footprint lies on the plate.
    pub fn contains(&self, brick: &Brick) -> bool {
        brick.x_end() <= self.width && brick.y_end() <= self.depth && brick.z >= 1
    }
}

impl Default for Plate {
    fn default() -> Self {
        Plate::STANDARD
    }
}

/// An ordered list of placed bricks on a plate: step `i + 1` of the plan places `bricks[i]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Structure {
    /// The plate the bricks stand on.
    pub plate: Plate,
    /// The bricks in placement order.
    pub bricks: Vec<Brick>,
}

impl Structure {
    /// A structure on `plate` with the given bricks in order.
    pub fn new(plate: Plate, bricks: Vec<Brick>) -> Self {
        Structure { plate, bricks }
    }

    /// Number of bricks.
    pub fn len(&self) -> usize {
        self.bricks.len()
    }

    /// True when no brick is placed.
    pub fn is_empty(&self) -> bool {
        self.bricks.is_empty()
    }

    /// The highest layer used, 0 when empty.
    pub fn top_layer(&self) -> u32 {
        self.bricks.iter().map(|b| b.z).max().unwrap_or(0)
    }

    /// The stud-cell bounding box `(x0, y0, x1, y1)` (exclusive ends) of all bricks.
    pub fn extent(&self) -> Option<(u32, u32, u32, u32)> {
        let mut it = self.bricks.iter();
        let first = it.next()?;
        Some(it.fold(
            (first.x, first.y, first.x_end(), first.y_end()),
            |(x0, y0, x1, y1), b| {
                (
                    x0.min(b.x),
                    y0.min(b.y),
                    x1.max(b.x_end()),
                    y1.max(b.y_end()),
                )
            },
        ))
    }

    /// The first `n` steps: the state after step `n` of assembly.
    pub fn prefix(&self, n: usize) -> Structure {
        Structure {
            plate: self.plate,
            bricks: self.bricks[..n.min(self.bricks.len())].to_vec(),
        }
    }

    /// The same bricks in reverse order: the disassembly sequence.
    pub fn reversed(&self) -> Structure {
        Structure {
            plate: self.plate,
            bricks: self.bricks.iter().rev().cloned().collect(),
        }
    }
}

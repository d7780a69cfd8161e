//! A brick placed on the plate: its kind, colour, stud position, layer and orientation, with the
//! optional per-step keys of the authors' task files.

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::{BrickKind, Colour};

/// Which way a brick's long side runs, as the task JSON's `ori`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Orientation {
    /// `ori = 0`: the short side runs along x, the long side along y.
    #[default]
    AlongY,
    /// `ori = 1`: the long side runs along x, the short side along y.
    AlongX,
}

impl Orientation {
    /// The task JSON's `ori` value.
    pub const fn ori(self) -> u8 {
        match self {
            Orientation::AlongY => 0,
            Orientation::AlongX => 1,
        }
    }

    /// The orientation for a task JSON `ori` value.
    pub const fn from_ori(ori: u64) -> Option<Orientation> {
        match ori {
            0 => Some(Orientation::AlongY),
            1 => Some(Orientation::AlongX),
            _ => None,
        }
    }

    /// The other orientation.
    pub const fn flipped(self) -> Orientation {
        match self {
            Orientation::AlongY => Orientation::AlongX,
            Orientation::AlongX => Orientation::AlongY,
        }
    }
}

/// The brick edge the robot's tool engages (the task JSON's `press_side`), in the brick's own
/// frame: x along its short side, y along its long side (for `ori = 1` that frame is turned a
/// quarter turn on the plate).
///
/// Codes 2 and 3 are the +y and −y edges. Codes 1 and 4 follow the authors' robot code
/// (`calc_brick_grab_pose` turns the brick frame half a turn about y before offsetting, so code 1
/// engages the −x edge and 4 the +x edge), not the reverse reading sometimes quoted; checked
/// against their own plans, whose press sides are all clear of neighbouring bricks this way and
/// nine of which would be blocked the other way (see `robot::tool`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PressSide {
    /// 4: the +x edge.
    PlusX,
    /// 2: the +y edge.
    PlusY,
    /// 3: the −y edge.
    MinusY,
    /// 1: the −x edge.
    MinusX,
}

impl PressSide {
    /// Every press side, in task JSON code order.
    pub const ALL: [PressSide; 4] = [
        PressSide::MinusX,
        PressSide::PlusY,
        PressSide::MinusY,
        PressSide::PlusX,
    ];

    /// The task JSON code, 1 to 4.
    pub const fn code(self) -> u8 {
        match self {
            PressSide::MinusX => 1,
            PressSide::PlusY => 2,
            PressSide::MinusY => 3,
            PressSide::PlusX => 4,
        }
    }

    /// The press side for a task JSON code.
    pub const fn from_code(code: u64) -> Option<PressSide> {
        match code {
            1 => Some(PressSide::MinusX),
            2 => Some(PressSide::PlusY),
            3 => Some(PressSide::MinusY),
            4 => Some(PressSide::PlusX),
            _ => None,
        }
    }
}

/// Per-step keys of the task JSON beyond position, type, orientation and colour.
///
/// `brick_seq` and `press_side` are typed because the robot reads and writes them; every other key
/// (`press_offset`, `robot_id`, `sup_robot_id`, …) is kept as it was read, in order, so that a
/// round trip loses nothing.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepMeta {
    /// Which physical copy in storage (`b{brick_id}_{brick_seq}`).
    pub brick_seq: Option<u32>,
    /// The brick edge the tool engages.
    pub press_side: Option<PressSide>,
    /// Every other key of the step, as read.
    pub extra: Map<String, Value>,
}

/// A brick placed on the plate.
///
/// `(x, y)` is the stud cell of its minimum corner (0-based), `z` its layer (1 rests on the plate).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Brick {
    /// The brick type.
    pub kind: BrickKind,
    /// The brick colour.
    pub colour: Colour,
    /// Stud index of the minimum corner along x.
    pub x: u32,
    /// Stud index of the minimum corner along y.
    pub y: u32,
    /// Layer, 1-based.
    pub z: u32,
    /// Which way the long side runs.
    pub ori: Orientation,
    /// Optional task JSON keys.
    pub meta: StepMeta,
}

impl Brick {
    /// A brick with no extra task keys.
    pub fn new(kind: BrickKind, colour: Colour, x: u32, y: u32, z: u32, ori: Orientation) -> Self {
        Brick {
            kind,
            colour,
            x,
            y,
            z,
            ori,
            meta: StepMeta::default(),
        }
    }

    /// Studs covered along x.
    pub const fn extent_x(&self) -> u32 {
        match self.ori {
            Orientation::AlongY => self.kind.short(),
            Orientation::AlongX => self.kind.long(),
        }
    }

    /// Studs covered along y.
    pub const fn extent_y(&self) -> u32 {
        match self.ori {
            Orientation::AlongY => self.kind.long(),
            Orientation::AlongX => self.kind.short(),
        }
    }

    /// One past the maximum stud cell along x.
    pub const fn x_end(&self) -> u32 {
        self.x + self.extent_x()
    }

    /// One past the maximum stud cell along y.
    pub const fn y_end(&self) -> u32 {
        self.y + self.extent_y()
    }

    /// Every stud cell `(x, y)` the brick covers, row by row.
    pub fn cells(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (self.y..self.y_end()).flat_map(move |y| (self.x..self.x_end()).map(move |x| (x, y)))
    }

    /// True when the two bricks cover a common stud cell (in any layer).
    pub fn overlaps_footprint(&self, other: &Brick) -> bool {
        self.x < other.x_end()
            && other.x < self.x_end()
            && self.y < other.y_end()
            && other.y < self.y_end()
    }

    /// True when the bricks fill a common stud cell of the same layer.
    pub fn collides(&self, other: &Brick) -> bool {
        self.z == other.z && self.overlaps_footprint(other)
    }

    /// Same position, kind, colour and footprint, ignoring the orientation of square bricks and
    /// the optional task keys: the same brick as far as building goes.
    pub fn same_placement(&self, other: &Brick) -> bool {
        self.kind == other.kind
            && self.colour == other.colour
            && (self.x, self.y, self.z) == (other.x, other.y, other.z)
            && (self.kind.is_square() || self.ori == other.ori)
    }

    /// The centre of the brick body in the plate frame, metres: x, y from the plate's stud-cell
    /// origin, z from the plate's top surface.
    pub fn centre_m(&self) -> [f64; 3] {
        use crate::catalogue::{BRICK_HEIGHT, STUD_PITCH};
        [
            (f64::from(self.x) + f64::from(self.extent_x()) / 2.0) * STUD_PITCH,
            (f64::from(self.y) + f64::from(self.extent_y()) / 2.0) * STUD_PITCH,
            (f64::from(self.z) - 0.5) * BRICK_HEIGHT,
        ]
    }
}

impl std::fmt::Display for Brick {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} at ({}, {}, {}) ori {}",
            self.colour,
            self.kind,
            self.x,
            self.y,
            self.z,
            self.ori.ori()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_swaps_the_extents() {
        let b = Brick::new(BrickKind::B2x6, Colour::Red, 0, 1, 3, Orientation::AlongX);
        assert_eq!((b.extent_x(), b.extent_y()), (6, 2));
        assert_eq!(b.cells().count(), 12);
        let b = Brick {
            ori: Orientation::AlongY,
            ..b
        };
        assert_eq!((b.extent_x(), b.extent_y()), (2, 6));
    }

    #[test]
    fn collision_needs_the_same_layer_and_a_shared_cell() {
        let a = Brick::new(BrickKind::B2x4, Colour::Red, 0, 0, 1, Orientation::AlongY);
        let touching = Brick::new(BrickKind::B2x4, Colour::Red, 2, 0, 1, Orientation::AlongY);
        let overlapping = Brick::new(BrickKind::B2x4, Colour::Red, 1, 3, 1, Orientation::AlongY);
        let above = Brick {
            z: 2,
            ..overlapping.clone()
        };
        assert!(!a.collides(&touching));
        assert!(a.collides(&overlapping));
        assert!(!a.collides(&above));
        assert!(a.overlaps_footprint(&above));
    }
}

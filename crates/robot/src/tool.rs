//! The LEGO end-of-arm tool: where it engages a brick and the room it needs there.
//!
//! The tool presses down on one edge of the brick's top face (the press side, in the brick's own
//! frame: x along its short side, y along its long side; for `ori = 1` that frame is turned a
//! quarter turn, as in the authors' `calc_brick_grab_pose`). The tool frame's origin is at the
//! middle of that edge (moved half a stud along it when the edge has an odd number of studs
//! greater than one, so that it sits between studs), its z axis points down into the brick and
//! its x axis points from the edge towards the brick's centre; the twist turns about its y axis.
//!
//! **Footprint model.** The tool's lip reaches down past the engaged edge and its body covers the
//! brick's top: it occupies, for every layer from the brick's own upward, the stud cells of the
//! row just outside the engaged edge along a span of two studs centred on the engagement point
//! (one stud for a one-stud edge), and the carried brick needs its own cells free in every layer
//! above it. A press side is clear when no other brick fills any of those cells.

use lego::{Brick, Orientation, PressSide};
use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};

use crate::workcell::{POSITION_OFFSET, PlatePose};

/// The press sides in the order they are tried (after the plan's own, if it gives one).
pub const PREFERENCE: [PressSide; 4] = [
    PressSide::PlusX,
    PressSide::PlusY,
    PressSide::MinusY,
    PressSide::MinusX,
];

/// The engaged edge in the brick's own frame: `(edge point, inward unit normal, edge studs)`.
fn edge(brick: &Brick, side: PressSide) -> (Vector3<f64>, Vector3<f64>, u32) {
    let p = lego::catalogue::STUD_PITCH;
    let (short, long) = (brick.kind.short(), brick.kind.long());
    let half = |n: u32| (f64::from(n) * p - POSITION_OFFSET) / 2.0;
    let shift = |n: u32| if n % 2 == 1 && n > 1 { p / 2.0 } else { 0.0 };
    match side {
        PressSide::PlusX => (
            Vector3::new(half(short), shift(long), 0.0),
            -Vector3::x(),
            long,
        ),
        PressSide::MinusX => (
            Vector3::new(-half(short), shift(long), 0.0),
            Vector3::x(),
            long,
        ),
        PressSide::PlusY => (
            Vector3::new(shift(short), half(long), 0.0),
            -Vector3::y(),
            short,
        ),
        PressSide::MinusY => (
            Vector3::new(shift(short), -half(long), 0.0),
            Vector3::y(),
            short,
        ),
    }
}

/// The tool frame that engages `brick` on `plate` at `side`, in the robot base frame.
pub fn grab_pose(plate: &PlatePose, brick: &Brick, side: PressSide) -> IsometryMatrix3<f64> {
    plate.brick_frame(brick) * grab_offset(brick, side)
}

/// The tool frame in the brick frame (see the module notes).
pub fn grab_offset(brick: &Brick, side: PressSide) -> IsometryMatrix3<f64> {
    let (point, inward, _) = edge(brick, side);
    let z = -Vector3::z();
    let y = z.cross(&inward);
    IsometryMatrix3::from_parts(
        Translation3::from(point),
        Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[inward, y, z])),
    )
}

/// The stud cells `(x, y)` of the row just outside the engaged edge that the tool's lip needs,
/// in plate coordinates (cells beyond the plate's minimum edge are left out).
pub fn lip_cells(brick: &Brick, side: PressSide) -> Vec<(u32, u32)> {
    let (point, inward, studs) = edge(brick, side);
    let p = lego::catalogue::STUD_PITCH;
    // The brick frame turned into the plate's axes, in studs from the brick's minimum corner.
    let to_plate = |v: Vector3<f64>| match brick.ori {
        Orientation::AlongY => (v.x, v.y),
        Orientation::AlongX => (-v.y, v.x),
    };
    let (cx, cy) = (
        f64::from(brick.extent_x()) / 2.0,
        f64::from(brick.extent_y()) / 2.0,
    );
    let (px, py) = to_plate(point / p);
    let (nx, ny) = to_plate(inward);
    let (ex, ey) = (cx + px, cy + py); // engagement point, studs from the corner
    let span = if studs >= 2 { 2.0 } else { 1.0 };
    let mut cells = Vec::new();
    let mut push = |x: f64, y: f64| {
        let (x, y) = (f64::from(brick.x) + x, f64::from(brick.y) + y);
        if x >= 0.0 && y >= 0.0 {
            cells.push((x as u32, y as u32));
        }
    };
    if nx.abs() > 0.5 {
        // Edge along y; the outside row is at x just beyond the edge.
        let x = if nx < 0.0 { ex } else { ex - 1.0 };
        let start = (ey - span / 2.0).round();
        for k in 0..span as u32 {
            push(x.round(), start + f64::from(k));
        }
    } else {
        let y = if ny < 0.0 { ey } else { ey - 1.0 };
        let start = (ex - span / 2.0).round();
        for k in 0..span as u32 {
            push(start + f64::from(k), y.round());
        }
    }
    cells
}

/// The first of `others` that the tool (engaging `brick` at `side`) or the carried brick would
/// hit, by the footprint model of the module notes.
pub fn obstruction<'a>(
    brick: &Brick,
    side: PressSide,
    others: impl IntoIterator<Item = &'a Brick>,
) -> Option<&'a Brick> {
    let lip = lip_cells(brick, side);
    others.into_iter().find(|other| {
        (other.z > brick.z && other.overlaps_footprint(brick))
            || (other.z >= brick.z && lip.iter().any(|&(x, y)| other.cells().any(|c| c == (x, y))))
    })
}

#[cfg(test)]
mod tests {
    use lego::{BrickKind, Colour};

    use super::*;

    #[test]
    fn the_lip_sits_just_outside_the_engaged_edge() {
        let b = Brick::new(BrickKind::B2x4, Colour::Red, 10, 10, 1, Orientation::AlongY);
        assert_eq!(lip_cells(&b, PressSide::PlusX), vec![(12, 11), (12, 12)]);
        assert_eq!(lip_cells(&b, PressSide::MinusX), vec![(9, 11), (9, 12)]);
        assert_eq!(lip_cells(&b, PressSide::PlusY), vec![(10, 14), (11, 14)]);
        assert_eq!(lip_cells(&b, PressSide::MinusY), vec![(10, 9), (11, 9)]);
        // Turned a quarter: the brick's +x edge faces the plate's +y.
        let t = Brick::new(BrickKind::B2x4, Colour::Red, 10, 10, 1, Orientation::AlongX);
        assert_eq!(lip_cells(&t, PressSide::PlusX), vec![(11, 12), (12, 12)]);
    }

    #[test]
    fn a_neighbour_at_the_engaged_edge_blocks_only_that_side() {
        let b = Brick::new(BrickKind::B2x4, Colour::Red, 10, 10, 1, Orientation::AlongY);
        let right = Brick::new(
            BrickKind::B1x2,
            Colour::Blue,
            12,
            11,
            1,
            Orientation::AlongY,
        );
        let below = Brick::new(
            BrickKind::B2x4,
            Colour::Blue,
            12,
            11,
            0,
            Orientation::AlongY,
        );
        assert!(obstruction(&b, PressSide::PlusX, [&right]).is_some());
        assert!(obstruction(&b, PressSide::MinusX, [&right]).is_none());
        assert!(obstruction(&b, PressSide::PlusX, [&below]).is_none());
        let over = Brick::new(
            BrickKind::B2x2,
            Colour::Blue,
            11,
            12,
            2,
            Orientation::AlongY,
        );
        assert!(obstruction(&b, PressSide::MinusY, [&over]).is_some());
    }

    #[test]
    fn the_grab_pose_points_the_tool_down_at_the_edge() {
        let plate = PlatePose {
            centre: [0.5, 0.0, 0.0],
            rpy: [0.0; 3],
            width: 48,
            depth: 48,
        };
        let b = Brick::new(BrickKind::B2x4, Colour::Red, 24, 24, 1, Orientation::AlongY);
        let g = grab_pose(&plate, &b, PressSide::PlusX);
        let r = g.rotation.matrix();
        assert!((r.column(2) - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
        assert!((r.column(0) - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-12);
        let t = g.translation.vector;
        // Centre (24 + 1 − 24) studs − 0.2 mm from the plate centre, then half the short side.
        let expected_x = 0.5 + 0.008 - 0.0002 + (0.016 - 0.0002) / 2.0;
        assert!((t.x - expected_x).abs() < 1e-12, "{}", t.x);
        assert!((t.z - 0.0096).abs() < 1e-12);
    }
}

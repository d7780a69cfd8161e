//! The contact model: which bodies touch, and where their contact forces act.
//!
//! Lengths are in stud pitches (8 mm) in the plate frame: stud cell `(x, y)` spans
//! `[x, x + 1) × [y, y + 1)`, so its stud's centre is at `(x + ½, y + ½)`.

use crate::{Brick, Occupancy, Orientation};

/// Height of a brick body in stud pitches (9.6 mm / 8 mm).
pub(crate) const BRICK_HEIGHT_PITCHES: f64 = 1.2;

/// The body under a stud joint: the fixed plate or a brick (index into the bricks analysed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Support {
    /// The baseplate, fixed.
    Plate,
    /// A brick, by index.
    Brick(usize),
}

/// The studs of a lower body pressed into the cavity of one brick above: one joint per pair of
/// bodies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Joint {
    /// The brick whose cavity receives the studs.
    pub upper: usize,
    /// The body the studs belong to.
    pub lower: Support,
    /// The stud cells, in the upper brick's cell order.
    pub cells: Vec<(u32, u32)>,
}

/// The axis along which two bricks of the same layer touch face to face.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Axis {
    /// Faces normal to x.
    X,
    /// Faces normal to y.
    Y,
}

/// Two bricks of one layer touching face to face: `low` on the negative side of the shared face,
/// `high` on the positive side. They can push on each other, not pull.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct SideContact {
    /// The brick on the negative side.
    pub low: usize,
    /// The brick on the positive side.
    pub high: usize,
    /// The normal of the shared face.
    pub axis: Axis,
}

/// Every contact among a set of bricks on the plate.
#[derive(Clone, Debug, Default)]
pub(crate) struct Contacts {
    /// Stud joints, by upper brick in brick order.
    pub joints: Vec<Joint>,
    /// Side contacts, each pair once.
    pub sides: Vec<SideContact>,
}

impl Contacts {
    /// The contacts among `bricks`, whose cells `occupancy` indexes (exactly these bricks, brick
    /// `i` under index `i`; where bricks collide, the earlier owns the cell and the later gets no
    /// contact there).
    pub fn of(bricks: &[Brick], occupancy: &Occupancy) -> Contacts {
        Contacts::collect(bricks, occupancy, 0..bricks.len(), |_| true)
    }

    /// The contacts among `members` (sorted indices into `bricks`) and between them and the
    /// plate, as [`Contacts::of`] finds them.
    pub fn among(bricks: &[Brick], occupancy: &Occupancy, members: &[usize]) -> Contacts {
        let is_member = |j: usize| members.binary_search(&j).is_ok();
        Contacts::collect(bricks, occupancy, members.iter().copied(), is_member)
    }

    /// The contacts of the bricks `of`, with bodies for which `is_member` holds (or the plate).
    fn collect(
        bricks: &[Brick],
        occupancy: &Occupancy,
        of: impl Iterator<Item = usize>,
        is_member: impl Fn(usize) -> bool,
    ) -> Contacts {
        let mut contacts = Contacts::default();
        for i in of {
            let brick = &bricks[i];
            let first_joint = contacts.joints.len();
            let owns = |x: u32, y: u32| occupancy.at(x, y, brick.z) == Some(i);
            for cell @ (x, y) in brick.cells() {
                if !owns(x, y) {
                    continue;
                }
                let lower = match brick.z {
                    1 => Some(Support::Plate),
                    z => occupancy
                        .at(x, y, z - 1)
                        .filter(|&j| is_member(j))
                        .map(Support::Brick),
                };
                if let Some(lower) = lower {
                    let joints = &mut contacts.joints[first_joint..];
                    match joints.iter_mut().find(|j| j.lower == lower) {
                        Some(joint) => joint.cells.push(cell),
                        None => contacts.joints.push(Joint {
                            upper: i,
                            lower,
                            cells: vec![cell],
                        }),
                    }
                }
                let mut side = |nx: u32, ny: u32, axis: Axis| {
                    if let Some(j) = occupancy.at(nx, ny, brick.z)
                        && j != i
                        && is_member(j)
                    {
                        contacts.sides.push(SideContact {
                            low: i,
                            high: j,
                            axis,
                        });
                    }
                };
                if x + 1 == brick.x_end() {
                    side(x + 1, y, Axis::X);
                }
                if y + 1 == brick.y_end() {
                    side(x, y + 1, Axis::Y);
                }
            }
        }
        contacts.sides.sort_unstable();
        contacts.sides.dedup();
        contacts
    }

    /// For each brick, whether a chain of stud joints links it to the plate.
    pub fn grounded(&self, n: usize) -> Vec<bool> {
        let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut grounded = vec![false; n];
        let mut queue = Vec::new();
        for joint in &self.joints {
            match joint.lower {
                Support::Plate => {
                    if !grounded[joint.upper] {
                        grounded[joint.upper] = true;
                        queue.push(joint.upper);
                    }
                }
                Support::Brick(lower) => {
                    neighbours[joint.upper].push(lower);
                    neighbours[lower].push(joint.upper);
                }
            }
        }
        while let Some(i) = queue.pop() {
            for &j in &neighbours[i] {
                if !grounded[j] {
                    grounded[j] = true;
                    queue.push(j);
                }
            }
        }
        grounded
    }

    /// The groups of grounded bricks that share a joint or a side contact, each sorted, in order
    /// of their first brick: the independent force problems.
    pub fn components(&self, grounded: &[bool]) -> Vec<Vec<usize>> {
        let mut sets = DisjointSets::new(grounded.len());
        let links = self
            .joints
            .iter()
            .filter_map(|j| match j.lower {
                Support::Brick(lower) => Some((j.upper, lower)),
                Support::Plate => None,
            })
            .chain(self.sides.iter().map(|s| (s.low, s.high)));
        for (a, b) in links {
            if grounded[a] && grounded[b] {
                sets.union(a, b);
            }
        }
        let mut slot_of_root = vec![usize::MAX; grounded.len()];
        let mut components: Vec<Vec<usize>> = Vec::new();
        for i in (0..grounded.len()).filter(|&i| grounded[i]) {
            let root = sets.find(i);
            if slot_of_root[root] == usize::MAX {
                slot_of_root[root] = components.len();
                components.push(Vec::new());
            }
            components[slot_of_root[root]].push(i);
        }
        components
    }
}

/// Union–find over brick indices.
struct DisjointSets {
    parent: Vec<usize>,
}

impl DisjointSets {
    fn new(n: usize) -> Self {
        DisjointSets {
            parent: (0..n).collect(),
        }
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }
}

/// The centre of a brick's footprint, stud pitches.
pub(crate) fn footprint_centre(brick: &Brick) -> [f64; 2] {
    [
        f64::from(brick.x) + f64::from(brick.extent_x()) / 2.0,
        f64::from(brick.y) + f64::from(brick.extent_y()) / 2.0,
    ]
}

/// The points, in the plate frame (stud pitches), where a stud of cell `(x, y)` presses on the
/// cavity of `upper`, the brick receiving it: 4 for a 1-wide brick (the side walls and the ribs
/// between studs), 3 for a 2-wide one (outer walls and tubes), laid out as the module
/// documentation of `stability` describes.
pub(crate) fn contact_points(upper: &Brick, cell: (u32, u32)) -> Vec<[f64; 2]> {
    let centre = [f64::from(cell.0) + 0.5, f64::from(cell.1) + 0.5];
    let at = |along_x: f64, along_y: f64| [centre[0] + along_x, centre[1] + along_y];
    if upper.kind.short() == 1 {
        return vec![at(0.25, 0.0), at(-0.25, 0.0), at(0.0, 0.25), at(0.0, -0.25)];
    }
    // Long-axis coordinate of the stud within the brick, and the sign toward its nearer end.
    let (offset, long) = match upper.ori {
        Orientation::AlongX => (cell.0 - upper.x, upper.extent_x()),
        Orientation::AlongY => (cell.1 - upper.y, upper.extent_y()),
    };
    let toward_end = if 2 * offset + 1 < long { -1.0 } else { 1.0 };
    let (apex, base, side) = (0.25 * toward_end, -0.125 * toward_end, 0.125);
    match upper.ori {
        Orientation::AlongX => vec![at(apex, 0.0), at(base, side), at(base, -side)],
        Orientation::AlongY => vec![at(0.0, apex), at(side, base), at(-side, base)],
    }
}

/// The contact points of a joint: those of each of its studs.
pub(crate) fn joint_points(upper: &Brick, cells: &[(u32, u32)]) -> Vec<[f64; 2]> {
    cells
        .iter()
        .flat_map(|&cell| contact_points(upper, cell))
        .collect()
}

/// The corners of the convex hull of `points`, counter-clockwise, without collinear points
/// (Andrew's monotone chain). The contact coordinates are multiples of ⅛, so the orientation
/// tests are exact.
pub(crate) fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.partial_cmp(b).expect("finite coordinates"));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let chain = |points: &mut dyn Iterator<Item = [f64; 2]>| {
        let mut chain: Vec<[f64; 2]> = Vec::new();
        for p in points {
            while chain.len() >= 2
                && cross(chain[chain.len() - 2], chain[chain.len() - 1], p) <= 0.0
            {
                chain.pop();
            }
            chain.push(p);
        }
        chain.pop();
        chain
    };
    let mut hull = chain(&mut sorted.iter().copied());
    hull.extend(chain(&mut sorted.iter().rev().copied()));
    hull
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BrickKind, Colour, Plate, Structure};

    fn brick(kind: BrickKind, x: u32, y: u32, z: u32, ori: Orientation) -> Brick {
        Brick::new(kind, Colour::Red, x, y, z, ori)
    }

    fn contacts(bricks: &[Brick]) -> Contacts {
        let structure = Structure::new(Plate::STANDARD, bricks.to_vec());
        Contacts::of(bricks, &Occupancy::of(&structure))
    }

    #[test]
    fn studs_join_overlapping_cells_and_the_plate() {
        let bricks = [
            brick(BrickKind::B2x4, 0, 0, 1, Orientation::AlongX),
            brick(BrickKind::B2x4, 2, 0, 2, Orientation::AlongX),
        ];
        let c = contacts(&bricks);
        assert_eq!(c.joints.len(), 2);
        assert_eq!((c.joints[0].upper, c.joints[0].lower), (0, Support::Plate));
        assert_eq!(c.joints[0].cells.len(), 8);
        assert_eq!(
            (c.joints[1].upper, c.joints[1].lower),
            (1, Support::Brick(0))
        );
        assert_eq!(c.joints[1].cells, vec![(2, 0), (3, 0), (2, 1), (3, 1)]);
        assert_eq!(c.grounded(2), vec![true, true]);
    }

    #[test]
    fn side_contacts_need_a_shared_face_in_the_same_layer() {
        let bricks = [
            brick(BrickKind::B2x4, 0, 0, 1, Orientation::AlongY),
            brick(BrickKind::B1x2, 2, 1, 1, Orientation::AlongY),
            brick(BrickKind::B1x2, 0, 4, 1, Orientation::AlongX),
            brick(BrickKind::B1x2, 3, 4, 1, Orientation::AlongX),
        ];
        let c = contacts(&bricks);
        assert_eq!(
            c.sides,
            vec![
                SideContact {
                    low: 0,
                    high: 1,
                    axis: Axis::X
                },
                SideContact {
                    low: 0,
                    high: 2,
                    axis: Axis::Y
                },
            ]
        );
        // The 1x2 at x = 3 touches nothing: a component of its own.
        let grounded = c.grounded(4);
        assert_eq!(c.components(&grounded), vec![vec![0, 1, 2], vec![3]]);
    }

    #[test]
    fn bricks_off_the_chain_to_the_plate_are_not_grounded() {
        let bricks = [
            brick(BrickKind::B2x2, 0, 0, 1, Orientation::AlongY),
            brick(BrickKind::B2x2, 5, 5, 2, Orientation::AlongY),
            brick(BrickKind::B2x2, 5, 6, 3, Orientation::AlongY),
        ];
        let c = contacts(&bricks);
        let grounded = c.grounded(3);
        assert_eq!(grounded, vec![true, false, false]);
        assert_eq!(c.components(&grounded), vec![vec![0]]);
    }

    #[test]
    fn two_wide_triangles_point_to_the_nearer_end() {
        let b = brick(BrickKind::B2x4, 2, 21, 2, Orientation::AlongX);
        assert_eq!(
            contact_points(&b, (2, 21)),
            vec![[2.25, 21.5], [2.625, 21.625], [2.625, 21.375]]
        );
        assert_eq!(
            contact_points(&b, (5, 22)),
            vec![[5.75, 22.5], [5.375, 22.625], [5.375, 22.375]]
        );
        let along_y = brick(BrickKind::B2x2, 0, 0, 1, Orientation::AlongY);
        assert_eq!(
            contact_points(&along_y, (1, 1)),
            vec![[1.5, 1.75], [1.625, 1.375], [1.375, 1.375]]
        );
        let narrow = brick(BrickKind::B1x4, 0, 0, 1, Orientation::AlongX);
        assert_eq!(contact_points(&narrow, (3, 0)).len(), 4);
    }

    #[test]
    fn hull_keeps_only_corners() {
        let square = [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.5],
        ];
        assert_eq!(
            convex_hull(&square),
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
        );
        assert_eq!(convex_hull(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]]).len(), 2);
        // One 1x1 stud: its four points are all corners.
        let b = brick(BrickKind::B1x1, 0, 0, 2, Orientation::AlongY);
        assert_eq!(convex_hull(&joint_points(&b, &[(0, 0)])).len(), 4);
    }
}

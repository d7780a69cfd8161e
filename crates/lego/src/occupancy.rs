//! The occupancy index: which brick fills stud cell `(x, y, z)`, in constant time.
//!
//! A dense grid per layer over the plate; cells off the plate are not indexed (the buildability
//! check reports such bricks as out of bounds).

use crate::{Brick, Plate, Structure};

const EMPTY: u32 = u32::MAX;

/// A dense stud-cell grid mapping each filled cell to the index of the brick that fills it.
#[derive(Clone, Debug)]
pub struct Occupancy {
    plate: Plate,
    /// `layers[z - 1][y * width + x]`, brick index or `EMPTY`.
    layers: Vec<Vec<u32>>,
}

impl Occupancy {
    /// An empty index over `plate`.
    pub fn new(plate: Plate) -> Self {
        Occupancy {
            plate,
            layers: Vec::new(),
        }
    }

    /// The index of every brick of `structure`; where two bricks collide, the earlier keeps the
    /// cell.
    pub fn of(structure: &Structure) -> Self {
        let mut occ = Occupancy::new(structure.plate);
        for (i, brick) in structure.bricks.iter().enumerate() {
            occ.fill(i, brick);
        }
        occ
    }

    /// The plate this index covers.
    pub fn plate(&self) -> Plate {
        self.plate
    }

    fn slot(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.plate.width && y < self.plate.depth)
            .then(|| y as usize * self.plate.width as usize + x as usize)
    }

    /// The brick filling cell `(x, y, z)`, if any (z 1-based).
    pub fn at(&self, x: u32, y: u32, z: u32) -> Option<usize> {
        let slot = self.slot(x, y)?;
        let layer = self.layers.get(z.checked_sub(1)? as usize)?;
        let v = layer[slot];
        (v != EMPTY).then_some(v as usize)
    }

    /// The distinct bricks filling any cell of `brick`'s footprint in layer `z`, in cell order.
    pub fn in_footprint(&self, brick: &Brick, z: u32) -> Vec<usize> {
        let mut found: Vec<usize> = Vec::new();
        for (x, y) in brick.cells() {
            if let Some(i) = self.at(x, y, z)
                && !found.contains(&i)
            {
                found.push(i);
            }
        }
        found
    }

    /// The bricks `brick` would collide with in its own layer.
    pub fn collisions(&self, brick: &Brick) -> Vec<usize> {
        self.in_footprint(brick, brick.z)
    }

    /// The bricks `brick` connects to from below (its studs' sockets sit on their studs).
    pub fn below(&self, brick: &Brick) -> Vec<usize> {
        match brick.z {
            0 | 1 => Vec::new(),
            z => self.in_footprint(brick, z - 1),
        }
    }

    /// The bricks that connect onto `brick`'s studs from above.
    pub fn above(&self, brick: &Brick) -> Vec<usize> {
        self.in_footprint(brick, brick.z + 1)
    }

    /// The layer `brick` comes to rest on when pressed down at its cells: one above the highest
    /// brick under its footprint, or 1 on the bare plate (its own `z` is ignored).
    pub fn resting_layer(&self, brick: &Brick) -> u32 {
        (1..=self.layers.len() as u32)
            .rev()
            .find(|&z| !self.in_footprint(brick, z).is_empty())
            .map_or(1, |z| z + 1)
    }

    /// True when the brick would connect to something: the plate (layer 1) or a brick directly
    /// below or above.
    pub fn is_supported(&self, brick: &Brick) -> bool {
        brick.z == 1 || !self.below(brick).is_empty() || !self.above(brick).is_empty()
    }

    /// Marks every on-plate cell of `brick` as filled by brick `index`; cells already filled keep
    /// their brick.
    pub fn fill(&mut self, index: usize, brick: &Brick) {
        let Some(layer_index) = brick.z.checked_sub(1) else {
            return;
        };
        let cells = self.plate.width as usize * self.plate.depth as usize;
        while self.layers.len() <= layer_index as usize {
            self.layers.push(vec![EMPTY; cells]);
        }
        let value = u32::try_from(index).expect("fewer than 2^32 bricks");
        for (x, y) in brick.cells() {
            if let Some(slot) = self.slot(x, y) {
                let cell = &mut self.layers[layer_index as usize][slot];
                if *cell == EMPTY {
                    *cell = value;
                }
            }
        }
    }

    /// Clears the cells of `brick` that brick `index` fills.
    pub fn clear(&mut self, index: usize, brick: &Brick) {
        let Some(layer_index) = brick.z.checked_sub(1) else {
            return;
        };
        let slots: Vec<usize> = brick.cells().filter_map(|(x, y)| self.slot(x, y)).collect();
        let Some(layer) = self.layers.get_mut(layer_index as usize) else {
            return;
        };
        for slot in slots {
            if layer[slot] as usize == index {
                layer[slot] = EMPTY;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BrickKind, Colour, Orientation};

    fn brick(kind: BrickKind, x: u32, y: u32, z: u32, ori: Orientation) -> Brick {
        Brick::new(kind, Colour::Red, x, y, z, ori)
    }

    #[test]
    fn answers_which_brick_fills_a_cell() {
        let s = Structure::new(
            Plate::STANDARD,
            vec![
                brick(BrickKind::B2x4, 0, 0, 1, Orientation::AlongY),
                brick(BrickKind::B1x2, 1, 3, 2, Orientation::AlongX),
            ],
        );
        let occ = Occupancy::of(&s);
        assert_eq!(occ.at(1, 3, 1), Some(0));
        assert_eq!(occ.at(2, 0, 1), None);
        assert_eq!(occ.at(2, 3, 2), Some(1));
        assert_eq!(occ.at(1, 3, 3), None);
        assert_eq!(occ.at(100, 3, 1), None);
        assert_eq!(occ.below(&s.bricks[1]), vec![0]);
        assert_eq!(occ.above(&s.bricks[0]), vec![1]);
        assert!(occ.is_supported(&s.bricks[1]));
    }

    #[test]
    fn clear_frees_only_the_bricks_own_cells() {
        let a = brick(BrickKind::B2x2, 0, 0, 1, Orientation::AlongY);
        let b = brick(BrickKind::B1x2, 1, 0, 1, Orientation::AlongY);
        let mut occ = Occupancy::new(Plate::STANDARD);
        occ.fill(0, &a);
        occ.fill(1, &b);
        assert_eq!(occ.collisions(&b), vec![0]);
        occ.clear(1, &b);
        assert_eq!(occ.at(1, 0, 1), Some(0));
        occ.clear(0, &a);
        assert_eq!(occ.at(1, 0, 1), None);
    }
}

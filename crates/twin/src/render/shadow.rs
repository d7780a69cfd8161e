//! Shadows of the directional light: occluders binned in light space.
//!
//! Projecting along the light onto the plane z = 0 maps a whole shadow ray to one point, so a
//! receiver can be shadowed only by the occluders whose projected bounds cover its own
//! projection. Receivers outside every occluder's projection are lit without a test.

use glam::{Vec2, Vec3};

use super::items::Items;
use crate::geometry::Ray;

/// Occluder lists per cell of a grid over the light-space projection.
pub(super) struct ShadowGrid {
    light: Vec3,
    /// `light.xy / light.z`: the projection is `p.xy − slope · p.z`.
    slope: Vec2,
    min: Vec2,
    inv_cell: f32,
    cells: [u32; 2],
    offsets: Vec<u32>,
    entries: Vec<u32>,
}

/// Smallest cell side, metres.
const MIN_CELL: f32 = 0.008;
/// Most cells along a side.
const MAX_CELLS: f32 = 256.0;

impl ShadowGrid {
    pub(super) fn build(items: &Items, light: Vec3) -> ShadowGrid {
        let light = Vec3::new(light.x, light.y, light.z.max(0.05)).normalize();
        let slope = Vec2::new(light.x, light.y) / light.z;
        let rects: Vec<[Vec2; 2]> = items
            .bounds
            .iter()
            .map(|b| {
                let mut lo = Vec2::MAX;
                let mut hi = Vec2::MIN;
                for c in b.corners() {
                    let p = Vec2::new(c.x, c.y) - slope * c.z;
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
                [lo, hi]
            })
            .collect();
        let (min, max) = rects.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), r| {
            (lo.min(r[0]), hi.max(r[1]))
        });
        let extent = (max - min).max(Vec2::splat(MIN_CELL));
        let cell = (extent.max_element() / MAX_CELLS).max(MIN_CELL);
        let cells = [
            (extent.x / cell).ceil() as u32 + 1,
            (extent.y / cell).ceil() as u32 + 1,
        ];
        let mut grid = ShadowGrid {
            light,
            slope,
            min,
            inv_cell: 1.0 / cell,
            cells,
            offsets: Vec::new(),
            entries: Vec::new(),
        };
        if rects.is_empty() {
            return grid;
        }
        let ranges: Vec<[u32; 4]> = rects
            .iter()
            .map(|[lo, hi]| {
                let a = grid.cell_of(*lo);
                let b = grid.cell_of(*hi);
                [a[0], a[1], b[0], b[1]]
            })
            .collect();
        let n = (cells[0] * cells[1]) as usize;
        let mut counts = vec![0u32; n + 1];
        for [x0, y0, x1, y1] in &ranges {
            for y in *y0..=*y1 {
                for x in *x0..=*x1 {
                    counts[(y * cells[0] + x) as usize + 1] += 1;
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        let mut entries = vec![0u32; counts[n] as usize];
        for (item, [x0, y0, x1, y1]) in ranges.iter().enumerate() {
            for y in *y0..=*y1 {
                for x in *x0..=*x1 {
                    let slot = &mut fill[(y * cells[0] + x) as usize];
                    entries[*slot as usize] = item as u32;
                    *slot += 1;
                }
            }
        }
        grid.offsets = counts;
        grid.entries = entries;
        grid
    }

    fn cell_of(&self, p: Vec2) -> [u32; 2] {
        let c = ((p - self.min) * self.inv_cell).max(Vec2::ZERO);
        [
            (c.x as u32).min(self.cells[0] - 1),
            (c.y as u32).min(self.cells[1] - 1),
        ]
    }

    /// True when something blocks the light from point `p` (nudged off its surface along
    /// `normal`).
    #[inline]
    pub(super) fn occluded(&self, items: &Items, p: Vec3, normal: Vec3) -> bool {
        if self.entries.is_empty() {
            return false;
        }
        let q = Vec2::new(p.x, p.y) - self.slope * p.z;
        let c = (q - self.min) * self.inv_cell;
        if c.x < 0.0 || c.y < 0.0 || c.x >= self.cells[0] as f32 || c.y >= self.cells[1] as f32 {
            return false;
        }
        let i = (c.y as u32 * self.cells[0] + c.x as u32) as usize;
        let list = &self.entries[self.offsets[i] as usize..self.offsets[i + 1] as usize];
        if list.is_empty() {
            return false;
        }
        let ray = Ray::new(p + normal * 2e-5 + self.light * 1e-5, self.light);
        list.iter().any(|&k| items.list[k as usize].occludes(&ray))
    }
}

//! Screen-space binning: which items may cover each tile of pixels.

use super::View;
use super::items::Items;
use crate::geometry::Aabb;

/// Lists of item indices per square tile of pixels, in compressed rows.
pub(super) struct TileBins {
    /// Tile side, pixels.
    pub(super) tile: u32,
    pub(super) tiles_x: u32,
    tiles_y: u32,
    offsets: Vec<u32>,
    entries: Vec<u32>,
}

/// Tile side in pixels.
const TILE: u32 = 8;

impl TileBins {
    pub(super) fn build(view: &View, items: &Items) -> TileBins {
        let tiles_x = view.width.div_ceil(TILE);
        let tiles_y = view.height.div_ceil(TILE);
        let rects: Vec<Option<[u32; 4]>> = items
            .bounds
            .iter()
            .map(|b| tile_rect(view, b, tiles_x, tiles_y))
            .collect();
        let cells = (tiles_x * tiles_y) as usize;
        let mut counts = vec![0u32; cells + 1];
        for [x0, y0, x1, y1] in rects.iter().flatten() {
            for ty in *y0..=*y1 {
                for tx in *x0..=*x1 {
                    counts[(ty * tiles_x + tx) as usize + 1] += 1;
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        let mut entries = vec![0u32; counts[cells] as usize];
        for (item, rect) in rects.iter().enumerate() {
            if let Some([x0, y0, x1, y1]) = rect {
                for ty in *y0..=*y1 {
                    for tx in *x0..=*x1 {
                        let slot = &mut fill[(ty * tiles_x + tx) as usize];
                        entries[*slot as usize] = item as u32;
                        *slot += 1;
                    }
                }
            }
        }
        TileBins {
            tile: TILE,
            tiles_x,
            tiles_y,
            offsets: counts,
            entries,
        }
    }

    /// The items whose screen bounds touch tile `(tx, ty)`.
    pub(super) fn list(&self, tx: u32, ty: u32) -> &[u32] {
        debug_assert!(ty < self.tiles_y);
        let i = (ty * self.tiles_x + tx) as usize;
        &self.entries[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
}

/// The inclusive tile range `[x0, y0, x1, y1]` covered by a box's projection, `None` when it is
/// off screen. A box reaching behind the camera covers every tile.
fn tile_rect(view: &View, b: &Aabb, tiles_x: u32, tiles_y: u32) -> Option<[u32; 4]> {
    let (mut u0, mut v0, mut u1, mut v1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
    for c in b.corners() {
        let (u, v, z) = view.project(c);
        if z <= 1e-4 {
            return Some([0, 0, tiles_x - 1, tiles_y - 1]);
        }
        (u0, v0, u1, v1) = (u0.min(u), v0.min(v), u1.max(u), v1.max(v));
    }
    let (w, h) = (view.width as f32, view.height as f32);
    if u1 < -1.0 || v1 < -1.0 || u0 > w || v0 > h {
        return None;
    }
    let tile = |p: f32, n: u32| ((p.max(0.0) / TILE as f32) as u32).min(n - 1);
    Some([
        tile(u0 - 1.0, tiles_x),
        tile(v0 - 1.0, tiles_y),
        tile(u1 + 1.0, tiles_x),
        tile(v1 + 1.0, tiles_y),
    ])
}

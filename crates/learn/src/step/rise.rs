//! Candidates from the observation itself: every placement whose footprint explains where the
//! depth rose between two keyframes.
//!
//! The extractor's position mean μ is a regression and is off by a stud or more now and then
//! (about a stud at the 90th percentile on held-out data), and its colour and type heads are
//! wrong now and then (colour in three held-out steps of ten); a truth outside the ranked
//! neighbourhood is never verified, and verification can then only pick the least wrong. The
//! depth says directly where a brick went: the stud cells whose height rose, to the brick's top.
//! So each step also considers every shape resting on the plan so far (its layer is the one
//! above the highest brick under its footprint) whose footprint matches the risen cells, and
//! [`Rise::fit`] (the intersection over union of footprint and risen cells, counting a footprint
//! cell only where it rose to the brick's top) joins the networks' confidences in ordering the
//! candidates for verification.

use glam::DVec3;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use lego::{Brick, BrickKind, Occupancy, Orientation};
use rgbd::{Camera, RgbdFrame};
use vision::patch::PlateView;
use vision::statistics::median;

/// A cell rose when its height (the median of the tops of the pixels the camera saw in it,
/// [`PlateView::seen_cells`]) grew by more than this many layers ...
pub(crate) const ROSE: f32 = 0.3;
/// ... or grew by more than [`STIRRED`] to more than this many layers over the twin's render of
/// the plan so far ([`rose`]). The sensor reads each brick with its own offset of up to 0.42
/// layers (4 mm): a brick pressed onto one that reads 0.4 high and reading 0.4 low itself rises
/// 0.2 between the keyframes (the bridge's dark grey 2x4 on dark grey, 1.6 to 1.9; the chair's
/// white 1x2 on white at layer 7), but its top reads at least 0.58 over the plan's top under
/// it, where a brick already there reads at most 0.42 over its own.
const OVER_PLAN: f32 = 0.5;
/// See [`OVER_PLAN`]: more than the depth noise moves a cell's median between still keyframes.
const STIRRED: f32 = 0.1;
/// See [`OVER_PLAN`]: only over a brick's top (the twin reads at least this many layers; on the
/// plate a new brick rises by more than [`ROSE`] anyway: the plate has no offset of its own
/// beside the calibration's, and beside the pyramid's walls plate cells the twin reads at 0.0
/// went from 0.2 to 0.5 between two keyframes) ...
const ON_A_BRICK: f32 = 0.5;
/// ... that the camera read before the step within this many layers of the twin (a brick's
/// offset and what the calibration's error leaves: the chair's white 1x2 under the one pressed
/// onto it read 0.6 high); a cell reading further off showed something other than the plan's
/// top there (a wall's points, or what lies past an edge), which says nothing of its offset.
const AGREES: f32 = 0.8;

/// Whether a height (layers) that went from `before` to `after`, where the twin's render of the
/// plan so far reads `plan` (`None`: not rendered, or not seen there), is a brick's top
/// arriving: up by more than `by`; or, over a brick's top the camera read as the twin does
/// ([`ON_A_BRICK`], [`AGREES`]), up by more than [`STIRRED`] to more than [`OVER_PLAN`] over
/// it.
pub(crate) fn rose(before: f32, after: f32, plan: Option<f32>, by: f32) -> bool {
    let up = after - before;
    let over_a_top = |plan: f32| plan >= ON_A_BRICK && (before - plan).abs() <= AGREES;
    up > by
        || (up > STIRRED && plan.is_some_and(|plan| over_a_top(plan) && after - plan > OVER_PLAN))
}
/// A footprint cell shows the brick's top when its height is no more than this many layers
/// above it: a top's cells read its studs (the twin's own render reads 0.17 layers over the
/// top) and the sensor reads each brick with its own offset of up to 0.4 layers, on what the
/// calibration's error leaves (the human's hand at layer 9 read 9.64 and 9.73) ...
const ABOVE_TOP: f32 = 0.8;
/// ... and no more than this many below: a top one stud wide (the back of the chair) shares
/// its cells with the wall in front of it, whose points land on the same cells lower down
/// (the back, at layer 7, read 6.1–6.3).
const BELOW_TOP: f32 = 1.2;

/// The layers up to which a cell the camera did not see is asked whether the camera saw past
/// a brick's top there ([`Rise::measure`]); above them it counts neither way.
const SIGHT_LAYERS: u32 = 32;

/// Depth beyond a point, metres, at which a camera is taken to have seen past it: well over
/// the depth noise (1.5 mm), a brick's own depth offset (up to 4 mm) and what the calibration's
/// error leaves, together; a point a layer and a half over what the camera sees behind it.
const PAST_M: f64 = 0.012;

/// Whether `camera` saw past the plate-frame point `p` (metres) in `frame`: the median depth
/// measured around the pixel `p` projects to (3x3 pixels, at least five with a depth: a
/// flying pixel on an edge is not the scene) is more than [`PAST_M`] beyond `p`'s own, so a
/// brick's top there would have stopped the ray. Too few depths there say nothing.
pub fn saw_past(frame: &RgbdFrame, camera: &Camera, p: DVec3) -> bool {
    let Some((u, v, depth)) = camera.project(p) else {
        return false;
    };
    let (u, v) = (u.floor() as i64, v.floor() as i64);
    let mut measured: Vec<f64> = (v - 1..=v + 1)
        .flat_map(|y| (u - 1..=u + 1).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            (0..i64::from(frame.width)).contains(&x) && (0..i64::from(frame.height)).contains(&y)
        })
        .map(|(x, y)| frame.depth_m(x as u32, y as u32))
        .filter(|&d| d > 0.0)
        .collect();
    if measured.len() < 5 {
        return false;
    }
    let middle = measured.len() / 2;
    *measured.select_nth_unstable_by(middle, f64::total_cmp).1 > depth + PAST_M
}

/// What the depth did in one stud cell between two views.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    /// One of the views saw too little of it ([`PlateView::seen_cells`]): out of the
    /// camera's sight behind a tall brick, or on depth edges.
    Unseen,
    /// It did not rise.
    Stayed,
    /// It rose, to this height (layers).
    Rose(f32),
}

/// Where the depth rose between two views of the same window.
#[derive(Debug, Clone)]
pub struct Rise {
    origin: [u32; 2],
    studs: usize,
    /// Per stud cell, row by row.
    cells: Vec<Cell>,
    /// How many rose.
    count: usize,
    /// The mean colour of the risen cells after, in [0, 1].
    colour: [f32; 3],
    /// Per stud cell, bit `z − 1` set where the cell is [`Cell::Unseen`] and the camera saw
    /// past the middle of a brick's top at layer z there (so no brick's top is there).
    seen_past: Vec<u32>,
    /// How many layers the camera read the window high before the step ([`read_high`]).
    high: f32,
}

/// How many layers `before` reads the window higher than the twin's render of the plan
/// (`plan`, per stud cell): the median over the cells both saw, leaving out those more than
/// [`AGREES`] apart (a wall's points, what lies past an edge); 0 when none. The calibration's
/// error moves the plate's heights as a whole: a window can read the plate 0.5 to 0.7 layers
/// high all around, and a 2x6 at layer 4 at 4.84 to 5.02, past [`ABOVE_TOP`] over its top.
fn read_high(before: &[Option<[f32; 4]>], plan: &[Option<[f32; 4]>]) -> f32 {
    let mut offsets: Vec<f32> = before
        .iter()
        .zip(plan)
        .filter_map(|(b, p)| Some(b.as_ref()?[3] - p.as_ref()?[3]))
        .filter(|d| d.abs() <= AGREES)
        .collect();
    median(&mut offsets).unwrap_or(0.0)
}

impl Rise {
    /// The rise from `before` to `after` (views of the same window), where `plan` is the
    /// twin's view of the plan so far there ([`rose`]; `None` without a twin); `sees_past(p)`
    /// says whether the camera, in the frame of `after`, saw past the plate-frame point `p`
    /// (metres): the depth it measured along the ray through `p` is well beyond it.
    pub fn measure(
        before: &PlateView,
        after: &PlateView,
        plan: Option<&PlateView>,
        sees_past: impl Fn(DVec3) -> bool,
    ) -> Rise {
        let planned = plan.map_or_else(
            || vec![None; before.studs * before.studs],
            |plan| plan.seen_cells(),
        );
        let (seen_before, seen_after) = (before.seen_cells(), after.seen_cells());
        // Per cell: whether it rose by the depth alone, or only over the plan.
        let risen: Vec<Option<bool>> = seen_before
            .iter()
            .zip(&seen_after)
            .zip(&planned)
            .map(|((b, a), p)| {
                let (b, a) = ((*b)?, (*a)?);
                if a[3] - b[3] > ROSE {
                    Some(true)
                } else {
                    rose(b[3], a[3], p.map(|p| p[3]), ROSE).then_some(false)
                }
            })
            .collect();
        // A cell that rose only over the plan counts beside another risen cell: a brick's top
        // rises on all its cells alike, while cells over old bricks reading high moved up by
        // 0.1–0.25 between keyframes alone (phantom 1x1s on the pyramid and the human's arm).
        let studs = after.studs;
        let beside_risen = |i: usize| {
            let (x, y) = (i % studs, i / studs);
            [(0, -1), (0, 1), (-1, 0), (1, 0)]
                .iter()
                .any(|&(dx, dy): &(i64, i64)| {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    (0..studs as i64).contains(&nx)
                        && (0..studs as i64).contains(&ny)
                        && risen[ny as usize * studs + nx as usize].is_some()
                })
        };
        let mut colour = [0.0; 3];
        let cells: Vec<Cell> = (0..risen.len())
            .map(|i| match (seen_after[i], risen[i]) {
                (Some(a), Some(by_depth)) if by_depth || beside_risen(i) => {
                    colour.iter_mut().zip(a).for_each(|(sum, v)| *sum += v);
                    Cell::Rose(a[3])
                }
                _ if seen_before[i].is_some() && seen_after[i].is_some() => Cell::Stayed,
                _ => Cell::Unseen,
            })
            .collect();
        let count = cells.iter().filter(|c| matches!(c, Cell::Rose(_))).count();
        colour.iter_mut().for_each(|v| *v /= count.max(1) as f32);
        let seen_past = cells
            .iter()
            .enumerate()
            .map(|(i, cell)| {
                if *cell != Cell::Unseen {
                    return 0;
                }
                let centre =
                    |cell: usize, origin: u32| (cell as f64 + f64::from(origin) + 0.5) * STUD_PITCH;
                let (cx, cy) = (
                    centre(i % after.studs, after.origin[0]),
                    centre(i / after.studs, after.origin[1]),
                );
                (1..=SIGHT_LAYERS)
                    .filter(|&z| sees_past(DVec3::new(cx, cy, f64::from(z) * BRICK_HEIGHT)))
                    .fold(0, |mask, z| mask | 1 << (z - 1))
            })
            .collect();
        Rise {
            origin: after.origin,
            studs: after.studs,
            count,
            cells,
            colour,
            seen_past,
            high: read_high(&seen_before, &planned),
        }
    }

    /// The `n` palette colours nearest to the risen cells' mean colour (what the new brick's
    /// top shows), nearest first; none when nothing rose.
    pub fn colours(&self, n: usize) -> Vec<lego::Colour> {
        if self.count == 0 {
            return Vec::new();
        }
        let seen = self.colour.map(|v| v * 255.0);
        let distance = |c: &lego::Colour| -> f32 {
            c.rgb()
                .iter()
                .zip(seen)
                .map(|(&a, b)| (f32::from(a) - b).powi(2))
                .sum()
        };
        let mut palette = lego::Colour::ALL.to_vec();
        palette.sort_by(|a, b| distance(a).total_cmp(&distance(b)));
        palette.truncate(n);
        palette
    }

    /// Whether no cell rose.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// How well `brick` explains the rise, in [0, 1]: footprint cells that rose to its top
    /// (layer z, as high as the window read before the step, [`read_high`]; from [`BELOW_TOP`]
    /// under it to [`ABOVE_TOP`] over it) over the union of its
    /// footprint and the risen cells, leaving out the footprint cells not seen (the far end of
    /// a 1x8 on the human's shoulder was hidden behind his head, the end of a one-stud arm
    /// lost its pixels to depth edges: the 1x6 then fitted better) unless the camera saw past
    /// the brick's top there: then it counts against (a 2x2 on the human's hand, half over the
    /// plate hidden behind his body, fitted as well as the 1x2 placed).
    pub fn fit(&self, brick: &Brick) -> f32 {
        // Where the camera would read the top, as it read the window before.
        let top = brick.z as f32 + self.high;
        let seen_past = |i: usize| self.saw_past_top(i, brick.z);
        let (mut footprint, mut explained, mut risen_inside) = (0usize, 0usize, 0usize);
        for (x, y) in brick.cells() {
            if let Some(i) = self.cell(x, y) {
                match self.cells[i] {
                    Cell::Unseen if !seen_past(i) => continue,
                    Cell::Rose(height) => {
                        risen_inside += 1;
                        if height < top + ABOVE_TOP && height > top - BELOW_TOP {
                            explained += 1;
                        }
                    }
                    Cell::Stayed | Cell::Unseen => {}
                }
            }
            footprint += 1;
        }
        let union = footprint + self.count - risen_inside;
        if union == 0 {
            0.0
        } else {
            explained as f32 / union as f32
        }
    }

    /// Whether the camera saw past `brick`'s top on a footprint cell it saw nothing on: where
    /// the brick would show its top in plain sight, the camera looked through to farther down.
    /// A brick placed shows its top where the camera looks; a wider one taken for it need not:
    /// a 2x4 over the gap between two legs, for the 2x2 pressed onto one, can score 0.99 where
    /// the far leg's face, read a little off by the calibration's error, lends the gap's first
    /// row a top at the legs' height.
    pub fn seen_through(&self, brick: &Brick) -> bool {
        brick
            .cells()
            .filter_map(|(x, y)| self.cell(x, y))
            .any(|i| self.cells[i] == Cell::Unseen && self.saw_past_top(i, brick.z))
    }

    /// Whether the camera saw past the middle of a top at `layer` on cell `i` (an unseen one).
    fn saw_past_top(&self, i: usize, layer: u32) -> bool {
        (1..=SIGHT_LAYERS).contains(&layer) && self.seen_past[i] & 1 << (layer - 1) != 0
    }

    /// Every brick of `shape` (kind and orientation) resting on `occupancy` (on the plate or on
    /// the highest brick under it) whose footprint covers a risen cell, with its
    /// [`Rise::fit`] (colour the palette's first: the fit does not depend on it).
    pub fn placements(
        &self,
        shape: (BrickKind, Orientation),
        occupancy: &Occupancy,
    ) -> Vec<(Brick, f32)> {
        let Some([x0, y0, x1, y1]) = self.bounds() else {
            return Vec::new();
        };
        let plate = occupancy.plate();
        let colour = lego::Colour::ALL[0];
        let probe = Brick::new(shape.0, colour, 0, 0, 1, shape.1);
        let (w, d) = (probe.extent_x(), probe.extent_y());
        let mut found = Vec::new();
        for y in y0.saturating_sub(d - 1)..=y1 {
            for x in x0.saturating_sub(w - 1)..=x1 {
                let mut brick = Brick::new(shape.0, colour, x, y, 1, shape.1);
                if !plate.contains(&brick) {
                    continue;
                }
                brick.z = occupancy.resting_layer(&brick);
                let fit = self.fit(&brick);
                if fit > 0.0 {
                    found.push((brick, fit));
                }
            }
        }
        found
    }

    /// The plate cells `[x0, y0, x1, y1]` (inclusive) bounding the risen cells.
    fn bounds(&self) -> Option<[u32; 4]> {
        let mut bounds: Option<[u32; 4]> = None;
        for (i, _) in self
            .cells
            .iter()
            .enumerate()
            .filter(|(_, c)| matches!(c, Cell::Rose(_)))
        {
            let x = self.origin[0] + (i % self.studs) as u32;
            let y = self.origin[1] + (i / self.studs) as u32;
            bounds = Some(match bounds {
                None => [x, y, x, y],
                Some([a, b, c, d]) => [a.min(x), b.min(y), c.max(x), d.max(y)],
            });
        }
        bounds
    }

    /// The index of plate cell (x, y) in the window, if it is inside.
    fn cell(&self, x: u32, y: u32) -> Option<usize> {
        let (dx, dy) = (
            x.checked_sub(self.origin[0])? as usize,
            y.checked_sub(self.origin[1])? as usize,
        );
        (dx < self.studs && dy < self.studs).then_some(dy * self.studs + dx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lego::{Colour, Plate, Structure};

    /// A camera that saw past no point: whatever it did not see, something hid.
    fn saw_past_nothing(_: DVec3) -> bool {
        false
    }

    /// A view of `studs` x `studs` cells at one pixel per stud with the given heights.
    fn view(origin: [u32; 2], studs: usize, height: impl Fn(u32, u32) -> f32) -> PlateView {
        let mut heights = Vec::new();
        for y in 0..studs as u32 {
            for x in 0..studs as u32 {
                heights.push(height(origin[0] + x, origin[1] + y));
            }
        }
        PlateView {
            origin,
            studs,
            pixels_per_stud: 1,
            colour: vec![0.5; 3 * studs * studs],
            top: heights.iter().copied().map(Some).collect(),
            height: heights,
        }
    }

    #[test]
    fn the_brick_that_rose_fits_best_and_rests_on_the_one_below() {
        let plate = Plate::STANDARD;
        let below = Brick::new(BrickKind::B1x8, Colour::Red, 10, 12, 1, Orientation::AlongY);
        let occupancy = Occupancy::of(&Structure::new(plate, vec![below.clone()]));
        let inside = |x: u32, y: u32| (10..11).contains(&x) && (12..20).contains(&y);
        // Before: the 1x8 at layer 1; after: a second one on it (a noisy top, 2.3 layers).
        let before = view([4, 8], 16, |x, y| if inside(x, y) { 1.1 } else { 0.0 });
        let after = view([4, 8], 16, |x, y| if inside(x, y) { 2.3 } else { 0.0 });
        let rise = Rise::measure(&before, &after, None, saw_past_nothing);
        let truth = Brick {
            z: 2,
            ..below.clone()
        };
        assert_eq!(rise.fit(&truth), 1.0);
        let shorter = Brick::new(BrickKind::B1x6, Colour::Red, 10, 12, 2, Orientation::AlongY);
        assert!((rise.fit(&shorter) - 0.75).abs() < 1e-6);
        let shifted = Brick {
            y: 13,
            ..truth.clone()
        };
        assert!(rise.fit(&shifted) < rise.fit(&truth));
        let placements = rise.placements((BrickKind::B1x8, Orientation::AlongY), &occupancy);
        let best = placements
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a placement");
        assert_eq!((best.0.x, best.0.y, best.0.z), (truth.x, truth.y, truth.z));
        // A 1x8 across the stack rests on it too, and explains one risen cell of eight.
        let across = rise.placements((BrickKind::B1x8, Orientation::AlongX), &occupancy);
        assert!(!across.is_empty());
        for (brick, fit) in &across {
            assert_eq!(brick.z, 2, "{brick:?}");
            assert!((fit - 1.0 / 15.0).abs() < 1e-6, "{brick:?} {fit}");
        }
        assert!(Rise::measure(&before, &before, None, saw_past_nothing).is_empty());
    }

    #[test]
    fn a_brick_pressed_onto_one_that_reads_high_rises_over_the_plan() {
        let below = Brick::new(BrickKind::B2x4, Colour::Red, 10, 12, 1, Orientation::AlongX);
        let inside = |x: u32, y: u32| (10..14).contains(&x) && (12..14).contains(&y);
        let heights = |top: f32| move |x, y| if inside(x, y) { top } else { 0.0 };
        // The 2x4 at layer 1 reads 0.5 high (its own offset and the calibration's), the one
        // pressed onto it 0.25 low: 1.6 to 1.85, where the twin's render of the plan reads 1.1.
        let (before, after) = (
            view([4, 8], 16, heights(1.6)),
            view([4, 8], 16, heights(1.85)),
        );
        let plan = view([4, 8], 16, heights(1.1));
        let placed = Brick { z: 2, ..below };
        assert!(Rise::measure(&before, &after, None, saw_past_nothing).is_empty());
        let rise = Rise::measure(&before, &after, Some(&plan), saw_past_nothing);
        assert_eq!(rise.fit(&placed), 1.0);
        // A brick that reads high but did not move (the noise between keyframes) did not rise.
        let still = view([4, 8], 16, heights(1.65));
        assert!(Rise::measure(&before, &still, Some(&plan), saw_past_nothing).is_empty());
        // Nor does a plate cell beside a wall moving 0.2 to 0.45 (the twin reads it 0.0), nor a
        // cell that read something other than the plan's top (7.4 where the twin reads 3.0).
        // A lone cell rising so over the plan is no brick's top: its neighbours would too.
        let lone = |x: u32, y: u32| (x, y) == (10, 12);
        let only = |top: f32, base: f32| move |x, y| if lone(x, y) { top } else { base };
        let (before, after) = (
            view([4, 8], 16, only(1.6, 0.0)),
            view([4, 8], 16, only(1.85, 0.0)),
        );
        let plan = view([4, 8], 16, only(1.1, 0.0));
        assert!(Rise::measure(&before, &after, Some(&plan), saw_past_nothing).is_empty());
        assert!(!rose(0.2, 0.45, Some(0.0), ROSE));
        assert!(!rose(7.4, 7.55, Some(3.0), ROSE));
        assert!(rose(1.6, 1.85, Some(1.1), ROSE));
    }

    #[test]
    fn a_top_is_read_as_high_as_the_camera_read_the_window() {
        // The calibration's error lifts the whole window 0.6 layers; a 2x4 pressed onto the
        // plate reads 1.95 (its top, the twin's studs and its own offset on that).
        let inside = |x: u32, y: u32| (10..14).contains(&x) && (12..14).contains(&y);
        let before = view([4, 8], 16, |_, _| 0.6);
        let after = view([4, 8], 16, |x, y| if inside(x, y) { 1.95 } else { 0.6 });
        let plan = view([4, 8], 16, |_, _| 0.0);
        let placed = Brick::new(BrickKind::B2x4, Colour::Red, 10, 12, 1, Orientation::AlongX);
        // Against the plate's nominal height its top reads too high to be its top ...
        assert_eq!(
            Rise::measure(&before, &after, None, saw_past_nothing).fit(&placed),
            0.0
        );
        // ... against the window as the camera read it before, it is.
        let rise = Rise::measure(&before, &after, Some(&plan), saw_past_nothing);
        assert_eq!(rise.fit(&placed), 1.0);
        // Cells reading far from the plan (a wall's points) say nothing of the window's height.
        let walls = view([4, 8], 16, |x, _| if x < 8 { 3.0 } else { 0.6 });
        let cells = |view: &PlateView| view.seen_cells();
        assert!((read_high(&cells(&walls), &cells(&plan)) - 0.6).abs() < 1e-6);
        assert_eq!(read_high(&cells(&walls), &vec![None; 256]), 0.0);
    }

    #[test]
    fn a_footprint_cell_out_of_sight_counts_neither_way() {
        let inside = |x: u32, y: u32| x == 10 && (12..20).contains(&y);
        let before = view([4, 8], 16, |_, _| 0.0);
        let mut after = view([4, 8], 16, |x, y| if inside(x, y) { 1.0 } else { 0.0 });
        // The far end of the new 1x8 is hidden (behind a tower, say): its cell holds whatever
        // height the neighbours lent it.
        let hidden = (19 - 8) * 16 + (10 - 4);
        after.top[hidden] = None;
        after.height[hidden] = 4.0;
        let rise = Rise::measure(&before, &after, None, saw_past_nothing);
        let placed = Brick::new(BrickKind::B1x8, Colour::Red, 10, 12, 1, Orientation::AlongY);
        let shorter = Brick::new(BrickKind::B1x6, Colour::Red, 10, 12, 1, Orientation::AlongY);
        assert_eq!(rise.fit(&placed), 1.0);
        assert!((rise.fit(&shorter) - 6.0 / 7.0).abs() < 1e-6);
    }

    #[test]
    fn a_footprint_cell_not_seen_in_plain_sight_counts_against() {
        // A 1x2 rose on cells (10, 12) and (11, 12); the row behind it, away from the camera,
        // was out of sight before and after (the plate there hidden behind something), and the
        // camera saw past any point over it: through the air to farther down.
        let placed_cells = |x: u32, y: u32| (x == 10 || x == 11) && y == 12;
        let mut before = view([4, 8], 16, |_, _| 0.0);
        let mut after = view([4, 8], 16, |x, y| f32::from(u8::from(placed_cells(x, y))));
        for x in [10, 11] {
            let behind = (11 - 8) * 16 + (x - 4);
            before.top[behind] = None;
            after.top[behind] = None;
        }
        let rise = Rise::measure(&before, &after, None, |p| p.y < 12.0 * STUD_PITCH);
        let placed = Brick::new(BrickKind::B1x2, Colour::Red, 10, 12, 1, Orientation::AlongX);
        // A 2x2 over the placed 1x2 and the row behind: its top would show there.
        let wider = Brick::new(BrickKind::B2x2, Colour::Red, 10, 11, 1, Orientation::AlongX);
        assert_eq!(rise.fit(&placed), 1.0);
        assert_eq!(rise.fit(&wider), 0.5);
        // So the wider one is no candidate; the placed one, whose top the camera saw, is.
        assert!(rise.seen_through(&wider));
        assert!(!rise.seen_through(&placed));
    }

    #[test]
    fn the_camera_sees_past_a_point_in_the_air_but_not_a_top_or_what_a_tower_hides() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let mut tower = Structure::new(plate, Vec::new());
        for z in 1..=8 {
            let kind = BrickKind::B2x4;
            let brick = Brick::new(kind, Colour::Red, 20, 22, z, Orientation::AlongX);
            tower.bricks.push(brick);
        }
        let frame = vision::patch::render_twin(
            &tower,
            &camera,
            &vision::patch::Surroundings::default(),
            &mut twin::Renderer::new(),
        );
        let top_of = |x: f64, y: f64, layer: f64| {
            DVec3::new(x * STUD_PITCH, y * STUD_PITCH, layer * BRICK_HEIGHT)
        };
        // Over an empty cell in plain sight, two layers up: the ray goes on to the plate.
        assert!(saw_past(&frame, &camera, top_of(30.5, 30.5, 2.0)));
        // The tower's own top (cells 20..24 x 22..24).
        assert!(!saw_past(&frame, &camera, top_of(22.0, 23.0, 8.0)));
        // The plate right behind the tower (the camera sits on the plate's +y side).
        assert!(!saw_past(&frame, &camera, top_of(22.0, 21.5, 0.0)));
    }
}

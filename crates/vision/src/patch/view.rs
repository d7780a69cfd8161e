//! Rectified top-down views of the plate: every depth pixel unprojected with the calibrated
//! camera into the plate frame and dropped into the grid cell under it; a cell holds the mean
//! height and colour of its points on the highest surface seen there (a mean, not the highest
//! point: with 1.5 mm of depth noise the highest of a few points is a stud top in one frame and
//! the plate between studs in the next, and its colour flickers with it; the highest surface,
//! not all points: see [`SURFACE_LAYERS`]). Each cell's highest point is kept beside the mean,
//! for reading where the depth rose ([`PlateView::seen_cells`]).

use glam::DVec3;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use rgbd::{Camera, RgbdFrame};

use crate::statistics::median;

/// The tallest structure a view is cut for, in layers: bounds the image rectangle that can see
/// a window of the plate.
const MAX_LAYERS: f64 = 24.0;

/// A rectified top-down view of a square window of the plate.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateView {
    /// The plate cell at the window's minimum corner.
    pub origin: [u32; 2],
    /// Studs along each side.
    pub studs: usize,
    /// Pixels per stud.
    pub pixels_per_stud: usize,
    /// `[3, n, n]` colour in [0, 1], `n = studs · pixels_per_stud`, row y, column x.
    pub colour: Vec<f32>,
    /// `[n, n]` height above the plate in layers.
    pub height: Vec<f32>,
    /// `[n, n]` the highest point that fell in each pixel (layers), `None` where none did (out
    /// of the camera's sight, or on a depth edge: such pixels took a neighbour's colour and
    /// height).
    pub top: Vec<Option<f32>>,
}

/// Where a frame's pixels sit in the camera's image: a frame may be a crop of it (the twin
/// renders only the part of the image a window needs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Crop {
    /// The image pixel of the frame's first pixel.
    pub offset: [u32; 2],
}

impl PlateView {
    /// Pixels along each side.
    pub fn size(&self) -> usize {
        self.studs * self.pixels_per_stud
    }

    /// The view of the window at `origin` (`studs` on a side) in `frame`, seen by `camera`.
    pub fn of(
        frame: &RgbdFrame,
        camera: &Camera,
        origin: [u32; 2],
        studs: usize,
        pixels_per_stud: usize,
    ) -> PlateView {
        PlateView::of_crop(
            frame,
            Crop::default(),
            camera,
            origin,
            studs,
            pixels_per_stud,
        )
    }

    /// [`PlateView::of`] for a frame that is the part of `camera`'s image at `crop`.
    pub fn of_crop(
        frame: &RgbdFrame,
        crop: Crop,
        camera: &Camera,
        origin: [u32; 2],
        studs: usize,
        pixels_per_stud: usize,
    ) -> PlateView {
        let grid = Grid {
            min: [f64::from(origin[0]), f64::from(origin[1])],
            side: studs * pixels_per_stud,
            pixels_per_stud,
        };
        let (colour, height, top) = grid.splat(frame, crop, camera);
        PlateView {
            origin,
            studs,
            pixels_per_stud,
            top,
            colour,
            height,
        }
    }

    /// The mean red, green, blue and height of every stud cell, row by row.
    pub(crate) fn cell_means(&self) -> Vec<[f32; 4]> {
        let (n, k) = (self.size(), self.pixels_per_stud);
        let mut means = vec![[0.0; 4]; self.studs * self.studs];
        for y in 0..n {
            for x in 0..n {
                let (i, cell) = (y * n + x, (y / k) * self.studs + x / k);
                let mean = &mut means[cell];
                for (c, value) in mean.iter_mut().take(3).enumerate() {
                    *value += self.colour[c * n * n + i];
                }
                mean[3] += self.height[i];
            }
        }
        let per_cell = (k * k) as f32;
        for mean in &mut means {
            mean.iter_mut().for_each(|v| *v /= per_cell);
        }
        means
    }

    /// The mean red, green and blue and the median top ([`PlateView::top`]; of an even count
    /// the lower middle: a cell reads high only where most of it is) of every stud cell over
    /// its pixels the camera saw, row by row; `None` for a cell it saw less than a quarter of.
    /// Beside a tall brick the camera cannot see the plate behind it, and those pixels take the
    /// highest neighbour's height, which pixels that is changing from frame to frame with the
    /// depth noise (beside the human's one-stud arms, cells read 2.3 to 5.4 layers and moved by
    /// up to 1.3 layers between two still keyframes).
    pub fn seen_cells(&self) -> Vec<Option<[f32; 4]>> {
        let (n, k) = (self.size(), self.pixels_per_stud);
        let mut cells = vec![([0.0; 3], Vec::new()); self.studs * self.studs];
        for y in 0..n {
            for x in 0..n {
                let i = y * n + x;
                let Some(top) = self.top[i] else {
                    continue;
                };
                let (sum, tops) = &mut cells[(y / k) * self.studs + x / k];
                for (c, value) in sum.iter_mut().enumerate() {
                    *value += self.colour[c * n * n + i];
                }
                tops.push(top);
            }
        }
        cells
            .into_iter()
            .map(|(sum, mut tops)| {
                let count = tops.len();
                (4 * count >= k * k).then(|| {
                    let h = *tops
                        .select_nth_unstable_by((count - 1) / 2, f32::total_cmp)
                        .1;
                    let [r, g, b] = sum.map(|v| v / count as f32);
                    [r, g, b, h]
                })
            })
            .collect()
    }

    /// The median height (layers) over the part of `brick`'s footprint inside the window, or
    /// `None` when none of it is. The median, not the mean: a dark brick's top loses depth
    /// pixels, and the holes take their neighbours' heights.
    pub fn footprint_height(&self, brick: &lego::Brick) -> Option<f32> {
        let (n, k) = (self.size(), self.pixels_per_stud);
        let span = |start: u32, extent: u32, origin: u32| {
            let from = start.saturating_sub(origin) as usize * k;
            let to = ((start + extent).saturating_sub(origin) as usize * k).min(n);
            from..to.max(from)
        };
        let xs = span(brick.x, brick.extent_x(), self.origin[0]);
        let ys = span(brick.y, brick.extent_y(), self.origin[1]);
        let mut heights: Vec<f32> = ys
            .flat_map(|y| xs.clone().map(move |x| y * n + x))
            .map(|i| self.height[i])
            .collect();
        median(&mut heights)
    }

    /// The view as an RGB-D patch `[4, n, n]`.
    pub fn rgbd(&self) -> Vec<f32> {
        let mut out = self.colour.clone();
        out.extend_from_slice(&self.height);
        out
    }
}

/// Depth pixels whose depth differs from a neighbour's by more than this, metres, are not
/// splatted: they lie on a depth edge, where the sensor returns flying pixels (depths anywhere
/// between the two sides, which unproject into the air beside a tall brick: a 1x8 on a tower of
/// five read a stud and a half longer than the twin's) and where a slight misregistration moves
/// a point from one side of the edge to the other. Under a layer (9.6 mm), well over the depth
/// noise between neighbouring pixels at 0.5 m (2.1 mm); at 6 mm the baseplate's own low edge
/// flickered in and out between frames and made changes of its own.
const DEPTH_EDGE_M: f64 = 0.008;

/// Whether pixel (u, v), at `depth` metres, lies on a depth edge ([`DEPTH_EDGE_M`]).
fn at_depth_edge(frame: &RgbdFrame, u: u32, v: u32, depth: f64) -> bool {
    let neighbours = [
        (u.wrapping_sub(1), v),
        (u + 1, v),
        (u, v.wrapping_sub(1)),
        (u, v + 1),
    ];
    neighbours.into_iter().any(|(x, y)| {
        x < frame.width && y < frame.height && {
            let d = frame.depth_m(x, y);
            d > 0.0 && (d - depth).abs() > DEPTH_EDGE_M
        }
    })
}

/// A pixel's points more than this many layers below its highest point are left out of its
/// mean: they lie on another surface (the plate seen under a brick that overhangs, or down a
/// wall), and mixing them in reads a hand eight layers up as four to six, in a colour between its
/// own and the plate's. Three quarters of a layer (7.2 mm) keeps a surface's spread of depth
/// noise (1.5 mm at 0.5 m) and its studs (1.7 mm above it); the nearest other surface under an
/// overhang is a layer down.
const SURFACE_LAYERS: f32 = 0.75;

/// A square grid laid on the plate: `side` pixels from the plate point `min` (studs, may be
/// negative: off the plate), `pixels_per_stud` to a stud.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    pub min: [f64; 2],
    pub side: usize,
    pub pixels_per_stud: usize,
}

impl Grid {
    /// The colour `[3, n, n]` and height `[n, n]` (layers) of what `camera` sees in the grid's
    /// cells: each depth pixel is unprojected and dropped into the cell under it, and a cell
    /// holds the mean of its points within [`SURFACE_LAYERS`] of its highest; cells no pixel
    /// fell in take a neighbour's value. Also each cell's highest point.
    pub fn splat(
        &self,
        frame: &RgbdFrame,
        crop: Crop,
        camera: &Camera,
    ) -> (Vec<f32>, Vec<f32>, Vec<Option<f32>>) {
        let n = self.side;
        let scale = self.pixels_per_stud as f64 / STUD_PITCH;
        let (gx0, gy0) = (
            self.min[0] * self.pixels_per_stud as f64,
            self.min[1] * self.pixels_per_stud as f64,
        );
        let mut height = vec![0.0f32; n * n];
        let mut colour = vec![0.0f32; 3 * n * n];
        let mut count = vec![0u32; n * n];
        let mut top = vec![None::<f32>; n * n];
        let [u0, v0, u1, v1] = self.window(camera);
        let local = |image: u32, offset: u32, size: u32| image.saturating_sub(offset).min(size);
        let (u0, u1) = (
            local(u0, crop.offset[0], frame.width),
            local(u1, crop.offset[0], frame.width),
        );
        let (v0, v1) = (
            local(v0, crop.offset[1], frame.height),
            local(v1, crop.offset[1], frame.height),
        );
        let mut points = Vec::new();
        for v in v0..v1 {
            for u in u0..u1 {
                let depth = frame.depth_m(u, v);
                if depth <= 0.0 || at_depth_edge(frame, u, v, depth) {
                    continue;
                }
                let p = camera.unproject(
                    f64::from(u + crop.offset[0]),
                    f64::from(v + crop.offset[1]),
                    depth,
                );
                let (gx, gy) = ((p.x * scale - gx0).floor(), (p.y * scale - gy0).floor());
                if gx < 0.0 || gy < 0.0 || gx >= n as f64 || gy >= n as f64 {
                    continue;
                }
                let i = gy as usize * n + gx as usize;
                let layers = (p.z / BRICK_HEIGHT) as f32;
                top[i] = Some(top[i].map_or(layers, |t| t.max(layers)));
                points.push((i, layers, frame.colour_at(u, v)));
            }
        }
        for (i, layers, rgb) in points {
            if top[i].is_some_and(|t| layers < t - SURFACE_LAYERS) {
                continue;
            }
            height[i] += layers;
            count[i] += 1;
            for c in 0..3 {
                colour[c * n * n + i] += f32::from(rgb[c]) / 255.0;
            }
        }
        for (i, &k) in count.iter().enumerate() {
            if k == 0 {
                height[i] = f32::NEG_INFINITY;
            } else {
                let scale = 1.0 / k as f32;
                height[i] *= scale;
                for c in 0..3 {
                    colour[c * n * n + i] *= scale;
                }
            }
        }
        fill_holes(&mut height, &mut colour, n);
        (colour, height, top)
    }

    /// The rectangle of `camera`'s image (min u, min v, max u, max v, clamped to the image)
    /// that can see the grid, up to [`MAX_LAYERS`] high.
    pub fn window(&self, camera: &Camera) -> [u32; 4] {
        let side = self.side as f64 / self.pixels_per_stud as f64 * STUD_PITCH;
        let (x0, y0) = (self.min[0] * STUD_PITCH, self.min[1] * STUD_PITCH);
        let mut b = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
        for dx in [0.0, side] {
            for dy in [0.0, side] {
                for z in [-BRICK_HEIGHT, MAX_LAYERS * BRICK_HEIGHT] {
                    if let Some((u, v, _)) = camera.project(DVec3::new(x0 + dx, y0 + dy, z)) {
                        b = [b[0].min(u), b[1].min(v), b[2].max(u), b[3].max(v)];
                    }
                }
            }
        }
        let k = camera.intrinsics;
        let clamp = |v: f64, size: u32| v.clamp(0.0, f64::from(size)) as u32;
        [
            clamp(b[0].floor() - 1.0, k.width),
            clamp(b[1].floor() - 1.0, k.height),
            clamp(b[2].ceil() + 2.0, k.width),
            clamp(b[3].ceil() + 2.0, k.height),
        ]
    }
}

/// The rectangle of `camera`'s image (min u, min v, max u, max v) that can see the plate window
/// at `origin`, `studs` on a side: the part a renderer must draw for that window's view.
pub fn window(camera: &Camera, origin: [u32; 2], studs: usize) -> [u32; 4] {
    Grid {
        min: [f64::from(origin[0]), f64::from(origin[1])],
        side: studs,
        pixels_per_stud: 1,
    }
    .window(camera)
}

/// Gives every cell no point fell in the value of a filled neighbour (growing the filled region
/// a ring at a time); cells still empty at the end read height 0 and black.
fn fill_holes(height: &mut [f32], colour: &mut [f32], n: usize) {
    for _ in 0..4 {
        let empty: Vec<usize> = (0..n * n)
            .filter(|&i| height[i] == f32::NEG_INFINITY)
            .collect();
        if empty.is_empty() {
            return;
        }
        let mut changed = false;
        for i in empty {
            let (x, y) = (i % n, i / n);
            let neighbour = [
                (0, -1),
                (-1, 0),
                (1, 0),
                (0, 1),
                (-1, -1),
                (1, -1),
                (-1, 1),
                (1, 1),
            ]
            .iter()
            .filter_map(|&(dx, dy)| {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                (nx >= 0 && ny >= 0 && nx < n as i64 && ny < n as i64)
                    .then(|| ny as usize * n + nx as usize)
            })
            .filter(|&j| height[j] > f32::NEG_INFINITY)
            .max_by(|&a, &b| height[a].total_cmp(&height[b]));
            if let Some(j) = neighbour {
                height[i] = height[j];
                for c in 0..3 {
                    colour[c * n * n + i] = colour[c * n * n + j];
                }
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    for h in height.iter_mut().filter(|h| **h == f32::NEG_INFINITY) {
        *h = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::patch::{PATCH_STUDS, PIXELS_PER_STUD};
    use crate::patch::{Surroundings, render_twin};
    use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
    use twin::Renderer;

    /// The twin's clean render of `structure` through `camera`.
    fn clean(structure: &Structure, camera: &Camera) -> RgbdFrame {
        render_twin(
            structure,
            camera,
            &Surroundings::default(),
            &mut Renderer::new(),
        )
    }

    #[test]
    fn a_rectified_view_shows_a_brick_on_its_cells_one_layer_high() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let brick = Brick::new(BrickKind::B2x4, Colour::Red, 20, 22, 1, Orientation::AlongX);
        let frame = clean(&Structure::new(plate, vec![brick]), &camera);
        let view = PlateView::of(&frame, &camera, [16, 16], PATCH_STUDS, PIXELS_PER_STUD);
        let n = view.size();
        let at = |x: f64, y: f64| {
            let (px, py) = (
                (x - 16.0) * PIXELS_PER_STUD as f64,
                (y - 16.0) * PIXELS_PER_STUD as f64,
            );
            py as usize * n + px as usize
        };
        // The middle of the brick's top (cells 20..24 x 22..24) and a plate cell well away.
        let top = at(22.0, 23.0);
        let plate_cell = at(28.0, 28.0);
        assert!(
            (view.height[top] - 1.0).abs() < 0.35,
            "brick top height {}",
            view.height[top]
        );
        assert!(
            view.height[plate_cell].abs() < 0.35,
            "plate height {}",
            view.height[plate_cell]
        );
        let red = view.colour[top];
        let green = view.colour[n * n + top];
        assert!(red > 2.0 * green, "brick colour r {red} g {green}");
    }

    #[test]
    fn a_view_of_a_crop_equals_the_view_of_the_whole_image() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let brick = Brick::new(
            BrickKind::B2x2,
            Colour::Blue,
            30,
            12,
            1,
            Orientation::AlongY,
        );
        let structure = Structure::new(plate, vec![brick]);
        let origin = [24, 6];
        let whole = PlateView::of(
            &clean(&structure, &camera),
            &camera,
            origin,
            PATCH_STUDS,
            PIXELS_PER_STUD,
        );
        let [u0, v0, u1, v1] = window(&camera, origin, PATCH_STUDS);
        assert!(u1 - u0 < camera.intrinsics.width && v1 - v0 < camera.intrinsics.height);
        let crop = Camera {
            intrinsics: camera.intrinsics.cropped(u0, v0, u1 - u0, v1 - v0),
            pose: camera.pose,
        };
        let part = PlateView::of_crop(
            &clean(&structure, &crop),
            Crop { offset: [u0, v0] },
            &camera,
            origin,
            PATCH_STUDS,
            PIXELS_PER_STUD,
        );
        assert_eq!(part, whole);
    }

    #[test]
    fn cells_hidden_behind_a_tower_are_unseen_and_its_top_reads_its_height() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let tower: Vec<Brick> = (1..=8)
            .map(|z| {
                Brick::new(
                    BrickKind::B2x2,
                    Colour::White,
                    20,
                    22,
                    z,
                    Orientation::AlongY,
                )
            })
            .collect();
        let frame = clean(&Structure::new(plate, tower), &camera);
        let view = PlateView::of(&frame, &camera, [16, 16], PATCH_STUDS, PIXELS_PER_STUD);
        let seen = view.seen_cells();
        let mut hidden = 0;
        for (i, cell) in seen.iter().enumerate() {
            let (x, y) = (16 + i % PATCH_STUDS, 16 + i / PATCH_STUDS);
            let on_tower = (20..22).contains(&x) && (22..24).contains(&y);
            match cell {
                Some(mean) if on_tower => assert!((mean[3] - 8.0).abs() < 0.35, "top {mean:?}"),
                Some(mean) => assert!(mean[3] < 1.0, "cell ({x}, {y}) reads {mean:?}"),
                None if on_tower => panic!("the top of the tower at ({x}, {y}) was not seen"),
                None => hidden += 1,
            }
        }
        assert!(hidden > 0, "a tower eight layers high hides no plate cell");
    }

    #[test]
    fn a_hand_at_the_end_of_an_overhanging_arm_reads_its_own_height_and_colour() {
        // The human's right arm: a 1x8 at layer 7 on a two-stud shoulder, overhanging it by
        // five studs, with a yellow 1x2 hand on its far end.
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let mut bricks: Vec<Brick> = (1..=6)
            .map(|z| {
                Brick::new(
                    BrickKind::B2x2,
                    Colour::Blue,
                    23,
                    21,
                    z,
                    Orientation::AlongX,
                )
            })
            .collect();
        for x in [23, 24] {
            bricks.push(Brick::new(
                BrickKind::B1x8,
                Colour::White,
                x,
                20,
                7,
                Orientation::AlongY,
            ));
        }
        let hand = Brick::new(
            BrickKind::B1x2,
            Colour::Yellow,
            23,
            27,
            8,
            Orientation::AlongX,
        );
        bricks.push(hand.clone());
        let frame = clean(&Structure::new(plate, bricks), &camera);
        let origin = [16, 16];
        let view = PlateView::of(&frame, &camera, origin, PATCH_STUDS, PIXELS_PER_STUD);
        let (n, k) = (view.size(), PIXELS_PER_STUD);
        for (x, y) in hand.cells() {
            let (px, py) = ((x - origin[0]) as usize * k, (y - origin[1]) as usize * k);
            for i in (py + 1..py + k - 1).flat_map(|y| (px + 1..px + k - 1).map(move |x| y * n + x))
            {
                let [r, g, b] = [0, 1, 2].map(|c| view.colour[c * n * n + i]);
                assert!(
                    (view.height[i] - 8.0).abs() < 0.35,
                    "hand cell ({x}, {y}) pixel {i} reads {} layers",
                    view.height[i]
                );
                assert!(
                    r > 0.75 && g > 0.55 && b < 0.2,
                    "hand pixel {i} reads {r} {g} {b}"
                );
            }
        }
    }
}

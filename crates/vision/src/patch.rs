//! What the networks read, cut from camera frames with the calibration.
//!
//! # Keyframe input
//! [`keyframe_input`]: the colour image box-averaged down to the keyframe network's
//! [`KEYFRAME_WIDTH`] x [`KEYFRAME_HEIGHT`].
//!
//! # Patches
//! A patch is a square window of the plate, [`PATCH_STUDS`] studs on a side at
//! [`PIXELS_PER_STUD`] pixels per stud, seen from straight above: every depth pixel is
//! unprojected with the calibrated camera into the plate frame and splatted into the window,
//! the highest point winning (a height map with the colour of the surface seen there; cells no
//! point fell in take a neighbour's value). Cutting the patch around the change between two
//! keyframes ([`change_centre`]) does two things: it rectifies the view (a stud is the same
//! number of pixels wherever the brick is and however the camera is posed, so the networks need
//! not learn the perspective), and it makes the position a network must regress small and local
//! (studs from the patch origin rather than anywhere on a 48x48 plate).
//!
//! Channels: red, green, blue in [0, 1], then the height above the plate in layers (so that
//! "one layer up" is the same number everywhere).

use lego::Plate;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use twin::{Camera, RgbdFrame};

use crate::keyframe::{KEYFRAME_HEIGHT, KEYFRAME_WIDTH};

/// Studs along each side of a patch.
pub const PATCH_STUDS: usize = 16;
/// Pixels per stud in a patch.
pub const PIXELS_PER_STUD: usize = 4;
/// Pixels along each side of a patch.
pub const PATCH_SIZE: usize = PATCH_STUDS * PIXELS_PER_STUD;
/// Channels of an RGB-D patch: red, green, blue, height.
pub const RGBD_CHANNELS: usize = 4;

/// A frame's colour box-averaged to `[3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]`, values in [0, 1].
pub fn keyframe_input(frame: &RgbdFrame) -> Vec<f32> {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let mut out = vec![0.0; 3 * KEYFRAME_HEIGHT * KEYFRAME_WIDTH];
    for oy in 0..KEYFRAME_HEIGHT {
        let (y0, y1) = (
            oy * h / KEYFRAME_HEIGHT,
            ((oy + 1) * h / KEYFRAME_HEIGHT).max(oy * h / KEYFRAME_HEIGHT + 1),
        );
        for ox in 0..KEYFRAME_WIDTH {
            let (x0, x1) = (
                ox * w / KEYFRAME_WIDTH,
                ((ox + 1) * w / KEYFRAME_WIDTH).max(ox * w / KEYFRAME_WIDTH + 1),
            );
            let mut sum = [0u32; 3];
            for y in y0..y1.min(h) {
                for x in x0..x1.min(w) {
                    let i = 3 * (y * w + x);
                    for (total, &value) in sum.iter_mut().zip(&frame.colour[i..i + 3]) {
                        *total += u32::from(value);
                    }
                }
            }
            let n = ((y1.min(h) - y0) * (x1.min(w) - x0)).max(1) as f32 * 255.0;
            for c in 0..3 {
                out[(c * KEYFRAME_HEIGHT + oy) * KEYFRAME_WIDTH + ox] = sum[c] as f32 / n;
            }
        }
    }
    out
}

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
        let n = studs * pixels_per_stud;
        let scale = pixels_per_stud as f64 / STUD_PITCH;
        let mut height = vec![f32::NEG_INFINITY; n * n];
        let mut colour = vec![0.0; 3 * n * n];
        let (w, h) = (frame.width, frame.height);
        for v in 0..h {
            for u in 0..w {
                let depth = frame.depth_m(u, v);
                if depth <= 0.0 {
                    continue;
                }
                let p = camera.unproject(f64::from(u), f64::from(v), depth);
                let gx = (p.x * scale - (origin[0] as usize * pixels_per_stud) as f64).floor();
                let gy = (p.y * scale - (origin[1] as usize * pixels_per_stud) as f64).floor();
                if gx < 0.0 || gy < 0.0 || gx >= n as f64 || gy >= n as f64 {
                    continue;
                }
                let i = gy as usize * n + gx as usize;
                let z = (p.z / BRICK_HEIGHT) as f32;
                if z > height[i] {
                    height[i] = z;
                    let rgb = frame.colour_at(u, v);
                    for c in 0..3 {
                        colour[c * n * n + i] = f32::from(rgb[c]) / 255.0;
                    }
                }
            }
        }
        fill_holes(&mut height, &mut colour, n);
        PlateView {
            origin,
            studs,
            pixels_per_stud,
            colour,
            height,
        }
    }

    /// The mean red, green, blue and height of every stud cell, row by row.
    fn cell_means(&self) -> Vec<[f32; 4]> {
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

    /// The view as an RGB-D patch `[4, n, n]`.
    pub fn rgbd(&self) -> Vec<f32> {
        let mut out = self.colour.clone();
        out.extend_from_slice(&self.height);
        out
    }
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

/// Pixels per stud of the whole-plate views [`change_origin`] compares.
const CHANGE_PIXELS_PER_STUD: usize = 2;

/// The origin of the patch around what changed between two keyframes, or `None` when nothing
/// did.
///
/// Both keyframes are rectified over the whole plate at 2 pixels per stud and averaged per stud
/// cell; a cell changed when its mean height moved by more than half a layer or its mean colour
/// by more than 0.3 (summed over the channels). Noise leaves scattered changed cells; the brick
/// is the largest 8-connected group of them, and the patch is centred on that group's centroid
/// and kept on the plate.
pub fn change_origin(
    before: &RgbdFrame,
    after: &RgbdFrame,
    camera: &Camera,
    plate: Plate,
) -> Option<[u32; 2]> {
    let studs = plate.width.max(plate.depth) as usize;
    let cells = |frame: &RgbdFrame| {
        PlateView::of(frame, camera, [0, 0], studs, CHANGE_PIXELS_PER_STUD).cell_means()
    };
    let (a, b) = (cells(before), cells(after));
    let changed: Vec<bool> = a
        .iter()
        .zip(&b)
        .map(|(a, b)| {
            let colour: f32 = (0..3).map(|c| (a[c] - b[c]).abs()).sum();
            (a[3] - b[3]).abs() > 0.5 || colour > 0.3
        })
        .collect();
    let group = largest_group(&changed, studs);
    if group.is_empty() {
        return None;
    }
    let centroid = |axis: &dyn Fn(usize) -> usize| {
        group.iter().map(|&i| axis(i) as f64 + 0.5).sum::<f64>() / group.len() as f64
    };
    let (cx, cy) = (centroid(&|i| i % studs), centroid(&|i| i / studs));
    let half = PATCH_STUDS as f64 / 2.0;
    let clamp = |centre: f64, size: u32| {
        let last = f64::from(size.saturating_sub(PATCH_STUDS as u32));
        (centre - half).round().clamp(0.0, last) as u32
    };
    Some([clamp(cx, plate.width), clamp(cy, plate.depth)])
}

/// The cells of the largest 8-connected group of `set` cells in a `side` x `side` grid.
fn largest_group(set: &[bool], side: usize) -> Vec<usize> {
    let mut seen = vec![false; set.len()];
    let mut best = Vec::new();
    for start in 0..set.len() {
        if !set[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        let mut group = vec![start];
        let mut next = 0;
        while next < group.len() {
            let (x, y) = ((group[next] % side) as i64, (group[next] / side) as i64);
            next += 1;
            for (dx, dy) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= side as i64 || ny >= side as i64 {
                    continue;
                }
                let j = ny as usize * side + nx as usize;
                if set[j] && !seen[j] {
                    seen[j] = true;
                    group.push(j);
                }
            }
        }
        if group.len() > best.len() {
            best = group;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use lego::{Brick, BrickKind, Colour, Orientation, Structure};
    use twin::Scene;
    use twin::render::{GBuffer, RenderOptions, Renderer};

    fn clean(structure: &Structure, camera: &Camera) -> RgbdFrame {
        let mut frame = RgbdFrame::default();
        Renderer::new().render_clean(
            &Scene::of_structure(structure),
            camera,
            &mut GBuffer::default(),
            &mut frame,
            RenderOptions::default(),
        );
        frame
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
    fn the_change_between_keyframes_centres_the_patch_on_the_new_brick() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let first = Brick::new(
            BrickKind::B2x4,
            Colour::Blue,
            10,
            10,
            1,
            Orientation::AlongY,
        );
        let second = Brick::new(
            BrickKind::B1x4,
            Colour::Yellow,
            30,
            25,
            1,
            Orientation::AlongX,
        );
        let before = Structure::new(plate, vec![first.clone()]);
        let after = Structure::new(plate, vec![first, second]);
        let (b, a) = (clean(&before, &camera), clean(&after, &camera));
        // The 1x4 covers x 30..34, y 25..26: centre (32, 25.5), patch origin 8 studs less (give
        // or take a stud: cells the brick hides from the camera change too).
        let origin = change_origin(&b, &a, &camera, plate).expect("a change");
        assert!(
            origin[0].abs_diff(24) <= 1 && origin[1].abs_diff(18) <= 1,
            "{origin:?}"
        );
        assert_eq!(change_origin(&b, &b, &camera, plate), None);
    }

    #[test]
    fn keyframe_input_averages_the_colour_down() {
        let mut frame = RgbdFrame::new(640, 480);
        for (i, byte) in frame.colour.iter_mut().enumerate() {
            // Left half white, right half black, red channel only.
            let pixel = i / 3;
            *byte = if i % 3 == 0 && pixel % 640 < 320 {
                255
            } else {
                0
            };
        }
        let input = keyframe_input(&frame);
        assert_eq!(input.len(), 3 * KEYFRAME_HEIGHT * KEYFRAME_WIDTH);
        assert_eq!(input[0], 1.0);
        assert_eq!(input[KEYFRAME_WIDTH - 1], 0.0);
        assert_eq!(input[KEYFRAME_HEIGHT * KEYFRAME_WIDTH], 0.0);
    }
}

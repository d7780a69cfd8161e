//! Cutting the networks' RGB-D patches out of a frame, as `vision::patch` defines them: a
//! square window of the plate [`PATCH_STUDS`] studs on a side at [`PIXELS_PER_STUD`] pixels per
//! stud, seen from straight above. Every pixel with a depth return is lifted into the plate frame
//! with the calibration and dropped into the patch cell under it, the highest point winning (what
//! an orthographic camera looking down would see); cells no pixel fell into take a neighbour's
//! value. Channels: red, green, blue in [0, 1], then the height above the plate in layers.

use glam::DVec3;
use lego::Plate;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use twin::{Camera, RgbdFrame};
use vision::patch::{PATCH_SIZE, PATCH_STUDS, PIXELS_PER_STUD};

/// The tallest structure a patch is cut for, in layers (bounds the pixels looked at).
const MAX_LAYERS: f64 = 24.0;

/// An RGB-D patch: `[4, PATCH_SIZE, PATCH_SIZE]` channels first.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// The plate cell of the patch's origin (its minimum corner).
    pub origin: [u32; 2],
    /// The values, channels first.
    pub values: Vec<f32>,
}

/// The patch origin that centres a window on plate point `centre` (metres), kept on the plate.
pub fn origin_around(centre: DVec3, plate: Plate) -> [u32; 2] {
    let half = PATCH_STUDS as f64 / 2.0;
    let clamp = |v: f64, studs: u32| {
        let last = f64::from(studs.saturating_sub(PATCH_STUDS as u32));
        (v / STUD_PITCH - half).round().clamp(0.0, last) as u32
    };
    [clamp(centre.x, plate.width), clamp(centre.y, plate.depth)]
}

impl Patch {
    /// The patch at `origin` of `frame` seen by `camera`; the frame may be a crop of the camera's
    /// image starting at pixel `offset` (the camera's intrinsics are those of the full image).
    pub fn cut(frame: &RgbdFrame, offset: [u32; 2], camera: &Camera, origin: [u32; 2]) -> Patch {
        let n = PATCH_SIZE;
        let mut height = vec![f32::NEG_INFINITY; n * n];
        let mut values = vec![0.0f32; 4 * n * n];
        let cell = STUD_PITCH / PIXELS_PER_STUD as f64;
        let (x0, y0) = (
            f64::from(origin[0]) * STUD_PITCH,
            f64::from(origin[1]) * STUD_PITCH,
        );
        let [u0, v0, u1, v1] = window(camera, origin);
        let local = |v: u32, shift: u32, size: u32| v.saturating_sub(shift).min(size) as usize;
        let (u0, u1) = (
            local(u0, offset[0], frame.width),
            local(u1, offset[0], frame.width),
        );
        let (v0, v1) = (
            local(v0, offset[1], frame.height),
            local(v1, offset[1], frame.height),
        );
        for v in v0..v1 {
            for u in u0..u1 {
                let i = v * frame.width as usize + u;
                let d = frame.depth[i];
                if d == 0 {
                    continue;
                }
                let depth = f64::from(d) * twin::camera::DEPTH_UNIT_M;
                let p = camera.unproject(
                    (u as u32 + offset[0]) as f64 + 0.5,
                    (v as u32 + offset[1]) as f64 + 0.5,
                    depth,
                );
                let (cx, cy) = ((p.x - x0) / cell, (p.y - y0) / cell);
                if !(0.0..n as f64).contains(&cx) || !(0.0..n as f64).contains(&cy) {
                    continue;
                }
                let j = cy as usize * n + cx as usize;
                let h = (p.z / BRICK_HEIGHT) as f32;
                if h > height[j] {
                    height[j] = h;
                    for c in 0..3 {
                        values[c * n * n + j] = f32::from(frame.colour[3 * i + c]) / 255.0;
                    }
                }
            }
        }
        fill_holes(&mut height, &mut values, n);
        values[3 * n * n..].copy_from_slice(&height);
        Patch { origin, values }
    }

    /// The colour channels.
    pub fn colour(&self) -> &[f32] {
        &self.values[..3 * PATCH_SIZE * PATCH_SIZE]
    }

    /// The height channel.
    pub fn height(&self) -> &[f32] {
        &self.values[3 * PATCH_SIZE * PATCH_SIZE..]
    }
}

/// The rectangle of `camera`'s image (min u, min v, max u, max v, clamped to the image) that
/// can see the plate window of the patch at `origin`, up to [`MAX_LAYERS`] high.
pub fn window(camera: &Camera, origin: [u32; 2]) -> [u32; 4] {
    let side = PATCH_STUDS as f64 * STUD_PITCH;
    let (x0, y0) = (
        f64::from(origin[0]) * STUD_PITCH,
        f64::from(origin[1]) * STUD_PITCH,
    );
    let mut b = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    for dx in [0.0, side] {
        for dy in [0.0, side] {
            for z in [0.0, MAX_LAYERS * BRICK_HEIGHT] {
                if let Some((u, v, _)) = camera.project(DVec3::new(x0 + dx, y0 + dy, z)) {
                    b = [b[0].min(u), b[1].min(v), b[2].max(u), b[3].max(v)];
                }
            }
        }
    }
    let k = camera.intrinsics;
    let clamp = |v: f64, size: u32| v.clamp(0.0, f64::from(size)) as u32;
    [
        clamp(b[0].floor(), k.width),
        clamp(b[1].floor(), k.height),
        clamp(b[2].ceil() + 1.0, k.width),
        clamp(b[3].ceil() + 1.0, k.height),
    ]
}

/// Gives cells that no pixel fell into the value of a filled neighbour, spreading until every
/// cell has one (or height 0 and black when the whole patch is empty).
fn fill_holes(height: &mut [f32], values: &mut [f32], n: usize) {
    let mut empty: Vec<usize> = (0..n * n)
        .filter(|&j| height[j] == f32::NEG_INFINITY)
        .collect();
    while !empty.is_empty() {
        let mut still = Vec::new();
        let mut filled = Vec::new();
        for &j in &empty {
            let (x, y) = (j % n, j / n);
            let neighbour = [
                (x > 0).then(|| j - 1),
                (x + 1 < n).then(|| j + 1),
                (y > 0).then(|| j - n),
                (y + 1 < n).then(|| j + n),
            ]
            .into_iter()
            .flatten()
            .find(|&k| height[k] != f32::NEG_INFINITY);
            match neighbour {
                Some(k) => filled.push((j, k)),
                None => still.push(j),
            }
        }
        if filled.is_empty() {
            for j in still {
                height[j] = 0.0;
            }
            return;
        }
        for (j, k) in filled {
            height[j] = height[k];
            for c in 0..3 {
                values[c * n * n + j] = values[c * n * n + k];
            }
        }
        empty = still;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lego::{Brick, BrickKind, Colour, Orientation, Structure};
    use twin::{GBuffer, RenderOptions, Renderer, Scene};

    #[test]
    fn a_brick_appears_at_its_cells_and_height() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let brick = Brick::new(BrickKind::B2x4, Colour::Red, 20, 22, 1, Orientation::AlongY);
        let scene = Scene::of_structure(&Structure::new(plate, vec![brick]));
        let (mut g, mut frame) = (GBuffer::default(), RgbdFrame::default());
        Renderer::new().render_clean(
            &scene,
            &camera,
            &mut g,
            &mut frame,
            RenderOptions::default(),
        );
        let origin = [14, 16];
        let patch = Patch::cut(&frame, [0, 0], &camera, origin);
        let n = PATCH_SIZE;
        let at = |sx: f64, sy: f64| {
            let (i, j) = (
                (sx * PIXELS_PER_STUD as f64) as usize,
                (sy * PIXELS_PER_STUD as f64) as usize,
            );
            (patch.height()[j * n + i], patch.colour()[j * n + i])
        };
        let (h, red) = at(6.0 + 1.0, 6.0 + 2.0);
        assert!((h - 1.0).abs() < 0.25, "on the brick: {h} layers");
        assert!(red > 0.3, "red {red}");
        let (h, _) = at(2.0, 2.0);
        assert!(h.abs() < 0.25, "on the plate: {h} layers");
    }
}

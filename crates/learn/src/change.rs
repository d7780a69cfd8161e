//! What changed between two keyframes, in the colour image: the largest connected region of
//! pixels whose colour moved by more than a threshold.

use lego::Plate;
use lego::catalogue::STUD_PITCH;
use rgbd::{Camera, RgbdFrame};

use crate::thumbnail::Thumbnail;

/// A changed region between two frames of the same size.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// Centres of the changed pixels, in full-resolution pixel coordinates.
    pub pixels: Vec<(f64, f64)>,
    /// The colour after the change at each of them, 0–255.
    pub after: Vec<[f32; 3]>,
    /// Bounding box in full-resolution pixels: min u, min v, max u, max v.
    pub bounds: [f64; 4],
}

/// How changes are found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChangeOptions {
    /// Pixels are averaged over blocks of this many pixels on a side first.
    pub factor: usize,
    /// A pixel changed when a channel moved by more than this (0–255).
    pub threshold: f32,
    /// A region smaller than this many (averaged) pixels is noise, not a brick.
    pub min_pixels: usize,
}

impl Default for ChangeOptions {
    /// 2x2 blocks, 28 levels, 5 pixels (a 1x1 brick's top alone covers about 12 at the default
    /// view).
    fn default() -> Self {
        ChangeOptions {
            factor: 2,
            threshold: 28.0,
            min_pixels: 5,
        }
    }
}

/// Which pixels of `camera`'s image, averaged over `factor` x `factor` blocks, look at the plate
/// (their ray meets the plate's top face within its edges).
pub fn plate_pixels(camera: &Camera, plate: Plate, factor: usize) -> Vec<bool> {
    let k = camera.intrinsics;
    let f = factor.max(1);
    let (w, h) = (k.width as usize / f, k.height as usize / f);
    let (x1, y1) = (
        f64::from(plate.width) * STUD_PITCH,
        f64::from(plate.depth) * STUD_PITCH,
    );
    (0..w * h)
        .map(|i| {
            let (u, v) = (
                ((i % w) as f64 + 0.5) * f as f64,
                ((i / w) as f64 + 0.5) * f as f64,
            );
            camera
                .on_plane(u, v, 0.0)
                .is_some_and(|p| (0.0..x1).contains(&p.x) && (0.0..y1).contains(&p.y))
        })
        .collect()
}

impl Change {
    /// The largest changed region from `before` to `after` among the pixels `watched` (at the
    /// averaged resolution; all when `None`), or `None` when nothing changed.
    pub fn detect(
        before: &RgbdFrame,
        after: &RgbdFrame,
        options: &ChangeOptions,
        watched: Option<&[bool]>,
    ) -> Option<Change> {
        let (a, b) = (
            Thumbnail::of(before, options.factor),
            Thumbnail::of(after, options.factor),
        );
        let (w, h) = (a.width, a.height);
        let changed: Vec<bool> = a
            .rgb
            .chunks_exact(3)
            .zip(b.rgb.chunks_exact(3))
            .enumerate()
            .map(|(i, (p, q))| {
                watched.is_none_or(|m| m[i])
                    && (0..3).any(|c| (p[c] - q[c]).abs() > options.threshold)
            })
            .collect();
        let mut seen = vec![false; w * h];
        let mut best: Vec<usize> = Vec::new();
        let mut stack = Vec::new();
        for start in 0..w * h {
            if !changed[start] || seen[start] {
                continue;
            }
            let mut region = Vec::new();
            seen[start] = true;
            stack.push(start);
            while let Some(i) = stack.pop() {
                region.push(i);
                let (x, y) = (i % w, i / w);
                let mut visit = |j: usize| {
                    if changed[j] && !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                };
                if x > 0 {
                    visit(i - 1);
                }
                if x + 1 < w {
                    visit(i + 1);
                }
                if y > 0 {
                    visit(i - w);
                }
                if y + 1 < h {
                    visit(i + w);
                }
            }
            if region.len() > best.len() {
                best = region;
            }
        }
        if best.len() < options.min_pixels {
            return None;
        }
        let f = options.factor as f64;
        let centre = |i: usize| (((i % w) as f64 + 0.5) * f, ((i / w) as f64 + 0.5) * f);
        let pixels: Vec<(f64, f64)> = best.iter().map(|&i| centre(i)).collect();
        let after = best
            .iter()
            .map(|&i| [b.rgb[3 * i], b.rgb[3 * i + 1], b.rgb[3 * i + 2]])
            .collect();
        let mut bounds = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
        for &(u, v) in &pixels {
            bounds = [
                bounds[0].min(u),
                bounds[1].min(v),
                bounds[2].max(u),
                bounds[3].max(v),
            ];
        }
        Some(Change {
            pixels,
            after,
            bounds,
        })
    }

    /// The centre of the bounding box, full-resolution pixels.
    pub fn centre(&self) -> (f64, f64) {
        (
            (self.bounds[0] + self.bounds[2]) / 2.0,
            (self.bounds[1] + self.bounds[3]) / 2.0,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_largest_region_and_ignores_specks() {
        let before = RgbdFrame::new(40, 40);
        let mut after = before.clone();
        let paint = |f: &mut RgbdFrame, x0: usize, y0: usize, n: usize| {
            for y in y0..y0 + n {
                for x in x0..x0 + n {
                    let i = 3 * (y * 40 + x);
                    f.colour[i..i + 3].copy_from_slice(&[180, 20, 20]);
                }
            }
        };
        assert_eq!(
            Change::detect(&before, &after, &ChangeOptions::default(), None),
            None
        );
        paint(&mut after, 2, 2, 2);
        assert_eq!(
            Change::detect(&before, &after, &ChangeOptions::default(), None),
            None,
            "a speck"
        );
        paint(&mut after, 20, 10, 8);
        let change = Change::detect(&before, &after, &ChangeOptions::default(), None).unwrap();
        assert_eq!(change.pixels.len(), 16);
        assert_eq!(change.bounds, [21.0, 11.0, 27.0, 17.0]);
        assert_eq!(change.centre(), (24.0, 14.0));
    }
}

#[cfg(test)]
mod plate_tests {
    use super::*;

    #[test]
    fn the_default_view_sees_the_plate_in_the_middle_and_the_table_at_the_edge() {
        let camera = Camera::default_for(Plate::STANDARD);
        let mask = plate_pixels(&camera, Plate::STANDARD, 4);
        let w = camera.intrinsics.width as usize / 4;
        let h = camera.intrinsics.height as usize / 4;
        assert!(mask[(h / 2) * w + w / 2]);
        let seen = mask.iter().filter(|&&m| m).count();
        assert!(seen > w * h / 4 && seen < w * h, "{seen} of {}", w * h);
    }
}

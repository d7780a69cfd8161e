//! Looking at frames: small grey and colour images for cheap per-frame decisions, and where on
//! the plate a pixel looks.

use glam::DVec3;
use twin::{Camera, RgbdFrame};

/// A frame shrunk by area averaging: `factor` x `factor` pixels become one.
#[derive(Clone, Debug, PartialEq)]
pub struct Small {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major RGB in [0, 255], 3 values per pixel.
    pub rgb: Vec<f32>,
}

impl Small {
    /// `frame` averaged over `factor` x `factor` blocks (the edge rows and columns that do not
    /// fill a block are dropped).
    pub fn of(frame: &RgbdFrame, factor: usize) -> Small {
        let factor = factor.max(1);
        let (w, h) = (
            frame.width as usize / factor,
            frame.height as usize / factor,
        );
        let mut rgb = vec![0.0f32; 3 * w * h];
        let stride = frame.width as usize * 3;
        for y in 0..h {
            for dy in 0..factor {
                let row = &frame.colour[(y * factor + dy) * stride..][..w * factor * 3];
                for x in 0..w {
                    let out = &mut rgb[3 * (y * w + x)..][..3];
                    for px in row[3 * x * factor..3 * (x + 1) * factor].chunks_exact(3) {
                        out[0] += f32::from(px[0]);
                        out[1] += f32::from(px[1]);
                        out[2] += f32::from(px[2]);
                    }
                }
            }
        }
        let scale = 1.0 / (factor * factor) as f32;
        rgb.iter_mut().for_each(|v| *v *= scale);
        Small {
            width: w,
            height: h,
            rgb,
        }
    }

    /// The fraction of pixels whose colour differs from `other`'s by more than `threshold` in
    /// any channel (0 when the sizes differ in no pixel: sizes must match).
    pub fn changed_fraction(&self, other: &Small, threshold: f32) -> f32 {
        let changed = self
            .rgb
            .chunks_exact(3)
            .zip(other.rgb.chunks_exact(3))
            .filter(|(a, b)| {
                (a[0] - b[0]).abs() > threshold
                    || (a[1] - b[1]).abs() > threshold
                    || (a[2] - b[2]).abs() > threshold
            })
            .count();
        changed as f32 / (self.width * self.height).max(1) as f32
    }

    /// The image as 8-bit RGB.
    pub fn to_image(&self) -> image::RgbImage {
        let bytes = self.rgb.iter().map(|v| v.round().clamp(0.0, 255.0) as u8);
        image::RgbImage::from_raw(self.width as u32, self.height as u32, bytes.collect())
            .expect("buffer matches the size")
    }
}

/// Where the ray through pixel `(u, v)` meets the horizontal plane `z = height_m` (plate frame,
/// metres); `None` when the ray runs away from it.
pub fn on_plane(camera: &Camera, u: f64, v: f64, height_m: f64) -> Option<DVec3> {
    let origin = camera.pose.translation;
    let direction = camera.ray_direction(u, v);
    if direction.z.abs() < 1e-9 {
        return None;
    }
    let t = (height_m - origin.z) / direction.z;
    (t > 0.0).then(|| origin + direction * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use lego::Plate;

    #[test]
    fn averaging_keeps_a_uniform_colour_and_counts_changes() {
        let mut frame = RgbdFrame::new(8, 4);
        frame.colour.iter_mut().for_each(|c| *c = 100);
        let a = Small::of(&frame, 2);
        assert_eq!((a.width, a.height), (4, 2));
        assert!(a.rgb.iter().all(|&v| (v - 100.0).abs() < 1e-4));
        frame.colour[..6].iter_mut().for_each(|c| *c = 200);
        let b = Small::of(&frame, 2);
        assert!((b.changed_fraction(&a, 10.0) - 1.0 / 8.0).abs() < 1e-6);
        assert_eq!(a.changed_fraction(&a, 10.0), 0.0);
    }

    #[test]
    fn a_projected_plate_point_comes_back_where_it_was() {
        let camera = Camera::default_for(Plate::STANDARD);
        let point = DVec3::new(0.1, 0.25, 0.0096);
        let (u, v, _) = camera.project(point).unwrap();
        let back = on_plane(&camera, u, v, 0.0096).unwrap();
        assert!((back - point).length() < 1e-9, "{back:?}");
    }
}

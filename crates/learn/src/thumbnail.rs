//! Thumbnails: frames shrunk by area averaging, for cheap per-frame decisions (the change judge,
//! the colour change between keyframes) and for the report.

use rgbd::RgbdFrame;

/// A frame shrunk by area averaging: `factor` x `factor` pixels become one.
#[derive(Clone, Debug, PartialEq)]
pub struct Thumbnail {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major RGB in [0, 255], 3 values per pixel.
    pub rgb: Vec<f32>,
}

impl Thumbnail {
    /// `frame` averaged over `factor` x `factor` blocks (the edge rows and columns that do not
    /// fill a block are dropped).
    pub fn of(frame: &RgbdFrame, factor: usize) -> Thumbnail {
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
        Thumbnail {
            width: w,
            height: h,
            rgb,
        }
    }

    /// The fraction of pixels whose colour differs from `other`'s by more than `threshold` in
    /// any channel (0 when the sizes differ in no pixel: sizes must match).
    pub fn changed_fraction(&self, other: &Thumbnail, threshold: f32) -> f32 {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn averaging_keeps_a_uniform_colour_and_counts_changes() {
        let mut frame = RgbdFrame::new(8, 4);
        frame.colour.iter_mut().for_each(|c| *c = 100);
        let a = Thumbnail::of(&frame, 2);
        assert_eq!((a.width, a.height), (4, 2));
        assert!(a.rgb.iter().all(|&v| (v - 100.0).abs() < 1e-4));
        frame.colour[..6].iter_mut().for_each(|c| *c = 200);
        let b = Thumbnail::of(&frame, 2);
        assert!((b.changed_fraction(&a, 10.0) - 1.0 / 8.0).abs() < 1e-6);
        assert_eq!(a.changed_fraction(&a, 10.0), 0.0);
    }
}

//! The renderer's output: per pixel the shaded linear colour, the depth, what was hit and the
//! surface properties the sensor model needs.

use image::RgbImage;

use crate::scene::Surface;
use rgbd::colour::{SrgbEncoder, linear_to_srgb};
use rgbd::frame::{RgbdFrame, depth_counts};

/// One pixel of a render.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Shaded colour, linear light (1 = the albedo of a face lit at nominal irradiance).
    pub colour: [f32; 3],
    /// Depth along the optical axis, metres; 0 where nothing was hit.
    pub depth: f32,
    /// [`Surface::code`] of what was hit.
    pub surface: u32,
    /// Cosine between the surface normal and the direction back to the camera.
    pub facing: f32,
    /// Luminance of the surface's albedo (how much light it returns).
    pub reflectance: f32,
}

impl Sample {
    /// What the pixel shows.
    pub fn surface(&self) -> Surface {
        Surface::from_code(self.surface)
    }
}

/// A rendered frame before any sensor effects.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GBuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major samples.
    pub samples: Vec<Sample>,
}

impl GBuffer {
    /// A buffer of the given size, all pixels empty.
    pub fn new(width: u32, height: u32) -> GBuffer {
        GBuffer {
            width,
            height,
            samples: vec![Sample::default(); width as usize * height as usize],
        }
    }

    /// Resizes the buffer (contents unspecified until rendered).
    pub fn resize(&mut self, width: u32, height: u32) {
        self.width = width;
        self.height = height;
        self.samples
            .resize(width as usize * height as usize, Sample::default());
    }

    /// The sample at pixel `(x, y)`.
    pub fn at(&self, x: u32, y: u32) -> &Sample {
        &self.samples[y as usize * self.width as usize + x as usize]
    }

    /// The noise-free RGB-D frame: sRGB colour and depth quantised to the L515's unit.
    pub fn to_rgbd(&self) -> RgbdFrame {
        let mut frame = RgbdFrame::new(self.width, self.height);
        self.write_clean(&mut frame);
        frame
    }

    /// Writes the noise-free RGB-D frame into `frame` (resized to fit).
    pub fn write_clean(&self, frame: &mut RgbdFrame) {
        frame.resize(self.width, self.height);
        encode_clean(&self.samples, &mut frame.colour, &mut frame.depth);
    }

    /// The colour averaged over `factor` x `factor` blocks (supersampling for pictures people
    /// look at), as an sRGB image.
    pub fn downsampled(&self, factor: u32) -> RgbImage {
        let factor = factor.max(1);
        let (w, h) = (self.width / factor, self.height / factor);
        let norm = 1.0 / (factor * factor) as f32;
        RgbImage::from_fn(w, h, |x, y| {
            let mut sum = [0.0f32; 3];
            for dy in 0..factor {
                for dx in 0..factor {
                    let s = self.at(x * factor + dx, y * factor + dy);
                    for (a, c) in sum.iter_mut().zip(s.colour) {
                        *a += c.clamp(0.0, 1.0);
                    }
                }
            }
            image::Rgb(sum.map(|c| linear_to_srgb(c * norm)))
        })
    }
}

/// The noise-free 8-bit sRGB colour and depth counts of a run of samples.
pub(super) fn encode_clean(samples: &[Sample], colour: &mut [u8], depth: &mut [u16]) {
    let srgb = SrgbEncoder::new();
    for ((s, rgb), d) in samples
        .iter()
        .zip(colour.chunks_exact_mut(3))
        .zip(depth.iter_mut())
    {
        for (c, v) in rgb.iter_mut().zip(s.colour) {
            *c = srgb.encode(v);
        }
        *d = depth_counts(s.depth);
    }
}

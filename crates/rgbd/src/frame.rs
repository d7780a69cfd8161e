//! An RGB-D frame as a camera delivers it: 8-bit sRGB colour aligned to 16-bit depth.

use image::{ImageBuffer, Luma, RgbImage};

use crate::camera::DEPTH_UNIT_M;

/// A 16-bit depth image.
pub type DepthImage = ImageBuffer<Luma<u16>, Vec<u16>>;

/// Colour and depth of one instant, pixel-aligned.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RgbdFrame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major interleaved 8-bit sRGB, 3 bytes per pixel.
    pub colour: Vec<u8>,
    /// Row-major depth in counts of [`DEPTH_UNIT_M`]; 0 = no return.
    pub depth: Vec<u16>,
}

impl RgbdFrame {
    /// A black frame with no depth returns.
    pub fn new(width: u32, height: u32) -> RgbdFrame {
        let n = width as usize * height as usize;
        RgbdFrame {
            width,
            height,
            colour: vec![0; 3 * n],
            depth: vec![0; n],
        }
    }

    /// Resizes the frame (contents unspecified until written).
    pub fn resize(&mut self, width: u32, height: u32) {
        let n = width as usize * height as usize;
        self.width = width;
        self.height = height;
        self.colour.resize(3 * n, 0);
        self.depth.resize(n, 0);
    }

    /// The frame made of a colour and a depth image of the same size.
    pub fn from_images(colour: RgbImage, depth: DepthImage) -> Option<RgbdFrame> {
        (colour.dimensions() == depth.dimensions()).then(|| RgbdFrame {
            width: colour.width(),
            height: colour.height(),
            colour: colour.into_raw(),
            depth: depth.into_raw(),
        })
    }

    /// The colour at pixel `(x, y)`.
    pub fn colour_at(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.colour[i], self.colour[i + 1], self.colour[i + 2]]
    }

    /// The depth at pixel `(x, y)` in metres; 0 for no return.
    pub fn depth_m(&self, x: u32, y: u32) -> f64 {
        f64::from(self.depth[y as usize * self.width as usize + x as usize]) * DEPTH_UNIT_M
    }

    /// The colour as an image.
    pub fn colour_image(&self) -> RgbImage {
        RgbImage::from_raw(self.width, self.height, self.colour.clone())
            .expect("colour buffer matches the frame size")
    }

    /// A picture of the depth for people: near `near_m` yellow through red and purple to dark
    /// blue at `far_m`, black where there is no return.
    pub fn depth_preview(&self, near_m: f64, far_m: f64) -> RgbImage {
        const STOPS: [[f32; 3]; 4] = [
            [250.0, 230.0, 60.0],
            [230.0, 60.0, 50.0],
            [120.0, 30.0, 140.0],
            [20.0, 20.0, 90.0],
        ];
        let span = (far_m - near_m).max(1e-6);
        RgbImage::from_fn(self.width, self.height, |x, y| {
            let d = self.depth_m(x, y);
            if d <= 0.0 {
                return image::Rgb([0, 0, 0]);
            }
            let s = (((d - near_m) / span).clamp(0.0, 1.0) * 3.0) as f32;
            let i = (s as usize).min(2);
            let f = s - i as f32;
            let (a, b) = (STOPS[i], STOPS[i + 1]);
            image::Rgb([0, 1, 2].map(|c| (a[c] + (b[c] - a[c]) * f) as u8))
        })
    }

    /// The depth as a 16-bit image.
    pub fn depth_image(&self) -> DepthImage {
        DepthImage::from_raw(self.width, self.height, self.depth.clone())
            .expect("depth buffer matches the frame size")
    }
}

/// A depth in metres as 16-bit L515 counts, rounded (0 for no return, saturating at the
/// maximum).
#[inline]
pub fn depth_counts(depth_m: f32) -> u16 {
    (depth_m * (1.0 / DEPTH_UNIT_M as f32) + 0.5).clamp(0.0, f32::from(u16::MAX)) as u16
}

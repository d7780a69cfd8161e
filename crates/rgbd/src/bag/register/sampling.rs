//! The colour a depth pixel sees: the colour image averaged over the pixel's footprint, and
//! beyond the colour sensor's view the nearest stretch of its border.

use std::sync::OnceLock;

use crate::camera::Intrinsics;

/// How much wider than a depth pixel's footprint the colour beyond the colour sensor's view is
/// averaged along the view's border: the band takes the border's colour without its pixels'
/// noise (copied down the band unsmoothed, each border pixel's noise fills a column of the band
/// and reads as motion from frame to frame).
const BEYOND_VIEW_SMOOTHING: usize = 8;

/// A colour image read over a depth pixel's footprint (its nominal size: the colour sensor's
/// focal length over the depth sensor's, which the baseline's parallax changes by well under a
/// percent): a colour sensor finer than depth is averaged rather than point-sampled (which
/// aliases the studs' edges and keeps the finer sensor's noise undiminished).
pub(super) struct FootprintImage<'a> {
    colour: &'a [u8],
    /// The image's width and height, pixels.
    size: [usize; 2],
    /// A footprint's width and height, whole colour pixels.
    footprint: [usize; 2],
    /// The image's border strips (top, bottom, left, right), [`BEYOND_VIEW_SMOOTHING`]
    /// footprints deep, averaged over as many footprints a side; made when a pixel beyond the
    /// view first asks for them.
    borders: OnceLock<[Averaged; 4]>,
}

impl FootprintImage<'_> {
    /// `colour` (RGB8 at `k`'s size) to be read over footprints of `footprint` colour pixels.
    pub(super) fn new<'a>(
        colour: &'a [u8],
        k: &Intrinsics,
        footprint: [f64; 2],
    ) -> FootprintImage<'a> {
        FootprintImage {
            colour,
            size: [k.width as usize, k.height as usize],
            footprint: footprint.map(|f| f.round().max(1.0) as usize),
            borders: OnceLock::new(),
        }
    }

    /// The colour over a footprint centred at `centre` (colour pixels); beyond the image, over
    /// a stretch of its border [`BEYOND_VIEW_SMOOTHING`] footprints long, centred where the
    /// border is nearest.
    pub(super) fn colour_at(&self, centre: [f64; 2]) -> [u8; 3] {
        let [w, h] = self.size.map(|n| n as f64 - 0.5);
        let side = match centre {
            [_, y] if y < -0.5 => Some(0),
            [_, y] if y > h => Some(1),
            [x, _] if x < -0.5 => Some(2),
            [x, _] if x > w => Some(3),
            _ => None,
        };
        let colour = match side {
            None => self.footprint_mean(centre),
            Some(side) => self.borders.get_or_init(|| self.border_strips())[side].sample(centre),
        };
        colour.map(|c| (c + 0.5) as u8)
    }

    /// The mean over the footprint's box centred at `centre`, moved inside the image where it
    /// would reach beyond it, at sub-pixel position: a box n pixels wide starting between
    /// pixels x and x + 1 (a fraction f on) weighs pixel x by 1 − f, the next n − 1 fully and
    /// pixel x + n by f, each over n.
    fn footprint_mean(&self, centre: [f64; 2]) -> [f32; 3] {
        let taps = [0, 1].map(|a| {
            let n = self.footprint[a];
            let start = (centre[a] - (n - 1) as f64 / 2.0).clamp(0.0, (self.size[a] - n) as f64);
            let first = start as usize;
            let f = (start - first as f64) as f32;
            let last = self.size[a] - 1;
            (0..=n).map(move |i| {
                let weight = match i {
                    0 => 1.0 - f,
                    i if i == n => f,
                    _ => 1.0,
                };
                ((first + i).min(last), weight / n as f32)
            })
        });
        let [across, down] = taps;
        let mut sum = [0f32; 3];
        for (y, wy) in down {
            let row = &self.colour[3 * y * self.size[0]..3 * (y + 1) * self.size[0]];
            for (x, wx) in across.clone() {
                let weight = wx * wy;
                for (s, &c) in sum.iter_mut().zip(&row[3 * x..3 * x + 3]) {
                    *s += weight * f32::from(c);
                }
            }
        }
        sum
    }

    fn border_strips(&self) -> [Averaged; 4] {
        let [w, h] = self.size;
        let [bw, bh] = self.footprint.map(|n| n * BEYOND_VIEW_SMOOTHING);
        let (dw, dh) = (bw.min(w), bh.min(h));
        [
            ([0, 0], [w, dh]),
            ([0, h - dh], [w, dh]),
            ([0, 0], [dw, h]),
            ([w - dw, 0], [dw, h]),
        ]
        .map(|(origin, size)| Averaged::new(self.colour, origin, size, w, [bw, bh]))
    }
}

/// A region of an image box-averaged over `box_size` pixels across and down (the border strips,
/// read far more often than they hold pixels).
struct Averaged {
    /// Each pixel the mean of the box starting at it, RGB (3 values a pixel), row by row.
    pixels: Vec<f32>,
    /// Where the region starts in the image, pixels.
    origin: [usize; 2],
    /// The region's width and height, pixels.
    size: [usize; 2],
    box_size: [usize; 2],
}

impl Averaged {
    /// The region of `size` pixels at `origin` of an RGB8 image `image_width` pixels wide,
    /// averaged over boxes of `box_size` (at most the region's size).
    fn new(
        colour: &[u8],
        origin: [usize; 2],
        size: [usize; 2],
        image_width: usize,
        box_size: [usize; 2],
    ) -> Averaged {
        let [w, h] = size;
        let box_size = [box_size[0].min(w), box_size[1].min(h)];
        let region: Vec<f32> = (origin[1]..origin[1] + h)
            .flat_map(|y| {
                let start = 3 * (y * image_width + origin[0]);
                &colour[start..start + 3 * w]
            })
            .map(|&c| f32::from(c))
            .collect();
        let across = box_average(&region, w, h, box_size[0], true);
        Averaged {
            pixels: box_average(&across, w, h, box_size[1], false),
            origin,
            size,
            box_size,
        }
    }

    /// Bilinear sample of the box centred at `centre` (image pixels), moved inside the region
    /// where it would reach beyond it (a box half beyond would weigh the border's last pixels
    /// as much as the rest together).
    fn sample(&self, centre: [f64; 2]) -> [f32; 3] {
        // A box of n pixels starting at x is centred at x + (n - 1) / 2.
        let [x, y] = [0, 1].map(|a| {
            let last_start = self.size[a] - self.box_size[a];
            let start = centre[a] - self.origin[a] as f64 - (self.box_size[a] - 1) as f64 / 2.0;
            start.clamp(0.0, last_start as f64)
        });
        let [w, h] = self.size;
        let (x0, y0) = (x as usize, y as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
        let at = |x: usize, y: usize| {
            let i = 3 * (y * w + x);
            [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]]
        };
        let (a, b, c, d) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
        [0, 1, 2].map(|k| {
            let top = a[k] + (b[k] - a[k]) * fx;
            let bottom = c[k] + (d[k] - c[k]) * fx;
            top + (bottom - top) * fy
        })
    }
}

/// Each pixel the mean of the `n` pixels from it onwards along its row (`across`) or its
/// column, the line's last pixel repeated beyond it (RGB, 3 values a pixel, row by row); a
/// running sum, row by row, so any `n` costs the same.
fn box_average(pixels: &[f32], width: usize, height: usize, n: usize, across: bool) -> Vec<f32> {
    if n == 1 {
        return pixels.to_vec();
    }
    let mut out = vec![0f32; pixels.len()];
    let scale = 1.0 / n as f32;
    if across {
        let last = 3 * (width - 1);
        for (row, out_row) in pixels
            .chunks_exact(3 * width)
            .zip(out.chunks_exact_mut(3 * width))
        {
            let at = |x: usize| &row[(3 * x).min(last)..(3 * x).min(last) + 3];
            let mut sum = [0f32; 3];
            for x in 0..n {
                sum.iter_mut().zip(at(x)).for_each(|(s, v)| *s += v);
            }
            for x in 0..width {
                for k in 0..3 {
                    out_row[3 * x + k] = sum[k] * scale;
                    sum[k] += at(x + n)[k] - at(x)[k];
                }
            }
        }
    } else {
        let stride = 3 * width;
        let row = |y: usize| &pixels[y.min(height - 1) * stride..(y.min(height - 1) + 1) * stride];
        let mut sum = vec![0f32; stride];
        for y in 0..n {
            sum.iter_mut().zip(row(y)).for_each(|(s, v)| *s += v);
        }
        for (y, out_row) in out.chunks_exact_mut(stride).enumerate() {
            out_row
                .iter_mut()
                .zip(&sum)
                .for_each(|(o, s)| *o = s * scale);
            let (entering, leaving) = (row(y + n), row(y));
            for ((s, e), l) in sum.iter_mut().zip(entering).zip(leaving) {
                *s += e - l;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beyond_the_view_the_border_is_smoothed_along_it() {
        // A noisy grey colour image (±20 levels about 128); points along its top border and
        // beyond it.
        let k = Intrinsics::l515(64, 32);
        let colour: Vec<u8> = (0..64 * 32 * 3)
            .map(|i| (108 + i * 7919 % 41) as u8)
            .collect();
        let image = FootprintImage::new(&colour, &k, [2.0, 2.0]);
        let spread = |y: f64| {
            let greys: Vec<f64> = (12..52)
                .map(|x| image.colour_at([f64::from(x), y]))
                .map(|c| c.iter().map(|&v| f64::from(v)).sum::<f64>() / 3.0)
                .collect();
            let mean = greys.iter().sum::<f64>() / greys.len() as f64;
            (greys.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / greys.len() as f64).sqrt()
        };
        let (border, band) = (spread(0.0), spread(-5.0));
        assert!(band < border / 3.0, "band {band:.2}, border {border:.2}");
    }
}

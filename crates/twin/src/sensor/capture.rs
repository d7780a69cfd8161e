//! What a colour camera's optics and image pipeline do to the colour image besides noise: the
//! lens distortion and colour-to-depth offset left after registration, the blur of a moving
//! hand, auto-exposure steps and JPEG compression. Each works on a render's linear colour
//! (before the sensor's noise) except JPEG, which works on the recorded bytes.

use std::io::Cursor;

use image::codecs::jpeg::{JpegDecoder, JpegEncoder};
use image::{ExtendedColorType, ImageDecoder};
use rgbd::camera::Intrinsics;
use rgbd::frame::RgbdFrame;

use crate::render::GBuffer;
use crate::scene::Surface;
use crate::world::Optics;

/// For every pixel of the recorded colour image, where it looks in the render (pixels,
/// `[u, v]`): through the distortion the lens leaves, offset from depth.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ColourMap {
    width: u32,
    source: Vec<[f32; 2]>,
}

impl ColourMap {
    /// The map of `optics` for images of `k`'s size and intrinsics.
    pub fn new(optics: &Optics, k: &Intrinsics) -> ColourMap {
        let [k1, k2, p1, p2] = optics.distortion;
        let [dx, dy] = optics.registration_px;
        let mut source = Vec::with_capacity(k.width as usize * k.height as usize);
        for v in 0..k.height {
            for u in 0..k.width {
                // The recorded pixel's distorted normalised coordinates ...
                let xd = (f64::from(u) - dx - k.cx) / k.fx;
                let yd = (f64::from(v) - dy - k.cy) / k.fy;
                // ... and the undistorted ray that lands there (fixed-point iteration).
                let (mut x, mut y) = (xd, yd);
                for _ in 0..8 {
                    let r2 = x * x + y * y;
                    let radial = 1.0 + k1 * r2 + k2 * r2 * r2;
                    let tx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
                    let ty = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
                    x = (xd - tx) / radial;
                    y = (yd - ty) / radial;
                }
                source.push([(x * k.fx + k.cx) as f32, (y * k.fy + k.cy) as f32]);
            }
        }
        ColourMap {
            width: k.width,
            source,
        }
    }

    /// Resamples `g`'s colour through the map (bilinear; the image's edge repeats outside).
    pub fn apply(&self, g: &mut GBuffer, scratch: &mut Vec<[f32; 3]>) {
        if g.width != self.width || g.samples.len() != self.source.len() {
            return;
        }
        scratch.clear();
        scratch.extend(g.samples.iter().map(|s| s.colour));
        let (w, h) = (g.width as usize, g.height as usize);
        let at = |x: usize, y: usize| scratch[y.min(h - 1) * w + x.min(w - 1)];
        for (sample, &[u, v]) in g.samples.iter_mut().zip(&self.source) {
            let (u, v) = (u.clamp(0.0, (w - 1) as f32), v.clamp(0.0, (h - 1) as f32));
            let (x0, y0) = (u as usize, v as usize);
            let (fx, fy) = (u - x0 as f32, v - y0 as f32);
            let (a, b) = (at(x0, y0), at(x0 + 1, y0));
            let (c, d) = (at(x0, y0 + 1), at(x0 + 1, y0 + 1));
            for ch in 0..3 {
                let top = a[ch] + (b[ch] - a[ch]) * fx;
                let bottom = c[ch] + (d[ch] - c[ch]) * fx;
                sample.colour[ch] = top + (bottom - top) * fy;
            }
        }
    }
}

/// Blurs the hand along its motion in the image: `motion` is how far (pixels `[u, v]`) the
/// hand moved while the shutter was open, ending where the render shows it. A pixel the hand
/// swept over shows the hand for the share of the exposure it covered it.
pub fn blur_hand(g: &mut GBuffer, motion: [f32; 2], scratch: &mut Vec<[f32; 3]>) {
    let length = motion[0].hypot(motion[1]);
    if length < 0.5 {
        return;
    }
    let hand = Surface::Hand.code();
    let (w, h) = (g.width as usize, g.height as usize);
    let Some((x0, y0, x1, y1)) = bounds_of(g, hand) else {
        return;
    };
    let reach = length.ceil() as usize + 1;
    let (x0, y0) = (x0.saturating_sub(reach), y0.saturating_sub(reach));
    let (x1, y1) = ((x1 + reach).min(w - 1), (y1 + reach).min(h - 1));
    scratch.clear();
    scratch.extend(g.samples.iter().map(|s| s.colour));
    let taps = (length.ceil() as usize + 1).min(24);
    for y in y0..=y1 {
        for x in x0..=x1 {
            let mut sum = [0.0f32; 3];
            let mut covered = 0usize;
            for k in 0..taps {
                let f = k as f32 / (taps - 1).max(1) as f32;
                let sx = (x as f32 + f * motion[0]).round();
                let sy = (y as f32 + f * motion[1]).round();
                if sx < 0.0 || sy < 0.0 || sx >= w as f32 || sy >= h as f32 {
                    continue;
                }
                let i = sy as usize * w + sx as usize;
                if g.samples[i].surface == hand {
                    covered += 1;
                    (0..3).for_each(|c| sum[c] += scratch[i][c]);
                }
            }
            if covered == 0 {
                continue;
            }
            let i = y * w + x;
            let share = covered as f32 / taps as f32;
            let swept = sum.map(|s| s / covered as f32);
            let behind = if g.samples[i].surface == hand {
                swept
            } else {
                scratch[i]
            };
            for c in 0..3 {
                g.samples[i].colour[c] = share * swept[c] + (1.0 - share) * behind[c];
            }
        }
    }
}

/// The smallest box `(x0, y0, x1, y1)` (inclusive) holding every pixel of surface `code`.
fn bounds_of(g: &GBuffer, code: u32) -> Option<(usize, usize, usize, usize)> {
    let w = g.width as usize;
    let mut found: Option<(usize, usize, usize, usize)> = None;
    for (i, s) in g.samples.iter().enumerate() {
        if s.surface == code {
            let (x, y) = (i % w, i / w);
            found = Some(match found {
                None => (x, y, x, y),
                Some((a, b, c, d)) => (a.min(x), b.min(y), c.max(x), d.max(y)),
            });
        }
    }
    found
}

/// Scales the render's colour by an exposure `gain`.
pub fn expose(g: &mut GBuffer, gain: f32) {
    for s in &mut g.samples {
        s.colour = s.colour.map(|c| c * gain);
    }
}

/// Passes the frame's colour through JPEG compression at `quality` (1–100) and back.
pub fn jpeg_round_trip(frame: &mut RgbdFrame, quality: u8) {
    let mut bytes = Vec::new();
    let encoded = JpegEncoder::new_with_quality(&mut bytes, quality).encode(
        &frame.colour,
        frame.width,
        frame.height,
        ExtendedColorType::Rgb8,
    );
    let decoded = encoded.ok().and_then(|()| {
        let decoder = JpegDecoder::new(Cursor::new(&bytes)).ok()?;
        let mut out = vec![0u8; decoder.total_bytes() as usize];
        decoder.read_image(&mut out).ok()?;
        Some(out)
    });
    if let Some(out) = decoded.filter(|out| out.len() == frame.colour.len()) {
        frame.colour = out;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::Sample;

    fn gradient(w: u32, h: u32) -> GBuffer {
        let mut g = GBuffer::new(w, h);
        for (i, s) in g.samples.iter_mut().enumerate() {
            let (x, y) = ((i % w as usize) as f32, (i / w as usize) as f32);
            *s = Sample {
                colour: [x / w as f32, y / h as f32, 0.5],
                ..Sample::default()
            };
        }
        g
    }

    #[test]
    fn no_optics_leave_colour_as_it_was_and_an_offset_shifts_it() {
        let k = Intrinsics::l515(64, 48);
        let mut g = gradient(64, 48);
        let before = g.clone();
        let mut scratch = Vec::new();
        ColourMap::new(&Optics::default(), &k).apply(&mut g, &mut scratch);
        for (a, b) in g.samples.iter().zip(&before.samples) {
            assert!((a.colour[0] - b.colour[0]).abs() < 1e-5);
        }
        let shifted = Optics {
            registration_px: [2.0, 0.0],
            ..Optics::default()
        };
        ColourMap::new(&shifted, &k).apply(&mut g, &mut scratch);
        let i = 20 * 64 + 30;
        assert!((g.samples[i].colour[0] - before.samples[i - 2].colour[0]).abs() < 1e-5);
    }

    #[test]
    fn barrel_distortion_pulls_the_corners_in() {
        let k = Intrinsics::l515(64, 48);
        let map = ColourMap::new(
            &Optics {
                distortion: [-0.2, 0.0, 0.0, 0.0],
                ..Optics::default()
            },
            &k,
        );
        // A recorded corner pixel looks farther out in the undistorted render.
        let [u, _] = map.source[0];
        assert!(u < 0.0, "{u}");
    }

    #[test]
    fn a_jpeg_frame_stays_close_to_the_original() {
        let mut frame = RgbdFrame::default();
        frame.resize(32, 24);
        frame
            .colour
            .iter_mut()
            .enumerate()
            .for_each(|(i, c)| *c = (i % 200) as u8);
        let before = frame.colour.clone();
        jpeg_round_trip(&mut frame, 90);
        assert_ne!(frame.colour, before);
        let mean: f64 = frame
            .colour
            .iter()
            .zip(&before)
            .map(|(a, b)| f64::from(a.abs_diff(*b)))
            .sum::<f64>()
            / before.len() as f64;
        assert!(mean < 40.0, "{mean}");
    }
}

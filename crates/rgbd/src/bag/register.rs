//! Colour registered to depth: a camera whose colour sensor sits beside its depth sensor, at
//! another resolution and with lens distortion, delivers colour that is not pixel-aligned to
//! depth. Each depth pixel's point is moved into the colour sensor's frame by the extrinsics,
//! projected through the colour intrinsics and distortion, and the colour there sampled
//! bilinearly — what the RealSense SDK's `align` to depth does.

use glam::{DMat3, DVec3};

use crate::camera::{DEPTH_UNIT_M, Intrinsics};

/// A lens distortion model, as the RealSense SDK names it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distortion {
    /// A pinhole without distortion.
    None,
    /// Brown–Conrady (`plumb_bob`): the coefficients `[k1, k2, p1, p2, k3]` distort an ideal
    /// point.
    BrownConrady([f64; 5]),
    /// Inverse Brown–Conrady: the coefficients undistort an observed point.
    InverseBrownConrady([f64; 5]),
}

impl Distortion {
    /// Where the ideal normalized point `(x, y)` is seen.
    fn distort(self, x: f64, y: f64) -> (f64, f64) {
        match self {
            Distortion::None => (x, y),
            _ if self.is_none() => (x, y),
            Distortion::BrownConrady(k) => brown_conrady(k, x, y),
            Distortion::InverseBrownConrady(k) => {
                let (mut xd, mut yd) = (x, y);
                for _ in 0..10 {
                    let (xu, yu) = brown_conrady(k, xd, yd);
                    xd += x - xu;
                    yd += y - yu;
                }
                (xd, yd)
            }
        }
    }

    /// True when the model leaves every point where it is.
    pub fn is_none(self) -> bool {
        match self {
            Distortion::None => true,
            Distortion::BrownConrady(k) | Distortion::InverseBrownConrady(k) => {
                k.iter().all(|&c| c == 0.0)
            }
        }
    }
}

fn brown_conrady(k: [f64; 5], x: f64, y: f64) -> (f64, f64) {
    let r2 = x * x + y * y;
    let radial = 1.0 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
    (
        x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x),
        y * radial + 2.0 * k[3] * x * y + k[2] * (r2 + 2.0 * y * y),
    )
}

/// A colour sensor as seen from the depth sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourSensor {
    /// Its intrinsics.
    pub intrinsics: Intrinsics,
    /// Its lens distortion.
    pub distortion: Distortion,
    /// Rotation taking depth-sensor coordinates to colour-sensor coordinates.
    pub rotation: DMat3,
    /// Translation of the same, metres.
    pub translation: DVec3,
}

impl ColourSensor {
    /// A colour sensor whose colour is already aligned to a depth image of `depth` intrinsics.
    pub fn aligned(depth: Intrinsics) -> ColourSensor {
        ColourSensor {
            intrinsics: depth,
            distortion: Distortion::None,
            rotation: DMat3::IDENTITY,
            translation: DVec3::ZERO,
        }
    }

    /// True when its colour is already pixel-aligned to a depth image with `depth` intrinsics.
    pub fn is_aligned_to(&self, depth: &Intrinsics) -> bool {
        self.intrinsics == *depth
            && self.distortion.is_none()
            && self.rotation.abs_diff_eq(DMat3::IDENTITY, 1e-9)
            && self.translation.length() < 1e-9
    }
}

/// The colour image `colour` (the sensor's size, RGB8) registered to a depth image of `depth`
/// intrinsics: RGB8 at the depth image's size. A pixel outside the colour sensor's view takes
/// the colour at the nearest point of the sensor's image border (a colour sensor's view is
/// narrower than the depth sensor's, and a band of repeated table reads as table to the
/// learner where a black band would read as something in view); a pixel without a depth
/// return takes the depth of the nearest return to its left in its row (or the frame's mean
/// depth), so the plate's colour stays where depth drops out.
pub fn register_colour(
    colour: &[u8],
    sensor: &ColourSensor,
    depth: &[u16],
    depth_k: &Intrinsics,
) -> Vec<u8> {
    let (w, h) = (depth_k.width as usize, depth_k.height as usize);
    let mean = mean_return(depth);
    let k = &sensor.intrinsics;
    // A depth pixel's point is z (x_n, y_n, 1), so in the colour sensor it is
    // z (x_n R₀ + y_n R₁ + R₂) + t: per row y_n R₁ + R₂, per column x_n R₀.
    let columns: Vec<DVec3> = (0..w)
        .map(|u| sensor.rotation.x_axis * ((u as f64 - depth_k.cx) / depth_k.fx))
        .collect();
    let mut out = vec![0; 3 * w * h];
    for (v, (depth_row, out_row)) in depth
        .chunks_exact(w)
        .zip(out.chunks_exact_mut(3 * w))
        .enumerate()
    {
        let row = sensor.rotation.y_axis * ((v as f64 - depth_k.cy) / depth_k.fy)
            + sensor.rotation.z_axis;
        let mut last = mean;
        for ((&counts, column), pixel) in depth_row
            .iter()
            .zip(&columns)
            .zip(out_row.chunks_exact_mut(3))
        {
            if counts > 0 {
                last = f64::from(counts) * DEPTH_UNIT_M;
            }
            let q = (row + *column) * last + sensor.translation;
            if q.z <= 0.0 {
                continue;
            }
            let (xd, yd) = sensor.distortion.distort(q.x / q.z, q.y / q.z);
            pixel.copy_from_slice(&sample(colour, k, xd * k.fx + k.cx, yd * k.fy + k.cy));
        }
    }
    out
}

fn mean_return(depth: &[u16]) -> f64 {
    let (sum, n) = depth
        .iter()
        .filter(|&&d| d > 0)
        .fold((0u64, 0u64), |(s, n), &d| (s + u64::from(d), n + 1));
    if n == 0 {
        1.0
    } else {
        sum as f64 / n as f64 * DEPTH_UNIT_M
    }
}

/// Bilinear sample of an RGB8 image at `(x, y)`, clamped to the image.
#[inline]
fn sample(colour: &[u8], k: &Intrinsics, x: f64, y: f64) -> [u8; 3] {
    let (w, h) = (k.width as usize, k.height as usize);
    let (x, y) = (x.clamp(0.0, (w - 1) as f64), y.clamp(0.0, (h - 1) as f64));
    let (x0, y0) = (x as usize, y as usize);
    let (dx, dy) = (3 * usize::from(x0 + 1 < w), 3 * w * usize::from(y0 + 1 < h));
    let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
    let i = 3 * (y0 * w + x0);
    let (top, bottom) = (&colour[i..i + dx + 3], &colour[i + dy..i + dy + dx + 3]);
    [0, 1, 2].map(|c| {
        let t = f32::from(top[c]) + (f32::from(top[dx + c]) - f32::from(top[c])) * fx;
        let b = f32::from(bottom[c]) + (f32::from(bottom[dx + c]) - f32::from(bottom[c])) * fx;
        (t + (b - t) * fy + 0.5) as u8
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_brown_conrady_undoes_its_coefficients() {
        let k = [0.1, -0.05, 0.001, -0.002, 0.01];
        let (x, y) = (0.3, -0.2);
        let (xd, yd) = Distortion::InverseBrownConrady(k).distort(x, y);
        let (xu, yu) = brown_conrady(k, xd, yd);
        assert!((xu - x).abs() < 1e-9 && (yu - y).abs() < 1e-9);
    }

    #[test]
    fn a_colour_sensor_at_twice_the_resolution_registers_to_the_same_picture() {
        let depth_k = Intrinsics::l515(8, 6);
        let colour_k = depth_k.scaled(16, 12);
        let colour: Vec<u8> = (0..16 * 12)
            .flat_map(|i| {
                let (x, y) = (i % 16, i / 16);
                [(x * 15) as u8, (y * 20) as u8, 7]
            })
            .collect();
        let sensor = ColourSensor {
            intrinsics: colour_k,
            distortion: Distortion::None,
            rotation: DMat3::IDENTITY,
            translation: DVec3::ZERO,
        };
        let depth = vec![2000u16; 48];
        let out = register_colour(&colour, &sensor, &depth, &depth_k);
        let sx = f64::from(colour_k.width) / f64::from(depth_k.width);
        for (i, px) in out.chunks(3).enumerate() {
            let (u, v) = ((i % 8) as f64, (i / 8) as f64);
            let x = (u - depth_k.cx) * sx + colour_k.cx;
            let y = (v - depth_k.cy) * sx + colour_k.cy;
            assert!((f64::from(px[0]) - x * 15.0).abs() <= 1.0, "pixel {i}");
            assert!((f64::from(px[1]) - y * 20.0).abs() <= 1.0, "pixel {i}");
        }
    }
}

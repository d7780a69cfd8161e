//! Colour registered to depth: a camera whose colour sensor sits beside its depth sensor, at
//! another resolution and with lens distortion, delivers colour that is not pixel-aligned to
//! depth. Each depth pixel's point is moved into the colour sensor's frame by the extrinsics
//! and projected through the colour intrinsics and distortion ([`projection`]), as the RealSense
//! SDK's `align` to depth does; then, beyond what the SDK does, the colour is averaged over the
//! pixel's footprint, and beyond the colour sensor's view along its border ([`sampling`]).

mod projection;
mod sampling;

use glam::{DMat3, DVec3};

use crate::camera::Intrinsics;
use projection::Projection;
use rayon::prelude::*;
use sampling::FootprintImage;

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

    /// Where its image shows the point `p` (depth-sensor coordinates, metres), colour pixels;
    /// `None` for a point behind it.
    pub fn image_point(&self, p: DVec3) -> Option<[f64; 2]> {
        self.pixel_of(self.rotation * p + self.translation)
    }

    /// True when its image shows the point `p` (depth-sensor coordinates, metres): a depth pixel
    /// of `p` takes colour the sensor saw, not the border's colour carried beyond its view.
    pub fn sees(&self, p: DVec3) -> bool {
        let k = &self.intrinsics;
        let [w, h] = [k.width, k.height].map(|n| f64::from(n) - 0.5);
        self.image_point(p)
            .is_some_and(|[x, y]| (-0.5..=w).contains(&x) && (-0.5..=h).contains(&y))
    }

    /// Where its image shows the point `q` (its own coordinates, metres).
    fn pixel_of(&self, q: DVec3) -> Option<[f64; 2]> {
        let k = &self.intrinsics;
        (q.z > 0.0).then(|| {
            let (xd, yd) = self.distortion.distort(q.x / q.z, q.y / q.z);
            [xd * k.fx + k.cx, yd * k.fy + k.cy]
        })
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
/// intrinsics: RGB8 at the depth image's size.
///
/// - Each depth pixel is registered through the mean of the depth returns around it (steady
///   where returns drop out or fly at a brick's edge) and takes the colour over its footprint
///   in the colour image (a finer colour sensor is averaged, not point-sampled).
/// - Where the colour sensor looks past a brick's edge from its side and cannot see what lies
///   just behind it, the pixel takes the brick's colour, as the SDK's `align` gives it.
/// - A pixel beyond the colour sensor's view takes the colour of the nearest stretch of the
///   sensor's image border, smoothed along it (a colour sensor's view is narrower than the
///   depth sensor's; a band of repeated table reads as table to the learner where a black band
///   would read as something in view).
pub fn register_colour(
    colour: &[u8],
    sensor: &ColourSensor,
    depth: &[u16],
    depth_k: &Intrinsics,
) -> Vec<u8> {
    let k = &sensor.intrinsics;
    let footprints = FootprintImage::new(colour, k, [k.fx / depth_k.fx, k.fy / depth_k.fy]);
    let projection = Projection::new(sensor, depth, depth_k);
    let mut out = vec![0; depth.len() * 3];
    out.par_chunks_mut(3 * depth_k.width as usize)
        .enumerate()
        .for_each(|(v, row)| {
            projection.row(v, |u, centre| {
                row[3 * u..3 * u + 3].copy_from_slice(&footprints.colour_at(centre));
            });
        });
    out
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
